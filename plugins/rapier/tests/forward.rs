//! Closed-form and equilibrium checks of the rapier forward dynamics.

use std::path::Path;

use glam::DVec3;
use paleomech_engine::model::Model;
use paleomech_engine::optimize::max_load;
use paleomech_engine::optimize::{StaticOptOptions, solve_static};
use paleomech_engine::optimize::{StudySpec, combination_problem};
use paleomech_engine::paths::PathModel;
use paleomech_engine::scene::{load_scene, load_scene_source};
use paleomech_rapier::{
    BuildOptions, HeldActuation, JointMapping, RapierModel, generalised_forces,
    initial_accelerations, replay,
};

const G: f64 = 9.81;
const MASS: f64 = 2.0;
const D: f64 = 0.5;
const I_COM: f64 = 0.002;

const PENDULUM: &str = r#"
model("pendulum");
let bob = body("bob", #{ mass: 2.0, com: [0.0, -0.5, 0.0], inertia: [0.002, 0.002, 0.002, 0.0, 0.0, 0.0] });
joint("hinge", #{ type: "pin", parent: "ground", child: bob,
    coordinates: [#{ name: "swing", range_deg: [-180.0, 180.0] }] });
"#;

fn pendulum() -> Model {
    load_scene_source(Path::new("pendulum.rhai"), Path::new("."), PENDULUM)
        .expect("pendulum scene")
        .model
}

fn no_limits(dt: f64) -> BuildOptions {
    BuildOptions {
        dt,
        limits: false,
        ..BuildOptions::default()
    }
}

/// Simulates the pendulum from rest at `theta0` for `duration`; returns (t, θ, E) samples.
fn swing(theta0: f64, duration: f64, dt: f64) -> Vec<(f64, f64, f64)> {
    let model = pendulum();
    let mut rm = RapierModel::new(&model, &[theta0], &no_limits(dt)).unwrap();
    assert_eq!(rm.joints[0].mapping, JointMapping::Revolute);
    let gravity = DVec3::new(0.0, -G, 0.0);
    rm.world.gravity = gravity;
    let mut out = vec![(
        0.0,
        rm.joint_coordinate(0).unwrap(),
        rm.mechanical_energy(gravity),
    )];
    let steps = (duration / dt).round() as usize;
    for s in 1..=steps {
        rm.step();
        out.push((
            s as f64 * dt,
            rm.joint_coordinate(0).unwrap(),
            rm.mechanical_energy(gravity),
        ));
    }
    out
}

#[test]
fn pendulum_small_amplitude_period_matches_closed_form() {
    let theta0 = 0.05;
    let samples = swing(theta0, 6.0, 1e-3);
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        let ((t0, a0, _), (t1, a1, _)) = (w[0], w[1]);
        if a0 > 0.0 && a1 <= 0.0 {
            crossings.push(t0 + (t1 - t0) * a0 / (a0 - a1));
        }
    }
    assert!(crossings.len() >= 3, "too few swings: {crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let i_pivot = I_COM + MASS * D * D;
    let closed = 2.0 * std::f64::consts::PI * (i_pivot / (MASS * G * D)).sqrt();
    // Finite-amplitude correction of the exact period: 1 + θ0²/16 (1.6e-4 here).
    let expected = closed * (1.0 + theta0 * theta0 / 16.0);
    let rel = (period - expected).abs() / expected;
    eprintln!(
        "pendulum: period {period:.6} s, closed form {closed:.6} s (amplitude-corrected {expected:.6} s), relative error {rel:.2e}"
    );
    assert!(rel < 0.01, "period {period} vs {expected}");
}

#[test]
fn pendulum_free_swing_conserves_energy() {
    let samples = swing(1.0, 5.0, 1e-3);
    let e0 = samples[0].2;
    let scale = MASS * G * D; // J: the potential-energy scale of the swing
    let drift = samples.iter().map(|s| (s.2 - e0).abs()).fold(0.0, f64::max) / scale;
    let min_angle = samples.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    eprintln!(
        "pendulum: 1 rad free swing over 5 s, max |ΔE|/(m g d) = {drift:.2e}, lowest angle {min_angle:.4} rad"
    );
    assert!(drift < 5e-3, "energy drift {drift}");
    // No damping: it swings back to (nearly) −1 rad.
    assert!(min_angle < -0.99, "{min_angle}");
}

fn minimal_study() -> (Model, StudySpec) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/examples/minimal_study");
    let scene = load_scene(&dir).expect("minimal study scene");
    (scene.model, scene.study.expect("a study"))
}

#[test]
fn minimal_study_model_maps_every_joint() {
    let (model, _) = minimal_study();
    let q = model.default_coordinates();
    let rm = RapierModel::new(&model, &q, &BuildOptions::default()).unwrap();
    let kinds: Vec<_> = rm
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.mapping))
        .collect();
    assert!(kinds.contains(&("root", JointMapping::Free)));
    assert!(kinds.contains(&("hip", JointMapping::Spherical)));
    assert!(kinds.contains(&("knee", JointMapping::Revolute)));
    assert!(kinds.contains(&("ankle", JointMapping::Revolute)));
    // Rapier's bodies sit at the engine's poses.
    let engine = rm.tree().poses(&rm.q0);
    for (a, b) in rm.body_poses().iter().zip(&engine) {
        assert!((a.translation - b.translation).length() < 1e-12);
        assert!((a.matrix3 - b.matrix3).abs_diff_eq(glam::DMat3::ZERO, 1e-12));
    }
}

