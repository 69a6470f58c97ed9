//! Differential test: Paleomech's static optimisation on the Rankin et al. (2016) ostrich of
//! `scenes/ostrich/scene.rhai` (posture 0 "midstance_run", strength variant 0 "original") at a
//! sub-maximal load, λ = 1 (vertical GRF = 1 BW, ordinary gravity g = 9.81 m/s²), against
//! OpenSim 4.6's `StaticOptimization` (activation exponent 2, `use_muscle_physiology = false`,
//! so muscle force = a·Fmax).
//!
//! The oracle is written by `plugins/osim/tests/opensim/static_opt_oracle.py`, which builds the
//! same problem in OpenSim (see its docstring: gravity 9.81, GRF as a PrescribedForce on R_pes at
//! the scene's body-fixed point, reserves as CoordinateActuators with optimal force 1, the model's
//! own CoordinateActuators removed) and solves the posture itself (same motion frame, same balance
//! algorithm with OpenSim's kinematics); this test checks that both poses agree first.
//!
//! ```text
//! python plugins/osim/tests/opensim/static_opt_oracle.py --repo . --out /tmp/oracles/ostrich_static_opt.json
//! PALEOMECH_OPENSIM_ORACLES=/tmp/oracles cargo test -p paleomech --test ostrich_static_opt -- --nocapture
//! ```
//!
//! Without `PALEOMECH_OPENSIM_ORACLES` the test is skipped, except under `CI=true`, where it fails.
//!
//! What is compared, and to what tolerance:
//!
//! 1. The optimisation: Paleomech's problem (its pose, gravity + GRF generalised forces, Fmax,
//!    reserves, bounds) with OpenSim's `computeMomentArm` moment arms, solved by `solve_static`,
//!    against OpenSim's activations: **1e-3** (recorded 2026-12-15: 5.5e-6 with clarabel; 7.0e-8
//!    since 2026-12-18 with the exact QP of docs/algorithms.md §A10b). The pose (< 1e-6)
//!    and the applied generalised forces (OpenSim inverse dynamics, < 1e-9 relative) are checked
//!    equal first.
//! 2. End to end, Paleomech's own moment arms: recorded 3.26e-2 (R_ILFBa; 1.76e-2, R_IC, before
//!    the MTP reserve was costed (τ/738)² as OpenSim's bounded CoordinateActuator instead of τ²:
//!    the cheaper reserve redistributes the same moment-arm difference); **not** held to 1e-3,
//!    only guarded against getting worse ([`KNOWN_END_TO_END`]). The cause is the moment arms,
//!    not the optimiser: (a) R_FCM about R_knee_angle, Paleomech −0.02882 m = OpenSim's own
//!    −dL/dq (finite differences of `getLength`), OpenSim's `computeMomentArm` −0.00944 m. R_FCM
//!    runs pelvis point → MovingPathPoint on the pelvis (moving with R_knee_angle) → moving
//!    point on the femur → tibiotarsus; OpenSim's `GeometryPath::addInEquivalentForces` skips
//!    segments whose two points are on the same body, so the moving pelvis point's motion along
//!    the first segment (u₀₁·∂p₁/∂q = 0.019377 m, exactly the difference) never reaches the knee:
//!    OpenSim's moment arm and the force its dynamics (and StaticOptimization) apply both lack
//!    it. (b) Wrapping: R_ILFBa/p (torus + cylinder) differ by up to 5e-4 m (R_knee_varus),
//!    within the ostrich disagreements recorded by `plugins/osim/tests/differential.rs`. With
//!    only (a) taken from OpenSim the activations differ by 5.8e-8 (R_AMB1; 1.18e-3 with the old
//!    reserve cost), guarded by [`KNOWN_AFTER_MOVING_POINT`].
//!
//! Activation bounds: the model sets `minimum_activation` = `min_control` = 0.02 on every muscle
//! (not OpenSim's default 0.01 of [`ActivationBounds::OPENSIM`]); OpenSim's StaticOptimization
//! bounds each activation by the muscle's min/max control, so the bounds used here are the ones
//! the oracle reports (checked to be the same for every muscle).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use paleomech_engine::optimize::combination_problem;
use paleomech_engine::optimize::{ActivationBounds, StaticProblem};
use paleomech_engine::optimize::{StaticOptOptions, solve_static};
use paleomech_engine::scene::load_scene_with;
use serde_json::Value;

