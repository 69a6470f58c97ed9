//! The file formats a scene may import, for the CLI, the Python package and the tests: OpenSim
//! `.osim` models and `.mot`/`.sto` motions (the OpenSim plugin) and MJCF models (the MuJoCo
//! plugin). Import warnings are printed on stderr.

use std::collections::BTreeMap;
use std::path::Path;

use paleomech_engine::model::Model;
use paleomech_engine::scene::SceneIo;
use paleomech_osim::OsimSceneIo;

/// [`SceneIo`] for every format the program reads: `import_osim`, `import_mjcf`, `motion_pose`.
pub struct FileIo;

impl SceneIo for FileIo {
    fn import_model(&self, path: &Path) -> Result<Model, String> {
        OsimSceneIo.import_model(path)
    }

    fn import_mjcf(&self, path: &Path) -> Result<Model, String> {
        let imported = paleomech_mujoco::import_mjcf(path).map_err(|e| e.to_string())?;
        for w in &imported.warnings {
            eprintln!("warning: {w}");
        }
        Ok(imported.model)
    }

    fn motion_frame(
        &self,
        path: &Path,
        model: &Model,
        time: f64,
    ) -> Result<BTreeMap<String, f64>, String> {
        OsimSceneIo.motion_frame(path, model, time)
    }
}
