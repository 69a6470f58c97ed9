//! Components and resources. Model components (what the user specified) are never written by a
//! tick; derived components (poses, path points, moment arms, activations) are.

use bevy_ecs::prelude::*;
use glam::DAffine3;

use crate::kinematics::forward::KinematicTree;
use crate::kinematics::spatial_transform::AffineDerivative;
use crate::model;

/// Marks the ground entity.
#[derive(Component, Debug, Clone, Copy)]
pub struct Ground;

/// A body entity's model data.
#[derive(Component, Debug, Clone)]
pub struct Body(pub model::Body);

/// Index of a body in the kinematic tree (0 = ground).
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyIndex(pub usize);

/// A joint entity's model data, with the entities it connects.
#[derive(Component, Debug, Clone)]
pub struct Joint {
    /// The joint as the model declares it.
    pub model: model::Joint,
    /// The parent body entity (the ground entity for a root joint).
    pub parent: Entity,
    /// The child body entity.
    pub child: Entity,
    /// The coordinate entities this joint owns, in the joint's order.
    pub coordinates: Vec<Entity>,
}

/// A coordinate entity's model data.
#[derive(Component, Debug, Clone)]
pub struct Coordinate(pub model::Coordinate);

/// Index of a coordinate in the model's coordinate vector.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct CoordinateIndex(pub usize);

/// The current value of a coordinate (state, not model): rad or m.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct CoordinateValue(pub f64);

/// Derived: the body's pose in ground (body frame → ground).
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct GlobalPose(pub DAffine3);

/// The body tree of the spawned model (static).
#[derive(Resource, Debug, Clone)]
pub struct Kinematics {
    /// The ordered joints and couplers forward kinematics runs over.
    pub tree: KinematicTree,
    /// Body entities by tree index (0 = ground).
    pub bodies: Vec<Entity>,
    /// Coordinate entities by model index.
    pub coordinates: Vec<Entity>,
}

/// Derived each tick by the kinematics stage: coordinate values, body poses and pose partials.
#[derive(Resource, Debug, Clone, Default)]
pub struct KinematicState {
    /// Coordinate values (rad or m), model order.
    pub q: Vec<f64>,
    /// Global pose of every body, tree index order.
    pub poses: Vec<DAffine3>,
    /// `partials[body][k]` = ∂(pose of body)/∂q_k.
    pub partials: Vec<Vec<AffineDerivative>>,
}

/// The model the world was spawned from (kept for inspection and export).
#[derive(Resource, Debug, Clone)]
pub struct ModelResource(pub model::Model);

/// Number of ticks run so far.
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct Tick(pub u64);

/// A muscle entity's model data.
#[derive(Component, Debug, Clone)]
pub struct MuscleSpec(pub model::Muscle);

/// Index of a muscle in the model's muscle list.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct MuscleIndex(pub usize);

/// A wrap-surface entity's model data.
#[derive(Component, Debug, Clone)]
pub struct WrapSurfaceSpec(pub model::WrapSurface);

/// Derived each tick: the muscle's current path in ground.
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct MusclePathGeometry {
    /// Path points in order, including wrap tangent points (ground frame, m).
    pub points: Vec<glam::DVec3>,
    /// Polylines of the wrap arcs (ground frame, m), one per path wrap (empty when unwrapped).
    pub arcs: Vec<Vec<glam::DVec3>>,
    /// MTU length, m.
    pub length: f64,
    /// Lengthening speed dL/dt = −Σ r_k q̇_k, m/s.
    pub lengthening_speed: f64,
}

/// Derived each tick: moment arms of the muscle about every model coordinate (m; zero for locked
/// coordinates). `virtual_work` is what OpenSim's `computeMomentArm` reports; `geometric` is
/// −∂L/∂q by central differences (empty when the cross-check is off).
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct MomentArms {
    /// Virtual-work moment arm about each coordinate (m, or dimensionless for a translational
    /// coordinate), model order.
    pub virtual_work: Vec<f64>,
    /// −∂L/∂q by central differences, model order; empty when the cross-check is off.
    pub geometric: Vec<f64>,
    /// Coordinates (model indices) where the two differ by more than the tolerance.
    pub disagreements: Vec<usize>,
}

/// The muscle's activation (0–1), written by static optimisation.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq)]
pub struct Activation(pub f64);

/// A coordinate's speed (rad/s or m/s), state.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq)]
pub struct CoordinateSpeed(pub f64);

/// Compiled, read-only muscle-path data (MuJoCo's `mjModel` side): the path model built once
/// from the [`model::Model`] when it is spawned. Systems only read it.
#[derive(Resource, Debug, Clone)]
pub struct CompiledPaths {
    /// The compiled paths of every muscle (attachment frames, wraps, the kinematic tree).
    pub model: crate::paths::path::PathModel,
    /// Muscle entities by model index.
    pub muscles: Vec<Entity>,
}

/// Per-tick muscle-path state (MuJoCo's `mjData` side): each muscle's last wrap solution, the
/// warm start of OpenSim-mode wrapping on the next tick. Reset it to start a new sequence of
/// poses (e.g. a new posture of a study) as if from a fresh model.
#[derive(Resource, Debug, Clone)]
pub struct PathHistory(pub crate::paths::path::WrapHistory);

impl PathHistory {
    /// A history with no previous wrap solution for any muscle of `paths`.
    pub fn fresh(paths: &CompiledPaths) -> PathHistory {
        PathHistory(crate::paths::path::WrapHistory::new(&paths.model))
    }
}

/// A full coordinate vector (rad or m, model order) to use verbatim in the next tick's
/// kinematics, bypassing the per-coordinate lock and clamp rules: the output of a posture solver
/// (a study posture with its balancing coordinate), which has already applied its own rules.
#[derive(Resource, Debug, Clone, PartialEq)]
pub struct PrescribedCoordinates(pub Vec<f64>);

/// Settings of the moment-arm stage.
#[derive(Resource, Debug, Clone, Copy)]
pub struct MomentArmSettings {
    /// Also compute −∂L/∂q by central differences and compare.
    pub geometric_cross_check: bool,
    /// Central-difference step (rad or m).
    pub step: f64,
    /// Disagreement threshold between virtual-work and geometric moment arms (m).
    pub tolerance: f64,
}

impl Default for MomentArmSettings {
    fn default() -> Self {
        MomentArmSettings {
            geometric_cross_check: true,
            step: 1e-6,
            tolerance: 1e-6,
        }
    }
}

/// A prescribed ground reaction force (ground frame): point of application (m) and force (N).
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct GroundReactionForce {
    /// Point of application in ground, m.
    pub point: glam::DVec3,
    /// Force the ground applies to the contact body, in ground, N (vertical: λ × body weight).
    pub force: glam::DVec3,
}
