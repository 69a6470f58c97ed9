//! In-memory upgrade of OpenSim 3.x and 2.x documents (`Version` below 40000) to the 4.x layout
//! the importer reads, as OpenSim 4.6 does when it opens such a file:
//!
//! - the body named `ground` becomes `<Ground>`;
//! - a joint declared inside its child body (`<Body><Joint><CustomJoint>` with `<parent_body>`,
//!   `<location_in_parent>`, `<orientation_in_parent>`, `<location>`, `<orientation>` and a
//!   `<CoordinateSet>`) moves to `<JointSet>`, its two joint frames becoming
//!   `PhysicalOffsetFrame`s `<parent>_offset` and `<child>_offset` in the joint's `<frames>`
//!   (body-fixed X-Y-Z orientations, as in 3.x), its coordinates into `<coordinates>`;
//! - `<inertia_xx>` … `<inertia_yz>` become `<inertia>`, a body's `<VisibleObject>` geometry files
//!   become `<attached_geometry>` meshes;
//! - path points name their frame with `<socket_parent_frame>` instead of `<body>`, their
//!   coordinates with `<socket_coordinate>` / `<socket_x_coordinate>` … instead of
//!   `<coordinate>` / `<x_coordinate>` …; the 1.x/2.x class names `MusclePoint`,
//!   `MuscleViaPoint`, `MovingMusclePoint`, `MuscleWrap` and `MuscleWrapSet` take their 4.x names;
//! - `<isDisabled>` becomes `<isEnforced>` (constraints) or `<appliesForce>` (forces), negated;
//! - `<ActuatorSet>` becomes `<ForceSet>`; `<connectors>` (4.0 pre-releases, 30500–30515) become
//!   `socket_*` elements.
//!
//! Every emitted element carries its line in the original file (`LINE_ATTR`), so messages
//! point into the file as written. The result is XML text that the importer then parses.

use std::fmt::Write as _;

use roxmltree::{Document, Node};

use crate::error::OsimError;
use crate::xml::{LINE_ATTR, child, elements, tag, text};
use paleomech_engine::text_position::LineIndex;

/// The `Version` attribute of the root `<OpenSimDocument>` (None when absent).
pub fn document_version(doc: &Document, file: &str) -> Result<Option<u32>, OsimError> {
    let root = doc.root_element();
    let Some(v) = root.attribute("Version") else {
        return Ok(None);
    };
    v.trim().parse().map(Some).map_err(|_| OsimError::Element {
        file: file.to_string(),
        line: doc.text_pos_at(root.range().start).row,
        element: "/OpenSimDocument".to_string(),
        message: format!("Version=\"{v}\" is not a number (OpenSim writes e.g. 40000 or 30000)"),
    })
}

/// Whether the document needs the upgrade: a version below 40000, or 3.x structures (a joint
/// inside a body, a `<body>` on a path point) whatever the version says.
pub fn needs_upgrade(doc: &Document, version: Option<u32>) -> bool {
    if version.is_some_and(|v| v < 40000) {
        return true;
    }
    doc.descendants().any(|n| {
        n.is_element()
            && ((tag(n) == "Joint"
                && n.parent_element().is_some_and(|p| tag(p) == "Body")
                && elements(n).next().is_some())
                || tag(n) == "connectors")
    })
}

/// Old class names and their OpenSim 4 names.
const RENAMED: &[(&str, &str)] = &[
    ("MusclePoint", "PathPoint"),
    ("MuscleViaPoint", "ConditionalPathPoint"),
    ("MovingMusclePoint", "MovingPathPoint"),
    ("MuscleWrap", "PathWrap"),
    ("MuscleWrapSet", "PathWrapSet"),
    ("ActuatorSet", "ForceSet"),
];

/// Joint properties of the 3.x layout that the upgrade consumes.
const JOINT_3X: &[&str] = &[
    "parent_body",
    "location_in_parent",
    "orientation_in_parent",
    "location",
    "orientation",
    "location_in_child",
    "orientation_in_child",
    "CoordinateSet",
    "reverse",
];

const INERTIA: [&str; 6] = [
    "inertia_xx",
    "inertia_yy",
    "inertia_zz",
    "inertia_xy",
    "inertia_xz",
    "inertia_yz",
];

