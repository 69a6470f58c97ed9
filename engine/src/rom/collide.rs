//! Exact triangle-mesh interpenetration test between two rigidly posed meshes: a bounding-volume
//! hierarchy (axis-aligned boxes in each mesh's own frame) traversed pairwise, with the second
//! mesh's boxes mapped into the first mesh's frame as conservative boxes (centre R·c + t,
//! half-extents |R|·h), and an exact separating-axis triangle–triangle test at the leaves.
//!
//! "Interpenetrate" means the two surfaces touch or cross (some pair of triangles shares a
//! point). A mesh lying entirely inside a closed other mesh without surface contact is not
//! reported: for two bones sharing a joint centre this cannot happen unless one bone is
//! modelled inside the other already in the neutral pose.
//!
//! The result equals parry3d-f64's `query::intersection_test` on the same two `TriMesh`es
//! (checked in the tests of `viability.rs` on the ostrich hip); this version is faster for
//! the ROM sweep because it prunes node pairs instead of triangle-vs-mesh queries.

use std::ops::ControlFlow;

use glam::{DMat3, DVec3};

/// A triangle as three vertices.
pub(crate) type Tri = [DVec3; 3];

const LEAF_SIZE: usize = 4;

#[derive(Debug, Clone, Copy)]
struct Node {
    centre: DVec3,
    half: DVec3,
    /// Leaf: first triangle; inner: index of the left child (the right child follows the
    /// left subtree, stored in `right`).
    first: u32,
    /// Leaf: number of triangles (> 0); inner: 0.
    count: u32,
    /// Inner: index of the right child.
    right: u32,
}

/// A static bounding-volume hierarchy over a triangle soup (any length unit).
#[derive(Debug, Clone)]
pub struct MeshBvh {
    nodes: Vec<Node>,
    tris: Vec<Tri>,
}

