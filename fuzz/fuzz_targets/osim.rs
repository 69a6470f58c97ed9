//! Fuzz target: `.osim` import (XML, the 3.x upgrade, every element reader). An imported model
//! validates and holds no NaN or infinity; a refused file gets an error at a line of the file.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use paleomech_engine::model::validate;
use paleomech_osim::{OsimError, import_osim_str};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Meshes are looked up in a folder that does not exist: only the XML is exercised.
    match import_osim_str(
        text,
        Path::new("/nonexistent-paleomech-fuzz/fuzz.osim"),
        &[],
    ) {
        Ok(report) => {
            let issues = validate(&report.model);
            assert!(
                issues.is_empty(),
                "imported model does not validate: {issues:?}"
            );
            assert!(
                !paleomech_fuzz::has_non_finite(&report.model),
                "imported model holds a non-finite number"
            );
        }
        Err(OsimError::Xml { line, message, .. }) => {
            assert!(line >= 1 && !message.is_empty());
        }
        Err(e @ OsimError::Element { line, .. }) => {
            let lines = paleomech_fuzz::line_count(data) as u32;
            assert!((1..=lines).contains(&line), "line {line} of {lines}: {e}");
        }
        Err(e @ OsimError::Io { .. }) => panic!("importing text gave an I/O error: {e}"),
    }
});
