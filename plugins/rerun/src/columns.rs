//! Per-tick data in columns: the record systems append one row per entity per tick to typed
//! component columns ([`RecordBuffer::row`]), and the buffer sends each entity's rows as one
//! Rerun chunk (`RecordingStream::send_columns`) when it flushes: when it holds [`MAX_BYTES`] of
//! values, when the recording finishes and, for a viewer, every [`RecordBuffer::interval`] of
//! wall time (8 ms, the SDK's `LOW_LATENCY` delay for live viewers). A file gets few, large
//! chunks: the SDK's encoder has a cost per chunk (schema, footer entry) that showed in the
//! profile.
//!
//! A row holds the same components, values and timelines that one `log` call per archetype
//! would have recorded at that tick (the archetypes' own descriptors and serialisation, applied
//! to all buffered rows at once), so a decoder sees the same entities, archetypes, timelines and
//! per-tick values. What it saves is the per-call work of the SDK's row path: serialising every
//! component of every archetype on every tick, building the entity path, stamping the row and
//! re-assembling the rows into chunks in the batcher thread.

use std::any::Any;
use std::borrow::Cow;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hash, Hasher};
use std::sync::Arc;
use std::time::{Duration, Instant};

use bevy_ecs::prelude::*;
use re_sdk::external::arrow::array::ListArray;
use re_sdk::external::arrow::buffer::OffsetBuffer;
use re_sdk::external::arrow::datatypes::DataType;
use re_sdk::external::arrow::error::ArrowError;
use re_sdk::log::TimeColumn;
use re_sdk::{
    ComponentDescriptor, EntityPath, Loggable, RecordingStream, SerializationResult,
    SerializedComponentBatch, SerializedComponentColumn, TimelineName,
};
use re_sdk_types::components::{LineStrip3D, Text};
use re_sdk_types::datatypes::Vec3D;

use crate::RecordTimelines;
use crate::flat::{Flat, Native, flat_array};
use crate::timelines::TICK_TIMELINE;

/// The most bytes of component values (all entities together) held before the buffer flushes.
pub const MAX_BYTES: usize = 16 << 20;

/// The timelines of a row: `(timeline, sequence value)` in name order, as the record systems'
/// `stamp` sets them on the stream.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Stamp(Vec<(TimelineName, i64)>);

impl Stamp {
    /// The `tick` timeline at `tick` plus every timeline of `timelines` (an empty name, which
    /// Rerun refuses, is left out).
    pub fn new(tick: u64, timelines: &RecordTimelines) -> Stamp {
        let mut stamp = Stamp(Vec::with_capacity(timelines.0.len() + 1));
        stamp.set(
            TimelineName::from_static_str(TICK_TIMELINE),
            i64::try_from(tick).unwrap_or(i64::MAX),
        );
        for (name, value) in &timelines.0 {
            if let Ok(timeline) = TimelineName::try_new(name) {
                stamp.set(timeline, *value);
            }
        }
        stamp
    }

    /// A stamp on one sequence timeline, `timeline` at `value` (e.g. a replay's time in µs).
    pub fn single(timeline: &'static str, value: i64) -> Stamp {
        Stamp(vec![(TimelineName::from_static_str(timeline), value)])
    }

    /// Sets (or replaces) `timeline` to the sequence value `value`.
    pub fn set(&mut self, timeline: TimelineName, value: i64) {
        match self
            .0
            .binary_search_by(|(t, _)| t.as_str().cmp(timeline.as_str()))
        {
            Ok(k) => self.0[k].1 = value,
            Err(k) => self.0.insert(k, (timeline, value)),
        }
    }
}

/// One component over the buffered rows of an entity: every row's values, concatenated, and
/// each row's count.
struct Column<C> {
    descriptor: ComponentDescriptor,
    values: Vec<C>,
    lengths: Vec<usize>,
}

/// A column of a [`Flat`] component: the numbers of every row's values in one vector (`C::WIDTH`
/// per value) and each row's count of values.
struct FlatColumn<C: Flat> {
    descriptor: ComponentDescriptor,
    numbers: Vec<Native<C>>,
    lengths: Vec<usize>,
}

