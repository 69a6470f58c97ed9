//! Scene scripts: a sandboxed Rhai builder API that declares a model, and the diagnostics that
//! point back at the script line of every problem.

pub(crate) mod api;
pub(crate) mod build_api;
pub(crate) mod diagnostics;
pub(crate) mod mass_api;
pub(crate) mod options;
pub(crate) mod param_api;
mod resume;
pub(crate) mod rom_api;
pub(crate) mod script;
pub(crate) mod segment_mass_api;
pub(crate) mod study_api;

pub use api::*;
pub use build_api::*;
pub use mass_api::*;
pub use options::*;
pub use param_api::*;
pub use rom_api::*;
pub use script::*;
pub use segment_mass_api::*;
pub use study_api::*;

pub use diagnostics::{SceneError, SceneProblem};
pub use script::{
    Scene, load_scene, load_scene_source, load_scene_with, load_scene_with_params,
    with_scene_source_with_params,
};
pub use study_api::SceneIo;
