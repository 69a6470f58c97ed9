//! Playback of a motion with foot–ground contact: the model follows the motion exactly
//! (prescribed kinematics), and each foot is a *dynamic* rigid body tied to its prescribed pose
//! by a stiff spring, free to be stopped by the ground.
//!
//! # Model
//! - Every coordinate is prescribed: between two motion frames the coordinates are interpolated
//!   linearly, and the engine's kinematics gives each foot body's prescribed pose. Muscle
//!   lengths at a frame are therefore exactly those of the kinematic `motion` command.
//! - Each foot is a rapier *dynamic* proxy body with the foot body's mass that carries the foot
//!   colliders ([`crate::contact`]). Its orientation is the prescribed one (rotations locked,
//!   set every step); its position is pulled toward the prescribed position of the foot body's
//!   origin by an explicit linear spring–damper (stiffness `k`, N/m; damping
//!   `c = 2ζ√(k·m_foot)`, N·s/m, on the velocity relative to the prescribed motion). Gravity
//!   acts on the proxy. Steps are shortened to `h ≤ ½√(m_foot/k)` for the explicit spring. Rapier's uncorrected penetration is reduced from its 5 mm
//!   default to `allowed_penetration` (0.1 mm) and its soft contact is stiffened
//!   (`contact_frequency`), so the ground is nearly rigid next to the foot spring.
//! - The ground is the level half-space of [`crate::contact::add_ground`].
//!
//! # What the contact force means
//! The recorded force is the normal force the ground exerts on the proxy foot, from rapier's
//! contact impulses. It is **not a measured or predicted ground reaction force**: the motion
//! is imposed, so when it puts a foot `d` metres into the ground the ground holds the proxy up
//! and the spring stretches; quasi-statically the force is ≈ `k·d + m_foot·g` (plus the proxy's
//! inertia). It tells *when* and *where* the motion's feet meet the ground (stance timing,
//! contact point), and its magnitude scales with the chosen `k`. The proxy's lift above its
//! prescribed pose is recorded too (`lift`, m ≈ force / k).

use glam::{DAffine3, DVec3};
use paleomech_engine::model::Model;
use paleomech_engine::model::build_tree;
use rapier3d_f64::dynamics::{RigidBodyBuilder, RigidBodyHandle};
use rapier3d_f64::pipeline::PhysicsWorld;

use crate::build::{mass_properties, to_pose};
use crate::contact::{
    ContactColliders, FootContact, FootSpec, add_foot, add_ground, foot_contact_forces,
    lowest_point,
};
use crate::{BuildOptions, RapierError};

/// Settings of [`playback`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaybackOptions {
    /// Largest time step, s (each motion interval is split into equal steps no longer than this).
    pub dt: f64,
    /// Stiffness of the spring tying each proxy foot to its prescribed pose, N/m.
    pub foot_stiffness: f64,
    /// Damping ratio ζ of that spring (1 = critically damped for the foot's own mass).
    pub foot_damping_ratio: f64,
    /// Coulomb friction coefficient of foot and ground.
    pub friction: f64,
    /// Gravitational acceleration (m/s², along −y).
    pub gravity: f64,
    /// Time the first frame is held before playback so the proxies settle, s.
    pub settle: f64,
    /// Penetration rapier leaves uncorrected, m (its `normalized_allowed_linear_error` with a
    /// length unit of 1 m; rapier's default of 5 mm would hide millimetre contacts).
    pub allowed_penetration: f64,
    /// Natural frequency of rapier's soft foot–ground contact constraint, Hz (rapier's default
    /// for contacts with a fixed body is 60 Hz, which lets a 1.5 kg foot pressed with 400 N sink
    /// 1.3 mm; at 500 Hz it sinks 0.03 mm: the ground's stiffness grows as the frequency²).
    pub contact_frequency: f64,
    /// Damping ratio of that constraint (rapier's default, 10).
    pub contact_damping_ratio: f64,
}

impl Default for PlaybackOptions {
    fn default() -> Self {
        PlaybackOptions {
            dt: 1e-3,
            foot_stiffness: 1e5,
            foot_damping_ratio: 1.0,
            friction: 0.8,
            gravity: paleomech_engine::loads::STANDARD_GRAVITY,
            settle: 0.05,
            allowed_penetration: 1e-4,
            contact_frequency: 500.0,
            contact_damping_ratio: 10.0,
        }
    }
}

