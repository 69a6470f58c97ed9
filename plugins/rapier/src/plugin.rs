//! [`ForwardDynamicsPlugin`]: after static optimisation in every tick, replays the current
//! posture and solution in rapier and stores the initial accelerations (and, optionally, the
//! drift over a short replay) in the [`ForwardDynamics`] resource.

use bevy_ecs::prelude::*;
use glam::DVec3;
use paleomech_engine::ecs::{CompiledPaths, KinematicState, ModelResource};
use paleomech_engine::ecs::{LoadCase, MechanicsSystems, Plugin, Sim, StaticOptimisationResult};

use crate::{BuildOptions, HeldActuation, Replay, replay};

/// Settings and the last result of the forward-dynamics check.
#[derive(Resource, Debug, Clone, Default)]
pub struct ForwardDynamics {
    /// How the model is built in rapier for each replay.
    pub options: BuildOptions,
    /// Replay duration, s (0: only the initial accelerations, one step).
    pub duration: f64,
    /// The last replay, or why it could not run.
    pub last: Option<Result<Replay, String>>,
}

/// Adds the [`ForwardDynamics`] resource and its system to `MechanicsSystems::Record`.
#[derive(Debug, Clone, Default)]
pub struct ForwardDynamicsPlugin {
    /// How the model is built in rapier (copied into [`ForwardDynamics`]).
    pub options: BuildOptions,
    /// Replay duration, s (e.g. 0.05 for `drift_deg_after_50ms`).
    pub duration: f64,
}

impl Plugin for ForwardDynamicsPlugin {
    fn build(&self, sim: &mut Sim) {
        sim.world.insert_resource(ForwardDynamics {
            options: self.options,
            duration: self.duration,
            last: None,
        });
        sim.schedule.add_systems(
            forward_dynamics_system
                .in_set(MechanicsSystems::ForwardDynamics)
                .run_if(resource_exists::<ModelResource>),
        );
    }
}

fn forward_dynamics_system(
    model: Res<ModelResource>,
    state: Res<KinematicState>,
    case: Option<Res<LoadCase>>,
    so: Option<Res<StaticOptimisationResult>>,
    paths: Option<Res<CompiledPaths>>,
    mut fd: ResMut<ForwardDynamics>,
) {
    let (Some(case), Some(so), Some(_paths)) = (case, so, paths) else {
        return;
    };
    let Some(solution) = &so.solution else {
        fd.last = Some(Err(so
            .error
            .clone()
            .unwrap_or_else(|| "no static-optimisation solution".into())));
        return;
    };
    let model = &model.0;
    // The problem's reserves are the case's reserves on free coordinates, in order.
    let dependent: Vec<usize> = model
        .couplers
        .iter()
        .filter_map(|c| model.coordinate_index(&c.dependent))
        .collect();
    let reserves: Vec<(usize, f64)> = case
        .reserves
        .iter()
        .filter_map(|r| model.coordinate_index(&r.coordinate))
        .filter(|k| !model.coordinates[*k].locked && !dependent.contains(k))
        .zip(&solution.reserve_forces)
        .map(|(k, t)| (k, *t))
        .collect();
    let body_weight = model.total_mass() * case.gravity;
    let actuation = HeldActuation {
        gravity: DVec3::new(0.0, -case.load_factor * case.gravity, 0.0),
        grf: Some((
            case.contact_body,
            case.contact_point,
            DVec3::new(0.0, case.load_factor * body_weight, 0.0),
        )),
        muscle_forces: solution.muscle_forces.clone(),
        reserves,
    };
    let result = replay(model, &state.q, &actuation, fd.duration, &fd.options);
    fd.last = Some(result.map_err(|e| e.to_string()));
}
