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

#[cfg(doc)]
use paleomech_engine::kinematics::KinematicTree;
#[cfg(doc)]
use paleomech_engine::model::Model;
#[cfg(doc)]
use rapier3d_f64::dynamics::MultibodyJointSet;

mod build;
pub mod contact;
mod error;
mod jacobian;
mod joints;
mod loads;
pub mod playback;
pub mod plugin;
mod replay;
mod state;
mod study_replay;

pub use build::{BuildOptions, RapierModel};
pub use contact::{ContactColliders, FootContact, FootShape, FootSpec, foot_contact_forces};
pub use error::RapierError;
pub use joints::{JointMapping, MappedJoint, ScrewAxis};
pub use loads::{
    AppliedLoads, HeldActuation, coordinate_wrench, generalised_forces,
    moving_point_generalised_forces, muscle_point_forces,
};
pub use playback::{Playback, PlaybackFrame, PlaybackOptions, playback};
pub use plugin::{ForwardDynamics, ForwardDynamicsPlugin};
pub use replay::{InitialAccelerations, Replay, initial_accelerations, replay};
pub use study_replay::{CombinationReplay, Trajectory, replay_study};
