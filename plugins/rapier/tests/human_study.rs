//! The forward-dynamics check of the human validation study (`scenes/human`, Rajagopal et al.
//! 2016): its walker knees (one coordinate turning and translating the tibia through splines)
//! become revolutes about their instantaneous screw axes and its patellae (coupled to the knee
//! angle) are welded with their loads passed on to the knee, so the model builds in rapier; the
//! static-optimisation solution at 80% of λ* is then an equilibrium in rapier, for both strength
//! variants, and the strongest muscle switched off is not.

use paleomech_engine::model::Model;
use paleomech_engine::optimize::max_load;
use paleomech_engine::optimize::{StaticOptOptions, solve_static};
use paleomech_engine::optimize::{StudySpec, combination_problem};
use paleomech_engine::paths::PathModel;
use paleomech_rapier::{
    BuildOptions, HeldActuation, JointMapping, RapierModel, generalised_forces,
    initial_accelerations, replay,
};

/// Initial-acceleration tolerance of a correct SO solution (rad/s² or m/s²), as for the ostrich.
const EQUILIBRIUM_TOLERANCE: f64 = 1e-3;

fn human() -> (Model, StudySpec) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = paleomech_engine::scene::load_scene_with(
        &root.join("scenes/human"),
        Some(std::rc::Rc::new(paleomech_osim::OsimSceneIo)),
    )
    .expect("human scene");
    (scene.model, scene.study.expect("a study"))
}

#[test]
fn the_walker_knees_map_onto_revolutes_about_their_screw_axes() {
    let (model, spec) = human();
    let (_, q) = combination_problem(&model, &spec, 0, 0).unwrap();
    let rm = RapierModel::new(&model, &q, &BuildOptions::default()).unwrap();
    let joint = |name: &str| rm.joints.iter().find(|j| j.name == name).unwrap();
    for (name, knee) in [
        ("walker_knee_r", "knee_angle_r"),
        ("walker_knee_l", "knee_angle_l"),
    ] {
        let j = joint(name);
        assert_eq!(j.mapping, JointMapping::FrozenScrewAxisRevolute, "{name}");
        let s = j.screw.unwrap();
        let k = model.coordinate_index(knee).unwrap();
        eprintln!(
            "{name} at {knee} = {:.2}°: pitch {:+.3e} m/rad, axis {:.4?} (knee frame), {:.2} mm from the knee frame's origin, |ω| = {:.4} rad/rad",
            q[k].to_degrees(),
            s.pitch,
            s.direction,
            1e3 * s.offset.length(),
            s.rate
        );
        assert!(
            s.pitch.abs() < BuildOptions::default().max_screw_pitch,
            "{name}"
        );
        assert_eq!(j.dof.unwrap().0, k);
    }
    // The patellae move with knee_angle_*_beta, a coupler-dependent coordinate: welded.
    for name in ["patellofemoral_r", "patellofemoral_l"] {
        assert_eq!(joint(name).mapping, JointMapping::Fixed, "{name}");
    }
}

#[test]
fn static_optimisation_at_80_percent_is_an_equilibrium_and_a_dropped_muscle_is_not() {
    let (model, spec) = human();
    let paths = PathModel::new(&model).unwrap();
    let dependent: Vec<usize> = paths
        .tree()
        .couplers()
        .iter()
        .map(|c| c.dependent)
        .collect();
    let options = BuildOptions {
        dt: 1e-4,
        ..BuildOptions::default()
    };
    for (v, variant) in spec.variants.iter().enumerate() {
        let (problem, q) = combination_problem(&model, &spec, 0, v).unwrap();
        let lambda_star = max_load(&problem).unwrap().load_factor;
        let sol = solve_static(&problem, 0.8 * lambda_star, &StaticOptOptions::default()).unwrap();
        let held = HeldActuation::from_solution(&model, &spec, &problem, &sol).unwrap();
        let loads = held.loads(&model, &paths, &q);

        // What rapier is given balances every unlocked coordinate in the engine's virtual work
        // with the patellae welded (their loads reach the knee through the coupler wrench).
        let mut qc = q.clone();
        paths.tree().apply_couplers(&mut qc);
        let q_gen = generalised_forces(&model, paths.tree(), &qc, &loads);
        for (k, (c, g)) in model.coordinates.iter().zip(&q_gen).enumerate() {
            if !c.locked && !dependent.contains(&k) {
                assert!(g.abs() < 1e-6, "{}: {g} N·m unbalanced", c.name);
            }
        }

        // Without the coupler wrench the quadriceps' pull over the patella would be lost to the
        // knee: tens of N·m on knee_angle_r_beta.
        let beta = model.coordinate_index("knee_angle_r_beta").unwrap();
        assert!(q_gen[beta].abs() > 10.0, "{}", q_gen[beta]);

        let ok = initial_accelerations(&model, &q, &loads, &options).unwrap();
        eprintln!(
            "human, {variant}: λ* = {lambda_star:.4} BW, replay at {:.4} BW: correct max |q̈| = {:.3e} ({}), rapier coordinates {:.3e}, mapping misfit {:.1e}",
            sol.load_factor,
            ok.max_abs,
            ok.max_coordinate,
            ok.rapier_max_abs,
            ok.mapping_misfit,
            variant = variant.name
        );
        assert!(
            ok.max_abs < EQUILIBRIUM_TOLERANCE,
            "{}: {} at {}",
            variant.name,
            ok.max_abs,
            ok.max_coordinate
        );

        let off = (0..held.muscle_forces.len())
            .max_by(|a, b| held.muscle_forces[*a].total_cmp(&held.muscle_forces[*b]))
            .unwrap();
        let mut broken = held.clone();
        broken.muscle_forces[off] = 0.0;
        let bad =
            initial_accelerations(&model, &q, &broken.loads(&model, &paths, &q), &options).unwrap();
        eprintln!(
            "  '{}' off (F was {:.1} N): max |q̈| = {:.3e} ({})",
            model.muscles[off].name, held.muscle_forces[off], bad.max_abs, bad.max_coordinate
        );
        assert!(
            bad.max_abs > 1000.0 * EQUILIBRIUM_TOLERANCE,
            "{}: {} off gives {}",
            variant.name,
            model.muscles[off].name,
            bad.max_abs
        );

        // The replay as `paleomech run` does it (dt 0.5 ms, 50 ms).
        let cli = BuildOptions {
            dt: 5e-4,
            ..BuildOptions::default()
        };
        let good = replay(&model, &q, &held, 0.05, &cli).unwrap();
        let wrong = replay(&model, &q, &broken, 0.05, &cli).unwrap();
        eprintln!(
            "  replay (dt 0.5 ms, 50 ms): correct max |q̈| {:.3e} ({}), drift {:.3e}°; '{}' off max |q̈| {:.3e} ({}), drift {:.3e}°",
            good.initial.max_abs,
            good.initial.max_coordinate,
            good.max_rotational_drift_deg,
            model.muscles[off].name,
            wrong.initial.max_abs,
            wrong.initial.max_coordinate,
            wrong.max_rotational_drift_deg
        );
        assert!(good.initial.max_abs < EQUILIBRIUM_TOLERANCE);
        assert!(good.max_rotational_drift_deg < 0.01);
        assert!(wrong.max_rotational_drift_deg > 1.0);
    }
}
