//! Bone volumes and centres of mass of the Rankin et al. (2016) ostrich model, and the
//! Sellers et al. (2012) convex-hull whole-body mass compared with the model's 78.6 kg.
//!
//! The model is read with the OpenSim importer (`paleomech_osim`): each body's meshes with their
//! frames and units, and the joints, which place every bone in the model's default pose (every
//! coordinate at its default value) through the engine's kinematic tree.
//!
//! Run from the repository root: `cargo run --example ostrich_mass`.

use std::fmt::Write;
use std::path::Path;
use std::process::ExitCode;

use glam::DVec3;
use paleomech::engine::geometry::TriMesh;
use paleomech::engine::geometry::read_mesh;
use paleomech::engine::mass::mass_properties;
use paleomech::engine::mass::{hull_mass_properties, sellers_2012_whole_body};
use paleomech::engine::model::Model;
use paleomech::engine::model::build_tree;
use paleomech_osim::import_osim;

/// Density used for the hull estimate (kg/m³): water, as is usual with Sellers et al. (2012)'s
/// factor (the factor itself absorbs the soft tissue beyond the hull).
const HULL_DENSITY: f64 = 1000.0;

/// One bone mesh of the model.
struct BoneReport {
    /// Mesh file name as the model declares it.
    file: String,
    /// The body it is attached to.
    body: String,
    /// Vertex and triangle counts (as stored).
    n_vertices: usize,
    n_triangles: usize,
    /// Closed, manifold and consistently oriented after merging exactly coincident vertices.
    closed: bool,
    /// Why the mesh is not a closed solid (empty when closed).
    open_reason: String,
    /// Volume (m³): of the mesh when closed, of its convex hull otherwise.
    volume: f64,
    /// COM of that solid (uniform density) in the body frame (m).
    com_body: DVec3,
    /// The same in ground at the default pose (m).
    com_ground: DVec3,
}

/// The whole report.
struct OstrichReport {
    bones: Vec<BoneReport>,
    /// Number of bodies with a declared mass.
    n_bodies: usize,
    /// Sum of the declared body masses (kg).
    model_mass: f64,
    /// Convex hull of every bone vertex in ground, default pose: volume (m³) and COM (m).
    hull_volume: f64,
    hull_com: DVec3,
    /// Sellers et al. (2012) estimate: hull volume × 1.206 × 1000 kg/m³ (kg).
    sellers_mass: f64,
    /// Model's whole-body COM in ground at the default pose, from the declared body masses (m).
    model_com: DVec3,
    /// Number of bone vertices the hull is built over.
    n_points: usize,
}

