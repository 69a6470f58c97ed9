//! Interruption: `paleomech run` killed with SIGKILL at random moments leaves only complete
//! output files (each written to a temporary name and renamed into place), and a rerun succeeds.
//!
//! A reference run gives the duration and the files of a complete run. Then runs into one output
//! folder are killed after pseudo-random delays spread over that duration (the seed is printed;
//! set `PALEOMECH_KILL_SEED` to replay it): after each kill every file present must be
//! byte-identical to the reference (outputs are deterministic, see `tests/determinism.rs`) and
//! parse (JSON, CSV with one field count, SVG closed); the only other files allowed are the
//! temporary `.NAME.tmp-PID` of a write that was cut short. A last run must succeed and
//! give every reference file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");
const SCENE: &str = "scenes/ostrich";
const KILLS: usize = 8;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn command(out: &Path) -> Command {
    let mut c = Command::new(BIN);
    c.current_dir(root())
        .args(["run", SCENE, "--no-recording", "--out"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return BTreeMap::new();
    };
    entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// Parses a complete output file by its kind; panics with the reason when it is not.
fn check_complete(name: &str, bytes: &[u8]) {
    let text = std::str::from_utf8(bytes).unwrap_or_else(|_| panic!("{name} is not text"));
    match name.rsplit('.').next() {
        Some("json") => {
            serde_json::from_str::<serde_json::Value>(text)
                .unwrap_or_else(|e| panic!("{name} is not JSON: {e}"));
        }
        Some("csv") => {
            assert!(
                text.ends_with('\n'),
                "{name} does not end with a line break"
            );
            let fields = |l: &str| l.split(',').count();
            let mut lines = text.lines();
            let header = fields(lines.next().expect("a header"));
            for (i, l) in lines.enumerate() {
                assert_eq!(fields(l), header, "{name} line {}: {l}", i + 2);
            }
        }
        Some("svg") => assert!(text.trim_end().ends_with("</svg>"), "{name} is not closed"),
        _ => {}
    }
}

/// xorshift64*: the delays' pseudo-random sequence.
fn next(state: &mut u64) -> u64 {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    state.wrapping_mul(0x2545_f491_4f6c_dd1d)
}

#[test]
fn killed_runs_leave_only_complete_files_and_a_rerun_succeeds() {
    let tmp: PathBuf = std::env::temp_dir().join(format!("paleomech-kill-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let start = Instant::now();
    let reference_out = tmp.join("reference");
    let o = command(&reference_out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let duration = start.elapsed();
    let reference = files(&reference_out);
    assert!(
        reference.contains_key("results.json"),
        "{:?}",
        reference.keys()
    );
    for (name, bytes) in &reference {
        check_complete(name, bytes);
    }

    let mut seed: u64 = std::env::var("PALEOMECH_KILL_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_nanos() as u64
                | 1
        });
    eprintln!("PALEOMECH_KILL_SEED={seed}");
    let out = tmp.join("killed");
    let mut killed_with_outputs = 0;
    for k in 0..KILLS {
        // Delays over 0..1.1 × the reference duration, one per eighth, jittered.
        let frac = (k as f64 + (next(&mut seed) % 1000) as f64 / 1000.0) / KILLS as f64;
        let delay = duration.mul_f64(1.1 * frac);
        let mut child = command(&out).spawn().unwrap();
        std::thread::sleep(delay);
        let _ = child.kill(); // SIGKILL; fails only when the run has already finished
        let status = child.wait().unwrap();
        let present = files(&out);
        for (name, bytes) in &present {
            if let Some(rest) = name.strip_prefix('.') {
                let (target, pid) = rest
                    .rsplit_once(".tmp-")
                    .unwrap_or_else(|| panic!("kill {k} after {delay:?}: unexpected file {name}"));
                assert!(reference.contains_key(target), "temporary file of {target}");
                assert!(pid.parse::<u32>().is_ok(), "{name}");
                continue;
            }
            let expected = reference
                .get(name)
                .unwrap_or_else(|| panic!("kill {k}: unexpected output {name}"));
            check_complete(name, bytes);
            assert!(
                bytes == expected,
                "kill {k} after {delay:?} ({status}): {name} differs from a complete run's"
            );
        }
        if present.keys().any(|n| !n.starts_with('.')) {
            killed_with_outputs += 1;
        }
    }
    assert!(
        killed_with_outputs > 0,
        "no kill happened after an output was written"
    );
    let o = command(&out).output().unwrap();
    assert!(
        o.status.success(),
        "rerun: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let after = files(&out);
    for (name, bytes) in &reference {
        assert!(after.get(name) == Some(bytes), "rerun: {name} differs");
    }
    let _ = std::fs::remove_dir_all(&tmp);
}
