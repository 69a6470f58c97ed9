//! The distributions a sweep draws a parameter from (`param(name, #{ dist, nominal, lo, hi, sd })`),
//! each as its inverse cumulative distribution function (quantile) of a uniform u in (0, 1), so
//! that Monte Carlo, Latin hypercube and Saltelli designs share one transformation.
//!
//! * `uniform`: U(lo, hi).
//! * `normal`: N(nominal, sd²) truncated to [lo, hi].
//! * `lognormal`: ln X ~ N(ln nominal, sd²) (sd of the logarithm, so nominal is the median),
//!   truncated to [lo, hi].
//! * `triangular`: lo, mode = nominal, hi.
//!
//! Truncation maps u onto [F(lo), F(hi)] before inverting, which keeps each sample inside the
//! declared plausible range.

use super::SweepError;

/// A parameter's distribution (all values in the parameter's unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Uniform on [lo, hi].
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Normal with mean and standard deviation, truncated to [lo, hi].
    Normal {
        /// Mean (the nominal value).
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
        /// Lower end of the truncation.
        lo: f64,
        /// Upper end of the truncation.
        hi: f64,
    },
    /// Lognormal: ln X normal with median `median` and log-sd `sigma`, truncated to [lo, hi].
    LogNormal {
        /// Median (the nominal value, > 0).
        median: f64,
        /// Standard deviation of ln X (> 0).
        sigma: f64,
        /// Lower end of the truncation (≥ 0).
        lo: f64,
        /// Upper end of the truncation.
        hi: f64,
    },
    /// Triangular on [lo, hi] with its mode.
    Triangular {
        /// Lower end.
        lo: f64,
        /// Mode (the nominal value).
        mode: f64,
        /// Upper end.
        hi: f64,
    },
}

impl Distribution {
    /// The distribution named `dist` ("uniform", "normal", "lognormal", "triangular") with the
    /// parameter's `nominal`, `lo`, `hi` and `sd`; errors name the parameter and what is wrong.
    pub fn new(
        param: &str,
        dist: &str,
        nominal: f64,
        lo: f64,
        hi: f64,
        sd: Option<f64>,
    ) -> Result<Distribution, SweepError> {
        let bad = |reason: String| SweepError::Distribution {
            param: param.to_string(),
            reason,
        };
        if !(lo.is_finite() && hi.is_finite() && nominal.is_finite()) {
            return Err(bad(format!(
                "lo, nominal and hi must be finite, got {lo}, {nominal}, {hi}"
            )));
        }
        if lo >= hi {
            return Err(bad(format!("lo ({lo}) must be below hi ({hi})")));
        }
        let need_sd = || match sd {
            Some(s) if s.is_finite() && s > 0.0 => Ok(s),
            Some(s) => Err(bad(format!("sd must be finite and > 0, got {s}"))),
            None => Err(bad(format!("dist \"{dist}\" needs sd"))),
        };
        let d = match dist {
            "uniform" => Distribution::Uniform { lo, hi },
            "normal" => Distribution::Normal {
                mean: nominal,
                sd: need_sd()?,
                lo,
                hi,
            },
            "lognormal" => {
                if nominal <= 0.0 || lo < 0.0 {
                    return Err(bad(format!(
                        "a lognormal needs nominal > 0 and lo ≥ 0, got nominal {nominal}, lo {lo}"
                    )));
                }
                Distribution::LogNormal {
                    median: nominal,
                    sigma: need_sd()?,
                    lo,
                    hi,
                }
            }
            "triangular" => {
                if !(lo <= nominal && nominal <= hi) {
                    return Err(bad(format!(
                        "a triangular needs lo ≤ nominal ≤ hi, got {lo}, {nominal}, {hi}"
                    )));
                }
                Distribution::Triangular {
                    lo,
                    mode: nominal,
                    hi,
                }
            }
            other => {
                return Err(bad(format!(
                    "unknown dist \"{other}\"; use uniform, normal, lognormal or triangular"
                )));
            }
        };
        if sd.is_some()
            && matches!(
                d,
                Distribution::Uniform { .. } | Distribution::Triangular { .. }
            )
        {
            return Err(bad(format!("dist \"{dist}\" takes no sd")));
        }
        Ok(d)
    }

