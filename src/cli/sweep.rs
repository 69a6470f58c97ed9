//! `paleomech sweep`: Monte Carlo, Latin-hypercube, Sobol (Saltelli) and grid sweeps over a
//! scene's `param`s, one slice (`--shard I/N`) or all of it; `sweep merge DIR` joins the shards;
//! `sweep slurm` writes (and with `--submit` submits) a Slurm job array and its merge job. The
//! numerics are `paleomech_engine::sweep`; this file reads arguments, files and writes outputs.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use paleomech_engine::scene::ParamSpec;
use paleomech_engine::scene::{SceneIo, with_scene_source_with_params};
use paleomech_engine::sweep::SampleEvaluator;
use paleomech_engine::sweep::{Design, Plan};
use paleomech_engine::sweep::{SampleOutcome, run_rows, scene_hash, shard_rows, summarise_sweep};
use paleomech_engine::sweep::{read_samples, write_samples};
use serde_json::{Value, json};

use super::model_source::default_out;
use super::sweep_svg;
use super::{CliError, load_scene, write_atomically};

/// Arguments of `paleomech sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// `merge` or `slurm`; without one, runs the sweep (or one shard of it).
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// What the sweep runs (without a subcommand).
    #[command(flatten)]
    pub run: SweepRunArgs,
}

/// The sweep's subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Merge the shards in DIR (written by `sweep … --shard I/N --out DIR`) into samples.csv,
    /// summary.json and the plots, after checking they are complete and from one scene and seed.
    Merge {
        /// The folder holding shard-*.csv and shard-*.json.
        dir: PathBuf,
    },
    /// Write a Slurm job array (one shard per task) and a merge job depending on it; submit
    /// both with --submit.
    Slurm(Box<SlurmArgs>),
}

/// What a sweep runs.
#[derive(Debug, Clone, Args)]
pub struct SweepRunArgs {
    /// A scene folder (with scene.rhai) or a .rhai file that declares a study and `param`s.
    #[arg(required = true)]
    pub scene: Option<PathBuf>,
    /// Samples: rows for mc and lhs, base rows N for sobol (N(k+2) evaluations); not for grid.
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// mc | lhs | sobol | grid.
    #[arg(long, default_value = "lhs")]
    pub design: String,
    /// Seed of the design (the same seed gives the same samples, for any threads or shards).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (default: out/<scene>/sweep).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard I of N (0-based), written as shard-I-of-N.csv/.json in the output folder.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Only these parameters vary (comma-separated; default all the scene declares); others stay
    /// nominal.
    #[arg(long, value_delimiter = ',')]
    pub params: Vec<String>,
    /// Only these combinations are solved (comma-separated posture/variant; default all).
    #[arg(long, value_delimiter = ',', value_name = "POSTURE/VARIANT")]
    pub combinations: Vec<String>,
    /// Grid design: name=lo:hi:n or name=n (over the param's lo..hi), comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub grid: Vec<String>,
    /// Bootstrap resamples for the Sobol intervals.
    #[arg(long, default_value_t = 200)]
    pub bootstrap: usize,
}

/// Arguments of `paleomech sweep slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// What each array task runs.
    #[command(flatten)]
    pub run: SweepRunArgs,
    /// Number of array tasks (= shards).
    #[arg(long)]
    pub tasks: usize,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per task (Slurm format, e.g. 01:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// CPUs per task.
    #[arg(long)]
    pub cpus: Option<usize>,
    /// Submit with sbatch (the array, then the merge with --dependency=afterok).
    #[arg(long)]
    pub submit: bool,
}

/// Runs `paleomech sweep …`.
pub fn sweep_command(args: &SweepArgs) -> Result<(), CliError> {
    match &args.action {
        Some(SweepAction::Merge { dir }) => merge(dir),
        Some(SweepAction::Slurm(s)) => slurm(s),
        None => run(&args.run),
    }
}

