//! Scene calls that declare a maximal-load study and bring in external models and motions.
//! Angles in **degrees**, lengths in metres, forces in newtons.
//!
//! ```rhai
//! import_osim("model/Rankin2016_Ostrich.osim");      // needs a SceneIo (the CLI gives one)
//! import_mjcf("model/myolegs.xml");                  // or an MJCF (MuJoCo) model, MuJoCo wrap mode
//! lock("R_knee_varus");                               // drop a coordinate from the analysis
//! ground_contact(#{ body: "R_pes", at: [0.1, -0.02, 0.0] });
//! reserve("R_mtp_angle", #{ bound: 738.0 });          // |τ| ≤ 738 N·m, cost (τ/738)²; reserve("x") = unbounded, cost τ²
//! reserve("R_hip_abduction", #{ optimal_force: 1.0 }); // cost (τ/optimal_force)², as OpenSim
//! pose("midstance", #{ deg: #{ R_knee_angle: -60.0 }, balance: "R_hip_extension" });
//! pose("run", #{ deg: #{…}, balance: "r_hip_flexion", midline: "r_hip_abduction" }); // GRF on the midline
//! motion_pose("run", #{ file: "model/motions/Ostrich_Run.mot", time: 0.335 });
//! strength("model", #{ model: true });                // or fmax_bw: 2.0, fmax_bw_by_muscle: #{…}
//! strength("3m", #{ sellers_mass_kg_by_muscle: #{…} }); // variant 3 on this model's excursions
//! strength("2", #{ fmax_bw_by_muscle: #{…}, scale_groups: #{ "4": 1.5 } }); // × 1.5 on group 4
//! max_load_study(#{ hip_height: 0.9, extensors: #{ hip: "R_hip_extension" }, mtp: "R_mtp_angle" });
//! // extensor means over anatomical groups (muscle `group`) or named muscles instead of the sign rule:
//! // max_load_study(#{ …, extensor_groups: #{ hip: ["2"], knee: ["3"], ankle: ["6"] } });
//! ```

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;
use std::rc::Rc;

use glam::DVec3;
use rhai::{Engine, EvalAltResult, Map, NativeCallContext, Position};

use super::api::{SceneBuilder, resolve_asset};
use super::options::{Options, number};
use crate::loads::STANDARD_GRAVITY;
use crate::model::{CoordinateKind, Model};
use crate::optimize::study::{FmaxSource, Posture, ReserveSpec, StrengthVariant, StudySpec};
use crate::paths::excursion::ExcursionSpec;

/// File access a scene may ask for beyond meshes: importing other model formats and reading
/// motions. The engine knows no file formats besides meshes; the CLI plugs the OpenSim reader in.
pub trait SceneIo {
    /// Reads a model file (e.g. `.osim`).
    fn import_model(&self, path: &Path) -> Result<Model, String>;
    /// Reads an MJCF (MuJoCo XML) model file. The default says this program cannot.
    fn import_mjcf(&self, path: &Path) -> Result<Model, String> {
        Err(format!(
            "{}: this program cannot import MJCF models (run the scene with `paleomech`)",
            path.display()
        ))
    }
    /// The coordinate values (rad or m, by coordinate name) of the motion frame nearest `time` (s).
    fn motion_frame(
        &self,
        path: &Path,
        model: &Model,
        time: f64,
    ) -> Result<BTreeMap<String, f64>, String>;
}

/// A study being declared.
#[derive(Debug, Clone, Default)]
pub struct StudyDraft {
    /// Set by `ground_contact`: the contact body's name and the contact point in its frame, m.
    pub contact: Option<(String, DVec3)>,
    /// Postures declared by `pose` and `motion_pose`, in script order.
    pub postures: Vec<Posture>,
    /// Strength variants declared by `strength`, in script order.
    pub variants: Vec<StrengthVariant>,
    /// Reserve actuators declared by `reserve`, in script order.
    pub reserves: Vec<ReserveSpec>,
    /// Set by `mtu_excursions`.
    pub excursion: Option<ExcursionSpec>,
    /// Set by `max_load_study`.
    pub spec: Option<StudySpec>,
}

