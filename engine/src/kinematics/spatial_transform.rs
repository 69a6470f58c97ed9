//! OpenSim's `SpatialTransform` (Simbody `MobilizedBody::FunctionBased`): three rotations about given
//! axes followed by three translations along given parent-frame axes, each a function of
//! coordinates. R_FM = R(s1, a1)·R(s2, a2)·R(s3, a3), p_FM = s4·t1 + s5·t2 + s6·t3
//! (docs/algorithms.md §A1). Rotations in radians, translations in metres.

use glam::{DAffine3, DMat3, DVec3};
use serde::{Deserialize, Serialize};

use super::functions::CoordinateFunction;
use super::rotation::{rotation_about, skew};

/// One term f(q_c) of a transform axis: coordinate index (into the model's coordinate list) and
/// the function applied to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisTerm {
    /// Index of the coordinate q_c in the coordinate vector the transform is evaluated with.
    pub coordinate: usize,
    /// f, giving the axis value (rad or m) from q_c (rad or m).
    pub function: CoordinateFunction,
}

/// One of the six axes of a spatial transform: a unit direction and the value
/// s = Σ_terms f(q_c) (zero when there are no terms).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransformAxis {
    /// Unit direction: for a rotation, in the frame left by the preceding rotations (the first
    /// in F); for a translation, in F.
    pub axis: DVec3,
    /// Terms whose sum is the axis value s (rad for rotations, m for translations).
    pub terms: Vec<AxisTerm>,
}

impl TransformAxis {
    /// An axis that never moves.
    pub fn fixed(axis: DVec3) -> TransformAxis {
        TransformAxis {
            axis,
            terms: Vec::new(),
        }
    }

    /// An axis driven by coordinate `coordinate` through the identity function.
    pub fn driven(axis: DVec3, coordinate: usize) -> TransformAxis {
        TransformAxis {
            axis,
            terms: vec![AxisTerm {
                coordinate,
                function: CoordinateFunction::identity(),
            }],
        }
    }

    /// Value s(q).
    pub fn value(&self, q: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|t| t.function.value(q[t.coordinate]))
            .sum()
    }

    /// ∂s/∂q_k.
    pub fn partial(&self, q: &[f64], k: usize) -> f64 {
        self.terms
            .iter()
            .filter(|t| t.coordinate == k)
            .map(|t| t.function.value_and_slope(q[t.coordinate]).1)
            .sum()
    }
}

/// Derivative of an affine transform x ↦ M·x + t with respect to one scalar:
/// x ↦ dM·x + dt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineDerivative {
    /// dM, the derivative of the linear part.
    pub matrix: DMat3,
    /// dt, the derivative of the translation (m per unit of the scalar).
    pub translation: DVec3,
}

impl AffineDerivative {
    /// The derivative of a transform that does not depend on the scalar.
    pub const ZERO: AffineDerivative = AffineDerivative {
        matrix: DMat3::ZERO,
        translation: DVec3::ZERO,
    };

    /// Derivative of a point fixed in the transformed frame: dM·p + dt.
    pub fn apply_point(&self, p: DVec3) -> DVec3 {
        self.matrix * p + self.translation
    }

    /// Product rule d(A·B) = dA·B + A·dB for affine transforms.
    pub fn product(
        a: &DAffine3,
        da: &AffineDerivative,
        b: &DAffine3,
        db: &AffineDerivative,
    ) -> AffineDerivative {
        AffineDerivative {
            matrix: da.matrix * b.matrix3 + a.matrix3 * db.matrix,
            translation: da.matrix * b.translation + a.matrix3 * db.translation + da.translation,
        }
    }
}

/// The six transform axes of a joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpatialTransform {
    /// Rotation axes 1–3, applied in order: R_FM = R(s1, a1)·R(s2, a2)·R(s3, a3).
    pub rotations: [TransformAxis; 3],
    /// Translation axes 4–6: p_FM = s4·t1 + s5·t2 + s6·t3, in F.
    pub translations: [TransformAxis; 3],
}

impl SpatialTransform {
    /// A transform that never moves (weld).
    pub fn weld() -> SpatialTransform {
        SpatialTransform {
            rotations: [
                TransformAxis::fixed(DVec3::X),
                TransformAxis::fixed(DVec3::Y),
                TransformAxis::fixed(DVec3::Z),
            ],
            translations: [
                TransformAxis::fixed(DVec3::X),
                TransformAxis::fixed(DVec3::Y),
                TransformAxis::fixed(DVec3::Z),
            ],
        }
    }

    /// Coordinates (indices) this transform depends on, sorted and unique.
    pub fn coordinates(&self) -> Vec<usize> {
        let mut c: Vec<usize> = self
            .rotations
            .iter()
            .chain(self.translations.iter())
            .flat_map(|a| a.terms.iter().map(|t| t.coordinate))
            .collect();
        c.sort_unstable();
        c.dedup();
        c
    }

    /// Pose X_FM of the child (mobilised) frame M in the parent frame F.
    pub fn pose(&self, q: &[f64]) -> DAffine3 {
        self.pose_with(&self.rotations(q), q)
    }

