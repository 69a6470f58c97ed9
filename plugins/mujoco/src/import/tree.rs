//! The MJCF document as a tree of elements that remember their file, line and column, with
//! `<include file="…"/>` expanded in place (MuJoCo's rule: the included file's root is
//! `<mujoco>`, and its children replace the include element).
//!
//! Included files must be relative paths inside the main file's folder (no `..`, no absolute
//! path): a scene stays self-contained. Every element in the sections the importer reads is
//! checked against MuJoCo's element names; an unknown one is a positioned error.

use std::path::{Component, Path};
use std::sync::Arc;

use super::error::MjcfImportError;
use paleomech_engine::text_position::LineIndex;

/// Deepest include nesting accepted (a cycle is reported before this).
const MAX_INCLUDE_DEPTH: usize = 16;

/// One XML element with its attributes, children and position.
#[derive(Debug, Clone)]
pub struct El {
    /// Element name.
    pub name: String,
    /// Attributes in document order.
    pub attrs: Vec<(String, String)>,
    /// Child elements (text and comments dropped).
    pub children: Vec<El>,
    /// The file the element is in, as shown in messages.
    pub file: Arc<str>,
    /// Line, 1-based.
    pub line: u32,
    /// Column, 1-based.
    pub column: u32,
}

impl El {
    /// The attribute `key`, if present.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// A positioned error at this element.
    pub fn error(&self, message: impl Into<String>) -> MjcfImportError {
        MjcfImportError::At {
            file: self.file.to_string(),
            line: self.line,
            column: self.column,
            message: message.into(),
        }
    }

    /// Children named `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a El> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Reads `path` and its includes into one tree rooted at `<mujoco>`.
pub fn read_tree(path: &Path) -> Result<El, MjcfImportError> {
    let text = std::fs::read_to_string(path).map_err(|e| MjcfImportError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    parse_tree(&text, &path.display().to_string(), Some(&dir))
}

/// Parses MJCF `text` (named `file` in messages). Includes are resolved in `dir`; without a
/// folder an include is an error.
pub fn parse_tree(text: &str, file: &str, dir: Option<&Path>) -> Result<El, MjcfImportError> {
    let root = parse_document(text, file)?;
    let mut stack = vec![file.to_string()];
    let root = expand(root, dir, &mut stack)?;
    check_names(&root)?;
    Ok(root)
}

/// Parses one file into an [`El`] tree (no include expansion); the root must be `<mujoco>`.
fn parse_document(text: &str, file: &str) -> Result<El, MjcfImportError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        MjcfImportError::At {
            file: file.to_string(),
            line: pos.row,
            column: pos.col,
            message: format!("malformed XML: {e}"),
        }
    })?;
    let file: Arc<str> = Arc::from(file);
    let lines = LineIndex::new(text);
    let root = convert(&doc, &lines, doc.root_element(), &file);
    if root.name != "mujoco" {
        return Err(root.error(format!(
            "the root element is <{}>; an MJCF file starts with <mujoco>",
            root.name
        )));
    }
    Ok(root)
}

fn convert(
    doc: &roxmltree::Document,
    lines: &LineIndex,
    node: roxmltree::Node,
    file: &Arc<str>,
) -> El {
    let (line, column) = lines.position(doc.input_text(), node.range().start);
    El {
        name: node.tag_name().name().to_string(),
        attrs: node
            .attributes()
            .map(|a| (a.name().to_string(), a.value().to_string()))
            .collect(),
        children: node
            .children()
            .filter(|c| c.is_element())
            .map(|c| convert(doc, lines, c, file))
            .collect(),
        file: file.clone(),
        line,
        column,
    }
}

/// Replaces every `<include>` below `el` by the children of the included file's `<mujoco>`.
fn expand(mut el: El, dir: Option<&Path>, stack: &mut Vec<String>) -> Result<El, MjcfImportError> {
    let children = std::mem::take(&mut el.children);
    for child in children {
        if child.name != "include" {
            el.children.push(expand(child, dir, stack)?);
            continue;
        }
        let Some(declared) = child.attr("file") else {
            return Err(
                child.error("<include> needs a file attribute: <include file=\"part.xml\"/>")
            );
        };
        let p = Path::new(declared);
        if p.is_absolute()
            || p.components()
                .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
        {
            return Err(child.error(format!(
                "include file '{declared}' is outside the model's folder; an included file must be a \
                 relative path inside the folder of the main MJCF file (no '..', no absolute path): \
                 copy it there"
            )));
        }
        let Some(dir) = dir else {
            return Err(child.error(format!(
                "include file '{declared}': this text has no folder to resolve includes in"
            )));
        };
        let path = dir.join(p);
        let shown = path.display().to_string();
        if stack.contains(&shown) || stack.len() > MAX_INCLUDE_DEPTH {
            return Err(child.error(format!(
                "include file '{declared}' includes itself (through {}); remove the cycle",
                stack.join(" → ")
            )));
        }
        let text = std::fs::read_to_string(&path).map_err(|e| {
            child.error(format!(
                "cannot read include file '{}': {e}",
                path.display()
            ))
        })?;
        let root = parse_document(&text, &shown)?;
        stack.push(shown);
        let included = expand(root, Some(dir), stack)?;
        stack.pop();
        el.children.extend(included.children);
    }
    Ok(el)
}