/// Largest allowed |a_Paleomech − a_OpenSim| per muscle.
const ACTIVATION_TOLERANCE: f64 = 1e-3;
/// Largest allowed |q_Paleomech − q_OpenSim| per coordinate (rad or m).
const POSE_TOLERANCE: f64 = 1e-6;
/// (muscle, coordinate) whose OpenSim moment arm misses a MovingPathPoint term (module docs).
const OPENSIM_MOVING_POINT_DEFECT: [(&str, &str); 1] = [("R_FCM", "R_knee_angle")];
/// Recorded end-to-end max |Δa| (2026-12-17, OpenSim 4.6, MTP reserve cost (τ/738)²): 3.26e-2
/// (R_ILFBa); guard at 3.5e-2. With OpenSim's R_FCM knee moment arm it falls to 5.8e-8, so the
/// whole difference is that moment arm (module docs).
const KNOWN_END_TO_END: f64 = 3.5e-2;
/// Recorded max |Δa| with only the MovingPathPoint entry taken from OpenSim: 5.8e-8 (R_AMB1;
/// 1.18e-3, R_EDL, with the MTP reserve costed τ²), from the remaining wrap moment-arm
/// differences; guard at 1.5e-3.
const KNOWN_AFTER_MOVING_POINT: f64 = 1.5e-3;
/// Gravity of the oracle (m/s²); must equal the scene's `StudySpec.gravity`.
const ORACLE_GRAVITY: f64 = 9.81;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The oracle file, or None (skip) when `PALEOMECH_OPENSIM_ORACLES` is unset outside CI.
fn oracle_path() -> Option<PathBuf> {
    match std::env::var_os("PALEOMECH_OPENSIM_ORACLES") {
        Some(dir) => Some(PathBuf::from(dir).join("ostrich_static_opt.json")),
        None => {
            if std::env::var("CI").is_ok_and(|v| v == "true") {
                panic!(
                    "CI=true but PALEOMECH_OPENSIM_ORACLES is not set: generate the oracle with \
                     `python plugins/osim/tests/opensim/static_opt_oracle.py --repo . --out \
                     DIR/ostrich_static_opt.json` (OpenSim 4.6) and set PALEOMECH_OPENSIM_ORACLES=DIR"
                );
            }
            eprintln!(
                "skipping ostrich_static_opt: PALEOMECH_OPENSIM_ORACLES is not set (see the \
                 module docs to generate the OpenSim oracle)"
            );
            None
        }
    }
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("oracle: {what} is not a number: {v}"))
}

fn table(oracle: &Value, key: &str) -> BTreeMap<String, f64> {
    oracle[key]
        .as_object()
        .unwrap_or_else(|| panic!("oracle: '{key}' is not an object"))
        .iter()
        .map(|(k, v)| (k.clone(), num(v, &format!("{key}.{k}"))))
        .collect()
}

