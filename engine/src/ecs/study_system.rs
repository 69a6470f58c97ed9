//! The maximal-load study as ticks: one tick of the schedule per posture × strength variant.
//!
//! [`run_study_in`] is the driver. It checks the spec ([`StudyContext::new`]), inserts a
//! [`StudyRun`] and, for each combination, a [`StudyCursor`], then ticks. Each tick runs the
//! stages in order:
//!
//! | stage | system | what it does |
//! |---|---|---|
//! | Kinematics | [`study_posture_system`] | solves the cursor's posture (values, couplers, balancing coordinate; once per posture) and prescribes it |
//! | Kinematics | `forward_kinematics_system` | body poses and pose partials |
//! | MusclePaths, MomentArms | `muscle_path_system`, `moment_arm_system` | paths and virtual-work moment arms |
//! | Loads | `loads_system` | gravity and a 1 BW vertical GRF as generalised forces per unit λ |
//! | StaticOptimisation | [`max_load_system`] | the maximal-load LP, the QP at λ*, the bisection cross-check and the speed ([`solve_combination`]) |
//! | StaticOptimisation | `static_optimisation_system` | when asked ([`StudyRun::activations_at`]), the QP at a fraction of λ* for the activations shown and replayed |
//! | Record | (plugins) | the recording, forward dynamics |
//!
//! The numerics are the pure functions of [`crate::optimize::study`]; the systems only move data
//! between them and the components.

use bevy_ecs::prelude::*;
use rayon::prelude::*;

use super::components::{
    Activation, CompiledPaths, CoordinateValue, GroundReactionForce, Kinematics, ModelResource,
    MomentArmSettings, MomentArms, MuscleIndex, PathHistory, PrescribedCoordinates,
};
use super::loads_system::{GeneralisedLoads, LoadCase, LoadFactor, StaticOptimisationResult};
use super::sim::{Sim, SimError};
use crate::model::Model;
use crate::optimize::max_load::max_load_bisection_guided;
use crate::optimize::problem::StaticProblem;
use crate::optimize::speed::BirdsModel;
use crate::optimize::study::BISECTION_TOLERANCE;
use crate::optimize::study::{
    Combination, PostureSolution, PreparedPosture, StudyContext, StudyError, StudyResults,
    StudySpec, VariantEstimates, fmax_of, resolve_strength, solve_combination, solve_posture,
    study_results,
};

/// The study being run (read-only during its ticks).
#[derive(Resource, Debug, Clone)]
pub struct StudyRun {
    /// The study, its strength variants resolved ([`resolve_strength`]).
    pub spec: StudySpec,
    /// The Fmax estimates behind the variants computed on the model.
    pub strength_estimates: Vec<VariantEstimates>,
    /// What its combinations share (contact body, equilibrium rows, body weight).
    pub context: StudyContext,
    /// The BIRDS speed model.
    pub birds: BirdsModel,
    /// When `Some(f)`, each solved combination's activations (the [`Activation`] components and
    /// [`StaticOptimisationResult`]) come from a static optimisation at f·λ* inserted as a
    /// [`LoadCase`] (what the recording shows and forward dynamics replays); when `None`, from
    /// the LP's own QP solution near λ*.
    pub activations_at: Option<f64>,
}

/// The combination the next tick solves: indices into the spec's postures and variants.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq)]
pub struct StudyCursor {
    /// Posture index.
    pub posture: usize,
    /// Strength-variant index.
    pub variant: usize,
}

/// The solved posture of the current tick, cached per posture index.
#[derive(Resource, Debug, Clone, PartialEq)]
pub struct StudyPosture {
    /// Posture index.
    pub posture: usize,
    /// Its solution.
    pub solution: PostureSolution,
}

/// What the last study tick produced: the combination, or the error that stopped the study.
#[derive(Resource, Debug, Clone, Default)]
pub struct StudyOutcome {
    /// The combination's results and its static problem.
    pub result: Option<Result<(Combination, StaticProblem), StudyError>>,
    /// The posture as the stages prepared it for the static optimisation (moment arms and
    /// loads), kept for [`prepare_postures`].
    pub prepared: Option<PreparedPosture>,
}

