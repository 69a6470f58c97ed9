//! The model as MuJoCo will compute it ("the MuJoCo equivalent"), built in layers of
//! [`Substitution`]s, each measured with the engine at the measurement poses
//! (docs/mujoco.md §Approximations):
//!
//! 0. the wrap mode becomes geodesic (MuJoCo's shortest-path family) when it was OpenSim's;
//! 1. then MuJoCo's wrap mode (nothing to do for a model already in it) ([`WrapMode::MuJoCo`]): the geodesic with MuJoCo's side-site
//!    rule where a side constrains a sphere or a cylinder;
//! 2. conditional path points are kept as fixed points when active at the default pose, dropped
//!    otherwise; moving path points are fixed where they are at the default pose;
//! 3. ellipsoids become the sphere or axis-aligned cylinder (of the four candidates) with the
//!    least length error; tori are dropped (MuJoCo wraps only spheres and cylinders);
//! 4. a wrap whose range spans several segments is pinned to the segment it wraps at the default
//!    pose (else the one it wraps most often, else the first); where two wraps share a segment,
//!    MuJoCo cannot place two geoms between the same sites and the later one is dropped.
//!
//! Each element's figure is its effect alone on top of the layers before it: the largest change
//! of length (m) and of moment arm (m or dimensionless) of the muscles it touches, over the poses.

use glam::{DMat3, DVec3};
use paleomech_engine::kinematics::{body_fixed_xyz_angles, rotation_about};
use paleomech_engine::model::{
    Axis, Model, Offset, PathPointKind, WrapCylinder, WrapMode, WrapShape, WrapSide, WrapSphere,
};
use paleomech_engine::paths::{PathModel, PathValues, uniform_poses};

use crate::error::MjcfError;
use crate::joints::resolved_defaults;
use crate::substitution::{Substitution, apply_all, span};

/// Conditional points' activity tolerance (the engine's and OpenSim's), rad or m.
const CONDITIONAL_TOLERANCE: f64 = 1e-5;

/// One documented approximation of one element, with its measured effect.
#[derive(Debug, Clone, PartialEq)]
pub struct Approximation {
    /// Layer (0–4 paths, 5 joint equalities, 6 mass properties; see the module documentation).
    pub layer: usize,
    /// The element, e.g. `wrap surface 'R_IFE_hip' (ellipsoid 0.09 × 0.06 × 0.06 m)`.
    pub element: String,
    /// What replaces it, in words.
    pub rule: String,
    /// The muscles whose paths it changes.
    pub muscles: Vec<String>,
    /// Largest |ΔL| of those muscles over the measurement poses, m.
    pub max_length_error: f64,
    /// Largest |Δr| of their moment arms over the measurement poses (m or dimensionless).
    pub max_moment_arm_error: f64,
    /// The edits, applied to the model of the layers before.
    pub substitutions: Vec<Substitution>,
}

/// The MuJoCo-equivalent model and the approximations that made it.
#[derive(Debug, Clone)]
pub struct Equivalent {
    /// The model MuJoCo computes: sphere and cylinder wraps only, one wrap per segment, fixed
    /// points, MuJoCo's wrap mode.
    pub model: Model,
    /// Every approximation, layer by layer.
    pub approximations: Vec<Approximation>,
    /// The measurement poses (rad or m, model order): the default pose, then uniform ones.
    pub poses: Vec<Vec<f64>>,
}

