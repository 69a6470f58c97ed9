//! Forward kinematics over the body tree: global poses of every body from the coordinate values,
//! and their analytic derivatives with respect to every coordinate (the kinematic Jacobian used for
//! virtual-work moment arms and generalised forces).
//!
//! Body 0 is ground. A joint places its child: X_G,child = X_G,parent · X_parent,F · X_FM(q) ·
//! X_child,M⁻¹, with F and M the joint frames fixed on the parent and the child (offsets).
//! Coordinate couplers (OpenSim `CoordinateCouplerConstraint`) make a dependent coordinate a
//! function of an independent one; derivatives are then total derivatives.

use glam::{DAffine3, DMat3};

use super::functions::CoordinateFunction;
use super::spatial_transform::{AffineDerivative, SpatialTransform};

/// A joint of the tree, with body indices (0 = ground) and its frames.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeJoint {
    /// Index of the parent body (0 = ground).
    pub parent: usize,
    /// Index of the child body the joint places.
    pub child: usize,
    /// Pose of the joint frame F in the parent body frame.
    pub parent_offset: DAffine3,
    /// Pose of the joint frame M in the child body frame.
    pub child_offset: DAffine3,
    /// X_FM(q), with indices into the model's coordinate vector.
    pub transform: SpatialTransform,
}

/// q_dependent = f(q_independent).
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateCoupler {
    /// Index of the dependent coordinate (its value is overwritten).
    pub dependent: usize,
    /// Index of the independent coordinate.
    pub independent: usize,
    /// f in q_dependent = f(q_independent).
    pub function: CoordinateFunction,
}

/// Why a set of joints does not form a tree rooted at ground.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TreeError {
    /// A joint's parent or child index is not below the body count.
    #[error("joint {joint} refers to body index {body}, but there are only {count} bodies")]
    UnknownBody {
        /// Index of the joint (as given).
        joint: usize,
        /// The out-of-range body index.
        body: usize,
        /// Number of bodies, ground included.
        count: usize,
    },
    /// Two joints place the same child body.
    #[error("body index {body} is the child of two joints ({first} and {second})")]
    TwoParents {
        /// The body placed twice.
        body: usize,
        /// Index of the first joint that places it.
        first: usize,
        /// Index of the second joint that places it.
        second: usize,
    },
    /// A joint (index given) has ground as its child.
    #[error("ground (body 0) cannot be the child of joint {0}")]
    GroundIsChild(usize),
    /// The joints (indices given) cannot be reached from ground: a loop or a detached chain.
    #[error("joints {0:?} form a loop or are not connected to ground")]
    NotConnected(Vec<usize>),
    /// A coupler (index given) names a dependent or independent coordinate past the count.
    #[error("coupler {0} refers to a coordinate index out of range")]
    CouplerOutOfRange(usize),
    /// A joint's (index given) transform uses a coordinate index past the count.
    #[error("joint {0} is driven by a coordinate index out of range")]
    CoordinateOutOfRange(usize),
}

/// The body tree in topological order (every joint's parent is placed before its child).
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicTree {
    body_count: usize,
    coordinate_count: usize,
    joints: Vec<TreeJoint>,
    /// Original index (as given to [`KinematicTree::new`]) of each joint in `joints`.
    order: Vec<usize>,
    couplers: Vec<CoordinateCoupler>,
    /// Per joint (topological order): X_child,M⁻¹.
    child_offset_inverse: Vec<DAffine3>,
    /// Per body: the coordinates whose pose-partial column can be non-zero (sorted): the chain
    /// plus, for every coupler whose dependent is in it, the independent.
    dependence: Vec<Vec<usize>>,
    /// `depends[body * coordinate_count + k]`: k is in `dependence[body]`.
    depends: Vec<bool>,
    /// Per joint (topological order): the child's dependence columns and how each is formed.
    columns: Vec<Vec<(usize, Column)>>,
}

