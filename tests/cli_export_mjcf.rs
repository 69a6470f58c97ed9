//! `paleomech export-mjcf`: the ostrich scene (the one with bone meshes) is written with its STL
//! meshes in the default folder beside the document and in a `--meshes` folder; every mesh the
//! document names exists, is a binary STL of the size its triangle count says, and the command
//! prints every approximation with its measured error. Bad arguments are user errors (exit 1)
//! that leave no file behind. MuJoCo's own reading is checked by
//! `plugins/mujoco/tests/mujoco_live.rs` (`.ci/run`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("paleomech-cli-mjcf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The mesh files an MJCF document names, resolved against its folder.
fn mesh_files(xml: &Path) -> Vec<PathBuf> {
    let text = std::fs::read_to_string(xml).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.descendants()
        .filter(|n| {
            n.has_tag_name("mesh") && n.parent_element().is_some_and(|p| p.has_tag_name("asset"))
        })
        .map(|n| xml.parent().unwrap().join(n.attribute("file").unwrap()))
        .collect()
}

fn check_stl(p: &Path) {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert!(bytes.len() >= 84, "{}: too short", p.display());
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert!(n > 0, "{}: no triangles", p.display());
    assert_eq!(
        bytes.len(),
        84 + 50 * n,
        "{}: size does not match {n} facets",
        p.display()
    );
}

#[test]
fn the_ostrich_is_written_with_its_meshes_and_its_approximations_are_printed() {
    let dir = temp("ostrich");
    let xml = dir.join("ostrich.xml");
    // `--poses 5`: the approximations measured at the default pose and 5 more (fast).
    let o = run(&[
        "export-mjcf",
        "scenes/ostrich",
        "-o",
        xml.to_str().unwrap(),
        "--poses",
        "5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("17 meshes"), "{stdout}");
    assert!(
        stdout.contains("approximation: wrap surface 'R_IFE_hip' (ellipsoid"),
        "{stdout}"
    );
    assert!(
        stdout.contains("max |ΔL|") && stdout.contains("at 6 poses"),
        "{stdout}"
    );
    let meshes = mesh_files(&xml);
    assert_eq!(meshes.len(), 17);
    for m in &meshes {
        assert!(m.starts_with(dir.join("ostrich_meshes")), "{}", m.display());
        check_stl(m);
    }
    // --meshes elsewhere: named by absolute path.
    let other = temp("ostrich-stl");
    let xml2 = dir.join("ostrich2.xml");
    let o = run(&[
        "export-mjcf",
        "scenes/ostrich",
        "-o",
        xml2.to_str().unwrap(),
        "--meshes",
        other.to_str().unwrap(),
        "--poses",
        "0",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for m in mesh_files(&xml2) {
        assert!(m.starts_with(&other), "{}", m.display());
        check_stl(&m);
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&other);
}

#[test]
fn bad_arguments_are_user_errors_that_write_nothing() {
    let dir = temp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let o = run(&[
        "export-mjcf",
        "scenes/coelophysis",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is a folder"));
    let out = dir.join("missing.xml");
    let o = run(&[
        "export-mjcf",
        "scenes/no_such_scene",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