/// Builds the MuJoCo equivalent of `model` and measures each approximation at the default pose
/// and `poses` poses uniform in the coordinate ranges (seed `seed`, [`uniform_poses`]).
pub fn mujoco_equivalent(model: &Model, poses: usize, seed: u64) -> Result<Equivalent, MjcfError> {
    let mut qs = vec![model.default_coordinates()];
    qs.extend(uniform_poses(model, poses, seed));
    let mut approximations = Vec::new();
    let mut current = model.clone();
    // Layer 0: the wrap mode.
    if model.wrap_mode == WrapMode::OpenSim && model.muscles.iter().any(|m| !m.wraps.is_empty()) {
        current.wrap_mode = WrapMode::Geodesic;
        let muscles: Vec<usize> = (0..model.muscles.len())
            .filter(|&i| !model.muscles[i].wraps.is_empty())
            .collect();
        let (dl, dr) = compare(model, &current, &muscles, &qs)?;
        approximations.push(Approximation {
            layer: 0,
            element: format!("wrap mode {:?} (every wrapped muscle)", model.wrap_mode),
            rule: "geodesic wrapping (MuJoCo's algorithm family; finite cylinders become infinite)"
                .into(),
            muscles: names(model, &muscles),
            max_length_error: dl,
            max_moment_arm_error: dr,
            substitutions: Vec::new(),
        });
    }
    if current.wrap_mode == WrapMode::OpenSim {
        current.wrap_mode = WrapMode::Geodesic;
    }
    // Layer 1: MuJoCo's side-site rule where a side constrains a sphere or cylinder.
    let sided: Vec<usize> = (0..model.muscles.len())
        .filter(|&i| {
            model.muscles[i].wraps.iter().any(|w| {
                model
                    .wrap_surfaces
                    .iter()
                    .any(|s| s.name == w.surface && s.active && sees_side(&s.shape, s.side))
            })
        })
        .collect();
    let mut mujoco = current.clone();
    mujoco.wrap_mode = WrapMode::MuJoCo;
    if !sided.is_empty() && current.wrap_mode != WrapMode::MuJoCo {
        let (dl, dr) = compare(&current, &mujoco, &sided, &qs)?;
        approximations.push(Approximation {
            layer: 1,
            element: "wrap sides (OpenSim quadrants) on spheres and cylinders".into(),
            rule: "MuJoCo's side-site rule (a side site far out along the side axis) instead of \
                   the geodesic side rule (docs/mujoco.md)"
                .into(),
            muscles: names(model, &sided),
            max_length_error: dl,
            max_moment_arm_error: dr,
            substitutions: Vec::new(),
        });
    }
    current = mujoco;
    let layers: [Layer; 3] = [point_layer, shape_layer, segment_layer];
    for (k, layer) in layers.iter().enumerate() {
        let pending = layer(&current, &qs)?;
        if pending.is_empty() {
            continue;
        }
        let mut all = Vec::new();
        for p in pending {
            let mut alone = current.clone();
            apply_all(&mut alone, &p.substitutions);
            let (dl, dr) = compare(&current, &alone, &p.muscles, &qs)?;
            all.extend(p.substitutions.iter().cloned());
            approximations.push(Approximation {
                layer: k + 2,
                element: p.element,
                rule: p.rule,
                muscles: names(&current, &p.muscles),
                max_length_error: dl,
                max_moment_arm_error: dr,
                substitutions: p.substitutions,
            });
        }
        apply_all(&mut current, &all);
    }
    Ok(Equivalent {
        model: current,
        approximations,
        poses: qs,
    })
}

/// One layer: the approximations it proposes for a model, given the measurement poses.
type Layer = fn(&Model, &[Vec<f64>]) -> Result<Vec<Pending>, MjcfError>;

/// An approximation before measurement.
struct Pending {
    element: String,
    rule: String,
    muscles: Vec<usize>,
    substitutions: Vec<Substitution>,
}

/// Lengths and moment arms of every muscle at every pose (each pose from an empty history).
pub fn values(model: &Model, qs: &[Vec<f64>]) -> Result<Vec<PathValues>, MjcfError> {
    Ok(PathModel::new(model)?.evaluate_many(qs))
}

/// Largest |ΔL| and |Δr| of muscles `which` between models `a` and `b` (same muscles, same
/// order) at poses `qs`, evaluating only those muscles.
pub fn compare(
    a: &Model,
    b: &Model,
    which: &[usize],
    qs: &[Vec<f64>],
) -> Result<(f64, f64), MjcfError> {
    let only = |m: &Model| {
        let mut m = m.clone();
        m.muscles = which.iter().map(|&i| m.muscles[i].clone()).collect();
        m
    };
    let all: Vec<usize> = (0..which.len()).collect();
    Ok(max_difference(
        &values(&only(a), qs)?,
        &values(&only(b), qs)?,
        &all,
    ))
}

