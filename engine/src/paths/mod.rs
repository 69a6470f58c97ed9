//! Muscle–tendon paths: wrapping surfaces (OpenSim-compatible and exact geodesic modes), path
//! assembly, lengths and moment arms.

pub(crate) mod continuity;
pub(crate) mod ellipsoid_closest_point;
pub(crate) mod evaluator;
pub(crate) mod excursion;
pub(crate) mod moment_arm_table;
pub(crate) mod path;
pub(crate) mod path_topology;
pub(crate) mod wrap;
pub(crate) mod wrap_circle;
pub(crate) mod wrap_cylinder;
pub(crate) mod wrap_ellipsoid;
pub(crate) mod wrap_ellipsoid_geodesic;
pub(crate) mod wrap_sphere;
pub(crate) mod wrap_torus;

pub use continuity::*;
pub use ellipsoid_closest_point::*;
pub use evaluator::*;
pub use excursion::*;
pub use moment_arm_table::*;
pub use path::*;
pub use path_topology::*;
pub use wrap::*;
pub use wrap_circle::*;
pub use wrap_cylinder::*;
pub use wrap_ellipsoid::*;
pub use wrap_sphere::*;
pub use wrap_torus::*;
