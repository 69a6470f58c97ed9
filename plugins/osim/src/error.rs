//! Errors and warnings of the OpenSim importer. Every message names the file, the 1-based line and
//! the element path inside the document (`/OpenSimDocument/Model/BodySet/objects/Body[femur_r]`).

use std::fmt;

/// Why an `.osim` file could not be imported.
#[derive(Debug, thiserror::Error)]
pub enum OsimError {
    /// The file could not be read from disk.
    #[error("{file}: cannot read the OpenSim model: {source} (check the path and its permissions)")]
    Io {
        /// The path that could not be read.
        file: String,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("{file}:{line}:{column}: malformed XML: {message} (fix the XML syntax at that place)")]
    Xml {
        /// The file being parsed.
        file: String,
        /// 1-based line of the syntax error.
        line: u32,
        /// 1-based column of the syntax error.
        column: u32,
        /// The XML parser's message.
        message: String,
    },
    /// An element the analysis needs is missing, malformed or of an unsupported kind.
    #[error("{file}:{line}: {element}: {message}")]
    Element {
        /// The file being imported.
        file: String,
        /// 1-based line of the element.
        line: u32,
        /// Element path inside the document.
        element: String,
        /// What is wrong with the element and, where possible, how to fix it.
        message: String,
    },
}

/// How serious a warning is for path analyses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum WarningKind {
    /// An element the importer does not understand; it was skipped.
    Unsupported,
    /// A known element whose content the engine's model does not represent (e.g. muscle curves,
    /// markers, controllers); it was skipped.
    NotImported,
    /// A referenced mesh file was not found.
    MissingMesh,
    /// Anything else worth knowing (e.g. a mesh scale that is not 1).
    Note,
}

/// Something the importer skipped or could not resolve, with where it is in the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportWarning {
    /// How serious the warning is.
    pub kind: WarningKind,
    /// The file the element is in (the model or an included file).
    pub file: String,
    /// 1-based line of the element.
    pub line: u32,
    /// Element path inside the document.
    pub element: String,
    /// The element's tag name (used to group warnings).
    pub tag: String,
    /// What was skipped or not resolved, and why.
    pub message: String,
}

impl fmt::Display for ImportWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: {}: {}",
            self.file, self.line, self.element, self.message
        )
    }
}
