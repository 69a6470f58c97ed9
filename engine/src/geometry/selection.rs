//! Choosing the articular-surface vertices of a bone mesh to fit a primitive to: by a vertex-index
//! file, by an OBJ group / PLY label name, or by a region (sphere or box around a point),
//! optionally restricted to vertices whose normal lies within an angle of a direction.
//! Selections are vertex indices (0-based) into `TriMesh::vertices`.

use glam::DVec3;
use thiserror::Error;

use super::mesh::TriMesh;

/// Errors of vertex selection.
#[derive(Debug, Error, PartialEq)]
pub enum SelectionError {
    /// A line of an index file is not a non-negative integer.
    #[error(
        "index file line {line}: '{text}' is not a vertex index (one 0-based integer per line, '#' starts a comment)"
    )]
    BadIndex {
        /// 1-based line.
        line: usize,
        /// The text found.
        text: String,
    },
    /// An index is not a vertex of the mesh.
    #[error(
        "index file line {line}: vertex {index} does not exist (mesh has {n_vertices} vertices); was the file made for another mesh?"
    )]
    OutOfRange {
        /// 1-based line.
        line: usize,
        /// The index.
        index: u64,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// An index appears twice.
    #[error(
        "index file line {line}: vertex {index} is listed again (first at line {first}); remove the duplicate"
    )]
    Duplicate {
        /// 1-based line of the repeat.
        line: usize,
        /// First line.
        first: usize,
        /// The index.
        index: u32,
    },
    /// The file ends in the middle of a line (a cut index would read as another vertex).
    #[error(
        "index file line {line}: the file ends in the middle of this line (no line break after it): it looks truncated; copy it again, or end the line with a line break if it is complete"
    )]
    Truncated {
        /// 1-based line.
        line: usize,
    },
    /// No group of that name.
    #[error("mesh has no group or label '{name}'; available: {available:?}")]
    NoSuchGroup {
        /// Requested name.
        name: String,
        /// Names present.
        available: Vec<String>,
    },
    /// Region parameters are invalid.
    #[error("invalid region: {0}")]
    BadRegion(String),
    /// The selection is empty.
    #[error("the selection contains no vertices; enlarge the region or check the file")]
    Empty,
}

/// Parses a vertex-index file: one 0-based index per line; blank lines and everything after `#`
/// are ignored. Every index must exist in a mesh of `n_vertices` vertices and appear once.
/// Returns indices in file order. A last line without a line break (other than a comment) is
/// refused as truncated.
pub fn parse_index_file(text: &str, n_vertices: usize) -> Result<Vec<u32>, SelectionError> {
    if let Some(line) = super::mesh_io::unterminated_last_line(text.as_bytes(), Some(b'#')) {
        return Err(SelectionError::Truncated { line });
    }
    let mut out = Vec::new();
    let mut seen: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.split('#').next().unwrap_or("").trim();
        if t.is_empty() {
            continue;
        }
        let index: u64 = t.parse().map_err(|_| SelectionError::BadIndex {
            line,
            text: t.to_string(),
        })?;
        if index >= n_vertices as u64 {
            return Err(SelectionError::OutOfRange {
                line,
                index,
                n_vertices,
            });
        }
        let index = index as u32;
        if let Some(&first) = seen.get(&index) {
            return Err(SelectionError::Duplicate { line, first, index });
        }
        seen.insert(index, line);
        out.push(index);
    }
    if out.is_empty() {
        return Err(SelectionError::Empty);
    }
    Ok(out)
}

/// Vertices of the triangles in group `name` (OBJ `g`/`o`, PLY label), sorted, each once.
pub fn vertices_of_group(mesh: &TriMesh, name: &str) -> Result<Vec<u32>, SelectionError> {
    let tris = mesh
        .group(name)
        .ok_or_else(|| SelectionError::NoSuchGroup {
            name: name.to_string(),
            available: mesh.groups.iter().map(|(n, _)| n.clone()).collect(),
        })?;
    let mut used = vec![false; mesh.vertices.len()];
    for &t in tris {
        if let Some(tri) = mesh.triangles.get(t as usize) {
            for &v in tri {
                if let Some(u) = used.get_mut(v as usize) {
                    *u = true;
                }
            }
        }
    }
    let out: Vec<u32> = (0..mesh.vertices.len() as u32)
        .filter(|&i| used[i as usize])
        .collect();
    if out.is_empty() {
        return Err(SelectionError::Empty);
    }
    Ok(out)
}

