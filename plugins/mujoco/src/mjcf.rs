//! Writes the MJCF document of a MuJoCo-equivalent model ([`crate::approximate`]) with its
//! kinematics ([`crate::joints`]): bodies with inertias, hinge and slide joints, mesh geoms, wrap
//! geoms with side sites, path-point sites, spatial tendons, joint equalities and `<muscle>`
//! actuators. Numbers are written with Rust's shortest round-trip formatting, so MuJoCo reads
//! back the same f64 values.

use std::fmt::Write as _;

use glam::{DAffine3, DMat3, DQuat, DVec3};
use paleomech_engine::model::{GROUND, Model, WrapShape, WrapSide};

use crate::approximate::sees_side;

use crate::joints::{MjJointKind, MjKinematics};
use crate::substitution::span;

/// Distance of a side site from its wrap geom's centre, in geom radii: far out along the side
/// axis, where MuJoCo's side-site rule is the one
/// [`WrapMode::MuJoCo`](paleomech_engine::model::WrapMode::MuJoCo) computes.
pub const SIDE_SITE_DISTANCE: f64 = 1000.0;

/// Muscle operating range in optimal fibre lengths (MuJoCo's default `range` of `<muscle>`).
pub const MUSCLE_RANGE: [f64; 2] = [0.75, 1.05];

/// A mesh geom to write: body, MJCF asset name and file (relative to the XML file).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshAsset {
    /// Body the mesh belongs to.
    pub body: String,
    /// Asset name.
    pub name: String,
    /// File path relative to the MJCF file.
    pub file: String,
}

/// `x` as MJCF text (shortest representation that reads back to the same f64).
fn num(x: f64) -> String {
    if x == 0.0 { "0".into() } else { format!("{x}") }
}

fn vec3(v: DVec3) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// MuJoCo's `w x y z` of a rotation matrix.
fn quat(m: DMat3) -> String {
    let q = DQuat::from_mat3(&m).normalize();
    format!("{} {} {} {}", num(q.w), num(q.x), num(q.y), num(q.z))
}

/// Side-site name of wrap surface `surface`.
pub fn side_site_name(surface: &str) -> String {
    format!("{surface}-side")
}

/// The side direction (wrap frame) of a side MuJoCo sees, `None` for none (or a cylinder's
/// own axis, which neither MuJoCo nor the engine uses).
fn side_vector(shape: &WrapShape, side: WrapSide) -> Option<DVec3> {
    let WrapSide::Constrained { axis, sign } = side else {
        return None;
    };
    if !sees_side(shape, side) {
        return None;
    }
    let mut d = DVec3::ZERO;
    d[axis.index()] = f64::from(sign);
    Some(d)
}

/// XML attribute text with `&`, `<`, `>`, `"` escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Site name of point `p` of muscle `m`.
pub fn site_name(muscle: &str, point: &str, index: usize) -> String {
    format!("{muscle}-{index}-{point}")
}

/// The MJCF text of `model` (the MuJoCo equivalent) with kinematics `kin` and mesh assets
/// `meshes`; `header` is written as a comment at the top.
pub fn write_mjcf(model: &Model, kin: &MjKinematics, meshes: &[MeshAsset], header: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<mujoco model=\"{}\">", escape(&model.name));
    let _ = writeln!(s, "  <!--\n{}\n  -->", header.replace("--", "—"));
    s.push_str("  <compiler angle=\"radian\" autolimits=\"false\" inertiafromgeom=\"false\" balanceinertia=\"true\"/>\n");
    s.push_str("  <option gravity=\"0 -9.80665 0\" timestep=\"0.0005\"/>\n");
    s.push_str("  <default>\n    <geom contype=\"0\" conaffinity=\"0\"/>\n    <site size=\"0.002\" group=\"4\"/>\n  </default>\n");
    if !meshes.is_empty() {
        s.push_str("  <asset>\n");
        for m in meshes {
            let _ = writeln!(
                s,
                "    <mesh name=\"{}\" file=\"{}\" inertia=\"shell\"/>",
                escape(&m.name),
                escape(&m.file)
            );
        }
        s.push_str("  </asset>\n");
    }
    s.push_str("  <worldbody>\n");
    write_children(&mut s, model, kin, meshes, GROUND, 2);
    s.push_str("  </worldbody>\n");
    write_tendons(&mut s, model);
    if !kin.equalities.is_empty() {
        s.push_str("  <equality>\n");
        for e in &kin.equalities {
            let c = e.fit.coefficients;
            let _ = writeln!(
                s,
                "    <joint name=\"{}\" joint1=\"{}\" joint2=\"{}\" polycoef=\"{} {} {} {} {}\"/>",
                escape(&e.name),
                escape(&e.joint),
                escape(&e.follows),
                num(c[0]),
                num(c[1]),
                num(c[2]),
                num(c[3]),
                num(c[4])
            );
        }
        s.push_str("  </equality>\n");
    }
    write_actuators(&mut s, model, kin);
    s.push_str("</mujoco>\n");
    s
}

