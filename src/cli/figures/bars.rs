//! Grouped bar charts shared by `max_load.svg` and `validation.svg`, and the paper's markers.

use std::fmt::Write as _;

use super::paper_values::{PaperValue, Relation};
use super::xml;

/// A plot area in px, its y axis running from 0 (bottom, `y + h`) to `top` (data units, at `y`).
pub(crate) struct Plot {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
    pub top: f64,
}

impl Plot {
    /// The px y of data value `v`.
    pub fn y_of(&self, v: f64) -> f64 {
        self.y + self.h - v / self.top * self.h
    }
}

/// One bar: its value (`None` is drawn as "n/a"), colour, the labels stacked above it (first
/// nearest the bar, each `(text, italic)`) and its tooltip.
pub(crate) struct Bar {
    pub value: Option<f64>,
    pub colour: String,
    pub labels: Vec<(String, bool)>,
    pub tooltip: String,
}

/// A group of bars with its label(s) below the axis.
pub(crate) struct Group {
    pub label: String,
    pub sublabel: Option<String>,
    pub bars: Vec<Bar>,
}

/// Draws gridlines every `step`, the y label, the bars and their labels (on bars at least 24 px
/// wide); returns each bar's
/// (centre x, width) in px, per group.
pub(crate) fn grouped_bars(
    s: &mut String,
    plot: &Plot,
    groups: &[Group],
    y_label: &str,
    step: f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut t = 0.0;
    while t <= plot.top + 1e-9 {
        let yy = plot.y_of(t);
        let _ = writeln!(
            s,
            r##"<line x1="{:.1}" x2="{:.1}" y1="{yy:.1}" y2="{yy:.1}" stroke="#e3e3e3"/><text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">{}</text>"##,
            plot.x,
            plot.x + plot.w,
            plot.x - 6.0,
            yy + 4.0,
            trim_number(t)
        );
        t += step;
    }
    let (lx, ly) = (plot.x - 38.0, plot.y + plot.h / 2.0);
    let _ = writeln!(
        s,
        r#"<text x="{lx:.1}" y="{ly:.1}" transform="rotate(-90 {lx:.1} {ly:.1})" text-anchor="middle">{}</text>"#,
        xml(y_label)
    );
    let base = plot.y_of(0.0);
    let _ = writeln!(
        s,
        r##"<line x1="{:.1}" x2="{:.1}" y1="{base:.1}" y2="{base:.1}" stroke="#444"/>"##,
        plot.x,
        plot.x + plot.w
    );
    let group_w = plot.w / groups.len().max(1) as f64;
    let mut slots = Vec::new();
    for (gi, g) in groups.iter().enumerate() {
        let n = g.bars.len().max(1) as f64;
        let bar_w = (group_w * 0.84 / n).min(90.0);
        let gx = plot.x + gi as f64 * group_w + (group_w - bar_w * n) / 2.0;
        let mut row = Vec::new();
        for (bi, b) in g.bars.iter().enumerate() {
            let x = gx + bi as f64 * bar_w;
            let cx = x + bar_w * 0.45;
            row.push((cx, bar_w * 0.9));
            let top_y = match b.value {
                Some(v) if v.is_finite() => {
                    let yv = plot.y_of(v.clamp(0.0, plot.top));
                    let _ = writeln!(
                        s,
                        r#"<rect class="bar" x="{x:.1}" y="{yv:.1}" width="{:.1}" height="{:.1}" fill="{}"><title>{}</title></rect>"#,
                        bar_w * 0.9,
                        base - yv,
                        b.colour,
                        xml(&b.tooltip)
                    );
                    yv
                }
                _ => {
                    let _ = writeln!(
                        s,
                        r##"<rect class="bar-missing" x="{x:.1}" y="{:.1}" width="{:.1}" height="2" fill="{}"><title>{}</title></rect>"##,
                        base - 2.0,
                        bar_w * 0.9,
                        b.colour,
                        xml(&b.tooltip)
                    );
                    base
                }
            };
            // Labels only where they fit (the tooltip keeps the value).
            let labels = if bar_w >= 24.0 { &b.labels[..] } else { &[] };
            for (k, (text, italic)) in labels.iter().enumerate() {
                let style = if *italic {
                    r##" font-style="italic" fill="#555""##
                } else {
                    ""
                };
                let _ = writeln!(
                    s,
                    r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="10"{style}>{}</text>"#,
                    top_y - 4.0 - 12.0 * k as f64,
                    xml(text)
                );
            }
        }
        let lx = plot.x + (gi as f64 + 0.5) * group_w;
        let _ = writeln!(
            s,
            r#"<text x="{lx:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            base + 17.0,
            xml(&g.label)
        );
        if let Some(sub) = &g.sublabel {
            let _ = writeln!(
                s,
                r##"<text x="{lx:.1}" y="{:.1}" text-anchor="middle" font-size="10" fill="#555">{}</text>"##,
                base + 30.0,
                xml(sub)
            );
        }
        slots.push(row);
    }
    slots
}

