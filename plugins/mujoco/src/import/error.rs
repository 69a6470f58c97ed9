//! Errors of the MJCF import: every one names the file, and where it can, the line and column of
//! the element, and says what to change.

use std::path::PathBuf;

/// Why an MJCF file could not be imported.
#[derive(Debug, thiserror::Error)]
pub enum MjcfImportError {
    /// The file (or an included file) could not be read.
    #[error("cannot read MJCF file {}: {message}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// Something at a known place in a file is wrong (malformed XML, an unknown element, a bad
    /// number, a reference to a missing element, something the engine cannot represent).
    #[error("{file}:{line}:{column}: {message}")]
    At {
        /// The file the element is in (the main file or an included one).
        file: String,
        /// Line, 1-based.
        line: u32,
        /// Column, 1-based.
        column: u32,
        /// What is wrong and what to do.
        message: String,
    },
    /// The imported model does not validate (the engine's messages, joined).
    #[error("{file}: the imported model is not valid: {message}")]
    Invalid {
        /// The main file.
        file: String,
        /// The engine's validation messages.
        message: String,
    },
}
