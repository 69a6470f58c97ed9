//! The sweep's pictures as SVG text: λ* histograms per combination, a Sobol-index bar chart and
//! a two-parameter grid heatmap with the infeasible cells marked. Pure functions of the samples.

use std::collections::BTreeMap;
use std::fmt::Write;

use paleomech_engine::sweep::SampleOutcome;
use paleomech_engine::sweep::SobolIndex;

const FONT: &str = r#"font-family="DejaVu Sans, Arial, sans-serif" font-size="12""#;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Small multiples: one histogram of λ* (BW) per combination (20 bins over that combination's
/// finite range), with the infeasible count in the panel title.
pub fn histograms(combinations: &[String], samples: &[SampleOutcome]) -> String {
    let cols = combinations.len().clamp(1, 3);
    let rows = combinations.len().div_ceil(cols).max(1);
    let (pw, ph) = (300.0, 200.0);
    let (w, h) = (cols as f64 * pw + 20.0, rows as f64 * ph + 40.0);
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" {FONT}><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-size="14">λ* (BW) over the sweep's samples, per combination</text>"#
    );
    for (k, name) in combinations.iter().enumerate() {
        let (x0, y0) = ((k % cols) as f64 * pw + 20.0, (k / cols) as f64 * ph + 40.0);
        let v: Vec<f64> = samples
            .iter()
            .filter_map(|s| s.combinations.get(k)?.max_vertical_grf_bw)
            .filter(|x| x.is_finite())
            .collect();
        let failed = samples.len() - v.len();
        let _ = write!(
            s,
            r#"<text x="{x0}" y="{}">{} (n {}, infeasible {failed})</text>"#,
            y0 + 12.0,
            escape(name),
            v.len()
        );
        if v.is_empty() {
            continue;
        }
        let Some(h) = paleomech_engine::sweep::histogram(&v, 20) else {
            continue;
        };
        let (lo, hi, bins) = (h.lo, h.hi, h.counts);
        let top = *bins.iter().max().unwrap_or(&1) as f64;
        let (bw, bh, base) = ((pw - 40.0) / 20.0, ph - 70.0, y0 + ph - 40.0);
        for (i, b) in bins.iter().enumerate() {
            let hgt = bh * *b as f64 / top;
            let _ = write!(
                s,
                r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{hgt:.1}" fill="#4c72b0"/>"##,
                x0 + i as f64 * bw,
                base - hgt,
                bw - 1.0
            );
        }
        let _ = write!(
            s,
            r#"<line x1="{x0}" y1="{base}" x2="{}" y2="{base}" stroke="black"/><text x="{x0}" y="{}">{lo:.2}</text><text x="{}" y="{}" text-anchor="end">{hi:.2}</text>"#,
            x0 + pw - 40.0,
            base + 14.0,
            x0 + pw - 40.0,
            base + 14.0
        );
    }
    s + "</svg>\n"
}

/// Bars of the first-order and total Sobol indices of λ* per parameter (one group per output),
/// with the 95 % bootstrap intervals as whiskers.
pub fn sobol_bars(
    params: &[String],
    sobol: &BTreeMap<String, BTreeMap<String, SobolIndex>>,
) -> String {
    let (gh, left, width) = (24.0 * params.len() as f64 + 40.0, 220.0, 420.0);
    let h = 60.0 + gh * sobol.len() as f64;
    let w = left + width + 40.0;
    let mut s = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" {FONT}><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-size="14">Sobol indices of λ*: first order (dark) and total (light), 95 % bootstrap intervals</text>"##
    );
    let x = |v: f64| left + width * v.clamp(0.0, 1.0);
    for (g, (output, ix)) in sobol.iter().enumerate() {
        let y0 = 40.0 + g as f64 * gh;
        let _ = write!(
            s,
            r#"<text x="10" y="{}" font-weight="bold">{}</text>"#,
            y0 + 12.0,
            escape(output)
        );
        for (j, p) in params.iter().enumerate() {
            let y = y0 + 20.0 + 24.0 * j as f64;
            let _ = write!(
                s,
                r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
                left - 6.0,
                y + 12.0,
                escape(p)
            );
            if let Some(i) = ix.get(p) {
                let _ = write!(
                    s,
                    r##"<rect x="{left}" y="{y}" width="{:.1}" height="9" fill="#a1c4e8"/><rect x="{left}" y="{:.1}" width="{:.1}" height="9" fill="#1f4e79"/><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="black"/><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="black"/><text x="{:.1}" y="{:.1}">{:.2} / {:.2}</text>"##,
                    x(i.total) - left,
                    y + 9.0,
                    x(i.first) - left,
                    x(i.total_ci[0]),
                    y + 4.5,
                    x(i.total_ci[1]),
                    y + 4.5,
                    x(i.first_ci[0]),
                    y + 13.5,
                    x(i.first_ci[1]),
                    y + 13.5,
                    x(i.total.max(i.total_ci[1])) + 6.0,
                    y + 14.0,
                    i.first,
                    i.total
                );
            }
        }
    }
    s + "</svg>\n"
}

/// Heatmap of λ* (BW) over a two-parameter grid for each combination; infeasible cells are
/// drawn hatched grey with an ×.
pub fn grid_heatmap(
    params: &[String],
    levels: &[usize],
    combinations: &[String],
    samples: &[SampleOutcome],
) -> String {
    let (nx, ny) = (levels[0], levels[1]);
    let (cell, pw) = (18.0, 18.0 * levels[0] as f64 + 120.0);
    let ph = 18.0 * ny as f64 + 80.0;
    let w = pw * combinations.len() as f64 + 20.0;
    let h = ph + 40.0;
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" {FONT}><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-size="14">λ* (BW) over {} (x) × {} (y); × = infeasible</text>"#,
        escape(&params[0]),
        escape(&params[1])
    );
    for (k, name) in combinations.iter().enumerate() {
        let x0 = 20.0 + k as f64 * pw;
        let v: Vec<Option<f64>> = samples
            .iter()
            .map(|s| s.combinations.get(k).and_then(|c| c.max_vertical_grf_bw))
            .collect();
        let finite: Vec<f64> = v.iter().flatten().copied().collect();
        let (lo, hi) = finite
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let _ = write!(
            s,
            r#"<text x="{x0}" y="44">{} ({lo:.2}–{hi:.2} BW)</text>"#,
            escape(name)
        );
        for (r, val) in v.iter().enumerate() {
            let (i, j) = (r / ny, r % ny);
            let (cx, cy) = (x0 + i as f64 * cell, 56.0 + (ny - 1 - j) as f64 * cell);
            match val {
                Some(x) => {
                    let t = if hi > lo { (x - lo) / (hi - lo) } else { 0.5 };
                    let (rr, gg, bb) = (
                        (255.0 * (0.2 + 0.8 * t)) as u8,
                        (255.0 * (0.9 - 0.5 * t)) as u8,
                        (255.0 * (0.3 * (1.0 - t))) as u8,
                    );
                    let _ = write!(
                        s,
                        r#"<rect x="{cx}" y="{cy}" width="{cell}" height="{cell}" fill="rgb({rr},{gg},{bb})"/>"#
                    );
                }
                None => {
                    let _ = write!(
                        s,
                        r##"<rect x="{cx}" y="{cy}" width="{cell}" height="{cell}" fill="#cccccc"/><text x="{}" y="{}" text-anchor="middle">×</text>"##,
                        cx + cell / 2.0,
                        cy + 13.0
                    );
                }
            }
        }
        let _ = nx;
    }
    s + "</svg>\n"
}
