//! Moment arms of a motion, two ways (issue 3 point 5, issue 18 point 1): for every frame (in file
//! order, so OpenSim-mode wraps warm-start from the previous frame as in OpenSim), every selected
//! muscle and every coordinate it crosses, the MTU length L (m), the virtual-work moment arm
//! (the engine's, [`MusclePathResult::moment_arms`]) and the geometric moment arm −∂L/∂q by
//! central differences with step [`FD_STEP`] (as [`PathModel::geometric_moment_arm`]).
//!
//! The two agree for a path that is a smooth function of q. Where they differ by more than
//! [`DIFFERENCE_TOLERANCE`] the row gets a flag naming why, decided from the model and the two
//! perturbed paths: the wrap contact or a conditional point changed between q − h and q + h
//! ("wrap switch: …", "conditional point toggled"), the muscle has a moving path point that is a
//! function of the coordinate ("moving path point"), the coordinate is coupled ("coupled
//! coordinate": a dependent coordinate is reset by its coupler, so −∂L/∂q about it is 0), or none
//! of these ("unexplained").

use glam::DAffine3;

use super::path::{MusclePathResult, PathError, PathModel, WrapHistory};
use super::path_topology::{PathChange, PathStructure};
use crate::model::Model;

/// Central-difference step for −∂L/∂q (rad or m).
pub const FD_STEP: f64 = 1e-6;
/// Rows whose two moment arms differ by more than this (m, or dimensionless for translational
/// coordinates) are flagged.
pub const DIFFERENCE_TOLERANCE: f64 = 1e-6;
/// A (muscle, coordinate) pair whose moment arms stay within this (m) at every frame is left out
/// of the table unless the coordinate was asked for by name.
pub const ZERO_ARM: f64 = 1e-12;

/// What to tabulate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MomentArmSpec {
    /// Muscles by name (empty: all, in model order).
    pub muscles: Vec<String>,
    /// Coordinates by name (empty: every unlocked coordinate each muscle crosses). Named
    /// coordinates are tabulated for every selected muscle, locked or not.
    pub coordinates: Vec<String>,
}

/// One row: one frame, one muscle, one coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct MomentArmRow {
    /// Frame index (0-based, file order).
    pub frame: usize,
    /// Frame time, s.
    pub time: f64,
    /// Name of the muscle.
    pub muscle: String,
    /// Name of the coordinate the moment arm is about.
    pub coordinate: String,
    /// MTU length, m.
    pub length_m: f64,
    /// Virtual-work moment arm, m (dimensionless for a translational coordinate).
    pub moment_arm_m: f64,
    /// −∂L/∂q by central differences, same units.
    pub geometric_moment_arm_m: f64,
    /// Why the two moment arms differ by more than [`DIFFERENCE_TOLERANCE`]; empty when they
    /// agree.
    pub flag: String,
}

/// The table: rows frame by frame, within a frame by muscle then coordinate. Every frame has the
/// same (muscle, coordinate) pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct MomentArmTable {
    /// Every row, frame by frame.
    pub rows: Vec<MomentArmRow>,
    /// The (muscle, coordinate) names of the rows of one frame.
    pub pairs: Vec<(String, String)>,
    /// Frame times, s.
    pub times: Vec<f64>,
}

/// Why a table cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MomentArmError {
    /// The model's muscle paths cannot be compiled.
    #[error(transparent)]
    Path(#[from] PathError),
    /// A muscle or coordinate named in the spec is not in the model.
    #[error("unknown {what} '{name}'; the model's {what}s are: {known}")]
    Unknown {
        /// `"muscle"` or `"coordinate"`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The model's names of that kind, comma-separated.
        known: String,
    },
    /// `times` and `poses` have different lengths.
    #[error("{times} times for {poses} poses")]
    Mismatch {
        /// Number of times.
        times: usize,
        /// Number of poses.
        poses: usize,
    },
    /// A pose's coordinate vector is not as long as the model's coordinate list.
    #[error("pose {frame} has {got} coordinates, the model has {expected}")]
    PoseSize {
        /// Frame index (0-based).
        frame: usize,
        /// Length of the pose.
        got: usize,
        /// Number of model coordinates.
        expected: usize,
    },
    /// A selected muscle's length is NaN or infinite at a frame.
    #[error("muscle '{muscle}' has no finite length at frame {frame} (t = {time} s)")]
    NonFinite {
        /// Name of the muscle.
        muscle: String,
        /// Frame index (0-based).
        frame: usize,
        /// Frame time, s.
        time: f64,
    },
}

