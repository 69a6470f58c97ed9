//! Errors of building a model in rapier and replaying it.

use std::path::PathBuf;

use paleomech_engine::geometry::MeshIoError;
use paleomech_engine::kinematics::TreeError;
use paleomech_engine::paths::PathError;

/// Why a model could not be turned into a rapier multibody or replayed.
#[derive(Debug, thiserror::Error)]
pub enum RapierError {
    #[error("the model's joints do not form a tree: {0}")]
    Tree(#[from] TreeError),
    #[error("joint '{joint}' cannot be mapped onto a rapier multibody joint: {why}")]
    Unsupported { joint: String, why: String },
    #[error("the coordinate vector has {got} entries but the model has {expected} coordinates")]
    Coordinates { expected: usize, got: usize },
    #[error("rapier refused the multibody joint '{0}' (the body tree is not a tree)")]
    Insert(String),
    #[error("{0}")]
    Spec(String),
    /// A foot body's bone mesh cannot be read.
    #[error("foot body '{body}': cannot read mesh {}: {source}", path.display())]
    FootMesh {
        body: String,
        path: PathBuf,
        source: MeshIoError,
    },
    /// The model's muscle paths cannot be compiled.
    #[error(transparent)]
    Paths(#[from] PathError),
}