    /// [`SpatialTransform::pose`] given the rotation factors of [`SpatialTransform::rotations`]
    /// at the same `q`.
    pub fn pose_with(&self, rotations: &[DMat3; 3], q: &[f64]) -> DAffine3 {
        let r = rotations.iter().fold(DMat3::IDENTITY, |acc, m| acc * *m);
        let p = self
            .translations
            .iter()
            .fold(DVec3::ZERO, |acc, a| acc + a.value(q) * a.axis);
        DAffine3 {
            matrix3: r,
            translation: p,
        }
    }

    /// The three rotation factors R(s_i, a_i) at `q` (the rotation of [`SpatialTransform::pose`]
    /// is their product).
    pub fn rotations(&self, q: &[f64]) -> [DMat3; 3] {
        self.rotations
            .each_ref()
            .map(|a| rotation_about(a.axis, a.value(q)))
    }

    /// ∂X_FM/∂q_k (analytic: dR(s,a)/ds = `[a]×`·R(s,a), chained through the three rotations).
    pub fn partial(&self, q: &[f64], k: usize) -> AffineDerivative {
        self.partial_with(&self.rotations(q), q, k)
    }

    /// [`SpatialTransform::partial`] given the rotation factors `rot` of
    /// [`SpatialTransform::rotations`] at the same `q` (computed once for all coordinates).
    pub fn partial_with(&self, rot: &[DMat3; 3], q: &[f64], k: usize) -> AffineDerivative {
        let mut dr = DMat3::ZERO;
        for (i, a) in self.rotations.iter().enumerate() {
            let ds = a.partial(q, k);
            if ds == 0.0 {
                continue;
            }
            let mut term = DMat3::IDENTITY;
            for (j, rj) in rot.iter().enumerate() {
                term *= if i == j { skew(a.axis) * *rj * ds } else { *rj };
            }
            dr += term;
        }
        let dp = self
            .translations
            .iter()
            .fold(DVec3::ZERO, |acc, a| acc + a.partial(q, k) * a.axis);
        AffineDerivative {
            matrix: dr,
            translation: dp,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::functions::SimmSpline;
    use crate::kinematics::rotation::jcs_rotation;

    fn jcs() -> SpatialTransform {
        SpatialTransform {
            rotations: [
                TransformAxis::driven(DVec3::Z, 0),
                TransformAxis::driven(DVec3::Y, 1),
                TransformAxis::driven(DVec3::X, 2),
            ],
            translations: [
                TransformAxis::fixed(DVec3::X),
                TransformAxis::fixed(DVec3::Y),
                TransformAxis::fixed(DVec3::Z),
            ],
        }
    }

    #[test]
    fn custom_joint_rotation_is_r1_r2_r3() {
        let q = [0.3, -0.2, 0.5];
        let x = jcs().pose(&q);
        let r = jcs_rotation(0.3, -0.2, 0.5);
        assert!(
            (x.matrix3 - r)
                .to_cols_array()
                .iter()
                .all(|v| v.abs() < 1e-15)
        );
    }

    /// docs/algorithms.md §A1 [RUN] (`oracles/cj_test.osim`): a SimmSpline x-translation of flexion
    /// (x = [−1,0,1,2], y = [−0.01,0,0.02,0.01]) at q1 = 0.3 moves the child by 0.00677 m along the
    /// parent frame's x axis, whatever the rotation.
    #[test]
    fn simm_spline_translation_is_along_parent_axis() {
        let mut t = jcs();
        t.translations[0] = TransformAxis {
            axis: DVec3::X,
            terms: vec![AxisTerm {
                coordinate: 0,
                function: CoordinateFunction::SimmSpline(
                    SimmSpline::new(vec![-1.0, 0.0, 1.0, 2.0], vec![-0.01, 0.0, 0.02, 0.01])
                        .unwrap(),
                ),
            }],
        };
        let x = t.pose(&[0.3, -0.2, 0.5]);
        assert!(
            (x.translation.x - 0.00677).abs() < 5e-6,
            "x = {}",
            x.translation.x
        );
        assert_eq!(x.translation.y, 0.0);
        assert_eq!(x.translation.z, 0.0);
    }

    #[test]
    fn analytic_partials_match_central_differences() {
        let mut t = jcs();
        t.translations[1] = TransformAxis {
            axis: DVec3::new(0.0, 0.6, 0.8),
            terms: vec![AxisTerm {
                coordinate: 1,
                function: CoordinateFunction::Polynomial(vec![0.1, 0.2, 0.0]),
            }],
        };
        let q = [0.4, -0.7, 1.1];
        for k in 0..3 {
            let d = t.partial(&q, k);
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let (xp, xm) = (t.pose(&qp), t.pose(&qm));
            let dm = (xp.matrix3 - xm.matrix3) * (0.5 / h);
            let dt = (xp.translation - xm.translation) * (0.5 / h);
            assert!(
                (dm - d.matrix)
                    .to_cols_array()
                    .iter()
                    .all(|v| v.abs() < 1e-8),
                "coordinate {k}"
            );
            assert!((dt - d.translation).length() < 1e-8);
        }
    }
}
