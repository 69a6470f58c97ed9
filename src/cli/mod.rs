//! Command-line parsing and dispatch.

mod continuity;
mod export_mjcf;
mod export_osim;
mod figures;
pub mod fit;
mod inspect;
pub mod mass;
mod model_source;
mod moment_arms;
mod motion;
mod output;
mod playback;
pub mod record;
pub mod rom;
mod run;
mod sensitivity;
mod study_output;
pub mod sweep;
mod sweep_record;
mod sweep_svg;
mod timings;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

pub use model_source::{LoadedModel, ModelSource, is_mjcf, is_osim, load_model_source};
pub use output::write_atomically;

/// How a command failed.
#[derive(Debug)]
pub enum CliError {
    /// The user's input is wrong: exit 1 with this report.
    User(miette::Report),
    /// A bug or an environment failure: exit 2.
    Internal(String),
}

impl CliError {
    /// A user error from a plain message.
    pub fn user(message: impl Into<String>) -> CliError {
        CliError::User(miette::miette!("{}", message.into()))
    }
}

/// Paleomech: build and simulate musculoskeletal models of extinct animals.
#[derive(Debug, Parser)]
#[command(name = "paleomech", version, about)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands of `paleomech`, one variant each with its arguments.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene's analyses (default: the Coelophysis study in scenes/coelophysis).
    Run {
        /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
        scene: Option<PathBuf>,
        /// Output folder (default: out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Do not write the Rerun recording (out/<scene>/recording.rrd).
        #[arg(long, conflicts_with_all = ["spawn", "connect"])]
        no_recording: bool,
        /// Stream to a newly spawned Rerun viewer (`rerun` on PATH) instead of a file.
        #[arg(long, conflicts_with = "connect")]
        spawn: bool,
        /// Stream to a running Rerun viewer at HOST:PORT instead of a file.
        #[arg(long, value_name = "HOST:PORT")]
        connect: Option<String>,
        /// Write recording.rrd lz4-compressed, as the Rerun SDK does (about half the size for
        /// the default study, slower to write; by default it is written uncompressed).
        #[arg(long, conflicts_with_all = ["no_recording", "spawn", "connect"])]
        compress_recording: bool,
        /// The strength variant whose activations postures.svg shows (default: the one with the
        /// highest λ* in the first posture).
        #[arg(long, value_name = "NAME")]
        figure_variant: Option<String>,
        /// Print the wall-clock seconds of each stage (scene, model, study, replays, outputs,
        /// build report, recording) and the total.
        #[arg(long)]
        timings: bool,
    },
    /// Print a model: bodies, joints, coordinates with ranges, masses, wrap surfaces, muscles.
    Inspect {
        /// A scene folder, a .rhai file, an OpenSim .osim model or an MJCF .xml model (then also
        /// lists the elements that were not imported).
        model: PathBuf,
    },
    /// Fit a sphere, cylinder, plane or ellipsoid to (a region of) a mesh's vertices.
    Fit(fit::FitArgs),
    /// Mass, volume, centre of mass and inertia of a closed mesh, or of a scene's whole body.
    Mass(mass::MassArgs),
    /// Osteological range of motion of one joint: a z-y'-x'' grid of poses classified by bone
    /// interpenetration (CSV map + JSON summary with the model's coordinate ranges).
    Rom(rom::RomArgs),
    /// Play a motion (.mot/.sto/.csv) through a scene's model: every muscle's length and moment
    /// arms at every frame (CSV) and a Rerun recording.
    Motion(motion::MotionArgs),
    /// Play a motion in forward dynamics (rapier) with foot–ground contact: per frame every
    /// foot's contact force (N; a penalty force of the imposed motion, not a measured GRF) and
    /// every muscle's length (CSV), optionally a Rerun recording.
    Playback(playback::PlaybackArgs),
    /// Lengths and moment arms of every muscle at every frame of a motion: the virtual-work
    /// moment arm and −∂L/∂q by central differences, flagged where they differ (CSV and .sto).
    MomentArms(moment_arms::MomentArmsArgs),
    /// Write a scene's model (or an imported .osim) as an OpenSim 4.6 .osim file.
    ExportOsim(export_osim::ExportOsimArgs),
    /// Write a scene's model (or an imported .osim) as a MuJoCo MJCF file with STL meshes, and
    /// print every approximation with its measured length error.
    ExportMjcf(export_mjcf::ExportMjcfArgs),
    /// Sweep each coordinate over its range and report every jump in a muscle's length or
    /// moment arm, with its reason (continuity.csv, continuity.svg).
    Continuity(continuity::ContinuityArgs),
    /// One-at-a-time sensitivity of the maximal load to every `param` the scene declares
    /// (sensitivity.csv, a tornado plot sensitivity.svg).
    Sensitivity(sensitivity::SensitivityArgs),
    /// Monte Carlo, Latin-hypercube, Sobol or grid sweep of the maximal load over the scene's
    /// `param`s (samples.csv, summary.json, plots); `sweep merge DIR` joins shards, `sweep slurm`
    /// writes and submits a Slurm job array.
    Sweep(Box<sweep::SweepArgs>),
}