/// Largest |ΔL| and |Δr| of muscles `which` between two evaluations at the same poses.
pub fn max_difference(a: &[PathValues], b: &[PathValues], which: &[usize]) -> (f64, f64) {
    let (mut dl, mut dr) = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        for &i in which {
            dl = dl.max((x.lengths[i] - y.lengths[i]).abs());
            for (p, q) in x.moment_arms_of(i).iter().zip(y.moment_arms_of(i)) {
                dr = dr.max((p - q).abs());
            }
        }
    }
    (dl, dr)
}

fn names(model: &Model, which: &[usize]) -> Vec<String> {
    which
        .iter()
        .map(|&i| model.muscles[i].name.clone())
        .collect()
}

/// Layer 2: conditional and moving path points.
fn point_layer(model: &Model, _qs: &[Vec<f64>]) -> Result<Vec<Pending>, MjcfError> {
    let q0 = resolved_defaults(model);
    let value = |name: &str| model.coordinate_index(name).map(|k| q0[k]);
    let mut out = Vec::new();
    for (mi, m) in model.muscles.iter().enumerate() {
        for (pi, p) in m.points.iter().enumerate() {
            let here = format!("muscle '{}' point '{}'", m.name, p.name);
            match &p.kind {
                PathPointKind::Fixed => {}
                PathPointKind::Conditional { coordinate, range } => {
                    let v = value(coordinate).unwrap_or(f64::NAN);
                    let active = v >= range[0] - CONDITIONAL_TOLERANCE
                        && v <= range[1] + CONDITIONAL_TOLERANCE;
                    let (rule, sub) = if active {
                        (
                            "kept as a fixed site (active at the default pose)",
                            Substitution::FixPoint {
                                muscle: mi,
                                point: pi,
                                location: p.location,
                            },
                        )
                    } else {
                        (
                            "dropped (inactive at the default pose)",
                            Substitution::DropPoint {
                                muscle: mi,
                                point: pi,
                            },
                        )
                    };
                    out.push(Pending {
                        element: format!("{here} (conditional on '{coordinate}')"),
                        rule: rule.into(),
                        muscles: vec![mi],
                        substitutions: vec![sub],
                    });
                }
                PathPointKind::Moving { x, y, z } => {
                    let mut loc = p.location;
                    for (k, c) in [x, y, z].into_iter().enumerate() {
                        if let Some(c) = c {
                            let idx = model.coordinate_index(&c.coordinate);
                            let v = idx.map_or(0.0, |i| {
                                let r = model.coordinates[i].range;
                                q0[i].clamp(r[0].min(r[1]), r[1].max(r[0]))
                            });
                            loc[k] = c.function.value(v);
                        }
                    }
                    out.push(Pending {
                        element: format!("{here} (moving)"),
                        rule: format!(
                            "fixed site at its default-pose location [{:.6}, {:.6}, {:.6}] m",
                            loc.x, loc.y, loc.z
                        ),
                        muscles: vec![mi],
                        substitutions: vec![Substitution::FixPoint {
                            muscle: mi,
                            point: pi,
                            location: loc,
                        }],
                    });
                }
            }
        }
    }
    Ok(out)
}

/// Muscles that wrap over surface `name`, with the indices of those wraps.
fn users(model: &Model, name: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (mi, m) in model.muscles.iter().enumerate() {
        for (wi, w) in m.wraps.iter().enumerate() {
            if w.surface == name {
                out.push((mi, wi));
            }
        }
    }
    out
}

