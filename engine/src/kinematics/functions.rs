//! Scalar functions of one coordinate, as OpenSim uses them in `TransformAxis`, `MovingPathPoint`
//! and `CoordinateCouplerConstraint`: Constant, Linear, Polynomial, SimmSpline (Forsythe–Malcolm–Moler
//! cubic spline with linear extrapolation) and Multiplier.
//!
//! Inputs and outputs are in the units of the quantity the function maps (radians or metres in,
//! radians or metres out); the engine never converts units inside a function.

use serde::{Deserialize, Serialize};

/// Why a function could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FunctionError {
    /// Fewer knots (count given) than the function needs: 2 for a spline or a linear piecewise
    /// function, 1 for a constant one.
    #[error("spline needs at least 2 knots, got {0}")]
    TooFewKnots(usize),
    /// The knot abscissae and values have different lengths (x's, then y's).
    #[error("spline x and y have different lengths ({0} and {1})")]
    LengthMismatch(usize, usize),
    /// A knot abscissa is not above the one before it.
    #[error(
        "spline knots must be strictly increasing (x[{index}] = {value} is not above the previous knot)"
    )]
    NotIncreasing {
        /// Index of the offending knot.
        index: usize,
        /// Its abscissa.
        value: f64,
    },
    /// A knot, value or coefficient (given) is NaN or infinite.
    #[error("function coefficient or knot is not a finite number ({0})")]
    NonFinite(f64),
    /// A polynomial without coefficients.
    #[error("polynomial needs at least one coefficient")]
    EmptyPolynomial,
}

/// A cubic spline through knots (x_k, y_k) with the Forsythe–Malcolm–Moler end conditions
/// (`SPLINE`/`SEVAL`), as OpenSim's `SimmSpline`. On piece k, f(u) = y_k + dx(b_k + dx(c_k + dx·d_k))
/// with dx = u − x_k; outside [x_0, x_{n−1}] it extrapolates linearly with the end slopes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimmSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl SimmSpline {
    /// Builds the spline from knots `x` (strictly increasing) and values `y`.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<SimmSpline, FunctionError> {
        let n = x.len();
        if n != y.len() {
            return Err(FunctionError::LengthMismatch(n, y.len()));
        }
        if n < 2 {
            return Err(FunctionError::TooFewKnots(n));
        }
        if let Some(v) = x.iter().chain(y.iter()).find(|v| !v.is_finite()) {
            return Err(FunctionError::NonFinite(*v));
        }
        for i in 1..n {
            if x[i] <= x[i - 1] {
                return Err(FunctionError::NotIncreasing {
                    index: i,
                    value: x[i],
                });
            }
        }
        let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        if n < 3 {
            // Two knots: a straight line.
            b[0] = (y[1] - y[0]) / (x[1] - x[0]);
            b[1] = b[0];
            return Ok(SimmSpline { x, y, b, c, d });
        }
        let nm1 = n - 1;
        // Tridiagonal system for the second-derivative-like coefficients.
        d[0] = x[1] - x[0];
        c[1] = (y[1] - y[0]) / d[0];
        for i in 1..nm1 {
            d[i] = x[i + 1] - x[i];
            b[i] = 2.0 * (d[i - 1] + d[i]);
            c[i + 1] = (y[i + 1] - y[i]) / d[i];
            c[i] = c[i + 1] - c[i];
        }
        // End conditions: match the third derivative to third divided differences.
        b[0] = -d[0];
        b[nm1] = -d[n - 2];
        c[0] = 0.0;
        c[nm1] = 0.0;
        if n > 3 {
            c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
            c[nm1] = c[n - 2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
            c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
            c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (x[nm1] - x[n - 4]);
        }
        // Forward elimination and back substitution.
        for i in 1..n {
            let t = d[i - 1] / b[i - 1];
            b[i] -= t * d[i - 1];
            c[i] -= t * c[i - 1];
        }
        c[nm1] /= b[nm1];
        for i in (0..nm1).rev() {
            c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
        }
        // Polynomial coefficients of each piece.
        b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1]);
        for i in 0..nm1 {
            b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
            d[i] = (c[i + 1] - c[i]) / d[i];
            c[i] *= 3.0;
        }
        c[nm1] *= 3.0;
        d[nm1] = d[n - 2];
        Ok(SimmSpline { x, y, b, c, d })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Knot values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Value and first derivative at `u`.
    pub fn value_and_slope(&self, u: f64) -> (f64, f64) {
        let n = self.x.len();
        if u < self.x[0] {
            return (self.y[0] + self.b[0] * (u - self.x[0]), self.b[0]);
        }
        if u > self.x[n - 1] {
            return (
                self.y[n - 1] + self.b[n - 1] * (u - self.x[n - 1]),
                self.b[n - 1],
            );
        }
        // Binary search for the piece k with x_k <= u < x_{k+1}.
        let k = match self.x.partition_point(|&xk| xk <= u) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let dx = u - self.x[k];
        let value = self.y[k] + dx * (self.b[k] + dx * (self.c[k] + dx * self.d[k]));
        let slope = self.b[k] + dx * (2.0 * self.c[k] + 3.0 * dx * self.d[k]);
        (value, slope)
    }
}

