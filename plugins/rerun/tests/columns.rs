//! The per-tick data the plugin sends in columns equals, value for value, what one `log` call per
//! archetype per tick records: a scene with a bone mesh, a wrapping muscle, an activation, moment
//! arms and a GRF is recorded by the plugin, and the same ticks are logged row by row (the
//! archetypes and timelines of the documented layout) into a second file; the two files' digests
//! (every entity, timepoint, component and value; `tests/digest`) must be equal.

use std::path::Path;

use bevy_ecs::name::Name;
use glam::DVec3;
use paleomech_engine::ecs::{
    Activation, GlobalPose, GroundReactionForce, ModelResource, MomentArms, MusclePathGeometry, Sim,
};
use paleomech_engine::scene::load_scene;
use paleomech_rerun::convert::transform;
use paleomech_rerun::geometry::{SegmentMass, activation_color, centres_of_mass};
use paleomech_rerun::record::grf_archetype;
use paleomech_rerun::{RecordingSink, RerunPlugin, finish_recording};
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips3D, Points3D, Scalars};
use re_sdk_types::components::Radius;

mod digest;

fn v(p: DVec3) -> [f32; 3] {
    paleomech_rerun::convert::vec3(p)
}

/// Logs the sim's tick `tick` row by row, as the record systems did before columns.
fn log_tick(rec: &RecordingStream, sim: &mut Sim, tick: i64) {
    rec.reset_time();
    rec.set_time_sequence("tick", tick);
    let mut bodies = sim
        .world
        .query::<(&Name, &paleomech_engine::ecs::Body, &GlobalPose)>();
    let mut names = Vec::new();
    let mut segments = Vec::new();
    for (name, body, pose) in bodies.iter(&sim.world) {
        rec.log(format!("world/{name}").as_str(), &transform(&pose.0))
            .unwrap();
        if body.0.mass > 0.0 {
            names.push(format!("COM {name}"));
            segments.push(SegmentMass {
                mass: body.0.mass,
                com: body.0.com,
                pose: pose.0,
            });
        }
    }
    let (coms, whole) = centres_of_mass(&segments);
    let seg = Points3D::new(coms.iter().map(|c| v(*c)))
        .with_labels(names)
        .with_radii([Radius::new_ui_points(4.0)])
        .with_colors([[255u8, 200, 0, 255]]);
    rec.log("world/com/segments", &seg).unwrap();
    let whole = Points3D::new([v(whole.unwrap())])
        .with_labels(["whole-body COM"])
        .with_radii([Radius::new_ui_points(7.0)])
        .with_colors([[255u8, 120, 0, 255]]);
    rec.log("world/com/whole_body", &whole).unwrap();
    let coordinates: Vec<String> = sim
        .world
        .resource::<ModelResource>()
        .0
        .coordinates
        .iter()
        .map(|c| c.name.clone())
        .collect();
    let mut muscles = sim.world.query::<(
        &Name,
        &MusclePathGeometry,
        Option<&Activation>,
        Option<&MomentArms>,
    )>();
    for (name, g, a, arms) in muscles.iter(&sim.world) {
        let a = a.map(|a| a.0);
        let color = activation_color(a.unwrap_or(f64::NAN));
        let label = match a {
            Some(a) => format!("{name} (a = {a:.2})"),
            None => name.to_string(),
        };
        let points: Vec<[f32; 3]> = g.points.iter().map(|p| v(*p)).collect();
        let entity = format!("world/muscles/{name}");
        let strip = LineStrips3D::new([points.clone()])
            .with_colors([color])
            .with_radii([Radius::new_ui_points(2.5)])
            .with_labels([label]);
        rec.log(entity.as_str(), &strip).unwrap();
        let pts = Points3D::new(points)
            .with_colors([color])
            .with_radii([Radius::new_ui_points(3.0)]);
        rec.log(entity.as_str(), &pts).unwrap();
        if !g.arcs.is_empty() {
            let arcs = LineStrips3D::new(
                g.arcs
                    .iter()
                    .map(|a| a.iter().map(|p| v(*p)).collect::<Vec<_>>()),
            )
            .with_colors([color])
            .with_radii([Radius::new_ui_points(2.5)]);
            rec.log(format!("{entity}/wrap_arcs").as_str(), &arcs)
                .unwrap();
        }
        rec.log(
            format!("plots/length/{name}").as_str(),
            &Scalars::single(g.length),
        )
        .unwrap();
        if let Some(a) = a {
            rec.log(
                format!("plots/activation/{name}").as_str(),
                &Scalars::single(a),
            )
            .unwrap();
        }
        for (c, r) in coordinates
            .iter()
            .zip(arms.map_or(&[][..], |m| &m.virtual_work))
        {
            if *r != 0.0 {
                rec.log(
                    format!("plots/moment_arm/{name}/{c}").as_str(),
                    &Scalars::single(*r),
                )
                .unwrap();
            }
        }
    }
    let grf = sim.world.resource::<GroundReactionForce>();
    let weight = 2.0 * 9.81;
    let arrow = grf_archetype(grf.point, grf.force, 0.5 / weight, weight);
    rec.log("world/grf", &arrow).unwrap();
}

