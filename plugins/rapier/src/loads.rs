//! Loads on a built model: ground-frame point forces and torques, the actuation held during a
//! replay (muscles, reserves, GRF, gravity) and the generalised forces they exert.

use glam::{DAffine3, DVec3};
use paleomech_engine::kinematics::{AffineDerivative, KinematicTree};
use paleomech_engine::loads::gravity_generalised;
use paleomech_engine::model::Model;
use paleomech_engine::optimize::StaticProblem;
use paleomech_engine::optimize::StaticSolution;
use paleomech_engine::optimize::StudySpec;
use paleomech_engine::paths::{MusclePathResult, PathModel, WrapHistory};
use rapier3d_f64::na::{DMatrix, DVector};

use crate::build::RapierModel;
use crate::error::RapierError;
use crate::jacobian::{body_twist, frozen_partials};
#[cfg(doc)]
use crate::joints::JointMapping;

/// Loads in the ground frame (SI): gravity on every body, point forces and free torques.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AppliedLoads {
    /// Gravitational acceleration, m/s².
    pub gravity: DVec3,
    /// (tree body index, application point in ground, force in ground). Body 0 (ground) is ignored.
    pub point_forces: Vec<(usize, DVec3, DVec3)>,
    /// (tree body index, torque in ground). Body 0 (ground) is ignored.
    pub torques: Vec<(usize, DVec3)>,
}

impl AppliedLoads {
    /// Appends the loads of `other` (its gravity is ignored).
    pub fn extend(&mut self, other: AppliedLoads) {
        self.point_forces.extend(other.point_forces);
        self.torques.extend(other.torques);
    }
}

impl RapierModel {
    /// Replaces the loads: gravity, and user forces/torques on every body (held until replaced).
    /// For every [`JointMapping::FrozenScrewAxisRevolute`] it adds the couple about the axis that
    /// puts back the work h·ω·F of the left-out axial travel (crate docs, "General one-coordinate
    /// twists").
    pub fn set_loads(&mut self, loads: &AppliedLoads) {
        self.world.gravity = loads.gravity;
        for h in &self.bodies[1..] {
            let rb = &mut self.world.bodies[*h];
            rb.reset_forces(true);
            rb.reset_torques(true);
        }
        // Torques about the COM are formed here from the model's COM: rapier's own
        // `add_force_at_point` uses a world COM that is stale until the first step.
        for &(b, p, f) in &loads.point_forces {
            if b > 0 {
                let rb = &mut self.world.bodies[self.bodies[b]];
                let com = rb.position().transform_point(self.local_coms[b]);
                rb.add_force(f, true);
                rb.add_torque((p - com).cross(f), true);
            }
        }
        for &(b, t) in &loads.torques {
            if b > 0 {
                self.world.bodies[self.bodies[b]].add_torque(t, true);
            }
        }
        // The pitch a frozen screw axis leaves out: its work h·ω·F_subtree on the coordinate,
        // added as a couple about the axis (work on that coordinate only).
        for pc in &self.pitch_compensations {
            let rotation = self.world.bodies[self.bodies[pc.child]].position().rotation;
            let w = rotation * pc.axis_in_child;
            let mut net = DVec3::ZERO;
            for &b in &pc.subtree {
                net += loads.gravity * self.world.bodies[self.bodies[b]].mass();
            }
            for &(b, _, f) in &loads.point_forces {
                if pc.subtree.contains(&b) {
                    net += f;
                }
            }
            let couple = pc.pitch * w.dot(net) * w / w.length_squared();
            self.world.bodies[self.bodies[pc.child]].add_torque(couple, true);
            if pc.parent > 0 {
                self.world.bodies[self.bodies[pc.parent]].add_torque(-couple, true);
            }
        }
    }
}

