//! Wrapping a straight path segment over a cylinder (axis = wrap frame z, centred, extent
//! z ∈ [−length/2, length/2]): OpenSim 4.6's `WrapCylinder::wrapLine` ported literally, and the
//! exact geodesic (a helix on the unrolled cylinder, as MuJoCo computes it).
//!
//! All points are in the wrap frame; lengths in metres.

use std::cmp::Ordering;

use glam::{DQuat, DVec2, DVec3};

use super::wrap::{
    WrapContext, WrapCylinder, WrapResult, WrapShapeError, WrapSide, WrapStatus, WrapSurface,
    all_finite, check_positive, display_point_count, dsign, opensim_axis_sign, side_direction,
};
use super::wrap_circle::{CircleWrapOutcome, PlanarWrap, wrap_circle_2d, wrap_circle_2d_mujoco};

/// OpenSim's tangency threshold for the spiral refinement, rad (0.1°; the source comment says 1°).
pub const TANGENCY_THRESHOLD: f64 = 0.1 * std::f64::consts::PI / 180.0;
/// OpenSim's maximum number of tangency refinement restarts.
pub const MAX_TANGENCY_ITERATIONS: usize = 100;

/// Validates a wrap cylinder: `radius` and `length` (m) must be finite and > 0.
///
/// The wrap functions never panic on a bad cylinder; they return
/// `WrapResult::straight(WrapStatus::NoWrap)`. Call this at model-building time to report it.
pub fn check_cylinder(cyl: &WrapCylinder) -> Result<(), WrapShapeError> {
    check_positive("cylinder", "radius", cyl.radius)?;
    check_positive("cylinder", "length", cyl.length)
}

/// OpenSim `WrapMath::IntersectLines`: closest points of the lines p1→p2 and p3→p4.
/// Returns (point on line 1, its parameter as a fraction of |p2−p1|, point on line 2), or `None`
/// for parallel lines (OpenSim returns false there). Inlined so that a caller that uses only
/// some outputs does not pay for the others (the outputs it uses keep their bits).
#[inline(always)]
fn intersect_lines(p1: DVec3, p2: DVec3, p3: DVec3, p4: DVec3) -> Option<(DVec3, f64, DVec3)> {
    let v1 = p2 - p1;
    let mag1 = v1.length();
    let v2 = p4 - p3;
    let mag2 = v2.length();
    if mag1 == 0.0 || mag2 == 0.0 {
        return None;
    }
    closest_points(p1, p3, v1 / mag1, mag1, v2 / mag2)
}

/// The common end of [`intersect_lines`] and [`intersect_lines_vertical`]: the closest points
/// of the lines through `p1` and `p3` with unit directions `v1` and `v2` (`mag1` = |p2 − p1|),
/// in OpenSim's operations and order.
#[inline(always)]
fn closest_points(
    p1: DVec3,
    p3: DVec3,
    v1: DVec3,
    mag1: f64,
    v2: DVec3,
) -> Option<(DVec3, f64, DVec3)> {
    let cross = v1.cross(v2);
    let denom = cross.length_squared();
    if denom.abs() <= 2e-13 {
        return None;
    }
    let d = p3 - p1;
    let t = d.dot(v1.cross(cross)) / denom;
    let s = d.dot(v2.cross(cross)) / denom;
    Some((p1 + s * v1, s / mag1, p3 + t * v2))
}

/// [`intersect_lines`] for a second line parallel to the z axis: `p3` and `p4` with the same
/// finite x and y bits. Then p4 − p3 is exactly (+0, +0, Δz), so the second unit direction is
/// exactly (+0, +0, Δz/|Δz|), and its two zero divisions (and, where the root is |Δz|, the
/// third) need not run. Every other operation is the general function's, in its order, so the
/// bits are the same (`vertical_intersection_matches_the_general_function`). Other inputs
/// take the general function.
#[inline(always)]
fn intersect_lines_vertical(
    p1: DVec3,
    p2: DVec3,
    p3: DVec3,
    p4: DVec3,
) -> Option<(DVec3, f64, DVec3)> {
    let dz = p4.z - p3.z;
    let mag2 = (dz * dz).sqrt();
    let vertical = p3.x.to_bits() == p4.x.to_bits()
        && p3.y.to_bits() == p4.y.to_bits()
        && p3.x.is_finite()
        && p3.y.is_finite()
        && mag2.is_finite()
        && mag2 != 0.0;
    if !vertical {
        return intersect_lines(p1, p2, p3, p4);
    }
    let v1 = p2 - p1;
    let mag1 = v1.length();
    if mag1 == 0.0 {
        return None;
    }
    let v1 = v1 / mag1;
    // dz / |dz| is exactly ±1.
    let e = if mag2 == dz.abs() {
        1.0f64.copysign(dz)
    } else {
        dz / mag2
    };
    closest_points(p1, p3, v1, mag1, DVec3::new(0.0, 0.0, e))
}