/// One recorded frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaybackFrame {
    /// Time, s (the motion's frame time).
    pub time: f64,
    /// Per foot: the mean contact force over the interval ending at this frame (N; for the
    /// first frame, over the last step of the settling) and the last step's contact point.
    pub contacts: Vec<FootContact>,
    /// Per foot: height of the proxy above its prescribed pose at this frame, m.
    pub lift: Vec<f64>,
    /// Per foot: height of the prescribed foot's lowest collider point above the ground at this
    /// frame, m (negative: the motion puts the foot into the ground).
    pub clearance: Vec<f64>,
}

/// A played-back motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Playback {
    /// Foot names, in the order of every per-foot vector.
    pub feet: Vec<String>,
    /// Ground height, m.
    pub ground_height: f64,
    /// One entry per motion frame.
    pub frames: Vec<PlaybackFrame>,
}

struct Foot {
    body: usize,
    proxy: RigidBodyHandle,
    /// Spring damping c, N·s/m.
    damping: f64,
}

/// Plays `poses` (model-order coordinate vectors, rad or m, one per entry of `times`, s,
/// strictly increasing) with `feet` on a ground at `ground_height` (m). Errors: mismatched or
/// non-finite inputs (naming the frame), an unknown foot body, degenerate foot shapes.
pub fn playback(
    model: &Model,
    times: &[f64],
    poses: &[Vec<f64>],
    feet: &[FootSpec],
    ground_height: f64,
    options: &PlaybackOptions,
) -> Result<Playback, RapierError> {
    check_inputs(model, times, poses, ground_height, options)?;
    let tree = build_tree(model)?;
    let pose_of = |q: &[f64], body: usize| -> DAffine3 {
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        tree.poses(&q)[body]
    };
    let mut world = PhysicsWorld::new();
    world.gravity = DVec3::new(0.0, -options.gravity, 0.0);
    world.integration_parameters.dt = options.dt;
    world.integration_parameters.normalized_allowed_linear_error = options.allowed_penetration;
    world
        .integration_parameters
        .static_contact_softness
        .natural_frequency = options.contact_frequency;
    world
        .integration_parameters
        .static_contact_softness
        .damping_ratio = options.contact_damping_ratio;
    let ground = add_ground(&mut world, ground_height, options.friction);
    let mut contacts = ContactColliders {
        ground,
        ground_height,
        feet: Vec::new(),
    };
    let mut built = Vec::new();
    let mut h_max = options.dt;
    for f in feet {
        let b = f
            .body
            .checked_sub(1)
            .and_then(|i| model.bodies.get(i))
            .ok_or_else(|| RapierError::Spec(format!("foot '{}' is not a model body", f.name)))?;
        let start = to_pose(&pose_of(&poses[0], f.body));
        let mp = mass_properties(b, &BuildOptions::default());
        let proxy = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(start)
                .additional_mass_properties(mp)
                .lock_rotations()
                .can_sleep(false),
        );
        let colliders = add_foot(&mut world, proxy, &f.name, &f.shapes, options.friction)?;
        let m = world.bodies[proxy].mass();
        // Explicit spring–damper: stable steps need h·√(k/m) ≤ 1/2 and c·h/m ≤ ζ.
        h_max = h_max.min(0.5 * (m / options.foot_stiffness).sqrt());
        contacts.feet.push((f.name.clone(), colliders));
        built.push(Foot {
            body: f.body,
            proxy,
            damping: 2.0 * options.foot_damping_ratio * (options.foot_stiffness * m).sqrt(),
        });
    }
    let targets = |q: &[f64]| -> Vec<DAffine3> {
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        let all = tree.poses(&q);
        built.iter().map(|f| all[f.body]).collect()
    };
    let lift = |world: &PhysicsWorld, q: &[f64]| -> Vec<f64> {
        built
            .iter()
            .zip(targets(q))
            .map(|(f, t)| world.bodies[f.proxy].translation().y - t.translation.y)
            .collect()
    };
    let clearance = |q: &[f64]| -> Vec<f64> {
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        let all = tree.poses(&q);
        feet.iter()
            .map(|f| {
                f.shapes
                    .iter()
                    .map(|s| lowest_point(s, &all[f.body]))
                    .fold(f64::INFINITY, f64::min)
                    - ground_height
            })
            .collect()
    };
    // One step of `h` from prescribed coordinates `q0` to `q1`: the proxy takes the target's
    // orientation at `q1` and feels k·(x₁ − x) + c·(v − ẋ) toward the target's origin x₁, with v
    // the target's velocity over the step.
    let k = options.foot_stiffness;
    let step_to = |world: &mut PhysicsWorld, q0: &[f64], q1: &[f64], h: f64| -> Vec<FootContact> {
        world.integration_parameters.dt = h;
        for (f, (t0, t1)) in built.iter().zip(targets(q0).into_iter().zip(targets(q1))) {
            let rb = &mut world.bodies[f.proxy];
            let v = (t1.translation - t0.translation) / h;
            let x = rb.translation();
            let force = k * (t1.translation - x) + f.damping * (v - rb.linvel());
            let rotation = to_pose(&t1).rotation;
            rb.set_rotation(rotation, true);
            rb.reset_forces(true);
            rb.add_force(force, true);
        }
        world.step();
        foot_contact_forces(world, &contacts)
    };

    let mut frames = Vec::with_capacity(times.len());
    let settle_steps = (options.settle / h_max).ceil() as usize;
    let mut first = vec![zero_contact(); built.len()];
    for _ in 0..settle_steps {
        first = step_to(&mut world, &poses[0], &poses[0], h_max);
    }
    frames.push(PlaybackFrame {
        time: times[0],
        contacts: first,
        lift: lift(&world, &poses[0]),
        clearance: clearance(&poses[0]),
    });
    for i in 1..times.len() {
        let span = times[i] - times[i - 1];
        let n = (span / h_max - 1e-9).ceil().max(1.0) as usize;
        let h = span / n as f64;
        let mut impulse = vec![DVec3::ZERO; built.len()];
        let mut last = vec![zero_contact(); built.len()];
        let at = |u: f64| -> Vec<f64> {
            poses[i - 1]
                .iter()
                .zip(&poses[i])
                .map(|(a, b)| a + u * (b - a))
                .collect()
        };
        for s in 1..=n {
            let q0 = at((s - 1) as f64 / n as f64);
            let q1 = at(s as f64 / n as f64);
            last = step_to(&mut world, &q0, &q1, h);
            for (acc, c) in impulse.iter_mut().zip(&last) {
                *acc += c.force * h;
            }
        }
        let contacts = impulse
            .iter()
            .zip(&last)
            .map(|(j, c)| FootContact {
                force: *j / span,
                ..*c
            })
            .collect();
        frames.push(PlaybackFrame {
            time: times[i],
            contacts,
            lift: lift(&world, &poses[i]),
            clearance: clearance(&poses[i]),
        });
    }
    Ok(Playback {
        feet: feet.iter().map(|f| f.name.clone()).collect(),
        ground_height,
        frames,
    })
}

