//! Differential test against OpenSim 4.6 (issue 4): muscle lengths and moment arms of every shared
//! model at the poses of the JSON oracles written by `tests/opensim/generate_oracles.py`
//! (random poses inside the coordinate ranges plus ostrich running frames, in file order, since
//! OpenSim's wrapping warm-starts from the previous pose).
//!
//! `PALEOMECH_OPENSIM_ORACLES=DIR` runs it and regenerates `docs/validation.md`; without it the
//! test prints that it skipped, except under `CI=true`, where a missing oracle folder fails.
//!
//! Tolerances (issue 4, "Done when"): 1e-6 m for muscles whose paths are straight or wrap only
//! spheres; 1e-5 m for cylinder, ellipsoid and torus paths. Moment arms of coupler-dependent
//! coordinates are not compared (OpenSim reports them about the dependent coordinate alone; the
//! engine folds them into the independent one).

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use paleomech_engine::model::{Model, WrapShape};
use paleomech_engine::paths::path::{PathModel, WrapHistory};
use paleomech_osim::import_osim;
use serde_json::Value;

const STRAIGHT_TOL: f64 = 1e-6;

/// Models whose comparison is known to exceed the tolerance, each for a stated cause (the
/// per-muscle table in docs/validation.md shows the evidence):
/// - Rajagopal gaslat (two cylinders): moment arms up to 1.5e-5 m at random poses, lengths
///   ≤ 1.2e-7 m. Our moment arm equals −∂L/∂q of our length to 2e-8, OpenSim's differs from it
///   by 1.5e-5: OpenSim stops its cylinder tangency refinement within 0.1° of tangency.
/// - arm26 TRIlong (three wraps): only at the poses where OpenSim's getLength is stale (see
///   STALE_PATH_THRESHOLD); there our length differs from OpenSim's own current path by up to
///   6.5e-5 m (with three wraps its final path is itself assembled from stale tangent points).
/// - the ostrich: R_FCM's moving points (OpenSim's computeMomentArm drops a MovingPathPoint's own
///   motion, 6.6e-2 m); in the running frames the multi-cylinder muscles' moment arms differ by
///   3–8e-5 m while ours match −∂L/∂q of our length to ≤ 1e-5 m and lengths agree to 1e-5 m;
///   R_ILFB over its torus, 2e-4 m (the torus path is not smooth enough for a finite-difference
///   check); and at uniform-random poses over the full coordinate ranges (often anatomically
///   impossible) the multi-cylinder muscles R_GIM and the toe flexors (R_FDL, R_FHL,
///   R_FPD3/4, R_FP_PD3) differ by up to metres (OpenSim's R_FPD3 reaches 23 m): OpenSim 4.6's
///   cylinder tangency refinement (multi-wrap paths only; r += 1.5 × offset, 100 restarts)
///   diverges there and leaves the tangent points far beyond the cylinder's ends (R_FDL at
///   random 6 over R_toe_flexors_deep, length 0.1 m: z = −3.1 m and −5.1 m, wrap 2.0 m, path
///   11.4 m; R_GIM at random 5 over R_Gastroc_ankle, length 0.15 m: z = 0.16 m and 0.31 m for
///   end points at z ≈ −0.01 m, and OpenSim then prefers that segment to the one our converged
///   refinement wraps), so OpenSim's length is not that of a path on its cylinder. Ours
///   converges (see `refine_tangent_heights` in engine/src/paths/wrap_cylinder.rs). R_GL at
///   random 5 (6.4e-3 m): OpenSim wraps R_Gastroc_ankle over P6–P7, ours over P5–P6, the
///   geometry of R_GIM there; R_GIM's P4–P5 alone in a minimal OpenSim model (two PathWraps)
///   diverges to z = −0.33 m and −1.32 m (length 2.70 m), so OpenSim likely rejects that
///   segment for the same reason (not confirmed for R_GL).
/// - the ostrich single-cylinder muscles R_AMB2, R_GM, R_FMTL, R_FMTIM and R_FL at some random
///   poses (0.03–0.23 m): an OpenSim 4.6 defect not reproduced here. OpenSim measures the
///   spiral angle signed, θ = atan2((u×v)·ẑ, u·v), and a long wrap (the quadrant forces the path
///   round the far side) uses 2π − θ, so for θ < 0 its wrap is the short way round plus one full
///   turn, 2π + |θ|, instead of the long way round, 2π − |θ| (test
///   `long_wrap_negative_angle_keeps_the_physical_path` in wrap_cylinder.rs: a mirror-image pair
///   whose OpenSim lengths differ by exactly one turn).
///
/// The test fails if one of them gets *worse* than recorded here, or if any other model fails.
/// (model, max |ΔL| m, max |Δr| m, max |ΔL| vs OpenSim's current path at stale poses m),
/// recorded on 2026-12-15 with OpenSim 4.6.
const KNOWN_DISAGREEMENTS: [(&str, f64, f64, f64); 3] = [
    ("Rajagopal2016", 1.3e-7, 1.5e-5, 3.0e-7),
    ("arm26", 1.2e-8, 9.0e-7, 6.6e-5),
    ("Rankin2016_Ostrich", 21.9, 0.23, 5.0e-8),
];
const WRAPPED_TOL: f64 = 1e-5;

