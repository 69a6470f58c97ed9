//! The synthetic 34-muscle limb shared by the recording benchmark and the `synthetic_limb`
//! example: a 7-body pin-joint chain (pelvis → femur → tibia → tarsometatarsus → three toe
//! segments), each with a 1,000-triangle ellipsoidal bone mesh (OBJ in mm), and 34 muscles of 5
//! path points plus a 16-point wrap arc. The muscles are entities with the engine's
//! `MusclePathGeometry` and `Activation` components, moved to ground each tick by a system in the
//! `MusclePaths` set, so the plugin's own record system records them, as it records a study's
//! muscles (one record system per tick, as in `paleomech run`).
//! It is a load test, not an animal.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use bevy_ecs::name::Name;
use bevy_ecs::prelude::*;
use glam::{DMat3, DVec3};
use paleomech_engine::ecs::{Activation, MechanicsSystems, MusclePathGeometry, Sim};
use paleomech_engine::kinematics::JointType;
use paleomech_engine::model::{
    Body, Coordinate, CoordinateKind, Joint, MeshRef, MeshUnits, Model, Offset,
};
use paleomech_rerun::{RecordingSink, RerunPlugin};

/// Body names, root first.
pub const NAMES: [&str; 7] = ["pelvis", "femur", "tibia", "tmt", "toe1", "toe2", "toe3"];

pub const MUSCLES: usize = 34;
pub const BODIES: usize = 7;

/// A synthetic muscle's points in body frames (body index into the kinematic state's poses);
/// its ground-frame path goes into the entity's `MusclePathGeometry`.
#[derive(Component)]
pub struct SyntheticMuscle {
    pub local: Vec<(usize, DVec3)>,
    pub arc_body: usize,
    pub arc_local: Vec<DVec3>,
}

/// A UV-sphere OBJ of 1,000 triangles (25 × 20 grid), written once to the temp dir.
pub fn bone_mesh_file() -> PathBuf {
    let path = std::env::temp_dir().join("paleomech-rerun-bench-bone.obj");
    let (nu, nv) = (25u32, 20u32);
    let mut s = String::new();
    for i in 0..=nu {
        for j in 0..=nv {
            let (u, v) = (f64::from(i) / f64::from(nu), f64::from(j) / f64::from(nv));
            let (so, co) = (u * std::f64::consts::TAU).sin_cos();
            let (sa, ca) = (v * std::f64::consts::PI).sin_cos();
            s.push_str(&format!(
                "v {} {} {}\n",
                10.0 * sa * co,
                80.0 * ca,
                10.0 * sa * so
            ));
        }
    }
    for i in 0..nu {
        for j in 0..nv {
            let a = i * (nv + 1) + j + 1;
            let (b, c, d) = (a + nv + 1, a + nv + 2, a + 1);
            s.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
        }
    }
    std::fs::write(&path, s).expect("temp dir writable");
    path
}

pub fn model(mesh: &Path) -> Model {
    let names = NAMES;
    let bodies = names
        .iter()
        .map(|n| Body {
            name: n.to_string(),
            mass: 1.0,
            com: DVec3::new(0.0, -0.1, 0.0),
            inertia: DMat3::IDENTITY * 0.01,
            meshes: vec![MeshRef {
                declared: "bone.obj".into(),
                path: mesh.to_path_buf(),
                units: MeshUnits::Millimetre,
                offset: Default::default(),
            }],
            declared_at: None,
        })
        .collect();
    let mut joints = Vec::new();
    let mut coordinates = Vec::new();
    for (i, n) in names.iter().enumerate() {
        let parent = if i == 0 {
            "ground".to_string()
        } else {
            names[i - 1].to_string()
        };
        let q = format!("q_{n}");
        joints.push(Joint {
            name: format!("j_{n}"),
            joint_type: JointType::Pin,
            parent,
            child: n.to_string(),
            parent_offset: Offset {
                translation: DVec3::new(0.0, if i == 0 { 0.5 } else { -0.2 }, 0.0),
                orientation_xyz: DVec3::ZERO,
            },
            child_offset: Offset::default(),
            coordinates: vec![q.clone()],
            transform: JointType::Pin
                .transform(&[0])
                .expect("pin has one coordinate"),
            declared_at: None,
        });
        coordinates.push(Coordinate {
            name: q,
            kind: CoordinateKind::Rotational,
            default: 0.1,
            range: [-3.0, 3.0],
            locked: false,
            clamped: true,
            declared_at: None,
        });
    }
    Model {
        name: "synthetic34".into(),
        bodies,
        joints,
        coordinates,
        ..Default::default()
    }
}

pub fn spawn_muscles(sim: &mut Sim) {
    for m in 0..MUSCLES {
        let first = m % (BODIES - 1);
        let local = (0..5)
            .map(|k| {
                let b = 1 + (first + k / 3).min(BODIES - 1);
                (
                    b,
                    DVec3::new(0.01 * (m as f64 % 5.0), -0.04 * k as f64, 0.005 * k as f64),
                )
            })
            .collect();
        let arc_local = (0..16)
            .map(|k| {
                let t = k as f64 / 15.0 * std::f64::consts::PI;
                DVec3::new(0.02 * t.cos(), -0.2, 0.02 * t.sin())
            })
            .collect();
        sim.world.spawn((
            Name::new(format!("muscle{m:02}")),
            SyntheticMuscle {
                local,
                arc_body: 1 + first,
                arc_local,
            },
            MusclePathGeometry::default(),
            Activation(m as f64 / MUSCLES as f64),
        ));
    }
}

/// Moves the muscles' points to ground (stands in for the muscle-path stage).
pub fn synthetic_paths(
    state: Res<paleomech_engine::ecs::KinematicState>,
    mut muscles: Query<(&SyntheticMuscle, &mut MusclePathGeometry)>,
) {
    for (m, mut geometry) in &mut muscles {
        let geometry = &mut *geometry;
        geometry.points.clear();
        geometry.points.extend(
            m.local
                .iter()
                .map(|(b, p)| state.poses[*b].transform_point3(*p)),
        );
        let pose = state.poses[m.arc_body];
        geometry.arcs.resize_with(1, Vec::new);
        geometry.arcs[0].clear();
        geometry.arcs[0].extend(m.arc_local.iter().map(|p| pose.transform_point3(*p)));
        geometry.length = geometry
            .points
            .windows(2)
            .map(|w| (w[1] - w[0]).length())
            .sum();
    }
}

pub fn build(mesh: &Path, sink: Option<PathBuf>) -> Sim {
    let mut sim = Sim::from_model(model(mesh)).expect("synthetic model is valid");
    spawn_muscles(&mut sim);
    sim.schedule
        .add_systems(synthetic_paths.in_set(MechanicsSystems::MusclePaths));
    if let Some(file) = sink {
        sim.add_plugin(RerunPlugin::new(RecordingSink::File(file)).expect("temp dir writable"));
    }
    sim
}

/// Sets every coordinate for tick `t` (a smooth swing, rad).
pub fn pose_for_tick(sim: &mut Sim, t: usize) {
    for (b, n) in NAMES.iter().enumerate() {
        sim.set_coordinate(&format!("q_{n}"), 0.3 * (t as f64 * 0.01 + b as f64).sin());
    }
}
