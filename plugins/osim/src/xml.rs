//! Small helpers over roxmltree shared by the importer: element paths, line numbers, child lookup,
//! and number parsing that refuses NaN and infinities with a positioned error.

use glam::DVec3;
use paleomech_engine::text_position::LineIndex;
use roxmltree::{Document, Node};

use crate::error::{ImportWarning, OsimError, WarningKind};

/// Elements that do not change geometry, kinematics or muscle paths (visualisation, bookkeeping,
/// controls, muscle dynamics the engine's static analyses do not use): skipped without a warning
/// and recorded in the report's `ignored` list (shown by `describe_import_verbose`).
pub const SILENT: &[&str] = &[
    "VisibleObject",
    "ModelVisualPreferences",
    "default_color",
    "display_preference",
    "motion_type",
    "min_control",
    "max_control",
    "appliesForce",
    "credits",
    "publications",
    "force_units",
    "assembly_accuracy",
    "defaults",
    "gravity",
    "FrameGeometry",
    "Appearance",
    "socket_frame",
    "scale_factors",
    "visible",
    "opacity",
    "color",
    "SurfaceProperties",
    "representation",
    "groups",
    "default_speed_value",
    "prescribed_function",
    "prescribed",
    "is_free_to_satisfy_constraints",
];

/// The importer's context: the document, the file name used in messages, the warnings so far.
pub struct Ctx<'a, 'input> {
    pub doc: &'a Document<'input>,
    /// Where the lines of `doc`'s text start ([`LineIndex::new`] of `doc.input_text()`).
    pub lines: LineIndex,
    pub file: String,
    pub warnings: Vec<ImportWarning>,
    /// Elements skipped because they cannot change a result (see [`SILENT`]).
    pub ignored: Vec<ImportWarning>,
}

/// The attribute the 3.x upgrade writes on every element it emits: the element's 1-based line in
/// the original file, so that messages point into the file the user has.
pub const LINE_ATTR: &str = "_osim_line";

/// Separator that stands for `::` in element names (`HuntCrossleyForce::ContactParametersSet`),
/// which XML parsers reject; two characters, so byte positions and line numbers are kept.
const SCOPE_STANDIN: &str = "..";