/// The bodies whose parent is `parent`, recursively, indented by `depth` levels.
fn write_children(
    s: &mut String,
    model: &Model,
    kin: &MjKinematics,
    meshes: &[MeshAsset],
    parent: &str,
    depth: usize,
) {
    for b in kin.bodies.iter().filter(|b| b.parent == parent) {
        let pad = "  ".repeat(depth);
        let _ = writeln!(
            s,
            "{pad}<body name=\"{}\" pos=\"{}\" quat=\"{}\">",
            escape(&b.name),
            vec3(b.pose.translation),
            quat(b.pose.matrix3)
        );
        if let Some(body) = model.bodies.iter().find(|x| x.name == b.name) {
            let i = body.inertia;
            let _ = writeln!(
                s,
                "{pad}  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>",
                vec3(body.com),
                num(body.mass),
                num(i.x_axis.x),
                num(i.y_axis.y),
                num(i.z_axis.z),
                num(i.y_axis.x),
                num(i.z_axis.x),
                num(i.z_axis.y)
            );
        }
        for j in &b.joints {
            let kind = match j.kind {
                MjJointKind::Hinge => "hinge",
                MjJointKind::Slide => "slide",
            };
            let range = j.range.map_or(String::new(), |r| {
                format!(" range=\"{} {}\"", num(r[0].min(r[1])), num(r[0].max(r[1])))
            });
            let _ = writeln!(
                s,
                "{pad}  <joint name=\"{}\" type=\"{kind}\" pos=\"{}\" axis=\"{}\" ref=\"{}\" limited=\"{}\"{range}/>",
                escape(&j.name),
                vec3(j.pos),
                vec3(j.axis),
                num(j.reference),
                j.limited
            );
        }
        for m in meshes.iter().filter(|m| m.body == b.name) {
            let _ = writeln!(
                s,
                "{pad}  <geom name=\"{}\" type=\"mesh\" mesh=\"{}\" group=\"1\" mass=\"0\"/>",
                escape(&m.name),
                escape(&m.name)
            );
        }
        write_wraps(s, model, &b.name, &pad);
        write_sites(s, model, &b.name, &pad);
        write_children(s, model, kin, meshes, &b.name, depth + 1);
        let _ = writeln!(s, "{pad}</body>");
    }
}

/// Whether any muscle wraps over surface `name`.
fn used(model: &Model, name: &str) -> bool {
    model
        .muscles
        .iter()
        .any(|m| m.wraps.iter().any(|w| w.surface == name))
}

/// Wrap geoms fixed on body `body`, each with its side site when it has a side MuJoCo sees.
fn write_wraps(s: &mut String, model: &Model, body: &str, pad: &str) {
    for w in model
        .wrap_surfaces
        .iter()
        .filter(|w| w.body == body && w.active && used(model, &w.name))
    {
        let x: DAffine3 = w.offset.to_affine();
        let (kind, size, radius) = match w.shape {
            WrapShape::Sphere(sp) => ("sphere", num(sp.radius), sp.radius),
            WrapShape::Cylinder(c) => (
                "cylinder",
                format!("{} {}", num(c.radius), num(c.length / 2.0)),
                c.radius,
            ),
            // The equivalent model holds only spheres and cylinders.
            WrapShape::Ellipsoid(_) | WrapShape::Torus(_) => continue,
        };
        let _ = writeln!(
            s,
            "{pad}  <geom name=\"{}\" type=\"{kind}\" size=\"{size}\" pos=\"{}\" quat=\"{}\" group=\"3\" mass=\"0\" rgba=\"0.4 0.6 0.9 0.3\"/>",
            escape(&w.name),
            vec3(x.translation),
            quat(x.matrix3)
        );
        if let Some(d) = side_vector(&w.shape, w.side) {
            let _ = writeln!(
                s,
                "{pad}  <site name=\"{}\" pos=\"{}\"/>",
                escape(&side_site_name(&w.name)),
                vec3(x.transform_point3(d * (SIDE_SITE_DISTANCE * radius)))
            );
        }
    }
}