/// MuJoCo's element names allowed below `parent` in the sections the importer reads; `None`
/// for sections it skips whole (their content cannot change kinematics, mass or paths).
fn allowed_children(parent: &str) -> Option<&'static [&'static str]> {
    const BODY: &[&str] = &[
        "inertial",
        "joint",
        "freejoint",
        "geom",
        "site",
        "camera",
        "light",
        "body",
        "frame",
        "plugin",
        "composite",
        "flexcomp",
        "attach",
        "replicate",
    ];
    const DEFAULT: &[&str] = &[
        "default",
        "mesh",
        "material",
        "joint",
        "geom",
        "site",
        "camera",
        "light",
        "pair",
        "equality",
        "tendon",
        "general",
        "motor",
        "position",
        "velocity",
        "intvelocity",
        "damper",
        "cylinder",
        "muscle",
        "adhesion",
        "flex",
    ];
    const ACTUATORS: &[&str] = &[
        "general",
        "motor",
        "position",
        "velocity",
        "intvelocity",
        "damper",
        "cylinder",
        "muscle",
        "adhesion",
        "plugin",
    ];
    match parent {
        "mujoco" => Some(&[
            "compiler",
            "option",
            "size",
            "visual",
            "statistic",
            "default",
            "extension",
            "custom",
            "asset",
            "worldbody",
            "contact",
            "deformable",
            "equality",
            "tendon",
            "actuator",
            "sensor",
            "keyframe",
        ]),
        "worldbody" | "body" => Some(BODY),
        "default" => Some(DEFAULT),
        "tendon" => Some(&["spatial", "fixed"]),
        "spatial" => Some(&["site", "geom", "pulley"]),
        "fixed" => Some(&["joint"]),
        "equality" => Some(&["connect", "weld", "joint", "tendon", "flex", "distance"]),
        "actuator" => Some(ACTUATORS),
        _ => None,
    }
}

/// Checks element names in the sections the importer reads (see [`allowed_children`]).
fn check_names(el: &El) -> Result<(), MjcfImportError> {
    let Some(allowed) = allowed_children(&el.name) else {
        return Ok(());
    };
    for c in &el.children {
        if !allowed.contains(&c.name.as_str()) {
            return Err(c.error(format!(
                "unknown MJCF element <{}> in <{}>; allowed there: {} (check the spelling \
                 against MuJoCo's XML reference)",
                c.name,
                el.name,
                allowed.join(", ")
            )));
        }
        // Inside <default>, the elements other than <default> hold attributes only.
        if el.name == "default" && c.name != "default" {
            continue;
        }
        // Actuators and joint-list children hold no elements the importer reads.
        if matches!(
            el.name.as_str(),
            "actuator" | "fixed" | "spatial" | "equality"
        ) {
            continue;
        }
        check_names(c)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn malformed_xml_is_positioned() {
        let e = parse_tree("<mujoco>\n  <worldbody>\n</mujoco>", "m.xml", None).unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("m.xml:3:"), "{s}");
        assert!(s.contains("malformed XML"), "{s}");
    }

    #[test]
    fn unknown_elements_are_positioned() {
        let text = "<mujoco>\n<worldbody>\n  <body name=\"a\">\n    <jiont/>\n  </body>\n</worldbody>\n</mujoco>";
        let s = parse_tree(text, "m.xml", None).unwrap_err().to_string();
        assert!(
            s.starts_with("m.xml:4:5: unknown MJCF element <jiont> in <body>"),
            "{s}"
        );
    }

    #[test]
    fn includes_outside_the_folder_are_refused() {
        let text = "<mujoco>\n  <include file=\"../other/part.xml\"/>\n</mujoco>";
        let s = parse_tree(text, "m.xml", Some(Path::new(".")))
            .unwrap_err()
            .to_string();
        assert!(
            s.starts_with("m.xml:2:3: include file '../other/part.xml' is outside"),
            "{s}"
        );
    }

    #[test]
    fn includes_are_expanded_in_place_and_cycles_refused() {
        let dir = std::env::temp_dir().join(format!("pm-mjcf-include-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("part.xml"),
            "<mujoco><body name=\"b\"/><body name=\"c\"/></mujoco>",
        )
        .unwrap();
        std::fs::write(
            dir.join("loop.xml"),
            "<mujoco><include file=\"loop.xml\"/></mujoco>",
        )
        .unwrap();
        let text = "<mujoco><worldbody><include file=\"part.xml\"/></worldbody></mujoco>";
        let t = parse_tree(text, "m.xml", Some(&dir)).unwrap();
        let names: Vec<_> = t.children[0]
            .children
            .iter()
            .map(|c| c.attr("name"))
            .collect();
        assert_eq!(names, [Some("b"), Some("c")]);
        assert!(&*t.children[0].children[0].file != "m.xml");
        let text = "<mujoco><include file=\"loop.xml\"/></mujoco>";
        let s = parse_tree(text, "m.xml", Some(&dir))
            .unwrap_err()
            .to_string();
        assert!(s.contains("includes itself"), "{s}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
