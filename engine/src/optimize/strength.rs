//! Strength variants of a maximal-load study: where each muscle's Fmax comes from (the model,
//! body-weight multiples, newtons, or Bishop et al. 2021's variant-3 estimator run on this model's
//! own MTU excursions).

use std::collections::BTreeMap;

use serde::Serialize;

use super::study::{StudyError, StudySpec};
use crate::model::Model;
use crate::paths::excursion::{MuscleExcursion, mtu_excursions};
use crate::physiology::fmax::{
    BodyWeight, FmaxEstimate, MuscleTissue, VARIANT3_FIBRE_STRAIN, variant3_sellers,
};

/// Where each muscle's Fmax comes from in one strength variant.
#[derive(Debug, Clone, PartialEq)]
pub enum FmaxSource {
    /// The model's own Fmax values.
    Model,
    /// Every muscle at the same multiple of body weight.
    AllBodyWeights(f64),
    /// Per muscle, in body weights (every muscle must be listed).
    BodyWeights(BTreeMap<String, f64>),
    /// Per muscle, in newtons (every muscle must be listed).
    Newtons(BTreeMap<String, f64>),
    /// Bishop et al. 2021 variant 3 (after Sellers et al. 2017) on this model: muscle mass per
    /// muscle (kg, every muscle listed), ℓo = ΔL_MTU/(2·0.5) from the model's own MTU excursions
    /// (the study's `mtu_excursions` spec), Fmax = m·σ/(ρ·ℓo) (eq. 2, α₀ = 0, σ = 300 kPa,
    /// ρ = 1060 kg/m³). Resolved to [`FmaxSource::Newtons`] by [`resolve_strength`].
    SellersOnModel(BTreeMap<String, f64>),
}

/// A named strength variant.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthVariant {
    /// Name (e.g. `1` or `model`).
    pub name: String,
    /// Fmax of each muscle.
    pub fmax: FmaxSource,
    /// Muscle `group` → factor on the Fmax of that group's muscles (e.g. a sensitivity parameter
    /// on the hip abductors); empty = none.
    pub group_scale: BTreeMap<String, f64>,
}

/// `fmax` (N, model muscle order) with `variant`'s group factors applied.
fn scaled(model: &Model, variant: &StrengthVariant, mut fmax: Vec<f64>) -> Vec<f64> {
    for (f, m) in fmax.iter_mut().zip(&model.muscles) {
        if let Some(k) = m.group.as_ref().and_then(|g| variant.group_scale.get(g)) {
            *f *= k;
        }
    }
    fmax
}

/// The Fmax estimates behind one variant resolved from this model (`results.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantEstimates {
    /// Variant name.
    pub variant: String,
    /// One estimate per muscle, with its formula and inputs (`provenance`).
    pub estimates: Vec<FmaxEstimate>,
}

