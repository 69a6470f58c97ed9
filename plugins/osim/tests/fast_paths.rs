//! The fast path evaluation (issue 22) against the evaluation before it, to the last bit.
//!
//! The "before" digests are [`BitsDigest`]s of `PathModel::evaluate` at 50 uniform poses (seed
//! 20160035) *before* the pose partials became sparse, the moment arms were restricted to each
//! muscle's coordinates, the assembly buffers were reused, the multi-wrap passes reused
//! identical wraps and the cylinder's tangency test skipped its acos (`paths_at_poses MODEL
//! --poses 50 --digest` at commit 7baadd8: 0xa44f_9d08_b1e6_6ef5 for Rajagopal 2016,
//! 0xb776_c967_1555_5999 arm26, 0xb8b3_f8de_fbf5_e1a9 gait2392, 0xdcf7_5ae8_6737_a3c8 the
//! ostrich).
//!
//! On 2026-12-18 a muscle's coordinates became those that change the relative placement of its
//! bodies (`KinematicTree::relative_dependence`): the moment arms about the coordinates above
//! the bodies' common ancestor (a leg muscle's six pelvis coordinates) are exactly zero now;
//! they were round-off, at most 1.4e-15 m at these poses. So the test pins two digests per
//! model:
//! * `OWN_BEFORE`: every length and every moment arm about the muscle's own coordinates. It was
//!   computed with the evaluation just before that change, whose full digest was the "before"
//!   digest above, and it is computed here again with the current one: those values are
//!   bit-identical.
//! * `FULL_NOW`: every length and moment arm of the current evaluation. Every API must give
//!   these bits: the display evaluation, the lean one and the batch on one and on two threads.

use std::path::{Path, PathBuf};

use paleomech_engine::model::Model;
use paleomech_engine::paths::{BitsDigest, PathScratch, PathValues, uniform_poses};
use paleomech_engine::paths::{PathModel, WrapHistory};

const SEED: u64 = 20160035;
const POSES: usize = 50;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn model(rel: &str) -> Model {
    paleomech_osim::import_osim(&repo().join(rel))
        .unwrap_or_else(|e| panic!("{rel}: {e}"))
        .model
}

/// Digest of `PathModel::evaluate` over `qs` with one history, poses in order.
fn digest_full(pm: &PathModel, qs: &[Vec<f64>]) -> u64 {
    let mut d = BitsDigest::default();
    let mut history = WrapHistory::new(pm);
    for q in qs {
        for r in pm.evaluate(q, &mut history) {
            d.add(r.length);
            r.moment_arms.iter().for_each(|a| d.add(*a));
        }
    }
    d.0
}

/// Digest of `PathModel::evaluate_values` over `qs` with one history and one scratch.
fn digest_values(pm: &PathModel, qs: &[Vec<f64>]) -> u64 {
    let mut d = BitsDigest::default();
    let mut history = WrapHistory::new(pm);
    let mut scratch = PathScratch::new();
    let mut out = PathValues::default();
    for q in qs {
        pm.evaluate_values(q, &mut history, &mut scratch, &mut out);
        d.add_values(&out);
    }
    d.0
}

/// Digest of `PathModel::evaluate_many` on a pool of `threads`.
fn digest_many(pm: &PathModel, qs: &[Vec<f64>], threads: usize) -> u64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut d = BitsDigest::default();
    for v in pool.install(|| pm.evaluate_many(qs)) {
        d.add_values(&v);
    }
    d.0
}

/// Digest of `PathModel::evaluate` over `qs` (one history): every length and every moment arm
/// about the muscle's own coordinates (`muscle_coordinates`), and the largest |moment arm|
/// about the others (m).
fn digest_own(pm: &PathModel, qs: &[Vec<f64>]) -> (u64, f64) {
    let mut d = BitsDigest::default();
    let mut other = 0.0_f64;
    let mut history = WrapHistory::new(pm);
    for q in qs {
        for (i, r) in pm.evaluate(q, &mut history).into_iter().enumerate() {
            d.add(r.length);
            let own = pm.muscle_coordinates(i);
            for (k, a) in r.moment_arms.iter().enumerate() {
                if own.contains(&k) {
                    d.add(*a);
                } else {
                    other = other.max(a.abs());
                }
            }
        }
    }
    (d.0, other)
}

