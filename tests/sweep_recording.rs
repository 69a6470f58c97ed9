//! `paleomech sweep` writes `sweep.rrd`, which Rerun's own decoder reads back: the λ* histogram
//! (BarChart) and the per-sample λ* (Scalars on the `sample` timeline, one per feasible sample of
//! samples.csv) of each combination, the Sobol bars of a sobol design and the λ* map (Tensor) of
//! a two-parameter grid.

use std::collections::{BTreeMap, BTreeSet};
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::Command;

use re_sdk::log::{Chunk, LogMsg};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("paleomech-sweeprec-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sweep(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .current_dir(root())
        .arg("sweep")
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Entity → archetypes, and entity → times on the `sample` timeline.
type Decoded = (
    BTreeMap<String, BTreeSet<String>>,
    BTreeMap<String, BTreeSet<i64>>,
);

fn decode(path: &Path) -> Decoded {
    let file = std::fs::File::open(path).unwrap();
    let sample = re_sdk::TimelineName::from_static_str("sample");
    let (mut archetypes, mut times): Decoded = Default::default();
    for m in re_log_encoding::DecoderApp::decode_lazy(BufReader::new(file)) {
        let LogMsg::ArrowMsg(_, arrow) = m.unwrap() else {
            continue;
        };
        let c = Chunk::from_arrow_msg(&arrow).unwrap();
        let entity = c.entity_path().to_string();
        let set = archetypes.entry(entity.clone()).or_default();
        for d in c.component_descriptors() {
            if let Some(a) = &d.archetype {
                set.insert(a.short_name().to_string());
            }
        }
        if let Some(t) = c.timelines().get(&sample) {
            times
                .entry(entity)
                .or_default()
                .extend(t.times_raw().iter().copied());
        }
    }
    (archetypes, times)
}

/// Rows of samples.csv whose `column` holds a number.
fn feasible_rows(csv: &str, column: &str) -> BTreeSet<i64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == column).unwrap();
    lines
        .filter_map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            v[k].parse::<f64>().ok().map(|_| v[0].parse().unwrap())
        })
        .collect()
}

#[test]
fn a_sobol_sweep_records_histograms_samples_and_indices() {
    let out = tmp("sobol");
    let o = out.display().to_string();
    sweep(&[
        "scenes/examples/one_joint",
        "--samples",
        "64",
        "--design",
        "sobol",
        "--seed",
        "3",
        "--out",
        &o,
    ]);
    let (archetypes, times) = decode(&out.join("sweep.rrd"));
    let has = |e: &str, a: &str| archetypes.get(e).is_some_and(|s| s.contains(a));
    assert!(
        has("/sweep/bent/model/histogram", "BarChart"),
        "{archetypes:?}"
    );
    assert!(has("/sweep/bent/model/histogram_range", "TextDocument"));
    assert!(has("/sweep/bent/model/max_vertical_grf_bw", "Scalars"));
    assert!(has(
        "/sweep/sobol/bent/model/max_vertical_grf_bw/first",
        "BarChart"
    ));
    assert!(has(
        "/sweep/sobol/bent/model/max_vertical_grf_bw/total",
        "BarChart"
    ));
    let csv = std::fs::read_to_string(out.join("samples.csv")).unwrap();
    let rows = feasible_rows(&csv, "bent/model/max_vertical_grf_bw");
    assert!(rows.len() > 100, "{} feasible rows", rows.len());
    assert_eq!(times["/sweep/bent/model/max_vertical_grf_bw"], rows);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_two_parameter_grid_records_the_map() {
    let dir = tmp("grid-scene");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("scenes/examples/one_joint/scene.rhai"))
        .unwrap()
        .replace(
            r#"pose("bent", #{ deg: #{ hip_flexion: 30.0 } });"#,
            r#"let F = param("flexion", #{ nominal: 30.0, lo: 10.0, hi: 40.0, unit: "deg", source: "test" });
pose("bent", #{ deg: #{ hip_flexion: F } });"#,
        );
    assert!(text.contains("param(\"flexion\""));
    std::fs::write(dir.join("scene.rhai"), text).unwrap();
    let out = tmp("grid");
    sweep(&[
        &dir.display().to_string(),
        "--design",
        "grid",
        "--grid",
        "flexion=10:40:4,leg_length=3",
        "--out",
        &out.display().to_string(),
    ]);
    let (archetypes, times) = decode(&out.join("sweep.rrd"));
    assert!(
        archetypes
            .get("/sweep/grid/bent/model")
            .is_some_and(|s| s.contains("Tensor")),
        "{archetypes:?}"
    );
    assert_eq!(
        times["/sweep/bent/model/max_vertical_grf_bw"],
        (0..12).collect::<BTreeSet<i64>>()
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&dir);
}
