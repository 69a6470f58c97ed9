//! Running a [`RomGrid`] over a [`RomJoint`]: the viable set, per-axis extremes, the ROM volume
//! with the cos(abduction) correction, suggested coordinate ranges, CSV and JSON summary output.
//!
//! The sweep runs in parallel with rayon; every pose is classified independently and the
//! results are collected by pose index, so the map is identical for any number of threads.

use std::io::{IsTerminal, Write};
use std::time::Instant;

use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::RomError;
use super::grid::{GridPose, RomGrid};
use super::viability::{PoseOutcome, PoseVerdict, RomJoint};

/// Options of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MapOptions {
    /// Draw an indicatif progress bar on stderr (only when stderr is a terminal).
    pub progress: bool,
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
/// extremes of the viable set (the bounding box of the viable cloud).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoordinateRanges {
    /// Flexion range (rad).
    pub flexion: [f64; 2],
    /// Abduction range (rad).
    pub abduction: [f64; 2],
    /// Long-axis rotation range (rad).
    pub rotation: [f64; 2],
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
    /// Per-axis extremes of the viable set (degrees); null when none is viable.
    pub extremes: Option<RomExtremes>,
    /// ROM volume with the cos(abduction) correction (deg³): Σ_viable cos(b)·Δa·Δb·Δc.
    pub volume_deg3: f64,
    /// The same volume as a fraction of the corrected volume of the whole grid.
    pub volume_fraction: f64,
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
    let bar = if options.progress && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(n as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} poses  {per_sec}  eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(bar)
    } else {
        None
    };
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
            if let Some(b) = &bar {
                b.inc(out.len() as u64);
            }
            out
        })
        .collect();
    let outcomes: Vec<PoseOutcome> = chunks.into_iter().flatten().collect();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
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
        translation_half_width: None,
        max_viable_translation: None,
    }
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

    /// Suggested coordinate ranges (rad): the per-axis extremes of the viable set. Error when
    /// no pose is viable.
    pub fn coordinate_ranges(&self) -> Result<CoordinateRanges, RomError> {
        let e = self.summary.extremes.ok_or(RomError::NoViablePose {
            poses: self.summary.poses,
        })?;
        let r = |a: AxisExtremes| [a.min_deg.to_radians(), a.max_deg.to_radians()];
        Ok(CoordinateRanges {
            flexion: r(e.flexion),
            abduction: r(e.abduction),
            rotation: r(e.rotation),
        })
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
