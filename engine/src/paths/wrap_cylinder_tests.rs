//! Tests of `wrap_cylinder.rs`.

use super::*;
use crate::paths::wrap::Axis;
use proptest::prelude::*;

const UNIT10: WrapCylinder = WrapCylinder {
    radius: 1.0,
    length: 10.0,
};

fn side(s: &str) -> WrapSide {
    WrapSide::parse(s).unwrap_or(WrapSide::All)
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} vs {b} (diff {:e})",
        a - b
    );
}

fn close3(a: DVec3, b: [f64; 3], tol: f64, what: &str) {
    for i in 0..3 {
        close(a[i], b[i], tol, what);
    }
}

#[test]
fn planar_closed_form() {
    // p1 = (2,0,0), p2 = (−2,0,0) round a unit cylinder: tangent lines √3, arc π/3.
    let p1 = DVec3::new(2.0, 0.0, 0.0);
    let p2 = DVec3::new(-2.0, 1e-15, 0.0);
    for w in [
        wrap_cylinder_geodesic(p1, p2, &UNIT10, WrapSide::All),
        wrap_cylinder_opensim(p1, p2, &UNIT10, WrapSide::All, None, true),
    ] {
        assert!(w.is_wrapped());
        close(w.wrap_length, std::f64::consts::PI / 3.0, 1e-9, "arc");
    }
    // Helix closed form: same plan view, Δz = 1 over the planar length H = 2√3 + π/3.
    let p2 = DVec3::new(-2.0, 1e-15, 1.0);
    let w = wrap_cylinder_geodesic(p1, p2, &UNIT10, WrapSide::All);
    let h = 2.0 * 3f64.sqrt() + std::f64::consts::PI / 3.0;
    close(w.path_length(p1, p2), h.hypot(1.0), 1e-12, "helix length");
}

// Source: docs/algorithms.md §A4 / testWrapCylinder.cpp "Perpendicular 1" and "Perpendicular 2".
const PERP1_R1: [f64; 3] = [0.0505759009075089, 0.998720220205536, 0.0];
const PERP1_R2: [f64; 3] = [0.0, 1.0, 0.0];
const PERP1_ARC: f64 = 0.0505974872969326;
const PERP2_R1: [f64; 3] = [0.911437827766147, 0.411437827766148, 0.0];
const PERP2_R2: [f64; 3] = [0.441911556159668, 0.897058624913969, 0.0];
const PERP2_ARC: f64 = 0.689036814042993;
// Source: osim_wrap_oracles.json "cyl_axial_visEnabled" (= visDisabled), OpenSim 4.6.
const AXIAL_L: f64 = 6.1746673715100355;
const AXIAL_R1: [f64; 3] = [0.9114378277661475, 0.4114378277661476, 0.020829779486826183];
const AXIAL_R2: [f64; 3] = [0.4419115561596676, 0.8970586249139691, 0.1623408200235641];
const AXIAL_WRAP: f64 = 0.7034181584948658;
// Source: osim_wrap_oracles.json "cyl_axial_exact_geodesic".
const GEO_L: f64 = 6.174647808595598;
const GEO_R1: [f64; 3] = [0.9114378277661477, 0.4114378277661477, 0.024177595292099174];
const GEO_R2: [f64; 3] = [0.4419115561596676, 0.8970586249139691, 0.16068991931224896];
const GEO_WRAP: f64 = 0.7024296019644247;
// Source: osim_wrap_oracles.json "cyl_axial_quad+y_nointersect" / "…quad-y…".
const QPY_L: f64 = 7.247217254623288;
const QPY_R1: [f64; 3] = [0.9114378277661475, 0.4114378277661476, -0.12534688748354306];
const QPY_R2: [f64; 3] = [-0.869909083394701, 0.49321211119293434, 0.4060797258595432];
const QPY_WRAP: f64 = 2.2650085410098595;
const QMY_L: f64 = 4.205948168962618;

