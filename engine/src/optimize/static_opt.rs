//! Static optimisation at a given load factor (Bishop et al. 2021, eqs 5–7; OpenSim
//! StaticOptimization in its static, rigid-tendon, F = a·Fmax form; docs/algorithms.md §A10).
//!
//! Problem (sign convention of [`super::problem`]):
//!
//! ```text
//! minimise   Σ_i a_i^p + Σ_r w_r · x_r²              (x_r = τ_r / optimal_force_r)
//! subject to Σ_i r_ji a_i Fmax_i + Σ_{r on j} x_r F_opt,r = −(tau_fixed_j + λ tau_per_load_j)
//!            a_min ≤ a_i ≤ a_max,   |x_r F_opt,r| ≤ bound_r
//! ```
//!
//! * p = 2 (the paper, OpenSim default): a strictly convex QP (every reserve weight > 0), solved
//!   exactly by Goldfarb and Idnani's dual active-set method ([`super::box_qp`]), whose answer
//!   is checked; when it declines (infeasible problem, a zero reserve weight) clarabel solves it.
//! * p = 1: an LP (activations are non-negative so Σ|a| = Σ a); the optimum may be non-unique and
//!   the interior-point solver then returns a point inside the optimal face.
//! * p > 1, p ≠ 2: exact conic reformulation a_i^p ≤ s_i ⇔ (s_i, 1, a_i) in the 3-D power cone
//!   with α = 1/p (s^α·1^(1−α) ≥ |a|), minimising Σ s_i. p < 1 is rejected (non-convex).
//!
//! The solver's answer is not trusted: it is clipped to the bounds and then *polished* by a
//! bound-aware minimum-norm Newton correction of the equality constraints (variables close to a
//! bound move proportionally less), after which the residual per coordinate is recomputed from
//! the returned activations and reserve forces. When the problem is infeasible, a phase-1 LP
//! (minimise Σ_j |slack_j| subject to equilibrium + slack and the bounds) names the coordinates
//! that cannot be balanced and the missing generalised force; the 1-norm is unweighted, so
//! rotational (N·m) and translational (N) coordinates are mixed as plain numbers.
//!
//! Clarabel runs with tolerances 1e-11 first and, if it neither converges nor certifies
//! infeasibility, once more with its 1e-8 defaults. A solution is returned only when its
//! polished residual is at most [`EQUILIBRIUM_TOLERANCE`]·max(1, |b|∞) (N·m or N), b being the
//! required generalised force; `converged` says whether clarabel itself reported success.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

use super::box_qp::solve_box_qp;
use super::problem::{OptimizeError, Shortfall, StaticProblem, finite};

/// Options of [`solve_static`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOptOptions {
    /// Exponent p of Σ a_i^p (OpenSim `activation_exponent`, default 2); must be ≥ 1.
    pub activation_exponent: f64,
}

impl Default for StaticOptOptions {
    fn default() -> Self {
        Self {
            activation_exponent: 2.0,
        }
    }
}

/// Result of one static optimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Load factor λ at which the problem was solved (BW when tau_per_load is per body weight).
    pub load_factor: f64,
    /// Muscle activations a_i (dimensionless, within the activation bounds).
    pub activations: Vec<f64>,
    /// Muscle forces a_i·Fmax_i (N).
    pub muscle_forces: Vec<f64>,
    /// Reserve controls x_r = τ_r / optimal_force_r (dimensionless).
    pub reserve_controls: Vec<f64>,
    /// Reserve generalised forces τ_r (N·m or N).
    pub reserve_forces: Vec<f64>,
    /// Equilibrium residual per coordinate (N·m or N), recomputed from the solution:
    /// Σ r a Fmax + Σ τ_r + tau_fixed + λ·tau_per_load.
    pub residual: Vec<f64>,
    /// max_j |residual_j| (N·m or N).
    pub max_abs_residual: f64,
    /// Objective Σ a^p + Σ w x², recomputed from the returned solution.
    pub objective: f64,
    /// The muscle part Σ a^p of the objective.
    pub activation_cost: f64,
    /// The reserve part Σ w x² of the objective.
    pub reserve_cost: f64,
    /// Status of the main solve (text): [`EXACT_QP_STATUS`] for the exact p = 2 solver, else
    /// clarabel's status.
    pub solver_status: String,
    /// True for the exact solver and when clarabel reported Solved/AlmostSolved. False means it stopped early
    /// (e.g. InsufficientProgress near a degenerate load) and the returned point is its last
    /// iterate, polished: equilibrium and bounds hold to tolerance, optimality only approximately.
    pub converged: bool,
    /// Iterations of the main solve (Newton or interior-point).
    pub iterations: u32,
}

