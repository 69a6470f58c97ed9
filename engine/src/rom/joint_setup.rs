//! Preparing a model joint for a ROM map (the z–y′–x″ JCS of its rotation axes, both bones'
//! meshes merged in their body frames, the neutral-pose frames, the articular criterion and the
//! translation search), the coordinate ranges a map suggests, and where the bones touch at the
//! neutral pose. Shared by `paleomech rom` and the scene verb `rom`.
//!
//! **Convention.** The grid pose (a, b, c) is the rotation Rz(a)·Ry(b)·Rx(c) of the distal frame
//! in the proximal frame, about JCS axes expressed in the joint frame. The joint's three rotation
//! axes (must be orthonormal; OpenSim rotates R = R(e₁,q₁)·R(e₂,q₂)·R(e₃,q₃)) are mapped to
//! z = e₁ (flexion), y = s·e₂ (abduction) and x = e₃ (long-axis rotation) with s = ±1 chosen so
//! the JCS is right-handed: flexion = q₁, abduction = s·q₂, rotation = q₃ (when the coordinates
//! drive the axes through the identity).

use glam::{DAffine3, DMat3, DVec3};
use serde_json::{Value, json};

use super::auto::prepare_default;
use super::{
    ArticularSelection, ArticularSpec, AutoOptions, DefaultApplied, JointBones, RomExtremes,
    RomJoint, TranslationSearch,
};
use crate::geometry::acs::AnatomicalFrame;
use crate::geometry::mesh::TriMesh;
use crate::geometry::mesh_io::read_mesh;
use crate::kinematics::functions::CoordinateFunction;
use crate::kinematics::spatial_transform::TransformAxis;
use crate::model::{Body, GROUND, Joint, Model};

/// Sets the coordinate ranges of `model` to the `suggested` ones that have a range; returns the
/// names of the coordinates changed.
pub fn apply_ranges(model: &mut Model, suggested: &[SuggestedRange]) -> Vec<String> {
    let mut written = Vec::new();
    for r in suggested {
        if let (Some(name), Some(range)) = (&r.coordinate, r.range_rad)
            && let Some(c) = model.coordinates.iter_mut().find(|c| &c.name == name)
        {
            c.range = range;
            written.push(name.clone());
        }
    }
    written
}

/// A coordinate range suggested by a map for one JCS axis (radians, in the coordinate's own
/// terms), or why none can be given.
#[derive(Debug, Clone)]
pub struct SuggestedRange {
    /// The JCS axis ("flexion", "abduction", "rotation").
    pub axis: &'static str,
    /// The coordinate that drives it, if one does.
    pub coordinate: Option<String>,
    /// The suggested range (rad, in the coordinate's own terms).
    pub range_rad: Option<[f64; 2]>,
    /// Why no range is given, or what was done to it.
    pub note: Option<String>,
}

impl SuggestedRange {
    /// The JSON form (`axis, coordinate, range_rad, range_deg, note`).
    pub fn to_json(&self) -> Value {
        json!({
            "axis": self.axis,
            "coordinate": self.coordinate,
            "range_rad": self.range_rad,
            "range_deg": self.range_rad.map(|r| [r[0].to_degrees(), r[1].to_degrees()]),
            "note": self.note,
        })
    }
}

/// How the connected region is found, for the JSON summary.
pub const CONNECTED_RULE: &str = "flood fill over the (flexion, abduction, rotation) index grid, \
     6-neighbourhood; flexion and rotation wrap around when their samples cover 360 degrees, \
     abduction does not; seed: the neutral pose when viable, else the viable pose nearest to it \
     (Euclidean distance in degrees, wrapped differences on wrapping axes, ties by the smaller \
     grid index); on a wrapping axis the extremes are the region's arc, as the interval holding \
     the seed angle (may pass +-180)";

