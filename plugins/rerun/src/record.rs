//! The record system (thin: logs the statics once, copies the tick into a snapshot for the
//! [`crate::Recorder`]) and the row and archetype builders the recorder uses, which take plain
//! glam data (m, N) and can also be called outside the tick. Per-tick data goes into the
//! [`RecordBuffer`]'s columns, one row per entity per tick.

use bevy_ecs::name::Name;
use bevy_ecs::prelude::*;
use glam::DVec3;
use paleomech_engine::ecs::{Body, Joint, LoadFactor, MechanicsSystems, ModelResource, Sim, Tick};
use re_sdk::{AsComponents, EntityPath, EntityPathPart, RecordingStream};
use re_sdk_types::TimelineName;
use re_sdk_types::archetypes::{
    Arrows3D, LineStrips3D, Mesh3D, Points3D, Scalars, TextDocument, TransformAxes3D,
    ViewCoordinates,
};
use re_sdk_types::components::{Color, MediaType, Position3D, Radius, Scalar, Text};

use std::sync::Arc;

use crate::RecorderResource;
use crate::columns::{RecordBuffer, Stamp};
use crate::convert::{finite, finite_pose, transform, vec3};
use crate::geometry::{
    ACTIVATION_LEGEND, MetricMesh, SegmentMass, activation_color, body_mesh, centres_of_mass,
    wrap_surface_mesh,
};
use crate::recorder::{BodySnapshot, MuscleSnapshot, TickSnapshot};
use crate::timelines::{TICK_TIMELINE, load_factor_sequence};
use crate::{RecordProblems, RecordTimelines, RerunRecording};

/// Adds the record systems to the `Record` set.
///
/// One system records the whole tick (bodies, COMs, muscles, moment arms, the GRF): the two
/// parts share the [`RecordBuffer`] and so could never run in parallel, and each system the
/// multi-threaded executor dispatches costs a wake-up of a pool thread per tick.
pub(crate) fn add_systems(sim: &mut Sim) {
    sim.schedule
        .add_systems(record_system.in_set(MechanicsSystems::Record));
}

/// An entity path from raw (unescaped) parts, so names with `/`, spaces or dots stay one part.
pub fn path(parts: &[&str]) -> EntityPath {
    EntityPath::new(parts.iter().map(|p| EntityPathPart::new(*p)).collect())
}

/// Resets the calling thread's time and stamps `tick` plus the extra timelines.
pub fn stamp(rec: &RecordingStream, tick: u64, timelines: &RecordTimelines) {
    rec.reset_time();
    rec.set_time_sequence(TICK_TIMELINE, i64::try_from(tick).unwrap_or(i64::MAX));
    for (name, value) in &timelines.0 {
        // An empty timeline name is the only invalid one; such an entry cannot be stamped.
        if let Ok(timeline) = TimelineName::try_new(name) {
            rec.set_time_sequence(timeline, *value);
        }
    }
}

/// Logs `data` at `entity` (statically when `is_static`), recording an SDK error as a problem.
pub fn log(
    rec: &RecordingStream,
    entity: EntityPath,
    data: &impl AsComponents,
    is_static: bool,
    problems: &mut RecordProblems,
) {
    let result = if is_static {
        rec.log_static(entity.clone(), data)
    } else {
        rec.log(entity.clone(), data)
    };
    if let Err(e) = result {
        problems.push(format!("cannot log {entity}: {e}"));
    }
}

/// A `Mesh3D` of a metric mesh with an RGBA albedo.
pub fn mesh_archetype(mesh: &MetricMesh, rgba: [u8; 4]) -> Mesh3D {
    Mesh3D::new(mesh.positions.iter().map(|p| vec3(*p)))
        .with_vertex_normals(mesh.normals.iter().map(|n| vec3(*n)))
        .with_triangle_indices(mesh.triangles.iter().copied())
        .with_albedo_factor(rgba)
}

/// An arrow from `point` along `force` scaled by `metres_per_newton`, labelled with the force in
/// newtons and body weights (`body_weight` N; ≤ 0 omits the BW figure).
pub fn grf_archetype(
    point: DVec3,
    force: DVec3,
    metres_per_newton: f64,
    body_weight: f64,
) -> Arrows3D {
    let magnitude = force.length();
    let label = if body_weight > 0.0 {
        format!("GRF {magnitude:.1} N ({:.2} BW)", magnitude / body_weight)
    } else {
        format!("GRF {magnitude:.1} N")
    };
    Arrows3D::from_vectors([vec3(force * metres_per_newton)])
        .with_origins([vec3(point)])
        .with_labels([label])
        .with_colors([[0u8, 200, 80, 255]])
        .with_radii([Radius::new_ui_points(3.0)])
}

