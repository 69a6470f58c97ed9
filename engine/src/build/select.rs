//! Articular-surface selections: vertex subsets of a bone mesh given by rules that are combined
//! by intersection (a vertex is selected when every rule keeps it).

use glam::DVec3;

use super::error::BuildError;
use crate::geometry::mesh::TriMesh;

/// One selection rule. Lengths in the mesh's coordinates (m for a [`super::BoneMesh`]).
#[derive(Debug, Clone, PartialEq)]
pub enum SelectionRule {
    /// Vertices within `radius` (> 0) of `centre`, boundary included.
    Sphere {
        /// Centre.
        centre: DVec3,
        /// Radius.
        radius: f64,
    },
    /// Vertices in the axis-aligned box with opposite corners `min` and `max`.
    Box {
        /// One corner.
        min: DVec3,
        /// The opposite corner.
        max: DVec3,
    },
    /// Explicit 0-based vertex indices.
    Vertices(Vec<u32>),
    /// The vertices of an OBJ group or PLY face label.
    Group(String),
    /// Vertices whose area-weighted normal is within `max_deg` degrees of `direction`.
    Normal {
        /// Direction (non-zero).
        direction: DVec3,
        /// Half-angle of the cone, degrees in [0, 180].
        max_deg: f64,
    },
    /// The half-space `(p − point) · normal ≥ 0`.
    Plane {
        /// A point on the plane.
        point: DVec3,
        /// Its normal (non-zero), pointing into the kept side.
        normal: DVec3,
    },
}

impl SelectionRule {
    /// A short description for reports, e.g. `sphere([0.01, 0, 0], 0.005)`.
    pub fn describe(&self) -> String {
        let v = |p: DVec3| format!("[{}, {}, {}]", p.x, p.y, p.z);
        match self {
            SelectionRule::Sphere { centre, radius } => format!("sphere({}, {radius})", v(*centre)),
            SelectionRule::Box { min, max } => format!("box({}, {})", v(*min), v(*max)),
            SelectionRule::Vertices(i) => format!("vertices({} indices)", i.len()),
            SelectionRule::Group(g) => format!("group({g:?})"),
            SelectionRule::Normal { direction, max_deg } => {
                format!("normal({}, {max_deg}°)", v(*direction))
            }
            SelectionRule::Plane { point, normal } => {
                format!("plane({}, {})", v(*point), v(*normal))
            }
        }
    }

    /// Checks the rule's numbers (finite, positive radius, non-zero directions, angle range).
    fn check(&self) -> Result<(), BuildError> {
        let finite = |p: DVec3, what: &str| {
            if p.is_finite() {
                Ok(())
            } else {
                Err(BuildError::Invalid(format!("{what} {p} is not finite")))
            }
        };
        match self {
            SelectionRule::Sphere { centre, radius } => {
                finite(*centre, "sphere centre")?;
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(BuildError::Invalid(format!(
                        "sphere radius must be > 0, got {radius}"
                    )));
                }
            }
            SelectionRule::Box { min, max } => {
                finite(*min, "box corner")?;
                finite(*max, "box corner")?;
            }
            SelectionRule::Normal { direction, max_deg } => {
                finite(*direction, "normal direction")?;
                if direction.length_squared() == 0.0 {
                    return Err(BuildError::Invalid(
                        "normal direction must not be the zero vector".into(),
                    ));
                }
                if !(max_deg.is_finite() && (0.0..=180.0).contains(max_deg)) {
                    return Err(BuildError::Invalid(format!(
                        "normal cone angle must be in [0, 180] degrees, got {max_deg}"
                    )));
                }
            }
            SelectionRule::Plane { point, normal } => {
                finite(*point, "plane point")?;
                finite(*normal, "plane normal")?;
                if normal.length_squared() == 0.0 {
                    return Err(BuildError::Invalid(
                        "plane normal must not be the zero vector".into(),
                    ));
                }
            }
            SelectionRule::Vertices(_) | SelectionRule::Group(_) => {}
        }
        Ok(())
    }
}

