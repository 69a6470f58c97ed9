//! The model's joints as MuJoCo joints: one MuJoCo body per body, its frame the body's own, and
//! per joint a chain of slide joints then hinge joints whose deltas from the reference pose
//! reproduce OpenSim's spatial transform exactly (docs/mujoco.md §Joints).
//!
//! A joint's X_FM(q) = T(Σ s_i t_i) · R(s1, a1)·R(s2, a2)·R(s3, a3). MuJoCo applies joint deltas
//! Δ = q − qpos0 in the body frame in order, starting from the body's pose at the reference
//! configuration. Rotations about one axis commute, so with the body placed at the default pose
//! s⁰ and the k-th hinge axis taken as (R(s⁰_{k+1})·…·R(s⁰_3))⁻¹·a_k (expressed in the child
//! frame through the child offset M), the product of the deltas is R(s1)·R(s2)·R(s3) for every q:
//! exact, with no intermediate bodies. Slides come first, along M·R(s⁰)⁻¹·t_i.
//!
//! An axis driven one-to-one (slope 1) by a free coordinate becomes the joint named after that
//! coordinate (`ref` = its default). Any other driven axis becomes a dependent joint
//! `<joint>_<r1|r2|r3|t1|t2|t3>` tied to the coordinate's joint by a joint equality, a quartic in
//! the coordinate's offset from its default: exact for linear and polynomial functions of degree
//! ≤ 4, otherwise a least-squares fit whose largest error is reported. Locked coordinates have no
//! MuJoCo joint: their axes stay at the default value (exact for kinematics).

use glam::{DAffine3, DMat3, DVec3};
use paleomech_engine::kinematics::CoordinateFunction;
use paleomech_engine::kinematics::rotation_about;
use paleomech_engine::model::{CoordinateKind, GROUND, Joint, Model};

use crate::error::MjcfError;
use crate::polyfit::{QuarticFit, fit_quartic};

/// Hinge (rotation, rad) or slide (translation, m).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MjJointKind {
    /// A rotation about `axis` through `pos`.
    Hinge,
    /// A translation along `axis`.
    Slide,
}

/// One MuJoCo joint of a body.
#[derive(Debug, Clone, PartialEq)]
pub struct MjJoint {
    /// Joint name: the coordinate's, or `<joint>_<axis>` for a dependent joint.
    pub name: String,
    /// Hinge or slide.
    pub kind: MjJointKind,
    /// Anchor in the body frame, m.
    pub pos: DVec3,
    /// Unit axis in the body frame.
    pub axis: DVec3,
    /// `ref` (= `qpos0`): the value at the model's default pose (rad or m).
    pub reference: f64,
    /// The coordinate's range (rad or m) for a coordinate's own joint, `None` for dependents.
    pub range: Option<[f64; 2]>,
    /// Whether MuJoCo limits the joint to `range` (the coordinate is clamped).
    pub limited: bool,
    /// The model coordinate the joint carries one-to-one (`None` for a dependent joint).
    pub coordinate: Option<String>,
}

/// A MuJoCo joint equality: `joint` − ref = quartic(`follows` − ref).
#[derive(Debug, Clone, PartialEq)]
pub struct MjEquality {
    /// Equality name (`<dependent>_follows_<independent>`).
    pub name: String,
    /// The dependent joint (MuJoCo `joint1`).
    pub joint: String,
    /// The joint it follows (MuJoCo `joint2`).
    pub follows: String,
    /// The quartic and its largest error against the model's function (rad or m).
    pub fit: QuarticFit,
    /// What the equality carries, in words (for the approximation table).
    pub carries: String,
    /// The model function the quartic stands for, and the quartic as a model function of the
    /// same coordinate (to build the MuJoCo-equivalent model).
    pub replaces: Replacement,
}

/// Where an equality's quartic goes in the MuJoCo-equivalent model.
#[derive(Debug, Clone, PartialEq)]
pub enum Replacement {
    /// Term `term` of axis `axis` (0–2 rotations, 3–5 translations) of joint `joint` (index in
    /// the model's joints) becomes `function`.
    Axis {
        /// Joint index.
        joint: usize,
        /// Axis index, 0–5.
        axis: usize,
        /// Term index in the axis.
        term: usize,
        /// The quartic as a polynomial of the term's coordinate.
        function: CoordinateFunction,
    },
    /// Coupler `index` gets `function` (a polynomial of its independent coordinate).
    Coupler {
        /// Coupler index.
        index: usize,
        /// The quartic as a polynomial of the independent coordinate.
        function: CoordinateFunction,
    },
    /// The quartic cannot be written back (a non-linear coupler in between); the equality's
    /// error is then only measured as a joint-value error.
    None,
}

