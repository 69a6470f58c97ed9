//! The mass-properties stage (`MechanicsSystems::MassProperties`): segment mass properties from
//! their soft-tissue volumes and cavities, recomputed only when the geometry or a density
//! changed, and the whole-body mass, centre of mass and inertia in the current pose.
//!
//! The numerics live in [`crate::mass`] (closed-mesh integrals, hoop lofts, cavity subtraction,
//! the parallel-axis theorem); the systems here only gather components and write results.
//!
//! Units: SI (kg, m, kg/m³, kg·m²). Inertia tensors are matrix elements (`Ixy = −∫xy dm`).

use bevy_ecs::prelude::*;
use glam::{DMat3, DVec3};

use crate::mass::cavity::{combine, subtract_cavities};
use crate::mass::hoops::HoopStack;
use crate::mass::trimesh::{MassProperties, mass_properties, parallel_axis};

use super::components::{Body, GlobalPose, Ground, Kinematics, ModelResource, Tick};

/// The closed solid of one tissue volume or cavity, in the body frame (m).
#[derive(Debug, Clone, PartialEq)]
pub enum TissueShape {
    /// Soft-tissue outline as hoops along the segment axis (Allen et al. 2009), lofted into a
    /// closed mesh.
    Hoops(HoopStack),
    /// A closed, outward-oriented triangle mesh: `vertices` (m, body frame) and `triangles`
    /// (counter-clockwise seen from outside).
    Mesh {
        /// Vertices (m, body frame).
        vertices: Vec<DVec3>,
        /// Triangles as indices into `vertices`.
        triangles: Vec<[u32; 3]>,
    },
}

/// A tissue volume of a segment (muscle and skin, bone, ...) with its density.
#[derive(Debug, Clone, PartialEq)]
pub struct Tissue {
    /// Name used in messages and by cavities (`Cavity::within`).
    pub name: String,
    /// Its closed solid (m, body frame).
    pub shape: TissueShape,
    /// Density (kg/m³), finite and > 0.
    pub density: f64,
}

/// A zero-density air space (lung, air sac, trachea, buccal cavity) cut out of one tissue of the
/// same segment: it removes that tissue's density times its volume.
#[derive(Debug, Clone, PartialEq)]
pub struct Cavity {
    /// Name used in messages.
    pub name: String,
    /// Its closed solid (m, body frame); it must lie inside the tissue it is cut from.
    pub shape: TissueShape,
    /// Name of the tissue (in the same [`SegmentTissues`]) it is cut from.
    pub within: String,
}

/// Model component of a body entity: the soft-tissue volumes and cavities whose mass properties
/// replace the body's declared mass, COM and inertia. Editing it (geometry or a density) makes
/// the mass stage recompute that body's [`SegmentMass`] on the next tick; nothing else does.
#[derive(Component, Debug, Clone, PartialEq, Default)]
#[require(SegmentMass)]
pub struct SegmentTissues {
    /// Tissue volumes (at least one).
    pub tissues: Vec<Tissue>,
    /// Cavities, each cut from one of `tissues`.
    pub cavities: Vec<Cavity>,
}

/// Why a segment's mass properties could not be computed; the message names the tissue or
/// cavity and says what to do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SegmentMassError {
    /// The mass stage has not run since the tissues were added.
    #[error("not computed yet: run a tick")]
    NotComputed,
    /// No tissue is declared.
    #[error("the segment declares no tissue; give at least one tissue volume with a density")]
    NoTissue,
    /// A tissue's solid could not be integrated.
    #[error("tissue '{tissue}': {message}")]
    Tissue {
        /// Tissue name.
        tissue: String,
        /// What went wrong.
        message: String,
    },
    /// A cavity could not be integrated or subtracted.
    #[error("cavity '{cavity}': {message}")]
    Cavity {
        /// Cavity name.
        cavity: String,
        /// What went wrong.
        message: String,
    },
}