#[test]
fn columns_hold_what_row_by_row_logging_holds() {
    let scene =
        load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshed_link")).unwrap();
    let dir = std::env::temp_dir().join(format!("paleomech-rerun-columns-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (plugin_file, rows_file) = (dir.join("plugin.rrd"), dir.join("rows.rrd"));
    let mut sim = Sim::from_model(scene.model).unwrap();
    sim.add_plugin(RerunPlugin::new(RecordingSink::File(plugin_file.clone())).unwrap());
    std::fs::create_dir_all(&dir).unwrap();
    let rows = re_sdk::RecordingStreamBuilder::new("paleomech")
        .send_properties(false)
        .save(&rows_file)
        .unwrap();
    rows.set_log_time_enabled(false);
    sim.world.insert_resource(GroundReactionForce {
        point: DVec3::new(0.01, 0.0, 0.0),
        force: DVec3::new(0.0, 2.0 * 9.81, 1.0),
    });
    let flexor = {
        let mut q = sim.world.query::<(bevy_ecs::entity::Entity, &Name)>();
        q.iter(&sim.world)
            .find(|(_, n)| n.as_str() == "flexor")
            .map(|(e, _)| e)
            .unwrap()
    };
    for (tick, deg) in [0.0f64, 30.0, 60.0, 45.0].into_iter().enumerate() {
        // The activation changes on the third tick; the label and colour with it.
        let a = if tick < 2 { 0.75 } else { 0.2 };
        sim.world.entity_mut(flexor).insert(Activation(a));
        sim.set_coordinate("hinge_angle", deg.to_radians());
        sim.tick();
        log_tick(&rows, &mut sim, tick as i64);
    }
    let summary = finish_recording(&mut sim).unwrap();
    assert!(summary.problems.is_empty(), "{:?}", summary.problems);
    rows.flush_blocking().unwrap();
    rows.disconnect();
    let (plugin, _) = digest::digest(&plugin_file).unwrap();
    let (logged, _) = digest::digest(&rows_file).unwrap();
    let temporal = |d: &digest::Digest| -> digest::Digest {
        d.iter()
            .filter(|((_, time, _), _)| time != "static")
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    };
    let (plugin, logged) = (temporal(&plugin), temporal(&logged));
    // The scene records arcs, moment arms and the GRF: the comparison covers them.
    for needle in ["wrap_arcs", "moment_arm", "/world/grf", "activation/flexor"] {
        assert!(
            logged.keys().any(|(e, _, _)| e.contains(needle)),
            "{needle} not logged: {:?}",
            logged
                .keys()
                .map(|k| &k.0)
                .collect::<std::collections::BTreeSet<_>>()
        );
    }
    let only = |a: &digest::Digest, b: &digest::Digest| -> Vec<String> {
        a.iter()
            .filter(|(k, v)| b.get(*k) != Some(*v))
            .map(|(k, v)| format!("{k:?} {v:?}"))
            .collect()
    };
    assert_eq!(
        only(&plugin, &logged),
        Vec::<String>::new(),
        "only in the plugin's recording"
    );
    assert_eq!(
        only(&logged, &plugin),
        Vec::<String>::new(),
        "only in the row-by-row one"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The recorder's fallback (recording on the calling thread, used when its thread cannot start)
/// writes the same content as its thread.
#[test]
fn the_inline_recorder_records_what_the_recorder_thread_records() {
    use paleomech_rerun::recorder::{BodySnapshot, MuscleSnapshot, TickSnapshot};
    use paleomech_rerun::{RecordBuffer, RecordOptions, RecordTimelines, Recorder, Recording};
    let dir = std::env::temp_dir().join(format!("paleomech-rerun-inline-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let snapshots: Vec<TickSnapshot> = (0..6u64)
        .map(|tick| {
            let t = tick as f64;
            let pose = glam::DAffine3::from_rotation_z(0.1 * t)
                * glam::DAffine3::from_translation(DVec3::new(0.0, 0.5, 0.0));
            TickSnapshot {
                tick,
                timelines: RecordTimelines::default(),
                load_factor: (tick % 2 == 0).then_some(1000 + tick as i64),
                bodies: vec![BodySnapshot {
                    name: "bone".into(),
                    pose,
                    segment: Some(SegmentMass {
                        mass: 2.0,
                        com: DVec3::new(0.0, -0.1, 0.0),
                        pose,
                    }),
                }],
                muscles: vec![MuscleSnapshot {
                    name: "flexor".into(),
                    points: vec![DVec3::ZERO, DVec3::new(0.01 * t, 0.2, 0.0)],
                    arcs: vec![vec![DVec3::X, DVec3::Y, DVec3::new(0.0, 0.1 * t, 1.0)]],
                    length: 0.2 + 0.01 * t,
                    activation: Some(if tick < 3 { 0.75 } else { 0.2 }),
                    moment_arms: Some(vec![0.01 * t, 0.0]),
                }],
                coordinates: vec!["hinge".to_string(), "other".to_string()].into(),
                grf: Some((DVec3::ZERO, DVec3::new(0.0, 19.62, 0.0))),
                weight: 19.62,
            }
        })
        .collect();
    let record = |name: &str, threaded: bool| {
        let file = dir.join(name);
        let recording = Recording::open(&RecordingSink::File(file.clone()), "paleomech")
            .unwrap()
            .unwrap();
        let stream = recording.stream().clone();
        let buffer = RecordBuffer::new(stream.clone(), None);
        let options = RecordOptions::default();
        let mut recorder = if threaded {
            Recorder::start(stream, buffer, options)
        } else {
            Recorder::inline(stream, buffer, options)
        };
        for s in &snapshots {
            recorder.record(s.clone());
        }
        assert!(recorder.finish().0.is_empty());
        recording.finish().unwrap();
        digest::digest(&file).unwrap().0
    };
    let threaded = record("thread.rrd", true);
    let inline = record("inline.rrd", false);
    assert!(threaded.keys().any(|(e, _, _)| e.contains("moment_arm")));
    assert!(threaded.keys().any(|(e, _, _)| e == "/world/grf"));
    assert_eq!(threaded, inline);
    let _ = std::fs::remove_dir_all(&dir);
}
