//! `paleomech rom SCENE --joint NAME [--step DEG] [--out FILE.csv]`: the osteological range of
//! motion of one joint (Manafzadeh & Padian 2018; docs/algorithms.md §D). Every pose of a z–y′–x″
//! grid (flexion ±180°, abduction ±90°, long-axis rotation ±180°, `--step` degrees apart) is
//! classified as viable when the child bone does not interpenetrate the parent bone when
//! rotated about the joint centre. `--ignore-within R` leaves the triangles lying entirely within
//! R metres of the joint centre (the articular surfaces) out of the collision test.
//!
//! **Default.** With none of `--ignore-within`, `--articular`, `--translations`, the engine's
//! default (`paleomech_engine::rom::auto`, [`paleomech_engine::rom::prepare_joint_default`])
//! applies: bones free at neutral get the interpenetration test alone; bones that touch at
//! neutral (bone models without cartilage, such as the Rankin et al. ostrich hip) have their
//! neutral contact zone taken as articular surface: left out of the collision test, with Demuth
//! et al.'s articulation rule on the child's vertices at the start of the zone. The summary's
//! `default_applied` names it; a default map with no viable pose is an error that says what to
//! set. An explicit map with no viable pose is written, with `no_viable_advice`.
//!
//! **Bones.** Each body's meshes are read, scaled to metres with their units, placed in the body
//! frame with their offsets and merged into one mesh. The proximal joint frame is the joint's
//! parent offset frame, the distal one its child offset frame, so the neutral pose (every
//! coordinate of the joint at 0) is the map's origin.
//!
//! **Convention** (`paleomech_engine::rom::joint_setup`). The grid pose (a, b, c) is the rotation Rz(a)·Ry(b)·Rx(c) of the distal frame
//! in the proximal frame, about JCS axes expressed in the joint frame. The joint's three rotation
//! axes (must be orthonormal; OpenSim rotates R = R(e₁,q₁)·R(e₂,q₂)·R(e₃,q₃)) are mapped to
//! z = e₁ (flexion), y = s·e₂ (abduction) and x = e₃ (long-axis rotation) with s = ±1 chosen so
//! the JCS is right-handed. Then F·Rz(a)Ry(b)Rx(c)·Fᵀ = R(e₁,a)·R(e₂,s·b)·R(e₃,c): flexion = q₁,
//! abduction = s·q₂, rotation = q₃ (when the coordinates drive the axes through the identity).
//! For the ostrich's CustomJoints (axes z, x, y) s = −1: abduction = −q₂ (R_hip_abduction,
//! R_knee_varus). The JSON summary states the mapping of the joint at hand.
//!
//! **Translations.** `--translations` (needs `--articular`) optimises, for every rotation, the
//! translation of the child bone inside a box of ±`--translation-box` metres per axis of the
//! parent joint frame (Demuth et al. 2025: joint proximity + congruency cost, no
//! interpenetration; `paleomech_engine::rom::translation`); the articulation rule is judged at
//! the optimum.
//!
//! Output: the CSV `flexion_deg,abduction_deg,rotation_deg,viable` (plus `tx_m,ty_m,tz_m` with
//! `--translations`; default `out/<scene>/rom_<joint>.csv`, written atomically); beside it
//! `rom_<joint>.json` (atomically): the summary and the viable poses; a JSON summary on stdout with
//! the number of poses, the viable count, the timing and, per JCS axis, the viable extremes next to
//! the model's coordinate range (degrees, mapped through the convention above), and the coordinate
//! ranges the map suggests. Beside the whole viable set's extremes (`viable_min_deg`,
//! `viable_max_deg`, `volume_deg3`, `whole_set_suggested_coordinate_ranges`), `connected_region`
//! describes the viable region connected to the neutral pose (flood fill over the grid, seeded at
//! the neutral pose or the viable pose nearest to it; see `paleomech_engine::rom::map`): its
//! seed, pose count, per-axis extremes (also `connected_min_deg`, `connected_max_deg` per axis)
//! and corrected volume. The suggested coordinate ranges and `--write-ranges` use the connected
//! region, so scattered viable poses far from neutral do not widen them. `--rrd FILE` writes a Rerun recording of the viable poses as a point
//! cloud in (flexion, abduction, rotation) degrees; `--write-ranges OUT.osim` writes the model with
//! those suggested ranges through the OpenSim exporter.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use paleomech_engine::model::CoordinateKind;
use paleomech_engine::rom::CONNECTED_RULE;
use paleomech_engine::rom::{
    ArticularOptions, AutoOptions, AxisExtremes, DefaultApplied, JcsMapping, MapOptions, RomGrid,
    RomMap, SuggestedRange, apply_ranges, map_rom, neutral_contacts, no_viable_advice,
    prepare_joint_default, prepare_joint_with, suggested_ranges,
};
use paleomech_rerun::record::{log, path as entity_path};
use paleomech_rerun::{RecordProblems, Recording, RecordingSink};
use re_sdk_types::archetypes::{Boxes3D, Points3D, TextDocument, TextLog};
use re_sdk_types::components::{Color, MediaType, Radius, TextLogLevel};
use serde_json::{Value, json};

