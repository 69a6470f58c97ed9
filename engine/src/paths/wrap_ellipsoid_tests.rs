//! Tests of `wrap_ellipsoid.rs`.

use super::super::wrap::Axis;
use super::*;
use crate::paths::wrap_ellipsoid_geodesic::wrap_ellipsoid_geodesic_with_steps;
use proptest::prelude::*;

const A5_DIMS: DVec3 = DVec3::new(1.0, 0.7, 0.5);
const A5_P1: DVec3 = DVec3::new(2.0, -1.5, 0.3);
const A5_P2: DVec3 = DVec3::new(-2.0, 1.6, -0.2);
// docs/algorithms.md §A5 [RUN] / oracles/osim_wrap_oracles.json (OpenSim 4.6).
const L_HYBRID: f64 = 5.166410454398894;
const L_MIDPOINT: f64 = 5.166482363296643;
const L_AXIAL: f64 = 5.166416170374196;
const R1_HYBRID: DVec3 = DVec3::new(0.1740421490459499, -0.020022391812645042, 0.492163478490166);
const R2_HYBRID: DVec3 = DVec3::new(
    -0.21629604528195012,
    0.28265255327883493,
    0.4444617447488642,
);
const WRAP_HYBRID: f64 = 0.4989671438396579;
// A3 / A5: sphere case and the (1,1,1) ellipsoid on it.
const SPH_P1: DVec3 = DVec3::new(2.0, -2.0, 0.3);
const SPH_P2: DVec3 = DVec3::new(-2.0, 2.1, -0.4);
const L_SPHERE_EXACT: f64 = 6.082297547276932;
const L_ELL_AS_SPHERE: f64 = 6.082297644202329;

fn ell(r: DVec3) -> WrapEllipsoid {
    WrapEllipsoid { radii: r }
}

fn opensim_len(method: EllipsoidMethod) -> f64 {
    let w = wrap_ellipsoid_opensim(A5_P1, A5_P2, &ell(A5_DIMS), WrapSide::All, method, None);
    assert_eq!(w.status, WrapStatus::MandatoryWrap);
    w.path_length(A5_P1, A5_P2)
}

#[test]
fn opensim_hybrid_matches_oracle() {
    let w = wrap_ellipsoid_opensim(
        A5_P1,
        A5_P2,
        &ell(A5_DIMS),
        WrapSide::All,
        EllipsoidMethod::Hybrid,
        None,
    );
    let l = w.path_length(A5_P1, A5_P2);
    eprintln!(
        "hybrid L err {:e} r1 err {:e} r2 err {:e} wrap err {:e}",
        l - L_HYBRID,
        (w.r1 - R1_HYBRID).length(),
        (w.r2 - R2_HYBRID).length(),
        w.wrap_length - WRAP_HYBRID
    );
    // Target 1e-6 (docs/algorithms.md §A12); the port reproduces OpenSim to rounding (~1e-16).
    assert!((l - L_HYBRID).abs() < 1e-9, "L = {l}, oracle {L_HYBRID}");
    assert!((w.r1 - R1_HYBRID).length() < 1e-9);
    assert!((w.r2 - R2_HYBRID).length() < 1e-9);
    assert!((w.wrap_length - WRAP_HYBRID).abs() < 1e-9);
}

#[test]
fn opensim_midpoint_and_axial_match_oracle() {
    let lm = opensim_len(EllipsoidMethod::Midpoint);
    let la = opensim_len(EllipsoidMethod::Axial);
    eprintln!(
        "midpoint err {:e} axial err {:e}",
        lm - L_MIDPOINT,
        la - L_AXIAL
    );
    assert!((lm - L_MIDPOINT).abs() < 1e-9, "midpoint {lm}");
    assert!((la - L_AXIAL).abs() < 1e-9, "axial {la}");
}

