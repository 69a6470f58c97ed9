//! Muscle path assembly and evaluation (OpenSim's `GeometryPath::computePath`, docs/algorithms.md §A2,
//! §A7, §A8): active points, wrapping over every surface the muscle uses, MTU length and the
//! virtual-work moment arms.
//!
//! Inputs: a [`Model`] (compiled once into a [`PathModel`]) and coordinate values q (rad or m).
//! Outputs per muscle: the current path points in ground (m), wrap arcs, the length L (m) and the
//! moment arm about every coordinate, r_k = −∂L/∂q_k (m, or dimensionless for translational
//! coordinates), computed by mapping a unit tension through the kinematic Jacobian.

use glam::{DAffine3, DVec3};

use crate::kinematics::forward::{KinematicTree, TreeError};
use crate::kinematics::functions::CoordinateFunction;
use crate::kinematics::spatial_transform::AffineDerivative;
use crate::model::validate::build_tree;
use crate::model::{Model, PathPointKind, WrapShape};

use super::wrap::{
    EllipsoidMethod, WrapContext, WrapMode, WrapResult, WrapSide, WrapStatus, WrapSurface,
};

/// OpenSim's tolerance on a conditional point's range (rad or m).
pub const CONDITIONAL_TOLERANCE: f64 = 1e-5;
/// Multi-wrap convergence: stop when the length changes by less than this between passes (m).
pub const MULTI_WRAP_TOLERANCE: f64 = 0.0005;
/// Maximum number of multi-wrap passes.
pub const MULTI_WRAP_PASSES: usize = 8;

/// Why a model's muscles cannot be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// A muscle cannot be compiled or evaluated (e.g. fewer than two points, an unknown body or
    /// wrap surface, a length that is not finite).
    #[error("muscle '{muscle}': {message}")]
    Muscle {
        /// Name of the muscle (or a placeholder such as `(excursion)` for a bad spec).
        muscle: String,
        /// What is wrong.
        message: String,
    },
    /// The model's joints do not form a tree rooted at ground.
    #[error("the model's joints do not form a tree: {0}")]
    Tree(#[from] TreeError),
}

// Compiled once per model; the moving variant's size is irrelevant at tens of points per muscle.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum CompiledKind {
    Fixed,
    Conditional { coordinate: usize, range: [f64; 2] },
    Moving([Option<(usize, CoordinateFunction, [f64; 2])>; 3]),
}

#[derive(Debug, Clone)]
struct CompiledPoint {
    body: usize,
    location: DVec3,
    kind: CompiledKind,
}

#[derive(Debug, Clone)]
struct CompiledWrap {
    /// An inactive surface never wraps, but still counts as one of the path's wraps (OpenSim:
    /// the multi-wrap passes and the cylinder refinement depend on the PathWrap count).
    active: bool,
    body: usize,
    /// Wrap frame → body frame.
    pose: DAffine3,
    shape: WrapShape,
    side: WrapSide,
    method: EllipsoidMethod,
    /// Defined-point index range (0-based, inclusive) whose segments may wrap.
    range: (usize, usize),
}

#[derive(Debug, Clone)]
struct CompiledMuscle {
    points: Vec<CompiledPoint>,
    wraps: Vec<CompiledWrap>,
    /// The coordinates (sorted) the muscle can have a moment arm about: the pose dependence of
    /// every body its points and wraps are on, and the coordinates of its moving points. Every
    /// other moment arm is exactly zero.
    coordinates: Vec<usize>,
}

/// Reusable buffers of one muscle's path assembly (no allocation once they have grown).
#[derive(Debug, Clone, Default)]
pub(crate) struct MuscleWork {
    pub(crate) points: Vec<CurrentPoint>,
    pub(crate) arcs: Vec<Vec<DVec3>>,
    pub(crate) status: Vec<WrapStatus>,
    pub(crate) wrap_lengths: Vec<f64>,
    order: Vec<usize>,
    /// Wraps already computed in this assembly: (path wrap, bits of p1 and p2 in its frame,
    /// result). The multi-wrap passes wrap many segments again with the same end points.
    memo: Vec<(usize, [u64; 6], WrapResult)>,
    /// ∂(current point)/∂q_k, point-major over the muscle's coordinates (ground frame, m).
    dpoints: Vec<DVec3>,
    /// Unit vector of each straight segment that carries tension to its ends' bodies (`None`:
    /// both ends on one body and fixed there, or zero length).
    units: Vec<Option<DVec3>>,
}

