//! Segment mass properties for the build: a closed bone or flesh mesh of uniform density, or a
//! scaled convex hull of bone meshes (Sellers et al. 2012; Macaulay et al. 2023; a stated
//! factor), with a min–max bracket from a density range.

use glam::{DMat3, DVec3};

use super::BoneMesh;
use super::error::BuildError;
use crate::geometry::mesh::TriMesh;
use crate::mass::hull::{
    HullMassEstimate, Macaulay2023Group, macaulay_2023_segment, scaled_hull_estimate,
    sellers_2012_whole_body,
};
use crate::mass::trimesh::{MassProperties, mass_properties, orient_consistently};

/// How a hull volume becomes a segment volume.
#[derive(Debug, Clone, PartialEq)]
pub enum HullScale {
    /// Sellers et al. (2012) whole-body factor 1.206.
    Sellers2012,
    /// Macaulay et al. (2023) per-segment factor for `segment` ("thigh", "shank", …).
    Macaulay2023 {
        /// The factor table.
        group: Macaulay2023Group,
        /// The segment name in that table.
        segment: String,
    },
    /// A stated factor (> 0).
    Factor(f64),
}

impl HullScale {
    /// Parses "sellers2012", "macaulay2023:bird" / "macaulay2023:sauropsid" (with `segment`) or a
    /// number.
    pub fn parse(text: &str, segment: Option<&str>) -> Result<HullScale, BuildError> {
        if text == "sellers2012" {
            return Ok(HullScale::Sellers2012);
        }
        if let Some(group) = text.strip_prefix("macaulay2023:") {
            let group = match group {
                "bird" => Macaulay2023Group::Bird,
                "sauropsid" | "non_avian_sauropsid" => Macaulay2023Group::NonAvianSauropsid,
                other => {
                    return Err(BuildError::Invalid(format!(
                        "scale \"macaulay2023:{other}\": the groups are bird and sauropsid"
                    )));
                }
            };
            let segment = segment.ok_or_else(|| {
                BuildError::Invalid(
                    "scale \"macaulay2023:…\" needs a 'segment' (thigh, shank, metatarsus, pes, \
                     torso, …)"
                        .to_string(),
                )
            })?;
            return Ok(HullScale::Macaulay2023 {
                group,
                segment: segment.to_string(),
            });
        }
        Err(BuildError::Invalid(format!(
            "scale \"{text}\" is unknown; use \"sellers2012\", \"macaulay2023:bird\", \"macaulay2023:sauropsid\" or a number"
        )))
    }

    fn describe(&self) -> String {
        match self {
            HullScale::Sellers2012 => "convex hull × 1.206 (Sellers et al. 2012)".into(),
            HullScale::Macaulay2023 { group, segment } => {
                format!("convex hull × Macaulay et al. (2023) {group:?} factor for {segment}")
            }
            HullScale::Factor(f) => format!("convex hull × {f} (stated factor)"),
        }
    }
}

/// A segment's mass properties and how they were made (for the build report).
#[derive(Debug, Clone, PartialEq)]
pub struct MassRecord {
    /// The body it is assigned to (set by the `body` verb).
    pub body: Option<String>,
    /// The method, in words, with its inputs.
    pub method: String,
    /// Mass (kg).
    pub mass: f64,
    /// Volume (m³).
    pub volume: f64,
    /// Centre of mass (m, in the meshes' frame).
    pub com: DVec3,
    /// Inertia about the COM (kg·m², matrix elements, in the meshes' frame).
    pub inertia: DMat3,
    /// Lower and upper mass (kg) for the density range, when one was given.
    pub range: Option<[f64; 2]>,
}

fn check_density(density: f64, range: Option<[f64; 2]>) -> Result<(), BuildError> {
    if !(density.is_finite() && density > 0.0) {
        return Err(BuildError::Invalid(format!(
            "density must be a positive number of kg/m³, got {density}"
        )));
    }
    if let Some([lo, hi]) = range
        && !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo <= density && density <= hi)
    {
        return Err(BuildError::Invalid(format!(
            "density_range [{lo}, {hi}] must be positive and bracket the density {density}"
        )));
    }
    Ok(())
}

fn record(p: MassProperties, method: String, density: f64, range: Option<[f64; 2]>) -> MassRecord {
    MassRecord {
        body: None,
        method,
        mass: p.mass,
        volume: p.volume,
        com: p.com,
        inertia: p.inertia_about_com,
        range: range.map(|[lo, hi]| [p.mass * lo / density, p.mass * hi / density]),
    }
}

