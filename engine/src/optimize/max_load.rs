//! The maximal load factor λ* a pose can withstand (Bishop et al. 2021, "Simulation").
//!
//! The paper raised the vertical GRF (and gravity with it) until OpenSim's static optimisation
//! failed. For a fixed pose the feasible set is a polytope in (activations, reserves, λ), so the
//! limit is one exact linear programme (docs/algorithms.md §A10):
//!
//! ```text
//! maximise λ  subject to  A·x + λ·tau_per_load = −tau_fixed,  bounds on x,  λ ≥ 0
//! ```
//!
//! [`max_load_lp`] solves that LP with clarabel (no quadratic term) and reads the dual values of
//! the equilibrium rows; [`max_load`] adds the paper's QP at a load just below λ* for the
//! activation pattern. [`max_load_bisection`] reproduces the paper's recursive search
//! (bracketing and bisection on feasibility of the QP, starting from λ = 0) as a cross-check;
//! when `tau_fixed` ≠ 0 the feasible loads form an interval that need not contain 0, and the
//! bisection then reports λ = 0 infeasible while the LP still finds λ*.
//!
//! # Duals and the weak link
//! `sensitivity[j]` = ∂λ*/∂c_j (1/(N·m) or 1/N), where c_j is a free generalised force added
//! to the actuators' side of coordinate j's equilibrium (positive in the coordinate's positive
//! direction); it is obtained from clarabel's equality multipliers z (stationarity
//! Px + q + Aᵀz = 0 with q = −e_λ) as −z_j, and checked against finite differences in the tests.
//! `weak_link_share[j]` = −tau_per_load_j · ∂λ*/∂c_j is dimensionless: the relative drop of λ*
//! per relative increase of the load acting on coordinate j alone. Dual feasibility of the λ
//! column makes the shares sum to 1 whenever λ* > 0, so they compare N·m and N coordinates on
//! one scale; the weak link is the coordinate with the largest share. Shares of coupled
//! coordinates can be negative or exceed 1 (a load on one coordinate may relieve another
//! through biarticular muscles). With degenerate LPs the
//! duals are not unique and the interior-point method returns a central choice among them.

use clarabel::solver::SolverStatus;

use super::problem::{OptimizeError, StaticProblem};
use super::static_opt::{
    ConicProgram, EQUILIBRIUM_TOLERANCE, StaticOptOptions, StaticSolution, dense_to_sparse,
    diagnose_infeasibility, solve_static,
};

/// Result of [`max_load`].
#[derive(Debug, Clone, PartialEq)]
pub struct MaxLoadResult {
    /// Maximal load factor λ* from the LP (BW when tau_per_load is per body weight).
    pub load_factor: f64,
    /// ∂λ*/∂c_j per coordinate (see the module docs), 1/(N·m) or 1/N.
    pub sensitivity: Vec<f64>,
    /// Dimensionless weak-link share per coordinate (sums to 1 when λ* > 0).
    pub weak_link_share: Vec<f64>,
    /// Index of the coordinate with the largest weak-link share.
    pub weak_link: usize,
    /// Load factor at which the activation pattern was computed: λ*(1 − shrink).
    pub qp_load_factor: f64,
    /// Relative shrink used (1e-9 first; larger when the QP at λ*(1 − 1e-9) is numerically
    /// degenerate).
    pub qp_relative_shrink: f64,
    /// Static-optimisation solution at `qp_load_factor` (activations, forces, residual).
    pub solution: StaticSolution,
    /// Muscles (indices) within 1e-4 of their upper activation bound.
    pub muscles_at_upper_bound: Vec<usize>,
    /// Muscles (indices) within 1e-4 of their lower activation bound.
    pub muscles_at_lower_bound: Vec<usize>,
    /// Per reserve, |τ|/bound at `qp_load_factor` (None for an unbounded reserve).
    pub reserve_share: Vec<Option<f64>>,
}

/// Tolerance (activation units) for calling a muscle "at its bound".
pub const AT_BOUND_TOLERANCE: f64 = 1e-4;