/// Logs what never changes: view coordinates, the legend, bone meshes, joint frames and wrap
/// surfaces.
fn record_statics(
    rec: &RecordingStream,
    options: &crate::RecordOptions,
    model: Option<&ModelResource>,
    bodies: &Query<(&Name, &Body, &paleomech_engine::ecs::GlobalPose)>,
    joints: &Query<(&Name, &Joint)>,
    names: &Query<&Name>,
    problems: &mut RecordProblems,
) {
    log(
        rec,
        path(&["world"]),
        &ViewCoordinates::RIGHT_HAND_Y_UP(),
        true,
        problems,
    );
    log(
        rec,
        path(&["legend", "activation"]),
        &TextDocument::new(ACTIVATION_LEGEND).with_media_type(MediaType::markdown()),
        true,
        problems,
    );
    for (name, body, _) in bodies.iter() {
        if body.0.meshes.is_empty() {
            continue;
        }
        match body_mesh(&body.0.meshes) {
            Ok(mesh) => log(
                rec,
                path(&["world", name.as_str(), "mesh"]),
                &mesh_archetype(&mesh, [230, 220, 200, 255]),
                true,
                problems,
            ),
            Err(e) => problems.push(format!(
                "body '{}': bone mesh not recorded: {e}",
                name.as_str()
            )),
        }
    }
    let axes = TransformAxes3D::new(options.axis_length as f32);
    for (name, joint) in joints.iter() {
        let frames = [
            (joint.parent, joint.model.parent_offset.to_affine()),
            (joint.child, joint.model.child_offset.to_affine()),
        ];
        for (entity, frame) in frames {
            let Ok(body) = names.get(entity) else {
                continue;
            };
            let entity = path(&["world", body.as_str(), "joints", name.as_str()]);
            log(rec, entity.clone(), &transform(&frame), true, problems);
            log(rec, entity, &axes, true, problems);
        }
    }
    if let Some(model) = model {
        for w in &model.0.wrap_surfaces {
            let entity = path(&["world", w.body.as_str(), "wraps", w.name.as_str()]);
            log(
                rec,
                entity.clone(),
                &transform(&w.offset.to_affine()),
                true,
                problems,
            );
            let mesh = wrap_surface_mesh(&w.shape, options.wrap_segments);
            log(
                rec,
                entity,
                &mesh_archetype(&mesh, [120, 170, 255, options.wrap_alpha]),
                true,
                problems,
            );
        }
    }
}

/// The per-tick record system: logs the statics on its first run, then copies what the tick
/// shows into a [`TickSnapshot`] for the [`Recorder`], which builds the rows (bodies, COMs,
/// muscles, moment arms, the GRF) on its own thread.
#[allow(clippy::too_many_arguments)]
fn record_system(
    rec: Res<RerunRecording>,
    tick: Res<Tick>,
    timelines: Res<RecordTimelines>,
    load_factor: Option<Res<LoadFactor>>,
    model: Option<Res<ModelResource>>,
    bodies: Query<(&Name, &Body, &paleomech_engine::ecs::GlobalPose)>,
    joints: Query<(&Name, &Joint)>,
    names: Query<&Name>,
    muscle_data: muscles::MuscleData,
    mut recorder: ResMut<RecorderResource>,
    mut problems: ResMut<RecordProblems>,
    mut statics_done: Local<bool>,
    mut coordinates: Local<Option<Arc<[String]>>>,
    // Runs on the thread that ticks the schedule, which is awake anyway: a system on a pool
    // thread costs a wake-up of that thread per tick (docs/performance.md, "Recording").
    _on_the_ticking_thread: bevy_ecs::system::NonSendMarker,
) {
    let stream = rec.recording.stream();
    if !*statics_done {
        record_statics(
            stream,
            &rec.options,
            model.as_deref(),
            &bodies,
            &joints,
            &names,
            &mut problems,
        );
        *statics_done = true;
    }
    // The load factor solved this tick (a study combination's, or a load case's).
    let load_factor = load_factor.and_then(|lambda| match load_factor_sequence(lambda.0) {
        Ok(seq) => Some(seq),
        Err(e) => {
            problems.push(format!("tick {}: {e}", tick.0));
            None
        }
    });
    let mut snapshot_bodies = Vec::with_capacity(bodies.iter().len());
    for (name, body, pose) in bodies.iter() {
        if !finite_pose(&pose.0) {
            problems.push(format!(
                "tick {}: body '{}' has a non-finite pose; its transform was not recorded",
                tick.0,
                name.as_str()
            ));
            continue;
        }
        snapshot_bodies.push(BodySnapshot {
            name: name.as_str().to_owned(),
            pose: pose.0,
            segment: (body.0.mass > 0.0 && finite(body.0.com)).then_some(SegmentMass {
                mass: body.0.mass,
                com: body.0.com,
                pose: pose.0,
            }),
        });
    }
    if coordinates.is_none() || model.as_ref().is_some_and(|m| m.is_changed()) {
        *coordinates = Some(
            model
                .as_ref()
                .map(|m| m.0.coordinates.iter().map(|c| c.name.clone()).collect())
                .unwrap_or_default(),
        );
    }
    let snapshot = TickSnapshot {
        tick: tick.0,
        timelines: timelines.clone(),
        load_factor,
        bodies: snapshot_bodies,
        muscles: muscle_data.snapshot(),
        coordinates: coordinates.clone().unwrap_or_default(),
        grf: muscle_data.grf(),
        weight: model.map_or(0.0, |m| m.0.total_mass()) * rec.options.gravity,
    };
    recorder.0.record(snapshot);
}

