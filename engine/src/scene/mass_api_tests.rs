//! The `hoops` / `hoop_volume` verbs against closed forms, and their errors (each positioned at
//! the script line).

use std::f64::consts::PI;

use glam::DVec3;

use crate::scene::{Scene, SceneError, load_scene_source};

fn load(script: &str) -> Result<Scene, SceneError> {
    let dir = std::env::temp_dir();
    load_scene_source(&dir.join("hoops_scene.rhai"), &dir, script)
}

const CYLINDER: &str = r#"
model("hoops");
// Elliptic cylinder along y from -0.3 to 0.1 m: a = 0.04 (x), b = 0.03 (z), centre (x, z) = (0.01, 0.02).
let mp = hoops(#{ axis: "y", density: 1000.0, label: "shank",
    stations: [[0.1, 0.04, 0.03, 0.01, 0.02], [-0.3, 0.04, 0.03, 0.01, 0.02]] });
body("a", #{ mass_properties: mp });
joint("root", #{ type: "weld", parent: "ground", child: "a" });
let v = hoop_volume(#{ axis: "y", stations: [[0.1, 0.04, 0.03, 0.01, 0.02], [-0.3, 0.04, 0.03, 0.01, 0.02]] });
if (v - mp.volume).abs() > 1e-18 { throw "hoop_volume differs from hoops' volume"; }
// Two parts, relative densities 2 : 1, scaled to 3 kg: a cylinder along x and an ellipsoid.
let two = hoops(#{ mass: 3.0, parts: [
    #{ axis: "x", stations: [[0.0, 0.02, 0.02, 0.0, 0.0], [0.2, 0.02, 0.02, 0.0, 0.0]], density: 2.0 },
    #{ axis: "z", ellipsoid: [0.0, 0.03, 0.03, 0.03, 0.5, 0.0], label: "ball" } ] });
body("b", #{ mass_properties: two });
joint("b_root", #{ type: "weld", parent: "ground", child: "b" });
"#;

#[test]
fn hoops_reproduce_the_elliptic_cylinder_and_combine_parts() {
    let scene = load(CYLINDER).unwrap();
    let a = scene.model.bodies.iter().find(|b| b.name == "a").unwrap();
    // m = ρπabL; Iyy (long axis) = m(a² + b²)/4; Ixx = m(3b² + L²)/12; Izz = m(3a² + L²)/12.
    let (ra, rb, l) = (0.04, 0.03, 0.4);
    let m = 1000.0 * PI * ra * rb * l;
    assert!((a.mass - m).abs() < 1e-12 * m, "{}", a.mass);
    assert!(a.com.distance(DVec3::new(0.01, -0.1, 0.02)) < 1e-15);
    let i = a.inertia;
    assert!((i.y_axis.y - m * (ra * ra + rb * rb) / 4.0).abs() < 1e-12 * i.y_axis.y);
    assert!((i.x_axis.x - m * (3.0 * rb * rb + l * l) / 12.0).abs() < 1e-12 * i.x_axis.x);
    assert!((i.z_axis.z - m * (3.0 * ra * ra + l * l) / 12.0).abs() < 1e-12 * i.z_axis.z);
    assert!(i.x_axis.y.abs() + i.x_axis.z.abs() + i.y_axis.z.abs() < 1e-15);
    let rec = &scene.build.masses[0];
    assert_eq!(rec.body.as_deref(), Some("a"));
    assert!(rec.method.starts_with("hoops ("), "{}", rec.method);
    assert!(
        rec.method.contains("shank: 2 stations along y"),
        "{}",
        rec.method
    );
    // Parts: masses 2 V_c : V_e scaled to 3 kg; COM the mass-weighted mean of (0.1, 0, 0) and
    // the ball's centre (0.5, 0, 0) (z axis: c1 along x).
    let b = scene.model.bodies.iter().find(|b| b.name == "b").unwrap();
    let (vc, ve) = (PI * 0.02 * 0.02 * 0.2, 4.0 / 3.0 * PI * 0.03f64.powi(3));
    let (mc, me) = (3.0 * 2.0 * vc / (2.0 * vc + ve), 3.0 * ve / (2.0 * vc + ve));
    assert!((b.mass - 3.0).abs() < 1e-14);
    let x = (mc * 0.1 + me * 0.5) / 3.0;
    assert!(b.com.distance(DVec3::new(x, 0.0, 0.0)) < 1e-15, "{}", b.com);
    // Iyy: cylinder m(3r² + L²)/12 + ball 2mr²/5, plus parallel-axis terms.
    let iyy = mc * (3.0 * 0.0004 + 0.04) / 12.0
        + me * 2.0 * 0.0009 / 5.0
        + mc * (0.1 - x).powi(2)
        + me * (0.5 - x).powi(2);
    assert!((b.inertia.y_axis.y - iyy).abs() < 1e-12 * iyy);
    assert!(
        scene.build.masses[1]
            .method
            .contains("ball: ellipsoid along z")
    );
}

/// The script line and the message of the first problem.
fn problem(script: &str) -> (usize, String) {
    let e = load(script).expect_err("the scene must fail");
    let p = &e.problems()[0];
    (p.at.map(|a| a.line).unwrap_or(0), p.message.clone())
}

#[test]
fn bad_hoops_give_positioned_errors() {
    let ok = "[0.0, 0.01, 0.01, 0.0, 0.0], [0.1, 0.01, 0.01, 0.0, 0.0]";
    let cases = [
        (format!("hoops(#{{ axis: \"x\", stations: [{ok}], density: 1.0, densty: 2.0 }})"), "unknown option 'densty'"),
        (format!("hoops(#{{ axis: \"w\", stations: [{ok}], density: 1.0 }})"), "'axis' must be"),
        ("hoops(#{ axis: \"x\", stations: [[0.0, 0.01, 0.01, 0.0, 0.0]], density: 1.0 })".into(), "at least 2 stations"),
        ("hoops(#{ axis: \"x\", stations: [[0.0, 0.01, 0.01, 0.0, 0.0], [0.2, 0.01, 0.01, 0.0, 0.0], [0.1, 0.01, 0.01, 0.0, 0.0]], density: 1.0 })".into(), "station 2 is at s = 0.1 m after s = 0.2 m"),
        ("hoops(#{ axis: \"y\", stations: [[0.0, -0.01, 0.01, 0.0, 0.0], [0.1, 0.01, 0.01, 0.0, 0.0]], density: 1.0 })".into(), "station 0: semi-axis a = -0.01"),
        ("hoops(#{ axis: \"y\", stations: [[0.0, 0.01, 0.01, 0.0, 0.0], [0.1, 0.01, 0.0/0.0, 0.0, 0.0]], density: 1.0 })".into(), "station 1 must be [s, a, b, c1, c2] (m): it must hold finite numbers only: element 2 is NaN"),
        ("hoops(#{ axis: \"y\", stations: [[0.0, 0.01, 0.01, 0.0], [0.1, 0.01, 0.01, 0.0, 0.0]], density: 1.0 })".into(), "station 0 must be [s, a, b, c1, c2]"),
        (format!("hoops(#{{ axis: \"x\", stations: [{ok}] }})"), "'density' (kg/m³) is required"),
        (format!("hoops(#{{ mass: 1.0, parts: [#{{ axis: \"x\", stations: [{ok}], density: -1.0 }}] }})"), "part 0: 'density' must be"),
        ("hoop_volume(#{ axis: \"z\", ellipsoid: [0.0, 0.0, 0.01, 0.01, 0.0, 0.0] })".into(), "semi-axis semi_axis = 0"),
    ];
    for (call, words) in cases {
        let script = format!("model(\"bad\");\nlet x = 1;\nlet mp = {call};\n");
        let (line, message) = problem(&script);
        assert!(message.contains(words), "{script}: {message}");
        assert_eq!(line, 3, "{script}: {message}");
    }
}
