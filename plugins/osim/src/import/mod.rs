//! `.osim` (OpenSim 4.x, and 3.x/2.x upgraded in memory) → [`Model`]: ground, bodies, offset frames (chained), joints with their
//! spatial transforms, coordinates, coupler constraints, wrap surfaces, muscles with their path
//! points and wraps, coordinate actuators and attached meshes (docs/algorithms.md §A1, §A2, §A7, §A11).
//!
//! Units are OpenSim's (m, kg, rad), which are the engine's. Every element the importer does not
//! understand becomes an [`ImportWarning`] with its element path and line; anything the path
//! analysis needs (an unknown joint or function type, an unresolvable socket, a NaN) is an
//! [`OsimError`] with file, line and element.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DMat3, DVec3};
use paleomech_engine::kinematics::CoordinateFunction;
use paleomech_engine::kinematics::JointType;
use paleomech_engine::kinematics::{AxisTerm, SpatialTransform, TransformAxis};
use paleomech_engine::model::{
    Body, Coordinate, CoordinateActuator, CoordinateKind, Coupler, GROUND, Joint, MeshRef,
    MeshUnits, Model, MovingComponent, Muscle, Offset, PathPoint, PathPointKind, PathWrap,
    Provenance, SourcePos, WrapShape, WrapSurface,
};
use paleomech_engine::paths::{
    EllipsoidMethod, WrapCylinder, WrapEllipsoid, WrapMode, WrapSide, WrapSphere, WrapTorus,
};
use roxmltree::{Document, Node};

use crate::error::{ImportWarning, OsimError, WarningKind};
use crate::xml::{Ctx, child, elements, tag, text};

mod constraints;
mod forces;
mod frames;
mod functions;
mod geometry;
mod joints;
mod paths;
pub mod upgrade;

use frames::collect_wraps_and_meshes;

/// A successfully imported model, what the importer skipped that may change a result
/// (`warnings`), and what it skipped that cannot (`ignored`: visualisation, controls, markers,
/// muscle-dynamics curves; shown only on request).
#[derive(Debug, Clone)]
pub struct ImportReport {
    /// The imported model (SI units, radians; [`WrapMode::OpenSim`] wrapping).
    pub model: Model,
    /// Skipped or approximated elements after which a result may differ from OpenSim's.
    pub warnings: Vec<ImportWarning>,
    /// Skipped elements that do not change geometry, kinematics or muscle paths.
    pub ignored: Vec<ImportWarning>,
    /// The `Version` of the document as written (e.g. 30000 for an OpenSim 3.x file, which was
    /// upgraded in memory), when it has one.
    pub version: Option<u32>,
}

/// Imports an `.osim` file. Meshes are looked for in the model folder's `Geometry/`, then the
/// model folder.
pub fn import_osim(path: &Path) -> Result<ImportReport, OsimError> {
    import_osim_with_search_paths(path, &[])
}

/// Imports an `.osim` file, looking for meshes also in `search_paths` (after the model folder's
/// `Geometry/` and the model folder, as OpenSim does).
pub fn import_osim_with_search_paths(
    path: &Path,
    search_paths: &[PathBuf],
) -> Result<ImportReport, OsimError> {
    let text = std::fs::read_to_string(path).map_err(|source| OsimError::Io {
        file: path.display().to_string(),
        source,
    })?;
    import_osim_str(&text, path, search_paths)
}

/// Parses XML text, turning a syntax error into a positioned [`OsimError::Xml`].
fn parse_xml<'t>(text: &'t str, file: &str) -> Result<Document<'t>, OsimError> {
    Document::parse(text).map_err(|e| {
        let pos = e.pos();
        OsimError::Xml {
            file: file.to_string(),
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })
}