/// Path-point sites fixed on body `body`.
fn write_sites(s: &mut String, model: &Model, body: &str, pad: &str) {
    for m in &model.muscles {
        for (i, p) in m.points.iter().enumerate().filter(|(_, p)| p.body == body) {
            let _ = writeln!(
                s,
                "{pad}  <site name=\"{}\" pos=\"{}\"/>",
                escape(&site_name(&m.name, &p.name, i)),
                vec3(p.location)
            );
        }
    }
}

/// One spatial tendon per muscle: its sites in order, each wrap geom (with its side site) between
/// the sites of its segment.
fn write_tendons(s: &mut String, model: &Model) {
    if model.muscles.is_empty() {
        return;
    }
    s.push_str("  <tendon>\n");
    for m in &model.muscles {
        let _ = writeln!(s, "    <spatial name=\"{}\">", escape(&m.name));
        let n = m.points.len();
        for (i, p) in m.points.iter().enumerate() {
            let _ = writeln!(
                s,
                "      <site site=\"{}\"/>",
                escape(&site_name(&m.name, &p.name, i))
            );
            if i + 1 == n {
                break;
            }
            for w in &m.wraps {
                let (a, e) = span(w.range, n);
                if a != i || e != i + 1 {
                    continue;
                }
                let Some(surface) = model.wrap_surfaces.iter().find(|x| x.name == w.surface) else {
                    continue;
                };
                let side = side_vector(&surface.shape, surface.side).map_or(String::new(), |_| {
                    format!(" sidesite=\"{}\"", escape(&side_site_name(&surface.name)))
                });
                let _ = writeln!(s, "      <geom geom=\"{}\"{side}/>", escape(&surface.name));
            }
        }
        s.push_str("    </spatial>\n");
    }
    s.push_str("  </tendon>\n");
}

/// `<muscle>` actuators (Fmax, and the length range that makes MuJoCo's L0 and LT our optimal
/// fibre length and tendon slack length) and `<motor>`s for coordinate actuators.
fn write_actuators(s: &mut String, model: &Model, kin: &MjKinematics) {
    if model.muscles.is_empty() && model.actuators.is_empty() {
        return;
    }
    s.push_str("  <actuator>\n");
    for m in &model.muscles {
        let [r0, r1] = MUSCLE_RANGE;
        let lo = m.tendon_slack_length + r0 * m.optimal_fibre_length;
        let hi = m.tendon_slack_length + r1 * m.optimal_fibre_length;
        let _ = writeln!(
            s,
            "    <muscle name=\"{}\" tendon=\"{}\" force=\"{}\" range=\"{} {}\" lengthrange=\"{} {}\"/>",
            escape(&m.name),
            escape(&m.name),
            num(m.fmax),
            num(r0),
            num(r1),
            num(lo),
            num(hi)
        );
    }
    let has_joint = |c: &str| {
        kin.bodies
            .iter()
            .any(|b| b.joints.iter().any(|j| j.name == c))
    };
    for a in model.actuators.iter().filter(|a| has_joint(&a.coordinate)) {
        // OpenSim's unbounded controls (±inf) are MuJoCo's ctrllimited="false".
        let limits = if a.min_control.is_finite() && a.max_control.is_finite() {
            format!(
                "ctrllimited=\"true\" ctrlrange=\"{} {}\"",
                num(a.min_control),
                num(a.max_control)
            )
        } else {
            "ctrllimited=\"false\"".to_string()
        };
        let _ = writeln!(
            s,
            "    <motor name=\"{}\" joint=\"{}\" gear=\"{}\" {limits}/>",
            escape(&a.name),
            escape(&a.coordinate),
            num(a.optimal_force),
        );
    }
    s.push_str("  </actuator>\n");
}
