//! `paleomech sensitivity SCENE [--params a,b] [--combination POSTURE/VARIANT] [--out DIR]`:
//! one-at-a-time sensitivity of the maximal load to every `param(…)` the scene declares
//! (`paleomech_engine::optimize::sensitivity`): `sensitivity.csv` (every parameter × combination)
//! and `sensitivity.svg` (a tornado plot of one combination), and a table on stdout.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;
use std::rc::Rc;

use clap::Args;
use paleomech_engine::optimize::run_study;
use paleomech_engine::optimize::{SensitivityRow, one_at_a_time};
use paleomech_engine::scene::{SceneIo, load_scene_with_params};

use super::model_source::default_out;
use super::{CliError, load_scene, write_atomically};

/// Arguments of `paleomech sensitivity`.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// A scene folder (with scene.rhai) or a .rhai file that declares a study and `param`s.
    pub scene: PathBuf,
    /// Only these parameters (comma-separated names; default: all the scene declares).
    #[arg(long, value_delimiter = ',')]
    pub params: Vec<String>,
    /// The combination the tornado plot shows, "posture/variant" (default: the first).
    #[arg(long, value_name = "POSTURE/VARIANT")]
    pub combination: Option<String>,
    /// Output folder (default: out/<scene>/sensitivity).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn num(x: Option<f64>, p: usize) -> String {
    x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "-".into())
}

/// `sensitivity.csv`.
fn csv(rows: &[SensitivityRow]) -> String {
    let mut s = String::from(
        "param,unit,nominal,lo,hi,combination,lambda_lo_bw,lambda_nominal_bw,lambda_hi_bw,elasticity,weak_link_lo,weak_link_nominal,weak_link_hi,source\n",
    );
    let q = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
    for r in rows {
        let w = |i: usize| r.weak_link[i].clone().unwrap_or_default();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.param,
            q(&r.unit),
            r.nominal,
            r.lo,
            r.hi,
            q(&r.combination),
            num(r.lambda_lo, 6),
            num(r.lambda_nominal, 6),
            num(r.lambda_hi, 6),
            num(r.elasticity, 6),
            w(1),
            w(0),
            w(2),
            q(&r.source)
        );
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A tornado plot of `rows` (one combination): per parameter a bar from λ* at lo to λ* at hi,
/// sorted by the bar's length, about the nominal λ* (vertical line).
fn tornado_svg(scene: &str, combination: &str, rows: &[&SensitivityRow]) -> String {
    let mut rows: Vec<&&SensitivityRow> = rows.iter().collect();
    let span = |r: &SensitivityRow| match (r.lambda_lo, r.lambda_hi) {
        (Some(a), Some(b)) => (a - b).abs(),
        _ => 0.0,
    };
    rows.sort_by(|a, b| span(b).total_cmp(&span(a)));
    let nominal = rows.first().and_then(|r| r.lambda_nominal).unwrap_or(0.0);
    let values: Vec<f64> = rows
        .iter()
        .flat_map(|r| [r.lambda_lo, r.lambda_hi, r.lambda_nominal])
        .flatten()
        .collect();
    let lo = values.iter().copied().fold(nominal, f64::min);
    let hi = values.iter().copied().fold(nominal, f64::max);
    let pad = ((hi - lo) * 0.1).max(1e-3);
    let (lo, hi) = (lo - pad, hi + pad);
    let (left, width, row_h, top) = (260.0, 460.0, 34.0, 60.0);
    let x = |v: f64| left + (v - lo) / (hi - lo) * width;
    let height = top + row_h * rows.len() as f64 + 50.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{height}" font-family="sans-serif" font-size="12">"#,
        w = left + width + 40.0
    );
    let _ = writeln!(
        s,
        r#"<text x="10" y="22" font-size="15">{}: λ* (BW) with each parameter at the ends of its range</text>"#,
        esc(scene)
    );
    let _ = writeln!(
        s,
        r##"<text x="10" y="42" fill="#555">{}; blue: low end, red: high end; line: nominal λ* = {nominal:.3}</text>"##,
        esc(combination)
    );
    for (k, r) in rows.iter().enumerate() {
        let y = top + row_h * k as f64;
        let unit = if r.unit == "1" { "" } else { r.unit.as_str() };
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{} [{} – {} {}]</text>"#,
            left - 8.0,
            y + 20.0,
            esc(&r.param),
            r.lo,
            r.hi,
            esc(unit)
        );
        for (v, colour) in [(r.lambda_lo, "#3b6fb6"), (r.lambda_hi, "#c8453a")] {
            if let Some(v) = v {
                let (a, b) = (x(nominal.min(v)), x(nominal.max(v)));
                let _ = writeln!(
                    s,
                    r##"<rect x="{a:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{colour}" opacity="0.8"/>"##,
                    y + 6.0,
                    (b - a).max(0.5),
                    row_h - 12.0
                );
            }
        }
    }
    let xn = x(nominal);
    let _ = writeln!(
        s,
        r##"<line x1="{xn:.1}" y1="{}" x2="{xn:.1}" y2="{:.1}" stroke="#000"/>"##,
        top - 4.0,
        top + row_h * rows.len() as f64
    );
    let axis_y = top + row_h * rows.len() as f64 + 18.0;
    for t in 0..=4 {
        let v = lo + (hi - lo) * t as f64 / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{axis_y}" text-anchor="middle">{v:.2}</text>"#,
            x(v)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{}" text-anchor="middle">λ* (body weights)</text>"#,
        left + width / 2.0,
        axis_y + 18.0
    );
    s.push_str("</svg>\n");
    s
}