use super::{CliError, load_model_source, write_atomically};

/// Arguments of `paleomech rom`.
#[derive(Debug, Args)]
pub struct RomArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub scene: PathBuf,
    /// The joint to map (its parent and child bodies must have meshes).
    #[arg(long)]
    pub joint: String,
    /// Grid step on all three axes, degrees.
    #[arg(value_parser = super::finite_f64, long, default_value_t = 5.0)]
    pub step: f64,
    /// The CSV to write (default: out/<scene>/rom_<joint>.csv).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Leave out of the collision test every triangle of either bone that lies entirely within
    /// this distance (m) of the joint centre: the articular surfaces, which overlap at every pose
    /// in bone models without cartilage (e.g. 0.03 for the ostrich hip, whose femoral head of
    /// radius ≈ 0.018 m meets acetabular bone 0.016 m from the centre). Not given: keep all
    /// (and, with no --articular or --translations either, the default articulation applies).
    #[arg(value_parser = super::finite_f64, long, value_name = "METRES")]
    pub ignore_within: Option<f64>,
    /// Also require the joint to stay articulated (Demuth et al.'s rule: the mean distance of the
    /// child's articular vertices to the parent bone stays ≤ 1.07 × its neutral value); the
    /// articular vertices are the child's vertices within this distance (m) of the parent bone in
    /// the neutral pose (e.g. 0.01); distances are measured to the whole parent bone, including
    /// the triangles that --ignore-within leaves out of the collision test. Default: no
    /// articulation criterion.
    #[arg(value_parser = super::finite_f64, long, value_name = "METRES", allow_negative_numbers = true)]
    pub articular: Option<f64>,
    /// With --articular: keep only the child's articular vertices within this distance (m) of the
    /// joint centre, so that non-articular parts that happen to lie near the parent bone in the
    /// neutral pose are not counted (the ostrich femur's trochanteric crest lies 40–80 mm from
    /// the hip centre within 10 mm of the pelvis; e.g. 0.03 keeps the femoral head). Default: no
    /// limit.
    #[arg(value_parser = super::finite_f64, long, value_name = "METRES", allow_negative_numbers = true)]
    pub articular_radius: Option<f64>,
    /// With --articular: Demuth et al.'s target spacing d_t (m; they take half the radius of a
    /// sphere fitted to the parent's articular surface): the joint counts as articulated while the
    /// mean articular distance is ≤ 1.07 × d_t, and --translations aims at d_t. Default: d_t =
    /// the neutral spacing of the model, which for a bone-only model with a thin neutral gap
    /// leaves a tolerance of a fraction of a millimetre.
    #[arg(value_parser = super::finite_f64, long, value_name = "METRES", allow_negative_numbers = true)]
    pub articular_target: Option<f64>,
    /// Optimise the joint translation of every pose (Demuth et al. 2025): the child bone may
    /// shift inside a box of ±--translation-box metres to minimise the articular proximity and
    /// congruency cost without interpenetration; a pose is viable when such a translation keeps
    /// the joint articulated. Needs --articular. Adds tx_m,ty_m,tz_m (parent joint frame) to the
    /// CSV.
    #[arg(long)]
    pub translations: bool,
    /// Half-width of the translation box of --translations, metres per axis.
    #[arg(value_parser = super::finite_f64,
        long,
        default_value_t = 0.003,
        value_name = "METRES",
        allow_negative_numbers = true
    )]
    pub translation_box: f64,
    /// Also write a Rerun recording (.rrd) of the viable poses as a 3-D point cloud with axes
    /// flexion, abduction, rotation in degrees, and the non-viable count as a text log.
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: Option<PathBuf>,
    /// Write the scene's model with the map's suggested coordinate ranges (the extremes of the
    /// viable region connected to the neutral pose, mapped to the joint's coordinates) as an OpenSim 4.6 .osim file.
    #[arg(long, value_name = "OUT.osim")]
    pub write_ranges: Option<PathBuf>,
}

