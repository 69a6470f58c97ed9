//! Sobol sensitivity indices from a Saltelli design ([`super::design::Design::Saltelli`]):
//! first-order and total-effect indices by Jansen's estimators (Jansen 1999; Saltelli et al.
//! 2010, Table 2, estimators (f) and (j)), with percentile bootstrap intervals.
//!
//! With f_A, f_B and f_AB^(j) the model outputs on the rows of A, B and A_B^(j) (N each),
//! V = var(f_A ∪ f_B) (population variance of the 2N values),
//! S_j = (V − ½·mean((f_B − f_AB^(j))²)) / V and S_Tj = ½·mean((f_A − f_AB^(j))²) / V.
//! A base row with a non-finite output anywhere (an infeasible sample) is left out of every
//! index; the count used is reported.

use serde::Serialize;

use super::SweepError;
use super::random::below;

/// The indices of one parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SobolIndex {
    /// First-order index S_j.
    pub first: f64,
    /// Total-effect index S_Tj.
    pub total: f64,
    /// 95 % percentile-bootstrap interval of S_j.
    pub first_ci: [f64; 2],
    /// 95 % percentile-bootstrap interval of S_Tj.
    pub total_ci: [f64; 2],
}

/// Jansen estimates from the base rows `rows` (indices into the outputs).
fn estimate(fa: &[f64], fb: &[f64], fab: &[Vec<f64>], rows: &[usize]) -> Vec<(f64, f64)> {
    let n = rows.len() as f64;
    let mean = rows.iter().map(|&i| fa[i] + fb[i]).sum::<f64>() / (2.0 * n);
    let var = rows
        .iter()
        .map(|&i| (fa[i] - mean).powi(2) + (fb[i] - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n);
    fab.iter()
        .map(|f| {
            let d_b = rows.iter().map(|&i| (fb[i] - f[i]).powi(2)).sum::<f64>() / n;
            let d_a = rows.iter().map(|&i| (fa[i] - f[i]).powi(2)).sum::<f64>() / n;
            ((var - 0.5 * d_b) / var, 0.5 * d_a / var)
        })
        .collect()
}

/// Sobol indices of every parameter from outputs on a Saltelli design: `fa[i]`, `fb[i]` and
/// `fab[j][i]` for base row i and parameter j. `bootstrap` resamples (e.g. 200; 0 = intervals
/// equal to the estimate) seeded by `seed`. Returns the indices and the number of base rows used.
/// Errors when fewer than 2 usable base rows remain or the output does not vary.
pub fn sobol_indices(
    fa: &[f64],
    fb: &[f64],
    fab: &[Vec<f64>],
    bootstrap: usize,
    seed: u64,
) -> Result<(Vec<SobolIndex>, usize), SweepError> {
    let n = fa.len();
    if fb.len() != n || fab.iter().any(|f| f.len() != n) {
        return Err(SweepError::Design(
            "Sobol outputs: A, B and every A_B^(j) need the same number of rows".into(),
        ));
    }
    let rows: Vec<usize> = (0..n)
        .filter(|&i| fa[i].is_finite() && fb[i].is_finite() && fab.iter().all(|f| f[i].is_finite()))
        .collect();
    if rows.len() < 2 {
        return Err(SweepError::Design(format!(
            "Sobol indices need at least 2 base rows with finite outputs, got {}",
            rows.len()
        )));
    }
    let base = estimate(fa, fb, fab, &rows);
    if base.iter().any(|(s, t)| !(s.is_finite() && t.is_finite())) {
        return Err(SweepError::Design(
            "Sobol indices: the output does not vary over the samples".into(),
        ));
    }
    let mut draws: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(bootstrap); fab.len()];
    for b in 0..bootstrap {
        let resample: Vec<usize> = (0..rows.len())
            .map(|i| rows[below(seed, b as u64, i as u64, rows.len() as u64) as usize])
            .collect();
        for (j, e) in estimate(fa, fb, fab, &resample).into_iter().enumerate() {
            draws[j].push(e);
        }
    }
    let ci = |mut v: Vec<f64>, fallback: f64| -> [f64; 2] {
        v.retain(|x| x.is_finite());
        if v.is_empty() {
            return [fallback, fallback];
        }
        v.sort_by(f64::total_cmp);
        [
            super::stats::quantile_sorted(&v, 0.025),
            super::stats::quantile_sorted(&v, 0.975),
        ]
    };
    let out = base
        .iter()
        .zip(draws)
        .map(|(&(first, total), d)| SobolIndex {
            first,
            total,
            first_ci: ci(d.iter().map(|x| x.0).collect(), first),
            total_ci: ci(d.iter().map(|x| x.1).collect(), total),
        })
        .collect();
    Ok((out, rows.len()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::design::{Design, Plan};

    /// Runs `f` on a Saltelli design of `k` uniform parameters on [lo, hi] and returns the indices.
    fn indices(k: usize, n: usize, lo: f64, hi: f64, f: impl Fn(&[f64]) -> f64) -> Vec<SobolIndex> {
        let plan = Plan::new(Design::Saltelli, k, n, 2024).unwrap();
        let (mut fa, mut fb) = (vec![0.0; n], vec![0.0; n]);
        let mut fab = vec![vec![0.0; n]; k];
        for r in 0..plan.rows() {
            let x: Vec<f64> = plan.point(r).iter().map(|u| lo + (hi - lo) * u).collect();
            let (i, m) = (r / (k + 2), r % (k + 2));
            let y = f(&x);
            match m {
                0 => fa[i] = y,
                1 => fb[i] = y,
                _ => fab[m - 2][i] = y,
            }
        }
        sobol_indices(&fa, &fb, &fab, 50, 7).unwrap().0
    }

    /// Ishigami function (a = 7, b = 0.1) on [−π, π]³: S = (0.3139, 0.4424, 0),
    /// S_T = (0.5576, 0.4424, 0.2437) (closed form, Sobol' & Levitan 1999).
    #[test]
    fn ishigami_indices_to_1e_2_at_1e5_samples() {
        let (a, b) = (7.0, 0.1);
        let pi = std::f64::consts::PI;
        let v = a * a / 8.0 + b * pi.powi(4) / 5.0 + b * b * pi.powi(8) / 18.0 + 0.5;
        let v1 = 0.5 * (1.0 + b * pi.powi(4) / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = b * b * pi.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
        let want_first = [v1 / v, v2 / v, 0.0];
        let want_total = [(v1 + v13) / v, v2 / v, v13 / v];
        let got = indices(3, 100_000, -pi, pi, |x| {
            x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
        });
        for j in 0..3 {
            assert!(
                (got[j].first - want_first[j]).abs() < 1e-2,
                "S{j} {:?}",
                got[j]
            );
            assert!(
                (got[j].total - want_total[j]).abs() < 1e-2,
                "ST{j} {:?}",
                got[j]
            );
            assert!(got[j].first_ci[0] <= got[j].first && got[j].first <= got[j].first_ci[1]);
        }
    }

    /// Sobol' g-function with a = (0, 1, 4.5, 9, 99, 99, 99, 99) on [0, 1]⁸:
    /// V_j = 1/(3(1 + a_j)²), S_j = V_j / V, S_Tj = V_j Π_{i≠j}(1 + V_i) / V, V = Π(1 + V_j) − 1.
    #[test]
    fn g_function_indices_to_1e_2_at_1e5_samples() {
        let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];
        let vj: Vec<f64> = a
            .iter()
            .map(|a| 1.0 / (3.0 * (1.0 + a) * (1.0 + a)))
            .collect();
        let prod: f64 = vj.iter().map(|v| 1.0 + v).product();
        let v = prod - 1.0;
        let got = indices(8, 100_000, 0.0, 1.0, |x| {
            x.iter()
                .zip(&a)
                .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
                .product()
        });
        for j in 0..8 {
            let first = vj[j] / v;
            let total = vj[j] * prod / (1.0 + vj[j]) / v;
            assert!(
                (got[j].first - first).abs() < 1e-2,
                "S{j} {:?} vs {first}",
                got[j]
            );
            assert!(
                (got[j].total - total).abs() < 1e-2,
                "ST{j} {:?} vs {total}",
                got[j]
            );
        }
    }

    #[test]
    fn infeasible_rows_are_left_out_and_constant_outputs_refused() {
        let fa = [1.0, f64::NAN, 3.0, 2.0];
        let fb = [2.0, 1.0, 1.0, 3.0];
        let fab = vec![vec![1.5, 1.0, 2.0, 2.5]];
        let (_, used) = sobol_indices(&fa, &fb, &fab, 10, 1).unwrap();
        assert_eq!(used, 3);
        let c = [1.0; 4];
        assert!(sobol_indices(&c, &c, &[c.to_vec()], 0, 0).is_err());
    }
}
