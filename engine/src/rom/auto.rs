//! The default articulation of a ROM map for bone-only models (docs/algorithms.md §D, "Default
//! for touching bones").
//!
//! Bone models carry no cartilage, so the meshes of a joint often touch or cross in the model's
//! neutral pose (the Rankin et al. 2016 ostrich hip: the femoral head cuts up to 4.7 mm into the
//! acetabular rim). Tested with every triangle kept, no pose of such a joint is viable. When the
//! caller sets none of `ignore_within`, `articular` and `translations` and the neutral pose
//! interpenetrates, `paleomech rom` and the scene verb `rom` apply this default:
//!
//! 1. **Neutral clearance.** The shortest translation t₀ of the distal bone (proximal joint frame)
//!    that frees the neutral pose, searched along the 26 directions of the 3 × 3 × 3 lattice
//!    (faces, edges, corners, normalised; in that order), each marched outward in steps of
//!    `max_clearance / 16` to the first free distance and refined by 12 bisections (free end
//!    kept); the shortest over the directions wins (ties: the earlier direction). The distal
//!    bone is moved by t₀ (its joint centre shifts with it): this stands in for the cartilage
//!    gap that the bone model lacks, the role of Bishop et al. (2021)'s joint spacing
//!    (`articulate`), taken as small as the bones allow.
//! 2. **Demuth et al. (2025)'s translation search** about the cleared joint centre: per pose the
//!    distal bone may move inside ±`box_half_width` (per axis) to minimise the proximity +
//!    congruency cost without interpenetration ([`super::translation`]).
//! 3. **Articulation criterion, from the neutral contact:** the articular vertices are the distal
//!    vertices within `articular_within` of the proximal bone at the cleared neutral pose and
//!    within `radius_factor` × r_c of the joint centre, r_c being the smallest distance from the
//!    centre of a vertex of a distal triangle touching the proximal bone at neutral (where the
//!    articular contact zone starts; farther contacts such as the ostrich trochanteric crest
//!    62 mm from the hip centre are not articular surfaces). The
//!    target spacing d_t is the neutral mean spacing d₀ after the clearance; a pose is viable
//!    when d̄ ≤ 1.07·d_t at its optimal translation (Demuth's rule).
//!
//! **Assumptions** (stated defaults, metres as in OpenSim models): `max_clearance` 0.02,
//! `box_half_width` 0.003 (the CLI's `--translation-box` default), `articular_within` 0.01 (the
//! README's examples), `radius_factor` 1.5. The explicit options override all of them.

use glam::{DMat3, DVec3};

use crate::geometry::acs::AnatomicalFrame;
use crate::geometry::mesh::TriMesh;

use super::RomError;
use super::collide::{MeshBvh, RigidMap, Tri, intersecting_triangles, meshes_intersect};
use super::translation::TranslationSearch;
use super::viability::{ArticularSelection, ArticularSpec, JointBones, RomJoint};

/// Settings of the default articulation (lengths in the mesh unit: metres for OpenSim models).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutoOptions {
    /// Largest neutral clearance searched (mesh unit, > 0).
    pub max_clearance: f64,
    /// Half-width of Demuth's translation box about the cleared centre (mesh unit, > 0).
    pub box_half_width: f64,
    /// Distal vertices within this distance of the proximal bone at the cleared neutral pose are
    /// articular (mesh unit, > 0).
    pub articular_within: f64,
    /// Articular vertices lie within this multiple of the nearest neutral contact's distance
    /// from the joint centre (> 0).
    pub radius_factor: f64,
}

impl Default for AutoOptions {
    /// The stated defaults of the module docs (metres).
    fn default() -> AutoOptions {
        AutoOptions {
            max_clearance: 0.02,
            box_half_width: 0.003,
            articular_within: 0.01,
            radius_factor: 1.5,
        }
    }
}

impl AutoOptions {
    /// Checks that every length and the factor are finite and > 0.
    pub fn validate(&self) -> Result<(), RomError> {
        for (name, v) in [
            ("max_clearance", self.max_clearance),
            ("box_half_width", self.box_half_width),
            ("articular_within", self.articular_within),
            ("radius_factor", self.radius_factor),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(RomError::BadArticular {
                    reason: format!("default articulation: {name} {v} must be finite and > 0"),
                });
            }
        }
        Ok(())
    }
}

