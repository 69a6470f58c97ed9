//! Truncated mesh files: a copy that ends mid-record (mid-line, mid-number, mid-binary record,
//! missing closing tag) is an error that says where the file ended, in every mesh format.
//!
//! The files are the repository's real meshes (the Bishop 2021 femoral head as OBJ, an OpenSim
//! VTP) and the femoral head written as ASCII/binary STL and ASCII/binary PLY. Every prefix of
//! every file is read; a prefix that cuts a record must be refused with the line (text) or the
//! byte (binary) of the cut, and the only prefixes that may be read are those that end on a
//! record boundary of a format without an end marker (OBJ), with the records they hold.

use paleomech_engine::geometry::TriMesh;
use paleomech_engine::geometry::{FormatError, Location};
use paleomech_engine::geometry::{parse_obj, parse_ply, parse_stl, parse_vtp};

fn repo_file(rel: &str) -> Vec<u8> {
    std::fs::read(format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn femoral_head() -> (Vec<u8>, TriMesh) {
    let bytes = repo_file("tests/data/bishop2021-femoral-head/Femoral_head.obj");
    let mesh = parse_obj(&bytes).unwrap();
    (bytes, mesh)
}

/// The 1-based line a prefix ends on.
fn last_line(prefix: &[u8]) -> usize {
    1 + prefix.iter().filter(|&&b| b == b'\n').count()
}

/// Cut positions: all of them for small files, else every `step`-th plus the last 64.
fn cuts(len: usize, step: usize) -> Vec<usize> {
    let mut c: Vec<usize> = (0..len).step_by(step).collect();
    c.extend(len.saturating_sub(64)..len);
    c
}

/// The error of a prefix, which must be located at a line no later than where the prefix ends.
fn line_error(e: &FormatError, prefix: &[u8], what: &str) {
    match e.location {
        Location::Line(l) => assert!(
            l >= 1 && l <= last_line(prefix),
            "{what}: error at line {l}, but the prefix ends on line {}: {e}",
            last_line(prefix)
        ),
        other => panic!("{what}: expected a line, got {other}: {e}"),
    }
}

#[test]
fn obj_cut_mid_line_names_the_last_line_and_line_cuts_keep_their_records() {
    let (bytes, full) = femoral_head();
    for cut in cuts(bytes.len(), 1) {
        let prefix = &bytes[..cut];
        let tail = &prefix[prefix
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1)..];
        let mid_line = tail.iter().any(|b| !b.is_ascii_whitespace()) && !tail.starts_with(b"#");
        match parse_obj(prefix) {
            Err(e) if mid_line => {
                assert_eq!(
                    e.location,
                    Location::Line(last_line(prefix)),
                    "cut {cut}: {e}"
                );
                assert!(e.message.contains("truncated"), "cut {cut}: {e}");
            }
            Ok(m) if !mid_line => {
                let v_lines = prefix
                    .split(|&b| b == b'\n')
                    .filter(|l| l.starts_with(b"v "))
                    .count();
                assert_eq!(m.vertices.len(), v_lines, "cut {cut}");
                assert_eq!(m.vertices[..], full.vertices[..v_lines], "cut {cut}");
            }
            other => panic!("cut {cut} (mid-line {mid_line}): {other:?}"),
        }
    }
}

/// The case: the femoral head cut inside the coordinate of its 6th vertex, which used to
/// read as 6 points with a shortened last number.
#[test]
fn obj_cut_inside_a_number_is_refused() {
    let (bytes, _) = femoral_head();
    let text = std::str::from_utf8(&bytes).unwrap();
    let sixth = text.match_indices("\nv ").nth(5).unwrap().0 + 1;
    let end = sixth + text[sixth..].find('\n').unwrap();
    let e = parse_obj(&bytes[..end - 2]).unwrap_err();
    assert_eq!(e.location, Location::Line(last_line(&bytes[..end])));
    assert!(parse_obj(&bytes[..=end]).is_ok());
}

fn stl_ascii(m: &TriMesh) -> Vec<u8> {
    let mut s = String::from("solid femoral_head\n");
    for t in &m.triangles {
        s.push_str("facet normal 0 0 0\n outer loop\n");
        for &i in t {
            let v = m.vertices[i as usize];
            s.push_str(&format!("  vertex {} {} {}\n", v.x, v.y, v.z));
        }
        s.push_str(" endloop\nendfacet\n");
    }
    s.push_str("endsolid femoral_head\n");
    s.into_bytes()
}

fn stl_binary(m: &TriMesh) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(m.triangles.len() as u32).to_le_bytes());
    for t in &m.triangles {
        b.extend_from_slice(&[0u8; 12]);
        for &i in t {
            for c in m.vertices[i as usize].to_array() {
                b.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
    }
    b
}

#[test]
fn stl_ascii_cut_anywhere_before_endsolid_is_a_line_error() {
    let (_, m) = femoral_head();
    let bytes = stl_ascii(&m);
    let complete = bytes.len() - b" femoral_head\n".len(); // "endsolid" with no name is complete
    for cut in cuts(complete, 7)
        .into_iter()
        .filter(|&c| c >= b"solid".len())
    {
        let e = parse_stl(&bytes[..cut]).unwrap_err();
        line_error(&e, &bytes[..cut], &format!("ASCII STL cut {cut}"));
    }
    assert_eq!(
        parse_stl(&bytes).unwrap().triangles.len(),
        m.triangles.len()
    );
}

#[test]
fn stl_binary_cut_mid_record_names_the_byte() {
    let (_, m) = femoral_head();
    let bytes = stl_binary(&m);
    for cut in cuts(bytes.len(), 3) {
        let e = parse_stl(&bytes[..cut]).unwrap_err();
        assert!(
            matches!(e.location, Location::Byte(b) if b <= cut),
            "cut {cut}: {e}"
        );
    }
    assert_eq!(
        parse_stl(&bytes).unwrap().vertices.len(),
        3 * m.triangles.len()
    );
}

fn ply(m: &TriMesh, binary: bool) -> Vec<u8> {
    let format = if binary {
        "binary_little_endian"
    } else {
        "ascii"
    };
    let mut b = format!(
        "ply\nformat {format} 1.0\nelement vertex {}\nproperty double x\nproperty double y\n\
         property double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        m.vertices.len(),
        m.triangles.len()
    )
    .into_bytes();
    for v in &m.vertices {
        if binary {
            v.to_array()
                .iter()
                .for_each(|c| b.extend_from_slice(&c.to_le_bytes()));
        } else {
            b.extend_from_slice(format!("{} {} {}\n", v.x, v.y, v.z).as_bytes());
        }
    }
    for t in &m.triangles {
        if binary {
            b.push(3);
            t.iter()
                .for_each(|&i| b.extend_from_slice(&(i as i32).to_le_bytes()));
        } else {
            b.extend_from_slice(format!("3 {} {} {}\n", t[0], t[1], t[2]).as_bytes());
        }
    }
    b
}

#[test]
fn ply_cut_anywhere_is_a_positioned_error() {
    let (_, m) = femoral_head();
    for binary in [false, true] {
        let bytes = ply(&m, binary);
        let read = parse_ply(&bytes).unwrap();
        assert_eq!(
            (read.vertices, read.triangles),
            (m.vertices.clone(), m.triangles.clone())
        );
        for cut in cuts(bytes.len(), 5) {
            let prefix = &bytes[..cut];
            let e = parse_ply(prefix).unwrap_err();
            let in_header = !prefix.windows(10).any(|w| w == b"end_header");
            match (binary && !in_header, e.location) {
                (true, Location::Byte(b)) => assert!(b <= cut, "cut {cut}: {e}"),
                (false, _) => line_error(&e, prefix, &format!("PLY (binary {binary}) cut {cut}")),
                (true, other) => panic!("binary PLY cut {cut}: {other}: {e}"),
            }
        }
    }
}

#[test]
fn vtp_cut_before_its_closing_tag_is_a_line_error() {
    for rel in [
        "tests/data/vtp/pisiform_rvs.vtp",
        "tests/data/vtp/R_d3p3a.vtp",
    ] {
        let bytes = repo_file(rel);
        parse_vtp(&bytes).unwrap();
        let close = bytes.windows(10).rposition(|w| w == b"</VTKFile>").unwrap();
        for cut in cuts(close + 9, if bytes.len() > 10_000 { 997 } else { 3 }) {
            let e = parse_vtp(&bytes[..cut]).unwrap_err();
            line_error(&e, &bytes[..cut], &format!("{rel} cut {cut}"));
        }
    }
}