/// The coordinate ranges that the per-axis extremes `e` (degrees; the connected region's or the
/// whole viable set's) imply for the coordinates driving the joint's three rotation axes: JCS
/// angle θ = s·(slope·q + intercept + constant) is inverted for an axis driven by one linear
/// (e.g. identity) function of one coordinate; other axes get a note.
pub fn suggested_ranges(
    model: &Model,
    joint: &Joint,
    jcs: &JcsMapping,
    e: Option<RomExtremes>,
) -> Vec<SuggestedRange> {
    let mut out: Vec<SuggestedRange> = Vec::new();
    for (k, m) in jcs.axes_info.iter().enumerate() {
        let mut r = SuggestedRange {
            axis: m.name,
            coordinate: None,
            range_rad: None,
            note: None,
        };
        let a = m.axis(joint);
        let driven: Vec<_> = a
            .terms
            .iter()
            .filter(|t| !matches!(t.function, CoordinateFunction::Constant(_)))
            .collect();
        let constant = constant_offset(a);
        let extremes = e.map(|e| [e.flexion, e.abduction, e.rotation][k]);
        match (driven.as_slice(), extremes) {
            (_, None) => r.note = Some("no viable pose".into()),
            ([], _) => r.note = Some("axis not driven by a coordinate".into()),
            ([t], Some(x)) => {
                let name = joint.coordinates.get(t.coordinate).cloned();
                r.coordinate = name.clone();
                match (&t.function, name) {
                    (CoordinateFunction::Linear { slope, intercept }, Some(name))
                        if *slope != 0.0 && model.coordinates.iter().any(|c| c.name == name) =>
                    {
                        let q =
                            |deg: f64| (m.sign * deg.to_radians() - intercept - constant) / slope;
                        let (a, b) = (q(x.min_deg), q(x.max_deg));
                        r.range_rad = Some([a.min(b), a.max(b)]);
                    }
                    _ => r.note = Some(
                        "the axis is not a linear function of its coordinate; range not inverted"
                            .into(),
                    ),
                }
            }
            (_, _) => r.note = Some("axis driven by several coordinates".into()),
        }
        // A coordinate driving two axes keeps the intersection of their ranges.
        if let (Some(name), Some(range)) = (&r.coordinate, r.range_rad)
            && let Some(prev) = out
                .iter_mut()
                .find(|p| p.coordinate.as_ref() == Some(name) && p.range_rad.is_some())
        {
            let pr = prev.range_rad.unwrap_or(range);
            let both = [pr[0].max(range[0]), pr[1].min(range[1])];
            prev.range_rad = Some(both);
            r.range_rad = Some(both);
            r.note = Some(format!(
                "coordinate also drives the {} axis: ranges intersected",
                prev.axis
            ));
        }
        out.push(r);
    }
    out
}

/// A joint ready to map, as `paleomech rom` builds it.
#[derive(Debug, Clone)]
pub struct PreparedJoint {
    /// Both bones in their JCS frames with collision hierarchies (and the articulation criterion and
    /// translation search when asked for).
    pub joint: RomJoint,
    /// Triangles left out by `ignore_within`: [parent, child].
    pub ignored_triangles: [usize; 2],
    /// The proximal JCS frame in the parent body frame (origin: the joint centre).
    pub proximal_frame: AnatomicalFrame,
    /// The default applied when the joint was prepared without explicit options
    /// ([`prepare_joint_default`]); `None` for explicit options.
    pub default: Option<DefaultApplied>,
}

/// Builds the [`RomJoint`] of `joint` as `paleomech rom` does: the parent and child bodies'
/// meshes merged in their body frames (metres, mesh offsets applied), the joint's parent and
/// child offset frames turned into z–y′–x″ JCS frames (see the module docs) that coincide in the
/// neutral pose, and the triangles within `ignore_within` metres of the joint centre left out
/// (0: none); with `articular` = Some(d), Demuth et al.'s articulation criterion on the child's
/// vertices within d metres of the whole parent bone in the neutral pose (distances always to the
/// whole parent bone, also when `ignore_within` removes triangles from the collision test); with
/// `translations` =
/// Some(h) (needs `articular`), the per-pose translation search inside ±h metres (default
/// search settings of [`TranslationSearch::new`]). Errors name the joint, body or mesh file.
pub fn prepare_joint(
    model: &Model,
    joint: &Joint,
    ignore_within: f64,
    articular: Option<f64>,
    translations: Option<f64>,
) -> Result<PreparedJoint, String> {
    let articular = articular.map(|within| ArticularOptions {
        within,
        radius: None,
        target: None,
    });
    prepare_joint_with(model, joint, ignore_within, articular, translations)
}

