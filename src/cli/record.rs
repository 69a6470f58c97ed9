//! The Rerun recording of `paleomech run`: the model at its default pose, then every study
//! combination as it is solved by the ECS stages (posture → paths and moment arms → loads →
//! maximal load λ* → static optimisation at λ* → activations), one tick each, on the `tick` and
//! `load_factor_milli` timelines; then every combination's forward-dynamics replay ([`paleomech_rapier::replay_study`]) on its own
//! timeline, [`REPLAY_TIMELINE`], under `replay/<posture>/<variant>/…`:
//!
//! | path | archetype |
//! |---|---|
//! | `replay/<posture>/<variant>/<body>` | `Transform3D` (body → ground) every sample, `TransformAxes3D` static |
//! | `replay/<posture>/<variant>/skeleton` | `LineStrips3D`: parent → child body origins, every sample |
//! | `plots/replay/<posture>/<variant>/<coordinate>` | `Scalars`: q(t) − q(0) of each free coordinate (deg or m) |

use std::path::PathBuf;

use glam::DAffine3;
use paleomech_engine::ecs::Sim;
use paleomech_engine::model::build_tree;
use paleomech_engine::model::{CoordinateKind, Model};
use paleomech_rerun::convert::{finite_pose, push_transform, vec3};
use paleomech_rerun::record::{log, path};
use paleomech_rerun::{
    RecordBuffer, RecordProblems, Recording, RecordingSink, RerunPlugin, RerunRecording, Stamp,
    finish_recording,
};
use re_sdk_types::archetypes::{LineStrips3D, Scalars, TransformAxes3D};
use re_sdk_types::components::Scalar;

use super::CliError;
use paleomech_rapier::CombinationReplay;

/// The timeline of the forward-dynamics replays: sequence = replay time in µs, round(t·10⁶).
pub const REPLAY_TIMELINE: &str = "replay_time_us";

/// Length of the body axes drawn in a replay, m.
const REPLAY_AXIS_LENGTH: f32 = 0.03;

/// Fraction of λ* at which each study combination's activations are solved for the recording:
/// just inside the feasible set, where the static optimisation still solves (at λ* itself the
/// feasible set is a single point).
pub const ACTIVATIONS_AT: f64 = 1.0 - 1e-6;

/// Opens `sink` before any analysis runs, so an unwritable file or a bad address fails early;
/// `None` when recording is off.
pub fn open(sink: RecordingSink) -> Result<Option<RerunPlugin>, CliError> {
    if matches!(sink, RecordingSink::None) {
        return Ok(None);
    }
    RerunPlugin::new(sink)
        .map(Some)
        .map_err(|e| CliError::user(e.to_string()))
}

/// Logs the build steps (fitted vertices, primitives, frames) statically into `sim`'s recording,
/// when it has one; problems are printed as warnings.
pub fn record_build(sim: &Sim, build: &paleomech_engine::build::BuildLog) {
    if let Some(rec) = sim.world.get_resource::<RerunRecording>() {
        let mut problems = RecordProblems::default();
        paleomech_rerun::build::record_build(rec.recording.stream(), build, &mut problems);
        for p in &problems.0 {
            eprintln!("warning: recording: {p}");
        }
    }
}

/// Finishes the recording of `sim` (whose ticks were recorded by the [`RerunPlugin`] as they
/// ran: the default pose, then every study combination) after logging the forward-dynamics
/// `replays` of `model`'s study, when given; returns the `.rrd` path for a file sink.
pub fn finish(
    sim: &mut Sim,
    model: &Model,
    replays: Option<&[CombinationReplay]>,
) -> Result<Option<PathBuf>, CliError> {
    let mut replay_problems = RecordProblems::default();
    if let Some(replays) = replays
        && let Some(rec) = sim.world.get_resource::<RerunRecording>()
    {
        record_replays(&rec.recording, model, replays, &mut replay_problems);
    }
    let summary = finish_recording(sim).map_err(|e| CliError::user(e.to_string()))?;
    for p in summary.problems.iter().chain(&replay_problems.0) {
        eprintln!("warning: recording: {p}");
    }
    Ok(summary.path)
}

