//! Body mass properties from MJCF: an `<inertial>` element, or (MuJoCo's `inertiafromgeom`) the
//! sum of the body's geoms, each of uniform density (MuJoCo's default 1000 kg/m³) or of its
//! given mass. Primitive geoms use MuJoCo's closed forms (the capsule as a cylinder plus two
//! hemispheres); a mesh uses the exact polyhedral integrals of its closed surface, which is
//! MuJoCo's `inertia="exact"` (MuJoCo's default `legacy` differs for non-convex meshes).
//!
//! Units: kg, m, kg·m²; inertia about the COM as matrix elements (Ixy = −∫xy dm).

use std::path::Path;

use glam::{DMat3, DQuat, DVec3};
use paleomech_engine::geometry::read_mesh;
use paleomech_engine::mass::{hull_mass_properties, mass_properties};

use super::attrs::{Compiler, Defaults, View};
use super::error::MjcfImportError;
use super::tree::El;

/// Mass, COM and inertia about the COM of one geom or of a body, in the frame of the caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeomMass {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass, m.
    pub com: DVec3,
    /// Inertia about the COM, kg·m².
    pub inertia: DMat3,
}

impl Default for GeomMass {
    fn default() -> GeomMass {
        GeomMass {
            mass: 0.0,
            com: DVec3::ZERO,
            inertia: DMat3::ZERO,
        }
    }
}

impl GeomMass {
    /// The same solid, moved by the geom's pose (geom frame → body frame).
    pub fn placed(self, pos: DVec3, quat: DQuat) -> GeomMass {
        let r = DMat3::from_quat(quat);
        GeomMass {
            mass: self.mass,
            com: pos + r * self.com,
            inertia: r * self.inertia * r.transpose(),
        }
    }
}

