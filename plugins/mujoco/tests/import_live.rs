//! Live differential test of `import_mjcf` against MuJoCo (issue 19):
//!
//! * **MyoLeg** (myo-sim 0.2.3's bilateral legs, written fresh by `myo-sim` with its meshes):
//!   imported, then our tendon lengths and moment arms (r = −∂L/∂q, MuJoCo's −`ten_J` chained
//!   through the 14 joint equalities) and every body pose at the default pose and 100 uniform
//!   poses vs MuJoCo's (`tests/mujoco/evaluate.py`), to 1e-9; each muscle's Fmax, L0 and LT vs
//!   MuJoCo's compiled values. The stored copy `tests/data/mujoco/myolegs.xml` must be the fresh
//!   file without its `meshdir`/`texturedir` (its provenance).
//! * **Round trip**: the Coelophysis, the ostrich and the human exported with `export_mjcf`, then
//!   imported: lengths and moment arms vs MuJoCo on the same file, to 1e-9.
//!
//! The results rewrite the "MuJoCo import" section of docs/validation.md. Skipped (with a
//! message) without `PALEOMECH_MUJOCO_PYTHON`, except under `CI=true`.

mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::rc::Rc;

use common::{mujoco_python, mujoco_values, repo};
use paleomech_engine::model::Model;
use paleomech_engine::paths::{PathModel, uniform_poses};
use paleomech_engine::scene::load_scene_with;
use paleomech_mujoco::approximate::values;
use paleomech_mujoco::{ExportOptions, export_mjcf, import_mjcf};
use paleomech_osim::OsimSceneIo;
use serde_json::Value;

/// Lengths (m), moment arms (m), body positions (m) and rotation-matrix elements.
const EXACT: f64 = 1e-9;
/// Seed of the comparison poses.
const SEED: u64 = 20_260_019;

/// One model's comparison.
#[derive(Default)]
struct Row {
    name: String,
    poses: usize,
    tendons: usize,
    coordinates: usize,
    couplers: usize,
    wraps: usize,
    length: f64,
    moment_arm: f64,
    body_pose: f64,
    strength: f64,
    /// Muscles whose MuJoCo LT is negative (the engine keeps 0).
    negative_lt: Vec<String>,
    /// Largest mass-property difference of the bodies that agree (see [`compare`]).
    mass: f64,
    /// Bodies whose mass properties differ from MuJoCo's compiled ones, with the difference.
    mass_differs: Vec<String>,
}