#[test]
fn opensim_perpendicular_test_vectors() {
    for refine in [false, true] {
        let p1 = DVec3::new(2.0, 0.9, 0.0);
        let p2 = DVec3::new(-2.0, 1.0, 0.0);
        let w = wrap_cylinder_opensim(p1, p2, &UNIT10, WrapSide::All, None, refine);
        assert_eq!(w.status, WrapStatus::MandatoryWrap);
        close3(w.r1, PERP1_R1, 1e-9, "perp1 r1");
        close3(w.r2, PERP1_R2, 1e-9, "perp1 r2");
        close(w.wrap_length, PERP1_ARC, 1e-9, "perp1 arc");
        let p1 = DVec3::new(2.0, -2.0, 0.0);
        let p2 = DVec3::new(-2.0, 2.1, 0.0);
        let w = wrap_cylinder_opensim(p1, p2, &UNIT10, WrapSide::All, None, refine);
        close3(w.r1, PERP2_R1, 1e-9, "perp2 r1");
        close3(w.r2, PERP2_R2, 1e-9, "perp2 r2");
        close(w.wrap_length, PERP2_ARC, 1e-9, "perp2 arc");
    }
    // The geodesic gives the same planar answers.
    let p1 = DVec3::new(2.0, -2.0, 0.0);
    let p2 = DVec3::new(-2.0, 2.1, 0.0);
    let w = wrap_cylinder_geodesic(p1, p2, &UNIT10, WrapSide::All);
    close3(w.r1, PERP2_R1, 1e-9, "geo perp2 r1");
    close3(w.r2, PERP2_R2, 1e-9, "geo perp2 r2");
    close(w.wrap_length, PERP2_ARC, 1e-9, "geo perp2 arc");
    let p1 = DVec3::new(2.0, 0.9, 0.0);
    let p2 = DVec3::new(-2.0, 1.0, 0.0);
    let w = wrap_cylinder_geodesic(p1, p2, &UNIT10, WrapSide::All);
    close3(w.r1, PERP1_R1, 1e-9, "geo perp1 r1");
    close3(w.r2, PERP1_R2, 1e-9, "geo perp1 r2");
    close(w.wrap_length, PERP1_ARC, 1e-9, "geo perp1 arc");
}

#[test]
fn opensim_axial_oracle() {
    let p1 = DVec3::new(2.0, -2.0, -0.5);
    let p2 = DVec3::new(-2.0, 2.1, 0.7);
    for s in [WrapSide::All, side("+x")] {
        let w = wrap_cylinder_opensim(p1, p2, &UNIT10, s, None, false);
        close(w.path_length(p1, p2), AXIAL_L, 1e-6, "axial L");
        close3(w.r1, AXIAL_R1, 1e-6, "axial r1");
        close3(w.r2, AXIAL_R2, 1e-6, "axial r2");
        close(w.wrap_length, AXIAL_WRAP, 1e-6, "axial wrap");
    }
    // With the refinement (multi-wrap paths in OpenSim) the tangent points move towards
    // the exact helix; the length stays within 1e-4 of both.
    let w = wrap_cylinder_opensim(p1, p2, &UNIT10, WrapSide::All, None, true);
    let l = w.path_length(p1, p2);
    assert!(
        (l - AXIAL_L).abs() < 1e-4 && (l - GEO_L).abs() < 1e-4,
        "refined L {l}"
    );
}

/// OpenSim 4.6 (Python API), recorded 2026-12-15: a PathActuator between these two points
/// (the Rajagopal gasmed_r ends at random pose 0, in the frame of GasMed_at_shank_r) over
/// a cylinder of radius 0.055 m, length 1 m, quadrant −y, plus a second PathWrap that never
/// touches the path (so OpenSim refines the tangency). OpenSim's tangent heights and length:
const RAJAGOPAL_P1: DVec3 = DVec3::new(
    0.09942835643478944,
    -0.016115165518284767,
    0.00035237036528482,
);
const RAJAGOPAL_P2: DVec3 = DVec3::new(
    -0.30796201161172243,
    -0.016534674632457915,
    0.04088587837041001,
);
const OPENSIM_REFINED_Z: [f64; 2] = [0.0085395, 0.0114793];
const OPENSIM_REFINED_L: f64 = 0.419651156437;
/// The same without the second PathWrap (no refinement): OpenSim's heights and length.
const OPENSIM_SINGLE_Z: [f64; 2] = [0.00784722, 0.01072648];
const OPENSIM_SINGLE_L: f64 = 0.419654763198;

#[test]
fn refinement_reproduces_opensim() {
    let cyl = WrapCylinder {
        radius: 0.055,
        length: 1.0,
    };
    let (p1, p2) = (RAJAGOPAL_P1, RAJAGOPAL_P2);
    let single = wrap_cylinder_opensim(p1, p2, &cyl, side("-y"), None, false);
    close(single.r1.z, OPENSIM_SINGLE_Z[0], 1e-8, "single r1.z");
    close(single.r2.z, OPENSIM_SINGLE_Z[1], 1e-8, "single r2.z");
    close(
        single.path_length(p1, p2),
        OPENSIM_SINGLE_L,
        1e-11,
        "single L",
    );
    let refined = wrap_cylinder_opensim(p1, p2, &cyl, side("-y"), None, true);
    // Plane positions are kept; the heights are OpenSim's (recorded to 7 decimals).
    close(
        refined.r1.truncate().distance(single.r1.truncate()),
        0.0,
        1e-15,
        "r1 xy",
    );
    close(refined.r1.z, OPENSIM_REFINED_Z[0], 6e-8, "refined r1.z");
    close(refined.r2.z, OPENSIM_REFINED_Z[1], 6e-8, "refined r2.z");
    close(
        refined.path_length(p1, p2),
        OPENSIM_REFINED_L,
        1e-11,
        "refined L",
    );
    // And the refinement shortens the path, as tangency should.
    assert!(refined.path_length(p1, p2) < single.path_length(p1, p2));
}

