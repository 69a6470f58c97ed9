//! VTK XML PolyData (`.vtp`) reader, the bone-mesh format of OpenSim models.
//!
//! Supported: `DataArray` with `format="ascii"`, `format="binary"` (inline base64) and
//! `format="appended"` (`<AppendedData encoding="raw">` or `"base64"`), each with or without
//! `compressor="vtkZLibDataCompressor"` (block header: number of blocks, block size, last block
//! size, compressed sizes), `header_type` UInt32 or UInt64, `byte_order` Little/BigEndian, value
//! types Int8…UInt64, Float32/Float64. `Points` become vertices; `Polys` are fan-triangulated and
//! `Strips` split into triangles; `Verts`/`Lines` and point data (normals) are ignored. Several
//! `Piece`s are concatenated. A compressor declared for ASCII arrays (as in most OpenSim files) is
//! irrelevant and ignored.

use std::io::Read;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as B64;
use glam::DVec3;

use super::mesh::TriMesh;
use super::mesh_io::FormatError;
use super::scalar::{ScalarType as ValueType, le_or_be};

/// A `DataArray` value type by its VTK name (`Int8`/`Char`, `UInt8`, … `Float64`).
fn vtk_type(s: &str) -> Option<ValueType> {
    Some(match s {
        "Int8" | "Char" => ValueType::I8,
        "UInt8" => ValueType::U8,
        "Int16" => ValueType::I16,
        "UInt16" => ValueType::U16,
        "Int32" => ValueType::I32,
        "UInt32" => ValueType::U32,
        "Int64" => ValueType::I64,
        "UInt64" => ValueType::U64,
        "Float32" => ValueType::F32,
        "Float64" => ValueType::F64,
        _ => return None,
    })
}

/// Why the bytes of a binary or appended `DataArray` cannot be decoded (located by the caller).
#[derive(Debug, thiserror::Error)]
enum BinaryError {
    #[error("invalid base64 data: {0}")]
    Base64(#[from] base64::DecodeError),
    /// Fewer bytes than the header or the data needs: what is short.
    #[error("{0}")]
    Short(&'static str),
    #[error("compression header declares {0} blocks, more than the data could hold")]
    BlockCount(u64),
    #[error("compressed block size too large")]
    BlockSize,
    #[error(
        "compressed block {block} needs {size} bytes at {at}, but only {present} are present (truncated?)"
    )]
    BlockMissing {
        block: usize,
        size: usize,
        at: usize,
        present: usize,
    },
    #[error(
        "block {block} claims {expect} uncompressed bytes from {size} compressed: corrupt header"
    )]
    BlockExpansion {
        block: usize,
        expect: u64,
        size: usize,
    },
    #[error("zlib block {block} cannot be inflated: {source}")]
    Inflate {
        block: usize,
        source: std::io::Error,
    },
    #[error("zlib block {block} inflates to {got} bytes, header says {expect}")]
    InflatedSize {
        block: usize,
        got: usize,
        expect: u64,
    },
    #[error("header says {declared} bytes, only {present} present")]
    Payload { declared: usize, present: usize },
    #[error("binary data has {bytes} bytes, not a multiple of the value size {size}")]
    ValueSize { bytes: usize, size: usize },
    #[error("array is 'appended' but the file has no <AppendedData> section")]
    NoAppendedData,
    #[error("offset {0} is past the end of the appended data")]
    Offset(usize),
}

/// File-level settings that binary arrays need.
struct Ctx<'a> {
    big_endian: bool,
    header_size: usize,
    zlib: bool,
    compressor: Option<String>,
    /// Bytes after the '_' of `<AppendedData>`, and whether they are base64 text.
    appended: Option<(&'a [u8], bool)>,
    /// Byte offset of the appended data in the file (for error messages).
    appended_offset: usize,
}

fn read_uint(bytes: &[u8], big: bool) -> u64 {
    u64::from_le_bytes(le_or_be(bytes, big))
}

