//! `docs/reproduction.md`: every numbered finding of Bishop, Cuff & Hutchinson (2021) — the
//! *Coelophysis* Results and the Validation — beside this project's number, with ✔ or ✘ and the
//! reason for each ✘ (issue 16, point 4). The findings are those listed in
//! `scenes/coelophysis/data/paper_results.md`, with their locations in the paper.
//!
//! The test runs `paleomech run` on the three scenes, builds the document from their
//! `results.json` and compares it with the committed file. After a change of results, regenerate
//! it with `REGENERATE_DOCS=1 cargo test --test reproduction` and commit the new file.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_paleomech");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `paleomech run scenes/<scene> --no-recording` into a fresh temporary folder; its results.json.
fn run(scene: &str) -> Value {
    let out: PathBuf = std::env::temp_dir().join(format!(
        "paleomech-reproduction-{}-{scene}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(BIN)
        .current_dir(root())
        .args(["run", &format!("scenes/{scene}"), "--no-recording", "--out"])
        .arg(&out)
        .output()
        .expect("run paleomech");
    assert!(
        status.status.success(),
        "{scene}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let text = std::fs::read_to_string(out.join("results.json")).expect("results.json");
    let _ = std::fs::remove_dir_all(&out);
    serde_json::from_str(&text).expect("results.json is JSON")
}

/// One combination of a study.
struct Combo<'a>(&'a Value);

impl Combo<'_> {
    fn lambda(&self) -> f64 {
        self.0["max_vertical_grf_bw"].as_f64().unwrap_or(f64::NAN)
    }
    fn text(&self, key: &str) -> String {
        self.0[key].as_str().unwrap_or("-").to_string()
    }
    fn num(&self, key: &str) -> Option<f64> {
        self.0[key].as_f64()
    }
}

fn combos(r: &Value) -> Vec<Combo<'_>> {
    r["combinations"]
        .as_array()
        .expect("combinations")
        .iter()
        .map(Combo)
        .collect()
}

fn find<'a>(r: &'a Value, posture: &str, variant: &str) -> Combo<'a> {
    combos(r)
        .into_iter()
        .find(|c| c.text("posture") == posture && c.text("variant") == variant)
        .unwrap_or_else(|| panic!("no combination {posture}/{variant}"))
}

/// A row of the table: finding, paper, ours, verdict, reason (empty when ✔).
struct Row {
    finding: &'static str,
    location: &'static str,
    paper: String,
    ours: String,
    ok: bool,
    reason: &'static str,
}

fn table(title: &str, rows: &[Row]) -> String {
    let mut s = format!(
        "## {title}\n\n| # | finding (location in the paper) | paper | this project | | why not |\n|---|---|---|---|---|---|\n"
    );
    for (i, r) in rows.iter().enumerate() {
        s += &format!(
            "| {} | {} ({}) | {} | {} | {} | {} |\n",
            i + 1,
            r.finding,
            r.location,
            r.paper,
            r.ours,
            if r.ok { "✔" } else { "✘" },
            if r.ok { "" } else { r.reason }
        );
    }
    s + "\n"
}

const POSTURES: [&str; 3] = ["upright", "semi_crouched", "crouched"];
const VARIANTS: [&str; 4] = ["1", "2", "3", "4"];

