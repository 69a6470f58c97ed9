//! Reading bone meshes from files: format dispatch by extension (STL, OBJ, PLY, VTP) and errors
//! that name the file and the line or byte offset of the problem.

use std::fmt;
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::mesh::{MeshError, TriMesh};

/// Where in a file a problem was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line number of a text file.
    Line(usize),
    /// 0-based byte offset of a binary file (or binary section).
    Byte(usize),
    /// The whole file (e.g. an inconsistency found after reading it).
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Byte(b) => write!(f, "byte {b}"),
            Location::File => write!(f, "file"),
        }
    }
}

impl Location {
    /// Whether this location exists in the file `data`: a line between 1 and the number of
    /// lines (a last line without a line break counts), a byte offset not past the end, or the
    /// whole file.
    pub fn lies_within(&self, data: &[u8]) -> bool {
        match *self {
            Location::Line(l) => l >= 1 && l <= 1 + data.iter().filter(|&&b| b == b'\n').count(),
            Location::Byte(b) => b <= data.len(),
            Location::File => true,
        }
    }
}

/// A parse error inside one format reader, before the file name is attached.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{location}: {message}")]
pub struct FormatError {
    /// Where the problem is.
    pub location: Location,
    /// What is wrong and what to do.
    pub message: String,
}

impl FormatError {
    /// Error at a 1-based line.
    pub fn line(line: usize, message: impl Into<String>) -> FormatError {
        FormatError {
            location: Location::Line(line),
            message: message.into(),
        }
    }
    /// Error at a 0-based byte offset.
    pub fn byte(byte: usize, message: impl Into<String>) -> FormatError {
        FormatError {
            location: Location::Byte(byte),
            message: message.into(),
        }
    }
    /// Error about the file as a whole.
    pub fn file(message: impl Into<String>) -> FormatError {
        FormatError {
            location: Location::File,
            message: message.into(),
        }
    }
}

impl From<MeshError> for FormatError {
    fn from(e: MeshError) -> FormatError {
        FormatError::file(e.to_string())
    }
}

/// Mesh file formats understood by [`read_mesh`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, ASCII or binary.
    Stl,
    /// Wavefront OBJ.
    Obj,
    /// Stanford PLY, ASCII or binary.
    Ply,
    /// VTK XML PolyData (`.vtp`, OpenSim geometry).
    Vtp,
}

impl MeshFormat {
    /// Format from a file extension (case-insensitive: stl, obj, ply, vtp), or `None`.
    pub fn from_extension(ext: &str) -> Option<MeshFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "stl" => Some(MeshFormat::Stl),
            "obj" => Some(MeshFormat::Obj),
            "ply" => Some(MeshFormat::Ply),
            "vtp" => Some(MeshFormat::Vtp),
            _ => None,
        }
    }
}

/// Errors from [`read_mesh`] / [`parse_mesh`]; each names the file.
#[derive(Debug, Error)]
pub enum MeshIoError {
    /// The file could not be read.
    #[error("cannot read mesh file {path}: {source}")]
    Io {
        /// File path.
        path: PathBuf,
        /// OS error.
        source: std::io::Error,
    },
    /// The extension is not one of stl, obj, ply, vtp.
    #[error(
        "mesh file {path} has an unsupported extension '{extension}'; use .stl, .obj, .ply or .vtp"
    )]
    UnsupportedExtension {
        /// File path.
        path: PathBuf,
        /// The extension found (may be empty).
        extension: String,
    },
    /// The contents are malformed.
    #[error("mesh file {path}, {error}")]
    Format {
        /// File path (or the name given to [`parse_mesh`]).
        path: PathBuf,
        /// What and where.
        #[source]
        error: FormatError,
    },
}