type CallResult<T> = Result<T, Box<EvalAltResult>>;

fn fail<T>(message: String, pos: Position) -> CallResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(message.into(), pos)))
}

fn number_map(call: &str, key: &str, m: Map) -> Result<BTreeMap<String, f64>, String> {
    m.into_iter()
        .map(|(k, v)| {
            number(&v)
                .map(|x| (k.to_string(), x))
                .ok_or_else(|| format!("{call}: '{key}.{k}' must be a finite number"))
        })
        .collect()
}

/// Converts degrees (rotational) or metres (translational) values to model units, checking that
/// each named coordinate exists and has the right kind for the key it came under.
fn posture_values(
    call: &str,
    model: &Model,
    deg: BTreeMap<String, f64>,
    metres: BTreeMap<String, f64>,
) -> Result<BTreeMap<String, f64>, String> {
    let mut out = BTreeMap::new();
    for (key, values, kind) in [
        ("deg", deg, CoordinateKind::Rotational),
        ("m", metres, CoordinateKind::Translational),
    ] {
        for (name, v) in values {
            let c = model
                .coordinates
                .iter()
                .find(|c| c.name == name)
                .ok_or_else(|| format!("{call}: unknown coordinate '{name}' in '{key}'"))?;
            if c.kind != kind {
                return Err(format!(
                    "{call}: coordinate '{name}' is {:?}; give it under '{}'",
                    c.kind,
                    if key == "deg" { "m" } else { "deg" }
                ));
            }
            out.insert(
                name,
                if kind == CoordinateKind::Rotational {
                    v.to_radians()
                } else {
                    v
                },
            );
        }
    }
    Ok(out)
}

fn parse_pose(name: &str, opts: Map, b: &SceneBuilder) -> Result<Posture, String> {
    let call = format!("pose(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &["deg", "m", "balance", "midline", "midline_offset"],
    )?;
    let deg = o
        .map("deg")?
        .map(|m| number_map(&call, "deg", m))
        .transpose()?
        .unwrap_or_default();
    let metres = o
        .map("m")?
        .map(|m| number_map(&call, "m", m))
        .transpose()?
        .unwrap_or_default();
    let values = posture_values(&call, &b.model, deg, metres)?;
    let balance = o.string("balance")?;
    check_coordinate(&call, &b.model, balance.as_deref())?;
    let midline = o.string("midline")?;
    check_coordinate(&call, &b.model, midline.as_deref())?;
    if midline.is_some() && midline == balance {
        return Err(format!(
            "{call}: balance and midline must turn different coordinates"
        ));
    }
    let midline_offset = o.number_or("midline_offset", 0.0)?;
    if !midline_offset.is_finite() {
        return Err(format!(
            "{call}: midline_offset must be a finite distance (m), got {midline_offset}"
        ));
    }
    if midline.is_none() && o.has("midline_offset") {
        return Err(format!(
            "{call}: midline_offset needs 'midline' (the coordinate that moves the foot)"
        ));
    }
    Ok(Posture {
        name: name.to_string(),
        values,
        balance,
        midline,
        midline_offset,
    })
}

fn check_coordinate(call: &str, model: &Model, name: Option<&str>) -> Result<(), String> {
    match name {
        Some(n) if model.coordinate_index(n).is_none() => {
            Err(format!("{call}: unknown coordinate '{n}'"))
        }
        _ => Ok(()),
    }
}