/// Derived component: a body's mass properties in its own frame from its [`SegmentTissues`]
/// (kg, m³, m, kg·m²), or why they could not be computed, and the tick at which they were.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct SegmentMass {
    /// The mass properties (body frame), or the error.
    pub properties: Result<MassProperties, SegmentMassError>,
    /// Value of [`Tick`] when this was computed (tests use it to see that unchanged segments
    /// are not recomputed).
    pub computed_at_tick: u64,
}

impl Default for SegmentMass {
    fn default() -> Self {
        SegmentMass {
            properties: Err(SegmentMassError::NotComputed),
            computed_at_tick: 0,
        }
    }
}

/// Derived resource: whole-body mass (kg), centre of mass in ground in the current pose (m) and
/// inertia tensor about that COM in ground axes (kg·m², matrix elements), summed over every body
/// by the parallel-axis theorem. Absent when no body has mass or a segment failed (see
/// [`MassIssues`]).
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct WholeBody {
    /// Total mass (kg).
    pub mass: f64,
    /// Centre of mass in ground (m).
    pub com: DVec3,
    /// Inertia about `com`, ground axes (kg·m²).
    pub inertia_about_com: DMat3,
}

/// Derived resource: problems the mass stage found this tick, one message per body ("body
/// 'femur_r': tissue 'thigh': ..."). Empty when all is well.
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct MassIssues(pub Vec<String>);

/// One body's contribution to the whole body, already in ground: mass (kg), COM (m) and
/// inertia about its own COM in ground axes (kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedMass {
    /// Mass (kg), ≥ 0.
    pub mass: f64,
    /// COM in ground (m).
    pub com: DVec3,
    /// Inertia about `com`, ground axes (kg·m²).
    pub inertia_about_com: DMat3,
}

