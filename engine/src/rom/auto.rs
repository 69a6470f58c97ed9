//! The default articulation of a ROM map for bone-only models (docs/algorithms.md §D, "Default
//! for touching bones").
//!
//! Bone models carry no cartilage, so the meshes of a joint often touch or cross in the model's
//! neutral pose (the Rankin et al. 2016 ostrich hip: the femoral head cuts up to 4.7 mm into the
//! acetabular rim and the trochanteric crest meets the antitrochanter and ilium up to 64 mm from
//! the hip centre). Tested with every triangle kept, no pose of such a joint is viable. When the
//! caller sets none of `ignore_within`, `articular` and `translations` and the neutral pose
//! interpenetrates, `paleomech rom` and the scene verb `rom` apply this default:
//!
//! 1. **Measure the neutral contact**: the distal triangles that touch the proximal bone at the
//!    neutral pose, and the smallest and largest distance r_n, r_f from the joint centre of their
//!    vertices.
//! 2. **The contact zone is articular surface.** Where bones without cartilage touch at neutral
//!    is where the cartilage (and, in birds, the antitrochanter's articulation) would be, so the
//!    triangles of both bones lying entirely within r_i = `ignore_factor`·r_f (rounded up to
//!    1e-3 mesh unit, i.e. to the millimetre) of the joint centre are left out of the collision
//!    test, as `ignore_within` r_i would: the neutral pose is then free, and the rest of the bones
//!    must not interpenetrate.
//! 3. **Demuth et al.'s articulation rule keeps the joint together** (the collision test no
//!    longer does it near the centre): the articular vertices are the distal vertices within
//!    `articular_within` of the whole proximal bone at neutral and within `radius_factor`·r_n of
//!    the joint centre (the start of the contact zone: the femoral head, not the trochanteric
//!    crest 40–80 mm out); distances are measured to the whole proximal bone, the target spacing
//!    d_t is the neutral spacing d₀, and a pose is viable when d̄ ≤ 1.07·d_t.
//!
//! No per-pose translation is searched: with the contact zone left out, Demuth et al.'s search
//! lets the ostrich femur swing through the full flexion circle, and it costs ~35× the time (add
//! `translations` explicitly to use it). The default is refused ([`RomError::NoDefault`]) when
//! the contact zone reaches beyond `max_zone_fraction` of the distal bone's extent from the joint
//! centre (then the bones overlap as wholes, a misplaced joint rather than missing cartilage).
//!
//! **Assumptions** (stated defaults; lengths in metres as in OpenSim models): `ignore_factor`
//! 1.05, `articular_within` 0.01 m (the README's examples), `radius_factor` 1.5,
//! `max_zone_fraction` 0.5. Explicit options replace the whole default.

use glam::{DMat3, DVec3};

use crate::geometry::acs::AnatomicalFrame;
use crate::geometry::mesh::TriMesh;

use super::RomError;
use super::collide::{MeshBvh, RigidMap, Tri, intersecting_triangles};
use super::joint_setup::drop_within;
use super::viability::{ArticularSelection, ArticularSpec, JointBones, RomJoint};

/// Settings of the default articulation (lengths in the mesh unit: metres for OpenSim models).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutoOptions {
    /// The collision test leaves out triangles within this multiple of the farthest neutral
    /// contact's distance from the joint centre (≥ 1).
    pub ignore_factor: f64,
    /// Distal vertices within this distance of the proximal bone at neutral are articular
    /// (mesh unit, > 0).
    pub articular_within: f64,
    /// Articular vertices lie within this multiple of the nearest neutral contact's distance
    /// from the joint centre (> 0).
    pub radius_factor: f64,
    /// Largest admissible left-out radius as a fraction of the distal bone's extent (its
    /// farthest vertex from the joint centre), in (0, 1].
    pub max_zone_fraction: f64,
}