/// Puts every inexact equality's quartic (error above `tolerance`) into `model`, so that the
/// model computes what MuJoCo computes. Returns how many were put.
pub fn apply_fits(model: &mut Model, equalities: &[MjEquality], tolerance: f64) -> usize {
    let mut n = 0;
    for e in equalities.iter().filter(|e| e.fit.max_error > tolerance) {
        match &e.replaces {
            Replacement::Axis {
                joint,
                axis,
                term,
                function,
            } => {
                let t = &mut model.joints[*joint].transform;
                let a = if *axis < 3 {
                    &mut t.rotations[*axis]
                } else {
                    &mut t.translations[*axis - 3]
                };
                a.terms[*term].function = function.clone();
                n += 1;
            }
            Replacement::Coupler { index, function } => {
                model.couplers[*index].function = function.clone();
                n += 1;
            }
            Replacement::None => {}
        }
    }
    n
}

/// y0 + Σ a_k·(s·(x − c))^k as monomial coefficients of x, highest order first.
pub fn quartic_as_polynomial(y0: f64, a: &[f64; 5], s: f64, c: f64) -> CoordinateFunction {
    // b_k = a_k s^k; expand Σ b_k (x − c)^k binomially.
    let mut mono = [0.0; 5];
    for (k, ak) in a.iter().enumerate() {
        let b = ak * s.powi(k as i32);
        let mut binom = 1.0;
        for (j, m) in mono.iter_mut().enumerate().take(k + 1) {
            // b · C(k, j) · x^j · (−c)^(k−j)
            *m += b * binom * (-c).powi((k - j) as i32);
            binom = binom * (k - j) as f64 / (j + 1) as f64;
        }
    }
    mono[0] += y0;
    CoordinateFunction::Polynomial(mono.iter().rev().copied().collect())
}

/// A MuJoCo body: the model body it is, its parent and pose, and its joints.
#[derive(Debug, Clone, PartialEq)]
pub struct MjBody {
    /// The model body's name.
    pub name: String,
    /// Parent body name ([`GROUND`] = MuJoCo's world body).
    pub parent: String,
    /// Pose of the body frame in the parent body frame at the default pose.
    pub pose: DAffine3,
    /// Joints in MuJoCo order (slides, then hinges).
    pub joints: Vec<MjJoint>,
}

/// Every body and equality of the exported kinematics.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MjKinematics {
    /// Bodies with parents before children.
    pub bodies: Vec<MjBody>,
    /// Joint equalities (couplings).
    pub equalities: Vec<MjEquality>,
}

/// Default coordinates with the couplers applied (q_dependent = f(q_independent)), rad or m.
pub fn resolved_defaults(model: &Model) -> Vec<f64> {
    let mut q = model.default_coordinates();
    for c in &model.couplers {
        if let (Some(d), Some(i)) = (
            model.coordinate_index(&c.dependent),
            model.coordinate_index(&c.independent),
        ) {
            q[d] = c.function.value(q[i]);
        }
    }
    q
}

/// What drives one transform axis, resolved to a free coordinate (few per model: the size of
/// the driven variant costs nothing).
#[allow(clippy::large_enum_variant)]
enum Drive {
    /// Constant at the default value.
    Fixed,
    /// s = f(q_c), q_c resolved to a free coordinate (through a coupler when coupled).
    Driven {
        /// The free coordinate at the root (global index).
        coordinate: usize,
        /// The axis function of the term's coordinate.
        function: CoordinateFunction,
        /// The coupler function from the root to the term's coordinate, if coupled.
        through: Option<CoordinateFunction>,
        /// The term's own coordinate (global index; = `coordinate` unless coupled).
        named: usize,
    },
}