/// Where the bones touch at the neutral pose and the shortest translation that frees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeutralClearance {
    /// Triangle pairs touching or crossing at the neutral pose.
    pub contact_pairs: usize,
    /// Smallest distance from the joint centre of a vertex of a distal triangle that touches the
    /// proximal bone at neutral (mesh unit): where the articular contact zone starts.
    pub nearest_contact: f64,
    /// Largest such distance (mesh unit): `ignore_within` beyond it would drop every touching
    /// distal triangle.
    pub farthest_contact: f64,
    /// The shortest freeing translation t₀ of the distal bone (mesh unit, proximal joint frame).
    pub translation: DVec3,
}

/// The 26 lattice directions (x slowest, z fastest; the zero vector skipped), normalised.
fn directions() -> Vec<DVec3> {
    let mut out = Vec::with_capacity(26);
    for i in -1..=1 {
        for j in -1..=1 {
            for k in -1..=1 {
                if (i, j, k) != (0, 0, 0) {
                    out.push(DVec3::new(i as f64, j as f64, k as f64).normalize());
                }
            }
        }
    }
    out
}

fn in_frame(mesh: &TriMesh, f: &AnatomicalFrame) -> Vec<Tri> {
    let v: Vec<DVec3> = mesh.vertices.iter().map(|p| f.to_local(*p)).collect();
    mesh.triangles
        .iter()
        .map(|t| [v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]])
        .collect()
}

/// Measures the neutral contact of `bones` (every triangle kept) and, when the bones touch,
/// the shortest translation (mesh unit, proximal joint frame, at most `max_clearance` long) that
/// frees the neutral pose (module docs, step 1).
///
/// Returns `Ok(None)` when the neutral pose is already free. Errors: an empty mesh, a bad
/// `max_clearance`, or no translation up to `max_clearance` frees the pose (the error says so
/// and what to set).
pub fn neutral_clearance(
    bones: &JointBones,
    max_clearance: f64,
) -> Result<Option<NeutralClearance>, RomError> {
    if !(max_clearance.is_finite() && max_clearance > 0.0) {
        return Err(RomError::BadArticular {
            reason: format!("default articulation: max_clearance {max_clearance} must be > 0"),
        });
    }
    let empty = |which| RomError::BadMesh {
        which,
        reason: "mesh has no triangles".into(),
    };
    let p = MeshBvh::new(in_frame(bones.proximal_mesh, &bones.proximal_frame))
        .ok_or_else(|| empty("proximal"))?;
    let d = MeshBvh::new(in_frame(bones.distal_mesh, &bones.distal_frame))
        .ok_or_else(|| empty("distal"))?;
    let at = |t: DVec3| RigidMap {
        rotation: DMat3::IDENTITY,
        translation: t,
    };
    let contacts = intersecting_triangles(&p, &d, &at(DVec3::ZERO));
    if contacts.is_empty() {
        return Ok(None);
    }
    // Distances from the joint centre of the vertices of the touching distal triangles.
    let (mut nearest, mut farthest) = (f64::INFINITY, 0.0f64);
    for (_, t) in &contacts {
        for v in t {
            nearest = nearest.min(v.length());
            farthest = farthest.max(v.length());
        }
    }
    let free = |t: DVec3| !meshes_intersect(&p, &d, &at(t));
    const MARCH: usize = 16;
    const BISECT: usize = 12;
    let mut best: Option<(f64, DVec3)> = None;
    for dir in directions() {
        let mut lo = 0.0;
        let mut hi = None;
        for k in 1..=MARCH {
            let s = max_clearance * k as f64 / MARCH as f64;
            if free(dir * s) {
                hi = Some(s);
                break;
            }
            lo = s;
        }
        let Some(mut hi) = hi else { continue };
        for _ in 0..BISECT {
            let mid = 0.5 * (lo + hi);
            if free(dir * mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if best.is_none_or(|(s, _)| hi < s) {
            best = Some((hi, dir * hi));
        }
    }
    let Some((_, translation)) = best else {
        return Err(RomError::NoClearance {
            contact_pairs: contacts.len(),
            nearest,
            farthest,
            max_clearance,
            suggest: (farthest * 1.05 * 1000.0).ceil() / 1000.0,
        });
    };
    Ok(Some(NeutralClearance {
        contact_pairs: contacts.len(),
        nearest_contact: nearest,
        farthest_contact: farthest,
        translation,
    }))
}

/// The default applied to a joint whose bones touch at neutral: the measured clearance and the
/// derived criterion (mesh unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutoArticulation {
    /// The settings used.
    pub options: AutoOptions,
    /// The neutral contact and the clearance t₀ the distal bone was moved by.
    pub clearance: NeutralClearance,
    /// Radius about the joint centre that limits the articular vertices:
    /// `radius_factor` × the nearest contact's distance.
    pub articular_radius: f64,
}

impl AutoArticulation {
    /// Derives the criterion of the module docs from a measured `clearance`.
    pub fn new(options: AutoOptions, clearance: NeutralClearance) -> AutoArticulation {
        AutoArticulation {
            options,
            clearance,
            articular_radius: options.radius_factor * clearance.nearest_contact,
        }
    }

    /// The default in words, with its numbers in millimetres (for a mesh unit of metres).
    pub fn describe(&self) -> String {
        let c = &self.clearance;
        let o = &self.options;
        format!(
            "default for bones touching at neutral ({} triangle pairs, {:.1}-{:.1} mm from the joint centre): \
             child moved by the neutral clearance {:.2} mm [{:.2}, {:.2}, {:.2}] mm (parent joint frame), \
             then Demuth et al.'s translation search within +-{:.1} mm, articular vertices within {:.1} mm \
             of the parent bone and {:.1} mm of the joint centre, viable when the mean articular distance \
             <= 1.07 x its neutral value",
            c.contact_pairs,
            c.nearest_contact * 1e3,
            c.farthest_contact * 1e3,
            c.translation.length() * 1e3,
            c.translation.x * 1e3,
            c.translation.y * 1e3,
            c.translation.z * 1e3,
            o.box_half_width * 1e3,
            o.articular_within * 1e3,
            self.articular_radius * 1e3,
        )
    }
}

/// Which default a map made without explicit options used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultApplied {
    /// The bones do not touch at neutral: interpenetration of the whole meshes only, no
    /// articulation criterion (the behaviour before the default existed).
    FreeAtNeutral,
    /// The bones touch at neutral: clearance, translation search and the derived articular
    /// criterion of the module docs.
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

    /// A short name: "free_at_neutral" or "neutral_clearance_translation_search".
    pub fn name(&self) -> &'static str {
        match self {
            DefaultApplied::FreeAtNeutral => "free_at_neutral",
            DefaultApplied::Articulated(_) => "neutral_clearance_translation_search",
        }
    }
}

