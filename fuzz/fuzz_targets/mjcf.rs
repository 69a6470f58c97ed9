//! Fuzz target: MJCF import (XML, defaults, the body tree, joints, geom masses, tendons with side
//! sites, actuators, equalities). An imported model validates and holds no NaN or infinity; a
//! refused file gets an error at a line and column of the file (includes and meshes are not
//! resolved: there is no folder).
#![no_main]

use libfuzzer_sys::fuzz_target;
use paleomech_engine::model::validate;
use paleomech_mujoco::{MjcfImportError, import_mjcf_str};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match import_mjcf_str(text, "fuzz.xml", None) {
        Ok(imported) => {
            let issues = validate(&imported.model);
            assert!(
                issues.is_empty(),
                "imported model does not validate: {issues:?}"
            );
            // ±inf control bounds are the engine's unbounded motor (MuJoCo's ctrllimited="false",
            // OpenSim's default); every other number must be finite.
            let mut model = imported.model.clone();
            for a in &mut model.actuators {
                if a.min_control == f64::NEG_INFINITY && a.max_control == f64::INFINITY {
                    (a.min_control, a.max_control) = (0.0, 0.0);
                }
            }
            assert!(
                !paleomech_fuzz::has_non_finite(&model),
                "imported model holds a non-finite number"
            );
        }
        Err(e @ MjcfImportError::At { line, column, .. }) => {
            let lines = paleomech_fuzz::line_count(data) as u32;
            assert!(
                (1..=lines.max(1)).contains(&line) && column >= 1,
                "line {line} of {lines}: {e}"
            );
        }
        Err(MjcfImportError::Invalid { message, .. }) => {
            panic!("the importer built a model that does not validate: {message}")
        }
        Err(e @ MjcfImportError::Read { .. }) => panic!("importing text gave an I/O error: {e}"),
    }
});