/// A `LineStrip3D` column kept flat: the points of every strip in one vector and each strip's
/// point count, so that a row does not allocate per strip. Serialised as the list array that
/// `LineStrip3D::to_arrow` makes of the same strips.
struct StripColumn {
    descriptor: ComponentDescriptor,
    /// x, y, z of every point.
    points: Vec<f32>,
    strips: Vec<usize>,
    lengths: Vec<usize>,
}

/// A column of any component type.
trait AnyColumn: Send + Sync + 'static {
    fn descriptor(&self) -> &ComponentDescriptor;
    fn as_any(&mut self) -> &mut dyn Any;
    /// Splits the last row off into a new column, leaving the earlier rows here.
    fn split_last(&mut self) -> Box<dyn AnyColumn>;
    /// Serialises the rows as one list array (a row per entry) and empties the column.
    fn finish(&mut self) -> SerializationResult<SerializedComponentColumn>;
}

/// The two accessors every column has the same way (its `descriptor` field, itself as `Any`).
macro_rules! column_accessors {
    () => {
        fn descriptor(&self) -> &ComponentDescriptor {
            &self.descriptor
        }

        fn as_any(&mut self) -> &mut dyn Any {
            self
        }
    };
}

impl<C: Loggable + Clone + Send + Sync + 'static> AnyColumn for Column<C> {
    column_accessors!();

    fn split_last(&mut self) -> Box<dyn AnyColumn> {
        let n = self.lengths.pop().unwrap_or(0);
        let values = self.values.split_off(self.values.len() - n);
        Box::new(Column {
            descriptor: self.descriptor.clone(),
            values,
            lengths: vec![n],
        })
    }

    fn finish(&mut self) -> SerializationResult<SerializedComponentColumn> {
        let array = C::to_arrow(self.values.iter().map(Cow::Borrowed))?;
        self.values.clear();
        SerializedComponentBatch::new(array, self.descriptor.clone())
            .partitioned(self.lengths.drain(..))
    }
}

impl<C: Flat> AnyColumn for FlatColumn<C> {
    column_accessors!();

    fn split_last(&mut self) -> Box<dyn AnyColumn> {
        let n = self.lengths.pop().unwrap_or(0);
        let numbers = self.numbers.split_off(self.numbers.len() - n * C::WIDTH);
        Box::new(FlatColumn::<C> {
            descriptor: self.descriptor.clone(),
            numbers,
            lengths: vec![n],
        })
    }

    fn finish(&mut self) -> SerializationResult<SerializedComponentColumn> {
        let array = flat_array::<C>(std::mem::take(&mut self.numbers))?;
        SerializedComponentBatch::new(array, self.descriptor.clone())
            .partitioned(self.lengths.drain(..))
    }
}

impl AnyColumn for StripColumn {
    column_accessors!();

    fn split_last(&mut self) -> Box<dyn AnyColumn> {
        let n = self.lengths.pop().unwrap_or(0);
        let strips = self.strips.split_off(self.strips.len() - n);
        let points = self
            .points
            .split_off(self.points.len() - 3 * strips.iter().sum::<usize>());
        Box::new(StripColumn {
            descriptor: self.descriptor.clone(),
            points,
            strips,
            lengths: vec![n],
        })
    }

    fn finish(&mut self) -> SerializationResult<SerializedComponentColumn> {
        let points = flat_array::<Vec3D>(std::mem::take(&mut self.points))?;
        let offsets = OffsetBuffer::from_lengths(self.strips.drain(..));
        let DataType::List(field) = LineStrip3D::arrow_datatype() else {
            return Err(ArrowError::SchemaError("LineStrip3D is not a list".into()).into());
        };
        let strips = ListArray::try_new(field, offsets, points, None)?;
        SerializedComponentBatch::new(Arc::new(strips), self.descriptor.clone())
            .partitioned(self.lengths.drain(..))
    }
}

/// The buffered rows of one entity.
struct Entity {
    path: EntityPath,
    parts: Vec<String>,
    timelines: Vec<TimelineName>,
    times: Vec<Vec<i64>>,
    columns: Vec<Box<dyn AnyColumn>>,
    rows: usize,
    /// The last [`Row::text`] and its key.
    memo: Option<(u64, Text)>,
}

