//! The Rerun recording of a finished sweep (`sweep.rrd` beside samples.csv), the same three
//! plots as the SVGs:
//!
//! | entity | archetype |
//! |---|---|
//! | `sweep/<posture>/<variant>/histogram` | `BarChart`: λ* counts in 20 equal bins (static) |
//! | `sweep/<posture>/<variant>/histogram_range` | `TextDocument`: the bins' range and the infeasible count |
//! | `sweep/<posture>/<variant>/max_vertical_grf_bw` | `Scalars`: λ* (BW) of each sample on the `sample` timeline (row index) |
//! | `sweep/sobol/<output>/first`, `…/total` | `BarChart`: Sobol indices per parameter, sweep.json's parameter order (sobol design) |
//! | `sweep/grid/<posture>/<variant>` | `Tensor` (y levels × x levels) of λ*, NaN where infeasible (grid design with two parameters) |
//!
//! The numbers are those of samples.csv and summary.json; binning is
//! [`paleomech_engine::sweep::histogram`], shared with the SVG.

use std::path::{Path, PathBuf};

use paleomech_engine::sweep::{Design, Plan, SampleOutcome, SweepSummary, histogram};
use paleomech_rerun::record::{log, path as entity_path};
use paleomech_rerun::{RecordProblems, Recording, RecordingSink};
use re_sdk_types::archetypes::{BarChart, Scalars, Tensor, TextDocument};
use re_sdk_types::components::MediaType;
use re_sdk_types::datatypes::{TensorBuffer, TensorData};

use super::CliError;

/// The timeline of the per-sample scalars: sequence = the sample's row in the design.
pub const SAMPLE_TIMELINE: &str = "sample";

/// Entity path parts of a "posture/variant" combination name.
fn parts(combination: &str) -> Vec<&str> {
    combination.split('/').collect()
}

/// Writes `out/sweep.rrd`: λ* histograms and per-sample values of every combination, the Sobol
/// bars (when the summary has indices) and the λ* map of a two-parameter grid. Returns the
/// path written.
pub fn record_sweep(
    out: &Path,
    plan: &Plan,
    params: &[String],
    combinations: &[String],
    samples: &[SampleOutcome],
    summary: &SweepSummary,
) -> Result<PathBuf, CliError> {
    let target = out.join("sweep.rrd");
    let rec = Recording::open(&RecordingSink::File(target.clone()), "paleomech_sweep")
        .map_err(|e| CliError::user(format!("{}: {e}", target.display())))?
        .ok_or_else(|| CliError::Internal("the sweep recording did not open".into()))?;
    let stream = rec.stream().clone();
    let mut problems = RecordProblems::default();
    for (k, name) in combinations.iter().enumerate() {
        let values: Vec<f64> = samples
            .iter()
            .filter_map(|s| s.combinations.get(k)?.max_vertical_grf_bw)
            .collect();
        let at = |leaf: &str| {
            let mut p = vec!["sweep"];
            p.extend(parts(name));
            p.push(leaf);
            entity_path(&p)
        };
        let infeasible = samples.len() - values.iter().filter(|x| x.is_finite()).count();
        if let Some(h) = histogram(&values, 20) {
            let counts: Vec<f64> = h.counts.iter().map(|c| *c as f64).collect();
            log(
                &stream,
                at("histogram"),
                &BarChart::new(counts),
                true,
                &mut problems,
            );
            log(
                &stream,
                at("histogram_range"),
                &TextDocument::new(format!(
                    "λ* of {name}: 20 equal bins from {} to {} BW; {} samples, {infeasible} infeasible",
                    h.lo,
                    h.hi,
                    samples.len()
                ))
                .with_media_type(MediaType::markdown()),
                true,
                &mut problems,
            );
        }
        for s in samples {
            let Some(x) = s.combinations.get(k).and_then(|c| c.max_vertical_grf_bw) else {
                continue;
            };
            stream.set_time_sequence(SAMPLE_TIMELINE, s.row as i64);
            log(
                &stream,
                at("max_vertical_grf_bw"),
                &Scalars::single(x),
                false,
                &mut problems,
            );
        }
    }
    if let Some(sobol) = &summary.sobol {
        for (output, by_param) in sobol {
            let index = |f: fn(&paleomech_engine::sweep::SobolIndex) -> f64| -> Vec<f64> {
                params
                    .iter()
                    .map(|p| by_param.get(p).map(f).unwrap_or(f64::NAN))
                    .collect()
            };
            for (leaf, values) in [("first", index(|i| i.first)), ("total", index(|i| i.total))] {
                let mut p = vec!["sweep", "sobol"];
                p.extend(parts(output));
                p.push(leaf);
                log(
                    &stream,
                    entity_path(&p),
                    &BarChart::new(values),
                    true,
                    &mut problems,
                );
            }
        }
    }
    if let Design::Grid(levels) = plan.design()
        && levels.len() == 2
    {
        let (nx, ny) = (levels[0], levels[1]);
        for (k, name) in combinations.iter().enumerate() {
            // Row r of the design is (x level r / ny, y level r % ny); the tensor is y × x.
            let mut cells = vec![f64::NAN; nx * ny];
            for s in samples {
                let (i, j) = (s.row / ny, s.row % ny);
                if let Some(x) = s.combinations.get(k).and_then(|c| c.max_vertical_grf_bw)
                    && i < nx
                {
                    cells[j * nx + i] = x;
                }
            }
            let mut p = vec!["sweep", "grid"];
            p.extend(parts(name));
            let data = TensorData::new(vec![ny as u64, nx as u64], TensorBuffer::F64(cells.into()))
                .with_dim_names([params[1].as_str(), params[0].as_str()]);
            log(
                &stream,
                entity_path(&p),
                &Tensor::new(data),
                true,
                &mut problems,
            );
        }
    }
    if let Some(p) = problems.0.first() {
        return Err(CliError::Internal(format!("sweep recording: {p}")));
    }
    rec.finish()
        .map_err(|e| CliError::user(format!("{}: {e}", target.display())))?
        .ok_or_else(|| CliError::Internal("the sweep recording wrote no file".into()))
}
