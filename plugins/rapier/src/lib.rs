//! Forward dynamics with rapier3d-f64: an independent physics check of Paleomech's inverse
//! (static-optimisation) results.
//!
//! # What is built
//! [`RapierModel::new`] turns a [`Model`] at coordinates `q` into one rapier *multibody* (reduced
//! coordinates, [`MultibodyJointSet`]) rooted at a fixed ground body. Every model body becomes a
//! dynamic rigid body with the body's mass, centre of mass and inertia about the COM (no
//! colliders), placed at the engine's pose for `q` ([`KinematicTree::poses`]). Every model joint
//! becomes a multibody joint whose frames are the joint frames *at `q`*: frame 1 on the parent is
//! the child's joint frame M at the current pose (= F·X_FM(q)), frame 2 on the child is M
//! (`child_offset`), so rapier's joint coordinates start at zero in the engine's posture. The
//! motion each joint allows is read from the engine's own kinematics (the twists ∂X/∂q_k of the
//! joint's unlocked coordinates at `q`), which gives:
//!
//! | unlocked coordinates                          | rapier joint                           |
//! |-----------------------------------------------|----------------------------------------|
//! | none (Weld, or every coordinate locked)       | fixed                                  |
//! | one pure rotation (Pin, or one left of a Ball)| revolute about that axis               |
//! | one pure translation (Slider)                 | prismatic along that axis              |
//! | one that rotates *and* translates (CustomJoint with spline rotations/translations of one coordinate, e.g. a walker knee), pitch ≤ [`BuildOptions::max_screw_pitch`] | revolute about the instantaneous screw axis at `q`, frozen there ([`JointMapping::FrozenScrewAxisRevolute`]) |
//! | two pure rotations (Universal, a Jcs/Ball/CustomJoint with one left locked) | two revolutes in series through a light intermediate body |
//! | three pure rotations (Ball, Jcs)              | spherical                              |
//! | six (Free)                                    | free 6-DoF joint to the parent         |
//!
//! Rapier coordinate = s·(q − q₀) for a one-coordinate joint (s = |axis|, 1 for named joints),
//! so the coordinate range becomes the rapier limit [s(lo − q₀), s(hi − q₀)]. Rapier's default
//! joint damping (0.1 on angular DoFs) is removed.
//!
//! # Coordinate couplers
//! Rapier multibodies have no coupling constraints, so a coupler-dependent coordinate is frozen
//! like a locked one (a joint driven only by dependent coordinates, such as Rajagopal's
//! patellofemoral joint with `knee_angle_r_beta = f(knee_angle_r)`, is welded). What the loads
//! on such a coupled body do through the dependent coordinate, Q_dep (for the patella: the
//! quadriceps that wrap over it), reaches the independent coordinate as f'(q)·Q_dep, applied by
//! [`HeldActuation::loads`] as a wrench on the independent coordinate's joint, so rapier's
//! generalised forces at `q` equal the engine's total-derivative ones that static optimisation
//! balances. Left out: the coupled body's motion relative to its welded parent, i.e. its
//! inertia in that relative motion (the patella: 0.086 kg) — it changes the mass matrix, hence
//! the accelerations of a solution that is not an equilibrium, not those of one that is; and
//! during a replay the engine's paths keep the coupler while rapier's body does not move with
//! it. [`generalised_forces`] and [`RapierModel::coordinate_rates`] use the engine's Jacobian
//! with the dependent coordinates frozen likewise (identical to the engine's without couplers).
//!
//! # General one-coordinate twists: the frozen screw axis
//! An OpenSim CustomJoint can drive rotations *and* translations with functions of one
//! coordinate (Rajagopal's walker knee: flexion about x, spline ab/adduction and rotation, spline
//! translations of the tibia). At `q` the child's joint frame M then moves with a general twist
//! (ω, v) per unit rate (v: velocity of M's origin, both in M). Every twist is a screw: a
//! rotation about the axis through M's origin + ω×v/|ω|² along ω/|ω|, plus a translation of
//! pitch h = ω·v/|ω|² (m/rad) along that axis. Rapier has no helical multibody joint, so when
//! |h| ≤ [`BuildOptions::max_screw_pitch`] (default 10⁻³ m/rad: at most 1 mm of axial travel
//! per radian) the joint is built as a revolute about this *instantaneous screw axis at `q`*
//! ([`JointMapping::FrozenScrewAxisRevolute`], rapier angle = |ω|·(q − q₀)); a larger pitch is
//! refused with an error naming the joint, its coordinate and the pitch.
//!
//! What is exact and what is not:
//! - At `q`, the child's angular velocity and the velocity of every point of its subtree are
//!   the engine's up to the axial term h·ω (exactly the engine's when h = 0, e.g. any planar
//!   rolling knee). The work that the left-out axial travel would do, h·ω·(net force on the
//!   child's subtree, gravity included), is put back by [`RapierModel::set_loads`] as a couple
//!   about the axis on child and parent (it does work on that coordinate only), so rapier's
//!   generalised forces at `q` are the engine's: a correct static solution stays an equilibrium
//!   (initial accelerations from rest ≈ 0). The mass matrix lacks the axial terms: m·h² on the
//!   diagonal and O(m·h·v) couplings with the other coordinates, a relative error of order h/ℓ
//!   (ℓ: distance of the subtree's mass from the axis) on the accelerations of a solution that
//!   is *not* an equilibrium (3.9·10⁻⁴ for a 0.5 mm/rad pitch in `tests/screw_axis.rs`).
//! - Away from `q` the motion is approximate: the axis stays where it was at `q` in the parent
//!   and child frames, while the engine's screw axis moves with the coordinate (a rolling
//!   contact, the spline rotations), and the axial travel is absent. The error grows with the
//!   square of the coordinate change (for the rolling knee of `tests/screw_axis.rs`, 8 µm at the
//!   shank's origin after 0.03 rad). The 50 ms drift of a replay (whose coordinates are read back
//!   by least squares on the engine's Jacobian at the current engine coordinates) is therefore
//!   an estimate, good while the drift is small; the initial accelerations are not affected.
//!
//! # Two rotational coordinates
//! Rapier 0.36 multibody joints with exactly two free angular axes hit `todo!()`, and a
//! spherical joint would add an unactuated third rotation. A joint with exactly two unlocked
//! pure-rotation coordinates is therefore built as two revolute joints in series
//! ([`JointMapping::RevoluteChain`]): parent → *outer* revolute → intermediate body → *inner*
//! revolute → child. The outer coordinate is the one whose axis stays fixed in the parent while
//! the other coordinate moves (for OpenSim's R = R(a₁,q₁)·R(a₂,q₂)·…, the earlier one); with
//! that order the chain reproduces the engine's finite rotation R(u, s₁Δq₁)·R(v, s₂Δq₂) about the
//! joint axes u, v at `q`, not only its tangent. The intermediate body sits at the child's joint
//! frame M (both axes pass through its origin) with its COM there, a mass of
//! [`BuildOptions::intermediate_mass_fraction`] (default 10⁻⁶) × the child's mass and an isotropic
//! inertia of the same fraction × the child's mean principal inertia about its COM (floored at
//! `min_mass`, `min_inertia`). It is not model mass, so it feels no gravity (gravity scale 0:
//! a correct static solution stays an equilibrium, since nothing in the inverse problem has to
//! hold it up). A point mass on both axes adds nothing to the inertia of either rotation about
//! the joint centre; it only adds m·a of the joint centre to the parent and its own small
//! inertia to the joint's mass matrix, both ~10⁻⁶ relative (the universal-pendulum tests in
//! `tests/two_rotations.rs` bound the effect on periods and initial accelerations).
//!
//! # Contact and playback
//! [`RapierModel::add_contacts`] adds a level ground half-space and foot colliders, with the
//! contact force per foot read back by [`foot_contact_forces`] ([`contact`]); [`fn@playback`]
//! plays a motion with prescribed kinematics and spring-tied dynamic feet (module
//! [`mod@crate::playback`]).
//!
//! # Loads
//! [`AppliedLoads`] are ground-frame point forces and torques on bodies plus gravity. Muscles
//! ([`muscle_point_forces`]) pull with F = a·Fmax as equal and opposite point forces at
//! consecutive current path points that lie on different bodies: this includes the wrap contact
//! force, because the tangent points of a wrap carry the wrap's body, so the cable's net force on
//! that body is exactly represented. Reserve generalised forces become equal and opposite wrenches
//! on the joint's child and parent ([`coordinate_wrench`]) that do work on their coordinate only.
//!
//! # Accelerations
//! From rest, one rapier step of `dt` gives velocities a·dt; [`RapierModel::coordinate_rates`]
//! maps rapier body velocities back to the engine's coordinates by least squares on the engine's
//! kinematic Jacobian, so accelerations are reported per model coordinate (rad/s² or m/s²).