/// OpenSim `WrapMath::GetClosestPointOnLineToPoint` (`line` need not be unit); `None` when
/// `line` is zero (OpenSim then yields a point that never passes the callers' tests).
fn closest_point_on_line(pt: DVec3, line_pt: DVec3, line: DVec3) -> Option<DVec3> {
    let dir = line.try_normalize()?;
    Some(line_pt + (pt - line_pt).dot(dir) * dir)
}

/// OpenSim `WrapMath::IntersectLineSegPlane` (plane n·x + d = 0, tolerance 1e-5).
fn intersect_line_seg_plane(pt1: DVec3, pt2: DVec3, n: DVec3, d: f64) -> Option<DVec3> {
    let v = pt2 - pt1;
    let dot = v.dot(n);
    if dot.abs() < 1e-5 {
        return None;
    }
    let t = (-d - n.dot(pt1)) / dot;
    if !(-1e-5..=1.0 + 1e-5).contains(&t) {
        return None;
    }
    Some(pt1 + t * v)
}

/// Unit angle in [0, π] between two vectors (acos of the clamped normalised dot).
fn angle_between(a: DVec3, b: DVec3) -> f64 {
    angle_cosine(a, b).acos()
}

/// The clamped normalised dot product of two vectors, whose acos is [`angle_between`].
#[inline(always)]
fn angle_cosine(a: DVec3, b: DVec3) -> f64 {
    (a.dot(b) / (a.length() * b.length())).clamp(-1.0, 1.0)
}

/// `angle_between(x.0, x.1).partial_cmp(&angle_between(y.0, y.1))`, from the cosines where
/// they are more than 1e-12 apart: acos is decreasing with slope at least 1 in magnitude, so
/// the angles are then at least 1e-12 apart, far beyond acos's rounding (~1e-16), and ordered
/// opposite to the cosines. The two acos run only for closer (or NaN) cosines.
#[inline(always)]
fn angle_order(x: (DVec3, DVec3), y: (DVec3, DVec3)) -> Option<Ordering> {
    let (cx, cy) = (angle_cosine(x.0, x.1), angle_cosine(y.0, y.1));
    if cx > cy + 1e-12 {
        Some(Ordering::Less)
    } else if cy > cx + 1e-12 {
        Some(Ordering::Greater)
    } else {
        cx.acos().partial_cmp(&cy.acos())
    }
}

/// The spiral of OpenSim's `_make_spiral_path` between r1 and r2.
#[derive(Clone, Copy)]
struct Spiral {
    r1a: DVec3,
    axial: DVec3,
    uu: DVec3,
    ax: DVec3,
    sense: f64,
    theta: f64,
    radius: f64,
}

impl Spiral {
    fn new(r1: DVec3, r2: DVec3, radius: f64, long_wrap: bool) -> Spiral {
        let r1a = DVec3::new(0.0, 0.0, r1.z);
        let r2a = DVec3::new(0.0, 0.0, r2.z);
        let uu = (r1 - r1a) / radius;
        let vv = (r2 - r2a) / radius;
        let mut theta = angle_between(uu, vv);
        if long_wrap {
            theta = std::f64::consts::TAU - theta;
        }
        let ax = uu.cross(vv).try_normalize().unwrap_or(DVec3::Z);
        Spiral {
            r1a,
            axial: r2a - r1a,
            uu,
            ax,
            sense: if long_wrap { -1.0 } else { 1.0 },
            theta,
            radius,
        }
    }

    /// The same spiral between tangent points at heights `z1`, `z2` (the same plane positions):
    /// only the axial rise changes. Bit for bit [`Spiral::new`] of points whose x and y are those
    /// this spiral was built from.
    fn at_heights(&self, z1: f64, z2: f64) -> Spiral {
        let r1a = DVec3::new(0.0, 0.0, z1);
        let r2a = DVec3::new(0.0, 0.0, z2);
        Spiral {
            r1a,
            axial: r2a - r1a,
            ..*self
        }
    }

    /// Helix length sqrt((Rθ)² + Δz²), m.
    fn length(&self) -> f64 {
        (self.radius * self.theta).hypot(self.axial.length())
    }

