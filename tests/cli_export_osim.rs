//! `paleomech export-osim`: the minimal study (built in a scene from bodies, joints, a wrap sphere
//! and three muscles) and the ostrich scene, exported and re-imported with our importer: the same
//! bodies, coordinates and muscles, and the same lengths and moment arms at the default pose and
//! at 20 poses spread over the coordinate ranges (the export writes every number in shortest
//! round-trip form, so the paths agree to rounding). OpenSim 4.6's own reading of the exported
//! files is checked by `plugins/osim/tests/opensim/check_export.py` in `.ci/run`.

use std::path::{Path, PathBuf};
use std::process::Command;

use paleomech_engine::model::Model;
use paleomech_engine::paths::{PathModel, WrapHistory};
use paleomech_engine::scene::load_scene_with;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn export(scene: &str) -> (Model, Model, PathBuf) {
    let dir = std::env::temp_dir().join(format!("paleomech-export-{}", std::process::id()));
    let out = dir.join(format!("{}.osim", scene.replace('/', "_")));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args(["export-osim", scene, "-o"])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let io: std::rc::Rc<dyn paleomech_engine::scene::SceneIo> =
        std::rc::Rc::new(paleomech_osim::OsimSceneIo);
    let original = load_scene_with(&root().join(scene), Some(io))
        .unwrap()
        .model;
    let report = paleomech_osim::import_osim(&out).unwrap();
    let missing: Vec<_> = report
        .warnings
        .iter()
        .filter(|w| w.kind == paleomech_osim::WarningKind::MissingMesh)
        .collect();
    assert!(
        missing.is_empty(),
        "meshes not found after export: {missing:?}"
    );
    (original, report.model, out)
}

/// The default pose and `n` poses whose every coordinate runs through its range along the
/// golden-ratio sequence (deterministic, spread over the whole range); locked coordinates stay
/// at their default.
fn poses(model: &Model, n: usize) -> Vec<Vec<f64>> {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut v = vec![model.default_coordinates()];
    for j in 1..=n {
        v.push(
            model
                .coordinates
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    if c.locked {
                        return c.default;
                    }
                    let u = ((j * (k + 1)) as f64 * phi).fract();
                    c.range[0] + u * (c.range[1] - c.range[0])
                })
                .collect(),
        );
    }
    v
}

fn compare(scene: &str) {
    let (original, mut again, out) = export(scene);
    assert_eq!(again.bodies.len(), original.bodies.len());
    assert_eq!(again.joints.len(), original.joints.len());
    let names =
        |m: &Model| -> Vec<String> { m.coordinates.iter().map(|c| c.name.clone()).collect() };
    assert_eq!(names(&again), names(&original));
    let muscles = |m: &Model| -> Vec<String> { m.muscles.iter().map(|c| c.name.clone()).collect() };
    assert_eq!(muscles(&again), muscles(&original));
    // The importer gives OpenSim wrap mode; compare the geometry in the scene's own mode.
    again.wrap_mode = original.wrap_mode;
    let (pa, pb) = (
        PathModel::new(&original).unwrap(),
        PathModel::new(&again).unwrap(),
    );
    let (mut ha, mut hb) = (WrapHistory::new(&pa), WrapHistory::new(&pb));
    let mut worst = (0.0f64, 0.0f64);
    for q in poses(&original, 20) {
        for (ra, rb) in pa
            .evaluate(&q, &mut ha)
            .iter()
            .zip(pb.evaluate(&q, &mut hb))
        {
            worst.0 = worst.0.max((ra.length - rb.length).abs());
            for (a, b) in ra.moment_arms.iter().zip(&rb.moment_arms) {
                worst.1 = worst.1.max((a - b).abs());
            }
        }
    }
    assert!(
        worst.0 < 1e-12 && worst.1 < 1e-12,
        "{scene}: max |ΔL| {} m, |Δr| {} m",
        worst.0,
        worst.1
    );
    let _ = std::fs::remove_file(out);
}

#[test]
fn the_minimal_study_exports_and_reimports_with_the_same_paths() {
    compare("scenes/examples/minimal_study");
}

#[test]
fn the_ostrich_scene_exports_and_reimports_with_the_same_paths() {
    compare("scenes/ostrich");
}

#[test]
fn a_folder_as_output_is_a_user_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "export-osim",
            "scenes/examples/minimal_study",
            "-o",
            "scenes",
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is a folder"));
}

/// The output folder reached through a symbolic link to a folder elsewhere (CI machines link
/// `/tmp`): the mesh references must resolve the way the file system resolves `..`, physically.
#[cfg(unix)]
#[test]
fn meshes_resolve_when_the_output_folder_is_a_link() {
    let base = std::env::temp_dir().join(format!("paleomech-export-link-{}", std::process::id()));
    let real = base.join("deep").join("real");
    std::fs::create_dir_all(&real).unwrap();
    let link = base.join("link");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let out = link.join("ostrich.osim");
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args(["export-osim", "scenes/ostrich", "-o"])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let meshes: Vec<&str> = text
        .split("<mesh_file>")
        .skip(1)
        .map(|s| s.split("</mesh_file>").next().unwrap())
        .collect();
    assert_eq!(
        meshes.len(),
        17,
        "the ostrich has 17 meshes (pelvis, 8 a leg)"
    );
    for m in meshes {
        assert!(link.join(m).is_file(), "{m} does not resolve from {link:?}");
        // OpenSim 4.6 does not resolve a `..` against the model's folder.
        assert!(!m.contains(".."), "{m} climbs out of the output folder");
    }
    let _ = std::fs::remove_dir_all(&base);
}
