//! Synthetic joints whose viable sets are known in closed form.

use glam::{DMat3, DVec3};

use super::*;
use crate::geometry::acs::AnatomicalFrame;
use crate::geometry::mesh::TriMesh;

pub(super) const IDENTITY_FRAME: AnatomicalFrame = AnatomicalFrame {
    origin: DVec3::ZERO,
    rotation: DMat3::IDENTITY,
};

/// Closed box [lo, hi] (outward triangles).
pub(super) fn box_mesh(lo: DVec3, hi: DVec3) -> TriMesh {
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

/// Closed cylinder along +x from x = a to x = b, radius rho, `n` sides.
fn cylinder_x(a: f64, b: f64, rho: f64, n: u32) -> TriMesh {
    let mut v = Vec::new();
    for end in [a, b] {
        for i in 0..n {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            v.push(DVec3::new(end, rho * t.cos(), rho * t.sin()));
        }
    }
    v.push(DVec3::new(a, 0.0, 0.0));
    v.push(DVec3::new(b, 0.0, 0.0));
    let (ca, cb) = (2 * n, 2 * n + 1);
    let mut t = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        t.push([i, j, n + j]);
        t.push([i, n + j, n + i]);
        t.push([ca, j, i]);
        t.push([cb, n + i, n + j]);
    }
    TriMesh::new(v, t).unwrap()
}

/// Open conical surface (pyramid with `n` faces) of apex 0, axis +x, half-angle `beta`
/// (to the face edges), slant radii r1..r2.
fn cone_surface(beta: f64, r1: f64, r2: f64, n: u32) -> (TriMesh, Vec<DVec3>) {
    let mut v = Vec::new();
    let mut dirs = Vec::new();
    for i in 0..n {
        let t = std::f64::consts::TAU * i as f64 / n as f64;
        let d = DVec3::new(beta.cos(), beta.sin() * t.cos(), beta.sin() * t.sin());
        dirs.push(d);
    }
    for r in [r1, r2] {
        for d in &dirs {
            v.push(*d * r);
        }
    }
    let mut t = Vec::new();
    let mut normals = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        t.push([i, j, n + j]);
        t.push([i, n + j, n + i]);
        // inward face plane through the apex: cavity side has n·x < 0 … choose outward normal
        let nrm = dirs[i as usize].cross(dirs[j as usize]).normalize();
        let nrm = if nrm.dot(DVec3::X) > 0.0 { -nrm } else { nrm };
        normals.push(nrm);
    }
    (TriMesh::new(v, t).unwrap(), normals)
}

fn joint(prox: &TriMesh, dist: &TriMesh, articular: Option<&ArticularSpec>) -> RomJoint {
    RomJoint::new(
        &JointBones {
            proximal_mesh: prox,
            proximal_frame: IDENTITY_FRAME,
            distal_mesh: dist,
            distal_frame: IDENTITY_FRAME,
        },
        articular,
    )
    .unwrap()
}

