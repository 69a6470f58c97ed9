//! Pure geometry for the recording: bone meshes in metres, tessellated wrap surfaces, segment and
//! whole-body centres of mass, and the activation colour map. No ECS, no Rerun types.

use std::f64::consts::TAU;

use glam::{DAffine3, DVec3};
use paleomech_engine::geometry::{MeshIoError, read_mesh};
use paleomech_engine::model::{MeshRef, WrapShape};

/// A triangle mesh in metres, in the frame of its body (or wrap surface).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MetricMesh {
    /// Vertex positions, m.
    pub positions: Vec<DVec3>,
    /// Unit vertex normals (zero where undefined).
    pub normals: Vec<DVec3>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

impl MetricMesh {
    /// Appends `other`, offsetting its indices.
    pub fn append(&mut self, other: MetricMesh) {
        let offset = self.positions.len() as u32;
        self.positions.extend(other.positions);
        self.normals.extend(other.normals);
        self.triangles
            .extend(other.triangles.into_iter().map(|t| t.map(|i| i + offset)));
    }
}

/// Reads every mesh of a body (files in their declared units), scales them to metres with the
/// `MeshRef` units, places them with the `MeshRef` offset (mesh frame → body frame) and merges
/// them into one mesh in the body frame.
/// Errors name the file (see [`MeshIoError`]).
pub fn body_mesh(meshes: &[MeshRef]) -> Result<MetricMesh, MeshIoError> {
    let mut merged = MetricMesh::default();
    for m in meshes {
        let mesh = read_mesh(&m.path)?;
        let k = m.units.to_metres();
        let pose = m.offset.to_affine();
        let normals = mesh
            .vertex_normals()
            .into_iter()
            .map(|n| pose.matrix3 * n)
            .collect();
        merged.append(MetricMesh {
            positions: mesh
                .vertices
                .iter()
                .map(|v| pose.transform_point3(*v * k))
                .collect(),
            normals,
            triangles: mesh.triangles,
        });
    }
    Ok(merged)
}

/// Samples `f(u, v)` on an `nu × nv` grid (u, v ∈ [0, 1], closed in both directions when
/// `wrap_u`/`wrap_v`) and triangulates the cells. Normals are `n(u, v)`.
fn parametric(nu: u32, nv: u32, f: impl Fn(f64, f64) -> (DVec3, DVec3)) -> MetricMesh {
    let mut mesh = MetricMesh::default();
    for i in 0..=nu {
        for j in 0..=nv {
            let (p, n) = f(f64::from(i) / f64::from(nu), f64::from(j) / f64::from(nv));
            mesh.positions.push(p);
            mesh.normals.push(n.try_normalize().unwrap_or(DVec3::ZERO));
        }
    }
    let idx = |i: u32, j: u32| i * (nv + 1) + j;
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
            mesh.triangles.push([a, b, c]);
            mesh.triangles.push([a, c, d]);
        }
    }
    mesh
}

/// A triangle mesh of a wrap surface in its wrap frame (m), for display:
/// sphere and ellipsoid as latitude–longitude grids, cylinder as an open tube about z over
/// z ∈ [−length/2, length/2], torus as a ring of radius `outer_radius` in z = 0 with tube radius
/// `inner_radius`. `segments` (≥ 3) is the number of divisions around the main circle.
pub fn wrap_surface_mesh(shape: &WrapShape, segments: u32) -> MetricMesh {
    let n = segments.max(3);
    let half = (n / 2).max(2);
    match shape {
        WrapShape::Sphere(s) => ellipsoid_mesh(DVec3::splat(s.radius), n, half),
        WrapShape::Ellipsoid(e) => ellipsoid_mesh(e.radii, n, half),
        WrapShape::Cylinder(c) => parametric(n, 1, |u, v| {
            let (s, co) = (u * TAU).sin_cos();
            let radial = DVec3::new(co, s, 0.0);
            (radial * c.radius + DVec3::Z * (v - 0.5) * c.length, radial)
        }),
        WrapShape::Torus(t) => parametric(n, half.max(8), |u, v| {
            let (s, co) = (u * TAU).sin_cos();
            let (sv, cv) = (v * TAU).sin_cos();
            let ring = DVec3::new(co, s, 0.0);
            let normal = ring * cv + DVec3::Z * sv;
            (ring * t.outer_radius + normal * t.inner_radius, normal)
        }),
    }
}