#[test]
fn opensim_unit_ellipsoid_on_sphere_case() {
    let w = wrap_ellipsoid_opensim(
        SPH_P1,
        SPH_P2,
        &ell(DVec3::ONE),
        WrapSide::All,
        EllipsoidMethod::Hybrid,
        None,
    );
    let l = w.path_length(SPH_P1, SPH_P2);
    eprintln!("ell-as-sphere err {:e}", l - L_ELL_AS_SPHERE);
    assert!((l - L_ELL_AS_SPHERE).abs() < 1e-9, "{l}");
    // Discretisation makes it longer than the exact great circle, by < 1e-6.
    assert!(l >= L_SPHERE_EXACT && l - L_SPHERE_EXACT < 1e-6);
}

#[test]
fn opensim_status_classes() {
    let e = ell(A5_DIMS);
    let m = EllipsoidMethod::Hybrid;
    let inside =
        wrap_ellipsoid_opensim(DVec3::new(0.1, 0.0, 0.0), A5_P2, &e, WrapSide::All, m, None);
    assert_eq!(inside.status, WrapStatus::InsideRadius);
    // Misses the ellipsoid: straight.
    let miss = wrap_ellipsoid_opensim(
        DVec3::new(2.0, 0.0, 1.0),
        DVec3::new(-2.0, 0.0, 1.0),
        &e,
        WrapSide::All,
        m,
        None,
    );
    assert_eq!(miss.status, WrapStatus::NoWrap);
    assert_eq!(
        miss.path_length(DVec3::new(2.0, 0.0, 1.0), DVec3::new(-2.0, 0.0, 1.0)),
        4.0
    );
    // Constrained side does not make a missing segment wrap (A5).
    let miss_c = wrap_ellipsoid_opensim(
        DVec3::new(2.0, 0.0, 1.0),
        DVec3::new(-2.0, 0.0, 1.0),
        &e,
        WrapSide::Constrained {
            axis: Axis::Z,
            sign: -1,
        },
        m,
        None,
    );
    assert_eq!(miss_c.status, WrapStatus::NoWrap);
    let nan = wrap_ellipsoid_opensim(DVec3::NAN, A5_P2, &e, WrapSide::All, m, None);
    assert_eq!(nan.status, WrapStatus::NoWrap);
    let bad = wrap_ellipsoid_opensim(
        A5_P1,
        A5_P2,
        &ell(DVec3::new(1.0, -1.0, 1.0)),
        WrapSide::All,
        m,
        None,
    );
    assert_eq!(bad.status, WrapStatus::NoWrap);
}

#[test]
fn opensim_constrained_side_goes_round_that_side() {
    // With side −z the path must go under the ellipsoid: r1, r2 with z < 0.
    let w = wrap_ellipsoid_opensim(
        A5_P1,
        A5_P2,
        &ell(A5_DIMS),
        WrapSide::Constrained {
            axis: Axis::Z,
            sign: -1,
        },
        EllipsoidMethod::Hybrid,
        None,
    );
    assert!(w.is_wrapped());
    let mid = w.surface_points[w.surface_points.len() / 2];
    assert!(mid.z < 0.0, "{mid}");
    assert!(w.path_length(A5_P1, A5_P2) > L_HYBRID);
}

// oracles/osim_ma2.json (docs/algorithms.md §A8): OpenSim 4.6 muscle lengths of a path from
// (−0.05, 0.3, 0.01) on ground to (−0.04, −0.2, −0.01) on a segment pinned about z at the
// origin, over an ellipsoid (0.06, 0.04, 0.05) fixed in ground; (q in degrees, L in m).
const MA2_QUAD_MINUS_X: [(f64, f64); 13] = [
    (-90.0, 0.30083217912982646),
    (-75.0, 0.3493168660044536),
    (-60.0, 0.3929311418473786),
    (-45.0, 0.43059457526242884),
    (-30.0, 0.46147475211434363),
    (-15.0, 0.484932322974063),
    (0.0, 0.5015568433117124),
    (15.0, 0.5160645433363793),
    (30.0, 0.5297647392717184),
    (45.0, 0.5453247613732743),
    (60.0, 0.4802136168066409),
    (75.0, 0.4549986215238585),
    (90.0, 0.42249260348555223),
];
const MA2_ALL: [(f64, f64); 13] = [
    (-90.0, 0.30083217912982646),
    (-75.0, 0.3493168660044536),
    (-60.0, 0.3929311418473786),
    (-45.0, 0.43059457526242884),
    (-30.0, 0.46147475211434363),
    (-15.0, 0.484932322974063),
    (0.0, 0.5015568433117124),
    (15.0, 0.5160645433363793),
    (30.0, 0.5131854721973649),
    (45.0, 0.49783521858008994),
    (60.0, 0.4802136168066409),
    (75.0, 0.4549986215238585),
    (90.0, 0.42249260348555223),
];