/// Writes MyoLeg (with its absolute meshdir) into `dir` with myo-sim; returns the path.
fn fresh_myoleg(python: &Path, dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let out = dir.join("myolegs.xml");
    let code = format!(
        "import warnings, myo_sim\nwith warnings.catch_warnings():\n    warnings.simplefilter('ignore')\n    xml = myo_sim.FRAGMENT_SPEC_BUILDERS['myolegs']().to_xml()\nopen({:?}, 'w').write(xml)\n",
        out.display().to_string()
    );
    let run = Command::new(python).arg("-c").arg(code).output().unwrap();
    assert!(
        run.status.success(),
        "myo-sim could not write MyoLeg: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    out
}

/// Compares the imported `model` with MuJoCo on `xml` at the default pose and 100 uniform poses.
fn compare(python: &Path, name: &str, xml: &Path, model: &Model) -> Row {
    let mut poses = vec![model.default_coordinates()];
    poses.extend(uniform_poses(model, 100, SEED));
    let mj: Value = mujoco_values(python, xml, model, &poses);
    let ours = values(model, &poses).unwrap();
    let coords: Vec<usize> = mj["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| model.coordinate_index(v.as_str().unwrap()).unwrap())
        .collect();
    let mut row = Row {
        name: name.into(),
        poses: poses.len(),
        tendons: model.muscles.len(),
        coordinates: coords.len(),
        couplers: model.couplers.len(),
        wraps: model.muscles.iter().map(|m| m.wraps.len()).sum(),
        ..Row::default()
    };
    assert_eq!(
        mj["tendons"].as_array().unwrap().len(),
        model.muscles.len(),
        "{name}: one muscle per tendon"
    );
    let actuators = mj["muscles"].as_array().unwrap();
    assert_eq!(
        actuators.len(),
        model.muscles.len(),
        "{name}: one muscle actuator per tendon"
    );
    for a in actuators {
        let muscle = a["name"].as_str().unwrap();
        let m = model
            .muscles
            .iter()
            .find(|m| m.name == muscle)
            .unwrap_or_else(|| panic!("{name}: muscle {muscle} is named after its actuator"));
        for (key, ours) in [
            ("force", m.fmax),
            ("optimal_fibre_length", m.optimal_fibre_length),
            ("tendon_length", m.tendon_slack_length),
        ] {
            let theirs = a[key].as_f64().unwrap();
            if key == "tendon_length" && theirs < 0.0 {
                // MuJoCo's LT = lr₀ − r₀·L0 is negative: the engine keeps 0 and warns.
                assert_eq!(ours, 0.0, "{name}: {muscle}'s negative LT is set to 0");
                row.negative_lt.push(format!("{muscle} ({theirs:.4} m)"));
                continue;
            }
            let d = (theirs - ours).abs() / ours.abs().max(1.0);
            row.strength = row.strength.max(d);
        }
    }
    for (k, v) in mj["qpos0"].as_object().unwrap() {
        let c = model.coordinate_index(k).unwrap();
        assert!(
            (v.as_f64().unwrap() - model.coordinates[c].default).abs() <= 1e-15,
            "{name}: qpos0 of {k} is the default"
        );
    }
    // Mass properties: mass (relative), COM (m) and inertia (relative to its largest element).
    for (b, body) in mj["bodies"].as_array().unwrap().iter().enumerate().skip(1) {
        let ours = &model.bodies[model.body_index(body.as_str().unwrap()).unwrap() - 1];
        let theirs = &mj["mass"][b];
        let m = theirs["mass"].as_f64().unwrap();
        let mut e = (m - ours.mass).abs() / m.max(1e-12);
        for k in 0..3 {
            e = e.max((theirs["com"][k].as_f64().unwrap() - ours.com[k]).abs());
            let scale = (0..9)
                .map(|i| theirs["inertia"][i].as_f64().unwrap().abs())
                .fold(1e-300, f64::max);
            for c in 0..3 {
                let d = theirs["inertia"][3 * k + c].as_f64().unwrap() - ours.inertia.col(c)[k];
                e = e.max(d.abs() / scale);
            }
        }
        if e > EXACT {
            row.mass_differs.push(format!("{} ({e:.1e})", ours.name));
        } else {
            row.mass = row.mass.max(e);
        }
    }
    let tree = PathModel::new(model).unwrap();
    let mut worst = String::new();
    for (p, q) in poses.iter().enumerate() {
        let mp = &mj["poses"][p];
        for i in 0..model.muscles.len() {
            let dl = (mp["lengths"][i].as_f64().unwrap() - ours[p].lengths[i]).abs();
            if dl > row.length {
                row.length = dl;
                worst = format!("{} at pose {p}", model.muscles[i].name);
            }
            for (c, &k) in coords.iter().enumerate() {
                let r = mp["moment_arms"][i][c].as_f64().unwrap();
                let dr = (r - ours[p].moment_arms_of(i)[k]).abs();
                if dr > row.moment_arm {
                    row.moment_arm = dr;
                    worst = format!(
                        "{} about {} at pose {p}",
                        model.muscles[i].name, model.coordinates[k].name
                    );
                }
            }
        }
        let mut qr = q.clone();
        tree.tree().apply_couplers(&mut qr);
        let x = tree.tree().poses(&qr);
        for (b, body) in mj["bodies"].as_array().unwrap().iter().enumerate().skip(1) {
            let bi = model.body_index(body.as_str().unwrap()).unwrap();
            for k in 0..3 {
                let d = (mp["xpos"][b][k].as_f64().unwrap() - x[bi].translation[k]).abs();
                row.body_pose = row.body_pose.max(d);
                for c in 0..3 {
                    let d = (mp["xmat"][b][3 * k + c].as_f64().unwrap() - x[bi].matrix3.col(c)[k])
                        .abs();
                    row.body_pose = row.body_pose.max(d);
                }
            }
        }
    }
    assert!(
        row.length <= EXACT && row.moment_arm <= EXACT && row.body_pose <= EXACT,
        "{name}: imported model vs MuJoCo: |ΔL| {:.3e} m, |Δr| {:.3e} m, body poses {:.3e} (worst: {worst})",
        row.length,
        row.moment_arm,
        row.body_pose
    );
    assert!(
        row.strength <= 1e-12,
        "{name}: Fmax, L0 or LT differ from MuJoCo's by {:.3e}",
        row.strength
    );
    row
}

fn section(rows: &[Row]) -> String {
    let mut s = String::from("## MuJoCo 4.1.0 (import_mjcf)\n\n");
    s.push_str(
        "Regenerated by `cargo test -p paleomech-mujoco --test import_live` with\n\
         `PALEOMECH_MUJOCO_PYTHON` naming a Python with `mujoco==4.1.0` and `myo-sim==0.2.3`.\n\
         Each MJCF file is imported with `import_mjcf` (MuJoCo wrap mode) and loaded in MuJoCo;\n\
         MuJoCo's `ten_length`, moment arms r = −∂L/∂q = −`ten_J` (chained through the joint\n\
         equalities, which the importer makes couplers) and body poses (`xpos`, `xmat`) are compared\n\
         with the engine's at the default pose and 100 uniform poses. MyoLeg is myo-sim's own file;\n\
         the others are this repository's scenes exported with `export_mjcf` and read back.\n\n",
    );
    s.push_str("| model | poses | tendons | independent coordinates | couplers | wrap geoms on paths | max \\|ΔL\\| (m) | max \\|Δr\\| (m) | body poses | Fmax, L0, LT (relative) | mass properties |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e}{} |",
            r.name,
            r.poses,
            r.tendons,
            r.coordinates,
            r.couplers,
            r.wraps,
            r.length,
            r.moment_arm,
            r.body_pose,
            r.strength,
            r.mass,
            if r.mass_differs.is_empty() {
                String::new()
            } else {
                format!("; differ: {}", r.mass_differs.join(", "))
            }
        );
    }
    s.push_str(
        "\nMass properties: the largest of the relative mass difference, the COM difference (m) and \
         the inertia difference relative to its largest element, against MuJoCo's compiled \
         `body_mass`, `body_ipos` and `body_iquat`/`body_inertia`. Bodies listed as differing: \
         MyoLeg's talus and toes get their mass from mesh geoms, which the importer integrates \
         exactly (the toes' open mesh through its convex hull, with a warning) while MuJoCo's \
         default `legacy` mesh inertia does not; the exported ostrich pelvis has an inertia that \
         violates the triangle inequality, which MuJoCo's `balanceinertia` (written by \
         `export_mjcf`) changes at compile time. Paths do not depend on masses.\n\n",
    );
    for r in rows.iter().filter(|r| !r.negative_lt.is_empty()) {
        let _ = writeln!(
            s,
            "{}: MuJoCo's tendon slack length LT = lengthrange₀ − range₀·L0 is negative for {}; \
             the importer sets it to 0 and warns (a negative length cannot be a tendon).\n",
            r.name,
            r.negative_lt.join(", ")
        );
    }
    s
}

#[test]
fn imported_models_match_mujoco() {
    let Some(python) = mujoco_python() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("paleomech-mjcf-import-{}", std::process::id()));
    let xml = fresh_myoleg(&python, &dir.join("myoleg"));
    // The stored copy is this file without the machine's absolute asset folders.
    let fresh = std::fs::read_to_string(&xml).unwrap();
    let stripped: String = {
        let mut s = fresh.clone();
        for key in [" meshdir=\"", " texturedir=\""] {
            if let Some(i) = s.find(key) {
                let end = i + key.len() + s[i + key.len()..].find('"').unwrap() + 1;
                s.replace_range(i..end, "");
            }
        }
        s
    };
    let stored = std::fs::read_to_string(repo().join("tests/data/mujoco/myolegs.xml")).unwrap();
    assert!(
        stored == stripped,
        "tests/data/mujoco/myolegs.xml is not myo-sim 0.2.3's MyoLeg (see its PROVENANCE.md)"
    );
    let imported = import_mjcf(&xml).unwrap_or_else(|e| panic!("MyoLeg: {e}"));
    let mut rows = vec![compare(
        &python,
        "MyoLeg (myo-sim 0.2.3)",
        &xml,
        &imported.model,
    )];
    for scene in ["coelophysis", "ostrich", "human"] {
        let io: Rc<dyn paleomech_engine::scene::SceneIo> = Rc::new(OsimSceneIo);
        let model = load_scene_with(&repo().join("scenes").join(scene), Some(io))
            .unwrap()
            .model;
        let export = export_mjcf(
            &model,
            &ExportOptions {
                poses: 0,
                mesh_folder: None,
                ..ExportOptions::default()
            },
        )
        .unwrap();
        let path = dir.join(format!("{scene}.xml"));
        std::fs::write(&path, &export.xml).unwrap();
        let back = import_mjcf(&path).unwrap_or_else(|e| panic!("{scene}: {e}"));
        rows.push(compare(
            &python,
            &format!("{scene} (export_mjcf, then import_mjcf)"),
            &path,
            &back.model,
        ));
    }
    let _ = std::fs::remove_dir_all(&dir);
    common::replace_section(
        &repo().join("docs/validation.md"),
        "## MuJoCo 4.1.0 (import_mjcf)",
        &section(&rows),
    );
}