/// `MechanicsSystems::Kinematics`, before forward kinematics: prescribes the cursor's posture,
/// solving it when the posture index changed; resets the wrap history so every combination's
/// paths are evaluated from a fresh start (the result of a combination does not depend on the
/// order of the study). Clears the previous tick's loads and static-optimisation results.
#[allow(clippy::too_many_arguments)]
pub fn study_posture_system(
    mut commands: Commands,
    run: Res<StudyRun>,
    cursor: Res<StudyCursor>,
    model: Res<ModelResource>,
    kinematics: Res<Kinematics>,
    cached: Option<Res<StudyPosture>>,
    paths: Option<Res<CompiledPaths>>,
    mut outcome: ResMut<StudyOutcome>,
    mut values: Query<&mut CoordinateValue>,
) {
    outcome.result = None;
    commands.remove_resource::<LoadCase>();
    commands.remove_resource::<GroundReactionForce>();
    commands.remove_resource::<StaticOptimisationResult>();
    commands.remove_resource::<LoadFactor>();
    if let Some(paths) = paths {
        commands.insert_resource(PathHistory::fresh(&paths));
    }
    let solution = match cached.filter(|c| c.posture == cursor.posture) {
        Some(c) => c.solution.clone(),
        None => {
            let Some(posture) = run.spec.postures.get(cursor.posture) else {
                outcome.result = Some(Err(StudyError::Spec(format!(
                    "no posture {}",
                    cursor.posture
                ))));
                return;
            };
            match solve_posture(
                &model.0,
                &run.spec,
                &kinematics.tree,
                posture,
                run.context.contact,
            ) {
                Ok(s) => {
                    commands.insert_resource(StudyPosture {
                        posture: cursor.posture,
                        solution: s.clone(),
                    });
                    s
                }
                Err(e) => {
                    outcome.result = Some(Err(e));
                    return;
                }
            }
        }
    };
    for (entity, v) in kinematics.coordinates.iter().zip(&solution.q) {
        if let Ok(mut value) = values.get_mut(*entity) {
            value.0 = *v;
        }
    }
    commands.insert_resource(PrescribedCoordinates(solution.q));
}

/// `MechanicsSystems::StaticOptimisation`: the maximal load of the cursor's combination from
/// this tick's moment arms and generalised loads ([`solve_combination`]); writes the
/// [`StudyOutcome`], the GRF at λ*, the [`LoadFactor`], and either the activations of the LP's
/// QP or a [`LoadCase`] at [`StudyRun::activations_at`] × λ* for the static optimisation.
#[allow(clippy::too_many_arguments)]
pub fn max_load_system(
    mut commands: Commands,
    run: Res<StudyRun>,
    cursor: Res<StudyCursor>,
    model: Res<ModelResource>,
    posture: Option<Res<StudyPosture>>,
    loads: Option<Res<GeneralisedLoads>>,
    mut outcome: ResMut<StudyOutcome>,
    mut muscles: Query<(&MuscleIndex, &MomentArms, &mut Activation)>,
) {
    if outcome.result.is_some() {
        return; // the posture already failed
    }
    let model = &model.0;
    let (Some(posture), Some(loads)) = (posture.filter(|p| p.posture == cursor.posture), loads)
    else {
        outcome.result = Some(Err(StudyError::Spec(
            "the study tick ran without a posture or loads (are the kinematics and loads \
             plugins added?)"
                .into(),
        )));
        return;
    };
    let (Some(p), Some(variant)) = (
        run.spec.postures.get(cursor.posture),
        run.spec.variants.get(cursor.variant),
    ) else {
        outcome.result = Some(Err(StudyError::Spec(format!(
            "no combination {} × {}",
            cursor.posture, cursor.variant
        ))));
        return;
    };
    let rows = &run.context.rows;
    let mut moment_arms = vec![vec![0.0; model.muscles.len()]; rows.len()];
    for (index, arms, _) in &muscles {
        for (r, &k) in rows.iter().enumerate() {
            if let (Some(v), Some(row)) = (arms.virtual_work.get(k), moment_arms.get_mut(r))
                && let Some(slot) = row.get_mut(index.0)
            {
                *slot = *v;
            }
        }
    }
    let prepared = PreparedPosture {
        posture: posture.solution.clone(),
        rows: rows.clone(),
        moment_arms,
        tau_per_load: rows
            .iter()
            .map(|&k| loads.gravity[k] + loads.grf[k])
            .collect(),
        tau_fixed: rows.iter().map(|&k| loads.fixed[k]).collect(),
    };
    outcome.prepared = Some(prepared.clone());
    let result = solve_combination(
        model,
        &run.spec,
        &prepared,
        p,
        variant,
        run.context.body_weight,
        &run.birds,
    );
    if let Ok((c, _)) = &result {
        match c.max_vertical_grf_bw {
            Some(lambda) => {
                commands.insert_resource(GroundReactionForce {
                    point: loads.contact_point,
                    force: glam::DVec3::new(0.0, lambda * loads.body_weight, 0.0),
                });
                match run.activations_at {
                    Some(fraction) => match fmax_of(model, variant, run.context.body_weight) {
                        Ok(fmax) => commands.insert_resource(LoadCase {
                            contact_body: run.context.contact,
                            contact_point: run.spec.contact_point,
                            load_factor: fraction * lambda,
                            gravity: run.spec.gravity,
                            reserves: run.spec.reserves.clone(),
                            fmax: Some(fmax),
                        }),
                        Err(e) => {
                            outcome.result = Some(Err(e));
                            return;
                        }
                    },
                    None => {
                        commands.insert_resource(LoadFactor(lambda));
                        for (index, _, mut a) in &mut muscles {
                            a.0 = c
                                .activations
                                .get(&model.muscles[index.0].name)
                                .copied()
                                .unwrap_or(0.0);
                        }
                    }
                }
            }
            None => {
                for (_, _, mut a) in &mut muscles {
                    a.0 = 0.0;
                }
            }
        }
    }
    outcome.result = Some(result);
}

