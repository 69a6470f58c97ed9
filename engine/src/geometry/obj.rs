//! Wavefront OBJ reader: `v` vertices, `f` faces (polygons fan-triangulated; `v/vt/vn` forms;
//! negative = relative indices), `g`/`o` groups. Texture coordinates, normals, materials and
//! lines are ignored. Every `v` record becomes a vertex (duplicates are kept).

use glam::DVec3;

use super::mesh::TriMesh;
use super::mesh_io::{FormatError, parse_f64, truncated_line_error, unterminated_last_line};

/// Parses OBJ text. Faces after a `g NAME` or `o NAME` line belong to group NAME (a later `g`
/// with the same name appends to it); faces before any group belong to no group. Errors give the
/// 1-based line. A file whose last line has no line break is refused as truncated (OBJ has no
/// end marker, so a line cut inside a number would otherwise be read as a different value).
pub fn parse_obj(bytes: &[u8]) -> Result<TriMesh, FormatError> {
    if let Some(line) = unterminated_last_line(bytes, Some(b'#')) {
        return Err(truncated_line_error("OBJ", line));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        FormatError::line(line, "OBJ file is not valid UTF-8 text")
    })?;
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut groups: Vec<(String, Vec<u32>)> = Vec::new();
    let mut current: Option<usize> = None;
    let mut poly: Vec<u32> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut tokens = line.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let mut c = [0.0; 3];
                for (k, slot) in c.iter_mut().enumerate() {
                    let t = tokens.next().ok_or_else(|| {
                        FormatError::line(line_no, "vertex line needs three coordinates 'v x y z'")
                    })?;
                    *slot = parse_f64(t, line_no, ["x", "y", "z"][k])?;
                }
                vertices.push(DVec3::from_array(c));
            }
            "f" => {
                poly.clear();
                for t in tokens {
                    let idx_text = t.split('/').next().unwrap_or("");
                    let idx: i64 = idx_text
                        .parse()
                        .map_err(|_| FormatError::line(line_no, format!("bad face index '{t}'")))?;
                    let n = vertices.len() as i64;
                    let resolved = if idx > 0 {
                        idx - 1
                    } else if idx < 0 {
                        n + idx
                    } else {
                        return Err(FormatError::line(
                            line_no,
                            "face index 0 is invalid (OBJ indices start at 1)",
                        ));
                    };
                    if resolved < 0 || resolved >= n {
                        return Err(FormatError::line(
                            line_no,
                            format!(
                                "face index {idx} refers to a vertex not yet defined ({n} vertices so far)"
                            ),
                        ));
                    }
                    poly.push(resolved as u32);
                }
                if poly.len() < 3 {
                    return Err(FormatError::line(
                        line_no,
                        format!("face has {} vertices; at least 3 are needed", poly.len()),
                    ));
                }
                for k in 1..poly.len() - 1 {
                    if let Some(g) = current {
                        groups[g].1.push(triangles.len() as u32);
                    }
                    triangles.push([poly[0], poly[k], poly[k + 1]]);
                }
            }
            "g" | "o" => {
                let name = tokens.collect::<Vec<_>>().join(" ");
                if name.is_empty() {
                    current = None;
                } else if let Some(pos) = groups.iter().position(|(n, _)| *n == name) {
                    current = Some(pos);
                } else {
                    groups.push((name, Vec::new()));
                    current = Some(groups.len() - 1);
                }
            }
            _ => {} // vt, vn, vp, l, p, s, usemtl, mtllib, ...: not needed for geometry
        }
    }
    Ok(TriMesh::with_groups(vertices, triangles, groups)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mesh_io::Location;
    use proptest::prelude::*;

    const SAMPLE: &str = "# square and triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
        g base\nf 1/1/1 2//2 3 4\no top part\nv 0 0 1\nf -1 -5 -4\ng base\nf 1 3 5 # comment\n";

    #[test]
    fn parses_polygons_negative_indices_groups() {
        let m = parse_obj(SAMPLE.as_bytes()).unwrap();
        assert_eq!(m.vertices.len(), 5);
        assert_eq!(m.vertices[4], DVec3::Z);
        assert_eq!(
            m.triangles,
            vec![[0, 1, 2], [0, 2, 3], [4, 0, 1], [0, 2, 4]]
        );
        assert_eq!(m.group("base"), Some(&[0u32, 1, 3][..]));
        assert_eq!(m.group("top part"), Some(&[2u32][..]));
    }

    #[test]
    fn femoral_head_keeps_all_495_vertices() {
        let bytes = std::fs::read(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/bishop2021-femoral-head/Femoral_head.obj"
        ))
        .unwrap();
        let m = parse_obj(&bytes).unwrap();
        assert_eq!(m.vertices.len(), 495);
        assert_eq!(m.triangles.len(), 165);
        assert_eq!(m.vertices[0], DVec3::new(7.652, -20.33395, 161.429871));
        let (w, _) = m.weld(0.0).unwrap();
        assert_eq!(w.vertices.len(), 94); // SOURCE.md: 94 unique positions
    }

    #[test]
    fn errors_name_the_line() {
        let cases: [(&str, usize); 6] = [
            ("v 1 2 3\nv 1 x 3\n", 2),
            ("v 1 2 3\nf 1 2 3\n", 2),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 0 1 2\n", 5),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", 4),
            ("v 1e999 0 0\n", 1),
        ];
        for (text, line) in cases {
            let e = parse_obj(text.as_bytes()).unwrap_err();
            assert_eq!(e.location, Location::Line(line), "{text:?}: {e}");
        }
        assert!(parse_obj(b"v 0 0 0\n\xff\xfe").is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn mutated_or_truncated_obj_never_panics(pos in 0usize..400, byte in any::<u8>(), cut in 0usize..400) {
            let mut b = SAMPLE.as_bytes().to_vec();
            let p = pos % b.len();
            b[p] = byte;
            let _ = parse_obj(&b);
            let c = cut % SAMPLE.len();
            let _ = parse_obj(&SAMPLE.as_bytes()[..c]);
        }
    }
}
