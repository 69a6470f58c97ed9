//! Cylinder fit to articular surfaces (knee and ankle condyles, flexion axes): Eberly's
//! least-squares method ("Least Squares Fitting of Data by Linear or Quadratic Structures",
//! §cylinders) — for each candidate axis direction W the best centre and radius are closed-form,
//! so W is found by a search over the hemisphere of directions followed by a local pattern
//! search — then a geometric Levenberg–Marquardt refinement of Σ(dist(p, axis) − r)².

use glam::{DMat3, DVec3};
use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3, Vector6};

use super::least_squares::{
    FitError, canonical_sign, centroid, check_points, levenberg_marquardt, perpendicular_basis,
    sigma_at,
};

/// A fitted (finite) cylinder. Lengths in the unit of the input points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderFit {
    /// Point on the axis at the middle of the points' extent along the axis.
    pub centre: DVec3,
    /// Unit axis direction; its component of largest magnitude is positive (flip it with an ACS
    /// sign rule, e.g. "points laterally").
    pub axis: DVec3,
    /// Radius.
    pub radius: f64,
    /// Extent of the points along the axis.
    pub height: f64,
    /// Root-mean-square geometric residual (distance from the axis minus radius).
    pub rms: f64,
    /// Number of points.
    pub n_points: usize,
    /// Standard uncertainty of the axis position in the two directions perpendicular to the axis
    /// (`perpendicular[0]`, `perpendicular[1]`).
    pub centre_sigma: [f64; 2],
    /// Standard uncertainty (radians) of the axis tilt towards the two perpendicular directions.
    pub axis_sigma: [f64; 2],
    /// Standard uncertainty of the radius.
    pub radius_sigma: f64,
    /// The two unit directions perpendicular to `axis` to which `centre_sigma` and `axis_sigma`
    /// refer; (`perpendicular[0]`, `perpendicular[1]`, axis) is right-handed.
    pub perpendicular: [DVec3; 2],
}

/// Eberly's precomputed moments of centred points.
struct Moments {
    mu: Vector6<f64>,
    f0: Matrix3<f64>,
    f1: Matrix3x6<f64>,
    f2: Matrix6<f64>,
}

fn products(x: DVec3) -> Vector6<f64> {
    Vector6::new(
        x.x * x.x,
        2.0 * x.x * x.y,
        2.0 * x.x * x.z,
        x.y * x.y,
        2.0 * x.y * x.z,
        x.z * x.z,
    )
}

impl Moments {
    fn new(centred: &[DVec3]) -> Moments {
        let n = centred.len() as f64;
        let mut mu = Vector6::zeros();
        for x in centred {
            mu += products(*x);
        }
        mu /= n;
        let mut f0 = Matrix3::zeros();
        let mut f1 = Matrix3x6::zeros();
        let mut f2 = Matrix6::zeros();
        for x in centred {
            let v = Vector3::new(x.x, x.y, x.z);
            let d = products(*x) - mu;
            f0 += v * v.transpose();
            f1 += v * d.transpose();
            f2 += d * d.transpose();
        }
        Moments {
            mu,
            f0: f0 / n,
            f1: f1 / n,
            f2: f2 / n,
        }
    }

    /// Mean squared algebraic error for axis direction `w`, the centre offset (⊥ w, relative to
    /// the centroid) and r².
    fn evaluate(&self, w: DVec3) -> (f64, DVec3, f64) {
        let wv = Vector3::new(w.x, w.y, w.z);
        let p = Matrix3::identity() - wv * wv.transpose();
        let s = Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0);
        let a = p * self.f0 * p;
        let a_hat = -(s * a * s);
        let t = (a_hat * a).trace();
        if t.is_nan() || t == 0.0 {
            return (f64::INFINITY, DVec3::ZERO, 0.0);
        }
        let q = a_hat / t;
        let pv = Vector6::new(
            p[(0, 0)],
            p[(0, 1)],
            p[(0, 2)],
            p[(1, 1)],
            p[(1, 2)],
            p[(2, 2)],
        );
        let alpha = self.f1 * pv;
        let beta = q * alpha;
        let err = (pv.transpose() * self.f2 * pv)[0] - 4.0 * alpha.dot(&beta)
            + 4.0 * (beta.transpose() * self.f0 * beta)[0];
        let r2 = pv.dot(&self.mu) + beta.dot(&beta);
        (err, DVec3::new(beta[0], beta[1], beta[2]), r2)
    }
}

