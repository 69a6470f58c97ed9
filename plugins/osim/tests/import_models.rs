//! Imports every shared OpenSim model and checks the element counts against the files and the
//! PROVENANCE numbers (Rajagopal 2016: 80 muscles, 22 bodies, 39 coordinates; gait2392: 92
//! muscles; arm26: 6; Rankin 2016 ostrich: 34), plus values read from the XML by hand.

use std::path::PathBuf;

use glam::DVec3;

use paleomech_engine::geometry::read_mesh;
use paleomech_engine::kinematics::CoordinateFunction;
use paleomech_engine::kinematics::JointType;
use paleomech_engine::model::build_tree;
use paleomech_engine::model::{CoordinateKind, PathPointKind, WrapShape};
use paleomech_engine::paths::{Axis, EllipsoidMethod, WrapMode, WrapSide};
use paleomech_osim::{WarningKind, describe_import, import_osim};

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

struct Counts {
    file: &'static str,
    bodies: usize,
    joints: usize,
    coordinates: usize,
    muscles: usize,
    wraps: usize,
    couplers: usize,
    actuators: usize,
}

const MODELS: [Counts; 5] = [
    Counts {
        file: "tests/data/opensim/Rajagopal2016.osim",
        bodies: 22,
        joints: 22,
        coordinates: 39,
        muscles: 80,
        wraps: 40,
        couplers: 2,
        actuators: 17,
    },
    Counts {
        file: "tests/data/opensim/gait2392_millard2012muscle.osim",
        bodies: 12,
        joints: 12,
        coordinates: 23,
        muscles: 92,
        wraps: 0,
        couplers: 0,
        actuators: 0,
    },
    Counts {
        file: "tests/data/opensim/gait2392_thelen2003muscle.osim",
        bodies: 12,
        joints: 12,
        coordinates: 23,
        muscles: 92,
        wraps: 0,
        couplers: 0,
        actuators: 0,
    },
    Counts {
        file: "tests/data/opensim/arm26.osim",
        bodies: 3,
        joints: 3,
        coordinates: 2,
        muscles: 6,
        wraps: 4,
        couplers: 0,
        actuators: 0,
    },
    Counts {
        file: "scenes/ostrich/model/Rankin2016_Ostrich.osim",
        bodies: 9,
        joints: 9,
        coordinates: 27,
        muscles: 34,
        wraps: 28,
        couplers: 0,
        actuators: 9,
    },
];

#[test]
fn every_shared_model_imports_with_the_file_counts() {
    for c in &MODELS {
        let r = import_osim(&repo(c.file)).unwrap_or_else(|e| panic!("{}: {e}", c.file));
        let m = &r.model;
        assert_eq!(m.bodies.len(), c.bodies, "{} bodies", c.file);
        assert_eq!(m.joints.len(), c.joints, "{} joints", c.file);
        assert_eq!(m.coordinates.len(), c.coordinates, "{} coordinates", c.file);
        assert_eq!(m.muscles.len(), c.muscles, "{} muscles", c.file);
        assert_eq!(m.wrap_surfaces.len(), c.wraps, "{} wraps", c.file);
        assert_eq!(m.couplers.len(), c.couplers, "{} couplers", c.file);
        assert_eq!(m.actuators.len(), c.actuators, "{} actuators", c.file);
        assert_eq!(m.wrap_mode, WrapMode::OpenSim);
        // Nothing the path analysis needs is unsupported.
        let unsupported: Vec<String> = r
            .warnings
            .iter()
            .filter(|w| w.kind == WarningKind::Unsupported)
            .map(|w| w.to_string())
            .collect();
        assert!(unsupported.is_empty(), "{}: {unsupported:#?}", c.file);
        let issues = paleomech_engine::model::validate(m);
        assert!(issues.is_empty(), "{}: {issues:?}", c.file);
        let d = describe_import(&r);
        assert!(d.contains(&format!("{} muscles", c.muscles)), "{d}");
    }
}

