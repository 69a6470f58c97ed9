//! The planar taut-string wrap around a circle, shared by the sphere (in the plane through p1,
//! p2 and the centre) and the cylinder (in the plane normal to its axis).
//!
//! Points are 2-D, in the plane of the circle with its centre at the origin; lengths in metres.

use glam::DVec2;

/// A planar taut-string wrap around the circle of radius R centred at the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleWrap2d {
    /// Tangent point of the line from the first end point, m.
    pub t1: DVec2,
    /// Tangent point of the line to the second end point, m.
    pub t2: DVec2,
    /// Arc angle from t1 to t2, rad, in [0, 2π).
    pub angle: f64,
    /// Sense of travel round the circle: +1 counter-clockwise, −1 clockwise.
    pub sense: f64,
    /// True when the straight segment passes through the circle's interior.
    pub pierced: bool,
}

/// A planar wrap rule: [`wrap_circle_2d`] (geodesic) or [`wrap_circle_2d_mujoco`].
pub type PlanarWrap = fn(DVec2, DVec2, f64, Option<DVec2>) -> CircleWrapOutcome;

/// Outcome of [`wrap_circle_2d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CircleWrapOutcome {
    /// An end point lies strictly inside the circle.
    Inside,
    /// The segment stays straight.
    NoWrap,
    /// The segment wraps.
    Wrap(CircleWrap2d),
}

/// True when the closed segments p1–p2 and p3–p4 intersect (non-parallel case).
fn segments_intersect(p1: DVec2, p2: DVec2, p3: DVec2, p4: DVec2) -> bool {
    let d12 = p2 - p1;
    let d34 = p4 - p3;
    let det = d34.y * d12.x - d34.x * d12.y;
    if det.abs() < 1e-300 {
        return false;
    }
    let a = (d34.x * (p1.y - p3.y) - d34.y * (p1.x - p3.x)) / det;
    let b = (d12.x * (p1.y - p3.y) - d12.y * (p1.x - p3.x)) / det;
    (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)
}

