//! Import corpus (issue 18, point 4): every `.osim` under `../shared/data/` (OpenSim's example
//! models, the ostrich) imports, with every force that has a `<GeometryPath>` imported as a path
//! and no element the importer does not understand; and, against OpenSim 4.6 oracles written by
//! `tests/opensim/corpus_oracles.py` (those models plus models built with the OpenSim API, one per
//! joint, function, constraint and path-point type, and OpenSim 3.x layouts of some of them), body
//! poses to 1e-9 and path lengths and moment arms to 1e-6 m for paths with at most one wrap.
//!
//! `PALEOMECH_OPENSIM_ORACLES=DIR` with the generator's output in `DIR/corpus` runs the oracle
//! comparison and rewrites the "OpenSim model corpus" section of docs/validation.md; without the
//! variable the comparison prints that it skipped, except under `CI=true`, where it fails.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use paleomech_engine::model::Model;
use paleomech_engine::paths::{PathModel, WrapHistory};
use paleomech_osim::{WarningKind, import_osim};
use serde_json::Value;

/// Shared models that do not import, with the reason (also in docs/validation.md). None today.
const NOT_IMPORTED: &[(&str, &str)] = &[];

/// Body poses: rotation entries and positions (m).
const POSE_TOL: f64 = 1e-9;
/// Lengths (m) and moment arms (m or dimensionless) of paths with at most one wrap.
const PATH_TOL: f64 = 1e-6;

/// Paths whose comparison is known to exceed [`PATH_TOL`], each for a cause documented in
/// docs/validation.md and in the differential test (`KNOWN_DISAGREEMENTS` and `WRAP_DEFECTS`
/// there, where the oracle detects the defect in OpenSim's own path): (model key, path, cause).
const KNOWN_PATHS: &[(&str, &str, &str)] = &[
    ("Rankin2016_Ostrich.osim", "R_FMTL", EXTRA_TURN),
    ("Rankin2016_Ostrich.osim", "R_FMTIM", EXTRA_TURN),
    ("Rankin2016_Ostrich.osim", "R_FL", EXTRA_TURN),
    ("Rankin2016_Ostrich.osim", "R_AMB2", EXTRA_TURN),
    ("Rankin2016_Ostrich.osim", "R_GM", EXTRA_TURN),
];

/// OpenSim 4.6 cylinder-wrap defect (differential test, `WRAP_DEFECTS` "extra turn").
const EXTRA_TURN: &str =
    "OpenSim 4.6 long cylinder wrap with a negative signed spiral angle adds one full turn";

/// Where OpenSim's computeMomentArm differs from −∂L/∂q of its own getLength (central
/// differences, `fd_moment_arm` in the oracle) by more than this, our moment arm is compared with
/// −∂L/∂q instead: OpenSim's moment arm about a BallJoint or FreeJoint rotation is about the
/// mobility (an angular-velocity axis), not the Euler-angle coordinate, and it drops a
/// MovingPathPoint's own motion.
const FD_TOL: f64 = 1e-6;

fn shared() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data")
}

/// The corpus is the shared data beside the repository; without it (a plain clone) a test has
/// nothing to read and is skipped, except in CI (`CI=true`), where that is an error.
fn shared_missing() -> bool {
    let missing = !shared().is_dir() && std::env::var("CI").as_deref() != Ok("true");
    if missing {
        eprintln!(
            "skipped: {} not found (CI=true makes this an error)",
            shared().display()
        );
    }
    missing
}

fn osim_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            osim_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "osim") {
            out.push(p);
        }
    }
}

