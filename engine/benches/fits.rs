//! Benchmarks of the articular-surface primitive fits on 100,000 synthetic noisy vertices
//! (sphere cap, plane patch, 90° cylinder arc, ellipsoid patch), lengths in metres.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use paleomech_engine::geometry::{
    fit_cylinder, fit_ellipsoid, fit_plane, fit_sphere, fit_sphere_algebraic,
};
use std::hint::black_box;

const N: usize = 100_000;

/// Deterministic pseudo-random numbers (SplitMix64) and Gaussian noise (Box–Muller).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * self.uniform()).cos()
    }
    fn noise(&mut self, s: f64) -> DVec3 {
        DVec3::new(self.normal(), self.normal(), self.normal()) * s
    }
}

fn sphere_cap(rng: &mut Rng) -> Vec<DVec3> {
    (0..N)
        .map(|_| {
            let z = 0.3 + 0.7 * rng.uniform();
            let phi = std::f64::consts::TAU * rng.uniform();
            let s = (1.0 - z * z).sqrt();
            DVec3::new(0.01, 0.02, 0.03)
                + DVec3::new(s * phi.cos(), s * phi.sin(), z) * 0.02
                + rng.noise(2e-5)
        })
        .collect()
}

fn plane_patch(rng: &mut Rng) -> Vec<DVec3> {
    (0..N)
        .map(|_| DVec3::new(rng.uniform() * 0.05, rng.uniform() * 0.03, 0.0) + rng.noise(2e-5))
        .collect()
}

fn cylinder_arc(rng: &mut Rng) -> Vec<DVec3> {
    (0..N)
        .map(|_| {
            let a = std::f64::consts::FRAC_PI_2 * rng.uniform();
            let z = 0.03 * (rng.uniform() - 0.5);
            DVec3::new(0.015 * a.cos(), 0.015 * a.sin(), z) + rng.noise(2e-5)
        })
        .collect()
}

fn ellipsoid_patch(rng: &mut Rng) -> Vec<DVec3> {
    (0..N)
        .map(|_| {
            let z = -0.2 + 1.2 * rng.uniform();
            let phi = std::f64::consts::TAU * rng.uniform();
            let s = (1.0 - z * z).sqrt();
            DVec3::new(s * phi.cos(), s * phi.sin(), z) * DVec3::new(0.03, 0.02, 0.01)
                + rng.noise(2e-5)
        })
        .collect()
}

fn bench_fits(c: &mut Criterion) {
    let mut rng = Rng(42);
    let sphere = sphere_cap(&mut rng);
    let plane = plane_patch(&mut rng);
    let cylinder = cylinder_arc(&mut rng);
    let ellipsoid = ellipsoid_patch(&mut rng);
    let mut g = c.benchmark_group("fits_100k");
    g.sample_size(10);
    g.bench_function("sphere_algebraic", |b| {
        b.iter(|| fit_sphere_algebraic(black_box(&sphere)))
    });
    g.bench_function("sphere_geometric", |b| {
        b.iter(|| fit_sphere(black_box(&sphere)))
    });
    g.bench_function("plane", |b| b.iter(|| fit_plane(black_box(&plane))));
    g.bench_function("cylinder_eberly_lm", |b| {
        b.iter(|| fit_cylinder(black_box(&cylinder)))
    });
    g.bench_function("ellipsoid_petrov", |b| {
        b.iter(|| fit_ellipsoid(black_box(&ellipsoid)))
    });
    g.finish();
}

criterion_group!(benches, bench_fits);
criterion_main!(benches);