#[test]
fn static_optimisation_matches_opensim_at_one_body_weight() {
    let Some(path) = oracle_path() else {
        return;
    };
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the oracle {}: {e}", path.display()));
    let oracle: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()));

    let scene = load_scene_with(
        &root().join("scenes/ostrich"),
        Some(Rc::new(paleomech_osim::OsimSceneIo)),
    )
    .unwrap_or_else(|e| panic!("cannot load scenes/ostrich: {e:?}"));
    let spec = scene
        .study
        .as_ref()
        .expect("the ostrich scene declares a study");
    let model = &scene.model;

    // The two set-ups must describe the same problem before the answers are compared.
    assert_eq!(
        spec.gravity, ORACLE_GRAVITY,
        "the scene's gravity differs from the oracle's"
    );
    assert_eq!(num(&oracle["gravity"], "gravity"), ORACLE_GRAVITY);
    assert_eq!(num(&oracle["load_factor"], "load_factor"), 1.0);
    assert_eq!(
        oracle["grf_body"].as_str(),
        Some(spec.contact_body.as_str())
    );
    let p = &oracle["grf_point"];
    let point = [0, 1, 2].map(|i| num(&p[i], "grf_point"));
    assert_eq!(point, spec.contact_point.to_array(), "GRF point differs");
    let mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let osim_mass = num(&oracle["total_mass"], "total_mass");
    assert!(
        (mass - osim_mass).abs() < 1e-9,
        "total mass {mass} vs OpenSim {osim_mass}"
    );

    let (mut problem, q) = combination_problem(model, spec, 0, 0)
        .unwrap_or_else(|e| panic!("combination_problem(0, 0): {e}"));

    // Pose: Paleomech's solved posture against the one OpenSim's script solved.
    let osim_q = table(&oracle, "coordinates");
    assert_eq!(osim_q.len(), model.coordinates.len(), "coordinate count");
    let mut max_dq: (f64, &str) = (0.0, "");
    for (c, v) in model.coordinates.iter().zip(&q) {
        let o = *osim_q
            .get(&c.name)
            .unwrap_or_else(|| panic!("oracle lacks coordinate {}", c.name));
        let d = (v - o).abs();
        if d > max_dq.0 {
            max_dq = (d, &c.name);
        }
        assert!(
            d < POSE_TOLERANCE,
            "coordinate {}: Paleomech {v:.12} vs OpenSim {o:.12} (|Δ| = {d:e})",
            c.name
        );
    }
    println!("pose: max |Δq| = {:.3e} ({})", max_dq.0, max_dq.1);

    // Activation bounds: OpenSim's are each muscle's min/max control (0.02..1 in this model).
    let min_control = table(&oracle, "min_control");
    let max_control = table(&oracle, "max_control");
    let lo = min_control.values().copied().fold(f64::NAN, f64::min);
    let hi = max_control.values().copied().fold(f64::NAN, f64::max);
    assert!(
        min_control.values().all(|v| *v == lo) && max_control.values().all(|v| *v == hi),
        "OpenSim's muscles have different control bounds: {min_control:?} {max_control:?}"
    );
    assert_eq!(hi, ActivationBounds::OPENSIM.max);
    if lo != ActivationBounds::OPENSIM.min {
        println!(
            "note: the model's muscles have min_control {lo} (ActivationBounds::OPENSIM has {}); \
             using {lo}..{hi} like OpenSim",
            ActivationBounds::OPENSIM.min
        );
    }
    problem.activation_bounds = ActivationBounds {
        min: lo,
        ..ActivationBounds::OPENSIM
    };

    // Fmax: the model's, in both.
    let fmax = table(&oracle, "fmax");
    for (m, f) in problem.muscles.iter().zip(&problem.fmax) {
        let o = fmax[m];
        assert!((f - o).abs() <= 1e-9 * o, "Fmax of {m}: {f} vs OpenSim {o}");
    }

    // The problem's data: moment arms and applied (gravity + GRF) generalised forces, against
    // OpenSim's computeMomentArm and inverse dynamics at the same pose.
    let osim_arms = &oracle["moment_arms"];
    let osim_applied = table(&oracle, "applied_generalised_force");
    assert_eq!(
        osim_applied.len(),
        problem.coordinates.len(),
        "unlocked coordinates differ: Paleomech {:?}, OpenSim {:?}",
        problem.coordinates,
        osim_applied.keys()
    );
    let mut max_dr: (f64, String) = (0.0, String::new());
    let mut max_dload: (f64, &str) = (0.0, "");
    for (j, c) in problem.coordinates.iter().enumerate() {
        let row = osim_arms[c]
            .as_array()
            .unwrap_or_else(|| panic!("oracle lacks moment arms about {c}"));
        for (i, m) in problem.muscles.iter().enumerate() {
            let d = (problem.moment_arms[j][i] - num(&row[i], "moment arm")).abs();
            if d > 1e-4 {
                println!(
                    "moment arm of {m} about {c}: Paleomech {:.6} m, OpenSim {:.6} m",
                    problem.moment_arms[j][i],
                    num(&row[i], "moment arm")
                );
            }
            if d > max_dr.0 {
                max_dr = (d, format!("{m} about {c}"));
            }
        }
        let d = (problem.tau_per_load[j] - osim_applied[c]).abs();
        if d > max_dload.0 {
            max_dload = (d, c);
        }
    }
    println!(
        "max |Δ moment arm| = {:.3e} m ({}), max |Δ applied τ| = {:.3e} N·m ({})",
        max_dr.0, max_dr.1, max_dload.0, max_dload.1
    );

    assert!(
        max_dload.0 <= 1e-9 * (1.0 + osim_applied.values().fold(0.0_f64, |a, v| a.max(v.abs()))),
        "gravity + GRF generalised force of {} differs from OpenSim's by {:e} N·m",
        max_dload.1,
        max_dload.0
    );

    let osim_a = table(&oracle, "activations");
    let osim_tau = table(&oracle, "reserve_forces");
    assert_eq!(osim_a.len(), problem.muscles.len(), "muscle count");

    // (1) The optimisation itself: Paleomech's problem with OpenSim's moment arms (everything
    // else is Paleomech's own and was checked equal above). Isolates the solver, the cost, the
    // bounds and the reserve encoding from the path geometry. This is the 1e-3 check.
    let mut with_osim_arms = problem.clone();
    for (j, c) in problem.coordinates.iter().enumerate() {
        for i in 0..problem.muscles.len() {
            with_osim_arms.moment_arms[j][i] = num(&osim_arms[c][i], "moment arm");
        }
    }
    let same_arms = compare(&with_osim_arms, &osim_a, &osim_tau, "OpenSim's moment arms");
    // (2) End to end: Paleomech's own moment arms.
    let own_arms = compare(&problem, &osim_a, &osim_tau, "Paleomech's moment arms");
    // (3) Paleomech's moment arms except where OpenSim's differ by its MovingPathPoint defect:
    // what is left is the wrapping differences (R_ILFBa/p torus + cylinder, ≤ 5e-4 m here).
    let mut mmp = problem.clone();
    for (m, c) in OPENSIM_MOVING_POINT_DEFECT {
        let j = problem
            .coordinates
            .iter()
            .position(|x| x == c)
            .expect("coordinate");
        let i = problem.muscles.iter().position(|x| x == m).expect("muscle");
        mmp.moment_arms[j][i] = num(&osim_arms[c][i], "moment arm");
    }
    let mmp_arms = compare(
        &mmp,
        &osim_a,
        &osim_tau,
        "Paleomech's moment arms but OpenSim's for R_FCM about R_knee_angle",
    );

    println!(
        "\nOpenSim: {} s in all, StaticOptimization {} s; {}",
        oracle["seconds"], oracle["so_seconds"], oracle["opensim_version"]
    );
    println!(
        "max |Δa|: (1) OpenSim's moment arms {:.3e} ({}); (2) Paleomech's {:.3e} ({}); \
         (3) Paleomech's but R_FCM/R_knee_angle as OpenSim {:.3e} ({}); max |Δ moment arm| \
         {:.3e} m ({})",
        same_arms.0,
        same_arms.1,
        own_arms.0,
        own_arms.1,
        mmp_arms.0,
        mmp_arms.1,
        max_dr.0,
        max_dr.1
    );
    assert!(
        same_arms.0 <= ACTIVATION_TOLERANCE,
        "with OpenSim's moment arms, the activation of {} differs from OpenSim's by {:e} > \
         {ACTIVATION_TOLERANCE:e}",
        same_arms.1,
        same_arms.0
    );
    // The end-to-end difference is NOT held to 1e-3 (see the module docs): it is a recorded
    // known disagreement caused by the moment arms, and fails only if it gets worse.
    assert!(
        own_arms.0 <= KNOWN_END_TO_END,
        "with Paleomech's moment arms, the activation of {} differs from OpenSim's by {:e}, more \
         than the recorded {KNOWN_END_TO_END:e} (moment arms differ by up to {:e} m, {})",
        own_arms.1,
        own_arms.0,
        max_dr.0,
        max_dr.1
    );
    assert!(
        mmp_arms.0 <= KNOWN_AFTER_MOVING_POINT,
        "with Paleomech's moment arms but OpenSim's for the MovingPathPoint muscle, the \
         activation of {} differs from OpenSim's by {:e} > recorded {KNOWN_AFTER_MOVING_POINT:e}",
        mmp_arms.1,
        mmp_arms.0
    );
}

