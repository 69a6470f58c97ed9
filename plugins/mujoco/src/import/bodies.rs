//! The body tree: MJCF bodies become engine bodies, their joints engine joints and coordinates,
//! their sites and wrap geoms are recorded for the tendons.
//!
//! MuJoCo places a body at `pos`/orientation in its parent (the pose at `qpos0`), then applies its
//! joints in order, each by its delta from `ref`: a slide moves the frame along its axis, a hinge
//! turns it about its axis through its anchor `pos` (both in the current body frame). One engine
//! joint (three rotations after three translations) carries any run of slides followed by up to
//! three hinges about one anchor exactly:
//! x_parent = pos + R_body·(Σ sᵢ aᵢ + p + R_hinges·(x − p)).
//! A body whose joints do not fit one run gets massless intermediate bodies `<body>/1`, `<body>/2`…,
//! one per further run. A ball joint's coordinates are `<joint>_rx`, `_ry`, `_rz` (body-fixed X-Y-Z
//! angles about the anchor); a free joint's `<joint>_tx … _tz, _rx … _rz` (translations in the
//! parent frame, then body-fixed X-Y-Z angles), with its default at the body's `pos` and
//! orientation.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DMat3, DQuat, DVec3};
use paleomech_engine::kinematics::{
    AxisTerm, CoordinateFunction, JointType, SpatialTransform, TransformAxis,
};
use paleomech_engine::model::{
    Body, CoordinateKind, GROUND, Joint, MeshRef, MeshUnits, Model, Offset,
};

use super::attrs::{Compiler, Defaults, InertiaFromGeom, View};
use super::error::MjcfImportError;
use super::inertia::{GeomMass, combine, primitive_mass};
use super::joint_runs::{MjJoint, add_coordinate, offset, runs, xyz_angles};
use super::tree::El;

/// A site: its body and its position in the body frame (m).
#[derive(Debug, Clone)]
pub struct Site {
    /// Body name (ground for world sites).
    pub body: String,
    /// Position in the body frame, m.
    pub pos: DVec3,
}

/// A geom a tendon may wrap over: its body, type, size and pose in the body frame.
#[derive(Debug, Clone)]
pub struct Geom {
    /// Body name.
    pub body: String,
    /// MJCF type (`sphere`, `cylinder`, …).
    pub kind: String,
    /// `size` (radius first), m.
    pub size: Vec<f64>,
    /// Position in the body frame, m.
    pub pos: DVec3,
    /// Orientation in the body frame.
    pub quat: DQuat,
}

/// What a joint became: its kind and its coordinates (hinge and slide: one, named after it).
#[derive(Debug, Clone)]
pub struct JointInfo {
    /// `hinge`, `slide`, `ball` or `free`.
    pub kind: &'static str,
    /// `ref` (rad or m) of a hinge or slide.
    pub reference: f64,
    /// The engine coordinates it owns.
    pub coordinates: Vec<String>,
}

/// The body tree's output: the model's bodies, joints, coordinates, and the sites, geoms and
/// joints by name for the tendons, actuators and equalities.
#[derive(Debug, Default)]
pub struct BodyTree {
    /// Sites by name.
    pub sites: HashMap<String, Site>,
    /// Geoms by name.
    pub geoms: HashMap<String, Geom>,
    /// Joints by name.
    pub joints: HashMap<String, JointInfo>,
    /// Warnings (one line each).
    pub warnings: Vec<String>,
}

/// A mesh asset: its file and scale.
#[derive(Debug, Clone)]
struct MeshAsset {
    path: PathBuf,
    declared: String,
    scale: DVec3,
}

/// Reads the `<worldbody>` tree into `model` (bodies, joints, coordinates) and returns the
/// sites, geoms and joints by name.
pub fn read_bodies(
    root: &El,
    compiler: &Compiler,
    defaults: &Defaults,
    dir: Option<&Path>,
    model: &mut Model,
) -> Result<BodyTree, MjcfImportError> {
    let meshes = read_mesh_assets(root, compiler, dir)?;
    let mut r = Reader {
        compiler,
        defaults,
        meshes,
        model,
        out: BodyTree::default(),
        counter: 0,
    };
    for wb in root.children_named("worldbody") {
        r.contents(wb, GROUND, "main", None)?;
    }
    Ok(r.out)
}

