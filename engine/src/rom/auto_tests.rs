//! The default articulation ([`super::auto`]) on a synthetic joint with a closed-form answer: a
//! square rod (x ∈ [−p, L], |y|, |z| ≤ w) standing into a plate (−0.01 ≤ x ≤ 0, thinner than the
//! rod is long, so a rod turned into it pokes through and is seen), the joint centre on the
//! plate's top face.

use glam::{DMat3, DVec3};

use super::*;
use crate::geometry::acs::AnatomicalFrame;
use crate::geometry::mesh::TriMesh;

const FRAME: AnatomicalFrame = AnatomicalFrame {
    origin: DVec3::ZERO,
    rotation: DMat3::IDENTITY,
};

/// Closed box [lo, hi] (outward triangles).
fn box_mesh(lo: DVec3, hi: DVec3) -> TriMesh {
    let v: Vec<DVec3> = (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut t = Vec::new();
    for q in quads {
        t.push([q[0], q[1], q[2]]);
        t.push([q[0], q[2], q[3]]);
    }
    TriMesh::new(v, t).unwrap()
}

const W: f64 = 0.002;
const L: f64 = 0.05;

fn plate() -> TriMesh {
    box_mesh(DVec3::new(-0.01, -0.1, -0.1), DVec3::new(0.0, 0.1, 0.1))
}

/// The rod reaching `p` metres into the plate (negative: a gap of −p).
fn rod(p: f64) -> TriMesh {
    box_mesh(DVec3::new(-p, -W, -W), DVec3::new(L, W, W))
}

fn bones<'a>(plate: &'a TriMesh, rod: &'a TriMesh) -> JointBones<'a> {
    JointBones {
        proximal_mesh: plate,
        proximal_frame: FRAME,
        distal_mesh: rod,
        distal_frame: FRAME,
    }
}

/// The rod 1 mm into the plate. Closed form: the shortest freeing translation of the 26
/// directions is +x by p (diagonals need p·√2 or p·√3; sideways the plate is 0.1 m wide), found
/// to the bisection's resolution 0.02/16/2¹² m from the free side; the touching distal
/// triangles are the rod's four sides, whose vertices lie √(p² + 2w²) to √(L² + 2w²) from the
/// centre. After the clearance the rod's foot lies ε ≤ 3.1e-7 m above the plate, the articular
/// vertices are its four foot corners (within 1.5·√(p² + 2w²) of the centre), and d₀ = ε. A
/// long-axis rotation keeps the corners at height ε (viable at t = 0); any tilt of 30° or more
/// puts a corner w·sin θ below the plate, so the rod must rise and its mean corner distance
/// ≥ w·sin θ ≫ 1.07·ε (or it cannot clear at all): on the 30° grid exactly the 13 poses
/// (0, 0, c) are viable.
#[test]
fn default_clears_a_rod_standing_into_a_plate_as_in_closed_form() {
    let p = 0.001;
    let (plate, rod) = (plate(), rod(p));
    let b = bones(&plate, &rod);
    let c = neutral_clearance(&b, 0.02).unwrap().expect("the rod touches");
    let resolution = 0.02 / 16.0 / 4096.0;
    assert_eq!(c.contact_pairs > 0, true);
    assert!((c.nearest_contact - (p * p + 2.0 * W * W).sqrt()).abs() < 1e-12, "{c:?}");
    assert!((c.farthest_contact - (L * L + 2.0 * W * W).sqrt()).abs() < 1e-12, "{c:?}");
    assert_eq!((c.translation.y, c.translation.z), (0.0, 0.0), "{c:?}");
    assert!(c.translation.x > p && c.translation.x <= p + resolution, "{c:?}");

    let (joint, applied) = prepare_default(&b, AutoOptions::default()).unwrap();
    let DefaultApplied::Articulated(a) = applied else {
        panic!("{applied:?}");
    };
    assert_eq!(a.clearance, c);
    assert!((a.articular_radius - 1.5 * c.nearest_contact).abs() < 1e-15);
    let crit = joint.articular().expect("criterion");
    assert_eq!(crit.vertices.len(), 4);
    assert!(crit.vertices.iter().all(|v| v.x > 0.0 && v.x <= resolution));
    assert!(crit.neutral_mean <= 2.0 * resolution, "{}", crit.neutral_mean);
    assert_eq!(joint.translation_search().unwrap().half_width, 0.003);
    assert!(applied.describe().contains("neutral clearance"));
    assert_eq!(applied.name(), "neutral_clearance_translation_search");

    let map = map_rom(&joint, &RomGrid::with_step(30.0).unwrap(), MapOptions::default());
    assert_eq!(map.summary.poses, 13 * 7 * 13);
    assert_eq!(map.summary.viable, 13, "{:?}", map.summary);
    for (pose, t) in map.viable_poses_with_translations() {
        assert_eq!((pose.flexion_deg, pose.abduction_deg), (0.0, 0.0));
        assert_eq!(t.x, 0.0, "{pose:?}");
    }
    assert_eq!(map.summary.neutral_viable, Some(true));
    assert_eq!(map.summary.connected.unwrap().poses, 13);
}

/// A rod clear of the plate keeps the plain interpenetration test; a rod 50 mm deep cannot be
/// freed within 20 mm, and the error says where the bones touch and what to set.
#[test]
fn default_keeps_free_joints_and_says_what_to_set_when_nothing_frees_them() {
    let plate = plate();
    let free = rod(-0.001);
    let (joint, applied) = prepare_default(&bones(&plate, &free), AutoOptions::default()).unwrap();
    assert_eq!(applied, DefaultApplied::FreeAtNeutral);
    assert!(joint.articular().is_none() && joint.translation_search().is_none());
    assert!(applied.describe().contains("free at neutral"));
    assert_eq!(neutral_clearance(&bones(&plate, &free), 0.02).unwrap(), None);

    let deep = rod(0.05);
    let e = prepare_default(&bones(&plate, &deep), AutoOptions::default()).unwrap_err();
    let RomError::NoClearance { contact_pairs, .. } = &e else {
        panic!("{e}");
    };
    assert!(*contact_pairs > 0);
    let m = e.to_string();
    assert!(
        m.contains("touch at the neutral pose")
            && m.contains("0.02 m")
            && m.contains("ignore_within")
            && m.contains("translations"),
        "{m}"
    );
    for bad in [
        AutoOptions {
            box_half_width: 0.0,
            ..AutoOptions::default()
        },
        AutoOptions {
            radius_factor: f64::NAN,
            ..AutoOptions::default()
        },
    ] {
        assert!(prepare_default(&bones(&plate, &deep), bad).is_err());
    }
}

/// A default map that finds no viable pose (here: a grid of tilts only) says that the default
/// was applied and what to set instead.
#[test]
fn an_empty_default_map_says_what_was_tried_and_what_to_set() {
    let (plate, rod) = (plate(), rod(0.001));
    let (joint, applied) = prepare_default(&bones(&plate, &rod), AutoOptions::default()).unwrap();
    let grid = RomGrid::new(
        AxisRange::new("flexion", 60.0, 90.0, 30.0).unwrap(),
        AxisRange::new("abduction", 0.0, 0.0, 30.0).unwrap(),
        AxisRange::new("rotation", 0.0, 0.0, 30.0).unwrap(),
    )
    .unwrap();
    let map = map_rom(&joint, &grid, MapOptions::default());
    assert_eq!(map.summary.viable, 0);
    let prepared = PreparedJoint {
        joint,
        ignored_triangles: [0, 0],
        proximal_frame: FRAME,
        default: Some(applied),
    };
    let m = no_viable_advice(&prepared);
    assert!(
        m.contains("found no viable pose either")
            && m.contains("translation_box")
            && m.contains("ignore_within"),
        "{m}"
    );
}
