//! `paleomech run [SCENE] [--out DIR]`: load a scene, run its analyses, write the outputs.

use std::path::{Path, PathBuf};

use paleomech_engine::ecs::Sim;
use paleomech_engine::optimize::{StudyResults, StudySpec};
use paleomech_engine::scene::Scene;

use paleomech_engine::ecs::run_study_in;

use paleomech_rerun::RecordingSink;

use super::timings::StageTimer;
use super::{CliError, figures, load_model_source, record, study_output, write_atomically};

/// Folder of the default study.
pub const DEFAULT_SCENE: &str = "scenes/coelophysis";

/// The recording flags of `paleomech run`.
pub struct RecordFlags {
    pub no_recording: bool,
    pub spawn: bool,
    pub connect: Option<String>,
    /// lz4-compress a file recording.
    pub compress: bool,
}

pub fn run(
    scene: Option<PathBuf>,
    out: Option<PathBuf>,
    flags: RecordFlags,
    figure_variant: Option<String>,
    timings: bool,
) -> Result<(), CliError> {
    let mut timer = StageTimer::new(timings);
    let path = match scene {
        Some(p) => p,
        None => {
            let p = PathBuf::from(DEFAULT_SCENE);
            if !p.join("scene.rhai").is_file() {
                return Err(CliError::user(format!(
                    "the default Coelophysis study ({DEFAULT_SCENE}/scene.rhai) does not exist yet; \
                     run a scene explicitly, e.g. `paleomech run scenes/examples/pendulum`"
                )));
            }
            p
        }
    };
    // A scene folder, a .rhai file or an OpenSim .osim model (which has no study: run writes its
    // resolved model, default pose and recording).
    let scene = load_model_source(&path)?.scene;
    timer.lap("scene");
    if let (Some(v), Some(spec)) = (&figure_variant, &scene.study)
        && !spec.variants.iter().any(|s| &s.name == v)
    {
        let known: Vec<&str> = spec.variants.iter().map(|s| s.name.as_str()).collect();
        return Err(CliError::user(format!(
            "--figure-variant {v}: no such strength variant (the scene has {})",
            known.join(", ")
        )));
    }
    let out = out.unwrap_or_else(|| Path::new("out").join(slug(&scene)));
    let recorder = record::open(
        RecordingSink::from_flags(
            flags.no_recording,
            flags.spawn,
            flags.connect,
            out.join("recording.rrd"),
        )
        .compressed(flags.compress),
    )?;
    // One pipeline: the same simulation shows the default pose (tick 0), then solves every study
    // combination in its own tick, recording each when a recorder is attached.
    let mut sim = Sim::new();
    let recording = recorder.is_some();
    if let Some(plugin) = recorder {
        sim.add_plugin(plugin);
    }
    sim.spawn_model(scene.model.clone())
        .map_err(|e| CliError::user(e.to_string()))?;
    if !scene.build.is_empty() {
        record::record_build(&sim, &scene.build);
    }
    sim.tick();
    let poses = pose_table(&scene, &sim);
    let model_json =
        serde_json::to_vec_pretty(&scene.model).map_err(|e| CliError::Internal(e.to_string()))?;
    let write = |name: &str, bytes: &[u8]| {
        let p = out.join(name);
        write_atomically(&p, bytes)
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", p.display())))
    };
    write("model.json", &model_json)?;
    write("body_poses.csv", poses.as_bytes())?;
    println!(
        "scene {} ({} bodies, {} joints, {} coordinates)",
        scene.name,
        scene.model.bodies.len(),
        scene.model.joints.len(),
        scene.model.coordinates.len()
    );
    println!(
        "wrote {}/model.json (resolved model, SI units) and {}/body_poses.csv (default pose)",
        out.display(),
        out.display()
    );
    timer.lap("model");
    // The build steps' report (fits, frames, masses) and, with a reference model, the
    // comparison with it.
    let mut validation = match scene.build.validation(&scene.model) {
        None => None,
        Some(v) => Some(v.map_err(|e| CliError::user(e.to_string()))?),
    };
    let mut study = None;
    if let Some(spec) = &scene.study {
        let mut results = run_study_in(&mut sim, spec, recording.then_some(record::ACTIVATIONS_AT))
            .map_err(|e| CliError::user(e.to_string()))?;
        timer.lap("study");
        let replays = paleomech_rapier::replay_study(&scene.model, spec, &mut results);
        timer.lap("replays");
        let json =
            serde_json::to_vec_pretty(&results).map_err(|e| CliError::Internal(e.to_string()))?;
        write("results.json", &json)?;
        write(
            "max_load.csv",
            study_output::combinations_csv(&results).as_bytes(),
        )?;
        write(
            "activations.csv",
            study_output::activations_csv(&results).as_bytes(),
        )?;
        let figure_names =
            write_figures(&scene, spec, &results, figure_variant.as_deref(), &write)?;
        if let Some(csv) = study_output::excursions_csv(&results) {
            write("excursions.csv", csv.as_bytes())?;
        }
        print!("{}", study_output::summary_table(&results));
        if let Some(line) = study_output::excursion_summary(&results) {
            println!("{line} (excursions.csv)");
        }
        println!(
            "wrote {0}/results.json, {0}/max_load.csv, {0}/activations.csv and {1}",
            out.display(),
            figure_names
                .iter()
                .map(|f| format!("{}/{f}", out.display()))
                .collect::<Vec<_>>()
                .join(", ")
        );
        timer.lap("outputs");
        if let (Some(v), Some(r)) = (validation.as_mut(), scene.build.reference.as_ref()) {
            let original = paleomech_engine::optimize::run_study(&r.model, spec).map_err(|e| {
                CliError::user(format!("the study on the reference {}: {e}", r.label))
            })?;
            v.max_load = paleomech_engine::build::compare_max_load(&results, &original);
            for m in &v.max_load {
                println!(
                    "λ* {}: rebuilt {:.4} BW, original {:.4} BW",
                    m.variant, m.rebuilt_bw, m.original_bw
                );
            }
        }
        study = Some((spec, results, replays));
    }
    if !scene.build.is_empty() {
        timer.lap("reference study");
        let report = scene.build.report(validation.as_ref());
        let bytes =
            serde_json::to_vec_pretty(&report).map_err(|e| CliError::Internal(e.to_string()))?;
        write("build_report.json", &bytes)?;
        print!("{}", paleomech_engine::build::summary(&report));
        println!("wrote {}/build_report.json", out.display());
        timer.lap("build report");
    }
    if recording
        && let Some(path) = record::finish(
            &mut sim,
            &scene.model,
            study.as_ref().map(|(_, _, p)| p.as_slice()),
        )?
    {
        println!(
            "wrote {} (open it with `rerun {}`; see README)",
            path.display(),
            path.display()
        );
        timer.lap("recording");
    }
    timer.total();
    Ok(())
}

