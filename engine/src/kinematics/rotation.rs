//! Rotation conventions: rotations about an axis, OpenSim's body-fixed X-Y-Z offsets, and the
//! paper's joint coordinate system angles (intrinsic z-y'-x'': flexion, abduction, long-axis
//! rotation). Angles in radians.

use glam::{DMat3, DVec3};

/// Rotation by `angle` (rad) about the unit vector `axis` (right-hand rule).
pub fn rotation_about(axis: DVec3, angle: f64) -> DMat3 {
    DMat3::from_axis_angle(axis, angle)
}

/// Skew-symmetric matrix `[a]×` with `[a]×`·v = a × v.
pub fn skew(a: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, a.z, -a.y),
        DVec3::new(-a.z, 0.0, a.x),
        DVec3::new(a.y, -a.x, 0.0),
    )
}

/// Body-fixed (intrinsic) X-Y-Z rotation R = Rx(θ1)·Ry(θ2)·Rz(θ3), OpenSim's convention for
/// `PhysicalOffsetFrame` orientations and wrap-object `xyz_body_rotation`.
pub fn body_fixed_xyz(angles: DVec3) -> DMat3 {
    DMat3::from_rotation_x(angles.x)
        * DMat3::from_rotation_y(angles.y)
        * DMat3::from_rotation_z(angles.z)
}

/// The body-fixed X-Y-Z angles (rad) of a rotation matrix, R = Rx(a)·Ry(b)·Rz(c): the inverse
/// of [`body_fixed_xyz`] (b in [−π/2, π/2]).
pub fn body_fixed_xyz_angles(r: DMat3) -> DVec3 {
    // glam is column-major: r.col(j)[i] = R(i, j).
    let r13 = r.col(2).x;
    let b = r13.clamp(-1.0, 1.0).asin();
    let a = (-r.col(2).y).atan2(r.col(2).z);
    let c = (-r.col(1).x).atan2(r.col(0).x);
    DVec3::new(a, b, c)
}

/// The paper's joint coordinate system rotation R = Rz(flexion)·Ry(abduction)·Rx(long-axis rotation).
pub fn jcs_rotation(flexion: f64, abduction: f64, rotation: f64) -> DMat3 {
    DMat3::from_rotation_z(flexion)
        * DMat3::from_rotation_y(abduction)
        * DMat3::from_rotation_x(rotation)
}

/// JCS angles decomposed from a rotation matrix R = Rz(a)·Ry(b)·Rx(c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JcsAngles {
    /// Flexion–extension a (rad).
    pub flexion: f64,
    /// Abduction–adduction b (rad).
    pub abduction: f64,
    /// Long-axis rotation c (rad).
    pub rotation: f64,
    /// True when |b| is within 1e-6 rad of 90° (gimbal lock: a and c are not separable).
    pub singular: bool,
}

/// Inverse of [`jcs_rotation`]: b = asin(−R31), a = atan2(R21, R11), c = atan2(R32, R33)
/// (1-based indices, docs/algorithms.md §A1).
pub fn jcs_angles(r: DMat3) -> JcsAngles {
    // glam is column-major: r.col(j)[i] = R(i+1, j+1).
    let r31 = r.col(0).z;
    let abduction = (-r31).clamp(-1.0, 1.0).asin();
    let flexion = r.col(0).y.atan2(r.col(0).x);
    let rotation = r.col(1).z.atan2(r.col(2).z);
    JcsAngles {
        flexion,
        abduction,
        rotation,
        singular: (abduction.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-6,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/algorithms.md §A1 [RUN]: OpenSim's CustomJoint with axes z, y, x at q = (0.3, −0.2, 0.5).
    #[test]
    fn jcs_rotation_matches_opensim_oracle() {
        let r = jcs_rotation(0.3, -0.2, 0.5);
        let expected = [
            [0.936293364, -0.350336459, -0.024881779],
            [0.289629478, 0.810239186, -0.509536287],
            [0.198669331, 0.469868947, 0.860089338],
        ];
        for (i, row) in expected.iter().enumerate() {
            for (j, value) in row.iter().enumerate() {
                assert!((r.col(j)[i] - value).abs() < 1e-9, "R[{i}][{j}]");
            }
        }
        // Closed form to 1e-12: the product of the three elementary rotations.
        let (cz, sz, cy, sy, cx, sx) = (
            0.3f64.cos(),
            0.3f64.sin(),
            (-0.2f64).cos(),
            (-0.2f64).sin(),
            0.5f64.cos(),
            0.5f64.sin(),
        );
        let r11 = cz * cy;
        let r12 = cz * sy * sx - sz * cx;
        let r13 = cz * sy * cx + sz * sx;
        let r21 = sz * cy;
        let r22 = sz * sy * sx + cz * cx;
        let r23 = sz * sy * cx - cz * sx;
        let r31 = -sy;
        let r32 = cy * sx;
        let r33 = cy * cx;
        let closed = [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]];
        for (i, row) in closed.iter().enumerate() {
            for (j, value) in row.iter().enumerate() {
                assert!((r.col(j)[i] - value).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn jcs_angles_round_trip() {
        for (a, b, c) in [(0.3, -0.2, 0.5), (-2.0, 1.2, 3.0), (1.0, 0.0, -0.4)] {
            let angles = jcs_angles(jcs_rotation(a, b, c));
            assert!((angles.flexion - a).abs() < 1e-12);
            assert!((angles.abduction - b).abs() < 1e-12);
            assert!((angles.rotation - c).abs() < 1e-12);
            assert!(!angles.singular);
        }
        assert!(jcs_angles(jcs_rotation(0.2, std::f64::consts::FRAC_PI_2, 0.1)).singular);
    }

    #[test]
    fn skew_is_cross_product() {
        let a = DVec3::new(0.3, -1.0, 2.0);
        let v = DVec3::new(-0.5, 0.25, 4.0);
        assert!((skew(a) * v - a.cross(v)).length() < 1e-15);
    }

    #[test]
    fn body_fixed_xyz_is_x_then_y_then_z() {
        let r = body_fixed_xyz(DVec3::new(0.1, 0.2, 0.3));
        let e = rotation_about(DVec3::X, 0.1)
            * rotation_about(DVec3::Y, 0.2)
            * rotation_about(DVec3::Z, 0.3);
        assert!((r - e).to_cols_array().iter().all(|v| v.abs() < 1e-15));
    }
}