/// Relative shrinks tried, in order, for the QP at the maximal load.
const SHRINKS: [f64; 5] = [1e-9, 1e-8, 1e-7, 1e-6, 1e-5];

/// The maximal load factor and the duals of the equilibrium rows, from the LP alone.
#[derive(Debug, Clone, PartialEq)]
pub struct MaxLoadLp {
    /// Maximal load factor λ* (BW when tau_per_load is per body weight).
    pub load_factor: f64,
    /// ∂λ*/∂c_j per coordinate (see the module docs), 1/(N·m) or 1/N.
    pub sensitivity: Vec<f64>,
    /// Dimensionless weak-link share per coordinate (sums to 1 when λ* > 0).
    pub weak_link_share: Vec<f64>,
    /// Index of the coordinate with the largest weak-link share.
    pub weak_link: usize,
}

/// Solves the maximal-load LP (maximise λ subject to equilibrium, bounds and λ ≥ 0).
///
/// Errors: [`OptimizeError::Infeasible`] (with the phase-1 shortfalls at λ = 0) when even zero
/// load cannot be balanced, [`OptimizeError::Unbounded`] when no bounded actuator limits λ,
/// [`OptimizeError::Solver`] on solver failure, or the validation errors of the problem.
pub fn max_load_lp(problem: &StaticProblem) -> Result<MaxLoadLp, OptimizeError> {
    problem.validate()?;
    let nx = problem.n_unknowns();
    let a_eq = problem.equilibrium_matrix();
    let (mut lo, mut hi) = problem.unknown_bounds();
    lo.push(0.0);
    hi.push(f64::INFINITY);
    let mut prog = ConicProgram::new(nx + 1);
    prog.q[nx] = -1.0;
    for ((a_row, p), f) in a_eq
        .iter()
        .zip(&problem.tau_per_load)
        .zip(&problem.tau_fixed)
    {
        let mut row = dense_to_sparse(a_row);
        if *p != 0.0 {
            row.push((nx, *p));
        }
        prog.add_equality(row, -f);
    }
    prog.add_bounds(&lo, &hi);
    let out = prog.solve()?;
    match out.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            return Err(OptimizeError::Unbounded);
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(OptimizeError::Infeasible {
                load_factor: 0.0,
                shortfalls: diagnose_infeasibility(problem, 0.0)?,
            });
        }
        s => {
            return Err(OptimizeError::Solver {
                status: s.to_string(),
                stage: "maximal-load LP".into(),
            });
        }
    }
    let load_factor = out.x[nx].max(0.0);
    let sensitivity: Vec<f64> = out.z_eq.iter().map(|z| -z).collect();
    let weak_link_share: Vec<f64> = sensitivity
        .iter()
        .zip(&problem.tau_per_load)
        .map(|(s, p)| -p * s)
        .collect();
    let weak_link = weak_link_share
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, v)| {
            if *v > bv { (i, *v) } else { (bi, bv) }
        })
        .0;
    Ok(MaxLoadLp {
        load_factor,
        sensitivity,
        weak_link_share,
        weak_link,
    })
}