#[test]
fn geodesic_axial_exact_helix() {
    let p1 = DVec3::new(2.0, -2.0, -0.5);
    let p2 = DVec3::new(-2.0, 2.1, 0.7);
    let w = wrap_cylinder_geodesic(p1, p2, &UNIT10, WrapSide::All);
    close(w.path_length(p1, p2), GEO_L, 1e-9, "helix L");
    close3(w.r1, GEO_R1, 1e-9, "helix r1");
    close3(w.r2, GEO_R2, 1e-9, "helix r2");
    close(w.wrap_length, GEO_WRAP, 1e-9, "helix wrap");
    // OpenSim's heuristic is longer than the geodesic.
    assert!(AXIAL_L > w.path_length(p1, p2));
    for p in &w.surface_points {
        close(
            p.truncate().length(),
            1.0,
            1e-12,
            "display point on cylinder",
        );
    }
}

#[test]
fn opensim_quadrant_no_intersection() {
    let p1 = DVec3::new(2.0, -2.0, -0.5);
    let p2 = DVec3::new(-2.0, -1.5, 0.7);
    let w = wrap_cylinder_opensim(p1, p2, &UNIT10, side("+y"), None, false);
    assert_eq!(w.status, WrapStatus::Wrapped);
    close(w.path_length(p1, p2), QPY_L, 1e-6, "+y L");
    close3(w.r1, QPY_R1, 1e-6, "+y r1");
    close3(w.r2, QPY_R2, 1e-6, "+y r2");
    close(w.wrap_length, QPY_WRAP, 1e-6, "+y wrap");
    let w = wrap_cylinder_opensim(p1, p2, &UNIT10, side("-y"), None, false);
    assert_eq!(w.status, WrapStatus::NoWrap);
    close(w.path_length(p1, p2), QMY_L, 1e-9, "-y L");
    // The geodesic with a +y side also goes round the +y side, and is shorter.
    let g = wrap_cylinder_geodesic(p1, p2, &UNIT10, side("+y"));
    assert_eq!(g.status, WrapStatus::Wrapped);
    assert!(g.r1.y > -1.0 && g.path_length(p1, p2) <= QPY_L + 1e-12);
    let g = wrap_cylinder_geodesic(p1, p2, &UNIT10, side("-y"));
    assert_eq!(g.status, WrapStatus::NoWrap);
}

/// OpenSim 4.6 (Python API, "version 4.6-2026-06-22-85aaf64"), recorded 2026-12-15: a
/// PathActuator between two ground points over one WrapCylinder on ground (identity pose,
/// R = 0.038 m, length 0.5 m, quadrant +x, single PathWrap): getLength, the current path's
/// tangent points and the wrap length of its second PathWrapPoint. Both segments lie on the
/// −x side, so the path wraps the long way round the +x side. The second case is the mirror
/// image (y → −y) of the first, so the true lengths are equal. For the first, the signed
/// angle from r1 to r2 is negative and OpenSim 4.6 (θ = atan2((u×v)·ẑ, u·v), then 2π − θ
/// for a long wrap) takes 2π + |θ|: the short way round plus one full turn (its display
/// points sweep −514°; the mirror's −200°). This port keeps the physical long way round,
/// 2π − |θ| (as OpenSim releases that took θ = acos(û·v̂) did), and does not reproduce the
/// extra turn. Geometry of the Rankin 2016 ostrich R_FMTL over R_FMTIM_FMTL_knee at random
/// pose 3, rounded.
const LONG_NEG: ([f64; 3], [f64; 3], f64, [f64; 3], [f64; 3], f64) = (
    [-0.04, -0.13, -0.1],
    [-0.05, -0.06, -0.05],
    0.545587509431371,
    [0.031751199534501, -0.020877292164462, -0.1],
    [-0.037340253382983, 0.007050211152486, -0.05],
    0.346753999255927,
);
const LONG_POS: ([f64; 3], [f64; 3], f64, [f64; 3], [f64; 3], f64) = (
    [-0.04, 0.13, -0.1],
    [-0.05, 0.06, -0.05],
    0.342225203049956,
    [0.031751199534501, 0.020877292164462, -0.1],
    [-0.037340253382983, -0.007050211152486, -0.05],
    0.143391692874512,
);

