//! The build verbs against closed forms on synthetic meshes in known poses, and their errors
//! (each positioned at the script line).

use std::path::{Path, PathBuf};

use glam::DVec3;

use crate::scene::{SceneError, load_scene_source};

/// A fresh folder with an OBJ UV sphere (centre `c`, radius `r`, vertices exactly on it), an
/// OBJ cylinder about `axis` through `p` (radius `rc`, rings at ±h) and an OBJ box.
fn assets(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("paleomech-build-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Sphere: centre (0.01, 0.2, -0.03) m, radius 0.02 m, written in mm.
    let (c, r) = (DVec3::new(10.0, 200.0, -30.0), 20.0);
    let (nu, nv) = (16, 9);
    let mut v = vec![c + DVec3::Z * r];
    for j in 1..nv {
        let ph = std::f64::consts::PI * j as f64 / nv as f64;
        for i in 0..nu {
            let th = std::f64::consts::TAU * i as f64 / nu as f64;
            v.push(c + r * DVec3::new(ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos()));
        }
    }
    v.push(c - DVec3::Z * r);
    let mut f = Vec::new();
    let ring = |j: usize, i: usize| 2 + (j - 1) * nu + (i % nu);
    for i in 0..nu {
        f.push([1, ring(1, i), ring(1, i + 1)]);
        let last = v.len();
        f.push([last, ring(nv - 1, i + 1), ring(nv - 1, i)]);
    }
    for j in 1..nv - 1 {
        for i in 0..nu {
            f.push([ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)]);
            f.push([ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)]);
        }
    }
    write_obj(&dir.join("sphere.obj"), &v, &f);
    // Cylinder: axis x through (0, 0.1, 0) m, radius 0.01 m, x in [-0.02, 0.02] m (open tube).
    let mut v = Vec::new();
    for k in 0..3 {
        for i in 0..12 {
            let th = std::f64::consts::TAU * i as f64 / 12.0;
            v.push(DVec3::new(
                -0.02 + 0.02 * k as f64,
                0.1 + 0.01 * th.cos(),
                0.01 * th.sin(),
            ));
        }
    }
    let mut f = Vec::new();
    for k in 0..2 {
        for i in 0..12 {
            let a = 1 + k * 12 + i;
            let b = 1 + k * 12 + (i + 1) % 12;
            f.push([a, b, b + 12]);
            f.push([a, b + 12, a + 12]);
        }
    }
    write_obj(&dir.join("tube.obj"), &v, &f);
    // Box 0.1 × 0.2 × 0.3 m from the origin.
    let s = DVec3::new(0.1, 0.2, 0.3);
    let v: Vec<DVec3> = (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * s)
        .collect();
    let f = [
        [1, 3, 2],
        [2, 3, 4],
        [5, 6, 7],
        [6, 8, 7],
        [1, 2, 5],
        [2, 6, 5],
        [3, 7, 4],
        [4, 7, 8],
        [1, 5, 3],
        [3, 5, 7],
        [2, 4, 6],
        [4, 8, 6],
    ];
    write_obj(&dir.join("box.obj"), &v, &f);
    dir
}