    /// OpenSim's sample count n = ⌊length / 2 mm⌋ from sqrt(a² + b²) instead of
    /// `hypot(a, b)` ([`Spiral::length`]), when that cannot change it: both are within a few
    /// units in the last place of the helix length, so if length / 2 mm is further than
    /// 1e-9·(1 + itself) from a whole number, both floors are the same. `None` where it is
    /// that close, or not finite (then the caller takes [`Spiral::length`]).
    fn sample_count_away_from_steps(&self) -> Option<usize> {
        let (a, b) = (self.radius * self.theta, self.axial.length());
        let q = (a * a + b * b).sqrt() / 0.002;
        // Below 2^53 the truncating cast is the floor, and exact back in f64 (no libm call).
        if !(0.0..9.0e15).contains(&q) {
            return None;
        }
        let n = q as usize;
        let whole = n as f64;
        let margin = 1e-9 * (1.0 + q);
        (q - whole > margin && whole + 1.0 - q > margin).then_some(n)
    }

    /// The squared axial rises Δz² (as `axial.z * axial.z`) for which this spiral's plane
    /// keeps OpenSim's sample count `n`: those that put the helix length between
    /// 2 mm · (n + 10⁻⁶) and 2 mm · (n + 1 − 10⁻⁶). Rounding moves the bounds and the length by
    /// about 10⁻¹⁶ of L², far inside that band for any n below 10⁶ (a 2 km helix), so a rise
    /// inside them gives ⌊length / 2 mm⌋ = n. An empty range (lo > hi) for larger n.
    fn rises_keeping_sample_count(&self, n: usize) -> (f64, f64) {
        if n >= 1_000_000 {
            return (f64::INFINITY, f64::NEG_INFINITY);
        }
        let arc = self.radius * self.theta;
        let lo = 0.002 * (n as f64 + 1e-6);
        let hi = 0.002 * (n as f64 + 1.0 - 1e-6);
        (lo * lo - arc * arc, hi * hi - arc * arc)
    }

    /// OpenSim `_calc_spiral_wrap_point` at fraction `t`.
    fn point(&self, t: f64) -> DVec3 {
        self.point_from(self.turned(t), t)
    }

    /// The plane part of [`Spiral::point`]: uu turned about the spiral's axis by its share `t`
    /// of θ. It depends only on the plane geometry (ax, sense, θ, uu) and `t`, not on the heights.
    fn turned(&self, t: f64) -> DVec3 {
        DQuat::from_axis_angle(self.ax, self.sense * t * self.theta) * self.uu
    }

    /// [`Spiral::point`] from its plane part `turned` = [`Spiral::turned`]`(t)`.
    fn point_from(&self, turned: DVec3, t: f64) -> DVec3 {
        self.r1a + self.radius * turned + t * self.axial
    }
}

/// What the tangency refinement keeps for one spiral plane and sample count n: t = 1/n, the
/// plane parts of the points at t and 1 − t ([`Spiral::turned`]), and the squared axial rises
/// for which n is certainly the same ([`Spiral::rises_keeping_sample_count`]).
#[derive(Clone, Copy)]
struct KeptSamples {
    n: usize,
    t: f64,
    u1: DVec3,
    u2: DVec3,
    rise_sq_lo: f64,
    rise_sq_hi: f64,
}

/// OpenSim `_adjust_tangent_point`: if the angles with the axis of (r − pt) and (w − r) differ
/// by more than 0.1°, move r by 1.5× its axial offset to where the line pt → w passes the
/// axis-parallel line through r, and return true. When those lines are parallel OpenSim's
/// `IntersectLines` leaves its output unset; r is then not moved, but the call still counts as
/// an adjustment (OpenSim sets its flag regardless).
///
/// The angles are only computed when a bracket of their difference from the cosines cannot
/// decide ([`cosines_differ`]).
///
/// The intersection is [`intersect_lines_vertical`] (the line through r is parallel to the
/// axis), with the bits of [`intersect_lines`].
#[inline(always)]
fn adjust_tangent_point(pt: DVec3, r: &mut DVec3, w: DVec3) -> bool {
    if !tangent_angles_differ(pt, *r, w) {
        return false;
    }
    let p_a = DVec3::new(r.x, r.y, pt.z);
    let w_a = DVec3::new(r.x, r.y, w.z);
    if let Some((_, _, int)) = intersect_lines_vertical(pt, w, p_a, w_a) {
        *r += 1.5 * (int - *r);
    }
    true
}