#[test]
fn long_wrap_negative_angle_keeps_the_physical_path() {
    let cyl = WrapCylinder {
        radius: 0.038,
        length: 0.5,
    };
    let run = |c: ([f64; 3], [f64; 3], f64, [f64; 3], [f64; 3], f64)| {
        let (p1, p2) = (DVec3::from(c.0), DVec3::from(c.1));
        let w = wrap_cylinder_opensim(p1, p2, &cyl, side("+x"), None, false);
        assert_eq!(w.status, WrapStatus::Wrapped);
        close3(w.r1, c.3, 1e-14, "r1");
        close3(w.r2, c.4, 1e-14, "r2");
        (w.wrap_length, w.path_length(p1, p2))
    };
    // Positive angle: OpenSim's answer, to 1e-14.
    let (wrap_pos, l_pos) = run(LONG_POS);
    close(wrap_pos, LONG_POS.5, 1e-14, "wrap length");
    close(l_pos, LONG_POS.2, 1e-14, "L");
    // Negative angle: the same tangent points as OpenSim, the mirror's (physical) length.
    let (wrap_neg, l_neg) = run(LONG_NEG);
    close(wrap_neg, wrap_pos, 1e-14, "mirror wrap length");
    close(l_neg, l_pos, 1e-14, "mirror L");
    // OpenSim's wrap there is exactly one extra turn: unrolled arc R(2π + |θ|) against
    // ours R(2π − |θ|), with the same Δz = 0.05 m.
    let dz: f64 = 0.05;
    let arc_osim = (LONG_NEG.5 * LONG_NEG.5 - dz * dz).sqrt();
    let arc_ours = (wrap_neg * wrap_neg - dz * dz).sqrt();
    let turn = std::f64::consts::TAU * 0.038;
    close(
        arc_osim - (turn - arc_ours),
        turn,
        1e-12,
        "OpenSim's extra turn",
    );
    // The exact geodesic agrees with the physical long way round.
    let g = |a: [f64; 3], b: [f64; 3]| {
        let (a, b) = (DVec3::from(a), DVec3::from(b));
        wrap_cylinder_geodesic(a, b, &cyl, side("+x")).path_length(a, b)
    };
    close(
        g(LONG_NEG.0, LONG_NEG.1),
        g(LONG_POS.0, LONG_POS.1),
        1e-12,
        "mirror",
    );
}

/// OpenSim 4.6 (Python API, "version 4.6-2026-06-22-85aaf64"): the Rankin 2016 ostrich
/// R_FPD4 over R_FPs_deep_ankle (R = 0.03 m, length 0.2 m, quadrant −x, PathWrap range
/// P6–P8) at random pose 5, as a minimal model: a PathActuator through the ground points
/// P5, P6, P7, P8 (below, the ostrich's points in the cylinder's frame) over that cylinder on
/// ground at identity, plus a second PathWrap over a far sphere (radius 0.01 at (10, 10, 10),
/// never wraps) so that the path is multi-wrap and OpenSim refines tangency. getLength and
/// the current path's tangent points:
/// - range P6–P8: OpenSim wraps P7–P8, L = 0.3422654539994354;
/// - range P6–P7 only: r1.z = −2.454667533072091, r2.z = −5.447559105353183 on the 0.2 m
///   cylinder, wrap length 3.005416236941433, L = 10.947182825653938: the candidate P6–P7
///   is a long wrap whose signed angle r1 → r2 is negative, OpenSim takes 2π + |θ| (the extra
///   turn, see `long_wrap_negative_angle_keeps_the_physical_path`), its spiral leaves r1 the
///   wrong way, and the tangency refinement runs its 100 restarts away from the cylinder
///   (a literal replay of `_make_spiral_path` from the tangent points below reproduces these
///   heights to 1e-13);
/// - single PathWrap, range P6–P7: the preliminary tangent points below, wrap length
///   0.27452048576141275 (2π + |θ|), L = 0.4142393726689113; range P6–P8: P7–P8 again.
///
/// So OpenSim rejects P6–P7 for its own defect, invisible in its final path; this port keeps
/// the physical long way round, its refinement stays on the cylinder and P6–P7 is the
/// shorter candidate (L = 0.24338 m against 0.34227 m): the ostrich R_FPD4 disagreement at
/// random 5, 24, 33, 37 and 42 (ΔL ≤ 0.112 m), same mechanism at each.
#[test]
fn rejected_long_wrap_candidate_diverges_in_opensim_only() {
    const P: [[f64; 3]; 4] = [
        [
            0.019582309996691537,
            0.05717531748127103,
            -0.006667346256895866,
        ],
        [
            -0.0009740515375340869,
            0.03654651615534733,
            -0.005457570934872052,
        ],
        [
            0.055395547723494365,
            0.023520009722743745,
            -0.021981124685915635,
        ],
        [
            0.07508921914839371,
            0.053749086072402044,
            -0.03217689090796291,
        ],
    ];
    let cyl = WrapCylinder {
        radius: 0.03,
        length: 0.2,
    };
    let p = P.map(DVec3::from);
    let straight = |i: usize| (p[i + 1] - p[i]).length();
    let total = |seg: usize, w: &WrapResult| {
        (0..3)
            .map(|i| {
                if i == seg {
                    w.path_length(p[i], p[i + 1])
                } else {
                    straight(i)
                }
            })
            .sum::<f64>()
    };
    // Single wrap: OpenSim's tangent points; its wrap is one extra turn longer than ours.
    let single = wrap_cylinder_opensim(p[1], p[2], &cyl, side("-x"), None, false);
    assert_eq!(single.status, WrapStatus::Wrapped);
    close3(
        single.r1,
        [
            -0.017795731416950865,
            0.024151851757903537,
            -0.005457570934872029,
        ],
        1e-14,
        "single r1",
    );
    close3(
        single.r2,
        [
            0.023929203164010336,
            -0.01809401105160263,
            -0.020777599089793597,
        ],
        1e-14,
        "single r2",
    );
    let dz = single.r2.z - single.r1.z;
    let arc_osim = (0.27452048576141275_f64.powi(2) - dz * dz).sqrt();
    let arc_ours = (single.wrap_length.powi(2) - dz * dz).sqrt();
    let turn = std::f64::consts::TAU * cyl.radius;
    close(arc_osim - (turn - arc_ours), turn, 1e-12, "extra turn");
    close(
        total(1, &single) + (0.27452048576141275 - single.wrap_length),
        0.4142393726689113,
        1e-13,
        "single-wrap L over P6–P7",
    );
    // Multi wrap: our refinement of P6–P7 converges on the cylinder (OpenSim's diverges).
    let w67 = wrap_cylinder_opensim(p[1], p[2], &cyl, side("-x"), None, true);
    assert_eq!(w67.status, WrapStatus::Wrapped);
    for (r, osim) in [
        (w67.r1, -2.454667533072091_f64),
        (w67.r2, -5.447559105353183),
    ] {
        assert!(r.z.abs() <= 0.5 * cyl.length && osim.abs() > 10.0 * cyl.length);
    }
    let w78 = wrap_cylinder_opensim(p[2], p[3], &cyl, side("-x"), None, true);
    assert_eq!(w78.status, WrapStatus::Wrapped);
    // P7–P8 is OpenSim's.
    close(total(2, &w78), 0.3422654539994354, 1e-10, "L over P7–P8");
    // The candidates' length changes: ours prefers P6–P7, OpenSim (10.95 m there) P7–P8.
    let d67 = total(1, &w67) - straight(1) - straight(0) - straight(2);
    let d78 = total(2, &w78) - straight(2) - straight(0) - straight(1);
    assert!(d67 < d78, "{d67} vs {d78}");
    // Refining P6–P7 on the cylinder shortens it (as tangency should), as far as the
    // 0.1° band allows: below the unrefined candidate, above the straight path.
    let u67 = wrap_cylinder_opensim(p[1], p[2], &cyl, side("-x"), None, false);
    let l67 = total(1, &w67);
    assert!(l67 < total(1, &u67) && l67 > straight(0) + straight(1) + straight(2));
}

