//! Throughput of `paleomech sweep` samples on the *Coelophysis* study, one combination
//! (upright / variant 2) per sample, as the sweep evaluates them: the scene script (read once)
//! re-evaluated with the sample's parameters on this thread's cached engine
//! (`with_scene_source_with_params`: resumed at the first statement that declares a varied
//! parameter, the state before it kept from the first sample), then
//! * `fmax_only`: a sample that changes only `hip_abductor_strength_scale` (strengths), solved
//!   on the nominal postures the schedule prepared once (no paths or moment arms recomputed);
//! * `geometry`: a sample that changes `metatarsus_to_femur` (segment lengths), so the posture,
//!   paths and moment arms are recomputed through the schedule.
//!
//! `cargo bench --bench sweep`; samples per minute on N cores ≈ N × 60 s / (time per sample).

use std::collections::BTreeMap;
use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use paleomech::engine::scene::{
    load_scene, load_scene_source_with_params, with_scene_source_with_params,
};
use paleomech::engine::sweep::SampleEvaluator;

fn sweep(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/coelophysis");
    let file = dir.join("scene.rhai");
    let text = std::fs::read_to_string(&file).expect("coelophysis script");
    let nominal = load_scene(&dir).expect("coelophysis scene");
    let spec = nominal.study.clone().expect("study");
    let combinations = vec!["upright/2".to_string()];
    let evaluator = SampleEvaluator::new(&nominal.model, &spec, &combinations);
    assert!(evaluator.has_prepared_postures());
    let mut g = c.benchmark_group("sweep");
    g.sample_size(20);
    for (name, param, value) in [
        (
            "coelophysis_sample_fmax_only",
            "hip_abductor_strength_scale",
            1.7,
        ),
        ("coelophysis_sample_geometry", "metatarsus_to_femur", 0.74),
    ] {
        let overrides = BTreeMap::from([(param.to_string(), value)]);
        g.bench_function(name, |b| {
            b.iter(|| {
                with_scene_source_with_params(
                    &file,
                    &dir,
                    &text,
                    None,
                    black_box(&overrides),
                    |s| {
                        evaluator
                            .evaluate(&s.model, s.study.as_ref().unwrap())
                            .unwrap()
                    },
                )
                .unwrap()
            })
        });
    }
    let overrides = BTreeMap::from([("hip_abductor_strength_scale".to_string(), 1.7)]);
    g.bench_function("coelophysis_scene_script_only", |b| {
        b.iter(|| {
            load_scene_source_with_params(&file, &dir, &text, None, black_box(&overrides)).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
