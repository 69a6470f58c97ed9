//! The README's scene (`scenes/examples/minimal_study`) runs end to end and its results are
//! self-consistent, so the example a new user copies is known to work.

use std::path::Path;
use std::process::Command;

#[test]
fn the_readme_scene_runs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let scene =
        std::fs::read_to_string(root.join("scenes/examples/minimal_study/scene.rhai")).unwrap();
    // The README quotes the scene from its fourth line on.
    let quoted: String = scene.lines().skip(3).collect::<Vec<_>>().join("\n");
    assert!(
        readme.contains(&quoted),
        "README's scene differs from scenes/examples/minimal_study"
    );
    let out = std::env::temp_dir().join(format!("paleomech-minimal-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "run",
            "scenes/examples/minimal_study",
            "--no-recording",
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(root)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    for c in r["combinations"].as_array().unwrap() {
        let lam = c["max_vertical_grf_bw"].as_f64().unwrap();
        assert!(lam > 0.0);
        assert!((lam - c["bisection_grf_bw"].as_f64().unwrap()).abs() < 1e-3);
        assert!(c["grf_com_offset_m"].as_f64().unwrap().abs() < 1e-9);
        // The rapier replay of the SO solution at 0.8 λ* is an equilibrium.
        let a = c["replay"]["initial_max_generalized_acceleration"]
            .as_f64()
            .unwrap();
        assert!(a < 1e-6, "initial |q̈| {a}");
        assert!(c["replay"]["drift_deg_after_50ms"].as_f64().unwrap() < 1e-3);
    }
    assert!(!out.join("recording.rrd").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn timings_print_one_line_per_stage_and_a_total() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("paleomech-timings-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "run",
            "scenes/examples/minimal_study",
            "--out",
            out.to_str().unwrap(),
            "--timings",
        ])
        .current_dir(root)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let seconds = |stage: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("timing {stage}: ")))
            .unwrap_or_else(|| panic!("no timing line for {stage} in:\n{text}"));
        line.trim_start_matches(&format!("timing {stage}: "))
            .trim_end_matches(" s")
            .parse()
            .unwrap()
    };
    let stages = ["scene", "model", "study", "replays", "outputs", "recording"];
    let sum: f64 = stages.iter().map(|s| seconds(s)).sum();
    let total = seconds("total");
    assert!(stages.iter().all(|s| seconds(s) >= 0.0));
    // The stages cover the run: their sum is the total to the printed rounding (1 ms each).
    assert!(
        (total - sum).abs() <= 0.001 * (stages.len() + 1) as f64 + 0.002,
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
