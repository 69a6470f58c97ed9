//! Running a [`RomGrid`] over a [`RomJoint`]: the viable set, per-axis extremes, the ROM volume
//! with the cos(abduction) correction, suggested coordinate ranges, CSV and JSON summary output.
//!
//! **Connected region.** Besides the numbers of the whole viable set, the summary reports the
//! viable region connected to the neutral pose ([`ConnectedRegion`], [`connected_region`]): a
//! flood fill over the (flexion, abduction, rotation) index grid with the 6-neighbourhood (one
//! index step on one axis), where flexion and long-axis rotation wrap around (the last sample
//! neighbours the first) when their samples cover the full circle (`count · step ≥ 360°`);
//! abduction never wraps. The fill starts from the neutral pose (0, 0, 0) when it is a viable grid
//! pose, else from the viable pose nearest to it: smallest Euclidean distance in degrees, the
//! difference on a wrapping axis taken modulo 360° into [−180°, 180°], ties broken by the smaller
//! linear grid index. Scattered viable poses far from neutral (a femur swung clear of the pelvis)
//! do not widen it, so its extremes are the suggested coordinate ranges
//! ([`RomMap::coordinate_ranges`]); the whole set's stay in [`RomSummary::extremes`] and
//! [`RomMap::whole_set_coordinate_ranges`].
//!
//! The sweep runs in parallel with rayon; every pose is classified independently and the
//! results are collected by pose index, so the map is identical for any number of threads.

use std::io::Write;
use std::time::Instant;

use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::RomError;
use super::grid::{GridPose, RomGrid};
use super::viability::{PoseOutcome, PoseVerdict, RomJoint};

/// A progress callback: called from the worker threads with the number of poses just
/// classified (the counts add up to the grid's size).
pub type Progress<'a> = &'a (dyn Fn(u64) + Sync);

/// Options of a sweep.
#[derive(Clone, Copy, Default)]
pub struct MapOptions<'a> {
    /// Told how many poses have been classified, chunk by chunk (e.g. to draw a progress bar).
    pub progress: Option<Progress<'a>>,
}

impl std::fmt::Debug for MapOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MapOptions")
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// Smallest and largest viable angle of one axis (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxisExtremes {
    /// Smallest viable angle (degrees).
    pub min_deg: f64,
    /// Largest viable angle (degrees).
    pub max_deg: f64,
}

/// Per-axis extremes of the viable set (degrees); `None` when no pose is viable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RomExtremes {
    /// Flexion–extension (about z).
    pub flexion: AxisExtremes,
    /// Abduction–adduction (about y′).
    pub abduction: AxisExtremes,
    /// Long-axis rotation (about x″).
    pub rotation: AxisExtremes,
}

/// Coordinate ranges suggested by a map, radians, [min, max] per JCS axis: the per-axis
/// extremes of the connected viable region ([`RomMap::coordinate_ranges`]) or of the whole viable
/// set ([`RomMap::whole_set_coordinate_ranges`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoordinateRanges {
    /// Flexion range (rad).
    pub flexion: [f64; 2],
    /// Abduction range (rad).
    pub abduction: [f64; 2],
    /// Long-axis rotation range (rad).
    pub rotation: [f64; 2],
}

/// The viable region connected to the neutral pose: the flood fill of the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConnectedRegion {
    /// The pose the fill starts from: the neutral pose when viable, else the nearest viable pose.
    pub seed: GridPose,
    /// Linear grid index of `seed`.
    pub seed_index: usize,
    /// Whether the seed is the neutral pose (0, 0, 0).
    pub seed_is_neutral: bool,
    /// Euclidean distance of the seed from the neutral pose (degrees; wrapped differences on
    /// wrapping axes).
    pub seed_distance_deg: f64,
    /// Whether each axis wraps around in the fill: [flexion, abduction (never), rotation].
    pub wraps: [bool; 3],
    /// Number of poses in the region.
    pub poses: usize,
    /// Per-axis extremes of the region (degrees). On a wrapping axis the region's angles form
    /// one circular arc; it is reported as the interval [min, max] of that arc that contains the
    /// seed's angle, so `max_deg` may exceed the grid's largest angle (e.g. [150, 210]) or
    /// `min_deg` undercut its smallest when the region crosses ±180°; an arc holding every
    /// sample is reported as the grid's bounds.
    pub extremes: RomExtremes,
    /// The region's volume with the cos(abduction) correction (deg³).
    pub volume_deg3: f64,
    /// The same volume as a fraction of the corrected volume of the whole grid.
    pub volume_fraction: f64,
}

