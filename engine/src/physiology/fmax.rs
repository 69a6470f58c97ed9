//! Maximal isometric muscle force (Fmax): the four strength variants of Bishop, Cuff & Hutchinson
//! (2021) "How to build a dinosaur", *Coelophysis* case study (section "Simulation", list of
//! variants 1–4; Table 3), and the architecture relations of its eqs. 2–4 (section "Reconstructing
//! Muscle Physiology").
//!
//! * eq. 2: Fmax = m·σ·cos α₀ / (ρ·ℓo), σ = 300 kPa, ρ = 1060 kg/m³.
//! * eq. 3: m* = m·cos α₀ / m_body;  eq. 4: ℓ* = ℓo / L_MTU.
//! * Variant 1: every MTU 2 BW.
//! * Variant 2: by functional group (Table 3 codes 1–7); "the Fmax of flexor MTUs were set at half
//!   that of the corresponding extensor MTUs". Table 3 gives hip extensors 3 BW, knee extensors
//!   2 BW, ankle extensors 3 BW, hip abductors/rotators 1 BW; flexors 1.5, 1, 1.5 BW.
//! * Variant 3 (Sellers et al. 2017 style): muscle mass = a fraction of body mass (the paper put
//!   11.25% of body mass in each hindlimb), ℓo = the MTU length change across the whole ROM
//!   (fibres working ±50% about ℓo), Fmax by eq. 2 ignoring pennation. Table 3's variant-3 Fmax
//!   reproduces with α₀ = 0.
//! * Variant 4 (data driven): an "average" (m*, ℓ*) of extant homologues (mean of the arithmetic
//!   mean and the largest-inscribed-circle centre of their alpha shape), back-calculated with the
//!   body mass and the rest-pose MTU length: m·cos α₀ = m*·m_body, ℓo = ℓ*·L_MTU, Fmax = σ·m*·m_body
//!   /(ρ·ℓo). Table 3's variant-4 Fmax reproduces this way (its mass column is already m·cos α₀).
//!
//! Every estimate carries a provenance string with the formula and its inputs. Units: SI (kg, m,
//! N, Pa, rad); BW = body weight = m_body·g in N.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::alpha_shape::{AlphaChoice, AlphaShapeError, alpha_shape};

/// Maximal fibre stress σ used by the paper, Pa (300 000 N/m²).
pub const MUSCLE_STRESS_PA: f64 = 300_000.0;
/// Muscle tissue density ρ used by the paper, kg/m³.
pub const MUSCLE_DENSITY_KG_M3: f64 = 1060.0;
/// Gravitational acceleration the project uses for body weight, m/s² (same as `optimize::speed`).
pub const GRAVITY_M_S2: f64 = 9.81;
/// Variant 1: constant Fmax for every MTU, in body weights.
pub const VARIANT1_FMAX_BW: f64 = 2.0;
/// Variant 3: muscle mass per hindlimb as a fraction of body mass (half of Sellers et al. 2017's
/// 22.5% for *Tyrannosaurus*; paper, variant 3).
pub const VARIANT3_LIMB_MUSCLE_FRACTION: f64 = 0.1125;
/// Variant 3: fibres work over ±50% of ℓo across the ROM, so ℓo = ΔL_MTU / (2·0.5).
pub const VARIANT3_FIBRE_STRAIN: f64 = 0.5;

/// Errors of the Fmax estimators.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FmaxError {
    /// An input is NaN, infinite or outside its physical range.
    #[error("{muscle}: {what} = {value} is invalid: {requirement}")]
    Input {
        /// The muscle (MTU) the input belongs to, or "-" when none.
        muscle: String,
        /// Which input.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A functional-group code outside 1–7.
    #[error(
        "functional group code {0} is unknown: Table 3 uses 1 hip flexors, 2 hip extensors, 3 knee extensors, 4 hip abductors or rotators, 5 knee flexors, 6 ankle extensors, 7 ankle flexors"
    )]
    UnknownGroup(i64),
    /// Too few extant data points for the data-driven average.
    #[error(
        "homologue '{homologue}': {n} extant data point(s); the data-driven average needs at least 3 non-collinear (m*, ℓ*) points"
    )]
    NotEnoughData {
        /// Homologue (group) name.
        homologue: String,
        /// Number of points supplied.
        n: usize,
    },
    /// The alpha shape or inscribed circle failed.
    #[error("homologue '{homologue}': {source}")]
    AlphaShape {
        /// Homologue (group) name.
        homologue: String,
        /// The underlying error.
        source: AlphaShapeError,
    },
}

