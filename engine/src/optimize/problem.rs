//! The static-optimisation problem of Bishop et al. (2021, eqs 5–7) in plain matrices.
//!
//! A pose is reduced to n generalised coordinates (rows), m muscles (columns of the moment-arm
//! matrix) and k reserve/residual actuators that act on one coordinate each. Nothing here knows
//! about the ECS: the systems that gather moment arms and loads build a [`StaticProblem`] and the
//! solvers in [`super::static_opt`] and [`super::max_load`] consume it.
//!
//! # Sign convention (used by every solver in this module)
//! *Actuator generalised forces balance the external generalised forces.* On coordinate j
//!
//! ```text
//! Σ_i r_ji · a_i · Fmax_i  +  Σ_{reserves r on j} τ_r  =  −(tau_fixed_j + λ · tau_per_load_j)
//! ```
//!
//! where r_ji is the moment arm of muscle i about coordinate j (m, OpenSim sign r = −∂L/∂q, so a
//! positive r_ji·F turns coordinate j in its positive direction), a_i the activation, Fmax_i the
//! maximal isometric force (N), τ_r the reserve's generalised force (N·m for a rotational
//! coordinate, N for a translational one), `tau_fixed` the external generalised forces that do
//! not scale with the load factor λ and `tau_per_load` those that do (gravity and ground reaction
//! force per unit λ: Bishop et al. scale the vertical GRF *and* gravity by the same factor).
//! In the 1-DOF oracle of docs/algorithms.md §A10 a required muscle moment M is therefore
//! `tau_fixed = [-M]`.

use thiserror::Error;

/// What went wrong when a [`StaticProblem`] was checked or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptimizeError {
    /// Two inputs that must agree in size do not.
    #[error(
        "dimension mismatch: {what} (expected {expected}, got {got}); make every per-coordinate vector n long and every moment-arm row m long"
    )]
    Dimension {
        /// Which input has the wrong length.
        what: String,
        /// Length it must have.
        expected: usize,
        /// Length it has.
        got: usize,
    },
    /// A number is NaN or infinite where a finite value is required.
    #[error("{what} is not finite ({value}); check the stage that produced it")]
    NotFinite {
        /// Which quantity, naming the muscle/coordinate/reserve.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A number is outside its allowed range.
    #[error("{what} = {value} is invalid: {requirement}")]
    OutOfRange {
        /// Which quantity, naming the muscle/coordinate/reserve.
        what: String,
        /// The offending value.
        value: f64,
        /// What it must satisfy.
        requirement: String,
    },
    /// A reserve refers to a coordinate that does not exist.
    #[error(
        "reserve '{reserve}' acts on coordinate index {index} but the problem has only {n} coordinates"
    )]
    BadCoordinateIndex {
        /// Reserve name.
        reserve: String,
        /// Its coordinate index.
        index: usize,
        /// Number of coordinates.
        n: usize,
    },
    /// The equilibrium cannot be satisfied within the bounds; each entry names a coordinate and
    /// the generalised force (N·m or N) that the actuators cannot supply.
    #[error("static equilibrium is infeasible at load factor {load_factor}: {}", describe_shortfalls(.shortfalls))]
    Infeasible {
        /// The load factor λ at which the problem was posed.
        load_factor: f64,
        /// Coordinates that cannot be balanced, from the phase-1 LP (see `static_opt`).
        shortfalls: Vec<Shortfall>,
    },
    /// The maximal load factor is unbounded: no bounded actuator limits the load.
    #[error(
        "the maximal load factor is unbounded: every loaded coordinate has an unbounded reserve or no load; bound the reserves or check tau_per_load"
    )]
    Unbounded,
    /// The conic solver failed for a reason other than infeasibility.
    #[error(
        "the solver (clarabel) stopped with status {status} while {stage}; the problem may be badly scaled (moment arms in m, forces in N)"
    )]
    Solver {
        /// Clarabel status as text.
        status: String,
        /// What was being solved.
        stage: String,
    },
}

/// One coordinate that cannot be balanced, with the missing generalised force.
#[derive(Debug, Clone, PartialEq)]
pub struct Shortfall {
    /// Coordinate index (row of the problem).
    pub coordinate_index: usize,
    /// Coordinate name.
    pub coordinate: String,
    /// Generalised force (N·m for rotational, N for translational coordinates) that would have to
    /// be *added to the actuators' side* of the equilibrium to balance this coordinate; its sign
    /// is the direction (in the coordinate's positive sense) in which the actuators fall short.
    pub missing: f64,
}

