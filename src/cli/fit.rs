//! `paleomech fit MESH --shape sphere|cylinder|plane|ellipsoid [--region …] [--json]`: fit an
//! articular-surface primitive to (a selection of) a mesh's vertices.
//!
//! Every vertex record of the file counts (duplicates included, as in Bishop et al.'s MATLAB
//! shape fitter). Results are in the mesh's own length unit. The selection and the fit are the
//! engine's (`paleomech_engine::build`), the same as the scene verbs `select` and `fit_*`.

use std::fmt::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glam::DVec3;
use paleomech_engine::build::{
    FitGeometry, FitMethod, FitShape as BuildShape, SelectionRule, fit_points, select,
};
use paleomech_engine::geometry::read_mesh;
use paleomech_engine::geometry::{Region, parse_index_file};
use serde_json::Value;

use super::CliError;

/// The primitive to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FitShape {
    /// Sphere (femoral head, acetabulum).
    Sphere,
    /// Cylinder (condyles, flexion axes).
    Cylinder,
    /// Plane (flat facets, reference planes).
    Plane,
    /// Ellipsoid (condyles, heads).
    Ellipsoid,
}

/// Arguments of `paleomech fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// A mesh file (.stl, .obj, .ply, .vtp).
    pub mesh: PathBuf,
    /// The primitive to fit.
    #[arg(long, value_enum)]
    pub shape: FitShape,
    /// Vertices to fit (default: all vertex records): `sphere:x,y,z,r`, `box:x0,y0,z0,x1,y1,z1`
    /// (two opposite corners), `group:NAME` (OBJ group / PLY label) or `indices:FILE` (one
    /// 0-based vertex index per line), in the mesh's units.
    #[arg(long)]
    pub region: Option<String>,
    /// Keep only vertices whose normal is within --max-angle of this direction: `x,y,z`.
    #[arg(long, requires = "max_angle", allow_hyphen_values = true)]
    pub normal: Option<String>,
    /// Half-angle of the normal cone, degrees (with --normal).
    #[arg(value_parser = super::finite_f64, long, requires = "normal")]
    pub max_angle: Option<f64>,
    /// Sphere only: refine the algebraic fit (Bishop et al.'s MATLAB result, the default) by a
    /// geometric Levenberg–Marquardt fit of Σ(|p − c| − r)².
    #[arg(long)]
    pub refine: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `paleomech fit`.
pub fn fit(args: &FitArgs) -> Result<(), CliError> {
    let (value, text) = fit_report(args)?;
    super::print_report(&value, &text, args.json)
}

/// A vertex selection as given by `--region`.
#[derive(Debug, Clone, PartialEq)]
pub enum RegionSpec {
    /// `sphere:x,y,z,r`.
    Region(Region),
    /// `group:NAME`.
    Group(String),
    /// `indices:FILE`.
    Indices(PathBuf),
}

/// Parses `n` comma-separated finite numbers; `what` names the option in the message.
fn numbers(text: &str, n: usize, what: &str) -> Result<Vec<f64>, CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(CliError::user(format!(
            "{what}: expected {n} comma-separated numbers, got {} in '{text}'",
            parts.len()
        )));
    }
    parts
        .iter()
        .map(|p| match p.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(CliError::user(format!(
                "{what}: '{p}' is not a finite number (in '{text}')"
            ))),
        })
        .collect()
}

/// Parses a `--region` string: `sphere:x,y,z,r`, `box:x0,y0,z0,x1,y1,z1`, `group:NAME` or
/// `indices:FILE` (lengths in the mesh's unit).
pub fn parse_region(text: &str) -> Result<RegionSpec, CliError> {
    let usage = "use sphere:x,y,z,r | box:x0,y0,z0,x1,y1,z1 | group:NAME | indices:FILE";
    let Some((kind, rest)) = text.split_once(':') else {
        return Err(CliError::user(format!(
            "--region '{text}' has no kind; {usage}"
        )));
    };
    match kind.trim() {
        "sphere" => {
            let v = numbers(rest, 4, "--region sphere:x,y,z,r")?;
            if v[3] <= 0.0 {
                return Err(CliError::user(format!(
                    "--region sphere: the radius must be > 0, got {}",
                    v[3]
                )));
            }
            Ok(RegionSpec::Region(Region::Sphere {
                centre: DVec3::new(v[0], v[1], v[2]),
                radius: v[3],
            }))
        }
        "box" => {
            let v = numbers(rest, 6, "--region box:x0,y0,z0,x1,y1,z1")?;
            let a = DVec3::new(v[0], v[1], v[2]);
            let b = DVec3::new(v[3], v[4], v[5]);
            Ok(RegionSpec::Region(Region::Box {
                centre: (a + b) * 0.5,
                half_extents: (b - a).abs() * 0.5,
            }))
        }
        "group" if !rest.trim().is_empty() => Ok(RegionSpec::Group(rest.trim().to_string())),
        "indices" if !rest.trim().is_empty() => Ok(RegionSpec::Indices(PathBuf::from(rest.trim()))),
        "group" | "indices" => Err(CliError::user(format!(
            "--region '{text}': give a name after '{kind}:'"
        ))),
        other => Err(CliError::user(format!(
            "--region kind '{other}' is unknown; {usage}"
        ))),
    }
}