/// Initial-acceleration tolerance of a correct SO solution (rad/s² or m/s²).
const EQUILIBRIUM_TOLERANCE: f64 = 1e-3;

/// The actuation with its strongest muscle switched off (a deliberately wrong solution), and
/// that muscle's index.
fn without_strongest_muscle(held: &HeldActuation) -> (usize, HeldActuation) {
    let off = (0..held.muscle_forces.len())
        .max_by(|a, b| held.muscle_forces[*a].total_cmp(&held.muscle_forces[*b]))
        .expect("at least one muscle");
    let mut broken = held.clone();
    broken.muscle_forces[off] = 0.0;
    (off, broken)
}

#[test]
fn static_optimisation_at_80_percent_is_an_equilibrium_and_a_dropped_muscle_is_not() {
    let (model, spec) = minimal_study();
    let (problem, q) = combination_problem(&model, &spec, 0, 0).unwrap();
    let lambda_star = max_load(&problem).unwrap().load_factor;
    let sol = solve_static(&problem, 0.8 * lambda_star, &StaticOptOptions::default()).unwrap();
    let paths = PathModel::new(&model).unwrap();
    let held = HeldActuation::from_solution(&model, &spec, &problem, &sol).unwrap();
    let loads = held.loads(&model, &paths, &q);
    let options = BuildOptions {
        dt: 1e-4,
        ..BuildOptions::default()
    };

    // Engine-side virtual work of exactly the loads rapier gets.
    let q_gen = generalised_forces(&model, paths.tree(), &q, &loads);
    let engine_residual = q_gen.iter().fold(0.0_f64, |m, v| m.max(v.abs()));

    let ok = initial_accelerations(&model, &q, &loads, &options).unwrap();
    eprintln!(
        "minimal_study: λ* = {lambda_star:.4} BW, replay at λ = {:.4} BW; SO residual {:.2e}; engine Σ Q of the applied loads {engine_residual:.2e} N·m",
        sol.load_factor, sol.max_abs_residual
    );
    eprintln!(
        "  correct: max |q̈| = {:.3e} ({}), rapier coords {:.3e}, mapping misfit {:.1e}",
        ok.max_abs, ok.max_coordinate, ok.rapier_max_abs, ok.mapping_misfit
    );
    for (c, a) in model.coordinates.iter().zip(&ok.per_coordinate) {
        eprintln!("    {:>16}: {a:+.3e}", c.name);
    }
    assert!(engine_residual < 1e-6, "{q_gen:?}");
    assert!(
        ok.max_abs < EQUILIBRIUM_TOLERANCE,
        "{:?}",
        ok.per_coordinate
    );

    // Switch off the strongest muscle.
    let (off, broken) = without_strongest_muscle(&held);
    let bad_loads = broken.loads(&model, &paths, &q);
    let bad = initial_accelerations(&model, &q, &bad_loads, &options).unwrap();
    eprintln!(
        "  '{}' off (F was {:.1} N): max |q̈| = {:.3e} ({})",
        model.muscles[off].name, sol.muscle_forces[off], bad.max_abs, bad.max_coordinate
    );
    for (c, a) in model.coordinates.iter().zip(&bad.per_coordinate) {
        eprintln!("    {:>16}: {a:+.3e}", c.name);
    }
    // Every coordinate the muscle crosses (non-zero moment arm) accelerates clearly.
    let crossed: Vec<usize> = problem
        .coordinates
        .iter()
        .enumerate()
        .filter(|(row, _)| problem.moment_arms[*row][off].abs() > 1e-4)
        .map(|(_, name)| model.coordinate_index(name).unwrap())
        .collect();
    assert!(!crossed.is_empty());
    for k in crossed {
        assert!(
            bad.per_coordinate[k].abs() > 1000.0 * EQUILIBRIUM_TOLERANCE,
            "{}: {}",
            model.coordinates[k].name,
            bad.per_coordinate[k]
        );
    }

    // Drift over 50 ms with the actuation held.
    let good_replay = replay(&model, &q, &held, 0.05, &options).unwrap();
    let bad_replay = replay(&model, &q, &broken, 0.05, &options).unwrap();
    eprintln!(
        "  drift after 50 ms: correct {:.3e}° / {:.3e} m, broken {:.3e}° / {:.3e} m",
        good_replay.max_rotational_drift_deg,
        good_replay.max_translational_drift_m,
        bad_replay.max_rotational_drift_deg,
        bad_replay.max_translational_drift_m
    );
    assert!(good_replay.max_rotational_drift_deg < 0.01);
    assert!(bad_replay.max_rotational_drift_deg > 1.0);
}