/// Whether the angles with the axis of (r − pt) and (w − r) differ by more than OpenSim's
/// tangency threshold (the test of [`adjust_tangent_point`]).
#[inline(always)]
fn tangent_angles_differ(pt: DVec3, r: DVec3, w: DVec3) -> bool {
    let dn = DVec3::Z;
    let pr = (r - pt).normalize_or_zero();
    let rw = (w - r).normalize_or_zero();
    cosines_differ(pr.dot(dn).clamp(-1.0, 1.0), rw.dot(dn).clamp(-1.0, 1.0))
}

/// Whether |acos a − acos b| > OpenSim's tangency threshold, for cosines `a`, `b` in [−1, 1]
/// (NaN: true, as OpenSim's `!(|acos a − acos b| <= threshold)` says).
///
/// |acos a − acos b| ≥ |a − b| (the slope of acos is at least 1 in magnitude), and by the mean
/// value theorem acos a − acos b = (b − a) / sqrt(1 − c²) for some c between a and b, so
/// |a − b| / sqrt(1 − c²) at the smallest and the largest |c| bracket the angle difference. A
/// bracket clear of the threshold by 1e-9 rad (acos rounds to ~1e-16) decides as the angles
/// would; the two acos are computed only in between.
#[inline(always)]
fn cosines_differ(a: f64, b: f64) -> bool {
    let (below, above) = (TANGENCY_THRESHOLD - 1e-9, TANGENCY_THRESHOLD + 1e-9);
    // NaN cosines fail every comparison and go to the angle test.
    let d = (a - b).abs();
    if d > above {
        return true;
    }
    let c_max = a.abs().max(b.abs());
    let c_min = if (a < 0.0) != (b < 0.0) {
        0.0
    } else {
        a.abs().min(b.abs())
    };
    if d * d < below * below * (1.0 - c_max * c_max) {
        return false;
    }
    if d * d > above * above * (1.0 - c_min * c_min) {
        return true;
    }
    let within = (a.acos() - b.acos()).abs() <= TANGENCY_THRESHOLD;
    !within
}

/// OpenSim 4.6 `_make_spiral_path`'s tangency refinement, ported literally: at most 100
/// restarts; each builds the spiral r1 → r2, takes n = ⌊length / 2 mm⌋ samples and, for
/// n ≥ 2, adjusts r1 against the spiral point at t = 1/n and then r2 against the point at
/// 1 − 1/n. OpenSim 4.6 computes both points with a lambda that reads r1 by reference, so the
/// second is taken from the r1 the first adjustment has already moved (the pass's angle and
/// axial rise kept); that detail decides where OpenSim stops inside its 0.1° band. Plane
/// positions are kept (r moves along the axis only).
///
/// Inputs: end points and preliminary tangent points (wrap frame, m), radius (m), long-wrap
/// flag. Output: the refined (r1, r2) and the spiral between them.
fn refine_tangent_heights(
    p1: DVec3,
    p2: DVec3,
    mut r1: DVec3,
    mut r2: DVec3,
    radius: f64,
    long_wrap: bool,
) -> (DVec3, DVec3, Spiral) {
    // The adjustments move r1 and r2 along the axis only (their x and y keep their bits), so
    // the spiral's plane geometry (two normalisations, an acos) is rebuilt only if they change.
    let plane = |r1: DVec3, r2: DVec3| [r1.x, r1.y, r2.x, r2.y].map(f64::to_bits);
    let mut built = plane(r1, r2);
    let mut sp = Spiral::new(r1, r2, radius, long_wrap);
    // The plane parts of the two sampled points and t = 1/n, kept while the plane and the
    // sample count n stay the same (they are then the same function of the same inputs), with
    // the squared axial rises for which n is certainly the same: the loop then neither waits
    // for the helix length (two square roots and a division) nor recomputes them.
    let mut kept: Option<KeptSamples> = None;
    for _ in 0..MAX_TANGENCY_ITERATIONS {
        if plane(r1, r2) == built {
            sp = sp.at_heights(r1.z, r2.z);
        } else {
            built = plane(r1, r2);
            sp = Spiral::new(r1, r2, radius, long_wrap);
            kept = None;
        }
        let rise_sq = sp.axial.z * sp.axial.z;
        let samples = match kept {
            Some(k) if k.rise_sq_lo <= rise_sq && rise_sq <= k.rise_sq_hi => k,
            _ => {
                let n = match sp.sample_count_away_from_steps() {
                    Some(n) => n,
                    None => {
                        let length = sp.length();
                        if !length.is_finite() {
                            break;
                        }
                        (length / 0.002) as usize
                    }
                };
                if n < 2 {
                    break;
                }
                let (rise_sq_lo, rise_sq_hi) = sp.rises_keeping_sample_count(n);
                let k = match kept {
                    Some(k) if k.n == n => KeptSamples {
                        rise_sq_lo,
                        rise_sq_hi,
                        ..k
                    },
                    _ => {
                        let t = 1.0 / n as f64;
                        KeptSamples {
                            n,
                            t,
                            u1: sp.turned(t),
                            u2: sp.turned(1.0 - t),
                            rise_sq_lo,
                            rise_sq_hi,
                        }
                    }
                };
                kept = Some(k);
                k
            }
        };
        let KeptSamples { t, u1, u2, .. } = samples;
        let z1 = r1.z;
        let adjusted1 = adjust_tangent_point(p1, &mut r1, sp.point_from(u1, t));
        let w2 = sp.point_from(u2, 1.0 - t) + DVec3::new(0.0, 0.0, r1.z - z1);
        let adjusted2 = adjust_tangent_point(p2, &mut r2, w2);
        if !(adjusted1 || adjusted2) {
            break;
        }
    }
    // The spiral through the refined points: the loop's own where the plane is the same
    // (bit for bit `Spiral::new` there, for finite heights).
    let spiral = if plane(r1, r2) == built && r1.z.is_finite() && r2.z.is_finite() {
        sp.at_heights(r1.z, r2.z)
    } else {
        Spiral::new(r1, r2, radius, long_wrap)
    };
    (r1, r2, spiral)
}