    /// The value whose cumulative probability is `u` ∈ (0, 1).
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * u,
            Distribution::Normal { mean, sd, lo, hi } => {
                let (a, b) = (normal_cdf((lo - mean) / sd), normal_cdf((hi - mean) / sd));
                (mean + sd * normal_quantile(a + (b - a) * u)).clamp(lo, hi)
            }
            Distribution::LogNormal {
                median,
                sigma,
                lo,
                hi,
            } => {
                let mu = median.ln();
                let z = |x: f64| {
                    if x <= 0.0 {
                        f64::NEG_INFINITY
                    } else {
                        (x.ln() - mu) / sigma
                    }
                };
                let (a, b) = (normal_cdf(z(lo)), normal_cdf(z(hi)));
                (mu + sigma * normal_quantile(a + (b - a) * u))
                    .exp()
                    .clamp(lo, hi)
            }
            Distribution::Triangular { lo, mode, hi } => {
                let c = (mode - lo) / (hi - lo);
                if u < c {
                    lo + ((hi - lo) * (mode - lo) * u).sqrt()
                } else {
                    hi - ((hi - lo) * (hi - mode) * (1.0 - u)).sqrt()
                }
            }
        }
    }
}

/// Standard normal cumulative distribution Φ(z) = ½ erfc(−z/√2) (libm's erfc).
pub fn normal_cdf(z: f64) -> f64 {
    if z == f64::NEG_INFINITY {
        return 0.0;
    }
    if z == f64::INFINITY {
        return 1.0;
    }
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// Standard normal quantile Φ⁻¹(p) for p ∈ (0, 1): P. J. Acklam's rational approximation
/// (relative error < 1.2e-9) refined by one Halley step on Φ, which brings it to about machine
/// precision. p ≤ 0 gives −∞ and p ≥ 1 gives +∞.
pub fn normal_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383_577_518_672_69e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let low = 0.02425;
    let x = if p < low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // One Halley step: e = Φ(x) − p, u = e·√(2π)·exp(x²/2), x ← x − u/(1 + x·u/2).
    let e = normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (x * x / 2.0).exp();
    x - u / (1.0 + x * u / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_inverts_the_cdf() {
        for &p in &[1e-10, 1e-4, 0.01, 0.2, 0.5, 0.7, 0.975, 0.9999] {
            let x = normal_quantile(p);
            assert!((normal_cdf(x) - p).abs() < 1e-14 * p.max(1e-3), "{p}");
        }
        assert!((normal_quantile(0.975) - 1.959963984540054).abs() < 1e-12);
        assert_eq!(normal_quantile(0.5), 0.0);
    }

    #[test]
    fn quantiles_have_the_closed_forms() {
        let u = Distribution::new("x", "uniform", 1.0, 0.0, 4.0, None).unwrap();
        assert_eq!(u.quantile(0.25), 1.0);
        let t = Distribution::new("x", "triangular", 1.0, 0.0, 4.0, None).unwrap();
        // F(mode) = (mode − lo)/(hi − lo) = 0.25.
        assert!((t.quantile(0.25) - 1.0).abs() < 1e-15);
        assert!((t.quantile(1.0) - 4.0).abs() < 1e-15);
        // Untruncated in effect (±10 sd): the median is the mean and q(Φ(1)) = mean + sd.
        let n = Distribution::new("x", "normal", 2.0, -100.0, 100.0, Some(0.5)).unwrap();
        assert!((n.quantile(0.5) - 2.0).abs() < 1e-12);
        assert!((n.quantile(normal_cdf(1.0)) - 2.5).abs() < 1e-9);
        // Truncated to [1.5, 2.5] = ±1 sd: the ends map onto the bounds.
        let tn = Distribution::new("x", "normal", 2.0, 1.5, 2.5, Some(0.5)).unwrap();
        assert!((tn.quantile(1e-12) - 1.5).abs() < 1e-9);
        assert!((tn.quantile(0.5) - 2.0).abs() < 1e-12);
        let ln = Distribution::new("x", "lognormal", 2.0, 0.0, 1e6, Some(0.3)).unwrap();
        assert!((ln.quantile(0.5) - 2.0).abs() < 1e-12);
        assert!((ln.quantile(normal_cdf(1.0)) - 2.0 * 0.3f64.exp()).abs() < 1e-9);
    }

    #[test]
    fn bad_distributions_are_refused_with_the_reason() {
        let e = |d: &str, lo: f64, hi: f64, sd: Option<f64>| {
            Distribution::new("wrap", d, 1.0, lo, hi, sd)
                .unwrap_err()
                .to_string()
        };
        assert!(e("uniform", 2.0, 1.0, None).contains("below hi"));
        assert!(e("normal", 0.0, 2.0, None).contains("needs sd"));
        assert!(e("normal", 0.0, 2.0, Some(-1.0)).contains("sd must be"));
        assert!(e("gamma", 0.0, 2.0, None).contains("unknown dist"));
        assert!(e("lognormal", -1.0, 2.0, Some(0.1)).contains("lo ≥ 0"));
        assert!(e("triangular", 1.5, 2.0, None).contains("lo ≤ nominal"));
        assert!(e("uniform", 0.0, 2.0, Some(0.1)).contains("takes no sd"));
        assert!(e("normal", 0.0, 2.0, None).contains("wrap"));
    }
}