fn ellipsoid_mesh(radii: DVec3, n_lon: u32, n_lat: u32) -> MetricMesh {
    parametric(n_lon, n_lat, |u, v| {
        let (so, co) = (u * TAU).sin_cos();
        let (sa, ca) = (v * std::f64::consts::PI).sin_cos();
        let unit = DVec3::new(sa * co, sa * so, ca);
        // Normal of x²/a² + y²/b² + z²/c² = 1 at p = radii ∘ unit is unit / radii.
        (radii * unit, unit / radii)
    })
}

/// One segment's inertial data for [`centres_of_mass`]: mass (kg), COM in the body frame (m)
/// and the body's global pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentMass {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: DVec3,
    /// Body frame → ground.
    pub pose: DAffine3,
}

/// Segment COMs in ground (m) and the whole-body COM, the mass-weighted mean
/// Σ mᵢ·cᵢ / Σ mᵢ; `None` when the total mass is not positive.
pub fn centres_of_mass(segments: &[SegmentMass]) -> (Vec<DVec3>, Option<DVec3>) {
    let coms: Vec<DVec3> = segments
        .iter()
        .map(|s| s.pose.transform_point3(s.com))
        .collect();
    let total: f64 = segments.iter().map(|s| s.mass).sum();
    let whole = (total > 0.0).then(|| {
        segments
            .iter()
            .zip(&coms)
            .map(|(s, c)| *c * s.mass)
            .sum::<DVec3>()
            / total
    });
    (coms, whole)
}

/// The activation colour map: 0 → blue (0, 0, 255), 1 → red (255, 0, 0), linear in between
/// (0.5 → purple); values outside [0, 1] are clamped; a non-finite activation is grey.
/// Returns RGBA bytes.
pub fn activation_color(activation: f64) -> [u8; 4] {
    if !activation.is_finite() {
        return [128, 128, 128, 255];
    }
    let a = activation.clamp(0.0, 1.0);
    let red = (255.0 * a).round() as u8;
    [red, 0, 255 - red, 255]
}

/// The legend text (Markdown) of the muscle colour map.
pub const ACTIVATION_LEGEND: &str = "\
## Muscle colour = activation

| activation | colour |
|---|---|
| 0.0 | blue (0, 0, 255) |
| 0.5 | purple (128, 0, 127) |
| 1.0 | red (255, 0, 0) |