/// What is held during a replay: muscle forces, reserve generalised forces, the GRF and gravity
/// at a load factor λ (Bishop et al. scale gravity and the vertical GRF by the same λ).
#[derive(Debug, Clone, PartialEq)]
pub struct HeldActuation {
    /// Gravitational acceleration, m/s² (already × λ).
    pub gravity: DVec3,
    /// GRF: tree body, point in the body frame (m), ground-frame force (N).
    pub grf: Option<(usize, DVec3, DVec3)>,
    /// Muscle tensions F = a·Fmax (N), model muscle order.
    pub muscle_forces: Vec<f64>,
    /// (model coordinate, reserve generalised force N·m or N).
    pub reserves: Vec<(usize, f64)>,
}

impl HeldActuation {
    /// The actuation of a static-optimisation `solution` of `problem` (from
    /// [`paleomech_engine::optimize::combination_problem`] on `spec`).
    pub fn from_solution(
        model: &Model,
        spec: &StudySpec,
        problem: &StaticProblem,
        solution: &StaticSolution,
    ) -> Result<HeldActuation, RapierError> {
        let lambda = solution.load_factor;
        let contact = model.body_index(&spec.contact_body).ok_or_else(|| {
            RapierError::Spec(format!("unknown contact body '{}'", spec.contact_body))
        })?;
        let body_weight = model.total_mass() * spec.gravity;
        let mut reserves = Vec::new();
        for (r, tau) in problem.reserves.iter().zip(&solution.reserve_forces) {
            let name = &problem.coordinates[r.coordinate];
            let k = model.coordinate_index(name).ok_or_else(|| {
                RapierError::Spec(format!("reserve on unknown coordinate '{name}'"))
            })?;
            reserves.push((k, *tau));
        }
        if problem.muscles.len() != model.muscles.len() {
            return Err(RapierError::Spec(
                "the problem's muscles are not the model's muscles".into(),
            ));
        }
        Ok(HeldActuation {
            gravity: DVec3::new(0.0, -lambda * spec.gravity, 0.0),
            grf: Some((
                contact,
                spec.contact_point,
                DVec3::new(0.0, lambda * body_weight, 0.0),
            )),
            muscle_forces: solution.muscle_forces.clone(),
            reserves,
        })
    }

    /// The loads at engine coordinates `q` (couplers are applied to `q` first): muscles along
    /// their current paths, reserve wrenches, the GRF at its body-fixed point, and gravity, plus
    /// wrenches on a coordinate's joint for what point forces on rapier's bodies cannot carry:
    /// the moving-point term ([`moving_point_generalised_forces`]) and the loads on coupled
    /// bodies passed to the independent coordinate (f'·Q_dependent; crate docs, "Coordinate
    /// couplers").
    pub fn loads(&self, model: &Model, paths: &PathModel, q: &[f64]) -> AppliedLoads {
        let tree = paths.tree();
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        let q = q.as_slice();
        let poses = tree.poses(q);
        let mut history = WrapHistory::new(paths);
        let results = paths.evaluate(q, &mut history);
        let mut loads = AppliedLoads {
            gravity: self.gravity,
            point_forces: muscle_point_forces(&results, &self.muscle_forces),
            torques: Vec::new(),
        };
        if let Some((b, p, f)) = self.grf {
            loads
                .point_forces
                .push((b, poses[b].transform_point3(p), f));
        }
        // One set of pose partials for every wrench at this pose, computed when first needed.
        let partials_cell = std::cell::OnceCell::new();
        let partials = || partials_cell.get_or_init(|| tree.pose_partials(q, &poses));
        for &(k, tau) in &self.reserves {
            if let Some(w) = coordinate_wrench_at(model, tree, &poses, partials(), k, tau) {
                loads.extend(w);
            }
        }
        let mut extra =
            moving_point_generalised_forces(model, &results, &self.muscle_forces, &poses, q);
        // Coupled bodies (e.g. Rajagopal's patella, knee_angle_r_beta = f(knee_angle_r)) are
        // welded in rapier: what the loads on them do through the dependent coordinate reaches
        // the independent one as f'·Q_dependent, applied as a wrench on the independent
        // coordinate's joint (like the moving-point term: a kinematic coupling that point forces
        // on the welded body cannot carry).
        // (Only a model with couplers needs it; without them the loop below does nothing.)
        let on_dependent = if tree.couplers().is_empty() {
            Vec::new()
        } else {
            generalised_forces(model, tree, q, &loads)
        };
        for c in tree.couplers() {
            let slope = c.function.value_and_slope(q[c.independent]).1;
            let transmitted = extra[c.dependent] + on_dependent[c.dependent];
            extra[c.independent] += slope * transmitted;
            extra[c.dependent] = 0.0;
        }
        for (k, tau) in extra.into_iter().enumerate() {
            if tau != 0.0
                && let Some(w) = coordinate_wrench_at(model, tree, &poses, partials(), k, tau)
            {
                loads.extend(w);
            }
        }
        loads
    }
}