impl Entity {
    /// The buffered rows as one chunk's columns (empties the entity).
    fn take(
        &mut self,
    ) -> Option<SerializationResult<(Vec<TimeColumn>, Vec<SerializedComponentColumn>)>> {
        if self.rows == 0 {
            return None;
        }
        self.rows = 0;
        let times = self
            .timelines
            .iter()
            .zip(&mut self.times)
            .map(|(t, v)| TimeColumn::new_sequence(*t, std::mem::take(v)))
            .collect();
        let columns: SerializationResult<Vec<_>> =
            self.columns.iter_mut().map(|c| c.finish()).collect();
        Some(columns.map(|c| (times, c)))
    }
}

/// Resource: the per-tick rows of the record systems, buffered in columns (see the module).
/// Flushed by the record systems ([`RecordBuffer::flush_due`]) and by
/// [`crate::finish_recording`]; dropping it flushes what is left.
#[derive(Resource)]
pub struct RecordBuffer {
    stream: RecordingStream,
    interval: Option<Duration>,
    entities: Vec<Entity>,
    index: HashMap<u64, Vec<usize>, BuildHasherDefault<FxHasher>>,
    bytes: usize,
    /// The entity of the last row.
    last: usize,
    since: Option<Instant>,
    problems: Vec<String>,
}

impl RecordBuffer {
    /// An empty buffer over `stream`, also flushed every `interval` of wall time when given.
    pub fn new(stream: RecordingStream, interval: Option<Duration>) -> RecordBuffer {
        RecordBuffer {
            stream,
            interval,
            entities: Vec::new(),
            index: HashMap::default(),
            bytes: 0,
            last: 0,
            since: None,
            problems: Vec::new(),
        }
    }

    /// The wall time after which buffered rows are sent (`None`: only by size and at the end).
    pub fn interval(&self) -> Option<Duration> {
        self.interval
    }

    /// Starts a row of the entity named by the raw (unescaped) `parts` (as
    /// [`crate::record::path`]) at `stamp`. Push its components with [`Row::push`] in the same
    /// order every tick; a row whose timelines or components differ from the entity's buffered
    /// rows starts a new chunk.
    pub fn row(&mut self, parts: &[&str], stamp: &Stamp) -> Row<'_> {
        let k = self.entity(parts);
        let entity = &mut self.entities[k];
        let same_timelines = entity.timelines.len() == stamp.0.len()
            && entity
                .timelines
                .iter()
                .zip(&stamp.0)
                .all(|(a, (b, _))| a == b);
        if !same_timelines {
            send(&self.stream, entity, &mut self.problems);
            entity.timelines = stamp.0.iter().map(|(t, _)| *t).collect();
            entity.times = vec![Vec::new(); stamp.0.len()];
        }
        for (times, (_, value)) in entity.times.iter_mut().zip(&stamp.0) {
            times.push(*value);
        }
        entity.rows += 1;
        if self.interval.is_some() {
            self.since.get_or_insert_with(Instant::now);
        }
        Row {
            stream: &self.stream,
            problems: &mut self.problems,
            bytes: &mut self.bytes,
            entity,
            next: 0,
            split: None,
        }
    }

    /// Flushes when the buffer holds [`MAX_BYTES`] or is older than [`RecordBuffer::interval`];
    /// moves the problems met so far to `problems`.
    pub fn flush_due(&mut self, problems: &mut crate::RecordProblems) {
        let old = |since: Instant, interval| since.elapsed() >= interval;
        if self.bytes >= MAX_BYTES
            || self
                .since
                .zip(self.interval)
                .is_some_and(|(s, i)| old(s, i))
        {
            self.flush(problems);
        }
        for p in self.problems.drain(..) {
            problems.push(p);
        }
    }

    /// Sends every buffered row (one chunk per entity); problems go to `problems`.
    pub fn flush(&mut self, problems: &mut crate::RecordProblems) {
        for entity in &mut self.entities {
            send(&self.stream, entity, &mut self.problems);
        }
        self.bytes = 0;
        self.since = None;
        for p in self.problems.drain(..) {
            problems.push(p);
        }
    }

    /// The index of the entity of `parts`, created on first use. The systems write their rows
    /// in the same order every tick, so the entity after the last one is tried before the hash.
    fn entity(&mut self, parts: &[&str]) -> usize {
        let next = self.last + 1;
        if self
            .entities
            .get(next)
            .is_some_and(|e| same(&e.parts, parts))
        {
            self.last = next;
            return next;
        }
        self.last = self.lookup(parts);
        self.last
    }

    fn lookup(&mut self, parts: &[&str]) -> usize {
        let mut hasher = FxHasher::default();
        parts.hash(&mut hasher);
        let candidates = self.index.entry(hasher.finish()).or_default();
        if let Some(&k) = candidates
            .iter()
            .find(|&&k| same(&self.entities[k].parts, parts))
        {
            return k;
        }
        candidates.push(self.entities.len());
        self.entities.push(Entity {
            path: crate::record::path(parts),
            parts: parts.iter().map(|p| p.to_string()).collect(),
            timelines: Vec::new(),
            times: Vec::new(),
            columns: Vec::new(),
            rows: 0,
            memo: None,
        });
        self.entities.len() - 1
    }
}

