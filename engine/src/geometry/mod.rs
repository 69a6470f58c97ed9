//! Bone meshes and articular-surface geometry (steps 1–2 of Bishop, Cuff & Hutchinson 2021):
//! reading triangle meshes (STL, OBJ, PLY, VTK PolyData), choosing articular-surface vertices,
//! fitting spheres, planes, cylinders and ellipsoids to them, and building anatomical coordinate
//! systems (ACS) and joint-coordinate-system (JCS) angles from the fitted shapes.
//!
//! Everything here is pure numerics on `glam` f64 types; lengths are in the unit of the input
//! mesh unless a function says otherwise (see [`mesh::LengthUnit`]).

pub(crate) mod acs;
pub(crate) mod ellipsoid_distance;
pub(crate) mod fit_cylinder;
pub(crate) mod fit_ellipsoid;
pub(crate) mod fit_plane;
pub(crate) mod fit_sphere;
pub(crate) mod least_squares;
pub(crate) mod mesh;
pub(crate) mod mesh_io;
pub(crate) mod obj;
pub(crate) mod ply;
mod scalar;
pub(crate) mod selection;
pub(crate) mod stl;
pub(crate) mod vtp;

pub use acs::*;
pub use ellipsoid_distance::*;
pub use fit_cylinder::*;
pub use fit_ellipsoid::*;
pub use fit_plane::*;
pub use fit_sphere::*;
pub use least_squares::*;
pub use mesh::*;
pub use mesh_io::*;
pub use obj::*;
pub use ply::*;
pub use selection::*;
pub use stl::*;
pub use vtp::*;