fn decode_values(data: &[u8], ty: ValueType, big: bool) -> Result<Vec<f64>, BinaryError> {
    let n = ty.size();
    if !data.len().is_multiple_of(n) {
        return Err(BinaryError::ValueSize {
            bytes: data.len(),
            size: n,
        });
    }
    Ok(data.chunks_exact(n).map(|c| ty.decode(c, big)).collect())
}

fn b64(text: &[u8]) -> Result<Vec<u8>, BinaryError> {
    Ok(B64.decode(text)?)
}

fn b64_len(bytes: usize) -> usize {
    bytes.div_ceil(3) * 4
}

impl Ctx<'_> {
    /// Parsed compression header: (block size, last block size, compressed sizes).
    fn parse_zlib_header(&self, h: &[u8]) -> Result<(u64, u64, Vec<u64>), BinaryError> {
        let s = self.header_size;
        let word = |i: usize| -> Result<u64, BinaryError> {
            h.get(i * s..(i + 1) * s)
                .map(|b| read_uint(b, self.big_endian))
                .ok_or(BinaryError::Short("compression header is truncated"))
        };
        let nblocks = word(0)? as usize;
        let block = word(1)?;
        let last = word(2)?;
        let mut sizes = Vec::new();
        for i in 0..nblocks {
            sizes.push(word(3 + i)?);
        }
        Ok((block, last, sizes))
    }

    /// Number of blocks from the first header word, bounded by `limit` so a corrupt count cannot
    /// demand a huge header.
    fn nblocks(&self, first: &[u8], limit: usize) -> Result<usize, BinaryError> {
        let w = first
            .get(..self.header_size)
            .ok_or(BinaryError::Short("compression header is truncated"))?;
        let n = read_uint(w, self.big_endian);
        if n as u128 > limit as u128 {
            return Err(BinaryError::BlockCount(n));
        }
        Ok(n as usize)
    }

    /// Inflates zlib blocks described by the header from `data` (which must hold exactly the
    /// compressed bytes, possibly followed by more).
    fn inflate(&self, header: &[u8], data: &[u8]) -> Result<Vec<u8>, BinaryError> {
        let (block, last, sizes) = self.parse_zlib_header(header)?;
        let mut out = Vec::new();
        let mut pos = 0usize;
        for (i, &c) in sizes.iter().enumerate() {
            let c = usize::try_from(c).map_err(|_| BinaryError::BlockSize)?;
            let Some(chunk) = pos.checked_add(c).and_then(|end| data.get(pos..end)) else {
                return Err(BinaryError::BlockMissing {
                    block: i,
                    size: c,
                    at: pos,
                    present: data.len(),
                });
            };
            pos += c;
            let expect = if i + 1 == sizes.len() && last != 0 {
                last
            } else {
                block
            };
            // zlib cannot expand more than ~1032:1, which bounds memory for corrupt headers.
            let bound = 1032 * c as u64 + 1024;
            if expect > bound {
                return Err(BinaryError::BlockExpansion {
                    block: i,
                    expect,
                    size: c,
                });
            }
            let before = out.len();
            flate2::read::ZlibDecoder::new(chunk)
                .take(expect + 1)
                .read_to_end(&mut out)
                .map_err(|source| BinaryError::Inflate { block: i, source })?;
            if (out.len() - before) as u64 != expect {
                return Err(BinaryError::InflatedSize {
                    block: i,
                    got: out.len() - before,
                    expect,
                });
            }
        }
        Ok(out)
    }

    /// Size in bytes of the (decoded) header of the base64 array `text`: one header word, or
    /// with zlib 3 + the number of blocks words; `short` says what is truncated.
    fn b64_header_bytes(&self, text: &[u8], short: &'static str) -> Result<usize, BinaryError> {
        let s = self.header_size;
        if !self.zlib {
            return Ok(s);
        }
        let first = b64(text.get(..b64_len(s)).ok_or(BinaryError::Short(short))?)?;
        Ok(s * (3 + self.nblocks(&first, text.len())?))
    }

    /// Decodes the bytes of a `format="binary"` array from its base64 text.
    fn inline_binary(&self, text: &[u8]) -> Result<Vec<u8>, BinaryError> {
        let s = self.header_size;
        let header_bytes = self.b64_header_bytes(text, "binary data too short")?;
        let pchars = b64_len(header_bytes);
        let prefix = text
            .get(..pchars)
            .ok_or(BinaryError::Short("binary data shorter than its header"))?;
        let header = b64(prefix)?;
        let separate = header_bytes % 3 == 0 || prefix.last() == Some(&b'=');
        let (header, payload) = if separate {
            (header, b64(&text[pchars..])?)
        } else {
            let all = b64(text)?;
            if all.len() < header_bytes {
                return Err(BinaryError::Short("binary data shorter than its header"));
            }
            (all[..header_bytes].to_vec(), all[header_bytes..].to_vec())
        };
        if header.len() < header_bytes {
            return Err(BinaryError::Short("binary data shorter than its header"));
        }
        if self.zlib {
            self.inflate(&header, &payload)
        } else {
            let n = read_uint(&header[..s], self.big_endian);
            let n = usize::try_from(n).map_err(|_| BinaryError::Short("data size too large"))?;
            payload
                .get(..n)
                .map(|d| d.to_vec())
                .ok_or(BinaryError::Payload {
                    declared: n,
                    present: payload.len(),
                })
        }
    }

    /// Decodes the bytes of a `format="appended"` array at `offset`.
    fn appended(&self, offset: usize) -> Result<Vec<u8>, BinaryError> {
        let Some((data, is_b64)) = self.appended else {
            return Err(BinaryError::NoAppendedData);
        };
        let rest = data.get(offset..).ok_or(BinaryError::Offset(offset))?;
        let s = self.header_size;
        if is_b64 {
            let header_bytes = self.b64_header_bytes(rest, "appended data truncated")?;
            let hchars = b64_len(header_bytes);
            let header = b64(rest
                .get(..hchars)
                .ok_or(BinaryError::Short("appended data truncated"))?)?;
            if header.len() < header_bytes {
                return Err(BinaryError::Short("appended header truncated"));
            }
            let payload_bytes = if self.zlib {
                let (_, _, sizes) = self.parse_zlib_header(&header)?;
                sizes.iter().fold(0u64, |a, &b| a.saturating_add(b))
            } else {
                read_uint(&header[..s], self.big_endian)
            };
            let pchars = usize::try_from(payload_bytes)
                .ok()
                .and_then(|p| b64_len(p).checked_add(hchars))
                .ok_or(BinaryError::Short("appended data size too large"))?;
            let payload = b64(rest
                .get(hchars..pchars)
                .ok_or(BinaryError::Short("appended data truncated"))?)?;
            if self.zlib {
                self.inflate(&header, &payload)
            } else {
                Ok(payload)
            }
        } else {
            let header_bytes = if self.zlib {
                s * (3 + self.nblocks(rest, rest.len())?)
            } else {
                s
            };
            let header = rest
                .get(..header_bytes)
                .ok_or(BinaryError::Short("appended header truncated"))?;
            let payload = &rest[header_bytes..];
            if self.zlib {
                self.inflate(header, payload)
            } else {
                let n = usize::try_from(read_uint(&header[..s], self.big_endian))
                    .map_err(|_| BinaryError::Short("data size too large"))?;
                payload
                    .get(..n)
                    .map(|d| d.to_vec())
                    .ok_or(BinaryError::Payload {
                        declared: n,
                        present: payload.len(),
                    })
            }
        }
    }
}