/// A region of space around a point (mesh unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// Ball of `radius` around `centre`.
    Sphere {
        /// Centre.
        centre: DVec3,
        /// Radius (> 0).
        radius: f64,
    },
    /// Axis-aligned box `centre ± half_extents`.
    Box {
        /// Centre.
        centre: DVec3,
        /// Half side lengths (each ≥ 0).
        half_extents: DVec3,
    },
}

/// Restriction to vertices whose (area-weighted) normal is within `max_angle` radians of
/// `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalCone {
    /// Direction (need not be unit; must be non-zero).
    pub direction: DVec3,
    /// Half-angle of the cone, radians, in [0, π].
    pub max_angle: f64,
}

/// Vertices inside `region` (boundary included), optionally restricted by `cone`, sorted by index.
pub fn vertices_in_region(
    mesh: &TriMesh,
    region: Region,
    cone: Option<NormalCone>,
) -> Result<Vec<u32>, SelectionError> {
    let inside: Box<dyn Fn(DVec3) -> bool> = match region {
        Region::Sphere { centre, radius } => {
            if !centre.is_finite() || !radius.is_finite() || radius <= 0.0 {
                return Err(SelectionError::BadRegion(format!(
                    "sphere needs a finite centre and radius > 0 (got {centre}, {radius})"
                )));
            }
            Box::new(move |p: DVec3| p.distance_squared(centre) <= radius * radius)
        }
        Region::Box {
            centre,
            half_extents,
        } => {
            if !centre.is_finite() || !half_extents.is_finite() || half_extents.min_element() < 0.0
            {
                return Err(SelectionError::BadRegion(format!(
                    "box needs a finite centre and half extents >= 0 (got {centre}, {half_extents})"
                )));
            }
            Box::new(move |p: DVec3| ((p - centre).abs() - half_extents).max_element() <= 0.0)
        }
    };
    let normal_test = match cone {
        Some(c) => {
            let d = c.direction.try_normalize().ok_or_else(|| {
                SelectionError::BadRegion("normal-cone direction is zero or not finite".into())
            })?;
            if !(0.0..=std::f64::consts::PI).contains(&c.max_angle) {
                return Err(SelectionError::BadRegion(format!(
                    "normal-cone angle {} rad is outside [0, π]",
                    c.max_angle
                )));
            }
            Some((d, c.max_angle.cos(), mesh.vertex_normals()))
        }
        None => None,
    };
    let out: Vec<u32> = mesh
        .vertices
        .iter()
        .enumerate()
        .filter(|(i, p)| {
            inside(**p)
                && match &normal_test {
                    Some((d, cos_max, normals)) => {
                        let n = normals[*i];
                        n != DVec3::ZERO && n.dot(*d) >= *cos_max - 1e-12
                    }
                    None => true,
                }
        })
        .map(|(i, _)| i as u32)
        .collect();
    if out.is_empty() {
        return Err(SelectionError::Empty);
    }
    Ok(out)
}

