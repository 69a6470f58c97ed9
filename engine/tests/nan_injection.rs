//! NaN audit: NaN and infinities injected into the numbers of a scene never reach a result.
//!
//! The README's minimal study (`scenes/examples/minimal_study`) has its numeric literals (body
//! masses, centres of mass, inertias, frames, ranges, muscle points and parameters, the contact
//! point, posture angles, study inputs) replaced, one or two at a time, by `parse_float("NaN")`,
//! `parse_float("inf")` or `parse_float("-inf")`. A scene that loads must hold no non-finite
//! number in its model or study (the verb or the validation refuses it otherwise, with a message
//! and a line), and a study that runs must give no non-finite number in any result.

use std::path::Path;

use paleomech_engine::finite::has_non_finite;
use paleomech_engine::optimize::run_study;
use paleomech_engine::scene::load_scene_source;
use proptest::prelude::*;

const SCENE: &str = include_str!("../../scenes/examples/minimal_study/scene.rhai");

/// Byte ranges of the numeric literals of `text` outside comments and strings.
fn literals(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut in_string) = (0, false);
    while i < b.len() {
        match b[i] {
            b'"' => in_string = !in_string,
            b'/' if !in_string && b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            c if !in_string
                && c.is_ascii_digit()
                && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_') =>
            {
                let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e') {
                    i += 1;
                }
                out.push((start, i));
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

const INJECTIONS: [&str; 3] = [
    "parse_float(\"NaN\")",
    "parse_float(\"inf\")",
    "parse_float(\"-inf\")",
];

/// The scene with the literals at `picks` (indices into [`literals`], each with an injection)
/// replaced.
fn injected(picks: &[(usize, usize)]) -> String {
    let spans = literals(SCENE);
    let mut chosen: Vec<((usize, usize), &str)> = picks
        .iter()
        .map(|&(k, j)| (spans[k % spans.len()], INJECTIONS[j % 3]))
        .collect();
    chosen.sort_by_key(|c| std::cmp::Reverse(c.0.0));
    chosen.dedup_by_key(|c| c.0);
    let mut text = SCENE.to_string();
    for ((a, b), inj) in chosen {
        text.replace_range(a..b, inj);
    }
    text
}

/// Loads the scene text; when it loads, checks it and runs its study.
fn check(text: &str) -> Result<(), TestCaseError> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/examples/minimal_study");
    match load_scene_source(&dir.join("scene.rhai"), &dir, text) {
        Err(e) => {
            prop_assert!(!e.problems().is_empty());
            for p in e.problems() {
                prop_assert!(!p.message.is_empty());
            }
        }
        Ok(scene) => {
            prop_assert!(
                !has_non_finite(&scene.model),
                "a non-finite number was accepted into the model"
            );
            prop_assert!(
                !has_non_finite(&scene.study),
                "a non-finite number was accepted into the study"
            );
            if let Some(spec) = &scene.study
                && let Ok(results) = run_study(&scene.model, spec)
            {
                prop_assert!(!has_non_finite(&results), "a study result is not finite");
            }
        }
    }
    Ok(())
}

#[test]
fn the_scene_has_many_literals_and_loads_unchanged() {
    assert!(literals(SCENE).len() > 60, "{}", literals(SCENE).len());
    check(SCENE).unwrap();
    let scene = load_scene_source(Path::new("s.rhai"), Path::new("."), SCENE).unwrap();
    assert!(scene.study.is_some());
}

#[test]
fn every_single_injection_is_refused_or_harmless() {
    for k in 0..literals(SCENE).len() {
        for (j, injection) in INJECTIONS.iter().enumerate() {
            let text = injected(&[(k, j)]);
            if let Err(e) = check(&text) {
                panic!("literal {k} ← {injection}: {e}\n{text}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn pairs_of_injections_never_give_a_non_finite_result(a in 0usize..1000, b in 0usize..1000, ja in 0usize..3, jb in 0usize..3) {
        check(&injected(&[(a, ja), (b, jb)]))?;
    }
}
