//! `paleomech motion SCENE --motion FILE.mot|.sto|.csv [--out DIR] [--no-recording|--spawn|--connect]`:
//! plays a motion through the model and writes every muscle's length and its moment arms about
//! every unlocked coordinate at every frame (`lengths.csv`, `moment_arms.csv`; the lengths also as
//! an OpenSim storage, `lengths.sto`, to plot in the OpenSim GUI), and a Rerun
//! recording on a `motion_time_ms` timeline. Locked coordinates keep their locked value.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use paleomech_engine::ecs::Sim;
use paleomech_engine::paths::{PathModel, WrapHistory};
use paleomech_rerun::{RecordTimelines, RecordingSink, RerunPlugin, finish_recording};

use super::model_source::default_out;
use super::{CliError, load_model_source, write_atomically};

/// Moment arms (m) at or below this magnitude are left out of `moment_arms.csv`.
const ZERO_ARM: f64 = 1e-12;

/// Arguments of `paleomech motion`.
#[derive(Debug, Args)]
pub struct MotionArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub scene: PathBuf,
    /// The motion: OpenSim .mot/.sto (degrees or radians per its header) or CSV of coordinates.
    #[arg(long)]
    pub motion: PathBuf,
    /// Output folder (default: out/<scene>/motion).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Do not write the Rerun recording.
    #[arg(long, conflicts_with_all = ["spawn", "connect"])]
    pub no_recording: bool,
    /// Stream to a newly spawned Rerun viewer instead of a file.
    #[arg(long, conflicts_with = "connect")]
    pub spawn: bool,
    /// Stream to a running Rerun viewer at HOST:PORT instead of a file.
    #[arg(long, value_name = "HOST:PORT")]
    pub connect: Option<String>,
}

/// Runs `paleomech motion`.
pub fn motion(args: &MotionArgs) -> Result<(), CliError> {
    let scene = load_model_source(&args.scene)?.scene;
    let model = &scene.model;
    let m = paleomech_osim::read_motion(&args.motion, model)
        .map_err(|e| CliError::user(e.to_string()))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&scene, "motion"));
    let sink = RecordingSink::from_flags(
        args.no_recording,
        args.spawn,
        args.connect.clone(),
        out.join("recording.rrd"),
    );
    let plugin = match sink {
        RecordingSink::None => None,
        s => Some(RerunPlugin::new(s).map_err(|e| CliError::user(e.to_string()))?),
    };
    let poses = m.poses_with_locks(model);
    let paths = PathModel::new(model).map_err(|e| CliError::user(e.to_string()))?;
    let mut history = WrapHistory::new(&paths);
    let unlocked: Vec<usize> = (0..model.coordinates.len())
        .filter(|k| !model.coordinates[*k].locked)
        .collect();
    let mut lengths = String::from("time_s");
    for mu in &model.muscles {
        let _ = write!(lengths, ",{}", mu.name);
    }
    lengths.push('\n');
    let mut arms = String::from("time_s,muscle,coordinate,moment_arm\n");
    let mut length_rows: Vec<Vec<f64>> = Vec::with_capacity(poses.len());
    for (t, q) in m.time.iter().zip(&poses) {
        let results = paths.evaluate(q, &mut history);
        length_rows.push(results.iter().map(|r| r.length).collect());
        let _ = write!(lengths, "{t}");
        for (mu, r) in model.muscles.iter().zip(&results) {
            if !r.length.is_finite() {
                return Err(CliError::user(format!(
                    "{}: muscle '{}' has no finite length at t = {t} s; check the motion's values",
                    args.motion.display(),
                    mu.name
                )));
            }
            let _ = write!(lengths, ",{:.9}", r.length);
            for &k in &unlocked {
                let a = r.moment_arms[k];
                if a.abs() > ZERO_ARM {
                    let _ = writeln!(arms, "{t},{},{},{a:.9}", mu.name, model.coordinates[k].name);
                }
            }
        }
        lengths.push('\n');
    }
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        write_atomically(&p, text.as_bytes())
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", p.display())))
    };
    let names: Vec<String> = model.muscles.iter().map(|mu| mu.name.clone()).collect();
    let sto = paleomech_osim::storage_text(
        &format!("lengths_{}", model.name),
        &m.time,
        &names,
        &length_rows,
    )
    .map_err(|e| {
        CliError::user(format!(
            "cannot write {}: {e}",
            out.join("lengths.sto").display()
        ))
    })?;
    write("lengths.csv", &lengths)?;
    write("moment_arms.csv", &arms)?;
    write("lengths.sto", &sto)?;
    println!(
        "{} frames × {} muscles: wrote {}/lengths.csv, {}/moment_arms.csv and {}/lengths.sto",
        poses.len(),
        model.muscles.len(),
        out.display(),
        out.display(),
        out.display()
    );
    if let Some(plugin) = plugin {
        let mut sim = Sim::new();
        sim.add_plugin(plugin);
        sim.spawn_model(model.clone())
            .map_err(|e| CliError::user(e.to_string()))?;
        for (t, q) in m.time.iter().zip(&poses) {
            for (c, v) in model.coordinates.iter().zip(q) {
                sim.set_coordinate(&c.name, *v);
            }
            sim.world
                .get_resource_or_insert_with(RecordTimelines::default)
                .0
                .insert("motion_time_ms".to_string(), (t * 1000.0).round() as i64);
            sim.tick();
        }
        let summary = finish_recording(&mut sim).map_err(|e| CliError::user(e.to_string()))?;
        for p in &summary.problems {
            eprintln!("warning: recording: {p}");
        }
        if let Some(p) = summary.path {
            println!(
                "wrote {} (open it with `rerun {}`)",
                p.display(),
                p.display()
            );
        }
    }
    Ok(())
}