/// Helix display points from a spiral, ≥ 8 points, ends included.
fn spiral_points(sp: &Spiral, length: f64) -> Vec<DVec3> {
    let n = display_point_count(length);
    (0..n)
        .map(|k| sp.point(k as f64 / (n - 1) as f64))
        .collect()
}

/// OpenSim 4.6 `WrapCylinder::wrapLine` (and `_make_spiral_path`), ported literally.
///
/// Inputs: segment end points `p1`, `p2` (wrap frame, m), the cylinder, OpenSim's quadrant,
/// the previous wrap (accepted for interface symmetry: OpenSim copies it into the result but the
/// cylinder algorithm never reads it) and `refine_tangency`. Output: the wrap result.
///
/// Steps: `InsideRadius` if either point is nearer the axis than R; closest points between the
/// segment and the axis (`IntersectLines`, fractions); unconstrained: `MandatoryWrap` iff that
/// distance < R and 0 < t12 < 1, else `NoWrap`; preliminary tangent points in the planes ⟂
/// axis; constrained: OpenSim's 5-case table on the signs of the candidates along the wrap
/// axis with the α/β comparison, long wrap if Σ(rᵢ−pᵢ)·Σ(rᵢ−pᵢᵢ) < 0 (a constrained segment
/// that misses the cylinder still wraps, `Wrapped`, when p1, p2 are on opposite sides of the
/// wrap-axis plane and the closest line point is off the constrained side); the apex heuristic
/// slides r1, r2 along ±10·ẑ onto the plane (p1, p2, apex); `NoWrap` when both r1.z and r2.z are
/// beyond ±length/2; wrap_length = sqrt((Rθ)² + Δz²) (θ → 2π − θ for a long wrap).
///
/// `refine_tangency`: OpenSim's spiral tangency refinement, which in OpenSim 4.6 runs only when
/// the path has more than one PathWrap (`!singleWrap`, checked in `_make_spiral_path`): pass
/// `false` for a path whose only wrap object is this cylinder (this reproduces the oracles to
/// 1e-15), `true` otherwise. OpenSim slides r1 and r2 along the axis until both segments are
/// within 0.1° of tangent to the spiral (`refine_tangent_heights`, a literal port including
/// OpenSim 4.6's in-place r1 when it samples the point for r2; without that detail the port
/// stopped elsewhere in the band, and Rajagopal gastrocnemius moment arms differed from
/// OpenSim's by up to 4.0e-5 m).
///
/// Where OpenSim's source reads uninitialised or NaN values (segment parallel to the axis,
/// degenerate apex plane) this port takes the branch those values lead to: no slide, and for a
/// constrained parallel segment the closest line point is taken to be p1. Non-finite input or a
/// bad cylinder gives `WrapResult::straight(WrapStatus::NoWrap)`.
pub fn wrap_cylinder_opensim(
    p1: DVec3,
    p2: DVec3,
    cyl: &WrapCylinder,
    side: WrapSide,
    previous: Option<&WrapResult>,
    refine_tangency: bool,
) -> WrapResult {
    let _ = previous;
    cylinder_opensim(p1, p2, cyl, side, refine_tangency, true)
}

