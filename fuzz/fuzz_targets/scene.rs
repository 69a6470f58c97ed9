//! Fuzz target: scene scripts (Rhai, with the scene sandbox's limits on). A scene that loads
//! holds a model that validates and no NaN or infinity in its model or study; a refused one has
//! at least one problem with a message, placed (when placed) on a line of the script.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use paleomech_engine::model::validate;
use paleomech_engine::scene::load_scene_source;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Assets resolve in a folder that does not exist, so no file is read.
    let dir = Path::new("/nonexistent-paleomech-fuzz");
    match load_scene_source(&dir.join("scene.rhai"), dir, text) {
        Ok(scene) => {
            assert!(validate(&scene.model).is_empty());
            assert!(
                !paleomech_fuzz::has_non_finite(&scene.model),
                "non-finite model"
            );
            assert!(
                !paleomech_fuzz::has_non_finite(&scene.study),
                "non-finite study"
            );
        }
        Err(e) => {
            assert!(!e.problems().is_empty());
            let lines = paleomech_fuzz::line_count(data);
            for p in e.problems() {
                assert!(!p.message.is_empty());
                if let Some(at) = p.at {
                    assert!(
                        at.line <= lines + 1,
                        "problem at line {} of {lines}",
                        at.line
                    );
                }
            }
        }
    }
});