/// Runs `paleomech rom`.
pub fn rom(args: &RomArgs) -> Result<(), CliError> {
    let scene = load_model_source(&args.scene)?.scene;
    let model = &scene.model;
    let joint = model
        .joints
        .iter()
        .find(|j| j.name == args.joint)
        .ok_or_else(|| {
            let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
            CliError::user(format!(
                "unknown joint '{}' in scene {}; its joints are: {}",
                args.joint,
                scene.name,
                names.join(", ")
            ))
        })?;
    if !(args.step.is_finite() && args.step > 0.0) {
        return Err(CliError::user(format!(
            "--step must be a positive number of degrees, got {}",
            args.step
        )));
    }
    let ignore_within = args.ignore_within.unwrap_or(0.0);
    if !(ignore_within.is_finite() && ignore_within >= 0.0) {
        return Err(CliError::user(format!(
            "--ignore-within must be a distance ≥ 0 in metres, got {ignore_within}"
        )));
    }
    let grid = RomGrid::with_step(args.step).map_err(|e| CliError::user(e.to_string()))?;
    let jcs = JcsMapping::of(joint).map_err(CliError::user)?;
    let prepare = Instant::now();
    if let Some(d) = args.articular
        && !(d.is_finite() && d > 0.0)
    {
        return Err(CliError::user(format!(
            "--articular must be a distance > 0 in metres, got {d}"
        )));
    }
    for (flag, v) in [
        ("--articular-radius", args.articular_radius),
        ("--articular-target", args.articular_target),
    ] {
        if let Some(v) = v {
            if args.articular.is_none() {
                return Err(CliError::user(format!(
                    "{flag} needs --articular METRES (it refines the articulation criterion)"
                )));
            }
            if !(v.is_finite() && v > 0.0) {
                return Err(CliError::user(format!(
                    "{flag} must be a distance > 0 in metres, got {v}"
                )));
            }
        }
    }
    let translations = if args.translations {
        if args.articular.is_none() {
            return Err(CliError::user(
                "--translations needs --articular METRES: the translation is chosen to keep the                  articular surfaces at their neutral spacing (e.g. --articular 0.01)",
            ));
        }
        if !(args.translation_box.is_finite() && args.translation_box > 0.0) {
            return Err(CliError::user(format!(
                "--translation-box must be a distance > 0 in metres, got {}",
                args.translation_box
            )));
        }
        Some(args.translation_box)
    } else {
        None
    };
    if let Some(p) = &args.write_ranges
        && (p.file_name().is_none() || p.is_dir())
    {
        return Err(CliError::user(format!(
            "--write-ranges {}: give a file path such as out/ostrich/ranges.osim",
            p.display()
        )));
    }
    // Open the recording first, so a bad path fails before the sweep.
    let recording = match &args.rrd {
        None => None,
        Some(p) => Recording::open(&RecordingSink::File(p.clone()), "paleomech_rom")
            .map_err(|e| CliError::user(format!("--rrd: {e}")))?,
    };
    let explicit = args.ignore_within.is_some() || args.articular.is_some() || args.translations;
    let prepared = if explicit {
        prepare_joint_with(
            model,
            joint,
            ignore_within,
            args.articular.map(|within| ArticularOptions {
                within,
                radius: args.articular_radius,
                target: args.articular_target,
            }),
            translations,
        )
    } else {
        prepare_joint_default(model, joint, AutoOptions::default())
    }
    .map_err(CliError::user)?;
    let default_applied = prepared.default;
    let ignore_within = match default_applied {
        Some(DefaultApplied::Articulated(a)) => a.ignore_within,
        _ => ignore_within,
    };
    let neutral_contacts = neutral_contacts(&prepared);
    let articular_summary = prepared.joint.articular().map(|a| {
        json!({
            "vertices": a.vertices.len(),
            "within_m": match default_applied {
                Some(DefaultApplied::Articulated(d)) => Some(d.options.articular_within),
                _ => args.articular,
            },
            "radius_m": match default_applied {
                Some(DefaultApplied::Articulated(d)) => Some(d.articular_radius),
                _ => args.articular_radius,
            },
            "neutral_mean_distance_m": a.neutral_mean,
            "target_m": a.target,
            "target_from": match (args.articular_target, default_applied) {
                (Some(_), _) => "--articular-target",
                (None, Some(DefaultApplied::Articulated(_))) => "neutral mean distance (default articulation)",
                _ => "neutral mean distance",
            },
            "bounds_m": [a.lower, a.upper],
        })
    });
    let rom_joint_has_articular = prepared.joint.articular().is_some();
    let (rom_joint, ignored) = (&prepared.joint, prepared.ignored_triangles);
    let prepare_seconds = prepare.elapsed().as_secs_f64();

    let bar = progress_bar(grid.len() as u64);
    let tick = |k: u64| {
        if let Some(b) = &bar {
            b.inc(k);
        }
    };
    let mut map = map_rom(
        rom_joint,
        &grid,
        MapOptions {
            progress: Some(&tick),
        },
    );
    map.summary.default_applied = default_applied.map(|d| d.describe());
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // Explicit options may give an empty map (reported below with advice); the default may not.
    let advice = (map.summary.viable == 0).then(|| no_viable_advice(&prepared));
    if let (Some(advice), Some(_)) = (&advice, default_applied) {
        return Err(CliError::user(format!(
            "joint '{}': none of the {} poses is viable: {advice}",
            joint.name, map.summary.poses
        )));
    }

    let out = args.out.clone().unwrap_or_else(|| {
        let slug = scene
            .dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| scene.name.clone());
        Path::new("out")
            .join(slug)
            .join(format!("rom_{}.csv", joint.name))
    });
    let mut csv = Vec::new();
    map.write_csv(&mut csv)
        .map_err(|e| CliError::Internal(e.to_string()))?;
    write_atomically(&out, &csv)
        .map_err(|e| CliError::user(format!("cannot write {}: {e}", out.display())))?;

    let s = &map.summary;
    let extremes = s.extremes;
    let connected = s.connected;
    let axis = |k: usize, e: Option<AxisExtremes>| -> Value {
        let m = &jcs.axes_info[k];
        let (coordinate, model_range) = m.model_range(model, joint);
        let c = connected.map(|c| {
            [
                c.extremes.flexion,
                c.extremes.abduction,
                c.extremes.rotation,
            ][k]
        });
        json!({
            "viable_min_deg": e.map(|e| e.min_deg),
            "viable_max_deg": e.map(|e| e.max_deg),
            "connected_min_deg": c.map(|e| e.min_deg),
            "connected_max_deg": c.map(|e| e.max_deg),
            "coordinate": coordinate,
            "model_range_deg": model_range,
            "mapping": m.describe(joint),
            "axis_in_joint_frame": m.direction.to_array(),
        })
    };
    let coordinates: Vec<Value> = joint
        .coordinates
        .iter()
        .filter_map(|n| model.coordinates.iter().find(|c| &c.name == n))
        .map(|c| {
            let (unit, k) = match c.kind {
                CoordinateKind::Rotational => ("deg", 180.0 / std::f64::consts::PI),
                CoordinateKind::Translational => ("m", 1.0),
            };
            json!({
                "name": c.name,
                "range": [c.range[0] * k, c.range[1] * k],
                "unit": unit,
                "locked": c.locked,
            })
        })
        .collect();
    let suggested = suggested_ranges(model, joint, &jcs, connected.map(|c| c.extremes));
    let whole_set_suggested = suggested_ranges(model, joint, &jcs, extremes);
    let connected_json = connected.map(|c| {
        let ext = |a: AxisExtremes| [a.min_deg, a.max_deg];
        json!({
            "seed_deg": [c.seed.flexion_deg, c.seed.abduction_deg, c.seed.rotation_deg],
            "seed_index": c.seed_index,
            "seed_is_neutral": c.seed_is_neutral,
            "seed_distance_deg": c.seed_distance_deg,
            "poses": c.poses,
            "extremes_deg": {
                "flexion": ext(c.extremes.flexion),
                "abduction": ext(c.extremes.abduction),
                "rotation": ext(c.extremes.rotation),
            },
            "volume_deg3": c.volume_deg3,
            "volume_fraction": c.volume_fraction,
            "wraps": { "flexion": c.wraps[0], "abduction": c.wraps[1], "rotation": c.wraps[2] },
            "rule": CONNECTED_RULE,
        })
    });
    let json_path = out.with_file_name(format!("rom_{}.json", joint.name));
    let mut summary = json!({
        "scene": scene.name,
        "joint": joint.name,
        "parent": joint.parent,
        "child": joint.child,
        "csv": out.display().to_string(),
        "json": json_path.display().to_string(),
        "convention": format!(
            "z-y'-x'' joint coordinate system in the joint frame: pose (flexion, abduction, rotation) \
             = Rz(flexion)·Ry'(abduction)·Rx''(rotation) of the child frame in the parent frame, \
             degrees; {}; {}; {}",
            jcs.axes_info[0].describe(joint),
            jcs.axes_info[1].describe(joint),
            jcs.axes_info[2].describe(joint)
        ),
        "default_applied": default_applied.map(|d| json!({
            "name": d.name(),
            "description": d.describe(),
            "neutral_contact": match d {
                DefaultApplied::Articulated(a) => Some(json!({
                    "triangle_pairs": a.contact.contact_pairs,
                    "nearest_from_centre_m": a.contact.nearest,
                    "farthest_from_centre_m": a.contact.farthest,
                })),
                DefaultApplied::FreeAtNeutral => None,
            },
            "ignore_within_m": match d {
                DefaultApplied::Articulated(a) => Some(a.ignore_within),
                DefaultApplied::FreeAtNeutral => None,
            },
        })),
        "criterion": match (rom_joint_has_articular, translations.is_some()) {
            (true, true) => "per pose, the child's translation within the box minimising Demuth et al.'s proximity + congruency cost without interpenetration; viable when one was found and the joint is articulated there (mean articular distance ≤ 1.07 × d_t, d_t = --articular-target or the neutral mean distance)",
            (true, false) => "no interpenetration of the bone meshes, and articulated (mean articular distance ≤ 1.07 × d_t, d_t = --articular-target or the neutral mean distance; Demuth et al.)",
            _ => "interpenetration of the bone meshes only (no articulation criterion)",
        },
        "translations": translations.map(|h| json!({
            "box_half_width_m": h,
            "frame": "parent joint frame; a child point x lies at R·x + t",
            "max_viable_translation_m": s.max_viable_translation,
        })),
        "ignore_within_m": ignore_within,
        "ignored_triangles": { "parent": ignored[0], "child": ignored[1] },
        "poses": s.poses,
        "viable": s.viable,
        "no_viable_advice": advice,
        "penetrating": s.penetrating,
        "disarticulated": s.disarticulated,
        "articular_within_m": args.articular,
        "articular": articular_summary,
        "neutral_contacts": neutral_contacts,
        "seconds": s.seconds,
        "poses_per_second": s.poses_per_second,
        "prepare_seconds": prepare_seconds,
        "step_deg": s.step_deg,
        "neutral_viable": s.neutral_viable,
        "volume_deg3": s.volume_deg3,
        "volume_fraction": s.volume_fraction,
        "connected_region": connected_json,
        "extremes": {
            "flexion": axis(0, extremes.map(|e| e.flexion)),
            "abduction": axis(1, extremes.map(|e| e.abduction)),
            "rotation": axis(2, extremes.map(|e| e.rotation)),
        },
        "model_coordinates": coordinates,
        "suggested_coordinate_ranges": suggested.iter().map(SuggestedRange::to_json).collect::<Vec<_>>(),
        "suggested_from": "connected_region: the per-axis extremes of the viable region connected to the neutral pose",
        "whole_set_suggested_coordinate_ranges": whole_set_suggested.iter().map(SuggestedRange::to_json).collect::<Vec<_>>(),
    });

    if let Some(p) = &args.write_ranges {
        let mut ranged = model.clone();
        let written = apply_ranges(&mut ranged, &suggested);
        let text = paleomech_osim::export_osim(&ranged);
        write_atomically(p, text.as_bytes()).map_err(|e| {
            CliError::user(format!("--write-ranges: cannot write {}: {e}", p.display()))
        })?;
        summary["ranges_written"] = json!({
            "osim": p.display().to_string(),
            "coordinates": written,
        });
    }

    if let Some(rec) = recording {
        let target = record_cloud(rec, &joint.name, &map)?;
        summary["rrd"] = json!(target.map(|t| t.display().to_string()));
    }

    // rom_<joint>.json: the summary and the viable set.
    let columns: Vec<&str> = if map.translations.is_some() {
        vec![
            "flexion_deg",
            "abduction_deg",
            "rotation_deg",
            "tx_m",
            "ty_m",
            "tz_m",
        ]
    } else {
        vec!["flexion_deg", "abduction_deg", "rotation_deg"]
    };
    let viable_poses: Vec<Value> = map
        .viable_poses_with_translations()
        .iter()
        .map(|(p, t)| {
            if map.translations.is_some() {
                json!([
                    p.flexion_deg,
                    p.abduction_deg,
                    p.rotation_deg,
                    t.x,
                    t.y,
                    t.z
                ])
            } else {
                json!([p.flexion_deg, p.abduction_deg, p.rotation_deg])
            }
        })
        .collect();
    let document = json!({
        "schema": "paleomech.rom",
        "schema_version": 1,
        "summary": summary,
        "viable_pose_columns": columns,
        "viable_poses": viable_poses,
    });
    let bytes =
        serde_json::to_vec_pretty(&document).map_err(|e| CliError::Internal(e.to_string()))?;
    write_atomically(&json_path, &bytes)
        .map_err(|e| CliError::user(format!("cannot write {}: {e}", json_path.display())))?;

    let text =
        serde_json::to_string_pretty(&summary).map_err(|e| CliError::Internal(e.to_string()))?;
    println!("{text}");
    Ok(())
}