fn read_mesh_assets(
    root: &El,
    compiler: &Compiler,
    dir: Option<&Path>,
) -> Result<HashMap<String, MeshAsset>, MjcfImportError> {
    let mut out = HashMap::new();
    let base = dir.map(Path::to_path_buf).unwrap_or_default();
    let meshdir = match &compiler.meshdir {
        Some(m) if Path::new(m).is_absolute() => PathBuf::from(m),
        Some(m) => base.join(m),
        None => base,
    };
    for asset in root.children_named("asset") {
        for m in asset.children_named("mesh") {
            let Some(file) = m.attr("file") else {
                continue;
            };
            let name = m.attr("name").map(str::to_string).unwrap_or_else(|| {
                Path::new(file)
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            });
            let scale = match m.attr("scale") {
                Some(v) => {
                    let s = super::attrs::numbers(m, "scale", v)?;
                    if s.len() != 3 {
                        return Err(m.error("scale needs three numbers"));
                    }
                    DVec3::new(s[0], s[1], s[2])
                }
                None => DVec3::ONE,
            };
            out.insert(
                name,
                MeshAsset {
                    path: meshdir.join(file),
                    declared: file.to_string(),
                    scale,
                },
            );
        }
    }
    Ok(out)
}

struct Reader<'a> {
    compiler: &'a Compiler,
    defaults: &'a Defaults,
    meshes: HashMap<String, MeshAsset>,
    model: &'a mut Model,
    out: BodyTree,
    counter: usize,
}