/// The mass properties of the solid a closed mesh (metres) encloses at `density` (kg/m³), after
/// merging exactly coincident vertices (formats such as STL store every corner separately; no
/// vertex moves) and, with `repair_orientation`, making the winding consistent and outward.
/// Returns the properties and notes on what was done (merged vertices, dropped or flipped
/// triangles). `paleomech mass` and `mass_from_mesh` both use it.
///
/// Errors: the mesh is open, non-manifold or mis-oriented (the message says so and suggests the
/// hull), or the density is not positive.
pub fn closed_mesh_mass(
    mesh: &TriMesh,
    density: f64,
    repair_orientation: bool,
) -> Result<(MassProperties, Vec<String>), BuildError> {
    let (welded, weld) = mesh.weld(0.0)?;
    let mut notes = Vec::new();
    if weld.merged_vertices > 0 {
        notes.push(format!(
            "merged {} exactly coincident vertices",
            weld.merged_vertices
        ));
    }
    if weld.removed_triangles > 0 {
        notes.push(format!(
            "dropped {} triangles that collapsed when merging",
            weld.removed_triangles
        ));
    }
    let mut triangles = welded.triangles.clone();
    if repair_orientation {
        let r = orient_consistently(&welded.vertices, &triangles)?;
        if r.flipped > 0 {
            notes.push(format!("reversed the winding of {} triangles", r.flipped));
        }
        triangles = r.triangles;
    }
    let p = mass_properties(&welded.vertices, &triangles, density)?;
    Ok((p, notes))
}

/// The mass properties of the solid that `mesh` encloses, at uniform `density` (kg/m³), with an
/// optional density range for the bracket. Exactly coincident vertices are merged first.
///
/// Errors: the mesh is not closed and consistently oriented (the message lists its defects), or
/// the density is not positive.
pub fn mass_from_mesh(
    mesh: &BoneMesh,
    density: f64,
    range: Option<[f64; 2]>,
) -> Result<MassRecord, BuildError> {
    check_density(density, range)?;
    let (p, _) = closed_mesh_mass(&mesh.mesh, density, false).map_err(|e| {
        let defects = mesh.defects();
        BuildError::NotClosed {
            label: mesh.label.clone(),
            defects: if defects.is_empty() {
                String::new()
            } else {
                format!(": {}", defects.join("; "))
            },
            source: Box::new(e),
        }
    })?;
    Ok(record(
        p,
        format!("closed mesh {} at {density} kg/m³", mesh.label),
        density,
        range,
    ))
}

/// The scaled convex hull of every vertex of `meshes` (one frame) at `density` (kg/m³).
///
/// Errors: no meshes, a degenerate hull, a bad density or factor, an unknown Macaulay segment.
pub fn mass_from_hull(
    meshes: &[&BoneMesh],
    density: f64,
    scale: &HullScale,
    range: Option<[f64; 2]>,
) -> Result<MassRecord, BuildError> {
    check_density(density, range)?;
    if meshes.is_empty() {
        return Err(BuildError::Invalid(
            "mass_from_hull needs at least one mesh".into(),
        ));
    }
    let points: Vec<DVec3> = meshes
        .iter()
        .flat_map(|m| m.mesh.vertices.iter().copied())
        .collect();
    let e: Result<HullMassEstimate, _> = match scale {
        HullScale::Sellers2012 => sellers_2012_whole_body(&points, density),
        HullScale::Macaulay2023 { group, segment } => {
            macaulay_2023_segment(&points, density, *group, segment)
        }
        HullScale::Factor(f) => scaled_hull_estimate(&points, density, *f),
    };
    let e = e.map_err(|source| BuildError::Hull {
        meshes: labels(meshes),
        source,
    })?;
    Ok(record(
        e.estimate,
        format!(
            "{} of {} (hull volume {:.6e} m³, factor {}) at {density} kg/m³",
            scale.describe(),
            labels(meshes),
            e.hull.volume,
            e.factor
        ),
        density,
        range,
    ))
}