fn parse_motion_pose(
    name: &str,
    opts: Map,
    b: &SceneBuilder,
    io: Option<&Rc<dyn SceneIo>>,
) -> Result<Posture, String> {
    let call = format!("motion_pose(\"{name}\")");
    let o = Options::new(&call, opts, &["file", "time", "balance", "deg"])?;
    let file = o
        .string("file")?
        .ok_or_else(|| format!("{call}: option 'file' is required"))?;
    let time = o.number("time")?;
    let io = io.ok_or_else(|| {
        format!("{call}: this program cannot read motion files (run the scene with `paleomech`)")
    })?;
    let path = resolve_asset(&b.dir, &file).map_err(|e| format!("{call}: {e}"))?;
    let mut values = io
        .motion_frame(&path, &b.model, time)
        .map_err(|e| format!("{call}: {e}"))?;
    let deg = o
        .map("deg")?
        .map(|m| number_map(&call, "deg", m))
        .transpose()?
        .unwrap_or_default();
    values.extend(posture_values(&call, &b.model, deg, BTreeMap::new())?);
    let balance = o.string("balance")?;
    check_coordinate(&call, &b.model, balance.as_deref())?;
    Ok(Posture {
        name: name.to_string(),
        values,
        balance,
        midline: None,
        midline_offset: 0.0,
    })
}

fn parse_strength(name: &str, opts: Map) -> Result<StrengthVariant, String> {
    let call = format!("strength(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &[
            "model",
            "fmax_bw",
            "fmax_bw_by_muscle",
            "fmax_n_by_muscle",
            "sellers_mass_kg_by_muscle",
            "scale_groups",
        ],
    )?;
    let group_scale = o
        .map("scale_groups")?
        .map(|m| number_map(&call, "scale_groups", m))
        .transpose()?
        .unwrap_or_default();
    if let Some((g, k)) = group_scale
        .iter()
        .find(|(_, k)| !(k.is_finite() && **k > 0.0))
    {
        return Err(format!("{call}: scale_groups.{g} must be > 0, got {k}"));
    }
    let mut sources = Vec::new();
    if o.bool_or("model", false)? {
        sources.push(FmaxSource::Model);
    }
    if o.has("fmax_bw") {
        let k = o.number("fmax_bw")?;
        if !(k.is_finite() && k > 0.0) {
            return Err(format!("{call}: fmax_bw must be > 0, got {k}"));
        }
        sources.push(FmaxSource::AllBodyWeights(k));
    }
    if let Some(m) = o.map("sellers_mass_kg_by_muscle")? {
        let key = "sellers_mass_kg_by_muscle";
        let t = number_map(&call, key, m)?;
        if let Some((m, v)) = t.iter().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
            return Err(format!("{call}: {key}.{m} must be > 0 kg, got {v}"));
        }
        sources.push(FmaxSource::SellersOnModel(t));
    }
    for (key, newtons) in [("fmax_bw_by_muscle", false), ("fmax_n_by_muscle", true)] {
        if let Some(m) = o.map(key)? {
            let t = number_map(&call, key, m)?;
            if let Some((m, v)) = t.iter().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
                return Err(format!("{call}: {key}.{m} must be > 0, got {v}"));
            }
            sources.push(if newtons {
                FmaxSource::Newtons(t)
            } else {
                FmaxSource::BodyWeights(t)
            });
        }
    }
    match sources.len() {
        1 => Ok(StrengthVariant {
            name: name.to_string(),
            fmax: sources.remove(0),
            group_scale,
        }),
        0 => Err(format!(
            "{call}: give one of model: true, fmax_bw, fmax_bw_by_muscle, fmax_n_by_muscle or sellers_mass_kg_by_muscle"
        )),
        _ => Err(format!("{call}: give only one Fmax source")),
    }
}