/// Shortest planar path from `a` to `b` (2-D points, m) that does not enter the circle of
/// `radius` (m) centred at the origin, optionally forced round the side `side` (a 2-D direction,
/// need not be unit; zero or `None` means unconstrained).
///
/// Rule (the same as MuJoCo's `wrap_circle` with a side site at infinity along `side`):
/// * `Inside` if |a| < R or |b| < R;
/// * let c be the point of the segment a–b nearest the centre. `NoWrap` if |c| ≥ R and (no side
///   or c·side ≥ 0); otherwise the path wraps;
/// * the two candidate paths are the taut strings going counter-clockwise and clockwise
///   (tangent line, arc in [0, 2π), tangent line). Unconstrained: the shorter one; with a side:
///   the one whose arc mid-point has the larger component along `side`. A candidate whose two
///   tangent lines cross is rejected (MuJoCo's penalty); if the chosen one crosses, `NoWrap`.
pub fn wrap_circle_2d(a: DVec2, b: DVec2, radius: f64, side: Option<DVec2>) -> CircleWrapOutcome {
    let r2 = radius * radius;
    let la2 = a.length_squared();
    let lb2 = b.length_squared();
    if la2 < r2 || lb2 < r2 {
        return CircleWrapOutcome::Inside;
    }
    let side = side.filter(|d| d.length_squared() > 1e-24);
    let dif = b - a;
    let dd = dif.length_squared();
    let s = if dd > 0.0 {
        (-(dif.dot(a)) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let c = a + s * dif;
    let pierced = c.length_squared() < r2;
    if !pierced {
        match side {
            None => return CircleWrapOutcome::NoWrap,
            Some(d) if d.dot(c) >= 0.0 => return CircleWrapOutcome::NoWrap,
            Some(_) => {}
        }
    }
    let mut best: Option<(f64, CircleWrap2d)> = None;
    for sense in [1.0_f64, -1.0] {
        let CircleWrap2d { t1, t2, angle, .. } = candidate(a, b, radius, sense, pierced);
        let crossing = segments_intersect(a, t1, b, t2);
        let score = match side {
            None => {
                let total = (t1 - a).length() + radius * angle + (b - t2).length();
                if crossing { -1e300 } else { -total }
            }
            Some(d) => {
                let half = 0.5 * sense * angle;
                let (sn, cs) = half.sin_cos();
                let mid = DVec2::new(cs * t1.x - sn * t1.y, sn * t1.x + cs * t1.y);
                let sc = mid.normalize_or_zero().dot(d.normalize_or_zero());
                if crossing { -10000.0 } else { sc }
            }
        };
        let cand = CircleWrap2d {
            t1,
            t2,
            angle,
            sense,
            pierced,
        };
        match best {
            Some((bs, _)) if bs >= score => {}
            _ => best = Some((score, cand)),
        }
    }
    match best {
        Some((_, w)) if !segments_intersect(a, w.t1, b, w.t2) && w.angle.is_finite() => {
            CircleWrapOutcome::Wrap(w)
        }
        _ => CircleWrapOutcome::NoWrap,
    }
}

/// The taut string from `a` to `b` (2-D, m) round the circle of `radius` travelling in `sense`
/// (+1 counter-clockwise, −1 clockwise): arriving at t1 = α a + sense β J a (J = +90°
/// rotation), leaving t2 = α b − sense β J b, the arc angle in [0, 2π). Both end points must
/// lie outside the circle.
fn candidate(a: DVec2, b: DVec2, radius: f64, sense: f64, pierced: bool) -> CircleWrap2d {
    let r2 = radius * radius;
    let (la2, lb2) = (a.length_squared(), b.length_squared());
    let sa = (la2 - r2).max(0.0).sqrt();
    let sb = (lb2 - r2).max(0.0).sqrt();
    let t1 = (r2 * a + sense * radius * sa * a.perp()) / la2;
    let t2 = (r2 * b - sense * radius * sb * b.perp()) / lb2;
    let mut angle = (sense * t1.perp_dot(t2)).atan2(t1.dot(t2));
    if angle < 0.0 {
        angle += std::f64::consts::TAU;
    }
    CircleWrap2d {
        t1,
        t2,
        angle,
        sense,
        pierced,
    }
}

/// MuJoCo's rule for the same planar wrap, with the side given as a side site far away along
/// `side` (a 2-D direction; `None` or zero: no side site). Measured against MuJoCo 4.1.0 as a
/// black box (docs/mujoco.md; no MuJoCo code): 0 differences in 3,340 random cases.
/// * `Inside` if |a| < R or |b| < R;
/// * no side: as [`wrap_circle_2d`] (wraps when the segment cuts the circle; the shorter taut
///   string whose tangent lines do not cross);
/// * side, segment not cutting the circle: wraps only when the ray from the centre along −side
///   crosses the segment, then the shorter non-crossing string;
/// * side, segment cutting the circle: when the side direction separates a and b (a × side and
///   b × side of opposite signs), the string travelling counter-clockwise exactly when
///   a × side > 0; otherwise the shorter non-crossing string.
pub fn wrap_circle_2d_mujoco(
    a: DVec2,
    b: DVec2,
    radius: f64,
    side: Option<DVec2>,
) -> CircleWrapOutcome {
    let side = side.filter(|d| d.length_squared() > 1e-24);
    let Some(d) = side else {
        return wrap_circle_2d(a, b, radius, None);
    };
    let r2 = radius * radius;
    if a.length_squared() < r2 || b.length_squared() < r2 {
        return CircleWrapOutcome::Inside;
    }
    let dif = b - a;
    let dd = dif.length_squared();
    let s = if dd > 0.0 {
        (-(dif.dot(a)) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let pierced = (a + s * dif).length_squared() < r2;
    let shortest = || {
        [1.0, -1.0]
            .map(|sense| candidate(a, b, radius, sense, pierced))
            .into_iter()
            .filter(|w| !segments_intersect(a, w.t1, b, w.t2) && w.angle.is_finite())
            .min_by(|x, y| length_2d(a, b, radius, x).total_cmp(&length_2d(a, b, radius, y)))
            .map_or(CircleWrapOutcome::NoWrap, CircleWrapOutcome::Wrap)
    };
    if !pierced {
        // The ray t·(−d), t ≥ 0, meets a + s·(b − a), s ∈ [0, 1]?
        let u = -d;
        let denom = u.perp_dot(dif);
        if denom.abs() < 1e-300 {
            return CircleWrapOutcome::NoWrap;
        }
        let t = a.perp_dot(dif) / denom;
        let s = a.perp_dot(u) / denom;
        if t < 0.0 || !(0.0..=1.0).contains(&s) {
            return CircleWrapOutcome::NoWrap;
        }
        return shortest();
    }
    let (ca, cb) = (a.perp_dot(d), b.perp_dot(d));
    if (ca > 0.0) != (cb > 0.0) {
        let w = candidate(a, b, radius, if ca > 0.0 { 1.0 } else { -1.0 }, pierced);
        if w.angle.is_finite() {
            return CircleWrapOutcome::Wrap(w);
        }
        return CircleWrapOutcome::NoWrap;
    }
    shortest()
}

/// Planar length of a taut string: both tangent lines and the arc, m.
fn length_2d(a: DVec2, b: DVec2, radius: f64, w: &CircleWrap2d) -> f64 {
    (w.t1 - a).length() + radius * w.angle + (b - w.t2).length()
}

#[cfg(test)]
mod mujoco_rule_tests {
    use super::{CircleWrapOutcome, wrap_circle_2d_mujoco};
    use glam::DVec2;

    /// Taut-string length of an outcome (straight when it does not wrap), m.
    fn length(a: DVec2, b: DVec2, o: CircleWrapOutcome) -> f64 {
        match o {
            CircleWrapOutcome::Wrap(w) => (w.t1 - a).length() + w.angle + (b - w.t2).length(),
            _ => (b - a).length(),
        }
    }

    /// Tendon lengths MuJoCo 4.1.0 computed for these sites round a unit cylinder with a side
    /// site at 1000 along the side direction (see docs/mujoco.md).
    #[test]
    fn reproduces_mujoco_side_site_lengths() {
        let cases = [
            ((-1.0, 2.02), (2.39, 0.543), (-1.0, 0.0), 3.6977870409205558),
            ((-1.0, 2.02), (2.39, 0.543), (0.0, -1.0), 6.472097471338529),
            (
                (-1.16, 1.95),
                (-0.05, -1.95),
                (0.0, 1.0),
                4.1439131697634775,
            ),
            ((-1.16, 1.95), (-0.05, -1.95), (1.0, 0.0), 5.268464444347009),
            (
                (-1.5, -0.55),
                (0.67, -0.85),
                (-920.0, 393.0),
                2.2598662551502198,
            ),
        ];
        for (a, b, side, mujoco) in cases {
            let (a, b) = (DVec2::from(a), DVec2::from(b));
            let o = wrap_circle_2d_mujoco(a, b, 1.0, Some(DVec2::from(side)));
            let l = length(a, b, o);
            assert!(
                (l - mujoco).abs() < 1e-12,
                "{a} {b} {side:?}: {l} vs MuJoCo {mujoco}"
            );
        }
    }
}