/// Layer 3: ellipsoids and tori.
fn shape_layer(model: &Model, qs: &[Vec<f64>]) -> Result<Vec<Pending>, MjcfError> {
    let mut out = Vec::new();
    for s in &model.wrap_surfaces {
        let used = users(model, &s.name);
        if used.is_empty() || !s.active {
            continue;
        }
        let mut muscles: Vec<usize> = used.iter().map(|u| u.0).collect();
        muscles.dedup();
        match s.shape {
            WrapShape::Sphere(_) | WrapShape::Cylinder(_) => {}
            WrapShape::Torus(t) => out.push(Pending {
                element: format!(
                    "wrap surface '{}' (torus, ring {:.4} m, tube {:.4} m)",
                    s.name, t.outer_radius, t.inner_radius
                ),
                rule: "dropped: MuJoCo wraps tendons only over spheres and cylinders".into(),
                muscles,
                substitutions: used
                    .iter()
                    .map(|&(muscle, wrap)| Substitution::DropWrap { muscle, wrap })
                    .collect(),
            }),
            WrapShape::Ellipsoid(e) => {
                let mut best: Option<(f64, String, Substitution)> = None;
                for (rule, sub) in ellipsoid_candidates(&s.name, e.radii, s.offset, s.side) {
                    let mut m = model.clone();
                    apply_all(&mut m, std::slice::from_ref(&sub));
                    let (dl, _) = compare(model, &m, &muscles, qs)?;
                    if best.as_ref().is_none_or(|b| dl < b.0) {
                        best = Some((dl, rule, sub));
                    }
                }
                if let Some((_, rule, sub)) = best {
                    out.push(Pending {
                        element: format!(
                            "wrap surface '{}' (ellipsoid {:.4} × {:.4} × {:.4} m)",
                            s.name, e.radii.x, e.radii.y, e.radii.z
                        ),
                        rule: format!("{rule} (the candidate with the least length error)"),
                        muscles,
                        substitutions: vec![sub],
                    });
                }
            }
        }
    }
    Ok(out)
}

/// The sphere of the mean radius and the cylinders along x, y, z (radius the mean of the other
/// two semi-axes), each with the side re-expressed in its frame.
fn ellipsoid_candidates(
    name: &str,
    r: DVec3,
    offset: Offset,
    side: WrapSide,
) -> Vec<(String, Substitution)> {
    let frame = offset.to_affine().matrix3;
    let mut out = vec![(
        format!(
            "sphere of radius {:.4} m (mean semi-axis)",
            (r.x + r.y + r.z) / 3.0
        ),
        Substitution::Shape {
            surface: name.into(),
            shape: WrapShape::Sphere(WrapSphere {
                radius: (r.x + r.y + r.z) / 3.0,
            }),
            offset,
            side,
        },
    )];
    let half = std::f64::consts::FRAC_PI_2;
    for (axis, label, to_axis, radius, length) in [
        (
            0,
            "x",
            rotation_about(DVec3::Y, half),
            (r.y + r.z) / 2.0,
            2.0 * r.x,
        ),
        (
            1,
            "y",
            rotation_about(DVec3::X, -half),
            (r.x + r.z) / 2.0,
            2.0 * r.y,
        ),
        (2, "z", DMat3::IDENTITY, (r.x + r.y) / 2.0, 2.0 * r.z),
    ] {
        let _ = axis;
        let new_offset = Offset {
            translation: offset.translation,
            orientation_xyz: body_fixed_xyz_angles(frame * to_axis),
        };
        out.push((
            format!("cylinder along the ellipsoid's {label} axis, radius {radius:.4} m (mean of the other semi-axes)"),
            Substitution::Shape {
                surface: name.into(),
                shape: WrapShape::Cylinder(WrapCylinder { radius, length }),
                offset: new_offset,
                side: rotate_side(side, to_axis),
            },
        ));
    }
    out
}

/// Whether MuJoCo would see side `side` of `shape` (a cylinder's own axis is ignored by the
/// geodesic and has no component in MuJoCo's wrapping plane).
pub fn sees_side(shape: &WrapShape, side: WrapSide) -> bool {
    match side {
        WrapSide::All => false,
        WrapSide::Constrained { axis, .. } => {
            !(matches!(shape, WrapShape::Cylinder(_)) && axis == Axis::Z)
        }
    }
}

