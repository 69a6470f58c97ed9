//! Stanford PLY reader: ASCII, binary little-endian and binary big-endian; `vertex` elements with
//! `x y z` (other properties skipped), `face` elements with a `vertex_indices`/`vertex_index`
//! list (polygons fan-triangulated) and an optional integer face label property (`label`,
//! `face_label`, `region` or `group`) that becomes a named group per label value.

use glam::DVec3;

use super::mesh::TriMesh;
use super::mesh_io::{FormatError, truncated_line_error, unterminated_last_line};
use super::scalar::ScalarType as Ty;

/// A PLY property type by its PLY name (`char`/`int8`, `uchar`/`uint8`, … `double`/`float64`).
fn ply_type(s: &str) -> Option<Ty> {
    Some(match s {
        "char" | "int8" => Ty::I8,
        "uchar" | "uint8" => Ty::U8,
        "short" | "int16" => Ty::I16,
        "ushort" | "uint16" => Ty::U16,
        "int" | "int32" => Ty::I32,
        "uint" | "uint32" => Ty::U32,
        "float" | "float32" => Ty::F32,
        "double" | "float64" => Ty::F64,
        _ => return None,
    })
}

#[derive(Debug, Clone)]
enum Prop {
    Scalar { name: String, ty: Ty },
    List { name: String, count: Ty, item: Ty },
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Prop>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

/// Source of property values: ASCII tokens (with line numbers) or binary bytes.
enum Reader<'a> {
    Ascii {
        tokens: std::vec::IntoIter<(&'a str, usize)>,
        last_line: usize,
    },
    Binary {
        bytes: &'a [u8],
        pos: usize,
        big: bool,
    },
}

impl Reader<'_> {
    fn read(&mut self, ty: Ty, what: &str) -> Result<f64, FormatError> {
        match self {
            Reader::Ascii { tokens, last_line } => {
                let Some((tok, line)) = tokens.next() else {
                    return Err(FormatError::line(
                        *last_line,
                        format!("file ends while reading {what} (truncated?)"),
                    ));
                };
                *last_line = line;
                let v: f64 = tok.parse().map_err(|_| {
                    FormatError::line(line, format!("expected a number for {what}, found '{tok}'"))
                })?;
                if !v.is_finite() || (ty.is_integer() && v.fract() != 0.0) {
                    return Err(FormatError::line(
                        line,
                        format!("invalid value '{tok}' for {what}"),
                    ));
                }
                Ok(v)
            }
            Reader::Binary { bytes, pos, big } => {
                let n = ty.size();
                let Some(chunk) = bytes.get(*pos..*pos + n) else {
                    return Err(FormatError::byte(
                        *pos,
                        format!("file ends while reading {what} (truncated?)"),
                    ));
                };
                let at = *pos;
                *pos += n;
                let v = ty.decode(chunk, *big);
                if !v.is_finite() {
                    return Err(FormatError::byte(at, format!("{what} is not finite")));
                }
                Ok(v)
            }
        }
    }

    fn location(&self) -> FormatError {
        match self {
            Reader::Ascii { last_line, .. } => FormatError::line(*last_line, ""),
            Reader::Binary { pos, .. } => FormatError::byte(*pos, ""),
        }
    }
}

const LABEL_NAMES: [&str; 4] = ["label", "face_label", "region", "group"];

/// The `end_header` line: (byte where it starts = end of the header text, byte after its line
/// break = start of the body, its 1-based line number), or `None` when no line is `end_header`.
/// Only a whole line counts: the words "end_header" inside a comment do not end the header.
fn find_end_header(bytes: &[u8]) -> Option<(usize, usize, usize)> {
    let mut start = 0;
    let mut line = 1;
    while start < bytes.len() {
        let end = bytes[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |p| start + p);
        if bytes[start..end].trim_ascii() == b"end_header" {
            return Some((start, (end + 1).min(bytes.len()), line));
        }
        start = end + 1;
        line += 1;
    }
    None
}