/// How a [`Piecewise`] function runs between its knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PiecewiseKind {
    /// Straight segments between the knots, extended with the end segments' slopes (OpenSim
    /// `PiecewiseLinearFunction`).
    Linear,
    /// The value of the knot at or to the left of q; y_0 below the first knot, y_{n−1} above the
    /// last; derivative zero (OpenSim `PiecewiseConstantFunction`).
    Constant,
}

/// A function through knots (x_k, y_k), x strictly increasing, that is linear or constant
/// between them (OpenSim `PiecewiseLinearFunction` / `PiecewiseConstantFunction`; OpenSim 4.6
/// gives the slope of the segment to the right of a knot at the knot, and of the end segment
/// beyond the ends).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Piecewise {
    x: Vec<f64>,
    y: Vec<f64>,
    kind: PiecewiseKind,
}

impl Piecewise {
    /// Builds the function from knots `x` (strictly increasing) and values `y` (at least one
    /// knot for `Constant`, two for `Linear`).
    pub fn new(x: Vec<f64>, y: Vec<f64>, kind: PiecewiseKind) -> Result<Piecewise, FunctionError> {
        let n = x.len();
        if n != y.len() {
            return Err(FunctionError::LengthMismatch(n, y.len()));
        }
        let min = if kind == PiecewiseKind::Linear { 2 } else { 1 };
        if n < min {
            return Err(FunctionError::TooFewKnots(n));
        }
        if let Some(v) = x.iter().chain(y.iter()).find(|v| !v.is_finite()) {
            return Err(FunctionError::NonFinite(*v));
        }
        if let Some(i) = (1..n).find(|&i| x[i] <= x[i - 1]) {
            return Err(FunctionError::NotIncreasing {
                index: i,
                value: x[i],
            });
        }
        Ok(Piecewise { x, y, kind })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Knot values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Linear or constant between the knots.
    pub fn kind(&self) -> PiecewiseKind {
        self.kind
    }

    /// Value and first derivative at `u`.
    pub fn value_and_slope(&self, u: f64) -> (f64, f64) {
        let n = self.x.len();
        // The knot at or to the left of u (0 below the first knot).
        let k = self.x.partition_point(|&xk| xk <= u).saturating_sub(1);
        match self.kind {
            PiecewiseKind::Constant => (self.y[k], 0.0),
            PiecewiseKind::Linear => {
                let s = k.min(n - 2);
                let slope = (self.y[s + 1] - self.y[s]) / (self.x[s + 1] - self.x[s]);
                (self.y[s] + slope * (u - self.x[s]), slope)
            }
        }
    }
}

/// A scalar function f(q) of one coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum CoordinateFunction {
    /// f(q) = value.
    Constant(f64),
    /// f(q) = slope·q + intercept (OpenSim `LinearFunction <coefficients>slope intercept`).
    Linear {
        /// Output per unit input.
        slope: f64,
        /// Value at q = 0.
        intercept: f64,
    },
    /// f(q) = Σ c_k q^(n−1−k), coefficients highest order first (OpenSim `PolynomialFunction`).
    Polynomial(Vec<f64>),
    /// OpenSim `SimmSpline` (and `NaturalCubicSpline`, which OpenSim renames to it on load).
    SimmSpline(SimmSpline),
    /// f(q) = scale·g(q) (OpenSim `MultiplierFunction`).
    Multiplier {
        /// The factor the inner function's value is multiplied by.
        scale: f64,
        /// The inner function g.
        function: Box<CoordinateFunction>,
    },
    /// OpenSim `PiecewiseLinearFunction` or `PiecewiseConstantFunction`.
    Piecewise(Piecewise),
}

