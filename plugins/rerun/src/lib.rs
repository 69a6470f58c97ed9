//! Rerun recordings of Paleomech simulations: a [`RerunPlugin`] that, in the
//! [`MechanicsSystems::Record`](paleomech_engine::ecs::MechanicsSystems::Record) set of every tick, streams the model to a Rerun viewer or saves it
//! as an `.rrd` file.
//!
//! # What is recorded (entity paths)
//! | path | archetype | when |
//! |---|---|---|
//! | `world` | `ViewCoordinates` (right-handed, y up) | static |
//! | `world/<body>` | `Transform3D` (body → ground) | every tick |
//! | `world/<body>/mesh` | `Mesh3D` (bone meshes in metres, body frame) | static |
//! | `world/<body>/joints/<joint>` | `Transform3D` + `TransformAxes3D` (joint frame on that body) | static |
//! | `world/<body>/wraps/<surface>` | `Transform3D` + translucent `Mesh3D` | static |
//! | `world/com/segments` | `Points3D` (segment COMs, labelled) | every tick |
//! | `world/com/whole_body` | `Points3D` (whole-body COM) | every tick |
//! | `world/muscles/<muscle>` | `LineStrips3D` coloured by activation + `Points3D` path points | every tick |
//! | `world/muscles/<muscle>/wrap_arcs` | `LineStrips3D` | every tick (when wrapping) |
//! | `world/grf` | `Arrows3D` | every tick (when the resource exists) |
//! | `plots/activation/<muscle>`, `plots/length/<muscle>` | `Scalars` | every tick |
//! | `plots/moment_arm/<muscle>/<coordinate>` | `Scalars` (non-zero virtual-work moment arms, m) | every tick |
//! | `plots/load_factor` | `Scalars` | [`record_load_factor`] |
//! | `legend/activation` | `TextDocument` | static |
//! | `world/<body>/build/…` | fitted vertices, primitives and frames of the build steps ([`build`]) | static, when `paleomech run` builds |
//!
//! What never changes is logged once, statically. Each tick the record system copies what the
//! tick shows into a snapshot for the [`Recorder`] ([`recorder`]), whose thread builds the rows
//! in a [`RecordBuffer`] ([`columns`]): one row per entity per tick, with the components a `log`
//! call per archetype would record, sent as one chunk per entity when the buffer flushes. Files
//! are written uncompressed by [`rrd_file`].
//!
//! Timelines: `tick` (sequence, the `Tick` resource), `load_factor_milli` (λ × 1000, see
//! [`record_load_factor`]) and one per swept coordinate (see [`sweep_timeline`]).
//!
//! All engine values are f64 glam 0.33; they cross into Rerun as `[f32; 3]` arrays
//! ([`convert`]), so Rerun's own glam never meets the engine's.

pub mod build;
pub mod columns;
pub mod convert;
pub mod flat;
pub mod geometry;
pub mod record;
pub mod recorder;
pub mod rrd_file;
pub mod sink;
pub mod timelines;

use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Duration;

use bevy_ecs::prelude::*;
use paleomech_engine::ecs::{Plugin, Sim};

pub use columns::{RecordBuffer, Stamp};
pub use recorder::Recorder;
pub use sink::{RERUN_VERSION, RecordError, Recording, RecordingSink, find_on_path, viewer_url};
pub use timelines::{
    LOAD_FACTOR_TIMELINE, TICK_TIMELINE, clear_timeline, load_factor_sequence,
    record_coordinate_sweep, record_load_factor, set_load_factor, set_sweep_coordinate,
    sweep_sequence, sweep_timeline,
};

/// Display settings of a recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordOptions {
    /// Length of the joint-frame axes, m.
    pub axis_length: f64,
    /// Length of the GRF arrow per body weight of force, m/BW (body weight = total model mass × g).
    pub grf_metres_per_body_weight: f64,
    /// Gravitational acceleration used for body weight, m/s².
    pub gravity: f64,
    /// Divisions around a wrap surface's main circle in its display mesh.
    pub wrap_segments: u32,
    /// Opacity of wrap surfaces, 0–255.
    pub wrap_alpha: u8,
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions {
            axis_length: 0.05,
            grf_metres_per_body_weight: 0.5,
            gravity: 9.81,
            wrap_segments: 32,
            wrap_alpha: 80,
        }
    }
}

/// The plugin: opens its sink in [`RerunPlugin::new`] (so a bad sink fails before any analysis)
/// and, when added to a [`Sim`], inserts the [`RerunRecording`] resource and the record systems.
/// With [`RecordingSink::None`] it adds nothing.
///
/// A plugin hands its recording to the first `Sim` it is added to; end the run with
/// [`finish_recording`] to flush and (for files) move the `.rrd` into place.
#[derive(Debug)]
pub struct RerunPlugin {
    recording: Mutex<Option<Recording>>,
    options: RecordOptions,
}

