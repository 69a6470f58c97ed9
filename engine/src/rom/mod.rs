//! Joint range of motion (step 3 of Bishop, Cuff & Hutchinson 2021, "Assessing joint
//! mobility"; docs/algorithms.md §D): manual per-coordinate limits (`manual`) and automated,
//! collision-based ROM maps after Manafzadeh & Padian 2018 (`grid`, `viability`, `map`):
//! every z–y′–x″ rotation of a grid is classified as osteologically viable when the bone meshes
//! do not interpenetrate and the joint stays articulated, optionally after optimising the joint
//! translation per pose (Demuth et al. 2025; `translation`).
//!
//! Angles: degrees in grids, maps and CSV output; radians in rotation matrices and coordinate
//! ranges. Lengths: the unit of the meshes (metres for OpenSim geometry).

pub(crate) mod auto;
pub(crate) mod collide;
pub(crate) mod grid;
pub(crate) mod joint_setup;
pub(crate) mod manual;
pub(crate) mod map;
pub(crate) mod translation;
pub(crate) mod viability;

#[cfg(test)]
mod auto_tests;
#[cfg(test)]
mod region_tests;
#[cfg(test)]
mod tests;

pub use collide::*;
pub use joint_setup::*;
pub use map::*;

pub use auto::{
    AutoArticulation, AutoOptions, DefaultApplied, NeutralContact, neutral_contact, prepare_default,
};
pub use grid::{AxisRange, GridPose, RomGrid};
pub use joint_setup::{
    ArticularOptions, JcsMapping, PreparedJoint, SuggestedRange, apply_ranges, neutral_contacts,
    no_viable_advice, prepare_joint, prepare_joint_default, prepare_joint_with, suggested_ranges,
};
pub use manual::{CoordinateLimit, RomViolation, check_limits, limits_from_model};
pub use map::{
    AxisExtremes, ConnectedRegion, CoordinateRanges, MapOptions, RomExtremes, RomMap, RomSummary,
    connected_region, map_rom,
};
pub use translation::{TranslationOptimum, TranslationSearch, search_translation};
pub use viability::{
    ArticularCriterion, ArticularSelection, ArticularSpec, JointBones, PoseOutcome, PoseVerdict,
    RomJoint,
};

use parry3d_f64::shape::TriMeshBuilderError;
use thiserror::Error;

use crate::geometry::acs::AcsError;
use crate::geometry::mesh::MeshError;

/// Errors of ROM grids, joint preparation and limit checks.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RomError {
    /// A grid axis is malformed.
    #[error("ROM grid axis '{axis}' [{min_deg}°, {max_deg}°] step {step_deg}°: {reason}")]
    BadGrid {
        /// Axis name.
        axis: &'static str,
        /// Lower bound (degrees).
        min_deg: f64,
        /// Upper bound (degrees).
        max_deg: f64,
        /// Step (degrees).
        step_deg: f64,
        /// What is wrong.
        reason: String,
    },
    /// A bone mesh cannot be used.
    #[error("{which} bone mesh: {reason}")]
    BadMesh {
        /// "proximal" or "distal".
        which: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A bone mesh is not a valid triangle mesh.
    #[error("{which} bone mesh: {source}")]
    InvalidMesh {
        /// "proximal", "distal" or "proximal articular surface".
        which: &'static str,
        /// What is wrong.
        #[source]
        source: MeshError,
    },
    /// parry cannot build its collision mesh from a bone mesh.
    #[error("{which} bone mesh: {source}")]
    CollisionMesh {
        /// "proximal", "distal" or "proximal articular surface".
        which: &'static str,
        /// What is wrong.
        #[source]
        source: TriMeshBuilderError,
    },
    /// A joint frame's rotation is not a rotation matrix.
    #[error("{which} joint frame: {source}")]
    FrameRotation {
        /// "proximal" or "distal".
        which: &'static str,
        /// What is wrong.
        #[source]
        source: AcsError,
    },
    /// A joint frame is not a proper frame.
    #[error("{which} joint frame: {reason}")]
    BadFrame {
        /// "proximal" or "distal".
        which: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The articulation criterion is malformed.
    #[error("articular criterion: {reason}")]
    BadArticular {
        /// What is wrong.
        reason: String,
    },
    /// The translation search settings are malformed or cannot be used.
    #[error("translation search: {reason}")]
    BadTranslation {
        /// What is wrong.
        reason: String,
    },
    /// No pose of the map is viable, so no range can be suggested.
    #[error(
        "none of the {poses} poses is viable; check that the bones do not already intersect in the neutral pose and the articulation bounds"
    )]
    NoViablePose {
        /// Number of poses swept.
        poses: usize,
    },
    /// The default articulation does not apply: the bones touch too far from the joint centre
    /// (see `auto`).
    #[error(
        "the bones touch at the neutral pose ({contact_pairs} triangle pairs, {nearest:.4}-{farthest:.4} m from the joint centre), over more than half of the child bone (which reaches {extent:.4} m from the centre), so they overlap as wholes rather than at cartilage-free articular surfaces and the default articulation does not apply: check the joint frames and the meshes' placement, or set ignore_within, articular and translations explicitly"
    )]
    NoDefault {
        /// Triangle pairs touching at neutral.
        contact_pairs: usize,
        /// Distance of the nearest contact vertex from the joint centre (mesh unit).
        nearest: f64,
        /// Distance of the farthest contact vertex from the joint centre (mesh unit).
        farthest: f64,
        /// The child bone's farthest vertex from the joint centre (mesh unit).
        extent: f64,
    },
    /// Manual limits or values are malformed.
    #[error("manual ROM: {reason}")]
    ManualLimits {
        /// What is wrong.
        reason: String,
    },
}
