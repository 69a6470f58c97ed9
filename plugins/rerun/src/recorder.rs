//! The recorder thread. Each tick the record system copies what the tick shows (poses, COM
//! inputs, muscle paths, activations, moment arms, the GRF) into a [`TickSnapshot`] and hands it
//! to this thread, which turns it into the buffered rows ([`RecordBuffer`]) and sends the chunks.
//! Building the rows was most of what the recording cost the tick (docs/performance.md,
//! "Recording", session 14); on its own thread it runs beside the next tick.
//!
//! The rows are the ones the record system built itself before: the same functions
//! ([`crate::record`]'s row builders), in the same order, with the same stamps; snapshots are
//! recorded in the order they were taken. [`Recorder::finish`] waits for every snapshot to be
//! recorded, flushes the buffer and returns the problems met. When the thread cannot be started
//! the recorder records on the calling thread instead ([`Recorder::inline`]).

use std::sync::Arc;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use glam::{DAffine3, DVec3};
use re_sdk::RecordingStream;
use re_sdk_types::TimelineName;
use re_sdk_types::components::Text;

use crate::columns::{RecordBuffer, Stamp};
use crate::convert::{finite, push_transform};
use crate::geometry::SegmentMass;
use crate::record::{
    grf_archetype, log, path, record_coms, record_moment_arms, record_muscle, stamp,
};
use crate::timelines::LOAD_FACTOR_TIMELINE;
use crate::{RecordOptions, RecordProblems, RecordTimelines};

/// Snapshots queued before the record system waits for the recorder (back-pressure).
const QUEUE: usize = 64;

/// A body as the tick left it (only bodies with a finite pose are taken).
#[derive(Debug, Clone)]
pub struct BodySnapshot {
    /// The body's name.
    pub name: String,
    /// Body frame → ground.
    pub pose: DAffine3,
    /// Its mass and COM, when the mass is positive and the COM finite.
    pub segment: Option<SegmentMass>,
}

/// A muscle as the tick left it.
#[derive(Debug, Clone)]
pub struct MuscleSnapshot {
    /// The muscle's name.
    pub name: String,
    /// Path points (ground, m).
    pub points: Vec<DVec3>,
    /// Wrap arcs (ground, m).
    pub arcs: Vec<Vec<DVec3>>,
    /// MTU length, m.
    pub length: f64,
    /// Activation, when known.
    pub activation: Option<f64>,
    /// Virtual-work moment arms about the model's coordinates (m), when computed.
    pub moment_arms: Option<Vec<f64>>,
}

/// Everything one tick records.
#[derive(Debug, Clone)]
pub struct TickSnapshot {
    /// The `tick` timeline value.
    pub tick: u64,
    /// Extra timelines stamped on the tick's rows.
    pub timelines: RecordTimelines,
    /// The load factor's timeline value, when the tick solved one.
    pub load_factor: Option<i64>,
    /// Bodies in query order.
    pub bodies: Vec<BodySnapshot>,
    /// Muscles in query order.
    pub muscles: Vec<MuscleSnapshot>,
    /// The model's coordinate names (the moment arms' order).
    pub coordinates: Arc<[String]>,
    /// The GRF: point of application and force (ground, m and N).
    pub grf: Option<(DVec3, DVec3)>,
    /// Body weight, N (≤ 0: unknown).
    pub weight: f64,
}

/// What the recorder keeps between ticks.
struct State {
    stream: RecordingStream,
    options: RecordOptions,
    buffer: RecordBuffer,
    problems: RecordProblems,
    /// The COM labels and the body names they were made for.
    com_labels: Vec<(String, Text)>,
}

impl State {
    fn new(stream: RecordingStream, buffer: RecordBuffer, options: RecordOptions) -> State {
        State {
            stream,
            options,
            buffer,
            problems: RecordProblems::default(),
            com_labels: Vec::new(),
        }
    }

