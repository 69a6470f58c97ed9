//! Foot–ground contact: a fixed, level ground half-space, foot colliders on chosen bodies, and
//! the contact force on every foot read back from rapier's contact manifolds.
//!
//! # Geometry
//! - **Ground**: a half-space `y ≤ h` (outward normal +y, the engine's up axis) on a fixed
//!   rigid body; `h` (m) is the caller's choice (the playback takes the scene's ground-contact
//!   point, see `playback`).
//! - **Feet**: each foot body gets one or more [`FootShape`]s in its body frame (m): balls (e.g.
//!   at a scene's contact points) or the convex hull of the body's bone meshes
//!   ([`foot_hull_from_meshes`]). A convex hull of the bones is a conservative foot: it spans
//!   the digits' plantar surface but has no soft tissue (pads), so it touches where the bones
//!   would. Foot colliders have zero density (the body's mass properties stay the model's) and
//!   collide with the ground only (collision groups), never with each other or the legs.
//!
//! # Force read-back
//! [`foot_contact_forces`] sums, per foot, the normal impulses of the solver contacts of every
//! (ground, foot collider) pair in the last step and divides by `dt`: the mean normal contact
//! force on the foot over that step, N, in the ground frame (pointing up, away from the ground).
//! Friction impulses are not included; on the level ground the reported force is the vertical
//! (normal) force.

use glam::DVec3;
use paleomech_engine::geometry::read_mesh;
use paleomech_engine::model::Model;
use rapier3d_f64::dynamics::{RigidBodyBuilder, RigidBodyHandle};
use rapier3d_f64::geometry::{ColliderBuilder, ColliderHandle, Group, InteractionGroups};
use rapier3d_f64::na::Unit;
use rapier3d_f64::pipeline::PhysicsWorld;

use crate::RapierError;
use crate::build::RapierModel;

/// Collision group of the ground.
pub const GROUND_GROUP: Group = Group::GROUP_1;
/// Collision group of the foot colliders (they collide with [`GROUND_GROUP`] only).
pub const FOOT_GROUP: Group = Group::GROUP_2;

/// One collider shape in a foot body's frame (m).
#[derive(Debug, Clone, PartialEq)]
pub enum FootShape {
    /// A ball of `radius` (m) centred at `centre` (m, body frame).
    Ball {
        /// Centre in the body frame, m.
        centre: DVec3,
        /// Radius, m.
        radius: f64,
    },
    /// The convex hull of `points` (m, body frame).
    ConvexHull(Vec<DVec3>),
}

/// A foot: a tree body (0 = ground, i + 1 = `model.bodies[i]`) with its collider shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct FootSpec {
    /// Body name (for messages and output columns).
    pub name: String,
    /// Tree index of the body.
    pub body: usize,
    /// Shapes in the body frame.
    pub shapes: Vec<FootShape>,
}

/// The ground and the foot colliders as inserted into a world.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactColliders {
    /// The ground's collider (a half-space on a fixed body).
    pub ground: ColliderHandle,
    /// Ground height h, m (the ground is y ≤ h).
    pub ground_height: f64,
    /// Per foot (order of the specs given): its name and its colliders.
    pub feet: Vec<(String, Vec<ColliderHandle>)>,
}

/// The contact force on one foot over the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootContact {
    /// Normal contact force on the foot (ground frame, N): Σ normal impulse / dt.
    pub force: DVec3,
    /// Impulse-weighted mean of the contact points (ground frame, m); `None` without contact.
    pub centre_of_pressure: Option<DVec3>,
    /// Number of solver contact points.
    pub points: usize,
}

