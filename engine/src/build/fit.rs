//! Primitive fits to articular-surface points, with the record the build report keeps: the
//! parameters, the rms residual, the number of points and each parameter's standard error (the
//! keys of `paleomech fit --json`). The fitting itself is [`crate::geometry`]'s.

use glam::{DMat3, DVec3};
use serde_json::{Value, json};

use super::error::BuildError;
use crate::geometry::fit_cylinder::fit_cylinder;
use crate::geometry::fit_ellipsoid::fit_ellipsoid;
use crate::geometry::fit_plane::fit_plane;
use crate::geometry::fit_sphere::{fit_sphere, fit_sphere_algebraic};

/// The primitive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitShape {
    /// Sphere (femoral head, acetabulum, one condyle).
    Sphere,
    /// Cylinder (condyles, trochleae).
    Cylinder,
    /// Plane (facets, reference planes).
    Plane,
    /// Ellipsoid (heads, condyles).
    Ellipsoid,
}

impl FitShape {
    /// "sphere", "cylinder", "plane" or "ellipsoid".
    pub fn name(self) -> &'static str {
        match self {
            FitShape::Sphere => "sphere",
            FitShape::Cylinder => "cylinder",
            FitShape::Plane => "plane",
            FitShape::Ellipsoid => "ellipsoid",
        }
    }
}

/// How a sphere is fitted; the other shapes have one method each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitMethod {
    /// Linear least squares on |p|² = 2c·p + (r² − |c|²): Bishop et al.'s MATLAB result.
    #[default]
    Algebraic,
    /// Levenberg–Marquardt on Σ(|p − c| − r)², started from the algebraic fit.
    Geometric,
}

impl FitMethod {
    /// Parses "algebraic" or "geometric".
    pub fn parse(text: &str) -> Option<FitMethod> {
        match text {
            "algebraic" => Some(FitMethod::Algebraic),
            "geometric" => Some(FitMethod::Geometric),
            _ => None,
        }
    }
}

/// The fitted primitive, in the points' coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FitGeometry {
    /// Centre and radius.
    Sphere {
        /// Centre.
        centre: DVec3,
        /// Radius.
        radius: f64,
    },
    /// A point on the axis (the middle of the points' extent along it), the unit axis, the
    /// radius and the points' extent along the axis.
    Cylinder {
        /// Point on the axis.
        point: DVec3,
        /// Unit axis.
        axis: DVec3,
        /// Radius.
        radius: f64,
        /// Extent of the points along the axis.
        height: f64,
    },
    /// A point on the plane and its unit normal.
    Plane {
        /// Point.
        point: DVec3,
        /// Unit normal.
        normal: DVec3,
    },
    /// Centre, semi-axes and their directions (columns).
    Ellipsoid {
        /// Centre.
        centre: DVec3,
        /// Semi-axes.
        radii: DVec3,
        /// Unit axes as columns.
        axes: DMat3,
    },
}

/// One fit, as the build report and `fit --json` give it.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRecord {
    /// The user's name for it ("femoral head").
    pub label: String,
    /// The primitive.
    pub shape: FitShape,
    /// The method, in words.
    pub method: String,
    /// The mesh it was fitted to (as declared).
    pub mesh: String,
    /// Number of points used.
    pub n_points: usize,
    /// Root-mean-square residual (distance to the surface), in the points' unit.
    pub rms: f64,
    /// The primitive.
    pub geometry: FitGeometry,
    /// Standard errors of the parameters, keyed as in `fit --json`.
    pub uncertainty: Value,
    /// The centre's (sphere, ellipsoid) or axis point's (cylinder, plane) standard error along
    /// the coordinate axes (cylinder and plane: the scalar error on every axis).
    pub centre_sigma: DVec3,
    /// The axis's (cylinder) or normal's (plane) angular standard error, radians (0 otherwise).
    pub axis_sigma_rad: f64,
    /// The points fitted (for the recording).
    pub points: Vec<DVec3>,
}

/// `[x, y, z]` as JSON.
pub(crate) fn arr(v: DVec3) -> Value {
    json!([v.x, v.y, v.z])
}

