//! The figures `paleomech run` writes beside the CSVs, as the paper's Figs 8–10 do (Bishop, Cuff &
//! Hutchinson 2021):
//!
//! * [`postures::postures_svg`] — `postures.svg`, the solved postures (Fig. 8): bones as
//!   segments, muscles coloured by activation at λ* of one named variant, a colour bar, the GRF
//!   arrow and the whole-body COM;
//! * [`max_load::max_load_svg`] — `max_load.svg`, λ* per posture × strength variant (Fig. 10A)
//!   with the speeds and the paper's reported values;
//! * [`validation::validation_svg`] — `validation.svg`, λ* per variant beside the paper's band
//!   and the mean extensor activation per joint (Figs 9B/C, 10B).
//!
//! Every figure is a pure function from data to an SVG string (no file access, no panics on
//! missing data: a combination without λ* is drawn as "n/a"). The paper's numbers come from the
//! scene's `data/paper_values.csv`, read by [`paper_values`].

mod bars;
pub mod max_load;
pub mod paper_values;
pub mod postures;
pub mod validation;

use std::fmt::Write as _;

use paleomech_engine::optimize::{Combination, StudyResults};

use paper_values::{PaperValue, Relation};

/// The colours of successive strength variants (bars and legend).
pub(crate) const VARIANT_COLOURS: [&str; 6] = [
    "#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860",
];

/// Text escaped for SVG/XML content and attribute values.
pub(crate) fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A study's postures and strength variants in first-seen order, with lookups by name: what the
/// bar figures share.
pub(crate) struct StudyGrid<'r> {
    /// Posture names, first-seen order.
    pub postures: Vec<&'r str>,
    /// Variant names, first-seen order.
    pub variants: Vec<&'r str>,
    results: &'r StudyResults,
}

impl<'r> StudyGrid<'r> {
    /// The grid of `results`' combinations.
    pub fn new(results: &'r StudyResults) -> Self {
        StudyGrid {
            postures: unique(results.combinations.iter().map(|c| c.posture.as_str())),
            variants: unique(results.combinations.iter().map(|c| c.variant.as_str())),
            results,
        }
    }

    /// The combination of posture `p` and variant `v`, if the study has it.
    pub fn find(&self, p: &str, v: &str) -> Option<&'r Combination> {
        self.results
            .combinations
            .iter()
            .find(|c| c.posture == p && c.variant == v)
    }

    /// λ* (BW) of every posture for variant `v`, posture order (`None` where not solved).
    pub fn lambdas_of_variant(&self, v: &str) -> Vec<Option<f64>> {
        self.postures
            .iter()
            .map(|p| self.find(p, v).and_then(|c| c.max_vertical_grf_bw))
            .collect()
    }

    /// The largest of `floor`, the paper's values (a range by its top; BW) and every finite λ*
    /// (BW): what the λ* axis must reach.
    pub fn highest(&self, paper: &[PaperValue], floor: f64) -> f64 {
        paper
            .iter()
            .map(|p| match p.relation {
                Relation::Equal(v) | Relation::Above(v) | Relation::Below(v) => v,
                Relation::Range(_, hi) => hi,
                _ => 0.0,
            })
            .chain(
                self.results
                    .combinations
                    .iter()
                    .filter_map(|c| c.max_vertical_grf_bw),
            )
            .filter(|v| v.is_finite())
            .fold(floor, f64::max)
    }
}

/// Opens an SVG document of `w` × `h` px on white, with `title` centred at height `title_y`.
pub(crate) fn svg_open(s: &mut String, w: f64, h: f64, title: &str, title_y: f64) {
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{title_y}" text-anchor="middle" font-size="15">{}</text>"#,
        w / 2.0,
        xml(title)
    );
}

/// The distinct values of `it` in first-seen order.
pub(crate) fn unique<'a>(it: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = Vec::new();
    for x in it {
        if !v.contains(&x) {
            v.push(x);
        }
    }
    v
}

/// Stops of the activation colour map: very light grey (0) → yellow (0.5) → red (1).
const ACTIVATION_STOPS: [(f64, [u8; 3]); 3] = [
    (0.0, [0xe8, 0xe8, 0xe8]),
    (0.5, [0xf4, 0xc4, 0x1c]),
    (1.0, [0xc6, 0x1a, 0x1a]),
];

