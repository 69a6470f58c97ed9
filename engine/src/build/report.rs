//! The build log a scene accumulates (meshes, fits, frames, joint placements, masses, the
//! reference) and the `build_report.json` written from it: every derived number with its inputs
//! and method, and the 95 % intervals of the joint centres and axes propagated from the fits.

use glam::DVec3;
use serde_json::{Value, json};

use super::error::BuildError;
use super::fit::{arr, rows};
use super::validation::Validation;
use super::{BoneMesh, FitRecord, FrameRecord, MassRecord};
use crate::model::Model;

/// Two-sided 95 % normal quantile.
const Z95: f64 = 1.959_963_984_540_054;

/// Where a joint's two frames came from, and the standard errors propagated to it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSource {
    /// The joint.
    pub name: String,
    /// The parent-side frame's source, in words.
    pub parent_frame_source: String,
    /// The child-side frame's source, in words.
    pub child_frame_source: String,
    /// Standard error of the parent-side joint centre along the parent-frame axes (m).
    pub centre_sigma: DVec3,
    /// Standard error of the parent-side flexion (z) axis direction (rad).
    pub axis_sigma_rad: f64,
}

/// A bone mesh's summary for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSummary {
    /// As declared.
    pub label: String,
    /// Its body, if any.
    pub body: Option<String>,
    /// Vertex records.
    pub vertices: usize,
    /// Triangles.
    pub triangles: usize,
    /// Defects, one sentence each.
    pub defects: Vec<String>,
}

/// A frame with the propagated standard errors of its origin and z axis.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameEntry {
    /// The frame.
    pub record: FrameRecord,
    /// Standard error of the origin (m, per axis of the body frame).
    pub origin_sigma: DVec3,
    /// Standard error of the z axis direction (rad).
    pub z_sigma_rad: f64,
    /// The body whose frame it is in (that of the first fit it was made from; `None` when it was
    /// made from given numbers only).
    pub body: Option<String>,
}

/// A range-of-motion map made in a scene (`rom` verb).
#[derive(Debug, Clone, PartialEq)]
pub struct RomRecord {
    /// The joint.
    pub joint: String,
    /// Suggested coordinate ranges from the region connected to the neutral pose (coordinate,
    /// [min, max] degrees).
    pub ranges_deg: Vec<(String, [f64; 2])>,
    /// Viable poses.
    pub viable: usize,
    /// Poses tested.
    pub poses: usize,
    /// Whether the ranges were written to the model's coordinates.
    pub written: bool,
    /// The map's settings, in words.
    pub settings: String,
    /// The default applied when no option was given ("free_at_neutral" or
    /// "contact_zone_articular"; see `rom::auto`), else `None`.
    pub default_applied: Option<String>,
}

/// The reference model declared by `reference_osim`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The file as declared.
    pub label: String,
    /// The model read from it.
    pub model: Model,
}

/// Everything the build steps of a scene derived, in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BuildLog {
    /// Meshes loaded.
    pub meshes: Vec<MeshSummary>,
    /// Fits.
    pub fits: Vec<FitRecord>,
    /// Frames.
    pub frames: Vec<FrameEntry>,
    /// Joints placed from frames.
    pub joints: Vec<JointSource>,
    /// Mass properties assigned to bodies.
    pub masses: Vec<MassRecord>,
    /// ROM maps.
    pub roms: Vec<RomRecord>,
    /// Joint spacings (`articulate`).
    pub spacings: Vec<super::Spacing>,
    /// The reference to validate against.
    pub reference: Option<Reference>,
}

/// The report written to `build_report.json`.
pub type BuildReport = Value;

impl BuildLog {
    /// Records a loaded mesh.
    pub fn add_mesh(&mut self, mesh: &BoneMesh) {
        self.meshes.push(MeshSummary {
            label: mesh.label.clone(),
            body: mesh.body.clone(),
            vertices: mesh.mesh.vertices.len(),
            triangles: mesh.mesh.triangles.len(),
            defects: mesh.defects(),
        });
    }

    /// True when the scene used no build step.
    pub fn is_empty(&self) -> bool {
        self.meshes.is_empty()
            && self.fits.is_empty()
            && self.frames.is_empty()
            && self.masses.is_empty()
            && self.roms.is_empty()
            && self.spacings.is_empty()
            && self.reference.is_none()
    }

    /// The validation against the reference, when one is declared: the joints placed and the
    /// bodies weighed by the build.
    pub fn validation(&self, model: &Model) -> Option<Result<Validation, BuildError>> {
        let r = self.reference.as_ref()?;
        let joints: Vec<String> = self.joints.iter().map(|j| j.name.clone()).collect();
        let bodies: Vec<String> = self.masses.iter().filter_map(|m| m.body.clone()).collect();
        Some(super::validate_against(
            model, &r.model, &r.label, &joints, &bodies,
        ))
    }