/// (a) Hinge with a bony stop: a rod (box x ∈ [0.2, 1], |y|, |z| ≤ w) rotating about the joint
/// centre beside a proximal block {x ≤ c} (|y|, |z| ≤ 5). The rod's corners are its extreme
/// points, so it hits the block iff min over corners of (R·corner)ₓ ≤ c. In pure flexion the
/// stop angle is θ = acos(c/√(1+w²)) − atan(w) (solution of cos θ − w sin θ = c).
#[test]
fn hinge_with_bony_stops_matches_closed_form() {
    let (w, c) = (0.01, -0.5);
    let rod = box_mesh(DVec3::new(0.2, -w, -w), DVec3::new(1.0, w, w));
    let block = box_mesh(DVec3::new(-3.0, -5.0, -5.0), DVec3::new(c, 5.0, 5.0));
    let j = joint(&block, &rod, None);
    let theta = (c / (1.0 + w * w).sqrt()).acos().to_degrees() - w.atan().to_degrees();
    assert!((theta - 119.4).abs() < 0.5, "theta {theta}");

    // 1-DOF sweep at 5°: viable flexion set = |flexion| ≤ θ at the grid resolution
    let fe = AxisRange::new("flexion", -180.0, 180.0, 5.0).unwrap();
    let zero = AxisRange::new("zero", 0.0, 0.0, 5.0).unwrap();
    let grid = RomGrid::new(fe, zero, zero).unwrap();
    let m = map_rom(&j, &grid, MapOptions::default());
    for (i, v) in m.viable().iter().enumerate() {
        let f = grid.pose(i).flexion_deg;
        assert_eq!(*v, f.abs() <= theta, "flexion {f}");
    }
    let e = m.summary.extremes.unwrap();
    assert_eq!((e.flexion.min_deg, e.flexion.max_deg), (-115.0, 115.0));
    assert_eq!(m.summary.viable, 47);
    // one blob around neutral: the connected region is the whole viable set
    let region = m.summary.connected.unwrap();
    assert!(region.seed_is_neutral);
    assert_eq!((region.poses, region.extremes), (47, e));
    assert_eq!(region.wraps, [true, false, false]);

    // full 3-D grid at 15°: every pose against the corner rule
    let grid = RomGrid::with_step(15.0).unwrap();
    let m = map_rom(&j, &grid, MapOptions::default());
    let corners: Vec<DVec3> = (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { 0.2 } else { 1.0 },
                if i & 2 == 0 { -w } else { w },
                if i & 4 == 0 { -w } else { w },
            )
        })
        .collect();
    let mut checked = 0;
    for (i, v) in m.viable().iter().enumerate() {
        let r = grid.pose(i).rotation();
        let min_x = corners
            .iter()
            .map(|p| (r * *p).x)
            .fold(f64::INFINITY, f64::min);
        if (min_x - c).abs() < 1e-9 {
            continue;
        }
        assert_eq!(*v, min_x > c, "pose {:?}", grid.pose(i));
        checked += 1;
    }
    assert!(checked > grid.len() - 10);
    assert!(m.summary.viable > 1000 && m.summary.viable < grid.len() - 1000);
}

/// (b) Peg in a conical socket: a 24-sided cylinder (x ∈ [a, b], radius ρ) pivoting about the
/// apex of a 32-faced pyramidal socket wall (half-angle β, slant radii 0.05…3). Both convex ⇒
/// the peg avoids the wall iff every peg vertex lies strictly inside every face plane
/// (n_k·R·v < 0); in terms of tilt τ (cos τ = cos(flexion)·cos(abduction)) the peg is free when
/// τ < β − atan(ρ/a) − (facet allowance), whatever the long-axis rotation.
#[test]
fn peg_in_conical_socket_matches_closed_form() {
    let beta = 40f64.to_radians();
    let (a, b, rho) = (0.4, 1.2, 0.05);
    let (socket, normals) = cone_surface(beta, 0.05, 3.0, 32);
    let peg = cylinder_x(a, b, rho, 24);
    let j = joint(&socket, &peg, None);
    // Keep the test short: the flexion/abduction band that matters, LAR every 15°. The band
    // stays below tilt β + atan(ρ/a) = 47.1° (here ≤ acos(cos 40° · cos 25°) = 46.0°): beyond
    // it the peg lies wholly outside the open wall, a pose a per-pose surface test calls free
    // because it cannot see that the peg passed through the wall to get there.
    let grid = RomGrid::new(
        AxisRange::new("flexion", -40.0, 40.0, 5.0).unwrap(),
        AxisRange::new("abduction", -25.0, 25.0, 5.0).unwrap(),
        AxisRange::new("rotation", -180.0, 180.0, 15.0).unwrap(),
    )
    .unwrap();
    let m = map_rom(&j, &grid, MapOptions::default());
    let tau_free = beta - (rho / a).atan();
    let facet = (std::f64::consts::PI / 32.0).cos(); // inscribed pyramid: cone shrinks by < 1°
    let mut exact_checked = 0;
    for (i, v) in m.viable().iter().enumerate() {
        let p = grid.pose(i);
        let r = p.rotation();
        let margin = peg
            .vertices
            .iter()
            .flat_map(|x| normals.iter().map(move |n| n.dot(r * *x)))
            .fold(f64::NEG_INFINITY, f64::max);
        if margin.abs() > 1e-9 {
            assert_eq!(*v, margin < 0.0, "pose {p:?}");
            exact_checked += 1;
        }
        let tau = (p.flexion_deg.to_radians().cos() * p.abduction_deg.to_radians().cos())
            .clamp(-1.0, 1.0)
            .acos();
        // continuous cone rule away from the threshold band (facets, rim)
        let lo = (tau_free.tan() * facet).atan() - 0.5f64.to_radians();
        if tau < lo - 1e-9 {
            assert!(*v, "tilt {} should be free: {p:?}", tau.to_degrees());
        }
        if tau > tau_free + 1e-9 {
            assert!(!*v, "tilt {} should hit: {p:?}", tau.to_degrees());
        }
    }
    assert!(exact_checked > grid.len() - 10);
    // LAR does not matter: each (flexion, abduction) column is all-or-nothing
    let nc = grid.rotation.count();
    for col in m.viable().chunks(nc) {
        assert!(col.iter().all(|x| *x == col[0]));
    }
    let e = m.summary.extremes.unwrap();
    // free tilt ≈ 40° − atan(0.125) = 32.9°: extremes 30° in flexion; abduction reaches the
    // grid's ±25° edge
    assert_eq!((e.flexion.min_deg, e.flexion.max_deg), (-30.0, 30.0));
    assert_eq!((e.abduction.min_deg, e.abduction.max_deg), (-25.0, 25.0));
    assert_eq!((e.rotation.min_deg, e.rotation.max_deg), (-180.0, 180.0));
}

