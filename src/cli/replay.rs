//! The forward-dynamics check of every study combination (rapier plugin): the static-optimisation
//! solution at 80% of λ* is replayed from rest with activations, reserves, gravity and the GRF
//! held; its initial generalised accelerations and its drift after 50 ms go into `results.json`,
//! and its trajectory is handed to the recording ([`super::record`]).

use paleomech_engine::model::Model;
use paleomech_engine::optimize::static_opt::{StaticOptOptions, solve_static};
use paleomech_engine::optimize::study::{
    ReplayCheck, StudyResults, StudySpec, combination_problem,
};
use paleomech_rapier::{BuildOptions, HeldActuation, replay};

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
pub fn replay_study(
    model: &Model,
    spec: &StudySpec,
    results: &mut StudyResults,
) -> Vec<CombinationReplay> {
    let options = BuildOptions {
        dt: DT,
        ..BuildOptions::default()
    };
    let mut replays = Vec::new();
    for c in &mut results.combinations {
        let Some(lambda) = c.max_vertical_grf_bw else {
            continue;
        };
        let (Some(p), Some(v)) = (
            spec.postures.iter().position(|p| p.name == c.posture),
            spec.variants.iter().position(|v| v.name == c.variant),
        ) else {
            continue;
        };
        let outcome = (|| -> Result<(ReplayCheck, Trajectory), String> {
            let (problem, q) = combination_problem(model, spec, p, v).map_err(|e| e.to_string())?;
            let load = REPLAY_LOAD_FRACTION * lambda;
            let sol = solve_static(&problem, load, &StaticOptOptions::default())
                .map_err(|e| e.to_string())?;
            let held = HeldActuation::from_solution(model, spec, &problem, &sol)
                .map_err(|e| e.to_string())?;
            let r = replay(model, &q, &held, DURATION, &options).map_err(|e| e.to_string())?;
            let check = ReplayCheck {
                load_factor: load,
                initial_max_generalized_acceleration: r.initial.max_abs,
                max_acceleration_coordinate: r.initial.max_coordinate.clone(),
                drift_deg_after_50ms: r.max_rotational_drift_deg,
            };
            Ok((check, r.trajectory))
        })();
        match outcome {
            Ok((check, trajectory)) => {
                c.replay = Some(check);
                replays.push(CombinationReplay {
                    posture: c.posture.clone(),
                    variant: c.variant.clone(),
                    trajectory,
                });
            }
            Err(e) => eprintln!(
                "warning: forward-dynamics replay of {}/{} not run: {e}",
                c.posture, c.variant
            ),
        }
    }
    replays
}
