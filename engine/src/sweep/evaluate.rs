//! The study one sweep sample runs: the scene's study restricted to the sweep's combinations,
//! without the bisection cross-check (the LP is exact; `run` keeps the check) and without the
//! excursion report unless a strength variant is computed from it; and, when the sample's model
//! and study differ from the nominal ones only in their strength variants, the nominal postures
//! as the schedule prepared them ([`prepare_postures`]) instead of new paths and moment arms
//! ([`solve_prepared`] gives the same bits as [`run_study`]).

use crate::model::Model;
use crate::optimize::study::{
    FmaxSource, PreparedPosture, StudyError, StudyResults, StudySpec, prepare_postures, run_study,
    solve_prepared,
};

/// `spec` restricted to the postures and variants that `combinations` ("posture/variant") name,
/// for a sweep sample (see the module docs).
pub fn sample_spec(spec: &StudySpec, combinations: &[String]) -> StudySpec {
    let (p, v): (Vec<&str>, Vec<&str>) = combinations
        .iter()
        .filter_map(|c| c.split_once('/'))
        .unzip();
    // Field by field, so that the postures and variants left out are not copied.
    let StudySpec {
        contact_body,
        contact_point,
        postures,
        variants,
        reserves,
        hip_height,
        gravity,
        extensor_joints,
        extensor_muscles,
        mtp_coordinate,
        excursion,
        bisection_cross_check: _,
    } = spec;
    let variants: Vec<_> = variants
        .iter()
        .filter(|x| v.contains(&x.name.as_str()))
        .cloned()
        .collect();
    let excursion = if variants
        .iter()
        .any(|x| matches!(x.fmax, FmaxSource::SellersOnModel(_)))
    {
        excursion.clone()
    } else {
        None
    };
    StudySpec {
        contact_body: contact_body.clone(),
        contact_point: *contact_point,
        postures: postures
            .iter()
            .filter(|x| p.contains(&x.name.as_str()))
            .cloned()
            .collect(),
        variants,
        reserves: reserves.clone(),
        hip_height: *hip_height,
        gravity: *gravity,
        extensor_joints: extensor_joints.clone(),
        extensor_muscles: extensor_muscles.clone(),
        mtp_coordinate: mtp_coordinate.clone(),
        excursion,
        bisection_cross_check: false,
    }
}

fn without_variants(spec: &StudySpec) -> StudySpec {
    let mut s = spec.clone();
    s.variants.clear();
    s
}

/// Whether `s` equals `without_variants` (a spec without variants) but for its variants,
/// without copying `s`.
fn same_but_variants(without_variants: &StudySpec, s: &mut StudySpec) -> bool {
    let variants = std::mem::take(&mut s.variants);
    let same = *without_variants == *s;
    s.variants = variants;
    same
}

/// Evaluates sweep samples of one scene.
#[derive(Debug, Clone)]
pub struct SampleEvaluator {
    combinations: Vec<String>,
    nominal: Option<(Model, StudySpec, Vec<PreparedPosture>)>,
}

impl SampleEvaluator {
    /// An evaluator for `combinations`, with the nominal scene's `model` and `spec` prepared
    /// once (when preparing fails, every sample runs the whole study).
    pub fn new(model: &Model, spec: &StudySpec, combinations: &[String]) -> SampleEvaluator {
        let s = sample_spec(spec, combinations);
        let nominal = prepare_postures(model, &s)
            .ok()
            .map(|p| (model.clone(), without_variants(&s), p));
        SampleEvaluator {
            combinations: combinations.to_vec(),
            nominal,
        }
    }

    /// The study of one sample's scene (`model`, `spec`): reusing the nominal postures when only
    /// strengths changed, else the whole study through the schedule.
    pub fn evaluate(&self, model: &Model, spec: &StudySpec) -> Result<StudyResults, StudyError> {
        let mut s = sample_spec(spec, &self.combinations);
        match &self.nominal {
            Some((m, n, prepared)) if m == model && same_but_variants(n, &mut s) => {
                solve_prepared(model, &s, prepared)
            }
            _ => run_study(model, &s),
        }
    }

    /// Whether the nominal postures are prepared (strength-only samples skip the geometry).
    pub fn has_prepared_postures(&self) -> bool {
        self.nominal.is_some()
    }
}