/// A sweep laid out: the scene, its varied parameters, plan and combinations.
struct Setup {
    scene_path: PathBuf,
    /// The script file, its folder and its text (read once; every sample runs this text).
    file: PathBuf,
    dir: PathBuf,
    text: String,
    hash: String,
    params: Vec<ParamSpec>,
    plan: Plan,
    combinations: Vec<String>,
    meta: Value,
}

fn parse_grid(
    entries: &[String],
    declared: &[ParamSpec],
) -> Result<(Vec<ParamSpec>, Vec<usize>), CliError> {
    let mut params = Vec::new();
    let mut levels = Vec::new();
    for e in entries {
        let (name, spec) = e.split_once('=').ok_or_else(|| {
            CliError::user(format!("--grid {e}: expected name=lo:hi:n or name=n"))
        })?;
        let mut p = declared
            .iter()
            .find(|p| p.name == name)
            .cloned()
            .ok_or_else(|| unknown_param(name, declared))?;
        let parts: Vec<&str> = spec.split(':').collect();
        let num = |s: &str| {
            super::finite_f64(s).map_err(|why| CliError::user(format!("--grid {e}: {why}")))
        };
        let n = match parts.as_slice() {
            [n] => n,
            [lo, hi, n] => {
                p.lo = num(lo)?;
                p.hi = num(hi)?;
                if p.lo.partial_cmp(&p.hi) != Some(std::cmp::Ordering::Less) {
                    return Err(CliError::user(format!("--grid {e}: needs lo < hi")));
                }
                n
            }
            _ => {
                return Err(CliError::user(format!(
                    "--grid {e}: expected name=lo:hi:n or name=n"
                )));
            }
        };
        levels.push(
            n.parse::<usize>()
                .map_err(|_| CliError::user(format!("--grid {e}: '{n}' is not a level count")))?,
        );
        params.push(p);
    }
    Ok((params, levels))
}