fn ma2_length(q_deg: f64, side: WrapSide) -> f64 {
    let origin = DVec3::new(-0.05, 0.3, 0.01);
    let insertion =
        glam::DQuat::from_rotation_z(q_deg.to_radians()) * DVec3::new(-0.04, -0.2, -0.01);
    let e = ell(DVec3::new(0.06, 0.04, 0.05));
    wrap_ellipsoid_opensim(origin, insertion, &e, side, EllipsoidMethod::Hybrid, None)
        .path_length(origin, insertion)
}

#[test]
fn opensim_pin_joint_sweep_matches_oracle() {
    let minus_x = WrapSide::Constrained {
        axis: Axis::X,
        sign: -1,
    };
    let mut worst: f64 = 0.0;
    for (table, side) in [(MA2_QUAD_MINUS_X, minus_x), (MA2_ALL, WrapSide::All)] {
        for (q, l_osim) in table {
            let l = ma2_length(q, side);
            worst = worst.max((l - l_osim).abs());
            assert!(
                (l - l_osim).abs() < 1e-9,
                "q = {q}: {l} vs OpenSim {l_osim}"
            );
        }
    }
    eprintln!("pin sweep worst error {worst:e}");
}

#[test]
fn check_ellipsoid_rejects_bad_axes() {
    assert!(check_ellipsoid(&ell(A5_DIMS)).is_ok());
    let err = check_ellipsoid(&ell(DVec3::new(1.0, 0.0, 1.0))).unwrap_err();
    assert_eq!(
        err,
        WrapShapeError::BadSemiAxis {
            axis: 'y',
            value: 0.0
        }
    );
    assert!(err.to_string().contains("greater than 0"));
    assert!(check_ellipsoid(&ell(DVec3::new(1.0, 1.0, f64::INFINITY))).is_err());
    assert!(check_ellipsoid(&ell(DVec3::new(f64::NAN, 1.0, 1.0))).is_err());
}

fn geo(p1: DVec3, p2: DVec3, r: DVec3) -> WrapResult {
    wrap_ellipsoid_geodesic(p1, p2, &ell(r), WrapSide::All)
}

#[test]
fn geodesic_sphere_is_great_circle() {
    let w = geo(SPH_P1, SPH_P2, DVec3::ONE);
    let l = w.path_length(SPH_P1, SPH_P2);
    eprintln!("sphere geodesic err {:e}", l - L_SPHERE_EXACT);
    assert!((l - L_SPHERE_EXACT).abs() < 1e-8, "{l}");
    // Tangent points of A3.
    let r1 = DVec3::new(0.706013589513385, 0.10086683204385194, -0.7009783831302239);
    let r2 = DVec3::new(0.2530609416992906, 0.5680324652883297, -0.7831342657327225);
    assert!((w.r1 - r1).length() < 1e-7 && (w.r2 - r2).length() < 1e-7);
    assert!((w.wrap_length - 0.6682288576985411).abs() < 1e-8);
}

#[test]
fn geodesic_a5_case_is_shorter_than_opensim() {
    let w = geo(A5_P1, A5_P2, A5_DIMS);
    let l = w.path_length(A5_P1, A5_P2);
    eprintln!(
        "geodesic A5 L {l:.15} opensim hybrid {L_HYBRID} diff {:e}",
        L_HYBRID - l
    );
    // L_HYBRID is the smallest of the three OpenSim methods here.
    assert!(l <= L_HYBRID);
    assert!(l >= (A5_P2 - A5_P1).length());
    // Not absurdly shorter: the planar section is a good approximation (within 1e-3).
    assert!(L_HYBRID - l < 1e-3);
}