#[test]
fn ostrich_meshes_resolve_from_the_geometry_folder() {
    let r = import_osim(&repo("scenes/ostrich/model/Rankin2016_Ostrich.osim")).unwrap();
    let pelvis = r.model.bodies.iter().find(|b| b.name == "pelvis").unwrap();
    assert_eq!(pelvis.meshes.len(), 1);
    assert_eq!(pelvis.meshes[0].declared, "pelvis7.vtp");
    assert!(pelvis.meshes[0].path.is_file());
    let total: usize = r.model.bodies.iter().map(|b| b.meshes.len()).sum();
    assert_eq!(total, 17, "17 bone meshes in Geometry/");
    assert!(
        !r.warnings
            .iter()
            .any(|w| w.kind == WarningKind::MissingMesh)
    );
}

#[test]
fn ostrich_pelvis_mesh_carries_its_geometry_frame_offset() {
    // pelvis7.vtp hangs in pelvis_geom_frame_1: translation 0, orientation (-0.11, 0, -0) rad.
    let r = import_osim(&repo("scenes/ostrich/model/Rankin2016_Ostrich.osim")).unwrap();
    let pelvis = r.model.bodies.iter().find(|b| b.name == "pelvis").unwrap();
    let o = pelvis.meshes[0].offset;
    assert_eq!(o.translation, DVec3::ZERO);
    assert_eq!(o.orientation_xyz, DVec3::new(-0.11, 0.0, 0.0));
    // The pose is applied, no longer reported as dropped.
    assert!(
        !r.warnings
            .iter()
            .any(|w| w.to_string().contains("pelvis7.vtp"))
    );
    // A mesh attached straight to its body keeps the identity offset.
    let femur = r.model.bodies.iter().find(|b| b.name == "R_femur").unwrap();
    assert_eq!(femur.meshes[0].offset, Default::default());
}

#[test]
fn missing_meshes_are_warnings_listing_the_file() {
    let r = import_osim(&repo("tests/data/opensim/arm26.osim")).unwrap();
    let missing: Vec<_> = r
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::MissingMesh)
        .collect();
    assert!(!missing.is_empty());
    assert!(
        missing
            .iter()
            .any(|w| w.message.contains(".vtp") && w.line > 0)
    );
}

#[test]
fn arm26_values_match_the_xml() {
    let m = import_osim(&repo("tests/data/opensim/arm26.osim"))
        .unwrap()
        .model;
    let tri = m.muscles.iter().find(|x| x.name == "TRIlong").unwrap();
    // arm26.osim: TRIlong max_isometric_force 798.52, optimal_fiber_length 0.134,
    // tendon_slack_length 0.143, pennation 0.20943951.
    assert_eq!(tri.fmax, 798.52);
    assert_eq!(tri.optimal_fibre_length, 0.134);
    assert_eq!(tri.tendon_slack_length, 0.143);
    assert!((tri.pennation_angle - 0.20943951).abs() < 1e-12);
    let elbow = m
        .coordinates
        .iter()
        .find(|c| c.name == "r_elbow_flex")
        .unwrap();
    assert_eq!(elbow.kind, CoordinateKind::Rotational);
    assert_eq!(elbow.range, [0.0, 2.268_928_03]);
    let e = m
        .wrap_surfaces
        .iter()
        .find(|w| w.name == "TRIlonghh")
        .unwrap();
    assert!(matches!(e.shape, WrapShape::Ellipsoid(_)));
    let cyl = m.wrap_surfaces.iter().find(|w| w.name == "TRI").unwrap();
    assert!(matches!(cyl.shape, WrapShape::Cylinder(_)));
}

