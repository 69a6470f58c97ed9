//! The model as the user specified it (MuJoCo's "model" half): bodies, joints, coordinates, with
//! the place in the scene script that declared each element. Scenes and importers build a
//! [`Model`]; [`validate`] checks it; the ECS spawns it. Nothing here changes during a tick.
//!
//! Units: SI (kg, m, kg·m², radians) everywhere inside the model.

pub(crate) mod muscle;
pub(crate) mod validate;
pub(crate) mod wrap_shape;

pub use validate::*;

use glam::{DAffine3, DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::kinematics::joint::JointType;
use crate::kinematics::rotation::body_fixed_xyz;
use crate::kinematics::spatial_transform::SpatialTransform;

pub use muscle::{
    CoordinateActuator, Coupler, MovingComponent, Muscle, PathPoint, PathPointKind, PathWrap,
    Provenance, WrapSurface,
};
pub use validate::{ModelIssue, validate};
pub use wrap_shape::{
    Axis, EllipsoidMethod, WrapCylinder, WrapEllipsoid, WrapMode, WrapShape, WrapSide, WrapSphere,
    WrapTorus,
};

/// Where in a scene script an element was declared (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourcePos {
    pub line: usize,
    pub column: usize,
}

/// Units a mesh file is stored in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MeshUnits {
    Millimetre,
    Centimetre,
    Metre,
}

impl MeshUnits {
    /// Parses "mm", "cm" or "m".
    pub fn parse(s: &str) -> Option<MeshUnits> {
        match s.trim() {
            "mm" => Some(MeshUnits::Millimetre),
            "cm" => Some(MeshUnits::Centimetre),
            "m" => Some(MeshUnits::Metre),
            _ => None,
        }
    }

    /// Factor that converts a length in these units to metres.
    pub fn to_metres(self) -> f64 {
        match self {
            MeshUnits::Millimetre => 1e-3,
            MeshUnits::Centimetre => 1e-2,
            MeshUnits::Metre => 1.0,
        }
    }
}

/// A mesh attached to a body: a file (absolute path once resolved), its units and its pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshRef {
    /// Path as written by the user (relative to the scene folder).
    pub declared: String,
    /// Resolved path on disk.
    pub path: std::path::PathBuf,
    pub units: MeshUnits,
    /// Pose of the mesh frame in the body frame (mesh frame → body frame): a body-frame point is
    /// `offset.to_affine()` applied to the mesh vertex after scaling it to metres. Identity for
    /// meshes stored in body coordinates (scene meshes; OpenSim meshes attached to the body).
    #[serde(default)]
    pub offset: Offset,
}

/// A rigid segment (bone plus soft tissue) with its inertial properties in its own frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Body {
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: DVec3,
    /// Inertia tensor about the COM in the body frame, kg·m² (matrix elements: Ixy = −∫xy dm).
    pub inertia: DMat3,
    pub meshes: Vec<MeshRef>,
    pub declared_at: Option<SourcePos>,
}

/// A frame fixed on a body: translation (m) and body-fixed X-Y-Z orientation (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Offset {
    pub translation: DVec3,
    pub orientation_xyz: DVec3,
}

impl Offset {
    /// The frame as an affine transform from the frame to its body.
    pub fn to_affine(&self) -> DAffine3 {
        DAffine3 {
            matrix3: body_fixed_xyz(self.orientation_xyz),
            translation: self.translation,
        }
    }
}

/// Whether a coordinate is an angle (rad) or a length (m).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CoordinateKind {
    Rotational,
    Translational,
}

/// A generalised coordinate owned by a joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coordinate {
    pub name: String,
    pub kind: CoordinateKind,
    /// Default value (rad or m).
    pub default: f64,
    /// Allowed range [min, max] (rad or m).
    pub range: [f64; 2],
    /// A locked coordinate stays at its default and drops out of analyses.
    pub locked: bool,
    /// A clamped coordinate is kept inside its range.
    pub clamped: bool,
    pub declared_at: Option<SourcePos>,
}

/// A joint between a parent and a child body. Its transform's coordinate indices are *local*:
/// index i means `coordinates[i]` of this joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub name: String,
    pub joint_type: JointType,
    pub parent: String,
    pub child: String,
    pub parent_offset: Offset,
    pub child_offset: Offset,
    /// Names of the coordinates this joint owns (entries of [`Model::coordinates`]).
    pub coordinates: Vec<String>,
    pub transform: SpatialTransform,
    pub declared_at: Option<SourcePos>,
}

/// A complete model: ground is implicit (named "ground") and is every root joint's parent.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Model {
    pub name: String,
    pub bodies: Vec<Body>,
    pub joints: Vec<Joint>,
    pub coordinates: Vec<Coordinate>,
    #[serde(default)]
    pub couplers: Vec<Coupler>,
    #[serde(default)]
    pub wrap_surfaces: Vec<WrapSurface>,
    #[serde(default)]
    pub muscles: Vec<Muscle>,
    #[serde(default)]
    pub actuators: Vec<CoordinateActuator>,
    /// How wrapped paths are computed: OpenSim-compatible (imported models) or exact geodesics.
    #[serde(default)]
    pub wrap_mode: WrapMode,
}

/// Name of the implicit ground body.
pub const GROUND: &str = "ground";

impl Model {
    /// Index of a body by name (0 = ground, bodies are 1..=n).
    pub fn body_index(&self, name: &str) -> Option<usize> {
        if name == GROUND {
            return Some(0);
        }
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .map(|i| i + 1)
    }

    /// Index of a coordinate by name.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// Default coordinate values (rad or m), in model order.
    pub fn default_coordinates(&self) -> Vec<f64> {
        self.coordinates.iter().map(|c| c.default).collect()
    }

    /// Total mass of all bodies, kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}