/// Fmax of every muscle (N) under `variant`, for a body weight `body_weight` (N), with the
/// variant's group factors applied. A
/// [`FmaxSource::SellersOnModel`] variant must be resolved first ([`resolve_strength`]).
pub fn fmax_of(
    model: &Model,
    variant: &StrengthVariant,
    body_weight: f64,
) -> Result<Vec<f64>, StudyError> {
    let lookup = |table: &BTreeMap<String, f64>, scale: f64| {
        model
            .muscles
            .iter()
            .map(|m| {
                table.get(&m.name).map(|v| v * scale).ok_or_else(|| {
                    StudyError::Spec(format!(
                        "strength variant '{}' gives no Fmax for muscle '{}'",
                        variant.name, m.name
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()
    };
    let fmax = match &variant.fmax {
        FmaxSource::Model => model.muscles.iter().map(|m| m.fmax).collect(),
        FmaxSource::AllBodyWeights(k) => vec![k * body_weight; model.muscles.len()],
        FmaxSource::BodyWeights(t) => lookup(t, body_weight)?,
        FmaxSource::Newtons(t) => lookup(t, 1.0)?,
        FmaxSource::SellersOnModel(_) => {
            return Err(StudyError::Spec(format!(
                "strength variant '{}' (variant 3 on this model) is not resolved: call \
                 optimize::strength::resolve_strength first",
                variant.name
            )));
        }
    };
    Ok(scaled(model, variant, fmax))
}

/// `spec` with every [`FmaxSource::SellersOnModel`] variant turned into newtons from `model`'s
/// own MTU excursions (`spec.excursion`, which must be given), and the estimates behind them.
/// Errors name the variant and the muscle (no mass given, no excursion, zero excursion).
pub fn resolve_strength(
    model: &Model,
    spec: &StudySpec,
) -> Result<(StudySpec, Vec<VariantEstimates>), StudyError> {
    let needs = spec
        .variants
        .iter()
        .any(|v| matches!(v.fmax, FmaxSource::SellersOnModel(_)));
    if !needs {
        return Ok((spec.clone(), Vec::new()));
    }
    let excursion_spec = spec.excursion.as_ref().ok_or_else(|| {
        StudyError::Spec(
            "a variant-3 strength on this model needs the MTU excursions: declare \
             mtu_excursions(#{ sweep, fixed_deg, samples }) in the scene"
                .into(),
        )
    })?;
    let excursions: Vec<MuscleExcursion> =
        mtu_excursions(model, excursion_spec).map_err(|e| StudyError::Spec(e.to_string()))?;
    let mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let weight = BodyWeight::new(mass).map_err(|e| StudyError::Spec(e.to_string()))?;
    let tissue = MuscleTissue::default();
    let mut out = spec.clone();
    let mut all = Vec::new();
    for v in &mut out.variants {
        let FmaxSource::SellersOnModel(masses) = &v.fmax else {
            continue;
        };
        let mut newtons = BTreeMap::new();
        let mut estimates = Vec::new();
        for m in &model.muscles {
            let spec_error = |what: String| {
                StudyError::Spec(format!(
                    "strength variant '{}', muscle '{}': {what}",
                    v.name, m.name
                ))
            };
            let kg = masses
                .get(&m.name)
                .ok_or_else(|| spec_error("no muscle mass given".into()))?;
            let dl = excursions
                .iter()
                .find(|e| e.mtu == m.name)
                .map(|e| e.excursion_m)
                .ok_or_else(|| spec_error("no MTU excursion".into()))?;
            let e = variant3_sellers(
                &m.name,
                kg / mass,
                dl,
                VARIANT3_FIBRE_STRAIN,
                &weight,
                &tissue,
            )
            .map_err(|e| spec_error(e.to_string()))?;
            newtons.insert(m.name.clone(), e.fmax_n);
            estimates.push(e);
        }
        all.push(VariantEstimates {
            variant: v.name.clone(),
            estimates,
        });
        v.fmax = FmaxSource::Newtons(newtons);
    }
    Ok((out, all))
}

/// Fmax of every muscle (N) under `variant` like [`fmax_of`], taking a
/// [`FmaxSource::SellersOnModel`] variant's values from the `estimates` a study resolved
/// (`StudyResults::strength_estimates`), so that a study's results can be replayed without
/// recomputing the excursions.
pub fn fmax_from_results(
    model: &Model,
    variant: &StrengthVariant,
    body_weight: f64,
    estimates: &[VariantEstimates],
) -> Result<Vec<f64>, StudyError> {
    let Some(resolved) = estimates.iter().find(|e| e.variant == variant.name) else {
        return fmax_of(model, variant, body_weight);
    };
    let fmax = model
        .muscles
        .iter()
        .map(|m| {
            resolved
                .estimates
                .iter()
                .find(|e| e.muscle == m.name)
                .map(|e| e.fmax_n)
                .ok_or_else(|| {
                    StudyError::Spec(format!(
                        "strength variant '{}' has no estimate for muscle '{}'",
                        variant.name, m.name
                    ))
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(scaled(model, variant, fmax))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::scene::load_scene_source;

    /// `scale_groups` multiplies the Fmax of that group's muscles only, in every source.
    #[test]
    fn group_scale_multiplies_only_its_group() {
        let scene = load_scene_source(
            Path::new("g.rhai"),
            Path::new("/none"),
            r#"
            body("trunk", #{ mass: 10.0 });
            body("leg", #{ mass: 1.0, com: [0.0, -0.2, 0.0] });
            joint("root", #{ type: "weld", parent: "ground", child: "trunk" });
            joint("hip", #{ type: "pin", parent: "trunk", child: "leg",
                coordinates: [#{ name: "q", range_deg: [-90.0, 90.0] }] });
            muscle("a", #{ points: [#{ body: "trunk", at: [-0.05, 0.0, 0.0] }, #{ body: "leg", at: [0.0, -0.1, 0.0] }],
                fmax: 100.0, group: "4" });
            muscle("b", #{ points: [#{ body: "trunk", at: [0.05, 0.0, 0.0] }, #{ body: "leg", at: [0.0, -0.1, 0.0] }],
                fmax: 200.0, group: "2" });
            ground_contact(#{ body: "leg", at: [0.0, -0.4, 0.0] });
            pose("p", #{ deg: #{ q: 10.0 } });
            strength("model", #{ model: true, scale_groups: #{ "4": 1.5 } });
            strength("bw", #{ fmax_bw: 2.0, scale_groups: #{ "4": 0.5 } });
            max_load_study(#{ hip_height: 0.4 });
            "#,
        )
        .unwrap();
        let spec = scene.study.unwrap();
        let bw = 11.0 * 9.81;
        let f = fmax_of(&scene.model, &spec.variants[0], bw).unwrap();
        assert_eq!(f, vec![150.0, 200.0]);
        let f = fmax_of(&scene.model, &spec.variants[1], bw).unwrap();
        assert_eq!(f, vec![0.5 * 2.0 * bw, 2.0 * bw]);
    }
}