/// `solid` with zero-density cavities (closed meshes in the same frame: buccal cavity, trachea,
/// lungs; Bishop et al. 2021 Fig. 4D) cut out of tissue of `displaced_density` (kg/m³), by exact
/// subtraction of moments ([`crate::mass::cavity::subtract_cavities`]). The density bracket of
/// `solid`, if any, is dropped (the cavities' share does not scale with it).
///
/// Errors: a cavity mesh that is not closed, a cavity larger than what remains, or a result no
/// rigid body can have (the cavity is not inside the solid).
pub fn subtract_cavity_meshes(
    solid: &MassRecord,
    cavities: &[&BoneMesh],
    displaced_density: f64,
) -> Result<MassRecord, BuildError> {
    let cav: Vec<MassProperties> = cavities
        .iter()
        .map(|m| {
            closed_mesh_mass(&m.mesh, displaced_density, false)
                .map(|(p, _)| p)
                .map_err(|e| BuildError::Cavity {
                    label: m.label.clone(),
                    source: Box::new(e),
                })
        })
        .collect::<Result<_, _>>()?;
    let whole = MassProperties {
        mass: solid.mass,
        volume: solid.volume,
        com: solid.com,
        inertia_about_com: solid.inertia,
    };
    let p = crate::mass::cavity::subtract_cavities(&whole, &cav, displaced_density)?;
    Ok(MassRecord {
        body: None,
        method: format!(
            "{} minus zero-density cavities {} (displacing {displaced_density} kg/m³)",
            solid.method,
            labels(cavities)
        ),
        mass: p.mass,
        volume: p.volume,
        com: p.com,
        inertia: p.inertia_about_com,
        range: None,
    })
}

fn labels(meshes: &[&BoneMesh]) -> String {
    meshes
        .iter()
        .map(|m| m.label.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mass::trimesh::tests::box_mesh;
    use std::path::Path;

    /// A closed cube [0, side]³ (the mass tests' box).
    fn cube(side: f64) -> BoneMesh {
        let (v, t) = box_mesh(DVec3::ZERO, DVec3::splat(side));
        BoneMesh::from_mesh(
            "cube",
            Path::new("cube.stl"),
            None,
            TriMesh::new(v, t).unwrap(),
        )
    }

    #[test]
    fn a_cube_has_the_closed_form_mass_properties() {
        let c = cube(0.1);
        assert!(c.defects().is_empty(), "{:?}", c.defects());
        let m = mass_from_mesh(&c, 1000.0, Some([900.0, 1100.0])).unwrap();
        assert!((m.mass - 1.0).abs() < 1e-12);
        assert!((m.com - DVec3::splat(0.05)).length() < 1e-15);
        // I = m a² / 6 about each axis through the COM.
        assert!((m.inertia.x_axis.x - 0.01 / 6.0).abs() < 1e-15);
        let [lo, hi] = m.range.unwrap();
        assert!((lo - 0.9).abs() < 1e-12 && (hi - 1.1).abs() < 1e-12);
        // The hull of a cube is the cube.
        let h = mass_from_hull(&[&c], 1000.0, &HullScale::Factor(2.0), None).unwrap();
        assert!((h.mass - 2.0).abs() < 1e-9);
    }

    #[test]
    fn a_centred_cavity_removes_its_mass_and_keeps_the_com() {
        // A 0.1 m cube of 1000 kg/m³ with a 0.05 m cube cavity at its centre.
        let outer = mass_from_mesh(&cube(0.1), 1000.0, None).unwrap();
        let mut inner = cube(0.05);
        for v in &mut inner.mesh.vertices {
            *v += DVec3::splat(0.025);
        }
        let r = subtract_cavity_meshes(&outer, &[&inner], 1000.0).unwrap();
        assert!((r.mass - (1.0 - 0.125)).abs() < 1e-12);
        assert!((r.com - DVec3::splat(0.05)).length() < 1e-15);
        // I = m_o a²/6 − m_i b²/6 about the common centre.
        let want = 1.0 * 0.01 / 6.0 - 0.125 * 0.0025 / 6.0;
        assert!((r.inertia.x_axis.x - want).abs() < 1e-15);
        // A cavity bigger than the solid is refused.
        let big = cube(0.2);
        assert!(subtract_cavity_meshes(&outer, &[&big], 1000.0).is_err());
    }

    #[test]
    fn open_meshes_and_bad_densities_are_errors() {
        let mut c = cube(0.1);
        c.mesh.triangles.pop();
        let c = BoneMesh::from_mesh("open", Path::new("o.stl"), None, c.mesh);
        let e = mass_from_mesh(&c, 1000.0, None).unwrap_err();
        assert!(matches!(e, BuildError::NotClosed { .. }), "{e}");
        let m = e.to_string();
        assert!(m.contains("open") && m.contains("mass_from_hull"), "{m}");
        assert!(std::error::Error::source(&e).is_some());
        assert!(mass_from_mesh(&cube(0.1), -1.0, None).is_err());
        assert!(mass_from_mesh(&cube(0.1), 1000.0, Some([1100.0, 1200.0])).is_err());
        assert!(HullScale::parse("macaulay2023:bird", None).is_err());
        assert!(HullScale::parse("nonsense", None).is_err());
    }
}
