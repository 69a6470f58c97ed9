//! Invariants shared by the fuzz targets: what a reader's result must satisfy besides "no panic".
//!
//! - A mesh reader returns either a mesh whose vertices are finite and whose triangle and group
//!   indices are in range, or an error located inside the input (a line that exists, a byte
//!   offset not past the end).
//! - A model, motion or scene that is accepted holds no NaN or infinity anywhere.

use paleomech_engine::geometry::TriMesh;
use paleomech_engine::geometry::FormatError;

/// Number of lines of `data` as a text reader counts them (a last line without a break counts).
pub fn line_count(data: &[u8]) -> usize {
    1 + data.iter().filter(|&&b| b == b'\n').count()
}

/// Checks a mesh reader's result for the input `data` (panics, which libFuzzer reports, when an
/// invariant is broken).
pub fn check_mesh_result(data: &[u8], result: Result<TriMesh, FormatError>) {
    match result {
        Ok(mesh) => check_mesh(&mesh),
        Err(e) => check_location(data, &e),
    }
}

/// The error is located inside `data` and says something.
pub fn check_location(data: &[u8], e: &FormatError) {
    assert!(
        !e.message.is_empty(),
        "error without a message at {}",
        e.location
    );
    assert!(
        e.location.lies_within(data),
        "error outside a {}-byte, {}-line input: {e}",
        data.len(),
        line_count(data)
    );
}

/// Finite vertices, triangle indices below the vertex count, group entries below the triangle
/// count; and the downstream steps every bone goes through (quality report, welding) succeed.
pub fn check_mesh(mesh: &TriMesh) {
    let n = mesh.vertices.len();
    for (i, v) in mesh.vertices.iter().enumerate() {
        assert!(v.is_finite(), "vertex {i} is not finite: {v:?}");
    }
    for (t, tri) in mesh.triangles.iter().enumerate() {
        assert!(
            tri.iter().all(|&k| (k as usize) < n),
            "triangle {t} {tri:?} with {n} vertices"
        );
    }
    for (name, tris) in &mesh.groups {
        assert!(
            tris.iter().all(|&t| (t as usize) < mesh.triangles.len()),
            "group {name} refers to a missing triangle"
        );
    }
    let q = mesh.quality();
    assert_eq!((q.n_vertices, q.n_triangles), (n, mesh.triangles.len()));
    let (welded, report) = mesh.weld(0.0).expect("welding a valid mesh");
    assert_eq!(report.old_to_new.len(), n);
    assert_eq!(welded.vertices.len() + report.merged_vertices, n);
    assert!(welded.vertices.iter().all(|v| v.is_finite()));
}

pub use paleomech_engine::finite::has_non_finite;
