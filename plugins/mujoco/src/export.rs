//! `export_mjcf`: a model in, the MJCF text, its mesh files and the measured approximations out.
//! Engine-free apart from the engine's own types and path evaluator; no file is written here
//! (the CLI writes the text and the meshes atomically).

use std::fmt::Write as _;

use paleomech_engine::mass::symmetric_eigenvalues;
use paleomech_engine::model::Model;

use crate::approximate::{Approximation, compare, mujoco_equivalent};
use crate::error::MjcfError;
use crate::joints::{MjKinematics, apply_fits, map_kinematics};
use crate::mjcf::{MUSCLE_RANGE, MeshAsset, write_mjcf};
use crate::stl::body_frame_stl;

/// A joint equality whose quartic is off the model's function by more than this (rad or m)
/// is an approximation; below it, the quartic carries the function exactly (rounding).
pub const FIT_TOLERANCE: f64 = 1e-12;

/// Poses the approximations are measured at, besides the default pose.
pub const MEASUREMENT_POSES: usize = 100;
/// Seed of the measurement poses ([`paleomech_engine::paths::uniform_poses`]).
pub const MEASUREMENT_SEED: u64 = 20_190_019;

/// How to export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// Number of uniform poses (besides the default pose) the approximations are measured at.
    pub poses: usize,
    /// Seed of those poses.
    pub seed: u64,
    /// Folder of the STL files, relative to the MJCF file (e.g. `meshes`); `None` writes no
    /// meshes.
    pub mesh_folder: Option<String>,
}

impl Default for ExportOptions {
    fn default() -> ExportOptions {
        ExportOptions {
            poses: MEASUREMENT_POSES,
            seed: MEASUREMENT_SEED,
            mesh_folder: Some("meshes".into()),
        }
    }
}

/// One file to write beside the MJCF file.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFile {
    /// Path relative to the MJCF file.
    pub path: String,
    /// Binary STL bytes.
    pub bytes: Vec<u8>,
}

/// The result of an export.
#[derive(Debug, Clone)]
pub struct MjcfExport {
    /// The MJCF document.
    pub xml: String,
    /// STL files to write beside it (paths relative to it).
    pub meshes: Vec<MeshFile>,
    /// The model MuJoCo computes (for differential tests).
    pub equivalent: Model,
    /// The exported kinematics (joints, equalities with their fit errors).
    pub kinematics: MjKinematics,
    /// Every approximation with its measured length and moment-arm error.
    pub approximations: Vec<Approximation>,
    /// The poses the approximations were measured at (rad or m, model order).
    pub poses: Vec<Vec<f64>>,
}

/// Exports `model` as MJCF.
///
/// Output: the document, the meshes (each in its body frame, metres), the MuJoCo-equivalent
/// model, the joint mapping and the approximation table measured at the default pose and
/// `options.poses` uniform poses. Errors: kinematics MuJoCo cannot represent, muscle paths the
/// engine cannot compile, unreadable meshes.
pub fn export_mjcf(model: &Model, options: &ExportOptions) -> Result<MjcfExport, MjcfError> {
    let kinematics = map_kinematics(model)?;
    let mut eq = mujoco_equivalent(model, options.poses, options.seed)?;
    // Joint equalities that are fits: measured on top of the path approximations, then put
    // into the equivalent model.
    let all: Vec<usize> = (0..eq.model.muscles.len()).collect();
    for e in kinematics
        .equalities
        .iter()
        .filter(|e| e.fit.max_error > FIT_TOLERANCE)
    {
        let mut alone = eq.model.clone();
        let put = apply_fits(&mut alone, std::slice::from_ref(e), FIT_TOLERANCE);
        let (dl, dr) = if put == 1 {
            compare(&eq.model, &alone, &all, &eq.poses)?
        } else {
            (f64::NAN, f64::NAN)
        };
        eq.approximations.push(Approximation {
            layer: 5,
            element: e.carries.clone(),
            rule: format!(
                "quartic joint equality '{}' (largest joint-value error {:.3e} rad or m{})",
                e.name,
                e.fit.max_error,
                if put == 1 {
                    ""
                } else {
                    "; not measurable on paths: a non-linear coupler lies between"
                }
            ),
            muscles: Vec::new(),
            max_length_error: dl,
            max_moment_arm_error: dr,
            substitutions: Vec::new(),
        });
    }
    apply_fits(&mut eq.model, &kinematics.equalities, FIT_TOLERANCE);
    eq.approximations.extend(unbalanced_inertias(model));
    eq.approximations
        .extend(bound_mass_properties(&mut eq.model));
    let mut assets = Vec::new();
    let mut meshes = Vec::new();
    if let Some(folder) = &options.mesh_folder {
        for b in &model.bodies {
            for (k, m) in b
                .meshes
                .iter()
                .enumerate()
                .filter(|(_, m)| m.path.is_file())
            {
                let name = format!("{}-mesh{k}", b.name);
                let path = format!("{}/{name}.stl", folder.trim_end_matches('/'));
                meshes.push(MeshFile {
                    path: path.clone(),
                    bytes: body_frame_stl(&b.name, m)?,
                });
                assets.push(MeshAsset {
                    body: b.name.clone(),
                    name,
                    file: path,
                });
            }
        }
    }
    let header = header(model, &eq.approximations);
    let xml = write_mjcf(&eq.model, &kinematics, &assets, &header);
    Ok(MjcfExport {
        xml,
        meshes,
        equivalent: eq.model,
        kinematics,
        approximations: eq.approximations,
        poses: eq.poses,
    })
}