/// `solver_status` of a solution from the exact p = 2 solver ([`super::box_qp`]).
pub const EXACT_QP_STATUS: &str = "Solved (exact dual active set)";

/// Residual (N·m or N) below which an equality is considered satisfied after polishing.
pub const EQUILIBRIUM_TOLERANCE: f64 = 1e-8;

/// Solves the static optimisation at load factor λ = `load_factor`.
///
/// Returns the solution, or [`OptimizeError::Infeasible`] naming the coordinates that cannot be
/// balanced and by how much, or another [`OptimizeError`] for bad input / solver failure.
pub fn solve_static(
    problem: &StaticProblem,
    load_factor: f64,
    options: &StaticOptOptions,
) -> Result<StaticSolution, OptimizeError> {
    problem.validate()?;
    finite("load factor", load_factor)?;
    let p = options.activation_exponent;
    finite("activation exponent", p)?;
    if p < 1.0 {
        return Err(OptimizeError::OutOfRange {
            what: "activation exponent".into(),
            value: p,
            requirement: "must be ≥ 1 (Σ a^p is non-convex below 1)".into(),
        });
    }
    let m = problem.n_muscles();
    let k = problem.reserves.len();
    let nx = m + k;
    let a_eq = problem.equilibrium_matrix();
    let b_eq = problem.required_generalised_force(load_factor);
    let (lo, hi) = problem.unknown_bounds();

    let power = (p - 2.0).abs() > 1e-12 && (p - 1.0).abs() > 1e-12;
    let n_vars = if power { nx + m } else { nx };
    let mut prog = ConicProgram::new(n_vars);
    for i in 0..m {
        if power {
            prog.q[nx + i] = 1.0;
        } else if (p - 2.0).abs() <= 1e-12 {
            prog.p_diag[i] = 2.0;
        } else {
            prog.q[i] = 1.0;
        }
    }
    for (r_idx, r) in problem.reserves.iter().enumerate() {
        prog.p_diag[m + r_idx] = 2.0 * r.cost_weight;
    }
    for (row, b) in a_eq.iter().zip(&b_eq) {
        prog.add_equality(dense_to_sparse(row), *b);
    }
    prog.add_bounds(&lo, &hi);
    if power {
        for i in 0..m {
            prog.power_cones.push((1.0 / p, nx + i, i));
        }
    }
    // p = 2: the exact dual active-set solver first (it checks its own optimum); the interior
    // point method when it declines (infeasible, a zero reserve weight, iteration cap).
    let exact = if (p - 2.0).abs() <= 1e-12 {
        solve_box_qp(&a_eq, &b_eq, &prog.p_diag, &lo, &hi)
    } else {
        None
    };
    let (mut x, status_text, converged, iterations) = match exact {
        Some(s) => (
            s.x,
            EXACT_QP_STATUS.to_string(),
            true,
            u32::try_from(s.iterations).unwrap_or(u32::MAX),
        ),
        None => {
            let out = prog.solve()?;
            let status_text = out.status.to_string();
            let converged = matches!(
                out.status,
                SolverStatus::Solved | SolverStatus::AlmostSolved
            );
            if matches!(
                out.status,
                SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
            ) {
                return Err(infeasible_or(
                    problem,
                    load_factor,
                    format!("{status_text} (but the phase-1 LP finds no shortfall)"),
                ));
            }
            // Whatever the status, polish the last iterate and judge it by its own residual.
            let mut x: Vec<f64> = out.x[..nx].to_vec();
            if x.iter().any(|v| !v.is_finite()) {
                x = vec![0.0; nx];
            }
            (x, status_text, converged, out.iterations)
        }
    };
    polish_equalities(&a_eq, &b_eq, &lo, &hi, &mut x);
    let activations = x[..m].to_vec();
    let reserve_controls = x[m..].to_vec();
    let reserve_forces: Vec<f64> = reserve_controls
        .iter()
        .zip(&problem.reserves)
        .map(|(c, r)| c * r.optimal_force)
        .collect();
    let residual = problem.equilibrium_residual(&activations, &reserve_forces, load_factor)?;
    let max_abs_residual = residual.iter().fold(0.0_f64, |acc, r| acc.max(r.abs()));
    let scale = b_eq.iter().fold(1.0_f64, |acc, b| acc.max(b.abs()));
    if max_abs_residual > EQUILIBRIUM_TOLERANCE * scale {
        return Err(infeasible_or(
            problem,
            load_factor,
            format!("{status_text}; equilibrium residual {max_abs_residual:e} after polishing"),
        ));
    }
    let activation_cost: f64 = activations.iter().map(|a| a.abs().powf(p)).sum();
    let reserve_cost: f64 = reserve_controls
        .iter()
        .zip(&problem.reserves)
        .map(|(c, r)| r.cost_weight * c * c)
        .sum::<f64>()
        + 0.0; // an empty sum is −0.0
    let muscle_forces = activations
        .iter()
        .zip(&problem.fmax)
        .map(|(a, f)| a * f)
        .collect();
    Ok(StaticSolution {
        load_factor,
        activations,
        muscle_forces,
        reserve_controls,
        reserve_forces,
        residual,
        max_abs_residual,
        objective: activation_cost + reserve_cost,
        activation_cost,
        reserve_cost,
        solver_status: status_text,
        converged,
        iterations,
    })
}