/// Solves `problem` at λ = 1 and compares with OpenSim's activations and reserve forces; prints
/// a table and returns (max |Δa|, muscle).
fn compare(
    problem: &StaticProblem,
    osim_a: &BTreeMap<String, f64>,
    osim_tau: &BTreeMap<String, f64>,
    label: &str,
) -> (f64, String) {
    let solution = solve_static(problem, 1.0, &StaticOptOptions::default())
        .unwrap_or_else(|e| panic!("solve_static at λ = 1 ({label}): {e}"));
    println!(
        "\n== {label}: Paleomech status {}, max |residual| {:.2e} N·m, objective {:.6}",
        solution.solver_status, solution.max_abs_residual, solution.objective
    );
    println!(
        "{:<10} {:>10} {:>10} {:>10}",
        "muscle", "Paleomech", "OpenSim", "Δ"
    );
    let mut max_da: (f64, String) = (0.0, String::new());
    for (m, a) in problem.muscles.iter().zip(&solution.activations) {
        let o = *osim_a
            .get(m)
            .unwrap_or_else(|| panic!("oracle lacks muscle {m}"));
        let d = a - o;
        println!("{m:<10} {a:>10.6} {o:>10.6} {d:>10.2e}");
        if d.abs() > max_da.0 {
            max_da = (d.abs(), m.clone());
        }
    }
    let mut max_dtau: (f64, &str) = (0.0, "");
    for (r, t) in problem.reserves.iter().zip(&solution.reserve_forces) {
        let o = *osim_tau
            .get(&r.name)
            .unwrap_or_else(|| panic!("oracle lacks reserve {}", r.name));
        if (t - o).abs() > max_dtau.0 {
            max_dtau = ((t - o).abs(), &r.name);
        }
    }
    // OpenSim's answer judged by this problem: its equilibrium residual (a problem that differs
    // shows here) and its objective (an optimiser that stopped early shows here).
    let a_o: Vec<f64> = problem.muscles.iter().map(|m| osim_a[m]).collect();
    let tau_o: Vec<f64> = problem.reserves.iter().map(|r| osim_tau[&r.name]).collect();
    let res_o = problem
        .equilibrium_residual(&a_o, &tau_o, 1.0)
        .expect("sizes checked above");
    let (worst_row, worst_res) = res_o.iter().enumerate().fold((0, 0.0_f64), |acc, (j, r)| {
        if r.abs() > acc.1 { (j, r.abs()) } else { acc }
    });
    let reserve_cost = |tau: &[f64]| -> f64 {
        problem
            .reserves
            .iter()
            .zip(tau)
            .map(|(r, t)| r.cost_weight * (t / r.optimal_force).powi(2))
            .sum()
    };
    let muscle_cost = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>();
    println!(
        "max |Δa| = {:.3e} ({}), max |Δτ_reserve| = {:.3e} ({}); OpenSim's answer in this \
         problem: max |residual| {worst_res:.3e} ({}), Σa² {:.6} (Paleomech {:.6}), reserve \
         cost {:.6} (Paleomech {:.6})",
        max_da.0,
        max_da.1,
        max_dtau.0,
        max_dtau.1,
        problem.coordinates[worst_row],
        muscle_cost(&a_o),
        muscle_cost(&solution.activations),
        reserve_cost(&tau_o),
        solution.reserve_cost
    );
    max_da
}
