//! What a muscle's evaluated path is made of, and why two evaluations differ: which conditional
//! points are active, which wraps touch their surface, on which segment and on which side. Used to
//! explain moment-arm disagreements ([`super::moment_arm_table`]) and length or moment-arm jumps
//! over a sweep ([`super::continuity`]).
//!
//! Also the structural coordinate dependence of each muscle: a coordinate a muscle can have a
//! moment arm about moves some of the muscle's bodies relative to others, drives one of its
//! moving or conditional points, or drives a coupled coordinate that does.

use std::fmt;

use glam::{DAffine3, DVec3};

use crate::model::{Model, PathPointKind, WrapShape};

use super::path::{MusclePathResult, PathModel, PointSource};
use super::wrap::WrapStatus;

/// Contact state of one of a muscle's path wraps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrapContact {
    /// Whether and why the wrap is in contact.
    pub status: WrapStatus,
    /// Defined point (0-based) that starts the wrapped segment, when wrapped.
    pub segment: Option<usize>,
    /// Orientation of the wrap arc in the wrap frame, r1 × r2 (for a cylinder, of their
    /// projections on the cross-section, so the normal lies along the axis); zero when not wrapped.
    pub normal: DVec3,
}

impl WrapContact {
    /// True when the path goes over the surface.
    pub fn wrapped(&self) -> bool {
        matches!(self.status, WrapStatus::Wrapped | WrapStatus::MandatoryWrap)
    }
}

/// The discrete make-up of one evaluated muscle path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathTopology {
    /// Defined points (0-based) that are part of the path.
    pub active_points: Vec<usize>,
    /// One entry per path wrap of the muscle, in model order.
    pub wraps: Vec<WrapContact>,
}

/// One discrete difference between two path topologies of the same muscle.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathChange {
    /// A conditional point entered or left the path (its name).
    ConditionalToggled(String),
    /// The path started to touch the named surface.
    GainedContact(String),
    /// The path stopped touching the named surface.
    LostContact(String),
    /// The path wraps the named surface on the other side (its arc turns the other way).
    SwitchedSide(String),
    /// The wrap moved to another straight segment of the path.
    MovedSegment(String),
    /// A path point entered or left the named surface (OpenSim: the path stays straight).
    PointInsideSurface(String),
}

impl fmt::Display for PathChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathChange::ConditionalToggled(p) => write!(f, "conditional point toggled ({p})"),
            PathChange::GainedContact(s) => write!(f, "gained contact ({s})"),
            PathChange::LostContact(s) => write!(f, "lost contact ({s})"),
            PathChange::SwitchedSide(s) => write!(f, "wrap switched side ({s})"),
            PathChange::MovedSegment(s) => write!(f, "wrap moved to another segment ({s})"),
            PathChange::PointInsideSurface(s) => write!(f, "path point inside surface ({s})"),
        }
    }
}

#[derive(Debug, Clone)]
struct WrapFrame {
    surface: String,
    body: usize,
    /// Wrap frame → body frame.
    pose: DAffine3,
    cylinder: bool,
}

/// Per-muscle structure of a model's paths: names, wrap frames and coordinate dependence.
#[derive(Debug, Clone)]
pub struct PathStructure {
    point_names: Vec<Vec<String>>,
    wraps: Vec<Vec<WrapFrame>>,
    /// `crosses[muscle][k]`: the muscle's length can depend on coordinate k.
    crosses: Vec<Vec<bool>>,
    /// `moving[muscle][k]`: a moving point of the muscle is a function of coordinate k.
    moving: Vec<Vec<bool>>,
    /// `coupled[k]`: coordinate k is the dependent or the independent of a coupler.
    coupled: Vec<bool>,
}

impl PathStructure {
    /// Structure of `model`'s muscles; `pm` must be compiled from the same model.
    pub fn new(model: &Model, pm: &PathModel) -> PathStructure {
        let tree = pm.tree();
        let n = tree.coordinate_count();
        // Coordinates on the chain from ground to every body (a coupler's independent follows
        // its dependent).
        let mut chain = vec![vec![false; n]; tree.body_count()];
        for (_, j) in tree.joints() {
            let mut c = chain[j.parent].clone();
            for k in j.transform.coordinates() {
                c[k] = true;
            }
            chain[j.child] = c;
        }
        let mut coupled = vec![false; n];
        for c in tree.couplers() {
            coupled[c.dependent] = true;
            coupled[c.independent] = true;
        }
        let with_couplers = |set: &mut Vec<bool>| {
            for c in tree.couplers() {
                if set[c.dependent] {
                    set[c.independent] = true;
                }
            }
        };
        for c in &mut chain {
            with_couplers(c);
        }
        let body = |name: &str| model.body_index(name).unwrap_or(0);
        let mut out = PathStructure {
            point_names: Vec::new(),
            wraps: Vec::new(),
            crosses: Vec::new(),
            moving: Vec::new(),
            coupled,
        };
        for m in &model.muscles {
            let mut bodies: Vec<usize> = m.points.iter().map(|p| body(&p.body)).collect();
            let mut frames = Vec::new();
            for w in &m.wraps {
                if let Some(s) = model.wrap_surfaces.iter().find(|s| s.name == w.surface) {
                    bodies.push(body(&s.body));
                    frames.push(WrapFrame {
                        surface: s.name.clone(),
                        body: body(&s.body),
                        pose: s.offset.to_affine(),
                        cylinder: matches!(s.shape, WrapShape::Cylinder(_)),
                    });
                }
            }
            let mut moving = vec![false; n];
            let mut point_coords = vec![false; n];
            for p in &m.points {
                match &p.kind {
                    PathPointKind::Fixed => {}
                    PathPointKind::Conditional { coordinate, .. } => {
                        if let Some(k) = model.coordinate_index(coordinate) {
                            point_coords[k] = true;
                        }
                    }
                    PathPointKind::Moving { x, y, z } => {
                        for c in [x, y, z].into_iter().flatten() {
                            if let Some(k) = model.coordinate_index(&c.coordinate) {
                                point_coords[k] = true;
                                moving[k] = true;
                            }
                        }
                    }
                }
            }
            with_couplers(&mut point_coords);
            with_couplers(&mut moving);
            // A coordinate on the chain of every body moves the whole path rigidly.
            let crosses = (0..n)
                .map(|k| {
                    let some = bodies.iter().any(|&b| chain[b][k]);
                    let all = bodies.iter().all(|&b| chain[b][k]);
                    point_coords[k] || (some && !all)
                })
                .collect();
            out.point_names
                .push(m.points.iter().map(|p| p.name.clone()).collect());
            out.wraps.push(frames);
            out.crosses.push(crosses);
            out.moving.push(moving);
        }
        out
    }