use glam::{DAffine3, DMat3, DQuat, DVec3};
use paleomech_engine::kinematics::forward::KinematicTree;
use paleomech_engine::loads::gravity_generalised;
use paleomech_engine::model::validate::build_tree;
use paleomech_engine::model::{Body, CoordinateKind, Model};
use paleomech_engine::optimize::StaticProblem;
use paleomech_engine::optimize::static_opt::StaticSolution;
use paleomech_engine::optimize::study::StudySpec;
use paleomech_engine::paths::path::{MusclePathResult, PathModel, WrapHistory};
use rapier3d_f64::dynamics::{
    GenericJointBuilder, JointAxesMask, JointAxis, MultibodyJointHandle, RigidBodyBuilder,
    RigidBodyHandle,
};
use rapier3d_f64::math::Pose;
use rapier3d_f64::na::{DMatrix, DVector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::pipeline::PhysicsWorld;

#[cfg(doc)]
use rapier3d_f64::dynamics::MultibodyJointSet;

pub mod contact;
pub mod playback;
pub mod plugin;

pub use contact::{ContactColliders, FootContact, FootShape, FootSpec, foot_contact_forces};
pub use playback::{Playback, PlaybackFrame, PlaybackOptions, playback};
pub use plugin::{ForwardDynamics, ForwardDynamicsPlugin};

/// Why a model could not be turned into a rapier multibody or replayed.
#[derive(Debug, thiserror::Error)]
pub enum RapierError {
    #[error("the model's joints do not form a tree: {0}")]
    Tree(String),
    #[error("joint '{joint}' cannot be mapped onto a rapier multibody joint: {why}")]
    Unsupported { joint: String, why: String },
    #[error("the coordinate vector has {got} entries but the model has {expected} coordinates")]
    Coordinates { expected: usize, got: usize },
    #[error("rapier refused the multibody joint '{0}' (the body tree is not a tree)")]
    Insert(String),
    #[error("{0}")]
    Spec(String),
}

/// The rapier joint a model joint became.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointMapping {
    Fixed,
    Revolute,
    Prismatic,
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

/// Options of [`RapierModel::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildOptions {
    /// Time step, s.
    pub dt: f64,
    /// Turn coordinate ranges of one-coordinate joints into rapier joint limits.
    pub limits: bool,
    /// Smallest principal inertia about the COM, kg·m² (rapier inverts the inertia; bodies with a
    /// zero or degenerate inertia get this added isotropically).
    pub min_inertia: f64,
    /// Smallest body mass, kg (massless bodies get this).
    pub min_mass: f64,
    /// Mass and inertia of the intermediate body of a two-rotation joint
    /// ([`JointMapping::RevoluteChain`]) as a fraction of the child's mass and mean principal
    /// inertia (dimensionless, default 10⁻⁶; floored at `min_mass` and `min_inertia`).
    pub intermediate_mass_fraction: f64,
    /// Largest |pitch| (m/rad) of a one-coordinate joint whose twist both rotates and
    /// translates that is still built as a [`JointMapping::FrozenScrewAxisRevolute`] (default
    /// 10⁻³ m/rad: at most 1 mm of travel along the axis per radian is left out); a larger pitch
    /// is refused.
    pub max_screw_pitch: f64,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            dt: 1e-3,
            limits: true,
            min_inertia: 1e-9,
            min_mass: 1e-6,
            intermediate_mass_fraction: 1e-6,
            max_screw_pitch: 1e-3,
        }
    }
}

/// Loads in the ground frame (SI): gravity on every body, point forces and free torques.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AppliedLoads {
    /// Gravitational acceleration, m/s².
    pub gravity: DVec3,
    /// (tree body index, application point in ground, force in ground). Body 0 (ground) is ignored.
    pub point_forces: Vec<(usize, DVec3, DVec3)>,
    /// (tree body index, torque in ground). Body 0 (ground) is ignored.
    pub torques: Vec<(usize, DVec3)>,
}

impl AppliedLoads {
    /// Appends the loads of `other` (its gravity is ignored).
    pub fn extend(&mut self, other: AppliedLoads) {
        self.point_forces.extend(other.point_forces);
        self.torques.extend(other.torques);
    }
}