/// The sequential colour of an activation `a` (clamped to 0–1) as `#rrggbb`.
pub(crate) fn activation_colour(a: f64) -> String {
    let a = if a.is_finite() {
        a.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut k = 0;
    while k + 2 < ACTIVATION_STOPS.len() && a > ACTIVATION_STOPS[k + 1].0 {
        k += 1;
    }
    let (a0, c0) = ACTIVATION_STOPS[k];
    let (a1, c1) = ACTIVATION_STOPS[k + 1];
    let t = ((a - a0) / (a1 - a0)).clamp(0.0, 1.0);
    let mix = |i: usize| (c0[i] as f64 + t * (c1[i] as f64 - c0[i] as f64)).round() as u8;
    format!("#{:02x}{:02x}{:02x}", mix(0), mix(1), mix(2))
}

/// A horizontal colour bar of the activation map: gradient `id="activation-colour-bar"`,
/// its top-left corner at (`x`, `y`) px, `w` × `h` px, ticks 0, 0.5, 1 and `label` above it.
pub(crate) fn activation_colour_bar(x: f64, y: f64, w: f64, h: f64, label: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<g id="colour-bar"><defs><linearGradient id="activation-colour-bar" x1="0" x2="1" y1="0" y2="0">"#
    );
    for (a, _) in ACTIVATION_STOPS {
        let _ = writeln!(
            s,
            r#"<stop offset="{a}" stop-color="{}"/>"#,
            activation_colour(a)
        );
    }
    let _ = writeln!(s, "</linearGradient></defs>");
    let _ = writeln!(
        s,
        r##"<text x="{x:.1}" y="{:.1}" font-size="11">{}</text><rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{h:.1}" fill="url(#activation-colour-bar)" stroke="#555" stroke-width="0.5"/>"##,
        y - 4.0,
        xml(label)
    );
    for t in [0.0, 0.5, 1.0] {
        let tx = x + t * w;
        let _ = writeln!(
            s,
            r##"<line x1="{tx:.1}" x2="{tx:.1}" y1="{:.1}" y2="{:.1}" stroke="#555"/><text x="{tx:.1}" y="{:.1}" font-size="10" text-anchor="middle">{t}</text>"##,
            y + h,
            y + h + 3.0,
            y + h + 14.0
        );
    }
    s.push_str("</g>\n");
    s
}

/// A number with two decimals, or "n/a" when missing.
pub(crate) fn fmt2(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.2}"),
        _ => "n/a".into(),
    }
}

#[cfg(test)]
pub(crate) mod test_util {
    use std::collections::BTreeMap;

    use paleomech_engine::optimize::{Combination, ExtensorActivation, ModelSummary, StudyResults};

    /// One test row: posture, variant, λ* (BW), speed (m/s), mean extensor activation
    /// [hip, knee, ankle].
    pub type Row<'a> = (&'a str, &'a str, Option<f64>, Option<f64>, [f64; 3]);

    /// A study result with the given rows; every combination activates muscle "M1" at 0.9.
    pub fn results(rows: &[Row<'_>]) -> StudyResults {
        let combinations = rows
            .iter()
            .map(|(p, v, lam, speed, ext)| Combination {
                posture: p.to_string(),
                variant: v.to_string(),
                max_vertical_grf_bw: *lam,
                speed_m_s: *speed,
                dimensionless_speed: None,
                weak_link: None,
                weak_link_coordinate: None,
                weak_link_by_activation: None,
                mean_extensor_activation: ExtensorActivation {
                    hip: Some(ext[0]),
                    knee: Some(ext[1]),
                    ankle: Some(ext[2]),
                },
                mtp_reserve_share: None,
                equilibrium_residual_nm: None,
                activations: BTreeMap::from([("M1".to_string(), 0.9)]),
                below_one_bw: lam.is_some_and(|l| l < 1.0),
                grf_com_offset_m: 0.0,
                balance_value: None,
                midline_value: None,
                midline_offset_m: None,
                hip_height_m: 0.5,
                extensor_definition: BTreeMap::new(),
                error: None,
                coordinates: BTreeMap::new(),
                replay: None,
                speed_note: None,
                speed_verified: false,
                bisection_grf_bw: *lam,
            })
            .collect();
        StudyResults {
            schema_version: 1,
            model: ModelSummary {
                name: "test".into(),
                mass_kg: 20.0,
                hip_height_m: 0.5,
                muscle_count: 1,
            },
            combinations,
            excursions: None,
            strength_estimates: Vec::new(),
        }
    }

    /// The SVG parsed as XML (panics with the parse error when it is not well-formed).
    pub fn parse(svg: &str) -> roxmltree::Document<'_> {
        roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not well-formed XML: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_map_runs_grey_to_yellow_to_red() {
        assert_eq!(activation_colour(0.0), "#e8e8e8");
        assert_eq!(activation_colour(0.5), "#f4c41c");
        assert_eq!(activation_colour(1.0), "#c61a1a");
        assert_eq!(activation_colour(7.0), "#c61a1a");
        assert_eq!(activation_colour(f64::NAN), "#e8e8e8");
        let bar = activation_colour_bar(0.0, 10.0, 100.0, 8.0, "a");
        assert!(bar.contains(r#"id="activation-colour-bar""#));
    }
}