    /// True when muscle `i`'s length can depend on coordinate `k` (false means it never does).
    pub fn crosses(&self, i: usize, k: usize) -> bool {
        self.crosses[i][k]
    }

    /// True when a moving point of muscle `i` is a function of coordinate `k` (directly or
    /// through a coupler).
    pub fn has_moving_point_on(&self, i: usize, k: usize) -> bool {
        self.moving[i][k]
    }

    /// True when coordinate `k` is the dependent or independent coordinate of a coupler.
    pub fn is_coupled(&self, k: usize) -> bool {
        self.coupled[k]
    }

    /// The topology of muscle `i`'s path `result`, evaluated at body poses `poses` (ground
    /// frame, from the same coordinates).
    pub fn topology(
        &self,
        i: usize,
        result: &MusclePathResult,
        poses: &[DAffine3],
    ) -> PathTopology {
        let active_points = result
            .points
            .iter()
            .filter_map(|p| match p.source {
                PointSource::Defined(d) => Some(d),
                PointSource::WrapTangent { .. } => None,
            })
            .collect();
        let wraps = self.wraps[i]
            .iter()
            .enumerate()
            .map(|(w, frame)| {
                let status = result
                    .wrap_status
                    .get(w)
                    .copied()
                    .unwrap_or(WrapStatus::NoWrap);
                let tangent = |first: bool| {
                    result
                        .points
                        .iter()
                        .position(|p| p.source == PointSource::WrapTangent { wrap: w, first })
                };
                let (Some(a), Some(b)) = (tangent(true), tangent(false)) else {
                    return WrapContact {
                        status,
                        segment: None,
                        normal: DVec3::ZERO,
                    };
                };
                let segment = result.points[..a]
                    .iter()
                    .rev()
                    .find_map(|p| match p.source {
                        PointSource::Defined(d) => Some(d),
                        PointSource::WrapTangent { .. } => None,
                    });
                let x_wg = (poses[frame.body] * frame.pose).inverse();
                let mut r1 = x_wg.transform_point3(result.points[a].position);
                let mut r2 = x_wg.transform_point3(result.points[b].position);
                if frame.cylinder {
                    r1.z = 0.0;
                    r2.z = 0.0;
                }
                WrapContact {
                    status,
                    segment,
                    normal: r1.cross(r2),
                }
            })
            .collect();
        PathTopology {
            active_points,
            wraps,
        }
    }

    /// The discrete differences from `a` to `b`, two topologies of muscle `i`.
    pub fn changes(&self, i: usize, a: &PathTopology, b: &PathTopology) -> Vec<PathChange> {
        let mut out = Vec::new();
        let names = &self.point_names[i];
        for d in a
            .active_points
            .iter()
            .filter(|d| !b.active_points.contains(d))
            .chain(
                b.active_points
                    .iter()
                    .filter(|d| !a.active_points.contains(d)),
            )
        {
            let name = names.get(*d).cloned().unwrap_or_else(|| format!("#{d}"));
            out.push(PathChange::ConditionalToggled(name));
        }
        for ((wa, wb), frame) in a.wraps.iter().zip(&b.wraps).zip(&self.wraps[i]) {
            let s = frame.surface.clone();
            let inside = |w: &WrapContact| w.status == WrapStatus::InsideRadius;
            match (wa.wrapped(), wb.wrapped()) {
                (false, true) => out.push(PathChange::GainedContact(s)),
                (true, false) => out.push(PathChange::LostContact(s)),
                (true, true) if wa.segment != wb.segment => out.push(PathChange::MovedSegment(s)),
                (true, true) if wa.normal.dot(wb.normal) < 0.0 => {
                    out.push(PathChange::SwitchedSide(s))
                }
                (false, false) if inside(wa) != inside(wb) => {
                    out.push(PathChange::PointInsideSurface(s))
                }
                _ => {}
            }
        }
        out
    }
}

/// Reasons joined for a CSV cell: `a; b; c` (empty when there are none).
pub fn join_changes(changes: &[PathChange]) -> String {
    changes
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}