/// JSON summary of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RomSummary {
    /// Number of poses classified.
    pub poses: usize,
    /// Number of viable poses.
    pub viable: usize,
    /// Poses rejected for interpenetration.
    pub penetrating: usize,
    /// Poses rejected by the articulation criterion.
    pub disarticulated: usize,
    /// Wall-clock time of the sweep (s).
    pub seconds: f64,
    /// poses / seconds.
    pub poses_per_second: f64,
    /// Grid steps (degrees): [flexion, abduction, rotation].
    pub step_deg: [f64; 3],
    /// Per-axis extremes of the whole viable set (degrees; plain min/max of the sampled angles,
    /// scattered viable poses included); null when none is viable. See `connected` for the
    /// region connected to the neutral pose.
    pub extremes: Option<RomExtremes>,
    /// ROM volume of the whole viable set with the cos(abduction) correction (deg³):
    /// Σ_viable cos(b)·Δa·Δb·Δc.
    pub volume_deg3: f64,
    /// The same volume as a fraction of the corrected volume of the whole grid.
    pub volume_fraction: f64,
    /// The viable region connected to the neutral pose (see the module docs); null when no pose
    /// is viable.
    #[serde(default)]
    pub connected: Option<ConnectedRegion>,
    /// Whether the neutral pose (0, 0, 0) is viable, when it is a grid pose.
    pub neutral_viable: Option<bool>,
    /// Half-width of the translation box (mesh unit) when translations were optimised per pose,
    /// else null.
    #[serde(default)]
    pub translation_half_width: Option<f64>,
    /// Largest |translation| (mesh unit) over the viable poses when translations were
    /// optimised, else null.
    #[serde(default)]
    pub max_viable_translation: Option<f64>,
    /// The default applied when the map was made without explicit options, in words
    /// ([`super::DefaultApplied::describe`]; set by the caller, e.g. from
    /// [`super::PreparedJoint::default`]); null for explicit options.
    #[serde(default)]
    pub default_applied: Option<String>,
}

/// The result of a sweep: the grid, one verdict per pose (grid order) and the summary.
#[derive(Debug, Clone)]
pub struct RomMap {
    /// The grid that was swept.
    pub grid: RomGrid,
    /// Verdict of each pose, by linear grid index.
    pub verdicts: Vec<PoseVerdict>,
    /// The optimised translation of each pose (mesh unit, proximal joint frame; grid order)
    /// when the joint optimises translations, else `None`.
    pub translations: Option<Vec<DVec3>>,
    /// Summary numbers.
    pub summary: RomSummary,
}

/// Classifies every pose of `grid` for `joint`, in parallel, and summarises the result.
pub fn map_rom(joint: &RomJoint, grid: &RomGrid, options: MapOptions) -> RomMap {
    let n = grid.len();
    let start = Instant::now();
    // Smaller chunks when every pose runs a translation search (tens of collision tests).
    let chunk: usize = if joint.translation_search().is_some() {
        32
    } else {
        512
    };
    let chunks: Vec<Vec<PoseOutcome>> = (0..n.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let out: Vec<PoseOutcome> = (c * chunk..((c + 1) * chunk).min(n))
                .map(|i| joint.classify_pose(&grid.pose(i).rotation()))
                .collect();
            if let Some(progress) = options.progress {
                progress(out.len() as u64);
            }
            out
        })
        .collect();
    let outcomes: Vec<PoseOutcome> = chunks.into_iter().flatten().collect();
    let seconds = start.elapsed().as_secs_f64();
    let verdicts: Vec<PoseVerdict> = outcomes.iter().map(|o| o.verdict).collect();
    let mut summary = summarise(grid, &verdicts, seconds);
    let translations = joint.translation_search().map(|search| {
        summary.translation_half_width = Some(search.half_width);
        summary.max_viable_translation = outcomes
            .iter()
            .filter(|o| o.verdict.is_viable())
            .map(|o| o.translation.length())
            .reduce(f64::max);
        outcomes.iter().map(|o| o.translation).collect()
    });
    RomMap {
        grid: *grid,
        verdicts,
        translations,
        summary,
    }
}