struct Writer<'a, 'i> {
    doc: &'a Document<'i>,
    lines: LineIndex,
    file: &'a str,
    out: String,
    ground: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Writer<'_, '_> {
    fn line(&self, n: Node) -> u32 {
        self.lines
            .position(self.doc.input_text(), n.range().start)
            .0
    }

    fn err(&self, n: Node, message: String) -> OsimError {
        OsimError::Element {
            file: self.file.to_string(),
            line: self.line(n),
            element: crate::xml::elem_path(n),
            message,
        }
    }

    /// Opens `<t name="..." _osim_line="...">` for source node `src`.
    fn open(&mut self, t: &str, name: Option<&str>, src: Node) {
        let line = self.line(src);
        let _ = write!(self.out, "<{t}");
        if let Some(n) = name {
            let _ = write!(self.out, " name=\"{}\"", esc(n));
        }
        let _ = write!(self.out, " {LINE_ATTR}=\"{line}\">");
    }

    fn close(&mut self, t: &str) {
        let _ = write!(self.out, "</{t}>");
    }

    /// `<t>value</t>` for source node `src`.
    fn leaf(&mut self, t: &str, value: &str, src: Node) {
        self.open(t, None, src);
        self.out.push_str(&esc(value));
        self.close(t);
    }

    /// The 4.x frame path of a 3.x body name.
    fn frame_of(&self, body: &str) -> String {
        if body == self.ground {
            "/ground".to_string()
        } else {
            format!("/bodyset/{body}")
        }
    }

    /// Copies `n` and its subtree, upgrading path points, renamed classes and connectors.
    fn copy(&mut self, n: Node) {
        if !n.is_element() {
            if let Some(t) = n.text()
                && n.is_text()
            {
                self.out.push_str(&esc(t));
            }
            return;
        }
        let t0 = tag(n);
        let t = RENAMED
            .iter()
            .find(|(old, _)| *old == t0)
            .map_or(t0, |(_, new)| new);
        if t0 == "connectors" {
            // <connectors><Connector_X_ name="parent_frame"><connectee_name>v</connectee_name>
            for c in elements(n) {
                if let Some(name) = c.attribute("name") {
                    let v = child(c, "connectee_name").map(text).unwrap_or_default();
                    self.leaf(&format!("socket_{name}"), &v, c);
                }
            }
            return;
        }
        let point = matches!(t, "PathPoint" | "ConditionalPathPoint" | "MovingPathPoint");
        let line = self.line(n);
        let _ = write!(self.out, "<{t}");
        for a in n.attributes() {
            if a.name() != LINE_ATTR {
                let _ = write!(self.out, " {}=\"{}\"", a.name(), esc(a.value()));
            }
        }
        let _ = write!(self.out, " {LINE_ATTR}=\"{line}\">");
        for c in n.children() {
            if c.is_element() && tag(c) == "isDisabled" {
                // 3.x `isDisabled` became `isEnforced` (constraints) and `appliesForce` (forces).
                let disabled = text(c).eq_ignore_ascii_case("true");
                let in_constraints = n.ancestors().any(|a| tag(a) == "ConstraintSet");
                let t = if in_constraints {
                    "isEnforced"
                } else {
                    "appliesForce"
                };
                self.leaf(t, if disabled { "false" } else { "true" }, c);
                continue;
            }
            if point && c.is_element() {
                let ct = tag(c);
                let renamed = match ct {
                    "body" => Some(("socket_parent_frame", self.frame_of(&text(c)))),
                    "coordinate" => Some(("socket_coordinate", text(c))),
                    "x_coordinate" => Some(("socket_x_coordinate", text(c))),
                    "y_coordinate" => Some(("socket_y_coordinate", text(c))),
                    "z_coordinate" => Some(("socket_z_coordinate", text(c))),
                    _ => None,
                };
                if let Some((nt, v)) = renamed {
                    self.leaf(nt, &v, c);
                    continue;
                }
            }
            self.copy(c);
        }
        self.close(t);
    }

    /// `<attached_geometry>` meshes from a 3.x `<VisibleObject>` (its `<geometry_files>` and
    /// `<scale_factors>`).
    fn meshes(&mut self, body: Node) {
        let Some(vo) = child(body, "VisibleObject") else {
            return;
        };
        let files: Vec<String> = child(vo, "geometry_files")
            .map(|g| text(g).split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        if files.is_empty() {
            return;
        }
        let scale = child(vo, "scale_factors").map(text);
        self.open("attached_geometry", None, vo);
        for f in files {
            self.open("Mesh", Some(&format!("{f}_mesh")), vo);
            if let Some(s) = &scale {
                self.leaf("scale_factors", s, vo);
            }
            self.leaf("mesh_file", &f, vo);
            self.close("Mesh");
        }
        self.close("attached_geometry");
    }

    /// A 3.x body's own properties in the 4.x layout (the joint is written separately).
    fn body(&mut self, b: Node, t: &str) {
        let name = b.attribute("name").unwrap_or_default().to_string();
        self.open(t, Some(&name), b);
        let inertia: Vec<String> = INERTIA
            .iter()
            .filter_map(|k| child(b, k).map(text))
            .collect();
        if inertia.len() == 6 && child(b, "inertia").is_none() {
            let src = child(b, INERTIA[0]).unwrap_or(b);
            self.leaf("inertia", &inertia.join(" "), src);
        }
        self.meshes(b);
        for c in elements(b) {
            let ct = tag(c);
            if ct == "Joint" || ct == "VisibleObject" || INERTIA.contains(&ct) {
                continue;
            }
            if t == "Ground" && matches!(ct, "mass" | "mass_center" | "inertia") {
                continue;
            }
            self.copy(c);
        }
        self.close(t);
    }

    /// The joint inside 3.x body `b` (None when `<Joint>` is empty), written for `<JointSet>`.
    fn joint(&mut self, b: Node) -> Result<bool, OsimError> {
        let Some(j) = child(b, "Joint").and_then(|j| elements(j).next()) else {
            return Ok(false);
        };
        let body = b.attribute("name").unwrap_or_default().to_string();
        let jt = tag(j);
        let jname = j.attribute("name").unwrap_or_default().to_string();
        if jname.is_empty() {
            return Err(self.err(j, format!("<{jt}> without a name attribute")));
        }
        if child(j, "reverse").is_some_and(|r| text(r).eq_ignore_ascii_case("true")) {
            return Err(self.err(
                j,
                format!("joint '{jname}' has <reverse>true</reverse>: reversed 3.x joints are not upgraded; open the model in OpenSim 4.x and save it to upgrade it"),
            ));
        }
        let parent = child(j, "parent_body")
            .map(text)
            .filter(|p| !p.is_empty())
            .ok_or_else(|| {
                self.err(
                    j,
                    format!("joint '{jname}' without <parent_body>: name the body it hangs from"),
                )
            })?;
        // A pose property (the first of `names` present) and its node; zero when absent.
        let prop = |names: &[&str]| {
            names
                .iter()
                .find_map(|k| child(j, k))
                .map_or(("0 0 0".to_string(), j), |n| (text(n), n))
        };
        let pl = prop(&["location_in_parent"]);
        let po = prop(&["orientation_in_parent"]);
        let cl = prop(&["location", "location_in_child"]);
        let co = prop(&["orientation", "orientation_in_child"]);
        self.open(jt, Some(&jname), j);
        let pframe = format!("{parent}_offset");
        let cframe = format!("{body}_offset");
        self.leaf("socket_parent_frame", &pframe, j);
        self.leaf("socket_child_frame", &cframe, j);
        self.open("coordinates", None, j);
        if let Some(objs) = child(j, "CoordinateSet").and_then(|s| child(s, "objects")) {
            for c in elements(objs) {
                self.copy(c);
            }
        }
        self.close("coordinates");
        self.open("frames", None, j);
        for (fname, on, (tr, trn), (or, orn)) in [
            (&pframe, self.frame_of(&parent), pl, po),
            (&cframe, self.frame_of(&body), cl, co),
        ] {
            self.open("PhysicalOffsetFrame", Some(fname), j);
            self.leaf("socket_parent", &on, j);
            self.leaf("translation", &tr, trn);
            self.leaf("orientation", &or, orn);
            self.close("PhysicalOffsetFrame");
        }
        self.close("frames");
        for c in elements(j) {
            if !JOINT_3X.contains(&tag(c)) {
                self.copy(c);
            }
        }
        self.close(jt);
        Ok(true)
    }
}

/// Upgrades a 3.x/2.x document to 4.x XML text (see the module documentation).
pub fn to_v4(doc: &Document, file: &str) -> Result<String, OsimError> {
    let root = doc.root_element();
    let model = if tag(root) == "Model" {
        root
    } else {
        child(root, "Model").ok_or_else(|| OsimError::Element {
            file: file.to_string(),
            line: doc.text_pos_at(root.range().start).row,
            element: crate::xml::elem_path(root),
            message: "OpenSimDocument has no <Model> element".to_string(),
        })?
    };
    let bodies: Vec<Node> = child(model, "BodySet")
        .and_then(|s| child(s, "objects"))
        .map(|o| elements(o).collect())
        .unwrap_or_default();
    let ground = bodies
        .iter()
        .find(|b| {
            b.attribute("name")
                .is_some_and(|n| n.eq_ignore_ascii_case("ground"))
        })
        .copied();
    let mut w = Writer {
        doc,
        lines: LineIndex::new(doc.input_text()),
        file,
        out: String::with_capacity(doc.input_text().len()),
        ground: ground
            .and_then(|g| g.attribute("name"))
            .unwrap_or("ground")
            .to_string(),
    };
    w.out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    w.open("OpenSimDocument", None, root);
    w.open("Model", model.attribute("name"), model);
    let has_joint_set = child(model, "JointSet").is_some();
    for c in elements(model) {
        if tag(c) != "BodySet" {
            w.copy(c);
            continue;
        }
        if let Some(g) = ground {
            w.body(g, "Ground");
        }
        w.open("BodySet", None, c);
        w.open("objects", None, c);
        for b in &bodies {
            if Some(*b) != ground {
                w.body(*b, "Body");
            }
        }
        w.close("objects");
        w.close("BodySet");
        if !has_joint_set {
            w.open("JointSet", None, c);
            w.open("objects", None, c);
            for b in &bodies {
                if Some(*b) == ground {
                    continue;
                }
                if !w.joint(*b)? {
                    let name = b.attribute("name").unwrap_or_default();
                    return Err(w.err(
                        *b,
                        format!("body '{name}' has no joint: every body of an OpenSim 3.x model hangs from a joint in its <Joint> element"),
                    ));
                }
            }
            w.close("objects");
            w.close("JointSet");
        }
    }
    w.close("Model");
    w.close("OpenSimDocument");
    Ok(w.out)
}
