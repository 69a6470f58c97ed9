//! Bone meshes for MuJoCo: each mesh read with the engine's reader, scaled to metres, placed in
//! its body's frame (the mesh offset applied) and written as binary STL, so that the MJCF mesh
//! geom needs no scale, position or orientation.

use paleomech_engine::geometry::read_mesh;
use paleomech_engine::model::MeshRef;

use crate::error::MjcfError;

/// Binary STL bytes of `mesh` in its body's frame, metres (80-byte header, count, facets with
/// their unit normals, f32 as the format requires).
pub fn body_frame_stl(body: &str, mesh: &MeshRef) -> Result<Vec<u8>, MjcfError> {
    let tri = read_mesh(&mesh.path).map_err(|e| MjcfError::Mesh {
        body: body.into(),
        path: mesh.path.display().to_string(),
        message: e.to_string(),
    })?;
    let scale = mesh.units.to_metres();
    let x = mesh.offset.to_affine();
    let v: Vec<_> = tri
        .vertices
        .iter()
        .map(|p| x.transform_point3(*p * scale))
        .collect();
    let mut out = Vec::with_capacity(84 + 50 * tri.triangles.len());
    let mut header = [0u8; 80];
    let text = b"paleomech export-mjcf: body frame, metres";
    header[..text.len()].copy_from_slice(text);
    out.extend_from_slice(&header);
    out.extend_from_slice(&(tri.triangles.len() as u32).to_le_bytes());
    for t in &tri.triangles {
        let [a, b, c] = t.map(|i| v.get(i as usize).copied().unwrap_or_default());
        let n = (b - a).cross(c - a).normalize_or_zero();
        for p in [n, a, b, c] {
            for k in 0..3 {
                out.extend_from_slice(&(p[k] as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    Ok(out)
}