/// A model in rapier, built at coordinates `q0`.
pub struct RapierModel {
    /// The rapier world (bodies, multibody joints, integration parameters, gravity).
    pub world: PhysicsWorld,
    /// Rigid-body handle of every tree body (0 = ground).
    pub bodies: Vec<RigidBodyHandle>,
    /// The model joints as built.
    pub joints: Vec<MappedJoint>,
    /// The coordinates the model was built at (couplers applied).
    pub q0: Vec<f64>,
    /// Model coordinates that move in the engine (not locked, not coupler-dependent).
    pub free_coordinates: Vec<usize>,
    /// The intermediate bodies of two-rotation joints (not model bodies; see the crate docs).
    pub intermediates: Vec<RigidBodyHandle>,
    tree: KinematicTree,
    /// COM of every tree body in its body frame (0 for ground).
    local_coms: Vec<DVec3>,
    /// Every [`JointMapping::FrozenScrewAxisRevolute`]: its pitch compensation.
    pitch_compensations: Vec<PitchCompensation>,
}

/// What a frozen screw axis leaves out of the generalised force on its coordinate: the travel
/// h·ω per unit rate along the axis of every body of the child's subtree would do the work
/// h·ω·(net force on the subtree) (see the crate docs).
#[derive(Debug, Clone)]
struct PitchCompensation {
    /// Pitch, m/rad.
    pitch: f64,
    /// ω per unit coordinate rate in the child body frame.
    axis_in_child: DVec3,
    child: usize,
    parent: usize,
    /// Tree bodies of the child's subtree (the child included).
    subtree: Vec<usize>,
}

/// Skew part of a 3×3 matrix as a vector: vee(W) with W·v = w×v.
fn vee(m: DMat3) -> DVec3 {
    0.5 * DVec3::new(
        m.y_axis.z - m.z_axis.y,
        m.z_axis.x - m.x_axis.z,
        m.x_axis.y - m.y_axis.x,
    )
}

fn to_pose(a: &DAffine3) -> Pose {
    Pose::from_parts(a.translation, DQuat::from_mat3(&a.matrix3).normalize())
}

fn mass_properties(b: &Body, o: &BuildOptions) -> MassProperties {
    let m = b.mass.max(o.min_mass);
    let mp = MassProperties::with_inertia_matrix(b.com, m, b.inertia);
    if mp.principal_inertia().min_element() >= o.min_inertia {
        return mp;
    }
    MassProperties::with_inertia_matrix(
        b.com,
        m,
        b.inertia + DMat3::from_diagonal(DVec3::splat(o.min_inertia)),
    )
}

/// Angular velocity (ground) and velocity of the body-frame origin (ground) of body `b` per unit
/// rate of coordinate `k`.
fn body_twist(
    poses: &[DAffine3],
    partials: &[Vec<paleomech_engine::kinematics::spatial_transform::AffineDerivative>],
    b: usize,
    k: usize,
) -> (DVec3, DVec3) {
    let d = &partials[b][k];
    (vee(d.matrix * poses[b].matrix3.transpose()), d.translation)
}

/// d(X_G,body)/dq_k as rapier has them: the engine's [`KinematicTree::pose_partials`] with the
/// coupler chain rule taken out again, i.e. with every coupler-dependent coordinate frozen (rapier
/// welds a joint driven only by dependent coordinates, such as Rajagopal's patellofemoral joint).
/// Without couplers this is the engine's Jacobian.
fn frozen_partials(
    tree: &KinematicTree,
    q: &[f64],
    poses: &[DAffine3],
) -> Vec<Vec<paleomech_engine::kinematics::spatial_transform::AffineDerivative>> {
    let mut d = tree.pose_partials(q, poses);
    for c in tree.couplers() {
        let slope = c.function.value_and_slope(q[c.independent]).1;
        for body in d.iter_mut() {
            let dep = body[c.dependent];
            let ind = &mut body[c.independent];
            ind.matrix -= dep.matrix * slope;
            ind.translation -= dep.translation * slope;
        }
    }
    d
}