/// How one pose-partial column of a joint's child is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    /// The joint's own transform reads the coordinate (product rule with its own partial).
    Own,
    /// Only the parent's pose depends on it (product rule, zero local partial).
    Inherited,
    /// Zero until a coupler's chain rule adds to it.
    Coupled,
}

impl KinematicTree {
    /// Orders `joints` from ground outwards; errors on loops, double parents or detached joints.
    pub fn new(
        body_count: usize,
        coordinate_count: usize,
        joints: Vec<TreeJoint>,
        couplers: Vec<CoordinateCoupler>,
    ) -> Result<KinematicTree, TreeError> {
        let mut parent_joint = vec![None; body_count];
        for (j, joint) in joints.iter().enumerate() {
            for body in [joint.parent, joint.child] {
                if body >= body_count {
                    return Err(TreeError::UnknownBody {
                        joint: j,
                        body,
                        count: body_count,
                    });
                }
            }
            if joint.child == 0 {
                return Err(TreeError::GroundIsChild(j));
            }
            if joint
                .transform
                .coordinates()
                .iter()
                .any(|&k| k >= coordinate_count)
            {
                return Err(TreeError::CoordinateOutOfRange(j));
            }
            if let Some(first) = parent_joint[joint.child] {
                return Err(TreeError::TwoParents {
                    body: joint.child,
                    first,
                    second: j,
                });
            }
            parent_joint[joint.child] = Some(j);
        }
        for (i, c) in couplers.iter().enumerate() {
            if c.dependent >= coordinate_count || c.independent >= coordinate_count {
                return Err(TreeError::CouplerOutOfRange(i));
            }
        }
        let mut placed = vec![false; body_count];
        placed[0] = true;
        let mut order = Vec::with_capacity(joints.len());
        let mut remaining: Vec<usize> = (0..joints.len()).collect();
        while !remaining.is_empty() {
            let before = remaining.len();
            remaining.retain(|&j| {
                if placed[joints[j].parent] {
                    placed[joints[j].child] = true;
                    order.push(j);
                    false
                } else {
                    true
                }
            });
            if remaining.len() == before {
                return Err(TreeError::NotConnected(remaining));
            }
        }
        let sorted: Vec<TreeJoint> = order.iter().map(|&j| joints[j].clone()).collect();
        let own: Vec<Vec<usize>> = sorted.iter().map(|j| j.transform.coordinates()).collect();
        // Coordinates on each body's chain from ground (sorted), before couplers.
        let mut chain: Vec<Vec<usize>> = vec![Vec::new(); body_count];
        for (joint, own) in sorted.iter().zip(&own) {
            let mut c = chain[joint.parent].clone();
            c.extend_from_slice(own);
            c.sort_unstable();
            c.dedup();
            chain[joint.child] = c;
        }
        let mut dependence = chain.clone();
        for d in &mut dependence {
            for c in &couplers {
                if d.contains(&c.dependent) && !d.contains(&c.independent) {
                    d.push(c.independent);
                }
            }
            d.sort_unstable();
        }
        let mut depends = vec![false; body_count * coordinate_count];
        for (b, d) in dependence.iter().enumerate() {
            for &k in d {
                depends[b * coordinate_count + k] = true;
            }
        }
        let columns = sorted
            .iter()
            .zip(&own)
            .map(|(joint, own)| {
                dependence[joint.child]
                    .iter()
                    .map(|&k| {
                        let kind = if own.contains(&k) {
                            Column::Own
                        } else if chain[joint.child].contains(&k) {
                            Column::Inherited
                        } else {
                            Column::Coupled
                        };
                        (k, kind)
                    })
                    .collect()
            })
            .collect();
        Ok(KinematicTree {
            columns,
            body_count,
            coordinate_count,
            child_offset_inverse: sorted.iter().map(|j| j.child_offset.inverse()).collect(),
            joints: sorted,
            order,
            couplers,
            dependence,
            depends,
        })
    }

