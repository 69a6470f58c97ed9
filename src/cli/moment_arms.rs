//! `paleomech moment-arms MODEL --motion FILE --out FILE.csv [--muscles a,b] [--coordinates q1,q2]
//! [--wrap-mode opensim|geodesic] [--sto FILE.sto]`: every frame of a motion (in file order), every
//! selected muscle and coordinate: length, virtual-work and geometric moment arms, and a flag where
//! they differ (engine: `paths::moment_arm_table`). The same numbers go to an OpenSim storage file
//! (default: FILE.sto beside the CSV) with one column per muscle, coordinate and quantity.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use paleomech_engine::paths::WrapMode;
use paleomech_engine::paths::{MomentArmSpec, moment_arm_table};

use super::model_source::{ModelSource, load_model_source};
use super::{CliError, write_atomically};

/// `--wrap-mode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum WrapModeArg {
    /// OpenSim 4.6's wrapping algorithms.
    Opensim,
    /// Exact shortest paths.
    Geodesic,
    /// MuJoCo's wrapping (geodesic with MuJoCo's side-site rule).
    Mujoco,
}

impl From<WrapModeArg> for WrapMode {
    fn from(m: WrapModeArg) -> WrapMode {
        match m {
            WrapModeArg::Opensim => WrapMode::OpenSim,
            WrapModeArg::Geodesic => WrapMode::Geodesic,
            WrapModeArg::Mujoco => WrapMode::MuJoCo,
        }
    }
}

/// Arguments of `paleomech moment-arms`.
#[derive(Debug, Args)]
pub struct MomentArmsArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub model: PathBuf,
    /// The motion: OpenSim .mot/.sto (degrees or radians per its header) or CSV of coordinates.
    #[arg(long)]
    pub motion: PathBuf,
    /// The CSV to write: frame,time,muscle,coordinate,length_m,moment_arm_m,
    /// geometric_moment_arm_m,flag.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Only these muscles (comma-separated; default: all).
    #[arg(long, value_delimiter = ',')]
    pub muscles: Vec<String>,
    /// Only these coordinates (comma-separated; default: every unlocked coordinate each muscle
    /// crosses).
    #[arg(long, value_delimiter = ',')]
    pub coordinates: Vec<String>,
    /// Wrapping algorithms (default: opensim for an .osim, mujoco for an MJCF .xml, the scene's own mode for a scene).
    #[arg(long, value_enum)]
    pub wrap_mode: Option<WrapModeArg>,
    /// The OpenSim storage copy of the table (default: the --out path with extension .sto).
    #[arg(long, value_name = "FILE.sto")]
    pub sto: Option<PathBuf>,
}

/// Runs `paleomech moment-arms`.
pub fn moment_arms(args: &MomentArmsArgs) -> Result<(), CliError> {
    let sto = args
        .sto
        .clone()
        .unwrap_or_else(|| args.out.with_extension("sto"));
    if sto == args.out {
        return Err(CliError::user(format!(
            "--out {} would be overwritten by the .sto copy; give the CSV a .csv name or pass --sto",
            args.out.display()
        )));
    }
    let loaded = load_model_source(&args.model)?;
    let mut model = loaded.scene.model;
    match (args.wrap_mode, loaded.source) {
        (Some(m), _) => model.wrap_mode = m.into(),
        (None, ModelSource::Osim) => model.wrap_mode = WrapMode::OpenSim,
        (None, ModelSource::Mjcf) => model.wrap_mode = WrapMode::MuJoCo,
        (None, ModelSource::Scene) => {}
    }
    let motion = paleomech_osim::read_motion(&args.motion, &model)
        .map_err(|e| CliError::user(e.to_string()))?;
    let poses = motion.poses_with_locks(&model);
    let spec = MomentArmSpec {
        muscles: args.muscles.clone(),
        coordinates: args.coordinates.clone(),
    };
    let table = moment_arm_table(&model, &motion.time, &poses, &spec).map_err(|e| {
        CliError::user(format!(
            "{} with motion {}: {e}",
            args.model.display(),
            args.motion.display()
        ))
    })?;
    let (columns, rows) = table.storage_columns();
    let sto_text = paleomech_osim::storage_text(
        &format!("moment_arms_{}", model.name),
        &table.times,
        &columns,
        &rows,
    )
    .map_err(|e| CliError::user(format!("cannot write {}: {e}", sto.display())))?;
    for (path, text) in [(&args.out, table.to_csv()), (&sto, sto_text)] {
        write_atomically(path, text.as_bytes())
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", path.display())))?;
    }
    let flagged = table.rows.iter().filter(|r| !r.flag.is_empty()).count();
    println!(
        "{} frames × {} muscle–coordinate pairs ({} wrap mode): wrote {} and {}; {flagged} rows where the virtual-work and geometric moment arms differ by > 1e-6 m (see the flag column)",
        table.times.len(),
        table.pairs.len(),
        match model.wrap_mode {
            WrapMode::OpenSim => "opensim",
            WrapMode::Geodesic => "geodesic",
            WrapMode::MuJoCo => "mujoco",
        },
        args.out.display(),
        sto.display()
    );
    Ok(())
}