#[test]
fn opensim_end_caps() {
    // A segment crossing the axis far beyond the cylinder's end: both tangent points are
    // outside ±length/2 → no wrap.
    let p1 = DVec3::new(2.0, -2.0, 8.0);
    let p2 = DVec3::new(-2.0, 2.1, 8.2);
    let w = wrap_cylinder_opensim(p1, p2, &UNIT10, WrapSide::All, None, false);
    assert_eq!(w.status, WrapStatus::NoWrap);
}

#[test]
fn opensim_pin_model_osim_ma2() {
    // Source: oracles/osim_ma2.json "cyl_r0.06_quad-x" (OpenSim 4.6, single PathWrap):
    // cylinder R = 0.06, length 0.3, quadrant −x; origin (−0.05, 0.3, 0.01) on ground,
    // insertion (−0.04, −0.2, −0.01) on a segment rotating about z by q.
    const ROWS: [(f64, f64); 13] = [
        (-90.0, 0.30083217912982646),
        (-75.0, 0.3493168660044536),
        (-60.0, 0.3929311418473786),
        (-45.0, 0.43059457526242884),
        (-30.0, 0.46147475211434363),
        (-15.0, 0.484932322974063),
        (0.0, 0.5015735359885551),
        (15.0, 0.5172694191057102),
        (30.0, 0.5329660706243735),
        (45.0, 0.548663515234939),
        (60.0, 0.5643619057723689),
        (75.0, 0.5800616286046851),
        (90.0, 0.5957635286615881),
    ];
    let cyl = WrapCylinder {
        radius: 0.06,
        length: 0.3,
    };
    let o = DVec3::new(-0.05, 0.3, 0.01);
    let ins = DVec3::new(-0.04, -0.2, -0.01);
    for (deg, l_os) in ROWS {
        let p2 = DQuat::from_rotation_z(deg.to_radians()) * ins;
        let w = wrap_cylinder_opensim(o, p2, &cyl, side("-x"), None, false);
        close(w.path_length(o, p2), l_os, 1e-9, &format!("L at {deg}°"));
    }
}

