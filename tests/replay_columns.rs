//! The forward-dynamics replays that `paleomech run` records in columns
//! (`paleomech::cli::record::record_replays`, one chunk per entity) hold the same content, value
//! for value, as one `log` call per archetype per sample, the way they were recorded before: the
//! minimal study's replays are recorded both ways and the two files' digests (every entity,
//! timepoint, component and value; `plugins/rerun/tests/digest`) must be equal.

use std::path::Path;

use glam::DAffine3;
use paleomech::cli::record::{REPLAY_TIMELINE, record_replays};
use paleomech_engine::model::{CoordinateKind, Model, build_tree};
use paleomech_engine::optimize::run_study;
use paleomech_engine::scene::load_scene;
use paleomech_rapier::CombinationReplay;
use paleomech_rerun::convert::{transform, vec3};
use paleomech_rerun::{RecordProblems, Recording, RecordingSink};
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips3D, Scalars, TransformAxes3D};

#[path = "../plugins/rerun/tests/digest/mod.rs"]
mod digest;

/// The replays logged row by row (the layout of `record_replays`' module table).
fn log_rows(rec: &RecordingStream, model: &Model, replays: &[CombinationReplay]) {
    let tree = build_tree(model).unwrap();
    let joints: Vec<(usize, usize)> = tree
        .joints()
        .map(|(_, tj)| (tj.parent, tj.child))
        .filter(|(p, _)| *p > 0)
        .collect();
    rec.reset_time();
    for r in replays {
        let root = format!("replay/{}/{}", r.posture, r.variant);
        for b in &model.bodies {
            rec.log_static(
                format!("{root}/{}", b.name).as_str(),
                &TransformAxes3D::new(0.03),
            )
            .unwrap();
        }
        let q_start = &r.trajectory[0].1;
        for (t, q) in &r.trajectory {
            rec.set_time_sequence(REPLAY_TIMELINE, (t * 1e6).round() as i64);
            let poses: Vec<DAffine3> = tree.poses(q);
            for (b, pose) in poses.iter().enumerate().skip(1) {
                let name = &model.bodies[b - 1].name;
                rec.log(format!("{root}/{name}").as_str(), &transform(pose))
                    .unwrap();
            }
            let strips: Vec<[[f32; 3]; 2]> = joints
                .iter()
                .map(|&(p, c)| [vec3(poses[p].translation), vec3(poses[c].translation)])
                .collect();
            rec.log(
                format!("{root}/skeleton").as_str(),
                &LineStrips3D::new(strips),
            )
            .unwrap();
            for (k, c) in model.coordinates.iter().enumerate() {
                if c.locked {
                    continue;
                }
                let d = q[k] - q_start[k];
                let shown = match c.kind {
                    CoordinateKind::Rotational => d.to_degrees(),
                    CoordinateKind::Translational => d,
                };
                rec.log(
                    format!("plots/replay/{}/{}/{}", r.posture, r.variant, c.name).as_str(),
                    &Scalars::single(shown),
                )
                .unwrap();
            }
        }
    }
    rec.reset_time();
}

#[test]
fn replays_in_columns_equal_replays_logged_row_by_row() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = load_scene(&root.join("scenes/examples/minimal_study")).unwrap();
    let spec = scene.study.as_ref().unwrap();
    let mut results = run_study(&scene.model, spec).unwrap();
    let replays = paleomech_rapier::replay_study(&scene.model, spec, &mut results);
    assert!(
        replays.len() >= 2,
        "the minimal study replays its combinations"
    );
    let dir = std::env::temp_dir().join(format!("paleomech-replay-cols-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (columns_file, rows_file) = (dir.join("columns.rrd"), dir.join("rows.rrd"));

    let recording = Recording::open(&RecordingSink::File(columns_file.clone()), "paleomech")
        .unwrap()
        .unwrap();
    let mut problems = RecordProblems::default();
    let samples = record_replays(&recording, &scene.model, &replays, &mut problems);
    assert!(problems.0.is_empty(), "{:?}", problems.0);
    let per_replay: usize = replays.iter().map(|r| r.trajectory.len()).sum();
    assert_eq!(samples, per_replay);
    recording.finish().unwrap();

    let rows = re_sdk::RecordingStreamBuilder::new("paleomech")
        .send_properties(false)
        .save(&rows_file)
        .unwrap();
    rows.set_log_time_enabled(false);
    log_rows(&rows, &scene.model, &replays);
    rows.flush_blocking().unwrap();
    rows.disconnect();

    let (columns, _) = digest::digest(&columns_file).unwrap();
    let (logged, _) = digest::digest(&rows_file).unwrap();
    // Only the replay entities: a recording opened by `Recording::open` may add properties.
    let replay_only = |d: &digest::Digest| -> digest::Digest {
        d.iter()
            .filter(|((entity, _, _), _)| {
                entity.starts_with("/replay/") || entity.starts_with("/plots/replay/")
            })
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    };
    let (columns, logged) = (replay_only(&columns), replay_only(&logged));
    assert!(
        logged.len() > 100,
        "the row-by-row replays hold {} lines",
        logged.len()
    );
    assert_eq!(
        columns, logged,
        "the column replays differ from the row-by-row replays"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