fn bounds(tris: &[Tri]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for t in tris {
        for v in t {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    (lo, hi)
}

impl MeshBvh {
    /// Builds the hierarchy over `tris` (reordered internally). Returns `None` for an empty list.
    pub fn new(mut tris: Vec<Tri>) -> Option<MeshBvh> {
        if tris.is_empty() {
            return None;
        }
        let mut nodes = Vec::with_capacity(2 * tris.len() / LEAF_SIZE + 2);
        let n = tris.len();
        build(&mut nodes, &mut tris, 0, n);
        Some(MeshBvh { nodes, tris })
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// True when there are no triangles (never for a built hierarchy).
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Axis-aligned bounds of the whole mesh: (centre, half-extents).
    pub fn root_box(&self) -> (DVec3, DVec3) {
        (self.nodes[0].centre, self.nodes[0].half)
    }
}

fn build(nodes: &mut Vec<Node>, tris: &mut [Tri], offset: usize, len: usize) -> u32 {
    let slice = &mut tris[offset..offset + len];
    let (lo, hi) = bounds(slice);
    let id = nodes.len() as u32;
    nodes.push(Node {
        centre: (lo + hi) * 0.5,
        half: (hi - lo) * 0.5,
        first: offset as u32,
        count: len as u32,
        right: 0,
    });
    if len <= LEAF_SIZE {
        return id;
    }
    // split at the median centroid along the longest axis of the centroid bounds
    let mut clo = DVec3::splat(f64::INFINITY);
    let mut chi = DVec3::splat(f64::NEG_INFINITY);
    for t in slice.iter() {
        let c = t[0] + t[1] + t[2];
        clo = clo.min(c);
        chi = chi.max(c);
    }
    let ext = chi - clo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = len / 2;
    slice.select_nth_unstable_by(mid, |a, b| {
        let ca = (a[0] + a[1] + a[2])[axis];
        let cb = (b[0] + b[1] + b[2])[axis];
        ca.total_cmp(&cb)
    });
    let left = build(nodes, tris, offset, mid);
    let right = build(nodes, tris, offset + mid, len - mid);
    let node = &mut nodes[id as usize];
    node.first = left;
    node.count = 0;
    node.right = right;
    id
}

/// A rigid map from the second mesh's frame to the first's: x₁ = rotation · x₂ + translation.
#[derive(Debug, Clone, Copy)]
pub struct RigidMap {
    /// Rotation (orthonormal).
    pub rotation: DMat3,
    /// Translation (mesh unit).
    pub translation: DVec3,
}

/// True when mesh `b`, placed by `map` into the frame of mesh `a`, touches or crosses `a`.
pub fn meshes_intersect(a: &MeshBvh, b: &MeshBvh, map: &RigidMap) -> bool {
    visit_contacts(a, b, map, |_, _| ControlFlow::Break(())).is_break()
}

/// Every pair of triangles (one of `a`, one of `b` placed by `map`) that touch or cross, as the
/// two triangles in `a`'s frame: the contacts behind a `true` of [`meshes_intersect`], for
/// reporting where two bones interpenetrate. Order: traversal order (deterministic).
pub fn intersecting_triangles(a: &MeshBvh, b: &MeshBvh, map: &RigidMap) -> Vec<(Tri, Tri)> {
    let mut out = Vec::new();
    let _ = visit_contacts(a, b, map, |s, t| {
        out.push((*s, *t));
        ControlFlow::<()>::Continue(())
    });
    out
}

/// Walks the two BVHs (boxes of `b` mapped by `map` into `a`'s frame, separating-axis test on
/// the face normals of `a`'s boxes) and calls `f(triangle of a, triangle of b in a's frame)`
/// for every intersecting pair, in a fixed traversal order, until `f` breaks.
fn visit_contacts<B>(
    a: &MeshBvh,
    b: &MeshBvh,
    map: &RigidMap,
    mut f: impl FnMut(&Tri, &Tri) -> ControlFlow<B>,
) -> ControlFlow<B> {
    let r = map.rotation;
    let abs_r = DMat3::from_cols(r.x_axis.abs(), r.y_axis.abs(), r.z_axis.abs());
    let mut stack: Vec<(u32, u32)> = Vec::with_capacity(64);
    stack.push((0, 0));
    let mut moved = [DVec3::ZERO; 3];
    while let Some((ia, ib)) = stack.pop() {
        let na = &a.nodes[ia as usize];
        let nb = &b.nodes[ib as usize];
        let c = r * nb.centre + map.translation;
        let h = abs_r * nb.half;
        let d = (c - na.centre).abs();
        if d.x > na.half.x + h.x || d.y > na.half.y + h.y || d.z > na.half.z + h.z {
            continue;
        }
        match (na.count > 0, nb.count > 0) {
            (true, true) => {
                let ta = &a.tris[na.first as usize..(na.first + na.count) as usize];
                let tb = &b.tris[nb.first as usize..(nb.first + nb.count) as usize];
                for t in tb {
                    for (m, v) in moved.iter_mut().zip(t) {
                        *m = r * *v + map.translation;
                    }
                    for s in ta {
                        if triangles_intersect(s, &moved) {
                            f(s, &moved)?;
                        }
                    }
                }
            }
            (true, false) => {
                stack.push((ia, nb.first));
                stack.push((ia, nb.right));
            }
            (false, true) => {
                stack.push((na.first, ib));
                stack.push((na.right, ib));
            }
            (false, false) => {
                // descend the larger box
                if na.half.length_squared() >= nb.half.length_squared() {
                    stack.push((na.first, ib));
                    stack.push((na.right, ib));
                } else {
                    stack.push((ia, nb.first));
                    stack.push((ia, nb.right));
                }
            }
        }
    }
    ControlFlow::Continue(())
}

#[inline]
fn interval(t: &Tri, axis: DVec3) -> (f64, f64) {
    let p0 = t[0].dot(axis);
    let p1 = t[1].dot(axis);
    let p2 = t[2].dot(axis);
    (p0.min(p1).min(p2), p0.max(p1).max(p2))
}

#[inline]
fn separates(s: &Tri, t: &Tri, axis: DVec3) -> bool {
    // axes of (near-)zero length cannot separate; scale-free threshold
    if axis.length_squared() < 1e-300 {
        return false;
    }
    let (a0, a1) = interval(s, axis);
    let (b0, b1) = interval(t, axis);
    a1 < b0 || b1 < a0
}

/// Exact separating-axis test: true when the closed triangles `s` and `t` share a point.
/// Candidate axes: both normals, the 9 edge–edge cross products, and the 6 in-plane edge
/// normals (needed for coplanar triangles). Degenerate triangles are tested by their edges.
pub fn triangles_intersect(s: &Tri, t: &Tri) -> bool {
    let es = [s[1] - s[0], s[2] - s[1], s[0] - s[2]];
    let et = [t[1] - t[0], t[2] - t[1], t[0] - t[2]];
    let ns = es[0].cross(es[1]);
    let nt = et[0].cross(et[1]);
    if separates(s, t, ns) || separates(s, t, nt) {
        return false;
    }
    for a in &es {
        for b in &et {
            if separates(s, t, a.cross(*b)) {
                return false;
            }
        }
    }
    for e in &es {
        if separates(s, t, ns.cross(*e)) {
            return false;
        }
    }
    for e in &et {
        if separates(s, t, nt.cross(*e)) {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Tri {
        [DVec3::from(a), DVec3::from(b), DVec3::from(c)]
    }

    #[test]
    fn triangle_pairs() {
        let s = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        // piercing
        let t = tri([0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.3, 0.25, 1.0]);
        assert!(triangles_intersect(&s, &t));
        // parallel, offset by 1e-6
        let t = tri([0.0, 0.0, 1e-6], [1.0, 0.0, 1e-6], [0.0, 1.0, 1e-6]);
        assert!(!triangles_intersect(&s, &t));
        // coplanar, overlapping
        let t = tri([0.2, 0.2, 0.0], [2.0, 0.2, 0.0], [0.2, 2.0, 0.0]);
        assert!(triangles_intersect(&s, &t));
        // coplanar, disjoint beyond the hypotenuse (only an in-plane axis separates)
        let t = tri([0.6, 0.6, 0.0], [2.0, 0.6, 0.0], [0.6, 2.0, 0.0]);
        assert!(!triangles_intersect(&s, &t));
        // crossing edge-to-edge in a "T"
        let t = tri([0.5, -0.5, 0.5], [0.5, 0.5, -0.5], [0.5, 2.0, 3.0]);
        assert!(triangles_intersect(&s, &t));
        // near miss above the hypotenuse
        let t = tri([0.6, 0.6, -1.0], [0.6, 0.6, 1.0], [2.0, 2.0, 0.0]);
        assert!(!triangles_intersect(&s, &t));
    }

    #[test]
    fn bvh_matches_brute_force() {
        // two random soups, many rigid maps: BVH answer == all-pairs answer
        let mut state = 12345u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
        };
        let soup = |n: usize, rnd: &mut dyn FnMut() -> f64| -> Vec<Tri> {
            (0..n)
                .map(|_| {
                    let c = DVec3::new(rnd(), rnd(), rnd()) * 2.0;
                    [
                        c + DVec3::new(rnd(), rnd(), rnd()) * 0.3,
                        c + DVec3::new(rnd(), rnd(), rnd()) * 0.3,
                        c + DVec3::new(rnd(), rnd(), rnd()) * 0.3,
                    ]
                })
                .collect()
        };
        let a = soup(60, &mut rnd);
        let b = soup(40, &mut rnd);
        let ba = MeshBvh::new(a.clone()).unwrap();
        let bb = MeshBvh::new(b.clone()).unwrap();
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..300 {
            let rotation = DMat3::from_axis_angle(
                DVec3::new(rnd(), rnd(), rnd() + 0.01).normalize(),
                rnd() * 6.0,
            );
            let translation = DVec3::new(rnd(), rnd(), rnd()) * 3.0;
            let map = RigidMap {
                rotation,
                translation,
            };
            let brute = b.iter().any(|t| {
                let m = [
                    rotation * t[0] + translation,
                    rotation * t[1] + translation,
                    rotation * t[2] + translation,
                ];
                a.iter().any(|s| triangles_intersect(s, &m))
            });
            assert_eq!(meshes_intersect(&ba, &bb, &map), brute);
            if brute { hits += 1 } else { misses += 1 }
        }
        assert!(hits > 20 && misses > 20, "hits {hits} misses {misses}");
    }
}