fn unknown_param(name: &str, declared: &[ParamSpec]) -> CliError {
    CliError::user(format!(
        "unknown param \"{name}\"; the scene declares {}",
        declared
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

fn setup(a: &SweepRunArgs) -> Result<Setup, CliError> {
    let scene_path = a
        .scene
        .clone()
        .ok_or_else(|| CliError::user("sweep: give a SCENE"))?;
    let scene = load_scene(&scene_path)?;
    let spec = scene.study.as_ref().ok_or_else(|| {
        CliError::user(format!(
            "scene {} declares no study (max_load_study), so there is nothing to sweep",
            scene.name
        ))
    })?;
    if scene.params.is_empty() {
        return Err(CliError::user(format!(
            "scene {} declares no parameters; declare its guesses with param(\"name\", #{{ nominal, lo, hi, unit, source }})",
            scene.name
        )));
    }
    let text = std::fs::read(&scene.file)
        .map_err(|e| CliError::user(format!("cannot read {}: {e}", scene.file.display())))?;
    let hash = scene_hash(&text);
    let text = String::from_utf8(text)
        .map_err(|e| CliError::user(format!("cannot read {}: {e}", scene.file.display())))?;
    let (params, design) = if a.design == "grid" || !a.grid.is_empty() {
        let (p, l) = parse_grid(&a.grid, &scene.params)?;
        (p, Design::parse(&a.design, Some(l)))
    } else if a.params.is_empty() {
        (scene.params.clone(), Design::parse(&a.design, None))
    } else {
        let p = a
            .params
            .iter()
            .map(|n| {
                scene
                    .params
                    .iter()
                    .find(|p| &p.name == n)
                    .cloned()
                    .ok_or_else(|| unknown_param(n, &scene.params))
            })
            .collect::<Result<Vec<_>, _>>()?;
        (p, Design::parse(&a.design, None))
    };
    let design = design.map_err(|e| CliError::user(e.to_string()))?;
    let plan = Plan::new(design, params.len(), a.samples, a.seed)
        .map_err(|e| CliError::user(e.to_string()))?;
    let all: Vec<String> = spec
        .postures
        .iter()
        .flat_map(|p| {
            spec.variants
                .iter()
                .map(move |v| format!("{}/{}", p.name, v.name))
        })
        .collect();
    let combinations = if a.combinations.is_empty() {
        all
    } else {
        for c in &a.combinations {
            if !all.contains(c) {
                return Err(CliError::user(format!(
                    "--combinations {c}: the study has {}",
                    all.join(", ")
                )));
            }
        }
        a.combinations.clone()
    };
    let meta = json!({
        "scene": scene_path.display().to_string(),
        "scene_hash": hash,
        "seed": a.seed,
        "design": plan.design().name(),
        "samples": a.samples,
        "grid": a.grid,
        "params": params.iter().map(|p| p.name.clone()).collect::<Vec<_>>(),
        "combinations": combinations,
        "rows": plan.rows(),
    });
    Ok(Setup {
        scene_path,
        file: scene.file.clone(),
        dir: scene.dir.clone(),
        text,
        hash,
        params,
        plan,
        combinations,
        meta,
    })
}

fn evaluate_rows(s: &Setup, rows: std::ops::Range<usize>) -> Vec<SampleOutcome> {
    let evaluator = load_scene(&s.scene_path).ok().and_then(|scene| {
        let spec = scene.study.as_ref()?;
        Some(SampleEvaluator::new(&scene.model, spec, &s.combinations))
    });
    let bar = ProgressBar::new(rows.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} samples, {per_sec}, ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    thread_local! {
        // One reader per thread, so that the thread's cached scene engine serves every sample.
        static IO: Rc<dyn SceneIo> = Rc::new(crate::FileIo);
    }
    let out = run_rows(&s.params, &s.plan, rows, &s.combinations, |overrides| {
        let io = IO.with(Rc::clone);
        with_scene_source_with_params(&s.file, &s.dir, &s.text, Some(io), overrides, |scene| {
            let spec = scene.study.as_ref().ok_or("the scene lost its study")?;
            let r = match &evaluator {
                Some(e) => e.evaluate(&scene.model, spec),
                None => SampleEvaluator::new(&scene.model, spec, &s.combinations)
                    .evaluate(&scene.model, spec),
            };
            bar.inc(1);
            r.map_err(|e| e.to_string())
        })
        .map_err(|e| e.to_string())?
    });
    bar.finish_and_clear();
    out
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    write_atomically(path, text.as_bytes())
        .map_err(|e| CliError::user(format!("cannot write {}: {e}", path.display())))
}

fn out_dir(a: &SweepRunArgs) -> Result<PathBuf, CliError> {
    match &a.out {
        Some(o) => Ok(o.clone()),
        None => {
            let scene = load_scene(a.scene.as_deref().unwrap_or(Path::new(".")))?;
            Ok(default_out(&scene, "sweep"))
        }
    }
}

fn parse_shard(
    text: &str,
    rows: usize,
) -> Result<(usize, usize, std::ops::Range<usize>), CliError> {
    let (i, n) = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.parse::<usize>().ok()?, n.parse::<usize>().ok()?)))
        .ok_or_else(|| CliError::user(format!("--shard {text}: expected I/N, e.g. 3/8")))?;
    let r = shard_rows(rows, i, n).map_err(|e| CliError::user(e.to_string()))?;
    Ok((i, n, r))
}

fn shard_stem(i: usize, n: usize) -> String {
    format!("shard-{i:04}-of-{n:04}")
}