/// Imports `.osim` text. `path_for_messages` names the file in messages and its folder anchors
/// mesh resolution; `search_paths` are further folders to look for meshes in.
///
/// Element names with `::` (`HuntCrossleyForce::ContactParametersSet`) are accepted, and an
/// OpenSim 3.x (or 2.x) document is upgraded in memory to the 4.x layout first, as OpenSim 4.6
/// does ([`upgrade`]); messages still give the lines of the file as written.
pub fn import_osim_str(
    text: &str,
    path_for_messages: &Path,
    search_paths: &[PathBuf],
) -> Result<ImportReport, OsimError> {
    let file = path_for_messages.display().to_string();
    let rewritten = crate::xml::rewrite_scoped_names(text);
    let text = rewritten.as_deref().unwrap_or(text);
    let original = parse_xml(text, &file)?;
    let version = upgrade::document_version(&original, &file)?;
    let upgraded = match upgrade::needs_upgrade(&original, version) {
        true => Some(upgrade::to_v4(&original, &file)?),
        false => None,
    };
    let upgraded_doc = match &upgraded {
        Some(t) => Some(parse_xml(t, &file)?),
        None => None,
    };
    let doc = upgraded_doc.as_ref().unwrap_or(&original);
    let mut ctx = Ctx {
        doc,
        lines: paleomech_engine::text_position::LineIndex::new(doc.input_text()),
        file,
        warnings: Vec::new(),
        ignored: Vec::new(),
    };
    let mut folders = Vec::new();
    if let Some(dir) = path_for_messages.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        folders.push(dir.join("Geometry"));
        folders.push(dir.to_path_buf());
    }
    folders.extend(search_paths.iter().cloned());
    let model = Importer::new(&folders).run(&mut ctx)?;
    refuse_invalid(&model, &ctx.file)?;
    Ok(ImportReport {
        model,
        warnings: ctx.warnings,
        ignored: ctx.ignored,
        version,
    })
}

/// Refuses an imported model that does not validate (a joint whose parent and child are the same
/// body, a cycle, a body not connected to ground, …) with the first problem at its element's line,
/// so that every model the importer returns can be analysed.
fn refuse_invalid(model: &Model, file: &str) -> Result<(), OsimError> {
    let issues = paleomech_engine::model::validate(model);
    let Some(first) = issues.first() else {
        return Ok(());
    };
    let more = match issues.len() {
        1 => String::new(),
        n => format!(" ({} more problems)", n - 1),
    };
    Err(OsimError::Element {
        file: file.to_string(),
        line: first.at.map_or(1, |p| p.line as u32),
        element: format!("/OpenSimDocument/Model[{}]", model.name),
        message: format!(
            "the imported model is not valid: {}{more}; fix the model in OpenSim or in the file",
            first.message
        ),
    })
}

/// A `PhysicalOffsetFrame` as written: its owner path, its parent socket and its pose.
#[derive(Debug, Clone)]
struct RawFrame {
    path: String,
    parent: String,
    offset: Offset,
    line: u32,
    element: String,
}

/// A frame resolved to a body: the body and the frame's pose in it.
#[derive(Debug, Clone)]
struct ResolvedFrame {
    body: String,
    offset: Offset,
}

struct Importer<'f> {
    folders: &'f [PathBuf],
    frames: HashMap<String, RawFrame>,
    bodies: Vec<String>,
}