/// The instantaneous screw of the twist (angular velocity `w` ≠ 0, velocity `v` of the frame
/// origin, both per unit coordinate rate, in one frame): direction ω/|ω|, the axis point nearest
/// the origin ω×v/|ω|² (velocity there hω, along the axis), pitch h = ω·v/|ω|² (m/rad).
fn screw_axis(w: DVec3, v: DVec3) -> ScrewAxis {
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
fn intermediate_mass_properties(child: &Body, o: &BuildOptions) -> MassProperties {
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
fn revolute(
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
fn outer_is_first(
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

impl RapierModel {
    /// Builds the multibody at coordinates `q` (model order, rad or m), at rest.
    pub fn new(
        model: &Model,
        q: &[f64],
        options: &BuildOptions,
    ) -> Result<RapierModel, RapierError> {
        if q.len() != model.coordinates.len() {
            return Err(RapierError::Coordinates {
                expected: model.coordinates.len(),
                got: q.len(),
            });
        }
        let tree = build_tree(model).map_err(|e| RapierError::Tree(e.to_string()))?;
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        let poses = tree.poses(&q);
        let partials = tree.pose_partials(&q, &poses);
        let dependent: Vec<usize> = tree.couplers().iter().map(|c| c.dependent).collect();
        let free_coordinates: Vec<usize> = (0..model.coordinates.len())
            .filter(|k| !model.coordinates[*k].locked && !dependent.contains(k))
            .collect();

        let mut world = PhysicsWorld::new();
        world.gravity = DVec3::new(0.0, -paleomech_engine::loads::STANDARD_GRAVITY, 0.0);
        world.integration_parameters.dt = options.dt;
        let mut bodies = vec![world.bodies.insert(RigidBodyBuilder::fixed())];
        for (i, b) in model.bodies.iter().enumerate() {
            let rb = RigidBodyBuilder::dynamic()
                .pose(to_pose(&poses[i + 1]))
                .additional_mass_properties(mass_properties(b, options))
                .can_sleep(false);
            let h = world.bodies.insert(rb);
            let colliders = &world.colliders;
            world.bodies[h].recompute_mass_properties_from_colliders(colliders);
            bodies.push(h);
        }

        let mut joints = Vec::new();
        let mut intermediates = Vec::new();
        for (j, tj) in tree.joints() {
            let joint = &model.joints[j];
            let coords: Vec<usize> = tj
                .transform
                .coordinates()
                .into_iter()
                .filter(|k| free_coordinates.contains(k))
                .collect();
            let m_ground = poses[tj.child] * tj.child_offset;
            let to_m = m_ground.matrix3.transpose();
            // Twists of the child per unit coordinate rate, in M coordinates: angular velocity and
            // velocity of M's origin.
            let twists: Vec<(DVec3, DVec3)> = coords
                .iter()
                .map(|&k| {
                    let d = &partials[tj.child][k];
                    let w = vee(d.matrix * poses[tj.child].matrix3.transpose());
                    let v = d.apply_point(tj.child_offset.translation);
                    (to_m * w, to_m * v)
                })
                .collect();
            let eps = 1e-9;
            let unsupported = |why: &str| RapierError::Unsupported {
                joint: joint.name.clone(),
                why: why.to_string(),
            };
            let pure_rotation = |t: &(DVec3, DVec3)| t.0.length() > eps && t.1.length() < eps;
            let frame_on_parent = poses[tj.parent].inverse() * m_ground;
            if coords.len() == 2 && twists.iter().all(pure_rotation) {
                let (w0, w1) = (twists[0].0, twists[1].0);
                if w0.cross(w1).length() <= 1e-6 * w0.length() * w1.length() {
                    return Err(unsupported("its two rotational coordinates share one axis"));
                }
                let (o, i) = if outer_is_first(&tree, &q, tj.parent, tj.child, coords[0], coords[1])
                {
                    (0, 1)
                } else {
                    (1, 0)
                };
                let (wo, wi) = (twists[o].0, twists[i].0);
                let (ko, so) = (coords[o], wo.length());
                let (ki, si) = (coords[i], wi.length());
                let mp = intermediate_mass_properties(&model.bodies[tj.child - 1], options);
                let mid = world.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .pose(to_pose(&m_ground))
                        .additional_mass_properties(mp)
                        .gravity_scale(0.0)
                        .can_sleep(false),
                );
                let colliders = &world.colliders;
                world.bodies[mid].recompute_mass_properties_from_colliders(colliders);
                let align_o = Pose::from_rotation(DQuat::from_rotation_arc(DVec3::X, wo / so));
                let align_i = Pose::from_rotation(DQuat::from_rotation_arc(DVec3::X, wi / si));
                let limit = |k: usize, s: f64| {
                    options.limits.then(|| {
                        let [lo, hi] = model.coordinates[k].range;
                        [s * (lo - q[k]), s * (hi - q[k])]
                    })
                };
                let outer = revolute(to_pose(&frame_on_parent) * align_o, align_o, limit(ko, so));
                let inner = revolute(align_i, to_pose(&tj.child_offset) * align_i, limit(ki, si));
                let handle = world
                    .multibody_joints
                    .insert(bodies[tj.parent], mid, outer, true)
                    .ok_or_else(|| RapierError::Insert(joint.name.clone()))?;
                let inner_handle = world
                    .multibody_joints
                    .insert(mid, bodies[tj.child], inner, true)
                    .ok_or_else(|| RapierError::Insert(joint.name.clone()))?;
                intermediates.push(mid);
                joints.push(MappedJoint {
                    name: joint.name.clone(),
                    mapping: JointMapping::RevoluteChain,
                    child: tj.child,
                    parent: tj.parent,
                    dof: Some((ko, so)),
                    handle,
                    inner: Some((ki, si, inner_handle)),
                    intermediate: Some(mid),
                    screw: None,
                });
                continue;
            }
            let mut screw = None;
            let (mapping, axis, dof) = match coords.len() {
                0 => (JointMapping::Fixed, DVec3::X, None),
                1 => {
                    let (w, v) = twists[0];
                    if pure_rotation(&twists[0]) {
                        (
                            JointMapping::Revolute,
                            w / w.length(),
                            Some((coords[0], w.length())),
                        )
                    } else if w.length() <= eps && v.length() > eps {
                        (
                            JointMapping::Prismatic,
                            v / v.length(),
                            Some((coords[0], v.length())),
                        )
                    } else if w.length() > eps {
                        let s = screw_axis(w, v);
                        if s.pitch.is_nan() || s.pitch.abs() > options.max_screw_pitch {
                            return Err(unsupported(&format!(
                                "its one coordinate '{}' both rotates and translates the joint \
                                 frame with a screw pitch of {:.3e} m/rad at this pose, above the \
                                 {:.1e} m/rad that a revolute about the instantaneous screw axis \
                                 may leave out",
                                model.coordinates[coords[0]].name, s.pitch, options.max_screw_pitch
                            )));
                        }
                        screw = Some(s);
                        (
                            JointMapping::FrozenScrewAxisRevolute,
                            s.direction,
                            Some((coords[0], s.rate)),
                        )
                    } else {
                        return Err(unsupported(&format!(
                            "its coordinate '{}' does not move the joint frame at this pose",
                            model.coordinates[coords[0]].name
                        )));
                    }
                }
                3 if twists.iter().all(pure_rotation) => (JointMapping::Spherical, DVec3::X, None),
                6 => (JointMapping::Free, DVec3::X, None),
                _ => {
                    return Err(unsupported(
                        "only fixed, revolute, prismatic, spherical and free motions are mapped",
                    ));
                }
            };
            let locked = match mapping {
                JointMapping::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
                JointMapping::Revolute | JointMapping::FrozenScrewAxisRevolute => {
                    JointAxesMask::LOCKED_REVOLUTE_AXES
                }
                JointMapping::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
                JointMapping::Spherical => JointAxesMask::LOCKED_SPHERICAL_AXES,
                JointMapping::Free | JointMapping::RevoluteChain => JointAxesMask::empty(),
            };
            // A frozen screw axis passes through M's origin + offset (M frame), not M's origin.
            let on_axis = DAffine3::from_translation(screw.map_or(DVec3::ZERO, |s| s.offset));
            let align = Pose::from_rotation(DQuat::from_rotation_arc(DVec3::X, axis));
            let frame1 = to_pose(&(frame_on_parent * on_axis)) * align;
            let frame2 = to_pose(&(tj.child_offset * on_axis)) * align;
            let mut builder = GenericJointBuilder::new(locked)
                .local_frame1(frame1)
                .local_frame2(frame2);
            if options.limits
                && let Some((k, s)) = dof
            {
                let [lo, hi] = model.coordinates[k].range;
                let axis = if mapping != JointMapping::Prismatic {
                    JointAxis::AngX
                } else {
                    JointAxis::LinX
                };
                builder = builder.limits(axis, [s * (lo - q[k]), s * (hi - q[k])]);
            }
            let handle = world
                .multibody_joints
                .insert(bodies[tj.parent], bodies[tj.child], builder.build(), true)
                .ok_or_else(|| RapierError::Insert(joint.name.clone()))?;
            joints.push(MappedJoint {
                name: joint.name.clone(),
                mapping,
                child: tj.child,
                parent: tj.parent,
                dof,
                handle,
                inner: None,
                intermediate: None,
                screw,
            });
        }
        // Rapier adds a stabilising damping of 0.1 on every angular DoF; the check wants none.
        for h in bodies[1..].iter().chain(&intermediates) {
            if let Some(link) = world.multibody_joints.rigid_body_link(*h).copied()
                && let Some(mb) = world.multibody_joints.get_multibody_mut(link.multibody)
            {
                mb.damping_mut().fill(0.0);
            }
        }
        let pitch_compensations = joints
            .iter()
            .filter_map(|mj| {
                let s = mj.screw?;
                let tj = tree.joints().find(|(_, tj)| tj.child == mj.child)?.1;
                let mut subtree = vec![mj.child];
                for (_, t) in tree.joints() {
                    if subtree.contains(&t.parent) {
                        subtree.push(t.child);
                    }
                }
                Some(PitchCompensation {
                    pitch: s.pitch,
                    axis_in_child: tj.child_offset.matrix3 * (s.direction * s.rate),
                    child: mj.child,
                    parent: mj.parent,
                    subtree,
                })
            })
            .collect();
        Ok(RapierModel {
            world,
            bodies,
            joints,
            q0: q,
            free_coordinates,
            intermediates,
            pitch_compensations,
            tree,
            local_coms: std::iter::once(DVec3::ZERO)
                .chain(model.bodies.iter().map(|b| b.com))
                .collect(),
        })
    }

    /// Adds a level ground half-space y ≤ `ground_height` (m) and the colliders of `feet` (on
    /// their tree bodies) with Coulomb `friction`; read the contact forces after a step with
    /// [`foot_contact_forces`]. Errors name a foot whose body is not in the tree or whose shape
    /// is degenerate.
    pub fn add_contacts(
        &mut self,
        feet: &[FootSpec],
        ground_height: f64,
        friction: f64,
    ) -> Result<ContactColliders, RapierError> {
        let ground = contact::add_ground(&mut self.world, ground_height, friction);
        let mut out = ContactColliders {
            ground,
            ground_height,
            feet: Vec::new(),
        };
        for f in feet {
            let h = *self
                .bodies
                .get(f.body)
                .filter(|_| f.body > 0)
                .ok_or_else(|| {
                    RapierError::Spec(format!("foot '{}' is not a model body", f.name))
                })?;
            let colliders = contact::add_foot(&mut self.world, h, &f.name, &f.shapes, friction)?;
            out.feet.push((f.name.clone(), colliders));
        }
        Ok(out)
    }

    /// The engine's body tree of the model.
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }

    /// Replaces the loads: gravity, and user forces/torques on every body (held until replaced).
    /// For every [`JointMapping::FrozenScrewAxisRevolute`] it adds the couple about the axis that
    /// puts back the work h·ω·F of the left-out axial travel (crate docs, "General one-coordinate
    /// twists").
    pub fn set_loads(&mut self, loads: &AppliedLoads) {
        self.world.gravity = loads.gravity;
        for h in &self.bodies[1..] {
            let rb = &mut self.world.bodies[*h];
            rb.reset_forces(true);
            rb.reset_torques(true);
        }
        // Torques about the COM are formed here from the model's COM: rapier's own
        // `add_force_at_point` uses a world COM that is stale until the first step.
        for &(b, p, f) in &loads.point_forces {
            if b > 0 {
                let rb = &mut self.world.bodies[self.bodies[b]];
                let com = rb.position().transform_point(self.local_coms[b]);
                rb.add_force(f, true);
                rb.add_torque((p - com).cross(f), true);
            }
        }
        for &(b, t) in &loads.torques {
            if b > 0 {
                self.world.bodies[self.bodies[b]].add_torque(t, true);
            }
        }
        // The pitch a frozen screw axis leaves out: its work h·ω·F_subtree on the coordinate,
        // added as a couple about the axis (work on that coordinate only).
        for pc in &self.pitch_compensations {
            let rotation = self.world.bodies[self.bodies[pc.child]].position().rotation;
            let w = rotation * pc.axis_in_child;
            let mut net = DVec3::ZERO;
            for &b in &pc.subtree {
                net += loads.gravity * self.world.bodies[self.bodies[b]].mass();
            }
            for &(b, _, f) in &loads.point_forces {
                if pc.subtree.contains(&b) {
                    net += f;
                }
            }
            let couple = pc.pitch * w.dot(net) * w / w.length_squared();
            self.world.bodies[self.bodies[pc.child]].add_torque(couple, true);
            if pc.parent > 0 {
                self.world.bodies[self.bodies[pc.parent]].add_torque(-couple, true);
            }
        }
    }

    /// One rapier step of `world.integration_parameters.dt`.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Pose of every tree body in ground (0 = ground).
    pub fn body_poses(&self) -> Vec<DAffine3> {
        self.bodies
            .iter()
            .map(|h| {
                let p = self.world.bodies[*h].position();
                DAffine3::from_rotation_translation(p.rotation, p.translation)
            })
            .collect()
    }

    /// Angular velocity and velocity of the body-frame origin (ground frame) of every tree body
    /// (rad/s, m/s), from the multibody's generalised velocities.
    pub fn body_velocities(&self) -> Vec<(DVec3, DVec3)> {
        self.bodies
            .iter()
            .map(|h| {
                let (w, v_com, com) = self.velocity_of(*h);
                let origin = self.world.bodies[*h].position().translation;
                (w, v_com + w.cross(origin - com))
            })
            .collect()
    }

    /// Angular velocity (rad/s), COM velocity (m/s) and COM (m) of rigid body `h` in ground.
    ///
    /// Rapier 0.36 does not write a multibody's final generalised velocities back to its rigid
    /// bodies on the last substep of a step (their `linvel`/`angvel` lag one substep: 3/4 of the
    /// step's velocity change with the default 4 substeps), so a multibody link's velocity is
    /// formed here as body Jacobian × generalised velocity (Jacobian and COM at the final pose).
    fn velocity_of(&self, h: RigidBodyHandle) -> (DVec3, DVec3, DVec3) {
        let rb = &self.world.bodies[h];
        let com = rb
            .position()
            .transform_point(rb.mass_properties().local_mprops.local_com);
        let from_multibody = self
            .world
            .multibody_joints
            .rigid_body_link(h)
            .and_then(|link| {
                let mb = self.world.multibody_joints.get_multibody(link.multibody)?;
                let jac = mb.body_jacobian(link.id);
                let qd = mb.generalized_velocity();
                (jac.nrows() == 6 && jac.ncols() == qd.nrows()).then(|| {
                    let v = jac * qd;
                    (DVec3::new(v[3], v[4], v[5]), DVec3::new(v[0], v[1], v[2]))
                })
            });
        let (w, v) = from_multibody.unwrap_or((rb.angvel(), rb.linvel()));
        (w, v, com)
    }

    /// Value of a one-coordinate joint's coordinate (rad or m) from rapier's joint coordinate;
    /// for a [`JointMapping::RevoluteChain`], its outer coordinate. `None` for other joints or an
    /// index out of range.
    pub fn joint_coordinate(&self, joint: usize) -> Option<f64> {
        self.joint_coordinates(joint)?.first().map(|(_, v)| *v)
    }

    /// (model coordinate, value in rad or m) of every coordinate of joint `joint` that rapier
    /// carries as a one-axis joint: one for a revolute or prismatic joint, two (outer, inner) for
    /// a [`JointMapping::RevoluteChain`]; `None` for other joints or an index out of range.
    pub fn joint_coordinates(&self, joint: usize) -> Option<Vec<(usize, f64)>> {
        let mj = self.joints.get(joint)?;
        let read = |handle: MultibodyJointHandle, k: usize, s: f64, axis: usize| {
            let (mb, link) = self.world.multibody_joints.get(handle)?;
            let coords = mb.link(link)?.joint().coords();
            Some((k, self.q0[k] + coords[axis] / s))
        };
        let (k, s) = mj.dof?;
        match mj.mapping {
            JointMapping::Prismatic => Some(vec![read(mj.handle, k, s, 0)?]),
            JointMapping::Revolute | JointMapping::FrozenScrewAxisRevolute => {
                Some(vec![read(mj.handle, k, s, 3)?])
            }
            JointMapping::RevoluteChain => {
                let (ki, si, hi) = mj.inner?;
                Some(vec![read(mj.handle, k, s, 3)?, read(hi, ki, si, 3)?])
            }
            _ => None,
        }
    }

    /// Engine coordinate rates (rad/s or m/s, model order; 0 for frozen coordinates) that best
    /// reproduce rapier's current body velocities at engine coordinates `q` (least squares over
    /// the engine's kinematic Jacobian), and the largest body-velocity misfit (m/s or rad/s).
    pub fn coordinate_rates(&self, q: &[f64]) -> (Vec<f64>, f64) {
        let poses = self.tree.poses(q);
        let partials = frozen_partials(&self.tree, q, &poses);
        let vels = self.body_velocities();
        let nb = self.bodies.len() - 1;
        let n = self.free_coordinates.len();
        let mut jac = DMatrix::zeros(6 * nb, n);
        let mut rhs = DVector::zeros(6 * nb);
        for (b, &(w, v)) in vels.iter().enumerate().skip(1) {
            let row = 6 * (b - 1);
            for i in 0..3 {
                rhs[row + i] = w[i];
                rhs[row + 3 + i] = v[i];
            }
            for (c, &k) in self.free_coordinates.iter().enumerate() {
                let (wk, vk) = body_twist(&poses, &partials, b, k);
                for i in 0..3 {
                    jac[(row + i, c)] = wk[i];
                    jac[(row + 3 + i, c)] = vk[i];
                }
            }
        }
        let mut rates = vec![0.0; q.len()];
        if n == 0 {
            return (rates, rhs.amax());
        }
        let svd = jac.clone().svd(true, true);
        let x = svd.solve(&rhs, 1e-12).unwrap_or_else(|_| DVector::zeros(n));
        let misfit = (&jac * &x - &rhs).amax();
        for (c, &k) in self.free_coordinates.iter().enumerate() {
            rates[k] = x[c];
        }
        (rates, misfit)
    }

    /// Largest |generalised acceleration| of rapier's own multibody coordinates at the last step.
    pub fn rapier_max_acceleration(&self) -> f64 {
        self.world
            .multibody_joints
            .multibodies()
            .map(|mb| mb.generalized_acceleration().amax())
            .fold(0.0, f64::max)
    }

    /// Total mechanical energy (J): kinetic energy of every body (the intermediate bodies of
    /// two-rotation joints included) plus potential energy of `gravity` (m/s², ground frame) of
    /// the model bodies (intermediate bodies feel no gravity).
    pub fn mechanical_energy(&self, gravity: DVec3) -> f64 {
        self.energy_of(self.bodies[1..].iter(), gravity) + self.intermediate_kinetic_energy()
    }

    /// Kinetic energy (J) of the intermediate bodies of two-rotation joints alone: what the
    /// two-revolute mapping adds to the model's motion (compare with [`Self::mechanical_energy`]).
    pub fn intermediate_kinetic_energy(&self) -> f64 {
        self.energy_of(self.intermediates.iter(), DVec3::ZERO)
    }

    fn energy_of<'a>(
        &self,
        handles: impl Iterator<Item = &'a RigidBodyHandle>,
        gravity: DVec3,
    ) -> f64 {
        handles
            .map(|h| {
                let rb = &self.world.bodies[*h];
                let m = rb.mass();
                let (w, v, com) = self.velocity_of(*h);
                let inertia = rb
                    .mass_properties()
                    .local_mprops
                    .reconstruct_inertia_matrix();
                let r = DMat3::from_quat(rb.position().rotation);
                let i_world = r * inertia * r.transpose();
                0.5 * m * v.length_squared() + 0.5 * w.dot(i_world * w) - m * gravity.dot(com)
            })
            .sum()
    }
}

/// Initial accelerations of a replay from rest.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialAccelerations {
    /// Per model coordinate (rad/s² or m/s²; 0 for frozen coordinates).
    pub per_coordinate: Vec<f64>,
    /// max |per_coordinate|.
    pub max_abs: f64,
    /// Name of the coordinate with the largest |acceleration|.
    pub max_coordinate: String,
    /// max |generalised acceleration| in rapier's own multibody coordinates.
    pub rapier_max_abs: f64,
    /// Largest body-velocity misfit of the least-squares mapping, divided by dt.
    pub mapping_misfit: f64,
}

