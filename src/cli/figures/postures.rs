//! `postures.svg`: a side view (x cranial to the right, y up) of every solved posture, the
//! paper's Fig. 8 analogue: bones as thick segments (stance leg dark, swing leg light grey,
//! pelvis and trunk brown), muscle paths coloured by activation at λ* of one named strength
//! variant with a colour bar, the whole-body COM and the GRF arrow at the contact point.
//!
//! Two steps: [`posture_panels`] evaluates the model (geometry in metres), [`postures_svg`] draws
//! the panels (pure: data → SVG string).

use std::fmt::Write as _;

use glam::{DVec2, DVec3};
use paleomech_engine::loads::whole_body_com;
use paleomech_engine::model::Model;
use paleomech_engine::model::build_tree;
use paleomech_engine::optimize::{StudyResults, StudySpec};
use paleomech_engine::paths::{PathModel, WrapHistory};

use super::{activation_colour, activation_colour_bar, fmt2, xml};

/// Which part of the body a bone belongs to (its colour in the figure).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoneKind {
    /// The leg carrying the GRF (the contact body and its ancestors below the root body).
    Stance,
    /// The other leg (the stance leg's bodies with r_/l_, R_/L_ or _r/_l swapped).
    Swing,
    /// The root body (pelvis, with the trunk's mass) and everything else.
    Trunk,
}

/// One muscle path in the side view: points (x, y) in m, its activation at λ* (0–1; `None`
/// when the combination has none).
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleLine {
    pub name: String,
    pub points: Vec<DVec2>,
    pub activation: Option<f64>,
}

/// One solved posture in the side view, positions (x, y) in m in ground.
#[derive(Debug, Clone, PartialEq)]
pub struct PosturePanel {
    pub posture: String,
    /// λ* (BW) of the variant shown; `None` where that combination failed.
    pub lambda: Option<f64>,
    pub bones: Vec<(DVec2, DVec2, BoneKind)>,
    /// The stance leg's joint centres.
    pub joints: Vec<DVec2>,
    pub muscles: Vec<MuscleLine>,
    /// Whole-body COM.
    pub com: DVec2,
    /// The GRF's point of application (the contact point).
    pub contact: DVec2,
}

/// The variant `postures.svg` shows when none is asked for: the one with the highest λ* in the
/// first posture (the first variant when no combination of it has a λ*). Returns the variant
/// and the reason, for the caption; `None` when there are no combinations.
pub fn default_figure_variant(results: &StudyResults) -> Option<(String, String)> {
    let first = results.combinations.first()?;
    let best = results
        .combinations
        .iter()
        .filter(|c| c.posture == first.posture)
        .filter_map(|c| c.max_vertical_grf_bw.map(|l| (c, l)))
        .filter(|(_, l)| l.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1));
    Some(match best {
        Some((c, _)) => (
            c.variant.clone(),
            format!("the highest λ* in {}", first.posture),
        ),
        None => (
            first.variant.clone(),
            format!("the first variant; no λ* in {}", first.posture),
        ),
    })
}

/// The other side's body name (r_/l_, R_/L_, _r/_l swapped), `None` when the name has no side.
fn mirror_name(name: &str) -> Option<String> {
    for (a, b) in [("r_", "l_"), ("l_", "r_"), ("R_", "L_"), ("L_", "R_")] {
        if let Some(rest) = name.strip_prefix(a) {
            return Some(format!("{b}{rest}"));
        }
    }
    for (a, b) in [("_r", "_l"), ("_l", "_r")] {
        if let Some(rest) = name.strip_suffix(a) {
            return Some(format!("{rest}{b}"));
        }
    }
    None
}

