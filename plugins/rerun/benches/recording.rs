//! Cost of recording: 1,000 ticks of a synthetic 34-muscle hindlimb-sized model with and without
//! the Rerun plugin (file sink, flushed and closed inside the timing, so the SDK's background
//! encoding and writing are counted).
//!
//! The model: a 7-body chain (pelvis → femur → tibia → tarsometatarsus → three toe segments)
//! on pin joints, each with a 1,000-triangle bone mesh; 34 muscles of 5 path points plus a
//! 16-point wrap arc, placed on the bodies and moved to ground each tick by a bench system in the
//! `MusclePaths` set (the "tick without recording" includes it). Every tick varies the
//! coordinates, so every pose changes. The muscles are entities with the engine's muscle
//! components, so the plugin's one record system records bodies, COMs and muscles, as in a study.
//!
//! The fraction (recording − plain) / plain is printed at the end, from 9 interleaved pairs of
//! fresh runs (plain, recording, plain, …): the fraction of the two medians, and the range of
//! the 9 pairs' own fractions. Interleaving puts both kinds of run in the same state of the
//! machine, whose speed drifts by tens of per cent on this VM.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use paleomech_rerun::finish_recording;

mod common;
use common::{bone_mesh_file, build, pose_for_tick};

const TICKS: usize = 1000;

/// Runs 1,000 ticks (and, when recording, finishes the file); returns the elapsed time.
fn run(mesh: &std::path::Path, sink: Option<PathBuf>) -> Duration {
    let recording = sink.is_some();
    let mut sim = build(mesh, sink);
    let start = Instant::now();
    for t in 0..TICKS {
        pose_for_tick(&mut sim, t);
        sim.tick();
    }
    if recording {
        let summary = finish_recording(&mut sim).expect("recording finishes");
        assert!(summary.problems.is_empty(), "{:?}", summary.problems);
    }
    black_box(&sim);
    start.elapsed()
}

fn bench(c: &mut Criterion) {
    let mesh = bone_mesh_file();
    let file = std::env::temp_dir().join("paleomech-rerun-bench/recording.rrd");
    let mut group = c.benchmark_group("record_34_muscles_1000_ticks");
    group.sample_size(10);
    group.bench_function("no_recording", |b| {
        b.iter_custom(|n| (0..n).map(|_| run(&mesh, None)).sum())
    });
    group.bench_function("recording_to_file", |b| {
        b.iter_custom(|n| (0..n).map(|_| run(&mesh, Some(file.clone()))).sum())
    });
    group.finish();
    // The reported fraction, from interleaved pairs of fresh runs.
    const PAIRS: usize = 9;
    let (mut plain, mut rec): (Vec<Duration>, Vec<Duration>) = (0..PAIRS)
        .map(|_| (run(&mesh, None), run(&mesh, Some(file.clone()))))
        .unzip();
    let mut pair_fractions: Vec<f64> = plain
        .iter()
        .zip(&rec)
        .map(|(p, r)| (r.as_secs_f64() - p.as_secs_f64()) / p.as_secs_f64())
        .collect();
    pair_fractions.sort_by(f64::total_cmp);
    plain.sort();
    rec.sort();
    let (plain, rec) = (plain[PAIRS / 2], rec[PAIRS / 2]);
    let size = std::fs::metadata(&file).map(|m| m.len()).unwrap_or(0);
    println!(
        "1000 ticks, 34 muscles: no recording {:.1} ms ({:.1} µs/tick); recording {:.1} ms \
         ({:.1} µs/tick); recording costs {:.2}× the tick time (medians of {PAIRS} interleaved \
         pairs; the pairs' own fractions {:.2}–{:.2}×, median {:.2}×); file {:.1} MB",
        plain.as_secs_f64() * 1e3,
        plain.as_secs_f64() * 1e6 / TICKS as f64,
        rec.as_secs_f64() * 1e3,
        rec.as_secs_f64() * 1e6 / TICKS as f64,
        (rec.as_secs_f64() - plain.as_secs_f64()) / plain.as_secs_f64(),
        pair_fractions[0],
        pair_fractions[PAIRS - 1],
        pair_fractions[PAIRS / 2],
        size as f64 / 1e6
    );
    let _ = std::fs::remove_dir_all(file.parent().expect("has a parent"));
}

criterion_group!(benches, bench);
criterion_main!(benches);
