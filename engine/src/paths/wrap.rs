//! What every wrapping surface shares: the [`WrapSurface`] trait each shape implements (its
//! OpenSim 4.6 algorithm and its exact geodesic), the side constraint, the result of wrapping one
//! straight path segment, the wrapping mode, the shape-dimension error [`WrapShapeError`] and the
//! small helpers the shapes have in common.
//!
//! All wrap functions work in the wrap surface's own frame (the caller transforms the two
//! segment end points from ground into that frame and the result back). Lengths are in metres.

use glam::DVec3;

pub use crate::model::wrap_shape::{
    Axis, EllipsoidMethod, WrapCylinder, WrapEllipsoid, WrapMode, WrapShape, WrapSide, WrapSphere,
    WrapTorus,
};

/// Outcome class of wrapping one segment (OpenSim's `WrapAction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum WrapStatus {
    /// The straight segment does not touch the surface (or the side rule forbids wrapping).
    NoWrap,
    /// An end point lies inside the surface: the path stays straight (and penetrates).
    InsideRadius,
    /// Wrapped (the segment did not have to wrap, e.g. a side-constrained long wrap).
    Wrapped,
    /// Wrapped because the straight segment pierces the surface.
    MandatoryWrap,
}

/// Result of wrapping the straight segment p1→p2 over one surface, in the wrap frame.
#[derive(Debug, Clone, PartialEq)]
pub struct WrapResult {
    /// Whether the segment wrapped, and why.
    pub status: WrapStatus,
    /// First tangent point (path leaves the straight segment from p1 here), wrap frame, m.
    pub r1: DVec3,
    /// Second tangent point (path rejoins the straight segment to p2 here), wrap frame, m.
    pub r2: DVec3,
    /// Length of the path on the surface between r1 and r2, m.
    pub wrap_length: f64,
    /// Points along the surface arc from r1 to r2 (for display), wrap frame, m.
    pub surface_points: Vec<DVec3>,
}

impl WrapResult {
    /// A result that leaves the segment straight.
    pub fn straight(status: WrapStatus) -> WrapResult {
        WrapResult {
            status,
            r1: DVec3::ZERO,
            r2: DVec3::ZERO,
            wrap_length: 0.0,
            surface_points: Vec::new(),
        }
    }

    /// True when the path goes over the surface.
    pub fn is_wrapped(&self) -> bool {
        matches!(self.status, WrapStatus::Wrapped | WrapStatus::MandatoryWrap)
    }

    /// Total length p1 → r1 → (arc) → r2 → p2, or |p2 − p1| when not wrapped, m.
    pub fn path_length(&self, p1: DVec3, p2: DVec3) -> f64 {
        if self.is_wrapped() {
            (self.r1 - p1).length() + self.wrap_length + (p2 - self.r2).length()
        } else {
            (p2 - p1).length()
        }
    }
}

/// What a wrap needs besides the segment end points and the surface.
#[derive(Debug, Clone, Copy)]
pub struct WrapContext<'a> {
    /// The side constraint (OpenSim's `quadrant`).
    pub side: WrapSide,
    /// Ellipsoid wrapping-plane method (OpenSim mode; other shapes ignore it).
    pub method: EllipsoidMethod,
    /// The previous wrap of this surface on this path (OpenSim's `previousWrap` warm start).
    pub previous: Option<&'a WrapResult>,
    /// Whether the path has more than one wrap (OpenSim refines cylinder and torus tangency
    /// only then).
    pub multi: bool,
    /// Whether [`WrapResult::surface_points`] are wanted (display only: a shape whose length
    /// does not come from them may leave them empty when false; the OpenSim cylinder does).
    pub display_points: bool,
}

/// A surface a straight path segment p1→p2 can wrap over, in the surface's own frame (m).
///
/// Every shape implements both algorithm families; none panics on a bad shape or non-finite
/// input: they return `WrapResult::straight(WrapStatus::NoWrap)` (call [`WrapSurface::check`]
/// at model-building time to report the problem instead).
pub trait WrapSurface {
    /// Checks the shape's dimensions (m); `Err` names the shape, the dimension and what to do.
    fn check(&self) -> Result<(), WrapShapeError>;

    /// OpenSim 4.6's algorithm for this shape, quirks included.
    fn wrap_opensim(&self, p1: DVec3, p2: DVec3, context: &WrapContext) -> WrapResult;