/// A short forward replay with the actuation held.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    pub initial: InitialAccelerations,
    /// Duration simulated, s.
    pub duration: f64,
    /// Coordinate change q(T) − q(0) per model coordinate (rad or m).
    pub drift: Vec<f64>,
    /// Largest |drift| of a rotational coordinate, degrees.
    pub max_rotational_drift_deg: f64,
    /// Largest |drift| of a translational coordinate, m.
    pub max_translational_drift_m: f64,
    /// The replayed coordinates (model order, rad or m) at t = 0 and after every step: (t in s,
    /// q), e.g. to show the replay on a `replay_time` timeline.
    pub trajectory: Vec<(f64, Vec<f64>)>,
}

/// What is held during a replay: muscle forces, reserve generalised forces, the GRF and gravity
/// at a load factor λ (Bishop et al. scale gravity and the vertical GRF by the same λ).
#[derive(Debug, Clone, PartialEq)]
pub struct HeldActuation {
    /// Gravitational acceleration, m/s² (already × λ).
    pub gravity: DVec3,
    /// GRF: tree body, point in the body frame (m), ground-frame force (N).
    pub grf: Option<(usize, DVec3, DVec3)>,
    /// Muscle tensions F = a·Fmax (N), model muscle order.
    pub muscle_forces: Vec<f64>,
    /// (model coordinate, reserve generalised force N·m or N).
    pub reserves: Vec<(usize, f64)>,
}

