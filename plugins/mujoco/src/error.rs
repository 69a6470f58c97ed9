//! Errors of the MJCF export: what could not be carried, or a mesh that could not be read.

/// Why a model could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum MjcfError {
    /// The model has an element MuJoCo cannot represent, even approximately (the message names
    /// the element and what to change).
    #[error("cannot export to MJCF: {0}")]
    Unrepresentable(String),
    /// The model's muscle paths could not be compiled (message from the engine).
    #[error("cannot export to MJCF: {0}")]
    Paths(#[from] paleomech_engine::paths::PathError),
    /// A mesh file could not be read.
    #[error("cannot export mesh {path} of body '{body}': {message}")]
    Mesh {
        /// Body the mesh is attached to.
        body: String,
        /// The mesh file.
        path: String,
        /// What went wrong.
        message: String,
    },
}
