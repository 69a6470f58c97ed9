//! The published values a scene's results are set beside: `data/paper_values.csv` in the scene
//! folder, read by `paleomech run` when present.
//!
//! Columns (header required, order free, fields may be double-quoted):
//!
//! * `posture` — a posture name of the study, or empty for every posture;
//! * `variant` — a strength variant name, or empty for every variant;
//! * `max_vertical_grf_bw` — the maximal vertical GRF in body weights: one number, or `LO-HI`
//!   for a range (e.g. `2.5-3`); empty for a comparison between variants;
//! * `relation` — `=` (the value), `<` / `>` (λ* is below / above the value), `range` (λ* lies in
//!   `LO-HI`); with `than_variant` set, `<` / `>` compare λ* of `variant` with λ* of that
//!   variant instead (then `max_vertical_grf_bw` is empty);
//! * `than_variant` — optional (see `relation`);
//! * `source` — where the paper states it (section, figure).

/// How the paper states λ* of a combination.
#[derive(Debug, Clone, PartialEq)]
pub enum Relation {
    /// λ* = the value, BW.
    Equal(f64),
    /// λ* below the value, BW.
    Below(f64),
    /// λ* above the value, BW.
    Above(f64),
    /// λ* between the two values, BW.
    Range(f64, f64),
    /// λ* of this variant below λ* of the named variant.
    BelowVariant(String),
    /// λ* of this variant above λ* of the named variant.
    AboveVariant(String),
}

/// One row of `paper_values.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperValue {
    /// Posture name; `None` for every posture.
    pub posture: Option<String>,
    /// Strength-variant name; `None` for every variant.
    pub variant: Option<String>,
    pub relation: Relation,
    /// Where the paper states it.
    pub source: String,
}

impl PaperValue {
    /// Whether this row applies to the combination (`posture`, `variant`).
    pub fn applies_to(&self, posture: &str, variant: &str) -> bool {
        self.posture.as_deref().is_none_or(|p| p == posture)
            && self.variant.as_deref().is_none_or(|v| v == variant)
    }

    /// The band (lo, hi) in BW of a `range` row.
    pub fn band(&self) -> Option<(f64, f64)> {
        match self.relation {
            Relation::Range(lo, hi) => Some((lo, hi)),
            _ => None,
        }
    }
}

/// Parses `paper_values.csv` (see the module documentation); `Err` names the bad line.
pub fn parse(text: &str) -> Result<Vec<PaperValue>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, header)) = lines.next() else {
        return Ok(Vec::new());
    };
    let header = split(header);
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(ci_rel), Some(ci_val)) = (col("relation"), col("max_vertical_grf_bw")) else {
        return Err("paper_values.csv needs the columns relation and max_vertical_grf_bw".into());
    };
    let (ci_p, ci_v, ci_than, ci_src) = (
        col("posture"),
        col("variant"),
        col("than_variant"),
        col("source"),
    );
    let mut out = Vec::new();
    for (n, line) in lines {
        let f = split(line);
        let get = |i: Option<usize>| {
            i.and_then(|i| f.get(i))
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
        };
        let bad = |what: &str| format!("paper_values.csv line {}: {what}", n + 1);
        let value = get(Some(ci_val));
        let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad("not a number"));
        let rel = get(Some(ci_rel)).unwrap_or_default();
        let relation = match (rel.as_str(), get(ci_than), value) {
            ("<", Some(other), _) => Relation::BelowVariant(other),
            (">", Some(other), _) => Relation::AboveVariant(other),
            ("=", None, Some(v)) => Relation::Equal(num(&v)?),
            ("<", None, Some(v)) => Relation::Below(num(&v)?),
            (">", None, Some(v)) => Relation::Above(num(&v)?),
            ("range", None, Some(v)) => {
                let (lo, hi) = v
                    .split_once('-')
                    .ok_or_else(|| bad("a range is written LO-HI"))?;
                Relation::Range(num(lo)?, num(hi)?)
            }
            _ => return Err(bad("relation must be =, <, > or range, with a value")),
        };
        out.push(PaperValue {
            posture: get(ci_p),
            variant: get(ci_v),
            relation,
            source: get(ci_src).unwrap_or_default(),
        });
    }
    Ok(out)
}

/// One CSV line split into fields (double quotes group, `""` is a quote).
fn split(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                if let Some(f) = fields.last_mut() {
                    f.push('"');
                }
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(String::new()),
            c => {
                if let Some(f) = fields.last_mut() {
                    f.push(c);
                }
            }
        }
    }
    fields.iter().map(|f| f.trim().to_string()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_values_ranges_and_comparisons() {
        let text = "posture,variant,max_vertical_grf_bw,relation,than_variant,source\n\
                    upright,2,3.4,=,,\"Results, text\"\n\
                    crouched,4,1,<,,Results\n\
                    ,,2.5-3,range,,Validation\n\
                    ,original,,<,2 BW,Validation\n";
        let v = parse(text).unwrap();
        assert_eq!(v.len(), 4);
        assert_eq!(v[0].relation, Relation::Equal(3.4));
        assert_eq!(v[0].source, "Results, text");
        assert_eq!(v[1].relation, Relation::Below(1.0));
        assert_eq!(v[2].band(), Some((2.5, 3.0)));
        assert!(v[2].applies_to("any", "thing"));
        assert!(!v[0].applies_to("upright", "1"));
        assert_eq!(v[3].relation, Relation::BelowVariant("2 BW".into()));
        assert!(parse("posture,variant,max_vertical_grf_bw,relation\nu,1,x,=\n").is_err());
    }

    #[test]
    fn the_scenes_files_parse() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for scene in ["coelophysis", "ostrich", "human"] {
            let p = root
                .join("scenes")
                .join(scene)
                .join("data/paper_values.csv");
            let text = std::fs::read_to_string(&p).unwrap();
            let v = parse(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            assert!(!v.is_empty(), "{scene}");
            assert!(
                v.iter().all(|r| !r.source.is_empty()),
                "{scene}: a source per row"
            );
        }
    }
}