impl Default for AutoOptions {
    /// The stated defaults of the module docs.
    fn default() -> AutoOptions {
        AutoOptions {
            ignore_factor: 1.05,
            articular_within: 0.01,
            radius_factor: 1.5,
            max_zone_fraction: 0.5,
        }
    }
}

impl AutoOptions {
    /// Checks the settings (see the field docs).
    pub fn validate(&self) -> Result<(), RomError> {
        let ok = self.ignore_factor.is_finite()
            && self.ignore_factor >= 1.0
            && self.articular_within.is_finite()
            && self.articular_within > 0.0
            && self.radius_factor.is_finite()
            && self.radius_factor > 0.0
            && self.max_zone_fraction > 0.0
            && self.max_zone_fraction <= 1.0;
        if ok {
            Ok(())
        } else {
            Err(RomError::BadArticular {
                reason: format!(
                    "default articulation settings {self:?}: ignore_factor must be >= 1, articular_within and radius_factor > 0, max_zone_fraction in (0, 1]"
                ),
            })
        }
    }
}

/// Where the bones touch at the neutral pose (mesh unit, distances from the joint centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeutralContact {
    /// Triangle pairs touching or crossing at the neutral pose.
    pub contact_pairs: usize,
    /// Smallest distance from the joint centre of a vertex of a distal triangle that touches the
    /// proximal bone: where the articular contact zone starts.
    pub nearest: f64,
    /// Largest such distance: where it ends.
    pub farthest: f64,
}

fn in_frame(mesh: &TriMesh, f: &AnatomicalFrame) -> Vec<Tri> {
    let v: Vec<DVec3> = mesh.vertices.iter().map(|p| f.to_local(*p)).collect();
    mesh.triangles
        .iter()
        .map(|t| [v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]])
        .collect()
}

/// Measures where `bones` touch at the neutral pose, every triangle kept (module docs, step 1).
/// Returns `Ok(None)` when they do not touch. Errors: an empty mesh.
pub fn neutral_contact(bones: &JointBones) -> Result<Option<NeutralContact>, RomError> {
    let empty = |which| RomError::BadMesh {
        which,
        reason: "mesh has no triangles".into(),
    };
    let p = MeshBvh::new(in_frame(bones.proximal_mesh, &bones.proximal_frame))
        .ok_or_else(|| empty("proximal"))?;
    let d = MeshBvh::new(in_frame(bones.distal_mesh, &bones.distal_frame))
        .ok_or_else(|| empty("distal"))?;
    let identity = RigidMap {
        rotation: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    };
    let contacts = intersecting_triangles(&p, &d, &identity);
    if contacts.is_empty() {
        return Ok(None);
    }
    let (mut nearest, mut farthest) = (f64::INFINITY, 0.0f64);
    for (_, t) in &contacts {
        for v in t {
            nearest = nearest.min(v.length());
            farthest = farthest.max(v.length());
        }
    }
    Ok(Some(NeutralContact {
        contact_pairs: contacts.len(),
        nearest,
        farthest,
    }))
}

/// The default applied to a joint whose bones touch at neutral: the measured contact and the
/// derived settings (mesh unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutoArticulation {
    /// The settings used.
    pub options: AutoOptions,
    /// The neutral contact.
    pub contact: NeutralContact,
    /// Triangles of both bones within this distance of the joint centre are left out of the
    /// collision test: `ignore_factor` × the farthest contact, rounded up to 1e-3.
    pub ignore_within: f64,
    /// Radius about the joint centre that limits the articular vertices:
    /// `radius_factor` × the nearest contact's distance.
    pub articular_radius: f64,
    /// Triangles left out: [proximal, distal].
    pub ignored_triangles: [usize; 2],
}