fn line_of(doc: &roxmltree::Document, pos: usize) -> usize {
    doc.text_pos_at(pos).row as usize
}

/// Reads a DataArray node into f64 values.
fn read_array(
    doc: &roxmltree::Document,
    node: roxmltree::Node,
    ctx: &Ctx,
) -> Result<Vec<f64>, FormatError> {
    let line = line_of(doc, node.range().start);
    let err = |m: String| FormatError::line(line, m);
    let ty_name = node.attribute("type").unwrap_or("");
    let ty =
        vtk_type(ty_name).ok_or_else(|| err(format!("DataArray has unknown type '{ty_name}'")))?;
    let format = node.attribute("format").unwrap_or("ascii");
    if format != "ascii" && ctx.compressor.is_some() && !ctx.zlib {
        return Err(err(format!(
            "compressor '{}' is not supported; re-save the file uncompressed or with vtkZLibDataCompressor",
            ctx.compressor.as_deref().unwrap_or("")
        )));
    }
    let values = match format {
        "ascii" => {
            let mut out = Vec::new();
            for child in node.children().filter(|c| c.is_text()) {
                let first = line_of(doc, child.range().start);
                // Lines are counted in the file as written: the decoded text has XML's newline
                // normalisation (a lone '\r' becomes '\n') and entities expanded, so it is used
                // only when the source holds references or CDATA, with the node's first line.
                let raw = &doc.input_text()[child.range()];
                let decoded = child.text().unwrap_or("");
                let verbatim = !raw.contains('&') && !raw.contains("<![CDATA[");
                let (text, step) = if verbatim { (raw, 1) } else { (decoded, 0) };
                for (k, tline) in text.split('\n').enumerate() {
                    let l = first + k * step;
                    for tok in tline.split_whitespace() {
                        let v: f64 = tok.parse().map_err(|_| {
                            FormatError::line(l, format!("expected a number, found '{tok}'"))
                        })?;
                        if !v.is_finite() {
                            return Err(FormatError::line(
                                l,
                                format!("value '{tok}' is not finite"),
                            ));
                        }
                        out.push(v);
                    }
                }
            }
            return Ok(out);
        }
        "binary" => {
            let text: Vec<u8> = node
                .children()
                .filter(|c| c.is_text())
                .flat_map(|c| c.text().unwrap_or("").bytes())
                .filter(|b| !b.is_ascii_whitespace())
                .collect();
            ctx.inline_binary(&text).map_err(|e| err(e.to_string()))?
        }
        "appended" => {
            let offset: usize = node
                .attribute("offset")
                .and_then(|o| o.trim().parse().ok())
                .ok_or_else(|| err("appended DataArray has no valid 'offset'".into()))?;
            ctx.appended(offset).map_err(|m| match m {
                // The offset points nowhere in the file: the fault is the declaration's.
                BinaryError::Offset(_) => FormatError::line(
                    line,
                    format!("appended DataArray: {m}; check its 'offset' attribute"),
                ),
                _ => FormatError::byte(
                    ctx.appended_offset + offset,
                    format!("appended DataArray declared at line {line}: {m}"),
                ),
            })?
        }
        other => return Err(err(format!("unknown DataArray format '{other}'"))),
    };
    let values = decode_values(&values, ty, ctx.big_endian).map_err(|e| err(e.to_string()))?;
    if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
        return Err(err(format!("value {bad} of the array is not finite")));
    }
    Ok(values)
}