fn run(a: &SweepRunArgs) -> Result<(), CliError> {
    let s = setup(a)?;
    let out = out_dir(a)?;
    let names: Vec<String> = s.params.iter().map(|p| p.name.clone()).collect();
    if let Some(shard) = &a.shard {
        let (i, n, rows) = parse_shard(shard, s.plan.rows())?;
        let stem = shard_stem(i, n);
        let mut meta = s.meta.clone();
        meta["shard"] = json!({ "index": i, "count": n, "rows": [rows.start, rows.end] });
        let meta_path = out.join(format!("{stem}.json"));
        let csv_path = out.join(format!("{stem}.csv"));
        if csv_path.exists()
            && let Ok(old) = std::fs::read_to_string(&meta_path)
            && serde_json::from_str::<Value>(&old).ok().as_ref() == Some(&meta)
        {
            println!("{}: already done (resumed)", csv_path.display());
            return Ok(());
        }
        let samples = evaluate_rows(&s, rows);
        write(&csv_path, &write_samples(&names, &s.combinations, &samples))?;
        write(&meta_path, &format!("{meta:#}\n"))?;
        println!("wrote {} ({} samples)", csv_path.display(), samples.len());
        return Ok(());
    }
    let samples = evaluate_rows(&s, 0..s.plan.rows());
    finish(
        &out,
        &s.hash,
        a.seed,
        &s.plan,
        &names,
        &s.combinations,
        &samples,
        a.bootstrap,
        &s.meta,
    )
}

/// Writes samples.csv, summary.json and the plots of a complete sweep, and prints the summary.
#[allow(clippy::too_many_arguments)]
fn finish(
    out: &Path,
    hash: &str,
    seed: u64,
    plan: &Plan,
    names: &[String],
    combinations: &[String],
    samples: &[SampleOutcome],
    bootstrap: usize,
    meta: &Value,
) -> Result<(), CliError> {
    let summary = summarise_sweep(hash, seed, plan, names, combinations, samples, bootstrap)
        .map_err(|e| CliError::user(e.to_string()))?;
    write(
        &out.join("samples.csv"),
        &write_samples(names, combinations, samples),
    )?;
    let text = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::user(format!("summary.json: {e}")))?;
    write(&out.join("summary.json"), &(text + "\n"))?;
    write(&out.join("sweep.json"), &format!("{meta:#}\n"))?;
    write(
        &out.join("histograms.svg"),
        &sweep_svg::histograms(combinations, samples),
    )?;
    let mut wrote = vec!["samples.csv", "summary.json", "histograms.svg"];
    super::sweep_record::record_sweep(out, plan, names, combinations, samples, &summary)?;
    wrote.push("sweep.rrd");
    if let Some(sobol) = &summary.sobol {
        write(&out.join("sobol.svg"), &sweep_svg::sobol_bars(names, sobol))?;
        wrote.push("sobol.svg");
    }
    if let Design::Grid(levels) = plan.design()
        && levels.len() == 2
    {
        write(
            &out.join("grid.svg"),
            &sweep_svg::grid_heatmap(names, levels, combinations, samples),
        )?;
        wrote.push("grid.svg");
    }
    println!(
        "{} samples × {} combinations, design {}, seed {seed}; failures {}",
        samples.len(),
        combinations.len(),
        plan.design().name(),
        summary.failures.count
    );
    for (name, s) in &summary.outputs {
        if name.ends_with("/max_vertical_grf_bw") {
            println!(
                "{name:<48} mean {:.3}  sd {:.3}  5–95 % {:.3}–{:.3}  (n {})",
                s.mean, s.sd, s.q05, s.q95, s.n
            );
        }
    }
    println!("wrote {} in {}", wrote.join(", "), out.display());
    Ok(())
}

