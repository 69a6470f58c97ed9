//! Studies from Python: `paleomech.run_study(scene)` (the content of `paleomech run`'s
//! results.json), `Model.max_load(...)` (the maximal-load LP of chosen combinations) and
//! `paleomech.sweep(...)` (the `paleomech sweep` command, writing its files into a folder).

use std::path::PathBuf;

use paleomech::cli::sweep::{SweepArgs, SweepRunArgs, sweep_command};
use paleomech_engine::model::Model as EngineModel;
use paleomech_engine::optimize::{StudyResults, StudySpec};
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::model::load_scene;
use crate::{InputError, StudyError};

/// `results` as Python objects: the JSON that results.json holds, through `json.loads`.
pub(crate) fn results_to_python<'py>(
    py: Python<'py>,
    results: &StudyResults,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(results)
        .map_err(|e| StudyError::new_err(format!("cannot serialise the study results: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Solves the combinations of `spec` whose posture is `posture` (all when `None`) and whose
/// strength variant is `variant` (all when `None`), with the GIL released.
pub(crate) fn solve_combinations(
    py: Python<'_>,
    model: &EngineModel,
    spec: &StudySpec,
    posture: Option<String>,
    variant: Option<String>,
) -> PyResult<StudyResults> {
    let postures: Vec<&str> = spec.postures.iter().map(|p| p.name.as_str()).collect();
    let variants: Vec<&str> = spec.variants.iter().map(|v| v.name.as_str()).collect();
    for (what, given, known) in [
        ("posture", &posture, &postures),
        ("variant", &variant, &variants),
    ] {
        if let Some(g) = given
            && !known.contains(&g.as_str())
        {
            return Err(InputError::new_err(format!(
                "no {what} '{g}'; the study has {}",
                known.join(", ")
            )));
        }
    }
    let combinations: Vec<String> = postures
        .iter()
        .filter(|p| posture.as_deref().is_none_or(|g| g == **p))
        .flat_map(|p| {
            variants
                .iter()
                .filter(|v| variant.as_deref().is_none_or(|g| g == **v))
                .map(move |v| format!("{p}/{v}"))
        })
        .collect();
    let restricted = paleomech_engine::sweep::sample_spec(spec, &combinations);
    py.detach(|| paleomech_engine::ecs::run_study(model, &restricted))
        .map_err(|e| StudyError::new_err(e.to_string()))
}

/// Runs the maximal-load study of the scene at `scene` (a folder with scene.rhai or a .rhai
/// file) as `paleomech run` does, with every combination's forward-dynamics replay, and returns
/// the content of its results.json as dicts and lists (no files are written, nothing is
/// recorded). Raises SceneError for a scene that does not load and StudyError for one without a
/// study.
#[pyfunction]
pub fn run_study<'py>(py: Python<'py>, scene: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let loaded = load_scene(&scene)?;
    let spec = loaded.study.ok_or_else(|| {
        StudyError::new_err(format!(
            "scene {} ({}) declares no study (max_load_study)",
            loaded.name,
            loaded.file.display()
        ))
    })?;
    let model = loaded.model;
    let results = py.detach(|| {
        let mut results = paleomech_engine::ecs::run_study(&model, &spec)?;
        paleomech_rapier::replay_study(&model, &spec, &mut results);
        Ok::<_, paleomech_engine::optimize::StudyError>(results)
    });
    let results = results.map_err(|e| StudyError::new_err(e.to_string()))?;
    results_to_python(py, &results)
}

/// Runs `paleomech sweep SCENE --samples N --design D --seed S --out OUT …` in this process
/// (the same code, so the same bits) and returns the output folder, which holds samples.csv,
/// summary.json, sweep.json and the SVG plots. `paleomech.sweep` wraps this and reads them.
#[pyfunction]
#[pyo3(signature = (scene, out, *, samples = 100, design = "lhs", seed = 1,
    params = Vec::new(), combinations = Vec::new(), grid = Vec::new(), bootstrap = 200))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    scene: PathBuf,
    out: PathBuf,
    samples: usize,
    design: &str,
    seed: u64,
    params: Vec<String>,
    combinations: Vec<String>,
    grid: Vec<String>,
    bootstrap: usize,
) -> PyResult<PathBuf> {
    let args = SweepArgs {
        action: None,
        run: SweepRunArgs {
            scene: Some(scene),
            samples,
            design: design.to_string(),
            seed,
            out: Some(out.clone()),
            shard: None,
            params,
            combinations,
            grid,
            bootstrap,
        },
    };
    py.detach(|| sweep_command(&args))
        .map_err(|e| StudyError::new_err(format!("sweep: {}", cli_message(&e))))?;
    Ok(out)
}

/// The message of a CLI error, as the CLI prints it (without the colours).
fn cli_message(e: &paleomech::cli::CliError) -> String {
    match e {
        paleomech::cli::CliError::User(report) => format!("{report}"),
        paleomech::cli::CliError::Internal(s) => s.clone(),
    }
}