fn find_array<'a, 'b>(
    parent: roxmltree::Node<'a, 'b>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'b>> {
    parent
        .children()
        .find(|c| c.has_tag_name("DataArray") && c.attribute("Name") == Some(name))
}

fn to_index(v: f64, line: usize) -> Result<i64, FormatError> {
    if v.fract() != 0.0 || v < 0.0 || v > u32::MAX as f64 {
        return Err(FormatError::line(line, format!("invalid index value {v}")));
    }
    Ok(v as i64)
}

/// Cells of a Polys/Strips node as vertex lists (global indices).
fn read_cells(
    doc: &roxmltree::Document,
    node: roxmltree::Node,
    ctx: &Ctx,
    n_cells: usize,
) -> Result<Vec<Vec<u32>>, FormatError> {
    let line = line_of(doc, node.range().start);
    let conn_node = find_array(node, "connectivity")
        .ok_or_else(|| FormatError::line(line, "cell section has no 'connectivity' DataArray"))?;
    let off_node = find_array(node, "offsets")
        .ok_or_else(|| FormatError::line(line, "cell section has no 'offsets' DataArray"))?;
    let conn = read_array(doc, conn_node, ctx)?
        .into_iter()
        .map(|v| to_index(v, line))
        .collect::<Result<Vec<_>, _>>()?;
    let mut offsets = read_array(doc, off_node, ctx)?
        .into_iter()
        .map(|v| to_index(v, line))
        .collect::<Result<Vec<_>, _>>()?;
    if n_cells.checked_add(1) == Some(offsets.len()) && offsets.first() == Some(&0) {
        offsets.remove(0); // VTK ≥ 9 style with a leading 0
    }
    if offsets.len() != n_cells {
        return Err(FormatError::line(
            line,
            format!("{} offsets for {n_cells} cells", offsets.len()),
        ));
    }
    let mut cells = Vec::with_capacity(n_cells);
    let mut start = 0usize;
    for (i, &end) in offsets.iter().enumerate() {
        let end = end as usize;
        if end < start || end > conn.len() {
            return Err(FormatError::line(
                line,
                format!(
                    "cell {i}: offset {end} is not between {start} and the connectivity length {}",
                    conn.len()
                ),
            ));
        }
        cells.push(conn[start..end].iter().map(|&v| v as u32).collect());
        start = end;
    }
    Ok(cells)
}