/// Disarticulation: the distal "bone" is a square patch y = 0, x ∈ [0.5, 1.5], z ∈ [−0.5, 0.5]
/// (articular vertices: its 4 corners, mean x = 1) above a proximal plate at y = −g. In flexion φ
/// the corners are at height x·sin φ, so d̄(φ) = g + sin φ while no corner is below the plate;
/// the plate is hit when 1.5·sin φ ≤ −g. With bounds [0.6 g, 3 g]: articulated iff
/// −0.4 g ≤ sin φ ≤ 2 g.
#[test]
fn disarticulation_follows_mean_distance_rule() {
    let g = 0.1;
    let (plate, patch) = plate_and_patch(g);
    let spec = ArticularSpec {
        selection: ArticularSelection::Indices(vec![0, 1, 2, 3]),
        min_ratio: 0.6,
        max_ratio: 3.0,
        slack: 0.0,
        grid_cells: 64,
        proximal_surface: None,
        max_radius: None,
        target: None,
    };
    let j = joint(&plate, &patch, Some(&spec));
    let a = j.articular().unwrap();
    assert!((a.neutral_mean - g).abs() < 1e-9, "d0 {}", a.neutral_mean);
    // mean distance against the closed form (distance to a plane is linear: trilinear exact)
    // below the neutral height a grid cell straddles the plate surface (kink of |d|): looser
    for (deg, tol) in [
        (-3.0f64, 3e-3),
        (-2.0, 3e-3),
        (0.0, 1e-9),
        (4.0, 1e-9),
        (9.0, 1e-9),
        (11.0, 1e-9),
        (20.0, 1e-9),
    ] {
        let r = DMat3::from_rotation_z(deg.to_radians());
        let exact = g + deg.to_radians().sin();
        assert!(
            (a.mean_distance(&r) - exact).abs() < tol,
            "{deg}: {}",
            a.mean_distance(&r)
        );
    }
    let grid = RomGrid::new(
        AxisRange::new("flexion", -10.0, 30.0, 1.0).unwrap(),
        AxisRange::new("abduction", 0.0, 0.0, 1.0).unwrap(),
        AxisRange::new("rotation", 0.0, 0.0, 1.0).unwrap(),
    )
    .unwrap();
    let m = map_rom(&j, &grid, MapOptions::default());
    for (i, v) in m.verdicts.iter().enumerate() {
        let f = grid.pose(i).flexion_deg;
        let s = f.to_radians().sin();
        let expected = if 1.5 * s <= -g {
            // articular check runs first: either rejection is a rejection
            !v.is_viable()
        } else if !(-0.4 * g..=2.0 * g).contains(&s) {
            matches!(v, PoseVerdict::Disarticulated { .. })
        } else {
            v.is_viable()
        };
        assert!(expected, "flexion {f}: {v:?}");
    }
    // viable flexion: sin φ ≥ −0.04 (φ ≥ −2.29°) and sin φ ≤ 0.2 (φ ≤ 11.54°)
    let e = m.summary.extremes.unwrap();
    assert_eq!((e.flexion.min_deg, e.flexion.max_deg), (-2.0, 11.0));
    // without articulation bounds nothing above the plate is rejected
    let j2 = joint(&plate, &patch, None);
    let m2 = map_rom(&j2, &grid, MapOptions::default());
    let e2 = m2.summary.extremes.unwrap();
    assert_eq!((e2.flexion.min_deg, e2.flexion.max_deg), (-3.0, 30.0));
    // Demuth default bound 1.07·d0 leaves only φ with sin φ ≤ 0.007 (and no lower bound)
    let j3 = joint(
        &plate,
        &patch,
        Some(&ArticularSpec::demuth(ArticularSelection::Indices(vec![
            0, 1, 2, 3,
        ]))),
    );
    let m3 = map_rom(&j3, &grid, MapOptions::default());
    let e3 = m3.summary.extremes.unwrap();
    assert_eq!((e3.flexion.min_deg, e3.flexion.max_deg), (-3.0, 0.0));
}