/// Summary numbers of `verdicts` (grid order) over `grid`, with the sweep time `seconds`.
pub fn summarise(grid: &RomGrid, verdicts: &[PoseVerdict], seconds: f64) -> RomSummary {
    let mut viable = 0;
    let mut penetrating = 0;
    let mut disarticulated = 0;
    let mut ext: Option<RomExtremes> = None;
    let mut volume = 0.0;
    let mut total = 0.0;
    let cell = grid.flexion.step_deg * grid.abduction.step_deg * grid.rotation.step_deg;
    let mut neutral_viable = None;
    for (i, v) in verdicts.iter().enumerate() {
        let p = grid.pose(i);
        let w = p.abduction_deg.to_radians().cos().max(0.0) * cell;
        total += w;
        if p.flexion_deg.abs() < 1e-9 && p.abduction_deg.abs() < 1e-9 && p.rotation_deg.abs() < 1e-9
        {
            neutral_viable = Some(v.is_viable());
        }
        match v {
            PoseVerdict::Viable => {
                viable += 1;
                volume += w;
                ext = Some(extend(ext, &p));
            }
            PoseVerdict::Penetrating => penetrating += 1,
            PoseVerdict::Disarticulated { .. } => disarticulated += 1,
        }
    }
    RomSummary {
        poses: verdicts.len(),
        viable,
        penetrating,
        disarticulated,
        seconds,
        poses_per_second: if seconds > 0.0 {
            verdicts.len() as f64 / seconds
        } else {
            0.0
        },
        step_deg: [
            grid.flexion.step_deg,
            grid.abduction.step_deg,
            grid.rotation.step_deg,
        ],
        extremes: ext,
        volume_deg3: volume,
        volume_fraction: if total > 0.0 { volume / total } else { 0.0 },
        neutral_viable,
        connected: connected_region(grid, &viable_of(verdicts)),
        translation_half_width: None,
        max_viable_translation: None,
        default_applied: None,
    }
}

fn viable_of(verdicts: &[PoseVerdict]) -> Vec<bool> {
    verdicts.iter().map(PoseVerdict::is_viable).collect()
}

/// Whether an axis of `count` samples `step_deg` apart wraps around: its samples cover the full
/// circle (`count · step ≥ 360°`, 1e-9° tolerance) and there are at least two.
fn axis_wraps(a: &super::grid::AxisRange) -> bool {
    let n = a.count();
    n >= 2 && n as f64 * a.step_deg >= 360.0 - 1e-9
}

