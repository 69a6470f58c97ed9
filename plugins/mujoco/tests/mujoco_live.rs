//! Live differential test of `export_mjcf` against MuJoCo (issue 19): the ostrich, the human,
//! the Coelophysis, the minimal study and OpenSim's arm26 are exported, loaded in MuJoCo (`tests/mujoco/evaluate.py`, the `mujoco`
//! Python package pinned in `.ci/run`), and MuJoCo's tendon lengths (`ten_length`) and moment
//! arms (r = −∂L/∂q = −`ten_J`, chained through the joint equalities) at the measurement poses
//! and at 50 more uniform poses are compared with the engine's:
//!
//! * against the MuJoCo-equivalent model (what the exporter says MuJoCo computes): every tendon,
//!   and every body pose, to 1e-9 — the document carries it exactly;
//! * against the model itself in geodesic wrap mode: to 1e-9 for every muscle no approximation
//!   touches; for the others the difference is the exporter's measured figure, which MuJoCo
//!   must reproduce to 1e-9;
//! * MuJoCo's `qpos0` is the default pose, and each `<muscle>` has our Fmax and, through its
//!   `lengthrange`, our optimal fibre length (L0) and tendon slack length (LT).
//!
//! The results rewrite the "MuJoCo" section of docs/validation.md. `PALEOMECH_MUJOCO_PYTHON`
//! names a Python with `mujoco`; without it the test prints that it skipped, except under
//! `CI=true`, where it fails.

mod common;

use common::{mujoco_python, mujoco_values, repo};

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::rc::Rc;

use paleomech_engine::model::{Model, WrapMode};
use paleomech_engine::paths::{PathModel, uniform_poses};
use paleomech_engine::scene::load_scene_with;
use paleomech_mujoco::approximate::values;
use paleomech_mujoco::{ExportOptions, MjcfExport, export_mjcf};
use paleomech_osim::OsimSceneIo;
use serde_json::Value;

/// Lengths (m), moment arms (m) and body poses where the geometry is carried exactly.
const EXACT: f64 = 1e-9;
/// Seed of the 50 extra poses (not those the exporter measured at).
const EXTRA_SEED: u64 = 19_042;

fn load(scene: &str) -> Model {
    let io: Rc<dyn paleomech_engine::scene::SceneIo> = Rc::new(OsimSceneIo);
    load_scene_with(&repo().join("scenes").join(scene), Some(io))
        .unwrap_or_else(|e| panic!("{scene}: {e}"))
        .model
}

/// Writes the export into `dir` and returns the MJCF path.
fn write_export(export: &MjcfExport, dir: &Path, name: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    for m in &export.meshes {
        let p = dir.join(&m.path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, &m.bytes).unwrap();
    }
    let xml = dir.join(format!("{name}.xml"));
    std::fs::write(&xml, &export.xml).unwrap();
    xml
}

/// One model's comparison.
#[derive(Default)]
struct Row {
    name: String,
    poses: usize,
    tendons: usize,
    coordinates: usize,
    vs_equivalent: (f64, f64),
    body_pose: f64,
    exact_muscles: usize,
    vs_model_exact: (f64, f64),
    /// muscle → (MuJoCo vs model, exporter's figure), length and moment arm.
    approximated: BTreeMap<String, [f64; 4]>,
    approximations: usize,
}