#[test]
fn neutral_proximity_selection_and_errors() {
    let g = 0.1;
    let plate = box_mesh(DVec3::new(-5.0, -g - 0.2, -5.0), DVec3::new(5.0, -g, 5.0));
    let rod = box_mesh(DVec3::new(0.5, 0.0, -0.1), DVec3::new(1.5, 1.0, 0.1));
    // only the 4 bottom vertices (y = 0) are within 0.15 of the plate
    let spec = ArticularSpec::demuth(ArticularSelection::NeutralProximity { max_distance: 0.15 });
    let j = joint(&plate, &rod, Some(&spec));
    let a = j.articular().unwrap();
    assert_eq!(a.vertices.len(), 4);
    assert!((a.neutral_mean - g).abs() < 1e-9);
    assert!((a.upper - 1.07 * g).abs() < 1e-9);
    let bones = JointBones {
        proximal_mesh: &plate,
        proximal_frame: IDENTITY_FRAME,
        distal_mesh: &rod,
        distal_frame: IDENTITY_FRAME,
    };
    let none = ArticularSpec::demuth(ArticularSelection::NeutralProximity { max_distance: 0.01 });
    assert!(matches!(
        RomJoint::new(&bones, Some(&none)),
        Err(RomError::BadArticular { .. })
    ));
    let oob = ArticularSpec::demuth(ArticularSelection::Indices(vec![99]));
    let e = RomJoint::new(&bones, Some(&oob)).unwrap_err().to_string();
    assert!(e.contains("99") && e.contains("8 vertices"), "{e}");
    let mut bad = spec.clone();
    bad.max_ratio = f64::NAN;
    assert!(RomJoint::new(&bones, Some(&bad)).is_err());
    let skew = AnatomicalFrame {
        origin: DVec3::ZERO,
        rotation: DMat3::from_diagonal(DVec3::new(1.0, 1.0, 2.0)),
    };
    let bad_frame = JointBones {
        distal_frame: skew,
        ..bones
    };
    assert!(matches!(
        RomJoint::new(&bad_frame, None),
        Err(RomError::FrameRotation {
            which: "distal",
            ..
        })
    ));
}

#[test]
fn map_is_identical_for_any_thread_count_and_writes_csv() {
    let w = 0.01;
    let rod = box_mesh(DVec3::new(0.2, -w, -w), DVec3::new(1.0, w, w));
    let block = box_mesh(DVec3::new(-3.0, -5.0, -5.0), DVec3::new(-0.5, 5.0, 5.0));
    let j = joint(&block, &rod, None);
    let grid = RomGrid::with_step(20.0).unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| map_rom(&j, &grid, MapOptions::default()))
    };
    let one = run(1);
    let three = run(3);
    assert_eq!(one.verdicts, three.verdicts);
    assert_eq!(one.summary.viable, three.summary.viable);
    // CSV: header + one row per pose, in grid order
    let mut buf = Vec::new();
    one.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "flexion_deg,abduction_deg,rotation_deg,viable");
    assert_eq!(lines.len(), grid.len() + 1);
    assert_eq!(
        lines[1],
        format!("-180,-90,-180,{}", u8::from(one.viable()[0]))
    );
    let ones = lines[1..].iter().filter(|l| l.ends_with(",1")).count();
    assert_eq!(ones, one.summary.viable);
    // JSON summary round trip
    let json = serde_json::to_string(&one.summary).unwrap();
    let back: RomSummary = serde_json::from_str(&json).unwrap();
    assert_eq!(back.viable, one.summary.viable);
    assert!(json.contains("\"poses_per_second\""));
    // volume: Σ cos(b)·Δ³ over viable poses, by hand
    let mut vol = 0.0;
    for (i, v) in one.viable().iter().enumerate() {
        if *v {
            vol += grid.pose(i).abduction_deg.to_radians().cos() * 20f64.powi(3);
        }
    }
    assert!((one.summary.volume_deg3 - vol).abs() < 1e-6 * vol.max(1.0));
    assert!(one.summary.volume_fraction > 0.0 && one.summary.volume_fraction < 1.0);
    let ranges = one.coordinate_ranges().unwrap();
    let e = one.summary.extremes.unwrap();
    assert!((ranges.flexion[1] - e.flexion.max_deg.to_radians()).abs() < 1e-15);
}