/// Rows at `world/com/segments` (the segment COMs, labelled `labels[i].1`) and
/// `world/com/whole_body` (the whole-body COM, when the total mass is positive): `Points3D`.
pub fn record_coms(
    buffer: &mut RecordBuffer,
    at: &Stamp,
    labels: &[(String, Text)],
    segments: &[SegmentMass],
) {
    let (coms, whole) = centres_of_mass(segments);
    buffer
        .row(&["world", "com", "segments"], at)
        .push_flat(
            Points3D::descriptor_positions(),
            coms.iter().map(|c| position(*c)),
        )
        .push(
            Points3D::descriptor_labels(),
            labels.iter().map(|(_, t)| t.clone()),
        )
        .push_flat(Points3D::descriptor_radii(), [Radius::new_ui_points(4.0)])
        .push_flat(
            Points3D::descriptor_colors(),
            [Color::from([255u8, 200, 0, 255])],
        );
    if let Some(w) = whole {
        buffer
            .row(&["world", "com", "whole_body"], at)
            .push_flat(Points3D::descriptor_positions(), [position(w)])
            .push(
                Points3D::descriptor_labels(),
                [Text::from("whole-body COM")],
            )
            .push_flat(Points3D::descriptor_radii(), [Radius::new_ui_points(7.0)])
            .push_flat(
                Points3D::descriptor_colors(),
                [Color::from([255u8, 120, 0, 255])],
            );
    }
}

fn position(p: DVec3) -> Position3D {
    Position3D::from(vec3(p))
}

/// A polyline's points as Rerun `[f32; 3]`.
fn strip(points: &[DVec3]) -> impl Iterator<Item = [f32; 3]> + '_ {
    points.iter().map(|p| vec3(*p))
}

/// One muscle's row at `world/muscles/<name>` (`LineStrips3D`: its path, coloured by
/// activation, `None` → grey: not yet known, labelled with the name and activation; `Points3D`:
/// the path points) and, when it wraps, at `world/muscles/<name>/wrap_arcs` (`LineStrips3D`).
pub fn muscle_rows(
    buffer: &mut RecordBuffer,
    at: &Stamp,
    name: &str,
    points: &[DVec3],
    arcs: &[Vec<DVec3>],
    activation: Option<f64>,
) {
    let color = Color::from(activation_color(activation.unwrap_or(f64::NAN)));
    let mut row = buffer.row(&["world", "muscles", name], at);
    // The label changes only with the activation.
    let label = row.text(
        activation.map_or(u64::MAX, f64::to_bits),
        || match activation {
            Some(a) => format!("{name} (a = {a:.2})"),
            None => name.to_string(),
        },
    );
    row.push_strips(LineStrips3D::descriptor_strips(), [strip(points)])
        .push_flat(
            LineStrips3D::descriptor_radii(),
            [Radius::new_ui_points(2.5)],
        )
        .push_flat(LineStrips3D::descriptor_colors(), [color])
        .push(LineStrips3D::descriptor_labels(), [label])
        .push_flat(
            Points3D::descriptor_positions(),
            points.iter().map(|p| position(*p)),
        )
        .push_flat(Points3D::descriptor_radii(), [Radius::new_ui_points(3.0)])
        .push_flat(Points3D::descriptor_colors(), [color]);
    drop(row);
    if !arcs.is_empty() {
        buffer
            .row(&["world", "muscles", name, "wrap_arcs"], at)
            .push_strips(
                LineStrips3D::descriptor_strips(),
                arcs.iter().map(|a| strip(a)),
            )
            .push_flat(
                LineStrips3D::descriptor_radii(),
                [Radius::new_ui_points(2.5)],
            )
            .push_flat(LineStrips3D::descriptor_colors(), [color]);
    }
}