    /// The exact shortest path (geodesic) over this shape under the side constraint `side`.
    fn wrap_geodesic(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult;

    /// MuJoCo's wrap of this shape under side `side` (its side-site rule; docs/mujoco.md). MuJoCo
    /// wraps tendons only over spheres and cylinders; other shapes use their geodesic.
    fn wrap_mujoco(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        self.wrap_geodesic(p1, p2, side)
    }

    /// Whether the wrap of `mode` reads [`WrapContext::previous`] (otherwise the result is a pure
    /// function of the end points, the side, the method and `multi`, and may be reused).
    fn reads_previous(&self, mode: WrapMode) -> bool {
        let _ = mode;
        false
    }

    /// The wrap of `mode`: [`WrapSurface::wrap_opensim`], [`WrapSurface::wrap_geodesic`] or
    /// [`WrapSurface::wrap_mujoco`].
    fn wrap(&self, mode: WrapMode, p1: DVec3, p2: DVec3, context: &WrapContext) -> WrapResult {
        match mode {
            WrapMode::OpenSim => self.wrap_opensim(p1, p2, context),
            WrapMode::Geodesic => self.wrap_geodesic(p1, p2, context.side),
            WrapMode::MuJoCo => self.wrap_mujoco(p1, p2, context.side),
        }
    }
}

/// The shape's own [`WrapSurface`].
fn surface(shape: &WrapShape) -> &dyn WrapSurface {
    match shape {
        WrapShape::Sphere(s) => s,
        WrapShape::Cylinder(c) => c,
        WrapShape::Ellipsoid(e) => e,
        WrapShape::Torus(t) => t,
    }
}

impl WrapSurface for WrapShape {
    fn check(&self) -> Result<(), WrapShapeError> {
        surface(self).check()
    }

    fn reads_previous(&self, mode: WrapMode) -> bool {
        surface(self).reads_previous(mode)
    }

    fn wrap_opensim(&self, p1: DVec3, p2: DVec3, context: &WrapContext) -> WrapResult {
        surface(self).wrap_opensim(p1, p2, context)
    }

    fn wrap_geodesic(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        surface(self).wrap_geodesic(p1, p2, side)
    }

    fn wrap_mujoco(&self, p1: DVec3, p2: DVec3, side: WrapSide) -> WrapResult {
        surface(self).wrap_mujoco(p1, p2, side)
    }
}

/// A wrap surface whose dimensions cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WrapShapeError {
    /// A radius or length is zero, negative or not finite.
    #[error(
        "{shape} {dimension} is {value} m; it must be a finite number greater than zero \
         (check the wrap object's dimensions and units)"
    )]
    NonPositive {
        /// Kind of surface ("sphere", "cylinder", "torus").
        shape: &'static str,
        /// Name of the dimension ("radius", "length", "inner_radius", "outer_radius").
        dimension: &'static str,
        /// The offending value, m.
        value: f64,
    },
    /// The dimensions are individually valid but do not form the surface.
    #[error("{shape}: {message}")]
    Inconsistent {
        /// Kind of surface.
        shape: &'static str,
        /// What is wrong and what to do.
        message: String,
    },
    /// An ellipsoid semi-axis is zero, negative, NaN or infinite.
    #[error(
        "wrap ellipsoid semi-axis {axis} is {value}: every semi-axis must be a finite length \
         greater than 0 (give the ellipsoid's three radii in metres)"
    )]
    BadSemiAxis {
        /// The axis ('x', 'y' or 'z').
        axis: char,
        /// The offending value, m.
        value: f64,
    },
}

/// Checks a positive finite dimension; `Err` names the shape and dimension.
pub(crate) fn check_positive(
    shape: &'static str,
    dimension: &'static str,
    value: f64,
) -> Result<(), WrapShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(WrapShapeError::NonPositive {
            shape,
            dimension,
            value,
        })
    }
}

/// Number of display points for a surface curve of length `length` (m): one every ~2 mm, at
/// least 8, at most 2000 (also 8 for a non-finite length).
pub fn display_point_count(length: f64) -> usize {
    if !length.is_finite() || length <= 0.0 {
        return 8;
    }
    let n = (length / 0.002).ceil() + 1.0;
    if n > 2000.0 {
        2000
    } else {
        (n as usize).max(8)
    }
}

/// True when every component of every vector is finite.
pub(crate) fn all_finite(points: &[DVec3]) -> bool {
    points.iter().all(|p| p.is_finite())
}

/// Unit vector of the side constraint (`None` for `WrapSide::All`): `sign` > 0 means +axis.
pub(crate) fn side_direction(side: WrapSide) -> Option<DVec3> {
    match side {
        WrapSide::All => None,
        WrapSide::Constrained { axis, sign } => {
            let mut d = DVec3::ZERO;
            d[axis.index()] = if sign > 0 { 1.0 } else { -1.0 };
            Some(d)
        }
    }
}

/// OpenSim's `_wrapAxis` and `_wrapSign` (0 = unconstrained) for a side constraint.
pub(crate) fn opensim_axis_sign(side: WrapSide) -> (usize, i32) {
    match side {
        WrapSide::All => (0, 0),
        WrapSide::Constrained { axis, sign } => (axis.index(), if sign > 0 { 1 } else { -1 }),
    }
}

/// OpenSim's `DSIGN`: +1 for x ≥ 0, −1 otherwise.
pub(crate) fn dsign(x: f64) -> i32 {
    if x >= 0.0 { 1 } else { -1 }
}