/// [`wrap_cylinder_opensim`], with the helix display points only when `display_points` (else
/// `surface_points` is empty; every other field is the same).
fn cylinder_opensim(
    p1: DVec3,
    p2: DVec3,
    cyl: &WrapCylinder,
    side: WrapSide,
    refine_tangency: bool,
    display_points: bool,
) -> WrapResult {
    if !all_finite(&[p1, p2]) || check_cylinder(cyl).is_err() {
        return WrapResult::straight(WrapStatus::NoWrap);
    }
    let radius = cyl.radius;
    let r_sq = radius * radius;
    let no_wrap = || WrapResult::straight(WrapStatus::NoWrap);
    let (wrap_axis, wrap_sign) = opensim_axis_sign(side);
    let constrained = wrap_sign != 0;
    let mut status = WrapStatus::Wrapped;
    let mut far_side_wrap = false;
    let mut long_wrap = false;

    if p1.truncate().length_squared() < r_sq || p2.truncate().length_squared() < r_sq {
        return WrapResult::straight(WrapStatus::InsideRadius);
    }

    let cyl_start = DVec3::new(0.0, 0.0, -0.5 * cyl.length);
    let cyl_end = DVec3::new(0.0, 0.0, 0.5 * cyl.length);
    let inter = intersect_lines_vertical(p1, p2, cyl_start, cyl_end);
    let near12 = inter.map(|(n, _, _)| n).unwrap_or(p1);
    let pierces = match inter {
        Some((n12, t12, n00)) => n12.distance_squared(n00) < r_sq && t12 > 0.0 && t12 < 1.0,
        None => false,
    };
    if !constrained {
        if pierces {
            status = WrapStatus::MandatoryWrap;
        } else {
            return no_wrap();
        }
    }

    let p11 = DVec3::new(0.0, 0.0, p1.z);
    let p22 = DVec3::new(0.0, 0.0, p2.z);
    let candidates = |p: DVec3, pa: DVec3| {
        let v = p - pa;
        let dist = v.length();
        let vv = v / dist;
        let sin_theta = radius / dist;
        let d1 = radius * sin_theta;
        let pp = pa + d1 * vv;
        let d2 = (r_sq - d1 * d1).max(0.0).sqrt();
        let uu = DVec3::Z.cross(vv);
        (pp + d2 * uu, pp - d2 * uu, dist)
    };
    let (r1a, r1b, p11_dist) = candidates(p1, p11);
    let (r2a, r2b, p22_dist) = candidates(p2, p22);

    let (mut r1, mut r2);
    if constrained {
        let ws = wrap_sign;
        let s1 = dsign(p1[wrap_axis]);
        let s2 = dsign(p2[wrap_axis]);
        if s1 == ws || s2 == ws {
            if pierces {
                status = WrapStatus::MandatoryWrap;
            } else if s1 != s2 && dsign(near12[wrap_axis]) != ws {
                status = WrapStatus::Wrapped;
            } else {
                return no_wrap();
            }
        }
        let r1am = r1a - p11;
        let r1bm = r1b - p11;
        let r2am = r2a - p22;
        let r2bm = r2b - p22;
        // alpha = ∠(r1am, r2bm) against beta = ∠(r1bm, r2am); OpenSim compares the angles.
        let order = angle_order((r1am, r2bm), (r1bm, r2am));
        let alpha_le_beta = matches!(order, Some(Ordering::Less | Ordering::Equal));
        let alpha_gt_beta = order == Some(Ordering::Greater);
        let on = |v: DVec3| dsign(v[wrap_axis]) == ws;
        let (a_on, b_on) = (on(r1a), on(r1b));
        if a_on && b_on {
            if on(r2a) {
                (r1, r2) = (r1b, r2a);
                far_side_wrap = alpha_le_beta;
            } else {
                (r1, r2) = (r1a, r2b);
                far_side_wrap = alpha_gt_beta;
            }
        } else if a_on {
            (r1, r2) = (r1a, r2b);
            far_side_wrap = alpha_gt_beta;
        } else if b_on || on(r2a) {
            // OpenSim's cases "only r1b on the active side" and "neither r1 candidate, r2a
            // on the active side" (identical bodies).
            (r1, r2) = (r1b, r2a);
            far_side_wrap = alpha_le_beta;
        } else if on(r2b) {
            (r1, r2) = (r1a, r2b);
            far_side_wrap = alpha_gt_beta;
        } else {
            // None of the four candidates is on the active side.
            (r1, r2) = if alpha_gt_beta {
                (r1a, r2b)
            } else {
                (r1b, r2a)
            };
            far_side_wrap = true;
        }
        let sum_musc = (r1 - p1) + (r2 - p2);
        let sum_r = (r1 - p11) + (r2 - p22);
        if sum_r.dot(sum_musc) < 0.0 {
            long_wrap = true;
        }
    } else {
        let r1am = (r1a - p11).normalize_or_zero();
        let r1bm = (r1b - p11).normalize_or_zero();
        let r2am = (r2a - p22).normalize_or_zero();
        let r2bm = (r2b - p22).normalize_or_zero();
        let dot1 = r1am.dot(r2am);
        let dot2 = r1am.dot(r2bm);
        let dot3 = r1bm.dot(r2am);
        let dot4 = r1bm.dot(r2bm);
        (r1, r2) = if dot1 > dot2 && dot1 > dot3 && dot1 > dot4 {
            (r1a, r2a)
        } else if dot2 > dot3 && dot2 > dot4 {
            (r1a, r2b)
        } else if dot3 > dot4 {
            (r1b, r2a)
        } else {
            (r1b, r2b)
        };
    }

    // Apex heuristic: the point of the segment at the ratio of the axis distances, its axis
    // point, the plane (p1, p2, axis point), the two apex candidates on the cylinder.
    let t = p11_dist / (p11_dist + p22_dist);
    let mpt = p1 + t * (p2 - p1);
    let axispt = DVec3::new(0.0, 0.0, mpt.z);
    let l1 = (p1 - axispt).normalize_or_zero();
    let l2 = (p2 - axispt).normalize_or_zero();
    if let Some(pn) = l1.cross(l2).try_normalize() {
        let vert1 = DVec3::Z.cross(pn).normalize_or_zero();
        let vert2 = pn.cross(DVec3::Z).normalize_or_zero();
        let apex1 = axispt + radius * vert1;
        let apex2 = axispt + radius * vert2;
        let dist1 = mpt.distance_squared(apex1);
        let dist2 = mpt.distance_squared(apex2);
        let apex = if far_side_wrap == (dist1 < dist2) {
            apex2
        } else {
            apex1
        };
        let uu = (p1 - apex).normalize_or_zero();
        let vv = (p2 - apex).normalize_or_zero();
        if let Some(pn) = uu.cross(vv).try_normalize() {
            let d = -p1.dot(pn);
            let r1p = intersect_line_seg_plane(r1 - 10.0 * DVec3::Z, r1 + 10.0 * DVec3::Z, pn, d);
            let r2p = intersect_line_seg_plane(r2 - 10.0 * DVec3::Z, r2 + 10.0 * DVec3::Z, pn, d);
            if let Some(r1p) = r1p
                && let Some(c) = closest_point_on_line(r1p, p11, p22)
                && c.distance_squared(p22) < p11.distance_squared(p22)
            {
                r1 = r1p;
            }
            if let Some(r2p) = r2p
                && let Some(c) = closest_point_on_line(r2p, p22, p11)
                && c.distance_squared(p11) < p22.distance_squared(p11)
            {
                r2 = r2p;
            }
        }
    }

    let half = 0.5 * cyl.length;
    if (r1.z < -half || r1.z > half) && (r2.z < -half || r2.z > half) {
        return no_wrap();
    }

    // _make_spiral_path with the optional tangency refinement.
    let spiral = if refine_tangency {
        let spiral;
        (r1, r2, spiral) = refine_tangent_heights(p1, p2, r1, r2, radius, long_wrap);
        spiral
    } else {
        Spiral::new(r1, r2, radius, long_wrap)
    };
    let wrap_length = spiral.length();
    if !wrap_length.is_finite() || !all_finite(&[r1, r2]) {
        return no_wrap();
    }
    WrapResult {
        status,
        r1,
        r2,
        wrap_length,
        surface_points: if display_points {
            spiral_points(&spiral, wrap_length)
        } else {
            Vec::new()
        },
    }
}