/// Residual d − r of point `p` for the cylinder with axis normalize(w + a·u0 + b·v0) through
/// c0 + s·u0 + t·v0, x = (s, t, a, b, r), and its analytic gradient: with D = p − c,
/// q = D − (D·w)w, d = |q|: ∂d/∂c = −q/d, ∂d/∂w = −(D·w) q/d, ∂w/∂a = (u0 − (u0·w)w)/|w0 + a u0 + b v0|.
fn cylinder_residual(
    p: DVec3,
    (w, u0, v0, c0): (DVec3, DVec3, DVec3, DVec3),
    x: &[f64; 5],
) -> (f64, [f64; 5]) {
    let raw = w + u0 * x[2] + v0 * x[3];
    let len = raw.length();
    let (ww, cc) = (raw / len, c0 + u0 * x[0] + v0 * x[1]);
    let d_vec = p - cc;
    let along = d_vec.dot(ww);
    let q = d_vec - ww * along;
    let d = q.length();
    if d == 0.0 {
        return (-x[4], [0.0, 0.0, 0.0, 0.0, -1.0]);
    }
    let qn = q / d;
    (
        d - x[4],
        [
            -qn.dot(u0),
            -qn.dot(v0),
            -along * qn.dot(u0 - ww * u0.dot(ww)) / len,
            -along * qn.dot(v0 - ww * v0.dot(ww)) / len,
            -1.0,
        ],
    )
}