fn describe_shortfalls(s: &[Shortfall]) -> String {
    if s.is_empty() {
        return "no single coordinate could be identified (numerical trouble)".to_string();
    }
    s.iter()
        .map(|x| {
            format!(
                "coordinate '{}' (index {}) lacks {:.6} N·m",
                x.coordinate, x.coordinate_index, x.missing
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A reserve (OpenSim CoordinateActuator) or residual actuator on one coordinate.
///
/// It delivers τ = x · `optimal_force` with control x, costs `cost_weight`·x² (OpenSim: weight 1,
/// i.e. (τ/optimal_force)²), and `bound` limits |τ| (None = unbounded, like OpenSim's default
/// ±∞ controls). docs/algorithms.md §A10: a limit can be encoded as optimal_force = limit with
/// |x| ≤ 1, or optimal_force = 1 with |x| ≤ limit — same feasible set, different optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Reserve {
    /// Name used in reports and error messages.
    pub name: String,
    /// Index of the coordinate (row) it acts on.
    pub coordinate: usize,
    /// Generalised force per unit control (N·m or N), > 0.
    pub optimal_force: f64,
    /// Maximal |τ| (N·m or N); `None` = unbounded.
    pub bound: Option<f64>,
    /// Weight of x² in the objective (dimensionless, ≥ 0; 1 = OpenSim).
    pub cost_weight: f64,
}

/// Bounds on muscle activations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivationBounds {
    /// Lower bound (0 in Bishop et al.; OpenSim Millard/Thelen use 0.01).
    pub min: f64,
    /// Upper bound (1).
    pub max: f64,
}

impl ActivationBounds {
    /// 0 ≤ a ≤ 1 (Bishop et al. 2021, eq. 7 with a ∈ [0, 1]).
    pub const UNIT: Self = Self { min: 0.0, max: 1.0 };
    /// 0.01 ≤ a ≤ 1 (OpenSim Millard2012/Thelen2003 `minimum_activation`).
    pub const OPENSIM: Self = Self {
        min: 0.01,
        max: 1.0,
    };
}

impl Default for ActivationBounds {
    fn default() -> Self {
        Self::UNIT
    }
}

/// The static problem at one pose (see the module docs for the sign convention).
#[derive(Debug, Clone, PartialEq)]
pub struct StaticProblem {
    /// Coordinate names, n of them (rows).
    pub coordinates: Vec<String>,
    /// Muscle names, m of them (columns).
    pub muscles: Vec<String>,
    /// Moment arms r_ji (m; N for translational coordinates per N of tension is dimensionless),
    /// `moment_arms[j][i]` = muscle i about coordinate j; n rows of m entries.
    pub moment_arms: Vec<Vec<f64>>,
    /// Maximal isometric force of each muscle (N), > 0.
    pub fmax: Vec<f64>,
    /// Reserve and residual actuators.
    pub reserves: Vec<Reserve>,
    /// External generalised forces not scaled by λ (N·m or N), n entries.
    pub tau_fixed: Vec<f64>,
    /// External generalised forces per unit load factor λ (gravity + GRF at 1 BW), n entries.
    pub tau_per_load: Vec<f64>,
    /// Activation bounds of every muscle.
    pub activation_bounds: ActivationBounds,
}

impl StaticProblem {
    /// Number of coordinates n.
    pub fn n_coordinates(&self) -> usize {
        self.coordinates.len()
    }

    /// Number of muscles m.
    pub fn n_muscles(&self) -> usize {
        self.muscles.len()
    }

    /// Number of unknowns: m activations followed by k reserve controls.
    pub fn n_unknowns(&self) -> usize {
        self.muscles.len() + self.reserves.len()
    }

    /// Checks sizes, finiteness and ranges; every error names the muscle, coordinate or reserve.
    pub fn validate(&self) -> Result<(), OptimizeError> {
        let n = self.coordinates.len();
        let m = self.muscles.len();
        let dim = |what: &str, expected: usize, got: usize| {
            if expected != got {
                Err(OptimizeError::Dimension {
                    what: what.to_string(),
                    expected,
                    got,
                })
            } else {
                Ok(())
            }
        };
        if n == 0 {
            return Err(OptimizeError::Dimension {
                what: "number of coordinates (need at least one)".into(),
                expected: 1,
                got: 0,
            });
        }
        dim(
            "moment_arms rows (one per coordinate)",
            n,
            self.moment_arms.len(),
        )?;
        dim("fmax (one per muscle)", m, self.fmax.len())?;
        dim("tau_fixed (one per coordinate)", n, self.tau_fixed.len())?;
        dim(
            "tau_per_load (one per coordinate)",
            n,
            self.tau_per_load.len(),
        )?;
        // The messages are formatted only for a failing check.
        for (j, row) in self.moment_arms.iter().enumerate() {
            if row.len() != m {
                dim(
                    &format!(
                        "moment_arms row of coordinate '{}' (one per muscle)",
                        self.coordinates[j]
                    ),
                    m,
                    row.len(),
                )?;
            }
            for (i, &r) in row.iter().enumerate() {
                finite_with(r, || {
                    format!(
                        "moment arm of muscle '{}' about coordinate '{}'",
                        self.muscles[i], self.coordinates[j]
                    )
                })?;
            }
        }
        for (i, &f) in self.fmax.iter().enumerate() {
            let what = || format!("Fmax of muscle '{}'", self.muscles[i]);
            finite_with(f, what)?;
            if f <= 0.0 {
                return Err(OptimizeError::OutOfRange {
                    what: what(),
                    value: f,
                    requirement: "must be > 0 N; remove the muscle or give it a strength".into(),
                });
            }
        }
        for j in 0..n {
            finite_with(self.tau_fixed[j], || {
                format!("tau_fixed of coordinate '{}'", self.coordinates[j])
            })?;
            finite_with(self.tau_per_load[j], || {
                format!("tau_per_load of coordinate '{}'", self.coordinates[j])
            })?;
        }
        for r in &self.reserves {
            if r.coordinate >= n {
                return Err(OptimizeError::BadCoordinateIndex {
                    reserve: r.name.clone(),
                    index: r.coordinate,
                    n,
                });
            }
            let what = || format!("optimal_force of reserve '{}'", r.name);
            finite_with(r.optimal_force, what)?;
            if r.optimal_force <= 0.0 {
                return Err(OptimizeError::OutOfRange {
                    what: what(),
                    value: r.optimal_force,
                    requirement: "must be > 0".into(),
                });
            }
            let what = || format!("cost_weight of reserve '{}'", r.name);
            finite_with(r.cost_weight, what)?;
            if r.cost_weight < 0.0 {
                return Err(OptimizeError::OutOfRange {
                    what: what(),
                    value: r.cost_weight,
                    requirement: "must be ≥ 0".into(),
                });
            }
            if let Some(b) = r.bound {
                let what = || format!("bound of reserve '{}'", r.name);
                finite_with(b, what)?;
                if b < 0.0 {
                    return Err(OptimizeError::OutOfRange {
                        what: what(),
                        value: b,
                        requirement: "must be ≥ 0 (it limits |τ|); use None for unbounded".into(),
                    });
                }
            }
        }
        let ab = self.activation_bounds;
        finite("activation lower bound", ab.min)?;
        finite("activation upper bound", ab.max)?;
        if !(0.0..=1.0).contains(&ab.min) || !(0.0..=1.0).contains(&ab.max) || ab.min > ab.max {
            return Err(OptimizeError::OutOfRange {
                what: "activation bounds".into(),
                value: ab.min,
                requirement: format!("need 0 ≤ min ≤ max ≤ 1, got min {} max {}", ab.min, ab.max),
            });
        }
        Ok(())
    }

    /// Lower and upper bounds of every unknown (activations, then reserve controls x = τ/F_opt).
    pub(crate) fn unknown_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = vec![self.activation_bounds.min; self.muscles.len()];
        let mut hi = vec![self.activation_bounds.max; self.muscles.len()];
        for r in &self.reserves {
            match r.bound {
                Some(b) => {
                    lo.push(-b / r.optimal_force);
                    hi.push(b / r.optimal_force);
                }
                None => {
                    lo.push(f64::NEG_INFINITY);
                    hi.push(f64::INFINITY);
                }
            }
        }
        (lo, hi)
    }

    /// Equilibrium matrix A (n × (m+k), row-major): column i of a muscle is r_·i·Fmax_i, column
    /// of a reserve is optimal_force on its coordinate. A·x is the actuator generalised force.
    pub(crate) fn equilibrium_matrix(&self) -> Vec<Vec<f64>> {
        let n = self.coordinates.len();
        let m = self.muscles.len();
        let mut a = vec![vec![0.0; m + self.reserves.len()]; n];
        for (a_row, r_row) in a.iter_mut().zip(&self.moment_arms) {
            for ((a_ji, r_ji), f) in a_row.iter_mut().zip(r_row).zip(&self.fmax) {
                *a_ji = r_ji * f;
            }
        }
        for (r_idx, r) in self.reserves.iter().enumerate() {
            a[r.coordinate][m + r_idx] = r.optimal_force;
        }
        a
    }

    /// Right-hand side b(λ) = −(tau_fixed + λ·tau_per_load) (N·m or N per coordinate).
    pub fn required_generalised_force(&self, load_factor: f64) -> Vec<f64> {
        self.tau_fixed
            .iter()
            .zip(&self.tau_per_load)
            .map(|(f, p)| -(f + load_factor * p))
            .collect()
    }

    /// Equilibrium residual per coordinate (N·m or N) of activations `a` (m) and reserve
    /// generalised forces `tau_reserve` (k, N·m or N) at load factor λ:
    /// Σ r·a·Fmax + Σ τ_r + tau_fixed + λ·tau_per_load (0 at equilibrium).
    pub fn equilibrium_residual(
        &self,
        activations: &[f64],
        tau_reserve: &[f64],
        load_factor: f64,
    ) -> Result<Vec<f64>, OptimizeError> {
        if activations.len() != self.muscles.len() {
            return Err(OptimizeError::Dimension {
                what: "activations".into(),
                expected: self.muscles.len(),
                got: activations.len(),
            });
        }
        if tau_reserve.len() != self.reserves.len() {
            return Err(OptimizeError::Dimension {
                what: "reserve generalised forces".into(),
                expected: self.reserves.len(),
                got: tau_reserve.len(),
            });
        }
        let mut res: Vec<f64> = (0..self.coordinates.len())
            .map(|j| self.tau_fixed[j] + load_factor * self.tau_per_load[j])
            .collect();
        for (j, row) in self.moment_arms.iter().enumerate() {
            for (i, r) in row.iter().enumerate() {
                res[j] += r * activations[i] * self.fmax[i];
            }
        }
        for (r, t) in self.reserves.iter().zip(tau_reserve) {
            res[r.coordinate] += t;
        }
        Ok(res)
    }
}

/// [`finite`] with the name of the value formatted only when it is not finite.
fn finite_with(value: f64, what: impl FnOnce() -> String) -> Result<(), OptimizeError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(OptimizeError::NotFinite {
            what: what(),
            value,
        })
    }
}