fn coelophysis_rows(r: &Value) -> Vec<Row> {
    let lam = |p: &str, v: &str| find(r, p, v).lambda();
    let ordered = VARIANTS.iter().all(|v| {
        lam("upright", v) > lam("semi_crouched", v) && lam("semi_crouched", v) > lam("crouched", v)
    });
    let mut ratios = Vec::new();
    for p in POSTURES {
        ratios.push(lam(p, "3") / lam(p, "1"));
    }
    let similar = ratios.iter().all(|x| (x - 1.0).abs() < 0.25);
    let below: Vec<String> = POSTURES
        .iter()
        .flat_map(|p| VARIANTS.iter().map(move |v| (*p, *v)))
        .filter(|(p, v)| lam(p, v) < 1.0)
        .map(|(p, v)| format!("{p}/{v}"))
        .collect();
    let v4_lowest = POSTURES
        .iter()
        .all(|p| VARIANTS.iter().all(|v| lam(p, "4") <= lam(p, v) + 1e-12));
    let mtp = combos(r)
        .iter()
        .filter_map(|c| c.num("mtp_reserve_share"))
        .fold(0.0, f64::max);
    let paper12: Vec<Combo> = combos(r)
        .into_iter()
        .filter(|c| VARIANTS.contains(&c.text("variant").as_str()))
        .collect();
    let ankle = paper12
        .iter()
        .filter(|c| c.text("weak_link_by_activation") == "ankle")
        .count();
    let (best_name, best) = paper12
        .iter()
        .map(|c| {
            (
                format!("{}/{}", c.text("posture"), c.text("variant")),
                c.lambda(),
            )
        })
        .fold((String::new(), f64::NEG_INFINITY), |a, b| {
            if b.1 > a.1 { b } else { a }
        });
    let above = paper12.iter().filter(|c| c.lambda() >= 2.5).count();
    let u_max = paper12
        .iter()
        .filter_map(|c| c.num("dimensionless_speed"))
        .fold(f64::NAN, f64::max);
    vec![
        Row {
            finding: "more upright postures sustain higher GRF in every Fmax variant",
            location: "Coelophysis Results",
            paper: "upright > semi-crouched > crouched".into(),
            ours: format!(
                "variant 2: {:.2} > {:.2} > {:.2}",
                lam("upright", "2"),
                lam("semi_crouched", "2"),
                lam("crouched", "2")
            ),
            ok: ordered,
            reason: "",
        },
        Row {
            finding: "variants 1 and 3 give very similar results",
            location: "Coelophysis Results; Caveats",
            paper: "similar".into(),
            ours: format!(
                "λ*(3)/λ*(1) = {}",
                ratios
                    .iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            ok: similar,
            reason: "with digit III on the body midline the hip's frontal-plane moment limits variant 1 (2 BW for every MTU, including the hip abductors of group 4), while variant 3 gives group 4 2.8–21 BW; our abductor attachments are estimates (no scans), so their moment arms are the likely difference",
        },
        Row {
            finding: "variant 4 is lowest; two combinations below 1 BW",
            location: "Coelophysis Results; Fig. 10 caption",
            paper: "variant 4 lowest; 2 below 1 BW".into(),
            ours: format!(
                "{} below 1 BW ({}); variant 4 lowest: {}",
                below.len(),
                below.join(", "),
                if v4_lowest { "yes" } else { "no" }
            ),
            ok: v4_lowest && below.len() == 2,
            reason: "the hip-abduction limit above puts variants 1, 2 and 4 below 1 BW; variant 2 (1 BW for the hip abductors) is lowest",
        },
        Row {
            finding: "the MTP reserve is never recruited more than 17 %",
            location: "Coelophysis Results",
            paper: "≤ 17 %".into(),
            ours: format!("≤ {:.1} %", 100.0 * mtp),
            ok: mtp <= 0.17,
            reason: "",
        },
        Row {
            finding: "the ankle is the weak link: highest mean extensor activation in every posture and variant",
            location: "Coelophysis Results, Fig. 10B",
            paper: "ankle in 12 of 12".into(),
            ours: format!("ankle in {ankle} of 12 (Table 3 groups 2, 3, 6)"),
            ok: ankle == 12,
            reason: "where the hip's frontal-plane moment limits λ*, the sagittal extensors are far from saturated and the most activated group is the knee's or the ankle's by small margins",
        },
        Row {
            finding: "the highest combination is variant 2 upright at 3.4 BW",
            location: "Coelophysis Results",
            paper: "upright/2 = 3.4 BW".into(),
            ours: format!(
                "upright/2 = {:.2} BW; highest {best_name} = {best:.2} BW",
                lam("upright", "2")
            ),
            ok: best_name == "upright/2" && (lam("upright", "2") - 3.4).abs() < 0.2,
            reason: "variant 2 gives the hip abductors 1 BW, which cannot hold the midline foot in this model; with the foot under the hip joint (param foot_lateral_offset = 0.045 m) upright/2 gives 1.95 BW, ankle-limited",
        },
        Row {
            finding: "only one combination reaches 2.5 BW",
            location: "Coelophysis Results",
            paper: "1 of 12".into(),
            ours: format!("{above} of 12"),
            ok: above == 1,
            reason: "see the two rows above",
        },
        Row {
            finding: "dimensionless speeds of the faster combinations",
            location: "Coelophysis Results",
            paper: "Û = 2.27–4.23".into(),
            ours: format!("Û ≤ {u_max:.2} (provisional: speed_verified false)"),
            ok: (2.27..=4.23).contains(&u_max),
            reason: "λ* is lower (above) and the BIRDS coefficients are an unverified secondary transcription",
        },
    ]
}

fn validation_rows(ostrich: &Value, human: &Value) -> Vec<Row> {
    let o = |v: &str| find(ostrich, "midstance_run", v);
    let h = |v: &str| find(human, "midstance_run", v);
    let band = |x: f64| (2.5..=3.0).contains(&x);
    let (o1, o2, h1, h2) = (
        o("original").lambda(),
        o("2 BW").lambda(),
        h("original").lambda(),
        h("2 BW").lambda(),
    );
    let knee = |c: Combo| c.text("weak_link_by_activation") == "knee";
    let speeds: Vec<f64> = ["original", "2 BW"]
        .iter()
        .filter_map(|v| o(v).num("speed_m_s"))
        .collect();
    vec![
        Row {
            finding: "ostrich maximal vertical GRF within 2.5–3 BW",
            location: "Validation; Fig. 9B",
            paper: "2.5–3 BW".into(),
            ours: format!("original {o1:.2}, 2 BW {o2:.2}"),
            ok: band(o1) && band(o2),
            reason: "",
        },
        Row {
            finding: "human maximal vertical GRF within 2.5–3 BW",
            location: "Validation; Fig. 9B",
            paper: "2.5–3 BW".into(),
            ours: format!("original {h1:.2}, 2 BW {h2:.2}"),
            ok: band(h1) && band(h2),
            reason: "the original Rajagopal Fmax give 3.70 BW (hip rotation the LP's weak link); our human pose, GRF point and reserves are reconstructions of the paper's description, not its files (scenes/human/README.md)",
        },
        Row {
            finding: "human: the original Fmax outperform 2 BW",
            location: "Validation",
            paper: "original > 2 BW".into(),
            ours: format!("{h1:.2} vs {h2:.2}"),
            ok: h1 > h2,
            reason: "",
        },
        Row {
            finding: "ostrich: 2 BW outperforms the original Fmax",
            location: "Validation",
            paper: "2 BW > original".into(),
            ours: format!("{o2:.4} vs {o1:.4}"),
            ok: o2 > o1,
            reason: "",
        },
        Row {
            finding: "the knee is the weak link (highest mean extensor activation) in both species",
            location: "Validation; Fig. 9C",
            paper: "knee".into(),
            ours: format!(
                "ostrich {} / {}, human {} / {}",
                o("original").text("weak_link_by_activation"),
                o("2 BW").text("weak_link_by_activation"),
                h("original").text("weak_link_by_activation"),
                h("2 BW").text("weak_link_by_activation")
            ),
            ok: knee(o("original")) && knee(o("2 BW")) && knee(h("original")) && knee(h("2 BW")),
            reason: "the extensor means of the validation models use the sign of the required moment (the paper's Table S4 muscle lists are not available)",
        },
        Row {
            finding: "the ostrich's forces correspond to 7.1–10.8 m/s",
            location: "Validation",
            paper: "7.1–10.8 m/s".into(),
            ours: format!(
                "{} m/s (provisional: speed_verified false)",
                speeds
                    .iter()
                    .map(|x| format!("{x:.1}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            ok: speeds.iter().all(|x| (7.1..=10.8).contains(x)) && !speeds.is_empty(),
            reason: "the BIRDS coefficients are an unverified secondary transcription",
        },
    ]
}

#[test]
fn reproduction_document_is_current() {
    let coelophysis = run("coelophysis");
    let ostrich = run("ostrich");
    let human = run("human");
    let c = coelophysis_rows(&coelophysis);
    let v = validation_rows(&ostrich, &human);
    let count = |rows: &[Row]| rows.iter().filter(|r| r.ok).count();
    let mut doc = String::from(
        "# Reproduction of Bishop, Cuff & Hutchinson (2021)\n\n\
         Generated by `tests/reproduction.rs` from `paleomech run` on `scenes/coelophysis`, \
         `scenes/ostrich` and `scenes/human` (regenerate: `REGENERATE_DOCS=1 cargo test --test \
         reproduction`). Each numbered finding of the paper's *Coelophysis* Results and \
         Validation (the list and its locations: `scenes/coelophysis/data/paper_results.md`) \
         beside this project's number. Numbers are rounded to two decimals. The *Coelophysis* \
         rows use the paper's twelve combinations (variants 1–4); variant `3_this_model` is \
         reported in `results.json` and the README.\n\n",
    );
    doc += &format!(
        "Reproduced: {} of {} *Coelophysis* findings, {} of {} validation findings.\n\n",
        count(&c),
        c.len(),
        count(&v),
        v.len()
    );
    doc += &table("*Coelophysis* Results", &c);
    doc += &table("Validation (human and ostrich)", &v);
    let path = root().join("docs/reproduction.md");
    if std::env::var_os("REGENERATE_DOCS").is_some() {
        std::fs::write(&path, &doc).expect("write docs/reproduction.md");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == doc,
        "docs/reproduction.md is out of date; regenerate it with \
         `REGENERATE_DOCS=1 cargo test --test reproduction` and commit it.\n--- generated ---\n{doc}"
    );
    // Findings that hold today: a change that breaks them must be deliberate.
    assert!(c[0].ok, "posture ordering");
    assert!(c[3].ok, "MTP reserve share");
    assert!(v[0].ok && v[2].ok && v[3].ok, "validation findings");
}