/// The articulation criterion of `paleomech rom` (--articular, --articular-radius,
/// --articular-target), metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArticularOptions {
    /// Child vertices within this distance of the parent bone in the neutral pose are articular.
    pub within: f64,
    /// Only those within this distance of the joint centre (None: any).
    pub radius: Option<f64>,
    /// Demuth et al.'s target spacing d_t (None: the neutral mean distance).
    pub target: Option<f64>,
}

/// [`prepare_joint`] with the whole articulation criterion: as there, with the articular vertices
/// limited to `articular.radius` of the joint centre and the bounds and the translation cost
/// referred to `articular.target` when given.
pub fn prepare_joint_with(
    model: &Model,
    joint: &Joint,
    ignore_within: f64,
    articular: Option<ArticularOptions>,
    translations: Option<f64>,
) -> Result<PreparedJoint, String> {
    let (mut parent, mut child, proximal_frame, distal_frame) = joint_bones(model, joint)?;
    // The articular distances are measured to the whole parent bone, including the articular
    // triangles that `ignore_within` leaves out of the collision test.
    let mut spec = articular.map(|a| {
        let mut spec = ArticularSpec::demuth(ArticularSelection::NeutralProximity {
            max_distance: a.within,
        });
        spec.max_radius = a.radius;
        spec.target = a.target;
        spec
    });
    if let Some(spec) = &mut spec
        && ignore_within > 0.0
    {
        spec.proximal_surface = Some(parent.clone());
    }
    let mut ignored_triangles = [0usize; 2];
    if ignore_within > 0.0 {
        ignored_triangles = [
            drop_within(&mut parent, &proximal_frame, ignore_within),
            drop_within(&mut child, &distal_frame, ignore_within),
        ];
    }
    let bones = JointBones {
        proximal_mesh: &parent,
        proximal_frame,
        distal_mesh: &child,
        distal_frame,
    };
    let name = &joint.name;
    let joint = match (translations, &spec) {
        (None, _) => RomJoint::new(&bones, spec.as_ref()),
        (Some(h), Some(spec)) => TranslationSearch::new(h)
            .and_then(|search| RomJoint::with_translations(&bones, spec, search)),
        (Some(_), None) => {
            return Err(format!(
                "joint '{name}': translation optimisation needs an articulation criterion (articular)"
            ));
        }
    }
    .map_err(|e| format!("joint '{name}': {e}"))?;
    Ok(PreparedJoint {
        joint,
        ignored_triangles,
        proximal_frame,
        default: None,
    })
}

/// The parent and child bones of `joint` (merged meshes in their body frames, metres) and the
/// proximal and distal JCS frames that coincide in the neutral pose (module docs).
fn joint_bones(
    model: &Model,
    joint: &Joint,
) -> Result<(TriMesh, TriMesh, AnatomicalFrame, AnatomicalFrame), String> {
    let jcs = JcsMapping::of(joint)?;
    let parent = bone(model, joint, &joint.parent, "parent")?;
    let child = bone(model, joint, &joint.child, "child")?;
    // Neutral pose: every coordinate of the joint at 0. A child-frame point x maps to
    // R₀·x + t₀ in the parent joint frame; the distal JCS frame is placed so that it coincides
    // with the proximal one there.
    let neutral = joint.transform.pose(&vec![0.0; joint.coordinates.len()]);
    let po = joint.parent_offset.to_affine();
    let co = joint.child_offset.to_affine();
    let proximal_frame = AnatomicalFrame {
        origin: po.translation,
        rotation: po.matrix3 * jcs.axes,
    };
    let distal_in_child_joint = DAffine3 {
        matrix3: neutral.matrix3.transpose(),
        translation: -(neutral.matrix3.transpose() * neutral.translation),
    };
    let distal = co * distal_in_child_joint;
    let distal_frame = AnatomicalFrame {
        origin: distal.translation,
        rotation: distal.matrix3 * jcs.axes,
    };
    Ok((parent, child, proximal_frame, distal_frame))
}