fn parse_study(opts: Map, b: &SceneBuilder) -> Result<StudySpec, String> {
    let call = "max_load_study";
    let o = Options::new(
        call,
        opts,
        &[
            "hip_height",
            "gravity",
            "extensors",
            "extensor_groups",
            "extensor_muscles",
            "mtp",
        ],
    )?;
    let d = &b.study;
    let (contact_body, contact_point) = d.contact.clone().ok_or_else(|| {
        format!("{call}: declare the ground contact first with ground_contact(#{{ body, at }})")
    })?;
    if d.postures.is_empty() {
        return Err(format!(
            "{call}: declare at least one posture with pose(…) or motion_pose(…)"
        ));
    }
    if d.variants.is_empty() {
        return Err(format!(
            "{call}: declare at least one strength variant with strength(…)"
        ));
    }
    let hip_height = o.number("hip_height")?;
    if !(hip_height.is_finite() && hip_height > 0.0) {
        return Err(format!(
            "{call}: hip_height must be > 0 m, got {hip_height}"
        ));
    }
    let gravity = o.number_or("gravity", STANDARD_GRAVITY)?;
    let mut extensor_joints = BTreeMap::new();
    if let Some(m) = o.map("extensors")? {
        for (k, v) in m {
            if !["hip", "knee", "ankle"].contains(&k.as_str()) {
                return Err(format!(
                    "{call}: extensors.{k}: the joints are hip, knee and ankle"
                ));
            }
            let c = v
                .into_string()
                .map_err(|_| format!("{call}: extensors.{k} must be a coordinate name"))?;
            check_coordinate(call, &b.model, Some(&c))?;
            extensor_joints.insert(k.to_string(), c);
        }
    }
    let extensor_muscles = parse_extensor_muscles(call, &o, &b.model)?;
    let mtp = o.string("mtp")?;
    check_coordinate(call, &b.model, mtp.as_deref())?;
    Ok(StudySpec {
        contact_body,
        contact_point,
        postures: d.postures.clone(),
        variants: d.variants.clone(),
        reserves: d.reserves.clone(),
        hip_height,
        gravity,
        extensor_joints,
        extensor_muscles,
        mtp_coordinate: mtp,
        excursion: d.excursion.clone(),
        bisection_cross_check: true,
    })
}

/// `extensor_groups: #{ hip: ["2"], … }` (muscle `group` labels, e.g. Bishop et al. 2021
/// Table 3's functional groups) and `extensor_muscles: #{ hip: ["GMAX", …], … }` (names) → the
/// muscles averaged per joint. A joint may be given by one of the two, not both; every group
/// must have at least one muscle and every name must be a muscle of the model.
fn parse_extensor_muscles(
    call: &str,
    o: &Options,
    model: &Model,
) -> Result<BTreeMap<String, Vec<String>>, String> {
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for key in ["extensor_groups", "extensor_muscles"] {
        let Some(m) = o.map(key)? else { continue };
        for (joint, v) in m {
            if !["hip", "knee", "ankle"].contains(&joint.as_str()) {
                return Err(format!(
                    "{call}: {key}.{joint}: the joints are hip, knee and ankle"
                ));
            }
            if out.contains_key(joint.as_str()) {
                return Err(format!(
                    "{call}: the {joint} is given in both extensor_groups and extensor_muscles; keep one"
                ));
            }
            let list: Vec<String> = v
                .into_typed_array::<rhai::ImmutableString>()
                .map_err(|_| format!("{call}: {key}.{joint} must be a list of strings"))?
                .into_iter()
                .map(|x| x.to_string())
                .collect();
            let muscles: Vec<String> = if key == "extensor_groups" {
                for g in &list {
                    if !model.muscles.iter().any(|m| m.group.as_deref() == Some(g)) {
                        return Err(format!(
                            "{call}: {key}.{joint}: no muscle has group '{g}' (set `group` in muscle(…))"
                        ));
                    }
                }
                model
                    .muscles
                    .iter()
                    .filter(|m| m.group.as_ref().is_some_and(|g| list.contains(g)))
                    .map(|m| m.name.clone())
                    .collect()
            } else {
                for n in &list {
                    if !model.muscles.iter().any(|m| &m.name == n) {
                        return Err(format!("{call}: {key}.{joint}: unknown muscle '{n}'"));
                    }
                }
                list
            };
            if muscles.is_empty() {
                return Err(format!("{call}: {key}.{joint} is empty"));
            }
            out.insert(joint.to_string(), muscles);
        }
    }
    Ok(out)
}