#[test]
fn geodesic_step_convergence() {
    let e = ell(A5_DIMS);
    let coarse = wrap_ellipsoid_geodesic_with_steps(A5_P1, A5_P2, &e, WrapSide::All, Some(100));
    let fine = wrap_ellipsoid_geodesic_with_steps(A5_P1, A5_P2, &e, WrapSide::All, Some(800));
    let default = geo(A5_P1, A5_P2, A5_DIMS);
    let lf = fine.path_length(A5_P1, A5_P2);
    let lc = coarse.path_length(A5_P1, A5_P2);
    let ld = default.path_length(A5_P1, A5_P2);
    eprintln!(
        "steps 100 vs 800: {:e}; default vs 800: {:e}",
        lc - lf,
        ld - lf
    );
    assert!((ld - lf).abs() < 1e-9 * lf);
    assert!((lc - lf).abs() < 1e-7 * lf);
}

fn check_tangency(w: &WrapResult, p1: DVec3, p2: DVec3, r: DVec3) {
    let n1 = (w.r1 / (r * r)).normalize();
    let n2 = (w.r2 / (r * r)).normalize();
    assert!(((w.r1 / r).length_squared() - 1.0).abs() < 1e-9);
    assert!(((w.r2 / r).length_squared() - 1.0).abs() < 1e-9);
    assert!((w.r1 - p1).normalize().dot(n1).abs() < 1e-9);
    assert!((p2 - w.r2).normalize().dot(n2).abs() < 1e-9);
    // The straight segments continue the geodesic smoothly (no kink at r1, r2).
    let pts = &w.surface_points;
    let t_start = (pts[1] - pts[0]).normalize();
    let t_end = (pts[pts.len() - 1] - pts[pts.len() - 2]).normalize();
    assert!((w.r1 - p1).normalize().dot(t_start) > 1.0 - 1e-4);
    assert!((p2 - w.r2).normalize().dot(t_end) > 1.0 - 1e-4);
}

#[test]
fn geodesic_tangency_at_r1_r2() {
    let w = geo(A5_P1, A5_P2, A5_DIMS);
    check_tangency(&w, A5_P1, A5_P2, A5_DIMS);
    assert_eq!(*w.surface_points.first().unwrap(), w.r1);
    assert!((*w.surface_points.last().unwrap() - w.r2).length() < 1e-15);
}

#[test]
fn geodesic_gradient_is_unit_vector_from_r1() {
    let e = ell(A5_DIMS);
    let len = |p: DVec3| wrap_ellipsoid_geodesic(p, A5_P2, &e, WrapSide::All).path_length(p, A5_P2);
    let w = geo(A5_P1, A5_P2, A5_DIMS);
    let expect = (A5_P1 - w.r1).normalize();
    let h = 1e-5;
    let mut grad = DVec3::ZERO;
    for i in 0..3 {
        let mut dp = DVec3::ZERO;
        dp[i] = h;
        grad[i] = (len(A5_P1 + dp) - len(A5_P1 - dp)) / (2.0 * h);
    }
    eprintln!("gradient error {:e}", (grad - expect).length());
    assert!((grad - expect).length() < 1e-6, "{grad} vs {expect}");
}

#[test]
fn geodesic_invalid_and_degenerate_inputs() {
    assert_eq!(geo(DVec3::NAN, A5_P2, A5_DIMS).status, WrapStatus::NoWrap);
    assert_eq!(
        geo(A5_P1, A5_P2, DVec3::new(0.0, 1.0, 1.0)).status,
        WrapStatus::NoWrap
    );
    assert_eq!(
        geo(DVec3::ZERO, A5_P2, A5_DIMS).status,
        WrapStatus::InsideRadius
    );
    let p1 = DVec3::new(2.0, 0.0, 1.0);
    let p2 = DVec3::new(-2.0, 0.0, 1.0);
    let w = geo(p1, p2, A5_DIMS);
    assert_eq!(w.status, WrapStatus::NoWrap);
    assert_eq!(w.path_length(p1, p2), 4.0);
}