fn compare(python: &Path, scene: &str, model: Model) -> Row {
    let export = export_mjcf(
        &model,
        &ExportOptions {
            poses: 50,
            ..ExportOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{scene}: {e}"));
    let dir = std::env::temp_dir().join(format!(
        "paleomech-mjcf-{}-{}",
        std::process::id(),
        scene.replace('/', "_")
    ));
    let xml = write_export(&export, &dir, "model");
    let mut poses = export.poses.clone();
    poses.extend(uniform_poses(&model, 50, EXTRA_SEED));
    let mj = mujoco_values(python, &xml, &model, &poses);
    let eqv = values(&export.equivalent, &poses).unwrap();
    // The model as a scene computes it, OpenSim mode read as geodesic (the same algorithm
    // family as MuJoCo's; the OpenSim difference is the exporter's layer 0).
    let mut reference = model.clone();
    if reference.wrap_mode == WrapMode::OpenSim {
        reference.wrap_mode = WrapMode::Geodesic;
    }
    let ours = values(&reference, &poses).unwrap();
    let tendons: Vec<&str> = mj["tendons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let names: Vec<&str> = model.muscles.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(tendons, names, "{scene}: tendons are the muscles, in order");
    let coords: Vec<usize> = mj["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| model.coordinate_index(v.as_str().unwrap()).unwrap())
        .collect();
    // Muscles an approximation touches: named by a path approximation, or crossing a joint
    // whose equality is a fit.
    let pm = PathModel::new(&model).unwrap();
    let mut touched: Vec<bool> = vec![false; model.muscles.len()];
    for a in export
        .approximations
        .iter()
        .filter(|a| (1..=4).contains(&a.layer))
    {
        for m in &a.muscles {
            touched[model.muscles.iter().position(|x| &x.name == m).unwrap()] = true;
        }
    }
    let fitted: Vec<usize> = export
        .kinematics
        .equalities
        .iter()
        .filter(|e| e.fit.max_error > paleomech_mujoco::export::FIT_TOLERANCE)
        .filter_map(|e| model.coordinate_index(&e.follows))
        .collect();
    for (i, t) in touched.iter_mut().enumerate() {
        if pm.muscle_coordinates(i).iter().any(|k| fitted.contains(k)) {
            *t = true;
        }
    }
    // qpos0 is the default pose; the muscles carry Fmax, ℓo and the tendon slack length.
    let q0 = paleomech_mujoco::joints::resolved_defaults(&model);
    for (name, v) in mj["qpos0"].as_object().unwrap() {
        let k = model.coordinate_index(name).unwrap();
        assert!(
            (v.as_f64().unwrap() - q0[k]).abs() <= 1e-15,
            "{scene}: qpos0 of {name}"
        );
    }
    let actuators = mj["muscles"].as_array().unwrap();
    assert_eq!(
        actuators.len(),
        model.muscles.len(),
        "{scene}: one <muscle> per muscle"
    );
    for (a, m) in actuators.iter().zip(&model.muscles) {
        assert_eq!(a["name"].as_str().unwrap(), m.name);
        let close = |x: &Value, y: f64| (x.as_f64().unwrap() - y).abs() <= 1e-12 * y.abs().max(1.0);
        assert!(close(&a["force"], m.fmax), "{scene}: {} Fmax", m.name);
        assert!(
            close(&a["optimal_fibre_length"], m.optimal_fibre_length),
            "{scene}: {} L0",
            m.name
        );
        assert!(
            close(&a["tendon_length"], m.tendon_slack_length),
            "{scene}: {} LT",
            m.name
        );
    }
    let mut row = Row {
        name: scene.into(),
        poses: poses.len(),
        tendons: tendons.len(),
        coordinates: coords.len(),
        exact_muscles: touched.iter().filter(|t| !**t).count(),
        approximations: export.approximations.len(),
        ..Row::default()
    };
    let tree = PathModel::new(&export.equivalent).unwrap();
    let mut failures = Vec::new();
    for (p, q) in poses.iter().enumerate() {
        let mp = &mj["poses"][p];
        for i in 0..names.len() {
            let l = mp["lengths"][i].as_f64().unwrap();
            let dl_e = (l - eqv[p].lengths[i]).abs();
            let dl_o = (l - ours[p].lengths[i]).abs();
            let pred_l = (eqv[p].lengths[i] - ours[p].lengths[i]).abs();
            let (mut dr_e, mut dr_o, mut pred_r) = (0.0f64, 0.0f64, 0.0f64);
            for (c, &k) in coords.iter().enumerate() {
                let r = mp["moment_arms"][i][c].as_f64().unwrap();
                dr_e = dr_e.max((r - eqv[p].moment_arms_of(i)[k]).abs());
                dr_o = dr_o.max((r - ours[p].moment_arms_of(i)[k]).abs());
                pred_r =
                    pred_r.max((eqv[p].moment_arms_of(i)[k] - ours[p].moment_arms_of(i)[k]).abs());
            }
            if dl_e > EXACT || dr_e > EXACT {
                failures.push(format!(
                    "{scene}: {} at pose {p}: MuJoCo L {l} vs equivalent {} (|ΔL| {dl_e:.3e}, |Δr| {dr_e:.3e})",
                    names[i], eqv[p].lengths[i]
                ));
            }
            row.vs_equivalent.0 = row.vs_equivalent.0.max(dl_e);
            row.vs_equivalent.1 = row.vs_equivalent.1.max(dr_e);
            if touched[i] {
                let e = row.approximated.entry(names[i].into()).or_default();
                e[0] = e[0].max(dl_o);
                e[1] = e[1].max(dr_o);
                e[2] = e[2].max(pred_l);
                e[3] = e[3].max(pred_r);
            } else {
                if dl_o > EXACT || dr_o > EXACT {
                    failures.push(format!(
                        "{scene}: {} (no approximation) at pose {p}: |ΔL| {dl_o:.3e}, |Δr| {dr_o:.3e}",
                        names[i]
                    ));
                }
                row.vs_model_exact.0 = row.vs_model_exact.0.max(dl_o);
                row.vs_model_exact.1 = row.vs_model_exact.1.max(dr_o);
            }
        }
        // Body poses.
        let mut qr = q.clone();
        tree.tree().apply_couplers(&mut qr);
        let ours_b = tree.tree().poses(&qr);
        for (b, name) in mj["bodies"].as_array().unwrap().iter().enumerate().skip(1) {
            let bi = model.body_index(name.as_str().unwrap()).unwrap();
            let x = ours_b[bi];
            for k in 0..3 {
                let d = (mp["xpos"][b][k].as_f64().unwrap() - x.translation[k]).abs();
                row.body_pose = row.body_pose.max(d);
                for c in 0..3 {
                    // MuJoCo's xmat is row-major: element (k, c).
                    let d =
                        (mp["xmat"][b][3 * k + c].as_f64().unwrap() - x.matrix3.col(c)[k]).abs();
                    row.body_pose = row.body_pose.max(d);
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} comparisons over 1e-9 (body poses within {:.1e}), first ones:\n{}",
        failures.len(),
        row.body_pose,
        failures[..failures.len().min(25)].join("\n")
    );
    assert!(
        row.body_pose <= EXACT,
        "{scene}: body poses differ by {:.3e}",
        row.body_pose
    );
    for (m, e) in &row.approximated {
        assert!(
            (e[0] - e[2]).abs() <= 2.0 * EXACT && (e[1] - e[3]).abs() <= 2.0 * EXACT,
            "{scene}: {m}: MuJoCo's difference from the model ({:.3e} m, {:.3e}) is not the exporter's figure ({:.3e} m, {:.3e})",
            e[0],
            e[1],
            e[2],
            e[3]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    row
}

fn section(rows: &[Row]) -> String {
    let mut s = String::new();
    s.push_str("## MuJoCo 4.1.0 (export-mjcf)\n\n");
    s.push_str(
        "Regenerated by `cargo test -p paleomech-mujoco --test mujoco_live` with\n\
         `PALEOMECH_MUJOCO_PYTHON` naming a Python with `mujoco==4.1.0` (`.ci/run` makes the venv).\n\
         Each scene is exported with `export_mjcf`, loaded in MuJoCo, and MuJoCo's `ten_length` and\n\
         moment arms r = −∂L/∂q = −`ten_J` (chained through the joint equalities: the dependent\n\
         joints are set from `eq_data`, and their Jacobian columns added times the polynomial's\n\
         slope) are compared with the engine's at the default pose, the exporter's 50 measurement\n\
         poses and 50 further uniform poses. \"Equivalent\" is the model the exporter says MuJoCo\n\
         computes (docs/mujoco.md); \"model\" is the scene's own model (an OpenSim-mode model read in\n\
         geodesic mode, the algorithm family MuJoCo uses).\n\n",
    );
    s.push_str("| model | poses | tendons | coordinates | MuJoCo vs equivalent: max \\|ΔL\\| (m), \\|Δr\\| (m) | body poses | muscles carried exactly | MuJoCo vs model, those muscles: \\|ΔL\\|, \\|Δr\\| | approximations |\n|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.1e}, {:.1e} | {:.1e} | {} | {:.1e}, {:.1e} | {} |",
            r.name,
            r.poses,
            r.tendons,
            r.coordinates,
            r.vs_equivalent.0,
            r.vs_equivalent.1,
            r.body_pose,
            r.exact_muscles,
            r.vs_model_exact.0,
            r.vs_model_exact.1,
            r.approximations
        );
    }
    s.push_str("\nMuscles an approximation touches (the exporter's figure, which MuJoCo reproduces to 1e-9):\n\n");
    s.push_str("| model | muscle | max \\|ΔL\\| MuJoCo vs model (m) | max \\|Δr\\| (m) |\n|---|---|---|---|\n");
    for r in rows {
        for (m, e) in &r.approximated {
            let _ = writeln!(s, "| {} | {m} | {:.3e} | {:.3e} |", r.name, e[0], e[1]);
        }
    }
    s.push('\n');
    s
}

/// Replaces (or appends) the MuJoCo section of docs/validation.md.
fn write_section(text: &str) {
    common::replace_section(
        &repo().join("docs/validation.md"),
        "## MuJoCo 4.1.0 (export-mjcf)",
        text,
    );
}

#[test]
fn exported_scenes_match_mujoco() {
    let Some(python) = mujoco_python() else {
        return;
    };
    let mut rows: Vec<Row> = ["coelophysis", "ostrich", "human", "examples/minimal_study"]
        .iter()
        .map(|s| compare(&python, s, load(s)))
        .collect();
    let arm26 = paleomech_osim::import_osim(&repo().join("tests/data/opensim/arm26.osim"))
        .unwrap()
        .model;
    rows.push(compare(&python, "arm26.osim", arm26));
    // The Coelophysis in `wrap_mode("mujoco")`: nothing left to approximate but segment pins.
    let mut coelophysis = load("coelophysis");
    coelophysis.wrap_mode = WrapMode::MuJoCo;
    let row = compare(&python, "coelophysis, wrap_mode(\"mujoco\")", coelophysis);
    assert_eq!(row.exact_muscles + row.approximated.len(), 33);
    assert!(
        row.approximated
            .values()
            .all(|e| e[0] <= EXACT && e[1] <= EXACT),
        "in MuJoCo's wrap mode the Coelophysis is carried exactly"
    );
    rows.push(row);
    write_section(&section(&rows));
}

/// The README's Python snippet (the first ```python block after the `mujoco-snippet` marker),
/// run from a folder holding `out/coelophysis.xml`, the exported Coelophysis: it must load,
/// step 1000 times with finite state, and print its line.
#[test]
fn readme_snippet_loads_and_steps_the_exported_coelophysis() {
    let Some(python) = mujoco_python() else {
        return;
    };
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let after = &readme[readme.find("<!-- mujoco-snippet").expect("snippet marker")..];
    let start = after.find("```python\n").expect("python block") + "```python\n".len();
    let code = &after[start..start + after[start..].find("```").unwrap()];
    let dir = std::env::temp_dir().join(format!("paleomech-mjcf-snippet-{}", std::process::id()));
    let export = export_mjcf(
        &load("coelophysis"),
        &ExportOptions {
            poses: 0,
            ..ExportOptions::default()
        },
    )
    .unwrap();
    write_export(&export, &dir.join("out"), "coelophysis");
    let run = Command::new(&python)
        .arg("-c")
        .arg(code)
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "the README snippet failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains("t = 0.50 s") && stdout.contains("IT1 length"),
        "unexpected output: {stdout}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
