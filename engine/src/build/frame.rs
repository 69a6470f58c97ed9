//! Anatomical frames from fitted primitives and landmarks (ALGORITHMS.md ACS recipes; Gatesy et
//! al. 2022), and their use as joint frames: a right-handed orthonormal frame whose axes are
//! columns, expressed in the bone's (body's) coordinates.

use glam::DVec3;

use super::error::BuildError;
use crate::geometry::acs::{AnatomicalFrame, Axis, AxisSpec, build_frame};
use crate::kinematics::rotation::body_fixed_xyz_angles;
use crate::model::Offset;

/// A named frame and where it came from (for the build report).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRecord {
    /// The frame's name ("femur ACS").
    pub name: String,
    /// Origin and axes (m, in the body frame).
    pub frame: AnatomicalFrame,
    /// What defined it, in words ("origin: fit 'femoral head' centre; z: fit 'condyles' axis").
    pub source: String,
}

/// A right-handed frame at `origin` from two of its axes (`None` for the one left out): the first
/// given of z, y, x is kept exactly, the second is made perpendicular to it (Gram–Schmidt, its
/// sign kept) and the third completes the frame.
///
/// Errors: not exactly two axes given, a zero or non-finite direction or origin, or two
/// (nearly, < 1e-6 rad) parallel axes.
pub fn frame_from_axes(
    origin: DVec3,
    z: Option<DVec3>,
    y: Option<DVec3>,
    x: Option<DVec3>,
) -> Result<AnatomicalFrame, BuildError> {
    let given: Vec<(Axis, DVec3)> = [(Axis::Z, z), (Axis::Y, y), (Axis::X, x)]
        .into_iter()
        .filter_map(|(a, d)| d.map(|d| (a, d)))
        .collect();
    if given.len() != 2 {
        return Err(BuildError::Invalid(format!(
            "a frame needs exactly two of z, y, x (the third completes a right-handed frame); {} given",
            given.len()
        )));
    }
    let spec = |(axis, direction): (Axis, DVec3)| AxisSpec {
        axis,
        direction,
        sign_reference: None,
    };
    Ok(build_frame(origin, spec(given[0]), spec(given[1]))?)
}

/// A frame from three points: origin `a` (unless `origin` is given), z from `a` towards `b`, y
/// towards `c` (made perpendicular to z), x = y × z.
///
/// Errors: coincident or collinear points, non-finite coordinates.
pub fn frame_from_points(
    origin: Option<DVec3>,
    a: DVec3,
    b: DVec3,
    c: DVec3,
) -> Result<AnatomicalFrame, BuildError> {
    frame_from_axes(origin.unwrap_or(a), Some(b - a), Some(c - a), None)
}

/// The frame as a joint offset (translation = origin, body-fixed X-Y-Z angles of the axes).
pub fn frame_offset(frame: &AnatomicalFrame) -> Offset {
    Offset {
        translation: frame.origin,
        orientation_xyz: body_fixed_xyz_angles(frame.rotation),
    }
}

/// The frame of a joint offset (the inverse of [`frame_offset`]).
pub fn offset_frame(offset: &Offset) -> AnatomicalFrame {
    let a = offset.to_affine();
    AnatomicalFrame {
        origin: a.translation,
        rotation: a.matrix3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_axes_make_a_right_handed_frame_and_its_offset_reproduces_it() {
        let f = frame_from_axes(
            DVec3::new(0.1, 0.2, 0.3),
            Some(DVec3::new(0.0, 0.0, 2.0)),
            None,
            Some(DVec3::new(1.0, 0.0, 0.5)),
        )
        .unwrap();
        assert!((f.rotation.z_axis - DVec3::Z).length() < 1e-15);
        assert!((f.rotation.x_axis - DVec3::X).length() < 1e-15);
        assert!((f.rotation.y_axis - DVec3::Y).length() < 1e-15);
        let g = frame_from_axes(
            DVec3::ZERO,
            Some(DVec3::new(0.3, -0.2, 0.9)),
            Some(DVec3::new(0.1, 1.0, 0.2)),
            None,
        )
        .unwrap();
        let back = offset_frame(&frame_offset(&g));
        assert!((back.rotation - g.rotation).abs_diff_eq(glam::DMat3::ZERO, 1e-14));
        assert!(g.rotation.determinant() > 0.999_999);
    }

    #[test]
    fn degenerate_frames_are_errors() {
        let e =
            frame_from_axes(DVec3::ZERO, Some(DVec3::Z), Some(DVec3::Z * 3.0), None).unwrap_err();
        assert!(
            matches!(e, BuildError::Frame(_)) && e.to_string().contains("parallel"),
            "{e}"
        );
        assert!(frame_from_axes(DVec3::ZERO, Some(DVec3::Z), None, None).is_err());
        assert!(frame_from_axes(DVec3::NAN, Some(DVec3::Z), Some(DVec3::X), None).is_err());
        assert!(frame_from_points(None, DVec3::ZERO, DVec3::X, DVec3::X * 2.0).is_err());
    }
}