/// Axis k (column k) as row k, as JSON.
pub(crate) fn rows(m: DMat3) -> Value {
    json!([
        [m.x_axis.x, m.x_axis.y, m.x_axis.z],
        [m.y_axis.x, m.y_axis.y, m.y_axis.z],
        [m.z_axis.x, m.z_axis.y, m.z_axis.z]
    ])
}

/// Fits `shape` to `points` (every point as given; no merging). `method` applies to spheres
/// only (an error otherwise when it is `Geometric`).
///
/// Errors: too few points for the shape, degenerate (e.g. coplanar points for a sphere) or
/// non-finite points — the message says which.
pub fn fit_points(
    points: &[DVec3],
    shape: FitShape,
    method: FitMethod,
    label: &str,
    mesh: &str,
) -> Result<FitRecord, BuildError> {
    if method == FitMethod::Geometric && shape != FitShape::Sphere {
        return Err(BuildError::Invalid(format!(
            "method \"geometric\" applies to spheres only (the {} fit has one method)",
            shape.name()
        )));
    }
    let err = |source: crate::geometry::FitError| BuildError::Fit {
        shape: shape.name(),
        source,
    };
    let record =
        |method: &str, n_points, rms, geometry, uncertainty, centre_sigma, axis_sigma| FitRecord {
            label: label.to_string(),
            shape,
            method: method.to_string(),
            mesh: mesh.to_string(),
            n_points,
            rms,
            geometry,
            uncertainty,
            centre_sigma,
            axis_sigma_rad: axis_sigma,
            points: points.to_vec(),
        };
    Ok(match shape {
        FitShape::Sphere => {
            let f = match method {
                FitMethod::Algebraic => fit_sphere_algebraic(points),
                FitMethod::Geometric => fit_sphere(points),
            }
            .map_err(err)?;
            record(
                match method {
                    FitMethod::Algebraic => "algebraic",
                    FitMethod::Geometric => "geometric",
                },
                f.n_points,
                f.rms,
                FitGeometry::Sphere {
                    centre: f.centre,
                    radius: f.radius,
                },
                json!({ "center": arr(f.centre_sigma), "radius": f.radius_sigma }),
                f.centre_sigma,
                0.0,
            )
        }
        FitShape::Cylinder => {
            let f = fit_cylinder(points).map_err(err)?;
            let s = f.centre_sigma[0].max(f.centre_sigma[1]);
            record(
                "Eberly, geometric refinement",
                f.n_points,
                f.rms,
                FitGeometry::Cylinder {
                    point: f.centre,
                    axis: f.axis,
                    radius: f.radius,
                    height: f.height,
                },
                json!({
                    "point": f.centre_sigma, "axis_rad": f.axis_sigma, "radius": f.radius_sigma,
                    "directions": [arr(f.perpendicular[0]), arr(f.perpendicular[1])],
                }),
                DVec3::splat(s),
                f.axis_sigma[0].max(f.axis_sigma[1]),
            )
        }
        FitShape::Plane => {
            let f = fit_plane(points).map_err(err)?;
            record(
                "PCA",
                f.n_points,
                f.rms,
                FitGeometry::Plane {
                    point: f.point,
                    normal: f.normal,
                },
                json!({ "offset": f.offset_sigma, "tilt_rad": f.tilt_sigma }),
                DVec3::splat(f.offset_sigma),
                f.tilt_sigma[0].max(f.tilt_sigma[1]),
            )
        }
        FitShape::Ellipsoid => {
            let f = fit_ellipsoid(points).map_err(err)?;
            record(
                "Petrov algebraic",
                f.n_points,
                f.rms,
                FitGeometry::Ellipsoid {
                    centre: f.centre,
                    radii: f.radii,
                    axes: f.axes,
                },
                json!({
                    "center": arr(f.centre_sigma), "radii": arr(f.radii_sigma),
                    "rotation_rad": arr(f.rotation_sigma),
                }),
                f.centre_sigma,
                f.rotation_sigma.max_element(),
            )
        }
    })
}

