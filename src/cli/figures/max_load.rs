//! `max_load.svg`: λ* per posture × strength variant (the paper's Fig. 10A), with the speeds and
//! the paper's reported values.

use paleomech_engine::optimize::StudyResults;

use super::bars::{
    Bar, Group, Plot, comparison_notes, grouped_bars, legend_and_notes, one_bw_line, paper_bands,
    paper_markers,
};
use super::paper_values::PaperValue;
use super::{StudyGrid, VARIANT_COLOURS, fmt2, svg_open};

/// The grouped bar chart of λ* (max vertical GRF, BW) per posture (groups) and variant (bars).
///
/// Inputs: the study results (λ* in BW, `speed_m_s` in m/s where the speed model assigns one),
/// the scene's paper values (may be empty) and the title. Each bar is labelled with λ* and, above
/// it in italics, the speed; a combination without λ* is drawn as "n/a". The 1 BW line is dashed,
/// the paper's values are black markers ("paper 3.4", "paper < 1"), its ranges shaded bands.
/// Output: a standalone SVG document.
pub fn max_load_svg(r: &StudyResults, paper: &[PaperValue], title: &str) -> String {
    let grid = StudyGrid::new(r);
    let (postures, variants) = (&grid.postures, &grid.variants);
    let find = |p: &str, v: &str| grid.find(p, v);
    let highest = grid.highest(paper, 0.0);
    let top = (highest * 1.1).ceil().max(1.0);
    let speeds = r.combinations.iter().any(|c| c.speed_m_s.is_some());
    let provisional = r
        .combinations
        .iter()
        .any(|c| c.speed_m_s.is_some() && !c.speed_verified);
    let notes = comparison_notes(paper, |v| grid.lambdas_of_variant(v));
    let w = 960.0;
    let plot = Plot {
        x: 64.0,
        y: 44.0,
        w: w - 64.0 - 24.0,
        h: 320.0,
        top,
    };
    let legend_y = plot.y + plot.h + 44.0;
    let mut caption: Vec<String> = Vec::new();
    caption.push(if speeds {
        "Bar labels: λ* (BW); above them, in italics: the speed (m/s) of the BIRDS model at that \
         peak GRF, where λ* lies in its range."
            .into()
    } else {
        "Bar labels: λ* (BW).".into()
    });
    if provisional {
        caption.push("Speeds provisional (speed_verified: false).".into());
    }
    if !paper.is_empty() {
        caption.push(
            "Black markers: the values Bishop et al. (2021) report (scene data/paper_values.csv); \
             the text prints no others."
                .into(),
        );
    }
    caption.extend(notes);
    let h = legend_y + 30.0 + 16.0 * caption.len() as f64;
    let mut s = String::new();
    svg_open(&mut s, w, h, title, 24.0);
    paper_bands(&mut s, &plot, paper);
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
                        let c = find(p, v);
                        let lam = c.and_then(|c| c.max_vertical_grf_bw);
                        let mut labels = vec![(fmt2(lam), false)];
                        if let Some(speed) = c.and_then(|c| c.speed_m_s) {
                            labels.push((format!("{speed:.1} m/s"), true));
                        }
                        Bar {
                            value: lam,
                            colour: VARIANT_COLOURS[vi % VARIANT_COLOURS.len()].into(),
                            labels,
                            tooltip: format!("{p} / variant {v}: λ* {} BW", fmt2(lam)),
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    let slots = grouped_bars(&mut s, &plot, &groups, "max vertical GRF λ* (BW)", 1.0);
    one_bw_line(&mut s, &plot);
    paper_markers(&mut s, &plot, paper, &keys, &slots);
    legend_and_notes(&mut s, variants, plot.x, legend_y, &caption);
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::super::paper_values::parse;
    use super::super::test_util::{parse as parse_svg, results};
    use super::*;

    #[test]
    fn bars_speeds_paper_values_and_missing_lambda() {
        let r = results(&[
            ("upright", "1", Some(1.93), Some(3.09), [0.1, 0.2, 0.9]),
            ("upright", "2", Some(0.29), None, [0.1, 0.2, 0.3]),
            ("crouched", "1", None, None, [0.0, 0.0, 0.0]),
            ("crouched", "2", Some(0.14), None, [0.1, 0.1, 0.1]),
        ]);
        let paper = parse(
            "posture,variant,max_vertical_grf_bw,relation,source\n\
             upright,2,3.4,=,Results\ncrouched,2,1,<,Results\n",
        )
        .unwrap();
        let svg = max_load_svg(&r, &paper, "t");
        let doc = parse_svg(&svg);
        let bars = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("bar"))
            .count();
        assert_eq!(bars, 3);
        assert!(
            doc.descendants()
                .any(|n| n.attribute("class") == Some("bar-missing"))
        );
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.contains(&"n/a"));
        assert!(texts.contains(&"3.1 m/s"));
        assert!(texts.contains(&"paper 3.4"));
        assert!(texts.contains(&"paper < 1"));
        assert!(texts.iter().any(|t| t.contains("speed_verified: false")));
        let markers: Vec<&str> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("paper-marker"))
            .filter_map(|n| n.attribute("data-value"))
            .collect();
        assert_eq!(markers, ["3.4", "1"]);
        assert!(
            doc.descendants()
                .any(|n| n.attribute("id") == Some("one-bw"))
        );
        // No paper values, no speeds: still a chart, without those notes.
        let plain = max_load_svg(&results(&[("u", "1", Some(0.5), None, [0.0; 3])]), &[], "t");
        parse_svg(&plain);
        assert!(!plain.contains("paper") && !plain.contains("m/s"));
    }
}
