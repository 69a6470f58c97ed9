//! A maximal-load study: postures × strength variants, each solved for the maximal vertical GRF
//! (Bishop et al. 2021, "Simulation" and "Validation"; issue: static optimisation).
//!
//! For every posture the coordinates are set (and, when asked, one coordinate is turned so the
//! GRF point lies under the whole-body COM, see [`crate::loads::balance`]); the muscle paths give
//! the moment arms; gravity (m_b·g at every COM) and a vertical GRF of 1 BW at the contact point
//! give the external generalised forces per unit load factor λ; both scale with λ, as in the
//! paper. Locked coordinates and coupled (dependent) coordinates drop out; reserves and residuals
//! act on single coordinates. Then, per strength variant, [`max_load`] gives λ* (BW), the weak
//! link and the activation pattern at λ*, and [`BirdsModel`] the speed.

use std::collections::BTreeMap;

use glam::DVec3;
use thiserror::Error;

use super::max_load::{max_load, max_load_bisection_guided};
use super::problem::{ActivationBounds, OptimizeError, Reserve, StaticProblem};
pub use super::results::{
    Combination, ExtensorActivation, ModelSummary, RESULTS_SCHEMA_VERSION, ReplayCheck,
    StudyResults,
};
use super::speed::{BirdsModel, LimbSize};
pub use super::strength::{
    FmaxSource, StrengthVariant, VariantEstimates, fmax_of, resolve_strength,
};
use crate::loads::balance::{BalanceError, balance_posture};
use crate::model::Model;
use crate::paths::excursion::{ExcursionSpec, mtu_excursions};

/// Bracket width (BW) of the bisection cross-check.
pub const BISECTION_TOLERANCE: f64 = 1e-4;

/// Moment arms (m) smaller than this do not make a muscle an extensor of a joint.
const EXTENSOR_MOMENT_ARM: f64 = 1e-6;

/// One posture: coordinate values and an optional balancing coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Posture {
    /// Name (e.g. `upright`).
    pub name: String,
    /// Coordinate values (rad for rotational, m for translational); others keep their default.
    pub values: BTreeMap<String, f64>,
    /// Coordinate turned so the GRF point is under the whole-body COM (e.g. hip flexion).
    pub balance: Option<String>,
    /// Coordinate turned so the GRF point lies on the body midline (the midsagittal plane of the
    /// model's root body, e.g. hip abduction); solved together with `balance`.
    pub midline: Option<String>,
    /// Target lateral distance of the GRF point from the midline (m, along the root body's +z);
    /// 0 = on the midline.
    pub midline_offset: f64,
}

/// A reserve (or residual) actuator on one coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct ReserveSpec {
    /// Coordinate it acts on.
    pub coordinate: String,
    /// |τ| limit (N·m or N); `None` = unbounded.
    pub bound: Option<f64>,
    /// Generalised force per unit control (N·m or N): the cost is (τ/optimal_force)², as
    /// OpenSim's CoordinateActuator. `None` = the bound when there is one (OpenSim's setup of a
    /// reserve with controls in [−1, 1], Bishop et al. 2021's MTP reserve of 64.04 N·m), else 1.
    pub optimal_force: Option<f64>,
}

impl ReserveSpec {
    /// The reserve's optimal force (N·m or N): `optimal_force`, else the bound, else 1.
    pub fn effective_optimal_force(&self) -> f64 {
        self.optimal_force.or(self.bound).unwrap_or(1.0)
    }
}

