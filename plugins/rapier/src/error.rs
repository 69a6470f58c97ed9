//! Errors of building a model in rapier and replaying it.

use std::path::PathBuf;

use paleomech_engine::geometry::MeshIoError;
use paleomech_engine::kinematics::TreeError;
use paleomech_engine::paths::PathError;

/// Why a model could not be turned into a rapier multibody or replayed.
#[derive(Debug, thiserror::Error)]
pub enum RapierError {
    /// The model's joints do not form a tree rooted at ground.
    #[error("the model's joints do not form a tree: {0}")]
    Tree(#[from] TreeError),
    /// A joint's motion at the build pose has no rapier counterpart (see [`JointMapping`]), e.g.
    /// a one-coordinate screw above `max_screw_pitch` or a coordinate that does not move it.
    ///
    /// [`JointMapping`]: crate::JointMapping
    #[error("joint '{joint}' cannot be mapped onto a rapier multibody joint: {why}")]
    Unsupported {
        /// Name of the model joint.
        joint: String,
        /// Why it cannot be mapped.
        why: String,
    },
    /// The coordinate vector given does not match the model's coordinate count.
    #[error("the coordinate vector has {got} entries but the model has {expected} coordinates")]
    Coordinates {
        /// Number of model coordinates.
        expected: usize,
        /// Length of the vector given.
        got: usize,
    },
    /// Rapier would not insert the multibody joint of the named model joint.
    #[error("rapier refused the multibody joint '{0}' (the body tree is not a tree)")]
    Insert(String),
    /// A load, reserve, foot or playback specification is invalid (e.g. an unknown body or
    /// coordinate); the message says what.
    #[error("{0}")]
    Spec(String),
    /// A foot body's bone mesh cannot be read.
    #[error("foot body '{body}': cannot read mesh {}: {source}", path.display())]
    FootMesh {
        /// Name of the foot body.
        body: String,
        /// The mesh file.
        path: PathBuf,
        /// Why it could not be read.
        source: MeshIoError,
    },
    /// The model's muscle paths cannot be compiled.
    #[error(transparent)]
    Paths(#[from] PathError),
}