fn check(
    muscle: &str,
    what: &'static str,
    value: f64,
    positive: bool,
    requirement: &'static str,
) -> Result<f64, FmaxError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(value)
    } else {
        Err(FmaxError::Input {
            muscle: muscle.to_string(),
            what,
            value,
            requirement,
        })
    }
}

/// Muscle tissue constants of eq. 2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleTissue {
    /// Maximal fibre stress σ, Pa.
    pub stress_pa: f64,
    /// Tissue density ρ, kg/m³.
    pub density_kg_m3: f64,
}

impl Default for MuscleTissue {
    /// σ = 300 kPa, ρ = 1060 kg/m³ (the paper's values).
    fn default() -> Self {
        MuscleTissue {
            stress_pa: MUSCLE_STRESS_PA,
            density_kg_m3: MUSCLE_DENSITY_KG_M3,
        }
    }
}

/// Body weight of the animal: mass (kg) times gravity (m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyWeight {
    /// Body mass, kg.
    pub mass_kg: f64,
    /// Gravitational acceleration, m/s².
    pub gravity_m_s2: f64,
}

impl BodyWeight {
    /// Body weight of `mass_kg` under [`GRAVITY_M_S2`]; errors unless the mass is positive and finite.
    pub fn new(mass_kg: f64) -> Result<BodyWeight, FmaxError> {
        check("-", "body mass (kg)", mass_kg, true, "must be positive")?;
        Ok(BodyWeight {
            mass_kg,
            gravity_m_s2: GRAVITY_M_S2,
        })
    }

    /// Body weight in newtons.
    pub fn newtons(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2
    }
}

/// The four strength variants of the paper (Table 3) by method; a study's named variants
/// with their Fmax values are [`crate::optimize::study::StrengthVariant`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PaperStrengthVariant {
    /// 1: constant 2 BW.
    Constant,
    /// 2: by functional group, flexors at half the extensors.
    FunctionalGroup,
    /// 3: Sellers-style mass fractions and ℓo from MTU excursion.
    Sellers,
    /// 4: data-driven from extant (m*, ℓ*).
    DataDriven,
}

impl PaperStrengthVariant {
    /// The paper's variant number (1–4).
    pub fn number(self) -> u8 {
        match self {
            PaperStrengthVariant::Constant => 1,
            PaperStrengthVariant::FunctionalGroup => 2,
            PaperStrengthVariant::Sellers => 3,
            PaperStrengthVariant::DataDriven => 4,
        }
    }
}

/// An Fmax estimate for one MTU with what it was computed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FmaxEstimate {
    /// MTU name.
    pub muscle: String,
    /// Which variant produced it.
    pub variant: PaperStrengthVariant,
    /// Maximal isometric force, N.
    pub fmax_n: f64,
    /// The same in body weights.
    pub fmax_bw: f64,
    /// Muscle mass used, kg (variant 4: mass × cos α₀, as in Table 3); `None` for variants 1–2.
    pub muscle_mass_kg: Option<f64>,
    /// Optimal fibre length used, m; `None` for variants 1–2.
    pub optimal_fibre_length_m: Option<f64>,
    /// Formula and inputs.
    pub provenance: String,
}

/// Eq. 2: Fmax (N) = m·σ·cos α₀ / (ρ·ℓo) for muscle mass `mass_kg` (kg), optimal fibre length
/// `lo_m` (m) and pennation `pennation_rad` (rad, 0 ≤ α₀ < π/2).
pub fn fmax_from_architecture(
    muscle: &str,
    mass_kg: f64,
    lo_m: f64,
    pennation_rad: f64,
    tissue: &MuscleTissue,
) -> Result<f64, FmaxError> {
    check(
        muscle,
        "muscle mass (kg)",
        mass_kg,
        true,
        "must be positive",
    )?;
    check(
        muscle,
        "optimal fibre length (m)",
        lo_m,
        true,
        "must be positive",
    )?;
    check(
        muscle,
        "pennation angle (rad)",
        pennation_rad,
        false,
        "must be finite and ≥ 0",
    )?;
    if pennation_rad >= std::f64::consts::FRAC_PI_2 {
        return Err(FmaxError::Input {
            muscle: muscle.to_string(),
            what: "pennation angle (rad)",
            value: pennation_rad,
            requirement: "must be below π/2",
        });
    }
    check(
        muscle,
        "muscle stress σ (Pa)",
        tissue.stress_pa,
        true,
        "must be positive",
    )?;
    check(
        muscle,
        "muscle density ρ (kg/m³)",
        tissue.density_kg_m3,
        true,
        "must be positive",
    )?;
    Ok(mass_kg * tissue.stress_pa * pennation_rad.cos() / (tissue.density_kg_m3 * lo_m))
}

