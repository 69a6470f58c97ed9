//! Closed-form checks of foot–ground contact (`contact.rs`) and of the playback's contact force
//! (`playback.rs`).

use std::path::Path;

use glam::DVec3;
use paleomech_engine::model::Model;
use paleomech_engine::scene::load_scene_source;
use paleomech_rapier::{
    BuildOptions, FootShape, FootSpec, PlaybackOptions, RapierModel, foot_contact_forces, playback,
};

const G: f64 = 9.81;

/// A free block of `mass` kg (COM at the body origin) on a free joint to the ground.
fn block(mass: f64) -> Model {
    let text = format!(
        r#"
        model("block");
        body("block", #{{ mass: {mass}, com: [0.0, 0.0, 0.0], inertia: [0.01, 0.01, 0.01, 0.0, 0.0, 0.0] }});
        joint("root", #{{ type: "free", parent: "ground", child: "block", coordinates: [
            #{{ name: "tilt" }}, #{{ name: "list" }}, #{{ name: "rot" }},
            #{{ name: "tx", range: [-5.0, 5.0] }}, #{{ name: "ty", range: [-5.0, 5.0] }},
            #{{ name: "tz", range: [-5.0, 5.0] }}] }});
        "#
    );
    load_scene_source(Path::new("block.rhai"), Path::new("."), &text)
        .expect("block scene")
        .model
}

fn coordinate(model: &Model, name: &str) -> usize {
    model.coordinate_index(name).expect(name)
}

fn cube(half: f64) -> FootShape {
    let mut corners = Vec::new();
    for x in [-half, half] {
        for y in [-half, half] {
            for z in [-half, half] {
                corners.push(DVec3::new(x, y, z));
            }
        }
    }
    FootShape::ConvexHull(corners)
}

/// Drops the block (shape `shape`, lowest point `bottom` m below its origin) from 1 mm above a
/// ground at `ground` m and returns the mean contact force and mean contact point over the last
/// 0.2 s of 1 s.
fn rest(mass: f64, shape: FootShape, bottom: f64, ground: f64) -> (DVec3, DVec3) {
    let model = block(mass);
    let mut q = model.default_coordinates();
    q[coordinate(&model, "ty")] = ground + bottom + 1e-3;
    q[coordinate(&model, "tx")] = 0.3;
    let dt = 1e-3;
    let mut rm = RapierModel::new(
        &model,
        &q,
        &BuildOptions {
            dt,
            limits: false,
            ..BuildOptions::default()
        },
    )
    .unwrap();
    rm.world.gravity = DVec3::new(0.0, -G, 0.0);
    let feet = [FootSpec {
        name: "block".into(),
        body: 1,
        shapes: vec![shape],
    }];
    let contacts = rm.add_contacts(&feet, ground, 0.8).unwrap();
    let (mut force, mut point, mut n) = (DVec3::ZERO, DVec3::ZERO, 0.0);
    for s in 0..1000 {
        rm.step();
        let c = foot_contact_forces(&rm.world, &contacts);
        if s >= 800 {
            force += c[0].force;
            point += c[0]
                .centre_of_pressure
                .expect("a resting block touches the ground");
            n += 1.0;
        }
    }
    (force / n, point / n)
}

#[test]
fn a_block_resting_on_the_ground_is_held_by_its_weight() {
    let mass = 2.0;
    let (force, point) = rest(mass, cube(0.1), 0.1, 0.0);
    let weight = mass * G;
    eprintln!(
        "cube of {mass} kg at rest: contact force {force:?} N (m g = {weight} N), centre of pressure {point:?} m"
    );
    assert!(
        (force.y - weight).abs() < 0.005 * weight,
        "{} vs {weight}",
        force.y
    );
    assert!(force.x.abs() < 1e-6 * weight && force.z.abs() < 1e-6 * weight);
    // Symmetric cube: the pressure centre lies under the COM (x = 0.3, z = 0), on the ground.
    assert!(
        (point.x - 0.3).abs() < 2e-3 && point.z.abs() < 2e-3,
        "{point:?}"
    );
    assert!(point.y.abs() < 2e-3, "{point:?}");
}

#[test]
fn a_ball_foot_on_a_raised_ground_is_held_by_its_weight() {
    // Another mass, a ball shape and a ground moved up by 0.37 m: still m g.
    let mass = 5.0;
    let shape = FootShape::Ball {
        centre: DVec3::new(0.0, -0.02, 0.0),
        radius: 0.05,
    };
    let (force, point) = rest(mass, shape, 0.07, 0.37);
    let weight = mass * G;
    eprintln!(
        "ball of {mass} kg at rest on y = 0.37: contact force {force:?} N (m g = {weight} N)"
    );
    assert!(
        (force.y - weight).abs() < 0.005 * weight,
        "{} vs {weight}",
        force.y
    );
    assert!((point.y - 0.37).abs() < 2e-3, "{point:?}");
}

#[test]
fn degenerate_foot_shapes_are_refused_with_the_foot_name() {
    let model = block(1.0);
    let mut rm = RapierModel::new(
        &model,
        &model.default_coordinates(),
        &BuildOptions::default(),
    )
    .unwrap();
    let flat = FootShape::ConvexHull(vec![
        DVec3::ZERO,
        DVec3::X,
        DVec3::Z,
        DVec3::new(1.0, 0.0, 1.0),
    ]);
    let feet = [FootSpec {
        name: "left_pes".into(),
        body: 1,
        shapes: vec![flat],
    }];
    let err = rm.add_contacts(&feet, 0.0, 0.8).unwrap_err().to_string();
    assert!(err.contains("left_pes"), "{err}");
    let ball = FootShape::Ball {
        centre: DVec3::ZERO,
        radius: -1.0,
    };
    let feet = [FootSpec {
        name: "right_pes".into(),
        body: 1,
        shapes: vec![ball],
    }];
    let err = rm.add_contacts(&feet, 0.0, 0.8).unwrap_err().to_string();
    assert!(err.contains("right_pes"), "{err}");
}

/// Playback of a block prescribed to hang 0.1 m above the ground, then to sink `depth` into it
/// and stay: in swing the contact force is zero; held in the ground, the ground stops the
/// dynamic foot at its surface (lift ≈ depth, within 2%: rapier's contact is soft), and the
/// force is the spring's pull k·lift plus the foot's weight m·g (within 1%), ≈ k·depth + m·g.
#[test]
fn a_prescribed_foot_pushed_into_the_ground_feels_the_spring_force() {
    let mass = 1.5;
    let model = block(mass);
    let ty = coordinate(&model, "ty");
    let radius = 0.05;
    let ground = -0.2;
    let depth = 0.004;
    let rest_height = ground + radius; // ty at which the ball touches the ground
    let times: Vec<f64> = (0..=100).map(|i| i as f64 * 0.005).collect();
    let poses: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            let mut q = model.default_coordinates();
            q[ty] = if t < 0.1 {
                rest_height + 0.1
            } else if t < 0.2 {
                rest_height + 0.1 - (0.1 + depth) * (t - 0.1) / 0.1
            } else {
                rest_height - depth
            };
            q
        })
        .collect();
    let feet = [FootSpec {
        name: "block".into(),
        body: 1,
        shapes: vec![FootShape::Ball {
            centre: DVec3::ZERO,
            radius,
        }],
    }];
    let options = PlaybackOptions::default();
    let p = playback(&model, &times, &poses, &feet, ground, &options).unwrap();
    assert_eq!(p.frames.len(), times.len());
    let swing = p.frames.iter().filter(|f| f.time < 0.09);
    let swing_max = swing
        .map(|f| f.contacts[0].force.length())
        .fold(0.0, f64::max);
    assert!(swing_max == 0.0, "swing force {swing_max} N");
    let held: Vec<f64> = p
        .frames
        .iter()
        .filter(|f| f.time > 0.4)
        .map(|f| f.contacts[0].force.y)
        .collect();
    let mean = held.iter().sum::<f64>() / held.len() as f64;
    let expected = options.foot_stiffness * depth + mass * G;
    let lift = p.frames.last().unwrap().lift[0];
    eprintln!(
        "prescribed {depth} m into the ground: contact force {mean:.2} N (k·d + m g = {expected:.2} N), lift {lift:.5} m"
    );
    let spring = options.foot_stiffness * lift + mass * G;
    assert!(
        (mean - spring).abs() < 0.01 * spring,
        "{mean} vs k·lift + m g = {spring}"
    );
    assert!(
        (lift - depth).abs() < 0.02 * depth,
        "lift {lift} vs {depth}"
    );
    assert!(
        (mean - expected).abs() < 0.02 * expected,
        "{mean} vs {expected}"
    );
}

#[test]
fn playback_refuses_bad_frames_by_number() {
    let model = block(1.0);
    let q = model.default_coordinates();
    let feet = [];
    let err = playback(
        &model,
        &[0.0, 0.01, 0.01],
        &[q.clone(), q.clone(), q.clone()],
        &feet,
        0.0,
        &PlaybackOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("frame 2"), "{err}");
    let mut nan = q.clone();
    nan[0] = f64::NAN;
    let err = playback(
        &model,
        &[0.0, 0.01],
        &[q, nan],
        &feet,
        0.0,
        &PlaybackOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("frame 1"), "{err}");
}
