//! `paleomech playback SCENE --motion FILE.mot [--out DIR] [--rrd FILE] [--feet A,B]
//! [--ground-height Y] [--foot-stiffness K]`: plays a motion with foot–ground contact in rapier
//! (`paleomech_rapier::playback`: every coordinate prescribed, each foot a dynamic body tied to
//! its prescribed pose by a stiff spring) and writes, per motion frame, every foot's contact
//! force and lift (`contact_forces.csv`) and every muscle's length (`lengths.csv`, the same
//! columns as `paleomech motion`), plus an optional Rerun recording on a `playback_time_ms`
//! timeline with the total contact force as the GRF arrow.
//!
//! The contact force is the normal force rapier's ground exerts on the spring-tied feet: a
//! penalty force from imposed kinematics (≈ k × how far the motion puts a foot into the ground),
//! not a measured or predicted ground reaction force. Its timing is meaningful, its magnitude
//! scales with `--foot-stiffness`.
//!
//! Defaults: the feet are the study's ground-contact body and its mirror (`R_`↔`L_`,
//! `_r`↔`_l`); each foot collider is the convex hull of the foot body's bone meshes; the ground
//! is level through the study's ground-contact point in the study's first posture (its listed
//! values; a balance coordinate is not re-solved), or, without a study, through the lowest foot
//! point over the motion. Locked coordinates keep their locked value (as in `motion`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use glam::DVec3;
use paleomech_engine::ecs::{GroundReactionForce, Sim};
use paleomech_engine::model::Model;
use paleomech_engine::model::build_tree;
use paleomech_engine::paths::{PathModel, WrapHistory};
use paleomech_engine::scene::Scene;
use paleomech_rapier::contact::{foot_hull_from_meshes, lowest_point};
use paleomech_rapier::{FootSpec, Playback, PlaybackOptions, playback};
use paleomech_rerun::{RecordTimelines, RecordingSink, RerunPlugin, finish_recording};

use super::model_source::default_out;
use super::{CliError, load_model_source, write_atomically};

/// A foot is "in contact" in the printed summary when its force exceeds this, N.
const CONTACT_THRESHOLD: f64 = 1.0;

/// Arguments of `paleomech playback`.
#[derive(Debug, Args)]
pub struct PlaybackArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub scene: PathBuf,
    /// The motion: OpenSim .mot/.sto (degrees or radians per its header) or CSV of coordinates.
    #[arg(long)]
    pub motion: PathBuf,
    /// Output folder (default: out/<scene>/playback).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write a Rerun recording to this .rrd file.
    #[arg(long)]
    pub rrd: Option<PathBuf>,
    /// Foot bodies, comma-separated (default: the study's contact body and its mirror).
    #[arg(long, value_delimiter = ',')]
    pub feet: Vec<String>,
    /// Ground height, m (default: see the command's documentation).
    #[arg(value_parser = super::finite_f64, long, allow_hyphen_values = true)]
    pub ground_height: Option<f64>,
    /// Stiffness of the spring tying each foot to its prescribed pose, N/m.
    #[arg(value_parser = super::finite_f64, long, default_value_t = PlaybackOptions::default().foot_stiffness)]
    pub foot_stiffness: f64,
    /// Largest time step, s.
    #[arg(value_parser = super::finite_f64, long, default_value_t = PlaybackOptions::default().dt)]
    pub dt: f64,
}

/// Runs `paleomech playback`.
pub fn playback_command(args: &PlaybackArgs) -> Result<(), CliError> {
    let scene = load_model_source(&args.scene)?.scene;
    let model = &scene.model;
    let motion = paleomech_osim::read_motion(&args.motion, model)
        .map_err(|e| CliError::user(e.to_string()))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&scene, "playback"));
    // Open the recording first so an unwritable path fails before the simulation.
    let plugin = match &args.rrd {
        Some(p) => Some(
            RerunPlugin::new(RecordingSink::File(p.clone()))
                .map_err(|e| CliError::user(e.to_string()))?,
        ),
        None => None,
    };
    let poses: Vec<Vec<f64>> = motion
        .poses(model)
        .into_iter()
        .map(|q| hold_locked(model, q))
        .collect();
    let feet = foot_specs(&scene, &args.feet)?;
    let ground = match args.ground_height {
        Some(h) => h,
        None => default_ground(&scene, &feet, &poses)?,
    };
    let options = PlaybackOptions {
        dt: args.dt,
        foot_stiffness: args.foot_stiffness,
        ..PlaybackOptions::default()
    };
    let p = playback(model, &motion.time, &poses, &feet, ground, &options)
        .map_err(|e| CliError::user(format!("{}: {e}", args.motion.display())))?;
    let lengths = lengths_csv(model, &motion.time, &poses, &args.motion)?;
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        write_atomically(&path, text.as_bytes())
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", path.display())))
    };
    write("contact_forces.csv", &contact_csv(&p))?;
    write("lengths.csv", &lengths)?;
    println!(
        "{} frames, ground at y = {ground:.4} m, foot spring {} N/m: wrote {}/contact_forces.csv and {}/lengths.csv",
        p.frames.len(),
        options.foot_stiffness,
        out.display(),
        out.display()
    );
    for line in contact_summary(&p) {
        println!("{line}");
    }
    println!(
        "note: contact forces are penalty forces of the imposed motion (≈ foot stiffness × how far \
         the motion puts a foot into the ground), not a measured ground reaction force"
    );
    if let Some(plugin) = plugin {
        record(model, &motion.time, &poses, &p, plugin)?;
    }
    Ok(())
}

