//! `import_mjcf` without MuJoCo (issue 19): the stored MyoLeg's structure and strengths as its
//! file states them, kinematics of hinge anchors, slides after hinges, ball and free joints
//! against hand-computed poses, geom-derived masses against closed forms, the export → import
//! round trip against the exporter's MuJoCo-equivalent model to 1e-9, and positioned errors for
//! bad input. The comparison with MuJoCo itself is `import_live.rs`.

mod common;

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use glam::DVec3;
use paleomech_engine::model::{Model, WrapMode};
use paleomech_engine::paths::{PathModel, uniform_poses};
use paleomech_engine::scene::load_scene_with;
use paleomech_mujoco::approximate::values;
use paleomech_mujoco::{ExportOptions, export_mjcf, import_mjcf, import_mjcf_str};
use paleomech_osim::OsimSceneIo;

fn myoleg() -> PathBuf {
    common::repo().join("tests/data/mujoco/myolegs.xml")
}

fn import(text: &str) -> Model {
    import_mjcf_str(text, "m.xml", None)
        .unwrap_or_else(|e| panic!("{e}"))
        .model
}

fn error(text: &str) -> String {
    import_mjcf_str(text, "m.xml", None)
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

#[test]
fn myoleg_imports_with_its_joints_couplings_and_muscles() {
    let imported = import_mjcf(&myoleg()).unwrap();
    let m = &imported.model;
    assert_eq!(m.wrap_mode, WrapMode::MuJoCo);
    assert_eq!(
        m.bodies.len(),
        14,
        "myolegs_root, pelvis and 6 bodies per leg"
    );
    assert_eq!(m.coordinates.len(), 28, "one coordinate per hinge or slide");
    assert_eq!(
        m.couplers.len(),
        14,
        "the knee and patella joint equalities"
    );
    assert_eq!(m.muscles.len(), 80);
    assert_eq!(m.wrap_surfaces.len(), 36, "one per (geom, side site) pair");
    let knee = m.coordinate_index("knee_angle_r").unwrap();
    assert_eq!(m.coordinates[knee].range, [0.0, 2.0944]);
    assert!(
        m.coordinates[knee].clamped,
        "the myolegs class sets limited=\"true\""
    );
    let c = m
        .couplers
        .iter()
        .find(|c| c.dependent == "knee_angle_translation2_r")
        .unwrap();
    assert_eq!(c.independent, "knee_angle_r");
    // polycoef "7.69254e-11 0.00587971 -0.00125622 -2.61846e-06 6.24355e-07", highest first.
    assert_eq!(
        c.function,
        paleomech_engine::kinematics::CoordinateFunction::Polynomial(vec![
            6.24355e-07,
            -2.61846e-06,
            -0.00125622,
            0.00587971,
            7.69254e-11
        ])
    );
    // <general name="addbrev_r" … lengthrange="0.0748245 0.186181" gainprm="0.381903 1.46199 604.625 …">
    let a = m.muscles.iter().find(|x| x.name == "addbrev_r").unwrap();
    assert_eq!(a.fmax, 604.625);
    let l0 = (0.186181 - 0.0748245) / (1.46199 - 0.381903);
    assert!((a.optimal_fibre_length - l0).abs() < 1e-15);
    assert!((a.tendon_slack_length - (0.0748245 - 0.381903 * l0)).abs() < 1e-15);
    assert_eq!(a.points.len(), 2);
    assert_eq!(a.wraps[0].range, Some([1, 2]));
    // The pelvis inertial: mass 10.96 kg at (-0.07, -0.03, 0).
    let pelvis = &m.bodies[m.body_index("pelvis").unwrap() - 1];
    assert_eq!(pelvis.mass, 10.96);
    assert_eq!(pelvis.com, DVec3::new(-0.07, -0.03, 0.0));
    // Warnings: the two open bofoot meshes and glmax3's negative LT, both sides.
    assert_eq!(imported.warnings.len(), 4, "{:#?}", imported.warnings);
    // Every path is finite at 20 uniform poses.
    for v in values(m, &uniform_poses(m, 20, 7)).unwrap() {
        assert!(
            v.lengths
                .iter()
                .chain(&v.moment_arms)
                .all(|x| x.is_finite())
        );
    }
}

/// Position of body `name`'s origin at coordinates `q`.
fn origin(model: &Model, name: &str, q: &[f64]) -> DVec3 {
    let pm = PathModel::new(model).unwrap();
    let mut q = q.to_vec();
    pm.tree().apply_couplers(&mut q);
    pm.tree().poses(&q)[model.body_index(name).unwrap()].translation
}

#[test]
fn joints_follow_mujoco_kinematics() {
    // Degrees (MuJoCo's default); the hinge turns about z through its anchor (0.1, 0, 0);
    // body b sits at (1, 0, 0) in a, rotated 90° about z.
    let text = r#"<mujoco>
  <worldbody>
    <body name="a" pos="0 0 1">
      <body name="b" pos="1 0 0" euler="0 0 90">
        <joint name="h" type="hinge" axis="0 0 1" pos="0.1 0 0" range="-90 90" ref="10"/>
        <joint name="s" type="slide" axis="1 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>"#;
    let m = import(text);
    let h = m.coordinate_index("h").unwrap();
    let s = m.coordinate_index("s").unwrap();
    assert_eq!(m.coordinates[h].default, 10f64.to_radians(), "qpos0 = ref");
    assert_eq!(m.coordinates[h].range, [-FRAC_PI_2, FRAC_PI_2]);
    assert!(
        m.body_index("b/1").is_some(),
        "a slide after a hinge needs an intermediate body"
    );
    // At q = ref the body is where the file puts it.
    let mut q = m.default_coordinates();
    assert!((origin(&m, "b", &q) - DVec3::new(1.0, 0.0, 1.0)).length() < 1e-15);
    // Hinge +90° from ref: the origin turns about the anchor, at (1, 0.1, 1) in the world
    // (anchor at (1, 0.1, 0) + a; the origin is 0.1 m from it along −x of b, which is now −y… ).
    q[h] = 10f64.to_radians() + FRAC_PI_2;
    // b's frame is Rz(90°) in a; the anchor in a is (1, 0, 0) + Rz(90°)(0.1, 0, 0) = (1, 0.1, 0);
    // after the hinge the origin is anchor + Rz(180°)(−0.1, 0, 0) = (1.1, 0.1, 0).
    assert!((origin(&m, "b", &q) - DVec3::new(1.1, 0.1, 1.0)).length() < 1e-15);
    // The slide moves along b's x after the hinge: Rz(180°)·x = −x.
    q[s] = 0.25;
    assert!((origin(&m, "b", &q) - DVec3::new(0.85, 0.1, 1.0)).length() < 1e-15);
}

#[test]
fn ball_and_free_joints_have_named_coordinates() {
    let text = r#"<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="torso" pos="0 0 1.2" quat="0 0 0 1">
      <freejoint name="root"/>
      <body name="arm" pos="0 0.2 0">
        <joint name="shoulder" type="ball" pos="0 0 0.1" range="0 1.5"/>
      </body>
    </body>
  </worldbody>
</mujoco>"#;
    let m = import(text);
    let names: Vec<&str> = m.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "root_tx",
            "root_ty",
            "root_tz",
            "root_rx",
            "root_ry",
            "root_rz",
            "shoulder_rx",
            "shoulder_ry",
            "shoulder_rz"
        ]
    );
    let q = m.default_coordinates();
    assert_eq!(
        &q[..3],
        &[0.0, 0.0, 1.2],
        "the free joint's default is the body's pos"
    );
    // quat 0 0 0 1 is 180° about z: the arm at (0, 0.2, 0) in the torso is at (0, −0.2, 1.2).
    assert!((origin(&m, "arm", &q) - DVec3::new(0.0, -0.2, 1.2)).length() < 1e-15);
    let sh = m.coordinate_index("shoulder_rx").unwrap();
    assert_eq!(
        m.coordinates[sh].range,
        [-1.5, 1.5],
        "the cone limit as a box"
    );
    // Turning the shoulder about its anchor (0, 0, 0.1) leaves the anchor in place.
    let mut q2 = q.clone();
    q2[sh] = FRAC_PI_2;
    // Rx(90°) about the anchor: the arm origin (0 0 −0.1 from the anchor) moves to (0, 0.1, 0)
    // from it, in the arm frame rotated 180° about z: world offset (0, −0.1, 0) from the anchor
    // at (0, −0.2, 1.3).
    assert!((origin(&m, "arm", &q2) - DVec3::new(0.0, -0.3, 1.3)).length() < 1e-15);
    assert!(
        error(
            &text
                .replace("<freejoint name=\"root\"/>", "")
                .replace("type=\"ball\"", "type=\"free\"")
        )
        .contains("MuJoCo allows free joints only in top-level bodies")
    );
}

