//! `paleomech sweep` end to end on the one-joint scene (λ* ∝ 1/leg length, closed form in its
//! header): determinism and sharding (shards + merge = the unsharded sweep, byte for byte),
//! resumption, Sobol indices of a one-parameter model, the grid map with an infeasible region,
//! the Slurm scripts, and the errors for bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");
const SCENE: &str = "scenes/examples/one_joint";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("paleomech-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sweep(args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(root())
        .arg("sweep")
        .args(args)
        .output()
        .expect("run paleomech sweep")
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn err(o: &Output) -> String {
    assert!(
        !o.status.success(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn shards_merged_equal_the_whole_sweep_and_resume() {
    let whole = tmp("whole");
    let w = whole.display().to_string();
    ok(&sweep(&[
        SCENE,
        "--samples",
        "30",
        "--design",
        "lhs",
        "--seed",
        "7",
        "--out",
        &w,
    ]));
    let parts = tmp("parts");
    let p = parts.display().to_string();
    for i in 0..3 {
        let shard = format!("{i}/3");
        ok(&sweep(&[
            SCENE,
            "--samples",
            "30",
            "--design",
            "lhs",
            "--seed",
            "7",
            "--shard",
            &shard,
            "--out",
            &p,
        ]));
    }
    // A rerun of a finished shard is skipped.
    let again = ok(&sweep(&[
        SCENE,
        "--samples",
        "30",
        "--design",
        "lhs",
        "--seed",
        "7",
        "--shard",
        "1/3",
        "--out",
        &p,
    ]));
    assert!(again.contains("already done"), "{again}");
    ok(&sweep(&["merge", &p]));
    assert_eq!(
        read(&whole.join("samples.csv")),
        read(&parts.join("samples.csv"))
    );
    assert_eq!(
        read(&whole.join("summary.json")),
        read(&parts.join("summary.json"))
    );
    // λ* ∝ 1/L: every sample of model Fmax is the closed form 0.6 × 0.5 / L of its nominal.
    let s: Value = serde_json::from_str(&read(&whole.join("summary.json"))).unwrap();
    assert_eq!(s["n_samples"], 30);
    assert_eq!(s["design"], "lhs");
    assert_eq!(s["failures"]["count"], 0);
    let text = read(&whole.join("samples.csv"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (l, lam) = (
        header.iter().position(|h| *h == "leg_length").unwrap(),
        header
            .iter()
            .position(|h| *h == "bent/model/max_vertical_grf_bw")
            .unwrap(),
    );
    let rows: Vec<(f64, f64)> = lines
        .map(|r| {
            let v: Vec<&str> = r.split(',').collect();
            (v[l].parse().unwrap(), v[lam].parse().unwrap())
        })
        .collect();
    let (l0, lam0) = rows[0];
    for (leg, lambda) in &rows {
        assert!((leg - 0.4).abs() <= 0.2 + 1e-12);
        assert!(
            (lambda * leg - lam0 * l0).abs() < 1e-9 * lam0 * l0,
            "{leg} {lambda}"
        );
    }
    // A shard of another seed cannot be merged with these.
    ok(&sweep(&[
        SCENE,
        "--samples",
        "30",
        "--design",
        "lhs",
        "--seed",
        "8",
        "--shard",
        "0/3",
        "--out",
        &p,
    ]));
    let e = err(&sweep(&["merge", &p]));
    assert!(e.contains("seed") && e.contains("cannot be merged"), "{e}");
}

#[test]
fn sobol_of_a_one_parameter_model_gives_it_everything() {
    let out = tmp("sobol");
    let o = out.display().to_string();
    ok(&sweep(&[
        SCENE,
        "--samples",
        "60",
        "--design",
        "sobol",
        "--seed",
        "3",
        "--out",
        &o,
    ]));
    let s: Value = serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert_eq!(s["n_samples"], 60 * 3);
    let ix = &s["sobol"]["bent/model/max_vertical_grf_bw"]["leg_length"];
    // With one parameter A_B^(1) = B exactly, so the first-order index is 1 to rounding.
    assert!((ix["first"].as_f64().unwrap() - 1.0).abs() < 1e-12, "{ix}");
    // The total index estimates Var(f)/V with O(N^-1/2) noise (N = 60 base rows).
    assert!((ix["total"].as_f64().unwrap() - 1.0).abs() < 0.3, "{ix}");
    assert!(out.join("sobol.svg").exists());
}

#[test]
fn a_grid_records_infeasible_samples_with_their_reason() {
    // The one-joint scene with the hip angle as a second parameter: at 0° the GRF passes through
    // the hip (no moment to resist: the LP is unbounded, so no λ*), at −30° the one extensor
    // would have to push (λ* = 0), at 30° the closed form holds.
    let dir = tmp("grid-scene");
    std::fs::create_dir_all(&dir).unwrap();
    let text = read(&root().join(SCENE).join("scene.rhai")).replace(
        r#"pose("bent", #{ deg: #{ hip_flexion: 30.0 } });"#,
        r#"let F = param("flexion", #{ nominal: 30.0, lo: -30.0, hi: 30.0, unit: "deg", source: "test" });
pose("bent", #{ deg: #{ hip_flexion: F } });"#,
    );
    assert!(text.contains("param(\"flexion\""));
    std::fs::write(dir.join("scene.rhai"), text).unwrap();
    let out = tmp("grid");
    let o = out.display().to_string();
    let d = dir.display().to_string();
    ok(&sweep(&[
        &d,
        "--design",
        "grid",
        "--grid",
        "flexion=-30:30:3,leg_length=2",
        "--out",
        &o,
    ]));
    let s: Value = serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert_eq!(s["n_samples"], 6);
    let failures = s["failures"]["count"].as_u64().unwrap();
    assert!(failures >= 2, "{s}");
    assert!(!s["failures"]["reasons"].as_object().unwrap().is_empty());
    let csv = read(&out.join("samples.csv"));
    // Columns: row, flexion, leg_length, error, bent/model/max_vertical_grf_bw, …, bent/model/error.
    for line in csv.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        let flexion: f64 = v[1].parse().unwrap();
        let lambda = v[4].parse::<f64>().ok();
        match flexion {
            f if f < -1.0 => assert!(lambda.unwrap() < 1e-9, "{line}"),
            f if f > 1.0 => assert!(lambda.unwrap() > 1.0, "{line}"),
            _ => assert!(lambda.is_none() && !v[9].is_empty(), "{line}"),
        }
    }
    assert!(out.join("grid.svg").exists());
    // Bad input.
    let e = err(&sweep(&[
        &d,
        "--design",
        "grid",
        "--grid",
        "flexion=30:-30:3,leg_length=2",
        "--out",
        &o,
    ]));
    assert!(e.contains("lo < hi"), "{e}");
    let e = err(&sweep(&[SCENE, "--params", "nope", "--out", &o]));
    assert!(
        e.contains("unknown param \"nope\"") && e.contains("leg_length"),
        "{e}"
    );
    let e = err(&sweep(&[SCENE, "--design", "halton", "--out", &o]));
    assert!(e.contains("unknown design"), "{e}");
}

#[test]
fn a_bad_distribution_is_a_positioned_scene_error() {
    let dir = tmp("bad-dist");
    std::fs::create_dir_all(&dir).unwrap();
    let text = read(&root().join(SCENE).join("scene.rhai"))
        .replace(r#"unit: "m","#, r#"unit: "m", dist: "normal","#);
    std::fs::write(dir.join("scene.rhai"), text).unwrap();
    let e = err(&sweep(&[
        &dir.display().to_string(),
        "--out",
        &tmp("bd").display().to_string(),
    ]));
    assert!(e.contains("leg_length") && e.contains("needs sd"), "{e}");
    assert!(e.contains("scene.rhai"), "{e}");
}

#[test]
fn slurm_scripts_use_a_job_array_and_a_dependent_merge() {
    let out = tmp("slurm");
    let o = out.display().to_string();
    ok(&sweep(&[
        "slurm",
        SCENE,
        "--samples",
        "20",
        "--seed",
        "5",
        "--tasks",
        "4",
        "--partition",
        "short",
        "--time",
        "00:10:00",
        "--cpus",
        "2",
        "--out",
        &o,
    ]));
    let a = read(&out.join("sweep.sbatch"));
    assert!(a.contains("#SBATCH --array=0-3"), "{a}");
    assert!(a.contains("#SBATCH --partition=short") && a.contains("#SBATCH --cpus-per-task=2"));
    assert!(
        a.contains("--shard \"${SLURM_ARRAY_TASK_ID}/4\"") && a.contains("--seed 5"),
        "{a}"
    );
    let m = read(&out.join("merge.sbatch"));
    assert!(m.contains("sweep merge"), "{m}");
    let e = err(&sweep(&[
        "slurm",
        SCENE,
        "--samples",
        "3",
        "--tasks",
        "4",
        "--out",
        &o,
    ]));
    assert!(e.contains("exceeds"), "{e}");
}
