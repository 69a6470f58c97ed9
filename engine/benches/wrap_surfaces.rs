//! Criterion benchmarks of the six wrap functions (OpenSim-compatible and geodesic, for the
//! sphere, cylinder and torus), each on a typical wrapped segment in its wrap frame (m).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use paleomech_engine::paths::{Axis, WrapCylinder, WrapSide, WrapSphere, WrapTorus};
use paleomech_engine::paths::{wrap_cylinder_geodesic, wrap_cylinder_opensim};
use paleomech_engine::paths::{wrap_sphere_geodesic, wrap_sphere_opensim};
use paleomech_engine::paths::{wrap_torus_geodesic, wrap_torus_opensim};

fn wrap_surfaces(c: &mut Criterion) {
    // Sphere and cylinder: the oblique oracle cases of docs/algorithms.md §A3/§A4 (R = 1).
    let sphere = WrapSphere { radius: 1.0 };
    let (s1, s2) = (DVec3::new(2.0, -2.0, 0.3), DVec3::new(-2.0, 2.1, -0.4));
    let cyl = WrapCylinder {
        radius: 1.0,
        length: 10.0,
    };
    let (c1, c2) = (DVec3::new(2.0, -2.0, -0.5), DVec3::new(-2.0, 2.1, 0.7));
    // Torus: a segment threading the hole obliquely (ring 0.5, tube 0.1).
    let torus = WrapTorus {
        inner_radius: 0.1,
        outer_radius: 0.5,
    };
    let (t1, t2) = (DVec3::new(0.55, 0.12, 0.6), DVec3::new(0.42, -0.15, -0.7));
    let minus_x = WrapSide::Constrained {
        axis: Axis::X,
        sign: -1,
    };

    let mut g = c.benchmark_group("wrap_surfaces");
    g.bench_function("sphere_opensim", |b| {
        b.iter(|| wrap_sphere_opensim(black_box(s1), black_box(s2), &sphere, WrapSide::All, None))
    });
    g.bench_function("sphere_geodesic", |b| {
        b.iter(|| wrap_sphere_geodesic(black_box(s1), black_box(s2), &sphere, WrapSide::All))
    });
    g.bench_function("cylinder_opensim", |b| {
        b.iter(|| {
            wrap_cylinder_opensim(
                black_box(c1),
                black_box(c2),
                &cyl,
                WrapSide::All,
                None,
                false,
            )
        })
    });
    g.bench_function("cylinder_opensim_refined", |b| {
        b.iter(|| wrap_cylinder_opensim(black_box(c1), black_box(c2), &cyl, minus_x, None, true))
    });
    g.bench_function("cylinder_geodesic", |b| {
        b.iter(|| wrap_cylinder_geodesic(black_box(c1), black_box(c2), &cyl, WrapSide::All))
    });
    g.bench_function("torus_opensim", |b| {
        b.iter(|| wrap_torus_opensim(black_box(t1), black_box(t2), &torus, WrapSide::All, None))
    });
    g.bench_function("torus_geodesic", |b| {
        b.iter(|| wrap_torus_geodesic(black_box(t1), black_box(t2), &torus, WrapSide::All))
    });
    g.finish();
}

criterion_group!(benches, wrap_surfaces);
criterion_main!(benches);
