//! Why a build step failed: one error type for the bone-to-model functions of this stage, with
//! the underlying error (mesh reader, fit, frame, mass integral, hull, kinematic tree) kept as
//! its source. Every message names the mesh, fit, joint or body concerned.

use std::path::PathBuf;

use thiserror::Error;

use crate::geometry::{AcsError, FitError, MeshError, MeshIoError};
use crate::kinematics::TreeError;
use crate::mass::{CompositeError, HullError, MassPropertiesError};

/// A failed build step (see the module docs).
#[derive(Debug, Error)]
pub enum BuildError {
    /// An input outside its domain or an inconsistent request: a non-finite or out-of-range
    /// number, an empty selection, a missing joint or body, a wrong option. The message names
    /// the value and what is allowed.
    #[error("{0}")]
    Invalid(String),
    /// A declared mesh file does not exist.
    #[error(
        "mesh \"{label}\" not found (looked for {}); give a path relative to the scene folder",
        path.display()
    )]
    MeshNotFound {
        /// The mesh's label in the scene.
        label: String,
        /// Where it was looked for.
        path: PathBuf,
    },
    /// A mesh file could not be read.
    #[error("mesh \"{label}\": {source}")]
    MeshRead {
        /// The mesh's label.
        label: String,
        /// The reader's error (names the file and where it failed).
        #[source]
        source: MeshIoError,
    },
    /// A mesh could not be welded (its indices or vertices are invalid).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A primitive fit did not converge or had too few or degenerate points.
    #[error("{shape} fit: {source}")]
    Fit {
        /// "sphere", "cylinder", "plane" or "ellipsoid".
        shape: &'static str,
        /// The fit's error.
        #[source]
        source: FitError,
    },
    /// An anatomical frame could not be built from the given axes or points.
    #[error(transparent)]
    Frame(#[from] AcsError),
    /// A closed-mesh mass integral failed (open, non-manifold or mis-oriented mesh, bad density).
    #[error(transparent)]
    MassProperties(#[from] MassPropertiesError),
    /// A mesh that must enclose a solid does not.
    #[error(
        "mesh \"{label}\" does not enclose a solid ({source}){defects}; close it, or use mass_from_hull"
    )]
    NotClosed {
        /// The mesh's label.
        label: String,
        /// Its defects, as "; "-separated text after a colon (empty when none were found).
        defects: String,
        /// Why the integral failed.
        #[source]
        source: Box<BuildError>,
    },
    /// A cavity mesh could not be integrated.
    #[error("cavity mesh \"{label}\": {source}")]
    Cavity {
        /// The cavity mesh's label.
        label: String,
        /// Why.
        #[source]
        source: Box<BuildError>,
    },
    /// Cavities could not be subtracted from a solid (a cavity larger than the solid, or a
    /// result no rigid body can have).
    #[error(transparent)]
    Composite(#[from] CompositeError),
    /// A convex hull or its mass estimate failed.
    #[error("hull of {meshes}: {source}")]
    Hull {
        /// The meshes' labels.
        meshes: String,
        /// The hull's error.
        #[source]
        source: HullError,
    },
    /// A model's kinematic tree is invalid.
    #[error("{model}: {source}")]
    Tree {
        /// The model's name.
        model: String,
        /// The tree's error.
        #[source]
        source: TreeError,
    },
}