/// Writes one output file (name in the output folder, bytes).
type WriteFile<'a> = &'a dyn Fn(&str, &[u8]) -> Result<(), CliError>;

/// Writes the study's figures (`max_load.svg`, `postures.svg` and, when the scene has
/// `data/paper_values.csv`, `validation.svg`); returns the names written.
fn write_figures(
    scene: &Scene,
    spec: &StudySpec,
    results: &StudyResults,
    figure_variant: Option<&str>,
    write: WriteFile<'_>,
) -> Result<Vec<&'static str>, CliError> {
    let paper_path = scene.dir.join("data/paper_values.csv");
    let paper = match std::fs::read_to_string(&paper_path) {
        Ok(text) => figures::paper_values::parse(&text)
            .map_err(|e| CliError::user(format!("{}: {e}", paper_path.display())))?,
        Err(_) => Vec::new(),
    };
    let mut names = Vec::new();
    let title = format!(
        "{}: maximal vertical GRF per posture and strength variant",
        scene.name
    );
    write(
        "max_load.svg",
        figures::max_load::max_load_svg(results, &paper, &title).as_bytes(),
    )?;
    names.push("max_load.svg");
    let chosen = match figure_variant {
        Some(v) => Some((v.to_string(), "chosen with --figure-variant".to_string())),
        None => figures::postures::default_figure_variant(results),
    };
    if let Some((variant, why)) = chosen {
        let title = format!("{}: the solved postures at λ*", scene.name);
        match figures::postures::posture_panels(&scene.model, spec, results, &variant) {
            Ok(panels) => {
                let svg = figures::postures::postures_svg(&panels, &variant, &why, &title);
                write("postures.svg", svg.as_bytes())?;
                names.push("postures.svg");
            }
            Err(e) => eprintln!("warning: postures.svg not drawn: {e}"),
        }
    }
    if !paper.is_empty() {
        let title = format!(
            "{}: λ* and extensor activations beside Bishop et al. (2021)",
            scene.name
        );
        write(
            "validation.svg",
            figures::validation::validation_svg(results, &paper, &title).as_bytes(),
        )?;
        names.push("validation.svg");
    }
    Ok(names)
}

/// The output folder name of a scene: its folder name.
fn slug(scene: &Scene) -> String {
    scene
        .dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| scene.name.clone())
}

/// CSV of every body's origin and rotation matrix in ground at the default pose.
fn pose_table(scene: &Scene, sim: &Sim) -> String {
    let mut s = String::from("body,x_m,y_m,z_m,r11,r12,r13,r21,r22,r23,r31,r32,r33\n");
    for b in &scene.model.bodies {
        if let Some(p) = sim.body_pose(&b.name) {
            let m = p.matrix3;
            s.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                b.name,
                p.translation.x,
                p.translation.y,
                p.translation.z,
                m.x_axis.x,
                m.y_axis.x,
                m.z_axis.x,
                m.x_axis.y,
                m.y_axis.y,
                m.z_axis.y,
                m.x_axis.z,
                m.y_axis.z,
                m.z_axis.z
            ));
        }
    }
    s
}
