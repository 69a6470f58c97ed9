//! How a model joint maps onto rapier multibody joints: the mapping kinds, the frozen screw axis
//! of a one-coordinate joint that rotates and translates, and the two-revolute chain of a
//! two-rotation joint (see the crate docs).

use glam::DVec3;
use paleomech_engine::kinematics::KinematicTree;
use paleomech_engine::model::Body;
use rapier3d_f64::dynamics::{
    GenericJointBuilder, JointAxesMask, JointAxis, MultibodyJointHandle, RigidBodyHandle,
};
use rapier3d_f64::math::Pose;
use rapier3d_f64::parry::mass_properties::MassProperties;

use crate::build::{BuildOptions, mass_properties};
use crate::jacobian::body_twist;

/// The rapier joint a model joint became.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointMapping {
    /// No coordinates: a fixed joint.
    Fixed,
    /// One coordinate that only rotates the joint frame: a revolute about its axis.
    Revolute,
    /// One coordinate that only translates the joint frame: a prismatic joint along it.
    Prismatic,
    /// Three coordinates that only rotate the joint frame: a spherical joint.
    Spherical,
    /// Two revolute joints in series through a light intermediate body (two rotational
    /// coordinates; see the crate docs).
    RevoluteChain,
    /// One coordinate that both rotates and translates the joint frame (an OpenSim CustomJoint
    /// whose rotations and translations are functions of one coordinate, e.g. Rajagopal's walker
    /// knee): a revolute about the joint's *instantaneous screw axis at the build pose*, frozen
    /// there. Exact to first order at the build pose (the Jacobian, hence initial accelerations
    /// from rest); only approximate once the joint moves (see the crate docs, "General
    /// one-coordinate twists").
    FrozenScrewAxisRevolute,
    /// Six coordinates: a free joint.
    Free,
}

/// The instantaneous screw of a one-coordinate joint at the build pose, in the child's joint
/// frame M (see [`JointMapping::FrozenScrewAxisRevolute`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewAxis {
    /// Unit direction of the screw axis (M frame).
    pub direction: DVec3,
    /// Point of the axis nearest M's origin, from M's origin (M frame, m): ω×v/|ω|².
    pub offset: DVec3,
    /// Pitch ω·v/|ω|², m/rad: translation along the axis per radian of rotation, left out of
    /// the rapier joint.
    pub pitch: f64,
    /// |ω| per unit coordinate rate (rad per rad, or rad per m for a translational coordinate).
    pub rate: f64,
}

/// One model joint as built in rapier.
#[derive(Debug, Clone)]
pub struct MappedJoint {
    /// Model joint name.
    pub name: String,
    /// Which rapier joint (or chain of joints) stands for it.
    pub mapping: JointMapping,
    /// Tree index of the child body.
    pub child: usize,
    /// Tree index of the parent body.
    pub parent: usize,
    /// For one-coordinate joints, and the outer revolute of a [`JointMapping::RevoluteChain`]:
    /// the model coordinate and the scale s (rapier value = s·(q − q₀)).
    pub dof: Option<(usize, f64)>,
    /// The rapier joint (for a chain: the outer revolute, parent → intermediate body).
    pub handle: MultibodyJointHandle,
    /// For a [`JointMapping::RevoluteChain`]: the inner revolute's model coordinate, scale s and
    /// rapier joint (intermediate body → child).
    pub inner: Option<(usize, f64, MultibodyJointHandle)>,
    /// For a [`JointMapping::RevoluteChain`]: the light intermediate body.
    pub intermediate: Option<RigidBodyHandle>,
    /// For a [`JointMapping::FrozenScrewAxisRevolute`]: the screw it was built about.
    pub screw: Option<ScrewAxis>,
}

/// The instantaneous screw of the twist (angular velocity `w` ≠ 0, velocity `v` of the frame
/// origin, both per unit coordinate rate, in one frame): direction ω/|ω|, the axis point nearest
/// the origin ω×v/|ω|² (velocity there hω, along the axis), pitch h = ω·v/|ω|² (m/rad).
pub(crate) fn screw_axis(w: DVec3, v: DVec3) -> ScrewAxis {
    let rate = w.length();
    ScrewAxis {
        direction: w / rate,
        offset: w.cross(v) / (rate * rate),
        pitch: w.dot(v) / (rate * rate),
        rate,
    }
}

/// Mass properties of the intermediate body of a two-rotation joint whose child is `child`: COM
/// at the body origin (the joint centre), mass = fraction × the child's mass, isotropic inertia =
/// fraction × the child's mean principal inertia about its COM (kg, kg·m²), floored at
/// `min_mass` and `min_inertia`.
pub(crate) fn intermediate_mass_properties(child: &Body, o: &BuildOptions) -> MassProperties {
    let c = mass_properties(child, o);
    let f = if o.intermediate_mass_fraction.is_finite() {
        o.intermediate_mass_fraction.max(0.0)
    } else {
        0.0
    };
    let mass = (f * c.mass()).max(o.min_mass);
    let inertia = (f * c.principal_inertia().element_sum() / 3.0).max(o.min_inertia);
    MassProperties::new(DVec3::ZERO, mass, DVec3::splat(inertia))
}

/// A revolute multibody joint about the local x axes of `frame1` (on the parent) and `frame2`
/// (on the child), with rapier limits `limits` (rad) when given.
pub(crate) fn revolute(
    frame1: Pose,
    frame2: Pose,
    limits: Option<[f64; 2]>,
) -> rapier3d_f64::dynamics::GenericJoint {
    let mut b = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(frame1)
        .local_frame2(frame2);
    if let Some(l) = limits {
        b = b.limits(JointAxis::AngX, l);
    }
    b.build()
}

/// Whether coordinate `a` (rather than `b`) is the outer rotation of the two-rotation joint
/// between tree bodies `parent` and `child` at coordinates `q` (rad): the outer rotation's axis
/// stays fixed in the parent frame while the inner coordinate moves. Compares how far each
/// axis, expressed in the parent, turns when the other coordinate moves by 10⁻⁴ rad; ties (axes
/// that commute) keep the model order (`a` first).
pub(crate) fn outer_is_first(
    tree: &KinematicTree,
    q: &[f64],
    parent: usize,
    child: usize,
    a: usize,
    b: usize,
) -> bool {
    let axis_in_parent = |q: &[f64], k: usize| {
        let poses = tree.poses(q);
        let partials = tree.pose_partials(q, &poses);
        poses[parent].matrix3.transpose() * body_twist(&poses, &partials, child, k).0
    };
    let turn = |axis: usize, moved: usize| {
        let mut qp = q.to_vec();
        qp[moved] += 1e-4;
        (axis_in_parent(&qp, axis) - axis_in_parent(q, axis)).length()
    };
    turn(a, b) <= turn(b, a)
}
