//! `import_mjcf`: an MJCF musculoskeletal model in, an engine [`Model`] out, in MuJoCo wrap
//! mode.
//!
//! What is read (docs/mujoco.md §Import):
//! - `<compiler>` angle, eulerseq, meshdir/assetdir, autolimits, inertiafromgeom,
//!   inertiagrouprange; `<default>` classes with `childclass`; `<include>` files (inside the
//!   model's folder);
//! - bodies with their pose (joints through [`joint_runs`]), `<inertial>` or geom-derived mass, mesh geoms for display;
//! - hinge and slide joints as coordinates named after the joint, in radians and metres of
//!   MuJoCo's `qpos` (default = `ref`, MuJoCo's `qpos0`); ball and free joints as `<joint>_rx …`
//!   and `<joint>_tx … _rz` coordinates (see [`bodies`]);
//! - sites, spatial tendons over sphere and cylinder geoms with side sites, muscle actuators, motors
//!   on joints, joint equalities (see [`tendons`]).
//!
//! Everything else in the file (visual, options, contacts, sensors, keyframes, …) cannot change
//! kinematics, mass or paths and is skipped; elements the importer cannot carry are errors or
//! warnings that say so, never silent substitutions.

pub mod attrs;
pub mod bodies;
pub mod error;
pub mod inertia;
pub mod joint_runs;
pub mod tendons;
pub mod tree;

use std::path::Path;

use paleomech_engine::model::{Model, WrapMode, validate};

pub use error::MjcfImportError;

/// The imported model and what could not be carried over.
#[derive(Debug, Clone)]
pub struct MjcfImport {
    /// The model (wrap mode [`WrapMode::MuJoCo`]).
    pub model: Model,
    /// Elements not imported or changed, one line each with the file and line.
    pub warnings: Vec<String>,
}

/// Imports the MJCF file at `path` (includes resolved in its folder).
pub fn import_mjcf(path: &Path) -> Result<MjcfImport, MjcfImportError> {
    let root = tree::read_tree(path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    build(&root, &path.display().to_string(), Some(dir))
}

/// Imports MJCF `text`, named `file` in messages; includes and meshes are resolved in `dir`
/// (without one, an include is an error and meshes are not attached).
pub fn import_mjcf_str(
    text: &str,
    file: &str,
    dir: Option<&Path>,
) -> Result<MjcfImport, MjcfImportError> {
    let root = tree::parse_tree(text, file, dir)?;
    build(&root, file, dir)
}

fn build(root: &tree::El, file: &str, dir: Option<&Path>) -> Result<MjcfImport, MjcfImportError> {
    let compiler = attrs::Compiler::from_root(root)?;
    let defaults = attrs::Defaults::from_root(root)?;
    let mut model = Model {
        name: root.attr("model").unwrap_or("").to_string(),
        wrap_mode: WrapMode::MuJoCo,
        ..Model::default()
    };
    let mut tree = bodies::read_bodies(root, &compiler, &defaults, dir, &mut model)?;
    tree.warnings
        .splice(0..0, compiler.not_applied.iter().cloned());
    tendons::read_tendons(root, &defaults, &mut tree, &mut model)?;
    overflow_check(root, &model)?;
    let issues = validate(&model);
    if !issues.is_empty() {
        return Err(MjcfImportError::Invalid {
            file: file.to_string(),
            message: issues
                .iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    Ok(MjcfImport {
        model,
        warnings: tree.warnings,
    })
}

/// Refuses a model in which a derived number (mass, inertia, pose, muscle length) overflowed
/// from finite but huge inputs; ±inf control bounds (an unbounded motor) are allowed.
fn overflow_check(root: &tree::El, model: &Model) -> Result<(), MjcfImportError> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    for b in &model.bodies {
        let ok = finite(&[b.mass])
            && b.com.is_finite()
            && finite(&b.inertia.to_cols_array())
            && b.meshes
                .iter()
                .all(|m| m.offset.translation.is_finite() && m.offset.orientation_xyz.is_finite());
        if !ok {
            return Err(root.error(format!(
                "body '{}': its mass properties or mesh pose overflow (a size, density or mass \
                 in the file is too large); check the values and their units",
                b.name
            )));
        }
    }
    for j in &model.joints {
        let o = [j.parent_offset, j.child_offset];
        if !o
            .iter()
            .all(|o| o.translation.is_finite() && o.orientation_xyz.is_finite())
        {
            return Err(root.error(format!(
                "joint '{}': its frame overflows (a position in the file is too large)",
                j.name
            )));
        }
    }
    for m in &model.muscles {
        if !finite(&[m.fmax, m.optimal_fibre_length, m.tendon_slack_length]) {
            return Err(root.error(format!(
                "muscle '{}': Fmax or its lengths overflow (force, gear or lengthrange too large)",
                m.name
            )));
        }
    }
    if paleomech_engine::finite::has_non_finite(&model.couplers)
        || paleomech_engine::finite::has_non_finite(&model.coordinates)
    {
        return Err(root.error(
            "a joint equality's polynomial or a joint's range overflows (a polycoef, ref or range \
             in the file is too large)",
        ));
    }
    Ok(())
}
