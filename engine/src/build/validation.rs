//! A rebuilt model against a published reference (the `reference_osim` verb): per joint the
//! distance between the joint centres and the angle between the flexion axes, per segment the
//! mass and COM differences, and the whole-body COM at the default pose. The comparison is made
//! in the parent bodies' frames, so the rebuilt bodies must use the reference's body frames (as
//! they do when the bone meshes are the reference's own, stored in its body frames).

use glam::{DMat3, DVec3};

use super::error::BuildError;
use crate::loads::whole_body_com;
use crate::model::validate::build_tree;
use crate::model::{Joint, Model};

/// One joint's placement error.
#[derive(Debug, Clone, PartialEq)]
pub struct JointError {
    /// The joint.
    pub name: String,
    /// Distance between the joint centres in the parent body frame (m).
    pub centre_error_m: f64,
    /// Angle between the flexion axes (the joint's first driven rotation axis) in the parent
    /// body frame, folded to [0°, 90°] (an axis has no sign here).
    pub axis_error_deg: f64,
}

/// One segment's mass-property error.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentError {
    /// The body.
    pub body: String,
    /// (m − m_ref) / m_ref.
    pub mass_error_frac: f64,
    /// |COM − COM_ref| in the body frame (m).
    pub com_error_m: f64,
}

/// The maximal load of one strength variant on the rebuilt and the original model (BW).
#[derive(Debug, Clone, PartialEq)]
pub struct MaxLoadComparison {
    /// The strength variant.
    pub variant: String,
    /// λ* of the rebuilt model.
    pub rebuilt_bw: f64,
    /// λ* of the original.
    pub original_bw: f64,
}

/// λ* of every combination of `rebuilt` beside the same posture and variant of `original`
/// (the same study spec run on both models); a combination with no λ* gives NaN, which the report
/// writes as null.
pub fn compare_max_load(
    rebuilt: &crate::optimize::study::StudyResults,
    original: &crate::optimize::study::StudyResults,
) -> Vec<MaxLoadComparison> {
    rebuilt
        .combinations
        .iter()
        .map(|c| {
            let o = original
                .combinations
                .iter()
                .find(|o| o.posture == c.posture && o.variant == c.variant);
            MaxLoadComparison {
                variant: format!("{} / {}", c.posture, c.variant),
                rebuilt_bw: c.max_vertical_grf_bw.unwrap_or(f64::NAN),
                original_bw: o.and_then(|o| o.max_vertical_grf_bw).unwrap_or(f64::NAN),
            }
        })
        .collect()
}

/// The validation block of the build report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Validation {
    /// The reference file, as declared.
    pub reference: String,
    /// Joints placed by the build.
    pub joints: Vec<JointError>,
    /// Segments whose mass properties the build set.
    pub segments: Vec<SegmentError>,
    /// Whole-body COM distance at the default pose (m).
    pub whole_body_com_error_m: f64,
    /// λ* comparisons (filled by the study runner).
    pub max_load: Vec<MaxLoadComparison>,
}

/// The joint's first rotation axis driven by a coordinate, in its parent body's frame.
pub fn flexion_axis(joint: &Joint) -> Option<DVec3> {
    let r: DMat3 = joint.parent_offset.to_affine().matrix3;
    joint
        .transform
        .rotations
        .iter()
        .find(|a| !a.terms.is_empty())
        .map(|a| r * a.axis.normalize())
}

fn find_joint<'m>(m: &'m Model, name: &str) -> Result<&'m Joint, BuildError> {
    m.joints.iter().find(|j| j.name == name).ok_or_else(|| {
        BuildError::Invalid(format!("validation: joint \"{name}\" is not in {}", m.name))
    })
}

fn find_body<'m>(m: &'m Model, name: &str) -> Result<&'m crate::model::Body, BuildError> {
    m.bodies.iter().find(|b| b.name == name).ok_or_else(|| {
        BuildError::Invalid(format!("validation: body \"{name}\" is not in {}", m.name))
    })
}

fn default_com(model: &Model) -> Result<DVec3, BuildError> {
    let tree = build_tree(model).map_err(|source| BuildError::Tree {
        model: model.name.clone(),
        source,
    })?;
    let mut q: Vec<f64> = model.coordinates.iter().map(|c| c.default).collect();
    tree.apply_couplers(&mut q);
    let poses = tree.poses(&q);
    Ok(whole_body_com(model, &poses).1)
}

/// Compares `model` with `reference` for the joints and bodies named (those the build placed
/// or weighed).
///
/// Errors: a named joint or body is missing from either model, or a model's tree is invalid.
pub fn validate_against(
    model: &Model,
    reference: &Model,
    reference_label: &str,
    joints: &[String],
    bodies: &[String],
) -> Result<Validation, BuildError> {
    let mut out = Validation {
        reference: reference_label.to_string(),
        ..Validation::default()
    };
    for name in joints {
        let (a, b) = (find_joint(model, name)?, find_joint(reference, name)?);
        let centre = a
            .parent_offset
            .translation
            .distance(b.parent_offset.translation);
        let angle = match (flexion_axis(a), flexion_axis(b)) {
            (Some(u), Some(v)) => u.dot(v).abs().clamp(0.0, 1.0).acos().to_degrees(),
            _ => {
                return Err(BuildError::Invalid(format!(
                    "validation: joint \"{name}\" has no driven rotation axis to compare"
                )));
            }
        };
        out.joints.push(JointError {
            name: name.clone(),
            centre_error_m: centre,
            axis_error_deg: angle,
        });
    }
    for name in bodies {
        let (a, b) = (find_body(model, name)?, find_body(reference, name)?);
        out.segments.push(SegmentError {
            body: name.clone(),
            mass_error_frac: if b.mass > 0.0 {
                (a.mass - b.mass) / b.mass
            } else {
                f64::INFINITY
            },
            com_error_m: a.com.distance(b.com),
        });
    }
    out.whole_body_com_error_m = default_com(model)?.distance(default_com(reference)?);
    Ok(out)
}