fn merge(dir: &Path) -> Result<(), CliError> {
    let mut metas: Vec<(PathBuf, Value)> = Vec::new();
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::user(format!("cannot read {}: {e}", dir.display())))?;
    for e in entries.flatten() {
        let p = e.path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.starts_with("shard-") && name.ends_with(".json") {
            let text = std::fs::read_to_string(&p)
                .map_err(|e| CliError::user(format!("cannot read {}: {e}", p.display())))?;
            let v: Value = serde_json::from_str(&text)
                .map_err(|e| CliError::user(format!("{}: not JSON: {e}", p.display())))?;
            metas.push((p, v));
        }
    }
    if metas.is_empty() {
        return Err(CliError::user(format!(
            "{}: no shard-*.json files (run `paleomech sweep … --shard I/N --out {}` first)",
            dir.display(),
            dir.display()
        )));
    }
    metas.sort_by_key(|(_, v)| v["shard"]["index"].as_u64().unwrap_or(u64::MAX));
    let base = |v: &Value| {
        let mut v = v.clone();
        v.as_object_mut().map(|o| o.remove("shard"));
        v
    };
    let first = base(&metas[0].1);
    let count = metas[0].1["shard"]["count"].as_u64().unwrap_or(0) as usize;
    for (p, v) in &metas {
        let b = base(v);
        for key in [
            "scene_hash",
            "seed",
            "design",
            "samples",
            "grid",
            "params",
            "combinations",
        ] {
            if b[key] != first[key] {
                return Err(CliError::user(format!(
                    "{}: {key} {} differs from {} in {} — shards of different sweeps (scene or seed) cannot be merged",
                    p.display(),
                    b[key],
                    first[key],
                    metas[0].0.display()
                )));
            }
        }
        if v["shard"]["count"].as_u64() != Some(count as u64) {
            return Err(CliError::user(format!(
                "{}: shard count differs from {count}",
                p.display()
            )));
        }
    }
    let have: Vec<usize> = metas
        .iter()
        .filter_map(|(_, v)| v["shard"]["index"].as_u64().map(|i| i as usize))
        .collect();
    let missing: Vec<String> = (0..count)
        .filter(|i| !have.contains(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::user(format!(
            "{}: shards {} of {count} are missing (rerun them with --shard I/{count})",
            dir.display(),
            missing.join(", ")
        )));
    }
    let strings = |key: &str| -> Vec<String> {
        first[key]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|x| x.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default()
    };
    let (names, combinations) = (strings("params"), strings("combinations"));
    let mut samples = Vec::new();
    for (p, v) in &metas {
        let csv = p.with_extension("csv");
        let text = std::fs::read_to_string(&csv).map_err(|e| {
            CliError::user(format!(
                "cannot read {} (shard not finished?): {e}",
                csv.display()
            ))
        })?;
        let part = read_samples(&csv.display().to_string(), &text, &names, &combinations)
            .map_err(|e| CliError::user(e.to_string()))?;
        let want = v["shard"]["rows"].as_array().map(|r| {
            (
                r[0].as_u64().unwrap_or(0) as usize,
                r[1].as_u64().unwrap_or(0) as usize,
            )
        });
        if want.map(|(a, b)| b - a) != Some(part.len()) {
            return Err(CliError::user(format!(
                "{}: has {} rows, its .json says {:?}",
                csv.display(),
                part.len(),
                want
            )));
        }
        samples.extend(part);
    }
    // Re-lay the plan from the shards' shared settings.
    let seed = first["seed"].as_u64().unwrap_or(0);
    let design_name = first["design"].as_str().unwrap_or("");
    let levels: Option<Vec<usize>> = (design_name == "grid").then(|| {
        strings("grid")
            .iter()
            .filter_map(|g| g.rsplit(['=', ':']).next()?.parse().ok())
            .collect()
    });
    let design = Design::parse(design_name, levels).map_err(|e| CliError::user(e.to_string()))?;
    let plan = Plan::new(
        design,
        names.len(),
        first["samples"].as_u64().unwrap_or(0) as usize,
        seed,
    )
    .map_err(|e| CliError::user(e.to_string()))?;
    let hash = first["scene_hash"].as_str().unwrap_or("").to_string();
    finish(
        dir,
        &hash,
        seed,
        &plan,
        &names,
        &combinations,
        &samples,
        200,
        &first,
    )
}