/// The combined mass properties of several solids (parallel-axis theorem).
pub fn combine(parts: &[GeomMass]) -> GeomMass {
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    if mass <= 0.0 {
        return GeomMass::default();
    }
    let com = parts.iter().map(|p| p.mass * p.com).sum::<DVec3>() / mass;
    let inertia = parts.iter().fold(DMat3::ZERO, |acc, p| {
        let d = p.com - com;
        acc + p.inertia
            + p.mass * (DMat3::from_diagonal(DVec3::splat(d.length_squared())) - outer(d, d))
    });
    GeomMass { mass, com, inertia }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Volume (m³) and unit-density principal moments (m⁵) of a primitive geom in its own frame.
fn primitive(el: &El, kind: &str, size: &[f64]) -> Result<(f64, DVec3), MjcfImportError> {
    let need = |n: usize| -> Result<(), MjcfImportError> {
        if size.len() < n || size[..n].iter().any(|s| *s <= 0.0) {
            return Err(el.error(format!(
                "{kind} geom: size needs {n} positive number(s) to give it a mass (or set mass=\"0\")"
            )));
        }
        Ok(())
    };
    let pi = std::f64::consts::PI;
    Ok(match kind {
        "sphere" => {
            need(1)?;
            let r = size[0];
            let v = 4.0 / 3.0 * pi * r.powi(3);
            (v, DVec3::splat(0.4 * v * r * r))
        }
        "capsule" => {
            need(2)?;
            let (r, h) = (size[0], 2.0 * size[1]);
            let vc = pi * r * r * h;
            let vs = 4.0 / 3.0 * pi * r.powi(3);
            let side = vc * (3.0 * r * r + h * h) / 12.0
                + 0.4 * vs * r * r
                + vs * h * (3.0 * r + 2.0 * h) / 8.0;
            let axial = vc * r * r / 2.0 + 0.4 * vs * r * r;
            (vc + vs, DVec3::new(side, side, axial))
        }
        "cylinder" => {
            need(2)?;
            let (r, h) = (size[0], 2.0 * size[1]);
            let v = pi * r * r * h;
            let side = v * (3.0 * r * r + h * h) / 12.0;
            (v, DVec3::new(side, side, v * r * r / 2.0))
        }
        "ellipsoid" => {
            need(3)?;
            let (a, b, c) = (size[0], size[1], size[2]);
            let v = 4.0 / 3.0 * pi * a * b * c;
            (
                v,
                DVec3::new(
                    v * (b * b + c * c),
                    v * (a * a + c * c),
                    v * (a * a + b * b),
                ) / 5.0,
            )
        }
        "box" => {
            need(3)?;
            let (a, b, c) = (size[0], size[1], size[2]);
            let v = 8.0 * a * b * c;
            (
                v,
                DVec3::new(
                    v * (b * b + c * c),
                    v * (a * a + c * c),
                    v * (a * a + b * b),
                ) / 3.0,
            )
        }
        other => {
            return Err(el.error(format!(
                "geom type \"{other}\" cannot give mass; use sphere, capsule, cylinder, ellipsoid, \
                 box or mesh, or give the body an <inertial>"
            )));
        }
    })
}

/// A primitive geom's mass properties in its own frame: of `density` (kg/m³), or of mass
/// `explicit` (kg) when given.
pub fn primitive_mass(
    el: &El,
    kind: &str,
    size: &[f64],
    density: f64,
    explicit: Option<f64>,
) -> Result<GeomMass, MjcfImportError> {
    if explicit == Some(0.0) || (explicit.is_none() && density == 0.0) {
        return Ok(GeomMass::default());
    }
    let (volume, moments) = primitive(el, kind, size)?;
    let rho = scaled_density(el, volume, density, explicit)?;
    Ok(GeomMass {
        mass: rho * volume,
        com: DVec3::ZERO,
        inertia: DMat3::from_diagonal(rho * moments),
    })
}

fn scaled_density(
    el: &El,
    volume: f64,
    density: f64,
    explicit: Option<f64>,
) -> Result<f64, MjcfImportError> {
    match explicit {
        Some(m) if m < 0.0 => Err(el.error(format!("mass {m} is negative"))),
        Some(m) => Ok(m / volume),
        None if density < 0.0 => Err(el.error(format!("density {density} is negative"))),
        None => Ok(density),
    }
}

/// A mesh geom's mass properties in the geom frame: the closed surface of the mesh file at
/// `path` scaled by `scale`, of `density` or of mass `explicit`; a mesh that is not closed
/// gets its convex hull's mass properties and a warning (the second value).
pub fn mesh_mass(
    el: &El,
    path: &Path,
    scale: DVec3,
    density: f64,
    explicit: Option<f64>,
) -> Result<(GeomMass, Option<String>), MjcfImportError> {
    if explicit == Some(0.0) || (explicit.is_none() && density == 0.0) {
        return Ok((GeomMass::default(), None));
    }
    let mesh = read_mesh(path).map_err(|e| {
        el.error(format!(
            "mesh {} gives this geom's mass and cannot be read: {e}",
            path.display()
        ))
    })?;
    // STL stores every triangle's corners apart: weld coincident vertices first.
    let (mesh, _) = mesh
        .weld(0.0)
        .map_err(|e| el.error(format!("mesh {} cannot be welded: {e}", path.display())))?;
    let vertices: Vec<DVec3> = mesh.vertices.iter().map(|v| *v * scale).collect();
    let (unit, note) = match mass_properties(&vertices, &mesh.triangles, 1.0) {
        Ok(u) => (u, None),
        Err(open) => {
            let hull = hull_mass_properties(&vertices, 1.0).map_err(|e| {
                el.error(format!(
                    "mesh {} gives this geom's mass, is not closed ({open}) and has no convex \
                     hull ({e}); give the body an <inertial> or the geom mass=\"0\"",
                    path.display()
                ))
            })?;
            let note = format!(
                "{}:{}: mesh {} is not a closed surface: its mass is its convex hull's (MuJoCo's \
                 inertia=\"convex\"; MuJoCo's default \"legacy\" differs for such a mesh)",
                el.file,
                el.line,
                path.display()
            );
            (hull, Some(note))
        }
    };
    let rho = scaled_density(el, unit.volume, density, explicit)?;
    Ok((
        GeomMass {
            mass: rho * unit.volume,
            com: unit.com,
            inertia: rho * unit.inertia_about_com,
        },
        note,
    ))
}

/// The mass properties an `<inertial>` element gives, in the body frame.
pub fn inertial(
    el: &El,
    compiler: &Compiler,
    defaults: &Defaults,
) -> Result<GeomMass, MjcfImportError> {
    let v = View::new(el, "inertial", "main", defaults)?;
    let mass = v
        .fixed("mass", 1)?
        .ok_or_else(|| el.error("<inertial> needs mass (kg)"))?[0];
    if mass < 0.0 {
        return Err(el.error(format!("<inertial> mass {mass} is negative")));
    }
    let com = v
        .fixed("pos", 3)?
        .map(|p| DVec3::new(p[0], p[1], p[2]))
        .ok_or_else(|| el.error("<inertial> needs pos (the centre of mass, m)"))?;
    let inertia = match (v.fixed("diaginertia", 3)?, v.fixed("fullinertia", 6)?) {
        (Some(d), None) => {
            let r = DMat3::from_quat(v.orientation(compiler)?);
            r * DMat3::from_diagonal(DVec3::new(d[0], d[1], d[2])) * r.transpose()
        }
        (None, Some(f)) => DMat3::from_cols(
            DVec3::new(f[0], f[3], f[4]),
            DVec3::new(f[3], f[1], f[5]),
            DVec3::new(f[4], f[5], f[2]),
        ),
        (Some(_), Some(_)) => {
            return Err(el.error("<inertial> has both diaginertia and fullinertia; keep one"));
        }
        (None, None) => {
            return Err(el.error("<inertial> needs diaginertia or fullinertia (kg·m²)"));
        }
    };
    Ok(GeomMass { mass, com, inertia })
}

#[cfg(test)]
mod tests {
    use super::super::tree::parse_tree;
    use super::*;

    fn el() -> El {
        parse_tree("<mujoco/>", "m.xml", None).unwrap()
    }

    #[test]
    fn primitives_match_their_closed_forms() {
        let e = el();
        let pi = std::f64::consts::PI;
        // Sphere r = 0.1 of 1000 kg/m³: m = 4/3 π r³ ρ, I = 2/5 m r².
        let s = primitive_mass(&e, "sphere", &[0.1], 1000.0, None).unwrap();
        assert!((s.mass - 4.0 / 3.0 * pi * 1e-3 * 1000.0).abs() < 1e-12);
        assert!((s.inertia.col(0).x - 0.4 * s.mass * 0.01).abs() < 1e-15);
        // Box 0.2 × 0.4 × 0.6 m (half sizes 0.1, 0.2, 0.3) of mass 2 kg: Ixx = m(b² + c²)/12.
        let b = primitive_mass(&e, "box", &[0.1, 0.2, 0.3], 1000.0, Some(2.0)).unwrap();
        assert!((b.mass - 2.0).abs() < 1e-15);
        assert!((b.inertia.col(0).x - 2.0 * (0.16 + 0.36) / 12.0).abs() < 1e-15);
        assert!((b.inertia.col(2).z - 2.0 * (0.04 + 0.16) / 12.0).abs() < 1e-15);
        // A capsule of zero-length shaft is a sphere.
        let c = primitive_mass(&e, "capsule", &[0.1, 1e-12], 1000.0, None).unwrap();
        assert!((c.mass - s.mass).abs() < 1e-9);
        assert!((c.inertia.col(0).x - s.inertia.col(0).x).abs() < 1e-12);
        // Cylinder r = 0.1, length 0.4, 3 kg: Izz = m r²/2, Ixx = m(3r² + h²)/12.
        let y = primitive_mass(&e, "cylinder", &[0.1, 0.2], 1000.0, Some(3.0)).unwrap();
        assert!((y.inertia.col(2).z - 3.0 * 0.01 / 2.0).abs() < 1e-15);
        assert!((y.inertia.col(0).x - 3.0 * (0.03 + 0.16) / 12.0).abs() < 1e-15);
        assert!(primitive_mass(&e, "sphere", &[], 1000.0, None).is_err());
    }

    #[test]
    fn combining_two_spheres_uses_the_parallel_axis_theorem() {
        let e = el();
        let s = primitive_mass(&e, "sphere", &[0.1], 1000.0, Some(1.0)).unwrap();
        let a = s.placed(DVec3::new(0.5, 0.0, 0.0), DQuat::IDENTITY);
        let b = s.placed(DVec3::new(-0.5, 0.0, 0.0), DQuat::IDENTITY);
        let c = combine(&[a, b]);
        assert_eq!(c.mass, 2.0);
        assert!(c.com.length() < 1e-15);
        // Iyy = 2(2/5 m r² + m d²) with d = 0.5; Ixx = 2·2/5 m r².
        assert!((c.inertia.col(1).y - 2.0 * (0.004 + 0.25)).abs() < 1e-12);
        assert!((c.inertia.col(0).x - 0.008).abs() < 1e-15);
    }
}
