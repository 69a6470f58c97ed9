//! `paleomech inspect MODEL`: a readable listing of the model.

use std::fmt::Write;
use std::path::Path;

use paleomech_engine::model::{CoordinateKind, Model};

use super::{CliError, is_mjcf, is_osim, load_model_source};

pub fn inspect(path: &Path) -> Result<(), CliError> {
    if is_osim(path) {
        let report =
            paleomech_osim::import_osim(path).map_err(|e| CliError::user(e.to_string()))?;
        print!("{}", describe(&report.model));
        print!("\n{}", paleomech_osim::describe_import(&report));
        return Ok(());
    }
    if is_mjcf(path) {
        let imported =
            paleomech_mujoco::import_mjcf(path).map_err(|e| CliError::user(e.to_string()))?;
        print!("{}", describe(&imported.model));
        println!("\nnot imported or changed ({}):", imported.warnings.len());
        for w in &imported.warnings {
            println!("  {w}");
        }
        return Ok(());
    }
    let loaded = load_model_source(path)?;
    print!("{}", describe(&loaded.scene.model));
    Ok(())
}

/// The text `inspect` prints (angles in degrees, labelled).
pub fn describe(model: &Model) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model: {}", model.name);
    let _ = writeln!(s, "total mass: {:.4} kg", model.total_mass());
    let _ = writeln!(s, "\nbodies ({}):", model.bodies.len());
    for b in &model.bodies {
        let _ = writeln!(
            s,
            "  {:<20} mass {:>9.4} kg  com [{:.4}, {:.4}, {:.4}] m  meshes {}",
            b.name,
            b.mass,
            b.com.x,
            b.com.y,
            b.com.z,
            b.meshes.len()
        );
    }
    let _ = writeln!(s, "\njoints ({}):", model.joints.len());
    for j in &model.joints {
        let _ = writeln!(
            s,
            "  {:<20} {:?}  {} -> {}  coordinates [{}]",
            j.name,
            j.joint_type,
            j.parent,
            j.child,
            j.coordinates.join(", ")
        );
    }
    let _ = writeln!(s, "\ncoordinates ({}):", model.coordinates.len());
    for c in &model.coordinates {
        let (scale, unit) = match c.kind {
            CoordinateKind::Rotational => (180.0 / std::f64::consts::PI, "deg"),
            CoordinateKind::Translational => (1.0, "m"),
        };
        let _ = writeln!(
            s,
            "  {:<20} range [{:>8.2}, {:>8.2}] {unit}  default {:>8.2} {unit}{}{}",
            c.name,
            c.range[0] * scale,
            c.range[1] * scale,
            c.default * scale,
            if c.locked { "  locked" } else { "" },
            if c.clamped { "  clamped" } else { "" }
        );
    }
    let _ = writeln!(s, "\nwrap surfaces ({}):", model.wrap_surfaces.len());
    for w in &model.wrap_surfaces {
        let _ = writeln!(
            s,
            "  {:<20} on {:<16} {:?}{}",
            w.name,
            w.body,
            w.shape,
            if w.active { "" } else { "  inactive" }
        );
    }
    let _ = writeln!(s, "\nmuscles ({}):", model.muscles.len());
    for m in &model.muscles {
        let wraps: Vec<&str> = m.wraps.iter().map(|w| w.surface.as_str()).collect();
        let _ = writeln!(
            s,
            "  {:<20} Fmax {:>9.2} N  lo {:.4} m  lts {:.4} m  {} points  wraps [{}]{}",
            m.name,
            m.fmax,
            m.optimal_fibre_length,
            m.tendon_slack_length,
            m.points.len(),
            wraps.join(", "),
            m.group
                .as_ref()
                .map(|g| format!("  group {g}"))
                .unwrap_or_default()
        );
    }
    s
}
