//! Building a [`Model`] at coordinates `q` as one rapier multibody (see the crate docs).

use glam::{DAffine3, DMat3, DQuat, DVec3};
use paleomech_engine::kinematics::KinematicTree;
use paleomech_engine::model::build_tree;
use paleomech_engine::model::{Body, Model};
use rapier3d_f64::dynamics::{
    GenericJointBuilder, JointAxesMask, JointAxis, RigidBodyBuilder, RigidBodyHandle,
};
use rapier3d_f64::math::Pose;
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::pipeline::PhysicsWorld;

use crate::error::RapierError;
use crate::jacobian::vee;
use crate::joints::{
    JointMapping, MappedJoint, intermediate_mass_properties, outer_is_first, revolute, screw_axis,
};

/// Options of [`RapierModel::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildOptions {
    /// Time step, s.
    pub dt: f64,
    /// Turn coordinate ranges of one-coordinate joints into rapier joint limits.
    pub limits: bool,
    /// Smallest principal inertia about the COM, kg·m² (rapier inverts the inertia; bodies with a
    /// zero or degenerate inertia get this added isotropically).
    pub min_inertia: f64,
    /// Smallest body mass, kg (massless bodies get this).
    pub min_mass: f64,
    /// Mass and inertia of the intermediate body of a two-rotation joint
    /// ([`JointMapping::RevoluteChain`]) as a fraction of the child's mass and mean principal
    /// inertia (dimensionless, default 10⁻⁶; floored at `min_mass` and `min_inertia`).
    pub intermediate_mass_fraction: f64,
    /// Largest |pitch| (m/rad) of a one-coordinate joint whose twist both rotates and
    /// translates that is still built as a [`JointMapping::FrozenScrewAxisRevolute`] (default
    /// 10⁻³ m/rad: at most 1 mm of travel along the axis per radian is left out); a larger pitch
    /// is refused.
    pub max_screw_pitch: f64,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            dt: 1e-3,
            limits: true,
            min_inertia: 1e-9,
            min_mass: 1e-6,
            intermediate_mass_fraction: 1e-6,
            max_screw_pitch: 1e-3,
        }
    }
}

/// A model in rapier, built at coordinates `q0`.
pub struct RapierModel {
    /// The rapier world (bodies, multibody joints, integration parameters, gravity).
    pub world: PhysicsWorld,
    /// Rigid-body handle of every tree body (0 = ground).
    pub bodies: Vec<RigidBodyHandle>,
    /// The model joints as built.
    pub joints: Vec<MappedJoint>,
    /// The coordinates the model was built at (couplers applied).
    pub q0: Vec<f64>,
    /// Model coordinates that move in the engine (not locked, not coupler-dependent).
    pub free_coordinates: Vec<usize>,
    /// The intermediate bodies of two-rotation joints (not model bodies; see the crate docs).
    pub intermediates: Vec<RigidBodyHandle>,
    pub(crate) tree: KinematicTree,
    /// COM of every tree body in its body frame (0 for ground).
    pub(crate) local_coms: Vec<DVec3>,
    /// Every [`JointMapping::FrozenScrewAxisRevolute`]: its pitch compensation.
    pub(crate) pitch_compensations: Vec<PitchCompensation>,
}

/// What a frozen screw axis leaves out of the generalised force on its coordinate: the travel
/// h·ω per unit rate along the axis of every body of the child's subtree would do the work
/// h·ω·(net force on the subtree) (see the crate docs).
#[derive(Debug, Clone)]
pub(crate) struct PitchCompensation {
    /// Pitch, m/rad.
    pub(crate) pitch: f64,
    /// ω per unit coordinate rate in the child body frame.
    pub(crate) axis_in_child: DVec3,
    pub(crate) child: usize,
    pub(crate) parent: usize,
    /// Tree bodies of the child's subtree (the child included).
    pub(crate) subtree: Vec<usize>,
}

pub(crate) fn to_pose(a: &DAffine3) -> Pose {
    Pose::from_parts(a.translation, DQuat::from_mat3(&a.matrix3).normalize())
}

pub(crate) fn mass_properties(b: &Body, o: &BuildOptions) -> MassProperties {
    let m = b.mass.max(o.min_mass);
    let mp = MassProperties::with_inertia_matrix(b.com, m, b.inertia);
    if mp.principal_inertia().min_element() >= o.min_inertia {
        return mp;
    }
    MassProperties::with_inertia_matrix(
        b.com,
        m,
        b.inertia + DMat3::from_diagonal(DVec3::splat(o.min_inertia)),
    )
}

