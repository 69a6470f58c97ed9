//! External loads as generalised forces (the `Loads` stage; Bishop et al. 2021, "Simulation").
//!
//! A force F (N, ground frame) applied at a point p fixed in a body does virtual work
//! δW = F · δp, so its generalised force on coordinate k is
//!
//! ```text
//! Q_k = F · ∂p/∂q_k ,   ∂p/∂q_k = (∂X_G,body/∂q_k) · p_local
//! ```
//!
//! with the pose partials of [`KinematicTree::pose_partials`]. Gravity is the same with
//! F = m_b·g at every body's centre of mass. Q is in N·m for rotational and N for translational
//! coordinates; a positive Q_k pushes coordinate k in its positive direction.
//!
//! [`KinematicTree::pose_partials`]: crate::kinematics::forward::KinematicTree::pose_partials

pub(crate) mod balance;

pub use balance::*;

use glam::{DAffine3, DVec3};

use crate::kinematics::spatial_transform::AffineDerivative;
use crate::model::Model;

/// Standard gravity (m/s²) used for body weight unless a scene says otherwise.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// A force applied at a point fixed in a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointForce {
    /// Tree index of the body (0 = ground, i + 1 = `model.bodies[i]`).
    pub body: usize,
    /// Application point in the body frame (m).
    pub point: DVec3,
    /// Force in the ground frame (N).
    pub force: DVec3,
}

/// Generalised forces of one point force: `Q[k] = F · ∂p/∂q_k` (N·m or N), one per coordinate.
///
/// `partials[body][k]` are the pose partials of the tree for the current coordinates.
pub fn point_force_generalised(partials: &[Vec<AffineDerivative>], load: &PointForce) -> Vec<f64> {
    partials[load.body]
        .iter()
        .map(|d| load.force.dot(d.apply_point(load.point)))
        .collect()
}

/// Generalised forces of gravity `g` (m/s², ground frame, e.g. (0, −9.81, 0)) on every body of
/// `model`: `Q[k] = Σ_b m_b g · ∂c_b/∂q_k` (N·m or N).
pub fn gravity_generalised(
    model: &Model,
    partials: &[Vec<AffineDerivative>],
    gravity: DVec3,
) -> Vec<f64> {
    let n = partials.first().map_or(0, Vec::len);
    let mut q = vec![0.0; n];
    for (i, body) in model.bodies.iter().enumerate() {
        if body.mass == 0.0 {
            continue;
        }
        let weight = gravity * body.mass;
        for (qk, d) in q.iter_mut().zip(&partials[i + 1]) {
            *qk += weight.dot(d.apply_point(body.com));
        }
    }
    q
}