/// Number of `<GeometryPath>` elements outside comments and outside `<defaults>` (default
/// objects, not components): the forces with a path.
fn geometry_paths(text: &str) -> usize {
    let mut n = 0;
    let mut rest = text;
    let mut in_defaults = false;
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        if rest.starts_with("<!--") {
            rest = rest.find("-->").map_or("", |e| &rest[e + 3..]);
            continue;
        }
        let start = if rest.starts_with("</") { 2 } else { 1 };
        let name_end = rest[start..]
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .map_or(rest.len(), |e| e + start);
        match &rest[start - 1..name_end] {
            "<GeometryPath" if !in_defaults => n += 1,
            "<defaults" => in_defaults = true,
            "/defaults" => in_defaults = false,
            _ => {}
        }
        rest = &rest[1..];
    }
    n
}

#[test]
fn every_shared_model_imports_with_all_its_paths() {
    // The corpus is the shared data beside the repository; without it (a plain clone) the test
    // has nothing to read, which is an error only in CI.
    if !shared().is_dir() && std::env::var("CI").as_deref() != Ok("true") {
        eprintln!(
            "skipped: {} not found (CI=true makes this an error)",
            shared().display()
        );
        return;
    }
    let mut files = Vec::new();
    osim_files(&shared(), &mut files);
    assert!(
        files.len() >= 29,
        "expected the 29 shared .osim files, found {}",
        files.len()
    );
    let mut failures = Vec::new();
    let mut imported = 0;
    for f in &files {
        let key = f.strip_prefix(shared()).unwrap_or(f).display().to_string();
        let listed = NOT_IMPORTED.iter().find(|(k, _)| key.ends_with(k));
        match (import_osim(f), listed) {
            (Ok(r), None) => {
                imported += 1;
                let text = std::fs::read_to_string(f).unwrap();
                let expected = geometry_paths(&text);
                if r.model.muscles.len() != expected {
                    failures.push(format!(
                        "{key}: {} paths imported, the file has {expected} <GeometryPath>",
                        r.model.muscles.len()
                    ));
                }
                for w in r
                    .warnings
                    .iter()
                    .filter(|w| w.kind == WarningKind::Unsupported)
                {
                    failures.push(format!("{key}: unsupported element: {w}"));
                }
                let issues = paleomech_engine::model::validate(&r.model);
                if !issues.is_empty() {
                    failures.push(format!("{key}: model issues {issues:?}"));
                }
                println!(
                    "{key}: {} bodies, {} paths, {} warnings, {} ignored",
                    r.model.bodies.len(),
                    r.model.muscles.len(),
                    r.warnings.len(),
                    r.ignored.len()
                );
            }
            (Ok(_), Some((_, why))) => failures.push(format!(
                "{key} now imports: remove it from NOT_IMPORTED ({why})"
            )),
            (Err(e), None) => failures.push(format!("{key}: {e}")),
            (Err(e), Some((_, why))) => {
                println!("{key}: not imported ({why}): {e}");
            }
        }
    }
    println!("{imported} of {} shared models import", files.len());
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn geometry_paths_are_counted_outside_comments() {
    let t = "<!-- GeometryPaths <GeometryPath> --><defaults><M><GeometryPath/></M></defaults><A><GeometryPath name=\"p\"/><GeometryPathX/><GeometryPath>\n</GeometryPath></A>";
    assert_eq!(geometry_paths(t), 2);
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|s| s.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default()
}

/// One model's comparison with OpenSim.
#[derive(Default)]
struct Row {
    key: String,
    paths: usize,
    poses: usize,
    max_pose: f64,
    max_l: f64,
    max_r: f64,
    /// Paths with more than one wrap: not held to the tolerance, max |ΔL| reported.
    multi_wrap: usize,
    multi_wrap_max_l: f64,
    /// Moment arms compared with OpenSim's −∂L/∂q because its computeMomentArm is not that.
    not_dl_dq: usize,
    /// Max |ours − OpenSim's −∂L/∂q| over those.
    not_dl_dq_max: f64,
    known: Vec<String>,
    failures: Vec<String>,
}

fn compare(key: &str, file: &Path, json: &Value) -> Row {
    let mut row = Row {
        key: key.to_string(),
        ..Row::default()
    };
    let model: Model = match import_osim(file) {
        Ok(r) => r.model,
        Err(e) => {
            row.failures.push(format!("{key}: {e}"));
            return row;
        }
    };
    let cnames = strings(&json["coordinates"]);
    let bnames = strings(&json["bodies"]);
    let pnames = strings(&json["paths"]);
    let wraps = floats(&json["wraps"]);
    let cidx: Vec<usize> = match cnames
        .iter()
        .map(|c| model.coordinate_index(c).ok_or(c))
        .collect()
    {
        Ok(v) => v,
        Err(c) => {
            row.failures.push(format!("{key}: no coordinate {c}"));
            return row;
        }
    };
    let pm = match PathModel::new(&model) {
        Ok(pm) => pm,
        Err(e) => {
            row.failures.push(format!("{key}: {e}"));
            return row;
        }
    };
    let midx: Vec<Option<usize>> = pnames
        .iter()
        .map(|n| pm.muscle_names().iter().position(|m| m == n))
        .collect();
    for (n, m) in pnames.iter().zip(&midx) {
        if m.is_none() {
            row.failures.push(format!("{key}: path {n} not imported"));
        }
    }
    let dependent: Vec<bool> = model
        .coordinates
        .iter()
        .map(|c| model.couplers.iter().any(|k| k.dependent == c.name))
        .collect();
    row.paths = pnames.len();
    let mut history = WrapHistory::new(&pm);
    let poses = json["poses"].as_array().cloned().unwrap_or_default();
    row.poses = poses.len();
    for (pi, p) in poses.iter().enumerate() {
        let mut q = model.default_coordinates();
        for (k, v) in floats(&p["q"]).iter().enumerate() {
            q[cidx[k]] = *v;
        }
        pm.tree().apply_couplers(&mut q);
        // Body poses.
        let ours = pm.tree().poses(&q);
        for (b, pose) in bnames
            .iter()
            .zip(p["bodies"].as_array().into_iter().flatten())
        {
            let Some(bi) = model.body_index(b) else {
                row.failures.push(format!("{key}: no body {b}"));
                continue;
            };
            let r = floats(&pose[0]);
            let t = floats(&pose[1]);
            let x = ours[bi];
            let mut d = 0.0_f64;
            for i in 0..3 {
                for j in 0..3 {
                    d = d.max((x.matrix3.col(j)[i] - r[3 * i + j]).abs());
                }
                d = d.max((x.translation[i] - t[i]).abs());
            }
            row.max_pose = row.max_pose.max(d);
            if d > POSE_TOL {
                row.failures
                    .push(format!("{key} pose {pi}: body {b} differs by {d:.2e}"));
            }
        }
        // Paths.
        let res = pm.evaluate(&q, &mut history);
        let lengths = floats(&p["length"]);
        let arms = p["moment_arm"].as_array().cloned().unwrap_or_default();
        let fd = p["fd_moment_arm"].as_array().cloned().unwrap_or_default();
        for (j, name) in pnames.iter().enumerate() {
            let Some(mi) = midx[j] else { continue };
            let dl = (res[mi].length - lengths[j]).abs();
            if wraps[j] > 1.0 {
                row.multi_wrap_max_l = row.multi_wrap_max_l.max(dl);
                continue;
            }
            let mut dr = 0.0_f64;
            let mut worst_c = String::new();
            let (mut vs_fd, mut vs_fd_max) = (0, 0.0_f64);
            let fdj: Vec<Option<f64>> = fd
                .get(j)
                .and_then(Value::as_array)
                .map(|a| a.iter().map(Value::as_f64).collect())
                .unwrap_or_default();
            for (k, rv) in floats(&arms[j]).iter().enumerate() {
                if dependent[cidx[k]] {
                    continue;
                }
                let ours = res[mi].moment_arms[cidx[k]];
                let mut d = (ours - rv).abs();
                if d > PATH_TOL
                    && let Some(Some(g)) = fdj.get(k)
                    && (rv - g).abs() > FD_TOL
                {
                    // OpenSim's moment arm is not −∂L/∂q here: compare with −∂L/∂q.
                    d = (ours - g).abs();
                    vs_fd += 1;
                    vs_fd_max = vs_fd_max.max(d);
                }
                if d > dr {
                    dr = d;
                    worst_c = cnames[k].clone();
                }
            }
            let over = dl > PATH_TOL || dr > PATH_TOL;
            if over
                && let Some((_, _, why)) = KNOWN_PATHS
                    .iter()
                    .find(|(m, p, _)| key.ends_with(m) && p == name)
            {
                row.known.push(format!(
                    "{key} {name} pose {pi}: |ΔL| {dl:.2e}, |Δr| {dr:.2e} ({why})"
                ));
                continue;
            }
            row.max_l = row.max_l.max(dl);
            row.max_r = row.max_r.max(dr);
            row.not_dl_dq += vs_fd;
            row.not_dl_dq_max = row.not_dl_dq_max.max(vs_fd_max);
            if over {
                row.failures.push(format!(
                    "{key} pose {pi}: {name} |ΔL| = {dl:.2e} (ours {:.9}, OpenSim {:.9}), |Δr| = {dr:.2e} ({worst_c})",
                    res[mi].length, lengths[j]
                ));
            }
        }
    }
    row.multi_wrap = wraps.iter().filter(|w| **w > 1.0).count();
    row
}

/// Replaces (or appends) the "OpenSim model corpus" section of docs/validation.md.
fn write_section(section: &str) {
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation.md");
    let old = std::fs::read_to_string(&out).unwrap_or_default();
    const HEADING: &str = "## OpenSim model corpus";
    let head = match old.find(HEADING) {
        Some(i) => old[..i].trim_end().to_string(),
        None => old.trim_end().to_string(),
    };
    let rest = old
        .find(HEADING)
        .and_then(|i| {
            old[i + HEADING.len()..]
                .find("\n## ")
                .map(|e| i + HEADING.len() + e)
        })
        .map(|e| old[e..].to_string())
        .unwrap_or_default();
    let text = format!("{head}\n\n{section}{rest}");
    std::fs::write(&out, text).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
}

#[test]
fn corpus_matches_opensim() {
    let Ok(dir) = std::env::var("PALEOMECH_OPENSIM_ORACLES") else {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!(
                "CI=true but PALEOMECH_OPENSIM_ORACLES is not set: run plugins/osim/tests/opensim/corpus_oracles.py --out $PALEOMECH_OPENSIM_ORACLES/corpus first"
            );
        }
        println!(
            "skipped: set PALEOMECH_OPENSIM_ORACLES (with corpus_oracles.py's output in DIR/corpus)"
        );
        return;
    };
    let dir = PathBuf::from(dir).join("corpus");
    let index_file = dir.join("index.json");
    let text = std::fs::read_to_string(&index_file).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run plugins/osim/tests/opensim/corpus_oracles.py --shared ../shared/data --out {})",
            index_file.display(),
            dir.display()
        )
    });
    let index: Value = serde_json::from_str(&text).expect("index.json");
    let mut rows = Vec::new();
    let mut refused = Vec::new();
    for e in index.as_array().expect("index list") {
        let key = e["key"].as_str().unwrap_or_default();
        let rel = e["file"].as_str().unwrap_or_default();
        let file = match e["base"].as_str() {
            Some("oracles") => dir.join(rel),
            _ => shared().join(rel),
        };
        if let Some(err) = e["opensim_error"].as_str() {
            refused.push(format!("{key}: OpenSim 4.6 cannot load it ({err})"));
            continue;
        }
        let oracle = dir.join(e["oracle"].as_str().unwrap_or_default());
        let json: Value = serde_json::from_str(
            &std::fs::read_to_string(&oracle)
                .unwrap_or_else(|e| panic!("{}: {e}", oracle.display())),
        )
        .unwrap_or_else(|e| panic!("{}: {e}", oracle.display()));
        rows.push(compare(key, &file, &json));
    }
    assert!(
        rows.len() >= 29,
        "expected every shared model and the generated ones"
    );
    let mut s = String::new();
    s.push_str("## OpenSim model corpus\n\n");
    s.push_str("Regenerated by `cargo test -p paleomech-osim --test corpus` with\n");
    s.push_str("`PALEOMECH_OPENSIM_ORACLES/corpus` holding the output of\n");
    s.push_str(
        "`plugins/osim/tests/opensim/corpus_oracles.py` (OpenSim 4.6: body poses in ground,\n",
    );
    s.push_str("`getLength` and `computeMomentArm` of every force with a GeometryPath, at the default pose and\n");
    s.push_str("5 random poses inside the coordinate ranges, seed 18). Every `.osim` under `shared/data` and the\n");
    s.push_str("models `corpus_models.py` builds with the OpenSim API (`generated/`: one per joint type, function\n");
    let _ = writeln!(
        s,
        "type, constraint type, path-point type and wrap-object type; `_v3`: the same model written in the\n\
         OpenSim 3.x layout, which OpenSim 4.6 and this importer both upgrade). Tolerances: poses {POSE_TOL:.0e},\n\
         paths with at most one wrap {PATH_TOL:.0e} m; paths with several wraps are compared in the differential\n\
         test against OpenSim's current path (column \"multi-wrap\": count, max abs ΔL vs getLength).\n"
    );
    s.push_str("Column \"vs −∂L/∂q\": moment arms where OpenSim's computeMomentArm differs from −∂L/∂q of its\n");
    s.push_str("own getLength (central differences, step 1e-6) by more than 1e-6, so ours is compared with\n");
    s.push_str("that −∂L/∂q (count, max abs difference): OpenSim's moment arm about a BallJoint or FreeJoint\n");
    s.push_str("rotation is about the mobility (an angular-velocity axis), not the Euler-angle coordinate, and\n");
    s.push_str("it leaves out a MovingPathPoint's own motion.\n\n");
    s.push_str("| model | imports? | muscles (all paths) | poses | max abs Δpose | max abs ΔL (m) | max abs Δr | vs −∂L/∂q | multi-wrap | over tolerance |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &rows {
        let imports = if r.failures.iter().any(|f| !f.contains("pose")) {
            "no"
        } else {
            "yes"
        };
        let _ = writeln!(
            s,
            "| {} | {imports} | {} | {} | {:.1e} | {:.1e} | {:.1e} | {}, {:.1e} | {}, {:.1e} | {} |",
            r.key,
            r.paths,
            r.poses,
            r.max_pose,
            r.max_l,
            r.max_r,
            r.not_dl_dq,
            r.not_dl_dq_max,
            r.multi_wrap,
            r.multi_wrap_max_l,
            r.failures.len()
        );
    }
    let known: Vec<&String> = rows.iter().flat_map(|r| &r.known).collect();
    if !known.is_empty() {
        s.push_str("\nKnown disagreements (excluded from the maxima above):\n\n");
        for k in &known {
            let _ = writeln!(s, "- {k}");
        }
    }
    if !refused.is_empty() {
        s.push_str("\nFiles OpenSim 4.6 itself refuses:\n\n");
        for k in &refused {
            let _ = writeln!(s, "- {k}");
        }
    }
    s.push_str(NOT_IMPORTED_DOC);
    write_section(&s);
    println!("{s}");
    let failures: Vec<&String> = rows.iter().flat_map(|r| &r.failures).collect();
    let by_model: BTreeMap<&str, usize> = rows
        .iter()
        .filter(|r| !r.failures.is_empty())
        .map(|r| (r.key.as_str(), r.failures.len()))
        .collect();
    assert!(
        failures.is_empty(),
        "{} comparisons over tolerance ({by_model:?}); first: {:#?}",
        failures.len(),
        &failures[..failures.len().min(20)]
    );
}