/// Eq. 3: normalised muscle mass m* = m·cos α₀ / m_body (dimensionless).
pub fn normalised_mass(mass_kg: f64, pennation_rad: f64, body_mass_kg: f64) -> f64 {
    mass_kg * pennation_rad.cos() / body_mass_kg
}

/// Eq. 4: normalised fibre length ℓ* = ℓo / L_MTU (dimensionless).
pub fn normalised_fibre_length(lo_m: f64, mtu_length_m: f64) -> f64 {
    lo_m / mtu_length_m
}

/// Variant 1: Fmax = `multiple_bw` × BW (the paper uses 2 BW, [`VARIANT1_FMAX_BW`]).
pub fn variant1_constant(
    muscle: &str,
    body_weight: &BodyWeight,
    multiple_bw: f64,
) -> Result<FmaxEstimate, FmaxError> {
    check(muscle, "Fmax (BW)", multiple_bw, true, "must be positive")?;
    let bw = body_weight.newtons();
    Ok(FmaxEstimate {
        muscle: muscle.to_string(),
        variant: PaperStrengthVariant::Constant,
        fmax_n: multiple_bw * bw,
        fmax_bw: multiple_bw,
        muscle_mass_kg: None,
        optimal_fibre_length_m: None,
        provenance: format!(
            "variant 1 (Bishop et al. 2021): Fmax = {multiple_bw} BW = {multiple_bw} × {m} kg × {g} m/s² = {f:.6} N",
            m = body_weight.mass_kg,
            g = body_weight.gravity_m_s2,
            f = multiple_bw * bw
        ),
    })
}

/// The functional groups of Table 3 (code in brackets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FunctionalGroup {
    /// 1: hip flexors.
    HipFlexor,
    /// 2: hip extensors.
    HipExtensor,
    /// 3: knee extensors.
    KneeExtensor,
    /// 4: hip abductors or rotators.
    HipAbductorRotator,
    /// 5: knee flexors.
    KneeFlexor,
    /// 6: ankle extensors.
    AnkleExtensor,
    /// 7: ankle flexors.
    AnkleFlexor,
}

impl FunctionalGroup {
    /// All groups in code order.
    pub const ALL: [FunctionalGroup; 7] = [
        FunctionalGroup::HipFlexor,
        FunctionalGroup::HipExtensor,
        FunctionalGroup::KneeExtensor,
        FunctionalGroup::HipAbductorRotator,
        FunctionalGroup::KneeFlexor,
        FunctionalGroup::AnkleExtensor,
        FunctionalGroup::AnkleFlexor,
    ];

    /// Group from its Table 3 code 1–7.
    pub fn from_code(code: i64) -> Result<FunctionalGroup, FmaxError> {
        usize::try_from(code)
            .ok()
            .and_then(|c| c.checked_sub(1))
            .and_then(|i| Self::ALL.get(i).copied())
            .ok_or(FmaxError::UnknownGroup(code))
    }

    /// Table 3 code 1–7.
    pub fn code(self) -> u8 {
        match self {
            FunctionalGroup::HipFlexor => 1,
            FunctionalGroup::HipExtensor => 2,
            FunctionalGroup::KneeExtensor => 3,
            FunctionalGroup::HipAbductorRotator => 4,
            FunctionalGroup::KneeFlexor => 5,
            FunctionalGroup::AnkleExtensor => 6,
            FunctionalGroup::AnkleFlexor => 7,
        }
    }