/// The multiply-rotate hash of rustc (`FxHasher`): entity look-ups hash a few short names per row,
/// where SipHash's start-up cost showed in the profile.
#[derive(Default)]
struct FxHasher(u64);

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.add(u64::from_le_bytes(word));
        }
    }

    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

impl FxHasher {
    fn add(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

impl Drop for RecordBuffer {
    fn drop(&mut self) {
        self.flush(&mut crate::RecordProblems::default());
    }
}

fn same(names: &[String], parts: &[&str]) -> bool {
    names.len() == parts.len() && names.iter().zip(parts).all(|(a, b)| a == b)
}

/// Sends the buffered rows of `entity` as one chunk.
fn send(stream: &RecordingStream, entity: &mut Entity, problems: &mut Vec<String>) {
    let result = match entity.take() {
        None => return,
        Some(Err(e)) => Err(e.to_string()),
        Some(Ok((times, columns))) => stream
            .send_columns(entity.path.clone(), times, columns)
            .map_err(|e| e.to_string()),
    };
    if let Err(e) = result {
        problems.push(format!("cannot log {}: {e}", entity.path));
    }
}

/// A row being written: push its components in order (see [`RecordBuffer::row`]).
pub struct Row<'a> {
    stream: &'a RecordingStream,
    problems: &'a mut Vec<String>,
    bytes: &'a mut usize,
    entity: &'a mut Entity,
    next: usize,
    /// The columns of this row alone, once its components stopped matching the entity's.
    split: Option<Vec<Box<dyn AnyColumn>>>,
}

impl Row<'_> {
    /// Adds component `descriptor` with `values` to the row (one value per instance).
    pub fn push<C: Loggable + Clone + Send + Sync + 'static>(
        &mut self,
        descriptor: ComponentDescriptor,
        values: impl IntoIterator<Item = C>,
    ) -> &mut Self {
        let column = self.column(descriptor, |descriptor| Column::<C> {
            descriptor,
            values: Vec::new(),
            lengths: Vec::new(),
        });
        let before = column.values.len();
        column.values.extend(values);
        let n = column.values.len() - before;
        column.lengths.push(n);
        *self.bytes += n * std::mem::size_of::<C>();
        self
    }

    /// Adds the `LineStrip3D` component `descriptor` with `strips` (each a list of points) to
    /// the row: the same data as `push(descriptor, strips as LineStrip3D)`, without allocating
    /// per strip.
    pub fn push_strips<S: IntoIterator<Item = [f32; 3]>>(
        &mut self,
        descriptor: ComponentDescriptor,
        strips: impl IntoIterator<Item = S>,
    ) -> &mut Self {
        let column = self.column(descriptor, |descriptor| StripColumn {
            descriptor,
            points: Vec::new(),
            strips: Vec::new(),
            lengths: Vec::new(),
        });
        let (before, points_before) = (column.strips.len(), column.points.len());
        for strip in strips {
            let start = column.points.len();
            for p in strip {
                column.points.extend_from_slice(&p);
            }
            column.strips.push((column.points.len() - start) / 3);
        }
        let n = column.strips.len() - before;
        column.lengths.push(n);
        *self.bytes += n * std::mem::size_of::<usize>()
            + (column.points.len() - points_before) * std::mem::size_of::<f32>();
        self
    }

    /// Adds the [`Flat`] component `descriptor` with `values` to the row: the same data as
    /// [`Row::push`], kept as plain numbers that are sent without re-serialising them.
    pub fn push_flat<C: Flat>(
        &mut self,
        descriptor: ComponentDescriptor,
        values: impl IntoIterator<Item = C>,
    ) -> &mut Self {
        let column = self.column(descriptor, |descriptor| FlatColumn::<C> {
            descriptor,
            numbers: Vec::new(),
            lengths: Vec::new(),
        });
        let before = column.numbers.len();
        for v in values {
            v.append(&mut column.numbers);
        }
        let n = (column.numbers.len() - before) / C::WIDTH;
        column.lengths.push(n);
        *self.bytes += n * std::mem::size_of::<C>();
        self
    }

    /// A text that is rebuilt only when `key` changes between this entity's rows (e.g. a label
    /// made from a value): `make()` the first time and whenever `key` differs from the last.
    pub fn text(&mut self, key: u64, make: impl FnOnce() -> String) -> Text {
        match &self.entity.memo {
            Some((k, text)) if *k == key => text.clone(),
            _ => {
                let text = Text::from(make());
                self.entity.memo = Some((key, text.clone()));
                text
            }
        }
    }

    /// The column of this row's next component, of type `T`: the entity's column when its
    /// rows so far have the same component there, else (after sending the earlier rows) a new
    /// one made by `empty`.
    fn column<T: AnyColumn>(
        &mut self,
        descriptor: ComponentDescriptor,
        empty: impl FnOnce(ComponentDescriptor) -> T,
    ) -> &mut T {
        let k = self.next;
        self.next += 1;
        if self.split.is_none() {
            let matches = self
                .entity
                .columns
                .get_mut(k)
                .is_some_and(|c| c.descriptor() == &descriptor && c.as_any().is::<T>());
            if matches {
                return downcast(&mut self.entity.columns[k]);
            }
            if self.entity.rows == 1 && k == self.entity.columns.len() {
                self.entity.columns.push(Box::new(empty(descriptor)));
                return downcast(&mut self.entity.columns[k]);
            }
            self.split_off(k);
        }
        let split = self.split.get_or_insert_with(Vec::new);
        split.push(Box::new(empty(descriptor)));
        downcast(&mut split[k])
    }

    /// Moves this row's first `k` components out of the entity's columns, sends the earlier
    /// rows as a chunk and continues this row on its own columns.
    fn split_off(&mut self, k: usize) {
        let split: Vec<Box<dyn AnyColumn>> = self.entity.columns[..k]
            .iter_mut()
            .map(|c| c.split_last())
            .collect();
        let mut last_times: Vec<i64> = Vec::with_capacity(self.entity.times.len());
        for times in &mut self.entity.times {
            last_times.push(times.pop().unwrap_or_default());
        }
        self.entity.rows -= 1;
        send(self.stream, self.entity, self.problems);
        self.entity.columns.clear();
        for (times, t) in self.entity.times.iter_mut().zip(last_times) {
            times.push(t);
        }
        self.entity.rows = 1;
        self.split = Some(split);
    }
}

/// The column `column` as its concrete type, which the caller has checked or just made.
fn downcast<T: AnyColumn>(column: &mut Box<dyn AnyColumn>) -> &mut T {
    match column.as_any().downcast_mut::<T>() {
        Some(column) => column,
        None => unreachable!("the column was checked or made as this type"),
    }
}

impl Drop for Row<'_> {
    fn drop(&mut self) {
        if self.split.is_none() && self.next < self.entity.columns.len() {
            // Fewer components than the earlier rows: this row starts a new chunk.
            self.split_off(self.next);
        }
        if let Some(split) = self.split.take() {
            self.entity.columns = split;
        }
    }
}