impl CoordinateFunction {
    /// The identity f(q) = q.
    pub fn identity() -> CoordinateFunction {
        CoordinateFunction::Linear {
            slope: 1.0,
            intercept: 0.0,
        }
    }

    /// Checks that every coefficient is finite and the polynomial is not empty.
    pub fn validate(&self) -> Result<(), FunctionError> {
        let finite = |v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(FunctionError::NonFinite(v))
            }
        };
        match self {
            CoordinateFunction::Constant(v) => finite(*v),
            CoordinateFunction::Linear { slope, intercept } => {
                finite(*slope)?;
                finite(*intercept)
            }
            CoordinateFunction::Polynomial(c) => {
                if c.is_empty() {
                    return Err(FunctionError::EmptyPolynomial);
                }
                c.iter().try_for_each(|v| finite(*v))
            }
            CoordinateFunction::SimmSpline(_) | CoordinateFunction::Piecewise(_) => Ok(()),
            CoordinateFunction::Multiplier { scale, function } => {
                finite(*scale)?;
                function.validate()
            }
        }
    }

    /// Value f(q).
    pub fn value(&self, q: f64) -> f64 {
        self.value_and_slope(q).0
    }

    /// Value f(q) and derivative f'(q).
    pub fn value_and_slope(&self, q: f64) -> (f64, f64) {
        match self {
            CoordinateFunction::Constant(v) => (*v, 0.0),
            CoordinateFunction::Linear { slope, intercept } => (slope * q + intercept, *slope),
            CoordinateFunction::Polynomial(coeffs) => {
                // Horner's scheme for the value and the derivative together.
                let (mut v, mut dv) = (0.0, 0.0);
                for c in coeffs {
                    dv = dv * q + v;
                    v = v * q + c;
                }
                (v, dv)
            }
            CoordinateFunction::SimmSpline(s) => s.value_and_slope(q),
            CoordinateFunction::Piecewise(p) => p.value_and_slope(q),
            CoordinateFunction::Multiplier { scale, function } => {
                let (v, dv) = function.value_and_slope(q);
                (scale * v, scale * dv)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// OpenSim 4.6 `PiecewiseLinearFunction` / `PiecewiseConstantFunction` through
    /// (0, 0), (1, 1), (2, 0.5), (3.5, 2): calcValue and calcDerivative, printed by OpenSim's
    /// Python API (values and slopes at and between knots and beyond both ends).
    #[test]
    fn piecewise_functions_match_opensim() {
        let x = vec![0.0, 1.0, 2.0, 3.5];
        let y = vec![0.0, 1.0, 0.5, 2.0];
        let lin = Piecewise::new(x.clone(), y.clone(), PiecewiseKind::Linear).unwrap();
        let con = Piecewise::new(x, y, PiecewiseKind::Constant).unwrap();
        // (u, linear value, linear slope, constant value)
        for (u, lv, ls, cv) in [
            (-1.0, -1.0, 1.0, 0.0),
            (0.0, 0.0, 1.0, 0.0),
            (1.0, 1.0, -0.5, 1.0),
            (1.5, 0.75, -0.5, 1.0),
            (2.0, 0.5, 1.0, 0.5),
            (3.5, 2.0, 1.0, 2.0),
            (4.0, 2.5, 1.0, 2.0),
        ] {
            let (v, s) = lin.value_and_slope(u);
            assert!(
                (v - lv).abs() < 1e-15 && (s - ls).abs() < 1e-15,
                "linear at {u}: {v} {s}"
            );
            assert_eq!(con.value_and_slope(u), (cv, 0.0), "constant at {u}");
        }
        assert!(Piecewise::new(vec![0.0], vec![1.0], PiecewiseKind::Linear).is_err());
        assert!(Piecewise::new(vec![0.0, 0.0], vec![1.0, 2.0], PiecewiseKind::Linear).is_err());
    }

    fn spline(x: &[f64], y: &[f64]) -> CoordinateFunction {
        CoordinateFunction::SimmSpline(SimmSpline::new(x.to_vec(), y.to_vec()).unwrap())
    }

    /// docs/algorithms.md §A1 [RUN], `oracles/osim_ma_oracles.json`: OpenSim 4.6 SimmSpline values.
    #[test]
    fn simm_spline_matches_opensim_oracle_inside_and_outside_knots() {
        let f = spline(&[0.0, 1.0, 2.0, 3.0, 4.0], &[0.0, 1.0, 0.0, 1.0, 0.0]);
        for (u, expected) in [
            (-1.0, -3.5555555556),
            (0.5, 1.0555555556),
            (1.5, 0.3888888889),
            (2.5, 0.3888888889),
            (3.75, 0.6979166667),
            (5.0, -3.5555555556),
        ] {
            assert!(
                (f.value(u) - expected).abs() < 1e-9,
                "f({u}) = {}",
                f.value(u)
            );
        }
        let g = spline(&[0.0, 0.5, 1.5, 3.0], &[1.0, 2.0, 0.5, 4.0]);
        for (u, expected) in [
            (0.25, 1.7465277778),
            (1.0, 1.5111111111),
            (2.0, -0.0666666667),
            (2.9, 3.1189333333),
        ] {
            assert!(
                (g.value(u) - expected).abs() < 1e-9,
                "g({u}) = {}",
                g.value(u)
            );
        }
    }

    #[test]
    fn simm_spline_interpolates_knots_and_slope_matches_finite_difference() {
        let x = [-1.0, 0.0, 1.0, 2.0, 3.5];
        let y = [-0.01, 0.0, 0.02, 0.01, -0.03];
        let f = spline(&x, &y);
        for (xi, yi) in x.iter().zip(y) {
            assert!((f.value(*xi) - yi).abs() < 1e-14);
        }
        for u in [-2.0, -0.3, 0.7, 1.9, 3.0, 4.0] {
            let h = 1e-6;
            let fd = (f.value(u + h) - f.value(u - h)) / (2.0 * h);
            assert!((f.value_and_slope(u).1 - fd).abs() < 1e-7, "slope at {u}");
        }
    }

    #[test]
    fn two_and_three_knot_splines() {
        let line = spline(&[0.0, 2.0], &[1.0, 5.0]);
        assert!((line.value(1.0) - 3.0).abs() < 1e-15);
        assert!((line.value(-1.0) - -1.0).abs() < 1e-15);
        // Three knots on a parabola-free line stay linear.
        let three = spline(&[0.0, 1.0, 2.0], &[0.0, 2.0, 4.0]);
        assert!((three.value(0.5) - 1.0).abs() < 1e-12);
    }

    /// docs/algorithms.md §A1 [RUN]: LinearFunction (2,−1) at 3 → 5; Polynomial [2,−1,0.5] at 3 → 15.5.
    #[test]
    fn linear_polynomial_multiplier_match_opensim() {
        let lin = CoordinateFunction::Linear {
            slope: 2.0,
            intercept: -1.0,
        };
        assert_eq!(lin.value(3.0), 5.0);
        let poly = CoordinateFunction::Polynomial(vec![2.0, -1.0, 0.5]);
        assert_eq!(poly.value(3.0), 15.5);
        assert_eq!(poly.value_and_slope(3.0).1, 11.0);
        let mul = CoordinateFunction::Multiplier {
            scale: -2.0,
            function: Box::new(poly),
        };
        assert_eq!(mul.value(3.0), -31.0);
        assert_eq!(
            CoordinateFunction::Constant(0.25).value_and_slope(9.0),
            (0.25, 0.0)
        );
    }

    #[test]
    fn bad_splines_are_errors() {
        assert_eq!(
            SimmSpline::new(vec![0.0], vec![1.0]),
            Err(FunctionError::TooFewKnots(1))
        );
        assert!(matches!(
            SimmSpline::new(vec![0.0, 0.0], vec![1.0, 2.0]),
            Err(FunctionError::NotIncreasing { index: 1, .. })
        ));
        assert!(matches!(
            SimmSpline::new(vec![0.0, f64::NAN], vec![1.0, 2.0]),
            Err(FunctionError::NonFinite(_))
        ));
        assert!(CoordinateFunction::Polynomial(vec![]).validate().is_err());
    }
}
