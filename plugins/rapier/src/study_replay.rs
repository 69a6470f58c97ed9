//! The forward-dynamics check of every study combination (rapier's [`ForwardDynamicsPlugin`] in
//! the schedule): the static-optimisation solution at 80% of λ* is replayed from rest with activations, reserves, gravity and the GRF
//! held; its initial generalised accelerations and its drift after 50 ms go into `results.json`,
//! and its trajectory is returned for the recording (the CLI's `record` module draws it).

use crate::BuildOptions;
use crate::plugin::{ForwardDynamics, ForwardDynamicsPlugin};
use paleomech_engine::ecs::{LoadCase, PrescribedCoordinates, Sim};
use paleomech_engine::model::Model;
use paleomech_engine::optimize::fmax_from_results;
use paleomech_engine::optimize::{
    Combination, ReplayCheck, StudyResults, StudySpec, VariantEstimates,
};
use rayon::prelude::*;

/// Fraction of λ* replayed (issue: the SO solution at 80% of λ*).
const REPLAY_LOAD_FRACTION: f64 = 0.8;
/// Replay duration (s) and time step (s).
const DURATION: f64 = 0.05;
const DT: f64 = 5e-4;

/// Replayed model coordinates over time: (t in s, coordinates in rad or m) at t = 0 and after
/// every step.
pub type Trajectory = Vec<(f64, Vec<f64>)>;

/// The forward-dynamics replay of one study combination, for the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct CombinationReplay {
    /// Posture name.
    pub posture: String,
    /// Strength-variant name.
    pub variant: String,
    /// The replayed coordinates (model order).
    pub trajectory: Trajectory,
}

/// Fills `replay` of every solved combination and returns the replayed trajectories (in the
/// order of `results.combinations`); a combination whose replay fails keeps `None`, has no
/// trajectory, and a warning is printed (the maximal-load result itself does not depend on it).
///
/// Each replay is one tick of its own simulation with the [`ForwardDynamicsPlugin`]: the
/// combination's solved coordinates are prescribed, a [`LoadCase`] at 80% of λ* with the
/// variant's Fmax makes the static-optimisation stage solve the activations, and the
/// forward-dynamics stage replays them in rapier. A fresh simulation per combination makes each
/// replay independent of the others (no wrap history carried from the previous combination), so
/// the combinations run in parallel on rayon's threads with the same result for any thread count.
pub fn replay_study(
    model: &Model,
    spec: &StudySpec,
    results: &mut StudyResults,
) -> Vec<CombinationReplay> {
    if let Err(e) = Sim::from_model(model.clone()) {
        eprintln!("warning: forward-dynamics replays not run: {e}");
        return Vec::new();
    }
    let estimates = results.strength_estimates.clone();
    let outcomes: Vec<Option<Result<(ReplayCheck, Trajectory), String>>> = results
        .combinations
        .par_iter()
        .map(|c| {
            let lambda = c.max_vertical_grf_bw?;
            Some(replay_one(model, spec, &estimates, c, lambda))
        })
        .collect();
    let mut replays = Vec::new();
    for (c, outcome) in results.combinations.iter_mut().zip(outcomes) {
        match outcome {
            None => {}
            Some(Ok((check, trajectory))) => {
                c.replay = Some(check);
                replays.push(CombinationReplay {
                    posture: c.posture.clone(),
                    variant: c.variant.clone(),
                    trajectory,
                });
            }
            Some(Err(e)) => eprintln!(
                "warning: forward-dynamics replay of {}/{} not run: {e}",
                c.posture, c.variant
            ),
        }
    }
    replays
}

/// The replay of one solved combination at 80% of its λ* (`lambda`, body weights), in a fresh
/// simulation of `model`.
fn replay_one(
    model: &Model,
    spec: &StudySpec,
    estimates: &[VariantEstimates],
    c: &Combination,
    lambda: f64,
) -> Result<(ReplayCheck, Trajectory), String> {
    let mut sim = Sim::from_model(model.clone()).map_err(|e| e.to_string())?;
    sim.add_plugin(ForwardDynamicsPlugin {
        options: BuildOptions {
            dt: DT,
            ..BuildOptions::default()
        },
        duration: DURATION,
    });
    let body_weight = model.total_mass() * spec.gravity;
    let variant = spec
        .variants
        .iter()
        .find(|v| v.name == c.variant)
        .ok_or_else(|| format!("no strength variant '{}'", c.variant))?;
    let contact = model
        .body_index(&spec.contact_body)
        .ok_or_else(|| format!("no body '{}'", spec.contact_body))?;
    let q: Vec<f64> = model
        .coordinates
        .iter()
        .map(|k| c.coordinates.get(&k.name).copied())
        .collect::<Option<_>>()
        .ok_or("the combination does not give every coordinate")?;
    let load = REPLAY_LOAD_FRACTION * lambda;
    sim.world.insert_resource(PrescribedCoordinates(q));
    sim.world.insert_resource(LoadCase {
        contact_body: contact,
        contact_point: spec.contact_point,
        load_factor: load,
        gravity: spec.gravity,
        reserves: spec.reserves.clone(),
        fmax: Some(
            fmax_from_results(model, variant, body_weight, estimates).map_err(|e| e.to_string())?,
        ),
    });
    sim.tick();
    let r = sim
        .world
        .resource_mut::<ForwardDynamics>()
        .last
        .take()
        .ok_or("the forward-dynamics stage did not run")??;
    let check = ReplayCheck {
        load_factor: load,
        initial_max_generalized_acceleration: r.initial.max_abs,
        max_acceleration_coordinate: r.initial.max_coordinate.clone(),
        drift_deg_after_50ms: r.max_rotational_drift_deg,
    };
    Ok((check, r.trajectory))
}
