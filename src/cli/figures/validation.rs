//! `validation.svg`: λ* per strength variant beside the paper's values (its 2.5–3 BW band for
//! the extant bipeds, Fig. 9B) and the mean extensor activation per joint at λ* (Figs 9C, 10B).

use std::fmt::Write as _;

use paleomech_engine::optimize::StudyResults;

use super::bars::{
    Bar, Group, Plot, comparison_notes, grouped_bars, legend_and_notes, one_bw_line, paper_bands,
    paper_markers,
};
use super::paper_values::PaperValue;
use super::{StudyGrid, VARIANT_COLOURS, fmt2, svg_open};

/// Two panels: (A) λ* (BW) per posture and variant with the paper's bands shaded, its values
/// marked and the 1 BW line; (B) the mean extensor activation (0–1) of the hip, knee and ankle
/// per posture and variant (`mean_extensor_activation` of the results; missing ones "n/a").
/// Below them: the variant legend and the paper's comparisons between variants set beside ours.
/// Inputs: the study results, the scene's paper values, the title. Output: an SVG document.
pub fn validation_svg(r: &StudyResults, paper: &[PaperValue], title: &str) -> String {
    let grid = StudyGrid::new(r);
    let (postures, variants) = (&grid.postures, &grid.variants);
    let find = |p: &str, v: &str| grid.find(p, v);
    let colour = |vi: usize| VARIANT_COLOURS[vi % VARIANT_COLOURS.len()].to_string();
    let highest = grid.highest(paper, 1.0);
    let w = 960.0;
    let a = Plot {
        x: 64.0,
        y: 56.0,
        w: w - 64.0 - 24.0,
        h: 220.0,
        top: (highest * 1.15).ceil(),
    };
    let b = Plot {
        x: 64.0,
        y: a.y + a.h + 84.0,
        w: a.w,
        h: 200.0,
        top: 1.0,
    };
    let notes = comparison_notes(paper, |v| grid.lambdas_of_variant(v));
    let legend_y = b.y + b.h + 58.0;
    let h = legend_y + 30.0 + 16.0 * notes.len() as f64;
    let mut s = String::new();
    svg_open(&mut s, w, h, title, 22.0);
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-weight="bold">A  maximal vertical GRF λ* per strength variant, beside the paper</text>"#,
        a.x,
        a.y - 16.0
    );
    paper_bands(&mut s, &a, paper);
    let mut keys = Vec::new();
    let groups: Vec<Group> = postures
        .iter()
        .map(|p| {
            keys.push(
                variants
                    .iter()
                    .map(|v| (p.to_string(), v.to_string()))
                    .collect(),
            );
            Group {
                label: p.to_string(),
                sublabel: None,
                bars: variants
                    .iter()
                    .enumerate()
                    .map(|(vi, v)| {
                        let lam = find(p, v).and_then(|c| c.max_vertical_grf_bw);
                        Bar {
                            value: lam,
                            colour: colour(vi),
                            labels: vec![(fmt2(lam), false)],
                            tooltip: format!("{p} / {v}: λ* {} BW", fmt2(lam)),
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    let slots = grouped_bars(&mut s, &a, &groups, "λ* (BW)", 1.0);
    one_bw_line(&mut s, &a);
    paper_markers(&mut s, &a, paper, &keys, &slots);

    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-weight="bold">B  mean extensor activation per joint at λ*</text>"#,
        b.x,
        b.y - 16.0
    );
    let joints = ["hip", "knee", "ankle"];
    let groups: Vec<Group> = postures
        .iter()
        .flat_map(|p| joints.iter().map(move |j| (*p, *j)))
        .map(|(p, j)| Group {
            label: j.to_string(),
            sublabel: (postures.len() > 1).then(|| p.to_string()),
            bars: variants
                .iter()
                .enumerate()
                .map(|(vi, v)| {
                    let e = find(p, v).map(|c| &c.mean_extensor_activation);
                    let value = e.and_then(|e| match j {
                        "hip" => e.hip,
                        "knee" => e.knee,
                        _ => e.ankle,
                    });
                    Bar {
                        value,
                        colour: colour(vi),
                        labels: vec![(fmt2(value), false)],
                        tooltip: format!("{p} / {v}: mean {j} extensor activation {}", fmt2(value)),
                    }
                })
                .collect(),
        })
        .collect();
    let _ = grouped_bars(&mut s, &b, &groups, "activation", 0.25);

    legend_and_notes(&mut s, variants, a.x, legend_y, &notes);
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::super::paper_values::parse;
    use super::super::test_util::{parse as parse_svg, results};
    use super::*;

    #[test]
    fn band_activation_panel_and_comparison() {
        let r = results(&[
            ("run", "original", Some(1.4), Some(7.0), [0.2, 0.8, 0.5]),
            ("run", "2 BW", Some(2.1), None, [0.3, 0.9, 0.6]),
        ]);
        let paper = parse(
            "posture,variant,max_vertical_grf_bw,relation,than_variant,source\n\
             ,,2.5-3,range,,Validation\n,original,,<,2 BW,Validation\n",
        )
        .unwrap();
        let svg = validation_svg(&r, &paper, "ostrich");
        let doc = parse_svg(&svg);
        let band = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("paper-band"))
            .expect("the paper's band");
        let y = |n: &str| band.attribute(n).unwrap().parse::<f64>().unwrap();
        assert!(y("height") > 0.0 && y("y") > 0.0);
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.contains(&"paper 2.5–3 BW"));
        for j in ["hip", "knee", "ankle"] {
            assert!(texts.contains(&j), "{j}");
        }
        assert!(texts.contains(&"0.80"), "knee activation label");
        assert!(
            texts
                .iter()
                .any(|t| t.contains("λ*(original) < λ*(2 BW); here 1.40 < 2.10 (agrees)"))
        );
        // λ* + 3 activations per variant.
        let bars = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("bar"))
            .count();
        assert_eq!(bars, 8);
    }
}