    /// Table 3's name of the group.
    pub fn name(self) -> &'static str {
        match self {
            FunctionalGroup::HipFlexor => "hip flexors",
            FunctionalGroup::HipExtensor => "hip extensors",
            FunctionalGroup::KneeExtensor => "knee extensors",
            FunctionalGroup::HipAbductorRotator => "hip abductors or rotators",
            FunctionalGroup::KneeFlexor => "knee flexors",
            FunctionalGroup::AnkleExtensor => "ankle extensors",
            FunctionalGroup::AnkleFlexor => "ankle flexors",
        }
    }
}

/// Variant 2 rule: extensor Fmax per joint (BW), the abductor/rotator Fmax (BW) and the flexor to
/// extensor ratio (0.5 in the paper).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Variant2Rule {
    /// Hip extensors, BW.
    pub hip_extensor_bw: f64,
    /// Knee extensors, BW.
    pub knee_extensor_bw: f64,
    /// Ankle extensors, BW.
    pub ankle_extensor_bw: f64,
    /// Hip abductors or rotators, BW (not tied to the flexor rule).
    pub hip_abductor_rotator_bw: f64,
    /// Flexor Fmax as a fraction of the same joint's extensor Fmax.
    pub flexor_to_extensor: f64,
}

impl Default for Variant2Rule {
    /// The values of Table 3: hip 3, knee 2, ankle 3 BW extensors; abductors/rotators 1 BW;
    /// flexors half the extensors.
    fn default() -> Self {
        Variant2Rule {
            hip_extensor_bw: 3.0,
            knee_extensor_bw: 2.0,
            ankle_extensor_bw: 3.0,
            hip_abductor_rotator_bw: 1.0,
            flexor_to_extensor: 0.5,
        }
    }
}

impl Variant2Rule {
    /// Fmax in BW for `group`.
    pub fn fmax_bw(&self, group: FunctionalGroup) -> f64 {
        match group {
            FunctionalGroup::HipExtensor => self.hip_extensor_bw,
            FunctionalGroup::KneeExtensor => self.knee_extensor_bw,
            FunctionalGroup::AnkleExtensor => self.ankle_extensor_bw,
            FunctionalGroup::HipAbductorRotator => self.hip_abductor_rotator_bw,
            FunctionalGroup::HipFlexor => self.flexor_to_extensor * self.hip_extensor_bw,
            FunctionalGroup::KneeFlexor => self.flexor_to_extensor * self.knee_extensor_bw,
            FunctionalGroup::AnkleFlexor => self.flexor_to_extensor * self.ankle_extensor_bw,
        }
    }

    /// Variant 2 estimate for `muscle` in `group`.
    pub fn estimate(
        &self,
        muscle: &str,
        group: FunctionalGroup,
        body_weight: &BodyWeight,
    ) -> Result<FmaxEstimate, FmaxError> {
        let bw_mult = check(
            muscle,
            "variant-2 Fmax (BW)",
            self.fmax_bw(group),
            true,
            "the rule's values must be positive",
        )?;
        let rule = match group {
            FunctionalGroup::HipFlexor => format!(
                "{} × hip extensor {} BW",
                self.flexor_to_extensor, self.hip_extensor_bw
            ),
            FunctionalGroup::KneeFlexor => format!(
                "{} × knee extensor {} BW",
                self.flexor_to_extensor, self.knee_extensor_bw
            ),
            FunctionalGroup::AnkleFlexor => format!(
                "{} × ankle extensor {} BW",
                self.flexor_to_extensor, self.ankle_extensor_bw
            ),
            _ => format!("{bw_mult} BW"),
        };
        let n = bw_mult * body_weight.newtons();
        Ok(FmaxEstimate {
            muscle: muscle.to_string(),
            variant: PaperStrengthVariant::FunctionalGroup,
            fmax_n: n,
            fmax_bw: bw_mult,
            muscle_mass_kg: None,
            optimal_fibre_length_m: None,
            provenance: format!(
                "variant 2 (Bishop et al. 2021, Table 3): group {} ({}) Fmax = {rule} = {bw_mult} BW = {n:.6} N (BW = {} kg × {} m/s²)",
                group.code(),
                group.name(),
                body_weight.mass_kg,
                body_weight.gravity_m_s2
            ),
        })
    }
}

