//! Closed forms shared by the rapier plugin's integration tests.

use glam::{DMat3, DVec3};
use paleomech_engine::kinematics::KinematicTree;
use paleomech_engine::model::Model;

/// Skew part of a 3×3 matrix as a vector: vee(W) with W·v = w×v.
pub fn vee(m: DMat3) -> DVec3 {
    0.5 * DVec3::new(
        m.y_axis.z - m.z_axis.y,
        m.z_axis.x - m.x_axis.z,
        m.x_axis.y - m.y_axis.x,
    )
}

/// Initial accelerations (rad/s² or m/s²) of the two coordinates `ks` of `model` at rest at
/// `q` under `gravity` (m/s²), the other coordinates held: q̈ = M⁻¹·τ with
/// M_jk = Σ_b m_b v_b,j·v_b,k + ω_b,j·I_b,world·ω_b,k and τ_j = Σ_b m_b g·v_b,j, where v_b,k and
/// ω_b,k are body b's COM velocity and angular velocity per unit q̇_k from the engine's pose
/// derivatives (`tree`: the model's kinematic tree).
pub fn closed_form_accelerations(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    ks: [usize; 2],
    gravity: DVec3,
) -> [f64; 2] {
    let poses = tree.poses(q);
    let partials = tree.pose_partials(q, &poses);
    let (mut m, mut tau) = ([[0.0; 2]; 2], [0.0; 2]);
    for (i, body) in model.bodies.iter().enumerate() {
        let b = i + 1;
        let r = poses[b].matrix3;
        let i_world = r * body.inertia * r.transpose();
        let twist = |k: usize| {
            let d = &partials[b][k];
            (vee(d.matrix * r.transpose()), d.apply_point(body.com))
        };
        let twists = [twist(ks[0]), twist(ks[1])];
        for (j, (wj, vj)) in twists.iter().enumerate() {
            tau[j] += body.mass * gravity.dot(*vj);
            for (k, (wk, vk)) in twists.iter().enumerate() {
                m[j][k] += body.mass * vj.dot(*vk) + wj.dot(i_world * *wk);
            }
        }
    }
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [
        (m[1][1] * tau[0] - m[0][1] * tau[1]) / det,
        (m[0][0] * tau[1] - m[1][0] * tau[0]) / det,
    ]
}