/// The map a caller gets without explicit options (none of ignore_within, articular,
/// translations; `super::auto`): when the bones of `joint` do not touch at the neutral pose,
/// the whole meshes' interpenetration test as [`prepare_joint`] with no options; when they
/// touch, the neutral contact zone left out of the collision test and Demuth et al.'s
/// articulation rule on the child's vertices at the start of that zone.
/// [`PreparedJoint::default`] says which. Errors name the joint: unreadable meshes, bad frames,
/// and bones that touch over more than half of the child (with what to set instead).
pub fn prepare_joint_default(
    model: &Model,
    joint: &Joint,
    auto: AutoOptions,
) -> Result<PreparedJoint, String> {
    let (parent, child, proximal_frame, distal_frame) = joint_bones(model, joint)?;
    let bones = JointBones {
        proximal_mesh: &parent,
        proximal_frame,
        distal_mesh: &child,
        distal_frame,
    };
    let (rom_joint, applied) =
        prepare_default(&bones, auto).map_err(|e| format!("joint '{}': {e}", joint.name))?;
    Ok(PreparedJoint {
        joint: rom_joint,
        ignored_triangles: match applied {
            DefaultApplied::Articulated(a) => a.ignored_triangles,
            DefaultApplied::FreeAtNeutral => [0, 0],
        },
        proximal_frame,
        default: Some(applied),
    })
}

/// Where the bones touch or cross in the neutral pose (the triangles the collision test keeps):
/// the number of triangle pairs, the range of distances of the contacts from the joint centre
/// and the farthest contact in the parent body frame (metres). `null` fields when the neutral
/// pose is free of contact.
pub fn neutral_contacts(prepared: &PreparedJoint) -> Value {
    let contacts = prepared.joint.contacts(&DMat3::IDENTITY);
    let f = &prepared.proximal_frame;
    let centre = |t: &[DVec3; 3]| (t[0] + t[1] + t[2]) / 3.0;
    let mut near: Option<f64> = None;
    let mut far: Option<(f64, DVec3)> = None;
    for (p, c) in &contacts {
        let x = (centre(p) + centre(c)) * 0.5;
        let r = x.length();
        near = Some(near.map_or(r, |n: f64| n.min(r)));
        if far.is_none_or(|(fr, _)| r > fr) {
            far = Some((r, x));
        }
    }
    json!({
        "triangle_pairs": contacts.len(),
        "min_distance_from_centre_m": near,
        "max_distance_from_centre_m": far.map(|(r, _)| r),
        "farthest_in_parent_body_m": far.map(|(_, x)| (f.origin + f.rotation * x).to_array()),
    })
}

/// Why a map of `prepared` found no viable pose and what to set, in words (for errors): where
/// the bones touch at the neutral pose and the options that separate them, or that the default
/// articulation or the articulation bounds rejected every pose.
pub fn no_viable_advice(prepared: &PreparedJoint) -> String {
    if let Some(DefaultApplied::Articulated(a)) = &prepared.default {
        return format!(
            "the {}, found no viable pose either: set the options yourself, e.g. translations: true (--translations) with articular to let the child shift per pose, a larger articular_target (--articular-target) to loosen the articulation rule, or a larger ignore_within than {} m",
            a.describe(),
            a.ignore_within
        );
    }
    let contacts = neutral_contacts(prepared);
    match contacts["max_distance_from_centre_m"].as_f64() {
        Some(r) => format!(
            "the bones touch at the neutral pose ({} triangle pairs, up to {:.4} m from the joint centre): bone models without cartilage overlap at their articular surfaces, so set ignore_within (e.g. {:.3} m) or translations: true with articular, or give no option to get the default articulation",
            contacts["triangle_pairs"],
            r,
            (r * 1.05 * 1000.0).ceil() / 1000.0
        ),
        None => "no pose of the grid keeps the joint articulated; loosen 'articular' or allow translations".to_string(),
    }
}

