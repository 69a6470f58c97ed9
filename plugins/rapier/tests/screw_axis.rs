//! One-coordinate joints whose coordinate both rotates and translates the joint frame (OpenSim
//! CustomJoints with rotation and translation functions, e.g. Rajagopal's walker knee), built as
//! a revolute about the instantaneous screw axis at the build pose
//! (`JointMapping::FrozenScrewAxisRevolute`): closed-form initial accelerations M(q)⁻¹·τ_g(q)
//! from the engine's Jacobians on a thigh + shank with a rolling knee (zero pitch: planar
//! motion) and with a small out-of-plane pitch, the refusal of a large pitch, and how far the
//! frozen axis strays from the engine's kinematics over a 50 ms swing.

use std::path::Path;

use glam::DVec3;
use paleomech_engine::model::Model;
use paleomech_engine::scene::load_scene_source;
use paleomech_rapier::{AppliedLoads, BuildOptions, JointMapping, RapierModel};

mod common;

const G: f64 = 9.81;

/// A thigh on a hip pin tilted out of the knee's plane, and a shank on a rolling knee: the knee
/// angle turns the shank about z while the contact point rolls (x, y translations of the knee
/// frame as a polynomial and a spline of the knee angle), plus `z_per_rad` m/rad of travel along
/// the knee axis (0: planar, zero pitch).
fn rolling_knee(z_per_rad: f64) -> Model {
    let src = format!(
        r#"
model("rolling_knee");
let thigh = body("thigh", #{{ mass: 7.0, com: [0.01, -0.2, 0.005], inertia: [0.1, 0.02, 0.1, 0.003, 0.0, 0.001] }});
let shank = body("shank", #{{ mass: 3.5, com: [-0.01, -0.18, 0.01], inertia: [0.05, 0.006, 0.05, 0.001, 0.0, 0.0] }});
joint("hip", #{{ type: "custom", parent: "ground", child: thigh,
    coordinates: [#{{ name: "hip_flexion", range_deg: [-180.0, 180.0] }}],
    transform: #{{ rotation1: #{{ axis: [0.6, 0.0, 0.8], coordinate: "hip_flexion" }} }} }});
joint("knee", #{{ type: "custom", parent: thigh, child: shank,
    parent_frame: #{{ translation: [0.0, -0.4, 0.0], orientation_deg: [0.0, 0.0, 10.0] }},
    coordinates: [#{{ name: "knee_angle", range_deg: [-10.0, 120.0] }}],
    transform: #{{ rotation1: #{{ axis: [0.0, 0.0, 1.0], coordinate: "knee_angle" }},
                   translation1: #{{ axis: [1.0, 0.0, 0.0], coordinate: "knee_angle",
                                     function: #{{ polynomial: [0.004, -0.02, 0.0] }} }},
                   translation2: #{{ axis: [0.0, 1.0, 0.0], coordinate: "knee_angle",
                                     function: #{{ spline: #{{ x: [-0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5],
                                                             y: [0.002, 0.0, 0.003, 0.008, 0.011, 0.012, 0.011] }} }} }},
                   translation3: #{{ axis: [0.0, 0.0, 1.0], coordinate: "knee_angle",
                                     function: #{{ linear: [{z_per_rad:e}, 0.0] }} }} }} }});
"#
    );
    load_scene_source(Path::new("rolling_knee.rhai"), Path::new("."), &src)
        .expect("rolling-knee scene")
        .model
}

fn options(dt: f64) -> BuildOptions {
    BuildOptions {
        dt,
        limits: false,
        ..BuildOptions::default()
    }
}

/// The closed form of `common::closed_form_accelerations` for this test's two coordinates.
fn closed_form_accelerations(model: &Model, q: &[f64], gravity: DVec3) -> [f64; 2] {
    let rm = RapierModel::new(model, q, &options(1e-4)).unwrap();
    common::closed_form_accelerations(model, rm.tree(), q, [0, 1], gravity)
}

/// Relative error (max over the coordinates / the largest closed-form value) of rapier's initial
/// accelerations of `model` at `q` under gravity against the closed form.
fn relative_error(model: &Model, q: &[f64], gravity: DVec3) -> ([f64; 2], [f64; 2], f64) {
    let expected = closed_form_accelerations(model, q, gravity);
    let loads = AppliedLoads {
        gravity,
        ..AppliedLoads::default()
    };
    let a = paleomech_rapier::initial_accelerations(model, q, &loads, &options(1e-4)).unwrap();
    let got = [a.per_coordinate[0], a.per_coordinate[1]];
    let scale = expected[0].abs().max(expected[1].abs());
    let err = (got[0] - expected[0])
        .abs()
        .max((got[1] - expected[1]).abs())
        / scale;
    (got, expected, err)
}