/// Evaluates every posture of `results` (the combination of `variant`, else the posture's first)
/// on `model`: bones, muscle paths with their activations, COM and contact point, in m.
/// `Err` with a message when the model cannot be evaluated.
pub fn posture_panels(
    model: &Model,
    spec: &StudySpec,
    results: &StudyResults,
    variant: &str,
) -> Result<Vec<PosturePanel>, String> {
    let tree = build_tree(model).map_err(|e| e.to_string())?;
    let paths = PathModel::new(model).map_err(|e| e.to_string())?;
    let contact = model
        .body_index(&spec.contact_body)
        .ok_or_else(|| format!("unknown contact body {}", spec.contact_body))?;
    // Tree indices: body i of model.bodies is i + 1, ground 0.
    let n = model.bodies.len() + 1;
    let mut parent = vec![0usize; n];
    for j in &model.joints {
        if let (Some(p), Some(c)) = (model.body_index(&j.parent), model.body_index(&j.child)) {
            parent[c] = p;
        }
    }
    let mut stance = Vec::new();
    let mut b = contact;
    while b != 0 && parent[b] != 0 {
        stance.push(b);
        b = parent[b];
    }
    let swing: Vec<usize> = stance
        .iter()
        .filter_map(|&s| mirror_name(&model.bodies[s - 1].name))
        .filter_map(|m| model.body_index(&m))
        .collect();
    let swing_contact = mirror_name(&spec.contact_body).and_then(|m| model.body_index(&m));
    let kind = |mut b: usize| {
        while b != 0 {
            if stance.contains(&b) {
                return BoneKind::Stance;
            }
            if swing.contains(&b) {
                return BoneKind::Swing;
            }
            b = parent[b];
        }
        BoneKind::Trunk
    };
    let side = |p: DVec3| DVec2::new(p.x, p.y);
    let postures: Vec<&str> =
        super::unique(results.combinations.iter().map(|c| c.posture.as_str()));
    let mut panels = Vec::new();
    for posture in postures {
        let Some(c) = results
            .combinations
            .iter()
            .find(|c| c.posture == posture && c.variant == variant)
            .or_else(|| results.combinations.iter().find(|c| c.posture == posture))
        else {
            continue;
        };
        let q: Vec<f64> = model
            .coordinates
            .iter()
            .map(|k| c.coordinates.get(&k.name).copied().unwrap_or(k.default))
            .collect();
        let poses = tree.poses(&q);
        let mut bones = Vec::new();
        let mut joints = Vec::new();
        for (i, body) in model.bodies.iter().enumerate() {
            let idx = i + 1;
            let pose = &poses[idx];
            let origin = pose.translation;
            let k = kind(idx);
            let children: Vec<DVec3> = model
                .joints
                .iter()
                .filter(|j| model.body_index(&j.parent) == Some(idx))
                .map(|j| pose.transform_point3(j.parent_offset.translation))
                .collect();
            for end in &children {
                bones.push((side(origin), side(*end), k));
            }
            let end = if idx == contact || Some(idx) == swing_contact {
                Some(pose.transform_point3(spec.contact_point))
            } else if children.is_empty() || parent[idx] == 0 {
                // A body without children (or the root, for the trunk's mass): to twice its COM.
                (body.mass > 0.0 && body.com.length() > 0.0)
                    .then(|| pose.transform_point3(body.com * 2.0))
            } else {
                None
            };
            if let Some(end) = end {
                bones.push((side(origin), side(end), k));
            }
            if k == BoneKind::Stance {
                joints.push(side(origin));
            }
        }
        let mut h = WrapHistory::new(&paths);
        let muscles = paths
            .evaluate(&q, &mut h)
            .into_iter()
            .zip(&model.muscles)
            .map(|(r, m)| MuscleLine {
                name: m.name.clone(),
                points: r.points.iter().map(|p| side(p.position)).collect(),
                activation: c.activations.get(&m.name).copied(),
            })
            .collect();
        let (_, com) = whole_body_com(model, &poses);
        let grf = poses[contact].transform_point3(spec.contact_point);
        panels.push(PosturePanel {
            posture: posture.to_string(),
            lambda: c.max_vertical_grf_bw.filter(|_| c.variant == variant),
            bones,
            joints,
            muscles,
            com: side(com),
            contact: side(grf),
        });
    }
    Ok(panels)
}

const PANEL_W: f64 = 320.0;
const DRAWING_H: f64 = 300.0;
const TOP: f64 = 74.0;
const ARROW_PX: f64 = 46.0;

