//! The single-stance posture solver: turn one coordinate (usually hip flexion) until the ground
//! reaction force point lies directly under the whole-body centre of mass in the sagittal plane
//! (Bishop et al. 2021, "Simulation": the GRF acts under the COM so the residual actuators on the
//! pelvis carry almost nothing).
//!
//! Solved as a 1-D root of f(θ) = x_grf(θ) − x_com(θ) (m, along the ground frame's cranial axis
//! x) by bracketing the coordinate's range on a grid and bisecting to 1e-12 rad. Optionally a
//! second coordinate (usually hip abduction) puts the GRF point on the body midline ("digit III
//! close to the body midline", Bishop et al. 2021): the root of the lateral offset of the GRF
//! point from the pelvis's midsagittal plane, solved alternately with the first.

use glam::DVec3;
use thiserror::Error;

use super::whole_body_com;
use crate::kinematics::forward::KinematicTree;
use crate::model::Model;

/// Why the balance could not be found.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BalanceError {
    /// The coordinate to turn does not exist.
    #[error("balance: unknown coordinate '{0}'; name one of the model's coordinates")]
    UnknownCoordinate(String),
    /// No value in the coordinate's range puts the GRF point under the COM.
    #[error(
        "balance: turning '{coordinate}' over its range [{lo:.4}, {hi:.4}] never puts the GRF point under the COM (horizontal offset GRF − COM from {f_lo:.4} m to {f_hi:.4} m); change the other joint angles of the posture or widen the range"
    )]
    NoRoot {
        /// Coordinate name.
        coordinate: String,
        /// Range searched (rad or m).
        lo: f64,
        /// Range searched (rad or m).
        hi: f64,
        /// Offset at the ends (m).
        f_lo: f64,
        /// Offset at the ends (m).
        f_hi: f64,
    },
    /// No value in the coordinate's range puts the GRF point on the body midline.
    #[error(
        "midline: turning '{coordinate}' over its range [{lo:.4}, {hi:.4}] never puts the GRF point on the body midline (lateral offset from {f_lo:.4} m to {f_hi:.4} m); change the other joint angles of the posture or widen the range"
    )]
    NoMidline {
        /// Coordinate name.
        coordinate: String,
        /// Range searched (rad or m).
        lo: f64,
        /// Range searched (rad or m).
        hi: f64,
        /// Lateral offset at the ends (m).
        f_lo: f64,
        /// Lateral offset at the ends (m).
        f_hi: f64,
    },
}

/// Result of [`balance_posture`].
#[derive(Debug, Clone, PartialEq)]
pub struct Balanced {
    /// The coordinates with the balancing coordinate set (rad or m).
    pub q: Vec<f64>,
    /// The balancing coordinate's value (rad or m).
    pub value: f64,
    /// Remaining horizontal offset GRF point − COM (m).
    pub offset: f64,
}

/// Horizontal (x) offset of the GRF point from the whole-body COM at `q` (m).
pub fn grf_com_offset(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    grf_body: usize,
    grf_point: DVec3,
) -> f64 {
    let poses = tree.poses(q);
    let (_, com) = whole_body_com(model, &poses);
    poses[grf_body].transform_point3(grf_point).x - com.x
}

/// Lateral offset of the GRF point from the midsagittal plane of tree body `midline_body` at
/// `q` (m): (p_grf − o) · z, with o the body's origin and z its lateral (+z) axis in ground.
pub fn grf_midline_offset(
    tree: &KinematicTree,
    q: &[f64],
    grf_body: usize,
    grf_point: DVec3,
    midline_body: usize,
) -> f64 {
    let poses = tree.poses(q);
    let p = poses[grf_body].transform_point3(grf_point);
    let frame = poses[midline_body];
    (p - frame.translation).dot(frame.matrix3.z_axis.normalize_or_zero())
}

/// Sets coordinate `coordinate` of `q` so that the GRF point (`grf_point` on tree body
/// `grf_body`) is under the whole-body COM. The root closest to the coordinate's current value is
/// returned when several exist.
pub fn balance_posture(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    coordinate: &str,
    grf_body: usize,
    grf_point: DVec3,
) -> Result<Balanced, BalanceError> {
    solve_coordinate(model, q, coordinate, Target::UnderCom, |q| {
        grf_com_offset(model, tree, q, grf_body, grf_point)
    })
}