/// Where a current path point comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointSource {
    /// The i-th defined path point of the muscle.
    Defined(usize),
    /// A tangent point of the muscle's w-th path wrap (`first` = r1, else r2).
    WrapTangent {
        /// Index of the wrap in the muscle's path wraps.
        wrap: usize,
        /// True for the first tangent point r1, false for r2.
        first: bool,
    },
}

/// One point of the current path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentPoint {
    /// Position in ground, m.
    pub position: DVec3,
    /// Body the point is fixed on (tree index, 0 = ground).
    pub body: usize,
    /// Position in that body's frame, m.
    pub local: DVec3,
    /// The defined point or wrap tangent point it is.
    pub source: PointSource,
}

/// The evaluated path of one muscle.
#[derive(Debug, Clone, PartialEq)]
pub struct MusclePathResult {
    /// MTU length L, m.
    pub length: f64,
    /// Current path points in order (defined points that are active plus wrap tangent points).
    pub points: Vec<CurrentPoint>,
    /// Display polylines of each wrap arc, ground frame, m.
    pub arcs: Vec<Vec<DVec3>>,
    /// Outcome of each of the muscle's path wraps.
    pub wrap_status: Vec<WrapStatus>,
    /// Virtual-work moment arm about every model coordinate (r = −∂L/∂q).
    pub moment_arms: Vec<f64>,
}

/// Previous wrap results of every muscle (OpenSim's `previousWrap` warm start): OpenSim-mode
/// paths may depend on the previous pose, so evaluate poses in order with one history.
#[derive(Debug, Clone, Default)]
pub struct WrapHistory {
    previous: Vec<Vec<Option<WrapResult>>>,
}

impl WrapHistory {
    /// Forgets every previous wrap (keeps the storage).
    pub fn clear(&mut self) {
        self.previous.iter_mut().flatten().for_each(|p| *p = None);
    }

    /// An empty history for every muscle and wrap of `pm`.
    pub fn new(pm: &PathModel) -> WrapHistory {
        WrapHistory {
            previous: pm
                .muscles
                .iter()
                .map(|m| vec![None; m.wraps.len()])
                .collect(),
        }
    }
}

/// The model's muscles compiled against its body tree.
#[derive(Debug, Clone)]
pub struct PathModel {
    tree: KinematicTree,
    muscles: Vec<CompiledMuscle>,
    /// The pose-partial columns the muscles read (`body * coordinate_count + k`), closed by
    /// [`KinematicTree::close_partial_columns`].
    partial_columns: Vec<bool>,
    names: Vec<String>,
    mode: WrapMode,
}

