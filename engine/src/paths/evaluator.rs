//! Lengths and moment arms of every muscle, the numbers an analysis needs, without the display
//! data of [`PathModel::evaluate`] (current points, wrap arcs) and without allocating once the
//! buffers have grown: one pose at a time ([`PathModel::evaluate_values`]) or many poses across
//! rayon's threads ([`PathModel::evaluate_many`]).
//!
//! The numbers are those of [`PathModel::evaluate`], bit for bit: the same assembly and the same
//! virtual-work sums, computed once per pose for the body poses and pose partials that every
//! muscle shares, and for each muscle only over the coordinates its path spans
//! ([`PathModel::muscle_coordinates`]; its other moment arms are exactly zero).

use glam::DAffine3;
use rayon::prelude::*;

use crate::kinematics::spatial_transform::AffineDerivative;
use crate::model::Model;
use crate::sweep::random::uniform;

use super::path::{MuscleWork, PathModel, WrapHistory};

/// Lengths (m) and moment arms (m, or dimensionless for translational coordinates) of every
/// muscle at one pose.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PathValues {
    /// MTU length of each muscle, model order, m.
    pub lengths: Vec<f64>,
    /// Moment arms r = −∂L/∂q, muscle-major: `moment_arms[i * coordinates + k]` is muscle i's
    /// about coordinate k.
    pub moment_arms: Vec<f64>,
    /// Number of model coordinates (the row length of `moment_arms`).
    pub coordinates: usize,
}

impl PathValues {
    /// Zeroed values shaped for `pm`.
    pub fn new(pm: &PathModel) -> PathValues {
        let (m, n) = (pm.muscle_count(), pm.tree().coordinate_count());
        PathValues {
            lengths: vec![0.0; m],
            moment_arms: vec![0.0; m * n],
            coordinates: n,
        }
    }

    /// Moment arms of muscle `i` about every coordinate.
    pub fn moment_arms_of(&self, i: usize) -> &[f64] {
        &self.moment_arms[i * self.coordinates..(i + 1) * self.coordinates]
    }
}

/// Buffers of one evaluation: resolved coordinates, body poses, pose partials and one muscle's
/// assembly. Make one per thread and reuse it.
#[derive(Debug, Clone, Default)]
pub struct PathScratch {
    q: Vec<f64>,
    poses: Vec<DAffine3>,
    partials: Vec<Vec<AffineDerivative>>,
    work: MuscleWork,
}

impl PathScratch {
    /// Empty buffers (they grow on first use).
    pub fn new() -> PathScratch {
        PathScratch::default()
    }
}

impl PathModel {
    /// Lengths and moment arms of every muscle at coordinates `q` (rad or m, model order;
    /// dependent coordinates are resolved here) into `out` (reshaped when it does not fit this
    /// model). `history` is read and updated as by [`PathModel::evaluate`] (evaluate poses in
    /// order with one history); `scratch` only holds buffers.
    pub fn evaluate_values(
        &self,
        q: &[f64],
        history: &mut WrapHistory,
        scratch: &mut PathScratch,
        out: &mut PathValues,
    ) {
        let tree = self.tree();
        let (m, n) = (self.muscle_count(), tree.coordinate_count());
        if out.lengths.len() != m || out.moment_arms.len() != m * n || out.coordinates != n {
            *out = PathValues::new(self);
        }
        let PathScratch {
            q: qs,
            poses,
            partials,
            work,
        } = scratch;
        qs.clear();
        qs.extend_from_slice(q);
        tree.apply_couplers(qs);
        tree.poses_and_partials_for_into(qs, poses, partials, self.partial_columns());
        for (i, length) in out.lengths.iter_mut().enumerate() {
            let arms = &mut out.moment_arms[i * n..(i + 1) * n];
            *length = self.muscle_values(i, qs, poses, partials, history, work, false, arms);
        }
    }

    /// Lengths and moment arms of every muscle at every pose of `qs`, spread over the threads of
    /// the current rayon pool (run it inside `ThreadPool::install` to choose their number).
    /// Each pose is evaluated on its own, from an empty [`WrapHistory`], so the result does not
    /// depend on the order or the number of threads: `result[p]` equals
    /// [`PathModel::evaluate_values`] at `qs[p]` with `WrapHistory::new`.
    pub fn evaluate_many(&self, qs: &[Vec<f64>]) -> Vec<PathValues> {
        // Chunks of poses share one set of buffers (a few chunks per thread balance the load).
        let chunk = qs.len().div_ceil(4 * rayon::current_num_threads()).max(1);
        let chunks: Vec<Vec<PathValues>> = qs
            .par_chunks(chunk)
            .map(|poses| {
                let mut history = WrapHistory::new(self);
                let mut scratch = PathScratch::new();
                poses
                    .iter()
                    .map(|q| {
                        history.clear();
                        let mut out = PathValues::new(self);
                        self.evaluate_values(q, &mut history, &mut scratch, &mut out);
                        out
                    })
                    .collect()
            })
            .collect();
        chunks.into_iter().flatten().collect()
    }
}

/// `n` poses of `model` uniform in the coordinate ranges (rad or m, model order), locked
/// coordinates at their default (dependent coordinates are resolved by the evaluation). Draw
/// (pose i, coordinate k) is [`uniform`]`(seed, k, i)`: the same poses on every machine, for
/// benchmarks and equality tests.
pub fn uniform_poses(model: &Model, n: usize, seed: u64) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| {
            model
                .coordinates
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    if c.locked {
                        c.default
                    } else {
                        let u = uniform(seed, k as u64, i as u64);
                        c.range[0] + u * (c.range[1] - c.range[0])
                    }
                })
                .collect()
        })
        .collect()
}

/// FNV-1a (64-bit) over the bits of numbers: two evaluations are identical to the last bit
/// exactly when their digests of the same sequence agree (up to a 2⁻⁶⁴ chance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BitsDigest(pub u64);

impl Default for BitsDigest {
    fn default() -> BitsDigest {
        BitsDigest(0xcbf2_9ce4_8422_2325)
    }
}

impl BitsDigest {
    /// Adds the eight bytes of `v`'s bits (little-endian).
    pub fn add(&mut self, v: f64) {
        for b in v.to_bits().to_le_bytes() {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// Adds muscle by muscle its length, then its moment arms in coordinate order.
    pub fn add_values(&mut self, values: &PathValues) {
        for (i, length) in values.lengths.iter().enumerate() {
            self.add(*length);
            values.moment_arms_of(i).iter().for_each(|a| self.add(*a));
        }
    }
}