#[test]
fn masses_come_from_geoms_when_inertial_is_omitted() {
    // A 0.2 m box of 1000 kg/m³ at (0.5, 0, 0) and a 1 kg sphere at (−0.5, 0, 0).
    let text = r#"<mujoco>
  <worldbody>
    <body name="b">
      <geom type="box" size="0.1 0.1 0.1" pos="0.5 0 0"/>
      <geom type="sphere" size="0.05" mass="1" pos="-0.5 0 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.01" mass="0"/>
    </body>
  </worldbody>
</mujoco>"#;
    let m = import(text);
    let b = &m.bodies[0];
    assert!((b.mass - 9.0).abs() < 1e-12, "8 kg box + 1 kg sphere");
    assert!((b.com.x - (8.0 * 0.5 - 0.5) / 9.0).abs() < 1e-15);
    // Izz about the COM: box m(a² + b²)/12 + sphere 2/5 m r² + parallel axes.
    let d_box = 0.5 - b.com.x;
    let d_sph = -0.5 - b.com.x;
    let izz = 8.0 * 0.08 / 12.0 + 8.0 * d_box * d_box + 0.4 * 0.0025 + d_sph * d_sph;
    assert!((b.inertia.col(2).z - izz).abs() < 1e-12);
    // <inertial> wins under inertiafromgeom="auto".
    let m = import(&text.replace(
        "<body name=\"b\">",
        "<body name=\"b\"><inertial pos=\"0 0 0\" mass=\"2\" diaginertia=\"1 2 3\"/>",
    ));
    assert_eq!(m.bodies[0].mass, 2.0);
    assert_eq!(m.bodies[0].inertia.col(1).y, 2.0);
}