/// Solves the maximal-load LP ([`max_load_lp`]) and then the paper's QP just below λ*, at
/// λ*(1 − shrink) with shrink = 1e-9 first and up to 1e-5 when the nearly degenerate QP does
/// not converge to a balanced solution; returns the activation pattern at that load.
///
/// Errors: those of [`max_load_lp`], or the QP's error when no shrink gives a solution.
pub fn max_load(problem: &StaticProblem) -> Result<MaxLoadResult, OptimizeError> {
    let MaxLoadLp {
        load_factor: lambda,
        sensitivity,
        weak_link_share,
        weak_link,
    } = max_load_lp(problem)?;
    let opts = StaticOptOptions::default();
    let mut last_err = None;
    let mut found = None;
    for shrink in SHRINKS {
        let lam_qp = lambda * (1.0 - shrink);
        match solve_static(problem, lam_qp, &opts) {
            Ok(sol) => {
                let scale = problem
                    .required_generalised_force(lam_qp)
                    .iter()
                    .fold(1.0_f64, |acc, b| acc.max(b.abs()));
                if sol.max_abs_residual <= EQUILIBRIUM_TOLERANCE * scale {
                    found = Some((shrink, lam_qp, sol));
                    break;
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    let Some((qp_relative_shrink, qp_load_factor, solution)) = found else {
        return Err(last_err.unwrap_or(OptimizeError::Solver {
            status: "residual above tolerance".into(),
            stage: "QP just below the maximal load".into(),
        }));
    };
    let ab = problem.activation_bounds;
    let muscles_at_upper_bound = solution
        .activations
        .iter()
        .enumerate()
        .filter(|(_, a)| **a >= ab.max - AT_BOUND_TOLERANCE)
        .map(|(i, _)| i)
        .collect();
    let muscles_at_lower_bound = solution
        .activations
        .iter()
        .enumerate()
        .filter(|(_, a)| **a <= ab.min + AT_BOUND_TOLERANCE)
        .map(|(i, _)| i)
        .collect();
    let reserve_share = solution
        .reserve_forces
        .iter()
        .zip(&problem.reserves)
        .map(|(t, r)| r.bound.map(|b| if b > 0.0 { t.abs() / b } else { 0.0 }))
        .collect();
    Ok(MaxLoadResult {
        load_factor: lambda,
        sensitivity,
        weak_link_share,
        weak_link,
        qp_load_factor,
        qp_relative_shrink,
        solution,
        muscles_at_upper_bound,
        muscles_at_lower_bound,
        reserve_share,
    })
}

/// Result of [`max_load_bisection`].
#[derive(Debug, Clone, PartialEq)]
pub struct BisectionResult {
    /// Largest load factor found feasible (lower end of the final bracket).
    pub load_factor: f64,
    /// Smallest load factor found infeasible (upper end of the final bracket).
    pub upper: f64,
    /// Number of static optimisations (QP solves) performed.
    pub qp_solves: usize,
}

/// Feasibility at load factor λ as the paper's search sees it: `Ok(true)` if static
/// optimisation returns a solution that balances every coordinate, `Ok(false)` if it reports
/// the problem infeasible. When the QP neither solves nor certifies infeasibility (possible
/// within ~1e-7 relative of λ*, where the feasible set is a sliver), the phase-1 LP of
/// [`diagnose_infeasibility`] decides: feasible when it finds no shortfall.
pub fn is_feasible(problem: &StaticProblem, load_factor: f64) -> Result<bool, OptimizeError> {
    match solve_static(problem, load_factor, &StaticOptOptions::default()) {
        Ok(_) => Ok(true),
        Err(OptimizeError::Infeasible { .. }) => Ok(false),
        Err(OptimizeError::Solver { .. }) => {
            Ok(diagnose_infeasibility(problem, load_factor)?.is_empty())
        }
        Err(e) => Err(e),
    }
}

/// The paper's recursive search: λ = 0 must be feasible; the bracket doubles from λ = 1 until
/// infeasible, then bisection on QP feasibility until the bracket is narrower than `tol`
/// (absolute, in load-factor units, e.g. 0.01 BW). Returns the bracket and the solve count.
pub fn max_load_bisection(
    problem: &StaticProblem,
    tol: f64,
) -> Result<BisectionResult, OptimizeError> {
    validate_bisection(problem, tol)?;
    bisect(problem, tol, |lam| is_feasible(problem, lam))
}

/// [`max_load_bisection`] with the LP's λ* (`guide`, same units) saving the static
/// optimisations whose answer it already knows; the bracket it returns (`load_factor`,
/// `upper`) is the one [`max_load_bisection`] returns, bit for bit. Only `qp_solves` differs.
///
/// Why it is the same search: with λ = 0 feasible (checked by a QP, as before), the feasible
/// loads λ ≥ 0 form an interval [0, λ_max] (the constraints are linear in the activations,
/// the reserves and λ, so the feasible set is convex). Every probe farther than `tol` from
/// `guide` is answered from `guide` (feasible below it, infeasible above it) and every probe
/// within `tol` by a QP. Afterwards the highest probe answered "feasible" from the guide and
/// the lowest answered "infeasible" are solved as QPs: when both agree, convexity gives the
/// same answer for every other probe answered from the guide, so the search took the steps
/// the unguided search takes. When either disagrees (the LP and the QP disagree by more than
/// `tol`, which is what the cross-check is there to catch), or the guide is not finite, the
/// unguided search runs from the start and its bracket is returned.
pub fn max_load_bisection_guided(
    problem: &StaticProblem,
    tol: f64,
    guide: f64,
) -> Result<BisectionResult, OptimizeError> {
    validate_bisection(problem, tol)?;
    if !guide.is_finite() {
        return max_load_bisection(problem, tol);
    }
    // The highest load answered "feasible" and the lowest answered "infeasible" from the guide.
    let (mut assumed_feasible, mut assumed_infeasible) = (None::<f64>, None::<f64>);
    let mut solves = 0;
    let guided = bisect(problem, tol, |lam| {
        // λ = 0 is the search's precondition (an error when infeasible): always a QP.
        if lam == 0.0 || (lam - guide).abs() <= tol {
            solves += 1;
            is_feasible(problem, lam)
        } else if lam < guide {
            assumed_feasible = Some(assumed_feasible.map_or(lam, |a: f64| a.max(lam)));
            Ok(true)
        } else {
            assumed_infeasible = Some(assumed_infeasible.map_or(lam, |a: f64| a.min(lam)));
            Ok(false)
        }
    });
    let Ok(mut result) = guided else {
        return max_load_bisection(problem, tol);
    };
    result.qp_solves = solves;
    // A confirmation that fails with an error confirms nothing: the unguided search then
    // meets (or does not meet) that error itself.
    let mut confirmed = true;
    if let Some(lam) = assumed_feasible {
        result.qp_solves += 1;
        confirmed &= matches!(is_feasible(problem, lam), Ok(true));
    }
    if confirmed && let Some(lam) = assumed_infeasible {
        result.qp_solves += 1;
        confirmed &= matches!(is_feasible(problem, lam), Ok(false));
    }
    if confirmed {
        return Ok(result);
    }
    let mut full = max_load_bisection(problem, tol)?;
    full.qp_solves += result.qp_solves;
    Ok(full)
}

/// The checks shared by both searches: a valid problem and a finite, positive tolerance.
fn validate_bisection(problem: &StaticProblem, tol: f64) -> Result<(), OptimizeError> {
    problem.validate()?;
    if !(tol.is_finite() && tol > 0.0) {
        return Err(OptimizeError::OutOfRange {
            what: "bisection tolerance".into(),
            value: tol,
            requirement: "must be finite and > 0".into(),
        });
    }
    Ok(())
}

/// The search itself, on the feasibility answers of `feasible` (counted as solves).
fn bisect(
    problem: &StaticProblem,
    tol: f64,
    mut feasible: impl FnMut(f64) -> Result<bool, OptimizeError>,
) -> Result<BisectionResult, OptimizeError> {
    let mut solves = 0;
    let mut feasible = |lam: f64| {
        solves += 1;
        feasible(lam)
    };
    if !feasible(0.0)? {
        return Err(OptimizeError::Infeasible {
            load_factor: 0.0,
            shortfalls: diagnose_infeasibility(problem, 0.0)?,
        });
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while feasible(hi)? {
        lo = hi;
        hi *= 2.0;
        if hi > 1e9 {
            return Err(OptimizeError::Unbounded);
        }
    }
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if feasible(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(BisectionResult {
        load_factor: lo,
        upper: hi,
        qp_solves: solves,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::problem::{ActivationBounds, Reserve};
    use crate::optimize::static_opt::tests::random_problem;
    use proptest::prelude::*;

    /// docs/algorithms.md §A10 1-DOF fixture with a per-load moment M0 (tau_per_load = −M0).
    fn one_dof(m0: f64, reserve_max: Option<f64>) -> StaticProblem {
        StaticProblem {
            coordinates: vec!["q".into()],
            muscles: vec!["m1".into(), "m2".into(), "m3".into()],
            moment_arms: vec![vec![0.05, 0.03, -0.02]],
            fmax: vec![1000.0, 500.0, 200.0],
            reserves: reserve_max
                .map(|b| Reserve {
                    name: "mtp".into(),
                    coordinate: 0,
                    optimal_force: 1.0,
                    bound: Some(b),
                    cost_weight: 1.0,
                })
                .into_iter()
                .collect(),
            tau_fixed: vec![0.0],
            tau_per_load: vec![-m0],
            activation_bounds: ActivationBounds::UNIT,
        }
    }

    #[test]
    fn one_dof_k_max_formula() {
        // k_max = (Σ Fmax_i r_i⁺ + τ_max)/M0 (docs/algorithms.md §A10): (50 + 15 + 10)/25 = 3.
        let r = max_load(&one_dof(25.0, Some(10.0))).unwrap();
        assert!((r.load_factor - 3.0).abs() < 1e-7, "{}", r.load_factor);
        assert_eq!(r.muscles_at_upper_bound, vec![0, 1]);
        assert_eq!(r.muscles_at_lower_bound, vec![2]);
        assert!((r.reserve_share[0].unwrap() - 1.0).abs() < 1e-6);
        assert!((r.weak_link_share[0] - 1.0).abs() < 1e-6);
        // Without the reserve: 65/25 = 2.6; dλ*/dc = 1/M0.
        let r = max_load(&one_dof(25.0, None)).unwrap();
        assert!((r.load_factor - 2.6).abs() < 1e-7);
        assert!(
            (r.sensitivity[0] - 1.0 / 25.0).abs() < 1e-6,
            "{:?}",
            r.sensitivity
        );
        let b = max_load_bisection(&one_dof(25.0, None), 1e-6).unwrap();
        assert!((b.load_factor - 2.6).abs() < 2e-6, "{b:?}");
        // Negative load direction: only m3 (r < 0) resists: 4/25.
        let r = max_load(&one_dof(-25.0, None)).unwrap();
        assert!((r.load_factor - 0.16).abs() < 1e-7);
    }

    #[test]
    fn unbounded_and_infeasible_at_zero() {
        let mut p = one_dof(25.0, None);
        p.reserves.push(Reserve {
            name: "free".into(),
            coordinate: 0,
            optimal_force: 1.0,
            bound: None,
            cost_weight: 1.0,
        });
        assert_eq!(max_load(&p), Err(OptimizeError::Unbounded));
        let mut p = one_dof(25.0, None);
        p.tau_fixed = vec![-100.0];
        match max_load(&p) {
            Err(OptimizeError::Infeasible { shortfalls, .. }) => {
                assert!(
                    (shortfalls[0].missing - 35.0).abs() < 1e-6,
                    "{shortfalls:?}"
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn sensitivity_matches_finite_differences() {
        // Two coordinates with a biarticular muscle; the limit is set on one of them.
        let p = StaticProblem {
            coordinates: vec!["hip".into(), "knee".into()],
            muscles: vec!["a".into(), "b".into(), "c".into()],
            moment_arms: vec![vec![0.04, 0.0, 0.02], vec![0.0, 0.03, -0.02]],
            fmax: vec![1000.0, 800.0, 600.0],
            reserves: vec![],
            tau_fixed: vec![0.0, 0.0],
            tau_per_load: vec![-20.0, -10.0],
            activation_bounds: ActivationBounds::UNIT,
        };
        let base = max_load(&p).unwrap();
        let h = 1e-3;
        for j in 0..2 {
            let mut q = p.clone();
            // c_j added to the actuator side ⇔ tau_fixed_j += c_j.
            q.tau_fixed[j] += h;
            let up = max_load(&q).unwrap().load_factor;
            q.tau_fixed[j] -= 2.0 * h;
            let dn = max_load(&q).unwrap().load_factor;
            let fd = (up - dn) / (2.0 * h);
            assert!(
                (fd - base.sensitivity[j]).abs() < 1e-5,
                "coordinate {j}: fd {fd} dual {}",
                base.sensitivity[j]
            );
        }
        let total: f64 = base.weak_link_share.iter().sum();
        assert!((total - 1.0).abs() < 1e-6, "{total}");
    }

    #[test]
    fn a_wrong_guide_falls_back_to_the_full_search() {
        // λ* = 2.6 (one_dof_k_max_formula); guides off by far more than the tolerance make the
        // confirming QPs disagree, so the unguided search runs and its bracket is returned.
        let p = one_dof(25.0, None);
        let full = max_load_bisection(&p, 1e-6).unwrap();
        for guide in [2.6, 1.3, 5.2, 2.6 + 1e-3, 0.0, -1.0, 1e12, f64::NAN] {
            let g = max_load_bisection_guided(&p, 1e-6, guide).unwrap();
            assert_eq!(
                (g.load_factor.to_bits(), g.upper.to_bits()),
                (full.load_factor.to_bits(), full.upper.to_bits()),
                "guide {guide}: {g:?} vs {full:?}"
            );
        }
        let good = max_load_bisection_guided(&p, 1e-6, 2.6).unwrap();
        assert!(good.qp_solves < full.qp_solves / 2, "{good:?} vs {full:?}");
        // Infeasible at λ = 0: the same error as the unguided search.
        let mut p = one_dof(25.0, None);
        p.tau_fixed = vec![-100.0];
        assert_eq!(
            max_load_bisection_guided(&p, 1e-4, 1.0),
            max_load_bisection(&p, 1e-4)
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        #[test]
        fn lp_agrees_with_bisection(p in random_problem()) {
            let r = max_load(&p);
            prop_assume!(r.is_ok());
            let r = r.unwrap();
            prop_assume!(r.load_factor > 1e-2 && r.load_factor < 1e3);
            let lam = r.load_factor;
            let b = max_load_bisection(&p, 1e-4 * lam.max(1.0)).unwrap();
            prop_assert!((b.load_factor - lam).abs() <= 1e-3 * lam.max(1.0),
                "LP {} vs bisection {:?}", lam, b);
            // λ* is feasible (phase-1 finds no shortfall) and 1.001·λ* is not.
            prop_assert!(diagnose_infeasibility(&p, lam).unwrap().is_empty());
            prop_assert!(!is_feasible(&p, lam * (1.0 + 1e-3)).unwrap());
            prop_assert!(r.solution.max_abs_residual < 1e-8);
            let total: f64 = r.weak_link_share.iter().sum();
            prop_assert!((total - 1.0).abs() < 1e-5, "shares sum {}", total);
        }

        #[test]
        fn the_guided_search_returns_the_full_searchs_bracket(
            p in random_problem(),
            offset in prop_oneof![Just(0.0), -1.0f64..1.0],
        ) {
            let r = max_load(&p);
            prop_assume!(r.is_ok());
            let lam = r.unwrap().load_factor;
            prop_assume!(lam > 1e-2 && lam < 1e3);
            let tol = 1e-4 * lam.max(1.0);
            let full = max_load_bisection(&p, tol).unwrap();
            // The LP's λ* itself, or a guide off by up to λ* (mostly far beyond the tolerance).
            let guided = max_load_bisection_guided(&p, tol, lam * (1.0 + offset)).unwrap();
            prop_assert_eq!(guided.load_factor.to_bits(), full.load_factor.to_bits());
            prop_assert_eq!(guided.upper.to_bits(), full.upper.to_bits());
            if offset == 0.0 {
                prop_assert!(guided.qp_solves < full.qp_solves, "{:?} vs {:?}", guided, full);
            }
        }
    }
}