    /// The rows of one tick (the record system's former body, COM, muscle and GRF parts).
    fn record(&mut self, snap: &TickSnapshot) {
        let State {
            stream,
            options,
            buffer,
            problems,
            com_labels,
        } = self;
        stamp(stream, snap.tick, &snap.timelines);
        let mut at = Stamp::new(snap.tick, &snap.timelines);
        if let Some(seq) = snap.load_factor {
            stream.set_time_sequence(LOAD_FACTOR_TIMELINE, seq);
            at.set(TimelineName::from_static_str(LOAD_FACTOR_TIMELINE), seq);
        }
        let mut segments = Vec::with_capacity(snap.bodies.len());
        for body in &snap.bodies {
            push_transform(&mut buffer.row(&["world", &body.name], &at), &body.pose);
            segments.extend(body.segment);
        }
        // The labels change only when the bodies do.
        let com_names = snap
            .bodies
            .iter()
            .filter(|b| b.segment.is_some())
            .map(|b| b.name.as_str());
        if !com_labels
            .iter()
            .map(|(n, _)| n.as_str())
            .eq(com_names.clone())
        {
            *com_labels = com_names
                .map(|n| (n.to_string(), Text::from(format!("COM {n}"))))
                .collect();
        }
        record_coms(buffer, &at, com_labels, &segments);
        buffer.flush_due(problems);
        // The muscles carry the tick and the extra timelines, not the load factor.
        stamp(stream, snap.tick, &snap.timelines);
        let at = Stamp::new(snap.tick, &snap.timelines);
        let coordinates: Vec<&str> = snap.coordinates.iter().map(String::as_str).collect();
        for m in &snap.muscles {
            record_muscle(
                buffer,
                &at,
                &m.name,
                &m.points,
                &m.arcs,
                m.length,
                m.activation,
                problems,
            );
            if let Some(arms) = &m.moment_arms {
                record_moment_arms(buffer, &at, &m.name, &coordinates, arms);
            }
        }
        buffer.flush_due(problems);
        if let Some((point, force)) = snap.grf {
            if !(finite(point) && finite(force)) {
                problems.push(format!(
                    "tick {}: the ground reaction force is not finite",
                    snap.tick
                ));
                return;
            }
            let per_newton = if snap.weight > 0.0 {
                options.grf_metres_per_body_weight / snap.weight
            } else {
                1e-3
            };
            log(
                stream,
                path(&["world", "grf"]),
                &grf_archetype(point, force, per_newton, snap.weight),
                false,
                problems,
            );
        }
    }

    /// Sends what is buffered and hands over the problems.
    fn finish(mut self) -> RecordProblems {
        self.buffer.flush(&mut self.problems);
        self.problems
    }
}

/// Records tick snapshots on a thread of its own, or inline (see the module).
pub struct Recorder(Mode);

enum Mode {
    Thread {
        tx: Option<SyncSender<TickSnapshot>>,
        thread: Option<JoinHandle<RecordProblems>>,
    },
    Inline(Option<Box<State>>),
}

impl Recorder {
    /// A recorder thread writing `buffer`'s rows to `stream`; inline when the thread cannot be
    /// started.
    pub fn start(
        stream: RecordingStream,
        buffer: RecordBuffer,
        options: RecordOptions,
    ) -> Recorder {
        let state = State::new(stream, buffer, options);
        let (tx, rx) = sync_channel(QUEUE);
        let state = Arc::new(std::sync::Mutex::new(Some(state)));
        let for_thread = Arc::clone(&state);
        let spawned = std::thread::Builder::new()
            .name("paleomech_recorder".into())
            .spawn(move || {
                let state = for_thread.lock().ok().and_then(|mut s| s.take());
                state.map_or_else(RecordProblems::default, |s| run(s, &rx))
            });
        match spawned {
            Ok(thread) => Recorder(Mode::Thread {
                tx: Some(tx),
                thread: Some(thread),
            }),
            // The closure never ran, so the state is still here.
            Err(_) => Recorder(Mode::Inline(
                state.lock().ok().and_then(|mut s| s.take()).map(Box::new),
            )),
        }
    }

    /// A recorder that records on the calling thread.
    pub fn inline(
        stream: RecordingStream,
        buffer: RecordBuffer,
        options: RecordOptions,
    ) -> Recorder {
        Recorder(Mode::Inline(Some(Box::new(State::new(
            stream, buffer, options,
        )))))
    }

    /// Records `snap` (queues it for the thread, which may wait while the queue is full).
    pub fn record(&mut self, snap: TickSnapshot) {
        match &mut self.0 {
            Mode::Thread { tx, .. } => {
                if let Some(tx) = tx {
                    // A closed queue means the thread panicked; `finish` reports it.
                    let _ = tx.send(snap);
                }
            }
            Mode::Inline(Some(state)) => state.record(&snap),
            Mode::Inline(None) => {}
        }
    }

    /// Waits until every snapshot is recorded, sends the buffered rows and returns the
    /// problems met.
    pub fn finish(mut self) -> RecordProblems {
        self.close()
    }

    fn close(&mut self) -> RecordProblems {
        match &mut self.0 {
            Mode::Thread { tx, thread } => {
                tx.take();
                match thread.take().map(JoinHandle::join) {
                    Some(Ok(problems)) => problems,
                    Some(Err(_)) => {
                        let mut problems = RecordProblems::default();
                        problems.push(
                            "the recorder thread panicked; the recording is incomplete".into(),
                        );
                        problems
                    }
                    None => RecordProblems::default(),
                }
            }
            Mode::Inline(state) => state
                .take()
                .map_or_else(RecordProblems::default, |s| s.finish()),
        }
    }
}

impl Drop for Recorder {
    /// Records what is queued and flushes (as dropping a [`RecordBuffer`] does).
    fn drop(&mut self) {
        self.close();
    }
}

/// The thread: records snapshots until the queue closes, then flushes.
fn run(mut state: State, rx: &Receiver<TickSnapshot>) -> RecordProblems {
    for snap in rx {
        state.record(&snap);
    }
    state.finish()
}