impl Reader<'_> {
    /// Reads the children of a body (or of the worldbody) placed on engine body `body`.
    fn contents(
        &mut self,
        el: &El,
        body: &str,
        class: &str,
        mass_from_geoms: Option<bool>,
    ) -> Result<(Vec<GeomMass>, Vec<MeshRef>), MjcfImportError> {
        let world = mass_from_geoms.is_none();
        let mut masses = Vec::new();
        let mut meshes = Vec::new();
        for (k, c) in el.children.iter().enumerate() {
            match c.name.as_str() {
                "site" => {
                    let v = View::new(c, "site", class, self.defaults)?;
                    let name = c.attr("name").map(str::to_string);
                    let pos = match v.fixed("fromto", 6)? {
                        Some(f) => {
                            0.5 * (DVec3::new(f[0], f[1], f[2]) + DVec3::new(f[3], f[4], f[5]))
                        }
                        None => v.vec3_or("pos", DVec3::ZERO)?,
                    };
                    if let Some(name) = name {
                        if self.out.sites.contains_key(&name) {
                            return Err(c.error(format!("site '{name}' is defined twice")));
                        }
                        self.out.sites.insert(
                            name,
                            Site {
                                body: body.to_string(),
                                pos,
                            },
                        );
                    }
                }
                "geom" => {
                    let name = c
                        .attr("name")
                        .map(str::to_string)
                        .unwrap_or_else(|| format!("{body}_geom{k}"));
                    let (geom, mass, mesh) =
                        self.geom(c, body, class, &name, mass_from_geoms == Some(true))?;
                    if !world {
                        masses.extend(mass);
                        meshes.extend(mesh);
                    }
                    if self.out.geoms.insert(name.clone(), geom).is_some()
                        && c.attr("name").is_some()
                    {
                        return Err(c.error(format!("geom '{name}' is defined twice")));
                    }
                }
                "body" => self.body(c, body, class)?,
                "joint" | "freejoint" | "inertial" if world => {
                    return Err(c.error(format!(
                        "<{}> cannot be in <worldbody>; put it in a <body>",
                        c.name
                    )));
                }
                "joint" | "freejoint" | "inertial" | "camera" | "light" => {}
                "frame" | "plugin" | "composite" | "flexcomp" | "attach" | "replicate" => {
                    return Err(c.error(format!(
                        "<{}> is not imported: write its bodies, geoms and sites out in the \
                         body tree (MuJoCo's `mj_saveLastXML` or `spec.to_xml()` does this)",
                        c.name
                    )));
                }
                _ => {}
            }
        }
        Ok((masses, meshes))
    }

    /// A geom: its wrap description, its mass (when it gives mass) and its mesh.
    fn geom(
        &mut self,
        c: &El,
        body: &str,
        class: &str,
        name: &str,
        need_mass: bool,
    ) -> Result<(Geom, Option<GeomMass>, Option<MeshRef>), MjcfImportError> {
        let v = View::new(c, "geom", class, self.defaults)?;
        let kind = v.raw("type").unwrap_or("sphere").to_string();
        let mut size = v.numbers("size")?.unwrap_or_default();
        let (pos, quat) = match v.fixed("fromto", 6)? {
            Some(f) => {
                let a = DVec3::new(f[0], f[1], f[2]);
                let b = DVec3::new(f[3], f[4], f[5]);
                let d = b - a;
                if d.length() < 1e-12 {
                    return Err(c.error("fromto: the two points coincide"));
                }
                size.resize(size.len().max(1), 0.0);
                size.truncate(1);
                size.push(0.5 * d.length());
                (
                    0.5 * (a + b),
                    DQuat::from_rotation_arc(DVec3::Z, d.normalize()),
                )
            }
            None => (
                v.vec3_or("pos", DVec3::ZERO)?,
                v.orientation(self.compiler)?,
            ),
        };
        let geom = Geom {
            body: body.to_string(),
            kind: kind.clone(),
            size: size.clone(),
            pos,
            quat,
        };
        let group = v.f64_or("group", 0.0)? as i64;
        let [g0, g1] = self.compiler.inertia_groups;
        let gives_mass =
            need_mass && (g0..=g1).contains(&group) && kind != "plane" && kind != "hfield";
        let mesh_asset = if kind == "mesh" {
            let Some(m) = v.raw("mesh") else {
                return Err(c.error(format!("mesh geom '{name}' names no mesh asset")));
            };
            match self.meshes.get(m) {
                Some(a) => Some(a.clone()),
                None => return Err(c.error(format!("geom '{name}': unknown mesh asset '{m}'"))),
            }
        } else {
            None
        };
        let mass = if gives_mass {
            let explicit = v.fixed("mass", 1)?.map(|m| m[0]);
            let density = v.f64_or("density", 1000.0)?;
            let m = match &mesh_asset {
                Some(a) => {
                    let (m, note) =
                        super::inertia::mesh_mass(c, &a.path, a.scale, density, explicit)?;
                    self.out.warnings.extend(note);
                    m
                }
                None => primitive_mass(c, &kind, &size, density, explicit)?,
            };
            Some(m.placed(pos, quat))
        } else {
            None
        };
        let mesh = mesh_asset.and_then(|a| {
            let units = if a.scale == DVec3::ONE {
                MeshUnits::Metre
            } else if a.scale == DVec3::splat(1e-3) {
                MeshUnits::Millimetre
            } else if a.scale == DVec3::splat(1e-2) {
                MeshUnits::Centimetre
            } else {
                self.out.warnings.push(format!(
                    "{}:{}: mesh '{}' has scale {:?}, which is not mm, cm or m: not attached for display",
                    c.file, c.line, a.declared, a.scale
                ));
                return None;
            };
            if !a.path.is_file() {
                self.out.warnings.push(format!(
                    "{}:{}: mesh file {} not found: not attached for display",
                    c.file,
                    c.line,
                    a.path.display()
                ));
                return None;
            }
            Some(MeshRef {
                declared: a.declared,
                path: a.path,
                units,
                offset: offset(pos, quat),
            })
        });
        Ok((geom, mass, mesh))
    }

    fn joint(&self, c: &El, class: &str, body: &str, k: usize) -> Result<MjJoint, MjcfImportError> {
        let v = View::new(c, "joint", class, self.defaults)?;
        let kind: &'static str = if c.name == "freejoint" {
            "free"
        } else {
            match v.raw("type").unwrap_or("hinge") {
                "hinge" => "hinge",
                "slide" => "slide",
                "ball" => "ball",
                "free" => "free",
                other => {
                    return Err(c.error(format!(
                        "joint type \"{other}\": use hinge, slide, ball or free"
                    )));
                }
            }
        };
        let name = c
            .attr("name")
            .map(str::to_string)
            .unwrap_or_else(|| format!("{body}_joint{k}"));
        let angle = if kind == "slide" {
            1.0
        } else {
            self.compiler.angle_factor()
        };
        let axis = v.vec3_or("axis", DVec3::Z)?;
        if axis.length() < 1e-12 {
            return Err(c.error(format!(
                "joint '{name}': the axis is zero; give a direction"
            )));
        }
        let range = v.fixed("range", 2)?.map(|r| [r[0] * angle, r[1] * angle]);
        let limited = match v.raw("limited").unwrap_or("auto") {
            "true" => true,
            "false" => false,
            "auto" => self.compiler.autolimits && range.is_some(),
            other => {
                return Err(c.error(format!(
                    "limited=\"{other}\": use \"true\", \"false\" or \"auto\""
                )));
            }
        };
        if let (true, Some(r)) = (limited, range)
            && r[0] >= r[1]
            && kind != "ball"
        {
            return Err(c.error(format!(
                "joint '{name}': range {} {} is empty; give the lower limit first",
                r[0] / angle,
                r[1] / angle
            )));
        }
        Ok(MjJoint {
            name,
            kind,
            pos: v.vec3_or("pos", DVec3::ZERO)?,
            axis: axis.normalize(),
            reference: v.f64_or("ref", 0.0)? * angle,
            range: range.filter(|_| limited),
        })
    }

    fn body(&mut self, el: &El, parent: &str, inherited: &str) -> Result<(), MjcfImportError> {
        self.counter += 1;
        let name = el
            .attr("name")
            .map(str::to_string)
            .unwrap_or_else(|| format!("body{}", self.counter));
        if name == GROUND || self.model.body_index(&name).is_some() {
            return Err(el.error(format!(
                "body '{name}' is defined twice (or is named like the world)"
            )));
        }
        let class = el.attr("childclass").unwrap_or(inherited).to_string();
        if !self.defaults.has(&class) {
            return Err(el.error(format!("childclass '{class}' is not defined")));
        }
        let v = View::new(el, "body", "main", self.defaults)?;
        let pos = v.vec3_or("pos", DVec3::ZERO)?;
        let quat = v.orientation(self.compiler)?;
        let mut joints: Vec<MjJoint> = Vec::new();
        for (k, c) in el.children.iter().enumerate() {
            if c.name != "joint" && c.name != "freejoint" {
                continue;
            }
            let j = self.joint(c, &class, &name, k)?;
            if self.out.joints.contains_key(&j.name) || joints.iter().any(|o| o.name == j.name) {
                return Err(c.error(format!("joint '{}' is defined twice", j.name)));
            }
            if j.kind == "free" && parent != GROUND {
                return Err(c.error(format!(
                    "free joint '{}' is in body '{name}', which is not a child of <worldbody>; \
                     MuJoCo allows free joints only in top-level bodies",
                    j.name
                )));
            }
            joints.push(j);
        }
        self.place(el, &name, parent, pos, quat, &joints)?;
        let index = self.model.bodies.len();
        self.model.bodies.push(Body {
            name: name.clone(),
            mass: 0.0,
            com: DVec3::ZERO,
            inertia: DMat3::ZERO,
            meshes: Vec::new(),
            declared_at: None,
        });
        let inertial = el.children_named("inertial").next();
        let from_geoms = match self.compiler.inertia_from_geom {
            InertiaFromGeom::Always => true,
            InertiaFromGeom::Never => false,
            InertiaFromGeom::Auto => inertial.is_none(),
        };
        let (masses, meshes) = self.contents(el, &name, &class, Some(from_geoms))?;
        let mass = match (from_geoms, inertial) {
            (true, _) => combine(&masses),
            (false, Some(i)) => super::inertia::inertial(i, self.compiler, self.defaults)?,
            (false, None) => GeomMass::default(),
        };
        let b = &mut self.model.bodies[index];
        b.mass = mass.mass;
        b.com = mass.com;
        b.inertia = mass.inertia;
        b.meshes = meshes;
        Ok(())
    }

    /// Adds the engine joints (and intermediate bodies) that place body `name` on `parent`.
    fn place(
        &mut self,
        el: &El,
        name: &str,
        parent: &str,
        pos: DVec3,
        quat: DQuat,
        joints: &[MjJoint],
    ) -> Result<(), MjcfImportError> {
        if joints.is_empty() {
            let weld = self.unique_joint_name(format!("{name}_weld"));
            self.model.joints.push(Joint {
                name: weld,
                joint_type: JointType::Weld,
                parent: parent.to_string(),
                child: name.to_string(),
                parent_offset: offset(pos, quat),
                child_offset: Offset::default(),
                coordinates: Vec::new(),
                transform: SpatialTransform::weld(),
                declared_at: None,
            });
            return Ok(());
        }
        let runs = runs(joints);
        let n = runs.len();
        let mut from = parent.to_string();
        for (k, run) in runs.iter().enumerate() {
            let to = if k + 1 == n {
                name.to_string()
            } else {
                let i = format!("{name}/{}", k + 1);
                if self.model.body_index(&i).is_some() {
                    return Err(el.error(format!(
                        "body '{name}' needs a massless body '{i}' between its joints, and a body \
                         of that name exists; rename it"
                    )));
                }
                self.model.bodies.push(Body {
                    name: i.clone(),
                    mass: 0.0,
                    com: DVec3::ZERO,
                    inertia: DMat3::ZERO,
                    meshes: Vec::new(),
                    declared_at: None,
                });
                self.out.warnings.push(format!(
                    "{}:{}: body '{name}': its joints do not fit one engine joint (slides, then up to \
                     three hinges about one anchor); massless body '{i}' added between them",
                    el.file, el.line
                ));
                i
            };
            let anchor = run
                .iter()
                .find(|j| j.kind == "hinge" || j.kind == "ball")
                .map_or(DVec3::ZERO, |j| j.pos);
            let parent_offset = if k == 0 {
                if run[0].kind == "free" {
                    Offset::default()
                } else {
                    offset(pos + quat * anchor, quat)
                }
            } else {
                offset(anchor, DQuat::IDENTITY)
            };
            let before = self.model.coordinates.len();
            let mut joint = self.run_joint(run, &from, &to, parent_offset, anchor, pos, quat)?;
            for c in &self.model.coordinates[before..] {
                if self.model.coordinates[..before]
                    .iter()
                    .any(|o| o.name == c.name)
                {
                    return Err(el.error(format!(
                        "body '{name}': coordinate '{}' of its joints is also another joint's \
                         coordinate; rename one of the joints",
                        c.name
                    )));
                }
            }
            joint.name = self.unique_joint_name(joint.name);
            self.model.joints.push(joint);
            from = to;
        }
        Ok(())
    }

    /// `name`, or `name#2`, `name#3`… when an engine joint already has it (engine joint names
    /// are derived from MJCF names, which may repeat them).
    fn unique_joint_name(&self, name: String) -> String {
        let taken = |n: &str| self.model.joints.iter().any(|j| j.name == n);
        if !taken(&name) {
            return name;
        }
        (2..)
            .map(|k| format!("{name}#{k}"))
            .find(|n| !taken(n))
            .expect("an unused name")
    }

    /// One engine joint for a run of joints; adds their coordinates.
    #[allow(clippy::too_many_arguments)]
    fn run_joint(
        &mut self,
        run: &[MjJoint],
        parent: &str,
        child: &str,
        parent_offset: Offset,
        anchor: DVec3,
        body_pos: DVec3,
        body_quat: DQuat,
    ) -> Result<Joint, MjcfImportError> {
        let mut rotations = vec![];
        let mut translations = vec![];
        let mut names = vec![];
        let shifted = |local: usize, reference: f64| AxisTerm {
            coordinate: local,
            function: CoordinateFunction::Linear {
                slope: 1.0,
                intercept: -reference,
            },
        };
        let mut jt = JointType::Custom;
        for j in run {
            match j.kind {
                "hinge" | "slide" => {
                    let (kind, axes) = if j.kind == "hinge" {
                        (CoordinateKind::Rotational, &mut rotations)
                    } else {
                        (CoordinateKind::Translational, &mut translations)
                    };
                    let c = add_coordinate(
                        self.model,
                        &mut names,
                        j.name.clone(),
                        kind,
                        j.reference,
                        j.range,
                    );
                    axes.push(TransformAxis {
                        axis: j.axis,
                        terms: vec![shifted(c, j.reference)],
                    });
                    self.record(j, &names[c..=c]);
                }
                "ball" => {
                    jt = JointType::Ball;
                    let limit = j.range.map(|r| r[1].abs());
                    for (suffix, axis) in [("rx", DVec3::X), ("ry", DVec3::Y), ("rz", DVec3::Z)] {
                        let c = add_coordinate(
                            self.model,
                            &mut names,
                            format!("{}_{suffix}", j.name),
                            CoordinateKind::Rotational,
                            0.0,
                            limit.map(|l| [-l, l]),
                        );
                        rotations.push(TransformAxis::driven(axis, c));
                    }
                    self.record(j, &names);
                }
                _ => {
                    jt = JointType::Free;
                    let angles = xyz_angles(body_quat);
                    for (i, (suffix, axis)) in
                        [("tx", DVec3::X), ("ty", DVec3::Y), ("tz", DVec3::Z)]
                            .into_iter()
                            .enumerate()
                    {
                        let c = add_coordinate(
                            self.model,
                            &mut names,
                            format!("{}_{suffix}", j.name),
                            CoordinateKind::Translational,
                            body_pos[i],
                            None,
                        );
                        translations.push(TransformAxis::driven(axis, c));
                    }
                    for (i, (suffix, axis)) in
                        [("rx", DVec3::X), ("ry", DVec3::Y), ("rz", DVec3::Z)]
                            .into_iter()
                            .enumerate()
                    {
                        let c = add_coordinate(
                            self.model,
                            &mut names,
                            format!("{}_{suffix}", j.name),
                            CoordinateKind::Rotational,
                            angles[i],
                            None,
                        );
                        rotations.push(TransformAxis::driven(axis, c));
                    }
                    self.record(j, &names);
                }
            }
        }
        let fill = [DVec3::X, DVec3::Y, DVec3::Z];
        let pad = |mut v: Vec<TransformAxis>| {
            for a in fill.iter().skip(v.len()) {
                v.push(TransformAxis::fixed(*a));
            }
            let [a, b, c]: [TransformAxis; 3] = v.try_into().expect("at most three axes per run");
            [a, b, c]
        };
        Ok(Joint {
            name: run
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join("+"),
            joint_type: jt,
            parent: parent.to_string(),
            child: child.to_string(),
            parent_offset,
            child_offset: offset(anchor, DQuat::IDENTITY),
            coordinates: names,
            transform: SpatialTransform {
                rotations: pad(rotations),
                translations: pad(translations),
            },
            declared_at: None,
        })
    }

    fn record(&mut self, j: &MjJoint, coordinates: &[String]) {
        let start = coordinates.len().saturating_sub(match j.kind {
            "ball" => 3,
            "free" => 6,
            _ => 1,
        });
        self.out.joints.insert(
            j.name.clone(),
            JointInfo {
                kind: j.kind,
                reference: j.reference,
                coordinates: coordinates[start..].to_vec(),
            },
        );
    }
}
