//! Wrapping a straight path segment over a sphere: OpenSim 4.6's `WrapSphere::wrapLine` reproduced
//! literally (quirks included) and the exact shortest path (geodesic: two tangent lines and a
//! great-circle arc).
//!
//! All points are in the wrap frame (sphere centre at the origin); lengths in metres.

use glam::{DQuat, DVec2, DVec3};

use super::wrap::{
    WrapContext, WrapMode, WrapResult, WrapShapeError, WrapSide, WrapSphere, WrapStatus,
    WrapSurface, all_finite, check_positive, display_point_count, dsign, opensim_axis_sign,
    side_direction,
};
use super::wrap_circle::{CircleWrapOutcome, PlanarWrap, wrap_circle_2d, wrap_circle_2d_mujoco};

/// Validates a wrap sphere: `radius` (m) must be finite and > 0.
///
/// The wrap functions of this module never panic on a bad sphere; they return
/// `WrapResult::straight(WrapStatus::NoWrap)`. Call this at model-building time to report the
/// problem instead.
pub fn check_sphere(sphere: &WrapSphere) -> Result<(), WrapShapeError> {
    check_positive("sphere", "radius", sphere.radius)
}
/// Points of the circular arc from `r1` rotated about `axis` (unit) by `angle` (rad), `n` ≥ 2
/// points including both ends, m.
fn arc_points(r1: DVec3, axis: DVec3, angle: f64, n: usize) -> Vec<DVec3> {
    let n = n.max(2);
    (0..n)
        .map(|k| {
            let f = k as f64 / (n - 1) as f64;
            DQuat::from_axis_angle(axis, angle * f) * r1
        })
        .collect()
}

/// Exact shortest path over a sphere (geodesic): p1 → tangent line → great-circle arc →
/// tangent line → p2.
///
/// Inputs: the segment end points `p1`, `p2` (wrap frame, m), the sphere (radius m, centred at
/// the origin) and the side constraint. Output: the wrap result (tangent points, arc length,
/// display points every ~2 mm, ≥ 8 points).
///
/// When it wraps (all tests in the plane through p1, p2 and the centre, see
/// [`wrap_circle_2d`]):
/// * `InsideRadius` (straight) if |p1| < R or |p2| < R;
/// * unconstrained (`WrapSide::All`): wraps (`MandatoryWrap`) exactly when the segment p1–p2
///   passes through the open ball; the path is then the shortest one, continuous in p1 and p2
///   (the arc shrinks to zero as the segment becomes tangent), and the gradient of the total
///   length with respect to p1 is (p1 − r1)/|p1 − r1| (likewise for p2);
/// * with a side (+axis or −axis of the wrap frame): wraps when the segment pierces the ball
///   (`MandatoryWrap`) or when the segment point nearest the centre has a negative component
///   along the required side (`Wrapped`: the string is pulled round the required side, like a
///   MuJoCo side site at infinity). The path is then the taut string, in the plane through p1,
///   p2 and the centre, whose arc mid-point lies farthest towards the required side. The length
///   jumps where the nearest point crosses the side plane without piercing (inherent to side
///   constraints). If the side direction is normal to that plane it is ignored.
/// * If p1, p2 and the centre are collinear (geodesic not unique) the plane containing the side
///   direction, or an arbitrary plane, is used.
///
/// Non-finite input or a radius ≤ 0 gives `WrapResult::straight(WrapStatus::NoWrap)`.
pub fn wrap_sphere_geodesic(
    p1: DVec3,
    p2: DVec3,
    sphere: &WrapSphere,
    side: WrapSide,
) -> WrapResult {
    sphere_taut_string(p1, p2, sphere, side, wrap_circle_2d)
}

/// MuJoCo's sphere wrap ([`WrapMode::MuJoCo`]): as [`wrap_sphere_geodesic`], in the same plane,
/// with MuJoCo's side-site rule ([`wrap_circle_2d_mujoco`]) for a constrained side.
pub fn wrap_sphere_mujoco(p1: DVec3, p2: DVec3, sphere: &WrapSphere, side: WrapSide) -> WrapResult {
    sphere_taut_string(p1, p2, sphere, side, wrap_circle_2d_mujoco)
}