#[test]
fn a_rolling_knee_is_a_revolute_about_its_instantaneous_screw_axis_with_exact_initial_accelerations()
 {
    let model = rolling_knee(0.0);
    let q = [0.5, 0.9];
    let rm = RapierModel::new(&model, &q, &options(1e-4)).unwrap();
    let knee = rm.joints.iter().find(|j| j.name == "knee").unwrap();
    assert_eq!(knee.mapping, JointMapping::FrozenScrewAxisRevolute);
    let screw = knee.screw.unwrap();
    // Planar motion (rotation about z, translations in x–y): zero pitch, the axis along z and
    // off the knee frame's origin (by |(x', y')|/|ω|, 16 mm here).
    assert!(screw.pitch.abs() < 1e-15, "{screw:?}");
    assert!((screw.direction - DVec3::Z).length() < 1e-12, "{screw:?}");
    assert!(screw.offset.length() > 1e-3, "{screw:?}");
    // The hip is a plain revolute.
    assert_eq!(rm.joints[0].mapping, JointMapping::Revolute);

    let gravity = DVec3::new(0.0, -G, 0.0);
    let (got, expected, err) = relative_error(&model, &q, gravity);
    eprintln!(
        "rolling knee at q = {q:?} rad: axis offset {:.2} mm, pitch {:.1e} m/rad; closed-form q̈ = [{:.5}, {:.5}] rad/s², rapier [{:.5}, {:.5}], relative error {err:.2e}",
        1e3 * screw.offset.length(),
        screw.pitch,
        expected[0],
        expected[1],
        got[0],
        got[1]
    );
    assert!(err < 1e-6, "{err}");
}

#[test]
fn a_small_pitch_is_left_out_of_the_motion_but_not_out_of_the_generalised_force() {
    // 0.5 mm/rad along the knee axis, as at Rajagopal's right walker knee at mid-stance (0.46).
    let h = 5e-4;
    let model = rolling_knee(h);
    let q = [0.5, 0.9];
    let rm = RapierModel::new(&model, &q, &options(1e-4)).unwrap();
    let screw = rm.joints[1].screw.unwrap();
    assert_eq!(rm.joints[1].mapping, JointMapping::FrozenScrewAxisRevolute);
    assert!((screw.pitch - h).abs() < 1e-12, "{screw:?}");
    // Gravity with a component along the knee axis (in the knee frame, z is the axis): the left
    // out travel h·ω would do work on the knee; the couple that puts it back keeps τ exact, and
    // the mass matrix misses only m·h² and O(m·h·v) cross terms.
    let gravity = DVec3::new(0.0, -G, -0.5 * G);
    let (got, expected, err) = relative_error(&model, &q, gravity);
    eprintln!(
        "rolling knee with pitch {h:.1e} m/rad: closed-form q̈ = [{:.5}, {:.5}] rad/s², rapier [{:.5}, {:.5}], relative error {err:.2e}",
        expected[0], expected[1], got[0], got[1]
    );
    assert!(err < 2e-3, "{err}");
}

#[test]
fn a_large_pitch_is_refused_with_the_joint_and_the_pitch() {
    let model = rolling_knee(0.02);
    let err = RapierModel::new(&model, &[0.5, 0.9], &options(1e-4))
        .err()
        .expect("a 20 mm/rad screw is refused");
    let text = err.to_string();
    eprintln!("{text}");
    assert!(text.contains("'knee'"), "{text}");
    assert!(text.contains("knee_angle"), "{text}");
    assert!(text.contains("pitch of 2.000e-2 m/rad"), "{text}");
    // With the threshold raised, it is built.
    let o = BuildOptions {
        max_screw_pitch: 0.05,
        ..options(1e-4)
    };
    assert!(RapierModel::new(&model, &[0.5, 0.9], &o).is_ok());
}

#[test]
fn the_frozen_axis_strays_from_the_engine_kinematics_only_to_second_order() {
    let model = rolling_knee(0.0);
    let q = [0.5, 0.9];
    let mut rm = RapierModel::new(&model, &q, &options(1e-4)).unwrap();
    let gravity = DVec3::new(0.0, -G, 0.0);
    rm.world.gravity = gravity;
    let mut worst = 0.0_f64;
    let mut travel = 0.0_f64;
    for _ in 0..500 {
        rm.step();
        let mut qq = rm.q0.clone();
        for j in 0..rm.joints.len() {
            for (k, v) in rm.joint_coordinates(j).unwrap() {
                qq[k] = v;
            }
        }
        travel = travel.max((qq[1] - q[1]).abs());
        let engine = rm.tree().poses(&qq);
        let rapier = rm.body_poses();
        worst = worst.max((engine[2].translation - rapier[2].translation).length());
    }
    eprintln!(
        "rolling knee released at q = {q:?}: after 50 ms the knee moved {travel:.3} rad; shank origin off the engine's kinematics by {:.3} mm",
        1e3 * worst
    );
    // Approximate: it does stray (the rolling contact moves the axis), by less than a millimetre.
    assert!(travel > 0.01, "{travel}");
    assert!(worst > 1e-7 && worst < 1e-3, "{worst}");
}