/// Everything a maximal-load study needs besides the model.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySpec {
    /// Body carrying the ground contact.
    pub contact_body: String,
    /// Contact (GRF) point in that body's frame (m).
    pub contact_point: DVec3,
    /// Postures, in report order.
    pub postures: Vec<Posture>,
    /// Strength variants, in report order.
    pub variants: Vec<StrengthVariant>,
    /// Reserves and residuals.
    pub reserves: Vec<ReserveSpec>,
    /// Hip height (m) for the speed model; the MTP reserve bound is usually BW × this.
    pub hip_height: f64,
    /// Gravitational acceleration (m/s², > 0); gravity acts along −y.
    pub gravity: f64,
    /// Joint label → flexion coordinate whose extensors are averaged (`hip`, `knee`, `ankle`).
    pub extensor_joints: BTreeMap<String, String>,
    /// Joint label → the muscles averaged as that joint's extensors (anatomical groups, e.g.
    /// the paper's Table 3 groups 2, 3 and 6). A joint listed here uses these muscles; one that
    /// is not uses the muscles whose moment arm has the sign of the required moment at
    /// `extensor_joints[joint]`.
    pub extensor_muscles: BTreeMap<String, Vec<String>>,
    /// Coordinate of the MTP reserve whose share is reported (None when there is none).
    pub mtp_coordinate: Option<String>,
    /// MTU excursions to report with the study (None = not computed).
    pub excursion: Option<ExcursionSpec>,
    /// Run the paper's bisection of static optimisations beside the LP as a cross-check
    /// (`bisection_grf_bw`); true for `run`, false in sweeps, where it would cost about 17 QPs
    /// per combination and sample.
    pub bisection_cross_check: bool,
}

/// What made a study fail before any combination could be solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StudyError {
    /// The spec names something the model lacks or is inconsistent.
    #[error("study: {0}")]
    Spec(String),
    /// The posture solver failed.
    #[error("posture '{posture}': {source}")]
    Balance {
        /// Posture name.
        posture: String,
        /// Cause.
        source: BalanceError,
    },
}

/// A posture solved by [`solve_posture`]: the coordinates and what the posture solver found.
#[derive(Debug, Clone, PartialEq)]
pub struct PostureSolution {
    /// Every coordinate's value (rad or m, model order), couplers applied.
    pub q: Vec<f64>,
    /// Horizontal GRF-point − COM offset (m) at `q`.
    pub offset: f64,
    /// The balancing coordinate's value (deg when rotational, m when translational), if any.
    pub balance_value: Option<f64>,
    /// The midline coordinate's value (deg when rotational, m when translational), if any.
    pub midline_value: Option<f64>,
    /// Lateral GRF-point offset from the body midline (m) at `q`, when a midline is solved.
    pub midline_offset: Option<f64>,
    /// Height of the hip joint centre above the GRF point (m) at `q`, when the study names the
    /// hip's flexion coordinate (`extensor_joints["hip"]`).
    pub hip_height: Option<f64>,
}

/// A posture prepared for solving: its problem rows without Fmax. Built by the ECS stages from
/// the current tick's moment arms and generalised loads.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedPosture {
    /// The solved posture.
    pub posture: PostureSolution,
    /// Model indices of the problem's coordinates (unlocked, independent).
    pub rows: Vec<usize>,
    /// `moment_arms[row][muscle]` (m).
    pub moment_arms: Vec<Vec<f64>>,
    /// External generalised force per unit load factor on each row (N·m or N): gravity plus a
    /// vertical GRF of 1 BW at the contact point.
    pub tau_per_load: Vec<f64>,
    /// External generalised force on each row that does not scale with λ (N·m or N), e.g. a
    /// passive ligament added by a plugin to the Loads stage; zero by default.
    pub tau_fixed: Vec<f64>,
}

/// The study drivers run the combinations as ticks of the ECS schedule (see
/// `crate::ecs::study_system`): `run_study(model, spec)` runs every posture × variant on a fresh
/// simulation; `combination_problem(model, spec, posture, variant)` returns one combination's
/// static problem and solved coordinates (rad or m, model order), for comparisons with other
/// tools (e.g. OpenSim's StaticOptimization at a sub-maximal load).
pub use crate::ecs::study_system::{combination_problem, prepare_postures, run_study};

