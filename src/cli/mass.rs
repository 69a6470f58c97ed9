//! `paleomech mass MESH|SCENE [--density KG_M3] [--units mm|cm|m] [--json]`: mass properties of
//! a closed mesh, or the whole-body mass properties of a scene's model in its default pose.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use glam::{DMat3, DVec3};
use paleomech_engine::build::closed_mesh_mass;
use paleomech_engine::ecs::Sim;
use paleomech_engine::ecs::{MassIssues, WholeBody};
use paleomech_engine::geometry::LengthUnit;
use paleomech_engine::geometry::{MeshFormat, read_mesh};
use paleomech_engine::mass::hull_mass_properties;
use serde_json::{Value, json};

use super::{CliError, load_scene};

/// Density used for a mesh when `--density` is not given (kg/m³): water, close to soft tissue.
pub const DEFAULT_DENSITY: f64 = 1000.0;

/// Arguments of `paleomech mass`.
#[derive(Debug, Args)]
pub struct MassArgs {
    /// A closed mesh (.stl, .obj, .ply, .vtp), or a scene folder / .rhai file.
    pub input: PathBuf,
    /// Uniform density of the mesh's solid, kg/m³ (default 1000). Scenes declare densities per
    /// tissue instead.
    #[arg(value_parser = super::finite_f64, long, value_name = "KG_M3", allow_negative_numbers = true)]
    pub density: Option<f64>,
    /// Length unit of the mesh's coordinates: mm, cm or m (default m).
    #[arg(long, default_value = "m")]
    pub units: String,
    /// Reverse the winding of flipped triangles (and inward shells) before integrating.
    #[arg(long)]
    pub repair_orientation: bool,
    /// Integrate the convex hull of the vertices instead of the mesh (for open bone meshes;
    /// the result is the hull's, not the bone's).
    #[arg(long)]
    pub hull: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `paleomech mass`.
pub fn mass(args: &MassArgs) -> Result<(), CliError> {
    let (value, text) = mass_report(args)?;
    super::print_report(&value, &text, args.json)
}

fn arr(v: DVec3) -> Value {
    json!([v.x, v.y, v.z])
}

/// A 3×3 matrix as rows.
fn rows(m: DMat3) -> Value {
    let r = m.transpose();
    json!([
        [r.x_axis.x, r.x_axis.y, r.x_axis.z],
        [r.y_axis.x, r.y_axis.y, r.y_axis.z],
        [r.z_axis.x, r.z_axis.y, r.z_axis.z]
    ])
}

fn table_matrix(t: &mut String, m: DMat3) {
    let r = m.transpose();
    for row in [r.x_axis, r.y_axis, r.z_axis] {
        let _ = writeln!(
            t,
            "    [{:>14.6e} {:>14.6e} {:>14.6e}]",
            row.x, row.y, row.z
        );
    }
}

fn is_scene(path: &Path) -> bool {
    path.is_dir() || path.extension().and_then(|e| e.to_str()) == Some("rhai")
}

/// The JSON object and the table that `mass` prints, for the given arguments.
pub fn mass_report(args: &MassArgs) -> Result<(Value, String), CliError> {
    if !args.input.exists() {
        return Err(CliError::user(format!(
            "{} does not exist; give a closed mesh (.stl, .obj, .ply, .vtp) or a scene",
            args.input.display()
        )));
    }
    if is_scene(&args.input) {
        if args.density.is_some() || args.hull || args.repair_orientation {
            return Err(CliError::user(
                "--density, --hull and --repair-orientation apply to a mesh; a scene declares \
                 its masses and tissue densities itself",
            ));
        }
        return scene_report(&args.input);
    }
    let ext = args
        .input
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("");
    if MeshFormat::from_extension(ext).is_none() {
        return Err(CliError::user(format!(
            "{} is neither a mesh (.stl, .obj, .ply, .vtp) nor a scene (folder or .rhai)",
            args.input.display()
        )));
    }
    mesh_report(args)
}

fn mesh_report(args: &MassArgs) -> Result<(Value, String), CliError> {
    let density = args.density.unwrap_or(DEFAULT_DENSITY);
    if !(density.is_finite() && density > 0.0) {
        return Err(CliError::user(format!(
            "--density {density}: give a finite density > 0 in kg/m³ (e.g. 1000)"
        )));
    }
    let Some(unit) = LengthUnit::parse(&args.units) else {
        return Err(CliError::user(format!(
            "--units '{}' is unknown; use mm, cm or m",
            args.units
        )));
    };
    let name = args.input.display().to_string();
    let mut mesh = read_mesh(&args.input).map_err(|e| CliError::user(e.to_string()))?;
    mesh.scale_to_metres(unit);
    let (props, notes, method) = if args.hull {
        // The hull of the distinct vertices (exact duplicates merged, none moved).
        let (welded, _) = mesh
            .weld(0.0)
            .map_err(|e| CliError::user(format!("{name}: {e}")))?;
        let p = hull_mass_properties(&welded.vertices, density)
            .map_err(|e| CliError::user(format!("{name}: {e}")))?;
        (p, Vec::new(), "convex hull of the vertices")
    } else {
        let (p, notes) =
            closed_mesh_mass(&mesh, density, args.repair_orientation).map_err(|e| {
                CliError::user(format!(
                    "{name}: {e}\n(an open bone mesh can be estimated with --hull, which \
                     integrates its convex hull instead)"
                ))
            })?;
        (p, notes, "closed mesh (Mirtich/Eberly integrals)")
    };
    let value = json!({
        "volume_m3": props.volume,
        "mass_kg": props.mass,
        "com_m": arr(props.com),
        "inertia_kg_m2": rows(props.inertia_about_com),
        "density_kg_m3": density,
        "units": args.units,
        "method": if args.hull { "convex_hull" } else { "closed_mesh" },
        "notes": notes,
    });
    let mut t = String::new();
    let _ = writeln!(t, "mesh: {name} (units {}; {method})", args.units);
    for n in &notes {
        let _ = writeln!(t, "note: {n}");
    }
    let _ = writeln!(t, "density:  {density} kg/m³");
    let _ = writeln!(t, "volume:   {:.9e} m³", props.volume);
    let _ = writeln!(t, "mass:     {:.9e} kg", props.mass);
    let c = props.com;
    let _ = writeln!(t, "COM:      [{:.9}, {:.9}, {:.9}] m", c.x, c.y, c.z);
    let _ = writeln!(t, "inertia about the COM (kg·m², Ixy = −∫xy dm):");
    table_matrix(&mut t, props.inertia_about_com);
    Ok((value, t))
}

fn scene_report(path: &Path) -> Result<(Value, String), CliError> {
    let scene = load_scene(path)?;
    let mut sim =
        Sim::from_model(scene.model.clone()).map_err(|e| CliError::user(e.to_string()))?;
    sim.tick();
    let issues = sim
        .world
        .get_resource::<MassIssues>()
        .map(|i| i.0.clone())
        .unwrap_or_default();
    if !issues.is_empty() {
        return Err(CliError::user(format!(
            "scene {}: the mass properties could not be computed:\n  - {}",
            scene.name,
            issues.join("\n  - ")
        )));
    }
    let Some(w) = sim.world.get_resource::<WholeBody>().copied() else {
        return Err(CliError::user(format!(
            "scene {}: no body has mass; declare body masses or tissues",
            scene.name
        )));
    };
    let bodies: Vec<Value> = scene
        .model
        .bodies
        .iter()
        .map(|b| json!({ "name": b.name, "mass_kg": b.mass, "com_m": arr(b.com) }))
        .collect();
    let value = json!({
        "scene": scene.name,
        "mass_kg": w.mass,
        "com_m": arr(w.com),
        "inertia_kg_m2": rows(w.inertia_about_com),
        "frame": "ground, default pose",
        "bodies": bodies,
    });
    let mut t = String::new();
    let _ = writeln!(t, "scene: {} (default pose)", scene.name);
    let _ = writeln!(t, "whole-body mass: {:.6} kg", w.mass);
    let c = w.com;
    let _ = writeln!(t, "COM in ground:   [{:.6}, {:.6}, {:.6}] m", c.x, c.y, c.z);
    let _ = writeln!(t, "inertia about the COM, ground axes (kg·m²):");
    table_matrix(&mut t, w.inertia_about_com);
    let _ = writeln!(t, "bodies:");
    for b in &scene.model.bodies {
        let _ = writeln!(
            t,
            "  {:<20} {:>10.4} kg  COM (body frame) [{:.4}, {:.4}, {:.4}] m",
            b.name, b.mass, b.com.x, b.com.y, b.com.z
        );
    }
    Ok((value, t))
}