/// Analyses the imported `model` at its default pose.
fn analyse(model: &Model) -> Result<OstrichReport, String> {
    let tree = build_tree(model).map_err(|e| format!("{}: {e}", model.name))?;
    let mut q = model.default_coordinates();
    tree.apply_couplers(&mut q);
    let poses = tree.poses(&q);
    let mut bones = Vec::new();
    let mut points = Vec::new();
    for (i, body) in model.bodies.iter().enumerate() {
        let pose = poses[i + 1];
        for m in &body.meshes {
            let mesh = read_mesh(&m.path).map_err(|e| e.to_string())?;
            let (scale, to_body) = (m.units.to_metres(), m.offset.to_affine());
            let in_body: Vec<DVec3> = mesh
                .vertices
                .iter()
                .map(|v| to_body.transform_point3(*v * scale))
                .collect();
            let (welded, _) = TriMesh {
                vertices: in_body.clone(),
                triangles: mesh.triangles.clone(),
                groups: vec![],
            }
            .weld(0.0)
            .map_err(|e| format!("{}: {e}", m.declared))?;
            let (closed, open_reason, props) =
                match mass_properties(&welded.vertices, &welded.triangles, 1.0) {
                    Ok(p) => (true, String::new(), p),
                    Err(e) => (
                        false,
                        e.to_string(),
                        hull_mass_properties(&in_body, 1.0)
                            .map_err(|e| format!("{}: {e}", m.declared))?,
                    ),
                };
            points.extend(in_body.iter().map(|p| pose.transform_point3(*p)));
            bones.push(BoneReport {
                file: m.declared.clone(),
                body: body.name.clone(),
                n_vertices: mesh.vertices.len(),
                n_triangles: mesh.triangles.len(),
                closed,
                open_reason,
                volume: props.volume,
                com_body: props.com,
                com_ground: pose.transform_point3(props.com),
            });
        }
    }
    let hull = hull_mass_properties(&points, HULL_DENSITY).map_err(|e| e.to_string())?;
    let sellers = sellers_2012_whole_body(&points, HULL_DENSITY).map_err(|e| e.to_string())?;
    let model_mass = model.total_mass();
    let model_com = model
        .bodies
        .iter()
        .zip(&poses[1..])
        .map(|(b, pose)| pose.transform_point3(b.com) * b.mass)
        .sum::<DVec3>()
        / model_mass;
    Ok(OstrichReport {
        bones,
        n_bodies: model.bodies.len(),
        model_mass,
        hull_volume: hull.volume,
        hull_com: hull.com,
        sellers_mass: sellers.estimate.mass,
        model_com,
        n_points: points.len(),
    })
}

/// The report as a readable table.
fn table(r: &OstrichReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<14} {:<18} {:>6} {:>6}  {:<6} {:>12}  {:<28} {:<28}",
        "mesh",
        "body",
        "verts",
        "tris",
        "solid",
        "volume cm³",
        "COM body frame (m)",
        "COM ground, default pose (m)"
    );
    for b in &r.bones {
        let _ = writeln!(
            s,
            "{:<14} {:<18} {:>6} {:>6}  {:<6} {:>12.3}  [{:>7.4} {:>7.4} {:>7.4}]   [{:>7.4} {:>7.4} {:>7.4}]",
            b.file,
            b.body,
            b.n_vertices,
            b.n_triangles,
            if b.closed { "mesh" } else { "HULL" },
            b.volume * 1e6,
            b.com_body.x,
            b.com_body.y,
            b.com_body.z,
            b.com_ground.x,
            b.com_ground.y,
            b.com_ground.z
        );
    }
    for b in r.bones.iter().filter(|b| !b.closed) {
        let _ = writeln!(s, "  {} is not a closed solid: {}", b.file, b.open_reason);
    }
    let _ = writeln!(
        s,
        "\nconvex hull of all bones (default pose): {:.6} m³, COM [{:.4} {:.4} {:.4}] m",
        r.hull_volume, r.hull_com.x, r.hull_com.y, r.hull_com.z
    );
    let _ = writeln!(
        s,
        "Sellers et al. 2012 estimate (× 1.206 × {HULL_DENSITY} kg/m³): {:.2} kg",
        r.sellers_mass
    );
    let _ = writeln!(
        s,
        "Rankin model total mass: {:.2} kg; ratio estimate/model = {:.3}",
        r.model_mass,
        r.sellers_mass / r.model_mass
    );
    let _ = writeln!(
        s,
        "model whole-body COM (declared masses, default pose): [{:.4} {:.4} {:.4}] m",
        r.model_com.x, r.model_com.y, r.model_com.z
    );
    s
}

fn main() -> ExitCode {
    let osim = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/ostrich/model")
        .join("Rankin2016_Ostrich.osim");
    let report = import_osim(&osim)
        .map_err(|e| format!("{}: {e}", osim.display()))
        .and_then(|imported| analyse(&imported.model));
    match report {
        Ok(report) => {
            print!("{}", table(&report));
            println!(
                "{} bodies with declared masses; convex hull over {} bone vertices",
                report.n_bodies, report.n_points
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("ostrich_mass: {e}");
            ExitCode::from(1)
        }
    }
}
