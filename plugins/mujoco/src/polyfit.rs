//! Least-squares quartic fits for MuJoCo joint equalities, which couple two joints by
//! y − y0 = a0 + a1·u + a2·u² + a3·u³ + a4·u⁴ with u = x − x0 (x0, y0 the joints' reference
//! values). Pure numerics; units are those of the coupled values (rad or m).

/// Number of samples a fit uses over the independent coordinate's range.
pub const FIT_SAMPLES: usize = 401;

/// A quartic in u = x − x0 and how far it is from the function it replaces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarticFit {
    /// a0 … a4 (MuJoCo's `polycoef`), units of y per unit of u^k.
    pub coefficients: [f64; 5],
    /// Largest |fit − f| over the samples (units of y).
    pub max_error: f64,
}

/// Fits g(u) ≈ f(x0 + u) − f(x0) with g(0) = 0 (a0 = 0) over x ∈ [lo, hi] ([`FIT_SAMPLES`]
/// evenly spaced samples, least squares on u scaled to [−1, 1] for conditioning). Inputs: `f` (y from x), `x0`, the
/// interval. Output: the coefficients and the largest sample error. A polynomial of degree ≤ 4
/// is reproduced to rounding (`max_error` ~1e-15 of its values).
pub fn fit_quartic(f: impl Fn(f64) -> f64, x0: f64, lo: f64, hi: f64) -> QuarticFit {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let y0 = f(x0);
    let half = ((hi - x0).abs().max((lo - x0).abs())).max(1e-12);
    let n = FIT_SAMPLES;
    let samples: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let x = lo + (hi - lo) * i as f64 / (n - 1) as f64;
            ((x - x0) / half, f(x) - y0)
        })
        .collect();
    // Normal equations A c = b in the scaled variable v = u / half.
    let mut a = [[0.0; 5]; 5];
    let mut b = [0.0; 5];
    for &(v, y) in &samples {
        let pow = [1.0, v, v * v, v * v * v, v * v * v * v];
        for r in 0..5 {
            b[r] += pow[r] * y;
            for c in 0..5 {
                a[r][c] += pow[r] * pow[c];
            }
        }
    }
    // a0 = 0: the quartic passes through the reference, so the default pose (qpos0) satisfies
    // the equality exactly.
    a[0] = [0.0; 5];
    for row in a.iter_mut() {
        row[0] = 0.0;
    }
    a[0][0] = 1.0;
    b[0] = 0.0;
    let scaled = solve5(a, b);
    let mut coefficients = [0.0; 5];
    for (k, c) in coefficients.iter_mut().enumerate() {
        *c = scaled[k] / half.powi(k as i32);
    }
    let max_error = samples
        .iter()
        .map(|&(v, y)| (eval_quartic(&coefficients, v * half) - y).abs())
        .fold(0.0, f64::max);
    QuarticFit {
        coefficients,
        max_error,
    }
}

/// a0 + a1·u + … + a4·u⁴.
pub fn eval_quartic(c: &[f64; 5], u: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, a| acc * u + a)
}

/// d/du of [`eval_quartic`].
pub fn quartic_slope(c: &[f64; 5], u: f64) -> f64 {
    c[1] + u * (2.0 * c[2] + u * (3.0 * c[3] + u * 4.0 * c[4]))
}

/// Solves the 5×5 system by Gaussian elimination with partial pivoting (a singular system, as
/// from a zero-width interval, gives the least-norm-ish answer of zeroing the pivotless rows).
fn solve5(mut a: [[f64; 5]; 5], mut b: [f64; 5]) -> [f64; 5] {
    for col in 0..5 {
        let piv = (col..5)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, piv);
        b.swap(col, piv);
        if a[col][col].abs() < 1e-300 {
            continue;
        }
        for r in col + 1..5 {
            let f = a[r][col] / a[col][col];
            let pivot_row = a[col];
            for (x, p) in a[r].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [0.0; 5];
    for r in (0..5).rev() {
        if a[r][r].abs() < 1e-300 {
            continue;
        }
        let s: f64 = (r + 1..5).map(|c| a[r][c] * x[c]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_quartic_about_the_reference() {
        let f = |x: f64| 0.3 - 1.5 * x + 0.25 * x * x - 0.02 * x.powi(4);
        let fit = fit_quartic(f, 0.4, -2.0, 2.0);
        assert!(fit.max_error < 1e-12, "{fit:?}");
        for u in [-1.0, 0.3, 1.2] {
            let want = f(0.4 + u) - f(0.4);
            assert!((eval_quartic(&fit.coefficients, u) - want).abs() < 1e-12);
        }
        // d/du at u = 0 is f'(x0).
        let slope = -1.5 + 0.5 * 0.4 - 0.08 * 0.4f64.powi(3);
        assert!((quartic_slope(&fit.coefficients, 0.0) - slope).abs() < 1e-12);
    }

    #[test]
    fn reports_the_error_of_a_function_it_cannot_carry() {
        let fit = fit_quartic(|x: f64| x.abs(), 0.0, -1.0, 1.0);
        assert!(fit.max_error > 1e-3 && fit.max_error < 0.3, "{fit:?}");
        assert_eq!(fit.coefficients[0], 0.0);
    }
}