impl<'f> Importer<'f> {
    fn new(folders: &'f [PathBuf]) -> Importer<'f> {
        Importer {
            folders,
            frames: HashMap::new(),
            bodies: Vec::new(),
        }
    }

    fn run(mut self, ctx: &mut Ctx) -> Result<Model, OsimError> {
        let root = ctx.doc.root_element();
        let model_node = match tag(root) {
            "OpenSimDocument" => child(root, "Model")
                .ok_or_else(|| ctx.err(root, "OpenSimDocument has no <Model> element"))?,
            "Model" => root,
            other => {
                return Err(ctx.err(
                    root,
                    format!("root element is <{other}>, expected <OpenSimDocument> (is this an OpenSim model?)"),
                ));
            }
        };
        let mut model = Model {
            name: model_node.attribute("name").unwrap_or("model").to_string(),
            wrap_mode: WrapMode::OpenSim,
            ..Model::default()
        };
        ctx.audit(
            model_node,
            &[
                "defaults",
                "Ground",
                "BodySet",
                "JointSet",
                "ConstraintSet",
                "ForceSet",
                "gravity",
                "credits",
                "publications",
                "length_units",
                "force_units",
                "MarkerSet",
                "ControllerSet",
                "ContactGeometrySet",
                "ProbeSet",
                "ComponentSet",
            ],
            &[],
        );
        // Components owned by the model (`<components>`, `<ComponentSet>`): handled with the
        // forces, since one with a path is imported as one.
        let mut model_components: Vec<Node> = child(model_node, "components")
            .map(|c| elements(c).collect())
            .unwrap_or_default();
        let units = ctx.string(model_node, "length_units");
        if !units.is_empty()
            && units != "meters"
            && units != "m"
            && let Some(n) = child(model_node, "length_units")
        {
            ctx.warn(
                    WarningKind::Note,
                    n,
                    format!("length_units is '{units}'; values are read as metres regardless (OpenSim does the same)"),
                );
        }
        // Markers, controllers, contact geometry (contact forces are warned about with the
        // forces) and probes change no geometry, kinematics or path.
        for set in [
            "MarkerSet",
            "ControllerSet",
            "ContactGeometrySet",
            "ProbeSet",
        ] {
            if let Some(s) = child(model_node, set)
                && let Some(objs) = child(s, "objects")
            {
                for o in elements(objs) {
                    let name = o.attribute("name").unwrap_or("");
                    ctx.ignore(o, format!("{} '{name}' in {set} is not imported", tag(o)));
                }
            }
        }
        if let Some(s) = child(model_node, "ComponentSet")
            && let Some(objs) = child(s, "objects")
        {
            model_components.extend(elements(objs));
        }

        // Frames: ground, bodies and the offset frames they own.
        self.frames_clear_roots();
        let mut wraps_raw: Vec<(Node, String)> = Vec::new();
        let mut meshes_raw: Vec<(Node, String)> = Vec::new();
        if let Some(g) = child(model_node, "Ground") {
            ctx.audit(
                g,
                &["components", "attached_geometry", "WrapObjectSet"],
                &[],
            );
            self.collect_owned_frames(ctx, g, "/ground", &mut wraps_raw, &mut meshes_raw)?;
            collect_wraps_and_meshes(g, "/ground", &mut wraps_raw, &mut meshes_raw);
        }
        let body_nodes: Vec<Node> = child(model_node, "BodySet")
            .and_then(|s| child(s, "objects"))
            .map(|o| elements(o).collect())
            .unwrap_or_default();
        for b in &body_nodes {
            if tag(*b) != "Body" {
                ctx.warn(
                    WarningKind::Unsupported,
                    *b,
                    format!("<{}> in BodySet is not a Body; ignored", tag(*b)),
                );
                continue;
            }
            let name = b
                .attribute("name")
                .ok_or_else(|| ctx.err(*b, "Body without a name attribute"))?;
            if name == GROUND || self.bodies.iter().any(|x| x == name) {
                return Err(ctx.err(*b, format!("duplicate body name '{name}'")));
            }
            self.bodies.push(name.to_string());
        }
        for b in &body_nodes {
            if tag(*b) != "Body" {
                continue;
            }
            let name = b.attribute("name").unwrap_or_default().to_string();
            let body_path = format!("/bodyset/{name}");
            ctx.audit(
                *b,
                &[
                    "mass",
                    "mass_center",
                    "inertia",
                    "attached_geometry",
                    "components",
                    "WrapObjectSet",
                ],
                &["Joint", "VisibleObject"],
            );
            if child(*b, "Joint").is_some_and(|j| elements(j).next().is_some()) {
                return Err(ctx.err(
                    *b,
                    "a <Joint> inside a Body is the OpenSim 3.x layout: re-save the model in OpenSim 4.x",
                ));
            }
            let mass = ctx.scalar(*b, "mass", Some(0.0))?;
            let com = ctx.vec3(*b, "mass_center", Some(DVec3::ZERO))?;
            let inertia = match child(*b, "inertia") {
                Some(c) => {
                    let v = ctx.numbers(c)?;
                    match v.len() {
                        6 => DMat3::from_cols(
                            DVec3::new(v[0], v[3], v[4]),
                            DVec3::new(v[3], v[1], v[5]),
                            DVec3::new(v[4], v[5], v[2]),
                        ),
                        9 => DMat3::from_cols(
                            DVec3::new(v[0], v[3], v[6]),
                            DVec3::new(v[1], v[4], v[7]),
                            DVec3::new(v[2], v[5], v[8]),
                        ),
                        k => {
                            return Err(ctx.err(
                                c,
                                format!(
                                    "inertia needs 6 numbers (Ixx Iyy Izz Ixy Ixz Iyz), found {k}"
                                ),
                            ));
                        }
                    }
                }
                None => DMat3::ZERO,
            };
            self.collect_owned_frames(ctx, *b, &body_path, &mut wraps_raw, &mut meshes_raw)?;
            collect_wraps_and_meshes(*b, &body_path, &mut wraps_raw, &mut meshes_raw);
            model.bodies.push(Body {
                name,
                mass,
                com,
                inertia,
                meshes: Vec::new(),
                declared_at: Some(pos(ctx, *b)),
            });
        }

        // Joint frames, then joints.
        let joint_nodes: Vec<Node> = child(model_node, "JointSet")
            .and_then(|s| child(s, "objects"))
            .map(|o| elements(o).collect())
            .unwrap_or_default();
        for j in &joint_nodes {
            let jname = j
                .attribute("name")
                .ok_or_else(|| ctx.err(*j, format!("<{}> without a name attribute", tag(*j))))?;
            if let Some(frames) = child(*j, "frames") {
                for f in elements(frames) {
                    self.add_frame(ctx, f, &format!("/jointset/{jname}"))?;
                }
            }
        }
        for j in &joint_nodes {
            let (joint, coords) = self.parse_joint(ctx, *j)?;
            for c in coords {
                if model.coordinates.iter().any(|x| x.name == c.name) {
                    return Err(ctx.err(*j, format!("duplicate coordinate name '{}'", c.name)));
                }
                model.coordinates.push(c);
            }
            model.joints.push(joint);
        }

        // Meshes (need resolved frames).
        for (n, owner) in &meshes_raw {
            self.add_mesh(ctx, &mut model, *n, owner)?;
        }

        // Wrap surfaces.
        for (n, owner) in &wraps_raw {
            if let Some(w) = self.parse_wrap(ctx, *n, owner)? {
                if model.wrap_surfaces.iter().any(|x| x.name == w.name) {
                    return Err(ctx.err(*n, format!("duplicate wrap object name '{}'", w.name)));
                }
                model.wrap_surfaces.push(w);
            }
        }

        // Constraints.
        if let Some(cs) = child(model_node, "ConstraintSet") {
            ctx.audit(cs, &["objects"], &[]);
            if let Some(objs) = child(cs, "objects") {
                for c in elements(objs) {
                    self.parse_constraint(ctx, &mut model, c)?;
                }
            }
        }

        // Forces.
        if let Some(fs) = child(model_node, "ForceSet") {
            ctx.audit(fs, &["objects"], &[]);
            if let Some(objs) = child(fs, "objects") {
                for f in elements(objs) {
                    self.parse_force(ctx, &mut model, f)?;
                }
            }
        }
        for c in model_components {
            if forces::has_path(c) {
                self.parse_force(ctx, &mut model, c)?;
            } else {
                let name = c.attribute("name").unwrap_or("");
                ctx.warn(
                    WarningKind::NotImported,
                    c,
                    format!("model component <{}> '{name}' is not imported", tag(c)),
                );
            }
        }
        Ok(model)
    }
}

fn is_const(t: &AxisTerm) -> bool {
    matches!(t.function, CoordinateFunction::Constant(_))
}

fn positive(ctx: &Ctx, n: Node, t: &str, default: f64) -> Result<f64, OsimError> {
    let v = ctx.scalar(n, t, Some(default))?;
    if v <= 0.0 {
        return Err(ctx.err(
            child(n, t).unwrap_or(n),
            format!("<{t}> must be positive, got {v}"),
        ));
    }
    Ok(v)
}

fn pos(ctx: &Ctx, n: Node) -> SourcePos {
    let (line, column) = ctx.position(n);
    SourcePos {
        line: line as usize,
        column: column as usize,
    }
}