    /// Whether coordinate `k` is in [`KinematicTree::body_dependence`] of `body` (constant
    /// time).
    pub fn depends_on(&self, body: usize, k: usize) -> bool {
        self.depends[body * self.coordinate_count + k]
    }

    /// The coordinates (sorted indices) whose column of [`KinematicTree::pose_partials`] can be
    /// non-zero for `body`: those of the joints between ground and the body, plus the independent
    /// coordinate of every coupler whose dependent is among them. Every other column is zero.
    pub fn body_dependence(&self, body: usize) -> &[usize] {
        &self.dependence[body]
    }

    /// The coordinates (sorted indices) that can change where `bodies` are relative to each
    /// other: those of the joints between each body and the bodies' lowest common ancestor in
    /// the tree, plus the independent coordinate of every coupler whose dependent is among them
    /// (repeated until no coupler adds one). Every other coordinate of their
    /// [`KinematicTree::body_dependence`] moves all of `bodies` by one and the same rigid motion
    /// (the ancestor's), so a quantity of their relative geometry, such as a muscle's length,
    /// has an exactly zero derivative with respect to it. Body indices as in
    /// [`KinematicTree::body_dependence`] (0 = ground); an empty list gives an empty set.
    pub fn relative_dependence(&self, bodies: &[usize]) -> Vec<usize> {
        // parent[b] = (parent body, joint index in topological order); ground has none.
        let mut parent = vec![None; self.body_count];
        for (j, joint) in self.joints.iter().enumerate() {
            parent[joint.child] = Some((joint.parent, j));
        }
        let depth = |mut b: usize| {
            let mut d = 0;
            while let Some((p, _)) = parent[b] {
                b = p;
                d += 1;
            }
            d
        };
        let up = |b: usize| parent[b].map_or(b, |(p, _)| p);
        let mut ancestor = None;
        for &b in bodies {
            ancestor = Some(match ancestor {
                None => b,
                Some(a) => {
                    let (mut x, mut y) = (a, b);
                    let (mut dx, mut dy) = (depth(x), depth(y));
                    while dx > dy {
                        x = up(x);
                        dx -= 1;
                    }
                    while dy > dx {
                        y = up(y);
                        dy -= 1;
                    }
                    while x != y {
                        x = up(x);
                        y = up(y);
                    }
                    x
                }
            });
        }
        let Some(ancestor) = ancestor else {
            return Vec::new();
        };
        let mut set = Vec::new();
        for &b in bodies {
            let mut c = b;
            while c != ancestor {
                let Some((p, j)) = parent[c] else { break };
                set.extend(self.joints[j].transform.coordinates());
                c = p;
            }
        }
        loop {
            let before = set.len();
            for c in &self.couplers {
                if set.contains(&c.dependent) && !set.contains(&c.independent) {
                    set.push(c.independent);
                }
            }
            if set.len() == before {
                break;
            }
        }
        set.sort_unstable();
        set.dedup();
        set
    }

    /// Number of bodies including ground.
    pub fn body_count(&self) -> usize {
        self.body_count
    }

    /// Number of coordinates the transforms index into.
    pub fn coordinate_count(&self) -> usize {
        self.coordinate_count
    }

    /// The coupler constraints.
    pub fn couplers(&self) -> &[CoordinateCoupler] {
        &self.couplers
    }

    /// Joints in topological order with their original indices.
    pub fn joints(&self) -> impl Iterator<Item = (usize, &TreeJoint)> {
        self.order.iter().copied().zip(self.joints.iter())
    }

    /// Sets every dependent coordinate from its independent one (in place).
    pub fn apply_couplers(&self, q: &mut [f64]) {
        for c in &self.couplers {
            q[c.dependent] = c.function.value(q[c.independent]);
        }
    }