/// Runs `paleomech sensitivity`.
pub fn sensitivity_command(args: &SensitivityArgs) -> Result<(), CliError> {
    let scene = load_scene(&args.scene)?;
    if scene.study.is_none() {
        return Err(CliError::user(format!(
            "scene {} declares no study (max_load_study), so there is no λ* to vary",
            scene.name
        )));
    }
    if scene.params.is_empty() {
        return Err(CliError::user(format!(
            "scene {} declares no parameters; declare its guesses with param(\"name\", #{{ nominal, lo, hi, unit, source }})",
            scene.name
        )));
    }
    // Each run (in parallel) loads the scene with its own script engine and importer.
    let rows = one_at_a_time(
        &scene.params,
        &args.params,
        |overrides: &BTreeMap<String, f64>| {
            let io: Rc<dyn SceneIo> = Rc::new(crate::FileIo);
            let s = load_scene_with_params(&args.scene, Some(io), overrides)
                .map_err(|e| e.to_string())?;
            let spec = s.study.as_ref().ok_or("the scene lost its study")?;
            run_study(&s.model, spec).map_err(|e| e.to_string())
        },
    )
    .map_err(CliError::user)?;
    let combination = match &args.combination {
        Some(c) => c.replace('/', " / "),
        None => rows
            .first()
            .map(|r| r.combination.clone())
            .unwrap_or_default(),
    };
    let shown: Vec<&SensitivityRow> = rows
        .iter()
        .filter(|r| r.combination == combination)
        .collect();
    if shown.is_empty() {
        let known: Vec<String> = rows
            .iter()
            .map(|r| r.combination.replace(" / ", "/"))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        return Err(CliError::user(format!(
            "--combination {combination}: the study has {}",
            known.join(", ")
        )));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&scene, "sensitivity"));
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        write_atomically(&p, text.as_bytes())
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", p.display())))
    };
    write("sensitivity.csv", &csv(&rows))?;
    write(
        "sensitivity.svg",
        &tornado_svg(&scene.name, &combination, &shown),
    )?;
    println!(
        "{:<28} {:>24} {:>9} {:>9} {:>9} {:>11}  weak link lo / nom / hi",
        "parameter", "range", "λ*(lo)", "λ*(nom)", "λ*(hi)", "elasticity"
    );
    for r in &shown {
        let w = |i: usize| r.weak_link[i].clone().unwrap_or_else(|| "-".into());
        println!(
            "{:<28} {:>24} {:>9} {:>9} {:>9} {:>11}  {} / {} / {}",
            r.param,
            format!(
                "{} – {} {}",
                r.lo,
                r.hi,
                if r.unit == "1" { "" } else { r.unit.as_str() }
            ),
            num(r.lambda_lo, 3),
            num(r.lambda_nominal, 3),
            num(r.lambda_hi, 3),
            num(r.elasticity, 3),
            w(1),
            w(0),
            w(2)
        );
    }
    println!(
        "({combination}; every combination in {0}/sensitivity.csv; tornado plot {0}/sensitivity.svg)",
        out.display()
    );
    Ok(())
}
