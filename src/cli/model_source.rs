//! One loader for every command that takes a model: a scene folder (with `scene.rhai`), a `.rhai`
//! scene script, an OpenSim `.osim` model or an MJCF (MuJoCo) `.xml` model. A thin dispatcher:
//! scenes go through the scene loader, `.osim` files through the OpenSim importer, `.xml` files
//! through the MJCF importer; all end as a [`Scene`] so that commands treat them alike. An
//! imported model has no study (`scene.study` is `None`).

use std::path::{Path, PathBuf};

use paleomech_engine::scene::Scene;

use super::{CliError, load_scene};

/// Where a loaded model came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelSource {
    /// A scene folder or `.rhai` script.
    Scene,
    /// An OpenSim `.osim` model (imported with OpenSim wrap mode).
    Osim,
    /// An MJCF `.xml` model (imported with MuJoCo wrap mode).
    Mjcf,
}

/// A model ready for a command: the scene (for an `.osim`, one without a study, whose `dir` is
/// the model's folder and `name` the model's name) and its origin.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// The loaded scene (for an `.osim`, the imported model wrapped in a scene without a study).
    pub scene: Scene,
    /// Whether it came from a scene script or an `.osim` file.
    pub source: ModelSource,
}

impl LoadedModel {
    /// The study of a scene, or a user error saying that `command` needs one (an `.osim` never
    /// has one).
    pub fn require_study(
        &self,
        command: &str,
    ) -> Result<&paleomech_engine::optimize::StudySpec, CliError> {
        self.scene.study.as_ref().ok_or_else(|| {
            CliError::user(match self.source {
                ModelSource::Osim => format!(
                    "{}: an OpenSim .osim model has no study, and `{command}` needs one; \
                     write a scene that imports it (`import_osim(\"…\")`) and declares a study",
                    self.scene.file.display()
                ),
                ModelSource::Mjcf => format!(
                    "{}: an MJCF model has no study, and `{command}` needs one; write a scene \
                     that imports it (`import_mjcf(\"…\")`) and declares a study",
                    self.scene.file.display()
                ),
                ModelSource::Scene => format!(
                    "scene {} ({}) declares no study, and `{command}` needs one",
                    self.scene.name,
                    self.scene.file.display()
                ),
            })
        })
    }
}

/// The default output folder of `command`: `out/<scene folder>/<command>`, or
/// `out/<file stem>/<command>` for an `.osim` model.
pub fn default_out(scene: &Scene, command: &str) -> PathBuf {
    let named = if is_osim(&scene.file) || is_mjcf(&scene.file) {
        scene.file.file_stem()
    } else {
        scene.dir.file_name()
    };
    let folder = named
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| scene.name.clone());
    Path::new("out").join(folder).join(command)
}

/// True when `path` names an OpenSim model (extension `.osim`, any case).
pub fn is_osim(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("osim"))
}

/// True when `path` names an MJCF model (extension `.xml`, any case).
pub fn is_mjcf(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
}

/// Loads a scene folder, a `.rhai` file, an `.osim` model or an MJCF `.xml` model. Import errors name the file, line and
/// element; elements the importer could not understand are printed as warnings on stderr
/// (`paleomech inspect FILE.osim` lists everything that was not imported).
pub fn load_model_source(path: &Path) -> Result<LoadedModel, CliError> {
    let source = if is_osim(path) {
        ModelSource::Osim
    } else if is_mjcf(path) {
        ModelSource::Mjcf
    } else {
        return Ok(LoadedModel {
            scene: load_scene(path)?,
            source: ModelSource::Scene,
        });
    };
    if !path.is_file() {
        return Err(CliError::user(format!(
            "{} does not exist; give a scene folder, a .rhai file, an OpenSim .osim model or an \
             MJCF .xml model",
            path.display()
        )));
    }
    let model = if source == ModelSource::Osim {
        let report =
            paleomech_osim::import_osim(path).map_err(|e| CliError::user(e.to_string()))?;
        for w in report
            .warnings
            .iter()
            .filter(|w| w.kind == paleomech_osim::WarningKind::Unsupported)
        {
            eprintln!("warning: {w}");
        }
        report.model
    } else {
        let imported =
            paleomech_mujoco::import_mjcf(path).map_err(|e| CliError::user(e.to_string()))?;
        for w in &imported.warnings {
            eprintln!("warning: {w}");
        }
        imported.model
    };
    let name = if model.name.is_empty() {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "model".into())
    } else {
        model.name.clone()
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map(Path::to_path_buf)
        .unwrap_or_else(|| ".".into());
    Ok(LoadedModel {
        scene: Scene {
            name,
            dir,
            file: path.to_path_buf(),
            model,
            study: None,
            build: Default::default(),
            params: Vec::new(),
        },
        source,
    })
}