/// The convex hull of the bone meshes of model body `body` (index into `model.bodies`), in the
/// body frame (m): every mesh vertex scaled by its `MeshRef` units and placed by its offset.
/// Errors (naming the body and the file) when the body has no mesh or a mesh cannot be read.
pub fn foot_hull_from_meshes(model: &Model, body: usize) -> Result<FootShape, RapierError> {
    let b = model
        .bodies
        .get(body)
        .ok_or_else(|| RapierError::Spec(format!("no body with index {body}")))?;
    if b.meshes.is_empty() {
        return Err(RapierError::Spec(format!(
            "foot body '{}' has no meshes to derive a foot collider from",
            b.name
        )));
    }
    let mut points = Vec::new();
    for m in &b.meshes {
        let mesh = read_mesh(&m.path).map_err(|source| RapierError::FootMesh {
            body: b.name.clone(),
            path: m.path.clone(),
            source,
        })?;
        let k = m.units.to_metres();
        let pose = m.offset.to_affine();
        points.extend(mesh.vertices.iter().map(|v| pose.transform_point3(*v * k)));
    }
    Ok(FootShape::ConvexHull(points))
}

/// Whether `points` span a 3-D volume: the farthest pair, the point farthest from their line
/// and the point farthest from that plane are all separated by more than 1e-9 of the extent.
pub fn spans_volume(points: &[DVec3]) -> bool {
    let Some(&a) = points.first() else {
        return false;
    };
    let farthest = |f: &dyn Fn(DVec3) -> f64| {
        points
            .iter()
            .map(|p| (f(*p), *p))
            .fold((0.0, a), |m, x| if x.0 > m.0 { x } else { m })
    };
    let (extent, b) = farthest(&|p| (p - a).length());
    if extent <= 0.0 {
        return false;
    }
    let tol = 1e-9 * extent;
    let u = (b - a) / extent;
    let (d_line, c) = farthest(&|p| (p - a).cross(u).length());
    if d_line <= tol {
        return false;
    }
    let n = (c - a).cross(u).normalize();
    farthest(&|p| (p - a).dot(n).abs()).0 > tol
}

/// Lowest ground-frame y (m) of `shape` on a body at `pose` (body → ground).
pub fn lowest_point(shape: &FootShape, pose: &glam::DAffine3) -> f64 {
    match shape {
        FootShape::Ball { centre, radius } => pose.transform_point3(*centre).y - radius,
        FootShape::ConvexHull(points) => points
            .iter()
            .map(|p| pose.transform_point3(*p).y)
            .fold(f64::INFINITY, f64::min),
    }
}

/// Inserts a fixed ground half-space y ≤ `height` (m) with Coulomb `friction` into `world`.
pub fn add_ground(world: &mut PhysicsWorld, height: f64, friction: f64) -> ColliderHandle {
    let ground = world
        .bodies
        .insert(RigidBodyBuilder::fixed().translation(DVec3::new(0.0, height, 0.0)));
    let collider = ColliderBuilder::halfspace(Unit::new_unchecked(DVec3::Y))
        .friction(friction)
        .density(0.0)
        .collision_groups(InteractionGroups::new(
            GROUND_GROUP,
            FOOT_GROUP,
            Default::default(),
        ));
    world
        .colliders
        .insert_with_parent(collider, ground, &mut world.bodies)
}