impl RerunPlugin {
    /// Opens `sink` with the application id `paleomech`. Errors: an unwritable or invalid file
    /// path, no `rerun` binary for [`RecordingSink::Spawn`], a malformed `Connect` address.
    pub fn new(sink: RecordingSink) -> Result<RerunPlugin, RecordError> {
        RerunPlugin::with_app_id(sink, "paleomech")
    }

    /// As [`RerunPlugin::new`] with a chosen application id (the viewer groups recordings by it).
    pub fn with_app_id(sink: RecordingSink, app_id: &str) -> Result<RerunPlugin, RecordError> {
        Ok(RerunPlugin {
            recording: Mutex::new(Recording::open(&sink, app_id)?),
            options: RecordOptions::default(),
        })
    }

    /// Replaces the display settings.
    pub fn with_options(mut self, options: RecordOptions) -> RerunPlugin {
        self.options = options;
        self
    }

    /// A handle on the Rerun stream, for logging outside the tick (e.g. [`record_load_factor`]);
    /// `None` when recording is off or the plugin was already added to a `Sim`.
    pub fn stream(&self) -> Option<re_sdk::RecordingStream> {
        self.recording
            .lock()
            .ok()?
            .as_ref()
            .map(|r| r.stream().clone())
    }
}

impl Plugin for RerunPlugin {
    fn build(&self, sim: &mut Sim) {
        let Some(recording) = self.recording.lock().ok().and_then(|mut r| r.take()) else {
            return;
        };
        // A viewer shows the ticks within the SDK's own delay for viewers, 8 ms; a file is
        // written in few, large chunks.
        let interval = recording
            .target()
            .is_none()
            .then_some(Duration::from_millis(8));
        let buffer = RecordBuffer::new(recording.stream().clone(), interval);
        sim.world.insert_resource(RecorderResource(Recorder::start(
            recording.stream().clone(),
            buffer,
            self.options,
        )));
        sim.world.insert_resource(RerunRecording {
            recording,
            options: self.options,
        });
        sim.world.init_resource::<RecordTimelines>();
        sim.world.init_resource::<RecordProblems>();
        record::add_systems(sim);
    }
}

/// Resource: the [`Recorder`] that turns each tick's snapshot into rows.
#[derive(Resource)]
pub struct RecorderResource(pub Recorder);

/// Resource: the open recording and its display settings.
#[derive(Resource, Debug)]
pub struct RerunRecording {
    /// The recording.
    pub recording: Recording,
    /// Display settings.
    pub options: RecordOptions,
}

/// Resource: extra timelines stamped on everything the record systems log this tick
/// (timeline name → sequence value), e.g. the load factor or a swept coordinate.
#[derive(Resource, Debug, Clone, Default, PartialEq, Eq)]
pub struct RecordTimelines(pub std::collections::BTreeMap<String, i64>);

/// Resource: problems met while recording (unreadable meshes, non-finite values, SDK errors),
/// in the order met; reported by [`finish_recording`]. At most [`MAX_PROBLEMS`] are kept.
#[derive(Resource, Debug, Clone, Default, PartialEq, Eq)]
pub struct RecordProblems(pub Vec<String>);

/// The most problems [`RecordProblems`] keeps.
pub const MAX_PROBLEMS: usize = 100;

impl RecordProblems {
    /// Adds a problem unless the list is full or already holds the same message.
    pub fn push(&mut self, message: String) {
        if self.0.len() < MAX_PROBLEMS && !self.0.contains(&message) {
            self.0.push(message);
        }
    }
}

/// What a finished recording produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingSummary {
    /// The `.rrd` file written (file sinks only).
    pub path: Option<PathBuf>,
    /// Problems met while recording (the recording is still complete otherwise); show them to
    /// the user as warnings.
    pub problems: Vec<String>,
}

/// Ends the recording of `sim`: waits for the [`Recorder`] to record every tick and send its
/// rows, removes the [`RerunRecording`] resource, flushes, closes the sink and renames a file
/// sink's temporary file to its final name. Returns `Ok` with no path when the sim has no recording (e.g.
/// `--no-recording`).
pub fn finish_recording(sim: &mut Sim) -> Result<RecordingSummary, RecordError> {
    let mut problems = sim
        .world
        .remove_resource::<RecordProblems>()
        .unwrap_or_default();
    if let Some(recorder) = sim.world.remove_resource::<RecorderResource>() {
        for p in recorder.0.finish().0 {
            problems.push(p);
        }
    }
    let problems = problems.0;
    let Some(rec) = sim.world.remove_resource::<RerunRecording>() else {
        return Ok(RecordingSummary {
            path: None,
            problems,
        });
    };
    let path = rec.recording.finish()?;
    Ok(RecordingSummary { path, problems })
}