#[test]
fn every_api_gives_the_bits_of_the_evaluation_before_issue_22() {
    // (model, OWN_BEFORE, FULL_NOW)
    let cases = [
        (
            "tests/data/opensim/Rajagopal2016.osim",
            0x5f89_d0e6_0c81_5b74,
            0xadd7_80d5_1e9b_efb4,
        ),
        (
            "tests/data/opensim/arm26.osim",
            0x8d43_91a2_0c1c_c8cb,
            0x2288_9a71_607b_db4b,
        ),
        (
            "tests/data/opensim/gait2392_millard2012muscle.osim",
            0x065d_3347_e216_6f0f,
            0x9d6c_46dd_7866_906f,
        ),
        (
            "scenes/ostrich/model/Rankin2016_Ostrich.osim",
            0x0999_92d0_0e20_81ca,
            0x5f5f_afe3_9984_b2aa,
        ),
    ];
    for (rel, own_before, now) in cases {
        let m = model(rel);
        let pm = PathModel::new(&m).unwrap();
        let qs = uniform_poses(&m, POSES, SEED);
        assert_eq!(
            digest_own(&pm, &qs),
            (own_before, 0.0),
            "{rel}: own moment arms"
        );
        assert_eq!(digest_full(&pm, &qs), now, "{rel}: evaluate");
        assert_eq!(digest_values(&pm, &qs), now, "{rel}: evaluate_values");
        // These models have no sphere in OpenSim mode, the only wrap that reads the history,
        // so the batch (every pose from an empty history) gives the same bits.
        assert_eq!(
            digest_many(&pm, &qs, 1),
            now,
            "{rel}: evaluate_many, 1 thread"
        );
        assert_eq!(
            digest_many(&pm, &qs, 2),
            now,
            "{rel}: evaluate_many, 2 threads"
        );
    }
}

/// A muscle's moment arm about a coordinate outside `muscle_coordinates` is exactly zero, and
/// the list is what the body tree says: it holds the relative dependence of the bodies of the
/// path's points and nothing outside their pose dependence.
#[test]
fn moment_arms_outside_a_muscles_coordinates_are_zero() {
    let m = model("tests/data/opensim/gait2392_millard2012muscle.osim");
    let pm = PathModel::new(&m).unwrap();
    let n = pm.tree().coordinate_count();
    let mut history = WrapHistory::new(&pm);
    for q in uniform_poses(&m, 10, 7) {
        for (i, r) in pm.evaluate(&q, &mut history).iter().enumerate() {
            let own = pm.muscle_coordinates(i);
            assert!(
                own.len() < n,
                "{}: spans every coordinate",
                m.muscles[i].name
            );
            for (k, a) in r.moment_arms.iter().enumerate() {
                if !own.contains(&k) {
                    assert_eq!(a.to_bits(), 0, "{} about {k}", m.muscles[i].name);
                }
            }
            let bodies: Vec<usize> = r.points.iter().map(|p| p.body).collect();
            for k in pm.tree().relative_dependence(&bodies) {
                assert!(own.contains(&k), "{}: {k} missing", m.muscles[i].name);
            }
            for k in own {
                assert!(
                    bodies.iter().any(|b| pm.tree().depends_on(*b, *k)),
                    "{}: {k} is not a coordinate its bodies depend on",
                    m.muscles[i].name
                );
            }
        }
    }
}

/// The Coelophysis scene (geodesic wrapping, spheres included): the lean and batch APIs give the
/// bits of the display evaluation from an empty history.
#[test]
fn coelophysis_lean_and_batch_equal_the_display_evaluation() {
    let scene = paleomech_engine::scene::load_scene(&repo().join("scenes/coelophysis"))
        .expect("coelophysis scene");
    let pm = PathModel::new(&scene.model).unwrap();
    let qs = uniform_poses(&scene.model, 20, SEED);
    let mut expected = BitsDigest::default();
    for q in &qs {
        for r in pm.evaluate(q, &mut WrapHistory::new(&pm)) {
            expected.add(r.length);
            r.moment_arms.iter().for_each(|a| expected.add(*a));
        }
    }
    let mut lean = BitsDigest::default();
    let (mut scratch, mut out) = (PathScratch::new(), PathValues::new(&pm));
    for q in &qs {
        pm.evaluate_values(q, &mut WrapHistory::new(&pm), &mut scratch, &mut out);
        lean.add_values(&out);
    }
    assert_eq!(lean, expected);
    assert_eq!(digest_many(&pm, &qs, 2), expected.0);
}