/// The study of `spec` on postures already prepared by the schedule ([`prepare_postures`] of the
/// same model and postures): every posture × variant by [`solve_combination`], the same function
/// the static-optimisation stage calls, so the results equal [`run_study`]'s bit for bit when the
/// geometry is unchanged (tested). For sweeps whose samples change only strengths.
pub fn solve_prepared(
    model: &Model,
    spec: &StudySpec,
    prepared: &[PreparedPosture],
) -> Result<StudyResults, StudyError> {
    if prepared.len() != spec.postures.len() {
        return Err(StudyError::Spec(format!(
            "{} prepared postures for {} postures",
            prepared.len(),
            spec.postures.len()
        )));
    }
    let tree =
        crate::model::validate::build_tree(model).map_err(|e| StudyError::Spec(e.to_string()))?;
    let context = StudyContext::new(model, spec, &tree)?;
    let (spec, estimates) = resolve_strength(model, spec)?;
    let birds = BirdsModel::bundled().map_err(|e| StudyError::Spec(e.to_string()))?;
    let mut combinations = Vec::new();
    for (posture, p) in spec.postures.iter().zip(prepared) {
        for variant in &spec.variants {
            let (c, _) = solve_combination(
                model,
                &spec,
                p,
                posture,
                variant,
                context.body_weight,
                &birds,
            )?;
            combinations.push(c);
        }
    }
    study_results(model, &spec, combinations, estimates)
}

/// What every posture of a study shares: the contact body, the problem's coordinates and the
/// body weight. Building it checks that the spec fits the model.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyContext {
    /// Tree index of the contact body (0 = ground, i + 1 = `model.bodies[i]`).
    pub contact: usize,
    /// Model indices of the unlocked, independent coordinates (the equilibrium rows).
    pub rows: Vec<usize>,
    /// Body weight (N): total mass × g.
    pub body_weight: f64,
}

impl StudyContext {
    /// Checks `spec` against `model` (contact body, gravity, every named coordinate) and gathers
    /// what the combinations share; `tree` is the model's kinematic tree (for its couplers).
    pub fn new(
        model: &Model,
        spec: &StudySpec,
        tree: &crate::kinematics::forward::KinematicTree,
    ) -> Result<StudyContext, StudyError> {
        let contact = model.body_index(&spec.contact_body).ok_or_else(|| {
            StudyError::Spec(format!(
                "ground contact body '{}' is not a body of the model",
                spec.contact_body
            ))
        })?;
        if !(spec.gravity.is_finite() && spec.gravity > 0.0) {
            return Err(StudyError::Spec(format!(
                "gravity {} m/s² must be finite and > 0",
                spec.gravity
            )));
        }
        let find = |name: &str, what: &str| {
            model.coordinate_index(name).ok_or_else(|| {
                StudyError::Spec(format!("{what} names unknown coordinate '{name}'"))
            })
        };
        for r in &spec.reserves {
            find(&r.coordinate, "a reserve")?;
        }
        for c in spec.extensor_joints.values() {
            find(c, "extensor_joints")?;
        }
        for (joint, names) in &spec.extensor_muscles {
            if let Some(n) = names
                .iter()
                .find(|n| !model.muscles.iter().any(|m| &m.name == *n))
            {
                return Err(StudyError::Spec(format!(
                    "extensor muscles of the {joint} name unknown muscle '{n}'"
                )));
            }
            if names.is_empty() {
                return Err(StudyError::Spec(format!(
                    "extensor muscles of the {joint}: the list is empty"
                )));
            }
        }
        if let Some(c) = &spec.mtp_coordinate {
            find(c, "mtp_coordinate")?;
        }
        for p in &spec.postures {
            for name in p.values.keys() {
                model.coordinate_index(name).ok_or_else(|| {
                    StudyError::Spec(format!(
                        "posture '{}' sets unknown coordinate '{name}'",
                        p.name
                    ))
                })?;
            }
        }
        let mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
        let dependent: Vec<usize> = tree.couplers().iter().map(|c| c.dependent).collect();
        let rows: Vec<usize> = (0..model.coordinates.len())
            .filter(|k| !model.coordinates[*k].locked && !dependent.contains(k))
            .collect();
        Ok(StudyContext {
            contact,
            rows,
            body_weight: mass * spec.gravity,
        })
    }
}