/// A `Scalars` row of one value at the entity of `parts`.
pub fn scalar_row(buffer: &mut RecordBuffer, at: &Stamp, parts: &[&str], value: f64) {
    buffer
        .row(parts, at)
        .push_flat(Scalars::descriptor_scalars(), [Scalar::from(value)]);
}

/// Records one muscle's geometry ([`muscle_rows`]) and its time series at `plots/length/<name>`
/// (m) and, when known, `plots/activation/<name>`; a path with a non-finite point is not
/// recorded (a problem says so), nor is a non-finite length or activation.
#[allow(clippy::too_many_arguments)]
pub fn record_muscle(
    buffer: &mut RecordBuffer,
    at: &Stamp,
    name: &str,
    points: &[DVec3],
    arcs: &[Vec<DVec3>],
    length: f64,
    activation: Option<f64>,
    problems: &mut RecordProblems,
) {
    if points
        .iter()
        .chain(arcs.iter().flatten())
        .any(|p| !finite(*p))
    {
        problems.push(format!(
            "muscle '{name}': its path has a non-finite point; the path was not recorded"
        ));
        return;
    }
    muscle_rows(buffer, at, name, points, arcs, activation);
    if length.is_finite() {
        scalar_row(buffer, at, &["plots", "length", name], length);
    }
    if let Some(a) = activation.filter(|a| a.is_finite()) {
        scalar_row(buffer, at, &["plots", "activation", name], a);
    }
}

/// Records a muscle's non-zero moment arms (m) about the named coordinates at
/// `plots/moment_arm/<muscle>/<coordinate>`; `moment_arms[k]` belongs to `coordinates[k]`.
pub fn record_moment_arms(
    buffer: &mut RecordBuffer,
    at: &Stamp,
    muscle: &str,
    coordinates: &[&str],
    moment_arms: &[f64],
) {
    for (coordinate, r) in coordinates.iter().zip(moment_arms) {
        if *r != 0.0 && r.is_finite() {
            scalar_row(buffer, at, &["plots", "moment_arm", muscle, coordinate], *r);
        }
    }
}

mod muscles {
    //! The muscle part of the tick's record: the engine's derived muscle-path and load
    //! components.
    use super::*;
    use bevy_ecs::system::SystemParam;
    use paleomech_engine::ecs::{Activation, GroundReactionForce, MomentArms, MusclePathGeometry};

    /// What the muscle part reads: the GRF and every muscle's path, activation and moment arms.
    #[derive(SystemParam)]
    pub(crate) struct MuscleData<'w, 's> {
        grf: Option<Res<'w, GroundReactionForce>>,
        muscles: Query<
            'w,
            's,
            (
                &'static Name,
                &'static MusclePathGeometry,
                Option<&'static Activation>,
                Option<&'static MomentArms>,
            ),
        >,
    }

    impl MuscleData<'_, '_> {
        /// Every muscle's path, wrap arcs, length, activation and virtual-work moment arms.
        pub(crate) fn snapshot(&self) -> Vec<MuscleSnapshot> {
            self.muscles
                .iter()
                .map(|(name, geometry, activation, arms)| MuscleSnapshot {
                    name: name.as_str().to_owned(),
                    points: geometry.points.clone(),
                    arcs: geometry.arcs.clone(),
                    length: geometry.length,
                    activation: activation.map(|a| a.0),
                    moment_arms: arms.map(|a| a.virtual_work.clone()),
                })
                .collect()
        }

        /// The GRF's point of application and force, when the resource exists.
        pub(crate) fn grf(&self) -> Option<(DVec3, DVec3)> {
            self.grf.as_ref().map(|g| (g.point, g.force))
        }
    }
}