#[test]
fn exported_scenes_read_back_as_the_exporters_equivalent() {
    for scene in ["coelophysis", "examples/minimal_study"] {
        let io: Rc<dyn paleomech_engine::scene::SceneIo> = Rc::new(OsimSceneIo);
        let model = load_scene_with(&common::repo().join("scenes").join(scene), Some(io))
            .unwrap()
            .model;
        let export = export_mjcf(
            &model,
            &ExportOptions {
                poses: 0,
                mesh_folder: None,
                ..ExportOptions::default()
            },
        )
        .unwrap();
        let back = import_mjcf_str(&export.xml, scene, None).unwrap().model;
        let eqv = &export.equivalent;
        let poses = uniform_poses(eqv, 30, 11);
        // The same poses on the imported model, coordinate by name (the exporter's dependent
        // joints follow their couplers).
        let map: Vec<Option<usize>> = back
            .coordinates
            .iter()
            .map(|c| eqv.coordinate_index(&c.name))
            .collect();
        let back_poses: Vec<Vec<f64>> = poses
            .iter()
            .map(|q| {
                map.iter()
                    .zip(back.default_coordinates())
                    .map(|(k, d)| k.map_or(d, |k| q[k]))
                    .collect()
            })
            .collect();
        let a = values(eqv, &poses).unwrap();
        let b = values(&back, &back_poses).unwrap();
        for (p, (x, y)) in a.iter().zip(&b).enumerate() {
            for i in 0..eqv.muscles.len() {
                assert!(
                    (x.lengths[i] - y.lengths[i]).abs() < 1e-9,
                    "{scene}: {} length at pose {p}",
                    eqv.muscles[i].name
                );
                for (kb, k) in map.iter().enumerate() {
                    let Some(k) = k else { continue };
                    if back
                        .couplers
                        .iter()
                        .any(|c| c.dependent == back.coordinates[kb].name)
                    {
                        continue;
                    }
                    assert!(
                        (x.moment_arms_of(i)[*k] - y.moment_arms_of(i)[kb]).abs() < 1e-9,
                        "{scene}: {} moment arm about {}",
                        eqv.muscles[i].name,
                        eqv.coordinates[*k].name
                    );
                }
            }
        }
    }
}

