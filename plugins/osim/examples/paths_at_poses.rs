//! Times Paleomech's muscle lengths + moment arms of every muscle about every coordinate of an
//! OpenSim model (or of an MJCF model, `MODEL.xml`, imported in MuJoCo wrap mode), and prints the
//! seconds and a checksum as JSON.
//! Used by `benches/opensim_paths.py` (poses from a JSON file, timed against OpenSim) and by
//! `benches/mujoco_paths.py` (random poses, timed against MuJoCo).
//!
//! ```text
//! cargo run --release -p paleomech-osim --example paths_at_poses -- MODEL.osim POSES.json
//! cargo run --release -p paleomech-osim --example paths_at_poses -- MODEL.osim --poses N
//!     [--seed S] [--repeat R] [--api full|values|batch] [--threads T] [--digest] [--geodesic]
//! ```
//!
//! - `POSES.json`: `{"coordinates": [...], "poses": [[q...], ...]}`, SI units, model coordinate
//!   names; or `--poses N`: N poses uniform in the coordinate ranges (locked coordinates at their
//!   default, coupled ones following their coupler), `evaluator::uniform_poses` with seed `S`
//!   (default 20160035), so every run and every program gets the same poses.
//! - `--api full` (default): one `PathModel::evaluate` per pose (points, arcs, lengths, moment
//!   arms). `values`: `PathEvaluator::evaluate` per pose (lengths and moment arms only, no
//!   allocation). `batch`: `PathModel::evaluate_many` over all poses on `T` rayon threads
//!   (default 1).
//! - `--repeat R`: times the whole set R times and reports every repetition's seconds and the
//!   minimum (the checksum is of the last repetition).
//! - `--geodesic`: evaluates the model in the exact-geodesic wrap mode instead of OpenSim's (the
//!   import's default).
//! - `--digest`: also prints the `evaluator::BitsDigest` of every length and moment arm in pose
//!   and muscle order (`plugins/osim/tests/fast_paths.rs` pins it).
//!
//! Output (one JSON line): poses, muscles, coordinates, api, threads, seconds (minimum over the
//! repetitions), all repetitions' seconds, checksum (Σ lengths + moment arms, m) and the digest.

use std::time::Instant;

use paleomech_engine::model::Model;
use paleomech_engine::paths::{
    BitsDigest, PathModel, PathScratch, PathValues, WrapHistory, WrapMode, uniform_poses,
};

/// Command-line options.
struct Options {
    model: String,
    poses_file: Option<String>,
    poses: usize,
    seed: u64,
    repeat: usize,
    api: String,
    threads: usize,
    digest: bool,
    geodesic: bool,
}

fn parse() -> Result<Options, String> {
    let usage = "usage: paths_at_poses MODEL.osim|MODEL.xml (POSES.json | --poses N) [--seed S] \
                 [--repeat R] [--api full|values|batch] [--threads T] [--digest] [--geodesic]";
    let mut args = std::env::args().skip(1);
    let mut o = Options {
        model: args.next().ok_or(usage)?,
        poses_file: None,
        poses: 0,
        seed: 20160035,
        repeat: 1,
        api: "full".into(),
        threads: 1,
        digest: false,
        geodesic: false,
    };
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value; {usage}"));
        let number = |s: String| s.parse::<u64>().map_err(|e| format!("{s}: {e}"));
        match a.as_str() {
            "--poses" => o.poses = number(value("--poses")?)? as usize,
            "--seed" => o.seed = number(value("--seed")?)?,
            "--repeat" => o.repeat = (number(value("--repeat")?)? as usize).max(1),
            "--threads" => o.threads = (number(value("--threads")?)? as usize).max(1),
            "--api" => o.api = value("--api")?,
            "--digest" => o.digest = true,
            "--geodesic" => o.geodesic = true,
            s if !s.starts_with("--") && o.poses_file.is_none() => o.poses_file = Some(s.into()),
            s => return Err(format!("unknown argument '{s}'; {usage}")),
        }
    }
    if o.poses_file.is_none() && o.poses == 0 {
        return Err(usage.into());
    }
    Ok(o)
}

