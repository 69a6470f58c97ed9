//! Shared by the MuJoCo plugin's tests: the repository root, the Python that runs MuJoCo, MuJoCo's
//! numbers at given poses (tests/mujoco/evaluate.py), and replacing a generated section of a
//! Markdown document.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

use paleomech_engine::model::Model;
use serde_json::{Value, json};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Python to run MuJoCo with, or `None` (skip) outside CI.
pub fn mujoco_python() -> Option<PathBuf> {
    match std::env::var("PALEOMECH_MUJOCO_PYTHON") {
        Ok(p) => Some(PathBuf::from(p)),
        Err(_) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!(
                "CI=true but PALEOMECH_MUJOCO_PYTHON is not set (.ci/run sets it to the pinned mujoco venv)"
            )
        }
        Err(_) => {
            println!(
                "skipped: set PALEOMECH_MUJOCO_PYTHON to a Python with mujoco==4.1.0 (see .ci/run)"
            );
            None
        }
    }
}

/// MuJoCo's numbers at `poses` (see tests/mujoco/evaluate.py).
pub fn mujoco_values(python: &Path, xml: &Path, model: &Model, poses: &[Vec<f64>]) -> Value {
    let dir = xml.parent().unwrap();
    let input = dir.join("poses.json");
    let output = dir.join("mujoco.json");
    let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
    std::fs::write(
        &input,
        json!({"coordinates": names, "poses": poses}).to_string(),
    )
    .unwrap();
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/mujoco/evaluate.py");
    let run = Command::new(python)
        .arg(&script)
        .arg(xml)
        .arg(&input)
        .arg(&output)
        .output()
        .expect("run the MuJoCo evaluator");
    assert!(
        run.status.success(),
        "MuJoCo failed on {}: {}",
        xml.display(),
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_slice(&std::fs::read(&output).unwrap()).unwrap()
}

/// Replaces the section of the Markdown file at `path` that starts with the line `heading` (up
/// to the next `## ` heading) with `heading`'s `text` (which starts with the heading), or
/// appends it when the file has no such section; creates the file when missing.
pub fn replace_section(path: &Path, heading: &str, text: &str) {
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let (head, rest) = match old.find(heading) {
        Some(i) => {
            let tail = &old[i + heading.len()..];
            let rest = tail
                .find("\n## ")
                .map_or(String::new(), |e| tail[e..].to_string());
            (old[..i].trim_end().to_string(), rest)
        }
        None => (old.trim_end().to_string(), String::new()),
    };
    std::fs::write(
        path,
        format!("{head}\n\n{}{rest}", text.trim_end().to_string() + "\n"),
    )
    .unwrap();
}