/// Maps the model's joints to MuJoCo bodies, joints and equalities.
///
/// Input: a model whose joints form a tree rooted at ground. Output: the bodies in tree order
/// with poses at the default pose (couplers applied). Errors: a body placed by no joint or by
/// two, a joint axis driven by several coordinates, or a coordinate that drives no axis
/// one-to-one but is followed by others (no MuJoCo joint could carry it).
pub fn map_kinematics(model: &Model) -> Result<MjKinematics, MjcfError> {
    let q0 = resolved_defaults(model);
    let order = tree_order(model)?;
    let mut claimed = vec![false; model.coordinates.len()];
    let mut out = MjKinematics::default();
    // Pass 1: which axes are the coordinates' own joints (first slope-1 axis of each).
    let mut own: Vec<Vec<bool>> = Vec::new();
    let mut drives: Vec<Vec<Drive>> = Vec::new();
    let mut term_index: Vec<Vec<usize>> = Vec::new();
    for &j in &order {
        let joint = &model.joints[j];
        let mut flags = Vec::with_capacity(6);
        let mut ds = Vec::with_capacity(6);
        let mut terms = Vec::with_capacity(6);
        for axis in joint
            .transform
            .rotations
            .iter()
            .chain(&joint.transform.translations)
        {
            let (d, term) = axis_drive(model, joint, axis)?;
            terms.push(term);
            let mine = match &d {
                Drive::Driven {
                    coordinate,
                    function,
                    through: None,
                    ..
                } if is_unit_slope(function) && !claimed[*coordinate] => {
                    claimed[*coordinate] = true;
                    true
                }
                _ => false,
            };
            flags.push(mine);
            ds.push(d);
        }
        own.push(flags);
        drives.push(ds);
        term_index.push(terms);
    }
    let mut named_dep = vec![false; model.coordinates.len()];
    for (slot, &j) in order.iter().enumerate() {
        let joint = &model.joints[j];
        let local: Vec<f64> = joint
            .coordinates
            .iter()
            .map(|n| model.coordinate_index(n).map_or(0.0, |k| q0[k]))
            .collect();
        let t = &joint.transform;
        let s0: Vec<f64> = t
            .rotations
            .iter()
            .chain(&t.translations)
            .map(|a| a.value(&local))
            .collect();
        let rot0: [DMat3; 3] = std::array::from_fn(|i| rotation_about(t.rotations[i].axis, s0[i]));
        let r0 = rot0[0] * rot0[1] * rot0[2];
        let m = joint.child_offset.to_affine();
        let x_fm = t.pose(&local);
        let pose = joint.parent_offset.to_affine() * x_fm * m.inverse();
        let mut joints = Vec::new();
        let labels = ["r1", "r2", "r3", "t1", "t2", "t3"];
        // Slides (axes 3..6) first, then hinges (0..3).
        for i in [3, 4, 5, 0, 1, 2] {
            let Drive::Driven {
                coordinate,
                function,
                through,
                named,
            } = &drives[slot][i]
            else {
                continue;
            };
            let (kind, axis) = if i >= 3 {
                (
                    MjJointKind::Slide,
                    m.matrix3 * r0.transpose() * t.translations[i - 3].axis,
                )
            } else {
                let after = rot0[i + 1..]
                    .iter()
                    .fold(DMat3::IDENTITY, |acc, r| acc * *r);
                (
                    MjJointKind::Hinge,
                    m.matrix3 * after.transpose() * t.rotations[i].axis,
                )
            };
            let c = &model.coordinates[*coordinate];
            let expected = match kind {
                MjJointKind::Hinge => CoordinateKind::Rotational,
                MjJointKind::Slide => CoordinateKind::Translational,
            };
            if own[slot][i] {
                if c.kind != expected {
                    return Err(MjcfError::Unrepresentable(format!(
                        "joint '{}': coordinate '{}' drives a {} axis one-to-one but is {:?}",
                        joint.name,
                        c.name,
                        if i >= 3 { "translation" } else { "rotation" },
                        c.kind
                    )));
                }
                joints.push(MjJoint {
                    name: c.name.clone(),
                    kind,
                    pos: m.translation,
                    axis: axis.normalize() * slope_sign(function),
                    reference: q0[*coordinate],
                    range: Some(c.range),
                    limited: c.clamped,
                    coordinate: Some(c.name.clone()),
                });
                continue;
            }
            if !claimed[*coordinate] {
                return Err(MjcfError::Unrepresentable(format!(
                    "joint '{}' axis {}: coordinate '{}' drives no joint axis one-to-one, so no \
                     MuJoCo joint carries it for the equality to follow; give it an identity axis",
                    joint.name, labels[i], c.name
                )));
            }
            // A coupled coordinate's one-to-one axis keeps the coordinate's name (and the
            // equality then carries the coupler alone).
            let own_name = through.is_some()
                && matches!(function, CoordinateFunction::Linear { slope, .. } if *slope == 1.0)
                && !named_dep[*named];
            let name = if own_name {
                named_dep[*named] = true;
                model.coordinates[*named].name.clone()
            } else {
                format!("{}_{}", joint.name, labels[i])
            };
            let composed = |x: f64| {
                let v = through.as_ref().map_or(x, |g| g.value(x));
                function.value(v)
            };
            let fit = fit_quartic(composed, q0[*coordinate], c.range[0], c.range[1]);
            let y0 = composed(q0[*coordinate]);
            let replaces = match through {
                None => Replacement::Axis {
                    joint: j,
                    axis: i,
                    term: term_index[slot][i],
                    function: quartic_as_polynomial(y0, &fit.coefficients, 1.0, q0[*coordinate]),
                },
                Some(CoordinateFunction::Linear { slope, intercept }) if *slope != 0.0 => {
                    Replacement::Axis {
                        joint: j,
                        axis: i,
                        term: term_index[slot][i],
                        function: quartic_as_polynomial(
                            y0,
                            &fit.coefficients,
                            1.0 / slope,
                            slope * q0[*coordinate] + intercept,
                        ),
                    }
                }
                Some(_) => Replacement::None,
            };
            out.equalities.push(MjEquality {
                name: format!("{name}_follows_{}", c.name),
                joint: name.clone(),
                follows: c.name.clone(),
                fit,
                carries: format!(
                    "joint '{}' axis {} = {} of {}",
                    joint.name,
                    labels[i],
                    describe(function),
                    through
                        .as_ref()
                        .map_or(format!("'{}'", c.name), |g| format!(
                            "({} of '{}')",
                            describe(g),
                            c.name
                        )),
                ),
                replaces,
            });
            joints.push(MjJoint {
                name,
                kind,
                pos: m.translation,
                axis: axis.normalize(),
                reference: s0[i],
                range: None,
                limited: false,
                coordinate: None,
            });
        }
        out.bodies.push(MjBody {
            name: joint.child.clone(),
            parent: joint.parent.clone(),
            pose,
            joints,
        });
    }
    // A coupler whose dependent has its own joint: an equality between the two joints.
    for cp in &model.couplers {
        let (Some(d), Some(i)) = (
            model.coordinate_index(&cp.dependent),
            model.coordinate_index(&cp.independent),
        ) else {
            continue;
        };
        if !claimed[d] || named_dep[d] || model.coordinates[d].locked {
            continue;
        }
        let ind = root_free(model, i)?;
        let Some((root, inner)) = ind else { continue };
        let c = &model.coordinates[root];
        let f = |x: f64| cp.function.value(inner.as_ref().map_or(x, |g| g.value(x)));
        let fit = fit_quartic(f, q0[root], c.range[0], c.range[1]);
        let replaces = match inner {
            None => Replacement::Coupler {
                index: model.couplers.iter().position(|x| x == cp).unwrap_or(0),
                function: quartic_as_polynomial(f(q0[root]), &fit.coefficients, 1.0, q0[root]),
            },
            Some(_) => Replacement::None,
        };
        out.equalities.push(MjEquality {
            name: format!("{}_follows_{}", cp.dependent, c.name),
            joint: cp.dependent.clone(),
            follows: c.name.clone(),
            fit,
            carries: format!(
                "coupler '{}': {} of '{}'",
                cp.name,
                describe(&cp.function),
                c.name
            ),
            replaces,
        });
    }
    Ok(out)
}