/// Attaches the shapes of a foot to rigid body `body` (zero density, friction `friction`,
/// colliding with the ground only). Errors name the foot when a shape is degenerate (a hull of
/// coplanar points, a non-positive radius).
pub fn add_foot(
    world: &mut PhysicsWorld,
    body: RigidBodyHandle,
    foot: &str,
    shapes: &[FootShape],
    friction: f64,
) -> Result<Vec<ColliderHandle>, RapierError> {
    let mut out = Vec::new();
    for shape in shapes {
        let builder = match shape {
            FootShape::Ball { centre, radius } => {
                if !(radius.is_finite() && *radius > 0.0 && centre.is_finite()) {
                    return Err(RapierError::Spec(format!(
                        "foot '{foot}': a ball needs a finite centre and a positive radius (got {radius} m)"
                    )));
                }
                ColliderBuilder::ball(*radius).translation(*centre)
            }
            FootShape::ConvexHull(points) => {
                if points.iter().any(|p| !p.is_finite()) {
                    return Err(RapierError::Spec(format!(
                        "foot '{foot}': a hull point is not finite"
                    )));
                }
                if !spans_volume(points) {
                    return Err(RapierError::Spec(format!(
                        "foot '{foot}': its {} hull points do not span a volume (coplanar or fewer than 4)",
                        points.len()
                    )));
                }
                ColliderBuilder::convex_hull(points).ok_or_else(|| {
                    RapierError::Spec(format!(
                        "foot '{foot}': its {} points do not span a convex volume",
                        points.len()
                    ))
                })?
            }
        };
        let collider =
            builder
                .density(0.0)
                .friction(friction)
                .collision_groups(InteractionGroups::new(
                    FOOT_GROUP,
                    GROUND_GROUP,
                    Default::default(),
                ));
        out.push(
            world
                .colliders
                .insert_with_parent(collider, body, &mut world.bodies),
        );
    }
    // A zero-density collider still triggers a mass recomputation: keep the body's own mass.
    let colliders = &world.colliders;
    world.bodies[body].recompute_mass_properties_from_colliders(colliders);
    Ok(out)
}

/// The contact force on every foot of `contacts` over the last step of `world` (see the module
/// documentation): Σ normal impulse / dt (N, ground frame) and the impulse-weighted contact point.
pub fn foot_contact_forces(world: &PhysicsWorld, contacts: &ContactColliders) -> Vec<FootContact> {
    let dt = world.integration_parameters.dt;
    contacts
        .feet
        .iter()
        .map(|(_, colliders)| {
            let mut impulse = DVec3::ZERO;
            let mut weighted = DVec3::ZERO;
            let mut weight = 0.0;
            let mut points = 0;
            for &c in colliders {
                let Some(pair) = world.narrow_phase.contact_pair(contacts.ground, c) else {
                    continue;
                };
                // The pair's normal points from its collider1 to its collider2: the impulse on
                // the foot is +normal·impulse when the foot is collider2.
                let sign = if pair.collider2 == c { 1.0 } else { -1.0 };
                impulse += sign * pair.total_impulse();
                let c1 = world.colliders.get(pair.collider1);
                for m in pair.solver_manifolds() {
                    for p in &m.points {
                        if p.data.impulse > 0.0 {
                            points += 1;
                            if let Some(c1) = c1 {
                                weighted +=
                                    p.data.impulse * c1.position().transform_point(p.local_p1);
                                weight += p.data.impulse;
                            }
                        }
                    }
                }
            }
            FootContact {
                force: impulse / dt,
                centre_of_pressure: (weight > 0.0).then(|| weighted / weight),
                points,
            }
        })
        .collect()
}

impl RapierModel {
    /// Adds a level ground half-space y ≤ `ground_height` (m) and the colliders of `feet` (on
    /// their tree bodies) with Coulomb `friction`; read the contact forces after a step with
    /// [`foot_contact_forces`]. Errors name a foot whose body is not in the tree or whose shape
    /// is degenerate.
    pub fn add_contacts(
        &mut self,
        feet: &[FootSpec],
        ground_height: f64,
        friction: f64,
    ) -> Result<ContactColliders, RapierError> {
        let ground = add_ground(&mut self.world, ground_height, friction);
        let mut out = ContactColliders {
            ground,
            ground_height,
            feet: Vec::new(),
        };
        for f in feet {
            let h = *self
                .bodies
                .get(f.body)
                .filter(|_| f.body > 0)
                .ok_or_else(|| {
                    RapierError::Spec(format!("foot '{}' is not a model body", f.name))
                })?;
            let colliders = add_foot(&mut self.world, h, &f.name, &f.shapes, friction)?;
            out.feet.push((f.name.clone(), colliders));
        }
        Ok(out)
    }
}