fn parse_excursion(opts: Map, b: &SceneBuilder) -> Result<ExcursionSpec, String> {
    let call = "mtu_excursions";
    let o = Options::new(
        call,
        opts,
        &["fixed_deg", "sweep", "samples", "reference_m"],
    )?;
    let fixed = o
        .map("fixed_deg")?
        .map(|m| number_map(call, "fixed_deg", m))
        .transpose()?
        .unwrap_or_default();
    let fixed = posture_values(call, &b.model, fixed, BTreeMap::new())?;
    let sweep = o.string_list("sweep")?.ok_or_else(|| {
        format!("{call}: option 'sweep' (a list of coordinate names) is required")
    })?;
    for c in &sweep {
        check_coordinate(call, &b.model, Some(c))?;
    }
    let samples = o.number_or("samples", 9.0)?;
    if !((2.0..=1000.0).contains(&samples) && samples.fract() == 0.0) {
        return Err(format!(
            "{call}: samples must be a whole number in 2..=1000, got {samples}"
        ));
    }
    let reference = o
        .map("reference_m")?
        .map(|m| number_map(call, "reference_m", m))
        .transpose()?
        .unwrap_or_default();
    Ok(ExcursionSpec {
        fixed,
        sweep,
        samples: samples as usize,
        reference,
    })
}

/// Registers the study and import calls on `engine`.
/// Reads the model file `file` (relative to the scene folder) for the verb `call` through `io`.
/// Errors: no `io` (this program cannot import models), a path outside the scene folder, or the
/// importer's error, each naming the verb and the file.
pub(super) fn import_model_file(
    call: &str,
    file: &str,
    b: &SceneBuilder,
    io: Option<&dyn SceneIo>,
) -> Result<Model, String> {
    let Some(io) = io else {
        return Err(format!(
            "{call}(\"{file}\"): this program cannot import models (run the scene with `paleomech`)"
        ));
    };
    let path = resolve_asset(&b.dir, file).map_err(|e| format!("{call}: {e}"))?;
    let imported = if call == "import_mjcf" {
        io.import_mjcf(&path)
    } else {
        io.import_model(&path)
    };
    imported.map_err(|e| format!("{call}(\"{file}\"): {e}"))
}