/// The study's summary and excursions around its solved `combinations` (`results.json`), with
/// the Fmax estimates of the variants resolved from the model ([`resolve_strength`]).
pub fn study_results(
    model: &Model,
    spec: &StudySpec,
    combinations: Vec<Combination>,
    strength_estimates: Vec<VariantEstimates>,
) -> Result<StudyResults, StudyError> {
    Ok(StudyResults {
        strength_estimates,
        schema_version: RESULTS_SCHEMA_VERSION,
        model: ModelSummary {
            name: model.name.clone(),
            mass_kg: model.bodies.iter().map(|b| b.mass).sum(),
            hip_height_m: spec.hip_height,
            muscle_count: model.muscles.len(),
        },
        combinations,
        excursions: spec
            .excursion
            .as_ref()
            .map(|e| mtu_excursions(model, e))
            .transpose()
            .map_err(|e| StudyError::Spec(e.to_string()))?,
    })
}

/// Solves posture `posture`: its coordinate values over the model defaults, couplers, and, when
/// it names a balancing coordinate, the posture solver that puts the GRF point under the
/// whole-body COM ([`balance_posture`]). `contact` is the contact body's tree index.
pub fn solve_posture(
    model: &Model,
    spec: &StudySpec,
    tree: &crate::kinematics::forward::KinematicTree,
    posture: &Posture,
    contact: usize,
) -> Result<PostureSolution, StudyError> {
    let mut q = model.default_coordinates();
    for (name, value) in &posture.values {
        let k = model.coordinate_index(name).ok_or_else(|| {
            StudyError::Spec(format!(
                "posture '{}' sets unknown coordinate '{name}'",
                posture.name
            ))
        })?;
        q[k] = *value;
    }
    tree.apply_couplers(&mut q);
    let in_units = |name: &str, v: f64| {
        let k = model.coordinate_index(name).unwrap_or(0);
        match model.coordinates[k].kind {
            crate::model::CoordinateKind::Rotational => v.to_degrees(),
            crate::model::CoordinateKind::Translational => v,
        }
    };
    let failed = |e| StudyError::Balance {
        posture: posture.name.clone(),
        source: e,
    };
    let point = spec.contact_point;
    let mut balance_value = None;
    let mut midline_value = None;
    let mut midline_offset = None;
    let root = midline_body(model);
    match (&posture.balance, &posture.midline) {
        (Some(c), Some(m)) => {
            let (b, l) = crate::loads::balance::balance_on_midline(
                model,
                tree,
                &q,
                c,
                m,
                contact,
                point,
                root,
                posture.midline_offset,
            )
            .map_err(failed)?;
            q = l.q;
            balance_value = Some(in_units(c, b.value));
            midline_value = Some(in_units(m, l.value));
        }
        (Some(c), None) => {
            let b = balance_posture(model, tree, &q, c, contact, point).map_err(failed)?;
            q = b.q;
            balance_value = Some(in_units(c, b.value));
        }
        (None, Some(m)) => {
            let l = crate::loads::balance::midline_posture(
                model,
                tree,
                &q,
                m,
                contact,
                point,
                root,
                posture.midline_offset,
            )
            .map_err(failed)?;
            q = l.q;
            midline_value = Some(in_units(m, l.value));
        }
        (None, None) => {}
    }
    tree.apply_couplers(&mut q);
    if posture.midline.is_some() {
        midline_offset = Some(crate::loads::balance::grf_midline_offset(
            tree, &q, contact, point, root,
        ));
    }
    let offset = crate::loads::balance::grf_com_offset(model, tree, &q, contact, point);
    let hip_height = spec
        .extensor_joints
        .get("hip")
        .and_then(|c| model.joints.iter().find(|j| j.coordinates.contains(c)))
        .and_then(|j| model.body_index(&j.child).map(|b| (b, j)))
        .map(|(b, j)| {
            let poses = tree.poses(&q);
            let hip = poses[b].transform_point3(j.child_offset.translation);
            hip.y - poses[contact].transform_point3(point).y
        });
    Ok(PostureSolution {
        q,
        offset,
        balance_value,
        midline_value,
        midline_offset,
        hip_height,
    })
}