/// The sphere wrap in the plane through p1, p2 and the centre with the planar rule `planar`.
fn sphere_taut_string(
    p1: DVec3,
    p2: DVec3,
    sphere: &WrapSphere,
    side: WrapSide,
    planar: PlanarWrap,
) -> WrapResult {
    let radius = sphere.radius;
    if !all_finite(&[p1, p2]) || check_sphere(sphere).is_err() {
        return WrapResult::straight(WrapStatus::NoWrap);
    }
    if p1.length() < radius || p2.length() < radius {
        return WrapResult::straight(WrapStatus::InsideRadius);
    }
    let side_dir = side_direction(side);
    let e1 = p1.normalize();
    let mut n = p1.cross(p2);
    if n.length() <= 1e-12 * p1.length() * p2.length() {
        n = side_dir
            .map(|d| e1.cross(d))
            .filter(|v| v.length() > 1e-9)
            .unwrap_or_else(|| e1.any_orthonormal_vector());
    }
    let n = n.normalize();
    let e2 = n.cross(e1);
    let a = DVec2::new(p1.dot(e1), p1.dot(e2));
    let b = DVec2::new(p2.dot(e1), p2.dot(e2));
    let side2 = side_dir.map(|d| DVec2::new(d.dot(e1), d.dot(e2)));
    match planar(a, b, radius, side2) {
        CircleWrapOutcome::Inside => WrapResult::straight(WrapStatus::InsideRadius),
        CircleWrapOutcome::NoWrap => WrapResult::straight(WrapStatus::NoWrap),
        CircleWrapOutcome::Wrap(w) => {
            let r1 = e1 * w.t1.x + e2 * w.t1.y;
            let r2 = e1 * w.t2.x + e2 * w.t2.y;
            let wrap_length = radius * w.angle;
            let pts = arc_points(r1, n * w.sense, w.angle, display_point_count(wrap_length));
            WrapResult {
                status: if w.pierced {
                    WrapStatus::MandatoryWrap
                } else {
                    WrapStatus::Wrapped
                },
                r1,
                r2,
                wrap_length,
                surface_points: pts,
            }
        }
    }
}