fn zero_contact() -> FootContact {
    FootContact {
        force: DVec3::ZERO,
        centre_of_pressure: None,
        points: 0,
    }
}

fn check_inputs(
    model: &Model,
    times: &[f64],
    poses: &[Vec<f64>],
    ground_height: f64,
    o: &PlaybackOptions,
) -> Result<(), RapierError> {
    let bad = |m: String| Err(RapierError::Spec(m));
    if times.is_empty() || times.len() != poses.len() {
        return bad(format!(
            "playback needs one pose per time ({} times, {} poses, at least one)",
            times.len(),
            poses.len()
        ));
    }
    for (i, (t, q)) in times.iter().zip(poses).enumerate() {
        if q.len() != model.coordinates.len() {
            return Err(RapierError::Coordinates {
                expected: model.coordinates.len(),
                got: q.len(),
            });
        }
        if !t.is_finite() || q.iter().any(|v| !v.is_finite()) {
            return bad(format!("frame {i} (t = {t} s) has a non-finite value"));
        }
        if i > 0 && *t <= times[i - 1] {
            return bad(format!(
                "frame {i}: time {t} s does not increase (previous {} s)",
                times[i - 1]
            ));
        }
    }
    if !ground_height.is_finite() {
        return bad(format!("the ground height {ground_height} m is not finite"));
    }
    let positive = [("dt", o.dt), ("foot stiffness", o.foot_stiffness)];
    for (name, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return bad(format!("playback option {name} must be positive, got {v}"));
        }
    }
    for (name, v) in [
        ("damping ratio", o.foot_damping_ratio),
        ("friction", o.friction),
        ("settle", o.settle),
        ("gravity", o.gravity),
        ("allowed penetration", o.allowed_penetration),
        ("contact frequency", o.contact_frequency),
        ("contact damping ratio", o.contact_damping_ratio),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return bad(format!(
                "playback option {name} must be finite and ≥ 0, got {v}"
            ));
        }
    }
    Ok(())
}
