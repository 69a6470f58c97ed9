//! Inputs the `osim` fuzz target (docs/reliability.md) found to break the importer's invariant
//! (an imported model validates, a refused one gets an error at a line of the file), kept as
//! regression tests: every file of `tests/data/fuzz/` is imported, and the named cases must give
//! the error their fix introduced.

use std::path::Path;

use paleomech_osim::{OsimError, import_osim_str};

fn fuzz_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz")
}

fn import(text: &str) -> Result<paleomech_osim::ImportReport, OsimError> {
    import_osim_str(
        text,
        Path::new("/nonexistent-paleomech-fuzz/fuzz.osim"),
        &[],
    )
}

#[test]
fn every_stored_input_imports_a_valid_model_or_fails_at_a_line() {
    let mut n = 0;
    for e in std::fs::read_dir(fuzz_dir()).unwrap() {
        let path = e.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines = 1 + text.matches('\n').count() as u32;
        match import(&text) {
            Ok(r) => {
                let issues = paleomech_engine::model::validate(&r.model);
                assert!(issues.is_empty(), "{}: {issues:?}", path.display());
            }
            Err(OsimError::Xml { line, .. }) | Err(OsimError::Element { line, .. }) => {
                assert!(
                    (1..=lines).contains(&line),
                    "{}: line {line}",
                    path.display()
                );
            }
            Err(e) => panic!("{}: {e}", path.display()),
        }
        n += 1;
    }
    assert!(n > 0);
}

/// A `WeldJoint` whose parent and child frames are the same frame joins a body to itself; the
/// importer used to return that model, which cannot be analysed.
#[test]
fn a_joint_from_a_body_to_itself_is_refused_at_its_line() {
    let text = std::fs::read_to_string(fuzz_dir().join("weld_joint_to_itself.osim")).unwrap();
    match import(&text) {
        Err(e @ OsimError::Element { line: 167, .. }) => {
            let m = e.to_string();
            assert!(m.contains("not valid") && m.contains("'weld'"), "{m}");
        }
        other => panic!("{other:?}"),
    }
}
