//! The default articulation ([`super::auto`]) on a synthetic joint with a closed-form answer: a
//! square rod (x ∈ [−p, L], |y|, |z| ≤ W) standing into a plate (−0.02 ≤ x ≤ 0, thinner than the
//! rod is long, so a rod turned into it pokes through and is seen), the joint centre on the
//! plate's top face.

use glam::{DMat3, DVec3};

use super::*;
use crate::geometry::mesh::TriMesh;

use super::tests::{IDENTITY_FRAME as FRAME, box_mesh};

const W: f64 = 0.004;
const L: f64 = 0.05;
/// Where the rod's foot segment ends.
const S: f64 = 0.012;

fn plate() -> TriMesh {
    box_mesh(DVec3::new(-0.02, -0.1, -0.1), DVec3::new(0.0, 0.1, 0.1))
}

/// A closed square rod (|y|, |z| ≤ W) along x from −p to L, its sides split at x = S into a
/// foot segment and an upper segment.
fn segmented_rod(p: f64) -> TriMesh {
    let ring = |x: f64| {
        [
            DVec3::new(x, -W, -W),
            DVec3::new(x, W, -W),
            DVec3::new(x, W, W),
            DVec3::new(x, -W, W),
        ]
    };
    let mut v = Vec::new();
    for x in [-p, S, L] {
        v.extend(ring(x));
    }
    let mut t = Vec::new();
    for seg in 0..2u32 {
        for i in 0..4u32 {
            let (a, b) = (4 * seg + i, 4 * seg + (i + 1) % 4);
            t.push([a, b, b + 4]);
            t.push([a, b + 4, a + 4]);
        }
    }
    t.push([0, 2, 1]);
    t.push([0, 3, 2]);
    t.push([8, 9, 10]);
    t.push([8, 10, 11]);
    TriMesh::new(v, t).unwrap()
}

fn bones<'a>(plate: &'a TriMesh, rod: &'a TriMesh) -> JointBones<'a> {
    JointBones {
        proximal_mesh: plate,
        proximal_frame: FRAME,
        distal_mesh: rod,
        distal_frame: FRAME,
    }
}

/// The rod 1 mm into the plate. Closed form: the touching distal triangles are the foot
/// segment's sides, whose vertices lie r_n = √(p² + 2W²) (foot) to r_f = √(S² + 2W²) from the
/// centre; the triangles within ⌈1.05·r_f⌉ mm are left out (the foot segment's 8 and the foot
/// cap's 2; the plate's are all farther), so the neutral pose is free. The articular vertices are
/// the 4 foot corners (within 1.5·r_n; the corners at S are farther), each p from the plate, so
/// d₀ = p. A long-axis rotation keeps them at x = −p (d̄ = p: viable, and the upper segment stays
/// above the plate); a tilt θ of 30° or more puts them at −p·cos θ ∓ W·sin θ with W·sin θ > p·cos θ,
/// so d̄ = W·sin θ ≥ 2 mm > 1.07·p, or the upper segment crosses the plate: on the 30° grid
/// exactly the 13 poses (0, 0, c) are viable.
#[test]
fn default_articulates_a_rod_standing_into_a_plate_as_in_closed_form() {
    let p = 0.001;
    let (plate, rod) = (plate(), segmented_rod(p));
    let b = bones(&plate, &rod);
    let c = neutral_contact(&b).unwrap().expect("the rod touches");
    assert!(c.contact_pairs > 0);
    assert!(
        (c.nearest - (p * p + 2.0 * W * W).sqrt()).abs() < 1e-15,
        "{c:?}"
    );
    assert!(
        (c.farthest - (S * S + 2.0 * W * W).sqrt()).abs() < 1e-15,
        "{c:?}"
    );

    let (joint, applied) = prepare_default(&b, AutoOptions::default()).unwrap();
    let DefaultApplied::Articulated(a) = applied else {
        panic!("{applied:?}");
    };
    assert_eq!(a.contact, c);
    assert_eq!(a.ignore_within, 0.014); // ⌈1.05 × 13.27 mm⌉
    assert_eq!(a.ignored_triangles, [0, 10]);
    assert!((a.articular_radius - 1.5 * c.nearest).abs() < 1e-15);
    assert!(!joint.penetrates(&DMat3::IDENTITY));
    let crit = joint.articular().expect("criterion");
    assert_eq!(crit.vertices.len(), 4);
    assert!(crit.vertices.iter().all(|v| v.x == -p));
    assert!(
        (crit.neutral_mean - p).abs() < 1e-9,
        "{}",
        crit.neutral_mean
    );
    assert!(joint.translation_search().is_none());
    assert!(applied.describe().contains("contact zone"));
    assert_eq!(applied.name(), "contact_zone_articular");

    let map = map_rom(
        &joint,
        &RomGrid::with_step(30.0).unwrap(),
        MapOptions::default(),
    );
    assert_eq!(map.summary.poses, 13 * 7 * 13);
    assert_eq!(map.summary.viable, 13, "{:?}", map.summary);
    for pose in map.viable_poses() {
        assert_eq!((pose.flexion_deg, pose.abduction_deg), (0.0, 0.0));
    }
    assert_eq!(map.summary.neutral_viable, Some(true));
    assert_eq!(map.summary.connected.unwrap().poses, 13);
}

/// A rod clear of the plate keeps the plain interpenetration test; a rod touching along its
/// whole length (one segment) is refused, and the error says where the bones touch and what to
/// set.
#[test]
fn default_keeps_free_joints_and_refuses_bones_overlapping_as_wholes() {
    let plate = plate();
    let free = segmented_rod(-0.001);
    let (joint, applied) = prepare_default(&bones(&plate, &free), AutoOptions::default()).unwrap();
    assert_eq!(applied, DefaultApplied::FreeAtNeutral);
    assert!(joint.articular().is_none() && joint.translation_search().is_none());
    assert!(applied.describe().contains("free at neutral"));
    assert_eq!(neutral_contact(&bones(&plate, &free)).unwrap(), None);

    let whole = box_mesh(DVec3::new(-0.001, -W, -W), DVec3::new(L, W, W));
    let e = prepare_default(&bones(&plate, &whole), AutoOptions::default()).unwrap_err();
    let RomError::NoDefault { contact_pairs, .. } = &e else {
        panic!("{e}");
    };
    assert!(*contact_pairs > 0);
    let m = e.to_string();
    assert!(
        m.contains("touch at the neutral pose")
            && m.contains("joint frames")
            && m.contains("ignore_within"),
        "{m}"
    );
    for bad in [
        AutoOptions {
            ignore_factor: 0.5,
            ..AutoOptions::default()
        },
        AutoOptions {
            radius_factor: f64::NAN,
            ..AutoOptions::default()
        },
    ] {
        assert!(prepare_default(&bones(&plate, &free), bad).is_err());
    }
}

/// A default map that finds no viable pose (here: a grid of tilts only) says that the default
/// was applied and what to set instead.
#[test]
fn an_empty_default_map_says_what_was_tried_and_what_to_set() {
    let (plate, rod) = (plate(), segmented_rod(0.001));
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
        ignored_triangles: [0, 10],
        proximal_frame: FRAME,
        default: Some(applied),
    };
    let m = no_viable_advice(&prepared);
    assert!(
        m.contains("found no viable pose either")
            && m.contains("translations")
            && m.contains("ignore_within"),
        "{m}"
    );
}