#[test]
fn abduction_pole_has_zero_volume_weight_and_unreachable_bones_are_errors() {
    // the proximal box lies within 0.2 of the centre, the rod starts at 0.2: never touches
    let w = 0.01;
    let rod = box_mesh(DVec3::new(0.2, -w, -w), DVec3::new(1.0, w, w));
    let core = box_mesh(DVec3::splat(-0.1), DVec3::splat(0.1));
    let j = joint(&core, &rod, None);
    let grid = RomGrid::new(
        AxisRange::new("flexion", 0.0, 0.0, 5.0).unwrap(),
        AxisRange::new("abduction", 85.0, 90.0, 5.0).unwrap(),
        AxisRange::new("rotation", 0.0, 0.0, 5.0).unwrap(),
    )
    .unwrap();
    let m = map_rom(&j, &grid, MapOptions::default());
    assert_eq!(m.summary.viable, 2);
    assert!((m.summary.volume_deg3 - 85f64.to_radians().cos() * 125.0).abs() < 1e-9);
    assert!((m.summary.volume_fraction - 1.0).abs() < 1e-12);
    let far = box_mesh(DVec3::splat(10.0), DVec3::splat(11.0));
    let bones = JointBones {
        proximal_mesh: &far,
        proximal_frame: IDENTITY_FRAME,
        distal_mesh: &rod,
        distal_frame: IDENTITY_FRAME,
    };
    let e = RomJoint::new(&bones, None).unwrap_err();
    assert!(
        matches!(
            e,
            RomError::BadMesh {
                which: "proximal",
                ..
            }
        ),
        "{e}"
    );
}