impl PathModel {
    /// Compiles `model`'s muscles; errors name the muscle and the missing body/surface/coordinate.
    pub fn new(model: &Model) -> Result<PathModel, PathError> {
        let tree = build_tree(model)?;
        let mut muscles = Vec::with_capacity(model.muscles.len());
        for m in &model.muscles {
            let err = |message: String| PathError::Muscle {
                muscle: m.name.clone(),
                message,
            };
            if m.points.len() < 2 {
                return Err(err(format!(
                    "a path needs at least two points, it has {}",
                    m.points.len()
                )));
            }
            let coordinate = |name: &str| {
                model
                    .coordinate_index(name)
                    .ok_or_else(|| err(format!("unknown coordinate '{name}'")))
            };
            let mut points = Vec::with_capacity(m.points.len());
            for p in &m.points {
                let body = model.body_index(&p.body).ok_or_else(|| {
                    err(format!(
                        "path point '{}' is on unknown body '{}'",
                        p.name, p.body
                    ))
                })?;
                if !p.location.is_finite() {
                    return Err(err(format!(
                        "path point '{}' has a non-finite location",
                        p.name
                    )));
                }
                let kind = match &p.kind {
                    PathPointKind::Fixed => CompiledKind::Fixed,
                    PathPointKind::Conditional {
                        coordinate: c,
                        range,
                    } => CompiledKind::Conditional {
                        coordinate: coordinate(c)?,
                        range: *range,
                    },
                    PathPointKind::Moving { x, y, z } => {
                        let mut comps: [Option<(usize, CoordinateFunction, [f64; 2])>; 3] =
                            [None, None, None];
                        for (slot, c) in comps.iter_mut().zip([x, y, z]) {
                            if let Some(c) = c {
                                let k = coordinate(&c.coordinate)?;
                                *slot = Some((k, c.function.clone(), model.coordinates[k].range));
                            }
                        }
                        CompiledKind::Moving(comps)
                    }
                };
                points.push(CompiledPoint {
                    body,
                    location: p.location,
                    kind,
                });
            }
            let n = points.len();
            let mut wraps = Vec::with_capacity(m.wraps.len());
            for w in &m.wraps {
                let surface = model
                    .wrap_surfaces
                    .iter()
                    .find(|s| s.name == w.surface)
                    .ok_or_else(|| err(format!("wraps over unknown surface '{}'", w.surface)))?;
                let body = model.body_index(&surface.body).ok_or_else(|| {
                    err(format!(
                        "surface '{}' is on unknown body '{}'",
                        surface.name, surface.body
                    ))
                })?;
                let (s, e) = match w.range {
                    None => (0, n - 1),
                    Some([a, b]) => {
                        let s = if a < 1 {
                            0
                        } else {
                            (a as usize - 1).min(n - 1)
                        };
                        let e = if b < 1 {
                            n - 1
                        } else {
                            (b as usize - 1).min(n - 1)
                        };
                        (s.min(e), s.max(e))
                    }
                };
                wraps.push(CompiledWrap {
                    active: surface.active,
                    body,
                    pose: surface.offset.to_affine(),
                    shape: surface.shape,
                    side: surface.side,
                    method: w.method,
                    range: (s, e),
                });
            }
            // Only the coordinates that change the bodies' relative placement: the others move
            // the whole path rigidly, so its length does not depend on them.
            let bodies: Vec<usize> = points
                .iter()
                .map(|p| p.body)
                .chain(wraps.iter().map(|w| w.body))
                .collect();
            let mut coordinates = tree.relative_dependence(&bodies);
            for p in &points {
                if let CompiledKind::Moving(comps) = &p.kind {
                    coordinates.extend(comps.iter().flatten().map(|(k, _, _)| *k));
                }
            }
            coordinates.sort_unstable();
            coordinates.dedup();
            muscles.push(CompiledMuscle {
                points,
                wraps,
                coordinates,
            });
        }
        let n = tree.coordinate_count();
        let mut wanted = vec![false; tree.body_count() * n];
        for m in &muscles {
            let bodies = m
                .points
                .iter()
                .map(|p| p.body)
                .chain(m.wraps.iter().map(|w| w.body));
            for b in bodies {
                for &k in &m.coordinates {
                    if tree.depends_on(b, k) {
                        wanted[b * n + k] = true;
                    }
                }
            }
        }
        let partial_columns = tree.close_partial_columns(wanted);
        Ok(PathModel {
            tree,
            muscles,
            partial_columns,
            names: model.muscles.iter().map(|m| m.name.clone()).collect(),
            mode: model.wrap_mode,
        })
    }

    /// The pose-partial columns the muscles read (`body * coordinate_count + k`), for
    /// [`KinematicTree::poses_and_partials_for_into`].
    pub fn partial_columns(&self) -> &[bool] {
        &self.partial_columns
    }