/// OpenSim 4.6 defect (found here): for a muscle with more than one PathWrap, `getLength`
/// measures the straight segments between the wrap tangent points of an *earlier* multi-wrap
/// pass (the points' cached ground locations are not refreshed between passes) while adding the
/// final passes' wrap-arc lengths, so it is not the length of the path that `getCurrentPath`
/// reports (Rajagopal gasmed_r at random pose 3: getLength 0.452914 m, its own current path
/// 0.456368 m; ours 0.456368 m). `computeMomentArm` uses the same stale points: its unit-tension
/// forces no longer balance, giving nonzero moment arms about the pelvis for a femur-to-calcaneus
/// muscle. Where the oracle's current-path length (`path_length`, multi-wrap muscles only)
/// differs from getLength by more than this (m), our length is compared with the current path
/// and OpenSim's moment arms are not compared.
const STALE_PATH_THRESHOLD: f64 = 1e-9;

const MODELS: [(&str, &str); 5] = [
    ("Rajagopal2016", "tests/data/opensim/Rajagopal2016.osim"),
    (
        "gait2392_millard2012muscle",
        "tests/data/opensim/gait2392_millard2012muscle.osim",
    ),
    (
        "gait2392_thelen2003muscle",
        "tests/data/opensim/gait2392_thelen2003muscle.osim",
    ),
    ("arm26", "tests/data/opensim/arm26.osim"),
    (
        "Rankin2016_Ostrich",
        "scenes/ostrich/model/Rankin2016_Ostrich.osim",
    ),
];

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