#[test]
fn gait2392_knee_spline_moving_and_conditional_points() {
    let m = import_osim(&repo("tests/data/opensim/gait2392_millard2012muscle.osim"))
        .unwrap()
        .model;
    let knee = m.joints.iter().find(|j| j.name == "knee_r").unwrap();
    assert_eq!(knee.joint_type, JointType::Custom);
    assert_eq!(knee.parent, "femur_r");
    assert_eq!(knee.child, "tibia_r");
    let t1 = &knee.transform.translations[0];
    assert_eq!(t1.terms.len(), 1);
    // translation1 spline knot: x = 0.197344 → y = -0.005227.
    match &t1.terms[0].function {
        CoordinateFunction::SimmSpline(s) => {
            assert_eq!(s.x().len(), 12);
            assert!((t1.terms[0].function.value(0.197344) - -0.005227).abs() < 1e-15);
        }
        f => panic!("expected a spline, got {f:?}"),
    }
    let rf = m.muscles.iter().find(|x| x.name == "rect_fem_r").unwrap();
    let p3 = rf
        .points
        .iter()
        .find(|p| p.name == "rect_fem_r-P3")
        .unwrap();
    match &p3.kind {
        PathPointKind::Moving { x, y, z } => {
            assert_eq!(x.as_ref().unwrap().coordinate, "knee_angle_r");
            assert!(y.is_some());
            // z_location is a two-knot spline 0.0014 → 0.0014: kept as a function.
            assert!((z.as_ref().unwrap().function.value(-1.0) - 0.0014).abs() < 1e-15);
        }
        k => panic!("expected a moving point, got {k:?}"),
    }
    let n_cond = m
        .muscles
        .iter()
        .flat_map(|x| &x.points)
        .filter(|p| matches!(p.kind, PathPointKind::Conditional { .. }))
        .count();
    assert_eq!(n_cond, 26);
    let n_moving = m
        .muscles
        .iter()
        .flat_map(|x| &x.points)
        .filter(|p| matches!(p.kind, PathPointKind::Moving { .. }))
        .count();
    assert_eq!(n_moving, 8);
}

#[test]
fn rajagopal_couplers_pins_universal_and_inertia() {
    let m = import_osim(&repo("tests/data/opensim/Rajagopal2016.osim"))
        .unwrap()
        .model;
    let c = m
        .couplers
        .iter()
        .find(|c| c.name == "patellofemoral_knee_angle_r_con")
        .unwrap();
    assert_eq!(c.dependent, "knee_angle_r_beta");
    assert_eq!(c.independent, "knee_angle_r");
    assert_eq!(c.function.value(0.7), 0.7);
    assert_eq!(
        m.joints
            .iter()
            .filter(|j| j.joint_type == JointType::Pin)
            .count(),
        10
    );
    assert_eq!(
        m.joints
            .iter()
            .filter(|j| j.joint_type == JointType::Universal)
            .count(),
        2
    );
    assert!(m.total_mass() > 70.0);
    let n_wrapped = m.muscles.iter().filter(|x| !x.wraps.is_empty()).count();
    assert!(n_wrapped > 20);
}

#[test]
fn ostrich_constant_rotation_axes_and_torus() {
    let m = import_osim(&repo("scenes/ostrich/model/Rankin2016_Ostrich.osim"))
        .unwrap()
        .model;
    let ankle = m.joints.iter().find(|j| j.name == "L_ankle").unwrap();
    // rotation3 of L_ankle has no coordinate and Constant -0.1033 about (0, -1, 0).
    let r3 = &ankle.transform.rotations[2];
    assert_eq!(r3.axis, glam::DVec3::new(0.0, -1.0, 0.0));
    assert_eq!(r3.value(&vec![0.3; ankle.coordinates.len()]), -0.1033);
    assert!(
        m.wrap_surfaces
            .iter()
            .any(|w| matches!(w.shape, WrapShape::Torus(_)))
    );
    let hip = m
        .wrap_surfaces
        .iter()
        .find(|w| w.name == "R_ILFB_hip")
        .unwrap();
    assert!(!hip.active);
    assert_eq!(
        hip.side,
        WrapSide::Constrained {
            axis: Axis::X,
            sign: -1
        }
    );
    assert_eq!(
        hip.offset.translation,
        glam::DVec3::new(0.0309, -0.060_9, 0.062_2)
    );
    let methods: Vec<_> = m
        .muscles
        .iter()
        .flat_map(|x| &x.wraps)
        .map(|w| w.method)
        .collect();
    assert!(methods.iter().all(|x| matches!(
        x,
        EllipsoidMethod::Hybrid | EllipsoidMethod::Midpoint | EllipsoidMethod::Axial
    )));
    for j in &m.joints {
        for c in &j.coordinates {
            assert!(m.coordinate_index(c).is_some());
        }
    }
    let tx = m
        .coordinates
        .iter()
        .find(|c| c.name == "pelvis_tx")
        .unwrap();
    assert_eq!(tx.kind, CoordinateKind::Translational);
}