/// The square patch of [`disarticulation_follows_mean_distance_rule`] (y = 0, x ∈ [0.5, 1.5],
/// z ∈ [−0.5, 0.5]; articular vertices: its 4 corners) above a plate whose top is y = −g.
fn plate_and_patch(g: f64) -> (TriMesh, TriMesh) {
    let plate = box_mesh(DVec3::new(-5.0, -g - 0.2, -5.0), DVec3::new(5.0, -g, 5.0));
    let patch = TriMesh::new(
        vec![
            DVec3::new(0.5, 0.0, -0.5),
            DVec3::new(1.5, 0.0, -0.5),
            DVec3::new(1.5, 0.0, 0.5),
            DVec3::new(0.5, 0.0, 0.5),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    (plate, patch)
}

/// Closed form of the translation search on the plate and patch. With corner heights
/// yᵢ = (R·xᵢ)_y above the joint centre, the distances are dᵢ = g + yᵢ + t_y (t_x, t_z do not
/// matter), so C(t) = (ȳ + t_y)² + var(y): the unconstrained optimum is t_y = −ȳ clamped to
/// [−h, h]; no interpenetration requires t_y > −(min yᵢ + g), so the constrained optimum is
/// t_c = max(clamp(−ȳ), −(min yᵢ + g)) when that is < h (else no translation is feasible),
/// and d̄ = g + ȳ + t_c. Returns (t_c, d̄, margin of feasibility, height of the lowest corner
/// above the plate at t_c) or None when infeasible.
fn plate_translation_closed_form(r: &DMat3, g: f64, h: f64) -> Option<(f64, f64, f64, f64)> {
    let corners = [
        DVec3::new(0.5, 0.0, -0.5),
        DVec3::new(1.5, 0.0, -0.5),
        DVec3::new(1.5, 0.0, 0.5),
        DVec3::new(0.5, 0.0, 0.5),
    ];
    let y: Vec<f64> = corners.iter().map(|c| (*r * *c).y).collect();
    let mean = y.iter().sum::<f64>() / 4.0;
    let lowest = y.iter().copied().fold(f64::INFINITY, f64::min);
    let floor = -(lowest + g);
    if floor >= h {
        return None;
    }
    let t = (-mean).clamp(-h, h).max(floor);
    Some((t, g + mean + t, h - floor, lowest + g + t))
}

/// Translation search (Demuth et al. 2025) on the plate and patch, against the closed form:
/// in pure flexion φ the viable band widens from φ ∈ [−6°, 1°] (fixed joint centre) to
/// [−12°, 6°]; on a 3-D grid every pose away from a threshold has the predicted verdict and
/// translation; the map is identical with 1 and 2 threads and its CSV carries tx, ty, tz.
#[test]
fn translation_search_matches_closed_form_on_plate_and_patch() {
    let (g, h) = (0.3, 0.1);
    let (plate, patch) = plate_and_patch(g);
    let spec = ArticularSpec {
        selection: ArticularSelection::Indices(vec![0, 1, 2, 3]),
        min_ratio: 0.6,
        max_ratio: 1.07,
        slack: 0.0,
        grid_cells: 128,
        proximal_surface: None,
        max_radius: None,
        target: None,
    };
    let bones = JointBones {
        proximal_mesh: &plate,
        proximal_frame: IDENTITY_FRAME,
        distal_mesh: &patch,
        distal_frame: IDENTITY_FRAME,
    };
    let search = TranslationSearch::new(h).unwrap();
    let j = RomJoint::with_translations(&bones, &spec, search).unwrap();
    let fixed = RomJoint::new(&bones, Some(&spec)).unwrap();
    let a = j.articular().unwrap();
    assert!((a.neutral_mean - g).abs() < 1e-9);
    assert!((a.lower - 0.6 * g).abs() < 1e-12 && (a.upper - 1.07 * g).abs() < 1e-12);

    // 1-DOF flexion sweep at 1°
    let grid = RomGrid::new(
        AxisRange::new("flexion", -25.0, 25.0, 1.0).unwrap(),
        AxisRange::new("abduction", 0.0, 0.0, 1.0).unwrap(),
        AxisRange::new("rotation", 0.0, 0.0, 1.0).unwrap(),
    )
    .unwrap();
    let m = map_rom(&j, &grid, MapOptions::default());
    let m0 = map_rom(&fixed, &grid, MapOptions::default());
    assert!(m0.translations.is_none());
    let e = m.summary.extremes.unwrap();
    assert_eq!((e.flexion.min_deg, e.flexion.max_deg), (-12.0, 6.0));
    let e0 = m0.summary.extremes.unwrap();
    assert_eq!((e0.flexion.min_deg, e0.flexion.max_deg), (-6.0, 1.0));
    let ts = m.translations.as_ref().unwrap();
    for (i, v) in m.verdicts.iter().enumerate() {
        let f = grid.pose(i).flexion_deg;
        let s = f.to_radians().sin();
        // −(g + h)/1.5 = −0.267 (φ = −15.5°): below it no translation in the box lifts the
        // patch's far edge off the plate
        if s < -(g + h) / 1.5 {
            assert_eq!(*v, PoseVerdict::Penetrating, "flexion {f}");
            assert_eq!(ts[i], DVec3::ZERO);
        } else if !(-12.0..=6.0).contains(&f) {
            assert!(
                matches!(v, PoseVerdict::Disarticulated { .. }),
                "flexion {f}: {v:?}"
            );
        } else {
            assert!(v.is_viable(), "flexion {f}: {v:?}");
        }
        if !matches!(v, PoseVerdict::Penetrating) {
            // t = (0, clamp(−sin φ, −h, h), 0), to the search resolution
            let t = ts[i];
            assert_eq!((t.x, t.z), (0.0, 0.0), "flexion {f}");
            assert!(
                (t.y - (-s).clamp(-h, h)).abs() <= search.min_step,
                "flexion {f}: {t}"
            );
        }
    }
    assert_eq!(m.summary.translation_half_width, Some(h));
    let max_t = m.summary.max_viable_translation.unwrap();
    assert!(max_t <= h + 1e-12 && max_t > 0.9 * h, "{max_t}");

    // 3-D grid: every pose away from a threshold against the closed form
    let grid = RomGrid::new(
        AxisRange::new("flexion", -24.0, 24.0, 4.0).unwrap(),
        AxisRange::new("abduction", -30.0, 30.0, 10.0).unwrap(),
        AxisRange::new("rotation", -30.0, 30.0, 10.0).unwrap(),
    )
    .unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| map_rom(&j, &grid, MapOptions::default()))
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one.verdicts, two.verdicts);
    assert_eq!(one.translations, two.translations);
    let ts = one.translations.as_ref().unwrap();
    let tol = search.min_step + 1e-6;
    // distance-grid cell: half-width (reach of the corners + of the box) · 128/126, / 64
    let reach = 1.5f64.hypot(0.5) + search.reach();
    let cell = 2.0 * reach * 128.0 / 126.0 / 128.0;
    let (mut checked, mut kinds) = (0, [0usize; 3]);
    for (i, v) in one.verdicts.iter().enumerate() {
        let p = grid.pose(i);
        match plate_translation_closed_form(&p.rotation(), g, h) {
            None => {
                assert_eq!(*v, PoseVerdict::Penetrating, "{p:?}");
                kinds[0] += 1;
                checked += 1;
            }
            Some((t, d, feasible_margin, clearance)) => {
                // the distance grid is exact (a linear field) only more than a cell above the
                // plate: a cell straddling the plate's top interpolates across the kink of |d|
                if feasible_margin < tol
                    || clearance < 2.0 * cell
                    || (d - a.lower).abs() < tol
                    || (d - a.upper).abs() < tol
                {
                    continue;
                }
                let viable = d >= a.lower && d <= a.upper;
                assert_eq!(v.is_viable(), viable, "{p:?}: {v:?}, closed form d̄ {d}");
                assert!(
                    (ts[i].y - t).abs() <= search.min_step,
                    "{p:?}: {} vs {t}",
                    ts[i]
                );
                assert_eq!((ts[i].x, ts[i].z), (0.0, 0.0), "{p:?}");
                kinds[if viable { 1 } else { 2 }] += 1;
                checked += 1;
            }
        }
    }
    assert!(checked > grid.len() * 4 / 5, "{checked} of {}", grid.len());
    assert!(kinds.iter().all(|k| *k > 20), "{kinds:?}");

    // CSV with the translation columns
    let mut buf = Vec::new();
    one.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "flexion_deg,abduction_deg,rotation_deg,viable,tx_m,ty_m,tz_m"
    );
    assert_eq!(lines.len(), grid.len() + 1);
    for (line, t) in lines[1..].iter().zip(ts) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 7);
        assert_eq!([f[4], f[5], f[6]], t.to_array());
    }
}