    /// Global pose of every body (index 0 = ground = identity) for coordinates `q` (length =
    /// coordinate count; dependent coordinates must already be resolved, see
    /// [`KinematicTree::apply_couplers`]).
    pub fn poses(&self, q: &[f64]) -> Vec<DAffine3> {
        let mut poses = Vec::new();
        self.poses_into(q, &mut poses);
        poses
    }

    /// [`KinematicTree::poses`] into `poses`, reusing its storage (resized to the body count).
    pub fn poses_into(&self, q: &[f64], poses: &mut Vec<DAffine3>) {
        poses.clear();
        poses.resize(self.body_count, DAffine3::IDENTITY);
        for (j, joint) in self.joints.iter().enumerate() {
            poses[joint.child] = poses[joint.parent] * self.joint_local(j, q);
        }
    }

    /// d(X_G,body)/dq_k for every body and coordinate: `result[body][k]`. With couplers, the
    /// column of an independent coordinate is the total derivative (its dependents follow).
    /// Only the columns of [`KinematicTree::body_dependence`] are computed; the others are zero.
    pub fn pose_partials(&self, q: &[f64], poses: &[DAffine3]) -> Vec<Vec<AffineDerivative>> {
        let mut d = Vec::new();
        self.pose_partials_into(q, poses, &mut d);
        d
    }

    /// [`KinematicTree::pose_partials`] into `d`, reusing its storage: `d` is reshaped to
    /// bodies × coordinates (zeros) when it has another shape, and afterwards only the columns
    /// of [`KinematicTree::body_dependence`] are written (the others are zero and stay so).
    /// Inputs: resolved coordinates `q` (rad or m) and the poses of [`KinematicTree::poses`].
    pub fn pose_partials_into(
        &self,
        q: &[f64],
        poses: &[DAffine3],
        d: &mut Vec<Vec<AffineDerivative>>,
    ) {
        self.shape_partials(d);
        for j in 0..self.joints.len() {
            let rotations = self.joints[j].transform.rotations(q);
            let local = self.joint_local_with(j, &rotations, q);
            self.joint_columns(
                j,
                q,
                &rotations,
                &local,
                &poses[self.joints[j].parent],
                d,
                None,
            );
        }
        self.chain_couplers(q, d, None);
    }

    /// [`KinematicTree::poses_into`] and [`KinematicTree::pose_partials_into`] in one pass over
    /// the joints (each joint's rotations and local transform computed once; same bits).
    pub fn poses_and_partials_into(
        &self,
        q: &[f64],
        poses: &mut Vec<DAffine3>,
        d: &mut Vec<Vec<AffineDerivative>>,
    ) {
        self.poses_and_partials_of(q, poses, d, None);
    }

    /// [`KinematicTree::poses_and_partials_into`] writing only the partial columns a caller
    /// reads: `columns[body * coordinate_count + k]` as closed by
    /// [`KinematicTree::close_partial_columns`]. Those columns get the same bits as with
    /// [`KinematicTree::poses_and_partials_into`]; the others are not written (they stay as they
    /// were: zero for a `d` shaped here and only ever used with the same `columns`).
    pub fn poses_and_partials_for_into(
        &self,
        q: &[f64],
        poses: &mut Vec<DAffine3>,
        d: &mut Vec<Vec<AffineDerivative>>,
        columns: &[bool],
    ) {
        self.poses_and_partials_of(q, poses, d, Some(columns));
    }

    fn poses_and_partials_of(
        &self,
        q: &[f64],
        poses: &mut Vec<DAffine3>,
        d: &mut Vec<Vec<AffineDerivative>>,
        columns: Option<&[bool]>,
    ) {
        poses.clear();
        poses.resize(self.body_count, DAffine3::IDENTITY);
        self.shape_partials(d);
        for (j, joint) in self.joints.iter().enumerate() {
            let rotations = joint.transform.rotations(q);
            let local = self.joint_local_with(j, &rotations, q);
            let parent = poses[joint.parent];
            poses[joint.child] = parent * local;
            self.joint_columns(j, q, &rotations, &local, &parent, d, columns);
        }
        self.chain_couplers(q, d, columns);
    }