/// The dashed 1 BW line with its label at the right end.
pub(crate) fn one_bw_line(s: &mut String, plot: &Plot) {
    let one = plot.y_of(1.0);
    let _ = writeln!(
        s,
        r##"<line id="one-bw" x1="{:.1}" x2="{:.1}" y1="{one:.1}" y2="{one:.1}" stroke="#000" stroke-dasharray="5 3"/><text x="{:.1}" y="{:.1}" font-size="10" text-anchor="end">1 BW</text>"##,
        plot.x,
        plot.x + plot.w,
        plot.x + plot.w,
        one - 3.0
    );
}

/// The shaded band of every `range` row across the plot, with its label at the right end.
pub(crate) fn paper_bands(s: &mut String, plot: &Plot, paper: &[PaperValue]) {
    for (lo, hi) in paper.iter().filter_map(PaperValue::band) {
        let (y_hi, y_lo) = (plot.y_of(hi.min(plot.top)), plot.y_of(lo.min(plot.top)));
        let _ = writeln!(
            s,
            r##"<rect class="paper-band" x="{:.1}" y="{y_hi:.1}" width="{:.1}" height="{:.1}" fill="#9ecae1" fill-opacity="0.45"><title>paper: {lo}–{hi} BW</title></rect><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end" fill="#08519c">paper {}–{} BW</text>"##,
            plot.x,
            plot.w,
            y_lo - y_hi,
            plot.x + plot.w - 4.0,
            y_hi + 13.0,
            trim_number(lo),
            trim_number(hi)
        );
    }
}

/// The paper's marker on every bar a row applies to: a black diamond labelled "paper V" for
/// `=`, a tick with a downward (`<`) or upward (`>`) arrowhead labelled "paper < V" / "> V".
/// `keys[g][b]` names bar b of group g as (posture, variant); `slots` as [`grouped_bars`].
pub(crate) fn paper_markers(
    s: &mut String,
    plot: &Plot,
    paper: &[PaperValue],
    keys: &[Vec<(String, String)>],
    slots: &[Vec<(f64, f64)>],
) {
    for (row_keys, row_slots) in keys.iter().zip(slots) {
        for ((posture, variant), (cx, w)) in row_keys.iter().zip(row_slots) {
            for p in paper.iter().filter(|p| p.applies_to(posture, variant)) {
                let (v, sign) = match p.relation {
                    Relation::Equal(v) => (v, 0.0),
                    Relation::Below(v) => (v, 1.0),
                    Relation::Above(v) => (v, -1.0),
                    _ => continue,
                };
                let y = plot.y_of(v.clamp(0.0, plot.top));
                let tip = xml(&format!("paper ({}): {}", p.source, relation_text(v, sign)));
                if sign == 0.0 {
                    let _ = writeln!(
                        s,
                        r##"<g class="paper-marker" data-value="{v}"><title>{tip}</title><polygon points="{cx:.1},{:.1} {:.1},{y:.1} {cx:.1},{:.1} {:.1},{y:.1}" fill="#000" stroke="#fff" stroke-width="1"/><text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="10" font-weight="bold">paper {}</text></g>"##,
                        y - 7.0,
                        cx + 7.0,
                        y + 7.0,
                        cx - 7.0,
                        y - 10.0,
                        trim_number(v)
                    );
                } else {
                    let half = (w / 2.0).min(12.0);
                    let label_y = if sign > 0.0 { y - 4.0 } else { y + 22.0 };
                    let _ = writeln!(
                        s,
                        r##"<g class="paper-marker" data-value="{v}"><title>{tip}</title><line x1="{:.1}" x2="{:.1}" y1="{y:.1}" y2="{y:.1}" stroke="#000" stroke-width="2"/><polygon points="{:.1},{y:.1} {:.1},{y:.1} {cx:.1},{:.1}" fill="#000"/><text x="{cx:.1}" y="{label_y:.1}" text-anchor="middle" font-size="10" font-weight="bold">paper {}</text></g>"##,
                        cx - half,
                        cx + half,
                        cx - 5.0,
                        cx + 5.0,
                        y + 9.0 * sign,
                        xml(&relation_text(v, sign))
                    );
                }
            }
        }
    }
}