impl RapierModel {
    /// Builds the multibody at coordinates `q` (model order, rad or m), at rest.
    pub fn new(
        model: &Model,
        q: &[f64],
        options: &BuildOptions,
    ) -> Result<RapierModel, RapierError> {
        if q.len() != model.coordinates.len() {
            return Err(RapierError::Coordinates {
                expected: model.coordinates.len(),
                got: q.len(),
            });
        }
        let tree = build_tree(model)?;
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        let poses = tree.poses(&q);
        let partials = tree.pose_partials(&q, &poses);
        let dependent: Vec<usize> = tree.couplers().iter().map(|c| c.dependent).collect();
        let free_coordinates: Vec<usize> = (0..model.coordinates.len())
            .filter(|k| !model.coordinates[*k].locked && !dependent.contains(k))
            .collect();

        let mut world = PhysicsWorld::new();
        world.gravity = DVec3::new(0.0, -paleomech_engine::loads::STANDARD_GRAVITY, 0.0);
        world.integration_parameters.dt = options.dt;
        let mut bodies = vec![world.bodies.insert(RigidBodyBuilder::fixed())];
        for (i, b) in model.bodies.iter().enumerate() {
            let rb = RigidBodyBuilder::dynamic()
                .pose(to_pose(&poses[i + 1]))
                .additional_mass_properties(mass_properties(b, options))
                .can_sleep(false);
            let h = world.bodies.insert(rb);
            let colliders = &world.colliders;
            world.bodies[h].recompute_mass_properties_from_colliders(colliders);
            bodies.push(h);
        }

        let mut joints = Vec::new();
        let mut intermediates = Vec::new();
        for (j, tj) in tree.joints() {
            let joint = &model.joints[j];
            let coords: Vec<usize> = tj
                .transform
                .coordinates()
                .into_iter()
                .filter(|k| free_coordinates.contains(k))
                .collect();
            let m_ground = poses[tj.child] * tj.child_offset;
            let to_m = m_ground.matrix3.transpose();
            // Twists of the child per unit coordinate rate, in M coordinates: angular velocity and
            // velocity of M's origin.
            let twists: Vec<(DVec3, DVec3)> = coords
                .iter()
                .map(|&k| {
                    let d = &partials[tj.child][k];
                    let w = vee(d.matrix * poses[tj.child].matrix3.transpose());
                    let v = d.apply_point(tj.child_offset.translation);
                    (to_m * w, to_m * v)
                })
                .collect();
            let eps = 1e-9;
            let unsupported = |why: &str| RapierError::Unsupported {
                joint: joint.name.clone(),
                why: why.to_string(),
            };
            let pure_rotation = |t: &(DVec3, DVec3)| t.0.length() > eps && t.1.length() < eps;
            let frame_on_parent = poses[tj.parent].inverse() * m_ground;
            if coords.len() == 2 && twists.iter().all(pure_rotation) {
                let (w0, w1) = (twists[0].0, twists[1].0);
                if w0.cross(w1).length() <= 1e-6 * w0.length() * w1.length() {
                    return Err(unsupported("its two rotational coordinates share one axis"));
                }
                let (o, i) = if outer_is_first(&tree, &q, tj.parent, tj.child, coords[0], coords[1])
                {
                    (0, 1)
                } else {
                    (1, 0)
                };
                let (wo, wi) = (twists[o].0, twists[i].0);
                let (ko, so) = (coords[o], wo.length());
                let (ki, si) = (coords[i], wi.length());
                let mp = intermediate_mass_properties(&model.bodies[tj.child - 1], options);
                let mid = world.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .pose(to_pose(&m_ground))
                        .additional_mass_properties(mp)
                        .gravity_scale(0.0)
                        .can_sleep(false),
                );
                let colliders = &world.colliders;
                world.bodies[mid].recompute_mass_properties_from_colliders(colliders);
                let align_o = Pose::from_rotation(DQuat::from_rotation_arc(DVec3::X, wo / so));
                let align_i = Pose::from_rotation(DQuat::from_rotation_arc(DVec3::X, wi / si));
                let limit = |k: usize, s: f64| {
                    options.limits.then(|| {
                        let [lo, hi] = model.coordinates[k].range;
                        [s * (lo - q[k]), s * (hi - q[k])]
                    })
                };
                let outer = revolute(to_pose(&frame_on_parent) * align_o, align_o, limit(ko, so));
                let inner = revolute(align_i, to_pose(&tj.child_offset) * align_i, limit(ki, si));
                let handle = world
                    .multibody_joints
                    .insert(bodies[tj.parent], mid, outer, true)
                    .ok_or_else(|| RapierError::Insert(joint.name.clone()))?;
                let inner_handle = world
                    .multibody_joints
                    .insert(mid, bodies[tj.child], inner, true)
                    .ok_or_else(|| RapierError::Insert(joint.name.clone()))?;
                intermediates.push(mid);
                joints.push(MappedJoint {
                    name: joint.name.clone(),
                    mapping: JointMapping::RevoluteChain,
                    child: tj.child,
                    parent: tj.parent,
                    dof: Some((ko, so)),
                    handle,
                    inner: Some((ki, si, inner_handle)),
                    intermediate: Some(mid),
                    screw: None,
                });
                continue;
            }
            let mut screw = None;
            let (mapping, axis, dof) = match coords.len() {
                0 => (JointMapping::Fixed, DVec3::X, None),
                1 => {
                    let (w, v) = twists[0];
                    if pure_rotation(&twists[0]) {
                        (
                            JointMapping::Revolute,
                            w / w.length(),
                            Some((coords[0], w.length())),
                        )
                    } else if w.length() <= eps && v.length() > eps {
                        (
                            JointMapping::Prismatic,
                            v / v.length(),
                            Some((coords[0], v.length())),
                        )
                    } else if w.length() > eps {
                        let s = screw_axis(w, v);
                        if s.pitch.is_nan() || s.pitch.abs() > options.max_screw_pitch {
                            return Err(unsupported(&format!(
                                "its one coordinate '{}' both rotates and translates the joint \
                                 frame with a screw pitch of {:.3e} m/rad at this pose, above the \
                                 {:.1e} m/rad that a revolute about the instantaneous screw axis \
                                 may leave out",
                                model.coordinates[coords[0]].name, s.pitch, options.max_screw_pitch
                            )));
                        }
                        screw = Some(s);
                        (
                            JointMapping::FrozenScrewAxisRevolute,
                            s.direction,
                            Some((coords[0], s.rate)),
                        )
                    } else {
                        return Err(unsupported(&format!(
                            "its coordinate '{}' does not move the joint frame at this pose",
                            model.coordinates[coords[0]].name
                        )));
                    }
                }
                3 if twists.iter().all(pure_rotation) => (JointMapping::Spherical, DVec3::X, None),
                6 => (JointMapping::Free, DVec3::X, None),
                _ => {
                    return Err(unsupported(
                        "only fixed, revolute, prismatic, spherical and free motions are mapped",
                    ));
                }
            };
            let locked = match mapping {
                JointMapping::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
                JointMapping::Revolute | JointMapping::FrozenScrewAxisRevolute => {
                    JointAxesMask::LOCKED_REVOLUTE_AXES
                }
                JointMapping::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
                JointMapping::Spherical => JointAxesMask::LOCKED_SPHERICAL_AXES,
                JointMapping::Free | JointMapping::RevoluteChain => JointAxesMask::empty(),
            };
            // A frozen screw axis passes through M's origin + offset (M frame), not M's origin.
            let on_axis = DAffine3::from_translation(screw.map_or(DVec3::ZERO, |s| s.offset));
            let align = Pose::from_rotation(DQuat::from_rotation_arc(DVec3::X, axis));
            let frame1 = to_pose(&(frame_on_parent * on_axis)) * align;
            let frame2 = to_pose(&(tj.child_offset * on_axis)) * align;
            let mut builder = GenericJointBuilder::new(locked)
                .local_frame1(frame1)
                .local_frame2(frame2);
            if options.limits
                && let Some((k, s)) = dof
            {
                let [lo, hi] = model.coordinates[k].range;
                let axis = if mapping != JointMapping::Prismatic {
                    JointAxis::AngX
                } else {
                    JointAxis::LinX
                };
                builder = builder.limits(axis, [s * (lo - q[k]), s * (hi - q[k])]);
            }
            let handle = world
                .multibody_joints
                .insert(bodies[tj.parent], bodies[tj.child], builder.build(), true)
                .ok_or_else(|| RapierError::Insert(joint.name.clone()))?;
            joints.push(MappedJoint {
                name: joint.name.clone(),
                mapping,
                child: tj.child,
                parent: tj.parent,
                dof,
                handle,
                inner: None,
                intermediate: None,
                screw,
            });
        }
        // Rapier adds a stabilising damping of 0.1 on every angular DoF; the check wants none.
        for h in bodies[1..].iter().chain(&intermediates) {
            if let Some(link) = world.multibody_joints.rigid_body_link(*h).copied()
                && let Some(mb) = world.multibody_joints.get_multibody_mut(link.multibody)
            {
                mb.damping_mut().fill(0.0);
            }
        }
        let pitch_compensations = joints
            .iter()
            .filter_map(|mj| {
                let s = mj.screw?;
                let tj = tree.joints().find(|(_, tj)| tj.child == mj.child)?.1;
                let mut subtree = vec![mj.child];
                for (_, t) in tree.joints() {
                    if subtree.contains(&t.parent) {
                        subtree.push(t.child);
                    }
                }
                Some(PitchCompensation {
                    pitch: s.pitch,
                    axis_in_child: tj.child_offset.matrix3 * (s.direction * s.rate),
                    child: mj.child,
                    parent: mj.parent,
                    subtree,
                })
            })
            .collect();
        Ok(RapierModel {
            world,
            bodies,
            joints,
            q0: q,
            free_coordinates,
            intermediates,
            pitch_compensations,
            tree,
            local_coms: std::iter::once(DVec3::ZERO)
                .chain(model.bodies.iter().map(|b| b.com))
                .collect(),
        })
    }

    /// The engine's body tree of the model.
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }
}