#[test]
fn plugin_replays_the_ticks_static_optimisation() {
    use paleomech_engine::ecs::{LoadCase, Sim};
    use paleomech_engine::optimize::run_study;
    use paleomech_rapier::{ForwardDynamics, ForwardDynamicsPlugin};

    let (model, spec) = minimal_study();
    let study = run_study(&model, &spec).unwrap();
    let c = &study.combinations[0];
    let mut sim = Sim::from_model(model.clone()).unwrap();
    sim.add_plugin(ForwardDynamicsPlugin {
        options: BuildOptions {
            dt: 1e-4,
            ..BuildOptions::default()
        },
        duration: 0.0,
    });
    for (name, v) in &c.coordinates {
        assert!(sim.set_coordinate(name, *v));
    }
    sim.world.insert_resource(LoadCase {
        contact_body: model.body_index(&spec.contact_body).unwrap(),
        contact_point: spec.contact_point,
        load_factor: 0.8 * c.max_vertical_grf_bw.unwrap(),
        gravity: spec.gravity,
        reserves: spec.reserves.clone(),
        fmax: None,
    });
    sim.tick();
    let fd = sim.world.resource::<ForwardDynamics>();
    let replay = fd.last.clone().expect("ran").expect("replayed");
    eprintln!(
        "plugin: max |q̈| = {:.3e} ({})",
        replay.initial.max_abs, replay.initial.max_coordinate
    );
    assert!(replay.initial.max_abs < EQUILIBRIUM_TOLERANCE);
}

