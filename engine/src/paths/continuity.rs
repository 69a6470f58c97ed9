//! Continuity of muscle paths over each coordinate's range (issue 3 point 4, issue 18 point 6):
//! sweep one coordinate at a time from the low to the high end of its range in fixed steps, the
//! other coordinates at their defaults (one [`WrapHistory`] per sweep, carried in sweep order as
//! OpenSim's warm start is), and report every step where a muscle's length or moment arm jumps
//! or its path changes make-up.
//!
//! Between consecutive steps j−1 → j (coordinate values v, lengths L, moment arms r about the
//! swept coordinate):
//! - `jump_length_m` = |L_j − L_{j−1} + (v_j − v_{j−1})·(r_j + r_{j−1})/2|: the length change the
//!   moment arms do not explain (r = −∂L/∂q, trapezoidal rule), so a smooth path gives
//!   O(Δv³·L''') and a discontinuity its jump;
//! - `jump_moment_arm_m` = |r_j − r_{j−1}|.
//!
//! A step is reported when either exceeds the threshold or the path's make-up changed (see
//! [`PathChange`]); its reason names the changes, or "solver jump (same contacts and points)"
//! for a jump without any (a wrap algorithm that changed solution branch while touching the same
//! surfaces on the same side).

use std::collections::BTreeMap;

use crate::model::{CoordinateKind, Model};

use super::path::{PathError, PathModel, WrapHistory};
use super::path_topology::{PathStructure, PathTopology, join_changes};

/// The reason of a jump with no change in the path's make-up.
pub const SOLVER_JUMP: &str = "solver jump (same contacts and points)";

/// What to sweep and what counts as a jump.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuitySpec {
    /// Coordinates to sweep (empty: every unlocked coordinate that is not set by a coupler).
    pub coordinates: Vec<String>,
    /// Step of rotational coordinates, rad.
    pub step_rad: f64,
    /// Step of translational coordinates, m.
    pub step_m: f64,
    /// Jumps above this (m) are reported.
    pub threshold_m: f64,
}

impl Default for ContinuitySpec {
    /// 0.5° and 1 mm steps, 1 mm threshold (issue 18's defaults).
    fn default() -> Self {
        ContinuitySpec {
            coordinates: Vec::new(),
            step_rad: 0.5f64.to_radians(),
            step_m: 1e-3,
            threshold_m: 1e-3,
        }
    }
}

/// One reported step.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuityEvent {
    /// Name of the muscle whose path changed.
    pub muscle: String,
    /// Name of the swept coordinate.
    pub coordinate: String,
    /// The swept coordinate's value at the step after the change (rad or m).
    pub value: f64,
    /// Value at the step before (rad or m).
    pub previous_value: f64,
    /// Length change not explained by the moment arms, m.
    pub jump_length_m: f64,
    /// Moment-arm change, m.
    pub jump_moment_arm_m: f64,
    /// The path changes, `; `-separated, or [`SOLVER_JUMP`].
    pub reason: String,
    /// True when a jump exceeds the threshold (false: a jump-free change of make-up).
    pub is_jump: bool,
}

/// The sampled curves of one (muscle, coordinate) pair.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuityCurve {
    /// Name of the muscle.
    pub muscle: String,
    /// Name of the swept coordinate.
    pub coordinate: String,
    /// Whether the coordinate is rotational (values in rad) rather than translational (m).
    pub rotational: bool,
    /// Coordinate values, rad or m.
    pub values: Vec<f64>,
    /// Lengths, m.
    pub lengths: Vec<f64>,
    /// Moment arms about the swept coordinate, m.
    pub moment_arms: Vec<f64>,
    /// Largest jump_length_m or jump_moment_arm_m over the sweep, m.
    pub worst_jump_m: f64,
}

/// Everything a continuity sweep found.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuityReport {
    /// Reported steps, by coordinate (sweep order), then muscle (model order), then value.
    pub events: Vec<ContinuityEvent>,
    /// Every swept pair of a muscle and a coordinate it crosses.
    pub curves: Vec<ContinuityCurve>,
}

