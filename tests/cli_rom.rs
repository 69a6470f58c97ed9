//! End-to-end tests of `paleomech rom`: the Rankin et al. 2016 ostrich right hip and knee are
//! mapped on a coarse 15° grid (8,125 poses each) by the built binary; the CSV, the JSON summary
//! (extremes beside the model's coordinate ranges, JCS mapping) and the errors are checked.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> Output {
    match Command::new(BIN).args(args).current_dir(root()).output() {
        Ok(o) => o,
        Err(e) => panic!("cannot run {BIN}: {e}"),
    }
}

fn temp_csv(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("paleomech-cli-rom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// Runs `rom` on the ostrich and returns the JSON summary and the CSV rows.
fn rom(joint: &str, extra: &[&str]) -> (Value, Vec<[f64; 4]>) {
    // one file per flag set: tests run in parallel and must not share an output
    let tag: String = extra
        .join("_")
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let csv = temp_csv(&format!("{joint}{tag}.csv"));
    let csv_s = csv.to_string_lossy().into_owned();
    let mut args = vec![
        "rom",
        "scenes/ostrich",
        "--joint",
        joint,
        "--step",
        "15",
        "--out",
        &csv_s,
    ];
    args.extend_from_slice(extra);
    let out = run(&args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    });
    let text = std::fs::read_to_string(&csv).expect("CSV written");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("flexion_deg,abduction_deg,rotation_deg,viable")
    );
    let rows: Vec<[f64; 4]> = lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            [f[0], f[1], f[2], f[3]]
        })
        .collect();
    (v, rows)
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Checks counts, CSV agreement and that each axis reports its extremes beside the model range
/// of the expected coordinate; returns the (min, max) extremes per axis.
fn check(v: &Value, rows: &[[f64; 4]], coords: [&str; 3]) -> [[f64; 2]; 3] {
    // 25 flexion × 13 abduction × 25 rotation samples.
    assert_eq!(num(&v["poses"]) as usize, 25 * 13 * 25);
    assert_eq!(rows.len(), 25 * 13 * 25);
    let viable = num(&v["viable"]) as usize;
    assert!(viable > 0, "some pose is viable: {v:#}");
    assert!(viable < rows.len(), "some pose is not viable: {v:#}");
    assert_eq!(rows.iter().filter(|r| r[3] == 1.0).count(), viable);
    assert!(num(&v["poses_per_second"]) > 0.0);
    assert!(num(&v["seconds"]) > 0.0);
    let conv = v["convention"].as_str().expect("convention");
    assert!(conv.contains("z-y'-x''"), "{conv}");
    let mut ext = [[0.0; 2]; 3];
    for (k, (axis, coord)) in ["flexion", "abduction", "rotation"]
        .iter()
        .zip(coords)
        .enumerate()
    {
        let e = &v["extremes"][axis];
        assert_eq!(e["coordinate"], coord, "{axis}: {e:#}");
        let lo = num(&e["viable_min_deg"]);
        let hi = num(&e["viable_max_deg"]);
        assert!(lo <= hi, "{axis}: {e:#}");
        // The extremes are those of the CSV's viable rows.
        let col: Vec<f64> = rows.iter().filter(|r| r[3] == 1.0).map(|r| r[k]).collect();
        assert_eq!(lo, col.iter().copied().fold(f64::INFINITY, f64::min));
        assert_eq!(hi, col.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let range = e["model_range_deg"].as_array().expect("model range");
        assert_eq!(range.len(), 2);
        ext[k] = [lo, hi];
    }
    ext
}

fn model_range(v: &Value, axis: &str) -> [f64; 2] {
    let r = &v["extremes"][axis]["model_range_deg"];
    [num(&r[0]), num(&r[1])]
}

#[test]
fn ostrich_knee_map_has_viable_and_blocked_poses_beside_the_model_ranges() {
    let (v, rows) = rom("knee", &[]);
    check(
        &v,
        &rows,
        ["R_knee_angle", "R_knee_varus", "R_knee_rotation"],
    );
    assert_eq!(v["parent"], "R_femur");
    assert_eq!(v["child"], "R_tibiotarsus");
    // The articulated neutral pose is free of interpenetration.
    assert_eq!(v["neutral_viable"], true);
    // Model ranges (osim): knee angle ±π, varus and rotation ±π/4; abduction = −varus.
    let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4;
    assert!(close(model_range(&v, "flexion"), [-180.0, 180.0]));
    assert!(close(model_range(&v, "abduction"), [-45.0, 45.0]));
    assert!(close(model_range(&v, "rotation"), [-45.0, 45.0]));
    let m = v["extremes"]["abduction"]["mapping"].as_str().unwrap();
    assert!(m.contains("-R_knee_varus"), "{m}");
    assert_eq!(v["model_coordinates"].as_array().unwrap().len(), 3);
}

#[test]
fn ostrich_hip_map_needs_the_articular_surfaces_left_out() {
    // The hip meshes overlap at the articular surfaces (femoral head radius ≈ 18 mm, acetabular
    // bone from 16 mm): with every triangle tested (an explicit --ignore-within 0, so no
    // default), no pose is viable, and the summary says what to set.
    let (all, rows) = rom("R_hip", &["--ignore-within", "0"]);
    assert_eq!(num(&all["viable"]), 0.0);
    assert!(rows.iter().all(|r| r[3] == 0.0));
    assert!(all["default_applied"].is_null());
    let advice = all["no_viable_advice"].as_str().expect("advice");
    assert!(advice.contains("ignore_within"), "{advice}");
    assert!(all["extremes"]["flexion"]["viable_min_deg"].is_null());
    assert_eq!(all["extremes"]["flexion"]["coordinate"], "R_hip_extension");
    // Without the triangles within 30 mm of the joint centre some poses are viable.
    let (v, rows) = rom("R_hip", &["--ignore-within", "0.03"]);
    check(
        &v,
        &rows,
        ["R_hip_extension", "R_hip_abduction", "R_hip_rotation"],
    );
    assert!(num(&v["ignored_triangles"]["parent"]) > 0.0);
    assert!(num(&v["ignored_triangles"]["child"]) > 0.0);
    let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4;
    assert!(close(model_range(&v, "flexion"), [-65.0, 65.0]));
    assert!(close(model_range(&v, "abduction"), [-45.0, 45.0]));
    assert!(close(model_range(&v, "rotation"), [-45.0, 45.0]));
}

#[test]
fn unknown_joint_is_a_user_error_listing_the_joints() {
    let csv = temp_csv("none.csv");
    let out = run(&[
        "rom",
        "scenes/ostrich",
        "--joint",
        "elbow",
        "--out",
        &csv.to_string_lossy(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown joint 'elbow'"), "{err}");
    assert!(err.contains("R_hip"), "{err}");
    assert!(!csv.exists());
}

#[test]
fn joint_on_ground_is_a_user_error() {
    // The pelvis joint's parent is ground, which has no bone.
    let out = run(&["rom", "scenes/ostrich", "--joint", "pelvis"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("joint 'pelvis'") && err.contains("ground"),
        "{err}"
    );
}

#[test]
fn bad_step_is_a_user_error() {
    let out = run(&["rom", "scenes/ostrich", "--joint", "knee", "--step", "0"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--step"), "{err}");
}

#[test]
fn body_without_meshes_is_a_user_error_naming_it() {
    let out = run(&["rom", "scenes/examples/minimal_study", "--joint", "hip"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("joint 'hip'") && err.contains("body 'pelvis'") && err.contains("no meshes"),
        "{err}"
    );
}

#[test]
fn the_articulation_criterion_only_removes_poses() {
    // Demuth et al.'s rule on the tibiotarsus vertices within 1 cm of the femur at neutral: the
    // viable set shrinks (disarticulated poses appear), every remaining pose was collision-free,
    // and the neutral pose stays viable (its mean distance is the reference).
    let (free, free_rows) = rom("knee", &[]);
    let (art, art_rows) = rom("knee", &["--articular", "0.01"]);
    assert_eq!(free_rows.len(), art_rows.len());
    let disarticulated = art["disarticulated"].as_u64().unwrap();
    assert!(disarticulated > 0, "{art}");
    assert!(art["viable"].as_u64().unwrap() < free["viable"].as_u64().unwrap());
    for (a, f) in art_rows.iter().zip(&free_rows) {
        assert_eq!(&a[..3], &f[..3]);
        assert!(
            a[3] <= f[3],
            "pose {:?} viable only with the articulation rule",
            &a[..3]
        );
    }
    assert_eq!(art["neutral_viable"], true);
    assert!(art["criterion"].as_str().unwrap().contains("articulated"));
    let bad = run(&[
        "rom",
        "scenes/ostrich",
        "--joint",
        "knee",
        "--articular",
        "-1",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--articular"));
}

/// Runs `rom` on the ostrich with `--out DIR/NAME.csv` and returns the JSON summary, the CSV text
/// and the folder; `env` sets environment variables of the run.
fn rom_in(
    dir_name: &str,
    joint: &str,
    extra: &[&str],
    env: &[(&str, &str)],
) -> (Value, String, PathBuf) {
    let dir = temp_csv(dir_name);
    let _ = std::fs::remove_dir_all(&dir);
    let csv = dir.join(format!("{joint}.csv"));
    let csv_s = csv.to_string_lossy().into_owned();
    let mut args = vec!["rom", "scenes/ostrich", "--joint", joint, "--out", &csv_s];
    args.extend_from_slice(extra);
    let out = Command::new(BIN)
        .args(&args)
        .envs(env.iter().copied())
        .current_dir(root())
        .output()
        .expect("run paleomech");
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    let text = std::fs::read_to_string(&csv).expect("CSV written");
    (v, text, dir)
}

fn rows_of(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect()
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).expect("valid JSON")
}

#[test]
fn translations_are_deterministic_bounded_and_widen_the_knee_map() {
    // 30° grid (13 × 7 × 13 = 1,183 poses), Demuth's rule on the tibiotarsus vertices within
    // 1 cm of the femur, translations within ±3 mm.
    let flags = [
        "--step",
        "30",
        "--articular",
        "0.01",
        "--translations",
        "--translation-box",
        "0.003",
    ];
    let (v1, csv1, _) = rom_in("t1", "knee", &flags, &[("RAYON_NUM_THREADS", "1")]);
    let (v2, csv2, dir2) = rom_in("t2", "knee", &flags, &[("RAYON_NUM_THREADS", "2")]);
    // identical for any thread count, byte for byte
    assert_eq!(csv1, csv2);
    assert_eq!(v1["viable"], v2["viable"]);
    assert_eq!(
        csv1.lines().next(),
        Some("flexion_deg,abduction_deg,rotation_deg,viable,tx_m,ty_m,tz_m")
    );
    let rows = rows_of(&csv1);
    assert_eq!(rows.len(), 13 * 7 * 13);
    let h = 0.003;
    for r in &rows {
        assert_eq!(r.len(), 7);
        assert!(r[4..].iter().all(|t| t.abs() <= h + 1e-15), "{r:?}");
    }
    let viable: Vec<&Vec<f64>> = rows.iter().filter(|r| r[3] == 1.0).collect();
    assert_eq!(viable.len() as u64, v1["viable"].as_u64().unwrap());
    // the translations are used: some viable pose is shifted
    assert!(viable.iter().any(|r| r[4..].iter().any(|t| *t != 0.0)));
    assert_eq!(num(&v1["translations"]["box_half_width_m"]), h);
    assert!(num(&v1["translations"]["max_viable_translation_m"]) <= 3f64.sqrt() * h + 1e-15);
    // with the joint centre fixed, fewer poses are viable
    let (fixed, _, _) = rom_in("t0", "knee", &["--step", "30", "--articular", "0.01"], &[]);
    assert!(fixed["translations"].is_null());
    assert!(
        v1["viable"].as_u64().unwrap() > fixed["viable"].as_u64().unwrap(),
        "{} vs {}",
        v1["viable"],
        fixed["viable"]
    );
    // rom_knee.json beside the CSV: the summary and the viable poses with their translations
    let doc = read_json(&dir2.join("rom_knee.json"));
    assert_eq!(doc["schema"], "paleomech.rom");
    assert_eq!(doc["summary"]["viable"], v2["viable"]);
    assert_eq!(doc["viable_pose_columns"].as_array().unwrap().len(), 6);
    let listed: Vec<Vec<f64>> = doc["viable_poses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_array().unwrap().iter().map(num).collect())
        .collect();
    assert_eq!(listed.len(), viable.len());
    for (l, r) in listed.iter().zip(&viable) {
        assert_eq!(&l[..3], &r[..3]);
        assert_eq!(&l[3..], &r[4..]);
    }
}

#[test]
fn translation_flags_are_checked() {
    for (extra, needle) in [
        (vec!["--translations"], "--articular"),
        (
            vec![
                "--translations",
                "--articular",
                "0.01",
                "--translation-box",
                "-1",
            ],
            "--translation-box",
        ),
    ] {
        let mut args = vec!["rom", "scenes/ostrich", "--joint", "knee", "--step", "30"];
        args.extend(extra);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

fn decode_rrd(path: &Path) -> Vec<re_sdk::log::Chunk> {
    use re_sdk::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).expect("rrd");
    re_log_encoding::DecoderApp::decode_lazy(std::io::BufReader::new(file))
        .filter_map(|m| match m.expect("decodable") {
            LogMsg::ArrowMsg(_, arrow) => Some(Chunk::from_arrow_msg(&arrow).expect("chunk")),
            _ => None,
        })
        .collect()
}

#[test]
fn rrd_holds_the_viable_cloud_and_the_non_viable_count() {
    let dir = temp_csv("rrd");
    let rrd = dir.join("knee.rrd");
    let _ = std::fs::remove_file(&rrd);
    let rrd_s = rrd.to_string_lossy().into_owned();
    let (v, csv, out_dir) = rom_in("rrd_out", "knee", &["--step", "15", "--rrd", &rrd_s], &[]);
    let viable = v["viable"].as_u64().unwrap() as usize;
    assert!(viable > 0);
    assert_eq!(v["rrd"], rrd_s.as_str());
    assert!(std::fs::metadata(&rrd).expect("rrd written").len() > 0);
    // the JSON file without translations: 3 columns
    let doc = read_json(&out_dir.join("rom_knee.json"));
    assert_eq!(doc["viable_poses"].as_array().unwrap().len(), viable);
    assert_eq!(doc["viable_pose_columns"].as_array().unwrap().len(), 3);
    assert_eq!(rows_of(&csv).len(), 25 * 13 * 25);
    // decoded by Rerun's own decoder: a Points3D of one point per viable pose, a text log
    use re_sdk::external::arrow::array::Array as _;
    let chunks = decode_rrd(&rrd);
    let mut found_points = None;
    let mut found_log = false;
    for c in &chunks {
        let entity = c.entity_path().to_string();
        for d in c.component_descriptors() {
            let archetype = d.archetype.map(|a| a.short_name().to_string());
            if entity.ends_with("rom/knee/viable")
                && archetype.as_deref() == Some("Points3D")
                && d.component.as_str().ends_with("positions")
            {
                found_points = c.raw_component_array(d.component).map(|a| a.len());
            }
            if entity.ends_with("rom/knee/log") && archetype.as_deref() == Some("TextLog") {
                found_log = true;
            }
        }
    }
    assert_eq!(found_points, Some(viable));
    assert!(found_log);
    // a path that cannot be written is a clear error before the sweep (no CSV)
    for bad in ["/proc/paleomech-no/knee.rrd", "/tmp"] {
        let csv = temp_csv("rrd_bad.csv");
        let _ = std::fs::remove_file(&csv);
        let out = run(&[
            "rom",
            "scenes/ostrich",
            "--joint",
            "knee",
            "--step",
            "30",
            "--out",
            &csv.to_string_lossy(),
            "--rrd",
            bad,
        ]);
        assert_eq!(out.status.code(), Some(1), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--rrd") && err.contains(bad), "{bad}: {err}");
        assert!(!csv.exists(), "{bad}");
    }
}

#[test]
fn write_ranges_exports_the_suggested_ranges_and_keeps_the_others() {
    let dir = temp_csv("ranges");
    let osim = dir.join("ranged.osim");
    let _ = std::fs::remove_file(&osim);
    let osim_s = osim.to_string_lossy().into_owned();
    let (v, _, _) = rom_in(
        "ranges_out",
        "knee",
        &["--step", "15", "--write-ranges", &osim_s],
        &[],
    );
    assert_eq!(v["ranges_written"]["osim"], osim_s.as_str());
    let reimported = paleomech_osim::import_osim(&osim).expect("re-import").model;
    let scene = paleomech::engine::scene::load_scene_with(
        &root().join("scenes/ostrich"),
        Some(std::rc::Rc::new(paleomech_osim::OsimSceneIo)),
    )
    .expect("ostrich scene");
    let original = &scene.model;
    assert_eq!(reimported.coordinates.len(), original.coordinates.len());
    let suggested: Vec<(String, [f64; 2])> = v["suggested_coordinate_ranges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let r = &s["range_rad"];
            (
                s["coordinate"].as_str().unwrap().to_string(),
                [num(&r[0]), num(&r[1])],
            )
        })
        .collect();
    let names: Vec<&str> = suggested.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["R_knee_angle", "R_knee_varus", "R_knee_rotation"]);
    // abduction = −varus: the varus range is the negated, swapped abduction extremes of the
    // region connected to the neutral pose
    let e = &v["extremes"]["abduction"];
    let varus = suggested[1].1;
    assert!((varus[0] + num(&e["connected_max_deg"]).to_radians()).abs() < 1e-15);
    assert!((varus[1] + num(&e["connected_min_deg"]).to_radians()).abs() < 1e-15);
    let mut changed = 0;
    for (c, o) in reimported.coordinates.iter().zip(&original.coordinates) {
        assert_eq!(c.name, o.name);
        match suggested.iter().find(|(n, _)| *n == c.name) {
            Some((_, r)) => {
                assert_eq!(c.range, *r, "{}", c.name);
                changed += usize::from(c.range != o.range);
            }
            None => assert_eq!(c.range, o.range, "{}", c.name),
        }
        assert_eq!((c.default, c.locked), (o.default, o.locked), "{}", c.name);
    }
    assert!(changed > 0, "the map changed no range");
    // a folder is not an output file
    let out = run(&[
        "rom",
        "scenes/ostrich",
        "--joint",
        "knee",
        "--write-ranges",
        "/tmp",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--write-ranges"));
}

#[test]
fn hip_neutral_contacts_and_articular_refinements_are_reported() {
    // With the triangles within 40 mm of the hip centre left out, the neutral pose still
    // interpenetrates: the femur's cranial trochanteric crest grazes the pelvis ~62 mm cranial of
    // the hip centre (6 triangle pairs), which the summary reports.
    let (v, _) = rom("R_hip", &["--ignore-within", "0.04"]);
    assert_eq!(v["neutral_viable"], false);
    let c = &v["neutral_contacts"];
    assert_eq!(num(&c["triangle_pairs"]), 6.0, "{c:#}");
    assert!(num(&c["min_distance_from_centre_m"]) > 0.06, "{c:#}");
    assert!(num(&c["max_distance_from_centre_m"]) < 0.065, "{c:#}");
    let far = c["farthest_in_parent_body_m"].as_array().expect("point");
    assert!((num(&far[0]) - 0.062).abs() < 0.003, "{c:#}");
    // Leaving out everything within 65 mm frees the neutral pose.
    let (v, _) = rom("R_hip", &["--ignore-within", "0.065"]);
    assert_eq!(v["neutral_viable"], true);
    assert_eq!(num(&v["neutral_contacts"]["triangle_pairs"]), 0.0);
    // --articular 0.01 picks femur vertices up to 80 mm from the centre; --articular-radius keeps
    // the femoral head; --articular-target sets Demuth's d_t and the bound 1.07·d_t.
    let (all, _) = rom("R_hip", &["--ignore-within", "0.04", "--articular", "0.01"]);
    let (head, _) = rom(
        "R_hip",
        &[
            "--ignore-within",
            "0.04",
            "--articular",
            "0.01",
            "--articular-radius",
            "0.03",
            "--articular-target",
            "0.0127",
        ],
    );
    let (na, nh) = (
        num(&all["articular"]["vertices"]),
        num(&head["articular"]["vertices"]),
    );
    assert!(nh > 0.0 && nh < na, "{na} {nh}");
    assert!((num(&head["articular"]["target_m"]) - 0.0127).abs() < 1e-12);
    assert!((num(&head["articular"]["bounds_m"][1]) - 1.07 * 0.0127).abs() < 1e-12);
    let d0 = num(&all["articular"]["neutral_mean_distance_m"]);
    assert!((num(&all["articular"]["bounds_m"][1]) - 1.07 * d0).abs() < 1e-12);
    // the looser, Demuth-style target disarticulates fewer poses
    assert!(num(&head["disarticulated"]) < num(&all["disarticulated"]));
    // the refinements need --articular and positive distances
    for extra in [
        &["--articular-radius", "0.03"][..],
        &["--articular", "0.01", "--articular-target", "0"][..],
    ] {
        let mut args = vec!["rom", "scenes/ostrich", "--joint", "R_hip", "--step", "90"];
        args.extend_from_slice(extra);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
    }
}

/// The connected region of the knee map: recomputed here by a flood fill over the CSV's viable
/// rows (15° grid, flexion and rotation wrap at ±180°, abduction does not), seeded at the viable
/// neutral pose; its fields in the JSON summary, and the suggested ranges follow it.
#[test]
fn knee_connected_region_is_reported_and_drives_the_suggested_ranges() {
    let (v, rows) = rom("knee", &[]);
    let c = &v["connected_region"];
    assert_eq!(v["neutral_viable"], true);
    assert_eq!(c["seed_is_neutral"], true);
    assert_eq!(c["seed_deg"], serde_json::json!([0.0, 0.0, 0.0]));
    assert_eq!(num(&c["seed_distance_deg"]), 0.0);
    assert_eq!(c["wraps"]["flexion"], true);
    assert_eq!(c["wraps"]["abduction"], false);
    assert_eq!(c["wraps"]["rotation"], true);
    assert!(c["rule"].as_str().unwrap().contains("flood fill"));
    // flood fill over the CSV (grid order: flexion slowest, rotation fastest)
    let (nf, nb, nr) = (25usize, 13usize, 25usize);
    let idx = |i: usize, j: usize, k: usize| (i * nb + j) * nr + k;
    let viable: Vec<bool> = rows.iter().map(|r| r[3] == 1.0).collect();
    let seed = idx(12, 6, 12);
    assert_eq!(rows[seed][..3], [0.0, 0.0, 0.0]);
    let mut inside = vec![false; rows.len()];
    let mut stack = vec![seed];
    inside[seed] = true;
    let mut count = 0;
    while let Some(p) = stack.pop() {
        count += 1;
        let (i, j, k) = (p / (nb * nr), (p / nr) % nb, p % nr);
        let mut next = vec![
            idx((i + 1) % nf, j, k),
            idx((i + nf - 1) % nf, j, k),
            idx(i, j, (k + 1) % nr),
            idx(i, j, (k + nr - 1) % nr),
        ];
        if j + 1 < nb {
            next.push(idx(i, j + 1, k));
        }
        if j > 0 {
            next.push(idx(i, j - 1, k));
        }
        for q in next {
            if viable[q] && !inside[q] {
                inside[q] = true;
                stack.push(q);
            }
        }
    }
    assert_eq!(num(&c["poses"]) as usize, count);
    assert!(count <= num(&v["viable"]) as usize);
    assert!(num(&c["volume_deg3"]) <= num(&v["volume_deg3"]) + 1e-9);
    assert!(num(&c["volume_fraction"]) > 0.0);
    for (k, axis) in ["flexion", "abduction", "rotation"].iter().enumerate() {
        let e = &v["extremes"][axis];
        let (lo, hi) = (num(&e["connected_min_deg"]), num(&e["connected_max_deg"]));
        assert_eq!(
            [lo, hi],
            [
                num(&c["extremes_deg"][axis][0]),
                num(&c["extremes_deg"][axis][1])
            ]
        );
        // the region's angles; no axis of the knee region crosses ±180° unless it fills it
        let col: Vec<f64> = (0..rows.len())
            .filter(|p| inside[*p])
            .map(|p| rows[p][k])
            .collect();
        let (cmin, cmax) = (
            col.iter().copied().fold(f64::INFINITY, f64::min),
            col.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        if (lo, hi) != (-180.0, 180.0) {
            assert_eq!((lo, hi), (cmin, cmax), "{axis}");
        }
        assert!(
            lo >= num(&e["viable_min_deg"]) && hi <= num(&e["viable_max_deg"]),
            "{axis}"
        );
    }
    // suggested ranges: the connected extremes (flexion = +R_knee_angle); the whole set's
    // ranges stay under their own name
    let s = &v["suggested_coordinate_ranges"][0];
    assert_eq!(s["coordinate"], "R_knee_angle");
    assert!(
        (num(&s["range_deg"][0]) - num(&v["extremes"]["flexion"]["connected_min_deg"])).abs()
            < 1e-9
    );
    assert!(
        v["suggested_from"]
            .as_str()
            .unwrap()
            .starts_with("connected_region")
    );
    let w = &v["whole_set_suggested_coordinate_ranges"][0];
    assert!(
        (num(&w["range_deg"][1]) - num(&v["extremes"]["flexion"]["viable_max_deg"])).abs() < 1e-9
    );
}

/// Runs `rom` on the ostrich with `--step STEP` and no other option; returns the JSON summary.
fn rom_default(joint: &str, step: &str) -> Value {
    let csv = temp_csv(&format!("default_{joint}_{step}.csv"));
    let csv_s = csv.to_string_lossy().into_owned();
    let args = [
        "rom",
        "scenes/ostrich",
        "--joint",
        joint,
        "--step",
        step,
        "--out",
        &csv_s,
    ];
    let out = run(&args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON summary")
}

/// Without options the touching hip gets the default articulation (the neutral contact zone
/// left out of the collision test, Demuth et al.'s articulation rule on the femoral head): on the
/// 10° grid, viable poses connected to the viable neutral pose and tens of degrees of
/// flexion–extension (measured: 91 of 26,011 viable, connected flexion −120…30°, abduction
/// −20…40°, long-axis rotation −20…20°), and the summary names the default. The knee, free at
/// neutral, keeps the plain interpenetration test.
#[test]
fn the_default_articulates_the_touching_hip_and_keeps_the_free_knee() {
    let v = rom_default("R_hip", "10");
    let d = &v["default_applied"];
    assert_eq!(d["name"], "contact_zone_articular", "{d:#}");
    assert!(d["description"].as_str().unwrap().contains("contact zone"));
    let c = &d["neutral_contact"];
    assert!(num(&c["triangle_pairs"]) > 0.0, "{d:#}");
    // the femoral head (radius ≈ 18 mm) starts the zone, the trochanteric crest ends it
    assert!(
        (num(&c["nearest_from_centre_m"]) - 0.017).abs() < 0.002,
        "{d:#}"
    );
    assert!(
        (num(&c["farthest_from_centre_m"]) - 0.064).abs() < 0.002,
        "{d:#}"
    );
    assert_eq!(num(&d["ignore_within_m"]), num(&v["ignore_within_m"]));
    assert!(num(&v["ignored_triangles"]["child"]) > 0.0);
    assert!(v["translations"].is_null());
    assert!(num(&v["articular"]["vertices"]) > 0.0);
    assert_eq!(v["neutral_viable"], true);
    assert!(num(&v["viable"]) > 0.0, "{v:#}");
    let e = &v["extremes"];
    let (lo, hi) = (
        num(&e["flexion"]["connected_min_deg"]),
        num(&e["flexion"]["connected_max_deg"]),
    );
    assert!(
        lo <= -20.0 && hi >= 20.0 && hi - lo < 360.0,
        "flexion {lo}..{hi}"
    );
    for axis in ["abduction", "rotation"] {
        let (lo, hi) = (
            num(&e[axis]["connected_min_deg"]),
            num(&e[axis]["connected_max_deg"]),
        );
        assert!(lo < hi && lo >= -60.0 && hi <= 60.0, "{axis} {lo}..{hi}");
    }
    let k = rom_default("knee", "30");
    assert_eq!(k["default_applied"]["name"], "free_at_neutral");
    assert!(k["translations"].is_null() && k["articular"].is_null());
    assert!(num(&k["viable"]) > 0.0);
}
