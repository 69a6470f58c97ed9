//! [`Model`] → OpenSim 4.6 `.osim` text: bodies with meshes and wrap surfaces, joints (named
//! OpenSim types where the engine's type has one, `CustomJoint` otherwise) with their frames and
//! coordinates, coupler constraints, muscles (`Millard2012EquilibriumMuscle`; `PathActuator` for
//! paths without fibre length) with path points and wraps, and coordinate actuators.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so import → export → import
//! reproduces every value exactly. Limitation: a transform axis driven by several coordinate terms
//! (possible in scene-built models, never in imported ones) keeps only its first non-constant term;
//! [`export_osim`] records that in an XML comment.

use std::fmt::Write as _;

use glam::DVec3;
use paleomech_engine::kinematics::JointType;
use paleomech_engine::kinematics::TransformAxis;
use paleomech_engine::kinematics::{CoordinateFunction, PiecewiseKind};
use paleomech_engine::model::{
    Body, GROUND, Joint, MeshRef, Model, Muscle, Offset, PathPointKind, WrapShape, WrapSurface,
};
use paleomech_engine::paths::{Axis, EllipsoidMethod, WrapSide};

/// Escapes text for XML content and attribute values.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    format!("{v:?}")
}

fn v3(v: DVec3) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

fn nums(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

fn frame_path(body: &str) -> String {
    if body == GROUND {
        "/ground".to_string()
    } else {
        format!("/bodyset/{}", esc(body))
    }
}

/// Writes a function element `<Type name="...">` (or without a name when `name` is None).
fn function_xml(out: &mut String, f: &CoordinateFunction, name: Option<&str>, indent: &str) {
    let attr = name
        .map(|n| format!(" name=\"{}\"", esc(n)))
        .unwrap_or_default();
    match f {
        CoordinateFunction::Constant(v) => {
            let _ = writeln!(
                out,
                "{indent}<Constant{attr}><value>{}</value></Constant>",
                num(*v)
            );
        }
        CoordinateFunction::Linear { slope, intercept } => {
            let _ = writeln!(
                out,
                "{indent}<LinearFunction{attr}><coefficients>{} {}</coefficients></LinearFunction>",
                num(*slope),
                num(*intercept)
            );
        }
        CoordinateFunction::Polynomial(c) => {
            let _ = writeln!(
                out,
                "{indent}<PolynomialFunction{attr}><coefficients>{}</coefficients></PolynomialFunction>",
                nums(c)
            );
        }
        CoordinateFunction::SimmSpline(s) => {
            let _ = writeln!(
                out,
                "{indent}<SimmSpline{attr}><x>{}</x><y>{}</y></SimmSpline>",
                nums(s.x()),
                nums(s.y())
            );
        }
        CoordinateFunction::Piecewise(p) => {
            let t = match p.kind() {
                PiecewiseKind::Linear => "PiecewiseLinearFunction",
                PiecewiseKind::Constant => "PiecewiseConstantFunction",
            };
            let (x, y) = (nums(p.x()), nums(p.y()));
            let _ = writeln!(out, "{indent}<{t}{attr}><x>{x}</x><y>{y}</y></{t}>");
        }
        CoordinateFunction::Multiplier { scale, function } => {
            let _ = writeln!(out, "{indent}<MultiplierFunction{attr}>");
            let _ = writeln!(out, "{indent}\t<function>");
            function_xml(out, function, None, &format!("{indent}\t\t"));
            let _ = writeln!(out, "{indent}\t</function>");
            let _ = writeln!(out, "{indent}\t<scale>{}</scale>", num(*scale));
            let _ = writeln!(out, "{indent}</MultiplierFunction>");
        }
    }
}

fn side_str(s: WrapSide) -> String {
    match s {
        WrapSide::All => "all".to_string(),
        WrapSide::Constrained { axis, sign } => {
            let a = match axis {
                Axis::X => "x",
                Axis::Y => "y",
                Axis::Z => "z",
            };
            format!("{}{a}", if sign < 0 { '-' } else { '+' })
        }
    }
}

fn wrap_xml(out: &mut String, w: &WrapSurface, indent: &str) {
    let (t, props) = match w.shape {
        WrapShape::Sphere(s) => ("WrapSphere", format!("<radius>{}</radius>", num(s.radius))),
        WrapShape::Cylinder(c) => (
            "WrapCylinder",
            format!(
                "<radius>{}</radius><length>{}</length>",
                num(c.radius),
                num(c.length)
            ),
        ),
        WrapShape::Ellipsoid(e) => (
            "WrapEllipsoid",
            format!("<dimensions>{}</dimensions>", v3(e.radii)),
        ),
        WrapShape::Torus(t) => (
            "WrapTorus",
            format!(
                "<inner_radius>{}</inner_radius><outer_radius>{}</outer_radius>",
                num(t.inner_radius),
                num(t.outer_radius)
            ),
        ),
    };
    let _ = writeln!(out, "{indent}<{t} name=\"{}\">", esc(&w.name));
    let _ = writeln!(out, "{indent}\t<active>{}</active>", w.active);
    let _ = writeln!(
        out,
        "{indent}\t<xyz_body_rotation>{}</xyz_body_rotation>",
        v3(w.offset.orientation_xyz)
    );
    let _ = writeln!(
        out,
        "{indent}\t<translation>{}</translation>",
        v3(w.offset.translation)
    );
    let _ = writeln!(out, "{indent}\t<quadrant>{}</quadrant>", side_str(w.side));
    let _ = writeln!(out, "{indent}\t{props}");
    let _ = writeln!(out, "{indent}</{t}>");
}

fn wrap_set(out: &mut String, model: &Model, body: &str, indent: &str) {
    let ws: Vec<&WrapSurface> = model
        .wrap_surfaces
        .iter()
        .filter(|w| w.body == body)
        .collect();
    if ws.is_empty() {
        return;
    }
    let _ = writeln!(out, "{indent}<WrapObjectSet name=\"wrapobjectset\">");
    let _ = writeln!(out, "{indent}\t<objects>");
    for w in ws {
        wrap_xml(out, w, &format!("{indent}\t\t"));
    }
    let _ = writeln!(out, "{indent}\t</objects>");
    let _ = writeln!(out, "{indent}</WrapObjectSet>");
}

fn frame_xml(out: &mut String, name: &str, body: &str, o: &Offset, indent: &str) {
    let _ = writeln!(out, "{indent}<PhysicalOffsetFrame name=\"{name}\">");
    let _ = writeln!(
        out,
        "{indent}\t<socket_parent>{}</socket_parent>",
        frame_path(body)
    );
    let _ = writeln!(
        out,
        "{indent}\t<translation>{}</translation>",
        v3(o.translation)
    );
    let _ = writeln!(
        out,
        "{indent}\t<orientation>{}</orientation>",
        v3(o.orientation_xyz)
    );
    let _ = writeln!(out, "{indent}</PhysicalOffsetFrame>");
}

/// The OpenSim element for one transform axis; returns a comment when terms were dropped.
fn axis_xml(out: &mut String, name: &str, a: &TransformAxis, joint: &Joint, indent: &str) {
    let non_const: Vec<_> = a
        .terms
        .iter()
        .filter(|t| !matches!(t.function, CoordinateFunction::Constant(_)))
        .collect();
    let _ = writeln!(out, "{indent}<TransformAxis name=\"{name}\">");
    if non_const.len() + usize::from(non_const.len() < a.terms.len()) > 1 {
        let _ = writeln!(
            out,
            "{indent}\t<!-- paleomech: this axis had {} terms; only the first non-constant one is exported -->",
            a.terms.len()
        );
    }
    match non_const.first() {
        Some(t) => {
            let cname = joint
                .coordinates
                .get(t.coordinate)
                .cloned()
                .unwrap_or_default();
            let _ = writeln!(out, "{indent}\t<coordinates>{}</coordinates>", esc(&cname));
            let _ = writeln!(out, "{indent}\t<axis>{}</axis>", v3(a.axis));
            function_xml(out, &t.function, Some("function"), &format!("{indent}\t"));
        }
        None => {
            let c: f64 = a
                .terms
                .iter()
                .map(|t| match t.function {
                    CoordinateFunction::Constant(v) => v,
                    _ => 0.0,
                })
                .sum();
            let _ = writeln!(out, "{indent}\t<coordinates></coordinates>");
            let _ = writeln!(out, "{indent}\t<axis>{}</axis>", v3(a.axis));
            function_xml(
                out,
                &CoordinateFunction::Constant(c),
                Some("function"),
                &format!("{indent}\t"),
            );
        }
    }
    let _ = writeln!(out, "{indent}</TransformAxis>");
}

fn joint_xml(out: &mut String, model: &Model, j: &Joint, indent: &str) {
    let t = match j.joint_type {
        JointType::Pin => "PinJoint",
        JointType::Universal => "UniversalJoint",
        JointType::Ball => "BallJoint",
        JointType::Weld => "WeldJoint",
        JointType::Slider => "SliderJoint",
        JointType::Free => "FreeJoint",
        JointType::Custom | JointType::Jcs => "CustomJoint",
    };
    let i1 = format!("{indent}\t");
    let i2 = format!("{indent}\t\t");
    let _ = writeln!(out, "{indent}<{t} name=\"{}\">", esc(&j.name));
    let _ = writeln!(
        out,
        "{i1}<socket_parent_frame>parent_offset</socket_parent_frame>"
    );
    let _ = writeln!(
        out,
        "{i1}<socket_child_frame>child_offset</socket_child_frame>"
    );
    if !j.coordinates.is_empty() {
        let _ = writeln!(out, "{i1}<coordinates>");
        for cname in &j.coordinates {
            let Some(c) = model.coordinates.iter().find(|c| &c.name == cname) else {
                continue;
            };
            let _ = writeln!(out, "{i2}<Coordinate name=\"{}\">", esc(&c.name));
            let _ = writeln!(
                out,
                "{i2}\t<default_value>{}</default_value>",
                num(c.default)
            );
            let _ = writeln!(
                out,
                "{i2}\t<range>{} {}</range>",
                num(c.range[0]),
                num(c.range[1])
            );
            let _ = writeln!(out, "{i2}\t<clamped>{}</clamped>", c.clamped);
            let _ = writeln!(out, "{i2}\t<locked>{}</locked>", c.locked);
            let _ = writeln!(out, "{i2}</Coordinate>");
        }
        let _ = writeln!(out, "{i1}</coordinates>");
    }
    let _ = writeln!(out, "{i1}<frames>");
    frame_xml(out, "parent_offset", &j.parent, &j.parent_offset, &i2);
    frame_xml(out, "child_offset", &j.child, &j.child_offset, &i2);
    let _ = writeln!(out, "{i1}</frames>");
    if t == "CustomJoint" {
        let _ = writeln!(out, "{i1}<SpatialTransform>");
        let names = [
            "rotation1",
            "rotation2",
            "rotation3",
            "translation1",
            "translation2",
            "translation3",
        ];
        for (k, a) in j
            .transform
            .rotations
            .iter()
            .chain(j.transform.translations.iter())
            .enumerate()
        {
            axis_xml(out, names[k], a, j, &i2);
        }
        let _ = writeln!(out, "{i1}</SpatialTransform>");
    }
    let _ = writeln!(out, "{indent}</{t}>");
}

/// Socket path of a coordinate: `/jointset/<joint>/<coordinate>`.
fn coordinate_path(model: &Model, c: &str) -> String {
    let j = model
        .joints
        .iter()
        .find(|j| j.coordinates.iter().any(|x| x == c))
        .map(|j| j.name.as_str())
        .unwrap_or("");
    format!("/jointset/{}/{}", esc(j), esc(c))
}

fn muscle_xml(out: &mut String, model: &Model, m: &Muscle, indent: &str) {
    let actuator_only = m.optimal_fibre_length <= 0.0;
    let t = if actuator_only {
        "PathActuator"
    } else {
        "Millard2012EquilibriumMuscle"
    };
    let i1 = format!("{indent}\t");
    let i2 = format!("{indent}\t\t");
    let i3 = format!("{indent}\t\t\t");
    let i4 = format!("{indent}\t\t\t\t");
    let _ = writeln!(out, "{indent}<{t} name=\"{}\">", esc(&m.name));
    let _ = writeln!(out, "{i1}<GeometryPath name=\"path\">");
    let _ = writeln!(out, "{i2}<PathPointSet>");
    let _ = writeln!(out, "{i3}<objects>");
    for p in &m.points {
        let pt = match p.kind {
            PathPointKind::Fixed => "PathPoint",
            PathPointKind::Conditional { .. } => "ConditionalPathPoint",
            PathPointKind::Moving { .. } => "MovingPathPoint",
        };
        let _ = writeln!(out, "{i4}<{pt} name=\"{}\">", esc(&p.name));
        let _ = writeln!(
            out,
            "{i4}\t<socket_parent_frame>{}</socket_parent_frame>",
            frame_path(&p.body)
        );
        match &p.kind {
            PathPointKind::Fixed => {
                let _ = writeln!(out, "{i4}\t<location>{}</location>", v3(p.location));
            }
            PathPointKind::Conditional { coordinate, range } => {
                let _ = writeln!(out, "{i4}\t<location>{}</location>", v3(p.location));
                let _ = writeln!(
                    out,
                    "{i4}\t<socket_coordinate>{}</socket_coordinate>",
                    coordinate_path(model, coordinate)
                );
                let _ = writeln!(
                    out,
                    "{i4}\t<range>{} {}</range>",
                    num(range[0]),
                    num(range[1])
                );
            }
            PathPointKind::Moving { x, y, z } => {
                // Every component needs a coordinate socket; a fixed component is a Constant of
                // any of the point's coordinates.
                let any = [x, y, z]
                    .iter()
                    .find_map(|c| c.as_ref().map(|c| c.coordinate.clone()))
                    .or_else(|| model.coordinates.first().map(|c| c.name.clone()))
                    .unwrap_or_default();
                let loc = p.location.to_array();
                for (k, (axis, c)) in [("x", x), ("y", y), ("z", z)].into_iter().enumerate() {
                    let (coord, f) = match c {
                        Some(c) => (c.coordinate.clone(), c.function.clone()),
                        None => (any.clone(), CoordinateFunction::Constant(loc[k])),
                    };
                    let _ = writeln!(
                        out,
                        "{i4}\t<socket_{axis}_coordinate>{}</socket_{axis}_coordinate>",
                        coordinate_path(model, &coord)
                    );
                    let _ = writeln!(out, "{i4}\t<{axis}_location>");
                    function_xml(out, &f, None, &format!("{i4}\t\t"));
                    let _ = writeln!(out, "{i4}\t</{axis}_location>");
                }
            }
        }
        let _ = writeln!(out, "{i4}</{pt}>");
    }
    let _ = writeln!(out, "{i3}</objects>");
    let _ = writeln!(out, "{i2}</PathPointSet>");
    if !m.wraps.is_empty() {
        let _ = writeln!(out, "{i2}<PathWrapSet>");
        let _ = writeln!(out, "{i3}<objects>");
        for (k, w) in m.wraps.iter().enumerate() {
            let method = match w.method {
                EllipsoidMethod::Hybrid => "hybrid",
                EllipsoidMethod::Midpoint => "midpoint",
                EllipsoidMethod::Axial => "axial",
            };
            let _ = writeln!(out, "{i4}<PathWrap name=\"pathwrap{}\">", k + 1);
            let _ = writeln!(out, "{i4}\t<wrap_object>{}</wrap_object>", esc(&w.surface));
            let _ = writeln!(out, "{i4}\t<method>{method}</method>");
            let r = w.range.unwrap_or([-1, -1]);
            let _ = writeln!(out, "{i4}\t<range>{} {}</range>", r[0], r[1]);
            let _ = writeln!(out, "{i4}</PathWrap>");
        }
        let _ = writeln!(out, "{i3}</objects>");
        let _ = writeln!(out, "{i2}</PathWrapSet>");
    }
    let _ = writeln!(out, "{i1}</GeometryPath>");
    if actuator_only {
        let _ = writeln!(out, "{i1}<optimal_force>{}</optimal_force>", num(m.fmax));
    } else {
        let _ = writeln!(
            out,
            "{i1}<max_isometric_force>{}</max_isometric_force>",
            num(m.fmax)
        );
        let _ = writeln!(
            out,
            "{i1}<optimal_fiber_length>{}</optimal_fiber_length>",
            num(m.optimal_fibre_length)
        );
        let _ = writeln!(
            out,
            "{i1}<tendon_slack_length>{}</tendon_slack_length>",
            num(m.tendon_slack_length)
        );
        let _ = writeln!(
            out,
            "{i1}<pennation_angle_at_optimal>{}</pennation_angle_at_optimal>",
            num(m.pennation_angle)
        );
    }
    let _ = writeln!(out, "{indent}</{t}>");
}

fn mesh_xml(out: &mut String, body: &str, k: usize, mesh: &MeshRef, indent: &str) {
    let _ = writeln!(
        out,
        "{indent}<Mesh name=\"{}_geom_{}\"><scale_factors>{s} {s} {s}</scale_factors><mesh_file>{}</mesh_file></Mesh>",
        esc(body),
        k + 1,
        esc(&mesh.declared),
        s = num(mesh.units.to_metres())
    );
}

/// A body's meshes. When every mesh sits in the body frame they go into the body's
/// `<attached_geometry>`; otherwise each mesh gets its own `PhysicalOffsetFrame`
/// `<body>_geom_frame_<k>` (socket `..`, the mesh's offset) in the body's `<components>`, in
/// order, so that re-import reproduces both the offsets and the mesh order (the importer reads
/// component frames before the body's own geometry).
fn mesh_geometry(out: &mut String, b: &Body, i: &str) {
    if b.meshes.is_empty() {
        return;
    }
    if b.meshes.iter().all(|m| m.offset == Offset::default()) {
        let _ = writeln!(out, "{i}<attached_geometry>");
        for (k, mesh) in b.meshes.iter().enumerate() {
            mesh_xml(out, &b.name, k, mesh, &format!("{i}\t"));
        }
        let _ = writeln!(out, "{i}</attached_geometry>");
        return;
    }
    let _ = writeln!(out, "{i}<components>");
    for (k, mesh) in b.meshes.iter().enumerate() {
        let _ = writeln!(
            out,
            "{i}\t<PhysicalOffsetFrame name=\"{}_geom_frame_{}\">",
            esc(&b.name),
            k + 1
        );
        let _ = writeln!(out, "{i}\t\t<attached_geometry>");
        mesh_xml(out, &b.name, k, mesh, &format!("{i}\t\t\t"));
        let _ = writeln!(out, "{i}\t\t</attached_geometry>");
        let _ = writeln!(out, "{i}\t\t<socket_parent>..</socket_parent>");
        let _ = writeln!(
            out,
            "{i}\t\t<translation>{}</translation>",
            v3(mesh.offset.translation)
        );
        let _ = writeln!(
            out,
            "{i}\t\t<orientation>{}</orientation>",
            v3(mesh.offset.orientation_xyz)
        );
        let _ = writeln!(out, "{i}\t</PhysicalOffsetFrame>");
    }
    let _ = writeln!(out, "{i}</components>");
}

/// The model as an OpenSim 4.6 document (`Version="40600"`). Mesh files are written as declared
/// (relative to the folder OpenSim searches: the model's `Geometry/` or a geometry search path).
pub fn export_osim(model: &Model) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n");
    out.push_str("<OpenSimDocument Version=\"40600\">\n");
    let _ = writeln!(out, "\t<Model name=\"{}\">", esc(&model.name));
    out.push_str("\t\t<Ground name=\"ground\">\n");
    wrap_set(&mut out, model, GROUND, "\t\t\t");
    out.push_str("\t\t</Ground>\n");
    out.push_str("\t\t<gravity>0 -9.80665 0</gravity>\n");
    out.push_str("\t\t<credits>Exported by Paleomech</credits>\n");
    out.push_str("\t\t<length_units>meters</length_units>\n");
    out.push_str("\t\t<force_units>N</force_units>\n");
    out.push_str("\t\t<BodySet name=\"bodyset\">\n\t\t\t<objects>\n");
    for b in &model.bodies {
        let i = "\t\t\t\t\t";
        let _ = writeln!(out, "\t\t\t\t<Body name=\"{}\">", esc(&b.name));
        let m = b.inertia;
        let _ = writeln!(out, "{i}<mass>{}</mass>", num(b.mass));
        let _ = writeln!(out, "{i}<mass_center>{}</mass_center>", v3(b.com));
        let _ = writeln!(
            out,
            "{i}<inertia>{}</inertia>",
            nums(&[
                m.col(0).x,
                m.col(1).y,
                m.col(2).z,
                m.col(1).x,
                m.col(2).x,
                m.col(2).y
            ])
        );
        mesh_geometry(&mut out, b, i);
        wrap_set(&mut out, model, &b.name, i);
        out.push_str("\t\t\t\t</Body>\n");
    }
    out.push_str("\t\t\t</objects>\n\t\t</BodySet>\n");
    out.push_str("\t\t<JointSet name=\"jointset\">\n\t\t\t<objects>\n");
    for j in &model.joints {
        joint_xml(&mut out, model, j, "\t\t\t\t");
    }
    out.push_str("\t\t\t</objects>\n\t\t</JointSet>\n");
    out.push_str("\t\t<ConstraintSet name=\"constraintset\">\n\t\t\t<objects>\n");
    for c in &model.couplers {
        let i = "\t\t\t\t\t";
        let _ = writeln!(
            out,
            "\t\t\t\t<CoordinateCouplerConstraint name=\"{}\">",
            esc(&c.name)
        );
        let _ = writeln!(out, "{i}<isEnforced>true</isEnforced>");
        let _ = writeln!(out, "{i}<coupled_coordinates_function>");
        function_xml(&mut out, &c.function, None, &format!("{i}\t"));
        let _ = writeln!(out, "{i}</coupled_coordinates_function>");
        let _ = writeln!(
            out,
            "{i}<independent_coordinate_names>{}</independent_coordinate_names>",
            esc(&c.independent)
        );
        let _ = writeln!(
            out,
            "{i}<dependent_coordinate_name>{}</dependent_coordinate_name>",
            esc(&c.dependent)
        );
        out.push_str("\t\t\t\t</CoordinateCouplerConstraint>\n");
    }
    out.push_str("\t\t\t</objects>\n\t\t</ConstraintSet>\n");
    out.push_str("\t\t<ForceSet name=\"forceset\">\n\t\t\t<objects>\n");
    for m in &model.muscles {
        muscle_xml(&mut out, model, m, "\t\t\t\t");
    }
    for a in &model.actuators {
        let i = "\t\t\t\t\t";
        let _ = writeln!(
            out,
            "\t\t\t\t<CoordinateActuator name=\"{}\">",
            esc(&a.name)
        );
        if a.min_control.is_finite() {
            let _ = writeln!(out, "{i}<min_control>{}</min_control>", num(a.min_control));
        }
        if a.max_control.is_finite() {
            let _ = writeln!(out, "{i}<max_control>{}</max_control>", num(a.max_control));
        }
        let _ = writeln!(out, "{i}<coordinate>{}</coordinate>", esc(&a.coordinate));
        let _ = writeln!(
            out,
            "{i}<optimal_force>{}</optimal_force>",
            num(a.optimal_force)
        );
        out.push_str("\t\t\t\t</CoordinateActuator>\n");
    }
    out.push_str("\t\t\t</objects>\n\t\t</ForceSet>\n");
    out.push_str("\t</Model>\n</OpenSimDocument>\n");
    out
}
