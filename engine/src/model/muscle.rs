//! Muscle–tendon units and wrap surfaces as the user specified them: ordered path points on
//! bodies (fixed, conditional, moving), wrap surfaces attached to bodies, per-muscle wrap use, and
//! the architecture parameters with their provenance.
//!
//! Units: m, N, rad.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::kinematics::functions::CoordinateFunction;

use super::wrap_shape::{EllipsoidMethod, WrapShape, WrapSide};
use super::{Offset, SourcePos};

/// One coordinate-driven component of a moving path point: location_k = f(clamp(q, range)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MovingComponent {
    /// Name of the coordinate that drives the component.
    pub coordinate: String,
    /// The component (m, in the body frame) as a function of the coordinate (rad or m).
    pub function: CoordinateFunction,
}

/// How a path point behaves.
// Path points are few (tens per muscle) and built once per model, so the size of the
// moving-point variant costs nothing measurable; boxing it would only complicate the API.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum PathPointKind {
    /// Fixed on its body.
    Fixed,
    /// Active only while `coordinate` is inside `range` (rad or m), OpenSim `ConditionalPathPoint`
    /// (inclusive, ±1e-5 tolerance).
    Conditional {
        /// Name of the coordinate that switches the point.
        coordinate: String,
        /// Coordinate interval [min, max] (rad or m) in which the point is active.
        range: [f64; 2],
    },
    /// Location components that are functions of coordinates (OpenSim `MovingPathPoint`); a
    /// component without a function stays at `location`'s value.
    Moving {
        /// Body-frame x component (m), or `None` to keep `location.x`.
        x: Option<MovingComponent>,
        /// Body-frame y component (m), or `None` to keep `location.y`.
        y: Option<MovingComponent>,
        /// Body-frame z component (m), or `None` to keep `location.z`.
        z: Option<MovingComponent>,
    },
}

/// A point of a muscle path on a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathPoint {
    /// Point name (the OpenSim path point's name; written back on export).
    pub name: String,
    /// Name of the body the point is fixed on.
    pub body: String,
    /// Location in the body frame, m.
    pub location: DVec3,
    /// Fixed, conditional or moving.
    pub kind: PathPointKind,
}

/// A wrap surface fixed on a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WrapSurface {
    /// Unique surface name ([`PathWrap::surface`] refers to it).
    pub name: String,
    /// Name of the body the surface is fixed on.
    pub body: String,
    /// Geometry and dimensions (m) in the wrap frame.
    pub shape: WrapShape,
    /// Pose of the wrap frame on the body (translation, body-fixed XYZ rotation).
    pub offset: Offset,
    /// Side of the surface the path must pass on (OpenSim `quadrant`).
    pub side: WrapSide,
    /// An inactive surface is skipped: paths never wrap over it.
    pub active: bool,
    /// Where the scene script declared the surface; `None` for imported surfaces.
    pub declared_at: Option<SourcePos>,
}

/// One wrap surface a muscle may wrap over, in path order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathWrap {
    /// Name of the wrap surface.
    pub surface: String,
    /// Ellipsoid plane method (OpenSim mode; ignored by other shapes).
    pub method: EllipsoidMethod,
    /// Which path segments may wrap: 1-based indices into the defined points, −1 = first/last
    /// (OpenSim `PathWrap range`); `None` = every segment.
    pub range: Option<[i32; 2]>,
}

/// Where a muscle parameter comes from: the formula or source and its inputs.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Provenance {
    /// Source of [`Muscle::fmax`] (e.g. the formula, or the OpenSim property it was read from).
    pub fmax: String,
    /// Source of [`Muscle::optimal_fibre_length`].
    pub optimal_fibre_length: String,
    /// Source of [`Muscle::tendon_slack_length`].
    pub tendon_slack_length: String,
}

/// A muscle–tendon unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Muscle {
    /// Unique muscle name.
    pub name: String,
    /// Ordered path points, origin first, insertion last.
    pub points: Vec<PathPoint>,
    /// Wrap surfaces the path may wrap over, in path order.
    pub wraps: Vec<PathWrap>,
    /// Maximal isometric force, N.
    pub fmax: f64,
    /// Optimal fibre length ℓo, m.
    pub optimal_fibre_length: f64,
    /// Tendon slack length, m.
    pub tendon_slack_length: f64,
    /// Pennation angle at optimal fibre length, rad.
    pub pennation_angle: f64,
    /// Where `fmax`, `optimal_fibre_length` and `tendon_slack_length` come from.
    pub provenance: Provenance,
    /// The muscle this unit is a part of (e.g. IT2a and IT2p are units of IT2).
    pub unit_of: Option<String>,
    /// Functional group code (the paper's Table 3) or any grouping label.
    pub group: Option<String>,
    /// Level of inference of the attachments (Table 2: I, II, III, with ′).
    pub inference: Option<String>,
    /// Where the scene script declared the muscle; `None` for imported muscles.
    pub declared_at: Option<SourcePos>,
}

/// A torque (or force) actuator on one coordinate (OpenSim `CoordinateActuator`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoordinateActuator {
    /// Actuator name.
    pub name: String,
    /// Name of the coordinate the actuator drives.
    pub coordinate: String,
    /// N·m (or N) per unit control.
    pub optimal_force: f64,
    /// Lower bound of the control (dimensionless).
    pub min_control: f64,
    /// Upper bound of the control (dimensionless).
    pub max_control: f64,
}

/// q_dependent = f(q_independent) (OpenSim `CoordinateCouplerConstraint`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coupler {
    /// Constraint name.
    pub name: String,
    /// Name of the coordinate that follows.
    pub dependent: String,
    /// Name of the coordinate it follows.
    pub independent: String,
    /// f in q_dependent = f(q_independent).
    pub function: CoordinateFunction,
}