/// The viable region of `viable` (grid order) connected to the neutral pose, by the flood fill
/// of the module docs; `None` when no pose is viable. `volume_fraction` is relative to the
/// corrected volume of the whole grid.
pub fn connected_region(grid: &RomGrid, viable: &[bool]) -> Option<ConnectedRegion> {
    let counts = grid.counts();
    let axes = [grid.flexion, grid.abduction, grid.rotation];
    let wraps = [axis_wraps(&grid.flexion), false, axis_wraps(&grid.rotation)];
    // Seed: the viable pose nearest to neutral; ties by index (strict < keeps the first).
    let diff = |k: usize, x: f64| {
        if wraps[k] {
            let d = x.rem_euclid(360.0);
            if d > 180.0 { d - 360.0 } else { d }
        } else {
            x
        }
    };
    let mut seed: Option<(f64, usize)> = None;
    for (i, _) in viable.iter().enumerate().filter(|(_, v)| **v) {
        let p = grid.pose(i);
        let d2 = diff(0, p.flexion_deg).powi(2)
            + diff(1, p.abduction_deg).powi(2)
            + diff(2, p.rotation_deg).powi(2);
        if seed.is_none_or(|(best, _)| d2 < best) {
            seed = Some((d2, i));
        }
    }
    let (d2, seed_index) = seed?;
    // Flood fill (depth-first; the region does not depend on the order).
    let mut inside = vec![false; viable.len()];
    let mut stack = vec![seed_index];
    inside[seed_index] = true;
    let mut occupied = [
        vec![false; counts[0]],
        vec![false; counts[1]],
        vec![false; counts[2]],
    ];
    let cell = grid.flexion.step_deg * grid.abduction.step_deg * grid.rotation.step_deg;
    let (mut poses, mut volume, mut total) = (0usize, 0.0, 0.0);
    for i in 0..grid.len() {
        total += grid.pose(i).abduction_deg.to_radians().cos().max(0.0) * cell;
    }
    while let Some(i) = stack.pop() {
        poses += 1;
        volume += grid.pose(i).abduction_deg.to_radians().cos().max(0.0) * cell;
        let ijk = grid.split_index(i);
        for k in 0..3 {
            occupied[k][ijk[k]] = true;
            let n = counts[k];
            let mut step = |to: Option<usize>| {
                if let Some(t) = to {
                    let mut next = ijk;
                    next[k] = t;
                    let j = grid.index(next[0], next[1], next[2]);
                    if viable[j] && !inside[j] {
                        inside[j] = true;
                        stack.push(j);
                    }
                }
            };
            let down = match ijk[k] {
                0 if wraps[k] => Some(n - 1),
                0 => None,
                x => Some(x - 1),
            };
            let up = match ijk[k] + 1 {
                x if x < n => Some(x),
                _ if wraps[k] => Some(0),
                _ => None,
            };
            step(down);
            step(up);
        }
    }
    let seed_ijk = grid.split_index(seed_index);
    let arc = |k: usize| -> AxisExtremes {
        let occ = &occupied[k];
        let a = &axes[k];
        let n = occ.len();
        let first = occ.iter().position(|o| *o).unwrap_or(0);
        let last = occ.iter().rposition(|o| *o).unwrap_or(0);
        let plain = AxisExtremes {
            min_deg: a.value(first),
            max_deg: a.value(last),
        };
        // The occupied indices form one circular arc (the projection of a connected region);
        // it crosses the seam when both ends are occupied but not every sample is.
        if !wraps[k] || !occ[0] || !occ[n - 1] || occ.iter().all(|o| *o) {
            return plain;
        }
        let Some(gap) = occ.iter().position(|o| !*o) else {
            return plain;
        };
        let end = gap - 1; // last occupied index of the arc's part after the seam
        let start = occ.iter().rposition(|o| !*o).map_or(0, |g| g + 1);
        if seed_ijk[k] >= start {
            AxisExtremes {
                min_deg: a.value(start),
                max_deg: a.value(end) + 360.0,
            }
        } else {
            AxisExtremes {
                min_deg: a.value(start) - 360.0,
                max_deg: a.value(end),
            }
        }
    };
    Some(ConnectedRegion {
        seed: grid.pose(seed_index),
        seed_index,
        seed_is_neutral: d2 == 0.0,
        seed_distance_deg: d2.sqrt(),
        wraps,
        poses,
        extremes: RomExtremes {
            flexion: arc(0),
            abduction: arc(1),
            rotation: arc(2),
        },
        volume_deg3: volume,
        volume_fraction: if total > 0.0 { volume / total } else { 0.0 },
    })
}

