//! The glam 0.33 (engine) → Rerun boundary. Engine values are f64 glam 0.33; Rerun takes plain
//! f32 arrays. Nothing of Rerun's own glam (0.30) is used: conversions go through `to_array()`.

use glam::{DAffine3, DVec3};
use re_sdk_types::archetypes::Transform3D;
use re_sdk_types::components::{TransformMat3x3, Translation3D};

use crate::columns::Row;

/// A point or vector (m, or any unit) as Rerun's `[f32; 3]`.
pub fn vec3(v: DVec3) -> [f32; 3] {
    let [x, y, z] = v.to_array();
    [x as f32, y as f32, z as f32]
}

/// True when every element of `v` is finite.
pub fn finite(v: DVec3) -> bool {
    v.is_finite()
}

/// A pose (frame → parent, translation in m) as a Rerun `Transform3D` with the full 3×3 matrix
/// (column-major), so non-orthonormal matrices are shown exactly as computed.
pub fn transform(pose: &DAffine3) -> Transform3D {
    Transform3D::from_translation_mat3x3(vec3(pose.translation), mat3x3(pose))
}

/// Adds the components of [`transform`]`(pose)` to a buffered row.
pub fn push_transform(row: &mut Row<'_>, pose: &DAffine3) {
    row.push_flat(
        Transform3D::descriptor_translation(),
        [Translation3D::from(vec3(pose.translation))],
    )
    .push_flat(Transform3D::descriptor_mat3x3(), [mat3x3(pose)]);
}

/// The 3×3 part of a pose, column-major, as f32.
fn mat3x3(pose: &DAffine3) -> TransformMat3x3 {
    let cols = pose.matrix3.to_cols_array_2d();
    TransformMat3x3::from(cols.map(|c| c.map(|x| x as f32)))
}

/// True when the pose has only finite entries.
pub fn finite_pose(pose: &DAffine3) -> bool {
    pose.translation.is_finite() && pose.matrix3.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_keep_their_components() {
        assert_eq!(vec3(DVec3::new(1.5, -2.0, 0.25)), [1.5, -2.0, 0.25]);
        assert!(!finite(DVec3::new(f64::NAN, 0.0, 0.0)));
    }
}