#[test]
fn geodesic_constrained_side_picks_that_side() {
    let e = ell(A5_DIMS);
    let up = wrap_ellipsoid_geodesic(
        A5_P1,
        A5_P2,
        &e,
        WrapSide::Constrained {
            axis: Axis::Z,
            sign: 1,
        },
    );
    let down = wrap_ellipsoid_geodesic(
        A5_P1,
        A5_P2,
        &e,
        WrapSide::Constrained {
            axis: Axis::Z,
            sign: -1,
        },
    );
    let mid = |w: &WrapResult| w.surface_points[w.surface_points.len() / 2];
    assert!(mid(&up).z > 0.0 && mid(&down).z < 0.0);
    assert!(down.path_length(A5_P1, A5_P2) > up.path_length(A5_P1, A5_P2));
    check_tangency(&down, A5_P1, A5_P2, A5_DIMS);
}

/// Closed-form shortest wrap over a sphere of radius r: tangent lengths plus the great-circle
/// arc between the tangent points, in the plane of p1, p2 and the centre.
fn sphere_closed_form(p1: DVec3, p2: DVec3, r: f64) -> f64 {
    let (d1, d2) = (p1.length(), p2.length());
    let gamma = p1.angle_between(p2);
    (d1 * d1 - r * r).sqrt()
        + (d2 * d2 - r * r).sqrt()
        + r * (gamma - (r / d1).acos() - (r / d2).acos())
}

#[test]
fn geodesic_continuous_at_grazing_contact() {
    // The line z = z0 in the x–z plane touches the ellipsoid at z0 = 0.5: as z0 → 0.5 the
    // wrapped length must fall smoothly to the straight length 4 (no jump at the switch).
    let e = ell(A5_DIMS);
    let mut previous_excess = f64::INFINITY;
    for z0 in [0.45, 0.49, 0.499, 0.4999, 0.49999, 0.499999] {
        let (p1, p2) = (DVec3::new(2.0, 0.0, z0), DVec3::new(-2.0, 0.0, z0));
        let w = wrap_ellipsoid_geodesic(p1, p2, &e, WrapSide::All);
        assert!(w.is_wrapped(), "z0 = {z0}");
        check_tangency(&w, p1, p2, A5_DIMS);
        let excess = w.path_length(p1, p2) - 4.0;
        assert!(
            excess >= 0.0 && excess < previous_excess,
            "z0 = {z0}: {excess:e}"
        );
        previous_excess = excess;
    }
    assert!(previous_excess < 1e-6);
    let (p1, p2) = (
        DVec3::new(2.0, 0.0, 0.500001),
        DVec3::new(-2.0, 0.0, 0.500001),
    );
    let w = wrap_ellipsoid_geodesic(p1, p2, &e, WrapSide::All);
    assert_eq!(w.status, WrapStatus::NoWrap);
}

