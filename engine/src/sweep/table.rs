//! `samples.csv` (and each shard's part of it): one row per sample with every parameter value and
//! every combination's outputs, written with full precision (Rust's shortest round-trip
//! representation, so reading a shard back gives the same bits) and read back for merging.
//!
//! Columns: `row`, one per parameter, `error`, then for each combination `c` (`posture/variant`):
//! `c/max_vertical_grf_bw`, `c/weak_link`, `c/weak_link_by_activation`, `c/speed_m_s`,
//! `c/mean_activation`, `c/error`. An empty cell is "none" (an infeasible combination has an
//! empty λ* and its reason in `c/error`).

use csv::{ReaderBuilder, StringRecord, WriterBuilder};

use super::SweepError;
use super::run::{CombinationOutcome, SampleOutcome};

const FIELDS: [&str; 6] = [
    "max_vertical_grf_bw",
    "weak_link",
    "weak_link_by_activation",
    "speed_m_s",
    "mean_activation",
    "error",
];

/// The CSV text of `samples` with parameter columns `params` and combinations `combinations`.
pub fn write_samples(
    params: &[String],
    combinations: &[String],
    samples: &[SampleOutcome],
) -> String {
    let mut w = WriterBuilder::new().from_writer(Vec::new());
    let mut header = vec!["row".to_string()];
    header.extend(params.iter().cloned());
    header.push("error".into());
    for c in combinations {
        header.extend(FIELDS.iter().map(|f| format!("{c}/{f}")));
    }
    let num = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
    let text = |x: &Option<String>| x.clone().unwrap_or_default();
    // Writing into a Vec cannot fail.
    let _ = w.write_record(&header);
    for s in samples {
        let mut r = vec![s.row.to_string()];
        r.extend(s.values.iter().map(|v| v.to_string()));
        r.push(text(&s.error));
        for c in &s.combinations {
            r.extend([
                num(c.max_vertical_grf_bw),
                text(&c.weak_link),
                text(&c.weak_link_by_activation),
                num(c.speed_m_s),
                num(c.mean_activation),
                text(&c.error),
            ]);
        }
        let _ = w.write_record(&r);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// Reads `text` (from file `file`, for messages) written by [`write_samples`] with the same
/// `params` and `combinations`; errors name the file, the line and the column.
pub fn read_samples(
    file: &str,
    text: &str,
    params: &[String],
    combinations: &[String],
) -> Result<Vec<SampleOutcome>, SweepError> {
    let bad = |line: u64, what: String| SweepError::Design(format!("{file}:{line}: {what}"));
    let mut r = ReaderBuilder::new().from_reader(text.as_bytes());
    let header = r
        .headers()
        .map_err(|e| bad(1, format!("unreadable header: {e}")))?
        .clone();
    let expected = write_samples(params, combinations, &[]);
    let expected: Vec<&str> = expected.trim_end().split(',').collect();
    if header.iter().collect::<Vec<_>>() != expected {
        return Err(bad(
            1,
            "the columns differ from this sweep's (another scene or parameter list?)".into(),
        ));
    }
    let kp = params.len();
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let line = i as u64 + 2;
        let rec: StringRecord = rec.map_err(|e| bad(line, format!("malformed CSV: {e}")))?;
        let cell = |j: usize| rec.get(j).unwrap_or("");
        let num = |j: usize| -> Result<Option<f64>, SweepError> {
            let s = cell(j);
            if s.is_empty() {
                return Ok(None);
            }
            s.parse::<f64>().map(Some).map_err(|_| {
                bad(
                    line,
                    format!("column '{}' = '{s}' is not a number", &header[j]),
                )
            })
        };
        let text = |j: usize| (!cell(j).is_empty()).then(|| cell(j).to_string());
        let row = cell(0)
            .parse::<usize>()
            .map_err(|_| bad(line, format!("row '{}' is not an index", cell(0))))?;
        let values = (1..=kp)
            .map(|j| num(j)?.ok_or_else(|| bad(line, format!("empty value of {}", &header[j]))))
            .collect::<Result<Vec<_>, _>>()?;
        let mut combos = Vec::new();
        for k in 0..combinations.len() {
            let b = kp + 2 + 6 * k;
            combos.push(CombinationOutcome {
                max_vertical_grf_bw: num(b)?,
                weak_link: text(b + 1),
                weak_link_by_activation: text(b + 2),
                speed_m_s: num(b + 3)?,
                mean_activation: num(b + 4)?,
                error: text(b + 5),
            });
        }
        out.push(SampleOutcome {
            row,
            values,
            combinations: combos,
            error: text(kp + 1),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_round_trip_bit_for_bit() {
        let s = vec![SampleOutcome {
            row: 3,
            values: vec![0.1 + 0.2, 1e-300],
            combinations: vec![
                CombinationOutcome {
                    max_vertical_grf_bw: Some(std::f64::consts::PI),
                    weak_link: Some("r_ankle".into()),
                    weak_link_by_activation: Some("ankle".into()),
                    speed_m_s: None,
                    mean_activation: Some(0.25),
                    error: None,
                },
                CombinationOutcome {
                    max_vertical_grf_bw: None,
                    weak_link: None,
                    weak_link_by_activation: None,
                    speed_m_s: None,
                    mean_activation: None,
                    error: Some("infeasible, \"hip\" at 1.2".into()),
                },
            ],
            error: None,
        }];
        let p = vec!["a".to_string(), "b".to_string()];
        let c = vec!["up/1".to_string(), "up/2".to_string()];
        let text = write_samples(&p, &c, &s);
        assert_eq!(read_samples("x.csv", &text, &p, &c).unwrap(), s);
        let e = read_samples("x.csv", &text, &p[..1], &c)
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.csv:1") && e.contains("columns differ"), "{e}");
    }
}