impl HeldActuation {
    /// The actuation of a static-optimisation `solution` of `problem` (from
    /// [`paleomech_engine::optimize::study::combination_problem`] on `spec`).
    pub fn from_solution(
        model: &Model,
        spec: &StudySpec,
        problem: &StaticProblem,
        solution: &StaticSolution,
    ) -> Result<HeldActuation, RapierError> {
        let lambda = solution.load_factor;
        let contact = model.body_index(&spec.contact_body).ok_or_else(|| {
            RapierError::Spec(format!("unknown contact body '{}'", spec.contact_body))
        })?;
        let body_weight = model.total_mass() * spec.gravity;
        let mut reserves = Vec::new();
        for (r, tau) in problem.reserves.iter().zip(&solution.reserve_forces) {
            let name = &problem.coordinates[r.coordinate];
            let k = model.coordinate_index(name).ok_or_else(|| {
                RapierError::Spec(format!("reserve on unknown coordinate '{name}'"))
            })?;
            reserves.push((k, *tau));
        }
        if problem.muscles.len() != model.muscles.len() {
            return Err(RapierError::Spec(
                "the problem's muscles are not the model's muscles".into(),
            ));
        }
        Ok(HeldActuation {
            gravity: DVec3::new(0.0, -lambda * spec.gravity, 0.0),
            grf: Some((
                contact,
                spec.contact_point,
                DVec3::new(0.0, lambda * body_weight, 0.0),
            )),
            muscle_forces: solution.muscle_forces.clone(),
            reserves,
        })
    }