/// Draws the panels side by side at one common scale, their contact points on one ground line.
/// `variant` is the strength variant whose activations and λ* are shown and `why` the reason it
/// was chosen (both stated in the subtitle); `title` heads the figure. Output: an SVG document.
/// The GRF arrow of each panel is a `<g class="grf-arrow">` whose `data-y-top`/`data-y-bottom`
/// give its vertical extent in px; every caption lies below it.
pub fn postures_svg(panels: &[PosturePanel], variant: &str, why: &str, title: &str) -> String {
    let points = |p: &PosturePanel| -> Vec<DVec2> {
        p.bones
            .iter()
            .flat_map(|b| [b.0, b.1])
            .chain(p.muscles.iter().flat_map(|m| m.points.iter().copied()))
            .chain([p.com, p.contact])
            .filter(|v| v.is_finite())
            .collect()
    };
    let bounds: Vec<(DVec2, DVec2)> = panels
        .iter()
        .map(|p| {
            let pts = points(p);
            let lo = pts
                .iter()
                .fold(DVec2::splat(f64::INFINITY), |a, v| a.min(*v));
            let hi = pts
                .iter()
                .fold(DVec2::splat(f64::NEG_INFINITY), |a, v| a.max(*v));
            if lo.is_finite() && hi.is_finite() {
                (lo, hi)
            } else {
                (p.contact - DVec2::ONE, p.contact + DVec2::ONE)
            }
        })
        .collect();
    let scale = bounds
        .iter()
        .map(|(lo, hi)| {
            let span = (*hi - *lo).max(DVec2::splat(1e-9));
            ((PANEL_W - 40.0) / span.x).min(DRAWING_H / span.y)
        })
        .fold(f64::INFINITY, f64::min);
    let scale = if scale.is_finite() { scale } else { 1.0 };
    let above = panels
        .iter()
        .zip(&bounds)
        .map(|(p, (_, hi))| (hi.y - p.contact.y) * scale)
        .fold(0.0_f64, f64::max);
    let below = panels
        .iter()
        .zip(&bounds)
        .map(|(p, (lo, _))| (p.contact.y - lo.y) * scale)
        .fold(0.0_f64, f64::max);
    let ground = TOP + above;
    let caption_y = ground + below.max(ARROW_PX) + 26.0;
    let legend_y = caption_y + 66.0;
    let w = (PANEL_W * panels.len().max(1) as f64).max(900.0);
    let h = legend_y + 58.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h:.0}" viewBox="0 0 {w} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h:.0}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
        w / 2.0,
        xml(title)
    );
    let _ = writeln!(
        s,
        r##"<text x="{}" y="44" text-anchor="middle" fill="#333">{}</text>"##,
        w / 2.0,
        xml(&format!(
            "Muscles coloured by activation at λ* of variant {variant} ({why}); side view, cranial to the right"
        ))
    );
    let x0 = (w - PANEL_W * panels.len() as f64) / 2.0;
    for (i, (p, (lo, hi))) in panels.iter().zip(&bounds).enumerate() {
        let left = x0 + i as f64 * PANEL_W;
        let ox = left + (PANEL_W - (hi.x - lo.x) * scale) / 2.0 - lo.x * scale;
        let map = |v: DVec2| (ox + v.x * scale, ground - (v.y - p.contact.y) * scale);
        let (gx, gy) = map(p.contact);
        let _ = writeln!(s, r#"<g class="posture" id="posture-{i}">"#);
        let _ = writeln!(
            s,
            r##"<line x1="{:.1}" x2="{:.1}" y1="{gy:.1}" y2="{gy:.1}" stroke="#bbb" stroke-width="1"/>"##,
            left + 12.0,
            left + PANEL_W - 12.0
        );
        for kind in [BoneKind::Swing, BoneKind::Trunk, BoneKind::Stance] {
            let (colour, width) = bone_style(kind);
            for (a, b, _) in p.bones.iter().filter(|b| b.2 == kind) {
                let ((x1, y1), (x2, y2)) = (map(*a), map(*b));
                let _ = writeln!(
                    s,
                    r#"<line class="bone" x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="{colour}" stroke-width="{width}" stroke-linecap="round"/>"#
                );
            }
        }
        for j in &p.joints {
            let (x, y) = map(*j);
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="2.2" fill="#fff" stroke="#262626"/>"##
            );
        }
        let mut muscles: Vec<&MuscleLine> = p.muscles.iter().collect();
        muscles.sort_by(|a, b| {
            a.activation
                .unwrap_or(-1.0)
                .total_cmp(&b.activation.unwrap_or(-1.0))
        });
        for m in muscles {
            let pts: Vec<String> = m
                .points
                .iter()
                .map(|v| {
                    let (x, y) = map(*v);
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let (colour, dash) = match m.activation {
                Some(a) => (activation_colour(a), ""),
                None => ("#999999".to_string(), r#" stroke-dasharray="3 2""#),
            };
            let _ = writeln!(
                s,
                r#"<polyline class="muscle" points="{}" fill="none" stroke="{colour}" stroke-width="1.6" stroke-opacity="0.95"{dash}><title>{}: activation {}</title></polyline>"#,
                pts.join(" "),
                xml(&m.name),
                fmt2(m.activation)
            );
        }
        let (cx, cy) = map(p.com);
        s.push_str(&com_marker(cx, cy, 7.0));
        s.push_str(&grf_arrow(gx, gy));
        let _ = writeln!(
            s,
            r#"<text class="caption" x="{:.1}" y="{caption_y:.1}" text-anchor="middle" font-size="14" font-weight="bold">{}</text>"#,
            left + PANEL_W / 2.0,
            xml(&p.posture)
        );
        let _ = writeln!(
            s,
            r#"<text class="caption" x="{:.1}" y="{:.1}" text-anchor="middle">variant {}: λ* = {}</text>"#,
            left + PANEL_W / 2.0,
            caption_y + 18.0,
            xml(variant),
            match p.lambda {
                Some(l) if l.is_finite() => format!("{l:.2} BW"),
                _ => "n/a".into(),
            }
        );
        s.push_str("</g>\n");
    }
    s.push_str(&legend(24.0, legend_y, variant));
    s.push_str("</svg>\n");
    s
}

fn bone_style(kind: BoneKind) -> (&'static str, f64) {
    match kind {
        BoneKind::Stance => ("#262626", 5.0),
        BoneKind::Swing => ("#a9a9a9", 6.0),
        BoneKind::Trunk => ("#8c6d46", 7.0),
    }
}

/// The whole-body COM symbol: a circle with black and white quadrants, centre (`cx`, `cy`) px.
fn com_marker(cx: f64, cy: f64, r: f64) -> String {
    format!(
        r##"<g class="com-marker"><circle cx="{cx:.1}" cy="{cy:.1}" r="{r}" fill="#fff" stroke="#000" stroke-width="1.2"/><path d="M{cx:.1},{cy:.1} L{:.1},{cy:.1} A{r},{r} 0 0 0 {cx:.1},{:.1} Z M{cx:.1},{cy:.1} L{:.1},{cy:.1} A{r},{r} 0 0 0 {cx:.1},{:.1} Z" fill="#000"/></g>
"##,
        cx + r,
        cy - r,
        cx - r,
        cy + r
    )
}

/// The GRF: a vertical arrow pointing up into the foot, its tip at the contact point (`x`, `y`)
/// px, drawn below it, labelled "GRF" to its right.
fn grf_arrow(x: f64, y: f64) -> String {
    let bottom = y + ARROW_PX;
    format!(
        r##"<g class="grf-arrow" data-y-top="{y:.1}" data-y-bottom="{bottom:.1}"><line x1="{x:.1}" y1="{bottom:.1}" x2="{x:.1}" y2="{:.1}" stroke="#1f5fa8" stroke-width="3"/><polygon points="{x:.1},{y:.1} {:.1},{:.1} {:.1},{:.1}" fill="#1f5fa8"/><text x="{:.1}" y="{:.1}" font-size="11" fill="#1f5fa8">GRF</text></g>
"##,
        y + 10.0,
        x - 6.0,
        y + 12.0,
        x + 6.0,
        y + 12.0,
        x + 8.0,
        y + ARROW_PX - 8.0
    )
}

/// The legend row: bone kinds, COM, GRF and the activation colour bar, from (`x`, `y`) px.
fn legend(x: f64, y: f64, variant: &str) -> String {
    let mut s = String::from("<g class=\"legend\">\n");
    let mut lx = x;
    for (kind, label) in [
        (BoneKind::Stance, "stance leg"),
        (BoneKind::Swing, "swing leg"),
        (BoneKind::Trunk, "pelvis and trunk"),
    ] {
        let (colour, width) = bone_style(kind);
        let _ = writeln!(
            s,
            r#"<line x1="{lx:.1}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="{width}" stroke-linecap="round"/><text x="{:.1}" y="{y:.1}">{label}</text>"#,
            lx + 22.0,
            y - 4.0,
            y - 4.0,
            lx + 30.0
        );
        lx += 40.0 + 7.0 * label.len() as f64;
    }
    s.push_str(&com_marker(lx + 6.0, y - 4.0, 6.0));
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{y:.1}">whole-body COM</text>"#,
        lx + 18.0
    );
    lx += 130.0;
    let _ = writeln!(
        s,
        r##"<line x1="{lx:.1}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#1f5fa8" stroke-width="3"/><polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="#1f5fa8"/><text x="{:.1}" y="{y:.1}">GRF (vertical)</text>"##,
        lx + 16.0,
        y - 4.0,
        y - 4.0,
        lx + 24.0,
        y - 4.0,
        lx + 14.0,
        y - 9.0,
        lx + 14.0,
        y + 1.0,
        lx + 30.0
    );
    lx += 150.0;
    s.push_str(&activation_colour_bar(
        lx,
        y - 14.0,
        160.0,
        10.0,
        &format!("muscle activation at λ* (variant {variant})"),
    ));
    s.push_str("</g>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{parse as parse_svg, results};
    use super::*;

    fn panel(name: &str, lambda: Option<f64>) -> PosturePanel {
        let v = |x, y| DVec2::new(x, y);
        PosturePanel {
            posture: name.into(),
            lambda,
            bones: vec![
                (v(0.0, 0.5), v(0.05, 0.3), BoneKind::Stance),
                (v(0.05, 0.3), v(0.0, 0.0), BoneKind::Stance),
                (v(0.0, 0.5), v(-0.1, 0.2), BoneKind::Swing),
                (v(0.0, 0.5), v(0.3, 0.55), BoneKind::Trunk),
            ],
            joints: vec![v(0.0, 0.5), v(0.05, 0.3)],
            muscles: vec![
                MuscleLine {
                    name: "A".into(),
                    points: vec![v(0.02, 0.5), v(0.06, 0.2)],
                    activation: Some(1.0),
                },
                MuscleLine {
                    name: "B".into(),
                    points: vec![v(-0.02, 0.5), v(0.0, 0.25)],
                    activation: Some(0.0),
                },
                MuscleLine {
                    name: "C".into(),
                    points: vec![v(-0.03, 0.5), v(0.01, 0.25)],
                    activation: None,
                },
            ],
            com: v(0.0, 0.45),
            contact: v(0.0, 0.0),
        }
    }

    #[test]
    fn colour_bar_com_and_the_arrow_clear_of_the_captions() {
        let panels = [panel("upright", Some(1.93)), panel("crouched", None)];
        let svg = postures_svg(&panels, "3", "the highest λ* in upright", "t");
        let doc = parse_svg(&svg);
        assert!(
            doc.descendants()
                .any(|n| n.attribute("id") == Some("activation-colour-bar"))
        );
        assert_eq!(
            doc.descendants()
                .filter(|n| n.attribute("class") == Some("com-marker"))
                .count(),
            3,
            "one per panel and one in the legend"
        );
        let strokes: Vec<&str> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("muscle"))
            .filter_map(|n| n.attribute("stroke"))
            .collect();
        assert!(strokes.contains(&"#c61a1a") && strokes.contains(&"#e8e8e8"));
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.contains(&"variant 3: λ* = 1.93 BW"));
        assert!(texts.contains(&"variant 3: λ* = n/a"));
        assert!(
            texts
                .iter()
                .any(|t| t.contains("the highest λ* in upright"))
        );
        // Every caption's top (baseline − font size) lies below every arrow's bottom.
        let arrows: Vec<(f64, f64)> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("grf-arrow"))
            .map(|n| {
                let f = |a| n.attribute(a).unwrap().parse::<f64>().unwrap();
                (f("data-y-top"), f("data-y-bottom"))
            })
            .collect();
        assert_eq!(arrows.len(), 2);
        let captions: Vec<f64> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("caption"))
            .map(|n| n.attribute("y").unwrap().parse::<f64>().unwrap() - 14.0)
            .collect();
        assert_eq!(captions.len(), 4);
        for (top, bottom) in &arrows {
            assert!(top < bottom);
            for c in &captions {
                assert!(
                    *c > bottom + 4.0,
                    "caption top {c} vs arrow bottom {bottom}"
                );
            }
        }
        // The arrow points up into the foot: its tip is the lowest bone end (the contact point).
        let bone_bottom = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("bone"))
            .flat_map(|n| ["y1", "y2"].map(|a| n.attribute(a).unwrap().parse::<f64>().unwrap()))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((arrows[0].0 - bone_bottom).abs() < 0.2);
    }

    #[test]
    fn the_default_variant_is_the_strongest_in_the_first_posture() {
        let r = results(&[
            ("upright", "1", Some(0.5), None, [0.0; 3]),
            ("upright", "3", Some(1.9), None, [0.0; 3]),
            ("crouched", "1", Some(2.5), None, [0.0; 3]),
        ]);
        let (v, why) = default_figure_variant(&r).unwrap();
        assert_eq!(v, "3");
        assert_eq!(why, "the highest λ* in upright");
        let none = results(&[("upright", "1", None, None, [0.0; 3])]);
        assert_eq!(default_figure_variant(&none).unwrap().0, "1");
        assert!(postures_svg(&[], "1", "x", "t").starts_with("<svg"));
    }
}