/// `q` with every locked coordinate at its locked (default) value.
fn hold_locked(model: &Model, mut q: Vec<f64>) -> Vec<f64> {
    for (k, c) in model.coordinates.iter().enumerate() {
        if c.locked {
            q[k] = c.default;
        }
    }
    q
}

/// The mirror name of a body (`R_x`↔`L_x`, `x_r`↔`x_l`), if it follows either convention.
fn mirror(name: &str) -> Option<String> {
    let swaps = [("R_", "L_"), ("L_", "R_"), ("r_", "l_"), ("l_", "r_")];
    for (a, b) in swaps {
        if let Some(rest) = name.strip_prefix(a) {
            return Some(format!("{b}{rest}"));
        }
    }
    let swaps = [("_r", "_l"), ("_l", "_r"), ("_R", "_L"), ("_L", "_R")];
    for (a, b) in swaps {
        if let Some(rest) = name.strip_suffix(a) {
            return Some(format!("{rest}{b}"));
        }
    }
    None
}

/// The feet: the named bodies, or the study's contact body and its mirror; each with the convex
/// hull of its meshes.
fn foot_specs(scene: &Scene, names: &[String]) -> Result<Vec<FootSpec>, CliError> {
    let model = &scene.model;
    let names: Vec<String> = if names.is_empty() {
        let spec = scene.study.as_ref().ok_or_else(|| {
            CliError::user(format!(
                "{} has no study (no ground_contact; an OpenSim .osim never has one): name the foot bodies with --feet",
                scene.file.display()
            ))
        })?;
        let mut v = vec![spec.contact_body.clone()];
        if let Some(m) = mirror(&spec.contact_body).filter(|m| model.body_index(m).is_some()) {
            v.push(m);
        }
        v
    } else {
        names.to_vec()
    };
    names
        .iter()
        .map(|n| {
            let i = model
                .bodies
                .iter()
                .position(|b| &b.name == n)
                .ok_or_else(|| {
                    CliError::user(format!("--feet: scene {} has no body '{n}'", scene.name))
                })?;
            let hull =
                foot_hull_from_meshes(model, i).map_err(|e| CliError::user(e.to_string()))?;
            Ok(FootSpec {
                name: n.clone(),
                body: i + 1,
                shapes: vec![hull],
            })
        })
        .collect()
}

/// The default ground height (m): y of the study's contact point in its first posture, else the
/// lowest foot point over the motion.
fn default_ground(scene: &Scene, feet: &[FootSpec], poses: &[Vec<f64>]) -> Result<f64, CliError> {
    let model = &scene.model;
    let tree = build_tree(model).map_err(|e| CliError::user(e.to_string()))?;
    let pose_at = |q: &[f64]| {
        let mut q = q.to_vec();
        tree.apply_couplers(&mut q);
        tree.poses(&q)
    };
    if let Some(spec) = &scene.study
        && let Some(posture) = spec.postures.first()
        && let Some(b) = model.body_index(&spec.contact_body)
    {
        let mut q = model.default_coordinates();
        for (name, v) in &posture.values {
            if let Some(k) = model.coordinate_index(name) {
                q[k] = *v;
            }
        }
        let q = hold_locked(model, q);
        return Ok(pose_at(&q)[b].transform_point3(spec.contact_point).y);
    }
    let mut low = f64::INFINITY;
    for q in poses {
        let p = pose_at(q);
        for f in feet {
            for s in &f.shapes {
                low = low.min(lowest_point(s, &p[f.body]));
            }
        }
    }
    if low.is_finite() {
        Ok(low)
    } else {
        Err(CliError::user(
            "no foot point to place the ground at: give --ground-height",
        ))
    }
}