/// Poses of a JSON file, as full coordinate vectors (unnamed coordinates at their default).
fn poses_from_file(model: &Model, path: &str) -> Result<Vec<Vec<f64>>, Box<dyn std::error::Error>> {
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path)?)?;
    let names: Vec<String> = serde_json::from_value(doc["coordinates"].clone())?;
    let index: Vec<usize> = names
        .iter()
        .map(|n| {
            model
                .coordinate_index(n)
                .ok_or_else(|| format!("{path}: unknown coordinate '{n}'"))
        })
        .collect::<Result<_, _>>()?;
    let poses: Vec<Vec<f64>> = serde_json::from_value(doc["poses"].clone())?;
    Ok(poses
        .iter()
        .map(|p| {
            let mut q = model.default_coordinates();
            for (k, v) in index.iter().zip(p) {
                q[*k] = *v;
            }
            q
        })
        .collect())
}

/// One pass over every pose with the chosen API; returns (checksum, digest).
fn run(pm: &PathModel, qs: &[Vec<f64>], o: &Options) -> Result<(f64, u64), String> {
    let mut checksum = 0.0;
    let mut digest = BitsDigest::default();
    let mut add = |length: f64, arms: &[f64]| {
        checksum += length + arms.iter().sum::<f64>();
        if o.digest {
            digest.add(length);
            for a in arms {
                digest.add(*a);
            }
        }
    };
    match o.api.as_str() {
        "full" => {
            let mut history = WrapHistory::new(pm);
            for q in qs {
                for r in pm.evaluate(q, &mut history) {
                    add(r.length, &r.moment_arms);
                }
            }
        }
        "values" => {
            let mut history = WrapHistory::new(pm);
            let mut scratch = PathScratch::new();
            let mut out = PathValues::new(pm);
            for q in qs {
                pm.evaluate_values(q, &mut history, &mut scratch, &mut out);
                for (i, length) in out.lengths.iter().enumerate() {
                    add(*length, out.moment_arms_of(i));
                }
            }
        }
        "batch" => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(o.threads)
                .build()
                .map_err(|e| e.to_string())?;
            for out in pool.install(|| pm.evaluate_many(qs)) {
                for (i, length) in out.lengths.iter().enumerate() {
                    add(*length, out.moment_arms_of(i));
                }
            }
        }
        other => return Err(format!("unknown --api '{other}' (full, values, batch)")),
    }
    Ok((checksum, digest.0))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = parse()?;
    // An MJCF model (MyoLeg: the model MuJoCo times in benches/mujoco_paths.py) is imported in
    // MuJoCo wrap mode, an .osim in OpenSim wrap mode.
    let mut model = if o.model.ends_with(".xml") {
        paleomech_mujoco::import_mjcf(o.model.as_ref())?.model
    } else {
        paleomech_osim::import_osim(o.model.as_ref())?.model
    };
    if o.geodesic {
        model.wrap_mode = WrapMode::Geodesic;
    }
    let qs = match &o.poses_file {
        Some(f) => poses_from_file(&model, f)?,
        None => uniform_poses(&model, o.poses, o.seed),
    };
    let pm = PathModel::new(&model)?;
    let mut all = Vec::with_capacity(o.repeat);
    let mut result = (0.0, 0);
    for _ in 0..o.repeat {
        let start = Instant::now();
        result = run(&pm, &qs, &o)?;
        all.push(start.elapsed().as_secs_f64());
    }
    let seconds = all.iter().copied().fold(f64::INFINITY, f64::min);
    let digest = if o.digest {
        format!(", \"digest\": \"{:016x}\"", result.1)
    } else {
        String::new()
    };
    println!(
        "{{\"poses\": {}, \"muscles\": {}, \"coordinates\": {}, \"api\": \"{}\", \"threads\": {}, \
         \"seconds\": {seconds}, \"repetitions\": {all:?}, \"checksum\": {}{digest}}}",
        qs.len(),
        model.muscles.len(),
        model.coordinates.len(),
        o.api,
        o.threads,
        result.0
    );
    Ok(())
}