/// Mass properties of one segment in its own frame: each tissue integrated at its density, each
/// cavity subtracted from the tissue it lies in (at that tissue's density), then the tissues
/// combined by the parallel-axis theorem.
///
/// Input: the tissues and cavities (m, kg/m³). Output: mass (kg), tissue volume (m³), COM (m)
/// and inertia about the COM (kg·m²) in the body frame, or an error naming the tissue/cavity.
pub fn segment_mass_properties(
    segment: &SegmentTissues,
) -> Result<MassProperties, SegmentMassError> {
    if segment.tissues.is_empty() {
        return Err(SegmentMassError::NoTissue);
    }
    let mut parts = Vec::with_capacity(segment.tissues.len());
    for t in &segment.tissues {
        let p = shape_mass_properties(&t.shape, t.density).map_err(|message| {
            SegmentMassError::Tissue {
                tissue: t.name.clone(),
                message,
            }
        })?;
        parts.push(p);
    }
    for c in &segment.cavities {
        let Some(k) = segment.tissues.iter().position(|t| t.name == c.within) else {
            return Err(SegmentMassError::Cavity {
                cavity: c.name.clone(),
                message: format!(
                    "it is cut from tissue '{}', which the segment does not declare; known: {}",
                    c.within,
                    segment
                        .tissues
                        .iter()
                        .map(|t| t.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        };
        let cavity_error = |message: String| SegmentMassError::Cavity {
            cavity: c.name.clone(),
            message,
        };
        // Only the cavity's geometry matters; integrate it at unit density.
        let geometry = shape_mass_properties(&c.shape, 1.0).map_err(cavity_error)?;
        parts[k] = subtract_cavities(&parts[k], &[geometry], segment.tissues[k].density)
            .map_err(|e| cavity_error(e.to_string()))?;
    }
    combine(&parts).map_err(|e| SegmentMassError::Tissue {
        tissue: "(all)".into(),
        message: e.to_string(),
    })
}

fn shape_mass_properties(shape: &TissueShape, density: f64) -> Result<MassProperties, String> {
    match shape {
        TissueShape::Hoops(stack) => stack.mass_properties(density).map_err(|e| e.to_string()),
        TissueShape::Mesh {
            vertices,
            triangles,
        } => mass_properties(vertices, triangles, density).map_err(|e| e.to_string()),
    }
}

/// Whole-body mass properties from bodies already placed in ground: total mass (kg), mass-
/// weighted COM (m) and `Σ [R I Rᵀ + m(|d|² E − d dᵀ)]` about it (kg·m²), with `d` each body's
/// COM minus the whole-body COM. Returns `None` when the total mass is zero (nothing to sum).
/// Bodies of zero mass contribute nothing; masses must be finite and ≥ 0 (checked by the caller).
pub fn whole_body_from_placed(parts: &[PlacedMass]) -> Option<WholeBody> {
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    if mass.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let com = parts.iter().map(|p| p.com * p.mass).sum::<DVec3>() / mass;
    let inertia = parts
        .iter()
        .map(|p| parallel_axis(p.inertia_about_com, p.mass, p.com - com))
        .fold(DMat3::ZERO, |a, b| a + b);
    Some(WholeBody {
        mass,
        com,
        inertia_about_com: (inertia + inertia.transpose()) * 0.5,
    })
}

/// Recomputes [`SegmentMass`] for every body whose [`SegmentTissues`] were added or changed
/// since this system last ran (change detection); unchanged segments are left alone.
///
/// The model keeps one source of body mass: a segment computed without error also replaces the
/// body's mass (kg), COM (m) and inertia (kg·m², body frame) in its [`Body`] component and in
/// the [`ModelResource`], which the loads, the balance and the study read. The change takes
/// effect from the next stage that reads the model (the loads of this tick, the posture of the
/// next). A failed segment leaves the declared values and is reported in [`MassIssues`].
pub fn segment_mass_system(
    tick: Option<Res<Tick>>,
    kinematics: Option<Res<Kinematics>>,
    mut model: Option<ResMut<ModelResource>>,
    mut segments: Query<
        (Entity, &SegmentTissues, &mut SegmentMass, Option<&mut Body>),
        Changed<SegmentTissues>,
    >,
) {
    let now = tick.map(|t| t.0).unwrap_or(0);
    for (entity, tissues, mut out, body) in &mut segments {
        let properties = segment_mass_properties(tissues);
        if let Ok(p) = &properties {
            if let Some(mut body) = body {
                body.0.mass = p.mass;
                body.0.com = p.com;
                body.0.inertia = p.inertia_about_com;
            }
            // Tree index 0 is ground; model body i is tree index i + 1.
            let index = kinematics
                .as_ref()
                .and_then(|k| k.bodies.iter().position(|e| *e == entity))
                .and_then(|tree| tree.checked_sub(1));
            if let (Some(i), Some(model)) = (index, model.as_mut())
                && let Some(b) = model.0.bodies.get_mut(i)
            {
                b.mass = p.mass;
                b.com = p.com;
                b.inertia = p.inertia_about_com;
            }
        }
        *out = SegmentMass {
            properties,
            computed_at_tick: now,
        };
    }
}

/// What the whole-body sum reads of each body.
type BodyMassQuery = (
    Option<&'static Name>,
    Option<&'static Body>,
    Option<&'static SegmentMass>,
    &'static GlobalPose,
);

/// Sums every body into [`WholeBody`] in the current pose: a body with [`SegmentMass`] uses it,
/// any other uses its declared mass, COM and inertia. Each is moved into ground by its
/// [`GlobalPose`] (COM → R c + t, inertia → R I Rᵀ). Problems (a failed segment, a non-finite
/// or negative mass, a non-finite pose) go to [`MassIssues`] with the body's name, and
/// [`WholeBody`] is removed rather than computed from a partial sum.
pub fn whole_body_system(mut commands: Commands, bodies: Query<BodyMassQuery, Without<Ground>>) {
    let mut issues = Vec::new();
    let mut parts = Vec::new();
    for (name, body, segment, pose) in &bodies {
        let label = name
            .map(|n| n.as_str().to_string())
            .or_else(|| body.map(|b| b.0.name.clone()))
            .unwrap_or_else(|| "(unnamed)".into());
        let (mass, com, inertia) = match (segment, body) {
            (Some(s), _) => match &s.properties {
                Ok(p) => (p.mass, p.com, p.inertia_about_com),
                Err(e) => {
                    issues.push(format!("body '{label}': {e}"));
                    continue;
                }
            },
            (None, Some(b)) => (b.0.mass, b.0.com, b.0.inertia),
            (None, None) => continue,
        };
        if !(mass.is_finite() && mass >= 0.0 && com.is_finite() && inertia.is_finite()) {
            issues.push(format!(
                "body '{label}': mass {mass} kg, COM {com} m or its inertia is not finite and \
                 non-negative; fix the body's inertial properties"
            ));
            continue;
        }
        let p = pose.0;
        if !(p.matrix3.is_finite() && p.translation.is_finite()) {
            issues.push(format!(
                "body '{label}': its pose is not finite; check the coordinates of the joints above it"
            ));
            continue;
        }
        let r = p.matrix3;
        parts.push(PlacedMass {
            mass,
            com: p.transform_point3(com),
            inertia_about_com: r * inertia * r.transpose(),
        });
    }
    match (issues.is_empty(), whole_body_from_placed(&parts)) {
        (true, Some(w)) => commands.insert_resource(w),
        _ => commands.remove_resource::<WholeBody>(),
    }
    commands.insert_resource(MassIssues(issues));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mass::hoops::SegmentAxis;
    use crate::model;
    use glam::{DAffine3, DQuat};
    use std::f64::consts::PI;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// A bare world and a schedule with just the two mass systems, chained.
    fn bare() -> (World, Schedule) {
        let mut world = World::new();
        world.init_resource::<Tick>();
        let mut schedule = Schedule::default();
        schedule.add_systems((segment_mass_system, whole_body_system).chain());
        (world, schedule)
    }

    fn point_body(name: &str, mass: f64) -> Body {
        Body(model::Body {
            name: name.into(),
            mass,
            com: DVec3::ZERO,
            inertia: DMat3::ZERO,
            meshes: vec![],
            declared_at: None,
        })
    }

    /// Box [0,a]×[0,b]×[0,c] as an outward mesh.
    fn box_mesh(lo: DVec3, hi: DVec3) -> TissueShape {
        let v = (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let t = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        TissueShape::Mesh {
            vertices: v,
            triangles: t,
        }
    }

    #[test]
    fn two_point_bodies_give_the_closed_form_com() {
        let (mut world, mut schedule) = bare();
        world.spawn((
            point_body("a", 2.0),
            GlobalPose(DAffine3::from_translation(DVec3::new(1.0, 0.0, 0.0))),
        ));
        world.spawn((
            point_body("b", 6.0),
            GlobalPose(DAffine3::from_translation(DVec3::new(0.0, 2.0, 0.0))),
        ));
        schedule.run(&mut world);
        let w = *world.resource::<WholeBody>();
        assert_eq!(w.mass, 8.0);
        // COM = (2·(1,0,0) + 6·(0,2,0)) / 8 = (0.25, 1.5, 0).
        assert!((w.com - DVec3::new(0.25, 1.5, 0.0)).length() < 1e-15);
        // Two point masses: I = Σ m (|d|²E − d dᵀ), d_a = (0.75, −1.5, 0), d_b = (−0.25, 0.5, 0).
        // Ixx = 2·2.25 + 6·0.25 = 6; Iyy = 2·0.5625 + 6·0.0625 = 1.5; Izz = 7.5;
        // Ixy = −Σ m dx dy = −(2·(−1.125) + 6·(−0.125)) = 3.
        let i = w.inertia_about_com;
        let expected = DMat3::from_cols(
            DVec3::new(6.0, 3.0, 0.0),
            DVec3::new(3.0, 1.5, 0.0),
            DVec3::new(0.0, 0.0, 7.5),
        );
        assert!(
            (i - expected)
                .to_cols_array()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                < 1e-14,
            "{i}"
        );
        assert!(world.resource::<MassIssues>().0.is_empty());
    }

    #[test]
    fn whole_body_follows_the_pose_and_rotates_inertia() {
        let (mut world, mut schedule) = bare();
        let inertia = DMat3::from_diagonal(DVec3::new(1.0, 2.0, 3.0));
        let body = Body(model::Body {
            inertia,
            com: DVec3::new(0.0, -0.5, 0.0),
            ..point_body("rod", 3.0).0
        });
        let e = world.spawn((body, GlobalPose(DAffine3::IDENTITY))).id();
        schedule.run(&mut world);
        assert!((world.resource::<WholeBody>().com - DVec3::new(0.0, -0.5, 0.0)).length() < 1e-15);
        // Rotate 90° about z and move by (1, 0, 0): COM (0,−0.5,0) → (0.5, 0, 0) + (1, 0, 0).
        let q = DQuat::from_rotation_z(PI / 2.0);
        world.get_mut::<GlobalPose>(e).unwrap().0 =
            DAffine3::from_rotation_translation(q, DVec3::X);
        schedule.run(&mut world);
        let w = *world.resource::<WholeBody>();
        assert!(
            (w.com - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-15,
            "{}",
            w.com
        );
        // One body: inertia about its COM is R I Rᵀ = diag(2, 1, 3).
        let expected = DMat3::from_diagonal(DVec3::new(2.0, 1.0, 3.0));
        assert!(
            (w.inertia_about_com - expected)
                .to_cols_array()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                < 1e-14
        );
    }

    #[test]
    fn density_change_recomputes_and_an_unchanged_tick_does_not() {
        let (mut world, mut schedule) = bare();
        let tissues = SegmentTissues {
            tissues: vec![Tissue {
                name: "flesh".into(),
                shape: box_mesh(DVec3::ZERO, DVec3::new(0.1, 0.2, 0.3)),
                density: 1000.0,
            }],
            cavities: vec![],
        };
        let e = world
            .spawn((
                point_body("trunk", 99.0),
                tissues,
                GlobalPose(DAffine3::IDENTITY),
            ))
            .id();
        schedule.run(&mut world);
        world.resource_mut::<Tick>().0 += 1;
        let m = world.get::<SegmentMass>(e).unwrap().clone();
        let p = m.properties.clone().unwrap();
        assert_eq!(m.computed_at_tick, 0);
        // Box 0.1 × 0.2 × 0.3 m at 1000 kg/m³: 6 kg, COM at the centre; the tissues replace the
        // declared 99 kg.
        assert!(rel(p.mass, 6.0) < 1e-12);
        assert!((p.com - DVec3::new(0.05, 0.1, 0.15)).length() < 1e-14);
        assert!(rel(world.resource::<WholeBody>().mass, 6.0) < 1e-12);
        // Ixx = m (b² + c²)/12.
        assert!(rel(p.inertia_about_com.x_axis.x, 6.0 * (0.04 + 0.09) / 12.0) < 1e-12);

        // An unchanged tick does not recompute.
        schedule.run(&mut world);
        world.resource_mut::<Tick>().0 += 1;
        assert_eq!(world.get::<SegmentMass>(e).unwrap().computed_at_tick, 0);

        // A density change does.
        world.get_mut::<SegmentTissues>(e).unwrap().tissues[0].density = 1100.0;
        schedule.run(&mut world);
        let m = world.get::<SegmentMass>(e).unwrap();
        assert_eq!(m.computed_at_tick, 2);
        assert!(rel(m.properties.as_ref().unwrap().mass, 6.6) < 1e-12);
        assert!(rel(world.resource::<WholeBody>().mass, 6.6) < 1e-12);
    }

    #[test]
    fn a_cavity_subtracts_exactly_and_hoops_give_a_cylinder() {
        // Trunk: a circular hoop stack (radius 0.1 m, length 0.5 m, 256-gons) at 1000 kg/m³,
        // with a box cavity 0.05 × 0.05 × 0.2 m centred on the axis at z = 0.15..0.35 (mid-length).
        let axis = SegmentAxis::new(DVec3::ZERO, DVec3::Z, DVec3::X).unwrap();
        let n = 256;
        let hoops = (0..3)
            .map(|k| axis.ellipse_hoop(0.25 * k as f64, 0.1, 0.1, n).unwrap())
            .collect();
        let stack = HoopStack::new(axis, hoops).unwrap();
        let solid = stack.mass_properties(1000.0).unwrap();
        // A regular n-gon prism: area n/2 r² sin(2π/n), so the volume is exact for the polygon.
        let polygon_volume = 0.5 * n as f64 * 0.01 * (2.0 * PI / n as f64).sin() * 0.5;
        assert!(rel(solid.volume, polygon_volume) < 1e-12);
        let cavity_lo = DVec3::new(-0.025, -0.025, 0.15);
        let cavity_hi = DVec3::new(0.025, 0.025, 0.35);
        let segment = SegmentTissues {
            tissues: vec![Tissue {
                name: "trunk".into(),
                shape: TissueShape::Hoops(stack),
                density: 1000.0,
            }],
            cavities: vec![Cavity {
                name: "lung".into(),
                shape: box_mesh(cavity_lo, cavity_hi),
                within: "trunk".into(),
            }],
        };
        let p = segment_mass_properties(&segment).unwrap();
        let cavity_volume = 0.05 * 0.05 * 0.2;
        assert!(rel(p.volume, polygon_volume - cavity_volume) < 1e-12);
        assert!(rel(p.mass, 1000.0 * (polygon_volume - cavity_volume)) < 1e-12);
        // The cavity is centred on the axis at mid-length, like the solid: COM unchanged.
        assert!((p.com - solid.com).length() < 1e-12);
        // Izz = Izz(solid) − m_c (a² + b²)/12.
        let mc = 1000.0 * cavity_volume;
        let izz = solid.inertia_about_com.z_axis.z - mc * (0.0025 + 0.0025) / 12.0;
        assert!(rel(p.inertia_about_com.z_axis.z, izz) < 1e-12);
    }

    #[test]
    fn a_failed_segment_is_reported_and_no_partial_sum_is_made() {
        let (mut world, mut schedule) = bare();
        world.spawn((point_body("a", 2.0), GlobalPose(DAffine3::IDENTITY)));
        world.spawn((
            Name::new("tail"),
            point_body("tail", 1.0),
            SegmentTissues {
                tissues: vec![Tissue {
                    name: "flesh".into(),
                    shape: box_mesh(DVec3::ZERO, DVec3::ONE),
                    density: -5.0,
                }],
                cavities: vec![Cavity {
                    name: "sac".into(),
                    shape: box_mesh(DVec3::ZERO, DVec3::ONE),
                    within: "bone".into(),
                }],
            },
            GlobalPose(DAffine3::IDENTITY),
        ));
        schedule.run(&mut world);
        assert!(world.get_resource::<WholeBody>().is_none());
        let issues = &world.resource::<MassIssues>().0;
        assert_eq!(issues.len(), 1);
        assert!(
            issues[0].contains("body 'tail': tissue 'flesh'") && issues[0].contains("density"),
            "{issues:?}"
        );
        // Unknown tissue of a cavity is named.
        let bad = SegmentTissues {
            tissues: vec![Tissue {
                name: "flesh".into(),
                shape: box_mesh(DVec3::ZERO, DVec3::ONE),
                density: 1000.0,
            }],
            cavities: vec![Cavity {
                name: "sac".into(),
                shape: box_mesh(DVec3::ZERO, DVec3::ONE),
                within: "bone".into(),
            }],
        };
        let err = segment_mass_properties(&bad).unwrap_err().to_string();
        assert!(
            err.contains("cavity 'sac'") && err.contains("'bone'"),
            "{err}"
        );
        // A cavity as large as the tissue is refused.
        let bad = SegmentTissues {
            cavities: vec![Cavity {
                within: "flesh".into(),
                ..bad.cavities[0].clone()
            }],
            ..bad
        };
        let err = segment_mass_properties(&bad).unwrap_err().to_string();
        assert!(err.contains("not smaller"), "{err}");
    }

    /// Through `Sim`: the mass stage is in the schedule after kinematics, so the whole-body COM
    /// follows the coordinates.
    /// A one-link pendulum (1 kg at 0.2 m below a pin on ground, q = 0.5 rad).
    fn pendulum() -> crate::model::Model {
        use crate::kinematics::joint::JointType;
        use crate::model::{Coordinate, CoordinateKind, Joint, Model, Offset};
        let link = |name: &str| model::Body {
            name: name.into(),
            mass: 1.0,
            com: DVec3::new(0.0, -0.2, 0.0),
            inertia: DMat3::IDENTITY * 0.01,
            meshes: vec![],
            declared_at: None,
        };
        Model {
            name: "pendulum".into(),
            bodies: vec![link("upper")],
            joints: vec![Joint {
                name: "shoulder".into(),
                joint_type: JointType::Pin,
                parent: "ground".into(),
                child: "upper".into(),
                parent_offset: Offset::default(),
                child_offset: Offset::default(),
                coordinates: vec!["q".into()],
                transform: JointType::Pin.transform(&[0]).unwrap(),
                declared_at: None,
            }],
            coordinates: vec![Coordinate {
                name: "q".into(),
                kind: CoordinateKind::Rotational,
                default: 0.5,
                range: [-3.0, 3.0],
                locked: false,
                clamped: true,
                declared_at: None,
            }],
            ..Default::default()
        }
    }

    /// In the full schedule the whole-body COM is computed after forward kinematics, so it
    /// follows the coordinates.
    #[test]
    fn sim_schedule_runs_the_mass_stage_after_kinematics() {
        let mut sim = crate::ecs::Sim::from_model(pendulum()).unwrap();
        sim.tick();
        let w = *sim.world.resource::<WholeBody>();
        let expected = DVec3::new(0.2 * 0.5f64.sin(), -0.2 * 0.5f64.cos(), 0.0);
        assert!((w.com - expected).length() < 1e-14, "{}", w.com);
        assert_eq!(w.mass, 1.0);
    }

    /// One source of body mass: tissues on a body replace its declared mass in the model the
    /// loads read, so the body weight of the loads and the gravity moment follow the tissues
    /// (closed form: a 0.1 × 0.4 × 0.1 m box of 1000 kg/m³ hanging from the pin, 4 kg at 0.2 m).
    #[test]
    fn tissues_replace_the_declared_mass_in_the_loads() {
        use crate::ecs::{GeneralisedLoads, LoadCase, Sim};
        let mut sim = Sim::from_model(pendulum()).unwrap();
        let upper = sim.world.resource::<Kinematics>().bodies[1];
        let shape = box_mesh(DVec3::new(-0.05, -0.4, -0.05), DVec3::new(0.05, 0.0, 0.05));
        sim.world.entity_mut(upper).insert(SegmentTissues {
            tissues: vec![Tissue {
                name: "block".into(),
                shape,
                density: 1000.0,
            }],
            cavities: vec![],
        });
        let g = 9.81;
        sim.world.insert_resource(LoadCase {
            contact_body: 1,
            contact_point: DVec3::ZERO,
            load_factor: 0.0,
            gravity: g,
            reserves: vec![],
            fmax: None,
        });
        sim.tick();
        let mass = 0.1 * 0.4 * 0.1 * 1000.0;
        let declared = &sim.world.resource::<ModelResource>().0.bodies[0];
        assert!(rel(declared.mass, mass) < 1e-12, "{}", declared.mass);
        assert!((declared.com - DVec3::new(0.0, -0.2, 0.0)).length() < 1e-14);
        let loads = sim.world.resource::<GeneralisedLoads>();
        assert!(
            rel(loads.body_weight, mass * g) < 1e-12,
            "{}",
            loads.body_weight
        );
        // Gravity's generalised force about the pin: −m g · 0.2 · sin q.
        let expected = -mass * g * 0.2 * 0.5f64.sin();
        assert!(
            rel(loads.gravity[0], expected) < 1e-12,
            "{}",
            loads.gravity[0]
        );
        assert!(rel(sim.world.resource::<WholeBody>().mass, mass) < 1e-12);
    }
}