pub(crate) fn finite(what: &str, value: f64) -> Result<(), OptimizeError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(OptimizeError::NotFinite {
            what: what.to_string(),
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_dof() -> StaticProblem {
        StaticProblem {
            coordinates: vec!["knee".into()],
            muscles: vec!["a".into(), "b".into()],
            moment_arms: vec![vec![0.05, -0.03]],
            fmax: vec![1000.0, 500.0],
            reserves: vec![],
            tau_fixed: vec![-40.0],
            tau_per_load: vec![0.0],
            activation_bounds: ActivationBounds::UNIT,
        }
    }

    #[test]
    fn validate_names_the_offender() {
        assert!(one_dof().validate().is_ok());
        let mut p = one_dof();
        p.fmax[1] = 0.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("'b'"), "{e}");
        let mut p = one_dof();
        p.moment_arms[0][0] = f64::NAN;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("'a'") && e.contains("'knee'"), "{e}");
        let mut p = one_dof();
        p.moment_arms[0].pop();
        assert!(matches!(p.validate(), Err(OptimizeError::Dimension { .. })));
        let mut p = one_dof();
        p.reserves.push(Reserve {
            name: "r".into(),
            coordinate: 3,
            optimal_force: 1.0,
            bound: None,
            cost_weight: 1.0,
        });
        assert!(matches!(
            p.validate(),
            Err(OptimizeError::BadCoordinateIndex { index: 3, .. })
        ));
        let mut p = one_dof();
        p.activation_bounds.min = 1.5;
        assert!(p.validate().is_err());
    }

    #[test]
    fn residual_follows_the_sign_convention() {
        let p = one_dof();
        // 0.8·1000·0.05 = 40 N·m balances tau_fixed = −40.
        let r = p.equilibrium_residual(&[0.8, 0.0], &[], 0.0).unwrap();
        assert!(r[0].abs() < 1e-12);
        assert_eq!(p.required_generalised_force(0.0), vec![40.0]);
    }
}