    /// The loads at engine coordinates `q` (couplers are applied to `q` first): muscles along
    /// their current paths, reserve wrenches, the GRF at its body-fixed point, and gravity, plus
    /// wrenches on a coordinate's joint for what point forces on rapier's bodies cannot carry:
    /// the moving-point term ([`moving_point_generalised_forces`]) and the loads on coupled
    /// bodies passed to the independent coordinate (f'·Q_dependent; crate docs, "Coordinate
    /// couplers").
    pub fn loads(&self, model: &Model, paths: &PathModel, q: &[f64]) -> AppliedLoads {
        let tree = paths.tree();
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        let q = q.as_slice();
        let poses = tree.poses(q);
        let mut history = WrapHistory::new(paths);
        let results = paths.evaluate(q, &mut history);
        let mut loads = AppliedLoads {
            gravity: self.gravity,
            point_forces: muscle_point_forces(&results, &self.muscle_forces),
            torques: Vec::new(),
        };
        if let Some((b, p, f)) = self.grf {
            loads
                .point_forces
                .push((b, poses[b].transform_point3(p), f));
        }
        for &(k, tau) in &self.reserves {
            if let Some(w) = coordinate_wrench(model, tree, q, k, tau) {
                loads.extend(w);
            }
        }
        let mut extra =
            moving_point_generalised_forces(model, &results, &self.muscle_forces, &poses, q);
        // Coupled bodies (e.g. Rajagopal's patella, knee_angle_r_beta = f(knee_angle_r)) are
        // welded in rapier: what the loads on them do through the dependent coordinate reaches
        // the independent one as f'·Q_dependent, applied as a wrench on the independent
        // coordinate's joint (like the moving-point term: a kinematic coupling that point forces
        // on the welded body cannot carry).
        let on_dependent = generalised_forces(model, tree, q, &loads);
        for c in tree.couplers() {
            let slope = c.function.value_and_slope(q[c.independent]).1;
            let transmitted = extra[c.dependent] + on_dependent[c.dependent];
            extra[c.independent] += slope * transmitted;
            extra[c.dependent] = 0.0;
        }
        for (k, tau) in extra.into_iter().enumerate() {
            if tau != 0.0
                && let Some(w) = coordinate_wrench(model, tree, q, k, tau)
            {
                loads.extend(w);
            }
        }
        loads
    }
}

/// The generalised forces (N·m or N, model coordinate order) that muscle tensions `forces` (N)
/// exert through the motion of their moving path points *relative to their bodies* (OpenSim
/// `MovingPathPoint`): for a point p(q) on body b, F·R_b·∂p_local/∂q_k with F = f·(û_prev + û_next)
/// the pull of the two adjacent path segments. Point forces on the bodies cannot carry this term
/// (it is a kinematic coupling, like a pulley), yet it is part of −∂L/∂q, the moment arm static
/// optimisation uses; without it a replay of a correct solution is not an equilibrium.
pub fn moving_point_generalised_forces(
    model: &Model,
    results: &[MusclePathResult],
    forces: &[f64],
    poses: &[DAffine3],
    q: &[f64],
) -> Vec<f64> {
    use paleomech_engine::model::PathPointKind;
    use paleomech_engine::paths::path::PointSource;
    let mut out = vec![0.0; q.len()];
    for ((muscle, r), &f) in model.muscles.iter().zip(results).zip(forces) {
        if f == 0.0 {
            continue;
        }
        for (j, point) in r.points.iter().enumerate() {
            let PointSource::Defined(i) = point.source else {
                continue;
            };
            let Some(PathPointKind::Moving { x, y, z }) = muscle.points.get(i).map(|p| &p.kind)
            else {
                continue;
            };
            let toward = |other: Option<&paleomech_engine::paths::path::CurrentPoint>| {
                other
                    .map(|o| (o.position - point.position).normalize_or_zero())
                    .unwrap_or(DVec3::ZERO)
            };
            let pull = f
                * (toward(j.checked_sub(1).and_then(|k| r.points.get(k)))
                    + toward(r.points.get(j + 1)));
            let rotation = poses[point.body].matrix3;
            for (axis, component) in [(DVec3::X, x), (DVec3::Y, y), (DVec3::Z, z)] {
                let Some(c) = component else { continue };
                let Some(k) = model.coordinate_index(&c.coordinate) else {
                    continue;
                };
                let [lo, hi] = model.coordinates[k].range;
                // The engine clamps a moving point's coordinate to its range: no slope outside.
                if q[k] < lo.min(hi) || q[k] > hi.max(lo) {
                    continue;
                }
                let slope = c.function.value_and_slope(q[k]).1;
                out[k] += pull.dot(rotation * (axis * slope));
            }
        }
    }
    out
}

/// Point forces of muscles with tensions `forces` (N) along their evaluated paths: at every pair
/// of consecutive points on different bodies, F·u on the first point's body at that point and
/// −F·u on the second's (u the unit vector from the first to the second point).
pub fn muscle_point_forces(
    results: &[MusclePathResult],
    forces: &[f64],
) -> Vec<(usize, DVec3, DVec3)> {
    let mut out = Vec::new();
    for (r, &f) in results.iter().zip(forces) {
        if f == 0.0 {
            continue;
        }
        for w in r.points.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if a.body == b.body {
                continue;
            }
            let d = b.position - a.position;
            let len = d.length();
            if len < 1e-12 {
                continue;
            }
            let u = d / len;
            out.push((a.body, a.position, f * u));
            out.push((b.body, b.position, -f * u));
        }
    }
    out
}

