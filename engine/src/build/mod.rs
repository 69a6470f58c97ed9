//! Building a model from bone meshes (Bishop et al. 2021, steps 1–5): bone meshes with their
//! defects, articular-surface selections, primitive fits, anatomical frames, segment mass
//! properties, and the build log that makes every derived number traceable
//! (`build_report.json`), with the comparison against a published reference model.
//!
//! Pure functions; the scene verbs of `crate::scene::build_api` and the CLI commands `fit` and
//! `mass` are thin shells over them. Lengths in metres (a mesh is scaled from its declared unit
//! when loaded), masses in kg, angles in the units each item states.

pub(crate) mod articulate;
pub(crate) mod bone_mesh;
pub(crate) mod error;
pub(crate) mod fit;
pub(crate) mod frame;
pub(crate) mod place_joint;
pub(crate) mod report;
pub(crate) mod segment_mass;
pub(crate) mod select;
pub(crate) mod validation;

pub use report::*;
pub use segment_mass::*;
pub use validation::*;

pub use articulate::{Spacing, space_joint};
pub use bone_mesh::BoneMesh;
pub use error::BuildError;
pub use fit::{FitGeometry, FitMethod, FitRecord, FitShape, fit_points};
pub use frame::{FrameRecord, frame_from_axes, frame_from_points, frame_offset, offset_frame};
pub use place_joint::place_joint;
pub use report::{
    BuildLog, BuildReport, FrameEntry, JointSource, MeshSummary, Reference, RomRecord,
};
pub use segment_mass::{
    HullScale, MassRecord, mass_from_hull, mass_from_mesh, subtract_cavity_meshes,
};
pub use select::{SelectionRule, centroid, select};
pub use validation::{MaxLoadComparison, Validation, compare_max_load, validate_against};
