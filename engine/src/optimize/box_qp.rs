//! Exact solver of the static-optimisation QP with p = 2 (docs/algorithms.md §A10b):
//!
//! ```text
//! minimise ½ Σ_i d_i x_i²   subject to   A x = b,   lo ≤ x ≤ hi          (d_i > 0)
//! ```
//!
//! The objective is strictly convex, so the solution is unique. It is found by the dual
//! active-set method of Goldfarb & Idnani (1983, Math. Programming 27:1–33): start from the
//! unconstrained minimum x = 0, add the equality rows one at a time, then repeatedly add the most
//! violated bound, taking partial steps that drop an active bound whose multiplier would turn
//! negative. Every iterate is the optimum of the QP restricted to the active constraints, so the
//! dual objective rises monotonically and the method ends after finitely many steps: with no
//! violated bound (the optimum) or with a constraint that no step can satisfy (infeasible).
//! The factorisation is the method's own: J = L⁻ᵀQ and the triangular R with
//! D = LLᵀ (L = D^½) and N = Q·[R; 0] for the matrix N of active normals, kept by Givens rotations.
//!
//! [`solve_box_qp`] returns a point only when its bounds hold exactly (the last rounding is
//! clipped) and ‖b − A x‖∞ ≤ 10⁻¹⁰·max(1, ‖b‖∞); at that point the multipliers of the active
//! bounds are non-negative by construction, so it satisfies the optimality conditions. It returns
//! `None` (the caller falls back to the interior-point solver, which also certifies
//! infeasibility) for an infeasible problem, when some d_i ≤ 0 or the data are not finite, and
//! when the step count passes its cap.

/// Relative residual ‖b − A x‖∞ / max(1, ‖b‖∞) below which the result is returned.
const ACCEPT_RESIDUAL: f64 = 1e-10;
/// A bound counts as violated when it is missed by more than this × max(1, |bound|).
const BOUND_TOLERANCE: f64 = 1e-12;
/// A new constraint normal is linearly dependent on the active ones when the part of Jᵀn
/// outside the active columns is below this × |Jᵀn|.
const DEPENDENCE: f64 = 1e-12;

/// A solution of [`solve_box_qp`].
#[derive(Debug, Clone, PartialEq)]
pub struct BoxQpSolution {
    /// The minimiser x (within the bounds exactly).
    pub x: Vec<f64>,
    /// The multipliers y of the equality rows: D x = Aᵀy + μ_lo − μ_hi with the bound
    /// multipliers μ ≥ 0.
    pub y: Vec<f64>,
    /// max_j |b_j − (A x)_j|, in the units of b.
    pub max_abs_residual: f64,
    /// Active-set changes (constraints added and dropped).
    pub iterations: usize,
}

/// One constraint n·x ≥ b (or = b) of the QP.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Constraint {
    /// Equality row j, multiplied by the sign (±1) that makes it violated from below.
    Equality(usize, f64),
    /// x_i ≥ lo_i.
    Lower(usize),
    /// −x_i ≥ −hi_i.
    Upper(usize),
}

/// The working state of the dual active-set method.
struct ActiveSet<'a> {
    a: &'a [Vec<f64>],
    b: &'a [f64],
    lo: &'a [f64],
    hi: &'a [f64],
    /// J = L⁻ᵀQ, by columns (`j[k]` is column k, of length m).
    j: Vec<Vec<f64>>,
    /// R, upper triangular, by columns (`r[k]` holds rows 0..=k of column k).
    r: Vec<Vec<f64>>,
    active: Vec<Constraint>,
    /// Multipliers of the active constraints (≥ 0 for bounds).
    u: Vec<f64>,
    x: Vec<f64>,
    steps: usize,
}