fn write_obj(path: &Path, v: &[DVec3], f: &[[usize; 3]]) {
    let mut t = String::new();
    for p in v {
        t.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    for tri in f {
        t.push_str(&format!("f {} {} {}\n", tri[0], tri[1], tri[2]));
    }
    std::fs::write(path, t).unwrap();
}

fn load(dir: &Path, script: &str) -> Result<crate::scene::Scene, SceneError> {
    load_scene_source(&dir.join("scene.rhai"), dir, script)
}

const BUILD: &str = r#"
model("synthetic");
body("a", #{ mass: 1.0 });
joint("root", #{ type: "weld", parent: "ground", child: "a" });
let ball = mesh("sphere.obj", #{ units: "mm" });
let head = fit_sphere(select(ball, #{ sphere: [[0.01, 0.2, -0.03], 0.05] }), #{ label: "head" });
let tube = mesh("tube.obj", #{ units: "m" });
let axis = fit_cylinder(select(tube, #{ plane: [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]] }), #{ label: "tube" });
let f = frame(#{ name: "hinge", origin: head, z: axis, z_toward: [1.0, 0.0, 0.0], y: [0.0, 1.0, 0.0] });
let box = mesh("box.obj");
let mp = mass_from_mesh(box, #{ density: 1000.0, density_range: [900.0, 1100.0] });
body("b", #{ mass_properties: mp });
joint("hinge", #{ type: "pin", parent: "a", child: "b", parent_frame: f,
    coordinates: [#{ name: "q" }] });
"#;

#[test]
fn the_verbs_recover_known_spheres_axes_frames_and_masses() {
    let dir = assets("ok");
    let scene = load(&dir, BUILD).unwrap();
    let log = &scene.build;
    assert_eq!(log.fits.len(), 2);
    let head = &log.fits[0];
    assert!(head.centre().distance(DVec3::new(0.01, 0.2, -0.03)) < 1e-12);
    assert!(head.rms < 1e-12);
    // The plane half-space x ≥ 0 keeps the rings at x = 0 and 0.02: 24 vertices.
    let tube = &log.fits[1];
    assert_eq!(tube.n_points, 24);
    match tube.geometry {
        crate::build::FitGeometry::Cylinder { axis, radius, .. } => {
            assert!(axis.cross(DVec3::X).length() < 1e-9, "{axis}");
            assert!((radius - 0.01).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    // The joint frame: origin at the sphere centre, z = +x, y = +y.
    let j = &scene.model.joints[1];
    let f = crate::build::offset_frame(&j.parent_offset);
    assert!(f.origin.distance(DVec3::new(0.01, 0.2, -0.03)) < 1e-12);
    assert!(f.rotation.z_axis.distance(DVec3::X) < 1e-9);
    assert!(f.rotation.y_axis.distance(DVec3::Y) < 1e-9);
    // Box: m = ρ abc, COM at the middle, Ixx = m (b² + c²) / 12.
    let b = scene.model.bodies.iter().find(|b| b.name == "b").unwrap();
    let m = 1000.0 * 0.1 * 0.2 * 0.3;
    assert!((b.mass - m).abs() < 1e-12);
    assert!(b.com.distance(DVec3::new(0.05, 0.1, 0.15)) < 1e-15);
    assert!((b.inertia.x_axis.x - m * (0.04 + 0.09) / 12.0).abs() < 1e-12);
    assert_eq!(log.masses[0].body.as_deref(), Some("b"));
    let [lo, hi] = log.masses[0].range.unwrap();
    assert!((lo - m * 0.9).abs() < 1e-12 && (hi - m * 1.1).abs() < 1e-12);
    assert_eq!(log.joints.len(), 1);
    assert!(
        log.joints[0]
            .parent_frame_source
            .contains("fit 'head' centre")
    );
    // The report carries the fit parameters under the `fit --json` keys, in metres.
    let report = log.report(None);
    assert_eq!(report["fits"][0]["shape"], "sphere");
    assert!((report["fits"][0]["params"]["radius"].as_f64().unwrap() - 0.02).abs() < 1e-12);
    assert_eq!(report["masses"][0]["body"], "b");
    assert!(
        report["meshes"][0]["defects"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    assert!(
        !report["meshes"][1]["defects"]
            .as_array()
            .unwrap()
            .is_empty(),
        "the tube is open"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// The script line and the message of the first problem.
fn problem(dir: &Path, script: &str) -> (usize, String) {
    let Err(e) = load(dir, script) else {
        panic!("the scene must fail: {script}");
    };
    let p = &e.problems()[0];
    (p.at.map(|a| a.line).unwrap_or(0), p.message.clone())
}

/// Muscle points from a selection's centroid and a mesh landmark, in the bone's frame: the
/// centroid of the sphere's top cap (the pole and its first ring, symmetric about the axis)
/// lies on the axis, and landmark 0 is the pole (0.01, 0.2, −0.03 + 0.02) m.
#[test]
fn muscle_points_from_centroids_and_landmarks() {
    let dir = assets("points");
    let script = format!(
        "{BUILD}\nlet cap = select(ball, #{{ sphere: [[0.01, 0.2, -0.01], 0.008] }});\n\
         muscle(\"m\", #{{ points: [#{{ body: \"a\", at: centroid(cap) }}, #{{ body: \"b\", at: landmark(ball, 0) }}], fmax: 100.0 }});"
    );
    let scene = load(&dir, &script).unwrap();
    let m = &scene.model.muscles[0];
    let (p0, p1) = (m.points[0].location, m.points[1].location);
    assert!(
        (p0.x - 0.01).abs() < 1e-12 && (p0.y - 0.2).abs() < 1e-12,
        "{p0}"
    );
    assert!(p0.z > -0.03 + 0.015 && p0.z < -0.01, "{p0}");
    assert!(p1.distance(DVec3::new(0.01, 0.2, -0.01)) < 1e-12, "{p1}");
}

#[test]
fn bad_input_gives_positioned_errors() {
    let dir = assets("bad");
    let cases: [(&str, &str); 7] = [
        ("let m = mesh(\"nope.stl\");", "not found"),
        (
            "let m = mesh(\"sphere.obj\", #{ units: \"mm\" });\nlet s = select(m, #{ sphere: [[1.0, 1.0, 1.0], 0.001] });",
            "empty",
        ),
        (
            "let m = mesh(\"sphere.obj\", #{ units: \"mm\" });\nlet f = fit_sphere(select(m, #{ vertices: [0, 1, 2] }));",
            "sphere fit",
        ),
        (
            "let f = frame(#{ origin: [0.0, 0.0, 0.0], z: [0.0, 0.0, 1.0], y: [0.0, 0.0, 2.0] });",
            "parallel",
        ),
        (
            "let f = frame(#{ origin: [0.0, 0.0/0.0, 0.0], z: [0.0, 0.0, 1.0], y: [0.0, 1.0, 0.0] });",
            "'origin' must hold finite numbers only: element 1 is NaN",
        ),
        (
            "let m = mesh(\"tube.obj\");\nlet mp = mass_from_mesh(m, #{ density: 1000.0 });",
            "does not enclose a solid",
        ),
        (
            "let m = mesh(\"sphere.obj\", #{ units: \"mm\" });\nlet f = fit_cylinder(select(m, #{ sphere: [[0.01, 0.2, -0.03], 0.05] }));\nlet g = frame(#{ origin: f, z: fit_sphere(select(m, #{ group: \"x\" })), x: [1.0, 0.0, 0.0] });",
            "no group",
        ),
    ];
    for (script, words) in cases {
        let script = format!("model(\"bad\");\n{script}\n");
        let (line, message) = problem(&dir, &script);
        let lines = script.lines().count();
        assert!(message.contains(words), "{script}: {message}");
        assert!(line >= 2 && line <= lines, "{script}: line {line}");
    }
    let _ = std::fs::remove_dir_all(dir);
}