/// `side` (in the old frame) in a frame whose axes are the columns of `r` (old coordinates).
fn rotate_side(side: WrapSide, r: DMat3) -> WrapSide {
    let WrapSide::Constrained { axis, sign } = side else {
        return side;
    };
    let mut d = DVec3::ZERO;
    d[axis.index()] = f64::from(sign);
    let n = r.transpose() * d;
    let (k, v) = (0..3)
        .map(|k| (k, n[k]))
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap_or((2, 1.0));
    WrapSide::Constrained {
        axis: [Axis::X, Axis::Y, Axis::Z][k],
        sign: if v < 0.0 { -1 } else { 1 },
    }
}

/// Layer 4: every wrap on one segment, at most one wrap per segment; inactive surfaces removed.
/// A wrap whose range spans several segments goes to the free segment (one no earlier wrap of
/// the muscle took) that changes the muscle's length least at the poses; with none free it is
/// dropped.
fn segment_layer(model: &Model, qs: &[Vec<f64>]) -> Result<Vec<Pending>, MjcfError> {
    let mut out = Vec::new();
    for (mi, m) in model.muscles.iter().enumerate() {
        let n = m.points.len();
        let mut taken: Vec<(usize, String)> = Vec::new();
        for (wi, w) in m.wraps.iter().enumerate() {
            let surface = model.wrap_surfaces.iter().find(|s| s.name == w.surface);
            if surface.is_none_or(|s| !s.active) {
                out.push(Pending {
                    element: format!(
                        "muscle '{}' wrap over inactive surface '{}'",
                        m.name, w.surface
                    ),
                    rule: "not exported (the engine skips inactive surfaces too)".into(),
                    muscles: vec![mi],
                    substitutions: vec![Substitution::DropWrap {
                        muscle: mi,
                        wrap: wi,
                    }],
                });
                continue;
            }
            let (s, e) = span(w.range, n);
            let free: Vec<usize> = (s..e)
                .filter(|k| taken.iter().all(|(t, _)| t != k))
                .collect();
            if free.is_empty() {
                let other = taken
                    .iter()
                    .find(|(t, _)| (s..e.max(s + 1)).contains(t))
                    .map_or(String::new(), |(_, o)| o.clone());
                out.push(Pending {
                    element: format!(
                        "muscle '{}' wrap over '{}' (its segments already carry '{other}')",
                        m.name, w.surface
                    ),
                    rule: "dropped: MuJoCo places one wrap geom between two sites".into(),
                    muscles: vec![mi],
                    substitutions: vec![Substitution::DropWrap {
                        muscle: mi,
                        wrap: wi,
                    }],
                });
                continue;
            }
            if e - s <= 1 {
                taken.push((s, w.surface.clone()));
                continue;
            }
            let mut best: Option<(f64, usize)> = None;
            for &k in &free {
                let mut alone = model.clone();
                let sub = Substitution::WrapSegment {
                    muscle: mi,
                    wrap: wi,
                    segment: k,
                };
                apply_all(&mut alone, std::slice::from_ref(&sub));
                let (dl, _) = compare(model, &alone, &[mi], qs)?;
                if best.is_none_or(|(b, _)| dl < b) {
                    best = Some((dl, k));
                }
            }
            let Some((_, chosen)) = best else { continue };
            taken.push((chosen, w.surface.clone()));
            out.push(Pending {
                element: format!(
                    "muscle '{}' wrap over '{}' (range spans {} segments)",
                    m.name,
                    w.surface,
                    e - s
                ),
                rule: format!(
                    "pinned to segment {}–{} (of the free segments, the one with the least length error)",
                    m.points[chosen].name,
                    m.points[chosen + 1].name
                ),
                muscles: vec![mi],
                substitutions: vec![Substitution::WrapSegment {
                    muscle: mi,
                    wrap: wi,
                    segment: chosen,
                }],
            });
        }
    }
    Ok(out)
}