/// Runs `spec` on `model` in a fresh [`Sim`] (every stage plugin, no recording), one tick per
/// posture × variant. Combination-level failures are reported in the results, not as errors;
/// errors are for a spec that does not fit the model.
pub fn run_study(model: &Model, spec: &StudySpec) -> Result<StudyResults, StudyError> {
    let mut sim = study_sim(model)?;
    run_study_in(&mut sim, spec, None)
}

/// Every posture of `spec` as the schedule prepares it for the static optimisation (one tick per
/// posture, with the first strength variant): its solved coordinates, moment arms and loads.
/// [`crate::optimize::study::solve_prepared`] solves any strength variant on them without
/// ticking again, for sweeps whose samples change only strengths.
pub fn prepare_postures(
    model: &Model,
    spec: &StudySpec,
) -> Result<Vec<PreparedPosture>, StudyError> {
    if spec.variants.is_empty() {
        return Err(StudyError::Spec("the study has no strength variant".into()));
    }
    let mut sim = study_sim(model)?;
    begin(&mut sim, spec, None)?;
    let out = (|| {
        let mut v = Vec::with_capacity(spec.postures.len());
        for p in 0..spec.postures.len() {
            tick_combination(&mut sim, p, 0)?;
            let prepared = sim
                .world
                .resource_mut::<StudyOutcome>()
                .prepared
                .take()
                .ok_or_else(|| StudyError::Spec(format!("posture {p} was not prepared")))?;
            v.push(prepared);
        }
        Ok(v)
    })();
    end(&mut sim);
    out
}

/// The static problem of one combination (posture and variant indices into `spec`) and its
/// solved coordinates (rad or m, model order), from one tick of a fresh [`Sim`].
pub fn combination_problem(
    model: &Model,
    spec: &StudySpec,
    posture: usize,
    variant: usize,
) -> Result<(StaticProblem, Vec<f64>), StudyError> {
    if posture >= spec.postures.len() {
        return Err(StudyError::Spec(format!("no posture {posture}")));
    }
    if variant >= spec.variants.len() {
        return Err(StudyError::Spec(format!("no variant {variant}")));
    }
    let mut sim = study_sim(model)?;
    begin(&mut sim, spec, None)?;
    let (_, problem) = tick_combination(&mut sim, posture, variant)?;
    let q = sim
        .world
        .get_resource::<StudyPosture>()
        .map(|p| p.solution.q.clone())
        .unwrap_or_default();
    end(&mut sim);
    Ok((problem, q))
}