/// Sets coordinate `coordinate` of `q` (usually hip abduction) so that the GRF point lies
/// `lateral` metres (along the body's +z) from the midsagittal plane of tree body `midline_body`
/// (usually the pelvis); `lateral` = 0 is Bishop et al. 2021's "digit III close to the body
/// midline". The root closest to the current value is returned; `offset` is the remaining
/// lateral offset − `lateral` (m).
#[allow(clippy::too_many_arguments)]
pub fn midline_posture(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    coordinate: &str,
    grf_body: usize,
    grf_point: DVec3,
    midline_body: usize,
    lateral: f64,
) -> Result<Balanced, BalanceError> {
    solve_coordinate(model, q, coordinate, Target::Midline, |q| {
        grf_midline_offset(tree, q, grf_body, grf_point, midline_body) - lateral
    })
}

/// Both conditions at once: `balance` puts the GRF point under the COM (sagittal) and `midline`
/// puts it `lateral` metres from the midsagittal plane of `midline_body` ([`midline_posture`]). The two 1-D solves alternate until
/// neither coordinate moves by more than 1e-11 (rad or m); at most 100 rounds, after which the
/// last iterate is returned with its residual offsets (the caller reports them). Returns the
/// coordinates, the two values and the two offsets (m).
#[allow(clippy::too_many_arguments)]
pub fn balance_on_midline(
    model: &Model,
    tree: &KinematicTree,
    q: &[f64],
    balance: &str,
    midline: &str,
    grf_body: usize,
    grf_point: DVec3,
    midline_body: usize,
    lateral: f64,
) -> Result<(Balanced, Balanced), BalanceError> {
    let mut b = balance_posture(model, tree, q, balance, grf_body, grf_point)?;
    let mut m = midline_posture(
        model,
        tree,
        &b.q,
        midline,
        grf_body,
        grf_point,
        midline_body,
        lateral,
    )?;
    for _ in 0..100 {
        let nb = balance_posture(model, tree, &m.q, balance, grf_body, grf_point)?;
        let nm = midline_posture(
            model,
            tree,
            &nb.q,
            midline,
            grf_body,
            grf_point,
            midline_body,
            lateral,
        )?;
        let moved = (nb.value - b.value).abs().max((nm.value - m.value).abs());
        b = nb;
        m = nm;
        if moved < 1e-11 {
            break;
        }
    }
    b.q = m.q.clone();
    b.offset = grf_com_offset(model, tree, &b.q, grf_body, grf_point);
    Ok((b, m))
}

/// What a 1-D posture solve aims at (for its error message).
#[derive(Clone, Copy)]
enum Target {
    UnderCom,
    Midline,
}