/// Parses a number given on the command line (a clap `value_parser` of every `f64` option):
/// the decimal text of a finite `f64`; `NaN` and infinities are refused, so that no option can
/// send a non-finite number into a computation. The error is shown by clap after the option.
pub fn finite_f64(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!(
            "'{text}' is not a finite number; give a decimal number"
        )),
        Err(_) => Err(format!("'{text}' is not a number")),
    }
}

/// Runs one parsed command.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run {
            scene,
            out,
            no_recording,
            spawn,
            connect,
            compress_recording,
            figure_variant,
            timings,
        } => run::run(
            scene,
            out,
            run::RecordFlags {
                no_recording,
                spawn,
                connect,
                compress: compress_recording,
            },
            figure_variant,
            timings,
        ),
        Command::Inspect { model } => inspect::inspect(&model),
        Command::Fit(args) => fit::fit(&args),
        Command::Mass(args) => mass::mass(&args),
        Command::Rom(args) => rom::rom(&args),
        Command::Motion(args) => motion::motion(&args),
        Command::Playback(args) => playback::playback_command(&args),
        Command::MomentArms(args) => moment_arms::moment_arms(&args),
        Command::ExportOsim(args) => export_osim::export_osim_command(&args),
        Command::ExportMjcf(args) => export_mjcf::export_mjcf_command(&args),
        Command::Continuity(args) => continuity::continuity_command(&args),
        Command::Sensitivity(args) => sensitivity::sensitivity_command(&args),
        Command::Sweep(args) => sweep::sweep_command(&args),
    }
}

/// Prints a command's report: `value` as pretty JSON when `json`, else the table `text`.
pub(crate) fn print_report(
    value: &serde_json::Value,
    text: &str,
    json: bool,
) -> Result<(), CliError> {
    if json {
        let s =
            serde_json::to_string_pretty(value).map_err(|e| CliError::Internal(e.to_string()))?;
        println!("{s}");
    } else {
        print!("{text}");
    }
    Ok(())
}

/// Loads a scene, turning its problems into a user error with the script positions.
pub(crate) fn load_scene(
    path: &std::path::Path,
) -> Result<paleomech_engine::scene::Scene, CliError> {
    if !path.exists() {
        return Err(CliError::user(format!(
            "{} does not exist; give a scene folder or a scene.rhai file",
            path.display()
        )));
    }
    let io: std::rc::Rc<dyn paleomech_engine::scene::SceneIo> = std::rc::Rc::new(crate::FileIo);
    paleomech_engine::scene::load_scene_with(path, Some(io))
        .map_err(|e| CliError::User(miette::Report::new(e)))
}
