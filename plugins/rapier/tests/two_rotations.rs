//! Joints with exactly two rotational coordinates, built as two revolute joints in series through
//! a light intermediate body (`JointMapping::RevoluteChain`): closed-form checks on a universal
//! pendulum (small-oscillation period about each axis, initial accelerations M(q)⁻¹·τ_g(q) at a
//! general pose), energy conservation of a large coupled swing, and rapier's body poses against
//! the engine's kinematics at rapier's own joint coordinates (which also checks the order of
//! the two revolutes), including a JCS joint whose middle (abduction) coordinate is locked.

use std::path::Path;

use glam::DVec3;
use paleomech_engine::model::Model;
use paleomech_engine::scene::load_scene_source;
use paleomech_rapier::{AppliedLoads, BuildOptions, JointMapping, RapierModel};

mod common;

const G: f64 = 9.81;
const MASS: f64 = 2.0;
/// Pivot to COM, m (the COM hangs at (0, 0, −D) in the joint frame; gravity is along −z here).
const D: f64 = 0.5;
/// Principal inertias about the COM about x and y, kg·m² (z: 0.05): unequal, so the two periods
/// differ.
const IXX: f64 = 0.002;
const IYY: f64 = 0.2;

/// A bob on a universal joint (rotation about x, then about the new y) at the ground origin.
const UNIVERSAL: &str = r#"
model("universal_pendulum");
let bob = body("bob", #{ mass: 2.0, com: [0.0, 0.0, -0.5], inertia: [0.002, 0.2, 0.05, 0.0, 0.0, 0.0] });
joint("cardan", #{ type: "universal", parent: "ground", child: bob,
    coordinates: [#{ name: "tilt_x", range_deg: [-180.0, 180.0] },
                  #{ name: "tilt_y", range_deg: [-180.0, 180.0] }] });
"#;

/// A JCS joint (z, y', x'') with its middle coordinate locked at 25°: the free z and x'' axes are
/// not orthogonal, and the locked rotation sits between them.
const JCS_LOCKED_MIDDLE: &str = r#"
model("jcs_pendulum");
let bob = body("bob", #{ mass: 2.0, com: [0.1, -0.5, 0.05], inertia: [0.002, 0.2, 0.05, 0.0, 0.0, 0.0] });
joint("hip", #{ type: "jcs", parent: "ground", child: bob,
    coordinates: [#{ name: "flexion", range_deg: [-180.0, 180.0] },
                  #{ name: "abduction", range_deg: [-90.0, 90.0], default_deg: 25.0, locked: true },
                  #{ name: "rotation", range_deg: [-180.0, 180.0] }] });
"#;

fn model(src: &str) -> Model {
    load_scene_source(Path::new("pendulum.rhai"), Path::new("."), src)
        .expect("fixture scene")
        .model
}

fn options(dt: f64) -> BuildOptions {
    BuildOptions {
        dt,
        limits: false,
        ..BuildOptions::default()
    }
}

/// Simulates `model` from rest at `q0` under `gravity` for `duration` s; returns, per step,
/// (t s, the chain's two coordinates (rad, model order), total energy J, intermediate kinetic
/// energy J, largest misfit of rapier's child pose vs the engine's pose at those coordinates m).
fn swing(
    model: &Model,
    q0: &[f64],
    gravity: DVec3,
    duration: f64,
    dt: f64,
) -> Vec<(f64, Vec<f64>, f64, f64, f64)> {
    let mut rm = RapierModel::new(model, q0, &options(dt)).unwrap();
    assert_eq!(rm.joints[0].mapping, JointMapping::RevoluteChain);
    assert_eq!(rm.intermediates.len(), 1);
    rm.world.gravity = gravity;
    let sample = |rm: &RapierModel, t: f64| {
        let mut q = rm.q0.clone();
        for (k, v) in rm.joint_coordinates(0).unwrap() {
            q[k] = v;
        }
        let engine = rm.tree().poses(&q);
        let rapier = rm.body_poses();
        let misfit = (engine[1].translation - rapier[1].translation)
            .length()
            .max(
                (engine[1].matrix3 - rapier[1].matrix3)
                    .abs()
                    .to_cols_array()[..]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(*v)),
            );
        let free: Vec<f64> = rm.free_coordinates.iter().map(|k| q[*k]).collect();
        (
            t,
            free,
            rm.mechanical_energy(gravity),
            rm.intermediate_kinetic_energy(),
            misfit,
        )
    };
    let mut out = vec![sample(&rm, 0.0)];
    let steps = (duration / dt).round() as usize;
    for s in 1..=steps {
        rm.step();
        out.push(sample(&rm, s as f64 * dt));
    }
    out
}

/// Mean period (s) of the downward zero crossings of coordinate `c` in `samples`.
fn period(samples: &[(f64, Vec<f64>, f64, f64, f64)], c: usize) -> f64 {
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        let (t0, a0, t1, a1) = (w[0].0, w[0].1[c], w[1].0, w[1].1[c]);
        if a0 > 0.0 && a1 <= 0.0 {
            crossings.push(t0 + (t1 - t0) * a0 / (a0 - a1));
        }
    }
    assert!(crossings.len() >= 3, "too few swings: {crossings:?}");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

#[test]
fn universal_pendulum_small_oscillation_period_about_each_axis_matches_closed_form() {
    let m = model(UNIVERSAL);
    let gravity = DVec3::new(0.0, 0.0, -G);
    let theta0 = 0.05;
    let mut periods = Vec::new();
    for (axis, i_com) in [(0, IXX), (1, IYY)] {
        let mut q0 = vec![0.0; 2];
        q0[axis] = theta0;
        let samples = swing(&m, &q0, gravity, 6.0, 1e-3);
        let t = period(&samples, axis);
        let closed = 2.0 * std::f64::consts::PI * ((i_com + MASS * D * D) / (MASS * G * D)).sqrt();
        let expected = closed * (1.0 + theta0 * theta0 / 16.0);
        let rel = (t - expected).abs() / expected;
        // The other rotation is not excited (the axes decouple at the bottom).
        let cross = samples
            .iter()
            .map(|s| s.1[1 - axis].abs())
            .fold(0.0, f64::max);
        let misfit = samples.iter().map(|s| s.4).fold(0.0, f64::max);
        eprintln!(
            "universal pendulum about axis {axis}: period {t:.6} s, closed form {expected:.6} s, relative error {rel:.2e}; other coordinate ≤ {cross:.1e} rad; pose misfit ≤ {misfit:.1e}"
        );
        assert!(rel < 2e-3, "axis {axis}: period {t} vs {expected}");
        assert!(
            cross < 1e-6 * theta0,
            "axis {axis}: other coordinate {cross}"
        );
        assert!(misfit < 1e-9, "axis {axis}: pose misfit {misfit}");
        periods.push(t);
    }
    // The two closed forms differ by 17%: a swapped or spherical mapping cannot pass both.
    assert!((periods[1] / periods[0] - 1.0).abs() > 0.1, "{periods:?}");
}

#[test]
fn a_large_coupled_swing_conserves_energy_and_follows_the_engine_kinematics() {
    for (name, src, q0, gravity) in [
        (
            "universal",
            UNIVERSAL,
            vec![0.8, -0.6],
            DVec3::new(0.0, 0.0, -G),
        ),
        (
            "jcs, abduction locked",
            JCS_LOCKED_MIDDLE,
            vec![0.7, 25f64.to_radians(), -0.9],
            DVec3::new(0.0, -G, 0.0),
        ),
    ] {
        let m = model(src);
        let samples = swing(&m, &q0, gravity, 3.0, 1e-3);
        let e0 = samples[0].2;
        let scale = MASS * G * D;
        let drift = samples.iter().map(|s| (s.2 - e0).abs()).fold(0.0, f64::max) / scale;
        let kinetic_max = samples.iter().map(|s| s.3).fold(0.0, f64::max) / scale;
        let misfit = samples.iter().map(|s| s.4).fold(0.0, f64::max);
        let travel: Vec<f64> = (0..2)
            .map(|c| {
                let (lo, hi) = samples.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
                    (lo.min(s.1[c]), hi.max(s.1[c]))
                });
                hi - lo
            })
            .collect();
        eprintln!(
            "{name}: 3 s coupled swing, max |ΔE|/(m g d) = {drift:.2e}, intermediate body's kinetic energy ≤ {kinetic_max:.1e} m g d, pose misfit ≤ {misfit:.1e}, coordinate travel {travel:.3?} rad"
        );
        assert!(drift < 5e-3, "{name}: energy drift {drift}");
        assert!(
            kinetic_max < 1e-5,
            "{name}: intermediate kinetic energy {kinetic_max}"
        );
        assert!(misfit < 1e-8, "{name}: rapier vs engine pose {misfit}");
        // Both rotations really move (a coupled swing, not a planar one).
        assert!(travel.iter().all(|t| *t > 0.3), "{name}: {travel:?}");
    }
}

/// The closed form of `common::closed_form_accelerations` for this test's two coordinates.
fn closed_form_accelerations(model: &Model, q: &[f64], gravity: DVec3) -> [f64; 2] {
    let rm = RapierModel::new(model, q, &options(1e-4)).unwrap();
    common::closed_form_accelerations(
        model,
        rm.tree(),
        q,
        [rm.free_coordinates[0], rm.free_coordinates[1]],
        gravity,
    )
}

#[test]
fn initial_accelerations_at_a_general_pose_match_the_closed_form_and_the_intermediate_body_is_negligible()
 {
    let gravity = DVec3::new(0.0, 0.0, -G);
    let m = model(UNIVERSAL);
    let q = [0.7, -0.4];
    let expected = closed_form_accelerations(&m, &q, gravity);
    let loads = AppliedLoads {
        gravity,
        ..AppliedLoads::default()
    };
    let error = |fraction: f64| {
        let o = BuildOptions {
            intermediate_mass_fraction: fraction,
            ..options(1e-4)
        };
        let a = paleomech_rapier::initial_accelerations(&m, &q, &loads, &o).unwrap();
        let scale = expected[0].abs().max(expected[1].abs());
        (a.per_coordinate[0] - expected[0])
            .abs()
            .max((a.per_coordinate[1] - expected[1]).abs())
            / scale
    };
    let light = error(BuildOptions::default().intermediate_mass_fraction);
    let heavy = error(0.05);
    eprintln!(
        "universal pendulum at q = {q:?} rad: closed-form q̈ = [{:.5}, {:.5}] rad/s²; relative error with the default intermediate body (10⁻⁶ of the bob) {light:.2e}, with a 5% one {heavy:.2e}",
        expected[0], expected[1]
    );
    assert!(light < 1e-6, "{light}");
    // The check is sensitive to the intermediate body: a heavy one shows.
    assert!(heavy > 1e-3, "{heavy}");
}

#[test]
fn two_rotations_about_one_axis_are_refused() {
    let src = r#"
model("degenerate");
let bob = body("bob", #{ mass: 1.0, com: [0.0, -0.5, 0.0], inertia: [0.01, 0.01, 0.01, 0.0, 0.0, 0.0] });
joint("twice", #{ type: "custom", parent: "ground", child: bob,
    coordinates: [#{ name: "a" }, #{ name: "b" }],
    transform: #{ rotation1: #{ axis: [0.0, 0.0, 1.0], coordinate: "a" },
                  rotation2: #{ axis: [0.0, 0.0, 1.0], coordinate: "b" } } });
"#;
    let scene = load_scene_source(Path::new("d.rhai"), Path::new("."), src).expect("scene");
    let err = RapierModel::new(&scene.model, &[0.0, 0.0], &options(1e-3))
        .err()
        .expect("a degenerate two-rotation joint is refused");
    assert!(err.to_string().contains("share one axis"), "{err}");
}
