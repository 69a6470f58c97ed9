//! The engine's kinematic Jacobian as rapier sees it: body twists per unit coordinate rate, with
//! coupler-dependent coordinates frozen.

use glam::{DAffine3, DMat3, DVec3};
use paleomech_engine::kinematics::AffineDerivative;
use paleomech_engine::kinematics::KinematicTree;

/// Skew part of a 3×3 matrix as a vector: vee(W) with W·v = w×v.
pub(crate) fn vee(m: DMat3) -> DVec3 {
    0.5 * DVec3::new(
        m.y_axis.z - m.z_axis.y,
        m.z_axis.x - m.x_axis.z,
        m.x_axis.y - m.y_axis.x,
    )
}

/// Angular velocity (ground) and velocity of the body-frame origin (ground) of body `b` per unit
/// rate of coordinate `k`.
pub(crate) fn body_twist(
    poses: &[DAffine3],
    partials: &[Vec<AffineDerivative>],
    b: usize,
    k: usize,
) -> (DVec3, DVec3) {
    let d = &partials[b][k];
    (vee(d.matrix * poses[b].matrix3.transpose()), d.translation)
}

/// d(X_G,body)/dq_k as rapier has them: the engine's [`KinematicTree::pose_partials`] with the
/// coupler chain rule taken out again, i.e. with every coupler-dependent coordinate frozen (rapier
/// welds a joint driven only by dependent coordinates, such as Rajagopal's patellofemoral joint).
/// Without couplers this is the engine's Jacobian.
pub(crate) fn frozen_partials(
    tree: &KinematicTree,
    q: &[f64],
    poses: &[DAffine3],
) -> Vec<Vec<AffineDerivative>> {
    let mut d = tree.pose_partials(q, poses);
    for c in tree.couplers() {
        let slope = c.function.value_and_slope(q[c.independent]).1;
        for body in d.iter_mut() {
            let dep = body[c.dependent];
            let ind = &mut body[c.independent];
            ind.matrix -= dep.matrix * slope;
            ind.translation -= dep.translation * slope;
        }
    }
    d
}