#[test]
fn translation_search_needs_valid_settings() {
    let (plate, patch) = plate_and_patch(0.3);
    let bones = JointBones {
        proximal_mesh: &plate,
        proximal_frame: IDENTITY_FRAME,
        distal_mesh: &patch,
        distal_frame: IDENTITY_FRAME,
    };
    let spec = ArticularSpec::demuth(ArticularSelection::Indices(vec![0, 1, 2, 3]));
    let bad = TranslationSearch {
        half_width: -1.0,
        ..TranslationSearch::new(0.1).unwrap()
    };
    let e = RomJoint::with_translations(&bones, &spec, bad).unwrap_err();
    assert!(matches!(e, RomError::BadTranslation { .. }), "{e}");
    assert!(e.to_string().contains("half_width"), "{e}");
}

/// The articular distances are measured to `proximal_surface` when given (here a plate 2g below
/// the patch), not to the collision mesh (a plate g below).
#[test]
fn articular_distances_use_the_given_proximal_surface() {
    let g = 0.1;
    let (plate, patch) = plate_and_patch(g);
    let (deeper, _) = plate_and_patch(2.0 * g);
    let bones = JointBones {
        proximal_mesh: &plate,
        proximal_frame: IDENTITY_FRAME,
        distal_mesh: &patch,
        distal_frame: IDENTITY_FRAME,
    };
    let mut spec = ArticularSpec::demuth(ArticularSelection::Indices(vec![0, 1, 2, 3]));
    let own = RomJoint::new(&bones, Some(&spec)).unwrap();
    assert!((own.articular().unwrap().neutral_mean - g).abs() < 1e-9);
    spec.proximal_surface = Some(deeper);
    let other = RomJoint::new(&bones, Some(&spec)).unwrap();
    assert!((other.articular().unwrap().neutral_mean - 2.0 * g).abs() < 1e-9);
    // collision is still against the plate g below: flexion by −5° puts the far corners under it
    let r = DMat3::from_rotation_z((-5f64).to_radians());
    assert_eq!(other.classify(&r), PoseVerdict::Penetrating);
}