/// Tree index of the body whose midsagittal plane is the body midline: the child of the first
/// joint whose parent is ground (the pelvis of a limb model); 0 (ground) when there is none.
fn midline_body(model: &Model) -> usize {
    model
        .joints
        .iter()
        .find(|j| j.parent == "ground")
        .and_then(|j| model.body_index(&j.child))
        .unwrap_or(0)
}

/// The static problem of one prepared posture and strength variant.
fn make_problem(
    model: &Model,
    spec: &StudySpec,
    prepared: &PreparedPosture,
    variant: &StrengthVariant,
    body_weight: f64,
) -> Result<StaticProblem, StudyError> {
    let fmax = fmax_of(model, variant, body_weight)?;
    Ok(assemble_problem(
        model,
        &prepared.rows,
        prepared.moment_arms.clone(),
        ExternalLoads {
            per_load: prepared.tau_per_load.clone(),
            fixed: prepared.tau_fixed.clone(),
        },
        fmax,
        &spec.reserves,
    ))
}

/// External generalised forces on each row of a problem (N·m or N).
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoads {
    /// Per unit load factor λ (gravity and the vertical GRF of 1 BW).
    pub per_load: Vec<f64>,
    /// Independent of λ (e.g. passive ligaments).
    pub fixed: Vec<f64>,
}

/// A [`StaticProblem`] on the model coordinates `rows` (model indices): `moment_arms[row][muscle]`
/// (m), the external `loads` per row, `fmax` per muscle (N) and the reserves whose coordinates
/// are among the rows (τ = x · optimal force, cost x², optional |τ| bound;
/// [`ReserveSpec::effective_optimal_force`]).
pub fn assemble_problem(
    model: &Model,
    rows: &[usize],
    moment_arms: Vec<Vec<f64>>,
    loads: ExternalLoads,
    fmax: Vec<f64>,
    reserves: &[ReserveSpec],
) -> StaticProblem {
    let row_of = |name: &str| {
        model
            .coordinate_index(name)
            .and_then(|k| rows.iter().position(|r| *r == k))
    };
    let reserves: Vec<Reserve> = reserves
        .iter()
        .filter_map(|r| {
            row_of(&r.coordinate).map(|row| Reserve {
                name: format!("reserve_{}", r.coordinate),
                coordinate: row,
                optimal_force: r.effective_optimal_force(),
                bound: r.bound,
                cost_weight: 1.0,
            })
        })
        .collect();
    StaticProblem {
        coordinates: rows
            .iter()
            .map(|k| model.coordinates[*k].name.clone())
            .collect(),
        muscles: model.muscles.iter().map(|m| m.name.clone()).collect(),
        moment_arms,
        fmax,
        reserves,
        tau_fixed: loads.fixed,
        tau_per_load: loads.per_load,
        activation_bounds: ActivationBounds::UNIT,
    }
}