/// Exact shortest path over an infinite cylinder about the wrap frame z axis (geodesic): the
/// taut string in the projection onto the xy plane (see
/// [`wrap_circle_2d`]) lifted to a helix on the unrolled
/// cylinder, as MuJoCo's `mju_wrap` does: with L0, arc, L1 the planar lengths,
/// z1 = z_p1 + Δz·L0/H, z2 = z_p1 + Δz·(L0+arc)/H, H = L0+arc+L1, and
/// wrap_length = sqrt(arc² + (z2−z1)²).
///
/// Inputs: end points (wrap frame, m), the cylinder, the side. Output: the wrap result with
/// helix display points (~2 mm, ≥ 8).
///
/// When it wraps: `InsideRadius` if an end point is nearer the axis than R; unconstrained:
/// when the projected segment passes strictly inside the circle (`MandatoryWrap`); with a ±x or
/// ±y side also when the projected segment point nearest the axis lies on the forbidden side
/// (`Wrapped`, the string is pulled round the required side; MuJoCo side-site rule). A ±z side
/// has no component in the plane of the circle and is ignored. The cylinder's `length` is
/// ignored (infinite cylinder, like MuJoCo), so the length is continuous in p1 and p2 when
/// unconstrained and its gradient w.r.t. p1 is (p1 − r1)/|p1 − r1|.
///
/// Non-finite input or a bad cylinder gives `WrapResult::straight(WrapStatus::NoWrap)`.
pub fn wrap_cylinder_geodesic(
    p1: DVec3,
    p2: DVec3,
    cyl: &WrapCylinder,
    side: WrapSide,
) -> WrapResult {
    cylinder_taut_string(p1, p2, cyl, side, wrap_circle_2d)
}