impl ContinuityReport {
    /// The `n` curves with the largest jumps (ties: model order).
    pub fn worst(&self, n: usize) -> Vec<&ContinuityCurve> {
        let mut v: Vec<&ContinuityCurve> = self.curves.iter().collect();
        v.sort_by(|a, b| b.worst_jump_m.total_cmp(&a.worst_jump_m));
        v.truncate(n);
        v
    }
}

/// Why a sweep cannot be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContinuityError {
    /// The model's muscle paths cannot be compiled.
    #[error(transparent)]
    Path(#[from] PathError),
    /// A coordinate named in the spec is not in the model.
    #[error("unknown coordinate '{name}'; the model's coordinates are: {known}")]
    UnknownCoordinate {
        /// The name asked for.
        name: String,
        /// The model's coordinate names, comma-separated.
        known: String,
    },
    /// A coordinate named in the spec is a coupler's dependent (its name, then the independent
    /// coordinate's).
    #[error("coordinate '{0}' is set by a coupler from '{1}': sweep '{1}' instead")]
    Dependent(String, String),
    /// A step or the threshold is not a positive finite number (the message says which).
    #[error("{0}")]
    BadSpec(String),
    /// A muscle's length is NaN or infinite at a swept value.
    #[error("muscle '{muscle}' has no finite length at {coordinate} = {value}")]
    NonFinite {
        /// Name of the muscle.
        muscle: String,
        /// Name of the swept coordinate.
        coordinate: String,
        /// The coordinate's value there (rad or m).
        value: f64,
    },
}

/// The values a sweep visits: lo, lo + step, … and hi.
fn sweep_values(range: [f64; 2], step: f64) -> Vec<f64> {
    let (lo, hi) = (range[0].min(range[1]), range[0].max(range[1]));
    let n = ((hi - lo) / step).floor() as usize;
    let mut v: Vec<f64> = (0..=n).map(|j| lo + j as f64 * step).collect();
    if hi - v[v.len() - 1] > 1e-12 * step.max(hi.abs()) {
        v.push(hi);
    }
    v
}

