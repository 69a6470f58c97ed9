//! Re-placing an existing joint (e.g. one read from an OpenSim model) from fitted frames: the
//! parent-side centre moves to the fitted centre and the joint's flexion axis turns onto the
//! fitted axis by the smallest rotation, so the joint keeps its own axis conventions and
//! coordinate signs; the child side either keeps the child bone's neutral pose (the paper's
//! "joint frames coincide in the neutral pose") or takes a fitted centre of its own.

use glam::{DAffine3, DMat3, DQuat, DVec3};

use super::error::BuildError;
use super::validation::flexion_axis;
use crate::kinematics::rotation::body_fixed_xyz_angles;
use crate::model::{Model, Offset};

/// The smallest rotation taking unit `from` onto the line of unit `to` (onto `to` or `−to`,
/// whichever is nearer: an axis has no sign here).
fn align(from: DVec3, to: DVec3) -> DMat3 {
    let to = if from.dot(to) < 0.0 { -to } else { to };
    DMat3::from_quat(DQuat::from_rotation_arc(from, to))
}

fn offset_of(a: DAffine3) -> Offset {
    Offset {
        translation: a.translation,
        orientation_xyz: body_fixed_xyz_angles(a.matrix3),
    }
}

/// The joint's parent and child offsets after placing its parent-side centre at `centre` (m,
/// parent body frame), its flexion axis along `axis` (when given) and, when given, its
/// child-side centre at `child_centre` (m, child body frame).
///
/// The child-side orientation (and, without `child_centre`, its position) keeps the child
/// bone's pose relative to the parent at the joint's default coordinate values.
///
/// Errors: the joint does not exist, has no driven rotation (when `axis` is given), or a
/// number is not finite.
pub fn place_joint(
    model: &Model,
    joint: &str,
    centre: DVec3,
    axis: Option<DVec3>,
    child_centre: Option<DVec3>,
) -> Result<(Offset, Offset), BuildError> {
    let j = model
        .joints
        .iter()
        .find(|j| j.name == joint)
        .ok_or_else(|| BuildError::Invalid(format!("there is no joint \"{joint}\" to place")))?;
    if !centre.is_finite() || child_centre.is_some_and(|c| !c.is_finite()) {
        return Err(BuildError::Invalid(format!(
            "joint \"{joint}\": the centres must be finite"
        )));
    }
    let p = j.parent_offset.to_affine();
    let mut rotation = p.matrix3;
    if let Some(axis) = axis {
        let axis = axis.try_normalize().ok_or_else(|| {
            BuildError::Invalid(format!("joint \"{joint}\": the axis is zero or not finite"))
        })?;
        let current = flexion_axis(j).ok_or_else(|| {
            BuildError::Invalid(format!(
                "joint \"{joint}\" has no driven rotation whose axis a fit could set"
            ))
        })?;
        rotation = align(current, axis) * rotation;
    }
    let p_new = DAffine3 {
        matrix3: rotation,
        translation: centre,
    };
    // The joint transform at the default coordinate values.
    let q: Vec<f64> = j
        .coordinates
        .iter()
        .map(|n| {
            model
                .coordinates
                .iter()
                .find(|c| &c.name == n)
                .map(|c| c.default)
                .unwrap_or(0.0)
        })
        .collect();
    let t = j.transform.pose(&q);
    let c = j.child_offset.to_affine();
    // Child bone pose in the parent body: X = P T C⁻¹; keep it: C' = X⁻¹ P' T.
    let x = p * t * c.inverse();
    let mut c_new = x.inverse() * p_new * t;
    if let Some(cc) = child_centre {
        c_new.translation = cc;
    }
    Ok((offset_of(p_new), offset_of(c_new)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load_scene_source;
    use std::path::Path;

    const SCENE: &str = r#"
        model("two");
        body("a", #{ mass: 1.0 });
        body("b", #{ mass: 1.0 });
        joint("root", #{ type: "weld", parent: "ground", child: "a" });
        joint("hinge", #{ type: "pin", parent: "a", child: "b",
            parent_frame: #{ translation: [0.0, -0.5, 0.0] },
            child_frame: #{ translation: [0.0, 0.5, 0.0] },
            coordinates: [#{ name: "q", default_deg: 20 }] });
    "#;

    #[test]
    fn the_child_keeps_its_neutral_pose_and_the_axis_turns_onto_the_fit() {
        let m = load_scene_source(Path::new("t.rhai"), Path::new("."), SCENE)
            .unwrap()
            .model;
        let j = &m.joints[1];
        let before = j.parent_offset.to_affine()
            * j.transform.pose(&[20f64.to_radians()])
            * j.child_offset.to_affine().inverse();
        let axis = DVec3::new(0.1, 0.0, 1.0).normalize();
        let (p, c) =
            place_joint(&m, "hinge", DVec3::new(0.01, -0.49, 0.0), Some(axis), None).unwrap();
        let after =
            p.to_affine() * j.transform.pose(&[20f64.to_radians()]) * c.to_affine().inverse();
        assert!(after.abs_diff_eq(before, 1e-12), "{after:?} vs {before:?}");
        let mut moved = j.clone();
        moved.parent_offset = p;
        assert!(flexion_axis(&moved).unwrap().distance(axis) < 1e-12);
        assert!(place_joint(&m, "knee", DVec3::ZERO, None, None).is_err());
        assert!(place_joint(&m, "hinge", DVec3::NAN, None, None).is_err());
    }
}