/// OpenSim 4.6 `WrapSphere::wrapLine`, reproduced literally.
///
/// Inputs: segment end points `p1`, `p2` (wrap frame, m), the sphere, OpenSim's quadrant as a
/// side, and the previous wrap of this path/sphere pair (OpenSim's `previousWrap`, used only
/// when the line passes within 1e-5 rad of the centre). Output: the wrap result.
///
/// Steps (as in OpenSim):
/// 1. `InsideRadius` if |p1| < R or |p2| < R.
/// 2. `NoWrap` unless the segment pierces the sphere (both line–sphere intersection parameters
///    in (0, 1)); this is tested before the quadrant, so a constrained sphere never wraps a
///    segment that misses it.
/// 3. If |(p1−p2)^ × p2^| < 1e-5 the previous r1, r2 are reused (status `Wrapped`; `NoWrap` if
///    there is no previous wrapped result — OpenSim would compute NaN there).
/// 4. Two tangent-point candidates per end in the plane (p1, p2, centre); unconstrained: the
///    pair with the largest r̂1·r̂2 (status `Wrapped`, not `MandatoryWrap`).
/// 5. Quadrant: if either point is on the constrained side: `MandatoryWrap` if the closest line
///    point mm has |mm| < R and 0 < tt < 1, where tt is a *distance* from p1 along the unit
///    line direction (OpenSim quirk: compared with a fraction), else `Wrapped` if the points are
///    on opposite sides and mm is not on the constrained side, else `NoWrap`. If either point
///    is off the constrained side the tangent points maximise the dot with −(p1+p2), are
///    flipped if Σ(rᵢ−pᵢ) points against the side, and a far-side wrap is flagged if
///    Σrᵢ·Σ(rᵢ−pᵢ) < 0.
/// 6. wrap_length = R·acos(r̂1·r̂2); far side: R·(−(2π − angle)) — negative, exactly as
///    OpenSim's source computes it.
///
/// `surface_points` is the correct great-circle arc (OpenSim's display points carry a
/// degree/radian bug that is not reproduced; lengths are unaffected). Non-finite input or a
/// radius ≤ 0 gives `WrapResult::straight(WrapStatus::NoWrap)`.
pub fn wrap_sphere_opensim(
    p1: DVec3,
    p2: DVec3,
    sphere: &WrapSphere,
    side: WrapSide,
    previous: Option<&WrapResult>,
) -> WrapResult {
    let radius = sphere.radius;
    if !all_finite(&[p1, p2]) || check_sphere(sphere).is_err() {
        return WrapResult::straight(WrapStatus::NoWrap);
    }
    let (wrap_axis, wrap_sign) = opensim_axis_sign(side);
    let no_wrap = || WrapResult::straight(WrapStatus::NoWrap);
    let mut status = WrapStatus::Wrapped;
    let mut far_side_wrap = false;

    let p1m = p1;
    let p2m = p2;
    let ri = p1 - p2;
    let mp = -p2;
    if p1m.length() < radius || p2m.length() < radius {
        return WrapResult::straight(WrapStatus::InsideRadius);
    }
    let qa = ri.dot(ri);
    let qb = -2.0 * mp.dot(ri);
    let qc = mp.dot(mp) - radius * radius;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return no_wrap();
    }
    let l1 = (-qb + disc.sqrt()) / (2.0 * qa);
    let l2 = (-qb - disc.sqrt()) / (2.0 * qa);
    if !(0.0 < l1 && l1 < 1.0 && 0.0 < l2 && l2 < 1.0) {
        return no_wrap();
    }
    if l1 < l2 {
        return no_wrap();
    }
    let p1p2 = ri.normalize();
    let np2 = p2m.normalize();
    let hp2 = p1p2.cross(np2);

    let (r1, r2) = if hp2.length() < 0.00001 {
        match previous {
            Some(prev) if prev.is_wrapped() && all_finite(&[prev.r1, prev.r2]) => {
                (prev.r1, prev.r2)
            }
            _ => return no_wrap(),
        }
    } else {
        let n = hp2.normalize();
        let cands = |p: DVec3| {
            let y = (-p).normalize();
            let z = n.cross(y);
            let mag = p.length();
            let ang = (radius / mag).asin();
            let (s, c) = ang.sin_cos();
            // Column 1 of [n y z]·Rx(±ang): y cos(ang) ∓ z sin(ang).
            let ra = p + (y * c - z * s) * (mag * c);
            let rb = p + (y * c + z * s) * (mag * c);
            (ra, rb)
        };
        let (r1a, r1b) = cands(p1);
        let (r2a, r2b) = cands(p2);
        let r1am = r1a.normalize();
        let r1bm = r1b.normalize();
        let r2am = r2a.normalize();
        let r2bm = r2b.normalize();
        let j1 = r1am.dot(r2am);
        let j2 = r1am.dot(r2bm);
        let j3 = r1bm.dot(r2am);
        let j4 = r1bm.dot(r2bm);
        let (mut r1, mut r2) = if j1 > j2 && j1 > j3 && j1 > j4 {
            (r1a, r2a)
        } else if j2 > j3 && j2 > j4 {
            (r1a, r2b)
        } else if j3 > j4 {
            (r1b, r2a)
        } else {
            (r1b, r2b)
        };
        if wrap_sign != 0 {
            let s1 = dsign(p1[wrap_axis]);
            let s2 = dsign(p2[wrap_axis]);
            if s1 == wrap_sign || s2 == wrap_sign {
                // GetClosestPointOnLineToPoint(origin, p1, p1p2): t is a distance along the
                // unit vector p1p2 (p1 − p2 normalised); OpenSim negates it and compares it
                // with (0, 1) as if it were a fraction.
                let t = (-p1).dot(p1p2);
                let mm = p1 + t * p1p2;
                let tt = -t;
                if mm.length_squared() < radius * radius && tt > 0.0 && tt < 1.0 {
                    status = WrapStatus::MandatoryWrap;
                } else if s1 != s2 && dsign(mm[wrap_axis]) != wrap_sign {
                    status = WrapStatus::Wrapped;
                } else {
                    return no_wrap();
                }
            }
            if s1 != wrap_sign || s2 != wrap_sign {
                let mut wrapaxis = DVec3::ZERO;
                wrapaxis[wrap_axis] = wrap_sign as f64;
                let sum_musc = (-p1 - p2).normalize();
                let (r11, r22);
                (r1, r11) = if r1am.dot(sum_musc) > r1bm.dot(sum_musc) {
                    (r1a, r1b)
                } else {
                    (r1b, r1a)
                };
                (r2, r22) = if r2am.dot(sum_musc) > r2bm.dot(sum_musc) {
                    (r2a, r2b)
                } else {
                    (r2b, r2a)
                };
                let sum_musc = ((r1 - p1) + (r2 - p2)).normalize();
                if sum_musc.dot(wrapaxis) < 0.0 {
                    r1 = r11;
                    r2 = r22;
                }
                let sum_musc = (r1 - p1) + (r2 - p2);
                let sum_r = r1 + r2;
                if sum_r.dot(sum_musc) < 0.0 {
                    far_side_wrap = true;
                }
            }
        }
        (r1, r2)
    };

    let r1n = r1.normalize();
    let r2n = r2.normalize();
    let mut angle = r1n.dot(r2n).clamp(-1.0, 1.0).acos();
    if far_side_wrap {
        angle = -(std::f64::consts::TAU - angle);
    }
    let wrap_length = radius * angle;
    if !wrap_length.is_finite() {
        return no_wrap();
    }
    let axis = r1n.cross(r2n).normalize_or_zero();
    let surface_points = if axis == DVec3::ZERO {
        vec![r1, r2]
    } else {
        arc_points(r1, axis, angle, display_point_count(wrap_length.abs()))
    };
    WrapResult {
        status,
        r1,
        r2,
        wrap_length,
        surface_points,
    }
}

impl WrapSurface for WrapSphere {
    fn check(&self) -> Result<(), WrapShapeError> {
        check_sphere(self)
    }

    /// OpenSim's sphere reuses the previous tangent points for a degenerate segment.
    fn reads_previous(&self, mode: WrapMode) -> bool {
        mode == WrapMode::OpenSim
    }

    fn wrap_opensim(&self, p1: DVec3, p2: DVec3, context: &WrapContext) -> WrapResult {
        wrap_sphere_opensim(p1, p2, self, context.side, context.previous)
    }

    fn wrap_geodesic(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        wrap_sphere_geodesic(p1, p2, self, side)
    }

    fn wrap_mujoco(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        wrap_sphere_mujoco(p1, p2, self, side)
    }
}

#[cfg(test)]
#[path = "wrap_sphere_tests.rs"]
mod tests;