/// Tolerance class of a muscle: straight/sphere (tight) or other wraps.
fn tolerance(model: &Model, muscle: usize) -> (f64, &'static str) {
    let m = &model.muscles[muscle];
    let non_sphere = m.wraps.iter().any(|w| {
        model
            .wrap_surfaces
            .iter()
            .find(|s| s.name == w.surface)
            .is_some_and(|s| s.active && !matches!(s.shape, WrapShape::Sphere(_)))
    });
    if non_sphere {
        (WRAPPED_TOL, "cylinder/ellipsoid/torus")
    } else {
        (STRAIGHT_TOL, "straight/sphere")
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// Comparisons of one muscle over tolerance: counts and maxima (m).
#[derive(Default)]
struct OverTolerance {
    comparisons: usize,
    max_l: f64,
    max_r: f64,
    /// The same maxima over motion frames only.
    motion_max_l: f64,
    motion_max_r: f64,
    /// Over the moment arms over tolerance: max |ours − (−∂L/∂q)| and max |OpenSim − (−∂L/∂q)|,
    /// with −∂L/∂q from central differences of our length, m.
    ours_vs_fd: f64,
    opensim_vs_fd: f64,
    /// The same over motion frames only.
    motion_ours_vs_fd: f64,
    motion_opensim_vs_fd: f64,
    /// Coordinates of the moment arms over tolerance.
    coordinates: BTreeSet<String>,
    random_poses: BTreeSet<String>,
    motion_frames: BTreeSet<String>,
}

impl OverTolerance {
    fn add(&mut self, label: &Value, dl: f64, dr: f64, coordinate: Option<&str>) {
        self.comparisons += 1;
        self.max_l = self.max_l.max(dl);
        self.max_r = self.max_r.max(dr);
        if let Some(c) = coordinate {
            self.coordinates.insert(c.to_string());
        }
        let label = label.as_str().unwrap_or_default().to_string();
        if label.starts_with("random") {
            self.random_poses.insert(label);
        } else {
            self.motion_max_l = self.motion_max_l.max(dl);
            self.motion_max_r = self.motion_max_r.max(dr);
            self.motion_frames.insert(label);
        }
    }
}

struct Row {
    model: String,
    poses: usize,
    muscles: usize,
    max_l: f64,
    med_l: f64,
    worst_l: String,
    max_r: f64,
    med_r: f64,
    worst_r: String,
    /// Muscles with comparisons over tolerance.
    over: BTreeMap<String, OverTolerance>,
    /// (pose, muscle) pairs where OpenSim's getLength is not the length of its own current path.
    stale: usize,
    /// Max |L − OpenSim's current-path length| over those pairs, m.
    max_stale: f64,
    failures: Vec<String>,
}

fn compare(name: &str, osim_file: &str, oracle: &Path) -> Row {
    let model = import_osim(&repo(osim_file))
        .unwrap_or_else(|e| panic!("{e}"))
        .model;
    let text =
        std::fs::read_to_string(oracle).unwrap_or_else(|e| panic!("{}: {e}", oracle.display()));
    let json: Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", oracle.display()));
    let cnames: Vec<String> = json["coordinates"]
        .as_array()
        .expect("coordinates")
        .iter()
        .map(|v| v.as_str().unwrap_or_default().to_string())
        .collect();
    let mnames: Vec<String> = json["muscles"]
        .as_array()
        .expect("muscles")
        .iter()
        .map(|v| v.as_str().unwrap_or_default().to_string())
        .collect();
    let cidx: Vec<usize> = cnames
        .iter()
        .map(|c| {
            model
                .coordinate_index(c)
                .unwrap_or_else(|| panic!("{name}: coordinate {c}"))
        })
        .collect();
    let pm = PathModel::new(&model).unwrap_or_else(|e| panic!("{name}: {e}"));
    let mpos: HashMap<&str, usize> = pm
        .muscle_names()
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let midx: Vec<usize> = mnames
        .iter()
        .map(|m| {
            *mpos
                .get(m.as_str())
                .unwrap_or_else(|| panic!("{name}: muscle {m}"))
        })
        .collect();
    let dependent: Vec<bool> = model
        .coordinates
        .iter()
        .map(|c| model.couplers.iter().any(|k| k.dependent == c.name))
        .collect();
    let mut history = WrapHistory::new(&pm);
    let (mut el, mut er) = (Vec::new(), Vec::new());
    let mut worst_l = (0.0, String::new());
    let mut worst_r = (0.0, String::new());
    let mut failures = Vec::new();
    let mut stale = Vec::new();
    let mut over: BTreeMap<String, OverTolerance> = BTreeMap::new();
    let poses = json["poses"].as_array().expect("poses");
    for p in poses {
        let qj = floats(&p["q"]);
        let mut q = model.default_coordinates();
        for (k, v) in qj.iter().enumerate() {
            q[cidx[k]] = *v;
        }
        let res = pm.evaluate(&q, &mut history);
        let lengths = floats(&p["length"]);
        let path_lengths = p["path_length"].as_array();
        let arms = p["moment_arm"].as_array().expect("moment_arm");
        for (j, &mi) in midx.iter().enumerate() {
            let (tol, class) = tolerance(&model, mi);
            // OpenSim's own current path, where it records one (multi-wrap muscles).
            let opensim_path = path_lengths.and_then(|v| v.get(j)).and_then(Value::as_f64);
            if let Some(path_length) = opensim_path
                && (path_length - lengths[j]).abs() > STALE_PATH_THRESHOLD
            {
                // OpenSim's getLength is not the length of its own path here (stale tangent
                // points, see STALE_PATH_THRESHOLD): compare with the path, skip its moment arms.
                let d = (res[mi].length - path_length).abs();
                stale.push(d);
                if d > tol {
                    over.entry(mnames[j].clone())
                        .or_default()
                        .add(&p["label"], d, 0.0, None);
                    failures.push(format!(
                        "{name} {} ({class}) at {}: length {:.9} vs OpenSim's current path {path_length:.9} (getLength {:.9}; |Δ| = {d:.2e} > {tol:.0e})",
                        mnames[j], p["label"], res[mi].length, lengths[j]
                    ));
                }
                continue;
            }
            let d = (res[mi].length - lengths[j]).abs();
            el.push(d);
            if d > worst_l.0 {
                worst_l = (d, mnames[j].clone());
            }
            if d > tol {
                over.entry(mnames[j].clone())
                    .or_default()
                    .add(&p["label"], d, 0.0, None);
                failures.push(format!(
                    "{name} {} ({class}) at {}: length {:.9} vs OpenSim {:.9} (|Δ| = {d:.2e} > {tol:.0e})",
                    mnames[j], p["label"], res[mi].length, lengths[j]
                ));
            }
            let r = floats(&arms[j]);
            for (k, rv) in r.iter().enumerate() {
                if dependent[cidx[k]] {
                    continue;
                }
                let d = (res[mi].moment_arms[cidx[k]] - rv).abs();
                er.push(d);
                if d > worst_r.0 {
                    worst_r = (d, format!("{} / {}", mnames[j], cnames[k]));
                }
                if d > tol {
                    let o = over.entry(mnames[j].clone()).or_default();
                    o.add(&p["label"], 0.0, d, Some(&cnames[k]));
                    // Which side is −∂L/∂q? Central differences of our length (h = 1e-6).
                    let fd = pm.geometric_moment_arm(mi, &q, cidx[k], 1e-6, &history);
                    let ours = (res[mi].moment_arms[cidx[k]] - fd).abs();
                    let theirs = (rv - fd).abs();
                    o.ours_vs_fd = o.ours_vs_fd.max(ours);
                    o.opensim_vs_fd = o.opensim_vs_fd.max(theirs);
                    if !p["label"]
                        .as_str()
                        .unwrap_or_default()
                        .starts_with("random")
                    {
                        o.motion_ours_vs_fd = o.motion_ours_vs_fd.max(ours);
                        o.motion_opensim_vs_fd = o.motion_opensim_vs_fd.max(theirs);
                    }
                    failures.push(format!(
                        "{name} {} / {} ({class}) at {}: moment arm {:.9} vs OpenSim {:.9} (|Δ| = {d:.2e} > {tol:.0e})",
                        mnames[j], cnames[k], p["label"], res[mi].moment_arms[cidx[k]], rv
                    ));
                }
            }
        }
    }
    Row {
        model: name.to_string(),
        poses: poses.len(),
        muscles: mnames.len(),
        max_l: worst_l.0,
        med_l: median(&mut el),
        worst_l: worst_l.1,
        max_r: worst_r.0,
        med_r: median(&mut er),
        worst_r: worst_r.1,
        over,
        stale: stale.len(),
        max_stale: stale.iter().copied().fold(0.0, f64::max),
        failures,
    }
}

#[test]
fn lengths_and_moment_arms_match_opensim() {
    let Ok(dir) = std::env::var("PALEOMECH_OPENSIM_ORACLES") else {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!(
                "CI=true but PALEOMECH_OPENSIM_ORACLES is not set: run plugins/osim/tests/opensim/generate_oracles.py first"
            );
        }
        println!(
            "skipped: set PALEOMECH_OPENSIM_ORACLES to the folder of OpenSim oracle JSON files"
        );
        return;
    };
    let dir = PathBuf::from(dir);
    let mut rows = Vec::new();
    for (name, file) in MODELS {
        let oracle = dir.join(format!("{name}.json"));
        assert!(oracle.is_file(), "missing oracle {}", oracle.display());
        rows.push(compare(name, file, &oracle));
    }
    let mut doc = String::new();
    doc.push_str("# Validation against OpenSim 4.6\n\n");
    doc.push_str("Regenerated by `cargo test -p paleomech-osim --test differential` with\n");
    doc.push_str("`PALEOMECH_OPENSIM_ORACLES` pointing at the output of\n");
    doc.push_str("`plugins/osim/tests/opensim/generate_oracles.py` (OpenSim `getLength` and\n");
    doc.push_str("`computeMomentArm`; random poses inside the coordinate ranges, seed 20160035, plus every\n");
    doc.push_str("5th frame of the ostrich running motions, evaluated in file order).\n");
    doc.push_str(
        "Absolute errors: lengths in m, moment arms in m (rad coordinates) or dimensionless\n",
    );
    doc.push_str(
        "(translational coordinates). Coupler-dependent coordinates are not compared.\n\n",
    );
    doc.push_str(
        "Where OpenSim's `getLength` is not the length of its own current path (an OpenSim 4.6\n",
    );
    doc.push_str("multi-wrap defect: stale tangent points of an earlier wrapping pass; see\n");
    doc.push_str(
        "`STALE_PATH_THRESHOLD` in the test), our length is compared with OpenSim's current path\n",
    );
    doc.push_str("(`getCurrentPath`) and its moment arms are not compared: column \"stale\".\n\n");
    doc.push_str("| model | poses | muscles | max abs ΔL | median abs ΔL | worst muscle (L) | max abs Δr | median abs Δr | worst muscle / coordinate (r) | stale: pairs, max abs ΔL vs current path | over tolerance |\n");
    doc.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &rows {
        let _ = writeln!(
            doc,
            "| {} | {} | {} | {:.2e} | {:.2e} | {} | {:.2e} | {:.2e} | {} | {}, {:.2e} | {} |",
            r.model,
            r.poses,
            r.muscles,
            r.max_l,
            r.med_l,
            r.worst_l,
            r.max_r,
            r.med_r,
            r.worst_r,
            r.stale,
            r.max_stale,
            r.failures.len()
        );
    }
    doc.push_str("\nMuscles with comparisons over tolerance (max abs ΔL and Δr over those comparisons, m; the\nposes are counted separately for uniform-random poses and motion frames):\n\n");
    doc.push_str("The last two columns take −∂L/∂q from central differences (h = 1e-6) of *our* length at\nthe moment arms over tolerance: where ours matches it and OpenSim does not, while the lengths\nagree, the difference lies in OpenSim's computeMomentArm.\n\n");
    doc.push_str("| model | muscle | comparisons | max abs ΔL | max abs Δr | random poses | motion frames | motion max abs ΔL | motion max abs Δr | coordinates (r) | max abs (ours − (−∂L/∂q)): all / motion | max abs (OpenSim − (−∂L/∂q)): all / motion |\n");
    doc.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &rows {
        for (m, o) in &r.over {
            let _ = writeln!(
                doc,
                "| {} | {m} | {} | {:.2e} | {:.2e} | {} | {} | {:.2e} | {:.2e} | {} | {:.2e} / {:.2e} | {:.2e} / {:.2e} |",
                r.model,
                o.comparisons,
                o.max_l,
                o.max_r,
                o.random_poses.len(),
                o.motion_frames.len(),
                o.motion_max_l,
                o.motion_max_r,
                o.coordinates.iter().cloned().collect::<Vec<_>>().join(", "),
                o.ours_vs_fd,
                o.motion_ours_vs_fd,
                o.opensim_vs_fd,
                o.motion_opensim_vs_fd
            );
        }
    }
    let failures: Vec<&String> = rows.iter().flat_map(|r| &r.failures).collect();
    let known = |m: &str| KNOWN_DISAGREEMENTS.iter().find(|k| k.0 == m);
    let mut unexpected = Vec::new();
    for r in &rows {
        match known(&r.model) {
            Some((_, max_l, max_r, max_stale)) => {
                if r.max_l > *max_l || r.max_r > *max_r || r.max_stale > *max_stale {
                    unexpected.push(format!(
                        "{}: max ΔL {:.2e} / Δr {:.2e} / stale-path ΔL {:.2e} worse than the recorded {max_l:.2e} / {max_r:.2e} / {max_stale:.2e}",
                        r.model, r.max_l, r.max_r, r.max_stale
                    ));
                }
            }
            None => unexpected.extend(r.failures.iter().cloned()),
        }
    }
    if !failures.is_empty() {
        let _ = writeln!(
            doc,
            "\nTolerances: {STRAIGHT_TOL:.0e} m straight/sphere paths, {WRAPPED_TOL:.0e} m cylinder/ellipsoid/torus paths. First comparisons over tolerance:\n"
        );
        let _ = writeln!(
            doc,
            "Known disagreements (causes in `KNOWN_DISAGREEMENTS` in the test): {}.\n",
            KNOWN_DISAGREEMENTS
                .iter()
                .map(|k| k.0)
                .collect::<Vec<_>>()
                .join(", ")
        );
        for f in failures.iter().take(40) {
            let _ = writeln!(doc, "- {f}");
        }
    }
    let out = repo("docs/validation.md");
    if let Some(p) = out.parent() {
        let _ = std::fs::create_dir_all(p);
    }
    std::fs::write(&out, &doc).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    println!("{doc}");
    assert!(
        unexpected.is_empty(),
        "{} unexpected comparisons over tolerance (see docs/validation.md); first: {:#?}",
        unexpected.len(),
        &unexpected[..unexpected.len().min(10)]
    );
}
