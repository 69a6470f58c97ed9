//! A body's MJCF joints as engine joints: the joint as read ([`MjJoint`]), the runs one engine
//! joint carries exactly (slides, then up to three hinges about one anchor; a ball or free joint
//! alone), the coordinates they add, and body-fixed X-Y-Z angles of MuJoCo orientations (robust
//! at gimbal lock) for the engine's offset frames.

use glam::{DMat3, DQuat, DVec3};
use paleomech_engine::kinematics::{body_fixed_xyz, body_fixed_xyz_angles};
use paleomech_engine::model::{Coordinate, CoordinateKind, Model, Offset};

/// One MJCF joint as read, in SI units.
#[derive(Debug, Clone)]
pub struct MjJoint {
    /// Joint name (`<body>_joint<k>` when unnamed).
    pub name: String,
    /// `hinge`, `slide`, `ball` or `free`.
    pub kind: &'static str,
    /// Anchor in the body frame, m.
    pub pos: DVec3,
    /// Unit axis in the body frame.
    pub axis: DVec3,
    /// `ref` (MuJoCo's `qpos0` of a hinge or slide), rad or m.
    pub reference: f64,
    /// The range (rad or m) when the joint is limited.
    pub range: Option<[f64; 2]>,
}

/// The rotation as body-fixed X-Y-Z angles (rad), robust at gimbal lock (|R₁₃| = 1).
pub fn xyz_angles(q: DQuat) -> DVec3 {
    let r = DMat3::from_quat(q);
    let a = body_fixed_xyz_angles(r);
    if (body_fixed_xyz(a) - r)
        .abs()
        .to_cols_array()
        .iter()
        .all(|e| *e < 1e-13)
    {
        return a;
    }
    // Gimbal lock: R = Ry(±π/2)·Rz(c) with the x angle taken as 0; row 2 of R is (sin c, cos c, 0).
    let b = std::f64::consts::FRAC_PI_2.copysign(r.col(2).x);
    DVec3::new(0.0, b, r.col(0).y.atan2(r.col(1).y))
}

/// An offset frame at `pos` with orientation `q`.
pub fn offset(pos: DVec3, q: DQuat) -> Offset {
    Offset {
        translation: pos,
        orientation_xyz: xyz_angles(q),
    }
}

/// Adds coordinate `name` to the model and to the run's `names`; returns its local index. An
/// unlimited joint gets a range of ±π rad or ±1 m about its default, not clamped.
pub fn add_coordinate(
    model: &mut Model,
    names: &mut Vec<String>,
    name: String,
    kind: CoordinateKind,
    default: f64,
    range: Option<[f64; 2]>,
) -> usize {
    let pi = std::f64::consts::PI;
    let (range, clamped) = match (range, kind) {
        (Some(r), _) => (r, true),
        (None, CoordinateKind::Rotational) => ([default - pi, default + pi], false),
        (None, CoordinateKind::Translational) => ([default - 1.0, default + 1.0], false),
    };
    model.coordinates.push(Coordinate {
        name: name.clone(),
        kind,
        default,
        range,
        locked: false,
        clamped,
        declared_at: None,
    });
    names.push(name);
    names.len() - 1
}

/// Splits a body's joints into runs that one engine joint carries: slides, then up to three
/// hinges about one anchor; a ball or free joint is a run of its own.
pub fn runs(joints: &[MjJoint]) -> Vec<Vec<MjJoint>> {
    let mut out: Vec<Vec<MjJoint>> = Vec::new();
    let mut cur: Vec<MjJoint> = Vec::new();
    let count = |v: &[MjJoint], k: &str| v.iter().filter(|j| j.kind == k).count();
    for j in joints {
        let fits = match j.kind {
            "slide" => {
                count(&cur, "hinge") == 0
                    && count(&cur, "slide") < 3
                    && count(&cur, "ball") + count(&cur, "free") == 0
            }
            "hinge" => {
                count(&cur, "hinge") < 3
                    && count(&cur, "ball") + count(&cur, "free") == 0
                    && cur
                        .iter()
                        .filter(|c| c.kind == "hinge")
                        .all(|c| (c.pos - j.pos).length() == 0.0)
            }
            _ => cur.is_empty(),
        };
        if !fits && !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
        cur.push(j.clone());
        if j.kind == "ball" || j.kind == "free" {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}