#[test]
fn articular_target_and_radius_set_the_bounds_and_the_vertices() {
    // Plate top at y = −g, patch corners at x = 0.5 and 1.5: rotating by φ about z lifts a
    // corner at x by x·sin φ, so d̄ = g + x̄·sin φ.
    let g = 0.1;
    let (plate, patch) = plate_and_patch(g);
    let grid = RomGrid::new(
        AxisRange::new("flexion", -10.0, 30.0, 1.0).unwrap(),
        AxisRange::new("abduction", 0.0, 0.0, 1.0).unwrap(),
        AxisRange::new("rotation", 0.0, 0.0, 1.0).unwrap(),
    )
    .unwrap();
    // Demuth's target d_t = 0.2 instead of d₀ = 0.1: d̄ ≤ 1.07·0.2 ⇔ sin φ ≤ 0.114 (φ ≤ 6.55°);
    // with d₀ the map ends at 0° (see disarticulation_follows_mean_distance_rule).
    let mut spec = ArticularSpec::demuth(ArticularSelection::Indices(vec![0, 1, 2, 3]));
    spec.target = Some(0.2);
    let j = joint(&plate, &patch, Some(&spec));
    let a = j.articular().unwrap();
    assert!((a.neutral_mean - g).abs() < 1e-9);
    assert!((a.target - 0.2).abs() < 1e-12);
    assert!((a.upper - 1.07 * 0.2).abs() < 1e-12);
    // the translation cost aims at d_t: C(0) = (g − d_t)² at the neutral pose (no variance)
    assert!((a.cost(&DMat3::IDENTITY, DVec3::ZERO) - 0.01).abs() < 1e-9);
    let e = map_rom(&j, &grid, MapOptions::default())
        .summary
        .extremes
        .unwrap();
    assert_eq!((e.flexion.min_deg, e.flexion.max_deg), (-3.0, 6.0));
    // max_radius keeps the two corners at |x| = 0.707 (not those at 1.58): x̄ = 0.5, so
    // d̄ ≤ 1.07·g ⇔ sin φ ≤ 0.014 (φ ≤ 0.80°)
    let mut near = ArticularSpec::demuth(ArticularSelection::Indices(vec![0, 1, 2, 3]));
    near.max_radius = Some(1.2);
    let j = joint(&plate, &patch, Some(&near));
    assert_eq!(j.articular().unwrap().vertices.len(), 2);
    // and d_t = 0.2 with them: sin φ ≤ 0.228 (φ ≤ 13.2°)
    near.target = Some(0.2);
    let e = map_rom(
        &joint(&plate, &patch, Some(&near)),
        &grid,
        MapOptions::default(),
    )
    .summary
    .extremes
    .unwrap();
    assert_eq!((e.flexion.min_deg, e.flexion.max_deg), (-3.0, 13.0));
    // bad values are errors naming the setting
    let bones = JointBones {
        proximal_mesh: &plate,
        proximal_frame: IDENTITY_FRAME,
        distal_mesh: &patch,
        distal_frame: IDENTITY_FRAME,
    };
    for (r, t) in [(Some(0.0), None), (None, Some(-1.0)), (Some(0.1), None)] {
        let mut bad = ArticularSpec::demuth(ArticularSelection::Indices(vec![0, 1, 2, 3]));
        bad.max_radius = r;
        bad.target = t;
        assert!(matches!(
            RomJoint::new(&bones, Some(&bad)),
            Err(RomError::BadArticular { .. })
        ));
    }
}

#[test]
fn contacts_list_the_touching_triangles() {
    // the plate's top at y = −g; the patch tilted by −10° dips its far edge below it
    let g = 0.1;
    let (plate, patch) = plate_and_patch(g);
    let j = joint(&plate, &patch, None);
    assert!(j.contacts(&DMat3::IDENTITY).is_empty());
    let r = DMat3::from_rotation_z((-10.0f64).to_radians());
    let c = j.contacts(&r);
    assert!(j.penetrates(&r));
    assert!(!c.is_empty());
    for (p, d) in &c {
        // the plate's top triangles and the patch's triangles, all below y = −g somewhere
        assert!(p.iter().any(|v| (v.y + g).abs() < 1e-12));
        assert!(d.iter().any(|v| v.y < -g));
    }
}