/// Records the viable poses of `map` into `rec` and closes it: `rom/<joint>/viable` (Points3D at
/// (flexion, abduction, rotation) in degrees), `rom/<joint>/grid` (the swept box), a text log
/// `rom/<joint>/log` with the viable and non-viable counts, and a legend `rom/<joint>/axes`.
/// Returns the final `.rrd` path.
fn record_cloud(rec: Recording, joint: &str, map: &RomMap) -> Result<Option<PathBuf>, CliError> {
    let stream = rec.stream().clone();
    let mut problems = RecordProblems::default();
    let s = &map.summary;
    let points: Vec<[f32; 3]> = map
        .viable_poses()
        .iter()
        .map(|p| {
            [
                p.flexion_deg as f32,
                p.abduction_deg as f32,
                p.rotation_deg as f32,
            ]
        })
        .collect();
    let step = s.step_deg.iter().copied().fold(f64::INFINITY, f64::min);
    log(
        &stream,
        entity_path(&["rom", joint, "viable"]),
        &Points3D::new(points)
            .with_radii([Radius::new_scene_units((0.2 * step) as f32)])
            .with_colors([Color::from_rgb(60, 170, 90)]),
        true,
        &mut problems,
    );
    let g = &map.grid;
    let lo = [g.flexion.min_deg, g.abduction.min_deg, g.rotation.min_deg];
    let hi = [g.flexion.max_deg, g.abduction.max_deg, g.rotation.max_deg];
    log(
        &stream,
        entity_path(&["rom", joint, "grid"]),
        &Boxes3D::from_mins_and_sizes(
            [[lo[0] as f32, lo[1] as f32, lo[2] as f32]],
            [[
                (hi[0] - lo[0]) as f32,
                (hi[1] - lo[1]) as f32,
                (hi[2] - lo[2]) as f32,
            ]],
        )
        .with_colors([Color::from_rgb(128, 128, 128)]),
        true,
        &mut problems,
    );
    log(
        &stream,
        entity_path(&["rom", joint, "log"]),
        &TextLog::new(format!(
            "joint {joint}: {} of {} poses viable; {} not viable ({} interpenetrating, {} disarticulated)",
            s.viable,
            s.poses,
            s.poses - s.viable,
            s.penetrating,
            s.disarticulated
        ))
        .with_level(TextLogLevel::INFO),
        true,
        &mut problems,
    );
    log(
        &stream,
        entity_path(&["rom", joint, "axes"]),
        &TextDocument::new(format!(
            "# ROM map of {joint}\n\nEach point is a viable pose: x = flexion, y = abduction, \
             z = long-axis rotation, all in degrees (z-y'-x'' joint coordinate system); grid step \
             {step}°. The grey box is the swept grid."
        ))
        .with_media_type(MediaType::markdown()),
        true,
        &mut problems,
    );
    if let Some(p) = problems.0.first() {
        return Err(CliError::Internal(format!("recording: {p}")));
    }
    rec.finish()
        .map_err(|e| CliError::user(format!("--rrd: {e}")))
}

/// A progress bar of `n` poses on stderr when stderr is a terminal.
fn progress_bar(n: u64) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(n);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} poses  {per_sec}  eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    Some(bar)
}