/// The selection rules of `--region` and `--normal`/`--max-angle` (none: every vertex record).
fn rules(args: &FitArgs, n_vertices: usize) -> Result<Vec<SelectionRule>, CliError> {
    let mut rules = Vec::new();
    match args.region.as_deref().map(parse_region).transpose()? {
        Some(RegionSpec::Region(Region::Sphere { centre, radius })) => {
            rules.push(SelectionRule::Sphere { centre, radius })
        }
        Some(RegionSpec::Region(Region::Box {
            centre,
            half_extents,
        })) => rules.push(SelectionRule::Box {
            min: centre - half_extents,
            max: centre + half_extents,
        }),
        Some(RegionSpec::Group(name)) => rules.push(SelectionRule::Group(name)),
        Some(RegionSpec::Indices(file)) => {
            let text = std::fs::read_to_string(&file).map_err(|e| {
                CliError::user(format!("cannot read index file {}: {e}", file.display()))
            })?;
            let indices = parse_index_file(&text, n_vertices)
                .map_err(|e| CliError::user(format!("{}: {e}", file.display())))?;
            rules.push(SelectionRule::Vertices(indices));
        }
        None => {}
    }
    if let (Some(n), Some(deg)) = (&args.normal, args.max_angle) {
        let v = numbers(n, 3, "--normal x,y,z")?;
        rules.push(SelectionRule::Normal {
            direction: DVec3::new(v[0], v[1], v[2]),
            max_deg: deg,
        });
    }
    Ok(rules)
}

fn v3(v: DVec3) -> String {
    format!("[{:.6}, {:.6}, {:.6}]", v.x, v.y, v.z)
}

/// The JSON object and the table that `fit` prints, for the given arguments: the engine's
/// selection and fit (`paleomech_engine::build`), the same functions as the scene verbs.
pub fn fit_report(args: &FitArgs) -> Result<(Value, String), CliError> {
    if !args.mesh.exists() {
        return Err(CliError::user(format!(
            "{} does not exist; give a mesh file (.stl, .obj, .ply or .vtp)",
            args.mesh.display()
        )));
    }
    if args.refine && args.shape != FitShape::Sphere {
        return Err(CliError::user(
            "--refine applies to --shape sphere only (the cylinder fit is always refined \
             geometrically; plane and ellipsoid fits are the published algebraic ones)",
        ));
    }
    let mesh = read_mesh(&args.mesh).map_err(|e| CliError::user(e.to_string()))?;
    let label = args.mesh.display().to_string();
    let rules = rules(args, mesh.vertices.len())?;
    let indices = select(&mesh, &rules).map_err(|e| CliError::user(format!("{label}: {e}")))?;
    let points: Vec<DVec3> = indices.iter().map(|&i| mesh.vertices[i as usize]).collect();
    let (shape, method) = match args.shape {
        FitShape::Sphere => (
            BuildShape::Sphere,
            if args.refine {
                FitMethod::Geometric
            } else {
                FitMethod::Algebraic
            },
        ),
        FitShape::Cylinder => (BuildShape::Cylinder, FitMethod::Algebraic),
        FitShape::Plane => (BuildShape::Plane, FitMethod::Algebraic),
        FitShape::Ellipsoid => (BuildShape::Ellipsoid, FitMethod::Algebraic),
    };
    let f = fit_points(&points, shape, method, shape.name(), &label)
        .map_err(|e| CliError::user(format!("{label}: {e}")))?;
    let mut t = String::new();
    let _ = writeln!(t, "mesh: {label}");
    let _ = writeln!(
        t,
        "shape: {}, {}",
        shape.name(),
        match (shape, method) {
            (BuildShape::Sphere, FitMethod::Geometric) =>
                "geometric (Levenberg-Marquardt from the algebraic fit)",
            (BuildShape::Sphere, FitMethod::Algebraic) =>
                "algebraic least squares (Bishop et al. 2021 MATLAB)",
            (BuildShape::Cylinder, _) => "Eberly, then geometric refinement",
            (BuildShape::Plane, _) => "PCA",
            (BuildShape::Ellipsoid, _) => "Petrov algebraic",
        }
    );
    let _ = writeln!(t, "points: {}", f.n_points);
    match f.geometry {
        FitGeometry::Sphere { centre, radius } => {
            let _ = writeln!(t, "centre: {}  ± {}", v3(centre), v3(f.centre_sigma));
            let r_sigma = f.uncertainty["radius"].as_f64().unwrap_or(f64::NAN);
            let _ = writeln!(t, "radius: {radius:.6}  ± {r_sigma:.6}");
        }
        FitGeometry::Cylinder {
            point,
            axis,
            radius,
            height,
        } => {
            let _ = writeln!(t, "point on axis: {}", v3(point));
            let _ = writeln!(t, "axis: {}", v3(axis));
            let r_sigma = f.uncertainty["radius"].as_f64().unwrap_or(f64::NAN);
            let _ = writeln!(t, "radius: {radius:.6}  ± {r_sigma:.6}");
            let _ = writeln!(t, "height (extent along the axis): {height:.6}");
        }
        FitGeometry::Plane { point, normal } => {
            let _ = writeln!(t, "point: {}", v3(point));
            let _ = writeln!(t, "normal: {}", v3(normal));
        }
        FitGeometry::Ellipsoid {
            centre,
            radii,
            axes,
        } => {
            let _ = writeln!(t, "centre: {}", v3(centre));
            let _ = writeln!(t, "radii: {}", v3(radii));
            let _ = writeln!(t, "axis 1: {}", v3(axes.x_axis));
            let _ = writeln!(t, "axis 2: {}", v3(axes.y_axis));
            let _ = writeln!(t, "axis 3: {}", v3(axes.z_axis));
        }
    }
    let _ = writeln!(t, "rms residual: {:.6}", f.rms);
    let _ = writeln!(t, "(lengths in the mesh's units)");
    Ok((f.cli_json(), t))
}