fn extend(e: Option<RomExtremes>, p: &GridPose) -> RomExtremes {
    let one = |a: Option<AxisExtremes>, x: f64| match a {
        None => AxisExtremes {
            min_deg: x,
            max_deg: x,
        },
        Some(a) => AxisExtremes {
            min_deg: a.min_deg.min(x),
            max_deg: a.max_deg.max(x),
        },
    };
    RomExtremes {
        flexion: one(e.map(|e| e.flexion), p.flexion_deg),
        abduction: one(e.map(|e| e.abduction), p.abduction_deg),
        rotation: one(e.map(|e| e.rotation), p.rotation_deg),
    }
}

fn ranges_of(e: RomExtremes) -> CoordinateRanges {
    let r = |a: AxisExtremes| [a.min_deg.to_radians(), a.max_deg.to_radians()];
    CoordinateRanges {
        flexion: r(e.flexion),
        abduction: r(e.abduction),
        rotation: r(e.rotation),
    }
}

impl RomMap {
    /// Viability of each pose (grid order).
    pub fn viable(&self) -> Vec<bool> {
        self.verdicts.iter().map(|v| v.is_viable()).collect()
    }

    /// The viable poses (degrees), in grid order.
    pub fn viable_poses(&self) -> Vec<GridPose> {
        self.verdicts
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_viable())
            .map(|(i, _)| self.grid.pose(i))
            .collect()
    }

    /// The viable poses (degrees) with their translations (mesh unit; zero when translations
    /// were not optimised), in grid order.
    pub fn viable_poses_with_translations(&self) -> Vec<(GridPose, DVec3)> {
        self.verdicts
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_viable())
            .map(|(i, _)| {
                let t = self.translations.as_ref().map_or(DVec3::ZERO, |t| t[i]);
                (self.grid.pose(i), t)
            })
            .collect()
    }

    /// Suggested coordinate ranges (rad): the per-axis extremes of the viable region connected
    /// to the neutral pose ([`RomSummary::connected`]). Error when no pose is viable.
    pub fn coordinate_ranges(&self) -> Result<CoordinateRanges, RomError> {
        let e = self
            .summary
            .connected
            .map(|c| c.extremes)
            .ok_or(RomError::NoViablePose {
                poses: self.summary.poses,
            })?;
        Ok(ranges_of(e))
    }

    /// The coordinate ranges (rad) of the whole viable set's per-axis extremes
    /// ([`RomSummary::extremes`]), scattered viable poses included. Error when no pose is viable.
    pub fn whole_set_coordinate_ranges(&self) -> Result<CoordinateRanges, RomError> {
        let e = self.summary.extremes.ok_or(RomError::NoViablePose {
            poses: self.summary.poses,
        })?;
        Ok(ranges_of(e))
    }

    /// Writes the CSV `flexion_deg,abduction_deg,rotation_deg,viable` (one row per pose, grid
    /// order, viable as 1/0) to `out`; when translations were optimised, three more columns
    /// `tx_m,ty_m,tz_m` give each pose's translation (mesh unit, metres for OpenSim geometry;
    /// proximal joint frame; 0 for poses without a feasible translation).
    pub fn write_csv<W: Write>(&self, mut out: W) -> std::io::Result<()> {
        let mut out = std::io::BufWriter::new(&mut out);
        match &self.translations {
            None => writeln!(out, "flexion_deg,abduction_deg,rotation_deg,viable")?,
            Some(_) => writeln!(
                out,
                "flexion_deg,abduction_deg,rotation_deg,viable,tx_m,ty_m,tz_m"
            )?,
        }
        for (i, v) in self.verdicts.iter().enumerate() {
            let p = self.grid.pose(i);
            write!(
                out,
                "{},{},{},{}",
                p.flexion_deg,
                p.abduction_deg,
                p.rotation_deg,
                u8::from(v.is_viable())
            )?;
            if let Some(t) = &self.translations {
                write!(out, ",{},{},{}", t[i].x, t[i].y, t[i].z)?;
            }
            writeln!(out)?;
        }
        out.flush()
    }
}