/// Slope ±1 (any intercept): the joint value's delta is ± the axis value's delta (the joint
/// axis is flipped for −1).
fn is_unit_slope(f: &CoordinateFunction) -> bool {
    matches!(f, CoordinateFunction::Linear { slope, .. } if slope.abs() == 1.0)
}

/// The sign of a unit-slope function (1 otherwise).
fn slope_sign(f: &CoordinateFunction) -> f64 {
    match f {
        CoordinateFunction::Linear { slope, .. } if *slope < 0.0 => -1.0,
        _ => 1.0,
    }
}

/// A short name of a function's kind.
fn describe(f: &CoordinateFunction) -> String {
    match f {
        CoordinateFunction::Constant(_) => "constant".into(),
        CoordinateFunction::Linear { .. } => "linear function".into(),
        CoordinateFunction::Polynomial(c) => {
            format!("degree-{} polynomial", c.len().saturating_sub(1))
        }
        CoordinateFunction::SimmSpline(_) => "spline".into(),
        CoordinateFunction::Multiplier { function, .. } => format!("scaled {}", describe(function)),
        CoordinateFunction::Piecewise(_) => "piecewise function".into(),
    }
}

/// The free coordinate coordinate `k` resolves to: itself if not a coupler's dependent, else the
/// coupler's independent with the coupler's function; `None` when it ends on a locked one.
#[allow(clippy::type_complexity)]
fn root_free(
    model: &Model,
    k: usize,
) -> Result<Option<(usize, Option<CoordinateFunction>)>, MjcfError> {
    let c = &model.coordinates[k];
    if c.locked {
        return Ok(None);
    }
    let Some(cp) = model.couplers.iter().find(|cp| cp.dependent == c.name) else {
        return Ok(Some((k, None)));
    };
    let i = model.coordinate_index(&cp.independent).ok_or_else(|| {
        MjcfError::Unrepresentable(format!(
            "coupler '{}' follows unknown coordinate '{}'",
            cp.name, cp.independent
        ))
    })?;
    if model.couplers.iter().any(|o| o.dependent == cp.independent) {
        return Err(MjcfError::Unrepresentable(format!(
            "coupler '{}' follows '{}', itself coupled: chained couplers are not exported",
            cp.name, cp.independent
        )));
    }
    if model.coordinates[i].locked {
        return Ok(None);
    }
    Ok(Some((i, Some(cp.function.clone()))))
}

