//! Muscle–tendon paths: wrapping surfaces (OpenSim-compatible and exact geodesic modes), path
//! assembly, lengths and moment arms.

pub mod continuity;
pub mod ellipsoid_closest_point;
pub mod evaluator;
pub mod excursion;
pub mod moment_arm_table;
pub mod path;
pub mod path_topology;
pub mod wrap;
pub mod wrap_circle;
pub mod wrap_cylinder;
pub mod wrap_ellipsoid;
pub mod wrap_ellipsoid_geodesic;
pub mod wrap_sphere;
pub mod wrap_torus;