/// Fits a cylinder to ≥ 6 points of a (partial) cylindrical surface; an arc of 60–90° of the
/// circumference is enough when the noise is small relative to the radius. `FitError::Degenerate`
/// when the points are coplanar/collinear or do not determine an axis.
pub fn fit_cylinder(points: &[DVec3]) -> Result<CylinderFit, FitError> {
    check_points(points, 6, "cylinder")?;
    let m = centroid(points);
    let centred: Vec<DVec3> = points.iter().map(|p| *p - m).collect();
    let moments = Moments::new(&centred);
    let scale = centred.iter().map(|p| p.length()).fold(0.0, f64::max);
    if scale.is_nan() || scale <= 0.0 {
        return Err(FitError::Degenerate(
            "cylinder fit: all points coincide".into(),
        ));
    }
    // 1. hemisphere search: θ ∈ [0, π/2], φ ∈ [0, 2π)
    let (nt, np) = (48usize, 96usize);
    let dir = |th: f64, ph: f64| DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
    let mut best = (f64::INFINITY, DVec3::Z);
    for i in 0..=nt {
        let th = std::f64::consts::FRAC_PI_2 * i as f64 / nt as f64;
        let nphi = if i == 0 { 1 } else { np };
        for j in 0..nphi {
            let w = dir(th, std::f64::consts::TAU * j as f64 / np as f64);
            let e = moments.evaluate(w).0;
            if e < best.0 {
                best = (e, w);
            }
        }
    }
    if !best.0.is_finite() {
        return Err(FitError::Degenerate(
            "cylinder fit: no axis direction gives a finite error; the points are collinear".into(),
        ));
    }
    // 2. local pattern search on the tangent plane of the best direction
    let mut w = best.1;
    let mut err = best.0;
    let mut step = std::f64::consts::FRAC_PI_2 / nt as f64;
    while step > 1e-11 {
        let (u, v) = perpendicular_basis(w);
        let mut improved = false;
        for (a, b) in [
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (0.7, 0.7),
            (-0.7, 0.7),
            (0.7, -0.7),
            (-0.7, -0.7),
        ] {
            let cand = (w + (u * a + v * b) * step).normalize();
            let e = moments.evaluate(cand).0;
            if e < err {
                err = e;
                w = cand;
                improved = true;
                break;
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    let (_, c_off, r2) = moments.evaluate(w);
    if r2.is_nan() || r2 <= 0.0 {
        return Err(FitError::Degenerate(format!(
            "cylinder fit: non-positive squared radius {r2}; the points are not on a cylinder"
        )));
    }
    // 3. geometric refinement, parameters (s, t, a, b, r) around the algebraic solution
    let (u0, v0) = perpendicular_basis(w);
    let c0 = c_off; // relative to the centroid
    let model = |x: &[f64; 5]| -> (DVec3, DVec3) {
        (
            (w + u0 * x[2] + v0 * x[3]).normalize(),
            c0 + u0 * x[0] + v0 * x[1],
        )
    };
    let frame = (w, u0, v0, c0);
    let residual = |i: usize, x: &[f64; 5]| cylinder_residual(centred[i], frame, x);
    let out = levenberg_marquardt(points.len(), [0.0, 0.0, 0.0, 0.0, r2.sqrt()], 100, residual)?;
    let x = out.params;
    let (wf, cf) = model(&x);
    let radius = x[4].abs();
    let axis = canonical_sign(wf);
    // uncertainties about the final axis: re-parametrise around it (x = 0 there)
    let (uf, vf) = perpendicular_basis(axis);
    let final_frame = (axis, uf, vf, cf);
    let (sigma, ssr) = sigma_at(points.len(), &[0.0, 0.0, 0.0, 0.0, radius], |i, x| {
        cylinder_residual(centred[i], final_frame, x)
    })?;
    let (lo, hi) = centred
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            let t = (*p - cf).dot(axis);
            (lo.min(t), hi.max(t))
        });
    Ok(CylinderFit {
        centre: m + cf + axis * 0.5 * (lo + hi),
        axis,
        radius,
        height: hi - lo,
        rms: (ssr / points.len() as f64).sqrt(),
        n_points: points.len(),
        centre_sigma: [sigma[0], sigma[1]],
        axis_sigma: [sigma[2], sigma[3]],
        radius_sigma: sigma[4],
        perpendicular: [uf, vf],
    })
}

/// The right-handed frame (`perpendicular[0]`, `perpendicular[1]`, axis) of a fit as a rotation
/// matrix (columns), e.g. as the starting frame of a knee ACS.
pub fn cylinder_frame(fit: &CylinderFit) -> DMat3 {
    DMat3::from_cols(fit.perpendicular[0], fit.perpendicular[1], fit.axis)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::least_squares::test_rng::Rng;

    /// A cylinder at a pose: axis = rot.z_axis through c, radius r, length len.
    struct Pose {
        rot: DMat3,
        c: DVec3,
        r: f64,
        len: f64,
    }

    /// n points on an arc of `arc` radians of the cylinder, with Gaussian noise.
    fn arc_points(rng: &mut Rng, pose: &Pose, arc: f64, n: usize, noise: f64) -> Vec<DVec3> {
        let Pose { rot, c, r, len } = *pose;
        let start = rng.range(0.0, std::f64::consts::TAU);
        (0..n)
            .map(|_| {
                let a = start + rng.range(0.0, arc);
                let z = rng.range(-0.5 * len, 0.5 * len);
                c + rot * DVec3::new(r * a.cos(), r * a.sin(), z) + rng.gauss3(noise)
            })
            .collect()
    }

    #[test]
    fn exact_full_cylinder() {
        let mut rng = Rng::new(1);
        let rot = rng.rotation();
        let c = DVec3::new(0.1, 0.2, 0.3);
        let pose = Pose {
            rot,
            c,
            r: 0.01,
            len: 0.04,
        };
        let pts = arc_points(&mut rng, &pose, std::f64::consts::TAU, 500, 0.0);
        let f = fit_cylinder(&pts).unwrap();
        assert!(f.axis.cross(rot.z_axis).length() < 1e-9, "{:?}", f.axis);
        assert!((f.radius - 0.01).abs() < 1e-11);
        assert!(((f.centre - c) - rot.z_axis * (f.centre - c).dot(rot.z_axis)).length() < 1e-11);
        assert!(f.rms < 1e-11 && (f.height - 0.04).abs() < 1e-3);
    }

    #[test]
    fn noisy_partial_cylinders_within_5_sigma() {
        // 90° and 120° arcs, noise 0.5% of the radius, n = 3000, random poses. Tolerance: the
        // axis-perpendicular centre offset, the axis tilt and the radius each within 5 reported σ
        // (combined over the two perpendicular directions, i.e. 5·sqrt(σ₁² + σ₂²)).
        let mut rng = Rng::new(9);
        for trial in 0..12 {
            let rot = rng.rotation();
            let c = rng.gauss3(0.1);
            let r = rng.range(0.005, 0.03);
            let arc = if trial % 2 == 0 {
                std::f64::consts::FRAC_PI_2
            } else {
                2.1
            };
            let noise = 5e-3 * r;
            let len = rng.range(1.0, 3.0) * r;
            let pts = arc_points(&mut rng, &Pose { rot, c, r, len }, arc, 3000, noise);
            let f = fit_cylinder(&pts).unwrap();
            let w = rot.z_axis;
            let tilt = f.axis.cross(w).length().asin();
            let ts = (f.axis_sigma[0].powi(2) + f.axis_sigma[1].powi(2)).sqrt();
            assert!(tilt < 5.0 * ts, "trial {trial}: tilt {tilt} vs σ {ts}");
            let d = f.centre - c;
            let perp = (d - f.axis * d.dot(f.axis)).length();
            let cs = (f.centre_sigma[0].powi(2) + f.centre_sigma[1].powi(2)).sqrt();
            assert!(perp < 5.0 * cs, "trial {trial}: centre {perp} vs σ {cs}");
            assert!(
                (f.radius - r).abs() < 5.0 * f.radius_sigma,
                "trial {trial}: r {} vs {r}",
                f.radius
            );
            assert!(
                (f.rms / noise - 1.0).abs() < 0.1,
                "rms {} noise {noise}",
                f.rms
            );
            let fr = cylinder_frame(&f);
            assert!((fr.determinant() - 1.0).abs() < 1e-12);
            assert!(
                (fr.transpose() * fr - DMat3::IDENTITY)
                    .abs()
                    .to_cols_array()
                    .iter()
                    .all(|e| *e < 1e-12)
            );
        }
    }

    #[test]
    fn analytic_residual_gradient_matches_finite_differences() {
        use crate::geometry::least_squares::numeric_gradient;
        let mut rng = Rng::new(4);
        let w = rng.gauss3(1.0).normalize();
        let (u0, v0) = perpendicular_basis(w);
        let frame = (w, u0, v0, DVec3::new(0.1, 0.2, -0.3));
        for _ in 0..50 {
            let p = rng.gauss3(1.0);
            let x = [
                rng.normal() * 0.1,
                rng.normal() * 0.1,
                rng.normal() * 0.2,
                rng.normal() * 0.2,
                0.5,
            ];
            let (_, g) = cylinder_residual(p, frame, &x);
            let num = numeric_gradient(&x, &[1e-6; 5], |y| cylinder_residual(p, frame, y).0);
            for k in 0..5 {
                assert!(
                    (num[k] - g[k]).abs() < 1e-7,
                    "param {k}: numeric {} analytic {}",
                    num[k],
                    g[k]
                );
            }
        }
    }

    #[test]
    fn degenerate_cylinders_are_errors() {
        let line: Vec<DVec3> = (0..20).map(|i| DVec3::X * i as f64).collect();
        assert!(fit_cylinder(&line).is_err());
        assert!(matches!(
            fit_cylinder(&line[..5]),
            Err(FitError::TooFewPoints { .. })
        ));
        assert!(fit_cylinder(&[DVec3::ONE; 10]).is_err());
    }

    #[test]
    fn ostrich_knee_condyles_vs_model_knee_axis() {
        // Rankin et al. 2016 ostrich, Rankin2016_Ostrich.osim: CustomJoint `knee`, parent frame
        // on R_femur at (0, −0.2338, 0.0543) m, orientation 0, flexion (R_knee_angle) about the
        // frame's z axis. Condyle surface: femur vertices within 30 mm of that centre whose
        // normals lie within 80° of distal (−y). (Choosing the region around the model's own
        // centre makes this a consistency check, not an independent estimate.)
        use crate::geometry::selection::{NormalCone, Region, selected_points, vertices_in_region};
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes/ostrich/model/Geometry/R_femur6.vtp");
        let mesh = crate::geometry::mesh_io::read_mesh(&path).unwrap();
        let knee = DVec3::new(0.0, -0.2338, 0.0543);
        let ids = vertices_in_region(
            &mesh,
            Region::Sphere {
                centre: knee,
                radius: 0.03,
            },
            Some(NormalCone {
                direction: DVec3::NEG_Y,
                max_angle: 80f64.to_radians(),
            }),
        )
        .unwrap();
        let f = fit_cylinder(&selected_points(&mesh, &ids).unwrap()).unwrap();
        let angle = f
            .axis
            .dot(DVec3::Z)
            .abs()
            .clamp(0.0, 1.0)
            .acos()
            .to_degrees();
        let offset = (knee - f.centre).cross(f.axis).length();
        eprintln!(
            "ostrich knee: {} vertices, radius {:.4} m, rms {:.4} m, axis {:?} ({angle:.1}° from the model's z), model centre {:.4} m from the fitted axis",
            f.n_points, f.radius, f.rms, f.axis, offset
        );
        // Found (2026-12): 900 vertices, radius 14.8 mm, rms 3.7 mm, axis 19.1° from the model's
        // knee axis, model knee centre 11.1 mm from the fitted axis. The region also takes in the
        // intercondylar groove and the condyles' differing radii, so the tolerances are loose: a
        // cylinder is a crude primitive for two unequal condyles (the paper fits one per
        // condyle or a sphere pair).
        assert_eq!(f.n_points, 900);
        assert!(angle < 25.0, "axis {angle}° from the model's knee axis");
        assert!(
            offset < 0.015,
            "model knee centre {offset} m from the fitted axis"
        );
        assert!((f.radius - 0.0148).abs() < 2e-3, "radius {}", f.radius);
    }
}