/// What the importer does not import, and why (the docs section's last part).
const NOT_IMPORTED_DOC: &str = "
### Elements not imported

Every shared model imports (before issue 18, at commit 4efb3b2, 14 of these 29 files did: 11 of
the 26 example models, wrist.osim with none of its 25 muscles). What the importer skips, and why (each is a warning with file, line
and element path unless marked *ignored*, i.e. listed only by `describe_import_verbose`):

| element | why it is not imported | effect on lengths and moment arms |
|---|---|---|
| HuntCrossleyForce, ElasticFoundationForce, ContactGeometrySet (*ignored*) | contact dynamics; the engine's contact model is its own | none |
| BushingForce, PointToPointSpring, CoordinateLimitForce, other forces without a path | forces of a simulation, no path | none |
| PathSpring, Ligament | the path is imported (fmax 0); the passive force law is not | none |
| a muscle or actuator whose path is a FunctionBasedPath | the path is given as functions of the coordinates, which the engine does not represent | the force is missing |
| PointOnLineConstraint, WeldConstraint, PointConstraint, ConstantDistanceConstraint | closed kinematic loops: the engine's tree has couplers only | none at given coordinates; a simulation differs |
| mesh `scale_factors` other than 1, 1e-2, 1e-3 | meshes are drawn and collided unscaled | none |
| markers, controllers, probes, visual properties, muscle-dynamics curves and constants, controls (*ignored*) | do not change geometry, kinematics or paths | none |
| GCVSpline, StepFunction, Sine, multi-variable functions | not evaluated: a positioned error names the element | the model does not import |
| a TransformAxis without coordinates holding a function other than Constant / MultiplierFunction(Constant) | OpenSim 4.6 evaluates it with an empty argument (SimmSpline, PolynomialFunction, PiecewiseLinearFunction crash it; LinearFunction returns an arbitrary value): a positioned error | the model does not import |
| EllipsoidJoint, ScapulothoracicJoint, ConstantCurvatureJoint | not in the example models; a positioned error names the joint | the model does not import |
| a 3.x joint with `<reverse>true</reverse>` | not upgraded: a positioned error | the model does not import |
| a CustomJoint without any coordinate | OpenSim 4.6's initSystem crashes on it (checked); the importer folds its constant transform into the parent offset | — |
";

