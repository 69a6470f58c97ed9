//! The results of a maximal-load study as `results.json` holds them (layout version
//! [`RESULTS_SCHEMA_VERSION`]): the model summary, one [`Combination`] per posture × strength
//! variant, the forward-dynamics replay checks and the strength estimates.

use std::collections::BTreeMap;

use serde::Serialize;

use super::strength::VariantEstimates;
use crate::paths::excursion::MuscleExcursion;

/// Version of the `results.json` layout written from [`StudyResults`].
pub const RESULTS_SCHEMA_VERSION: u32 = 1;

/// The model summary of `results.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    /// Model name.
    pub name: String,
    /// Total mass (kg).
    pub mass_kg: f64,
    /// Neutral hip height (m): `max_load_study`'s `hip_height`; the speed of a combination uses
    /// its posture's hip height (`Combination::hip_height_m`) when the hip joint is known.
    pub hip_height_m: f64,
    /// Number of muscles.
    pub muscle_count: usize,
}

/// Mean activation of the extensors of the hip, knee and ankle at λ*.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExtensorActivation {
    /// Hip extensors (None when the joint is not in the study).
    pub hip: Option<f64>,
    /// Knee extensors.
    pub knee: Option<f64>,
    /// Ankle extensors.
    pub ankle: Option<f64>,
}

/// One posture × variant result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Combination {
    /// Posture name.
    pub posture: String,
    /// Variant name.
    pub variant: String,
    /// λ*: maximal vertical GRF (BW); None when the pose cannot be solved at all.
    pub max_vertical_grf_bw: Option<f64>,
    /// Speed (m/s) from the BIRDS model at peak GRF = λ*.
    pub speed_m_s: Option<f64>,
    /// Dimensionless speed v/√(g h).
    pub dimensionless_speed: Option<f64>,
    /// Joint owning the weak-link coordinate (largest dual share).
    pub weak_link: Option<String>,
    /// Weak-link coordinate.
    pub weak_link_coordinate: Option<String>,
    /// The paper's weak link: the joint ("hip", "knee" or "ankle") whose extensors have the
    /// highest mean activation at λ* (`mean_extensor_activation`); `weak_link` is the LP's
    /// (largest dual share). The two can differ.
    pub weak_link_by_activation: Option<String>,
    /// Mean extensor activations at λ*.
    pub mean_extensor_activation: ExtensorActivation,
    /// |τ_MTP| / bound at λ* (0–1), None without an MTP reserve.
    pub mtp_reserve_share: Option<f64>,
    /// max |equilibrium residual| of the QP at λ* (N·m or N).
    pub equilibrium_residual_nm: Option<f64>,
    /// Activation of every muscle at λ*.
    pub activations: BTreeMap<String, f64>,
    /// λ* < 1: the limb cannot hold the animal on one leg in this pose.
    pub below_one_bw: bool,
    /// Horizontal GRF-point − COM offset after the posture solver (m).
    pub grf_com_offset_m: f64,
    /// Balancing coordinate's value (deg when rotational), if solved.
    pub balance_value: Option<f64>,
    /// Midline coordinate's value (deg when rotational), if solved.
    pub midline_value: Option<f64>,
    /// Lateral GRF-point offset from the body midline after the posture solver (m, along the
    /// root body's +z), if solved.
    pub midline_offset_m: Option<f64>,
    /// Hip height the speed uses (m): the hip joint centre above the GRF point in this posture
    /// ("knowing the hip height for each simulated posture", Bishop et al. 2021), or the
    /// neutral `hip_height` when the study names no hip coordinate.
    pub hip_height_m: f64,
    /// How the extensor means were formed: "anatomical groups" or "sign of the required moment",
    /// per joint (`hip`, `knee`, `ankle`).
    pub extensor_definition: BTreeMap<String, String>,
    /// Why the combination could not be solved.
    pub error: Option<String>,
    /// The solved posture: every coordinate's value (rad or m).
    pub coordinates: BTreeMap<String, f64>,
    /// Forward-dynamics check of the static-optimisation solution at 80% of λ* (filled by a
    /// physics plugin, e.g. the CLI's rapier replay); None when not run.
    pub replay: Option<ReplayCheck>,
    /// Speed model problem (λ* outside the model's range), if any.
    pub speed_note: Option<String>,
    /// Whether the BIRDS coefficients behind `speed_m_s` are checked against the original paper
    /// (Bishop et al. 2018): false while they come from a secondary transcription
    /// (`engine/data/birds_speed_model.json`); read speeds as provisional until it is true.
    pub speed_verified: bool,
    /// The paper's recursive search (bisection on static-optimisation feasibility to
    /// [`BISECTION_TOLERANCE`](crate::optimize::BISECTION_TOLERANCE) BW) as a cross-check of λ*: the feasible end of its bracket.
    pub bisection_grf_bw: Option<f64>,
}

/// A forward-dynamics replay of one combination's static-optimisation solution: a correct
/// inverse solution is an equilibrium, so its initial accelerations vanish.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayCheck {
    /// Load factor replayed (BW): 0.8 λ*.
    pub load_factor: f64,
    /// max |q̈| over the free coordinates at the first step from rest (rad/s² or m/s²).
    pub initial_max_generalized_acceleration: f64,
    /// The coordinate where it occurs.
    pub max_acceleration_coordinate: String,
    /// max |Δq| over rotational coordinates after 50 ms with the actuation held (deg).
    pub drift_deg_after_50ms: f64,
}

/// The whole study (serialised as `results.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyResults {
    /// [`RESULTS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Model summary.
    pub model: ModelSummary,
    /// Postures × variants, posture-major.
    pub combinations: Vec<Combination>,
    /// MTU excursions over the ROM (when the spec asks for them), beside the published values.
    pub excursions: Option<Vec<MuscleExcursion>>,
    /// Fmax estimates (formula and inputs per muscle) of the variants computed on this model.
    pub strength_estimates: Vec<VariantEstimates>,
}
