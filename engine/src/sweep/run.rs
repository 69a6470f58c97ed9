//! Running a sweep: each row of a [`Plan`] gives the parameters' values, the scene is re-evaluated
//! with them and its study solved (by a caller-supplied closure, so the engine stays free of file
//! formats), and every combination's outcome is recorded, an infeasible one with its reason.
//! Rows run in parallel (rayon) and come back in row order; a row's values depend only on the
//! plan, so results are identical for any thread count and any sharding.

use std::collections::BTreeMap;
use std::ops::Range;

use rayon::prelude::*;
use serde::Serialize;

use super::design::Plan;
use super::sobol::{SobolIndex, sobol_indices};
use super::stats::{Summary, summarise};
use super::{Design, SweepError};
use crate::optimize::study::StudyResults;
use crate::scene::param_api::ParamSpec;

/// What one combination (posture × strength variant) gave in one sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CombinationOutcome {
    /// λ* (BW); None when infeasible or failed.
    pub max_vertical_grf_bw: Option<f64>,
    /// The LP's weak-link joint.
    pub weak_link: Option<String>,
    /// The joint whose extensors are most activated (the paper's weak link).
    pub weak_link_by_activation: Option<String>,
    /// Speed (m/s) from the BIRDS model, when λ* is in its range.
    pub speed_m_s: Option<f64>,
    /// Mean activation over all muscles at λ* (0–1).
    pub mean_activation: Option<f64>,
    /// Why it could not be solved.
    pub error: Option<String>,
}

/// One row of a sweep: its parameter values and every combination's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleOutcome {
    /// Row index in the plan.
    pub row: usize,
    /// Parameter values (parameter units), in the sweep's parameter order.
    pub values: Vec<f64>,
    /// Outcomes per combination, in the sweep's combination order.
    pub combinations: Vec<CombinationOutcome>,
    /// Why the whole sample failed (the scene or the study could not be built), if it did.
    pub error: Option<String>,
}

/// The values of row `row` of `plan` for `params`: probabilities through each parameter's
/// quantile function, grid fractions linearly over [lo, hi].
pub fn row_values(params: &[ParamSpec], plan: &Plan, row: usize) -> Vec<f64> {
    plan.point(row)
        .iter()
        .zip(params)
        .map(|(u, p)| {
            if plan.probabilities() {
                p.distribution.quantile(*u)
            } else {
                p.lo + (p.hi - p.lo) * u
            }
        })
        .collect()
}

/// The "posture/variant" names of a study's combinations, in its order.
pub fn combination_names(results: &StudyResults) -> Vec<String> {
    results
        .combinations
        .iter()
        .map(|c| format!("{}/{}", c.posture, c.variant))
        .collect()
}

/// Runs rows `rows` of `plan`: for each, `evaluate(overrides)` (parameter name → value) must
/// re-evaluate the scene and return its study; the outcomes of the combinations named in
/// `combinations` are recorded (a combination missing from a sample's study is an error of that
/// combination). Parallel over rows, returned in row order.
pub fn run_rows<F>(
    params: &[ParamSpec],
    plan: &Plan,
    rows: Range<usize>,
    combinations: &[String],
    evaluate: F,
) -> Vec<SampleOutcome>
where
    F: Fn(&BTreeMap<String, f64>) -> Result<StudyResults, String> + Sync,
{
    rows.into_par_iter()
        .map(|row| {
            let values = row_values(params, plan, row);
            let overrides: BTreeMap<String, f64> = params
                .iter()
                .zip(&values)
                .map(|(p, v)| (p.name.clone(), *v))
                .collect();
            match evaluate(&overrides) {
                Ok(r) => SampleOutcome {
                    row,
                    values,
                    combinations: combinations
                        .iter()
                        .map(|name| outcome_of(&r, name))
                        .collect(),
                    error: None,
                },
                Err(e) => SampleOutcome {
                    row,
                    values,
                    combinations: combinations
                        .iter()
                        .map(|_| failed(format!("sample failed: {e}")))
                        .collect(),
                    error: Some(e),
                },
            }
        })
        .collect()
}

fn failed(error: String) -> CombinationOutcome {
    CombinationOutcome {
        max_vertical_grf_bw: None,
        weak_link: None,
        weak_link_by_activation: None,
        speed_m_s: None,
        mean_activation: None,
        error: Some(error),
    }
}

fn outcome_of(r: &StudyResults, name: &str) -> CombinationOutcome {
    let Some(c) = r
        .combinations
        .iter()
        .find(|c| format!("{}/{}", c.posture, c.variant) == name)
    else {
        return failed(format!("the sample's study has no combination {name}"));
    };
    let mean_activation = (!c.activations.is_empty())
        .then(|| c.activations.values().sum::<f64>() / c.activations.len() as f64);
    CombinationOutcome {
        max_vertical_grf_bw: c.max_vertical_grf_bw,
        weak_link: c.weak_link.clone(),
        weak_link_by_activation: c.weak_link_by_activation.clone(),
        speed_m_s: c.speed_m_s,
        mean_activation,
        error: c.error.clone().or_else(|| {
            c.max_vertical_grf_bw
                .is_none()
                .then(|| "no maximal load".to_string())
        }),
    }
}

/// Counts of failed (sample, combination) pairs by reason (digits replaced by `#`, so reasons
/// that differ only in numbers are counted together).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Failures {
    /// Number of failed (sample, combination) pairs.
    pub count: usize,
    /// Reason → count.
    pub reasons: BTreeMap<String, usize>,
}