    /// Closes a set of wanted pose-partial columns (`columns[body * coordinate_count + k]`,
    /// within [`KinematicTree::body_dependence`]) under what computing them reads: a child's
    /// column k reads its parent's column k, and a coupler's independent column reads the
    /// dependent's column of the same body. Returns the closed set.
    pub fn close_partial_columns(&self, mut columns: Vec<bool>) -> Vec<bool> {
        let n = self.coordinate_count;
        loop {
            let mut changed = false;
            for (j, joint) in self.joints.iter().enumerate().rev() {
                for &(k, kind) in &self.columns[j] {
                    let parent = joint.parent * n + k;
                    if columns[joint.child * n + k]
                        && kind != Column::Coupled
                        && self.depends[parent]
                        && !columns[parent]
                    {
                        columns[parent] = true;
                        changed = true;
                    }
                }
            }
            for c in &self.couplers {
                for b in 0..self.body_count {
                    let (ind, dep) = (b * n + c.independent, b * n + c.dependent);
                    if columns[ind] && self.depends[dep] && !columns[dep] {
                        columns[dep] = true;
                        changed = true;
                    }
                }
            }
            if !changed {
                return columns;
            }
        }
    }

    /// Reshapes `d` to bodies × coordinates of zeros unless it has that shape already.
    fn shape_partials(&self, d: &mut Vec<Vec<AffineDerivative>>) {
        let n = self.coordinate_count;
        if d.len() != self.body_count || d.iter().any(|b| b.len() != n) {
            *d = vec![vec![AffineDerivative::ZERO; n]; self.body_count];
        }
    }

    /// The pose-partial columns of joint `j`'s child (before couplers), by the product rule
    /// from its parent's (`parent_pose` = the parent's global pose) and the joint's own
    /// ∂X_FM/∂q_k (`rotations` and `local` of the joint at `q`); only the `columns` wanted
    /// when given.
    #[allow(clippy::too_many_arguments)]
    fn joint_columns(
        &self,
        j: usize,
        q: &[f64],
        rotations: &[DMat3; 3],
        local: &DAffine3,
        parent_pose: &DAffine3,
        d: &mut [Vec<AffineDerivative>],
        columns: Option<&[bool]>,
    ) {
        let n = self.coordinate_count;
        let joint = &self.joints[j];
        let right = self.child_offset_inverse[j];
        let left = joint.parent_offset;
        let (parent, child) = if joint.parent < joint.child {
            let (a, b) = d.split_at_mut(joint.child);
            (&a[joint.parent], &mut b[0])
        } else {
            let (a, b) = d.split_at_mut(joint.parent);
            (&b[0], &mut a[joint.child])
        };
        for &(k, column) in &self.columns[j] {
            if columns.is_some_and(|c| !c[joint.child * n + k]) {
                continue;
            }
            if column == Column::Coupled {
                // Only a coupler's chain rule writes this column.
                child[k] = AffineDerivative::ZERO;
                continue;
            }
            let dlocal = if column == Column::Own {
                let dfm = joint.transform.partial_with(rotations, q, k);
                AffineDerivative {
                    matrix: left.matrix3 * dfm.matrix * right.matrix3,
                    translation: left.matrix3 * (dfm.matrix * right.translation + dfm.translation),
                }
            } else {
                AffineDerivative::ZERO
            };
            child[k] = AffineDerivative::product(parent_pose, &parent[k], local, &dlocal);
        }
    }