impl ActiveSet<'_> {
    fn normal_dot(&self, c: Constraint, v: &[f64]) -> f64 {
        match c {
            Constraint::Equality(row, sign) => {
                sign * self.a[row].iter().zip(v).map(|(p, q)| p * q).sum::<f64>()
            }
            Constraint::Lower(i) => v[i],
            Constraint::Upper(i) => -v[i],
        }
    }

    /// n·x − b of constraint `c` at the current x (negative = violated).
    fn slack(&self, c: Constraint) -> f64 {
        let nx = self.normal_dot(c, &self.x);
        match c {
            Constraint::Equality(row, sign) => nx - sign * self.b[row],
            Constraint::Lower(i) => nx - self.lo[i],
            Constraint::Upper(i) => nx + self.hi[i],
        }
    }

    /// Adds constraint `c` to the active set, with the partial steps and drops of the method.
    /// Returns false when no step can satisfy it (the problem is infeasible).
    fn add(&mut self, c: Constraint) -> bool {
        let m = self.x.len();
        let mut u_new = 0.0;
        loop {
            self.steps += 1;
            if self.steps > 20 * (m + self.a.len()) + 100 {
                return false;
            }
            let q = self.active.len();
            let d: Vec<f64> = self.j.iter().map(|col| self.normal_dot(c, col)).collect();
            let d_norm = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            let d2_sq: f64 = d[q..].iter().map(|v| v * v).sum();
            let dependent = d2_sq.sqrt() <= DEPENDENCE * d_norm;
            // Primal direction z = J₂ d₂ and dual direction r = R⁻¹ d₁.
            let mut z = vec![0.0; m];
            if !dependent {
                for (col, dk) in self.j[q..].iter().zip(&d[q..]) {
                    for (zi, ji) in z.iter_mut().zip(col) {
                        *zi += dk * ji;
                    }
                }
            }
            let mut rdir = vec![0.0; q];
            for k in (0..q).rev() {
                let later: f64 = self.r[k + 1..q]
                    .iter()
                    .zip(&rdir[k + 1..q])
                    .map(|(col, rl)| col[k] * rl)
                    .sum();
                rdir[k] = (d[k] - later) / self.r[k][k];
            }
            // Partial step: the first active bound whose multiplier reaches zero.
            let mut t1 = f64::INFINITY;
            let mut drop = None;
            for (k, (c_k, r_k)) in self.active.iter().zip(&rdir).enumerate() {
                if matches!(c_k, Constraint::Equality(..)) || *r_k <= 0.0 {
                    continue;
                }
                let t = self.u[k] / r_k;
                if t < t1 {
                    t1 = t;
                    drop = Some(k);
                }
            }
            let slack = self.slack(c);
            let t2 = if dependent {
                f64::INFINITY
            } else {
                (-slack / d2_sq).max(0.0)
            };
            let t = t1.min(t2);
            if !t.is_finite() {
                // A dependent equality that already holds is redundant.
                return dependent
                    && matches!(c, Constraint::Equality(..))
                    && slack.abs() <= 1e-12 * d_norm.max(1.0);
            }
            for (uk, rk) in self.u.iter_mut().zip(&rdir) {
                *uk -= t * rk;
            }
            u_new += t;
            if t2.is_finite() {
                for (xi, zi) in self.x.iter_mut().zip(&z) {
                    *xi += t * zi;
                }
            }
            if t2 <= t1 {
                self.push(c, u_new, d);
                return true;
            }
            if let Some(k) = drop {
                self.remove(k);
            }
        }
    }

    /// Appends constraint `c` (with Jᵀn = `d`) to the factorisation.
    fn push(&mut self, c: Constraint, u: f64, mut d: Vec<f64>) {
        let q = self.active.len();
        for k in (q + 1..d.len()).rev() {
            let (p, s) = (d[k - 1], d[k]);
            if s == 0.0 {
                continue;
            }
            let h = p.hypot(s);
            let (cos, sin) = (p / h, s / h);
            d[k - 1] = h;
            d[k] = 0.0;
            let (left, right) = self.j.split_at_mut(k);
            for (a, b) in left[k - 1].iter_mut().zip(right[0].iter_mut()) {
                let (va, vb) = (*a, *b);
                *a = cos * va + sin * vb;
                *b = -sin * va + cos * vb;
            }
        }
        self.r.push(d[..=q].to_vec());
        self.active.push(c);
        self.u.push(u);
    }

    /// Removes active constraint `k` and restores the triangular R by Givens rotations.
    fn remove(&mut self, k: usize) {
        self.r.remove(k);
        self.active.remove(k);
        self.u.remove(k);
        let q = self.active.len();
        for col in k..q {
            // Column `col` now has a sub-diagonal entry in row col + 1.
            let (p, s) = (self.r[col][col], self.r[col][col + 1]);
            let h = p.hypot(s);
            if h == 0.0 {
                self.r[col].pop();
                continue;
            }
            let (cos, sin) = (p / h, s / h);
            for later in &mut self.r[col..] {
                let (va, vb) = (later[col], later[col + 1]);
                later[col] = cos * va + sin * vb;
                later[col + 1] = -sin * va + cos * vb;
            }
            self.r[col].pop();
            let (left, right) = self.j.split_at_mut(col + 1);
            for (a, b) in left[col].iter_mut().zip(right[0].iter_mut()) {
                let (va, vb) = (*a, *b);
                *a = cos * va + sin * vb;
                *b = -sin * va + cos * vb;
            }
        }
    }

    /// The most violated inactive bound, if any is violated beyond the tolerance.
    fn most_violated(&self) -> Option<Constraint> {
        let mut worst = None;
        let mut amount = 0.0;
        for i in 0..self.x.len() {
            for c in [Constraint::Lower(i), Constraint::Upper(i)] {
                let bound = match c {
                    Constraint::Lower(_) => self.lo[i],
                    _ => self.hi[i],
                };
                if !bound.is_finite() || self.active.contains(&c) {
                    continue;
                }
                let miss = -self.slack(c);
                if miss > BOUND_TOLERANCE * bound.abs().max(1.0) && miss > amount {
                    amount = miss;
                    worst = Some(c);
                }
            }
        }
        worst
    }
}