/// Rewrites `::` in element names (after `<` or `</`) to [`SCOPE_STANDIN`], leaving everything
/// else (text, attribute values, comments' text outside tags) as written. Returns `None` when the
/// text has no such name.
pub fn rewrite_scoped_names(text: &str) -> Option<String> {
    if !text.contains("::") {
        return None;
    }
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    let mut changed = false;
    while i < b.len() {
        if b[i] == b'<' {
            out.push(b'<');
            i += 1;
            if i < b.len() && b[i] == b'/' {
                out.push(b'/');
                i += 1;
            }
            // The element name: up to whitespace, '>', '/'.
            while i < b.len() && !matches!(b[i], b' ' | b'\t' | b'\r' | b'\n' | b'>' | b'/' | b'<')
            {
                if b[i] == b':' && i + 1 < b.len() && b[i + 1] == b':' {
                    out.extend_from_slice(SCOPE_STANDIN.as_bytes());
                    i += 2;
                    changed = true;
                } else {
                    out.push(b[i]);
                    i += 1;
                }
            }
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    if !changed {
        return None;
    }
    // Only ASCII bytes were replaced by ASCII bytes: still valid UTF-8.
    String::from_utf8(out).ok()
}

/// An element name as the user wrote it (`::` restored).
pub fn display_tag(t: &str) -> String {
    t.replace(SCOPE_STANDIN, "::")
}

/// Tag name of an element.
pub fn tag<'a>(n: Node<'a, '_>) -> &'a str {
    n.tag_name().name()
}

/// The element path of `n` from the root: `/OpenSimDocument/Model/BodySet/objects/Body[femur]`
/// (the `name` attribute, when present, in brackets).
pub fn elem_path(n: Node) -> String {
    let mut parts: Vec<String> = n
        .ancestors()
        .filter(|a| a.is_element())
        .map(|a| match a.attribute("name") {
            Some(name) => format!("{}[{}]", display_tag(tag(a)), name),
            None => display_tag(tag(a)),
        })
        .collect();
    parts.reverse();
    format!("/{}", parts.join("/"))
}

/// First element child of `n` with the given tag.
pub fn child<'a, 'i>(n: Node<'a, 'i>, t: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && tag(*c) == t)
}

/// Element children of `n`.
pub fn elements<'a, 'i>(n: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(|c| c.is_element())
}

/// Concatenated text of an element's direct text children, trimmed.
pub fn text(n: Node) -> String {
    let s: String = n
        .children()
        .filter(|c| c.is_text())
        .filter_map(|c| c.text())
        .collect();
    s.trim().to_string()
}

impl<'a, 'input> Ctx<'a, 'input> {
    /// 1-based line of an element.
    pub fn line(&self, n: Node) -> u32 {
        n.ancestors()
            .find_map(|a| a.attribute(LINE_ATTR).and_then(|l| l.parse().ok()))
            .unwrap_or_else(|| self.text_pos(n).0)
    }

    /// 1-based line and column of an element (column 1 for upgraded 3.x elements).
    pub fn position(&self, n: Node) -> (u32, u32) {
        if n.ancestors().any(|a| a.attribute(LINE_ATTR).is_some()) {
            return (self.line(n), 1);
        }
        self.text_pos(n)
    }

    /// 1-based (line, column) of where element `n` starts in `doc`'s text.
    fn text_pos(&self, n: Node) -> (u32, u32) {
        self.lines.position(self.doc.input_text(), n.range().start)
    }

    /// An error at element `n`.
    pub fn err(&self, n: Node, message: impl Into<String>) -> OsimError {
        OsimError::Element {
            file: self.file.clone(),
            line: self.line(n),
            element: elem_path(n),
            message: message.into(),
        }
    }

    /// Records a warning at element `n`.
    pub fn warn(&mut self, kind: WarningKind, n: Node, message: impl Into<String>) {
        let w = self.record(kind, n, message);
        self.warnings.push(w);
    }

    /// Records an element skipped because it cannot change a result (the verbose list).
    pub fn ignore(&mut self, n: Node, message: impl Into<String>) {
        let w = self.record(WarningKind::NotImported, n, message);
        self.ignored.push(w);
    }

    fn record(&self, kind: WarningKind, n: Node, message: impl Into<String>) -> ImportWarning {
        ImportWarning {
            kind,
            file: self.file.clone(),
            line: self.line(n),
            element: elem_path(n),
            tag: display_tag(tag(n)),
            message: message.into(),
        }
    }

    /// Warns about every element child of `n` that is neither in `handled` nor in [`SILENT`]
    /// (matched by tag or, for properties written as `<Type name="property">`, by name):
    /// children in `not_imported` are known but not represented; the rest are not understood.
    /// [`SILENT`] children go to the ignored list.
    pub fn audit(&mut self, n: Node, handled: &[&str], not_imported: &[&str]) {
        self.audit_all(n, handled, &[], not_imported);
    }

    /// [`Ctx::audit`] with `harmless`: further children that go to the ignored list.
    pub fn audit_harmless(&mut self, n: Node, handled: &[&str], harmless: &[&str]) {
        self.audit_all(n, handled, harmless, &[]);
    }

    fn audit_all(&mut self, n: Node, handled: &[&str], harmless: &[&str], not_imported: &[&str]) {
        for c in elements(n) {
            let t = tag(c);
            let name = c.attribute("name").unwrap_or("");
            let is =
                |list: &[&str]| list.contains(&t) || (!name.is_empty() && list.contains(&name));
            if is(handled) {
                continue;
            }
            if is(SILENT) || is(harmless) {
                self.ignore(
                    c,
                    format!(
                        "<{}> does not change geometry, kinematics or muscle paths",
                        display_tag(t)
                    ),
                );
                continue;
            }
            if is(not_imported) {
                self.warn(
                    WarningKind::NotImported,
                    c,
                    format!(
                        "<{t}> is known but not imported (the engine's model does not represent it)"
                    ),
                );
            } else {
                self.warn(
                    WarningKind::Unsupported,
                    c,
                    format!("unsupported element <{}> was ignored", display_tag(t)),
                );
            }
        }
    }

    /// Parses the whitespace-separated numbers of element `n`; NaN, infinities and non-numbers are
    /// errors naming the element and line.
    pub fn numbers(&self, n: Node) -> Result<Vec<f64>, OsimError> {
        let t = text(n);
        t.split_whitespace()
            .map(|s| {
                let v: f64 = s.parse().map_err(|_| {
                    self.err(n, format!("'{s}' is not a number (write a decimal number)"))
                })?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(self.err(
                        n,
                        format!(
                            "'{s}' is not a finite number (NaN and infinities are not allowed here)"
                        ),
                    ))
                }
            })
            .collect()
    }

    /// Exactly `count` numbers from element `n`.
    pub fn fixed_numbers(&self, n: Node, count: usize) -> Result<Vec<f64>, OsimError> {
        let v = self.numbers(n)?;
        if v.len() != count {
            return Err(self.err(
                n,
                format!(
                    "expected {count} number(s), found {} ('{}')",
                    v.len(),
                    text(n)
                ),
            ));
        }
        Ok(v)
    }

    /// Scalar property `t` of `parent`, or `default` when absent (error when absent and no default).
    pub fn scalar(&self, parent: Node, t: &str, default: Option<f64>) -> Result<f64, OsimError> {
        match child(parent, t) {
            Some(c) => Ok(self.fixed_numbers(c, 1)?[0]),
            None => default.ok_or_else(|| self.err(parent, format!("missing property <{t}>"))),
        }
    }

    /// Scalar property that may be ±infinity (controls); NaN is still an error.
    pub fn scalar_or_infinite(
        &self,
        parent: Node,
        t: &str,
        default: f64,
    ) -> Result<f64, OsimError> {
        let Some(c) = child(parent, t) else {
            return Ok(default);
        };
        let s = text(c);
        let v: f64 = s
            .parse()
            .map_err(|_| self.err(c, format!("'{s}' is not a number (write a decimal number)")))?;
        if v.is_nan() {
            return Err(self.err(c, "NaN is not allowed here"));
        }
        Ok(v)
    }

    /// Vector property `t` of `parent` (3 numbers), or `default` when absent.
    pub fn vec3(&self, parent: Node, t: &str, default: Option<DVec3>) -> Result<DVec3, OsimError> {
        match child(parent, t) {
            Some(c) => {
                let v = self.fixed_numbers(c, 3)?;
                Ok(DVec3::new(v[0], v[1], v[2]))
            }
            None => default.ok_or_else(|| self.err(parent, format!("missing property <{t}>"))),
        }
    }

    /// Boolean property (`true`/`false`, `1`/`0`), or `default` when absent.
    pub fn boolean(&self, parent: Node, t: &str, default: bool) -> Result<bool, OsimError> {
        let Some(c) = child(parent, t) else {
            return Ok(default);
        };
        match text(c).to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            "" => Ok(default),
            other => Err(self.err(
                c,
                format!("'{other}' is not a boolean (write true or false)"),
            )),
        }
    }

    /// Text of property `t` of `parent` (empty when absent).
    pub fn string(&self, parent: Node, t: &str) -> String {
        child(parent, t).map(text).unwrap_or_default()
    }
}
