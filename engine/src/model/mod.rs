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
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based.
    pub column: usize,
}

/// Units a mesh file is stored in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MeshUnits {
    /// mm (factor 1e-3 to metres).
    Millimetre,
    /// cm (factor 1e-2 to metres).
    Centimetre,
    /// m.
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
    /// Units the file's vertex coordinates are stored in; scaled to metres on loading.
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
    /// Unique body name (joints, path points and wrap surfaces refer to it).
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: DVec3,
    /// Inertia tensor about the COM in the body frame, kg·m² (matrix elements: Ixy = −∫xy dm).
    pub inertia: DMat3,
    /// Bone (or other) meshes attached to the body.
    pub meshes: Vec<MeshRef>,
    /// Where the scene script declared the body; `None` for imported or generated bodies.
    pub declared_at: Option<SourcePos>,
}

/// A frame fixed on a body: translation (m) and body-fixed X-Y-Z orientation (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Offset {
    /// Origin of the frame in the body frame, m.
    pub translation: DVec3,
    /// Body-fixed X-Y-Z rotation angles of the frame relative to the body, rad.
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
    /// An angle, rad.
    Rotational,
    /// A length, m.
    Translational,
}

/// A generalised coordinate owned by a joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coordinate {
    /// Unique coordinate name (joints, couplers and muscles' moving points refer to it).
    pub name: String,
    /// Angle or length.
    pub kind: CoordinateKind,
    /// Default value (rad or m).
    pub default: f64,
    /// Allowed range [min, max] (rad or m).
    pub range: [f64; 2],
    /// A locked coordinate stays at its default and drops out of analyses.
    pub locked: bool,
    /// A clamped coordinate is kept inside its range.
    pub clamped: bool,
    /// Where the scene script declared the coordinate; `None` for imported coordinates.
    pub declared_at: Option<SourcePos>,
}

/// A joint between a parent and a child body. Its transform's coordinate indices are *local*:
/// index i means `coordinates[i]` of this joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Unique joint name.
    pub name: String,
    /// Kind of joint (pin, ball, custom, …), as declared.
    pub joint_type: JointType,
    /// Name of the parent body ([`GROUND`] for a root joint).
    pub parent: String,
    /// Name of the child body the joint places.
    pub child: String,
    /// Pose of the joint frame F in the parent body frame.
    pub parent_offset: Offset,
    /// Pose of the joint frame M in the child body frame.
    pub child_offset: Offset,
    /// Names of the coordinates this joint owns (entries of [`Model::coordinates`]).
    pub coordinates: Vec<String>,
    /// Pose of M in F as a function of the joint's coordinates (local indices).
    pub transform: SpatialTransform,
    /// Where the scene script declared the joint; `None` for imported joints.
    pub declared_at: Option<SourcePos>,
}

/// A complete model: ground is implicit (named "ground") and is every root joint's parent.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Model {
    /// Model name (the scene's or the `.osim` model's).
    pub name: String,
    /// Bodies, ground excluded; body index i + 1 is `bodies[i]` (see [`Model::body_index`]).
    pub bodies: Vec<Body>,
    /// Joints, each placing one child body on its parent.
    pub joints: Vec<Joint>,
    /// Every joint's coordinates, in model order (the order of coordinate vectors `q`).
    pub coordinates: Vec<Coordinate>,
    /// Coordinate couplers: dependent coordinates that are functions of independent ones.
    #[serde(default)]
    pub couplers: Vec<Coupler>,
    /// Wrap surfaces fixed on bodies, referred to by name from [`Muscle::wraps`].
    #[serde(default)]
    pub wrap_surfaces: Vec<WrapSurface>,
    /// Muscle–tendon units.
    #[serde(default)]
    pub muscles: Vec<Muscle>,
    /// Torque or force actuators on single coordinates (OpenSim `CoordinateActuator`).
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
