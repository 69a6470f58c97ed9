//! Joint spacing (Bishop et al. 2021, "articulating a skeletal marionette"): bone models carry
//! no cartilage, so a joint's bones are spread apart by a fraction of the parent segment's length
//! (the paper's 7.5 % femur, 5 % tibiotarsus, 10 % tarsometatarsus, after Hutchinson et al. 2005
//! and Holliday et al. 2010's cartilage data). The segment length is the distance between the
//! parent bone's proximal and distal joint centres; the child moves distally along that line.
//! With joint frames built from anatomical frames the neutral pose is every coordinate at 0.

use glam::DVec3;

use super::error::BuildError;
use crate::model::{GROUND, Model};

/// What spacing one joint did.
#[derive(Debug, Clone, PartialEq)]
pub struct Spacing {
    /// The joint spread.
    pub joint: String,
    /// Its parent segment.
    pub segment: String,
    /// The parent segment's length, proximal to distal joint centre (m).
    pub segment_length_m: f64,
    /// The fraction of that length.
    pub fraction: f64,
    /// The gap added along the segment's long axis (m).
    pub gap_m: f64,
}

/// Moves `joint`'s parent-side centre distally along its parent segment's long axis by
/// `fraction` × the segment's length, so the child bone (and everything below it) moves with it.
///
/// Errors: the joint does not exist, its parent is ground or has no proximal joint, the two
/// centres coincide, or `fraction` is not in [0, 1).
pub fn space_joint(model: &mut Model, joint: &str, fraction: f64) -> Result<Spacing, BuildError> {
    if !(fraction.is_finite() && (0.0..1.0).contains(&fraction)) {
        return Err(BuildError::Invalid(format!(
            "joint \"{joint}\": spacing must be a fraction of the segment length in [0, 1), got {fraction}"
        )));
    }
    let j = model
        .joints
        .iter()
        .position(|j| j.name == joint)
        .ok_or_else(|| BuildError::Invalid(format!("there is no joint \"{joint}\" to space")))?;
    let segment = model.joints[j].parent.clone();
    if segment == GROUND {
        return Err(BuildError::Invalid(format!(
            "joint \"{joint}\" hangs from ground, which has no segment length"
        )));
    }
    let proximal = model
        .joints
        .iter()
        .find(|p| p.child == segment)
        .map(|p| p.child_offset.translation)
        .ok_or_else(|| {
            BuildError::Invalid(format!(
                "segment \"{segment}\" of joint \"{joint}\" has no proximal joint"
            ))
        })?;
    let distal: DVec3 = model.joints[j].parent_offset.translation;
    let length = distal.distance(proximal);
    if length.is_nan() || length <= 0.0 {
        return Err(BuildError::Invalid(format!(
            "joint \"{joint}\": segment \"{segment}\" has coincident proximal and distal joint centres, so no length"
        )));
    }
    let gap = fraction * length;
    model.joints[j].parent_offset.translation += (distal - proximal) / length * gap;
    Ok(Spacing {
        joint: joint.to_string(),
        segment,
        segment_length_m: length,
        fraction,
        gap_m: gap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load_scene_source;
    use std::path::Path;

    #[test]
    fn the_gap_is_the_fraction_of_the_segment_along_its_long_axis() {
        let text = r#"
            body("femur", #{ mass: 1.0 });
            body("tibia", #{ mass: 1.0 });
            joint("hip", #{ type: "pin", parent: "ground", child: "femur",
                child_frame: #{ translation: [0.0, 0.1, 0.0] }, coordinates: [#{ name: "h" }] });
            joint("knee", #{ type: "pin", parent: "femur", child: "tibia",
                parent_frame: #{ translation: [0.0, -0.3, 0.0] }, coordinates: [#{ name: "k" }] });
        "#;
        let mut m = load_scene_source(Path::new("t.rhai"), Path::new("."), text)
            .unwrap()
            .model;
        let s = space_joint(&mut m, "knee", 0.075).unwrap();
        assert!((s.segment_length_m - 0.4).abs() < 1e-15);
        assert!((s.gap_m - 0.03).abs() < 1e-15);
        let t = m.joints[1].parent_offset.translation;
        assert!((t - DVec3::new(0.0, -0.33, 0.0)).length() < 1e-15);
        assert!(
            space_joint(&mut m, "hip", 0.05).is_err(),
            "ground has no length"
        );
        assert!(space_joint(&mut m, "knee", 1.5).is_err());
        assert!(space_joint(&mut m, "ankle", 0.05).is_err());
    }
}