/// Total mass (kg) and whole-body centre of mass (m, ground frame) at the body poses `poses`
/// (tree order, index 0 = ground). The centre is the origin when the mass is zero.
pub fn whole_body_com(model: &Model, poses: &[DAffine3]) -> (f64, DVec3) {
    let mut mass = 0.0;
    let mut moment = DVec3::ZERO;
    for (i, body) in model.bodies.iter().enumerate() {
        mass += body.mass;
        moment += poses[i + 1].transform_point3(body.com) * body.mass;
    }
    if mass > 0.0 {
        (mass, moment / mass)
    } else {
        (0.0, DVec3::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::validate::build_tree;
    use crate::scene::load_scene_source;
    use std::path::Path;

    /// Double pendulum with point masses at the link tips: closed-form gravity torques.
    const PENDULUM: &str = r#"
        body("upper", #{ mass: 2.0, com: [0.0, -0.4, 0.0] });
        body("lower", #{ mass: 1.0, com: [0.0, -0.3, 0.0] });
        joint("shoulder", #{ type: "pin", parent: "ground", child: "upper",
            coordinates: [#{ name: "q1", range_deg: [-180.0, 180.0] }] });
        joint("elbow", #{ type: "pin", parent: "upper", child: "lower",
            parent_frame: #{ translation: [0.0, -0.4, 0.0] },
            coordinates: [#{ name: "q2", range_deg: [-180.0, 180.0] }] });
    "#;

    fn pendulum() -> Model {
        load_scene_source(Path::new("p.rhai"), Path::new("/none"), PENDULUM)
            .unwrap()
            .model
    }

    #[test]
    fn gravity_torques_match_the_double_pendulum_closed_form() {
        let model = pendulum();
        let tree = build_tree(&model).unwrap();
        let g = 9.81;
        for (q1, q2) in [(0.3, -0.7), (1.2, 0.4), (-2.0, 2.5)] {
            let q = [q1, q2];
            let poses = tree.poses(&q);
            let partials = tree.pose_partials(&q, &poses);
            let tau = gravity_generalised(&model, &partials, DVec3::new(0.0, -g, 0.0));
            // Potential V = −m1 g l1 cos q1 − m2 g (l1 cos q1 + l2 cos(q1+q2)); Q = −∂V/∂q.
            let (m1, m2, l1, l2) = (2.0, 1.0, 0.4, 0.3);
            let q1_exact =
                -(m1 * g * l1 * q1.sin() + m2 * g * (l1 * q1.sin() + l2 * (q1 + q2).sin()));
            let q2_exact = -(m2 * g * l2 * (q1 + q2).sin());
            assert!(
                (tau[0] - q1_exact).abs() < 1e-12,
                "{} vs {q1_exact}",
                tau[0]
            );
            assert!(
                (tau[1] - q2_exact).abs() < 1e-12,
                "{} vs {q2_exact}",
                tau[1]
            );
        }
    }

    #[test]
    fn a_point_force_equals_gravity_of_a_point_mass_and_the_com_is_mass_weighted() {
        let model = pendulum();
        let tree = build_tree(&model).unwrap();
        let q = [0.5, -0.2];
        let poses = tree.poses(&q);
        let partials = tree.pose_partials(&q, &poses);
        // A 9.81 N downward force at the lower tip is the lower body's weight.
        let f = point_force_generalised(
            &partials,
            &PointForce {
                body: 2,
                point: DVec3::new(0.0, -0.3, 0.0),
                force: DVec3::new(0.0, -9.81, 0.0),
            },
        );
        let mut lower_only = model.clone();
        lower_only.bodies[0].mass = 0.0;
        let g = gravity_generalised(&lower_only, &partials, DVec3::new(0.0, -9.81, 0.0));
        for k in 0..2 {
            assert!((f[k] - g[k]).abs() < 1e-14);
        }
        let (m, c) = whole_body_com(&model, &poses);
        let tip1 = poses[1].transform_point3(DVec3::new(0.0, -0.4, 0.0));
        let tip2 = poses[2].transform_point3(DVec3::new(0.0, -0.3, 0.0));
        assert_eq!(m, 3.0);
        assert!((c - (tip1 * 2.0 + tip2) / 3.0).length() < 1e-15);
    }

    #[test]
    fn generalised_forces_match_finite_differences_of_virtual_work() {
        // Q_k = F · ∂p/∂q_k: compare with a central difference of F·p(q) on a 3-D chain.
        let model = pendulum();
        let tree = build_tree(&model).unwrap();
        let q = [0.8, 1.1];
        let load = PointForce {
            body: 2,
            point: DVec3::new(0.1, -0.25, 0.05),
            force: DVec3::new(3.0, 40.0, -2.0),
        };
        let poses = tree.poses(&q);
        let f = point_force_generalised(&tree.pose_partials(&q, &poses), &load);
        let h = 1e-6;
        for k in 0..2 {
            let mut qp = q;
            let mut qm = q;
            qp[k] += h;
            qm[k] -= h;
            let wp = load
                .force
                .dot(tree.poses(&qp)[2].transform_point3(load.point));
            let wm = load
                .force
                .dot(tree.poses(&qm)[2].transform_point3(load.point));
            assert!((f[k] - (wp - wm) / (2.0 * h)).abs() < 1e-7);
        }
    }
}