    /// The report object: `meshes, fits, frames, joints, masses, roms` and, with a reference,
    /// `validation` (lengths in m, masses in kg, angles in degrees unless a key says `_rad`).
    pub fn report(&self, validation: Option<&Validation>) -> BuildReport {
        let meshes: Vec<Value> = self
            .meshes
            .iter()
            .map(|m| {
                json!({ "mesh": m.label, "body": m.body, "vertices": m.vertices,
                        "triangles": m.triangles, "defects": m.defects })
            })
            .collect();
        let fits: Vec<Value> = self.fits.iter().map(FitRecord::report_json).collect();
        let frames: Vec<Value> = self
            .frames
            .iter()
            .map(|f| {
                json!({
                    "name": f.record.name, "body": f.body, "origin_m": arr(f.record.frame.origin),
                    "axes": rows(f.record.frame.rotation), "source": f.record.source,
                    "origin_sigma_m": arr(f.origin_sigma), "z_sigma_deg": f.z_sigma_rad.to_degrees(),
                })
            })
            .collect();
        let joints: Vec<Value> = self
            .joints
            .iter()
            .map(|j| {
                json!({
                    "name": j.name, "parent_frame_source": j.parent_frame_source,
                    "child_frame_source": j.child_frame_source,
                    "centre_95_m": arr(j.centre_sigma * Z95),
                    "axis_95_deg": (j.axis_sigma_rad * Z95).to_degrees(),
                })
            })
            .collect();
        let masses: Vec<Value> = self
            .masses
            .iter()
            .map(|m| {
                json!({
                    "body": m.body, "method": m.method, "mass_kg": m.mass, "com_m": arr(m.com),
                    "inertia_kg_m2": rows(m.inertia),
                    "min_kg": m.range.map(|r| r[0]), "max_kg": m.range.map(|r| r[1]),
                })
            })
            .collect();
        let roms: Vec<Value> = self
            .roms
            .iter()
            .map(|r| {
                let ranges: serde_json::Map<String, Value> = r
                    .ranges_deg
                    .iter()
                    .map(|(c, x)| (c.clone(), json!(x)))
                    .collect();
                json!({ "joint": r.joint, "ranges_deg": ranges, "viable": r.viable,
                        "poses": r.poses, "ranges_written": r.written, "settings": r.settings,
                        "default_applied": r.default_applied })
            })
            .collect();
        let articulation: Vec<Value> = self
            .spacings
            .iter()
            .map(|s| {
                json!({ "joint": s.joint, "segment": s.segment,
                        "segment_length_m": s.segment_length_m, "fraction": s.fraction,
                        "gap_m": s.gap_m })
            })
            .collect();
        let mut out = json!({
            "meshes": meshes, "fits": fits, "frames": frames, "joints": joints,
            "masses": masses, "roms": roms, "articulation": articulation,
        });
        if let (Some(v), Value::Object(o)) = (validation, &mut out) {
            o.insert(
                "validation".into(),
                json!({
                    "reference": v.reference,
                    "joints": v.joints.iter().map(|j| json!({
                        "name": j.name, "centre_error_m": j.centre_error_m,
                        "axis_error_deg": j.axis_error_deg })).collect::<Vec<_>>(),
                    "segments": v.segments.iter().map(|s| json!({
                        "body": s.body, "mass_error_frac": s.mass_error_frac,
                        "com_error_m": s.com_error_m })).collect::<Vec<_>>(),
                    "whole_body_com_error_m": v.whole_body_com_error_m,
                    "max_load": v.max_load.iter().map(|m| json!({
                        "variant": m.variant, "rebuilt_bw": m.rebuilt_bw,
                        "original_bw": m.original_bw })).collect::<Vec<_>>(),
                }),
            );
        }
        out
    }
}

/// A few lines for the terminal: each fit, each placed joint and each mass, and the validation
/// table when there is one (lengths in mm, angles in degrees).
pub fn summary(report: &BuildReport) -> String {
    use std::fmt::Write;
    let mut t = String::new();
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    if let Some(fits) = report["fits"].as_array() {
        for fit in fits {
            let _ = writeln!(
                t,
                "fit {:<28} {:<9} {:>6} points, rms {:.2} mm",
                fit["label"].as_str().unwrap_or(""),
                fit["shape"].as_str().unwrap_or(""),
                fit["n_points"],
                f(&fit["rms_m"]) * 1e3
            );
        }
    }
    if let Some(masses) = report["masses"].as_array() {
        for m in masses {
            let _ = writeln!(
                t,
                "mass {:<27} {:.4} kg ({})",
                m["body"].as_str().unwrap_or("(unassigned)"),
                f(&m["mass_kg"]),
                m["method"].as_str().unwrap_or("")
            );
        }
    }
    let v = &report["validation"];
    if let Some(joints) = v["joints"].as_array() {
        let _ = writeln!(
            t,
            "validation against {}:",
            v["reference"].as_str().unwrap_or("")
        );
        for j in joints {
            let _ = writeln!(
                t,
                "  joint {:<20} centre {:7.2} mm   flexion axis {:6.2}°",
                j["name"].as_str().unwrap_or(""),
                f(&j["centre_error_m"]) * 1e3,
                f(&j["axis_error_deg"])
            );
        }
        for s in v["segments"].as_array().into_iter().flatten() {
            let _ = writeln!(
                t,
                "  segment {:<18} mass {:+7.1} %   COM {:7.2} mm",
                s["body"].as_str().unwrap_or(""),
                f(&s["mass_error_frac"]) * 100.0,
                f(&s["com_error_m"]) * 1e3
            );
        }
        let _ = writeln!(
            t,
            "  whole-body COM {:.2} mm",
            f(&v["whole_body_com_error_m"]) * 1e3
        );
    }
    t
}