/// Sweeps `model`'s coordinates per `spec`.
pub fn continuity(
    model: &Model,
    spec: &ContinuitySpec,
) -> Result<ContinuityReport, ContinuityError> {
    for (name, v) in [("step_rad", spec.step_rad), ("step_m", spec.step_m)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ContinuityError::BadSpec(format!(
                "{name} must be a positive number, got {v}"
            )));
        }
    }
    if !(spec.threshold_m.is_finite() && spec.threshold_m > 0.0) {
        return Err(ContinuityError::BadSpec(format!(
            "threshold_m must be a positive length, got {}",
            spec.threshold_m
        )));
    }
    let pm = PathModel::new(model)?;
    let structure = PathStructure::new(model, &pm);
    let dependent: BTreeMap<&str, &str> = model
        .couplers
        .iter()
        .map(|c| (c.dependent.as_str(), c.independent.as_str()))
        .collect();
    let coords: Vec<usize> = if spec.coordinates.is_empty() {
        (0..model.coordinates.len())
            .filter(|&k| {
                let c = &model.coordinates[k];
                !c.locked && !dependent.contains_key(c.name.as_str())
            })
            .collect()
    } else {
        spec.coordinates
            .iter()
            .map(|n| {
                if let Some(ind) = dependent.get(n.as_str()) {
                    return Err(ContinuityError::Dependent(n.clone(), ind.to_string()));
                }
                model
                    .coordinate_index(n)
                    .ok_or_else(|| ContinuityError::UnknownCoordinate {
                        name: n.clone(),
                        known: model
                            .coordinates
                            .iter()
                            .map(|c| c.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            })
            .collect::<Result<_, _>>()?
    };
    let tree = pm.tree();
    let mut report = ContinuityReport {
        events: Vec::new(),
        curves: Vec::new(),
    };
    for k in coords {
        let c = &model.coordinates[k];
        let rotational = c.kind == CoordinateKind::Rotational;
        let values = sweep_values(
            c.range,
            if rotational {
                spec.step_rad
            } else {
                spec.step_m
            },
        );
        let muscles: Vec<usize> = (0..model.muscles.len())
            .filter(|&i| structure.crosses(i, k))
            .collect();
        if muscles.is_empty() {
            continue;
        }
        let mut history = WrapHistory::new(&pm);
        // Per muscle: lengths, moment arms and topologies along the sweep.
        let mut samples: Vec<(Vec<f64>, Vec<f64>, Vec<PathTopology>)> =
            vec![(Vec::new(), Vec::new(), Vec::new()); muscles.len()];
        for &v in &values {
            let mut q = model.default_coordinates();
            q[k] = v;
            tree.apply_couplers(&mut q);
            let poses = tree.poses(&q);
            let partials = tree.pose_partials(&q, &poses);
            for (s, &i) in samples.iter_mut().zip(&muscles) {
                let r = pm.evaluate_muscle(i, &q, &poses, &partials, &mut history);
                if !r.length.is_finite() {
                    return Err(ContinuityError::NonFinite {
                        muscle: model.muscles[i].name.clone(),
                        coordinate: c.name.clone(),
                        value: v,
                    });
                }
                s.0.push(r.length);
                s.1.push(r.moment_arms[k]);
                s.2.push(structure.topology(i, &r, &poses));
            }
        }
        for ((lengths, arms, topo), &i) in samples.into_iter().zip(&muscles) {
            let mut worst: f64 = 0.0;
            for j in 1..values.len() {
                let dv = values[j] - values[j - 1];
                let jump_l =
                    (lengths[j] - lengths[j - 1] + dv * (arms[j] + arms[j - 1]) / 2.0).abs();
                let jump_r = (arms[j] - arms[j - 1]).abs();
                worst = worst.max(jump_l).max(jump_r);
                let changes = structure.changes(i, &topo[j - 1], &topo[j]);
                let is_jump = jump_l > spec.threshold_m || jump_r > spec.threshold_m;
                if !is_jump && changes.is_empty() {
                    continue;
                }
                report.events.push(ContinuityEvent {
                    muscle: model.muscles[i].name.clone(),
                    coordinate: c.name.clone(),
                    value: values[j],
                    previous_value: values[j - 1],
                    jump_length_m: jump_l,
                    jump_moment_arm_m: jump_r,
                    reason: if changes.is_empty() {
                        SOLVER_JUMP.to_string()
                    } else {
                        join_changes(&changes)
                    },
                    is_jump,
                });
            }
            report.curves.push(ContinuityCurve {
                muscle: model.muscles[i].name.clone(),
                coordinate: c.name.clone(),
                rotational,
                values: values.clone(),
                lengths,
                moment_arms: arms,
                worst_jump_m: worst,
            });
        }
    }
    Ok(report)
}

impl ContinuityReport {
    /// `continuity.csv`: `muscle,coordinate,value_deg,jump_length_m,jump_moment_arm_m,reason`,
    /// one row per reported step (`value_deg` in degrees for rotational coordinates, metres for
    /// translational ones).
    pub fn to_csv(&self, model: &Model) -> String {
        use std::fmt::Write as _;
        let mut s =
            String::from("muscle,coordinate,value_deg,jump_length_m,jump_moment_arm_m,reason\n");
        for e in &self.events {
            let rotational = model
                .coordinates
                .iter()
                .find(|c| c.name == e.coordinate)
                .is_none_or(|c| c.kind == CoordinateKind::Rotational);
            let value = if rotational {
                e.value.to_degrees()
            } else {
                e.value
            };
            let _ = writeln!(
                s,
                "{},{},{:?},{:?},{:?},{}",
                super::moment_arm_table::csv_field(&e.muscle),
                super::moment_arm_table::csv_field(&e.coordinate),
                value,
                e.jump_length_m,
                e.jump_moment_arm_m,
                super::moment_arm_table::csv_field(&e.reason)
            );
        }
        s
    }
}

#[cfg(test)]
#[path = "continuity_tests.rs"]
mod tests;
