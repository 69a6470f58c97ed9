//! End-to-end: `paleomech run scenes/ostrich` (the Bishop et al. 2021 validation on the Rankin
//! 2016 ostrich). Checks the pose choice against the data file, the `results.json` schema, the LP
//! against the paper's bisection (1e-3 BW), equilibrium (< 1e-8 N·m) and the bounds.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Time of the peak of `ground_force_vy` (the right foot, per Ostrich_Run_GRF_ground.xml).
fn peak_right_grf_time() -> f64 {
    let text =
        std::fs::read_to_string(root().join("scenes/ostrich/model/motions/Ostrich_Run_GRF.mot"))
            .expect("GRF file");
    let mut lines = text.lines().skip_while(|l| l.trim() != "endheader").skip(1);
    let header: Vec<&str> = lines.next().unwrap().split('\t').map(str::trim).collect();
    let (t, vy) = (
        header.iter().position(|h| *h == "time").unwrap(),
        header.iter().position(|h| *h == "ground_force_vy").unwrap(),
    );
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split('\t').map(|x| x.trim().parse().unwrap()).collect();
            (v[t], v[vy])
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
        .0
}

#[test]
fn the_scene_uses_the_frame_of_peak_right_vertical_grf() {
    let peak = peak_right_grf_time();
    let scene = std::fs::read_to_string(root().join("scenes/ostrich/scene.rhai")).unwrap();
    assert!((peak - 0.335).abs() < 1e-12, "peak at {peak}");
    assert!(
        scene.contains("time: 0.335"),
        "scene.rhai must use the peak frame {peak}"
    );
}

#[test]
fn ostrich_study_writes_consistent_results() {
    let out = std::env::temp_dir().join(format!("paleomech-ostrich-{}", std::process::id()));
    let o = Command::new(BIN)
        .args(["run", "scenes/ostrich", "--out", out.to_str().unwrap()])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("GRF (BW)"), "{stdout}");
    let r: Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(r["schema_version"], 1);
    assert_eq!(r["model"]["muscle_count"], 34);
    let mass = r["model"]["mass_kg"].as_f64().unwrap();
    assert!(
        (mass - 78.6).abs() < 0.1,
        "mass {mass} (the paper: 78.6 kg)"
    );
    let combos = r["combinations"].as_array().unwrap();
    assert_eq!(combos.len(), 2);
    // The swing leg's 2-DOF ankle is free (the rapier replay maps it to two hinges in series),
    // held like the rest of the swing leg by a reserve.
    let model: Value =
        serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
    let abduction = model["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "L_ankle_abduction")
        .expect("L_ankle_abduction");
    assert_eq!(abduction["locked"], false);
    for c in combos {
        let lam = c["max_vertical_grf_bw"].as_f64().unwrap();
        let bis = c["bisection_grf_bw"].as_f64().unwrap();
        assert!((lam - bis).abs() < 1e-3, "LP {lam} vs bisection {bis}");
        // The paper's validation range (Bishop et al. 2021: 2.5–3 BW), with the model authors'
        // reserves on the non-sagittal coordinates; the knee is the weak link, as reported.
        assert!((2.5..=3.0).contains(&lam), "λ* {lam} outside 2.5–3 BW");
        assert_eq!(c["weak_link"], "knee", "{c}");
        assert_eq!(c["weak_link_by_activation"], "knee", "{c}");
        assert!(c["equilibrium_residual_nm"].as_f64().unwrap() < 1e-8);
        assert!(c["grf_com_offset_m"].as_f64().unwrap().abs() < 1e-9);
        let share = c["mtp_reserve_share"].as_f64().unwrap();
        assert!((0.0..=1.0 + 1e-9).contains(&share));
        let acts = c["activations"].as_object().unwrap();
        assert_eq!(acts.len(), 34);
        assert!(
            acts.values()
                .all(|a| (-1e-9..=1.0 + 1e-9).contains(&a.as_f64().unwrap()))
        );
        assert!(
            acts.values().any(|a| a.as_f64().unwrap() > 1.0 - 1e-3),
            "someone is at the bound at λ*"
        );
        for j in ["hip", "knee", "ankle"] {
            assert!(c["mean_extensor_activation"][j].as_f64().is_some(), "{j}");
        }
        assert!(c["weak_link"].as_str().is_some());
        assert!(c["speed_m_s"].as_f64().unwrap() > 0.0);
        // The BIRDS coefficients are a secondary transcription until checked against the paper.
        assert_eq!(c["speed_verified"], false);
        // The rapier replay of the SO solution at 0.8 λ* is an equilibrium.
        let a = c["replay"]["initial_max_generalized_acceleration"]
            .as_f64()
            .unwrap();
        assert!(a < 1e-6, "initial |q̈| {a}");
    }
    for f in [
        "max_load.csv",
        "activations.csv",
        "max_load.svg",
        "postures.svg",
        "validation.svg",
        "model.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn inspect_lists_an_osim_model_and_its_unsupported_elements() {
    let o = Command::new(BIN)
        .args(["inspect", "scenes/ostrich/model/Rankin2016_Ostrich.osim"])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("muscles (34):"), "{text}");
    assert!(
        text.contains("9 bodies, 9 joints, 27 coordinates, 34 muscles"),
        "{text}"
    );
    assert!(text.contains("unsupported elements: none"), "{text}");
}