    /// The body tree the paths are evaluated on.
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }

    /// Muscle names in model order.
    pub fn muscle_names(&self) -> &[String] {
        &self.names
    }

    /// Number of compiled muscles.
    pub fn muscle_count(&self) -> usize {
        self.muscles.len()
    }

    /// The coordinates (sorted indices) muscle `i` can have a moment arm about: those that
    /// change the relative placement of the bodies its points and wraps are on
    /// ([`KinematicTree::relative_dependence`]) and those its moving points read. Its moment
    /// arm about every other coordinate is exactly zero (it was round-off, ~1e-17 m, before
    /// 2026-12-18, for the coordinates above the bodies' common ancestor).
    pub fn muscle_coordinates(&self, i: usize) -> &[usize] {
        &self.muscles[i].coordinates
    }

    /// Evaluates every muscle at coordinates `q` (dependent coordinates are resolved here).
    pub fn evaluate(&self, q: &[f64], history: &mut WrapHistory) -> Vec<MusclePathResult> {
        let mut q = q.to_vec();
        self.tree.apply_couplers(&mut q);
        let poses = self.tree.poses(&q);
        let partials = self.tree.pose_partials(&q, &poses);
        let mut work = MuscleWork::default();
        (0..self.muscles.len())
            .map(|i| self.evaluate_muscle_with(i, &q, &poses, &partials, history, &mut work))
            .collect()
    }

    /// Evaluates muscle `i` given precomputed poses and pose partials (from the kinematics stage).
    pub fn evaluate_muscle(
        &self,
        i: usize,
        q: &[f64],
        poses: &[DAffine3],
        partials: &[Vec<AffineDerivative>],
        history: &mut WrapHistory,
    ) -> MusclePathResult {
        self.evaluate_muscle_with(i, q, poses, partials, history, &mut MuscleWork::default())
    }

    /// [`PathModel::evaluate_muscle`] with the caller's assembly buffers.
    fn evaluate_muscle_with(
        &self,
        i: usize,
        q: &[f64],
        poses: &[DAffine3],
        partials: &[Vec<AffineDerivative>],
        history: &mut WrapHistory,
        work: &mut MuscleWork,
    ) -> MusclePathResult {
        let mut moment_arms = vec![0.0; self.tree.coordinate_count()];
        let length =
            self.muscle_values(i, q, poses, partials, history, work, true, &mut moment_arms);
        MusclePathResult {
            length,
            points: work.points.clone(),
            arcs: std::mem::take(&mut work.arcs),
            wrap_status: work.status.clone(),
            moment_arms,
        }
    }

    /// The path of muscle `i` assembled into `work` (display arcs only when `arcs`), its
    /// length (m, returned) and its moment arms about every coordinate into `moment_arms`
    /// (length = coordinate count; entries outside [`PathModel::muscle_coordinates`] are set to
    /// zero). Inputs: resolved coordinates, body poses and pose partials at them; `history` is
    /// read and updated for muscle `i` (left alone when it has no entry for `i`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn muscle_values(
        &self,
        i: usize,
        q: &[f64],
        poses: &[DAffine3],
        partials: &[Vec<AffineDerivative>],
        history: &mut WrapHistory,
        work: &mut MuscleWork,
        arcs: bool,
        moment_arms: &mut [f64],
    ) -> f64 {
        let m = &self.muscles[i];
        match history.previous.get_mut(i) {
            Some(previous) => {
                previous.resize(m.wraps.len(), None);
                self.assemble(m, q, poses, previous, work, arcs);
            }
            None => self.assemble(m, q, poses, &mut vec![None; m.wraps.len()], work, arcs),
        }
        let length = path_length(&work.points, &work.wrap_lengths);
        self.virtual_work_moment_arms(
            m,
            &work.points,
            q,
            poses,
            partials,
            &mut work.dpoints,
            &mut work.units,
            moment_arms,
        );
        length
    }

    /// Length of muscle `i` at `q` without touching `history` (for finite differences).
    pub fn length_at(&self, i: usize, q: &[f64], history: &WrapHistory) -> f64 {
        let mut q = q.to_vec();
        self.tree.apply_couplers(&mut q);
        let poses = self.tree.poses(&q);
        let m = &self.muscles[i];
        let mut previous = history
            .previous
            .get(i)
            .cloned()
            .unwrap_or_else(|| vec![None; m.wraps.len()]);
        previous.resize(m.wraps.len(), None);
        let mut work = MuscleWork::default();
        self.assemble(m, &q, &poses, &mut previous, &mut work, false);
        path_length(&work.points, &work.wrap_lengths)
    }

    /// Active defined points, then wrapping (docs/algorithms.md §A2 step 2), into `work`'s
    /// points, statuses and wrap lengths; the display arcs only when `want_arcs` (else empty).
    fn assemble(
        &self,
        m: &CompiledMuscle,
        q: &[f64],
        poses: &[DAffine3],
        previous: &mut [Option<WrapResult>],
        work: &mut MuscleWork,
        want_arcs: bool,
    ) {
        let nw = m.wraps.len();
        let MuscleWork {
            points,
            arcs,
            status,
            wrap_lengths,
            order,
            memo,
            ..
        } = work;
        points.clear();
        memo.clear();
        arcs.iter_mut().for_each(Vec::clear);
        arcs.resize(nw, Vec::new());
        status.clear();
        status.resize(nw, WrapStatus::NoWrap);
        wrap_lengths.clear();
        wrap_lengths.resize(nw, 0.0);
        for (d, p) in m.points.iter().enumerate() {
            let local = match &p.kind {
                CompiledKind::Fixed => p.location,
                CompiledKind::Conditional { coordinate, range } => {
                    let v = q[*coordinate];
                    if v < range[0] - CONDITIONAL_TOLERANCE || v > range[1] + CONDITIONAL_TOLERANCE
                    {
                        continue;
                    }
                    p.location
                }
                CompiledKind::Moving(comps) => moving_location(p.location, comps, q).0,
            };
            points.push(CurrentPoint {
                position: poses[p.body].transform_point3(local),
                body: p.body,
                local,
                source: PointSource::Defined(d),
            });
        }
        if nw == 0 {
            return;
        }
        order.clear();
        order.extend(0..nw);
        let passes = if nw == 1 { 1 } else { MULTI_WRAP_PASSES };
        let mut last_length = f64::INFINITY;
        for pass in 0..passes {
            for &w in order.iter() {
                let wrap = &m.wraps[w];
                points.retain(
                    |p| !matches!(p.source, PointSource::WrapTangent { wrap, .. } if wrap == w),
                );
                arcs[w].clear();
                wrap_lengths[w] = 0.0;
                if !wrap.active {
                    status[w] = WrapStatus::NoWrap;
                    continue;
                }
                let x_gw = poses[wrap.body] * wrap.pose;
                let x_wg = x_gw.inverse();
                // Current-list indices spanned by the wrap's range of defined points.
                let first = points
                    .iter()
                    .position(|p| matches!(p.source, PointSource::Defined(d) if d >= wrap.range.0));
                let last = points.iter().rposition(
                    |p| matches!(p.source, PointSource::Defined(d) if d <= wrap.range.1),
                );
                let (Some(first), Some(last)) = (first, last) else {
                    status[w] = WrapStatus::NoWrap;
                    continue;
                };
                let mut best: Option<(usize, WrapResult, f64)> = None;
                let mut any_status = WrapStatus::NoWrap;
                for s in first..last {
                    let (a, b) = (points[s], points[s + 1]);
                    if let (
                        PointSource::WrapTangent { wrap: wa, .. },
                        PointSource::WrapTangent { wrap: wb, .. },
                    ) = (a.source, b.source)
                        && wa == wb
                    {
                        continue;
                    }
                    let p1 = x_wg.transform_point3(a.position);
                    let p2 = x_wg.transform_point3(b.position);
                    // A surface that does not read the previous wrap gives the same result for
                    // the same end points: reuse it across the passes (same bits).
                    let result = if nw > 1 && !wrap.shape.reads_previous(self.mode) {
                        let key = segment_key(p1, p2);
                        match memo.iter().find(|(mw, k, _)| *mw == w && *k == key) {
                            Some((_, _, r)) => r.clone(),
                            None => {
                                let r = self.wrap_segment(
                                    wrap,
                                    p1,
                                    p2,
                                    previous[w].as_ref(),
                                    true,
                                    want_arcs,
                                );
                                memo.push((w, key, r.clone()));
                                r
                            }
                        }
                    } else {
                        self.wrap_segment(wrap, p1, p2, previous[w].as_ref(), nw > 1, want_arcs)
                    };
                    match result.status {
                        WrapStatus::MandatoryWrap => {
                            let delta = result.path_length(p1, p2) - (p2 - p1).length();
                            best = Some((s, result, delta));
                            any_status = WrapStatus::MandatoryWrap;
                            break;
                        }
                        WrapStatus::Wrapped => {
                            let delta = result.path_length(p1, p2) - (p2 - p1).length();
                            if best.as_ref().is_none_or(|(_, _, d)| delta < *d) {
                                best = Some((s, result, delta));
                                any_status = WrapStatus::Wrapped;
                            }
                        }
                        WrapStatus::InsideRadius => {
                            if any_status == WrapStatus::NoWrap {
                                any_status = WrapStatus::InsideRadius;
                            }
                        }
                        WrapStatus::NoWrap => {}
                    }
                }
                status[w] = any_status;
                if let Some((s, result, _)) = best {
                    let x_bw = wrap.pose;
                    let r1 = CurrentPoint {
                        position: x_gw.transform_point3(result.r1),
                        body: wrap.body,
                        local: x_bw.transform_point3(result.r1),
                        source: PointSource::WrapTangent {
                            wrap: w,
                            first: true,
                        },
                    };
                    let r2 = CurrentPoint {
                        position: x_gw.transform_point3(result.r2),
                        body: wrap.body,
                        local: x_bw.transform_point3(result.r2),
                        source: PointSource::WrapTangent {
                            wrap: w,
                            first: false,
                        },
                    };
                    points.insert(s + 1, r2);
                    points.insert(s + 1, r1);
                    if want_arcs {
                        arcs[w].extend(
                            result
                                .surface_points
                                .iter()
                                .map(|p| x_gw.transform_point3(*p)),
                        );
                    }
                    wrap_lengths[w] = result.wrap_length;
                    previous[w] = Some(result);
                }
            }
            if nw > 1 {
                if pass == 0
                    && status[order[0]] == WrapStatus::NoWrap
                    && status[order[1]] == WrapStatus::InsideRadius
                {
                    order.swap(0, 1);
                }
                let length = path_length(points, wrap_lengths);
                if (length - last_length).abs() < MULTI_WRAP_TOLERANCE {
                    break;
                }
                last_length = length;
            }
        }
    }

    /// Wraps p1→p2 (wrap frame, m) over `w` with the algorithm of the model's mode.
    fn wrap_segment(
        &self,
        w: &CompiledWrap,
        p1: DVec3,
        p2: DVec3,
        previous: Option<&WrapResult>,
        multi: bool,
        display_points: bool,
    ) -> WrapResult {
        let context = WrapContext {
            side: w.side,
            method: w.method,
            previous,
            multi,
            display_points,
        };
        w.shape.wrap(self.mode, p1, p2, &context)
    }

    /// r_k = Σ_segments (unit tension forces) · ∂p/∂q_k (docs/algorithms.md §A8), into `r`
    /// (length = coordinate count). Each straight segment a→b between different bodies pulls a
    /// towards b and b towards a; tangent points are fixed on the wrap body, moving points add
    /// their own ∂location/∂q. Only the muscle's own coordinates are summed (every other column
    /// of its bodies' pose partials is zero); the other entries of `r` are set to zero.
    /// ∂p/∂q_k of every point that ends such a segment is computed once into `dpoints`, and
    /// only where the point's body depends on q_k (elsewhere it is exactly zero, which adds
    /// nothing to r).
    #[allow(clippy::too_many_arguments)]
    fn virtual_work_moment_arms(
        &self,
        m: &CompiledMuscle,
        points: &[CurrentPoint],
        q: &[f64],
        poses: &[DAffine3],
        partials: &[Vec<AffineDerivative>],
        dpoints: &mut Vec<DVec3>,
        units: &mut Vec<Option<DVec3>>,
        r: &mut [f64],
    ) {
        r.fill(0.0);
        let moving_kind = |p: &CurrentPoint| match p.source {
            PointSource::Defined(i) => match &m.points[i].kind {
                CompiledKind::Moving(comps) => Some((m.points[i].location, comps)),
                _ => None,
            },
            PointSource::WrapTangent { .. } => None,
        };
        units.clear();
        units.extend(points.windows(2).map(|pair| {
            let (a, b) = (&pair[0], &pair[1]);
            if a.body == b.body && moving_kind(a).is_none() && moving_kind(b).is_none() {
                return None;
            }
            let seg = b.position - a.position;
            let len = seg.length();
            // As before: a NaN length still counts (and spreads the NaN).
            if len <= 0.0 { None } else { Some(seg / len) }
        }));
        let coordinates = &m.coordinates;
        let nc = coordinates.len();
        dpoints.clear();
        dpoints.resize(points.len() * nc, DVec3::ZERO);
        for (i, p) in points.iter().enumerate() {
            let before = i > 0 && units[i - 1].is_some();
            if !before && units.get(i).is_none_or(Option::is_none) {
                continue;
            }
            let dloc = moving_kind(p).map(|(base, comps)| moving_location(base, comps, q).1);
            for (&k, d) in coordinates.iter().zip(&mut dpoints[i * nc..(i + 1) * nc]) {
                if self.tree.depends_on(p.body, k) {
                    *d = partials[p.body][k].apply_point(p.local);
                }
                if let Some(dloc) = &dloc {
                    *d += poses[p.body].matrix3 * dloc.get(k);
                }
            }
        }
        for (s, u) in units.iter().enumerate() {
            let Some(u) = *u else {
                continue;
            };
            let da = &dpoints[s * nc..(s + 1) * nc];
            let db = &dpoints[(s + 1) * nc..(s + 2) * nc];
            for ((&k, da), db) in coordinates.iter().zip(da).zip(db) {
                r[k] += u.dot(*da) - u.dot(*db);
            }
        }
    }

    /// Geometric moment arm −∂L/∂q_k of muscle `i` by central differences with step `h`
    /// (rad or m), keeping `history` unchanged.
    pub fn geometric_moment_arm(
        &self,
        i: usize,
        q: &[f64],
        k: usize,
        h: f64,
        history: &WrapHistory,
    ) -> f64 {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += h;
        qm[k] -= h;
        -(self.length_at(i, &qp, history) - self.length_at(i, &qm, history)) / (2.0 * h)
    }
}

