//! Reproducibility: `paleomech run` gives byte-identical `results.json` and CSV files for the
//! Coelophysis, ostrich and human scenes across runs, with `RAYON_NUM_THREADS=1` and `=2`, and
//! from another working directory (the scene named by its absolute path); `paleomech rom` gives a
//! byte-identical map CSV likewise (a 30° grid of the ostrich right hip, to stay quick in debug
//! builds).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh, empty temporary folder for this test process.
fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "paleomech-determinism-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `paleomech ARGS` in `cwd` with `threads` Rayon threads; panics with stderr on failure.
fn paleomech(cwd: &Path, threads: &str, args: &[&std::ffi::OsStr]) {
    let o = Command::new(BIN)
        .current_dir(cwd)
        .env("RAYON_NUM_THREADS", threads)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"));
    assert!(
        o.status.success(),
        "{args:?} (threads {threads}, in {}) failed: {}",
        cwd.display(),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `results.json` and every `.csv` of an output folder, by name.
fn results(out: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    for e in std::fs::read_dir(out).unwrap() {
        let path = e.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name == "results.json" || name.ends_with(".csv") {
            files.insert(name, std::fs::read(&path).unwrap());
        }
    }
    files
}

fn assert_same(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>, what: &str) {
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "{what}: different files"
    );
    for (name, bytes) in a {
        assert!(bytes == &b[name], "{what}: {name} differs");
    }
}

/// Three runs of `scene`: 1 thread and 2 threads from the repository (scene path relative), and
/// 2 threads from a temporary folder (scene path absolute).
fn scene_is_reproducible(scene: &str) {
    let rel = format!("scenes/{scene}");
    let abs = root().join(&rel);
    let tmp = temp(scene);
    let mut runs = Vec::new();
    for (k, (threads, cwd, path)) in [
        ("1", root(), Path::new(&rel)),
        ("2", root(), Path::new(&rel)),
        ("2", tmp.as_path(), abs.as_path()),
    ]
    .into_iter()
    .enumerate()
    {
        let out = tmp.join(format!("out{k}"));
        paleomech(
            cwd,
            threads,
            &[
                "run".as_ref(),
                path.as_os_str(),
                "--no-recording".as_ref(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
        );
        runs.push(results(&out));
    }
    assert!(
        runs[0].contains_key("results.json"),
        "{scene}: no results.json"
    );
    assert!(
        runs[0].keys().any(|k| k.ends_with(".csv")),
        "{scene}: no CSV"
    );
    assert_same(&runs[0], &runs[1], &format!("{scene}: 1 vs 2 threads"));
    assert_same(
        &runs[1],
        &runs[2],
        &format!("{scene}: another working directory"),
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn coelophysis_run_is_byte_identical() {
    scene_is_reproducible("coelophysis");
}

#[test]
fn ostrich_run_is_byte_identical() {
    scene_is_reproducible("ostrich");
}

#[test]
fn human_run_is_byte_identical() {
    scene_is_reproducible("human");
}

#[test]
fn rom_csv_is_byte_identical() {
    let tmp = temp("rom");
    let abs = root().join("scenes/ostrich");
    let mut maps = Vec::new();
    for (k, (threads, cwd, path)) in [
        ("1", root(), Path::new("scenes/ostrich")),
        ("2", tmp.as_path(), abs.as_path()),
    ]
    .into_iter()
    .enumerate()
    {
        let csv = tmp.join(format!("rom{k}.csv"));
        paleomech(
            cwd,
            threads,
            &[
                "rom".as_ref(),
                path.as_os_str(),
                "--joint".as_ref(),
                "R_hip".as_ref(),
                "--step".as_ref(),
                "30".as_ref(),
                "--out".as_ref(),
                csv.as_os_str(),
            ],
        );
        maps.push(std::fs::read(&csv).unwrap());
    }
    // 13 × 7 × 13 poses of a 30° grid plus the header
    assert!(maps[0].split(|&b| b == b'\n').count() > 1000);
    assert!(
        maps[0] == maps[1],
        "the ROM CSV differs between 1 and 2 threads"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