/// The error of a static optimisation that produced no balanced solution: the phase-1 LP's
/// shortfalls ([`OptimizeError::Infeasible`]) when it finds any, else a solver error with
/// `status`; an error of the phase-1 LP itself is returned as it is.
fn infeasible_or(problem: &StaticProblem, load_factor: f64, status: String) -> OptimizeError {
    match diagnose_infeasibility(problem, load_factor) {
        Ok(shortfalls) if !shortfalls.is_empty() => OptimizeError::Infeasible {
            load_factor,
            shortfalls,
        },
        Ok(_) => OptimizeError::Solver {
            status,
            stage: format!("solving static optimisation at load factor {load_factor}"),
        },
        Err(e) => e,
    }
}

/// Phase-1 LP at load factor λ: minimise Σ_j (s⁺_j + s⁻_j) subject to
/// A·x + s⁺ − s⁻ = b(λ), the actuator bounds and s± ≥ 0.
///
/// Returns the coordinates whose slack s⁺ − s⁻ exceeds 1e-7·max(1, |b_j|) in magnitude, with the
/// missing generalised force (N·m or N, sign = direction in which the actuators fall short);
/// an empty vector means the equilibrium is feasible. When several distributions of the
/// shortfall have the same 1-norm the interior-point solution spreads it among them.
pub fn diagnose_infeasibility(
    problem: &StaticProblem,
    load_factor: f64,
) -> Result<Vec<Shortfall>, OptimizeError> {
    problem.validate()?;
    finite("load factor", load_factor)?;
    let n = problem.n_coordinates();
    let nx = problem.n_unknowns();
    let a_eq = problem.equilibrium_matrix();
    let b_eq = problem.required_generalised_force(load_factor);
    let (mut lo, mut hi) = problem.unknown_bounds();
    lo.extend(std::iter::repeat_n(0.0, 2 * n));
    hi.extend(std::iter::repeat_n(f64::INFINITY, 2 * n));
    let mut prog = ConicProgram::new(nx + 2 * n);
    for j in 0..2 * n {
        prog.q[nx + j] = 1.0;
    }
    for (j, (row, b)) in a_eq.iter().zip(&b_eq).enumerate() {
        let mut sparse = dense_to_sparse(row);
        sparse.push((nx + j, 1.0));
        sparse.push((nx + n + j, -1.0));
        prog.add_equality(sparse, *b);
    }
    prog.add_bounds(&lo, &hi);
    let out = prog.solve()?;
    if !matches!(
        out.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Err(OptimizeError::Solver {
            status: out.status.to_string(),
            stage: format!("phase-1 feasibility LP at load factor {load_factor}"),
        });
    }
    let mut result = Vec::new();
    for (j, b) in b_eq.iter().enumerate() {
        let missing = out.x[nx + j] - out.x[nx + n + j];
        if missing.abs() > 1e-7 * b.abs().max(1.0) {
            result.push(Shortfall {
                coordinate_index: j,
                coordinate: problem.coordinates[j].clone(),
                missing,
            });
        }
    }
    Ok(result)
}

/// Sparse row: (column, value) pairs with increasing columns.
pub(crate) type SparseRow = Vec<(usize, f64)>;