    /// Chain rule through couplers: d/dq_i += f'(q_i)·∂/∂q_dep, for the bodies whose column of
    /// the dependent can be non-zero (only the independent `columns` wanted when given).
    fn chain_couplers(&self, q: &[f64], d: &mut [Vec<AffineDerivative>], columns: Option<&[bool]>) {
        let n = self.coordinate_count;
        for c in &self.couplers {
            let slope = c.function.value_and_slope(q[c.independent]).1;
            for (b, body) in d.iter_mut().enumerate() {
                if !self.depends[b * n + c.dependent]
                    || columns.is_some_and(|w| !w[b * n + c.independent])
                {
                    continue;
                }
                let dep = body[c.dependent];
                let ind = &mut body[c.independent];
                ind.matrix += dep.matrix * slope;
                ind.translation += dep.translation * slope;
            }
        }
    }

    /// X_parent,child = X_parent,F · X_FM(q) · X_child,M⁻¹ of joint `j` (topological order).
    fn joint_local(&self, j: usize, q: &[f64]) -> DAffine3 {
        self.joint_local_with(j, &self.joints[j].transform.rotations(q), q)
    }

    /// [`KinematicTree::joint_local`] given the joint's rotation factors at `q`.
    fn joint_local_with(&self, j: usize, rotations: &[DMat3; 3], q: &[f64]) -> DAffine3 {
        let joint = &self.joints[j];
        joint.parent_offset * joint.transform.pose_with(rotations, q) * self.child_offset_inverse[j]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::joint::JointType;
    use glam::DVec3;

    /// A pin joint on coordinate `k` from body `parent` to `child`, at the given parent and child
    /// offsets (m).
    fn pin_joint(
        parent: usize,
        child: usize,
        k: usize,
        parent_at: DVec3,
        child_at: DVec3,
    ) -> TreeJoint {
        TreeJoint {
            parent,
            child,
            parent_offset: DAffine3::from_translation(parent_at),
            child_offset: DAffine3::from_translation(child_at),
            transform: JointType::Pin.transform(&[k]).unwrap(),
        }
    }

    /// Two links of lengths 0.4 and 0.3 hanging along −y from pins at the origin and at the end of
    /// link 1: global pose against closed form.
    fn two_link() -> KinematicTree {
        let pin0 = TreeJoint {
            parent: 0,
            child: 1,
            parent_offset: DAffine3::IDENTITY,
            child_offset: DAffine3::IDENTITY,
            transform: JointType::Pin.transform(&[0]).unwrap(),
        };
        let pin1 = TreeJoint {
            parent: 1,
            child: 2,
            parent_offset: DAffine3::from_translation(DVec3::new(0.0, -0.4, 0.0)),
            child_offset: DAffine3::IDENTITY,
            transform: JointType::Pin.transform(&[1]).unwrap(),
        };
        // Given child-first to check the ordering.
        KinematicTree::new(3, 2, vec![pin1, pin0], vec![]).unwrap()
    }

    #[test]
    fn two_link_chain_matches_closed_form() {
        let tree = two_link();
        let (q1, q2) = (0.6_f64, -1.1_f64);
        let poses = tree.poses(&[q1, q2]);
        let tip_local = DVec3::new(0.0, -0.3, 0.0);
        let tip = poses[2].transform_point3(tip_local);
        let expected = DVec3::new(
            0.4 * q1.sin() + 0.3 * (q1 + q2).sin(),
            -0.4 * q1.cos() - 0.3 * (q1 + q2).cos(),
            0.0,
        );
        assert!((tip - expected).length() < 1e-12, "{tip} vs {expected}");
        let elbow = poses[2].translation;
        assert!((elbow - DVec3::new(0.4 * q1.sin(), -0.4 * q1.cos(), 0.0)).length() < 1e-12);
        // Jacobian of the tip against closed form.
        let d = tree.pose_partials(&[q1, q2], &poses);
        let dtip_dq1 = d[2][0].apply_point(tip_local);
        let dtip_dq2 = d[2][1].apply_point(tip_local);
        let e1 = DVec3::new(
            0.4 * q1.cos() + 0.3 * (q1 + q2).cos(),
            0.4 * q1.sin() + 0.3 * (q1 + q2).sin(),
            0.0,
        );
        let e2 = DVec3::new(0.3 * (q1 + q2).cos(), 0.3 * (q1 + q2).sin(), 0.0);
        assert!((dtip_dq1 - e1).length() < 1e-12);
        assert!((dtip_dq2 - e2).length() < 1e-12);
    }

    #[test]
    fn offsets_and_couplers_give_total_derivatives() {
        let two = two_link();
        let joints = two.joints().map(|(_, j)| j.clone()).collect();
        let coupler = CoordinateCoupler {
            dependent: 1,
            independent: 0,
            function: CoordinateFunction::Linear {
                slope: -0.5,
                intercept: 0.1,
            },
        };
        let tree = KinematicTree::new(3, 2, joints, vec![coupler]).unwrap();
        assert_eq!(tree.body_dependence(2), &[0, 1]);
        let mut q = [0.3, 0.0];
        tree.apply_couplers(&mut q);
        assert!((q[1] - (0.1 - 0.15)).abs() < 1e-15);
        let poses = tree.poses(&q);
        let d = tree.pose_partials(&q, &poses);
        let p = DVec3::new(0.05, -0.3, 0.02);
        let h = 1e-6;
        let place = |q0: f64| {
            let mut qq = [q0, 0.0];
            tree.apply_couplers(&mut qq);
            tree.poses(&qq)[2].transform_point3(p)
        };
        let fd = (place(q[0] + h) - place(q[0] - h)) / (2.0 * h);
        assert!((d[2][0].apply_point(p) - fd).length() < 1e-8);
    }

    /// A pelvis on a free joint-like pin chain (coordinates 0, 1), two legs (hip 2, knee 3;
    /// hip 4) and a coupler that drives coordinate 3 (the knee) from coordinate 0 in one case.
    #[test]
    fn relative_dependence_stops_at_the_common_ancestor() {
        let pin =
            |parent, child, k| pin_joint(parent, child, k, DVec3::new(0.0, -0.4, 0.0), DVec3::ZERO);
        // ground 0 → 1 (q0) → pelvis 2 (q1) → femur 3 (q2) → tibia 4 (q3); pelvis → femur' 5 (q4).
        let joints = vec![
            pin(0, 1, 0),
            pin(1, 2, 1),
            pin(2, 3, 2),
            pin(3, 4, 3),
            pin(2, 5, 4),
        ];
        let tree = KinematicTree::new(6, 5, joints.clone(), vec![]).unwrap();
        assert_eq!(tree.body_dependence(4), &[0, 1, 2, 3]);
        // pelvis → tibia: hip and knee only; the pelvis's own chain moves both rigidly.
        assert_eq!(tree.relative_dependence(&[2, 4]), vec![2, 3]);
        // femur → tibia: the knee only.
        assert_eq!(tree.relative_dependence(&[3, 4, 3]), vec![3]);
        // across the two legs: ancestor is the pelvis.
        assert_eq!(tree.relative_dependence(&[4, 5]), vec![2, 3, 4]);
        // one body, and none.
        assert_eq!(tree.relative_dependence(&[4]), Vec::<usize>::new());
        assert_eq!(tree.relative_dependence(&[]), Vec::<usize>::new());
        // with ground: the whole chain.
        assert_eq!(tree.relative_dependence(&[0, 4]), vec![0, 1, 2, 3]);
        // A coupler knee = f(q0): q0 now also bends the knee, so it changes femur → tibia.
        let coupler = CoordinateCoupler {
            dependent: 3,
            independent: 0,
            function: CoordinateFunction::Linear {
                slope: 0.5,
                intercept: 0.0,
            },
        };
        let coupled = KinematicTree::new(6, 5, joints, vec![coupler]).unwrap();
        assert_eq!(coupled.relative_dependence(&[3, 4]), vec![0, 3]);
        // And numerically: the tibia's pose relative to the femur does not move with q1
        // (above the ancestor) but does with q0 through the coupler.
        let relative = |q: [f64; 5]| {
            let mut q = q;
            coupled.apply_couplers(&mut q);
            let poses = coupled.poses(&q);
            (poses[3].inverse() * poses[4]).transform_point3(DVec3::new(0.1, -0.2, 0.0))
        };
        let base = relative([0.2, 0.3, 0.4, 0.0, 0.1]);
        assert!((relative([0.2, 0.9, 0.4, 0.0, 0.1]) - base).length() < 1e-15);
        assert!((relative([0.7, 0.3, 0.4, 0.0, 0.1]) - base).length() > 1e-3);
    }

    #[test]
    fn wanted_partial_columns_have_the_bits_of_all_columns() {
        let pin = |parent, child, k| {
            pin_joint(
                parent,
                child,
                k,
                DVec3::new(0.0, -0.4, 0.1),
                DVec3::new(0.02, 0.0, 0.0),
            )
        };
        let joints = vec![pin(0, 1, 0), pin(1, 2, 1), pin(2, 3, 2), pin(3, 4, 3)];
        let coupler = CoordinateCoupler {
            dependent: 3,
            independent: 2,
            function: CoordinateFunction::Linear {
                slope: -0.7,
                intercept: 0.05,
            },
        };
        let tree = KinematicTree::new(5, 4, joints, vec![coupler]).unwrap();
        let n = 4;
        let mut wanted = vec![false; 5 * n];
        wanted[4 * n + 2] = true; // body 4 about q2, which also drives q3 through the coupler
        let closed = tree.close_partial_columns(wanted);
        let set: Vec<(usize, usize)> = (0..5 * n)
            .filter(|i| closed[*i])
            .map(|i| (i / n, i % n))
            .collect();
        assert_eq!(set, vec![(3, 2), (4, 2), (4, 3)]);
        let mut q = vec![0.1, 0.2, 0.3, 0.0];
        tree.apply_couplers(&mut q);
        let (mut poses, mut all) = (Vec::new(), Vec::new());
        tree.poses_and_partials_into(&q, &mut poses, &mut all);
        let (mut poses2, mut some) = (Vec::new(), Vec::new());
        tree.poses_and_partials_for_into(&q, &mut poses2, &mut some, &closed);
        assert_eq!(poses, poses2);
        for (b, k) in set {
            assert_eq!(all[b][k], some[b][k], "body {b} about q{k}");
        }
        assert_eq!(
            some[4][0],
            AffineDerivative::ZERO,
            "unwanted columns are not written"
        );
        assert_ne!(all[4][0], AffineDerivative::ZERO);
    }

    #[test]
    fn malformed_trees_are_errors() {
        let j = |parent, child| TreeJoint {
            parent,
            child,
            parent_offset: DAffine3::IDENTITY,
            child_offset: DAffine3::IDENTITY,
            transform: SpatialTransform::weld(),
        };
        assert_eq!(
            KinematicTree::new(3, 0, vec![j(0, 1), j(2, 1)], vec![]).unwrap_err(),
            TreeError::TwoParents {
                body: 1,
                first: 0,
                second: 1
            }
        );
        assert_eq!(
            KinematicTree::new(3, 0, vec![j(1, 2), j(2, 1)], vec![]).unwrap_err(),
            TreeError::NotConnected(vec![0, 1])
        );
        assert_eq!(
            KinematicTree::new(2, 0, vec![j(1, 0)], vec![]).unwrap_err(),
            TreeError::GroundIsChild(0)
        );
        assert!(matches!(
            KinematicTree::new(2, 0, vec![j(0, 5)], vec![]),
            Err(TreeError::UnknownBody { .. })
        ));
    }
}
