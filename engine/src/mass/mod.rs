//! Mass properties of body segments (Bishop, Cuff & Hutchinson 2021, step 4 and Fig. 4;
//! docs/algorithms.md §E).
//!
//! * `trimesh`: exact mass, centre of mass and inertia tensor of a closed, outward-oriented
//!   triangle mesh of uniform density (Mirtich 1996; Eberly, "Polyhedral Mass Properties").
//! * `hoops`: the hoop method of Allen et al. (2009): soft-tissue cross-sections lofted into a
//!   closed mesh, with minimal / maximal / mean ("midway in linear dimensions") models.
//! * `elliptic_loft`: the hoop method with elliptical hoops (centre offsets, everything linear
//!   between stations) and ellipsoids, integrated exactly; the `hoops` scene verb.
//! * `cavity`: zero-density cavities (lungs, air sacs, trachea) subtracted from a segment, and
//!   segments combined into the whole body with the parallel-axis theorem.
//! * `hull`: convex hull of a point cloud and the convex-hull mass estimates of Sellers et al.
//!   (2012) and Macaulay et al. (2023).
//!
//! Units: SI throughout (lengths in m, density in kg/m³, mass in kg, inertia in kg·m²), unless a
//! caller consistently uses other units; nothing here converts units.

pub(crate) mod cavity;
pub(crate) mod elliptic_loft;
pub(crate) mod hoops;
pub(crate) mod hull;
pub(crate) mod trimesh;

pub use cavity::*;
pub use elliptic_loft::*;
pub use hoops::*;
pub use hull::*;
pub use trimesh::*;