/// The generalised forces (N·m or N, model coordinate order) that muscle tensions `forces` (N)
/// exert through the motion of their moving path points *relative to their bodies* (OpenSim
/// `MovingPathPoint`): for a point p(q) on body b, F·R_b·∂p_local/∂q_k with F = f·(û_prev + û_next)
/// the pull of the two adjacent path segments. Point forces on the bodies cannot carry this term
/// (it is a kinematic coupling, like a pulley), yet it is part of −∂L/∂q, the moment arm static
/// optimisation uses; without it a replay of a correct solution is not an equilibrium.
pub fn moving_point_generalised_forces(
    model: &Model,
    results: &[MusclePathResult],
    forces: &[f64],
    poses: &[DAffine3],
    q: &[f64],
) -> Vec<f64> {
    use paleomech_engine::model::PathPointKind;
    use paleomech_engine::paths::PointSource;
    let mut out = vec![0.0; q.len()];
    for ((muscle, r), &f) in model.muscles.iter().zip(results).zip(forces) {
        if f == 0.0 {
            continue;
        }
        for (j, point) in r.points.iter().enumerate() {
            let PointSource::Defined(i) = point.source else {
                continue;
            };
            let Some(PathPointKind::Moving { x, y, z }) = muscle.points.get(i).map(|p| &p.kind)
            else {
                continue;
            };
            let toward = |other: Option<&paleomech_engine::paths::CurrentPoint>| {
                other
                    .map(|o| (o.position - point.position).normalize_or_zero())
                    .unwrap_or(DVec3::ZERO)
            };
            let pull = f
                * (toward(j.checked_sub(1).and_then(|k| r.points.get(k)))
                    + toward(r.points.get(j + 1)));
            let rotation = poses[point.body].matrix3;
            for (axis, component) in [(DVec3::X, x), (DVec3::Y, y), (DVec3::Z, z)] {
                let Some(c) = component else { continue };
                let Some(k) = model.coordinate_index(&c.coordinate) else {
                    continue;
                };
                let [lo, hi] = model.coordinates[k].range;
                // The engine clamps a moving point's coordinate to its range: no slope outside.
                if q[k] < lo.min(hi) || q[k] > hi.max(lo) {
                    continue;
                }
                let slope = c.function.value_and_slope(q[k]).1;
                out[k] += pull.dot(rotation * (axis * slope));
            }
        }
    }
    out
}

/// Point forces of muscles with tensions `forces` (N) along their evaluated paths: at every pair
/// of consecutive points on different bodies, F·u on the first point's body at that point and
/// −F·u on the second's (u the unit vector from the first to the second point).
pub fn muscle_point_forces(
    results: &[MusclePathResult],
    forces: &[f64],
) -> Vec<(usize, DVec3, DVec3)> {
    let mut out = Vec::new();
    for (r, &f) in results.iter().zip(forces) {
        if f == 0.0 {
            continue;
        }
        for w in r.points.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if a.body == b.body {
                continue;
            }
            let d = b.position - a.position;
            let len = d.length();
            if len < 1e-12 {
                continue;
            }
            let u = d / len;
            out.push((a.body, a.position, f * u));
            out.push((b.body, b.position, -f * u));
        }
    }
    out
}

