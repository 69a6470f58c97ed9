//! Summary statistics of sweep outputs: mean, sample standard deviation, quantiles and
//! histograms.

use serde::Serialize;

/// Mean, sample standard deviation (n − 1) and the 5 %, 50 % and 95 % quantiles of the finite
/// values of an output, with how many there were.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// Number of finite values summarised.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one value).
    pub sd: f64,
    /// 5 % quantile.
    pub q05: f64,
    /// Median.
    pub q50: f64,
    /// 95 % quantile.
    pub q95: f64,
}

/// Quantile `p` ∈ [0, 1] of sorted `values` by linear interpolation between order statistics
/// (Hyndman & Fan 1996 type 7, R's and NumPy's default). `values` must be sorted and non-empty.
pub fn quantile_sorted(values: &[f64], p: f64) -> f64 {
    let h = (values.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(values.len() - 1);
    values[lo] + (h - lo as f64) * (values[hi] - values[lo])
}

/// The [`Summary`] of the finite entries of `values`; None when there is none.
pub fn summarise(values: &[f64]) -> Option<Summary> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    Some(Summary {
        n,
        mean,
        sd,
        q05: quantile_sorted(&v, 0.05),
        q50: quantile_sorted(&v, 0.5),
        q95: quantile_sorted(&v, 0.95),
    })
}

/// Equal-width bins over the finite range [lo, hi] of some values.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Smallest finite value (the left edge of the first bin).
    pub lo: f64,
    /// Largest finite value (the right edge of the last bin).
    pub hi: f64,
    /// Count per bin; bin i covers [lo + i w, lo + (i + 1) w) with w = (hi − lo) / bins, the
    /// last bin closed (holds hi). When all values are equal every value is in bin 0.
    pub counts: Vec<usize>,
}

/// The [`Histogram`] of the finite entries of `values` in `bins` equal-width bins (at least
/// one); None when no value is finite.
pub fn histogram(values: &[f64], bins: usize) -> Option<Histogram> {
    let bins = bins.max(1);
    let finite = || values.iter().copied().filter(|x| x.is_finite());
    let (lo, hi) = finite().fold(None, |acc: Option<(f64, f64)>, x| match acc {
        None => Some((x, x)),
        Some((a, b)) => Some((a.min(x), b.max(x))),
    })?;
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut counts = vec![0usize; bins];
    for x in finite() {
        let i = (((x - lo) / span) * bins as f64).floor();
        counts[(i.max(0.0) as usize).min(bins - 1)] += 1;
    }
    Some(Histogram { lo, hi, counts })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_bins_equal_widths_and_skips_non_finite() {
        let v = [
            0.0,
            0.1,
            0.25,
            0.5,
            0.74,
            0.75,
            1.0,
            f64::NAN,
            f64::INFINITY,
        ];
        let h = histogram(&v, 4).unwrap();
        assert_eq!((h.lo, h.hi), (0.0, 1.0));
        // [0, .25): 0, .1; [.25, .5): .25; [.5, .75): .5, .74; [.75, 1]: .75, 1.
        assert_eq!(h.counts, vec![2, 1, 2, 2]);
        assert_eq!(histogram(&[2.0, 2.0], 3).unwrap().counts, vec![2, 0, 0]);
        assert!(histogram(&[f64::NAN], 3).is_none());
        assert_eq!(histogram(&[1.0], 0).unwrap().counts, vec![1]);
    }

    #[test]
    fn summary_of_one_to_five_has_the_closed_forms() {
        let s = summarise(&[5.0, 1.0, f64::NAN, 3.0, 2.0, 4.0]).unwrap();
        assert_eq!(s.n, 5);
        assert_eq!(s.mean, 3.0);
        assert!((s.sd - 2.5f64.sqrt()).abs() < 1e-15);
        assert_eq!(s.q50, 3.0);
        // Type 7: h = 4 × 0.05 = 0.2 → 1 + 0.2 × (2 − 1).
        assert!((s.q05 - 1.2).abs() < 1e-15);
        assert!((s.q95 - 4.8).abs() < 1e-15);
        assert!(summarise(&[f64::NAN]).is_none());
    }
}