/// Every muscle's length (m) at every frame, in the columns of `paleomech motion`'s lengths.csv.
fn lengths_csv(
    model: &Model,
    times: &[f64],
    poses: &[Vec<f64>],
    motion: &Path,
) -> Result<String, CliError> {
    let paths = PathModel::new(model).map_err(|e| CliError::user(e.to_string()))?;
    let mut history = WrapHistory::new(&paths);
    let mut s = String::from("time_s");
    for mu in &model.muscles {
        let _ = write!(s, ",{}", mu.name);
    }
    s.push('\n');
    for (t, q) in times.iter().zip(poses) {
        let _ = write!(s, "{t}");
        for (mu, r) in model.muscles.iter().zip(paths.evaluate(q, &mut history)) {
            if !r.length.is_finite() {
                return Err(CliError::user(format!(
                    "{}: muscle '{}' has no finite length at t = {t} s; check the motion's values",
                    motion.display(),
                    mu.name
                )));
            }
            let _ = write!(s, ",{:.9}", r.length);
        }
        s.push('\n');
    }
    Ok(s)
}

/// `contact_forces.csv`: per frame and foot the normal (vertical) contact force (N), the
/// contact point (m, empty without contact), the foot's lift above its prescribed pose (m) and
/// the prescribed foot's clearance above the ground (m, negative: into the ground).
fn contact_csv(p: &Playback) -> String {
    let mut s = String::from("time_s");
    for f in &p.feet {
        let _ = write!(
            s,
            ",{f}_force_N,{f}_cop_x_m,{f}_cop_z_m,{f}_lift_m,{f}_clearance_m"
        );
    }
    s.push('\n');
    for fr in &p.frames {
        let _ = write!(s, "{}", fr.time);
        for ((c, lift), clear) in fr.contacts.iter().zip(&fr.lift).zip(&fr.clearance) {
            let _ = write!(s, ",{:.6}", c.force.y);
            match c.centre_of_pressure {
                Some(cop) => {
                    let _ = write!(s, ",{:.6},{:.6}", cop.x, cop.z);
                }
                None => s.push_str(",,"),
            }
            let _ = write!(s, ",{lift:.9},{clear:.9}");
        }
        s.push('\n');
    }
    s
}

/// One line per foot: its contact windows (force > 1 N) and its peak force.
fn contact_summary(p: &Playback) -> Vec<String> {
    p.feet
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let force = |k: usize| p.frames[k].contacts[i].force.y;
            let mut windows = Vec::new();
            let mut start = None;
            for k in 0..p.frames.len() {
                let on = force(k) > CONTACT_THRESHOLD;
                match (on, start) {
                    (true, None) => start = Some(k),
                    (false, Some(s)) => {
                        windows.push((p.frames[s].time, p.frames[k - 1].time));
                        start = None;
                    }
                    _ => {}
                }
            }
            if let Some(s) = start {
                windows.push((p.frames[s].time, p.frames[p.frames.len() - 1].time));
            }
            let (kmax, fmax) = (0..p.frames.len())
                .map(|k| (k, force(k)))
                .fold((0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
            if windows.is_empty() {
                format!("{name}: no contact")
            } else {
                let w: Vec<String> = windows
                    .iter()
                    .map(|(a, b)| format!("{a:.3}–{b:.3} s"))
                    .collect();
                format!(
                    "{name}: contact {} (force > {CONTACT_THRESHOLD} N), peak {fmax:.1} N at {:.3} s",
                    w.join(", "),
                    p.frames[kmax].time
                )
            }
        })
        .collect()
}

/// The Rerun recording: the model at every frame on `playback_time_ms`, the total contact force
/// as the GRF arrow at the force-weighted contact point.
fn record(
    model: &Model,
    times: &[f64],
    poses: &[Vec<f64>],
    p: &Playback,
    plugin: RerunPlugin,
) -> Result<(), CliError> {
    let mut sim = Sim::new();
    sim.add_plugin(plugin);
    sim.spawn_model(model.clone())
        .map_err(|e| CliError::user(e.to_string()))?;
    let mut point = DVec3::ZERO;
    for ((t, q), fr) in times.iter().zip(poses).zip(&p.frames) {
        for (c, v) in model.coordinates.iter().zip(q) {
            sim.set_coordinate(&c.name, *v);
        }
        let (mut force, mut moment, mut weight) = (DVec3::ZERO, DVec3::ZERO, 0.0);
        for c in &fr.contacts {
            if let Some(cop) = c.centre_of_pressure {
                force += c.force;
                moment += c.force.y * cop;
                weight += c.force.y;
            }
        }
        // Without contact the arrow stays at the last contact point with zero length.
        if weight > 0.0 {
            point = moment / weight;
        }
        sim.world
            .insert_resource(GroundReactionForce { point, force });
        sim.world
            .get_resource_or_insert_with(RecordTimelines::default)
            .0
            .insert("playback_time_ms".to_string(), (t * 1000.0).round() as i64);
        sim.tick();
    }
    let summary = finish_recording(&mut sim).map_err(|e| CliError::user(e.to_string()))?;
    for w in &summary.problems {
        eprintln!("warning: recording: {w}");
    }
    if let Some(path) = summary.path {
        println!(
            "wrote {} (open it with `rerun {}`)",
            path.display(),
            path.display()
        );
    }
    Ok(())
}