/// Prepares `bones` for a map without explicit options (module docs): when they do not touch at
/// neutral, the plain interpenetration test ([`RomJoint::new`] without a criterion); when they
/// touch, the distal frame moved by the neutral clearance t₀ (a distal point x then lies at
/// R·x + t₀ + t), Demuth et al.'s translation search within ±`auto.box_half_width` and the
/// articular criterion derived from the neutral contact. Returns the joint and which default
/// was applied. Errors: bad settings or meshes, and [`RomError::NoClearance`].
pub fn prepare_default(
    bones: &JointBones,
    auto: AutoOptions,
) -> Result<(RomJoint, DefaultApplied), RomError> {
    auto.validate()?;
    let Some(clearance) = neutral_clearance(bones, auto.max_clearance)? else {
        return Ok((RomJoint::new(bones, None)?, DefaultApplied::FreeAtNeutral));
    };
    let applied = AutoArticulation::new(auto, clearance);
    let mut distal_frame = bones.distal_frame;
    distal_frame.origin -= distal_frame.rotation * clearance.translation;
    let cleared = JointBones {
        distal_frame,
        ..*bones
    };
    let mut spec = ArticularSpec::demuth(ArticularSelection::NeutralProximity {
        max_distance: auto.articular_within,
    });
    spec.max_radius = Some(applied.articular_radius);
    let search = TranslationSearch::new(auto.box_half_width)?;
    let joint = RomJoint::with_translations(&cleared, &spec, search)?;
    Ok((joint, DefaultApplied::Articulated(applied)))
}