/// MTU excursion ΔL = max − min of MTU lengths sampled across the ROM (m). Errors when fewer than
/// two samples are given or a length is not positive and finite.
pub fn mtu_excursion(muscle: &str, lengths_m: &[f64]) -> Result<f64, FmaxError> {
    if lengths_m.len() < 2 {
        return Err(FmaxError::Input {
            muscle: muscle.to_string(),
            what: "number of MTU length samples",
            value: lengths_m.len() as f64,
            requirement: "needs at least 2 samples across the ROM",
        });
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &l in lengths_m {
        check(muscle, "MTU length (m)", l, true, "must be positive")?;
        lo = lo.min(l);
        hi = hi.max(l);
    }
    Ok(hi - lo)
}

/// Optimal fibre length from the MTU excursion when fibres span (1 ± `strain`)·ℓo over the ROM
/// with a rigid tendon: ℓo = ΔL / (2·strain). With the paper's ±50% ([`VARIANT3_FIBRE_STRAIN`]),
/// ℓo = ΔL.
pub fn lo_from_excursion(excursion_m: f64, strain: f64) -> f64 {
    excursion_m / (2.0 * strain)
}

/// Variant 3 (Sellers-style): muscle mass = `mass_fraction` × body mass, ℓo = ΔL/(2·strain) from
/// the MTU excursion `excursion_m` (m), Fmax by eq. 2 with α₀ = 0 (the paper ignores pennation here).
pub fn variant3_sellers(
    muscle: &str,
    mass_fraction: f64,
    excursion_m: f64,
    strain: f64,
    body_weight: &BodyWeight,
    tissue: &MuscleTissue,
) -> Result<FmaxEstimate, FmaxError> {
    check(
        muscle,
        "muscle mass fraction of body mass",
        mass_fraction,
        true,
        "must be positive",
    )?;
    if mass_fraction >= 1.0 {
        return Err(FmaxError::Input {
            muscle: muscle.to_string(),
            what: "muscle mass fraction of body mass",
            value: mass_fraction,
            requirement: "must be below 1",
        });
    }
    check(
        muscle,
        "MTU excursion over the ROM (m)",
        excursion_m,
        true,
        "must be positive (the MTU must change length over the ROM)",
    )?;
    check(
        muscle,
        "fibre strain about ℓo",
        strain,
        true,
        "must be positive",
    )?;
    let mass = mass_fraction * body_weight.mass_kg;
    let lo = lo_from_excursion(excursion_m, strain);
    let f = fmax_from_architecture(muscle, mass, lo, 0.0, tissue)?;
    Ok(FmaxEstimate {
        muscle: muscle.to_string(),
        variant: PaperStrengthVariant::Sellers,
        fmax_n: f,
        fmax_bw: f / body_weight.newtons(),
        muscle_mass_kg: Some(mass),
        optimal_fibre_length_m: Some(lo),
        provenance: format!(
            "variant 3 (Bishop et al. 2021 after Sellers et al. 2017): m = {mass_fraction} × {mb} kg = {mass:.6} kg; ℓo = ΔL_MTU/(2×{strain}) = {excursion_m:.6}/{d} = {lo:.6} m; Fmax = m·σ/(ρ·ℓo) (eq. 2, α₀ = 0, σ = {s} Pa, ρ = {r} kg/m³) = {f:.6} N",
            mb = body_weight.mass_kg,
            d = 2.0 * strain,
            s = tissue.stress_pa,
            r = tissue.density_kg_m3
        ),
    })
}

/// A point of normalised architecture: m* (eq. 3) and ℓ* (eq. 4), both dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NormalisedArchitecture {
    /// m* = m·cos α₀ / m_body.
    pub m_star: f64,
    /// ℓ* = ℓo / L_MTU.
    pub l_star: f64,
}

/// The data-driven "average" of one homologue group and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DataDrivenAverage {
    /// Homologue (group) name.
    pub homologue: String,
    /// Number of extant points used.
    pub n: usize,
    /// Arithmetic mean of the points.
    pub mean: NormalisedArchitecture,
    /// Centre of the largest circle inscribed in the alpha shape.
    pub inscribed_centre: NormalisedArchitecture,
    /// Radius of that circle (in (m*, ℓ*) units).
    pub inscribed_radius: f64,
    /// α radius of the alpha shape.
    pub alpha: f64,
    /// ½(mean + inscribed centre): the "default guess" of the paper.
    pub average: NormalisedArchitecture,
}