#[test]
fn bad_input_gets_positioned_errors() {
    let cases: [(&str, &str); 9] = [
        ("<mujoco>\n<worldbody>\n</mujoco>", "malformed XML"),
        (
            "<mujoco>\n  <worldbdy/>\n</mujoco>",
            "m.xml:2:3: unknown MJCF element <worldbdy> in <mujoco>",
        ),
        (
            "<mujoco>\n  <include file=\"/etc/passwd\"/>\n</mujoco>",
            "m.xml:2:3: include file '/etc/passwd' is outside the model's folder",
        ),
        (
            "<mujoco><worldbody><body name=\"a\"><site name=\"s\"/></body></worldbody>\n<tendon><spatial name=\"t\">\n<site site=\"s\"/><site site=\"nope\"/></spatial></tendon></mujoco>",
            "m.xml:3:17: tendon 't' references site 'nope', which does not exist",
        ),
        (
            "<mujoco><worldbody><body name=\"a\" pos=\"0 inf 0\"/></worldbody></mujoco>",
            "'inf' is not a finite number",
        ),
        (
            "<mujoco><worldbody><body name=\"a\"><site name=\"s\"/><site name=\"u\" pos=\"1 0 0\"/><geom name=\"g\" size=\"0.1\"/></body></worldbody>\n<tendon><spatial name=\"t\"><site site=\"s\"/><geom geom=\"g\" sidesite=\"s\"/><site site=\"u\"/></spatial></tendon></mujoco>",
            "side site 's' is inside geom 'g'",
        ),
        (
            "<mujoco><worldbody><body name=\"a\"><site name=\"s\"/><geom name=\"g\" size=\"0.1\"/></body></worldbody>\n<tendon><spatial name=\"t\"><site site=\"s\"/><geom geom=\"g\"/></spatial></tendon></mujoco>",
            "wrap geom 'g' must lie between two sites",
        ),
        (
            "<mujoco><worldbody><body name=\"a\"><site name=\"s\"/><site name=\"u\" pos=\"1 0 0\"/><geom name=\"g\" type=\"box\" size=\"0.1 0.1 0.1\"/></body></worldbody>\n<tendon><spatial name=\"t\"><site site=\"s\"/><geom geom=\"g\"/><site site=\"u\"/></spatial></tendon></mujoco>",
            "MuJoCo wraps tendons only over spheres and cylinders",
        ),
        (
            "<mujoco><worldbody><body name=\"a\"><joint class=\"x\"/></body></worldbody></mujoco>",
            "class 'x' is not defined",
        ),
    ];
    for (text, expected) in cases {
        let e = error(text);
        assert!(e.contains(expected), "expected '{expected}' in: {e}");
    }
    // A missing file names itself.
    let e = import_mjcf(Path::new("no/such/model.xml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot read MJCF file no/such/model.xml"), "{e}");
}