/// Equal and opposite wrenches on the child and the parent of the joint that owns coordinate
/// `k` whose generalised force is `tau` on `k` and zero on every other coordinate (the minimum-
/// norm wrench over the joint's free coordinates). `None` when no joint owns `k` or its motion is
/// degenerate.
pub fn coordinate_wrench(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    k: usize,
    tau: f64,
) -> Option<AppliedLoads> {
    let (_, tj) = tree
        .joints()
        .find(|(_, tj)| tj.transform.coordinates().contains(&k))?;
    let dependent: Vec<usize> = tree.couplers().iter().map(|c| c.dependent).collect();
    let own: Vec<usize> = tj
        .transform
        .coordinates()
        .into_iter()
        .filter(|c| !model.coordinates[*c].locked && !dependent.contains(c))
        .collect();
    let row = own.iter().position(|c| *c == k)?;
    let poses = tree.poses(q);
    let partials = tree.pose_partials(q, &poses);
    // Row j: twist (ω, velocity of the point at the ground origin) of the child per unit q̇_j.
    let mut xi = DMatrix::zeros(own.len(), 6);
    for (j, &c) in own.iter().enumerate() {
        let (w, v) = body_twist(&poses, &partials, tj.child, c);
        let v_o = v - w.cross(poses[tj.child].translation);
        for i in 0..3 {
            xi[(j, i)] = w[i];
            xi[(j, 3 + i)] = v_o[i];
        }
    }
    let mut b = DVector::zeros(own.len());
    b[row] = tau;
    let wrench = xi.svd(true, true).solve(&b, 1e-12).ok()?;
    let torque = DVec3::new(wrench[0], wrench[1], wrench[2]);
    let force = DVec3::new(wrench[3], wrench[4], wrench[5]);
    Some(AppliedLoads {
        gravity: DVec3::ZERO,
        point_forces: vec![
            (tj.child, DVec3::ZERO, force),
            (tj.parent, DVec3::ZERO, -force),
        ],
        torques: vec![(tj.child, torque), (tj.parent, -torque)],
    })
}

/// Generalised forces (N·m or N, model coordinate order) of `loads` at coordinates `q`, by the
/// engine's virtual work with every coupler-dependent coordinate frozen (as rapier has it; see
/// [`HeldActuation::loads`] for how the loads on coupled bodies reach their independent
/// coordinate): the engine-side counterpart of what rapier integrates. Without couplers this is
/// the engine's own virtual work; the entry of a dependent coordinate is the generalised force
/// on it (what the coupler transmits).
pub fn generalised_forces(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    loads: &AppliedLoads,
) -> Vec<f64> {
    let poses = tree.poses(q);
    let partials = frozen_partials(tree, q, &poses);
    let mut out = gravity_generalised(model, &partials, loads.gravity);
    for &(b, p, f) in &loads.point_forces {
        if b == 0 {
            continue;
        }
        let local = poses[b].inverse().transform_point3(p);
        for (o, d) in out.iter_mut().zip(&partials[b]) {
            *o += f.dot(d.apply_point(local));
        }
    }
    for &(b, t) in &loads.torques {
        if b == 0 {
            continue;
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o += t.dot(body_twist(&poses, &partials, b, k).0);
        }
    }
    out
}

/// Initial accelerations (one step from rest) of `model` at `q` under `loads`.
pub fn initial_accelerations(
    model: &Model,
    q: &[f64],
    loads: &AppliedLoads,
    options: &BuildOptions,
) -> Result<InitialAccelerations, RapierError> {
    let mut rm = RapierModel::new(model, q, options)?;
    Ok(rm.initial_accelerations(model, loads))
}

impl RapierModel {
    /// Applies `loads`, steps once from the current (resting) state and returns the engine
    /// coordinate accelerations v/dt.
    pub fn initial_accelerations(
        &mut self,
        model: &Model,
        loads: &AppliedLoads,
    ) -> InitialAccelerations {
        self.set_loads(loads);
        self.step();
        let dt = self.world.integration_parameters.dt;
        let q = self.q0.clone();
        let (rates, misfit) = self.coordinate_rates(&q);
        let per_coordinate: Vec<f64> = rates.iter().map(|r| r / dt).collect();
        let (imax, max_abs) =
            per_coordinate
                .iter()
                .enumerate()
                .fold((0, 0.0_f64), |(i0, m), (i, a)| {
                    if a.abs() > m { (i, a.abs()) } else { (i0, m) }
                });
        InitialAccelerations {
            max_coordinate: model
                .coordinates
                .get(imax)
                .map(|c| c.name.clone())
                .unwrap_or_default(),
            per_coordinate,
            max_abs,
            rapier_max_abs: self.rapier_max_acceleration(),
            mapping_misfit: misfit / dt,
        }
    }
}

/// Builds `model` at `q` in rapier, holds `actuation` (loads recomputed at the current engine
/// coordinates every step, which are integrated from rapier's body velocities) and steps for
/// `duration` seconds.
pub fn replay(
    model: &Model,
    q: &[f64],
    actuation: &HeldActuation,
    duration: f64,
    options: &BuildOptions,
) -> Result<Replay, RapierError> {
    let paths = PathModel::new(model).map_err(|e| RapierError::Spec(e.to_string()))?;
    let mut rm = RapierModel::new(model, q, options)?;
    let mut qc = rm.q0.clone();
    let initial = rm.initial_accelerations(model, &actuation.loads(model, &paths, &qc));
    let dt = rm.world.integration_parameters.dt;
    let steps = (duration / dt).round().max(1.0) as usize;
    let mut trajectory = Vec::with_capacity(steps + 1);
    trajectory.push((0.0, qc.clone()));
    for s in 0..steps {
        if s > 0 {
            rm.set_loads(&actuation.loads(model, &paths, &qc));
            rm.step();
        }
        let (rates, _) = rm.coordinate_rates(&qc);
        for (qk, r) in qc.iter_mut().zip(rates) {
            *qk += r * dt;
        }
        trajectory.push(((s + 1) as f64 * dt, qc.clone()));
    }
    let drift: Vec<f64> = qc.iter().zip(&rm.q0).map(|(a, b)| a - b).collect();
    let max_of = |kind: CoordinateKind| {
        drift
            .iter()
            .zip(&model.coordinates)
            .filter(|(_, c)| c.kind == kind)
            .fold(0.0_f64, |m, (d, _)| m.max(d.abs()))
    };
    Ok(Replay {
        initial,
        duration: steps as f64 * dt,
        max_rotational_drift_deg: max_of(CoordinateKind::Rotational).to_degrees(),
        max_translational_drift_m: max_of(CoordinateKind::Translational),
        drift,
        trajectory,
    })
}
