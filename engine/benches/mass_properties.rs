//! Benchmarks of mass properties (engine `mass` module): a closed 1M-triangle mesh (finely
//! tessellated torus) through the closed-mesh check and the polyhedral integrals, and the convex
//! hull of 100k points plus its mass properties.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use paleomech_engine::mass::{
    check_closed_mesh, convex_hull, hull_mass_properties, mass_properties,
};

/// Torus with ring radius `big_r`, tube radius `small_r`, `nu` × `nv` quads (2 nu nv outward
/// triangles).
fn torus(big_r: f64, small_r: f64, nu: u32, nv: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut v = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let w = std::f64::consts::TAU * j as f64 / nv as f64;
            let r = big_r + small_r * w.cos();
            v.push(DVec3::new(r * u.cos(), r * u.sin(), small_r * w.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut f = Vec::with_capacity((2 * nu * nv) as usize);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            f.push([a, b, c]);
            f.push([a, c, d]);
        }
    }
    (v, f)
}

/// `n` deterministic pseudo-random points inside an ellipsoid with semi-axes (0.5, 0.2, 0.3) m.
fn cloud(n: usize) -> Vec<DVec3> {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut pts = Vec::with_capacity(n);
    while pts.len() < n {
        let p = DVec3::new(next(), next(), next());
        if p.length_squared() <= 1.0 {
            pts.push(p * DVec3::new(0.5, 0.2, 0.3));
        }
    }
    pts
}

fn bench(c: &mut Criterion) {
    let (v, f) = torus(0.3, 0.1, 1000, 500);
    assert_eq!(f.len(), 1_000_000);
    c.bench_function("trimesh_mass_properties_1M_triangles", |b| {
        b.iter(|| mass_properties(black_box(&v), black_box(&f), 1000.0))
    });
    c.bench_function("trimesh_check_closed_mesh_1M_triangles", |b| {
        b.iter(|| check_closed_mesh(black_box(&v), black_box(&f)))
    });
    let pts = cloud(100_000);
    c.bench_function("convex_hull_100k_points", |b| {
        b.iter(|| convex_hull(black_box(&pts)))
    });
    c.bench_function("hull_mass_properties_100k_points", |b| {
        b.iter(|| hull_mass_properties(black_box(&pts), 1000.0))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