/// Looks up `names` (empty: `all`) in `known`, or names the unknown one.
fn select(
    what: &'static str,
    names: &[String],
    known: &[String],
    all: impl Fn(usize) -> bool,
) -> Result<Vec<usize>, MomentArmError> {
    if names.is_empty() {
        return Ok((0..known.len()).filter(|&i| all(i)).collect());
    }
    names
        .iter()
        .map(|n| {
            known
                .iter()
                .position(|k| k == n)
                .ok_or_else(|| MomentArmError::Unknown {
                    what,
                    name: n.clone(),
                    known: known.join(", "),
                })
        })
        .collect()
}

struct Cell {
    length: f64,
    arm: f64,
    geometric: f64,
    flag: String,
}

/// The moment-arm table of `model` over the poses `poses` (full coordinate vectors, rad or m) at
/// times `times` (s).
pub fn moment_arm_table(
    model: &Model,
    times: &[f64],
    poses: &[Vec<f64>],
    spec: &MomentArmSpec,
) -> Result<MomentArmTable, MomentArmError> {
    if times.len() != poses.len() {
        return Err(MomentArmError::Mismatch {
            times: times.len(),
            poses: poses.len(),
        });
    }
    let pm = PathModel::new(model)?;
    let structure = PathStructure::new(model, &pm);
    let muscle_names: Vec<String> = model.muscles.iter().map(|m| m.name.clone()).collect();
    let coord_names: Vec<String> = model.coordinates.iter().map(|c| c.name.clone()).collect();
    let muscles = select("muscle", &spec.muscles, &muscle_names, |_| true)?;
    let named = !spec.coordinates.is_empty();
    let coords = select("coordinate", &spec.coordinates, &coord_names, |k| {
        !model.coordinates[k].locked
    })?;
    // Candidate pairs: named coordinates always, otherwise those the muscle crosses.
    let candidates: Vec<(usize, usize)> = muscles
        .iter()
        .flat_map(|&i| coords.iter().map(move |&k| (i, k)))
        .filter(|&(i, k)| named || structure.crosses(i, k))
        .collect();
    let mut history = WrapHistory::new(&pm);
    let mut cells: Vec<Vec<Cell>> = Vec::with_capacity(poses.len());
    for (frame, (q, &time)) in poses.iter().zip(times).enumerate() {
        if q.len() != coord_names.len() {
            return Err(MomentArmError::PoseSize {
                frame,
                got: q.len(),
                expected: coord_names.len(),
            });
        }
        // The history the frame starts from: perturbed paths warm-start from it too.
        let before = history.clone();
        let results = pm.evaluate(q, &mut history);
        if let Some(&i) = muscles.iter().find(|&&i| !results[i].length.is_finite()) {
            return Err(MomentArmError::NonFinite {
                muscle: muscle_names[i].clone(),
                frame,
                time,
            });
        }
        let row: Vec<Cell> = candidates
            .iter()
            .map(|&(i, k)| {
                let geometric = pm.geometric_moment_arm(i, q, k, FD_STEP, &before);
                let arm = results[i].moment_arms[k];
                let flag = if (arm - geometric).abs() > DIFFERENCE_TOLERANCE {
                    let plus = perturbed(&pm, i, q, k, FD_STEP, &before);
                    let minus = perturbed(&pm, i, q, k, -FD_STEP, &before);
                    flag(&structure, i, k, (&minus.0, &minus.1), (&plus.0, &plus.1))
                } else {
                    String::new()
                };
                Cell {
                    length: results[i].length,
                    arm,
                    geometric,
                    flag,
                }
            })
            .collect();
        cells.push(row);
    }
    // Keep a pair when it was asked for by name or is nonzero at some frame.
    let keep: Vec<bool> = (0..candidates.len())
        .map(|c| {
            named
                || cells
                    .iter()
                    .any(|r| r[c].arm.abs() > ZERO_ARM || r[c].geometric.abs() > ZERO_ARM)
        })
        .collect();
    let pairs: Vec<(String, String)> = candidates
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(&(i, k), _)| (muscle_names[i].clone(), coord_names[k].clone()))
        .collect();
    let mut rows = Vec::with_capacity(pairs.len() * poses.len());
    for (frame, row) in cells.into_iter().enumerate() {
        for ((cell, &(i, k)), _) in row
            .into_iter()
            .zip(&candidates)
            .zip(&keep)
            .filter(|(_, k)| **k)
        {
            rows.push(MomentArmRow {
                frame,
                time: times[frame],
                muscle: muscle_names[i].clone(),
                coordinate: coord_names[k].clone(),
                length_m: cell.length,
                moment_arm_m: cell.arm,
                geometric_moment_arm_m: cell.geometric,
                flag: cell.flag,
            });
        }
    }
    Ok(MomentArmTable {
        rows,
        pairs,
        times: times.to_vec(),
    })
}