/// Solves one posture × strength-variant combination: the maximal-load LP ([`max_load`]) for
/// λ* (BW), its weak link and activations, the bisection cross-check, the extensor means, the
/// MTP reserve share and the BIRDS speed. Returns the combination's results and its static
/// problem (Fmax of `variant` for body weight `body_weight`, N).
pub fn solve_combination(
    model: &Model,
    spec: &StudySpec,
    prepared: &PreparedPosture,
    posture: &Posture,
    variant: &StrengthVariant,
    body_weight: f64,
    birds: &BirdsModel,
) -> Result<(Combination, StaticProblem), StudyError> {
    let problem = make_problem(model, spec, prepared, variant, body_weight)?;
    let row_of = |name: &str| {
        model
            .coordinate_index(name)
            .and_then(|k| prepared.rows.iter().position(|r| *r == k))
    };
    let mut c = Combination {
        posture: posture.name.clone(),
        variant: variant.name.clone(),
        max_vertical_grf_bw: None,
        speed_m_s: None,
        dimensionless_speed: None,
        weak_link: None,
        weak_link_coordinate: None,
        weak_link_by_activation: None,
        mean_extensor_activation: ExtensorActivation {
            hip: None,
            knee: None,
            ankle: None,
        },
        mtp_reserve_share: None,
        equilibrium_residual_nm: None,
        activations: BTreeMap::new(),
        below_one_bw: false,
        grf_com_offset_m: prepared.posture.offset,
        balance_value: prepared.posture.balance_value,
        midline_value: prepared.posture.midline_value,
        midline_offset_m: prepared.posture.midline_offset,
        hip_height_m: prepared.posture.hip_height.unwrap_or(spec.hip_height),
        extensor_definition: BTreeMap::new(),
        error: None,
        speed_note: None,
        speed_verified: false,
        bisection_grf_bw: None,
        coordinates: model
            .coordinates
            .iter()
            .zip(&prepared.posture.q)
            .map(|(c, v)| (c.name.clone(), *v))
            .collect(),
        replay: None,
    };
    let result = match max_load(&problem) {
        Ok(r) => r,
        Err(
            e @ (OptimizeError::Infeasible { .. }
            | OptimizeError::Unbounded
            | OptimizeError::Solver { .. }),
        ) => {
            c.error = Some(e.to_string());
            return Ok((c, problem));
        }
        Err(e) => return Err(StudyError::Spec(e.to_string())),
    };
    let lambda = result.load_factor;
    c.max_vertical_grf_bw = Some(lambda);
    if spec.bisection_cross_check {
        c.bisection_grf_bw = max_load_bisection_guided(&problem, BISECTION_TOLERANCE, lambda)
            .ok()
            .map(|b| b.load_factor);
    }
    c.below_one_bw = lambda < 1.0;
    let weak = &problem.coordinates[result.weak_link];
    c.weak_link_coordinate = Some(weak.clone());
    c.weak_link = model
        .joints
        .iter()
        .find(|j| j.coordinates.iter().any(|n| n == weak))
        .map(|j| j.name.clone());
    c.equilibrium_residual_nm = Some(result.solution.max_abs_residual);
    let a = &result.solution.activations;
    for (m, x) in problem.muscles.iter().zip(a) {
        c.activations.insert(m.clone(), *x);
    }
    let required = problem.required_generalised_force(result.qp_load_factor);
    for label in ["hip", "knee", "ankle"] {
        let how = if spec.extensor_muscles.contains_key(label) {
            "anatomical groups"
        } else if spec.extensor_joints.contains_key(label) {
            "sign of the required moment"
        } else {
            continue;
        };
        c.extensor_definition
            .insert(label.to_string(), how.to_string());
    }
    let extensor_mean = |label: &str| -> Option<f64> {
        if let Some(names) = spec.extensor_muscles.get(label) {
            let ext: Vec<f64> = problem
                .muscles
                .iter()
                .zip(a)
                .filter(|(m, _)| names.contains(m))
                .map(|(_, x)| *x)
                .collect();
            return (!ext.is_empty()).then(|| ext.iter().sum::<f64>() / ext.len() as f64);
        }
        let coord = spec.extensor_joints.get(label)?;
        let row = row_of(coord)?;
        let need = required[row];
        let ext: Vec<f64> = problem.moment_arms[row]
            .iter()
            .zip(a)
            .filter(|(r, _)| r.abs() > EXTENSOR_MOMENT_ARM && r.signum() == need.signum())
            .map(|(_, x)| *x)
            .collect();
        (!ext.is_empty()).then(|| ext.iter().sum::<f64>() / ext.len() as f64)
    };
    c.mean_extensor_activation = ExtensorActivation {
        hip: extensor_mean("hip"),
        knee: extensor_mean("knee"),
        ankle: extensor_mean("ankle"),
    };
    let e = &c.mean_extensor_activation;
    c.weak_link_by_activation = [("hip", e.hip), ("knee", e.knee), ("ankle", e.ankle)]
        .into_iter()
        .filter_map(|(j, a)| a.map(|a| (j, a)))
        // The first of equal activations (hip before knee before ankle) wins.
        .fold(None, |best: Option<(&str, f64)>, (j, a)| match best {
            Some((_, b)) if b >= a => best,
            _ => Some((j, a)),
        })
        .map(|(j, _)| j.to_string());
    if let Some(mtp) = &spec.mtp_coordinate {
        let name = format!("reserve_{mtp}");
        c.mtp_reserve_share = problem
            .reserves
            .iter()
            .position(|r| r.name == name)
            .and_then(|i| result.reserve_share[i]);
    }
    match birds.speed_from_peak_grf(
        lambda,
        model.bodies.iter().map(|b| b.mass).sum(),
        LimbSize::HipHeight(c.hip_height_m),
    ) {
        Ok(g) => {
            c.speed_m_s = Some(g.speed);
            c.dimensionless_speed = Some(g.dimensionless_speed);
            c.speed_verified = birds.checked_against_paper();
        }
        Err(e) => c.speed_note = Some(e.to_string()),
    }
    Ok((c, problem))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load_scene_source;
    use std::path::Path;

    /// The one-joint study with a closed-form λ* (its derivation is in the scene's header).
    const ONE_JOINT: &str = include_str!("../../../scenes/examples/one_joint/scene.rhai");

    #[test]
    fn prepared_postures_give_the_schedule_results_bit_for_bit() {
        let scene =
            load_scene_source(Path::new("one_joint.rhai"), Path::new("/none"), ONE_JOINT).unwrap();
        let spec = scene.study.as_ref().unwrap();
        let prepared = prepare_postures(&scene.model, spec).unwrap();
        let fast = solve_prepared(&scene.model, spec, &prepared).unwrap();
        let full = run_study(&scene.model, spec).unwrap();
        assert_eq!(fast, full);
        assert!(solve_prepared(&scene.model, spec, &[]).is_err());
    }

    #[test]
    fn one_joint_study_matches_the_closed_form() {
        let scene = load_scene_source(Path::new("s.rhai"), Path::new("/none"), ONE_JOINT).unwrap();
        let spec = scene.study.as_ref().unwrap();
        let r = run_study(&scene.model, spec).unwrap();
        let th = 30f64.to_radians();
        let (a, d) = (-0.05f64, 0.1f64);
        let ell = ((d * th.sin() - a).powi(2) + (d * th.cos()).powi(2)).sqrt();
        let arm = (a * d * th.cos() / ell).abs();
        let lam = 1000.0 * arm / (10.0 * 9.81 * 0.5 * th.sin());
        let c0 = &r.combinations[0];
        assert!(
            (c0.max_vertical_grf_bw.unwrap() - lam).abs() < 1e-6 * lam,
            "{c0:?} vs {lam}"
        );
        assert!((r.combinations[1].max_vertical_grf_bw.unwrap() - 2.0 * lam).abs() < 2e-6 * lam);
        // The bisection cross-check agrees with the LP to its bracket width.
        assert!((c0.bisection_grf_bw.unwrap() - lam).abs() < BISECTION_TOLERANCE);
        assert_eq!(c0.weak_link.as_deref(), Some("hip"));
        assert!((c0.activations["ext"] - 1.0).abs() < 1e-4);
        assert!((c0.mean_extensor_activation.hip.unwrap() - 1.0).abs() < 1e-4);
        assert_eq!(c0.mean_extensor_activation.knee, None);
        assert!(c0.equilibrium_residual_nm.unwrap() < 1e-8);
        assert_eq!(c0.below_one_bw, lam < 1.0);
        assert!(c0.speed_m_s.is_some() || c0.speed_note.is_some());
        assert_eq!(r.model.muscle_count, 1);
        assert_eq!(r.schema_version, RESULTS_SCHEMA_VERSION);
    }

    #[test]
    fn balance_moves_the_leg_under_the_com_and_the_problem_is_exposed() {
        // Trunk COM 0.1 m cranial of the hip: balanced when the foot is under it.
        let text = ONE_JOINT
            .replace(
                r#"body("trunk", #{ mass: 10.0, com: [0.0, 0.0, 0.0] });"#,
                r#"body("trunk", #{ mass: 10.0, com: [0.1, 0.0, 0.0] });"#,
            )
            .replace(
                r#"pose("bent", #{ deg: #{ hip_flexion: 30.0 } });"#,
                r#"pose("bent", #{ deg: #{ hip_flexion: 30.0 }, balance: "hip_flexion" });"#,
            );
        let scene = load_scene_source(Path::new("s.rhai"), Path::new("/none"), &text).unwrap();
        let spec = scene.study.as_ref().unwrap();
        let (problem, q) = combination_problem(&scene.model, spec, 0, 0).unwrap();
        let k = scene.model.coordinate_index("hip_flexion").unwrap();
        // 0.5 sin θ = 0.1.
        assert!((q[k] - (0.2f64).asin()).abs() < 1e-9, "{}", q[k]);
        assert_eq!(problem.n_coordinates(), 7);
        assert_eq!(problem.reserves.len(), 6);
        let r = run_study(&scene.model, spec).unwrap();
        assert!(r.combinations[0].grf_com_offset_m.abs() < 1e-9);
        assert!(
            (r.combinations[0].balance_value.unwrap() - 0.2f64.asin().to_degrees()).abs() < 1e-7
        );
    }

    #[test]
    fn spec_errors_name_what_is_wrong() {
        let load = |t: &str| load_scene_source(Path::new("s.rhai"), Path::new("/none"), t);
        let e = load(&ONE_JOINT.replace(r#"reserve(c);"#, r#"reserve(c, #{ bound: -1.0 });"#))
            .unwrap_err();
        assert!(
            e.to_string().contains("bound must be > 0")
                || format!("{:?}", e.problems()).contains("bound must be > 0")
        );
        let e = load(&ONE_JOINT.replace(
            r#"ground_contact(#{ body: "leg","#,
            r#"ground_contact(#{ body: "foot","#,
        ))
        .unwrap_err();
        assert!(format!("{:?}", e.problems()).contains("unknown body 'foot'"));
        let e = load(&ONE_JOINT.replace(r#"hip_flexion: 30.0 } });"#, r#"knee: 30.0 } });"#))
            .unwrap_err();
        assert!(format!("{:?}", e.problems()).contains("unknown coordinate 'knee'"));
        let e =
            load(&ONE_JOINT.replace(r#"#{ model: true }"#, r#"#{ model: true, fmax_bw: 2.0 }"#))
                .unwrap_err();
        assert!(format!("{:?}", e.problems()).contains("only one Fmax source"));
        let e = load(&ONE_JOINT.replace(r#"#{ ext: 2000.0 }"#, r#"#{ other: 2000.0 }"#)).unwrap();
        let err = run_study(&e.model, e.study.as_ref().unwrap()).unwrap_err();
        assert!(
            err.to_string().contains("no Fmax for muscle 'ext'"),
            "{err}"
        );
        let e = load(&ONE_JOINT.replace(
            "max_load_study(#{ hip_height: 0.5,",
            "max_load_study(#{ hip_height: 0.0,",
        ))
        .unwrap_err();
        assert!(format!("{:?}", e.problems()).contains("hip_height must be > 0"));
        let e = load(r#"import_osim("x.osim");"#).unwrap_err();
        assert!(format!("{:?}", e.problems()).contains("cannot import models"));
    }
}