pub(crate) fn dense_to_sparse(row: &[f64]) -> SparseRow {
    row.iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(i, v)| (i, *v))
        .collect()
}

/// A conic programme in clarabel's form: minimise ½xᵀPx + qᵀx with diagonal P, subject to
/// equality rows, box bounds and 3-D power cones.
pub(crate) struct ConicProgram {
    pub n: usize,
    pub p_diag: Vec<f64>,
    pub q: Vec<f64>,
    eq_rows: Vec<(SparseRow, f64)>,
    ineq_rows: Vec<(SparseRow, f64)>,
    /// (α, index of s, index of a): s^α · 1^(1−α) ≥ |a|.
    pub power_cones: Vec<(f64, usize, usize)>,
}

/// What a conic solve returned.
pub(crate) struct ConicOutcome {
    pub status: SolverStatus,
    pub x: Vec<f64>,
    /// Duals of the equality rows, in the order they were added (clarabel's z: the KKT
    /// stationarity is Px + q + Aᵀz = 0).
    pub z_eq: Vec<f64>,
    pub iterations: u32,
}

impl ConicProgram {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            p_diag: vec![0.0; n],
            q: vec![0.0; n],
            eq_rows: Vec::new(),
            ineq_rows: Vec::new(),
            power_cones: Vec::new(),
        }
    }

    pub fn add_equality(&mut self, row: SparseRow, rhs: f64) {
        self.eq_rows.push((row, rhs));
    }

    /// x_i ≤ hi_i and x_i ≥ lo_i for every finite bound.
    pub fn add_bounds(&mut self, lo: &[f64], hi: &[f64]) {
        for (i, (l, h)) in lo.iter().zip(hi).enumerate() {
            if h.is_finite() {
                self.ineq_rows.push((vec![(i, 1.0)], *h));
            }
            if l.is_finite() {
                self.ineq_rows.push((vec![(i, -1.0)], -*l));
            }
        }
    }

    /// Solves with tight tolerances (1e-11); when clarabel neither converges nor certifies
    /// infeasibility, retries once with its default tolerances (1e-8) and returns that.
    pub fn solve(&self) -> Result<ConicOutcome, OptimizeError> {
        let first = self.solve_with(true)?;
        if matches!(
            first.status,
            SolverStatus::Solved
                | SolverStatus::AlmostSolved
                | SolverStatus::PrimalInfeasible
                | SolverStatus::AlmostPrimalInfeasible
                | SolverStatus::DualInfeasible
                | SolverStatus::AlmostDualInfeasible
        ) {
            return Ok(first);
        }
        self.solve_with(false)
    }

    fn solve_with(&self, tight: bool) -> Result<ConicOutcome, OptimizeError> {
        let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = Vec::new();
        let mut row = 0;
        for (r, rhs) in self.eq_rows.iter().chain(&self.ineq_rows) {
            for (c, v) in r {
                ri.push(row);
                ci.push(*c);
                vi.push(*v);
            }
            b.push(*rhs);
            row += 1;
        }
        let mut cones = Vec::new();
        if !self.eq_rows.is_empty() {
            cones.push(SupportedConeT::ZeroConeT(self.eq_rows.len()));
        }
        if !self.ineq_rows.is_empty() {
            cones.push(SupportedConeT::NonnegativeConeT(self.ineq_rows.len()));
        }
        for (alpha, s_idx, a_idx) in &self.power_cones {
            // slack = b − A x = (s, 1, a)
            ri.push(row);
            ci.push(*s_idx);
            vi.push(-1.0);
            b.push(0.0);
            b.push(1.0);
            ri.push(row + 2);
            ci.push(*a_idx);
            vi.push(-1.0);
            b.push(0.0);
            row += 3;
            cones.push(SupportedConeT::PowerConeT(*alpha));
        }
        let a = CscMatrix::new_from_triplets(row, self.n, ri, ci, vi);
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        for (i, v) in self.p_diag.iter().enumerate() {
            if *v != 0.0 {
                pi.push(i);
                pj.push(i);
                pv.push(*v);
            }
        }
        let p = CscMatrix::new_from_triplets(self.n, self.n, pi, pj, pv);
        let defaults = DefaultSettings::<f64>::default();
        let settings = if !tight {
            DefaultSettings::<f64> {
                verbose: false,
                max_iter: 200,
                ..defaults
            }
        } else {
            DefaultSettings::<f64> {
                verbose: false,
                max_iter: 200,
                // Tighter than clarabel's 1e-8 defaults: the maximal-load LP and the phase-1
                // shortfalls are reported to the user, and loads are O(10–100) N·m.
                tol_gap_abs: 1e-11,
                tol_gap_rel: 1e-11,
                tol_feas: 1e-11,
                tol_ktratio: 1e-9,
                ..defaults
            }
        };
        let mut solver =
            DefaultSolver::new(&p, &self.q, &a, &b, &cones, settings).map_err(|e| {
                OptimizeError::Solver {
                    status: format!("setup error: {e:?}"),
                    stage: "building the conic programme".into(),
                }
            })?;
        solver.solve();
        let sol = &solver.solution;
        Ok(ConicOutcome {
            status: sol.status,
            x: sol.x.clone(),
            z_eq: sol.z[..self.eq_rows.len()].to_vec(),
            iterations: sol.iterations,
        })
    }
}

