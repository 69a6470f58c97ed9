//! `paleomech run` of a maximal-load study writes a Rerun recording that Rerun's own decoder
//! reads back, with the model, the muscles coloured by activation, the GRF arrow, one tick per
//! combination on the `load_factor_milli` timeline, and every combination's forward-dynamics
//! replay (50 ms) on the `replay_time_us` timeline under `replay/<posture>/<variant>/…`; an
//! unwritable output folder is a clear error before any analysis runs.

use std::collections::{BTreeMap, BTreeSet};
use std::io::BufReader;
use std::path::Path;
use std::process::Command;

use re_sdk::log::{Chunk, LogMsg};
use re_sdk_types::archetypes::Scalars;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn decode(path: &Path) -> Vec<Chunk> {
    let file = std::fs::File::open(path).unwrap();
    re_log_encoding::DecoderApp::decode_lazy(BufReader::new(file))
        .filter_map(|m| match m.unwrap() {
            LogMsg::ArrowMsg(_, arrow) => Some(Chunk::from_arrow_msg(&arrow).unwrap()),
            _ => None,
        })
        .collect()
}

#[test]
fn a_study_run_records_every_combination() {
    let out = std::env::temp_dir().join(format!("paleomech-rec-study-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "run",
            "scenes/examples/minimal_study",
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let chunks = decode(&out.join("recording.rrd"));
    let mut archetypes: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut load_ticks = BTreeSet::new();
    let lf = re_sdk::TimelineName::from_static_str("load_factor_milli");
    let rt = re_sdk::TimelineName::from_static_str("replay_time_us");
    let tick = re_sdk::TimelineName::from_static_str("tick");
    // Replay entity → its replay times (µs).
    let mut replay_times: BTreeMap<String, BTreeSet<i64>> = BTreeMap::new();
    for c in &chunks {
        let entity = c.entity_path().to_string();
        if let Some(t) = c.timelines().get(&rt) {
            // The replay is on its own timeline, not on the tick or load-factor ones.
            assert!(
                c.timelines().get(&tick).is_none() && c.timelines().get(&lf).is_none(),
                "{entity} mixes the replay timeline with tick/load_factor"
            );
            replay_times
                .entry(entity.clone())
                .or_default()
                .extend(t.times_raw().iter().copied());
        }
        let set = archetypes.entry(c.entity_path().to_string()).or_default();
        for d in c.component_descriptors() {
            if let Some(a) = &d.archetype {
                set.insert(a.short_name().to_string());
            }
        }
        if let Some(t) = c.timelines().get(&lf) {
            for v in t.times_raw() {
                load_ticks.insert(*v);
            }
        }
    }
    for (entity, archetype) in [
        ("/world/pelvis", "Transform3D"),
        ("/world/muscles/knee_extensor", "LineStrips3D"),
        ("/world/grf", "Arrows3D"),
        ("/world/com/whole_body", "Points3D"),
    ] {
        let found = archetypes
            .get(entity)
            .or_else(|| archetypes.get(entity.trim_start_matches('/')));
        assert!(
            found.is_some_and(|s| s.contains(archetype)),
            "{entity} lacks {archetype}: {:?}",
            archetypes.keys().collect::<Vec<_>>()
        );
    }
    // Two strength variants × one posture = two replayed combinations at distinct λ*.
    assert_eq!(load_ticks.len(), 2, "{load_ticks:?}");

    // The forward-dynamics replay of each combination, under a path that names it: every body's
    // transform and the skeleton at every sample of the 50 ms replay (dt = 0.5 ms: 101 samples,
    // 0..=50 000 µs), and the drift plot of a free coordinate.
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let expected: BTreeSet<i64> = (0..=100).map(|i| i * 500).collect();
    let combos = results["combinations"].as_array().unwrap();
    assert_eq!(combos.len(), 2);
    for c in combos {
        let (posture, variant) = (
            c["posture"].as_str().unwrap(),
            c["variant"].as_str().unwrap(),
        );
        assert!(
            c["replay"].is_object(),
            "{posture}/{variant} was not replayed"
        );
        let entity = |parts: &[&str]| {
            re_sdk::EntityPath::new(
                parts
                    .iter()
                    .map(|p| re_sdk::EntityPathPart::new(*p))
                    .collect(),
            )
            .to_string()
        };
        for leaf in ["pelvis", "femur", "tibia", "pes", "skeleton"] {
            let e = entity(&["replay", posture, variant, leaf]);
            let times = replay_times.get(&e).unwrap_or_else(|| {
                panic!(
                    "no replay of {e}: {:?}",
                    replay_times.keys().collect::<Vec<_>>()
                )
            });
            assert_eq!(times, &expected, "{e}");
        }
        let e = entity(&["replay", posture, variant, "femur"]);
        assert!(
            archetypes
                .get(&e)
                .is_some_and(|s| s.contains("Transform3D") && s.contains("TransformAxes3D")),
            "{e}: {:?}",
            archetypes.get(&e)
        );
        let plot = entity(&["plots", "replay", posture, variant, "knee_flexion"]);
        assert_eq!(replay_times.get(&plot), Some(&expected), "{plot}");
    }
    // Nothing else is on the replay timeline.
    assert_eq!(
        replay_times.len(),
        2 * (5 + 11),
        "{:?}",
        replay_times.keys()
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn an_unwritable_recording_folder_fails_before_the_analysis() {
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "run",
            "scenes/examples/minimal_study",
            "--out",
            "/proc/paleomech-cannot-write",
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot"), "{err}");
    // A malformed viewer address is refused before the study runs: no summary table printed.
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "run",
            "scenes/examples/minimal_study",
            "--connect",
            "not an address",
            "--out",
        ])
        .arg(std::env::temp_dir().join(format!("paleomech-rec-bad-{}", std::process::id())))
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(!String::from_utf8_lossy(&o.stdout).contains("GRF (BW)"));
    assert!(String::from_utf8_lossy(&o.stderr).contains("HOST:PORT"));
}

/// `run --compress-recording` writes the same entities and values, lz4-compressed (smaller).
#[test]
fn a_compressed_recording_holds_the_same_and_is_smaller() {
    let base = std::env::temp_dir().join(format!("paleomech-rec-lz4-{}", std::process::id()));
    let run = |dir: &str, extra: &[&str]| {
        let out = base.join(dir);
        let mut args = vec![
            "run",
            "scenes/examples/minimal_study",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
            .args(&args)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out.join("recording.rrd")
    };
    let (plain, lz4) = (run("plain", &[]), run("lz4", &["--compress-recording"]));
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    assert!(
        size(&lz4) < size(&plain),
        "{} vs {}",
        size(&lz4),
        size(&plain)
    );
    // Per entity: the number of rows and the scalar values logged (tick-stamped values are the
    // same in both runs; row ids differ).
    let summary = |p: &Path| -> BTreeMap<String, (usize, Vec<u64>)> {
        let mut m: BTreeMap<String, (usize, Vec<u64>)> = BTreeMap::new();
        for c in decode(p) {
            let e = m.entry(c.entity_path().to_string()).or_default();
            e.0 += c.num_rows();
            for s in c.iter_slices::<f64>(Scalars::descriptor_scalars().component) {
                e.1.extend(s.iter().map(|x| x.to_bits()));
            }
        }
        for v in m.values_mut() {
            v.1.sort_unstable();
        }
        m
    };
    assert_eq!(summary(&plain), summary(&lz4));
    let _ = std::fs::remove_dir_all(&base);
}