/// Logs every replay of `replays` (trajectories of `model`'s coordinates, rad or m, over t in s)
/// on the calling thread at every sample, on the [`REPLAY_TIMELINE`] only: body poses, a stick
/// skeleton and the drift of each free coordinate (see the module table). Problems (a pose that
/// is not finite, a model whose joints do not form a tree, SDK errors) go to `problems`; the
/// other replays are still recorded. Returns the number of samples logged.
pub fn record_replays(
    recording: &Recording,
    model: &Model,
    replays: &[CombinationReplay],
    problems: &mut RecordProblems,
) -> usize {
    let tree = match build_tree(model) {
        Ok(t) => t,
        Err(e) => {
            problems.push(format!("replays not recorded: {e}"));
            return 0;
        }
    };
    let joints: Vec<(usize, usize)> = tree
        .joints()
        .map(|(_, tj)| (tj.parent, tj.child))
        .filter(|(p, _)| *p > 0)
        .collect();
    let moving: Vec<usize> = (0..model.coordinates.len())
        .filter(|k| !model.coordinates[*k].locked)
        .collect();
    let rec = recording.stream();
    // Per-sample rows go into columns (one chunk per entity, as the study ticks are sent);
    // the static body axes are logged once per replay.
    let mut buffer = RecordBuffer::new(rec.clone(), None);
    let mut samples = 0;
    for r in replays {
        let root = ["replay", r.posture.as_str(), r.variant.as_str()];
        for b in 1..=model.bodies.len() {
            let name = model.bodies[b - 1].name.as_str();
            log(
                rec,
                path(&[root[0], root[1], root[2], name]),
                &TransformAxes3D::new(REPLAY_AXIS_LENGTH),
                true,
                problems,
            );
        }
        let Some((_, q_start)) = r.trajectory.first() else {
            continue;
        };
        for (t, q) in &r.trajectory {
            if q.len() != model.coordinates.len() || !t.is_finite() {
                problems.push(format!(
                    "replay {}/{}: a sample at t = {t} s does not fit the model; skipped",
                    r.posture, r.variant
                ));
                continue;
            }
            let poses: Vec<DAffine3> = tree.poses(q);
            if !poses.iter().all(finite_pose) {
                problems.push(format!(
                    "replay {}/{}: non-finite pose at t = {t} s; sample skipped",
                    r.posture, r.variant
                ));
                continue;
            }
            let at = Stamp::single(REPLAY_TIMELINE, (t * 1e6).round() as i64);
            for (b, pose) in poses.iter().enumerate().skip(1) {
                let name = model.bodies[b - 1].name.as_str();
                push_transform(
                    &mut buffer.row(&[root[0], root[1], root[2], name], &at),
                    pose,
                );
            }
            buffer
                .row(&[root[0], root[1], root[2], "skeleton"], &at)
                .push_strips(
                    LineStrips3D::descriptor_strips(),
                    joints
                        .iter()
                        .map(|&(p, c)| [vec3(poses[p].translation), vec3(poses[c].translation)]),
                );
            for &k in &moving {
                let c = &model.coordinates[k];
                let d = q[k] - q_start[k];
                let shown = match c.kind {
                    CoordinateKind::Rotational => d.to_degrees(),
                    CoordinateKind::Translational => d,
                };
                buffer
                    .row(&["plots", "replay", root[1], root[2], c.name.as_str()], &at)
                    .push_flat(Scalars::descriptor_scalars(), [Scalar::from(shown)]);
            }
            buffer.flush_due(problems);
            samples += 1;
        }
    }
    buffer.flush(problems);
    rec.reset_time();
    samples
}
