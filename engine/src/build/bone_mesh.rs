//! A bone mesh as the build steps see it: read from any of the four formats (STL, OBJ, PLY,
//! VTP), scaled to metres, optionally expressed in a body's frame, with its defects.

use std::path::{Path, PathBuf};

use glam::DAffine3;

use super::error::BuildError;
use crate::geometry::mesh::{LengthUnit, MeshQuality, TriMesh};
use crate::geometry::mesh_io::read_mesh;

/// A loaded bone mesh. Vertices are kept as stored in the file (no merging; the fits use every
/// vertex record, as Bishop et al.'s MATLAB fitter does), scaled to metres and, when `body` is
/// set and the body carries this mesh with an offset, mapped into the body frame.
#[derive(Debug, Clone)]
pub struct BoneMesh {
    /// The path as the scene wrote it (names the mesh in reports).
    pub label: String,
    /// The resolved file.
    pub path: PathBuf,
    /// The body whose frame the vertices are in (`None`: the file's own frame).
    pub body: Option<String>,
    /// Vertices (m) and triangles.
    pub mesh: TriMesh,
    /// Topology of the mesh with exactly coincident vertices merged (open edges, non-manifold
    /// edges, degenerate triangles, inconsistent orientation).
    pub quality: MeshQuality,
}

impl BoneMesh {
    /// Reads `path` (declared as `label`), scales it from `unit` to metres and applies
    /// `to_body` (mesh frame → body frame, metres) when given.
    ///
    /// Errors: the file is missing or unreadable, or its contents are malformed (the message
    /// names the file and the line or byte).
    pub fn load(
        path: &Path,
        label: &str,
        unit: LengthUnit,
        body: Option<String>,
        to_body: Option<DAffine3>,
    ) -> Result<BoneMesh, BuildError> {
        if !path.is_file() {
            return Err(BuildError::MeshNotFound {
                label: label.to_string(),
                path: path.to_path_buf(),
            });
        }
        let mut mesh = read_mesh(path).map_err(|source| BuildError::MeshRead {
            label: label.to_string(),
            source,
        })?;
        mesh.scale_to_metres(unit);
        if let Some(x) = to_body {
            for v in &mut mesh.vertices {
                *v = x.transform_point3(*v);
            }
        }
        Ok(BoneMesh::from_mesh(label, path, body, mesh))
    }

    /// Wraps an in-memory mesh (metres) under `label`.
    pub fn from_mesh(label: &str, path: &Path, body: Option<String>, mesh: TriMesh) -> BoneMesh {
        let quality = match mesh.weld(0.0) {
            Ok((welded, _)) => welded.quality(),
            Err(_) => mesh.quality(),
        };
        BoneMesh {
            label: label.to_string(),
            path: path.to_path_buf(),
            body,
            mesh,
            quality,
        }
    }

    /// The defects, one sentence each (empty for a closed, manifold, consistently oriented mesh
    /// without degenerate triangles).
    pub fn defects(&self) -> Vec<String> {
        let q = &self.quality;
        let mut out = Vec::new();
        if q.boundary_edges > 0 {
            out.push(format!(
                "{} open (boundary) edges: the surface has holes",
                q.boundary_edges
            ));
        }
        if q.non_manifold_edges > 0 {
            out.push(format!(
                "{} non-manifold edges (shared by more than two triangles)",
                q.non_manifold_edges
            ));
        }
        if !q.degenerate_triangles.is_empty() {
            out.push(format!(
                "{} degenerate (zero-area) triangles",
                q.degenerate_triangles.len()
            ));
        }
        if q.inconsistent_edges > 0 {
            out.push(format!(
                "{} edges between triangles of opposite orientation",
                q.inconsistent_edges
            ));
        }
        out
    }
}