/// Bishop et al. (2021) average of extant (m*, ℓ*) points of one homologue: the mean of (1) the
/// arithmetic mean and (2) the centre of the largest circle inscribed in an alpha shape of the
/// data (α chosen by `alpha`, inscribed circle to within `precision` in (m*, ℓ*) units). The
/// points are used untransformed, as plotted in the paper's Fig. 7 (uncertain: whether the
/// authors' MATLAB code log-transforms or rescales them, and which α it uses; docs/algorithms.md §G).
pub fn data_driven_average(
    homologue: &str,
    points: &[NormalisedArchitecture],
    alpha: AlphaChoice,
    precision: f64,
) -> Result<DataDrivenAverage, FmaxError> {
    if points.len() < 3 {
        return Err(FmaxError::NotEnoughData {
            homologue: homologue.to_string(),
            n: points.len(),
        });
    }
    for p in points {
        check(homologue, "m*", p.m_star, true, "must be positive")?;
        check(homologue, "ℓ*", p.l_star, true, "must be positive")?;
    }
    let pts: Vec<DVec2> = points
        .iter()
        .map(|p| DVec2::new(p.m_star, p.l_star))
        .collect();
    let mean = pts.iter().copied().sum::<DVec2>() / pts.len() as f64;
    let wrap = |source| FmaxError::AlphaShape {
        homologue: homologue.to_string(),
        source,
    };
    let shape = alpha_shape(&pts, alpha).map_err(wrap)?;
    let lic = shape.largest_inscribed_circle(precision).map_err(wrap)?;
    let avg = (mean + lic.centre) / 2.0;
    let na = |v: DVec2| NormalisedArchitecture {
        m_star: v.x,
        l_star: v.y,
    };
    Ok(DataDrivenAverage {
        homologue: homologue.to_string(),
        n: pts.len(),
        mean: na(mean),
        inscribed_centre: na(lic.centre),
        inscribed_radius: lic.radius,
        alpha: shape.alpha,
        average: na(avg),
    })
}

/// Variant 4: back-calculate mass and fibre length of an extinct MTU from a normalised
/// architecture: m·cos α₀ = m*·m_body, ℓo = ℓ*·L_MTU(rest pose), Fmax = σ·m·cos α₀/(ρ·ℓo).
/// `mtu_length_rest_m` is the MTU length in the rest pose (m); `basis` describes where the
/// (m*, ℓ*) came from (e.g. the [`DataDrivenAverage`] summary) and goes into the provenance.
pub fn variant4_data_driven(
    muscle: &str,
    architecture: &NormalisedArchitecture,
    basis: &str,
    mtu_length_rest_m: f64,
    body_weight: &BodyWeight,
    tissue: &MuscleTissue,
) -> Result<FmaxEstimate, FmaxError> {
    check(muscle, "m*", architecture.m_star, true, "must be positive")?;
    check(muscle, "ℓ*", architecture.l_star, true, "must be positive")?;
    check(
        muscle,
        "rest-pose MTU length (m)",
        mtu_length_rest_m,
        true,
        "must be positive",
    )?;
    let mass_cos = architecture.m_star * body_weight.mass_kg;
    let lo = architecture.l_star * mtu_length_rest_m;
    let f = fmax_from_architecture(muscle, mass_cos, lo, 0.0, tissue)?;
    Ok(FmaxEstimate {
        muscle: muscle.to_string(),
        variant: PaperStrengthVariant::DataDriven,
        fmax_n: f,
        fmax_bw: f / body_weight.newtons(),
        muscle_mass_kg: Some(mass_cos),
        optimal_fibre_length_m: Some(lo),
        provenance: format!(
            "variant 4 (Bishop et al. 2021 data-driven, eqs. 2-4): m*·m_body = {ms:.6} × {mb} kg = {mass_cos:.6} kg (= m·cos α₀); ℓo = ℓ*·L_MTU,rest = {ls:.6} × {mtu_length_rest_m:.6} m = {lo:.6} m; Fmax = σ·m·cos α₀/(ρ·ℓo) (σ = {s} Pa, ρ = {r} kg/m³) = {f:.6} N; (m*, ℓ*) from {basis}",
            ms = architecture.m_star,
            mb = body_weight.mass_kg,
            ls = architecture.l_star,
            s = tissue.stress_pa,
            r = tissue.density_kg_m3
        ),
    })
}

#[cfg(test)]
#[path = "fmax_tests.rs"]
mod tests;