/// Equal and opposite wrenches on the child and the parent of the joint that owns coordinate
/// `k` whose generalised force is `tau` on `k` and zero on every other coordinate (the minimum-
/// norm wrench over the joint's free coordinates). `None` when no joint owns `k` or its motion is
/// degenerate.
pub fn coordinate_wrench(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    k: usize,
    tau: f64,
) -> Option<AppliedLoads> {
    let poses = tree.poses(q);
    let partials = tree.pose_partials(q, &poses);
    coordinate_wrench_at(model, tree, &poses, &partials, k, tau)
}

/// [`coordinate_wrench`] with the body poses (`tree.poses(q)`) and their partials
/// (`tree.pose_partials(q, poses)`) already computed, so that several wrenches at one pose share
/// them: the same arithmetic, hence the same result to the last bit.
fn coordinate_wrench_at(
    model: &Model,
    tree: &KinematicTree,
    poses: &[DAffine3],
    partials: &[Vec<AffineDerivative>],
    k: usize,
    tau: f64,
) -> Option<AppliedLoads> {
    let (_, tj) = tree
        .joints()
        .find(|(_, tj)| tj.transform.coordinates().contains(&k))?;
    let dependent: Vec<usize> = tree.couplers().iter().map(|c| c.dependent).collect();
    let own: Vec<usize> = tj
        .transform
        .coordinates()
        .into_iter()
        .filter(|c| !model.coordinates[*c].locked && !dependent.contains(c))
        .collect();
    let row = own.iter().position(|c| *c == k)?;
    // Row j: twist (ω, velocity of the point at the ground origin) of the child per unit q̇_j.
    let mut xi = DMatrix::zeros(own.len(), 6);
    for (j, &c) in own.iter().enumerate() {
        let (w, v) = body_twist(poses, partials, tj.child, c);
        let v_o = v - w.cross(poses[tj.child].translation);
        for i in 0..3 {
            xi[(j, i)] = w[i];
            xi[(j, 3 + i)] = v_o[i];
        }
    }
    let mut b = DVector::zeros(own.len());
    b[row] = tau;
    let wrench = xi.svd(true, true).solve(&b, 1e-12).ok()?;
    let torque = DVec3::new(wrench[0], wrench[1], wrench[2]);
    let force = DVec3::new(wrench[3], wrench[4], wrench[5]);
    Some(AppliedLoads {
        gravity: DVec3::ZERO,
        point_forces: vec![
            (tj.child, DVec3::ZERO, force),
            (tj.parent, DVec3::ZERO, -force),
        ],
        torques: vec![(tj.child, torque), (tj.parent, -torque)],
    })
}

/// Generalised forces (N·m or N, model coordinate order) of `loads` at coordinates `q`, by the
/// engine's virtual work with every coupler-dependent coordinate frozen (as rapier has it; see
/// [`HeldActuation::loads`] for how the loads on coupled bodies reach their independent
/// coordinate): the engine-side counterpart of what rapier integrates. Without couplers this is
/// the engine's own virtual work; the entry of a dependent coordinate is the generalised force
/// on it (what the coupler transmits).
pub fn generalised_forces(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    loads: &AppliedLoads,
) -> Vec<f64> {
    let poses = tree.poses(q);
    let partials = frozen_partials(tree, q, &poses);
    let mut out = gravity_generalised(model, &partials, loads.gravity);
    for &(b, p, f) in &loads.point_forces {
        if b == 0 {
            continue;
        }
        let local = poses[b].inverse().transform_point3(p);
        for (o, d) in out.iter_mut().zip(&partials[b]) {
            *o += f.dot(d.apply_point(local));
        }
    }
    for &(b, t) in &loads.torques {
        if b == 0 {
            continue;
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o += t.dot(body_twist(&poses, &partials, b, k).0);
        }
    }
    out
}