/// Registers the study verbs on `engine`, writing into `builder`: `import_osim`, `import_mjcf`, `lock`,
/// `ground_contact`, `reserve`, `pose`, `motion_pose`, `strength`, `mtu_excursions` and
/// `max_load_study`. `io` imports models and reads motion frames; without it `import_osim` and
/// `motion_pose` fail with a script error.
pub fn register_study(
    engine: &mut Engine,
    builder: Rc<RefCell<SceneBuilder>>,
    io: Option<Rc<dyn SceneIo>>,
) {
    // `import_osim("m.osim")` and `import_mjcf("m.xml")`: the imported model replaces the
    // scene's (keeping the scene's name when it has one).
    for verb in ["import_osim", "import_mjcf"] {
        let b = builder.clone();
        let i = io.clone();
        engine.register_fn(
            verb,
            move |ctx: NativeCallContext, file: &str| -> CallResult<()> {
                let pos = ctx.call_position();
                let model = import_model_file(verb, file, &b.borrow(), i.as_deref())
                    .or_else(|e| fail(e, pos))?;
                let mut builder = b.borrow_mut();
                let name = std::mem::take(&mut builder.model.name);
                builder.model = model;
                if !name.is_empty() {
                    builder.model.name = name;
                }
                Ok(())
            },
        );
    }
    let b = builder.clone();
    engine.register_fn(
        "lock",
        move |ctx: NativeCallContext, coordinate: &str| -> CallResult<()> {
            let mut builder = b.borrow_mut();
            match builder
                .model
                .coordinates
                .iter_mut()
                .find(|c| c.name == coordinate)
            {
                Some(c) => {
                    c.locked = true;
                    Ok(())
                }
                None => fail(
                    format!("lock: unknown coordinate '{coordinate}'"),
                    ctx.call_position(),
                ),
            }
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "ground_contact",
        move |ctx: NativeCallContext, opts: Map| -> CallResult<()> {
            let pos = ctx.call_position();
            let parsed = (|| {
                let o = Options::new("ground_contact", opts, &["body", "at"])?;
                let body = o
                    .string("body")?
                    .ok_or("ground_contact: option 'body' is required")?;
                if b.borrow().model.body_index(&body).is_none() {
                    return Err(format!("ground_contact: unknown body '{body}'"));
                }
                Ok((body, o.vec3_or("at", DVec3::ZERO)?))
            })();
            let contact = parsed.or_else(|e: String| fail(e, pos))?;
            b.borrow_mut().study.contact = Some(contact);
            Ok(())
        },
    );
    let b = builder.clone();
    let add_reserve = move |coordinate: &str,
                            bound: Option<f64>,
                            optimal_force: Option<f64>,
                            pos: Position|
          -> CallResult<()> {
        if b.borrow().model.coordinate_index(coordinate).is_none() {
            return fail(format!("reserve: unknown coordinate '{coordinate}'"), pos);
        }
        for (key, value) in [("bound", bound), ("optimal_force", optimal_force)] {
            if let Some(x) = value
                && !(x.is_finite() && x > 0.0)
            {
                return fail(
                    format!("reserve(\"{coordinate}\"): {key} must be > 0, got {x}"),
                    pos,
                );
            }
        }
        b.borrow_mut().study.reserves.push(ReserveSpec {
            coordinate: coordinate.to_string(),
            bound,
            optimal_force,
        });
        Ok(())
    };
    let r1 = add_reserve.clone();
    engine.register_fn(
        "reserve",
        move |ctx: NativeCallContext, coordinate: &str| -> CallResult<()> {
            r1(coordinate, None, None, ctx.call_position())
        },
    );
    engine.register_fn(
        "reserve",
        move |ctx: NativeCallContext, coordinate: &str, opts: Map| -> CallResult<()> {
            let pos = ctx.call_position();
            let call = format!("reserve(\"{coordinate}\")");
            let (bound, optimal_force) = Options::new(&call, opts, &["bound", "optimal_force"])
                .and_then(|o| {
                    let get = |k| o.has(k).then(|| o.number(k)).transpose();
                    Ok((get("bound")?, get("optimal_force")?))
                })
                .or_else(|e| fail(e, pos))?;
            add_reserve(coordinate, bound, optimal_force, pos)
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "pose",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<()> {
            let pos = ctx.call_position();
            let p = parse_pose(name, opts, &b.borrow()).or_else(|e| fail(e, pos))?;
            b.borrow_mut().study.postures.push(p);
            Ok(())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "motion_pose",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<()> {
            let pos = ctx.call_position();
            let p = parse_motion_pose(name, opts, &b.borrow(), io.as_ref())
                .or_else(|e| fail(e, pos))?;
            b.borrow_mut().study.postures.push(p);
            Ok(())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "strength",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<()> {
            let v = parse_strength(name, opts).or_else(|e| fail(e, ctx.call_position()))?;
            b.borrow_mut().study.variants.push(v);
            Ok(())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "mtu_excursions",
        move |ctx: NativeCallContext, opts: Map| -> CallResult<()> {
            let e = parse_excursion(opts, &b.borrow()).or_else(|e| fail(e, ctx.call_position()))?;
            b.borrow_mut().study.excursion = Some(e);
            Ok(())
        },
    );
    let b = builder;
    engine.register_fn(
        "max_load_study",
        move |ctx: NativeCallContext, opts: Map| -> CallResult<()> {
            let spec = parse_study(opts, &b.borrow()).or_else(|e| fail(e, ctx.call_position()))?;
            b.borrow_mut().study.spec = Some(spec);
            Ok(())
        },
    );
}