#[test]
fn mujoco_cylinder_section_b() {
    // Source: docs/algorithms.md §B / oracles/mj_check.json columns deg, L_cyl, r_cyl(−J):
    // cylinder R = 0.06 about z, side site (−0.2, 0, 0) ≙ side −x.
    const ROWS: [(f64, f64, f64); 13] = [
        (-90.0, 0.30083217912982646, -0.19279852364121478),
        (-75.0, 0.3493168660044536, -0.1766811823974012),
        (-60.0, 0.3929311418473786, -0.1558274895993865),
        (-45.0, 0.4305945752624287, -0.13137309605084488),
        (-30.0, 0.46147475211434363, -0.10412825114070648),
        (-15.0, 0.484932322974063, -0.07477718245695328),
        (0.0, 0.5015735317270879, -0.05995228172259198),
        (15.0, 0.5172693815928344, -0.059955134748699276),
        (30.0, 0.5329659452138918, -0.059957739434978716),
        (45.0, 0.548663161331336, -0.059960123779955535),
        (60.0, 0.5643609754992883, -0.059962311945943925),
        (75.0, 0.5800593391636545, -0.059964324872750746),
        (90.0, 0.5957582088863713, -0.059966180779849394),
    ];
    let cyl = WrapCylinder {
        radius: 0.06,
        length: 0.3,
    };
    let o = DVec3::new(-0.05, 0.3, 0.01);
    let ins = DVec3::new(-0.04, -0.2, -0.01);
    let sd = WrapSide::Constrained {
        axis: Axis::X,
        sign: -1,
    };
    for (deg, l_mj, r_mj) in ROWS {
        let p2 = DQuat::from_rotation_z(deg.to_radians()) * ins;
        let w = wrap_cylinder_geodesic(o, p2, &cyl, sd);
        close(w.path_length(o, p2), l_mj, 1e-12, &format!("L at {deg}°"));
        let from = if w.is_wrapped() { w.r2 } else { o };
        let u = (p2 - from).normalize();
        let r = -u.dot(DVec3::Z.cross(p2));
        close(r, r_mj, 1e-10, &format!("r at {deg}°"));
    }
}

#[test]
fn bad_input_does_not_panic() {
    let p = DVec3::new(2.0, 0.0, 0.0);
    let q = DVec3::new(-2.0, 0.1, 0.0);
    for c in [
        WrapCylinder {
            radius: 0.0,
            length: 1.0,
        },
        WrapCylinder {
            radius: 1.0,
            length: -1.0,
        },
        WrapCylinder {
            radius: f64::INFINITY,
            length: 1.0,
        },
    ] {
        assert!(check_cylinder(&c).is_err());
        assert_eq!(
            wrap_cylinder_geodesic(p, q, &c, WrapSide::All).status,
            WrapStatus::NoWrap
        );
        assert_eq!(
            wrap_cylinder_opensim(p, q, &c, WrapSide::All, None, true).status,
            WrapStatus::NoWrap
        );
    }
    assert!(check_cylinder(&UNIT10).is_ok());
    let nan = DVec3::splat(f64::NAN);
    assert_eq!(
        wrap_cylinder_geodesic(nan, q, &UNIT10, WrapSide::All).status,
        WrapStatus::NoWrap
    );
    assert_eq!(
        wrap_cylinder_opensim(p, nan, &UNIT10, side("-x"), None, true).status,
        WrapStatus::NoWrap
    );
    // Segment parallel to the axis, outside: no wrap, no NaN.
    let a = DVec3::new(2.0, 0.0, -1.0);
    let b = DVec3::new(2.0, 0.0, 1.0);
    for s in [WrapSide::All, side("+x"), side("-x")] {
        let w = wrap_cylinder_opensim(a, b, &UNIT10, s, None, true);
        assert!(w.path_length(a, b).is_finite());
    }
}

fn arb_point() -> impl Strategy<Value = DVec3> {
    (-4.0..4.0f64, -4.0..4.0f64, -2.0..2.0f64)
        .prop_map(|(x, y, z)| DVec3::new(x, y, z))
        .prop_filter("outside the cylinder", |p| p.truncate().length() > 1.05)
}

