//! The scene verb `param(name, #{ nominal, lo, hi, unit, source, dist?, sd? })`: a guessed input
//! declared with its plausible range and its source, used in the script like a number. `dist`
//! (default "uniform"; "normal", "lognormal" with `sd`, "triangular") is what a sweep draws it
//! from (`crate::sweep::Distribution`). The value is the
//! nominal one unless the scene is loaded with an override (`paleomech sensitivity`, sweeps),
//! so every guess's influence can be measured without editing the script.
//!
//! ```rhai
//! let wrap_r = param("ankle_wrap_radius", #{ nominal: 0.012, lo: 0.008, hi: 0.016, unit: "m",
//!     source: "assumption: ±33 % of the condyle radius" });
//! ```

use std::cell::RefCell;
use std::rc::Rc;

use rhai::{Engine, EvalAltResult, Map, NativeCallContext, Position};

use super::api::SceneBuilder;
use super::options::Options;
use crate::sweep::Distribution;

type CallResult<T> = Result<T, Box<EvalAltResult>>;

fn fail<T>(message: String, pos: Position) -> CallResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(message.into(), pos)))
}

/// A declared parameter and the value the script received.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// Its name.
    pub name: String,
    /// The nominal value.
    pub nominal: f64,
    /// The lower end of the plausible range.
    pub lo: f64,
    /// The upper end.
    pub hi: f64,
    /// Its unit, in words ("m", "deg", "kg", "1").
    pub unit: String,
    /// Where the nominal value and the range come from.
    pub source: String,
    /// The value the script used (the nominal one or the override).
    pub value: f64,
    /// What a sweep draws it from.
    pub distribution: Distribution,
}

fn param_verb(name: &str, opts: Map, b: &mut SceneBuilder) -> Result<f64, String> {
    let call = format!("param(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &["nominal", "lo", "hi", "unit", "source", "dist", "sd"],
    )?;
    let (nominal, lo, hi) = (o.number("nominal")?, o.number("lo")?, o.number("hi")?);
    if !(nominal.is_finite() && lo.is_finite() && hi.is_finite() && lo <= nominal && nominal <= hi)
    {
        return Err(format!(
            "{call}: needs finite lo <= nominal <= hi, got {lo}, {nominal}, {hi}"
        ));
    }
    if lo == hi {
        return Err(format!(
            "{call}: lo and hi are equal ({lo}); give the plausible range"
        ));
    }
    let source = o.string("source")?.ok_or_else(|| {
        format!(
            "{call}: 'source' is required (the paper, the model's authors, or \"assumption: …\")"
        )
    })?;
    let unit = o.string("unit")?.unwrap_or_else(|| "1".into());
    let dist = o.string("dist")?.unwrap_or_else(|| "uniform".into());
    let sd = o.has("sd").then(|| o.number("sd")).transpose()?;
    let distribution =
        Distribution::new(name, &dist, nominal, lo, hi, sd).map_err(|e| format!("{call}: {e}"))?;
    if b.params.iter().any(|p| p.name == name) {
        return Err(format!(
            "{call}: a parameter \"{name}\" is already declared"
        ));
    }
    let value = match b.param_overrides.get(name) {
        Some(&v) if v.is_finite() => v,
        Some(&v) => return Err(format!("{call}: the override {v} is not finite")),
        None => nominal,
    };
    b.params.push(ParamSpec {
        name: name.to_string(),
        nominal,
        lo,
        hi,
        unit,
        source,
        value,
        distribution,
    });
    Ok(value)
}

/// Registers `param` on `engine`.
pub fn register_param(engine: &mut Engine, builder: Rc<RefCell<SceneBuilder>>) {
    engine.register_fn(
        "param",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<f64> {
            param_verb(name, opts, &mut builder.borrow_mut())
                .or_else(|e| fail(e, ctx.call_position()))
        },
    );
}