/// ∂location/∂q_k of a moving point: non-zero for at most three coordinates (one per axis).
#[derive(Debug, Clone, Copy, Default)]
struct LocationPartials {
    entries: [(usize, DVec3); 3],
    len: usize,
}

impl LocationPartials {
    /// ∂location/∂q_k (m per rad or m per m); zero for a coordinate the point does not follow.
    fn get(&self, k: usize) -> DVec3 {
        self.entries[..self.len]
            .iter()
            .find(|(c, _)| *c == k)
            .map_or(DVec3::ZERO, |(_, d)| *d)
    }

    /// Adds `slope` to axis `axis` of coordinate `k`'s column.
    fn add(&mut self, k: usize, axis: usize, slope: f64) {
        let i = match self.entries[..self.len].iter().position(|(c, _)| *c == k) {
            Some(i) => i,
            None => {
                self.entries[self.len] = (k, DVec3::ZERO);
                self.len += 1;
                self.len - 1
            }
        };
        self.entries[i].1[axis] += slope;
    }
}

/// Location of a moving point (m, body frame), and its partial derivatives ∂location/∂q_k
/// (zero where the coordinate is outside its range: the location is clamped there).
fn moving_location(
    base: DVec3,
    comps: &[Option<(usize, CoordinateFunction, [f64; 2])>; 3],
    q: &[f64],
) -> (DVec3, LocationPartials) {
    let mut loc = base;
    let mut d = LocationPartials::default();
    for (axis, c) in comps.iter().enumerate() {
        if let Some((k, f, range)) = c {
            let v = q[*k];
            let clamped = v.clamp(range[0].min(range[1]), range[1].max(range[0]));
            let (value, slope) = f.value_and_slope(clamped);
            loc[axis] = value;
            if clamped == v {
                d.add(*k, axis, slope);
            }
        }
    }
    (loc, d)
}

/// The bits of a segment's end points (exact identity, signed zeros and NaNs included).
fn segment_key(p1: DVec3, p2: DVec3) -> [u64; 6] {
    [p1.x, p1.y, p1.z, p2.x, p2.y, p2.z].map(f64::to_bits)
}

/// Σ straight distances, except each wrap's r1→r2 contributes its surface length.
fn path_length(points: &[CurrentPoint], wrap_lengths: &[f64]) -> f64 {
    let mut length = 0.0;
    for pair in points.windows(2) {
        match (pair[0].source, pair[1].source) {
            (
                PointSource::WrapTangent {
                    wrap: a,
                    first: true,
                },
                PointSource::WrapTangent {
                    wrap: b,
                    first: false,
                },
            ) if a == b => {
                length += wrap_lengths[a];
            }
            _ => length += (pair[1].position - pair[0].position).length(),
        }
    }
    length
}

#[cfg(test)]
#[path = "path_tests.rs"]
mod tests;