impl MomentArmTable {
    /// The table as CSV with the columns
    /// `frame,time,muscle,coordinate,length_m,moment_arm_m,geometric_moment_arm_m,flag`
    /// (numbers in shortest round-trip form; a flag containing a comma or quote is quoted).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::from(
            "frame,time,muscle,coordinate,length_m,moment_arm_m,geometric_moment_arm_m,flag\n",
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{},{:?},{},{},{:?},{:?},{:?},{}",
                r.frame,
                r.time,
                csv_field(&r.muscle),
                csv_field(&r.coordinate),
                r.length_m,
                r.moment_arm_m,
                r.geometric_moment_arm_m,
                csv_field(&r.flag)
            );
        }
        s
    }

    /// The table as storage columns: per frame, for every pair, `<muscle>/<coordinate>/length`,
    /// `…/moment_arm` and `…/geometric_moment_arm` (the names and rows to give an OpenSim
    /// `.sto` writer).
    pub fn storage_columns(&self) -> (Vec<String>, Vec<Vec<f64>>) {
        let columns = self
            .pairs
            .iter()
            .flat_map(|(m, c)| {
                ["length", "moment_arm", "geometric_moment_arm"].map(|q| format!("{m}/{c}/{q}"))
            })
            .collect();
        let n = self.pairs.len();
        let rows = (0..self.times.len())
            .map(|f| {
                self.rows[f * n..(f + 1) * n]
                    .iter()
                    .flat_map(|r| [r.length_m, r.moment_arm_m, r.geometric_moment_arm_m])
                    .collect()
            })
            .collect();
        (columns, rows)
    }
}

/// Muscle `i`'s path with coordinate `k` moved by `h` (dependents following their couplers),
/// warm-started from `history` (left unchanged), and the body poses it was evaluated at.
fn perturbed(
    pm: &PathModel,
    i: usize,
    q: &[f64],
    k: usize,
    h: f64,
    history: &WrapHistory,
) -> (MusclePathResult, Vec<DAffine3>) {
    let tree = pm.tree();
    let mut qh = q.to_vec();
    qh[k] += h;
    tree.apply_couplers(&mut qh);
    let poses = tree.poses(&qh);
    let partials = tree.pose_partials(&qh, &poses);
    let r = pm.evaluate_muscle(i, &qh, &poses, &partials, &mut history.clone());
    (r, poses)
}

/// The flag of a row whose two moment arms differ: the path change between q − h (`minus`) and
/// q + h (`plus`), else a moving point on the coordinate, else a coupled coordinate.
fn flag(
    structure: &PathStructure,
    i: usize,
    k: usize,
    minus: (&MusclePathResult, &[DAffine3]),
    plus: (&MusclePathResult, &[DAffine3]),
) -> String {
    let changes = structure.changes(
        i,
        &structure.topology(i, minus.0, minus.1),
        &structure.topology(i, plus.0, plus.1),
    );
    if !changes.is_empty() {
        changes
            .iter()
            .map(|c| match c {
                PathChange::ConditionalToggled(_) => c.to_string(),
                _ => format!("wrap switch: {c}"),
            })
            .collect::<Vec<_>>()
            .join("; ")
    } else if structure.has_moving_point_on(i, k) {
        "moving path point".to_string()
    } else if structure.is_coupled(k) {
        "coupled coordinate".to_string()
    } else {
        "unexplained".to_string()
    }
}

/// A CSV field, quoted when it holds a comma, quote or line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
#[path = "moment_arm_table_tests.rs"]
pub(crate) mod tests;