impl AutoArticulation {
    /// The default in words, with its numbers in millimetres (for a mesh unit of metres).
    pub fn describe(&self) -> String {
        let c = &self.contact;
        format!(
            "default for bones touching at neutral ({} triangle pairs, {:.1}-{:.1} mm from the joint centre): \
             the contact zone is taken as articular surface and left out of the collision test \
             (triangles within {:.0} mm of the joint centre, as ignore_within {}), and Demuth et al.'s \
             rule keeps the joint articulated (child vertices within {:.1} mm of the parent bone and \
             {:.1} mm of the joint centre; viable when their mean distance to the parent bone \
             <= 1.07 x its neutral value); no translation search",
            c.contact_pairs,
            c.nearest * 1e3,
            c.farthest * 1e3,
            self.ignore_within * 1e3,
            self.ignore_within,
            self.options.articular_within * 1e3,
            self.articular_radius * 1e3,
        )
    }
}

/// Prepares `bones` for a map without explicit options (module docs): when they do not touch at
/// neutral, the plain interpenetration test ([`RomJoint::new`] without a criterion); when they
/// touch, the contact zone left out of the collision test and Demuth et al.'s articulation rule
/// on the vertices of its start. Returns the joint and which default was applied. Errors: bad
/// settings or meshes, and [`RomError::NoDefault`] when the contact zone is not local.
pub fn prepare_default(
    bones: &JointBones,
    auto: AutoOptions,
) -> Result<(RomJoint, DefaultApplied), RomError> {
    auto.validate()?;
    let Some(contact) = neutral_contact(bones)? else {
        return Ok((RomJoint::new(bones, None)?, DefaultApplied::FreeAtNeutral));
    };
    let ignore_within = (auto.ignore_factor * contact.farthest * 1000.0).ceil() / 1000.0;
    let extent = bones
        .distal_mesh
        .vertices
        .iter()
        .map(|v| (*v - bones.distal_frame.origin).length())
        .fold(0.0, f64::max);
    if ignore_within > auto.max_zone_fraction * extent {
        return Err(RomError::NoDefault {
            contact_pairs: contact.contact_pairs,
            nearest: contact.nearest,
            farthest: contact.farthest,
            extent,
        });
    }
    let (mut proximal, mut distal) = (bones.proximal_mesh.clone(), bones.distal_mesh.clone());
    let ignored_triangles = [
        drop_within(&mut proximal, &bones.proximal_frame, ignore_within),
        drop_within(&mut distal, &bones.distal_frame, ignore_within),
    ];
    let applied = AutoArticulation {
        options: auto,
        contact,
        ignore_within,
        articular_radius: auto.radius_factor * contact.nearest,
        ignored_triangles,
    };
    let mut spec = ArticularSpec::demuth(ArticularSelection::NeutralProximity {
        max_distance: auto.articular_within,
    });
    spec.max_radius = Some(applied.articular_radius);
    spec.proximal_surface = Some(bones.proximal_mesh.clone());
    let kept = JointBones {
        proximal_mesh: &proximal,
        distal_mesh: &distal,
        ..*bones
    };
    let joint = RomJoint::new(&kept, Some(&spec))?;
    Ok((joint, DefaultApplied::Articulated(applied)))
}

/// Which default a map made without explicit options used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultApplied {
    /// The bones do not touch at neutral: interpenetration of the whole meshes only, no
    /// articulation criterion (the behaviour before the default existed).
    FreeAtNeutral,
    /// The bones touch at neutral: the contact zone left out of the collision test and the
    /// derived articulation rule of the module docs.
    Articulated(AutoArticulation),
}

impl DefaultApplied {
    /// The default in words (for summaries and build reports).
    pub fn describe(&self) -> String {
        match self {
            DefaultApplied::FreeAtNeutral => "default for bones free at neutral: interpenetration of the whole meshes only (no articulation criterion, no translation)".into(),
            DefaultApplied::Articulated(a) => a.describe(),
        }
    }

    /// A short name: "free_at_neutral" or "contact_zone_articular".
    pub fn name(&self) -> &'static str {
        match self {
            DefaultApplied::FreeAtNeutral => "free_at_neutral",
            DefaultApplied::Articulated(_) => "contact_zone_articular",
        }
    }
}