/// Parses PLY bytes into a mesh. Errors give the header line or, in the body, the line (ASCII) or
/// byte offset (binary).
pub fn parse_ply(bytes: &[u8]) -> Result<TriMesh, FormatError> {
    // --- header ---
    let (header_end, body_start, end_header_line) = find_end_header(bytes)
        .ok_or_else(|| FormatError::line(1, "PLY header has no 'end_header' line"))?;
    let header = std::str::from_utf8(&bytes[..header_end])
        .map_err(|_| FormatError::line(1, "PLY header is not ASCII text"))?;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, raw) in header.lines().enumerate() {
        let line_no = i + 1;
        let t: Vec<&str> = raw.split_whitespace().collect();
        match t.first().copied() {
            None => {}
            Some("ply") if line_no == 1 => {}
            Some(_) if line_no == 1 => {
                return Err(FormatError::line(
                    1,
                    "not a PLY file: first line must be 'ply'",
                ));
            }
            Some("comment") | Some("obj_info") => {}
            Some("format") => {
                encoding = Some(match t.get(1).copied() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Little,
                    Some("binary_big_endian") => Encoding::Big,
                    other => {
                        return Err(FormatError::line(
                            line_no,
                            format!("unknown PLY format {other:?}"),
                        ));
                    }
                })
            }
            Some("element") => {
                let (Some(name), Some(count)) = (t.get(1), t.get(2)) else {
                    return Err(FormatError::line(line_no, "expected 'element NAME COUNT'"));
                };
                let count: usize = count.parse().map_err(|_| {
                    FormatError::line(line_no, format!("bad element count '{count}'"))
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(FormatError::line(
                        line_no,
                        "'property' before any 'element'",
                    ));
                };
                let bad = || FormatError::line(line_no, format!("bad property line '{raw}'"));
                if t.get(1) == Some(&"list") {
                    let count = t.get(2).and_then(|s| ply_type(s)).ok_or_else(bad)?;
                    let item = t.get(3).and_then(|s| ply_type(s)).ok_or_else(bad)?;
                    let name = t.get(4).ok_or_else(bad)?.to_string();
                    if !count.is_integer() {
                        return Err(bad());
                    }
                    el.props.push(Prop::List { name, count, item });
                } else {
                    let ty = t.get(1).and_then(|s| ply_type(s)).ok_or_else(bad)?;
                    let name = t.get(2).ok_or_else(bad)?.to_string();
                    el.props.push(Prop::Scalar { name, ty });
                }
            }
            Some(other) => {
                return Err(FormatError::line(
                    line_no,
                    format!("unknown PLY header keyword '{other}'"),
                ));
            }
        }
    }
    if header.trim().is_empty() {
        return Err(FormatError::line(
            1,
            "not a PLY file: first line must be 'ply'",
        ));
    }
    let encoding = encoding.ok_or_else(|| {
        FormatError::line(
            end_header_line,
            "PLY header has no 'format' line before 'end_header'",
        )
    })?;
    let body = &bytes[body_start..];
    let mut reader = match encoding {
        Encoding::Ascii => {
            let text = std::str::from_utf8(body).map_err(|_| {
                FormatError::line(end_header_line + 1, "ASCII PLY body is not text")
            })?;
            if let Some(n) = unterminated_last_line(body, None) {
                return Err(truncated_line_error("ASCII PLY", end_header_line + n));
            }
            let mut tokens = Vec::new();
            for (i, l) in text.lines().enumerate() {
                for tok in l.split_whitespace() {
                    tokens.push((tok, end_header_line + 1 + i));
                }
            }
            Reader::Ascii {
                tokens: tokens.into_iter(),
                last_line: end_header_line,
            }
        }
        Encoding::Little | Encoding::Big => Reader::Binary {
            bytes,
            pos: body_start,
            big: encoding == Encoding::Big,
        },
    };
    // --- body ---
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut labels: Vec<(i64, Vec<u32>)> = Vec::new();
    let mut have_vertices = false;
    let mut poly: Vec<f64> = Vec::new();
    let cap = |n: usize| n.min(bytes.len());
    for el in &elements {
        match el.name.as_str() {
            "vertex" => {
                let idx: Vec<Option<usize>> = el
                    .props
                    .iter()
                    .map(|p| match p {
                        Prop::Scalar { name, .. } => ["x", "y", "z"].iter().position(|c| c == name),
                        Prop::List { .. } => None,
                    })
                    .collect();
                for c in 0..3 {
                    if !idx.contains(&Some(c)) {
                        return Err(FormatError::file(format!(
                            "PLY vertex element has no '{}' property",
                            ["x", "y", "z"][c]
                        )));
                    }
                }
                vertices.reserve(cap(el.count));
                for _ in 0..el.count {
                    let mut c = [0.0; 3];
                    for (p, slot) in el.props.iter().zip(&idx) {
                        match p {
                            Prop::Scalar { ty, .. } => {
                                let v = reader.read(*ty, "vertex property")?;
                                if let Some(k) = slot {
                                    c[*k] = v;
                                }
                            }
                            Prop::List { count, item, .. } => {
                                let n = reader.read(*count, "list length")?;
                                for _ in 0..n as usize {
                                    reader.read(*item, "list item")?;
                                }
                            }
                        }
                    }
                    vertices.push(DVec3::from_array(c));
                }
                have_vertices = true;
            }
            "face" => {
                if !have_vertices {
                    return Err(FormatError::file(
                        "PLY face element comes before vertex element",
                    ));
                }
                let has_indices = el.props.iter().any(|p| {
                    matches!(p, Prop::List { name, .. } if name == "vertex_indices" || name == "vertex_index")
                });
                if !has_indices {
                    return Err(FormatError::file(
                        "PLY face element has no 'vertex_indices' list property",
                    ));
                }
                triangles.reserve(cap(el.count));
                for f in 0..el.count {
                    let mut label = None;
                    poly.clear();
                    for p in &el.props {
                        match p {
                            Prop::List { name, count, item } => {
                                let n = reader.read(*count, "face vertex count")?;
                                let is_idx = name == "vertex_indices" || name == "vertex_index";
                                for _ in 0..n as usize {
                                    let v = reader.read(*item, "face vertex index")?;
                                    if is_idx {
                                        poly.push(v);
                                    }
                                }
                            }
                            Prop::Scalar { name, ty } => {
                                let v = reader.read(*ty, "face property")?;
                                if LABEL_NAMES.contains(&name.as_str()) && ty.is_integer() {
                                    label = Some(v as i64);
                                }
                            }
                        }
                    }
                    if poly.len() < 3 {
                        let mut e = reader.location();
                        e.message =
                            format!("face {f} has {} vertices; at least 3 needed", poly.len());
                        return Err(e);
                    }
                    let mut ids = Vec::with_capacity(poly.len());
                    for &v in &poly {
                        if v < 0.0 || v as usize >= vertices.len() {
                            let mut e = reader.location();
                            e.message = format!(
                                "face {f} refers to vertex {v}, but there are {} vertices",
                                vertices.len()
                            );
                            return Err(e);
                        }
                        ids.push(v as u32);
                    }
                    for k in 1..ids.len() - 1 {
                        if let Some(l) = label {
                            let t = triangles.len() as u32;
                            match labels.iter_mut().find(|(x, _)| *x == l) {
                                Some((_, list)) => list.push(t),
                                None => labels.push((l, vec![t])),
                            }
                        }
                        triangles.push([ids[0], ids[k], ids[k + 1]]);
                    }
                }
            }
            // An element without properties occupies no bytes: skipping its `count` (which a
            // corrupt header may make astronomically large) must not loop over it.
            _ if el.props.is_empty() => {}
            _ => {
                for _ in 0..el.count {
                    for p in &el.props {
                        match p {
                            Prop::Scalar { ty, .. } => {
                                reader.read(*ty, "property")?;
                            }
                            Prop::List { count, item, .. } => {
                                let n = reader.read(*count, "list length")?;
                                for _ in 0..n as usize {
                                    reader.read(*item, "list item")?;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    if !have_vertices {
        return Err(FormatError::file("PLY file has no vertex element"));
    }
    let groups = labels
        .into_iter()
        .map(|(l, t)| (l.to_string(), t))
        .collect();
    Ok(TriMesh::with_groups(vertices, triangles, groups)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const ASCII: &str = "ply\nformat ascii 1.0\ncomment square\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\nproperty int label\nend_header\n0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2 7\n4 0 2 3 1 9\n";

    fn binary(big: bool) -> Vec<u8> {
        let fmt = if big {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let mut b = format!("ply\nformat {fmt} 1.0\nelement vertex 4\nproperty double x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar uint vertex_indices\nproperty short label\nend_header\n").into_bytes();
        let f32b = |v: f32| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let f64b = |v: f64| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let u32b = |v: u32| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let i16b = |v: i16| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        for [x, y, z] in [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ] {
            b.extend_from_slice(&f64b(x));
            b.extend_from_slice(&f32b(y as f32));
            b.extend_from_slice(&f32b(z as f32));
        }
        b.push(3);
        for i in [0, 1, 2] {
            b.extend_from_slice(&u32b(i));
        }
        b.extend_from_slice(&i16b(7));
        b.push(4);
        for i in [0, 2, 3, 1] {
            b.extend_from_slice(&u32b(i));
        }
        b.extend_from_slice(&i16b(9));
        b
    }

    #[test]
    fn ascii_little_big_agree_with_labels() {
        let a = parse_ply(ASCII.as_bytes()).unwrap();
        assert_eq!(a.vertices[2], DVec3::new(1.0, 1.0, 0.0));
        assert_eq!(a.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 1]]);
        assert_eq!(a.group("7"), Some(&[0u32][..]));
        assert_eq!(a.group("9"), Some(&[1u32, 2][..]));
        assert_eq!(parse_ply(&binary(false)).unwrap(), a);
        assert_eq!(parse_ply(&binary(true)).unwrap(), a);
    }

    #[test]
    fn corrupt_ply_errors() {
        use crate::geometry::mesh_io::Location;
        let e = parse_ply(ASCII.replace("1 1 0 0", "1 x 0 0").as_bytes()).unwrap_err();
        assert_eq!(e.location, Location::Line(15));
        let e = parse_ply(ASCII.replace("3 0 1 2 7", "3 0 1 5 7").as_bytes()).unwrap_err();
        assert!(e.message.contains("vertex 5"), "{e}");
        assert!(parse_ply(ASCII.replace("format ascii", "format foo").as_bytes()).is_err());
        assert!(
            parse_ply(
                ASCII
                    .replace("element vertex 4", "element vertex 4000000000")
                    .as_bytes()
            )
            .is_err()
        );
        let b = binary(false);
        let e = parse_ply(&b[..b.len() - 1]).unwrap_err();
        assert!(matches!(e.location, Location::Byte(_)));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn mutated_ply_never_panics(pos in 0usize..1000, byte in any::<u8>(), cut in 0usize..1000, big in any::<bool>()) {
            let b = binary(big);
            let mut m = b.clone();
            let p = pos % m.len();
            m[p] = byte;
            let _ = parse_ply(&m);
            let c = cut % b.len();
            prop_assert!(parse_ply(&b[..c]).is_err());
            let mut a = ASCII.as_bytes().to_vec();
            let p = pos % a.len();
            a[p] = byte;
            let _ = parse_ply(&a);
            // cutting only the final newline leaves a complete file
            let c = cut % (ASCII.len() - 1);
            prop_assert!(parse_ply(&ASCII.as_bytes()[..c]).is_err());
        }
    }
}
