//! MuJoCo interoperability for Paleomech: [`export_mjcf`] writes any model (a scene's, or an
//! imported OpenSim model) as an MJCF document that MuJoCo loads, with bodies, inertias, hinge
//! and slide joints named after the coordinates (`qpos0` = the default pose), joint equalities
//! for couplings, bone meshes as STL, sites, spatial tendons over sphere and cylinder wrap geoms
//! with side sites, and `<muscle>` actuators.
//!
//! What MuJoCo cannot compute the engine's way is changed explicitly and measured: see
//! [`approximate`] and docs/mujoco.md. Nothing is substituted silently: every approximation is
//! in [`MjcfExport::approximations`] and in the document's header comment.

pub mod approximate;
pub mod error;
pub mod export;
pub mod import;
pub mod joints;
pub mod mjcf;
pub mod polyfit;
pub mod stl;
pub mod substitution;

pub use approximate::{Approximation, Equivalent, mujoco_equivalent};
pub use error::MjcfError;
pub use export::{ExportOptions, MeshFile, MjcfExport, export_mjcf};
pub use import::{MjcfImport, MjcfImportError, import_mjcf, import_mjcf_str};
