//! Speed from the maximal vertical ground reaction force (Bishop et al. 2021, last step of the
//! workflow; docs/algorithms.md §C).
//!
//! The maximal load factor λ* of [`super::max_load`] is the largest peak vertical GRF the limb
//! withstands, in body weights. The BIRDS model of Bishop et al. (2018a, PLoS ONE 13:e0192172)
//! predicts the vertical GRF over stance from the dimensionless speed Û = v/√(g h) (h = hip
//! height); its peak increases monotonically with Û, so Û follows from λ* by bisection, then
//! v = Û√(g h) and the Froude number Fr = v²/(g h) = Û² (Alexander & Jayes 1983).
//!
//! The coefficients live in `engine/data/birds_speed_model.json` with their provenance: they come
//! from a secondary transcription and are **not verified against the paper** (see the file).

use serde::Deserialize;
use thiserror::Error;

/// Errors of the speed model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpeedError {
    /// The bundled or supplied coefficient file cannot be parsed.
    #[error(
        "BIRDS model coefficients cannot be read: {0}; check engine/data/birds_speed_model.json"
    )]
    Data(String),
    /// An input is NaN, infinite or outside its physical range.
    #[error("{what} = {value} is invalid: {requirement}")]
    Input {
        /// Which input.
        what: String,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: String,
    },
    /// The requested peak GRF is outside what the model yields on its search range of Û.
    #[error(
        "peak vertical GRF {peak_bw} BW is outside the BIRDS model's range [{min_bw:.4}, {max_bw:.4}] BW (dimensionless speed {u_min}–{u_max}); the model cannot assign a speed"
    )]
    OutOfRange {
        /// Requested peak (BW).
        peak_bw: f64,
        /// Peak at u_min (BW).
        min_bw: f64,
        /// Peak at u_max (BW).
        max_bw: f64,
        /// Lower end of the Û range.
        u_min: f64,
        /// Upper end of the Û range.
        u_max: f64,
    },
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct HipHeightCoefficients {
    slope: f64,
    intercept: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct DutyFactorCoefficients {
    coefficient: f64,
    exponent: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct ContactTimeCoefficients {
    c_slope: f64,
    c_intercept: f64,
    e_slope: f64,
    e_intercept: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct StrideCoefficients {
    a_slope: f64,
    a_intercept: f64,
    b_slope: f64,
    b_intercept: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct SineCoefficient {
    n: u32,
    scale: f64,
    exponent: f64,
    offset: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct VerticalGrf {
    coefficients: Vec<SineCoefficient>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct Range {
    u_min: f64,
    u_max: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct Provenance {
    checked_against_paper: bool,
}

/// The BIRDS regression model (coefficients from the data file).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct BirdsModel {
    /// Citation of the original paper.
    pub citation: String,
    provenance: Provenance,
    /// Gravitational acceleration used by the model (m/s²; 9.81).
    pub gravity_m_per_s2: f64,
    hip_height_from_leg_length: HipHeightCoefficients,
    duty_factor: DutyFactorCoefficients,
    contact_time: ContactTimeCoefficients,
    stride_length: StrideCoefficients,
    vertical_grf: VerticalGrf,
    peak_inversion_range: Range,
    #[serde(skip)]
    derived: Derived,
}

/// What the coefficients give whatever the speed, computed on first use: the peak vertical GRF
/// (BW) at both ends of the inversion range, and each harmonic's sine at every point of the
/// peak search's grid. It depends on the coefficients only, so models with the same
/// coefficients compare equal whether or not it has been computed.
#[derive(Debug, Clone, Default)]
struct Derived {
    peak_range: std::sync::OnceLock<(f64, f64)>,
    /// `sin(n π phase)` at grid point i of [`PEAK_GRID`], harmonic k: index `i * harmonics + k`.
    grid_sines: std::sync::OnceLock<Vec<f64>>,
}

impl PartialEq for Derived {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Intervals of the grid over stance on which [`BirdsModel::peak_vertical_grf`] looks for maxima.
const PEAK_GRID: usize = 400;

/// The coefficient file bundled with the engine.
const BUNDLED: &str = include_str!("../../data/birds_speed_model.json");

/// Size of the limb: either total leg length (femur + tibiotarsus + tarsometatarsus, m), from
/// which the model's regression gives hip height, or the hip height itself (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimbSize {
    /// Total leg length L (m).
    LegLength(f64),
    /// Hip height h (m).
    HipHeight(f64),
}

/// Gait predicted by the BIRDS model at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitEstimate {
    /// Hip height h used (m).
    pub hip_height: f64,
    /// Dimensionless speed Û = v/√(g h).
    pub dimensionless_speed: f64,
    /// Speed v (m/s).
    pub speed: f64,
    /// Froude number v²/(g h) = Û².
    pub froude: f64,
    /// Duty factor β (fraction of the stride the foot is on the ground).
    pub duty_factor: f64,
    /// Contact time (s).
    pub contact_time: f64,
    /// Same-foot stride length (m).
    pub stride_length: f64,
    /// Peak vertical GRF over stance (BW).
    pub peak_vertical_grf: f64,
    /// Fraction of stance (0..1) at which the peak occurs.
    pub peak_phase: f64,
}

fn check(what: &str, value: f64, positive: bool) -> Result<(), SpeedError> {
    if !value.is_finite() || (positive && value <= 0.0) {
        return Err(SpeedError::Input {
            what: what.into(),
            value,
            requirement: if positive {
                "must be finite and > 0".into()
            } else {
                "must be finite".into()
            },
        });
    }
    Ok(())
}

impl BirdsModel {
    /// The model with the coefficients bundled in `engine/data/birds_speed_model.json`.
    pub fn bundled() -> Result<Self, SpeedError> {
        static PARSED: std::sync::OnceLock<Result<BirdsModel, SpeedError>> =
            std::sync::OnceLock::new();
        PARSED.get_or_init(|| Self::from_json(BUNDLED)).clone()
    }

    /// Parses a coefficient file with the layout of the bundled one.
    pub fn from_json(text: &str) -> Result<Self, SpeedError> {
        let m: Self = serde_json::from_str(text).map_err(|e| SpeedError::Data(e.to_string()))?;
        let mut ns: Vec<u32> = m.vertical_grf.coefficients.iter().map(|c| c.n).collect();
        ns.sort_unstable();
        if ns.is_empty() || ns.iter().enumerate().any(|(i, n)| *n as usize != i + 1) {
            return Err(SpeedError::Data(
                "vertical_grf.coefficients must list harmonics n = 1, 2, … once each".into(),
            ));
        }
        let r = &m.peak_inversion_range;
        if !(r.u_min > 0.0 && r.u_max > r.u_min && m.gravity_m_per_s2 > 0.0) {
            return Err(SpeedError::Data(
                "need 0 < u_min < u_max and gravity > 0".into(),
            ));
        }
        // Computed here, so that copies of the model share it.
        m.peak_range()?;
        Ok(m)
    }

    /// The peak vertical GRF (BW) at both ends of the inversion range (computed once).
    fn peak_range(&self) -> Result<(f64, f64), SpeedError> {
        if let Some(f) = self.derived.peak_range.get() {
            return Ok(*f);
        }
        let r = &self.peak_inversion_range;
        let f = (
            self.peak_vertical_grf(r.u_min)?.0,
            self.peak_vertical_grf(r.u_max)?.0,
        );
        Ok(*self.derived.peak_range.get_or_init(|| f))
    }

    /// Whether the data file says its coefficients were checked against the original paper.
    pub fn checked_against_paper(&self) -> bool {
        self.provenance.checked_against_paper
    }

    /// Hip height (m) from total leg length L (m): h = L·(1 − 10^(s·log10 L + c)).
    pub fn hip_height_from_leg_length(&self, leg_length: f64) -> Result<f64, SpeedError> {
        check("leg length (m)", leg_length, true)?;
        let c = &self.hip_height_from_leg_length;
        Ok(leg_length * (1.0 - 10f64.powf(c.slope * leg_length.log10() + c.intercept)))
    }

    fn hip_height(&self, limb: LimbSize) -> Result<f64, SpeedError> {
        match limb {
            LimbSize::LegLength(l) => self.hip_height_from_leg_length(l),
            LimbSize::HipHeight(h) => {
                check("hip height (m)", h, true)?;
                Ok(h)
            }
        }
    }

    /// Duty factor β(Û) (dimensionless).
    pub fn duty_factor(&self, u: f64) -> f64 {
        self.duty_factor.coefficient * u.powf(self.duty_factor.exponent)
    }

    /// Contact time (s) at dimensionless speed Û, body mass (kg) and hip height (m).
    pub fn contact_time(&self, u: f64, body_mass: f64, hip_height: f64) -> f64 {
        let c = &self.contact_time;
        let m = body_mass.log10();
        (c.c_slope * m + c.c_intercept)
            * u.powf(c.e_slope * m + c.e_intercept)
            * (hip_height / self.gravity_m_per_s2).sqrt()
    }

    /// Same-foot stride length (m) at Û, body mass (kg) and hip height (m).
    pub fn stride_length(&self, u: f64, body_mass: f64, hip_height: f64) -> f64 {
        let c = &self.stride_length;
        let m = body_mass.log10();
        ((c.a_slope * m + c.a_intercept) * u + (c.b_slope * m + c.b_intercept)) * hip_height
    }

    /// Vertical GRF (BW) at fraction `phase` (0..1) of stance and dimensionless speed Û.
    pub fn vertical_grf(&self, u: f64, phase: f64) -> f64 {
        self.vertical_grf
            .coefficients
            .iter()
            .map(|c| {
                let a = c.scale * u.powf(c.exponent) + c.offset;
                a * (f64::from(c.n) * std::f64::consts::PI * phase).sin()
            })
            .sum()
    }

    /// Peak vertical GRF over stance (BW) and its phase: every local maximum of a 401-point grid
    /// (the series has 6 harmonics, so at most a dozen extrema over stance) is refined by golden
    /// section to 1e-12 in phase, and the highest wins, so two humps of nearly equal height
    /// (walking) are both refined instead of trusting the grid to pick between them.
    pub fn peak_vertical_grf(&self, u: f64) -> Result<(f64, f64), SpeedError> {
        check("dimensionless speed", u, true)?;
        // The harmonics' amplitudes depend on u only: computed once, not per phase (the same
        // expressions in the same order as `vertical_grf`, so the same bits).
        let amplitudes: Vec<(f64, f64)> = self
            .vertical_grf
            .coefficients
            .iter()
            .map(|c| (f64::from(c.n), c.scale * u.powf(c.exponent) + c.offset))
            .collect();
        let grf = |phase: f64| -> f64 {
            amplitudes
                .iter()
                .map(|(n, a)| a * (n * std::f64::consts::PI * phase).sin())
                .sum()
        };
        const N: usize = PEAK_GRID;
        let h = 1.0 / N as f64;
        // On the grid the sines do not depend on u: taken from a table of the same expressions,
        // summed in the same order as `grf`, so the same bits.
        let k = amplitudes.len();
        let sines = self.derived.grid_sines.get_or_init(|| {
            (0..=N)
                .flat_map(|i| {
                    let phase = i as f64 * h;
                    amplitudes
                        .iter()
                        .map(move |(n, _)| (n * std::f64::consts::PI * phase).sin())
                })
                .collect()
        });
        let f: Vec<f64> = (0..=N)
            .map(|i| {
                amplitudes
                    .iter()
                    .zip(&sines[i * k..(i + 1) * k])
                    .map(|((_, a), s)| a * s)
                    .sum()
            })
            .collect();
        let golden = |mut a: f64, mut b: f64| -> (f64, f64) {
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let mut c = b - g * (b - a);
            let mut d = a + g * (b - a);
            let (mut fc, mut fd) = (grf(c), grf(d));
            while b - a > 1e-12 {
                if fc > fd {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - g * (b - a);
                    fc = grf(c);
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + g * (b - a);
                    fd = grf(d);
                }
            }
            let t = 0.5 * (a + b);
            (grf(t), t)
        };
        let mut best = (f64::NEG_INFINITY, 0.0);
        for i in 0..=N {
            let left = if i == 0 { f64::NEG_INFINITY } else { f[i - 1] };
            let right = if i == N { f64::NEG_INFINITY } else { f[i + 1] };
            if f[i] >= left && f[i] >= right {
                let t = i as f64 * h;
                // The grid point itself competes too (a maximum at an end of stance).
                for cand in [(f[i], t), golden((t - h).max(0.0), (t + h).min(1.0))] {
                    if cand.0 > best.0 {
                        best = cand;
                    }
                }
            }
        }
        Ok(best)
    }

    /// Dimensionless speed Û whose predicted peak vertical GRF equals `peak_bw` (BW), by
    /// bisection on the file's [u_min, u_max] to 1e-12.
    pub fn dimensionless_speed_for_peak(&self, peak_bw: f64) -> Result<f64, SpeedError> {
        check("peak vertical GRF (BW)", peak_bw, true)?;
        let r = &self.peak_inversion_range;
        let (f_lo, f_hi) = self.peak_range()?;
        if peak_bw < f_lo || peak_bw > f_hi {
            return Err(SpeedError::OutOfRange {
                peak_bw,
                min_bw: f_lo,
                max_bw: f_hi,
                u_min: r.u_min,
                u_max: r.u_max,
            });
        }
        let (mut lo, mut hi) = (r.u_min, r.u_max);
        while hi - lo > 1e-12 {
            let mid = 0.5 * (lo + hi);
            if self.peak_vertical_grf(mid)?.0 < peak_bw {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Gait at speed `speed` (m/s) for an animal of `body_mass` (kg) and limb size `limb`.
    pub fn gait_at_speed(
        &self,
        speed: f64,
        body_mass: f64,
        limb: LimbSize,
    ) -> Result<GaitEstimate, SpeedError> {
        check("speed (m/s)", speed, true)?;
        check("body mass (kg)", body_mass, true)?;
        let h = self.hip_height(limb)?;
        let u = speed / (self.gravity_m_per_s2 * h).sqrt();
        self.gait(u, body_mass, h)
    }

    fn gait(&self, u: f64, body_mass: f64, h: f64) -> Result<GaitEstimate, SpeedError> {
        let (peak, phase) = self.peak_vertical_grf(u)?;
        Ok(GaitEstimate {
            hip_height: h,
            dimensionless_speed: u,
            speed: u * (self.gravity_m_per_s2 * h).sqrt(),
            froude: u * u,
            duty_factor: self.duty_factor(u),
            contact_time: self.contact_time(u, body_mass, h),
            stride_length: self.stride_length(u, body_mass, h),
            peak_vertical_grf: peak,
            peak_phase: phase,
        })
    }

    /// The Bishop et al. (2021) speed step: the gait whose predicted peak vertical GRF equals the
    /// maximal load `peak_bw` (BW, i.e. λ* when the load is per body weight), for an animal of
    /// `body_mass` (kg) and limb size `limb`.
    pub fn speed_from_peak_grf(
        &self,
        peak_bw: f64,
        body_mass: f64,
        limb: LimbSize,
    ) -> Result<GaitEstimate, SpeedError> {
        check("body mass (kg)", body_mass, true)?;
        let h = self.hip_height(limb)?;
        let u = self.dimensionless_speed_for_peak(peak_bw)?;
        self.gait(u, body_mass, h)
    }
}

/// Dimensionless speed Û = v/√(g h) (Alexander & Jayes 1983): speed (m/s), hip height (m),
/// gravity (m/s²).
pub fn dimensionless_speed(speed: f64, hip_height: f64, gravity: f64) -> f64 {
    speed / (gravity * hip_height).sqrt()
}

/// Froude number Fr = v²/(g h): speed (m/s), hip height (m), gravity (m/s²).
pub fn froude_number(speed: f64, hip_height: f64, gravity: f64) -> f64 {
    speed * speed / (gravity * hip_height)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> BirdsModel {
        BirdsModel::bundled().unwrap()
    }

    /// The refined local maxima find the global maximum of a 10⁵-point scan (to its resolution),
    /// from walking (two humps) to fast running.
    #[test]
    fn peak_is_the_global_maximum_of_a_dense_scan() {
        let m = model();
        for u in [0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.5, 4.0] {
            let (peak, _) = m.peak_vertical_grf(u).unwrap();
            let dense = (0..=100_000)
                .map(|i| m.vertical_grf(u, i as f64 / 100_000.0))
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                peak >= dense - 1e-12 && peak - dense < 1e-6,
                "{u}: {peak} vs {dense}"
            );
        }
    }

    /// The peak search's precomputed amplitudes give the same bits as `vertical_grf`.
    #[test]
    fn peak_equals_the_curve_at_its_phase_bit_for_bit() {
        let m = model();
        for u in [0.3, 1.0, 2.5] {
            let (peak, phase) = m.peak_vertical_grf(u).unwrap();
            assert_eq!(peak, m.vertical_grf(u, phase), "{u}");
        }
    }

    #[test]
    fn data_file_states_it_is_unverified() {
        assert!(!model().checked_against_paper());
        assert!(model().citation.contains("e0192172"));
        assert!(BirdsModel::from_json("{}").is_err());
    }

    /// Worked example of the transcription, evaluated by oracles/birds_check.py
    /// (docs/algorithms.md §C): 8000 kg, 3.1 m leg, 5 m/s.
    #[test]
    fn t_rex_worked_example() {
        let g = model()
            .gait_at_speed(5.0, 8000.0, LimbSize::LegLength(3.1))
            .unwrap();
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
        assert!(close(g.hip_height, 2.9882, 5e-5), "{}", g.hip_height);
        assert!(close(g.dimensionless_speed, 0.9235, 5e-5));
        assert!(close(g.duty_factor, 0.5434, 5e-5));
        assert!(close(g.contact_time, 0.4269, 5e-5));
        assert!(close(g.stride_length, 4.0830, 5e-5));
        assert!(
            close(g.peak_vertical_grf, 1.4923, 5e-5),
            "{}",
            g.peak_vertical_grf
        );
        // The oracle's phase comes from a 20001-point grid (step 5e-5) printed to 0.01 %.
        assert!(close(g.peak_phase, 0.3055, 1e-4), "{}", g.peak_phase);
        assert!(close(g.froude, g.dimensionless_speed.powi(2), 1e-14));
        assert!(close(
            froude_number(5.0, g.hip_height, 9.81),
            g.froude,
            1e-12
        ));
        assert!(close(
            dimensionless_speed(5.0, g.hip_height, 9.81),
            g.dimensionless_speed,
            1e-12
        ));
    }

    #[test]
    fn peak_table_and_weight_support() {
        // docs/algorithms.md §C / birds_check.py: Û → peak vertical GRF (BW), 4 decimals.
        const TABLE: [(f64, f64); 9] = [
            (0.5, 1.1199),
            (0.75, 1.3417),
            (1.0, 1.5583),
            (1.5, 1.9866),
            (2.0, 2.4120),
            (2.5, 2.8353),
            (3.0, 3.2569),
            (3.5, 3.6769),
            (4.0, 4.0956),
        ];
        let m = model();
        let mut prev = 0.0;
        for (u, f) in TABLE {
            let (peak, _) = m.peak_vertical_grf(u).unwrap();
            assert!((peak - f).abs() < 5e-5 + 1e-6, "U {u}: {peak} vs {f}");
            assert!(peak > prev);
            prev = peak;
        }
        // Weight support 2β·mean(F) (birds_check.py): 1.0125, 0.9986, 1.0114 at Û 0.75, 1, 1.5.
        for (u, w) in [(0.75, 1.0125), (1.0, 0.9986), (1.5, 1.0114)] {
            let steps = 20000;
            let mean: f64 = (0..steps)
                .map(|i| m.vertical_grf(u, (i as f64 + 0.5) / steps as f64))
                .sum::<f64>()
                / steps as f64;
            assert!((2.0 * m.duty_factor(u) * mean - w).abs() < 5e-5);
        }
    }

    #[test]
    fn speed_from_maximal_load() {
        // docs/algorithms.md §C / birds_check.py with h = 0.49832 m (64.04 N·m / (13.1 kg · 9.81)).
        const CASES: [(f64, f64, f64); 4] = [
            (2.0, 1.5157, 3.351),
            (2.5, 2.1037, 4.651),
            (3.0, 2.6951, 5.959),
            (3.4, 3.1702, 7.009),
        ];
        let m = model();
        for (f, u, v) in CASES {
            let g = m
                .speed_from_peak_grf(f, 13.1, LimbSize::HipHeight(0.49832))
                .unwrap();
            assert!(
                (g.dimensionless_speed - u).abs() < 5e-5 + 1e-6,
                "{f}: {}",
                g.dimensionless_speed
            );
            assert!((g.speed - v).abs() < 5e-4 + 1e-6, "{f}: {}", g.speed);
            assert!((g.peak_vertical_grf - f).abs() < 1e-9);
            assert!((g.froude - u * u).abs() < 1e-3);
        }
        // Leg length giving h = 0.49832 m (birds_check.py): 0.5576260677336214 m.
        let h = m.hip_height_from_leg_length(0.5576260677336214).unwrap();
        assert!((h - 0.49832).abs() < 1e-9, "{h}");
        assert!(matches!(
            m.speed_from_peak_grf(0.9, 13.1, LimbSize::HipHeight(0.5)),
            Err(SpeedError::OutOfRange { .. })
        ));
        assert!(
            m.speed_from_peak_grf(f64::NAN, 13.1, LimbSize::HipHeight(0.5))
                .is_err()
        );
        assert!(
            m.speed_from_peak_grf(2.0, -1.0, LimbSize::HipHeight(0.5))
                .is_err()
        );
    }
}