proptest! {
    #[test]
    fn geodesic_properties(p1 in arb_point(), p2 in arb_point(), ax in 0usize..3) {
        let s = match ax {
            0 => WrapSide::All,
            1 => WrapSide::Constrained { axis: Axis::X, sign: -1 },
            _ => WrapSide::Constrained { axis: Axis::Y, sign: 1 },
        };
        let w = wrap_cylinder_geodesic(p1, p2, &UNIT10, s);
        let l = w.path_length(p1, p2);
        prop_assert!(l.is_finite());
        prop_assert!(l >= (p2 - p1).length() - 1e-12);
        if w.is_wrapped() {
            let n1 = w.r1.truncate().extend(0.0);
            prop_assert!((n1.length() - 1.0).abs() < 1e-9);
            prop_assert!((w.r1 - p1).normalize().dot(n1).abs() < 1e-9, "tangent at r1");
            let n2 = w.r2.truncate().extend(0.0);
            prop_assert!((w.r2 - p2).normalize().dot(n2).abs() < 1e-9, "tangent at r2");
            let g = (p1 - w.r1).normalize();
            let h = 1e-6;
            for k in 0..3 {
                let mut e = DVec3::ZERO;
                e[k] = h;
                let wp = wrap_cylinder_geodesic(p1 + e, p2, &UNIT10, s);
                let wm = wrap_cylinder_geodesic(p1 - e, p2, &UNIT10, s);
                if wp.is_wrapped() && wm.is_wrapped()
                    && (wp.wrap_length - wm.wrap_length).abs() < 1e-3 {
                    let fd = (wp.path_length(p1 + e, p2) - wm.path_length(p1 - e, p2)) / (2.0 * h);
                    prop_assert!((fd - g[k]).abs() < 2e-7, "k={} fd={} g={}", k, fd, g[k]);
                }
            }
        }
    }

    #[test]
    fn geodesic_unconstrained_is_continuous(p1 in arb_point(), p2 in arb_point(),
                                            dx in -1.0..1.0f64, dz in -1.0..1.0f64) {
        let d = DVec3::new(dx, 0.5, dz) * 1e-7;
        let f = |p: DVec3| wrap_cylinder_geodesic(p, p2, &UNIT10, WrapSide::All).path_length(p, p2);
        prop_assert!((f(p1 + d) - f(p1)).abs() <= d.length() * (1.0 + 1e-6) + 1e-12);
    }

    #[test]
    fn opensim_is_never_shorter_than_straight(p1 in arb_point(), p2 in arb_point(),
                                              ax in 0usize..3, refine in proptest::bool::ANY) {
        let s = match ax {
            0 => WrapSide::All,
            1 => WrapSide::Constrained { axis: Axis::X, sign: -1 },
            _ => WrapSide::Constrained { axis: Axis::Y, sign: 1 },
        };
        let w = wrap_cylinder_opensim(p1, p2, &UNIT10, s, None, refine);
        let l = w.path_length(p1, p2);
        prop_assert!(l.is_finite());
        if w.is_wrapped() {
            prop_assert!(l >= (p2 - p1).length() - 1e-9);
            // The heuristic is never shorter than the geodesic round the same side
            // (unconstrained case: the same short side).
            if ax == 0 {
                let g = wrap_cylinder_geodesic(p1, p2, &UNIT10, s);
                prop_assert!(l >= g.path_length(p1, p2) - 1e-9);
            }
        }
    }
}

/// A coordinate for the bit-equality tests: mostly ordinary, sometimes a signed zero, a
/// shared value, or not finite.
fn arb_coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => -3.0..3.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(1.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ]
}

