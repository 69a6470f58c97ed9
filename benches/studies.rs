//! Wall time of the studies a user runs: the whole default *Coelophysis* study (3 postures × 5
//! strength variants: postures balanced with the foot on the midline, paths and moment arms, the
//! excursions for variant 3 on the model, LP + QP + bisection cross-check per combination, speeds) and one maximal-load solve of the Rankin 2016 ostrich (34 muscles):
//! the exact LP against the paper's bisection of static optimisations.
//!
//! `cargo bench --bench studies`. The OpenSim side of the ostrich comparison (a bisection of
//! OpenSim StaticOptimization runs) is timed by `benches/opensim_max_load.py`, which prints the
//! ratio against these numbers.

use std::hint::black_box;
use std::path::Path;
use std::rc::Rc;

use criterion::{Criterion, criterion_group, criterion_main};
use paleomech::engine::optimize::one_at_a_time;
use paleomech::engine::optimize::{combination_problem, run_study};
use paleomech::engine::optimize::{max_load, max_load_bisection, max_load_lp};
use paleomech::engine::scene::{load_scene, load_scene_with, load_scene_with_params};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn studies(c: &mut Criterion) {
    let coelophysis = load_scene(&root().join("scenes/coelophysis")).expect("coelophysis scene");
    let spec = coelophysis.study.clone().expect("study");
    let mut g = c.benchmark_group("studies");
    g.sample_size(10);
    g.bench_function("coelophysis_study", |b| {
        b.iter(|| run_study(black_box(&coelophysis.model), black_box(&spec)).unwrap())
    });
    let ostrich = load_scene_with(
        &root().join("scenes/ostrich"),
        Some(Rc::new(paleomech_osim::OsimSceneIo)),
    )
    .expect("ostrich scene");
    let ospec = ostrich.study.clone().expect("study");
    let (problem, _) = combination_problem(&ostrich.model, &ospec, 0, 0).unwrap();
    g.bench_function("ostrich_max_load_lp", |b| {
        b.iter(|| max_load_lp(black_box(&problem)).unwrap())
    });
    g.bench_function("ostrich_max_load_lp_plus_qp", |b| {
        b.iter(|| max_load(black_box(&problem)).unwrap())
    });
    g.bench_function("ostrich_bisection_0.01bw", |b| {
        b.iter(|| max_load_bisection(black_box(&problem), 0.01).unwrap())
    });
    g.bench_function("ostrich_posture_and_problem", |b| {
        b.iter(|| combination_problem(black_box(&ostrich.model), black_box(&ospec), 0, 0).unwrap())
    });
    // `paleomech sensitivity scenes/coelophysis` without its file output: 1 + 2 × (params) studies.
    let dir = root().join("scenes/coelophysis");
    g.bench_function("coelophysis_sensitivity", |b| {
        b.iter(|| {
            one_at_a_time(&coelophysis.params, &[], |o| {
                let s = load_scene_with_params(&dir, None, o).map_err(|e| e.to_string())?;
                run_study(&s.model, s.study.as_ref().unwrap()).map_err(|e| e.to_string())
            })
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, studies);
criterion_main!(benches);
