//! `paleomech continuity MODEL [--coordinates q1,q2] [--step-deg 0.5] [--threshold-m 1e-3]
//! [--out DIR]`: sweeps each coordinate over its range, the others at their defaults, and writes
//! every jump in a muscle's length or moment arm, and every change of its path's contacts, to
//! `DIR/continuity.csv` (engine: `paths::continuity`), with `DIR/continuity.svg`: the moment-arm
//! curves of the muscles with the largest jumps.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use paleomech_engine::paths::{ContinuityCurve, ContinuityReport, ContinuitySpec, continuity};

use super::model_source::{default_out, load_model_source};
use super::{CliError, write_atomically};

/// Curves drawn in `continuity.svg`.
const PLOTTED: usize = 6;

/// Arguments of `paleomech continuity`.
#[derive(Debug, Args)]
pub struct ContinuityArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub model: PathBuf,
    /// Coordinates to sweep (comma-separated; default: every unlocked coordinate not set by a
    /// coupler).
    #[arg(long, value_delimiter = ',')]
    pub coordinates: Vec<String>,
    /// Sweep step of rotational coordinates, degrees.
    #[arg(value_parser = super::finite_f64, long, default_value_t = 0.5)]
    pub step_deg: f64,
    /// Sweep step of translational coordinates, m.
    #[arg(value_parser = super::finite_f64, long, default_value_t = 1e-3)]
    pub step_m: f64,
    /// Report jumps in length or moment arm above this, m.
    #[arg(value_parser = super::finite_f64, long, default_value_t = 1e-3)]
    pub threshold_m: f64,
    /// Output folder (default: out/<model>/continuity).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `paleomech continuity`.
pub fn continuity_command(args: &ContinuityArgs) -> Result<(), CliError> {
    for (flag, v) in [
        ("--step-deg", args.step_deg),
        ("--step-m", args.step_m),
        ("--threshold-m", args.threshold_m),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::user(format!(
                "{flag} must be a positive number, got {v}"
            )));
        }
    }
    let loaded = load_model_source(&args.model)?;
    let scene = &loaded.scene;
    let spec = ContinuitySpec {
        coordinates: args.coordinates.clone(),
        step_rad: args.step_deg.to_radians(),
        step_m: args.step_m,
        threshold_m: args.threshold_m,
    };
    let report = continuity(&scene.model, &spec)
        .map_err(|e| CliError::user(format!("{}: {e}", args.model.display())))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(scene, "continuity"));
    let files = [
        ("continuity.csv", report.to_csv(&scene.model)),
        ("continuity.svg", curves_svg(&report, args.threshold_m)),
    ];
    for (name, text) in &files {
        let p = out.join(name);
        write_atomically(&p, text.as_bytes())
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", p.display())))?;
    }
    let jumps = report.events.iter().filter(|e| e.is_jump).count();
    println!(
        "{} muscle–coordinate sweeps: {jumps} jumps above {} m, {} jump-free contact changes; wrote {}/continuity.csv and {}/continuity.svg",
        report.curves.len(),
        args.threshold_m,
        report.events.len() - jumps,
        out.display(),
        out.display()
    );
    Ok(())
}

/// Escapes text for SVG.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One panel per curve (the [`PLOTTED`] with the largest jumps): moment arm (m) against the
/// coordinate (degrees or m), reported steps marked in red.
fn curves_svg(report: &ContinuityReport, threshold: f64) -> String {
    let curves = report.worst(PLOTTED);
    let (w, h) = (320.0, 220.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="11">"#,
        w * curves.len().max(1) as f64,
        h
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    if curves.is_empty() {
        let _ = writeln!(
            s,
            r#"<text x="10" y="20">no muscle crosses the swept coordinates</text>"#
        );
    }
    for (n, c) in curves.iter().enumerate() {
        panel(&mut s, report, c, n as f64 * w, (w, h), threshold);
    }
    s.push_str("</svg>\n");
    s
}

fn panel(
    s: &mut String,
    report: &ContinuityReport,
    c: &ContinuityCurve,
    ox: f64,
    (w, h): (f64, f64),
    threshold: f64,
) {
    let x_of = |v: f64| if c.rotational { v.to_degrees() } else { v };
    let (x0, x1) = (x_of(c.values[0]), x_of(c.values[c.values.len() - 1]));
    let lo = c.moment_arms.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = c
        .moment_arms
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if hi - lo < 1e-9 {
        (lo - 1e-3, hi + 1e-3)
    } else {
        (lo, hi)
    };
    let (left, right, top, bottom) = (ox + 50.0, ox + w - 10.0, 30.0, h - 30.0);
    let px = |x: f64| left + (x - x0) / (x1 - x0).max(1e-12) * (right - left);
    let py = |y: f64| bottom - (y - lo) / (hi - lo) * (bottom - top);
    let _ = writeln!(
        s,
        r##"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#999"/>"##,
        right - left,
        bottom - top
    );
    let points: Vec<String> = c
        .values
        .iter()
        .zip(&c.moment_arms)
        .map(|(v, r)| format!("{:.1},{:.1}", px(x_of(*v)), py(*r)))
        .collect();
    let _ = writeln!(
        s,
        r##"<polyline points="{}" fill="none" stroke="#4c72b0" stroke-width="1.2"/>"##,
        points.join(" ")
    );
    for e in report
        .events
        .iter()
        .filter(|e| e.muscle == c.muscle && e.coordinate == c.coordinate)
    {
        let colour = if e.is_jump { "#c44e52" } else { "#55a868" };
        let x = px(x_of(e.value));
        let _ = writeln!(
            s,
            r#"<line x1="{x:.1}" y1="{top:.1}" x2="{x:.1}" y2="{bottom:.1}" stroke="{colour}" stroke-dasharray="3,2"><title>{}</title></line>"#,
            esc(&e.reason)
        );
    }
    let unit = if c.rotational { "deg" } else { "m" };
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="18" text-anchor="middle">{} about {} (worst jump {:.2e} m; threshold {threshold} m)</text>"#,
        (left + right) / 2.0,
        esc(&c.muscle),
        esc(&c.coordinate),
        c.worst_jump_m
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{} ({unit}): {x0:.4} to {x1:.4}</text>"#,
        (left + right) / 2.0,
        h - 10.0,
        esc(&c.coordinate)
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{top:.1}" text-anchor="end" dy="4">{hi:.4}</text><text x="{:.1}" y="{bottom:.1}" text-anchor="end">{lo:.4}</text><text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">moment arm (m)</text>"#,
        left - 3.0,
        left - 3.0,
        ox + 12.0,
        (top + bottom) / 2.0,
        ox + 12.0,
        (top + bottom) / 2.0
    );
}