/// The loads handed to rapier for the ostrich's SO solution at 0.8 λ* (muscle point forces along
/// the paths, the moving-point term of R_FCM, reserves, gravity, GRF) balance every unlocked
/// coordinate in the engine's own virtual work: without the moving-point term R_knee_angle is
/// left with −48.6 N·m.
#[test]
fn ostrich_replay_loads_balance_every_unlocked_coordinate() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = paleomech_engine::scene::load_scene_with(
        &root.join("scenes/ostrich"),
        Some(std::rc::Rc::new(paleomech_osim::OsimSceneIo)),
    )
    .unwrap();
    let (model, spec) = (scene.model, scene.study.unwrap());
    let (problem, q) = combination_problem(&model, &spec, 0, 0).unwrap();
    let lambda_star = max_load(&problem).unwrap().load_factor;
    let sol = solve_static(&problem, 0.8 * lambda_star, &StaticOptOptions::default()).unwrap();
    let paths = PathModel::new(&model).unwrap();
    let held = HeldActuation::from_solution(&model, &spec, &problem, &sol).unwrap();
    let loads = held.loads(&model, &paths, &q);
    let q_gen = generalised_forces(&model, paths.tree(), &q, &loads);
    for (c, v) in model.coordinates.iter().zip(&q_gen) {
        if !c.locked {
            assert!(v.abs() < 1e-6, "{}: {v} N·m unbalanced", c.name);
        }
    }
    let k = model.coordinate_index("R_knee_angle").unwrap();
    let results = paths.evaluate(&q, &mut paleomech_engine::paths::WrapHistory::new(&paths));
    let poses = paths.tree().poses(&q);
    let moving = paleomech_rapier::moving_point_generalised_forces(
        &model,
        &results,
        &sol.muscle_forces,
        &poses,
        &q,
    );
    assert!(
        moving[k].abs() > 10.0,
        "R_FCM's moving-point term: {}",
        moving[k]
    );

    // The replay itself: the correct solution is an equilibrium, the strongest muscle switched
    // off is not.
    let options = BuildOptions {
        dt: 1e-4,
        ..BuildOptions::default()
    };
    // The swing leg's 2-DOF ankle (L_ankle_angle, L_ankle_abduction) is two hinges in series.
    let rm = RapierModel::new(&model, &q, &options).unwrap();
    let ankle = rm.joints.iter().find(|j| j.name == "L_ankle").unwrap();
    assert_eq!(ankle.mapping, JointMapping::RevoluteChain);
    let named = |k: usize| model.coordinates[k].name.as_str();
    assert_eq!(
        (named(ankle.dof.unwrap().0), named(ankle.inner.unwrap().0)),
        ("L_ankle_angle", "L_ankle_abduction")
    );
    let ok = initial_accelerations(&model, &q, &loads, &options).unwrap();
    assert!(
        ok.max_abs < EQUILIBRIUM_TOLERANCE,
        "{} at {}",
        ok.max_abs,
        ok.max_coordinate
    );
    let (off, broken) = without_strongest_muscle(&held);
    let bad_loads = broken.loads(&model, &paths, &q);
    let bad = initial_accelerations(&model, &q, &bad_loads, &options).unwrap();
    assert!(
        bad.max_abs > 1.0,
        "{} off: {}",
        model.muscles[off].name,
        bad.max_abs
    );
}

/// The replay's trajectory (for the `replay_time` recording): the pendulum released at θ0 under
/// gravity alone follows θ(t) ≈ θ0 + ½·α·t² over 50 ms, α = −m g d sin θ0 / I_pivot, and its last
/// sample is the reported drift.
#[test]
fn replay_trajectory_follows_the_released_pendulum() {
    let model = pendulum();
    let theta0 = 0.4;
    let held = HeldActuation {
        gravity: DVec3::new(0.0, -G, 0.0),
        grf: None,
        muscle_forces: vec![],
        reserves: vec![],
    };
    let r = replay(&model, &[theta0], &held, 0.05, &no_limits(5e-4)).unwrap();
    assert_eq!(r.trajectory.len(), 101);
    let (t_end, q_end) = r.trajectory.last().unwrap();
    assert!((t_end - 0.05).abs() < 1e-12);
    assert!((q_end[0] - theta0 - r.drift[0]).abs() < 1e-12);
    let alpha = -MASS * G * D * theta0.sin() / (I_COM + MASS * D * D);
    let mut worst = 0.0_f64;
    for (t, q) in &r.trajectory {
        let expected = theta0 + 0.5 * alpha * t * t;
        worst = worst.max((q[0] - expected).abs());
    }
    let scale = 0.5 * alpha.abs() * 0.05 * 0.05;
    eprintln!(
        "replay trajectory: max |θ − (θ0 + ½αt²)| = {worst:.2e} rad of a {scale:.2e} rad swing"
    );
    assert!(worst < 0.02 * scale, "{worst} vs swing {scale}");
}