/// Positions of the selected vertices (for the fits). Indices must be valid for `mesh`.
pub fn selected_points(mesh: &TriMesh, indices: &[u32]) -> Result<Vec<DVec3>, SelectionError> {
    indices
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            mesh.vertices
                .get(i as usize)
                .copied()
                .ok_or(SelectionError::OutOfRange {
                    line: k + 1,
                    index: i as u64,
                    n_vertices: mesh.vertices.len(),
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 5×5 grid of vertices on z = 0, triangulated counter-clockwise (normals +z); group
    /// "corner" = the first two triangles.
    fn grid() -> TriMesh {
        let mut v = Vec::new();
        for j in 0..5 {
            for i in 0..5 {
                v.push(DVec3::new(i as f64, j as f64, 0.0));
            }
        }
        let mut t = Vec::new();
        for j in 0..4u32 {
            for i in 0..4u32 {
                let a = j * 5 + i;
                t.push([a, a + 1, a + 6]);
                t.push([a, a + 6, a + 5]);
            }
        }
        let mut m = TriMesh::new(v, t).unwrap();
        m.groups.push(("corner".into(), vec![0, 1]));
        m
    }

    #[test]
    fn index_file() {
        let ids = parse_index_file("# head\n3\n\n 7 # comment\n24\n", 25).unwrap();
        assert_eq!(ids, vec![3, 7, 24]);
        assert_eq!(
            parse_index_file("1\nx\n", 25),
            Err(SelectionError::BadIndex {
                line: 2,
                text: "x".into()
            })
        );
        assert!(matches!(
            parse_index_file("25\n", 25),
            Err(SelectionError::OutOfRange { line: 1, .. })
        ));
        assert!(matches!(
            parse_index_file("-1\n", 25),
            Err(SelectionError::BadIndex { .. })
        ));
        assert_eq!(
            parse_index_file("1\n2\n1\n", 25),
            Err(SelectionError::Duplicate {
                line: 3,
                first: 1,
                index: 1
            })
        );
        assert_eq!(
            parse_index_file("# nothing\n", 25),
            Err(SelectionError::Empty)
        );
        // "3\n12\n" cut to "3\n1" would select vertex 1: a last line without a break is refused.
        assert_eq!(
            parse_index_file("3\n1", 25),
            Err(SelectionError::Truncated { line: 2 })
        );
        assert_eq!(parse_index_file("3\n# end", 25), Ok(vec![3]));
        let pts = selected_points(&grid(), &ids).unwrap();
        assert_eq!(pts[1], DVec3::new(2.0, 1.0, 0.0));
        assert!(selected_points(&grid(), &[99]).is_err());
    }

    #[test]
    fn groups() {
        let m = grid();
        assert_eq!(vertices_of_group(&m, "corner").unwrap(), vec![0, 1, 5, 6]);
        let e = vertices_of_group(&m, "head").unwrap_err();
        assert!(e.to_string().contains("corner"), "{e}");
    }

    #[test]
    fn regions_and_normal_cones() {
        let m = grid();
        let s = vertices_in_region(
            &m,
            Region::Sphere {
                centre: DVec3::new(2.0, 2.0, 0.0),
                radius: 1.0,
            },
            None,
        )
        .unwrap();
        assert_eq!(s, vec![7, 11, 12, 13, 17]);
        let b = vertices_in_region(
            &m,
            Region::Box {
                centre: DVec3::new(0.5, 0.5, 0.0),
                half_extents: DVec3::new(0.5, 0.5, 0.1),
            },
            None,
        )
        .unwrap();
        assert_eq!(b, vec![0, 1, 5, 6]);
        let up = NormalCone {
            direction: DVec3::Z,
            max_angle: 0.1,
        };
        let big = Region::Sphere {
            centre: DVec3::ZERO,
            radius: 100.0,
        };
        assert_eq!(vertices_in_region(&m, big, Some(up)).unwrap().len(), 25);
        let down = NormalCone {
            direction: -DVec3::Z,
            max_angle: 1.0,
        };
        assert_eq!(
            vertices_in_region(&m, big, Some(down)),
            Err(SelectionError::Empty)
        );
        // a sideways cone of exactly 90° includes the +z normals (boundary)
        let side = NormalCone {
            direction: DVec3::X,
            max_angle: std::f64::consts::FRAC_PI_2,
        };
        assert_eq!(vertices_in_region(&m, big, Some(side)).unwrap().len(), 25);
        assert!(
            vertices_in_region(
                &m,
                Region::Sphere {
                    centre: DVec3::ZERO,
                    radius: -1.0
                },
                None
            )
            .is_err()
        );
        assert!(
            vertices_in_region(
                &m,
                big,
                Some(NormalCone {
                    direction: DVec3::ZERO,
                    max_angle: 1.0
                })
            )
            .is_err()
        );
        assert!(
            vertices_in_region(
                &m,
                big,
                Some(NormalCone {
                    direction: DVec3::Z,
                    max_angle: 4.0
                })
            )
            .is_err()
        );
    }
}
