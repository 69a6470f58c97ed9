//! Scene errors: every problem with the file, line and column of the script call that caused it,
//! printable as plain `file:line:column: message` lines or as a miette report with the source.

use std::path::PathBuf;

use miette::{Diagnostic, LabeledSpan, NamedSource, SourceCode};

use crate::model::SourcePos;

/// One problem in a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneProblem {
    /// What is wrong, as printed after `file:line:column: `.
    pub message: String,
    /// The script call that caused it; `None` when no position is known.
    pub at: Option<SourcePos>,
}

/// A scene that could not be loaded: its file, source text and every problem found.
#[derive(Debug)]
pub struct SceneError {
    inner: Box<Inner>,
}

#[derive(Debug)]
struct Inner {
    file: PathBuf,
    problems: Vec<SceneProblem>,
    source: NamedSource<String>,
    text: String,
}

impl SceneError {
    /// Creates an error for `file` (with its source text) from a list of problems.
    pub fn new(file: PathBuf, text: String, problems: Vec<SceneProblem>) -> SceneError {
        let source = NamedSource::new(file.display().to_string(), text.clone());
        SceneError {
            inner: Box::new(Inner {
                file,
                problems,
                source,
                text,
            }),
        }
    }

    /// The scene script file.
    pub fn file(&self) -> &std::path::Path {
        &self.inner.file
    }

    /// Every problem found, in script order.
    pub fn problems(&self) -> &[SceneProblem] {
        &self.inner.problems
    }

    /// An error that is not tied to a script position (unreadable file, …).
    pub fn plain(file: PathBuf, message: String) -> SceneError {
        SceneError::new(
            file,
            String::new(),
            vec![SceneProblem { message, at: None }],
        )
    }

    fn offset(&self, at: SourcePos) -> usize {
        let mut offset = 0;
        for (i, line) in self.inner.text.split_inclusive('\n').enumerate() {
            if i + 1 == at.line {
                return offset + (at.column.saturating_sub(1)).min(line.len());
            }
            offset += line.len();
        }
        offset.min(self.inner.text.len())
    }
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.inner.problems.len();
        writeln!(
            f,
            "scene {} has {n} problem{}:",
            self.inner.file.display(),
            if n == 1 { "" } else { "s" }
        )?;
        for p in &self.inner.problems {
            match p.at {
                Some(at) => writeln!(
                    f,
                    "  {}:{}:{}: {}",
                    self.inner.file.display(),
                    at.line,
                    at.column,
                    p.message
                )?,
                None => writeln!(f, "  {}: {}", self.inner.file.display(), p.message)?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

impl Diagnostic for SceneError {
    fn code<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        Some(Box::new("paleomech::scene"))
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        if self.inner.text.is_empty() {
            None
        } else {
            Some(&self.inner.source)
        }
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        if self.inner.text.is_empty() {
            return None;
        }
        Some(Box::new(self.inner.problems.iter().filter_map(|p| {
            p.at.map(|at| LabeledSpan::new(Some(p.message.clone()), self.offset(at), 1))
        })))
    }
}
