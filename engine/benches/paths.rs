//! Muscle-path evaluation: length + virtual-work moment arms about every coordinate, for one
//! muscle with one wrap of each type (both wrap modes) and for the 33-MTU *Coelophysis* limb of
//! the default scene at one pose (the display evaluation and the lean `evaluate_values`).
//! `cargo bench -p paleomech-engine --bench paths`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use paleomech_engine::paths::{PathModel, PathScratch, PathValues, WrapHistory, WrapStatus};
use paleomech_engine::scene::{load_scene, load_scene_source};

/// A two-body "knee" with one muscle whose straight line passes through the wrap surface at the
/// knee centre, so every shape wraps (the benchmark asserts it) at the default pose.
fn one_wrap_scene(mode: &str, surface: &str) -> String {
    format!(
        r#"
        wrap_mode("{mode}");
        body("thigh", #{{ mass: 1.0 }});
        body("shank", #{{ mass: 1.0 }});
        joint("hip", #{{ type: "pin", parent: "ground", child: "thigh",
            coordinates: [#{{ name: "hip", range_deg: [-90.0, 90.0] }}] }});
        joint("knee", #{{ type: "pin", parent: "thigh", child: "shank", parent_frame: #{{ translation: [0.0, -0.4, 0.0] }},
            coordinates: [#{{ name: "knee", range_deg: [-150.0, 0.0], default_deg: -20.0 }}] }});
        wrap_surface("w", #{{ body: "thigh", translation: [0.0, -0.4, 0.0], {surface} }});
        muscle("m", #{{ points: [#{{ body: "thigh", at: [0.006, -0.3, 0.004] }}, #{{ body: "shank", at: [0.004, -0.1, 0.0] }}],
            wraps: ["w"] }});
    "#
    )
}

fn paths(c: &mut Criterion) {
    let mut g = c.benchmark_group("paths");
    let shapes = [
        ("sphere", r#"shape: "sphere", radius: 0.03"#),
        (
            "cylinder",
            r#"shape: "cylinder", radius: 0.03, length: 0.1"#,
        ),
        (
            "ellipsoid",
            r#"shape: "ellipsoid", radii: [0.03, 0.04, 0.05]"#,
        ),
        (
            "torus",
            r#"shape: "torus", inner_radius: 0.015, outer_radius: 0.02, orientation_deg: [90.0, 0.0, 0.0]"#,
        ),
    ];
    for mode in ["opensim", "geodesic"] {
        for (name, surface) in shapes {
            let text = one_wrap_scene(mode, surface);
            let scene = load_scene_source(Path::new("bench.rhai"), Path::new("/none"), &text)
                .unwrap_or_else(|e| panic!("{name}: {e:?}"));
            let pm = PathModel::new(&scene.model).unwrap();
            let q = scene.model.default_coordinates();
            let mut h = WrapHistory::new(&pm);
            let r = pm.evaluate(&q, &mut h);
            assert!(
                r[0].wrap_status
                    .iter()
                    .any(|s| matches!(s, WrapStatus::Wrapped | WrapStatus::MandatoryWrap)),
                "{name} {mode}: the benchmark muscle does not wrap ({:?})",
                r[0].wrap_status
            );
            g.bench_function(format!("one_muscle_{name}_{mode}"), |b| {
                b.iter(|| pm.evaluate(black_box(&q), &mut h))
            });
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/coelophysis");
    let scene = load_scene(&root).expect("coelophysis scene");
    let pm = PathModel::new(&scene.model).unwrap();
    let mut q = scene.model.default_coordinates();
    for (name, deg) in [
        ("r_hip_flexion", 20.0),
        ("r_knee_flexion", -40.0),
        ("r_ankle_flexion", 50.0),
    ] {
        let k = scene.model.coordinate_index(name).unwrap();
        q[k] = f64::to_radians(deg);
    }
    let mut h = WrapHistory::new(&pm);
    g.bench_function("coelophysis_33_muscles_one_pose", |b| {
        b.iter(|| pm.evaluate(black_box(&q), &mut h))
    });
    // Lengths and moment arms only, into reused buffers (issue 22).
    let (mut scratch, mut out) = (PathScratch::new(), PathValues::new(&pm));
    g.bench_function("coelophysis_33_muscles_one_pose_values", |b| {
        b.iter(|| pm.evaluate_values(black_box(&q), &mut h, &mut scratch, &mut out))
    });
    g.finish();
}

criterion_group!(benches, paths);
criterion_main!(benches);