/// MuJoCo's cylinder wrap ([`WrapMode::MuJoCo`](super::wrap::WrapMode)): as
/// [`wrap_cylinder_geodesic`], with MuJoCo's side-site rule ([`wrap_circle_2d_mujoco`]) for a
/// ±x or ±y side in the plane of the circle.
pub fn wrap_cylinder_mujoco(
    p1: DVec3,
    p2: DVec3,
    cyl: &WrapCylinder,
    side: WrapSide,
) -> WrapResult {
    cylinder_taut_string(p1, p2, cyl, side, wrap_circle_2d_mujoco)
}

/// The cylinder wrap: the planar rule `planar` in the xy projection, lifted to a helix.
fn cylinder_taut_string(
    p1: DVec3,
    p2: DVec3,
    cyl: &WrapCylinder,
    side: WrapSide,
    planar: PlanarWrap,
) -> WrapResult {
    if !all_finite(&[p1, p2]) || check_cylinder(cyl).is_err() {
        return WrapResult::straight(WrapStatus::NoWrap);
    }
    let radius = cyl.radius;
    let a = p1.truncate();
    let b = p2.truncate();
    let side2 = side_direction(side).map(|d| d.truncate());
    match planar(a, b, radius, side2) {
        CircleWrapOutcome::Inside => WrapResult::straight(WrapStatus::InsideRadius),
        CircleWrapOutcome::NoWrap => WrapResult::straight(WrapStatus::NoWrap),
        CircleWrapOutcome::Wrap(w) => {
            let l0 = (w.t1 - a).length();
            let l1 = (b - w.t2).length();
            let arc = radius * w.angle;
            let h = l0 + arc + l1;
            if h <= 0.0 || !h.is_finite() {
                return WrapResult::straight(WrapStatus::NoWrap);
            }
            let dz = p2.z - p1.z;
            let z1 = p1.z + dz * l0 / h;
            let z2 = p1.z + dz * (l0 + arc) / h;
            let wrap_length = arc.hypot(z2 - z1);
            let r1 = w.t1.extend(z1);
            let r2 = w.t2.extend(z2);
            let n = display_point_count(wrap_length);
            let surface_points = (0..n)
                .map(|k| {
                    let f = k as f64 / (n - 1) as f64;
                    let (s, c) = (w.sense * w.angle * f).sin_cos();
                    let t = DVec2::new(c * w.t1.x - s * w.t1.y, s * w.t1.x + c * w.t1.y);
                    t.extend(z1 + f * (z2 - z1))
                })
                .collect();
            WrapResult {
                status: if w.pierced {
                    WrapStatus::MandatoryWrap
                } else {
                    WrapStatus::Wrapped
                },
                r1,
                r2,
                wrap_length,
                surface_points,
            }
        }
    }
}

impl WrapSurface for WrapCylinder {
    fn check(&self) -> Result<(), WrapShapeError> {
        check_cylinder(self)
    }

    /// OpenSim refines the tangency only for paths with more than one wrap.
    fn wrap_opensim(&self, p1: DVec3, p2: DVec3, context: &WrapContext) -> WrapResult {
        cylinder_opensim(
            p1,
            p2,
            self,
            context.side,
            context.multi,
            context.display_points,
        )
    }

    fn wrap_geodesic(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        wrap_cylinder_geodesic(p1, p2, self, side)
    }

    fn wrap_mujoco(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        wrap_cylinder_mujoco(p1, p2, self, side)
    }
}

#[cfg(test)]
#[path = "wrap_cylinder_tests.rs"]
mod tests;