#[test]
fn ostrich_hip_meshes_sit_in_ground_where_opensim_puts_them() {
    // OpenSim 4.6 at the default state: for each mesh, Geometry::getFrame().getTransformInGround
    // applied to the file's vertex scaled by get_scale_factors() (all 1 here). The pelvis mesh is
    // on pelvis_geom_frame_1 (orientation -0.11 rad about x); each femur mesh is on its body,
    // whose origin is the hip centre at z = ±0.0355 m. L_femur6.vtp is R_femur6.vtp mirrored
    // z → -z vertex by vertex, so the femurs sit exactly mirrored; pelvis7.vtp itself is not
    // symmetric (its left acetabulum lies ≈ 7 mm more lateral than the mirrored right one), which
    // is why the two hips' neutral contacts differ.
    let opensim: [(&str, &str, usize, [f64; 3]); 9] = [
        (
            "pelvis",
            "pelvis7.vtp",
            0,
            [-0.37941, -0.09849441861227529, -0.008955576711182685],
        ),
        (
            "pelvis",
            "pelvis7.vtp",
            9081,
            [0.016887, 0.06557105588309678, 0.02502999976779465],
        ),
        (
            "pelvis",
            "pelvis7.vtp",
            18162,
            [0.11081, -0.0492925092349727, -0.0017543552434243605],
        ),
        ("R_femur", "R_femur6.vtp", 0, [-0.005744, -0.23993, 0.09534]),
        (
            "R_femur",
            "R_femur6.vtp",
            10623,
            [-0.009889, -0.2098, 0.095492],
        ),
        (
            "R_femur",
            "R_femur6.vtp",
            21246,
            [0.025512, 0.005877, 0.049129],
        ),
        (
            "L_femur",
            "L_femur6.vtp",
            0,
            [-0.005744, -0.23993, -0.09534],
        ),
        (
            "L_femur",
            "L_femur6.vtp",
            10623,
            [-0.009889, -0.2098, -0.095492],
        ),
        (
            "L_femur",
            "L_femur6.vtp",
            21246,
            [0.025512, 0.005877, -0.049129],
        ),
    ];
    let r = import_osim(&repo("scenes/ostrich/model/Rankin2016_Ostrich.osim")).unwrap();
    let model = &r.model;
    let tree = build_tree(model).unwrap();
    let poses = tree.poses(&model.default_coordinates());
    for (body, file, index, expected) in opensim {
        let b = model.bodies.iter().find(|b| b.name == body).unwrap();
        let m = b.meshes.iter().find(|m| m.declared == file).unwrap();
        let mesh = read_mesh(&m.path).unwrap();
        let body_pose = poses[model.body_index(body).unwrap()];
        let local = mesh.vertices[index] * m.units.to_metres();
        let got = body_pose.transform_point3(m.offset.to_affine().transform_point3(local));
        let err = (got - DVec3::from_array(expected)).length();
        assert!(
            err < 1e-9,
            "{file} vertex {index}: {got:?} vs OpenSim {expected:?} ({err:e} m)"
        );
    }
}
