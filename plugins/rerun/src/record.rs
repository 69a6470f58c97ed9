//! The record systems (thin: gather components, call the pure helpers, record) and the row and
//! archetype builders they use, which take plain glam data (m, N) and can also be called outside
//! the tick. What never changes is logged once, statically; per-tick data goes into the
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

use crate::columns::{RecordBuffer, Stamp};
use crate::convert::{finite, finite_pose, push_transform, transform, vec3};
use crate::geometry::{
    ACTIVATION_LEGEND, MetricMesh, SegmentMass, activation_color, body_mesh, centres_of_mass,
    wrap_surface_mesh,
};
use crate::timelines::{LOAD_FACTOR_TIMELINE, TICK_TIMELINE, load_factor_sequence};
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

/// The per-tick record system for bodies, joints, COMs and statics (first run).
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
    mut buffer: ResMut<RecordBuffer>,
    mut problems: ResMut<RecordProblems>,
    mut statics_done: Local<bool>,
    mut com_labels: Local<Vec<(String, Text)>>,
    // Runs on the thread that ticks the schedule, which is awake anyway: a system on a pool
    // thread costs a wake-up of that thread per tick (in the benchmark the recording's extra
    // cost fell from 1.8–2.0× to 0.9–1.6× the tick; docs/performance.md, "Recording").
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
    stamp(stream, tick.0, &timelines);
    let mut at = Stamp::new(tick.0, &timelines);
    // The load factor solved this tick (a study combination's, or a load case's).
    if let Some(lambda) = load_factor {
        match load_factor_sequence(lambda.0) {
            Ok(seq) => {
                stream.set_time_sequence(LOAD_FACTOR_TIMELINE, seq);
                at.set(TimelineName::from_static_str(LOAD_FACTOR_TIMELINE), seq);
            }
            Err(e) => problems.push(format!("tick {}: {e}", tick.0)),
        }
    }
    let mut com_names = Vec::new();
    let mut segments = Vec::new();
    for (name, body, pose) in bodies.iter() {
        if !finite_pose(&pose.0) {
            problems.push(format!(
                "tick {}: body '{}' has a non-finite pose; its transform was not recorded",
                tick.0,
                name.as_str()
            ));
            continue;
        }
        push_transform(&mut buffer.row(&["world", name.as_str()], &at), &pose.0);
        if body.0.mass > 0.0 && finite(body.0.com) {
            com_names.push(name.as_str());
            segments.push(SegmentMass {
                mass: body.0.mass,
                com: body.0.com,
                pose: pose.0,
            });
        }
    }
    // The labels change only when the bodies do.
    if !com_labels
        .iter()
        .map(|(n, _)| n.as_str())
        .eq(com_names.iter().copied())
    {
        *com_labels = com_names
            .iter()
            .map(|n| (n.to_string(), Text::from(format!("COM {n}"))))
            .collect();
    }
    record_coms(&mut buffer, &at, &com_labels, &segments);
    buffer.flush_due(&mut problems);
    muscles::record_muscles(
        &rec,
        tick.0,
        &timelines,
        model.as_deref(),
        &muscle_data,
        &mut buffer,
        &mut problems,
    );
}

/// Rows at `world/com/segments` (the segment COMs, labelled `labels[i].1`) and
/// `world/com/whole_body` (the whole-body COM, when the total mass is positive): `Points3D`.
fn record_coms(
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

    /// Per tick: every muscle's path, wrap arcs, activation, length and (non-zero, virtual-work)
    /// moment arms; the GRF arrow. Stamped with the tick and the extra timelines (not the load
    /// factor, which only the bodies' part carries).
    pub(crate) fn record_muscles(
        rec: &RerunRecording,
        tick: u64,
        timelines: &RecordTimelines,
        model: Option<&ModelResource>,
        data: &MuscleData,
        buffer: &mut RecordBuffer,
        problems: &mut RecordProblems,
    ) {
        let stream = rec.recording.stream();
        stamp(stream, tick, timelines);
        let at = Stamp::new(tick, timelines);
        let coordinates: Vec<&str> = model
            .map(|m| m.0.coordinates.iter().map(|c| c.name.as_str()).collect())
            .unwrap_or_default();
        for (name, geometry, activation, arms) in data.muscles.iter() {
            record_muscle(
                buffer,
                &at,
                name.as_str(),
                &geometry.points,
                &geometry.arcs,
                geometry.length,
                activation.map(|a| a.0),
                problems,
            );
            if let Some(arms) = arms {
                record_moment_arms(buffer, &at, name.as_str(), &coordinates, &arms.virtual_work);
            }
        }
        buffer.flush_due(problems);
        if let Some(grf) = &data.grf {
            if !(finite(grf.point) && finite(grf.force)) {
                problems.push(format!(
                    "tick {tick}: the ground reaction force is not finite"
                ));
                return;
            }
            let weight = model.map_or(0.0, |m| m.0.total_mass()) * rec.options.gravity;
            let per_newton = if weight > 0.0 {
                rec.options.grf_metres_per_body_weight / weight
            } else {
                1e-3
            };
            log(
                stream,
                path(&["world", "grf"]),
                &grf_archetype(grf.point, grf.force, per_newton, weight),
                false,
                problems,
            );
        }
    }
}
