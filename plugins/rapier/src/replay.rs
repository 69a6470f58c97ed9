//! Initial accelerations from rest and short forward replays with the actuation held.

use paleomech_engine::model::{CoordinateKind, Model};
use paleomech_engine::paths::PathModel;

use crate::build::{BuildOptions, RapierModel};
use crate::error::RapierError;
use crate::loads::{AppliedLoads, HeldActuation};

/// Initial accelerations of a replay from rest.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialAccelerations {
    /// Per model coordinate (rad/s² or m/s²; 0 for frozen coordinates).
    pub per_coordinate: Vec<f64>,
    /// max |per_coordinate|.
    pub max_abs: f64,
    /// Name of the coordinate with the largest |acceleration|.
    pub max_coordinate: String,
    /// max |generalised acceleration| in rapier's own multibody coordinates.
    pub rapier_max_abs: f64,
    /// Largest body-velocity misfit of the least-squares mapping, divided by dt.
    pub mapping_misfit: f64,
}

/// A short forward replay with the actuation held.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Generalised accelerations at t = 0, from rest.
    pub initial: InitialAccelerations,
    /// Duration simulated, s.
    pub duration: f64,
    /// Coordinate change q(T) − q(0) per model coordinate (rad or m).
    pub drift: Vec<f64>,
    /// Largest |drift| of a rotational coordinate, degrees.
    pub max_rotational_drift_deg: f64,
    /// Largest |drift| of a translational coordinate, m.
    pub max_translational_drift_m: f64,
    /// The replayed coordinates (model order, rad or m) at t = 0 and after every step: (t in s,
    /// q), e.g. to show the replay on a `replay_time` timeline.
    pub trajectory: Vec<(f64, Vec<f64>)>,
}

/// Initial accelerations (one step from rest) of `model` at `q` under `loads`.
pub fn initial_accelerations(
    model: &Model,
    q: &[f64],
    loads: &AppliedLoads,
    options: &BuildOptions,
) -> Result<InitialAccelerations, RapierError> {
    let mut rm = RapierModel::new(model, q, options)?;
    Ok(rm.initial_accelerations(model, loads))
}

impl RapierModel {
    /// Applies `loads`, steps once from the current (resting) state and returns the engine
    /// coordinate accelerations v/dt.
    pub fn initial_accelerations(
        &mut self,
        model: &Model,
        loads: &AppliedLoads,
    ) -> InitialAccelerations {
        self.set_loads(loads);
        self.step();
        let dt = self.world.integration_parameters.dt;
        let q = self.q0.clone();
        let (rates, misfit) = self.coordinate_rates(&q);
        let per_coordinate: Vec<f64> = rates.iter().map(|r| r / dt).collect();
        let (imax, max_abs) =
            per_coordinate
                .iter()
                .enumerate()
                .fold((0, 0.0_f64), |(i0, m), (i, a)| {
                    if a.abs() > m { (i, a.abs()) } else { (i0, m) }
                });
        InitialAccelerations {
            max_coordinate: model
                .coordinates
                .get(imax)
                .map(|c| c.name.clone())
                .unwrap_or_default(),
            per_coordinate,
            max_abs,
            rapier_max_abs: self.rapier_max_acceleration(),
            mapping_misfit: misfit / dt,
        }
    }
}

/// Builds `model` at `q` in rapier, holds `actuation` (loads recomputed at the current engine
/// coordinates every step, which are integrated from rapier's body velocities) and steps for
/// `duration` seconds.
pub fn replay(
    model: &Model,
    q: &[f64],
    actuation: &HeldActuation,
    duration: f64,
    options: &BuildOptions,
) -> Result<Replay, RapierError> {
    let paths = PathModel::new(model)?;
    let mut rm = RapierModel::new(model, q, options)?;
    let mut qc = rm.q0.clone();
    let initial = rm.initial_accelerations(model, &actuation.loads(model, &paths, &qc));
    let dt = rm.world.integration_parameters.dt;
    let steps = (duration / dt).round().max(1.0) as usize;
    let mut trajectory = Vec::with_capacity(steps + 1);
    trajectory.push((0.0, qc.clone()));
    for s in 0..steps {
        if s > 0 {
            rm.set_loads(&actuation.loads(model, &paths, &qc));
            rm.step();
        }
        let (rates, _) = rm.coordinate_rates(&qc);
        for (qk, r) in qc.iter_mut().zip(rates) {
            *qk += r * dt;
        }
        trajectory.push(((s + 1) as f64 * dt, qc.clone()));
    }
    let drift: Vec<f64> = qc.iter().zip(&rm.q0).map(|(a, b)| a - b).collect();
    let max_of = |kind: CoordinateKind| {
        drift
            .iter()
            .zip(&model.coordinates)
            .filter(|(_, c)| c.kind == kind)
            .fold(0.0_f64, |m, (d, _)| m.max(d.abs()))
    };
    Ok(Replay {
        initial,
        duration: steps as f64 * dt,
        max_rotational_drift_deg: max_of(CoordinateKind::Rotational).to_degrees(),
        max_translational_drift_m: max_of(CoordinateKind::Translational),
        drift,
        trajectory,
    })
}
