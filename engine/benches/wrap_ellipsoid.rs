//! Benchmarks of ellipsoid wrapping on the docs/algorithms.md §A5 case: OpenSim 4.6's planar
//! section (hybrid method) and the exact geodesic.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use paleomech_engine::paths::{EllipsoidMethod, WrapEllipsoid, WrapSide};
use paleomech_engine::paths::{wrap_ellipsoid_geodesic, wrap_ellipsoid_opensim};

fn bench_wrap_ellipsoid(c: &mut Criterion) {
    let e = WrapEllipsoid {
        radii: DVec3::new(1.0, 0.7, 0.5),
    };
    let p1 = DVec3::new(2.0, -1.5, 0.3);
    let p2 = DVec3::new(-2.0, 1.6, -0.2);
    c.bench_function("wrap_ellipsoid_opensim_hybrid_a5", |b| {
        b.iter(|| {
            wrap_ellipsoid_opensim(
                black_box(p1),
                black_box(p2),
                &e,
                WrapSide::All,
                EllipsoidMethod::Hybrid,
                None,
            )
        })
    });
    c.bench_function("wrap_ellipsoid_geodesic_a5", |b| {
        b.iter(|| wrap_ellipsoid_geodesic(black_box(p1), black_box(p2), &e, WrapSide::All))
    });
}

criterion_group!(benches, bench_wrap_ellipsoid);
criterion_main!(benches);