/// Single-quotes `s` for a POSIX shell.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn slurm(a: &SlurmArgs) -> Result<(), CliError> {
    if a.tasks == 0 {
        return Err(CliError::user("--tasks must be ≥ 1"));
    }
    let s = setup(&a.run)?;
    if a.tasks > s.plan.rows() {
        return Err(CliError::user(format!(
            "--tasks {} exceeds the sweep's {} rows",
            a.tasks,
            s.plan.rows()
        )));
    }
    let out = out_dir(&a.run)?;
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::user(format!("cannot create {}: {e}", out.display())))?;
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let exe = std::env::current_exe()
        .map_err(|e| CliError::user(format!("cannot find the paleomech executable: {e}")))?;
    let (exe, scene, out_abs) = (abs(&exe), abs(&s.scene_path), abs(&out));
    let mut common = vec![
        quote(&scene.display().to_string()),
        format!("--samples {}", a.run.samples),
        format!("--design {}", quote(&a.run.design)),
        format!("--seed {}", a.run.seed),
        format!("--out {}", quote(&out_abs.display().to_string())),
    ];
    for (flag, list) in [
        ("--params", &a.run.params),
        ("--combinations", &a.run.combinations),
        ("--grid", &a.run.grid),
    ] {
        if !list.is_empty() {
            common.push(format!("{flag} {}", quote(&list.join(","))));
        }
    }
    let mut head = vec!["#!/bin/bash".to_string()];
    let directives = |name: &str, h: &mut Vec<String>| {
        h.push(format!("#SBATCH --job-name={name}"));
        h.push(format!(
            "#SBATCH --output={}/slurm-%x-%A_%a.out",
            out_abs.display()
        ));
        if let Some(p) = &a.partition {
            h.push(format!("#SBATCH --partition={p}"));
        }
        if let Some(t) = &a.time {
            h.push(format!("#SBATCH --time={t}"));
        }
    };
    directives("paleomech-sweep", &mut head);
    head.push(format!("#SBATCH --array=0-{}", a.tasks - 1));
    if let Some(c) = a.cpus {
        head.push(format!("#SBATCH --cpus-per-task={c}"));
    }
    let array = format!(
        "{}\n# One shard per array task; a rerun skips finished shards.\nexec {} sweep {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\"\n",
        head.join("\n"),
        quote(&exe.display().to_string()),
        common.join(" "),
        a.tasks
    );
    let mut mhead = vec!["#!/bin/bash".to_string()];
    directives("paleomech-merge", &mut mhead);
    let merge_script = format!(
        "{}\nexec {} sweep merge {}\n",
        mhead.join("\n"),
        quote(&exe.display().to_string()),
        quote(&out_abs.display().to_string())
    );
    let array_path = out.join("sweep.sbatch");
    let merge_path = out.join("merge.sbatch");
    write(&array_path, &array)?;
    write(&merge_path, &merge_script)?;
    println!(
        "wrote {} ({} tasks over {} rows) and {}",
        array_path.display(),
        a.tasks,
        s.plan.rows(),
        merge_path.display()
    );
    if a.submit {
        let sbatch = |args: &[&str]| -> Result<String, CliError> {
            let o = std::process::Command::new("sbatch")
                .args(args)
                .output()
                .map_err(|e| {
                    CliError::user(format!("cannot run sbatch (is Slurm installed?): {e}"))
                })?;
            if !o.status.success() {
                return Err(CliError::user(format!(
                    "sbatch {}: {}",
                    args.join(" "),
                    String::from_utf8_lossy(&o.stderr).trim()
                )));
            }
            Ok(String::from_utf8_lossy(&o.stdout)
                .trim()
                .split(';')
                .next()
                .unwrap_or("")
                .to_string())
        };
        let array_id = sbatch(&["--parsable", &array_path.display().to_string()])?;
        let dep = format!("--dependency=afterok:{array_id}");
        let merge_id = sbatch(&["--parsable", &dep, &merge_path.display().to_string()])?;
        println!("submitted array job {array_id} and merge job {merge_id}");
        write(
            &out.join("slurm_jobs.json"),
            &format!("{:#}\n", json!({ "array": array_id, "merge": merge_id })),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_quoting_survives_quotes() {
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), r"'it'\''s'");
    }
}
