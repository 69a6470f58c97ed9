//! Maximal load of a limb-sized static problem: one exact LP (`max_load_lp`; `max_load` adds
//! the QP at the limit for the activation pattern) against the paper's
//! bracketing + bisection on QP feasibility (`max_load_bisection`, 0.01 BW resolution).
//!
//! The problem is random but limb-like: 34 muscles, 20 coordinates, each muscle crossing about
//! half of the coordinates with moment arms of ±6 cm, Fmax 100–2000 N, a ±5 N·m bounded reserve
//! on every coordinate, and per-BW external moments of ±30 N·m.

use criterion::{Criterion, criterion_group, criterion_main};
use paleomech_engine::optimize::{ActivationBounds, Reserve, StaticProblem};
use paleomech_engine::optimize::{max_load, max_load_bisection, max_load_lp};
use std::hint::black_box;

/// xorshift64* in [0, 1): deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn limb_problem(n: usize, m: usize, seed: u64) -> StaticProblem {
    let mut rng = Rng(seed);
    let moment_arms = (0..n)
        .map(|_| {
            (0..m)
                .map(|_| {
                    if rng.next() < 0.5 {
                        rng.range(-0.06, 0.06)
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    StaticProblem {
        coordinates: (0..n).map(|j| format!("q{j}")).collect(),
        muscles: (0..m).map(|i| format!("muscle{i}")).collect(),
        moment_arms,
        fmax: (0..m).map(|_| rng.range(100.0, 2000.0)).collect(),
        reserves: (0..n)
            .map(|j| Reserve {
                name: format!("reserve_q{j}"),
                coordinate: j,
                optimal_force: 5.0,
                bound: Some(5.0),
                cost_weight: 1.0,
            })
            .collect(),
        tau_fixed: vec![0.0; n],
        tau_per_load: (0..n).map(|_| rng.range(-30.0, 30.0)).collect(),
        activation_bounds: ActivationBounds::UNIT,
    }
}

fn bench_max_load(c: &mut Criterion) {
    let problem = limb_problem(20, 34, 0x9E37_79B9_7F4A_7C15);
    let lp = max_load(&problem).expect("benchmark problem has a finite maximal load");
    let bis = max_load_bisection(&problem, 0.01).expect("bisection on the benchmark problem");
    eprintln!(
        "benchmark problem: LP λ* = {:.6}, bisection λ = {:.6} (bracket {:.6}, {} QP solves)",
        lp.load_factor, bis.load_factor, bis.upper, bis.qp_solves
    );
    let mut group = c.benchmark_group("max_load_34_muscles_20_coordinates");
    group.bench_function("lp", |b| b.iter(|| max_load_lp(black_box(&problem))));
    group.bench_function("lp_plus_qp_at_limit", |b| {
        b.iter(|| max_load(black_box(&problem)))
    });
    group.bench_function("bisection_0.01", |b| {
        b.iter(|| max_load_bisection(black_box(&problem), 0.01))
    });
    group.finish();
}

criterion_group!(benches, bench_max_load);
criterion_main!(benches);
