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
use paleomech_engine::paths::{PathModel, WrapHistory};
use paleomech_osim::import_osim;
use serde_json::Value;

const STRAIGHT_TOL: f64 = 1e-6;

/// Models whose comparison is known to exceed the tolerance, each for a stated cause (the
/// per-muscle tables in docs/validation.md show the evidence). Rajagopal2016 and both gait2392
/// variants agree to ~1e-14 m and are not listed.
/// - arm26 TRIlong (three wraps): only at the poses where OpenSim's getLength is stale (see
///   STALE_PATH_THRESHOLD); there our length differs from OpenSim's own current path by up to
///   6.0e-5 m (with three wraps its final path is itself assembled from stale tangent points).
///   Everywhere else arm26 agrees to 1e-15.
/// - the Rankin 2016 ostrich, after the comparisons excused by `WRAP_DEFECTS` (OpenSim's own
///   path shows tangent points beyond a multi-wrap cylinder's ends, or the extra turn below):
///   - R_FCM's moving points: OpenSim's computeMomentArm drops a MovingPathPoint's own motion,
///     6.6e-2 m in moment arm (sets the moment-arm limit);
///   - R_FL at random 2, 6 and 34 and R_FPD4 at random 5, 24, 33, 37 and 42 (ΔL ≤ 0.112 m, sets
///     the length limit): OpenSim rejects the physically shorter candidate segment because its
///     extra-turn defect makes that candidate's wrap one turn too long (R_FPD4 over
///     R_FPs_deep_ankle, P6–P7: OpenSim's refinement then leaves the cylinder, z −2.45 / −5.45
///     m, L 10.95 m; test `rejected_long_wrap_candidate_diverges_in_opensim_only` in
///     wrap_cylinder.rs; R_FL over R_toe_flexors_superficial, P10–P12: 1.315 m, so OpenSim takes
///     P12–P13 at 1.220 m, ours 1.192 m). The defect is in a rejected candidate, invisible in
///     the final path, so the oracle cannot flag it;
///   - R_ILFBp at random 3 (Δr 1.4e-5 m, torus): OpenSim's one-dimensional lmdif search for the
///     torus's nearest ring point stops before converging (residual −0.021), ours stops at a
///     ring angle 1.7e-4 rad away.
/// - the ostrich single-cylinder long wraps (R_AMB2, R_GM, R_FMTL, R_FMTIM, R_FL, excused by
///   `WRAP_DEFECTS`) are an OpenSim 4.6 defect not reproduced here: OpenSim measures the spiral
///   angle signed, θ = atan2((u×v)·ẑ, u·v), and a long wrap uses 2π − θ, so for θ < 0 its wrap
///   is the short way round plus one full turn, 2π + |θ|, instead of the long way round,
///   2π − |θ| (test `long_wrap_negative_angle_keeps_the_physical_path` in wrap_cylinder.rs: a
///   mirror-image pair whose OpenSim lengths differ by exactly one turn).
///
/// The test fails if one of them gets *worse* than recorded here, or if any other model fails.
/// (model, max |ΔL| m, max |Δr| m, max |ΔL| vs OpenSim's current path at stale poses m),
/// recorded on 2026-12-15 with OpenSim 4.6, about 10% above the maxima measured then (arm26
/// 2.5e-16, 9.3e-16, 6.02e-5; ostrich 1.12e-1, 6.61e-2, 1.99e-8).
const KNOWN_DISAGREEMENTS: [(&str, f64, f64, f64); 2] = [
    ("arm26", 1e-15, 2e-15, 6.6e-5),
    ("Rankin2016_Ostrich", 0.125, 7.3e-2, 2.2e-8),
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

/// Comparisons over tolerance at (pose, muscle) pairs where OpenSim's own current path shows a
/// cylinder-wrap defect (see `WRAP_DEFECTS`), per muscle.
#[derive(Default)]
struct Excused {
    /// Per reason: the pairs showing it and the comparisons excused there.
    reasons: BTreeMap<&'static str, (BTreeSet<String>, usize)>,
    pairs: BTreeSet<String>,
    comparisons: usize,
    max_l: f64,
    max_r: f64,
    /// The smallest and largest overhang of an overhanging wrap of OpenSim's path there.
    min_overhang: f64,
    max_overhang: f64,
}

/// OpenSim 4.6 cylinder-wrap defects that the oracle detects in OpenSim's own current path
/// (`wrap_defects`, per pose and muscle: [wrap, overhang, arc], written by
/// `cylinder_wrap_defects` in generate_oracles.py; older oracles lack it and nothing is
/// excused). A comparison over tolerance at such a (pose, muscle) pair is not a failure: it is
/// counted per reason in docs/validation.md and printed. Comparisons within tolerance there are
/// counted as usual.
/// - "cylinder overhang": a tangent point of a cylinder wrap of a muscle with more than one
///   PathWrap lies beyond the cylinder's end (overhang = max |z| / (length / 2) > 1): OpenSim's
///   multi-wrap tangency refinement diverged (R_FDL at random 6: z = −3.1 m and −5.1 m on a
///   0.1 m cylinder), so OpenSim's length is not that of a path on its cylinder. Single-wrap
///   muscles are not excused (OpenSim keeps a wrap with one tangent point past the end, by
///   design, and so do we: Rajagopal addmagDist_l and glmax1_r, ostrich R_AMB2 show it and agree).
/// - "extra turn": the stored wrap length of a cylinder wrap is the helix over 2π + θ_s (θ_s the
///   angle between the tangent points' radial parts) instead of 2π − θ_s: OpenSim's long wrap
///   with a negative signed spiral angle adds one full turn (test
///   `long_wrap_negative_angle_keeps_the_physical_path` in wrap_cylinder.rs).
const WRAP_DEFECTS: [&str; 2] = ["cylinder overhang", "extra turn"];

/// The defects (indices into `WRAP_DEFECTS`) and the largest overhang of OpenSim's current path
/// of a muscle at a pose, from the oracle's `wrap_defects`.
fn wrap_defects(pose: &Value, muscle: &str, multi_wrap: bool) -> (BTreeSet<&'static str>, f64) {
    let mut reasons = BTreeSet::new();
    let mut overhang = 0.0_f64;
    for w in pose["wrap_defects"][muscle]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or_default()
    {
        let o = w[1].as_f64().unwrap_or(0.0);
        if multi_wrap && o > 1.0 {
            reasons.insert(WRAP_DEFECTS[0]);
            overhang = overhang.max(o);
        }
        if w[2].as_str() == Some("extra_turn") {
            reasons.insert(WRAP_DEFECTS[1]);
        }
    }
    (reasons, overhang)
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
    /// Comparisons over tolerance excused by a defect of OpenSim's own path, per muscle.
    excused: BTreeMap<String, Excused>,
    /// The excused comparisons, described.
    excused_list: Vec<String>,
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
    let mut excused: BTreeMap<String, Excused> = BTreeMap::new();
    let mut excused_list = Vec::new();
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
            let (reasons, overhang) =
                wrap_defects(p, &mnames[j], model.muscles[mi].wraps.len() > 1);
            // Excuses a comparison over tolerance where OpenSim's own path shows a defect.
            let mut excuse = |what: String, dl: f64, dr: f64| -> bool {
                if reasons.is_empty() {
                    return false;
                }
                let e = excused.entry(mnames[j].clone()).or_default();
                if overhang > 1.0 && (e.min_overhang == 0.0 || overhang < e.min_overhang) {
                    e.min_overhang = overhang;
                }
                for &reason in &reasons {
                    let (pairs, n) = e.reasons.entry(reason).or_default();
                    pairs.insert(p["label"].as_str().unwrap_or_default().to_string());
                    *n += 1;
                }
                e.pairs
                    .insert(p["label"].as_str().unwrap_or_default().to_string());
                e.comparisons += 1;
                e.max_l = e.max_l.max(dl);
                e.max_r = e.max_r.max(dr);
                e.max_overhang = e.max_overhang.max(overhang);
                let r = reasons.iter().copied().collect::<Vec<_>>().join(" + ");
                excused_list.push(format!(
                    "{name} {what} at {}: OpenSim's path shows {r} (overhang {overhang:.3})",
                    p["label"]
                ));
                true
            };
            // OpenSim's own current path, where it records one (multi-wrap muscles).
            let opensim_path = path_lengths.and_then(|v| v.get(j)).and_then(Value::as_f64);
            if let Some(path_length) = opensim_path
                && (path_length - lengths[j]).abs() > STALE_PATH_THRESHOLD
            {
                // OpenSim's getLength is not the length of its own path here (stale tangent
                // points, see STALE_PATH_THRESHOLD): compare with the path, skip its moment arms.
                let d = (res[mi].length - path_length).abs();
                if d > tol
                    && excuse(
                        format!(
                            "{} length {:.9} vs current path {path_length:.9} (|Δ| = {d:.2e})",
                            mnames[j], res[mi].length
                        ),
                        d,
                        0.0,
                    )
                {
                    continue;
                }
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
            let excused_l = d > tol
                && excuse(
                    format!(
                        "{} length {:.9} vs {:.9} (|Δ| = {d:.2e})",
                        mnames[j], res[mi].length, lengths[j]
                    ),
                    d,
                    0.0,
                );
            if !excused_l {
                el.push(d);
                if d > worst_l.0 {
                    worst_l = (d, mnames[j].clone());
                }
            }
            if d > tol && !excused_l {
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
                if d > tol
                    && excuse(
                        format!(
                            "{} / {} moment arm {:.9} vs {rv:.9} (|Δ| = {d:.2e})",
                            mnames[j], cnames[k], res[mi].moment_arms[cidx[k]]
                        ),
                        0.0,
                        d,
                    )
                {
                    continue;
                }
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
        excused,
        excused_list,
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
    doc.push_str(
        "Where OpenSim's own current path shows a cylinder-wrap defect of OpenSim 4.6 (recorded by the\n",
    );
    doc.push_str(
        "oracle per pose and muscle; see `WRAP_DEFECTS` in the test), comparisons over tolerance are\n",
    );
    doc.push_str(
        "not failures: they are counted per reason in the column \"OpenSim wrap defect\" (pose–muscle\n",
    );
    doc.push_str("pairs, comparisons) and listed below. \"cylinder overhang\": a tangent point of a multi-wrap\n");
    doc.push_str(
        "muscle's cylinder wrap lies beyond the cylinder's end (OpenSim's tangency refinement\n",
    );
    doc.push_str("diverged); \"extra turn\": the stored wrap length is the helix over 2π + θ instead of 2π − θ.\n");
    doc.push_str("The max and median columns exclude those comparisons.\n\n");
    doc.push_str("| model | poses | muscles | max abs ΔL | median abs ΔL | worst muscle (L) | max abs Δr | median abs Δr | worst muscle / coordinate (r) | stale: pairs, max abs ΔL vs current path | OpenSim wrap defect: pairs, comparisons (per reason) | over tolerance |\n");
    doc.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &rows {
        let pairs: usize = r.excused.values().map(|e| e.pairs.len()).sum();
        let comparisons: usize = r.excused.values().map(|e| e.comparisons).sum();
        let per_reason = WRAP_DEFECTS
            .iter()
            .filter_map(|&reason| {
                let m: Vec<&(BTreeSet<String>, usize)> = r
                    .excused
                    .values()
                    .filter_map(|e| e.reasons.get(reason))
                    .collect();
                (!m.is_empty()).then(|| {
                    format!(
                        "{reason}: {}, {}",
                        m.iter().map(|e| e.0.len()).sum::<usize>(),
                        m.iter().map(|e| e.1).sum::<usize>()
                    )
                })
            })
            .collect::<Vec<_>>()
            .join("; ");
        let excused = if comparisons == 0 {
            "0".to_string()
        } else {
            format!("{pairs}, {comparisons} ({per_reason})")
        };
        let _ = writeln!(
            doc,
            "| {} | {} | {} | {:.2e} | {:.2e} | {} | {:.2e} | {:.2e} | {} | {}, {:.2e} | {excused} | {} |",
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
    if rows.iter().any(|r| !r.excused.is_empty()) {
        doc.push_str("\nComparisons over tolerance at pose–muscle pairs where OpenSim's own path shows a cylinder-wrap\ndefect (not failures; per reason: pose–muscle pairs showing it and comparisons excused there,
a pair can show both; overhang: max |z| of a\ntangent point over half the cylinder length, smallest and largest over the pairs with one):\n\n");
        doc.push_str("| model | muscle | reasons | pairs | comparisons | max abs ΔL | max abs Δr | overhang min / max |\n");
        doc.push_str("|---|---|---|---|---|---|---|---|\n");
        for r in &rows {
            for (m, e) in &r.excused {
                let _ = writeln!(
                    doc,
                    "| {} | {m} | {} | {} | {} | {:.2e} | {:.2e} | {:.3} / {:.3} |",
                    r.model,
                    e.reasons
                        .iter()
                        .map(|(k, (pairs, n))| format!("{k} ({} pairs, {n})", pairs.len()))
                        .collect::<Vec<_>>()
                        .join(", "),
                    e.pairs.len(),
                    e.comparisons,
                    e.max_l,
                    e.max_r,
                    e.min_overhang,
                    e.max_overhang
                );
            }
        }
        let all: Vec<&String> = rows.iter().flat_map(|r| &r.excused_list).collect();
        println!("{} comparisons excused by OpenSim wrap defects:", all.len());
        for e in &all {
            println!("  {e}");
        }
        let _ = writeln!(
            doc,
            "\nFirst of the {} excused comparisons (all are printed by the test):\n",
            all.len()
        );
        for e in all.iter().take(40) {
            let _ = writeln!(doc, "- {e}");
        }
    }
    let failures: Vec<&String> = rows.iter().flat_map(|r| &r.failures).collect();
    println!("{} comparisons over tolerance:", failures.len());
    for f in &failures {
        println!("  {f}");
    }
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
    // The corpus test (tests/corpus.rs) owns the "OpenSim model corpus" section: keep it.
    let old = std::fs::read_to_string(&out).unwrap_or_default();
    if let Some(i) = old.find("\n## OpenSim model corpus") {
        doc.push_str(&old[i..]);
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
