//! OpenSim function elements → [`CoordinateFunction`]: Constant, LinearFunction,
//! PolynomialFunction, SimmSpline (and NaturalCubicSpline / natCubicSpline, which OpenSim 4.6
//! reads as SimmSpline), PiecewiseLinearFunction, PiecewiseConstantFunction and
//! MultiplierFunction around any of them; and the value of a function of zero coordinates.

use paleomech_engine::kinematics::{CoordinateFunction, Piecewise, PiecewiseKind, SimmSpline};
use roxmltree::Node;

use crate::error::OsimError;
use crate::xml::{Ctx, child, elements, tag};

/// Function element names this importer evaluates.
const FUNCTION_TAGS: &[&str] = &[
    "Constant",
    "LinearFunction",
    "PolynomialFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "natCubicSpline",
    "PiecewiseLinearFunction",
    "PiecewiseConstantFunction",
    "MultiplierFunction",
];

/// Function element names OpenSim knows that this importer does not evaluate (a positioned
/// error names them).
const OTHER_FUNCTION_TAGS: &[&str] = &[
    "GCVSpline",
    "StepFunction",
    "Sine",
    "LinearFunctionOfTwoVariables",
    "MultivariatePolynomialFunction",
    "PolynomialFunctionOfTwoVariables",
    "FunctionAdapter",
    "ExpressionBasedFunction",
    "SmoothSegmentedFunction",
];

/// Whether `t` names an OpenSim function element.
pub(super) fn is_function_tag(t: &str) -> bool {
    FUNCTION_TAGS.contains(&t) || OTHER_FUNCTION_TAGS.contains(&t)
}

/// The function element held by `n`: a function child, or one inside a `<function>` wrapper
/// (the OpenSim 3.x and 4.x spellings).
pub(super) fn find_function<'a, 'i>(n: Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    elements(n).find(|c| is_function_tag(tag(*c))).or_else(|| {
        child(n, "function").and_then(|w| elements(w).find(|c| is_function_tag(tag(*c))))
    })
}

/// Knots `<x>` and `<y>` of a spline or piecewise function.
fn knots(ctx: &Ctx, n: Node) -> Result<(Vec<f64>, Vec<f64>), OsimError> {
    let get = |t: &str| match child(n, t) {
        Some(c) => ctx.numbers(c),
        None => Err(ctx.err(n, format!("<{}> without <{t}> knots", tag(n)))),
    };
    Ok((get("x")?, get("y")?))
}

/// Parses a function element (one of [`FUNCTION_TAGS`]).
pub(super) fn parse_function(ctx: &Ctx, n: Node) -> Result<CoordinateFunction, OsimError> {
    let f = match tag(n) {
        "Constant" => CoordinateFunction::Constant(ctx.scalar(n, "value", Some(0.0))?),
        "LinearFunction" => {
            let c = match child(n, "coefficients") {
                Some(c) => ctx.numbers(c)?,
                None => vec![1.0, 0.0],
            };
            if c.len() != 2 {
                return Err(ctx.err(
                    n,
                    format!(
                        "LinearFunction needs 2 coefficients (slope intercept), found {}",
                        c.len()
                    ),
                ));
            }
            CoordinateFunction::Linear {
                slope: c[0],
                intercept: c[1],
            }
        }
        "PolynomialFunction" => {
            let c = match child(n, "coefficients") {
                Some(c) => ctx.numbers(c)?,
                None => vec![1.0, 0.0],
            };
            if c.is_empty() {
                return Err(ctx.err(n, "PolynomialFunction needs at least one coefficient"));
            }
            CoordinateFunction::Polynomial(c)
        }
        "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" => {
            let (x, y) = knots(ctx, n)?;
            let s =
                SimmSpline::new(x, y).map_err(|e| ctx.err(n, format!("invalid spline: {e}")))?;
            CoordinateFunction::SimmSpline(s)
        }
        t @ ("PiecewiseLinearFunction" | "PiecewiseConstantFunction") => {
            let (x, y) = knots(ctx, n)?;
            let kind = if t == "PiecewiseLinearFunction" {
                PiecewiseKind::Linear
            } else {
                PiecewiseKind::Constant
            };
            let p =
                Piecewise::new(x, y, kind).map_err(|e| ctx.err(n, format!("invalid {t}: {e}")))?;
            CoordinateFunction::Piecewise(p)
        }
        "MultiplierFunction" => {
            let scale = ctx.scalar(n, "scale", Some(1.0))?;
            let inner = find_function(n)
                .ok_or_else(|| ctx.err(n, "MultiplierFunction without a <function>"))?;
            CoordinateFunction::Multiplier {
                scale,
                function: Box::new(parse_function(ctx, inner)?),
            }
        }
        other => {
            return Err(ctx.err(
                n,
                format!(
                    "unsupported function type <{other}>: use Constant, LinearFunction, PolynomialFunction, SimmSpline, NaturalCubicSpline, PiecewiseLinearFunction, PiecewiseConstantFunction or MultiplierFunction (see docs/validation.md, \"OpenSim model corpus\")"
                ),
            ));
        }
    };
    Ok(f)
}

/// The value of a function given zero coordinates (a TransformAxis with empty
/// `<coordinates>`), when it has one. OpenSim 4.6 calls the function with an empty argument
/// vector: a `Constant`, and a `MultiplierFunction` around one (what OpenSim's Scale tool writes),
/// give their constant; any function that reads its argument reads past the empty vector
/// (checked with OpenSim 4.6: SimmSpline, PolynomialFunction and PiecewiseLinearFunction crash
/// it, LinearFunction returns an arbitrary value), so it has no defined value: `None`.
pub(super) fn constant_value(f: &CoordinateFunction) -> Option<f64> {
    match f {
        CoordinateFunction::Constant(v) => Some(*v),
        CoordinateFunction::Multiplier { scale, function } => {
            constant_value(function).map(|v| scale * v)
        }
        _ => None,
    }
}