/// Runs `spec` through `sim`'s schedule (which must hold the model and the stage plugins): one
/// tick per posture × variant, posture-major, then the excursions. `activations_at`: see
/// [`StudyRun::activations_at`]. The study resources are removed afterwards, so later ticks
/// behave as before; the last combination's pose, paths and activations stay in the world.
///
/// The bisection cross-check (`spec.bisection_cross_check`) runs after the ticks, on each
/// combination's own problem across rayon's threads: the same function on the same problem as
/// inside the tick, so the same `bisection_grf_bw` for any thread count.
pub fn run_study_in(
    sim: &mut Sim,
    spec: &StudySpec,
    activations_at: Option<f64>,
) -> Result<StudyResults, StudyError> {
    let ticked = StudySpec {
        bisection_cross_check: false,
        ..spec.clone()
    };
    let model = begin(sim, &ticked, activations_at)?;
    let estimates = sim.world.resource::<StudyRun>().strength_estimates.clone();
    let n = spec.postures.len() * spec.variants.len();
    let (mut combinations, mut problems) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let outcome = (|| {
        for p in 0..spec.postures.len() {
            for v in 0..spec.variants.len() {
                let (c, problem) = tick_combination(sim, p, v)?;
                combinations.push(c);
                problems.push(problem);
            }
        }
        Ok(())
    })();
    end(sim);
    outcome?;
    if spec.bisection_cross_check {
        combinations
            .par_iter_mut()
            .zip(problems.par_iter())
            .for_each(|(c, problem)| {
                if let Some(lambda) = c.max_vertical_grf_bw {
                    c.bisection_grf_bw =
                        max_load_bisection_guided(problem, BISECTION_TOLERANCE, lambda)
                            .ok()
                            .map(|b| b.load_factor);
                }
            });
    }
    study_results(&model, spec, combinations, estimates)
}

/// A fresh simulation of `model` for a study.
fn study_sim(model: &Model) -> Result<Sim, StudyError> {
    Sim::from_model(model.clone()).map_err(|e: SimError| StudyError::Spec(e.to_string()))
}

/// Inserts the study's resources; returns the spawned model.
fn begin(
    sim: &mut Sim,
    spec: &StudySpec,
    activations_at: Option<f64>,
) -> Result<Model, StudyError> {
    let model = sim
        .world
        .get_resource::<ModelResource>()
        .map(|m| m.0.clone())
        .ok_or_else(|| StudyError::Spec("the simulation holds no model".into()))?;
    let tree = &sim.world.resource::<Kinematics>().tree;
    let context = StudyContext::new(&model, spec, tree)?;
    let (spec, strength_estimates) = resolve_strength(&model, spec)?;
    let birds = BirdsModel::bundled().map_err(|e| StudyError::Spec(e.to_string()))?;
    let settings = *sim.world.resource::<MomentArmSettings>();
    sim.world.insert_resource(SavedSettings(settings));
    // The study uses the virtual-work moment arms only; the −∂L/∂q cross-check is a diagnostic.
    sim.world.insert_resource(MomentArmSettings {
        geometric_cross_check: false,
        ..settings
    });
    sim.world.insert_resource(StudyRun {
        spec,
        strength_estimates,
        context,
        birds,
        activations_at,
    });
    sim.world.init_resource::<StudyOutcome>();
    Ok(model)
}

/// The moment-arm settings in force before the study, restored by [`end`].
#[derive(Resource, Debug, Clone, Copy)]
struct SavedSettings(MomentArmSettings);

/// One tick of combination (`posture`, `variant`).
fn tick_combination(
    sim: &mut Sim,
    posture: usize,
    variant: usize,
) -> Result<(Combination, StaticProblem), StudyError> {
    sim.world.insert_resource(StudyCursor { posture, variant });
    sim.tick();
    sim.world
        .resource_mut::<StudyOutcome>()
        .result
        .take()
        .unwrap_or_else(|| {
            Err(StudyError::Spec(
                "the study tick produced no result (is the static-optimisation plugin added?)"
                    .into(),
            ))
        })
}

/// Removes the study's resources and restores the moment-arm settings.
fn end(sim: &mut Sim) {
    let world = &mut sim.world;
    world.remove_resource::<StudyRun>();
    world.remove_resource::<StudyCursor>();
    world.remove_resource::<StudyPosture>();
    world.remove_resource::<StudyOutcome>();
    world.remove_resource::<PrescribedCoordinates>();
    if let Some(saved) = world.remove_resource::<SavedSettings>() {
        world.insert_resource(saved.0);
    }
}