/// Elements OpenSim writes into every model and that change no geometry, kinematics or path are
/// not warnings (issue 18): they are listed only by the verbose summary.
#[test]
fn elements_opensim_always_writes_are_not_warnings() {
    if shared_missing() {
        return;
    }
    let harmless = [
        "components",
        "min_control",
        "max_control",
        "ModelVisualPreferences",
        "Appearance",
        "ControllerSet",
        "appliesForce",
    ];
    for m in [
        "Tug_of_War/Tug_of_War_Millard.osim",
        "WristModel/wrist.osim",
    ] {
        let r = import_osim(&shared().join("opensim-models/Models").join(m)).unwrap();
        let noisy: Vec<String> = r
            .warnings
            .iter()
            .filter(|w| harmless.contains(&w.tag.as_str()) || w.tag.contains("Curve"))
            .map(|w| w.to_string())
            .collect();
        assert!(noisy.is_empty(), "{m}: {noisy:#?}");
        let quiet = paleomech_osim::describe_import(&r);
        let verbose = paleomech_osim::describe_import_verbose(&r);
        assert!(!quiet.contains("<appliesForce>"), "{quiet}");
        assert!(verbose.contains("<appliesForce>"), "{verbose}");
        if m.starts_with("Wrist") {
            assert!(verbose.contains("<min_control>"), "{verbose}");
            assert!(verbose.contains("tendon_force_length_curve"), "{verbose}");
        } else {
            assert!(verbose.contains("ActiveForceLengthCurve"), "{verbose}");
        }
    }
}