impl FitRecord {
    /// The parameters under the `fit --json` keys: sphere `center, radius`; cylinder `point,
    /// axis, radius, height`; plane `point, normal`; ellipsoid `center, radii, axes` (axes as
    /// rows).
    pub fn params_json(&self) -> Value {
        match self.geometry {
            FitGeometry::Sphere { centre, radius } => {
                json!({ "center": arr(centre), "radius": radius })
            }
            FitGeometry::Cylinder {
                point,
                axis,
                radius,
                height,
            } => {
                json!({ "point": arr(point), "axis": arr(axis), "radius": radius, "height": height })
            }
            FitGeometry::Plane { point, normal } => {
                json!({ "point": arr(point), "normal": arr(normal) })
            }
            FitGeometry::Ellipsoid {
                centre,
                radii,
                axes,
            } => json!({ "center": arr(centre), "radii": arr(radii), "axes": rows(axes) }),
        }
    }

    /// The object `paleomech fit --json` prints: `shape, rms, n_points`, the parameters at the
    /// top level, `method` (spheres) and `uncertainty`.
    pub fn cli_json(&self) -> Value {
        let mut v =
            json!({ "shape": self.shape.name(), "rms": self.rms, "n_points": self.n_points });
        if let (Value::Object(o), Value::Object(p)) = (&mut v, self.params_json()) {
            o.extend(p);
            if self.shape == FitShape::Sphere {
                o.insert("method".into(), json!(self.method));
            }
            o.insert("uncertainty".into(), self.uncertainty.clone());
        }
        v
    }

    /// The build-report entry: `label, shape, method, mesh, n_points, rms_m, params,
    /// uncertainty` (lengths in metres).
    pub fn report_json(&self) -> Value {
        json!({
            "label": self.label, "shape": self.shape.name(), "method": self.method,
            "mesh": self.mesh, "n_points": self.n_points, "rms_m": self.rms,
            "params": self.params_json(), "uncertainty": self.uncertainty,
        })
    }

    /// The centre (sphere, ellipsoid) or axis/plane point (cylinder, plane).
    pub fn centre(&self) -> DVec3 {
        match self.geometry {
            FitGeometry::Sphere { centre, .. } | FitGeometry::Ellipsoid { centre, .. } => centre,
            FitGeometry::Cylinder { point, .. } | FitGeometry::Plane { point, .. } => point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere_points(c: DVec3, r: f64) -> Vec<DVec3> {
        let mut p = Vec::new();
        for i in 0..12 {
            for j in 1..12 {
                let (th, ph) = (i as f64 * 0.5, j as f64 * 0.25);
                p.push(c + r * DVec3::new(ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos()));
            }
        }
        p
    }

    #[test]
    fn a_sphere_is_recovered_exactly() {
        let c = DVec3::new(0.01, -0.02, 0.03);
        let f = fit_points(
            &sphere_points(c, 0.015),
            FitShape::Sphere,
            FitMethod::Algebraic,
            "head",
            "m.stl",
        )
        .unwrap();
        assert!(f.centre().distance(c) < 1e-12);
        assert!(f.rms < 1e-12);
        let j = f.cli_json();
        assert_eq!(j["shape"], "sphere");
        assert_eq!(j["method"], "algebraic");
        assert!((j["radius"].as_f64().unwrap() - 0.015).abs() < 1e-12);
        assert_eq!(
            f.report_json()["params"]["center"],
            f.params_json()["center"]
        );
    }

    #[test]
    fn too_few_points_and_wrong_methods_are_errors() {
        let p = [DVec3::X, DVec3::Y, DVec3::Z];
        assert!(fit_points(&p, FitShape::Sphere, FitMethod::Algebraic, "a", "m").is_err());
        let s = sphere_points(DVec3::ZERO, 1.0);
        let e = fit_points(&s, FitShape::Plane, FitMethod::Geometric, "a", "m").unwrap_err();
        assert!(
            matches!(e, BuildError::Invalid(_)) && e.to_string().contains("spheres only"),
            "{e}"
        );
    }
}
