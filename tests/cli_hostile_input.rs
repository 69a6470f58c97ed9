//! Hostile input on the command line: every number option refuses NaN and infinities (naming the
//! option), and a truncated mesh is refused by `paleomech fit` with the file and the line where
//! it ends (issue 21: an OBJ cut inside its 6th vertex used to be fitted as 6 points).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"))
}

const MESH: &str = "engine/tests/data/bishop2021-femoral-head/Femoral_head.obj";

/// Each command with one number option left for the value under test (`{}`).
const NUMBER_OPTIONS: &[&[&str]] = &[
    &["rom", "scenes/ostrich", "--joint", "R_hip", "--step", "{}"],
    &[
        "rom",
        "scenes/ostrich",
        "--joint",
        "R_hip",
        "--ignore-within",
        "{}",
    ],
    &[
        "rom",
        "scenes/ostrich",
        "--joint",
        "R_hip",
        "--articular",
        "{}",
    ],
    &[
        "rom",
        "scenes/ostrich",
        "--joint",
        "R_hip",
        "--articular",
        "0.01",
        "--articular-radius",
        "{}",
    ],
    &[
        "rom",
        "scenes/ostrich",
        "--joint",
        "R_hip",
        "--articular",
        "0.01",
        "--articular-target",
        "{}",
    ],
    &[
        "rom",
        "scenes/ostrich",
        "--joint",
        "R_hip",
        "--translation-box",
        "{}",
    ],
    &["continuity", "scenes/ostrich", "--step-deg", "{}"],
    &["continuity", "scenes/ostrich", "--step-m", "{}"],
    &["continuity", "scenes/ostrich", "--threshold-m", "{}"],
    &[
        "fit",
        MESH,
        "--shape",
        "sphere",
        "--normal",
        "0,0,1",
        "--max-angle",
        "{}",
    ],
    &["mass", MESH, "--density", "{}"],
    &[
        "playback",
        "scenes/ostrich",
        "--motion",
        "m.mot",
        "--ground-height",
        "{}",
    ],
    &[
        "playback",
        "scenes/ostrich",
        "--motion",
        "m.mot",
        "--foot-stiffness",
        "{}",
    ],
    &[
        "playback",
        "scenes/ostrich",
        "--motion",
        "m.mot",
        "--dt",
        "{}",
    ],
    &[
        "sweep",
        "scenes/examples/one_joint",
        "--design",
        "grid",
        "--grid",
        "leg_length={}:1:3",
    ],
];

#[test]
fn number_options_refuse_nan_and_infinities() {
    for args in NUMBER_OPTIONS {
        let option = args
            .iter()
            .rev()
            .find(|a| a.starts_with("--"))
            .expect("an option");
        for bad in ["NaN", "inf", "-inf", "1e999"] {
            // `--option=value`, so that "-inf" is not taken for a flag
            let mut args: Vec<String> = args.iter().map(|a| a.replace("{}", bad)).collect();
            let value = args.pop().unwrap();
            let opt = args.pop().unwrap();
            args.push(format!("{opt}={value}"));
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = run(&refs);
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success(), "{args:?} was accepted");
            assert!(
                err.contains(option) && err.contains("not a finite number"),
                "{args:?}: {err}"
            );
        }
    }
}

#[test]
fn fit_refuses_an_obj_cut_mid_line() {
    let text = std::fs::read_to_string(root().join(MESH)).unwrap();
    // Cut inside the 6th vertex record, as a copy interrupted there would be.
    let sixth = text.match_indices("\nv ").nth(5).unwrap().0 + 1;
    let cut = sixth + text[sixth..].find('\n').unwrap() - 3;
    let dir: PathBuf =
        std::env::temp_dir().join(format!("paleomech-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cut.obj");
    std::fs::write(&file, &text[..cut]).unwrap();
    let line = 1 + text[..cut].matches('\n').count();
    let o = run(&["fit", file.to_str().unwrap(), "--shape", "sphere", "--json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success(),
        "a truncated OBJ was fitted: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(
        err.contains("cut.obj")
            && err.contains(&format!("line {line}"))
            && err.contains("truncated"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