/// The vertices of `mesh` that every rule keeps, sorted by index (no rules: every vertex).
///
/// Errors: a rule has bad numbers, an index is out of range, a group does not exist, or the
/// selection is empty (the message says which rule emptied it).
pub fn select(mesh: &TriMesh, rules: &[SelectionRule]) -> Result<Vec<u32>, BuildError> {
    let n = mesh.vertices.len();
    let mut keep = vec![true; n];
    let mut normals: Option<Vec<DVec3>> = None;
    for rule in rules {
        rule.check()?;
        let mut mask = vec![false; n];
        match rule {
            SelectionRule::Sphere { centre, radius } => {
                for (m, p) in mask.iter_mut().zip(&mesh.vertices) {
                    *m = p.distance_squared(*centre) <= radius * radius;
                }
            }
            SelectionRule::Box { min, max } => {
                let (lo, hi) = (min.min(*max), min.max(*max));
                for (m, p) in mask.iter_mut().zip(&mesh.vertices) {
                    *m = p.cmpge(lo).all() && p.cmple(hi).all();
                }
            }
            SelectionRule::Vertices(indices) => {
                for &i in indices {
                    let slot = mask.get_mut(i as usize).ok_or_else(|| {
                        BuildError::Invalid(format!(
                            "vertex index {i} is out of range (the mesh has {n} vertices)"
                        ))
                    })?;
                    *slot = true;
                }
            }
            SelectionRule::Group(name) => {
                let tris = mesh.group(name).ok_or_else(|| {
                    let known: Vec<&str> = mesh.groups.iter().map(|(g, _)| g.as_str()).collect();
                    BuildError::Invalid(format!(
                        "the mesh has no group {name:?} (groups: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ))
                })?;
                for &t in tris {
                    if let Some(tri) = mesh.triangles.get(t as usize) {
                        for &v in tri {
                            if let Some(m) = mask.get_mut(v as usize) {
                                *m = true;
                            }
                        }
                    }
                }
            }
            SelectionRule::Normal { direction, max_deg } => {
                let d = direction.normalize();
                let cos_max = max_deg.to_radians().cos();
                let normals = normals.get_or_insert_with(|| mesh.vertex_normals());
                for (m, nrm) in mask.iter_mut().zip(normals.iter()) {
                    *m = *nrm != DVec3::ZERO && nrm.dot(d) >= cos_max - 1e-12;
                }
            }
            SelectionRule::Plane { point, normal } => {
                for (m, p) in mask.iter_mut().zip(&mesh.vertices) {
                    *m = (*p - *point).dot(*normal) >= 0.0;
                }
            }
        }
        for (k, m) in keep.iter_mut().zip(mask) {
            *k &= m;
        }
        if !keep.iter().any(|k| *k) {
            return Err(BuildError::Invalid(format!(
                "the selection is empty (no vertices left after {}); check the rule's numbers against the mesh's coordinates",
                rule.describe()
            )));
        }
    }
    if n == 0 {
        return Err(BuildError::Invalid("the mesh has no vertices".into()));
    }
    Ok((0..n as u32).filter(|&i| keep[i as usize]).collect())
}

/// The mean of the selected vertex positions (m). `indices` must be valid and non-empty.
pub fn centroid(mesh: &TriMesh, indices: &[u32]) -> Result<DVec3, BuildError> {
    if indices.is_empty() {
        return Err(BuildError::Invalid(
            "the centroid of an empty selection is undefined".into(),
        ));
    }
    let mut sum = DVec3::ZERO;
    for &i in indices {
        sum += *mesh
            .vertices
            .get(i as usize)
            .ok_or_else(|| BuildError::Invalid(format!("vertex index {i} is out of range")))?;
    }
    Ok(sum / indices.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> TriMesh {
        // 3 × 3 vertices on the unit square z = 0, normals +z.
        let mut v = Vec::new();
        for j in 0..3 {
            for i in 0..3 {
                v.push(DVec3::new(i as f64 * 0.5, j as f64 * 0.5, 0.0));
            }
        }
        let mut t = Vec::new();
        for j in 0..2u32 {
            for i in 0..2u32 {
                let a = j * 3 + i;
                t.push([a, a + 1, a + 4]);
                t.push([a, a + 4, a + 3]);
            }
        }
        TriMesh::new(v, t).unwrap()
    }

    #[test]
    fn rules_intersect() {
        let m = grid();
        let s = select(
            &m,
            &[
                SelectionRule::Box {
                    min: DVec3::new(-1.0, -1.0, -1.0),
                    max: DVec3::new(0.6, 2.0, 1.0),
                },
                SelectionRule::Plane {
                    point: DVec3::new(0.0, 0.5, 0.0),
                    normal: DVec3::Y,
                },
            ],
        )
        .unwrap();
        // x ∈ {0, 0.5}, y ∈ {0.5, 1}
        assert_eq!(s, vec![3, 4, 6, 7]);
        assert_eq!(centroid(&m, &s).unwrap(), DVec3::new(0.25, 0.75, 0.0));
    }

    #[test]
    fn normal_cones_and_spheres() {
        let m = grid();
        let up = SelectionRule::Normal {
            direction: DVec3::Z,
            max_deg: 10.0,
        };
        assert_eq!(select(&m, std::slice::from_ref(&up)).unwrap().len(), 9);
        let down = SelectionRule::Normal {
            direction: -DVec3::Z,
            max_deg: 10.0,
        };
        assert!(
            select(&m, &[down])
                .unwrap_err()
                .to_string()
                .contains("empty")
        );
        let ball = SelectionRule::Sphere {
            centre: DVec3::new(0.5, 0.5, 0.0),
            radius: 0.5,
        };
        assert_eq!(select(&m, &[ball, up]).unwrap(), vec![1, 3, 4, 5, 7]);
    }

    #[test]
    fn bad_rules_are_errors() {
        let m = grid();
        let bad = [
            SelectionRule::Sphere {
                centre: DVec3::ZERO,
                radius: 0.0,
            },
            SelectionRule::Sphere {
                centre: DVec3::new(f64::NAN, 0.0, 0.0),
                radius: 1.0,
            },
            SelectionRule::Vertices(vec![9]),
            SelectionRule::Group("head".into()),
            SelectionRule::Plane {
                point: DVec3::ZERO,
                normal: DVec3::ZERO,
            },
            SelectionRule::Normal {
                direction: DVec3::X,
                max_deg: 200.0,
            },
        ];
        for r in bad {
            assert!(select(&m, std::slice::from_ref(&r)).is_err(), "{r:?}");
        }
    }
}