/// One JCS axis: the OpenSim rotation axis it is, its sign and its direction (joint frame).
#[derive(Debug, Clone)]
pub struct AxisMap {
    /// JCS axis name.
    pub name: &'static str,
    /// Index into the joint's rotation axes.
    pub rotation: usize,
    /// JCS angle = sign · OpenSim axis angle.
    pub sign: f64,
    /// The JCS axis in the joint frame.
    pub direction: DVec3,
}

/// The JCS of a joint: axes (columns x, y, z in the joint frame) and the per-axis mapping in
/// order flexion (z), abduction (y′), rotation (x″).
#[derive(Debug, Clone)]
pub struct JcsMapping {
    /// The JCS axes x, y, z as columns, in the joint frame.
    pub axes: DMat3,
    /// Flexion (z), abduction (y′), rotation (x″).
    pub axes_info: [AxisMap; 3],
}

impl JcsMapping {
    /// The mapping of `joint`'s three rotation axes (which must be orthonormal).
    pub fn of(joint: &Joint) -> Result<JcsMapping, String> {
        let r = &joint.transform.rotations;
        let e: Vec<DVec3> = r.iter().map(|a| a.axis.normalize_or_zero()).collect();
        let orthonormal = e.iter().all(|a| (a.length() - 1.0).abs() < 1e-9)
            && e[0].dot(e[1]).abs() < 1e-6
            && e[0].dot(e[2]).abs() < 1e-6
            && e[1].dot(e[2]).abs() < 1e-6;
        if !orthonormal {
            return Err(format!(
                "joint '{}': its rotation axes {:?}, {:?}, {:?} are not mutually orthogonal, so \
                 they cannot be mapped onto the z-y'-x'' grid of a ROM map",
                joint.name,
                r[0].axis.to_array(),
                r[1].axis.to_array(),
                r[2].axis.to_array()
            ));
        }
        // x = e₃, z = e₁, y = s·e₂ with x × y = z.
        let s = if e[2].cross(e[1]).dot(e[0]) > 0.0 {
            1.0
        } else {
            -1.0
        };
        let (x, y, z) = (e[2], s * e[1], e[0]);
        Ok(JcsMapping {
            axes: DMat3::from_cols(x, y, z),
            axes_info: [
                AxisMap {
                    name: "flexion",
                    rotation: 0,
                    sign: 1.0,
                    direction: z,
                },
                AxisMap {
                    name: "abduction",
                    rotation: 1,
                    sign: s,
                    direction: y,
                },
                AxisMap {
                    name: "rotation",
                    rotation: 2,
                    sign: 1.0,
                    direction: x,
                },
            ],
        })
    }
}