/// What drives one axis (and the index of the driving term): nothing / constants / a locked
/// coordinate → fixed; one non-constant term of a free (possibly coupled) coordinate → driven.
fn axis_drive(
    model: &Model,
    joint: &Joint,
    axis: &paleomech_engine::kinematics::TransformAxis,
) -> Result<(Drive, usize), MjcfError> {
    let mut found: Option<(Drive, usize)> = None;
    for (ti, term) in axis.terms.iter().enumerate() {
        if matches!(term.function, CoordinateFunction::Constant(_)) {
            continue;
        }
        let name = joint.coordinates.get(term.coordinate).ok_or_else(|| {
            MjcfError::Unrepresentable(format!(
                "joint '{}' refers to its coordinate {} but has {}",
                joint.name,
                term.coordinate,
                joint.coordinates.len()
            ))
        })?;
        let k = model.coordinate_index(name).ok_or_else(|| {
            MjcfError::Unrepresentable(format!(
                "joint '{}' refers to unknown coordinate '{name}'",
                joint.name
            ))
        })?;
        let Some((root, through)) = root_free(model, k)? else {
            continue;
        };
        if found.is_some() {
            return Err(MjcfError::Unrepresentable(format!(
                "joint '{}': an axis driven by several coordinates has no MuJoCo joint equivalent",
                joint.name
            )));
        }
        found = Some((
            Drive::Driven {
                coordinate: root,
                function: term.function.clone(),
                through,
                named: k,
            },
            ti,
        ));
    }
    Ok(found.unwrap_or((Drive::Fixed, 0)))
}

/// Joint indices with every parent placed before its children; errors on a body placed by no
/// joint, by several, or a loop.
fn tree_order(model: &Model) -> Result<Vec<usize>, MjcfError> {
    let mut placed = vec![GROUND.to_string()];
    let mut order = Vec::new();
    let mut left: Vec<usize> = (0..model.joints.len()).collect();
    for b in &model.bodies {
        let n = model.joints.iter().filter(|j| j.child == b.name).count();
        if n != 1 {
            return Err(MjcfError::Unrepresentable(format!(
                "body '{}' is placed by {n} joints; MuJoCo needs exactly one (a tree)",
                b.name
            )));
        }
    }
    while !left.is_empty() {
        let before = left.len();
        left.retain(|&j| {
            let joint = &model.joints[j];
            if placed.contains(&joint.parent) {
                placed.push(joint.child.clone());
                order.push(j);
                false
            } else {
                true
            }
        });
        if left.len() == before {
            return Err(MjcfError::Unrepresentable(format!(
                "joint '{}' hangs from '{}', which no chain from ground reaches",
                model.joints[left[0]].name, model.joints[left[0]].parent
            )));
        }
    }
    Ok(order)
}

#[cfg(test)]
mod tests {
    use super::quartic_as_polynomial;

    #[test]
    fn quartics_about_a_shifted_scaled_variable_expand_to_the_same_values() {
        let a = [0.01, -0.5, 0.2, 0.03, -0.004];
        let (y0, s, c) = (0.7, 2.0, 0.3);
        let f = quartic_as_polynomial(y0, &a, s, c);
        for x in [-1.0, 0.0, 0.3, 1.7] {
            let u: f64 = s * (x - c);
            let want = y0
                + a.iter()
                    .enumerate()
                    .map(|(k, ak)| ak * u.powi(k as i32))
                    .sum::<f64>();
            assert!(
                (f.value(x) - want).abs() < 1e-12,
                "{x}: {} vs {want}",
                f.value(x)
            );
        }
    }
}