/// `summary.json` of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Hash of the scene the sweep ran (see [`scene_hash`]).
    pub scene_hash: String,
    /// The seed.
    pub seed: u64,
    /// The design ("mc", "lhs", "sobol", "grid").
    pub design: String,
    /// Number of rows (model evaluations).
    pub n_samples: usize,
    /// The parameters varied, in column order.
    pub params: Vec<String>,
    /// Output name (`<posture>/<variant>/max_vertical_grf_bw`, `…/speed_m_s`) → summary.
    pub outputs: BTreeMap<String, Summary>,
    /// Failures.
    pub failures: Failures,
    /// Output → parameter → Sobol indices (design `sobol` only).
    pub sobol: Option<BTreeMap<String, BTreeMap<String, SobolIndex>>>,
    /// Output → number of base rows the Sobol indices used (infeasible ones left out).
    pub sobol_rows_used: Option<BTreeMap<String, usize>>,
}

/// FNV-1a (64 bit) of `bytes` as 16 hex digits: the identity of a scene's text in shard files.
pub fn scene_hash(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The summary of all `samples` (every row of `plan`, in row order) of a sweep over `params`
/// and `combinations`. Sobol indices of λ* (per combination) for a Saltelli plan, with
/// `bootstrap` resamples seeded by the sweep's seed.
#[allow(clippy::too_many_arguments)]
pub fn summarise_sweep(
    scene_hash: &str,
    seed: u64,
    plan: &Plan,
    params: &[String],
    combinations: &[String],
    samples: &[SampleOutcome],
    bootstrap: usize,
) -> Result<SweepSummary, SweepError> {
    if samples.len() != plan.rows() || samples.iter().enumerate().any(|(i, s)| s.row != i) {
        return Err(SweepError::Design(format!(
            "the sweep has {} of its {} rows, or they are out of order",
            samples.len(),
            plan.rows()
        )));
    }
    let mut outputs = BTreeMap::new();
    let mut failures = Failures::default();
    let column = |k: usize, f: &dyn Fn(&CombinationOutcome) -> Option<f64>| -> Vec<f64> {
        samples
            .iter()
            .map(|s| f(&s.combinations[k]).unwrap_or(f64::NAN))
            .collect()
    };
    for (k, name) in combinations.iter().enumerate() {
        for (out, f) in [
            (
                "max_vertical_grf_bw",
                (&|c: &CombinationOutcome| c.max_vertical_grf_bw)
                    as &dyn Fn(&CombinationOutcome) -> Option<f64>,
            ),
            ("speed_m_s", &|c: &CombinationOutcome| c.speed_m_s),
        ] {
            if let Some(s) = summarise(&column(k, f)) {
                outputs.insert(format!("{name}/{out}"), s);
            }
        }
        for s in samples {
            if let Some(e) = &s.combinations[k].error {
                failures.count += 1;
                let reason: String = e
                    .chars()
                    .map(|c| if c.is_ascii_digit() { '#' } else { c })
                    .collect();
                *failures.reasons.entry(reason).or_default() += 1;
            }
        }
    }
    let (sobol, sobol_rows_used) = if *plan.design() == Design::Saltelli {
        let kp = params.len();
        let mut all = BTreeMap::new();
        let mut used = BTreeMap::new();
        for (k, name) in combinations.iter().enumerate() {
            let f = column(k, &|c: &CombinationOutcome| c.max_vertical_grf_bw);
            let n = plan.base_rows();
            let at = |i: usize, m: usize| f[i * (kp + 2) + m];
            let fa: Vec<f64> = (0..n).map(|i| at(i, 0)).collect();
            let fb: Vec<f64> = (0..n).map(|i| at(i, 1)).collect();
            let fab: Vec<Vec<f64>> = (0..kp)
                .map(|j| (0..n).map(|i| at(i, 2 + j)).collect())
                .collect();
            let output = format!("{name}/max_vertical_grf_bw");
            match sobol_indices(&fa, &fb, &fab, bootstrap, seed) {
                Ok((ix, rows)) => {
                    all.insert(
                        output.clone(),
                        params.iter().cloned().zip(ix).collect::<BTreeMap<_, _>>(),
                    );
                    used.insert(output, rows);
                }
                Err(e) => {
                    *failures
                        .reasons
                        .entry(format!("{output}: no Sobol indices: {e}"))
                        .or_default() += 1;
                }
            }
        }
        (Some(all), Some(used))
    } else {
        (None, None)
    };
    Ok(SweepSummary {
        scene_hash: scene_hash.to_string(),
        seed,
        design: plan.design().name().to_string(),
        n_samples: plan.rows(),
        params: params.to_vec(),
        outputs,
        failures,
        sobol,
        sobol_rows_used,
    })
}

/// Rows of shard `index` of `count` (0 ≤ index < count) of a plan with `rows` rows: contiguous
/// slices whose sizes differ by at most one.
pub fn shard_rows(rows: usize, index: usize, count: usize) -> Result<Range<usize>, SweepError> {
    if count == 0 || index >= count {
        return Err(SweepError::Design(format!(
            "--shard {index}/{count}: needs 0 ≤ I < N"
        )));
    }
    Ok(index * rows / count..(index + 1) * rows / count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_rows() {
        let mut next = 0;
        for i in 0..7 {
            let r = shard_rows(100, i, 7).unwrap();
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, 100);
        assert!(shard_rows(10, 3, 3).is_err());
    }

    #[test]
    fn scene_hash_is_fnv1a() {
        // FNV-1a 64 of "a" (published test vector).
        assert_eq!(scene_hash(b"a"), "af63dc4c8601ec8c");
        assert_eq!(scene_hash(b""), "cbf29ce484222325");
    }
}