/// Parses a `.vtp` file. Errors give the XML line, or the byte offset inside appended data.
pub fn parse_vtp(bytes: &[u8]) -> Result<TriMesh, FormatError> {
    // Raw appended data is not XML text: cut it out before parsing the XML.
    let mut xml_bytes: Vec<u8> = bytes.to_vec();
    let mut appended: Option<(&[u8], bool)> = None;
    let mut appended_offset = 0;
    let tag = b"<AppendedData";
    if let Some(start) = bytes.windows(tag.len()).position(|w| w == tag) {
        let gt = bytes[start..]
            .iter()
            .position(|&b| b == b'>')
            .map(|p| start + p)
            .ok_or_else(|| FormatError::byte(start, "unterminated <AppendedData> tag"))?;
        let tag_text = String::from_utf8_lossy(&bytes[start..gt]);
        let is_b64 = !tag_text.contains("\"raw\"");
        let us = bytes[gt..]
            .iter()
            .position(|&b| b == b'_')
            .map(|p| gt + p + 1)
            .ok_or_else(|| FormatError::byte(gt, "appended data does not start with '_'"))?;
        let close = b"</AppendedData>";
        let end = bytes
            .windows(close.len())
            .rposition(|w| w == close)
            .filter(|&e| e >= us)
            .ok_or_else(|| {
                FormatError::byte(
                    us,
                    "no </AppendedData> after the appended data (truncated?)",
                )
            })?;
        let mut data = &bytes[us..end];
        if is_b64 {
            while let Some((last, rest)) = data.split_last() {
                if last.is_ascii_whitespace() {
                    data = rest;
                } else {
                    break;
                }
            }
        }
        appended = Some((data, is_b64));
        appended_offset = us;
        xml_bytes = bytes[..start].to_vec();
        xml_bytes.extend_from_slice(&bytes[end + close.len()..]);
    }
    let text = std::str::from_utf8(&xml_bytes).map_err(|e| {
        let line = 1 + xml_bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        FormatError::line(line, "VTP XML is not valid UTF-8")
    })?;
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| FormatError::line(e.pos().row as usize, format!("invalid XML: {e}")))?;
    let root = doc.root_element();
    if !root.has_tag_name("VTKFile") || root.attribute("type") != Some("PolyData") {
        return Err(FormatError::line(
            1,
            "not a VTK PolyData file (<VTKFile type=\"PolyData\">)",
        ));
    }
    let header_size = match root.attribute("header_type").unwrap_or("UInt32") {
        "UInt32" => 4,
        "UInt64" => 8,
        other => {
            return Err(FormatError::line(
                line_of(&doc, root.range().start),
                format!("unsupported header_type '{other}'"),
            ));
        }
    };
    let compressor = root.attribute("compressor").map(str::to_string);
    let ctx = Ctx {
        big_endian: root.attribute("byte_order") == Some("BigEndian"),
        header_size,
        zlib: compressor.as_deref() == Some("vtkZLibDataCompressor"),
        compressor,
        appended,
        appended_offset,
    };
    let poly = root
        .children()
        .find(|c| c.has_tag_name("PolyData"))
        .ok_or_else(|| FormatError::line(1, "no <PolyData> element"))?;
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut n_pieces = 0;
    for piece in poly.children().filter(|c| c.has_tag_name("Piece")) {
        n_pieces += 1;
        let line = line_of(&doc, piece.range().start);
        let count = |name: &str| -> Result<usize, FormatError> {
            piece
                .attribute(name)
                .unwrap_or("0")
                .trim()
                .parse()
                .map_err(|_| {
                    FormatError::line(line, format!("Piece attribute {name} is not a count"))
                })
        };
        let n_points = count("NumberOfPoints")?;
        let base = vertices.len();
        let pts_node = piece
            .children()
            .find(|c| c.has_tag_name("Points"))
            .and_then(|p| p.children().find(|c| c.has_tag_name("DataArray")))
            .ok_or_else(|| FormatError::line(line, "Piece has no <Points><DataArray>"))?;
        let ncomp = pts_node.attribute("NumberOfComponents").unwrap_or("3");
        if ncomp.trim() != "3" {
            return Err(FormatError::line(
                line_of(&doc, pts_node.range().start),
                format!("Points must have 3 components, found {ncomp}"),
            ));
        }
        let pts = read_array(&doc, pts_node, &ctx)?;
        if n_points.checked_mul(3) != Some(pts.len()) {
            return Err(FormatError::line(
                line_of(&doc, pts_node.range().start),
                format!(
                    "Points has {} values, but NumberOfPoints={n_points} needs 3 per point",
                    pts.len(),
                ),
            ));
        }
        vertices.extend(pts.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])));
        let check = |cell: &[u32], l: usize| -> Result<Vec<u32>, FormatError> {
            cell.iter()
                .map(|&i| {
                    if (i as usize) < n_points {
                        Ok(i + base as u32)
                    } else {
                        Err(FormatError::line(
                            l,
                            format!(
                                "cell refers to point {i}, but the piece has {n_points} points"
                            ),
                        ))
                    }
                })
                .collect()
        };
        if let Some(polys) = piece.children().find(|c| c.has_tag_name("Polys")) {
            let l = line_of(&doc, polys.range().start);
            for cell in read_cells(&doc, polys, &ctx, count("NumberOfPolys")?)? {
                let c = check(&cell, l)?;
                if c.len() < 3 {
                    return Err(FormatError::line(
                        l,
                        format!("polygon with {} points", c.len()),
                    ));
                }
                for k in 1..c.len() - 1 {
                    triangles.push([c[0], c[k], c[k + 1]]);
                }
            }
        }
        if let Some(strips) = piece.children().find(|c| c.has_tag_name("Strips")) {
            let l = line_of(&doc, strips.range().start);
            for cell in read_cells(&doc, strips, &ctx, count("NumberOfStrips")?)? {
                let c = check(&cell, l)?;
                for k in 0..c.len().saturating_sub(2) {
                    if k % 2 == 0 {
                        triangles.push([c[k], c[k + 1], c[k + 2]]);
                    } else {
                        triangles.push([c[k + 1], c[k], c[k + 2]]);
                    }
                }
            }
        }
    }
    if n_pieces == 0 {
        return Err(FormatError::line(1, "PolyData has no <Piece>"));
    }
    Ok(TriMesh::new(vertices, triangles)?)
}

#[cfg(test)]
#[path = "vtp_tests.rs"]
mod tests;