/// Clips `x` to [lo, hi] and removes the equality residual A·x − b by a bound-aware minimum-norm
/// correction Δx = W Aᵀ (A W Aᵀ)⁻¹ (b − A x), W = diag(min(1, distance to the nearest bound)),
/// repeated (with clipping) a few times. Variables at a bound do not move.
pub(crate) fn polish_equalities(a: &[Vec<f64>], b: &[f64], lo: &[f64], hi: &[f64], x: &mut [f64]) {
    let n = a.len();
    let nx = x.len();
    for (xi, (l, h)) in x.iter_mut().zip(lo.iter().zip(hi)) {
        *xi = xi.clamp(*l, *h);
    }
    for _ in 0..6 {
        let r: Vec<f64> = (0..n)
            .map(|j| {
                b[j] - a[j]
                    .iter()
                    .zip(x.iter())
                    .map(|(aj, xi)| aj * xi)
                    .sum::<f64>()
            })
            .collect();
        let rmax = r.iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
        if rmax < 1e-14 {
            return;
        }
        let w: Vec<f64> = (0..nx)
            .map(|i| (x[i] - lo[i]).min(hi[i] - x[i]).clamp(0.0, 1.0))
            .collect();
        let mut m = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            for l in j..n {
                let v: f64 = (0..nx).map(|i| a[j][i] * w[i] * a[l][i]).sum();
                m[(j, l)] = v;
                m[(l, j)] = v;
            }
        }
        let trace: f64 = (0..n).map(|j| m[(j, j)]).sum();
        for j in 0..n {
            m[(j, j)] += 1e-15 * trace.max(1e-300);
        }
        let rv = DVector::from_vec(r);
        let y = match m.clone().cholesky() {
            Some(ch) => ch.solve(&rv),
            None => match m.svd(true, true).solve(&rv, 1e-14) {
                Ok(y) => y,
                Err(_) => return,
            },
        };
        for i in 0..nx {
            let dx: f64 = w[i] * (0..n).map(|j| a[j][i] * y[j]).sum::<f64>();
            if dx.is_finite() {
                x[i] = (x[i] + dx).clamp(lo[i], hi[i]);
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::optimize::problem::{ActivationBounds, Reserve};
    use proptest::prelude::*;

    /// docs/algorithms.md §A10 / oracles/misc_oracles.json "SO_1dof": Fmax = [1000, 500, 200] N,
    /// r = [0.05, 0.03, 0.02] m, required moment M (so tau_fixed = −M).
    fn oracle_1dof(m: f64, reserve: bool) -> StaticProblem {
        StaticProblem {
            coordinates: vec!["q".into()],
            muscles: vec!["m1".into(), "m2".into(), "m3".into()],
            moment_arms: vec![vec![0.05, 0.03, 0.02]],
            fmax: vec![1000.0, 500.0, 200.0],
            reserves: if reserve {
                vec![Reserve {
                    name: "reserve_q".into(),
                    coordinate: 0,
                    optimal_force: 1.0,
                    bound: Some(10.0),
                    cost_weight: 1.0,
                }]
            } else {
                vec![]
            },
            tau_fixed: vec![-m],
            tau_per_load: vec![0.0],
            activation_bounds: ActivationBounds::UNIT,
        }
    }

    // Oracle numbers copied from oracles/misc_oracles.json (scipy SLSQP, ftol 1e-14) and the
    // closed form of docs/algorithms.md §A10.
    const A_M40: [f64; 3] = [
        0.7296607077708865,
        0.21889821233126608,
        0.058372856621670736,
    ];
    const J_M40: f64 = 0.5837285662167092;
    const A_M60: [f64; 3] = [1.0, 0.6224066390041488, 0.1659751037344397];
    const J_M60: f64 = 1.4149377593360988;

    #[test]
    fn closed_form_kkt_m40_m60() {
        let opts = StaticOptOptions::default();
        for (m, a_ref, j_ref) in [(40.0, A_M40, J_M40), (60.0, A_M60, J_M60)] {
            let s = solve_static(&oracle_1dof(m, false), 0.0, &opts).unwrap();
            for (i, (a, a_want)) in s.activations.iter().zip(a_ref).enumerate() {
                assert!((a - a_want).abs() < 1e-7, "M={m} a{i} = {a} vs {a_want}");
            }
            assert!(
                (s.objective - j_ref).abs() < 1e-7,
                "M={m} J {}",
                s.objective
            );
            assert!(s.max_abs_residual < 1e-10, "{}", s.max_abs_residual);
        }
        // Closed form: a_i = M·c_i / Σ c², c_i = Fmax_i r_i (M = 40 is interior).
        let c = [50.0, 15.0, 4.0];
        let cc: f64 = c.iter().map(|v| v * v).sum();
        let s = solve_static(&oracle_1dof(40.0, false), 0.0, &opts).unwrap();
        for (a, ci) in s.activations.iter().zip(c) {
            assert!((a - 40.0 * ci / cc).abs() < 1e-7);
        }
    }

    #[test]
    fn reserve_m75_and_infeasible_m80() {
        let opts = StaticOptOptions::default();
        let s = solve_static(&oracle_1dof(75.0, true), 0.0, &opts).unwrap();
        for a in &s.activations {
            assert!((a - 1.0).abs() < 1e-6, "{a}");
        }
        assert!((s.reserve_forces[0] - 6.0).abs() < 1e-6);
        assert!((s.objective - 39.0).abs() < 1e-5, "{}", s.objective);
        // Capacity 50 + 15 + 4 + 10 = 79 N·m < 80: 1 N·m missing on coordinate q.
        let err = solve_static(&oracle_1dof(80.0, true), 0.0, &opts);
        let text = err
            .as_ref()
            .map(|_| String::new())
            .unwrap_or_else(|e| e.to_string());
        assert!(
            text.contains("'q'") && text.contains("1.000000 N·m"),
            "{text}"
        );
        match err {
            Err(OptimizeError::Infeasible { shortfalls, .. }) => {
                assert_eq!(shortfalls.len(), 1);
                assert_eq!(shortfalls[0].coordinate, "q");
                assert!(
                    (shortfalls[0].missing - 1.0).abs() < 1e-6,
                    "{:?}",
                    shortfalls
                );
            }
            other => panic!("expected infeasible, got {other:?}"),
        }
    }

    #[test]
    fn the_exact_solver_answers_p2_and_clarabel_the_rest() {
        let opts = StaticOptOptions::default();
        let s = solve_static(&oracle_1dof(60.0, false), 0.0, &opts).unwrap();
        assert_eq!(s.solver_status, EXACT_QP_STATUS);
        assert_eq!(s.activations[0], 1.0, "an active bound holds exactly");
        assert!((s.activations[1] - 150.0 / 241.0).abs() < 1e-15);
        // A reserve with cost weight 0 makes the QP only semi-definite: clarabel solves it.
        let mut pr = oracle_1dof(75.0, true);
        pr.reserves[0].cost_weight = 0.0;
        let s = solve_static(&pr, 0.0, &opts).unwrap();
        assert_ne!(s.solver_status, EXACT_QP_STATUS);
        assert!(s.max_abs_residual < 1e-8, "{}", s.max_abs_residual);
        // Infeasible: the exact solver declines, clarabel certifies it and phase 1 names 'q'.
        assert!(matches!(
            solve_static(&oracle_1dof(80.0, true), 0.0, &opts),
            Err(OptimizeError::Infeasible { .. })
        ));
    }

    #[test]
    fn other_exponents() {
        // p = 3 (power cone) against its closed form: for an interior 1-DOF solution the KKT
        // conditions give a_i ∝ c_i^(1/(p−1)), c_i = Fmax_i r_i.
        let p = 3.0;
        let opts = StaticOptOptions {
            activation_exponent: p,
        };
        let s = solve_static(&oracle_1dof(40.0, false), 0.0, &opts).unwrap();
        let c: [f64; 3] = [50.0, 15.0, 4.0];
        let e = 1.0 / (p - 1.0);
        let t = 40.0 / c.iter().map(|ci| ci * ci.powf(e)).sum::<f64>();
        for (a, ci) in s.activations.iter().zip(c) {
            let a_ref = t * ci.powf(e);
            // Power-cone interior-point accuracy is ~1e-6 here (measured 7.8e-7).
            assert!((a - a_ref).abs() < 2e-6, "{a} {a_ref}");
        }
        assert!(s.max_abs_residual < 1e-10);
        // p = 1: an LP whose optimum puts all load on the best lever, m1: a1 = 40/50.
        let s = solve_static(
            &oracle_1dof(40.0, false),
            0.0,
            &StaticOptOptions {
                activation_exponent: 1.0,
            },
        )
        .unwrap();
        assert!((s.activations[0] - 0.8).abs() < 1e-6, "{:?}", s.activations);
        assert!((s.objective - 0.8).abs() < 1e-6);
        assert!(
            solve_static(
                &oracle_1dof(40.0, false),
                0.0,
                &StaticOptOptions {
                    activation_exponent: 0.5
                }
            )
            .is_err()
        );
    }

    #[test]
    fn opensim_lower_bound_is_respected() {
        let mut pr = oracle_1dof(40.0, false);
        pr.activation_bounds = ActivationBounds::OPENSIM;
        pr.moment_arms[0][2] = -0.02; // antagonist: would be 0 without the lower bound
        let s = solve_static(&pr, 0.0, &StaticOptOptions::default()).unwrap();
        assert!(
            s.activations[2] >= 0.01 && s.activations[2] - 0.01 < 1e-7,
            "{}",
            s.activations[2]
        );
        assert!(s.max_abs_residual < 1e-10);
    }

    /// A random problem: n coordinates, m muscles with mixed-sign moment arms, bounded
    /// reserves on some coordinates; external load per unit λ of tens of N·m.
    pub(crate) fn random_problem() -> impl Strategy<Value = StaticProblem> {
        (1usize..5, 2usize..10, 0usize..3).prop_flat_map(|(n, extra, k)| {
            let m = n + extra;
            (
                proptest::collection::vec(proptest::collection::vec(-0.06f64..0.06, m), n),
                proptest::collection::vec(100.0f64..2000.0, m),
                proptest::collection::vec(-40.0f64..40.0, n),
                proptest::collection::vec((0..n, 1.0f64..20.0, 0.5f64..2.0), k),
            )
                .prop_map(move |(r, fmax, per_load, res)| StaticProblem {
                    coordinates: (0..n).map(|j| format!("q{j}")).collect(),
                    muscles: (0..m).map(|i| format!("m{i}")).collect(),
                    moment_arms: r,
                    fmax,
                    reserves: res
                        .into_iter()
                        .enumerate()
                        .map(|(idx, (c, b, of))| Reserve {
                            name: format!("res{idx}"),
                            coordinate: c,
                            optimal_force: of,
                            bound: Some(b),
                            cost_weight: 1.0,
                        })
                        .collect(),
                    tau_fixed: vec![0.0; n],
                    tau_per_load: per_load,
                    activation_bounds: ActivationBounds::UNIT,
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn qp_solutions_balance_and_respect_bounds(p in random_problem(), frac in 0.05f64..0.95) {
            // Pose the QP at a fraction of the maximal load so it is feasible.
            let ml = crate::optimize::max_load::max_load(&p);
            prop_assume!(ml.is_ok());
            let lam = ml.unwrap().load_factor * frac;
            let s = solve_static(&p, lam, &StaticOptOptions::default()).unwrap();
            prop_assert!(s.max_abs_residual < 1e-8, "residual {}", s.max_abs_residual);
            let check = p.equilibrium_residual(&s.activations, &s.reserve_forces, lam).unwrap();
            for r in check { prop_assert!(r.abs() < 1e-8); }
            for a in &s.activations { prop_assert!(*a >= -1e-9 && *a <= 1.0 + 1e-9); }
            for (t, r) in s.reserve_forces.iter().zip(&p.reserves) {
                prop_assert!(t.abs() <= r.bound.unwrap_or(f64::INFINITY) + 1e-9);
            }
        }
    }
}