Linear in RGB between blue and red; grey = activation not finite.
Line strips at `world/muscles/<muscle>` follow the path in order (origin, via and wrap
tangent points, insertion); `…/wrap_arcs` are the paths over wrap surfaces.
";

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use glam::DMat3;
    use paleomech_engine::paths::{WrapCylinder, WrapEllipsoid, WrapSphere, WrapTorus};

    #[test]
    fn wrap_meshes_lie_on_their_surfaces() {
        let e = WrapShape::Ellipsoid(WrapEllipsoid {
            radii: DVec3::new(0.03, 0.02, 0.05),
        });
        let m = wrap_surface_mesh(&e, 24);
        assert_eq!(m.positions.len(), 25 * 13);
        assert_eq!(m.triangles.len(), 2 * 24 * 12);
        for p in &m.positions {
            let r = *p / DVec3::new(0.03, 0.02, 0.05);
            assert_relative_eq!(r.length_squared(), 1.0, epsilon = 1e-12);
        }
        let s = wrap_surface_mesh(&WrapShape::Sphere(WrapSphere { radius: 0.1 }), 16);
        for (p, n) in s.positions.iter().zip(&s.normals) {
            assert_relative_eq!(p.length(), 0.1, epsilon = 1e-12);
            // Sphere normals are radial.
            assert_relative_eq!((*p / 0.1 - *n).length(), 0.0, epsilon = 1e-12);
        }
        let c = wrap_surface_mesh(
            &WrapShape::Cylinder(WrapCylinder {
                radius: 0.02,
                length: 0.1,
            }),
            12,
        );
        for p in &c.positions {
            assert_relative_eq!(p.truncate().length(), 0.02, epsilon = 1e-12);
            assert!(p.z.abs() <= 0.05 + 1e-12);
        }
        let t = wrap_surface_mesh(
            &WrapShape::Torus(WrapTorus {
                inner_radius: 0.01,
                outer_radius: 0.05,
            }),
            16,
        );
        for p in &t.positions {
            // (√(x²+y²) − R)² + z² = r²
            let d = (p.truncate().length() - 0.05).powi(2) + p.z * p.z;
            assert_relative_eq!(d, 1e-4, epsilon = 1e-12);
        }
        for tri in &t.triangles {
            assert!(tri.iter().all(|&i| (i as usize) < t.positions.len()));
        }
    }

    #[test]
    fn body_mesh_applies_units_and_mesh_offsets() {
        use paleomech_engine::model::{MeshUnits, Offset};
        let dir = std::env::temp_dir().join(format!("paleomech-rerun-geom-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tri.obj");
        std::fs::write(&path, "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n").unwrap();
        let plain = MeshRef {
            declared: "tri.obj".into(),
            path: path.clone(),
            units: MeshUnits::Millimetre,
            offset: Offset::default(),
        };
        let moved = MeshRef {
            offset: Offset {
                translation: DVec3::new(0.0, 1.0, 0.0),
                orientation_xyz: DVec3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            },
            ..plain.clone()
        };
        let m = body_mesh(&[plain, moved]).unwrap();
        assert_eq!(m.positions.len(), 6);
        assert_eq!(m.triangles[1], [3, 4, 5]);
        // Scaled to metres, then rotated 90° about z and shifted by (0, 1, 0).
        assert_relative_eq!((m.positions[1] - DVec3::new(0.01, 0.0, 0.0)).length(), 0.0);
        assert_relative_eq!(
            (m.positions[4] - DVec3::new(0.0, 1.01, 0.0)).length(),
            0.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            (m.positions[5] - DVec3::new(-0.01, 1.0, 0.0)).length(),
            0.0,
            epsilon = 1e-15
        );
        // Normals turn with the mesh: +z stays +z under a rotation about z.
        assert_relative_eq!((m.normals[4] - m.normals[1]).length(), 0.0, epsilon = 1e-12);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn whole_body_com_is_the_mass_weighted_mean() {
        let a = SegmentMass {
            mass: 1.0,
            com: DVec3::new(0.0, -0.2, 0.0),
            pose: DAffine3::IDENTITY,
        };
        let b = SegmentMass {
            mass: 3.0,
            com: DVec3::new(0.0, -0.1, 0.0),
            pose: DAffine3 {
                matrix3: DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2),
                translation: DVec3::new(0.0, -0.4, 0.0),
            },
        };
        let (coms, whole) = centres_of_mass(&[a, b]);
        // b's COM: rotate (0, −0.1, 0) by 90° about z → (0.1, 0, 0), then + (0, −0.4, 0).
        assert_relative_eq!(
            (coms[1] - DVec3::new(0.1, -0.4, 0.0)).length(),
            0.0,
            epsilon = 1e-15
        );
        let expected = (DVec3::new(0.0, -0.2, 0.0) + DVec3::new(0.1, -0.4, 0.0) * 3.0) / 4.0;
        assert_relative_eq!((whole.unwrap() - expected).length(), 0.0, epsilon = 1e-15);
        assert!(centres_of_mass(&[]).1.is_none());
    }

    #[test]
    fn colour_map_runs_blue_to_red() {
        assert_eq!(activation_color(0.0), [0, 0, 255, 255]);
        assert_eq!(activation_color(1.0), [255, 0, 0, 255]);
        assert_eq!(activation_color(0.5), [128, 0, 127, 255]);
        assert_eq!(activation_color(-2.0), [0, 0, 255, 255]);
        assert_eq!(activation_color(7.0), [255, 0, 0, 255]);
        assert_eq!(activation_color(f64::NAN), [128, 128, 128, 255]);
    }

    #[test]
    fn merged_meshes_offset_their_indices() {
        let tri = || MetricMesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
            normals: vec![DVec3::Z; 3],
            triangles: vec![[0, 1, 2]],
        };
        let mut m = tri();
        m.append(tri());
        assert_eq!(m.triangles, vec![[0, 1, 2], [3, 4, 5]]);
        assert_eq!(m.positions.len(), 6);
    }
}