/// Reads a triangle mesh from `path`, choosing the reader by extension. Coordinates are returned
/// in the file's unit (see `LengthUnit` to convert); every vertex record is kept (no merging);
/// polygons are fan-triangulated.
pub fn read_mesh(path: &Path) -> Result<TriMesh, MeshIoError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_string();
    let Some(format) = MeshFormat::from_extension(&extension) else {
        return Err(MeshIoError::UnsupportedExtension {
            path: path.to_path_buf(),
            extension,
        });
    };
    let bytes = std::fs::read(path).map_err(|source| MeshIoError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_mesh(&bytes, format, path)
}

/// Parses the bytes of a mesh file of a known format; `name` is used in error messages.
pub fn parse_mesh(bytes: &[u8], format: MeshFormat, name: &Path) -> Result<TriMesh, MeshIoError> {
    let result = match format {
        MeshFormat::Stl => super::stl::parse_stl(bytes),
        MeshFormat::Obj => super::obj::parse_obj(bytes),
        MeshFormat::Ply => super::ply::parse_ply(bytes),
        MeshFormat::Vtp => super::vtp::parse_vtp(bytes),
    };
    result.map_err(|error| MeshIoError::Format {
        path: name.to_path_buf(),
        error,
    })
}

/// The 1-based number of the last line of `bytes` when that line is not terminated by a line
/// break and holds something other than whitespace, i.e. when a line-oriented text file (OBJ,
/// ASCII PLY, motions) ends in the middle of a line, the usual sign of a truncated copy or
/// download. `None` when the file ends with `\n`, with whitespace only after the last one, or with
/// a comment line beginning with `comment` (a comment holds no data, and some exporters end the
/// file with one, e.g. OBJ's `# End of File`).
///
/// Line-oriented formats have no end marker, so a record cut inside a number (`v 1 2 3.25` cut to
/// `v 1 2 3.2`) would otherwise be read as a smaller, valid value.
pub fn unterminated_last_line(bytes: &[u8], comment: Option<u8>) -> Option<usize> {
    let last_break = bytes.iter().rposition(|&b| b == b'\n');
    let tail = &bytes[last_break.map_or(0, |p| p + 1)..];
    let first = tail.iter().position(|b| !b.is_ascii_whitespace())?;
    if comment == Some(tail[first]) {
        return None;
    }
    Some(1 + bytes.iter().filter(|&&b| b == b'\n').count())
}

/// The error for a text file of `format` whose last line (`line`, 1-based) has no line break.
pub(crate) fn truncated_line_error(format: &str, line: usize) -> FormatError {
    FormatError::line(
        line,
        format!(
            "the {format} file ends in the middle of line {line} (no line break after it): it looks \
             truncated, so its last record may be cut short; copy or export the file again, or end \
             the line with a line break if it is complete"
        ),
    )
}

/// Parses one decimal number token (f64), for the text readers.
pub(crate) fn parse_f64(token: &str, line: usize, what: &str) -> Result<f64, FormatError> {
    let v: f64 = token.parse().map_err(|_| {
        FormatError::line(
            line,
            format!("expected a number for {what}, found '{token}'"),
        )
    })?;
    if !v.is_finite() {
        return Err(FormatError::line(
            line,
            format!("{what} is not finite ('{token}')"),
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dispatch_by_extension_and_error_names_file() {
        assert_eq!(MeshFormat::from_extension("STL"), Some(MeshFormat::Stl));
        assert_eq!(MeshFormat::from_extension("vtp"), Some(MeshFormat::Vtp));
        assert_eq!(MeshFormat::from_extension("3ds"), None);
        let e = read_mesh(Path::new("bone.3ds")).unwrap_err();
        assert!(e.to_string().contains("bone.3ds"), "{e}");
        let e = read_mesh(Path::new("/nonexistent/dir/bone.obj")).unwrap_err();
        assert!(matches!(e, MeshIoError::Io { .. }));
        let e = parse_mesh(b"v 1 2\n", MeshFormat::Obj, Path::new("x.obj")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("x.obj") && msg.contains("line 1"), "{msg}");
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/bishop2021-femoral-head/Femoral_head.obj"
        );
        let m = read_mesh(Path::new(path)).unwrap();
        assert_eq!((m.vertices.len(), m.triangles.len()), (495, 165));
    }
}