/// Root of `f` (m) over the range of coordinate `coordinate`: a 360-interval grid brackets the
/// sign changes, the bracket whose midpoint is nearest the current value is bisected to 1e-12.
fn solve_coordinate(
    model: &Model,
    q: &[f64],
    coordinate: &str,
    target: Target,
    f: impl Fn(&[f64]) -> f64,
) -> Result<Balanced, BalanceError> {
    let k = model
        .coordinate_index(coordinate)
        .ok_or_else(|| BalanceError::UnknownCoordinate(coordinate.to_string()))?;
    let [lo, hi] = model.coordinates[k].range;
    let mut q = q.to_vec();
    let start = q[k];
    let f = |x: f64, q: &mut Vec<f64>| {
        q[k] = x;
        f(q)
    };
    const STEPS: usize = 360;
    let mut best: Option<(f64, f64)> = None; // (lo, hi) bracket closest to start
    let mut prev = (lo, f(lo, &mut q));
    let (f_lo, mut f_hi) = (prev.1, prev.1);
    for i in 1..=STEPS {
        let x = lo + (hi - lo) * i as f64 / STEPS as f64;
        let fx = f(x, &mut q);
        f_hi = fx;
        if prev.1 == 0.0 || prev.1.signum() != fx.signum() {
            let mid = 0.5 * (prev.0 + x);
            let closer =
                best.is_none_or(|(a, b)| (mid - start).abs() < (0.5 * (a + b) - start).abs());
            if closer {
                best = Some((prev.0, x));
            }
        }
        prev = (x, fx);
    }
    let Some((mut a, mut b)) = best else {
        let coordinate = coordinate.to_string();
        return Err(match target {
            Target::UnderCom => BalanceError::NoRoot {
                coordinate,
                lo,
                hi,
                f_lo,
                f_hi,
            },
            Target::Midline => BalanceError::NoMidline {
                coordinate,
                lo,
                hi,
                f_lo,
                f_hi,
            },
        });
    };
    let mut fa = f(a, &mut q);
    while b - a > 1e-12 {
        let m = 0.5 * (a + b);
        let fm = f(m, &mut q);
        if fm == 0.0 {
            a = m;
            b = m;
            break;
        }
        if fm.signum() == fa.signum() {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    let value = 0.5 * (a + b);
    let offset = f(value, &mut q);
    Ok(Balanced { q, value, offset })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::validate::build_tree;
    use crate::scene::load_scene_source;
    use std::path::Path;

    /// An inverted two-mass "animal": a trunk (5 kg) on a leg (1 kg) pinned to the ground at the
    /// foot. Balanced when the combined COM is over the foot: the closed form is sin q = 0 for a
    /// straight trunk with its COM on the leg axis, and tan q = −d/l for a trunk COM offset d
    /// cranially at height l above the pin.
    #[test]
    fn balance_puts_the_com_over_the_contact_point() {
        let text = r#"
            body("leg", #{ mass: 1.0, com: [0.0, 0.5, 0.0] });
            body("trunk", #{ mass: 5.0, com: [0.3, 0.0, 0.0] });
            joint("ankle", #{ type: "pin", parent: "ground", child: "leg",
                coordinates: [#{ name: "lean", range_deg: [-80.0, 80.0], default_deg: 10.0 }] });
            joint("hip", #{ type: "weld", parent: "leg", child: "trunk",
                parent_frame: #{ translation: [0.0, 1.0, 0.0] } });
        "#;
        let model = load_scene_source(Path::new("b.rhai"), Path::new("/none"), text)
            .unwrap()
            .model;
        let tree = build_tree(&model).unwrap();
        let q = model.default_coordinates();
        let b = balance_posture(&model, &tree, &q, "lean", 1, DVec3::ZERO).unwrap();
        // COM in the leg frame: (5·0.3, 1·0.5 + 5·1.0)/6 = (0.25, 0.91667); it is over the pin
        // when the rotated x is 0: 0.25 cos q − 0.91667 sin q = 0.
        let exact = (0.25f64 / (5.5 / 6.0)).atan();
        assert!((b.value - exact).abs() < 1e-10, "{} vs {exact}", b.value);
        assert!(b.offset.abs() < 1e-10);
        let e = balance_posture(&model, &tree, &q, "nope", 1, DVec3::ZERO).unwrap_err();
        assert!(matches!(e, BalanceError::UnknownCoordinate(_)));
        // A ground-fixed point 5 m ahead of the pin can never be under the COM.
        let far = balance_posture(&model, &tree, &q, "lean", 0, DVec3::new(5.0, 0.0, 0.0));
        assert!(matches!(far, Err(BalanceError::NoRoot { .. })), "{far:?}");
    }

    /// A leg of length 1 hanging from a hip 0.1 m lateral of the pelvis midline, abducted about
    /// the pelvis's cranial (x) axis: the foot is on the midline when sin θ = 0.1 (closed form),
    /// and 0.05 m lateral of it when sin θ = 0.05.
    #[test]
    fn midline_puts_the_foot_on_the_body_midline() {
        let text = r#"
            body("pelvis", #{ mass: 1.0 });
            body("leg", #{ mass: 1.0, com: [0.0, -0.5, 0.0] });
            joint("root", #{ type: "weld", parent: "ground", child: "pelvis",
                parent_frame: #{ translation: [0.0, 1.0, 0.0] } });
            joint("hip", #{ type: "pin", parent: "pelvis", child: "leg",
                parent_frame: #{ translation: [0.0, 0.0, 0.1], orientation_deg: [0.0, 90.0, 0.0] },
                child_frame: #{ orientation_deg: [0.0, 90.0, 0.0] },
                coordinates: [#{ name: "abd", range_deg: [-60.0, 60.0], default_deg: 0.0 }] });
        "#;
        let model = load_scene_source(Path::new("m.rhai"), Path::new("/none"), text)
            .unwrap()
            .model;
        let tree = build_tree(&model).unwrap();
        let q = model.default_coordinates();
        let foot = DVec3::new(0.0, -1.0, 0.0);
        for (lateral, sin) in [(0.0, 0.1f64), (0.05, 0.05)] {
            let m = midline_posture(&model, &tree, &q, "abd", 2, foot, 1, lateral).unwrap();
            assert!((m.value.abs() - sin.asin()).abs() < 1e-10, "{}", m.value);
            let off = grf_midline_offset(&tree, &m.q, 2, foot, 1);
            assert!((off - lateral).abs() < 1e-10, "{off}");
        }
        // The foot cannot reach 2 m lateral of the midline.
        let e = midline_posture(&model, &tree, &q, "abd", 2, foot, 1, 2.0).unwrap_err();
        assert!(matches!(e, BalanceError::NoMidline { .. }), "{e:?}");
        assert!(e.to_string().contains("body midline"));
    }
}
