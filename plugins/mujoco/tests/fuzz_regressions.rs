//! Inputs the `mjcf` fuzz target (docs/reliability.md) found to break the importer's invariant
//! (an imported model validates and holds no non-finite number; a refused one gets an error at a
//! line and column of the file), kept as regression tests: every file of `tests/data/fuzz/` is
//! imported, and the named cases must give the error their fix introduced.

use std::path::Path;

use paleomech_mujoco::{MjcfImportError, import_mjcf_str};

fn fuzz_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz")
}

#[test]
fn every_stored_input_imports_a_valid_model_or_fails_at_a_line() {
    let mut n = 0;
    for e in std::fs::read_dir(fuzz_dir()).unwrap() {
        let path = e.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines = 1 + text.matches('\n').count() as u32;
        match import_mjcf_str(&text, "fuzz.xml", None) {
            Ok(r) => {
                let issues = paleomech_engine::model::validate(&r.model);
                assert!(issues.is_empty(), "{}: {issues:?}", path.display());
                // ±inf control bounds are an unbounded motor; nothing else may be non-finite.
                let mut m = r.model.clone();
                for a in &mut m.actuators {
                    if a.min_control.is_infinite() && a.max_control.is_infinite() {
                        (a.min_control, a.max_control) = (0.0, 0.0);
                    }
                }
                assert!(!paleomech_engine::finite::has_non_finite(&m));
            }
            Err(MjcfImportError::At { line, column, .. }) => {
                assert!(
                    (1..=lines).contains(&line) && column >= 1,
                    "{}: line {line}",
                    path.display()
                );
            }
            Err(e) => panic!("{}: {e}", path.display()),
        }
        n += 1;
    }
    assert!(n >= 1);
}

/// Two muscle actuators named alike on different tendons (the fuzzer renamed one): the muscle
/// takes its actuator's name, so the second is refused where it is declared.
#[test]
fn an_actuator_named_like_another_muscle_is_refused() {
    let text = std::fs::read_to_string(fuzz_dir().join("duplicate_muscle_name.xml")).unwrap();
    let e = import_mjcf_str(&text, "fuzz.xml", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("muscle actuator 'm2' names its muscle, and another muscle"),
        "{e}"
    );
}

/// A motor with `ctrllimited="true"` and no `ctrlrange` (the fuzzer misspelt the attribute): a
/// positioned error, not an unbounded motor.
#[test]
fn a_limited_motor_needs_its_range() {
    let text =
        std::fs::read_to_string(fuzz_dir().join("ctrllimited_without_ctrlrange.xml")).unwrap();
    let e = import_mjcf_str(&text, "fuzz.xml", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("motor 'kneemotor' is ctrllimited but has no ctrlrange"),
        "{e}"
    );
}

/// Truncated MJCF (issue 21): every prefix of the CLI test's arm model, and every 211th prefix of
/// MyoLeg, is refused at a line and column inside the prefix (XML cannot end before `</mujoco>`).
#[test]
fn truncated_files_are_refused_where_they_end() {
    let myoleg = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/mujoco/myolegs.xml"),
    )
    .unwrap();
    let arm = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds/mjcf/arm.xml"),
    )
    .unwrap();
    for (text, step) in [(&arm, 1), (&myoleg, 211)] {
        let end = text.trim_end().len();
        for cut in (1..end).step_by(step).filter(|c| text.is_char_boundary(*c)) {
            let prefix = &text[..cut];
            let lines = 1 + prefix.matches('\n').count() as u32;
            match import_mjcf_str(prefix, "cut.xml", None) {
                Err(MjcfImportError::At { line, .. }) => {
                    assert!(
                        (1..=lines).contains(&line),
                        "cut at {cut}: line {line} of {lines}"
                    )
                }
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
    }
}