fn arb_any_point() -> impl Strategy<Value = DVec3> {
    (arb_coordinate(), arb_coordinate(), arb_coordinate()).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// Bits of a point, with every NaN the same (which NaN an operation gives is not a result).
fn point_bits(p: DVec3) -> [u64; 3] {
    p.to_array().map(|c| {
        if c.is_nan() {
            f64::NAN.to_bits()
        } else {
            c.to_bits()
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// The sample count from sqrt(a² + b²) is OpenSim's ⌊hypot(a, b) / 2 mm⌋ whenever it is
    /// given, lengths at and around whole multiples of 2 mm included.
    #[test]
    fn sample_count_matches_the_floor_of_the_helix_length(
        radius in 1e-3..0.2f64, theta in 0.0..6.3f64, rise in -0.3..0.3f64,
        step in 0u32..200, ulps in -4i64..5, on_step in proptest::bool::ANY,
    ) {
        let mut sp = Spiral::new(
            DVec3::new(radius, 0.0, 0.0),
            DVec3::new(radius * theta.cos(), radius * theta.sin(), rise),
            radius,
            false,
        );
        if on_step {
            // A rise that puts the length a few units in the last place from k · 2 mm.
            let target = f64::from_bits((f64::from(step) * 0.002).to_bits().saturating_add_signed(ulps));
            let arc = sp.radius * sp.theta;
            if target > arc {
                sp = sp.at_heights(0.0, (target * target - arc * arc).sqrt());
            }
        }
        let exact = (sp.length() / 0.002) as usize;
        if let Some(n) = sp.sample_count_away_from_steps() {
            prop_assert_eq!(n, exact, "length {}", sp.length());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// Every rise inside the bounds the refinement keeps for a sample count gives that count
    /// by OpenSim's formula, the bounds themselves included.
    #[test]
    fn kept_rises_keep_the_sample_count(
        radius in 1e-3..0.2f64, theta in 0.0..6.3f64, rise in -0.3..0.3f64,
        share in 0.0..1.0f64, edge in 0usize..3,
    ) {
        let sp = Spiral::new(
            DVec3::new(radius, 0.0, 0.0),
            DVec3::new(radius * theta.cos(), radius * theta.sin(), rise),
            radius,
            false,
        );
        let n = (sp.length() / 0.002) as usize;
        let (lo, hi) = sp.rises_keeping_sample_count(n);
        prop_assert!(lo < hi);
        let rise_sq = match edge {
            0 => lo.max(0.0),
            1 => hi,
            _ => lo.max(0.0) + share * (hi - lo.max(0.0)),
        };
        let moved = sp.at_heights(0.0, rise_sq.sqrt());
        let moved_sq = moved.axial.z * moved.axial.z;
        if lo <= moved_sq && moved_sq <= hi {
            prop_assert_eq!((moved.length() / 0.002) as usize, n, "rise² {} in [{}, {}]", moved_sq, lo, hi);
        }
    }
}

/// The quick sample count declines on a whole step and answers off it.
#[test]
fn sample_count_declines_on_a_whole_step() {
    let sp = Spiral::new(DVec3::X, DVec3::new(-1.0, 0.0, 0.0), 1.0, false);
    // Length π: 1570.79… steps of 2 mm.
    assert_eq!(sp.sample_count_away_from_steps(), Some(1570));
    let flat = Spiral::new(
        DVec3::X,
        DVec3::Y,
        0.004 / std::f64::consts::FRAC_PI_2,
        false,
    );
    assert_eq!(
        flat.sample_count_away_from_steps(),
        None,
        "length 4 mm: on the step n = 2"
    );
}

/// A cosine for the tangency decision tests: mostly ordinary, sometimes ±1, 0 or NaN.
fn arb_cosine() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => -1.0..=1.0f64,
        1 => Just(1.0),
        1 => Just(-1.0),
        1 => Just(0.0),
        1 => Just(f64::NAN),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(50_000))]

    /// The bracketed decision is the angles' own, OpenSim's
    /// `!(|acos a − acos b| <= threshold)`: near the threshold (within a few ulps of it in
    /// angle) and away from it, at ±1, 0 and NaN.
    #[test]
    fn tangency_decision_matches_the_angles(
        a in arb_cosine(), scale in 0usize..4, delta in -1.0..1.0f64, other in arb_cosine(),
    ) {
        let b = match scale {
            0 => other,
            1 => (a.acos() + TANGENCY_THRESHOLD * (1.0 + 1e-12 * delta)).cos(),
            2 => (a + 2.0 * TANGENCY_THRESHOLD * delta).clamp(-1.0, 1.0),
            _ => (a + 1e-9 * delta).clamp(-1.0, 1.0),
        };
        let within = (a.acos() - b.acos()).abs() <= TANGENCY_THRESHOLD;
        let angles = !within;
        prop_assert_eq!(cosines_differ(a, b), angles, "a {} b {}", a, b);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// The vertical intersection gives every output of the general `intersect_lines` bit for
    /// bit: axis-parallel second lines (the cylinder axis, the line through a tangent point),
    /// signed zeros, NaN, infinity, zero and parallel lines, and lines that are not vertical.
    #[test]
    fn vertical_intersection_matches_the_general_function(
        p1 in arb_any_point(), p2 in arb_any_point(), p3 in arb_any_point(), z4 in arb_coordinate(),
        kind in 0usize..5, other in arb_any_point(),
    ) {
        let (p2, p4) = match kind {
            0 => (p2, DVec3::new(p3.x, p3.y, z4)),
            // Segment parallel to the axis.
            1 => (DVec3::new(p1.x, p1.y, p2.z), DVec3::new(p3.x, p3.y, z4)),
            // The cylinder axis.
            2 => (p2, DVec3::new(0.0, 0.0, z4)),
            // Not vertical: the general function decides.
            3 => (p2, other),
            _ => (p1, DVec3::new(p3.x, p3.y, z4)),
        };
        let p3 = if kind == 2 { DVec3::new(0.0, 0.0, -z4) } else { p3 };
        let bits = |r: Option<(DVec3, f64, DVec3)>| {
            r.map(|(a, t, b)| (point_bits(a), point_bits(DVec3::splat(t))[0], point_bits(b)))
        };
        prop_assert_eq!(
            bits(intersect_lines_vertical(p1, p2, p3, p4)),
            bits(intersect_lines(p1, p2, p3, p4)),
            "p1 {} p2 {} p3 {} p4 {}", p1, p2, p3, p4
        );
    }

    /// The angle order from the cosines is the angles' own partial order.
    #[test]
    fn angle_order_matches_the_angles(
        a in arb_any_point(), b in arb_any_point(), c in arb_any_point(), turn in -1e-9..1e-9f64,
        near in proptest::bool::ANY,
    ) {
        // Near: the second pair's angle within ~1e-9 rad of the first's.
        let d = if near { DQuat::from_rotation_z(turn) * b } else { c };
        let (x, y) = ((a, b), (a, d));
        let expected = angle_between(x.0, x.1).partial_cmp(&angle_between(y.0, y.1));
        prop_assert_eq!(angle_order(x, y), expected, "a {} b {} d {}", a, b, d);
    }
}