/// Bodies whose principal moments of inertia break A + B ≥ C, which MuJoCo refuses: the
/// document asks MuJoCo to balance them (`balanceinertia`), a change of dynamics only (paths,
/// lengths and moment arms do not depend on inertia).
fn unbalanced_inertias(model: &Model) -> Vec<Approximation> {
    model
        .bodies
        .iter()
        .filter_map(|b| {
            let l = symmetric_eigenvalues(b.inertia);
            (l.x + l.y < l.z * (1.0 - 1e-12)).then(|| Approximation {
                layer: 6,
                element: format!(
                    "body '{}' inertia (principal moments {:.4e}, {:.4e}, {:.4e} kg·m²)",
                    b.name, l.x, l.y, l.z
                ),
                rule: "breaks A + B ≥ C: balanced by MuJoCo's balanceinertia (dynamics only)"
                    .into(),
                muscles: Vec::new(),
                max_length_error: 0.0,
                max_moment_arm_error: 0.0,
                substitutions: Vec::new(),
            })
        })
        .collect()
}

/// Smallest mass (kg) MuJoCo is given for a body: it refuses massless moving bodies.
pub const MIN_MASS: f64 = 1e-6;
/// Smallest principal moment of inertia (kg·m²) MuJoCo is given: it refuses singular inertias
/// (a thin rod's zero moment about its axis).
pub const MIN_INERTIA: f64 = 1e-9;

/// Raises masses below [`MIN_MASS`] to it and adds (ε − λmin)·I to inertias whose smallest
/// principal moment λmin is below ε = [`MIN_INERTIA`], in `model` (the MuJoCo equivalent);
/// dynamics only, listed per body.
fn bound_mass_properties(model: &mut Model) -> Vec<Approximation> {
    let mut out = Vec::new();
    for b in &mut model.bodies {
        let lmin = symmetric_eigenvalues(b.inertia).x;
        let mut changes = Vec::new();
        if b.mass < MIN_MASS {
            changes.push(format!("mass {:.3e} kg raised to {MIN_MASS:e} kg", b.mass));
            b.mass = MIN_MASS;
        }
        if lmin < MIN_INERTIA {
            changes.push(format!(
                "smallest principal moment {lmin:.3e} kg·m² raised to {MIN_INERTIA:e} kg·m²"
            ));
            b.inertia += glam::DMat3::IDENTITY * (MIN_INERTIA - lmin);
        }
        if !changes.is_empty() {
            out.push(Approximation {
                layer: 6,
                element: format!("body '{}' mass properties", b.name),
                rule: format!(
                    "{} (MuJoCo refuses massless bodies and singular inertias; dynamics only)",
                    changes.join(", ")
                ),
                muscles: Vec::new(),
                max_length_error: 0.0,
                max_moment_arm_error: 0.0,
                substitutions: Vec::new(),
            });
        }
    }
    out
}

/// The comment at the top of the document: provenance, conventions, what is not carried, and
/// the approximations with their measured errors.
fn header(model: &Model, approx: &[Approximation]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "    Written by paleomech export-mjcf from model '{}'. Units SI, angles in radians, y up.",
        model.name
    );
    s.push_str(
        "    Joints are named after the coordinates; qpos0 (= ref) is the model's default pose.\n",
    );
    s.push_str("    Moment arms: r = -dL/dq, i.e. minus the tendon Jacobian ten_J (chained through the\n    joint equalities for coupled joints).\n");
    let _ = writeln!(
        s,
        "    Muscles: force = Fmax; lengthrange = tendon slack length + [{}, {}] x optimal fibre length,\n    so MuJoCo's L0 and LT are the model's optimal fibre and tendon slack lengths. Not carried:\n    pennation angle, tendon compliance, the force-length-velocity curves (MuJoCo's own are used).",
        MUSCLE_RANGE[0], MUSCLE_RANGE[1]
    );
    for a in approx {
        let _ = writeln!(
            s,
            "    Approximation: {}: {}; max length error {:.3e} m, moment arm {:.3e}.",
            a.element, a.rule, a.max_length_error, a.max_moment_arm_error
        );
    }
    s
}