/// Solves min ½ Σ d_i x_i² subject to A x = b and lo ≤ x ≤ hi (see the module docs).
///
/// Inputs: `a` is n rows of length m (row-major), `b` has n entries, `d`, `lo`, `hi` have m
/// entries (bounds may be infinite; lo ≤ hi). Returns `None` when the method does not produce a
/// certified optimum (infeasible problem, d_i ≤ 0 or non-finite data, step cap).
pub fn solve_box_qp(
    a: &[Vec<f64>],
    b: &[f64],
    d: &[f64],
    lo: &[f64],
    hi: &[f64],
) -> Option<BoxQpSolution> {
    let n = a.len();
    let m = d.len();
    if b.len() != n || lo.len() != m || hi.len() != m || a.iter().any(|r| r.len() != m) {
        return None;
    }
    if d.iter().any(|v| !(v.is_finite() && *v > 0.0))
        || b.iter().chain(a.iter().flatten()).any(|v| !v.is_finite())
        || lo
            .iter()
            .zip(hi)
            .any(|(l, h)| l.is_nan() || h.is_nan() || l > h)
    {
        return None;
    }
    let mut state = ActiveSet {
        a,
        b,
        lo,
        hi,
        j: (0..m)
            .map(|k| {
                let mut col = vec![0.0; m];
                col[k] = 1.0 / d[k].sqrt();
                col
            })
            .collect(),
        r: Vec::new(),
        active: Vec::new(),
        u: Vec::new(),
        x: vec![0.0; m],
        steps: 0,
    };
    for row in 0..n {
        let sign = if state.slack(Constraint::Equality(row, 1.0)) > 0.0 {
            -1.0
        } else {
            1.0
        };
        if !state.add(Constraint::Equality(row, sign)) {
            return None;
        }
    }
    while let Some(c) = state.most_violated() {
        if !state.add(c) {
            return None;
        }
    }
    let mut x = state.x;
    for (xi, (l, h)) in x.iter_mut().zip(lo.iter().zip(hi)) {
        *xi = xi.clamp(*l, *h);
    }
    // An active bound holds with equality: remove the rounding of the steps.
    for c in &state.active {
        match *c {
            Constraint::Lower(i) => x[i] = lo[i],
            Constraint::Upper(i) => x[i] = hi[i],
            Constraint::Equality(..) => {}
        }
    }
    let scale = b.iter().fold(1.0_f64, |acc, v| acc.max(v.abs()));
    let max_abs_residual = a
        .iter()
        .zip(b)
        .map(|(row, bj)| (bj - row.iter().zip(&x).map(|(p, q)| p * q).sum::<f64>()).abs())
        .fold(0.0_f64, f64::max);
    let balanced = max_abs_residual <= ACCEPT_RESIDUAL * scale; // false for NaN
    if !balanced || x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut y = vec![0.0; n];
    for (c, u) in state.active.iter().zip(&state.u) {
        if let Constraint::Equality(row, sign) = c {
            y[*row] = sign * u;
        }
    }
    Some(BoxQpSolution {
        x,
        y,
        max_abs_residual,
        iterations: state.steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::static_opt::{ConicProgram, dense_to_sparse};
    use proptest::prelude::*;

    /// The same QP by clarabel (interior point, tolerances 1e-11).
    fn by_clarabel(
        a: &[Vec<f64>],
        b: &[f64],
        d: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> crate::optimize::static_opt::ConicOutcome {
        let mut prog = ConicProgram::new(d.len());
        prog.p_diag.copy_from_slice(d);
        for (row, bj) in a.iter().zip(b) {
            prog.add_equality(dense_to_sparse(row), *bj);
        }
        prog.add_bounds(lo, hi);
        prog.solve().unwrap()
    }

    #[test]
    fn one_row_closed_form() {
        // min ½·2 Σ x² s.t. 50 x1 + 15 x2 + 4 x3 = 40, 0 ≤ x ≤ 1: interior, x_i = 40 c_i / Σ c².
        let a = vec![vec![50.0, 15.0, 4.0]];
        let d = [2.0; 3];
        let s = solve_box_qp(&a, &[40.0], &d, &[0.0; 3], &[1.0; 3]).unwrap();
        let cc = 50.0 * 50.0 + 15.0 * 15.0 + 4.0 * 4.0;
        for (x, c) in s.x.iter().zip([50.0, 15.0, 4.0]) {
            assert!((x - 40.0 * c / cc).abs() < 1e-15, "{x}");
        }
        // M = 60: x1 at its bound 1, the rest share 10 N·m in proportion to c (closed form of
        // docs/algorithms.md §A10: a = [1, 0.6224066390041488, 0.1659751037344397]).
        let s = solve_box_qp(&a, &[60.0], &d, &[0.0; 3], &[1.0; 3]).unwrap();
        let want = [1.0, 150.0 / 241.0, 40.0 / 241.0];
        for (x, w) in s.x.iter().zip(want) {
            assert!((x - w).abs() < 1e-15, "{x} vs {w}");
        }
        assert!(s.max_abs_residual < 1e-13);
    }

    #[test]
    fn infeasible_and_bad_input_give_none() {
        let a = vec![vec![50.0, 15.0, 4.0]];
        let d = [2.0; 3];
        // Capacity 69 N·m < 70.
        assert!(solve_box_qp(&a, &[70.0], &d, &[0.0; 3], &[1.0; 3]).is_none());
        assert!(solve_box_qp(&a, &[40.0], &[2.0, 0.0, 2.0], &[0.0; 3], &[1.0; 3]).is_none());
        assert!(solve_box_qp(&a, &[f64::NAN], &d, &[0.0; 3], &[1.0; 3]).is_none());
        assert!(solve_box_qp(&a, &[40.0], &d, &[0.0, 2.0, 0.0], &[1.0; 3]).is_none());
        assert!(solve_box_qp(&a, &[40.0, 1.0], &d, &[0.0; 3], &[1.0; 3]).is_none());
    }

    #[test]
    fn dependent_rows_and_unbounded_variables() {
        // Row 2 = 2 × row 1 and consistent: redundant, the one-row solution.
        let a = vec![vec![50.0, 15.0, 4.0], vec![100.0, 30.0, 8.0]];
        let d = [2.0; 3];
        let s = solve_box_qp(&a, &[40.0, 80.0], &d, &[0.0; 3], &[1.0; 3]).unwrap();
        let cc = 50.0 * 50.0 + 15.0 * 15.0 + 4.0 * 4.0;
        for (x, c) in s.x.iter().zip([50.0, 15.0, 4.0]) {
            assert!((x - 40.0 * c / cc).abs() < 1e-14, "{x}");
        }
        // The same rows, inconsistent: infeasible.
        assert!(solve_box_qp(&a, &[40.0, 81.0], &d, &[0.0; 3], &[1.0; 3]).is_none());
        // A row of zeros: feasible only with a zero right-hand side.
        let z = vec![vec![50.0, 15.0, 4.0], vec![0.0; 3]];
        assert!(solve_box_qp(&z, &[40.0, 0.0], &d, &[0.0; 3], &[1.0; 3]).is_some());
        assert!(solve_box_qp(&z, &[40.0, 1e-3], &d, &[0.0; 3], &[1.0; 3]).is_none());
        // An unbounded variable (a residual actuator) takes what the bounded ones cannot:
        // min x1² + x2² + ½·2·x3² with 50 x1 + 15 x2 + x3 = 100, 0 ≤ x1, x2 ≤ 1, x3 free:
        // x1 = x2 = 1 at their bounds (their marginal cost 2x_i/c_i is below x3's), x3 = 35.
        let a = vec![vec![50.0, 15.0, 1.0]];
        let lo = [0.0, 0.0, f64::NEG_INFINITY];
        let hi = [1.0, 1.0, f64::INFINITY];
        let s = solve_box_qp(&a, &[100.0], &d, &lo, &hi).unwrap();
        assert_eq!(s.x[0], 1.0);
        assert_eq!(s.x[1], 1.0);
        assert!((s.x[2] - 35.0).abs() < 1e-12, "{}", s.x[2]);
        assert!((s.y[0] - 70.0).abs() < 1e-9, "{}", s.y[0]);
    }

    fn random_qp() -> impl Strategy<Value = (Vec<Vec<f64>>, Vec<f64>, Vec<f64>, f64)> {
        (1usize..6, 2usize..12).prop_flat_map(|(n, extra)| {
            let m = n + extra;
            (
                proptest::collection::vec(proptest::collection::vec(-60.0f64..60.0, m), n),
                proptest::collection::vec(-1.0f64..1.0, m),
                proptest::collection::vec(0.5f64..4.0, m),
                0.05f64..0.999,
            )
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// b = A x₀ for a random x₀ inside the box, so the QP is feasible; the answer must be
        /// feasible, agree with clarabel's, and never cost more than clarabel's point.
        #[test]
        fn agrees_with_the_interior_point_solver((a, x0, d, shrink) in random_qp()) {
            let m = d.len();
            let lo = vec![0.0; m];
            let hi = vec![1.0; m];
            let x0: Vec<f64> = x0.iter().map(|v| 0.5 + 0.5 * v * shrink).collect();
            let b: Vec<f64> = a.iter().map(|r| r.iter().zip(&x0).map(|(p, q)| p * q).sum()).collect();
            let s = solve_box_qp(&a, &b, &d, &lo, &hi);
            prop_assert!(s.is_some());
            let s = s.unwrap();
            let scale = b.iter().fold(1.0_f64, |acc, v| acc.max(v.abs()));
            prop_assert!(s.max_abs_residual <= 1e-10 * scale);
            for x in &s.x { prop_assert!((0.0..=1.0).contains(x)); }
            let c = by_clarabel(&a, &b, &d, &lo, &hi).x;
            let cost = |x: &[f64]| x.iter().zip(&d).map(|(xi, di)| 0.5 * di * xi * xi).sum::<f64>();
            prop_assert!(cost(&s.x) <= cost(&c) + 1e-9, "{} vs {}", cost(&s.x), cost(&c));
            for (p, q) in s.x.iter().zip(&c) { prop_assert!((p - q).abs() < 1e-5, "{p} vs {q}"); }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// The sweep's and the study's regime: random static problems just below their maximal
        /// load (the sliver), at it, and above it. Whatever the exact solver returns carries a
        /// valid optimality certificate; it solves every problem clarabel solves just below λ*;
        /// it declines clearly infeasible problems.
        #[test]
        fn near_the_maximal_load(
            p in crate::optimize::static_opt::tests::random_problem(),
            shrink in prop_oneof![Just(1e-9), Just(1e-6), Just(1e-3)],
        ) {
            let lp = crate::optimize::max_load::max_load_lp(&p);
            prop_assume!(lp.is_ok());
            let lambda = lp.unwrap().load_factor;
            prop_assume!(lambda > 1e-6 && lambda < 1e6);
            let a = p.equilibrium_matrix();
            let (lo, hi) = p.unknown_bounds();
            let mut d = vec![2.0; p.n_muscles()];
            d.extend(p.reserves.iter().map(|r| 2.0 * r.cost_weight));
            for factor in [1.0 - shrink, 1.0 + 10.0 * shrink] {
                let b = p.required_generalised_force(lambda * factor);
                let reference = by_clarabel(&a, &b, &d, &lo, &hi);
                let solved = matches!(
                    reference.status,
                    clarabel::solver::SolverStatus::Solved
                );
                match solve_box_qp(&a, &b, &d, &lo, &hi) {
                    Some(s) => {
                        assert_kkt(&a, &d, &lo, &hi, &s);
                        let scale = b.iter().fold(1.0_f64, |acc, v| acc.max(v.abs()));
                        prop_assert!(s.max_abs_residual <= 1e-10 * scale);
                    }
                    None => prop_assert!(
                        !(solved && factor < 1.0),
                        "declined at λ*(1 − {shrink}), clarabel solved it"
                    ),
                }
                if factor > 1.0 && shrink >= 1e-3 {
                    prop_assert!(solve_box_qp(&a, &b, &d, &lo, &hi).is_none());
                }
            }
        }
    }

    /// Independent optimality check of a returned point: with y from the solver, the bound
    /// multipliers D x − Aᵀy must vanish where x is strictly inside its bounds, be ≥ 0 at a lower
    /// bound and ≤ 0 at an upper bound (tolerance relative to the size of the terms).
    fn assert_kkt(a: &[Vec<f64>], d: &[f64], lo: &[f64], hi: &[f64], s: &BoxQpSolution) {
        for i in 0..d.len() {
            let aty: f64 = a.iter().zip(&s.y).map(|(row, y)| row[i] * y).sum();
            let size: f64 = a
                .iter()
                .zip(&s.y)
                .map(|(row, y)| (row[i] * y).abs())
                .sum::<f64>()
                + (d[i] * s.x[i]).abs();
            let mu = d[i] * s.x[i] - aty;
            let tol = 1e-9 * size.max(1e-9);
            let at_lo = s.x[i] <= lo[i] + 1e-12 * lo[i].abs().max(1.0);
            let at_hi = s.x[i] >= hi[i] - 1e-12 * hi[i].abs().max(1.0);
            if at_lo && !at_hi {
                assert!(mu >= -tol, "x{i} at its lower bound with multiplier {mu}");
            } else if at_hi && !at_lo {
                assert!(mu <= tol, "x{i} at its upper bound with multiplier {mu}");
            } else if !at_lo && !at_hi {
                assert!(
                    mu.abs() <= tol,
                    "x{i} inside its bounds with multiplier {mu}"
                );
            }
        }
    }

    /// The QPs the shipped studies pose (engine/tests/data/qp/README.md): every problem
    /// clarabel solves is solved here too, at a cost no higher than clarabel's (beyond its own
    /// feasibility error), with a valid optimality certificate; every problem declined here is
    /// one clarabel does not solve either.
    #[test]
    fn shipped_studies_qps_match_the_interior_point_solver() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/qp");
        let mut solved = 0;
        for study in ["coelophysis", "human", "ostrich"] {
            let text = std::fs::read_to_string(dir.join(format!("{study}.json"))).unwrap();
            let problems: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
            for (k, v) in problems.iter().enumerate() {
                let vec = |key: &str| -> Vec<f64> {
                    v[key]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| match x.as_f64().unwrap() {
                            x if x >= 1e300 => f64::INFINITY,
                            x if x <= -1e300 => f64::NEG_INFINITY,
                            x => x,
                        })
                        .collect()
                };
                let a: Vec<Vec<f64>> = v["a"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|r| {
                        r.as_array()
                            .unwrap()
                            .iter()
                            .map(|x| x.as_f64().unwrap())
                            .collect()
                    })
                    .collect();
                let (b, d, lo, hi) = (vec("b"), vec("d"), vec("lo"), vec("hi"));
                let reference = by_clarabel(&a, &b, &d, &lo, &hi);
                let clarabel_solved = matches!(
                    reference.status,
                    clarabel::solver::SolverStatus::Solved
                        | clarabel::solver::SolverStatus::AlmostSolved
                );
                let Some(s) = solve_box_qp(&a, &b, &d, &lo, &hi) else {
                    assert!(
                        !clarabel_solved,
                        "{study} QP {k}: declined, clarabel solved it"
                    );
                    continue;
                };
                solved += 1;
                assert_kkt(&a, &d, &lo, &hi, &s);
                let cost = |x: &[f64]| x.iter().zip(&d).map(|(p, q)| 0.5 * q * p * p).sum::<f64>();
                if clarabel_solved {
                    // L(x) = f(x) − yᵀ(A x − b) − μᵀ(x − x*), μ = D x* − Aᵀy, is convex with its
                    // minimum f(x*) at x*, so f(x*) ≤ f(c) − yᵀ(A c − b) − μᵀ(c − x*) for
                    // clarabel's point c, whose small infeasibility may lower its cost.
                    let c = &reference.x;
                    let mut bound = cost(c);
                    for (row, (bj, y)) in a.iter().zip(b.iter().zip(&s.y)) {
                        bound -= y * (row.iter().zip(c).map(|(p, q)| p * q).sum::<f64>() - bj);
                    }
                    for i in 0..d.len() {
                        let aty: f64 = a.iter().zip(&s.y).map(|(row, y)| row[i] * y).sum();
                        bound -= (d[i] * s.x[i] - aty) * (c[i] - s.x[i]);
                    }
                    assert!(
                        cost(&s.x) <= bound + 1e-11 * bound.abs().max(1.0),
                        "{study} QP {k}: cost {} above the bound {bound} from clarabel's point \
                         (cost {})",
                        cost(&s.x),
                        cost(c)
                    );
                }
            }
        }
        assert_eq!(solved, 31, "the stored problems hold 31 feasible QPs");
    }
}