impl AxisMap {
    /// The joint's transform axis this JCS axis is.
    pub fn axis<'j>(&self, joint: &'j Joint) -> &'j TransformAxis {
        &joint.transform.rotations[self.rotation]
    }

    /// "flexion = +R_hip_extension" and the like.
    pub fn describe(&self, joint: &Joint) -> String {
        let sign = if self.sign < 0.0 { "-" } else { "" };
        let a = self.axis(joint);
        let driven: Vec<String> = a
            .terms
            .iter()
            .filter(|t| !matches!(t.function, CoordinateFunction::Constant(_)))
            .map(|t| {
                let name = joint
                    .coordinates
                    .get(t.coordinate)
                    .map(String::as_str)
                    .unwrap_or("?");
                if t.function == CoordinateFunction::identity() {
                    name.to_string()
                } else {
                    format!("f({name})")
                }
            })
            .collect();
        let what = if driven.is_empty() {
            "fixed (not driven by a coordinate)".to_string()
        } else {
            format!("{sign}{}", driven.join(" + "))
        };
        format!(
            "{} (about {}) = {what}",
            self.name,
            axis_label(self.direction)
        )
    }

    /// The driving coordinate and the range of the JCS angle it allows (degrees): sign · f(q)
    /// over the coordinate's range (sampled for non-linear functions). None when the axis is
    /// fixed or driven by several coordinates.
    pub fn model_range(&self, model: &Model, joint: &Joint) -> (Option<String>, Option<[f64; 2]>) {
        let a = self.axis(joint);
        let driven: Vec<_> = a
            .terms
            .iter()
            .filter(|t| !matches!(t.function, CoordinateFunction::Constant(_)))
            .collect();
        let [t] = driven.as_slice() else {
            return (None, None);
        };
        let Some(name) = joint.coordinates.get(t.coordinate) else {
            return (None, None);
        };
        let Some(c) = model.coordinates.iter().find(|c| &c.name == name) else {
            return (Some(name.clone()), None);
        };
        let constant = constant_offset(a);
        const SAMPLES: usize = 200;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=SAMPLES {
            let q = c.range[0] + (c.range[1] - c.range[0]) * i as f64 / SAMPLES as f64;
            let v = self.sign * (t.function.value(q) + constant);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (Some(name.clone()), Some([lo.to_degrees(), hi.to_degrees()]))
    }
}

/// "z", "-x" or the vector for an oblique axis.
fn axis_label(d: DVec3) -> String {
    for (v, n) in [(DVec3::X, "x"), (DVec3::Y, "y"), (DVec3::Z, "z")] {
        if (d - v).length() < 1e-9 {
            return format!("joint-frame {n}");
        }
        if (d + v).length() < 1e-9 {
            return format!("joint-frame -{n}");
        }
    }
    format!("joint-frame axis {:?}", d.to_array())
}

/// One body's meshes merged into a single mesh in the body frame (metres).
pub fn bone(model: &Model, joint: &Joint, name: &str, role: &str) -> Result<TriMesh, String> {
    if name == GROUND {
        return Err(format!(
            "joint '{}': its {role} is ground, which has no bone mesh; map a joint between two bones",
            joint.name
        ));
    }
    let body: &Body = model
        .bodies
        .iter()
        .find(|b| b.name == name)
        .ok_or_else(|| format!("joint '{}': no body '{name}'", joint.name))?;
    if body.meshes.is_empty() {
        return Err(format!(
            "joint '{}': body '{name}' ({role}) has no meshes; a ROM map needs both bones' meshes",
            joint.name
        ));
    }
    let mut merged = TriMesh::default();
    for m in &body.meshes {
        let mesh = read_mesh(&m.path).map_err(|e| {
            format!(
                "joint '{}': cannot read mesh {} of body '{name}': {e}",
                joint.name,
                m.path.display()
            )
        })?;
        let k = m.units.to_metres();
        let pose = m.offset.to_affine();
        let base = u32::try_from(merged.vertices.len())
            .map_err(|_| format!("body '{name}': too many mesh vertices"))?;
        merged
            .vertices
            .extend(mesh.vertices.iter().map(|v| pose.transform_point3(*v * k)));
        merged
            .triangles
            .extend(mesh.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    Ok(merged)
}

/// Removes the triangles of `mesh` whose three vertices lie within `radius` of the frame origin;
/// returns how many were removed.
pub fn drop_within(mesh: &mut TriMesh, frame: &AnatomicalFrame, radius: f64) -> usize {
    let near: Vec<bool> = mesh
        .vertices
        .iter()
        .map(|v| (*v - frame.origin).length() <= radius)
        .collect();
    let before = mesh.triangles.len();
    mesh.triangles
        .retain(|t| !t.iter().all(|i| near[*i as usize]));
    before - mesh.triangles.len()
}

/// Sum of the constant terms of a transform axis (rad or m): the axis's value that no
/// coordinate drives.
pub fn constant_offset(axis: &TransformAxis) -> f64 {
    axis.terms
        .iter()
        .filter_map(|t| match t.function {
            CoordinateFunction::Constant(v) => Some(v),
            _ => None,
        })
        .sum()
}