fn relation_text(v: f64, sign: f64) -> String {
    let v = trim_number(v);
    match sign {
        s if s > 0.0 => format!("< {v}"),
        s if s < 0.0 => format!("> {v}"),
        _ => v,
    }
}

/// The paper's comparisons between variants, each set beside ours: e.g.
/// "paper: λ*(original) < λ*(2 BW); here 1.23 < 2.34 (agrees)".
pub(crate) fn comparison_notes(
    paper: &[PaperValue],
    lambda: impl Fn(&str) -> Vec<Option<f64>>,
) -> Vec<String> {
    let mut out = Vec::new();
    for p in paper {
        let (other, below) = match &p.relation {
            Relation::BelowVariant(o) => (o, true),
            Relation::AboveVariant(o) => (o, false),
            _ => continue,
        };
        let Some(this) = p.variant.as_deref() else {
            continue;
        };
        let op = if below { "<" } else { ">" };
        let ours: Vec<String> = lambda(this)
            .into_iter()
            .zip(lambda(other))
            .map(|(a, b)| match (a, b) {
                (Some(a), Some(b)) => {
                    let ok = if below { a < b } else { a > b };
                    format!(
                        "{a:.2} {} {b:.2} ({})",
                        if a < b { "<" } else { ">" },
                        if ok { "agrees" } else { "differs" }
                    )
                }
                _ => "n/a".into(),
            })
            .collect();
        out.push(format!(
            "paper: λ*({this}) {op} λ*({other}); here {}",
            if ours.is_empty() {
                "n/a".into()
            } else {
                ours.join(", ")
            }
        ));
    }
    out
}

/// A number without trailing zeros (3.40 → "3.4", 1.0 → "1").
pub(crate) fn trim_number(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The variant colour legend (one swatch per name of `variants`, from x = `x0` on the baseline
/// `legend_y`, px) and the caption lines `notes` below it, 16 px apart.
pub(crate) fn legend_and_notes(
    s: &mut String,
    variants: &[&str],
    x0: f64,
    legend_y: f64,
    notes: &[String],
) {
    let mut x = x0;
    for (vi, v) in variants.iter().enumerate() {
        let label = format!("variant {v}");
        let _ = writeln!(
            s,
            r#"<rect x="{x:.1}" y="{:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{legend_y:.1}">{}</text>"#,
            legend_y - 10.0,
            super::VARIANT_COLOURS[vi % super::VARIANT_COLOURS.len()],
            x + 16.0,
            super::xml(&label)
        );
        x += 30.0 + 7.0 * label.chars().count() as f64;
    }
    for (k, line) in notes.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<text class="caption" x="{:.1}" y="{:.1}" font-size="11" fill="#333">{}</text>"##,
            x0,
            legend_y + 28.0 + 16.0 * k as f64,
            super::xml(line)
        );
    }
}