#[test]
fn geodesic_is_unit_independent() {
    // Same case in millimetres: lengths scale by 1000.
    let k = 1000.0;
    let w = wrap_ellipsoid_geodesic(A5_P1 * k, A5_P2 * k, &ell(A5_DIMS * k), WrapSide::All);
    let l_mm = w.path_length(A5_P1 * k, A5_P2 * k);
    let l_m = geo(A5_P1, A5_P2, A5_DIMS).path_length(A5_P1, A5_P2);
    assert!((l_mm / k - l_m).abs() < 1e-11 * l_m, "{l_mm} vs {l_m}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn geodesic_length_bounds_and_continuity(
        dx in -0.3f64..0.3, dy in -0.3f64..0.3, dz in -0.2f64..0.2,
        ex in -0.3f64..0.3, ez in -0.2f64..0.2,
    ) {
        let p1 = A5_P1 + DVec3::new(dx, dy, dz);
        let p2 = A5_P2 + DVec3::new(ex, 0.0, ez);
        let e = ell(A5_DIMS);
        let w = wrap_ellipsoid_geodesic(p1, p2, &e, WrapSide::All);
        let l = w.path_length(p1, p2);
        prop_assert!(l.is_finite());
        prop_assert!(l >= (p2 - p1).length() - 1e-12);
        let o = wrap_ellipsoid_opensim(p1, p2, &e, WrapSide::All, EllipsoidMethod::Hybrid, None);
        prop_assert!(l <= o.path_length(p1, p2) + 1e-9);
        // Continuity: a 1e-7 move changes the length by at most ~1e-7.
        let q1 = p1 + DVec3::new(1e-7, -1e-7, 1e-7);
        let l2 = wrap_ellipsoid_geodesic(q1, p2, &e, WrapSide::All).path_length(q1, p2);
        prop_assert!((l2 - l).abs() < 2e-7, "jump {}", l2 - l);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn geodesic_sphere_matches_closed_form(
        r in 0.02f64..2.0,
        th1 in 0.0f64..std::f64::consts::TAU, z1 in -0.6f64..0.6, d1 in 1.05f64..2.5,
        dth in 2.5f64..3.8, z2 in -0.6f64..0.6, d2 in 1.05f64..2.5,
    ) {
        let p1 = DVec3::new(th1.cos(), th1.sin(), z1).normalize() * d1 * r;
        let th2 = th1 + dth;
        let p2 = DVec3::new(th2.cos(), th2.sin(), z2).normalize() * d2 * r;
        let e = ell(DVec3::splat(r));
        let w = wrap_ellipsoid_geodesic(p1, p2, &e, WrapSide::All);
        let pierces = wrap_ellipsoid_opensim(p1, p2, &e, WrapSide::All, EllipsoidMethod::Hybrid, None).is_wrapped();
        if pierces {
            prop_assert!(w.is_wrapped());
            let l = w.path_length(p1, p2);
            let exact = sphere_closed_form(p1, p2, r);
            prop_assert!((l - exact).abs() < 1e-8 * exact, "{} vs {}", l, exact);
        }
    }

    #[test]
    fn geodesic_random_ellipsoids_tangent_and_shortest(
        ax in 0.3f64..1.5, ay in 0.3f64..1.5, az in 0.3f64..1.5,
        u1 in prop::array::uniform3(-1.0f64..1.0), u2 in prop::array::uniform3(-1.0f64..1.0),
        d1 in 1.2f64..3.0, d2 in 1.2f64..3.0, off in prop::array::uniform3(-0.4f64..0.4),
    ) {
        let r = DVec3::new(ax, ay, az);
        let dir = DVec3::from_array(u1).normalize_or(DVec3::X);
        let p1 = dir * d1 * r.max_element();
        let p2 = (-dir + DVec3::from_array(u2) * 0.3).normalize() * d2 * r.max_element()
            + DVec3::from_array(off) * r.min_element();
        let e = ell(r);
        let w = wrap_ellipsoid_geodesic(p1, p2, &e, WrapSide::All);
        let o = wrap_ellipsoid_opensim(p1, p2, &e, WrapSide::All, EllipsoidMethod::Hybrid, None);
        let l = w.path_length(p1, p2);
        prop_assert!(l.is_finite() && l >= (p2 - p1).length() - 1e-12);
        if w.is_wrapped() {
            check_tangency(&w, p1, p2, r);
            // Where OpenSim's planar section is itself (nearly) geodesic both agree to the
            // solvers' convergence (~1e-9 relative), so the bound is relative, plus OpenSim's own
            // tolerance: its hybrid method stops with tangent points off the surface (here
            // x²/a² + y²/b² + z²/c² − 1 of 3e-6 to 8e-5), and a path through such points can be
            // shorter than any path on the surface, by up to about their distance from it. (The
            // case in proptest-regressions: OpenSim's points at 1.0e-5 and 9.8e-6, its length
            // 4.0e-8 m below the geodesic's, which is converged to 1e-12 m in its step count.)
            if o.is_wrapped() {
                let off_surface = |x: DVec3| ((x / r).length_squared() - 1.0).abs();
                let slack = (off_surface(o.r1) + off_surface(o.r2)) * r.max_element();
                let lo = o.path_length(p1, p2);
                prop_assert!(l <= lo * (1.0 + 1e-8) + slack, "geodesic {} opensim {} (slack {:e})", l, lo, slack);
            }
        }
    }
}
