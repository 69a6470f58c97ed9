//! The scene builder API registered into Rhai. Lengths in metres, masses in kg, angles in
//! **degrees** (every angle key ends in `_deg`); the engine converts to radians.
//!
//! ```rhai
//! model("pendulum");
//! let upper = body("upper", #{ mass: 1.0, com: [0.0, -0.2, 0.0], inertia: [0.013, 0.001, 0.013, 0.0, 0.0, 0.0] });
//! joint("shoulder", #{ type: "pin", parent: "ground", child: upper,
//!     coordinates: [#{ name: "shoulder_flexion", range_deg: [-90, 90], default_deg: 30 }] });
//! ```

use std::cell::RefCell;
use std::path::{Component, Path, PathBuf};
use std::rc::Rc;

use glam::{DMat3, DVec3};
use rhai::{Engine, EvalAltResult, Map, NativeCallContext, Position};

use crate::kinematics::functions::{CoordinateFunction, SimmSpline};
use crate::kinematics::joint::JointType;
use crate::kinematics::spatial_transform::{AxisTerm, SpatialTransform, TransformAxis};
use crate::model::{
    Body, Coordinate, CoordinateKind, Joint, MeshRef, MeshUnits, Model, MovingComponent, Muscle,
    Offset, PathPoint, PathPointKind, PathWrap, Provenance, SourcePos, WrapShape, WrapSurface,
};
use crate::paths::wrap::{
    EllipsoidMethod, WrapCylinder, WrapEllipsoid, WrapMode, WrapSide, WrapSphere, WrapTorus,
};

use super::options::{Options, number, numbers};

/// What the script has declared so far.
#[derive(Debug, Clone, Default)]
pub struct SceneBuilder {
    /// The scene folder: every asset path is relative to it and may not leave it.
    pub dir: PathBuf,
    /// The model declared so far.
    pub model: Model,
    /// The maximal-load study being declared (see `super::study_api`).
    pub study: super::study_api::StudyDraft,
    /// What the build verbs derived (see `super::build_api`).
    pub build: crate::build::BuildLog,
    /// The parameters the script declared (see `super::param_api`).
    pub params: Vec<super::param_api::ParamSpec>,
    /// Values replacing the nominal ones of named parameters.
    pub param_overrides: std::collections::BTreeMap<String, f64>,
}

type CallResult<T> = Result<T, Box<EvalAltResult>>;

fn fail<T>(message: String, pos: Position) -> CallResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(message.into(), pos)))
}

fn source_pos(pos: Position) -> Option<SourcePos> {
    Some(SourcePos {
        line: pos.line()?,
        column: pos.position().unwrap_or(1),
    })
}

/// Registers every builder function on `engine`, writing into `builder`.
pub fn register(engine: &mut Engine, builder: Rc<RefCell<SceneBuilder>>) {
    let b = builder.clone();
    engine.register_fn("model", move |name: &str| {
        b.borrow_mut().model.name = name.to_string();
    });
    let b = builder.clone();
    engine.register_fn(
        "body",
        move |ctx: NativeCallContext, name: &str, mut opts: Map| -> CallResult<String> {
            let pos = ctx.call_position();
            let call = format!("body(\"{name}\")");
            let mass_properties = match opts.remove("mass_properties") {
                None => None,
                Some(v) => Some(v.try_cast::<Map>().ok_or(()).or_else(|_| {
                    fail(
                        format!("{call}: 'mass_properties' must come from mass_from_mesh, mass_from_hull or hoops"),
                        pos,
                    )
                })?),
            };
            let exists = b.borrow().model.bodies.iter().any(|x| x.name == name);
            // An existing (e.g. imported) body takes new mass properties and nothing else.
            if !(exists && opts.is_empty() && mass_properties.is_some()) {
                if mass_properties.is_some()
                    && ["mass", "com", "inertia"].iter().any(|k| opts.contains_key(*k))
                {
                    return fail(
                        format!("{call}: give either 'mass_properties' or mass/com/inertia"),
                        pos,
                    );
                }
                let body = parse_body(name, opts, &b.borrow().dir, pos).or_else(|e| fail(e, pos))?;
                b.borrow_mut().model.bodies.push(body);
            }
            if let Some(mp) = mass_properties {
                super::segment_mass_api::apply_mass_properties(&call, name, &mp, &mut b.borrow_mut())
                    .or_else(|e| fail(e, pos))?;
            }
            Ok(name.to_string())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "wrap_mode",
        move |ctx: NativeCallContext, mode: &str| -> CallResult<()> {
            let mode = match mode {
                "geodesic" => WrapMode::Geodesic,
                "opensim" => WrapMode::OpenSim,
                "mujoco" => WrapMode::MuJoCo,
                other => {
                    return fail(
                        format!(
                            "wrap_mode: \"{other}\" is not a mode (use \"geodesic\", \"opensim\" or \"mujoco\")"
                        ),
                        ctx.call_position(),
                    );
                }
            };
            b.borrow_mut().model.wrap_mode = mode;
            Ok(())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "wrap_surface",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<String> {
            let pos = ctx.call_position();
            let surface = parse_wrap_surface(name, opts, pos).or_else(|e| fail(e, pos))?;
            b.borrow_mut().model.wrap_surfaces.push(surface);
            Ok(name.to_string())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "muscle",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<String> {
            let pos = ctx.call_position();
            let muscle =
                parse_muscle(name, opts, &b.borrow().model, pos).or_else(|e| fail(e, pos))?;
            b.borrow_mut().model.muscles.push(muscle);
            Ok(name.to_string())
        },
    );
    let b = builder;
    engine.register_fn(
        "joint",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<String> {
            let pos = ctx.call_position();
            let frames = |key: &str| {
                opts.get(key)
                    .and_then(|v| v.read_lock::<Map>().map(|m| m.clone()))
                    .and_then(|m| super::build_api::frame_index(&m))
            };
            let (pf, cf) = (frames("parent_frame"), frames("child_frame"));
            let (joint, coordinates) = parse_joint(name, opts, pos).or_else(|e| fail(e, pos))?;
            let mut builder = b.borrow_mut();
            if pf.is_some() || cf.is_some() {
                let describe = |i: Option<usize>| match i.and_then(|i| builder.build.frames.get(i))
                {
                    Some(f) => format!("frame '{}' ({})", f.record.name, f.record.source),
                    None => "given offset".to_string(),
                };
                let (centre_sigma, axis_sigma_rad) = pf
                    .and_then(|i| builder.build.frames.get(i))
                    .map(|f| (f.origin_sigma, f.z_sigma_rad))
                    .unwrap_or((DVec3::ZERO, 0.0));
                let source = crate::build::JointSource {
                    name: name.to_string(),
                    parent_frame_source: describe(pf),
                    child_frame_source: describe(cf),
                    centre_sigma,
                    axis_sigma_rad,
                };
                builder.build.joints.push(source);
            }
            builder.model.coordinates.extend(coordinates);
            builder.model.joints.push(joint);
            Ok(name.to_string())
        },
    );
}

fn parse_body(name: &str, opts: Map, dir: &Path, pos: Position) -> Result<Body, String> {
    let call = format!("body(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &["mass", "com", "inertia", "mesh", "meshes", "units"],
    )?;
    let inertia = match o.numbers("inertia", Some(6))? {
        None => DMat3::ZERO,
        Some(i) => {
            // [Ixx Iyy Izz Ixy Ixz Iyz] as matrix elements (OpenSim's order).
            DMat3::from_cols(
                DVec3::new(i[0], i[3], i[4]),
                DVec3::new(i[3], i[1], i[5]),
                DVec3::new(i[4], i[5], i[2]),
            )
        }
    };
    let units = match o.string("units")? {
        None => MeshUnits::Metre,
        Some(u) => MeshUnits::parse(&u)
            .ok_or_else(|| format!("{call}: units must be \"mm\", \"cm\" or \"m\", got \"{u}\""))?,
    };
    let mut declared: Vec<String> = o.string("mesh")?.into_iter().collect();
    if let Some(rhai_list) = o.string_list("meshes")? {
        declared.extend(rhai_list);
    }
    let meshes = declared
        .into_iter()
        .map(|d| {
            resolve_asset(dir, &d)
                .map(|path| MeshRef {
                    declared: d.clone(),
                    path,
                    units,
                    offset: Offset::default(),
                })
                .map_err(|e| format!("{call}: {e}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Body {
        name: name.to_string(),
        mass: o.number_or("mass", 0.0)?,
        com: o.vec3_or("com", DVec3::ZERO)?,
        inertia,
        meshes,
        declared_at: source_pos(pos),
    })
}

/// Resolves an asset path inside the scene folder; absolute paths and `..` are refused so a
/// scene can never read outside its folder.
pub fn resolve_asset(dir: &Path, declared: &str) -> Result<PathBuf, String> {
    let p = Path::new(declared);
    if p.is_absolute()
        || p.components()
            .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
    {
        return Err(format!(
            "asset '{declared}' must be a relative path inside the scene folder (no '..', no absolute path)"
        ));
    }
    Ok(dir.join(p))
}

fn parse_offset(call: &str, map: Option<Map>) -> Result<Offset, String> {
    let Some(map) = map else {
        return Ok(Offset::default());
    };
    // A frame from `frame(#{…})` (origin and axes in the body frame).
    if map.contains_key("origin") {
        let f = super::build_api::frame_of_map(call, &map)?;
        return Ok(crate::build::frame_offset(&f));
    }
    let o = Options::new(call, map, &["translation", "orientation_deg"])?;
    Ok(Offset {
        translation: o.vec3_or("translation", DVec3::ZERO)?,
        orientation_xyz: o.vec3_or("orientation_deg", DVec3::ZERO)? * std::f64::consts::PI / 180.0,
    })
}

fn parse_joint(name: &str, opts: Map, pos: Position) -> Result<(Joint, Vec<Coordinate>), String> {
    let call = format!("joint(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &[
            "type",
            "parent",
            "child",
            "parent_frame",
            "child_frame",
            "coordinates",
            "transform",
        ],
    )?;
    let type_name = o.string("type")?.ok_or_else(|| format!("{call}: option 'type' is required (pin, universal, ball, weld, jcs, slider, free, custom)"))?;
    let joint_type = JointType::parse(&type_name).ok_or_else(|| format!("{call}: unknown joint type \"{type_name}\" (use pin, universal, ball, weld, jcs, slider, free or custom)"))?;
    let parent = o
        .string("parent")?
        .ok_or_else(|| format!("{call}: option 'parent' is required"))?;
    let child = o
        .string("child")?
        .ok_or_else(|| format!("{call}: option 'child' is required"))?;
    let coordinate_maps = o.maps("coordinates")?.unwrap_or_default();
    let names: Vec<String> = coordinate_maps
        .iter()
        .map(|m| {
            m.get("name")
                .and_then(|v| v.clone().into_string().ok())
                .ok_or_else(|| format!("{call}: every coordinate needs a 'name'"))
        })
        .collect::<Result<_, _>>()?;
    let local: Vec<usize> = (0..names.len()).collect();
    let (transform, rotational) = match joint_type {
        JointType::Custom => {
            let t = o
                .map("transform")?
                .ok_or_else(|| format!("{call}: a custom joint needs a 'transform' map"))?;
            parse_custom_transform(&call, t, &names)?
        }
        other => {
            if o.has("transform") {
                return Err(format!("{call}: only a custom joint takes a 'transform'"));
            }
            let t = other.transform(&local).ok_or_else(|| {
                format!(
                    "{call}: a {type_name} joint owns {} coordinate(s), {} given",
                    other.coordinate_count().unwrap_or(0),
                    names.len()
                )
            })?;
            (t, other.rotational_flags())
        }
    };
    let coordinates = coordinate_maps
        .into_iter()
        .zip(&names)
        .zip(rotational)
        .map(|((m, n), rot)| parse_coordinate(&call, n, m, rot, pos))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((
        Joint {
            name: name.to_string(),
            joint_type,
            parent,
            child,
            parent_offset: parse_offset(&format!("{call} parent_frame"), o.map("parent_frame")?)?,
            child_offset: parse_offset(&format!("{call} child_frame"), o.map("child_frame")?)?,
            coordinates: names,
            transform,
            declared_at: source_pos(pos),
        },
        coordinates,
    ))
}

fn parse_coordinate(
    call: &str,
    name: &str,
    map: Map,
    rotational: bool,
    pos: Position,
) -> Result<Coordinate, String> {
    let call = format!("{call} coordinate '{name}'");
    let (range_key, default_key, scale, kind) = if rotational {
        (
            "range_deg",
            "default_deg",
            std::f64::consts::PI / 180.0,
            CoordinateKind::Rotational,
        )
    } else {
        ("range", "default", 1.0, CoordinateKind::Translational)
    };
    let o = Options::new(
        &call,
        map,
        &["name", range_key, default_key, "locked", "clamped"],
    )?;
    let range = o.numbers(range_key, Some(2))?.unwrap_or(if rotational {
        vec![-180.0, 180.0]
    } else {
        vec![-1.0, 1.0]
    });
    Ok(Coordinate {
        name: name.to_string(),
        kind,
        default: o.number_or(default_key, 0.0)? * scale,
        range: [range[0] * scale, range[1] * scale],
        locked: o.bool_or("locked", false)?,
        clamped: o.bool_or("clamped", true)?,
        declared_at: source_pos(pos),
    })
}

fn parse_custom_transform(
    call: &str,
    map: Map,
    names: &[String],
) -> Result<(SpatialTransform, Vec<bool>), String> {
    let keys = [
        "rotation1",
        "rotation2",
        "rotation3",
        "translation1",
        "translation2",
        "translation3",
    ];
    let o = Options::new(call, map, &keys)?;
    let defaults = [DVec3::X, DVec3::Y, DVec3::Z];
    let mut axes = Vec::new();
    let mut rotational = vec![false; names.len()];
    for (i, key) in keys.iter().enumerate() {
        let axis_call = format!("{call} {key}");
        let Some(m) = o.map(key)? else {
            axes.push(TransformAxis::fixed(defaults[i % 3]));
            continue;
        };
        let a = Options::new(&axis_call, m, &["axis", "coordinate", "function"])?;
        let axis = a.vec3_or("axis", defaults[i % 3])?;
        if !axis.is_finite() || axis.length() <= 1e-12 {
            return Err(format!(
                "{axis_call}: axis must be a non-zero finite vector"
            ));
        }
        let mut terms = Vec::new();
        if let Some(c) = a.string("coordinate")? {
            let k = names.iter().position(|n| *n == c).ok_or_else(|| {
                format!("{axis_call}: coordinate '{c}' is not one of this joint's coordinates")
            })?;
            if i < 3 {
                rotational[k] = true;
            }
            let function = match a.map("function")? {
                None => CoordinateFunction::identity(),
                Some(f) => parse_function(&axis_call, f)?,
            };
            terms.push(AxisTerm {
                coordinate: k,
                function,
            });
        }
        axes.push(TransformAxis {
            axis: axis.normalize(),
            terms,
        });
    }
    let mut it = axes.into_iter();
    let mut next = || it.next().unwrap_or_else(|| TransformAxis::fixed(DVec3::X));
    let t = SpatialTransform {
        rotations: [next(), next(), next()],
        translations: [next(), next(), next()],
    };
    Ok((t, rotational))
}

/// Parses `#{ linear: [slope, intercept] }`, `#{ polynomial: [...] }`, `#{ constant: v }`,
/// `#{ spline: #{ x: [...], y: [...] } }` or `#{ multiplier: #{ scale: s, function: #{...} } }`.
pub fn parse_function(call: &str, map: Map) -> Result<CoordinateFunction, String> {
    if map.len() != 1 {
        return Err(format!(
            "{call}: a function map has exactly one key: linear, polynomial, constant, spline or multiplier"
        ));
    }
    let (key, value) = map.into_iter().next().ok_or("empty function")?;
    let f = match key.as_str() {
        "constant" => CoordinateFunction::Constant(
            number(&value).ok_or_else(|| format!("{call}: constant must be a number"))?,
        ),
        "linear" => {
            let v = numbers(&value, Some(2)).map_err(|e| format!("{call}: linear {e}"))?;
            CoordinateFunction::Linear {
                slope: v[0],
                intercept: v[1],
            }
        }
        "polynomial" => CoordinateFunction::Polynomial(
            numbers(&value, None).map_err(|e| format!("{call}: polynomial {e}"))?,
        ),
        "spline" => {
            let m = value
                .try_cast::<Map>()
                .ok_or_else(|| format!("{call}: spline must be #{{ x: [...], y: [...] }}"))?;
            let o = Options::new(call, m, &["x", "y"])?;
            let x = o
                .numbers("x", None)?
                .ok_or_else(|| format!("{call}: spline needs 'x'"))?;
            let y = o
                .numbers("y", None)?
                .ok_or_else(|| format!("{call}: spline needs 'y'"))?;
            CoordinateFunction::SimmSpline(
                SimmSpline::new(x, y).map_err(|e| format!("{call}: {e}"))?,
            )
        }
        "multiplier" => {
            let m = value.try_cast::<Map>().ok_or_else(|| {
                format!("{call}: multiplier must be #{{ scale: s, function: #{{…}} }}")
            })?;
            let o = Options::new(call, m, &["scale", "function"])?;
            let inner = o
                .map("function")?
                .ok_or_else(|| format!("{call}: multiplier needs 'function'"))?;
            CoordinateFunction::Multiplier {
                scale: o.number("scale")?,
                function: Box::new(parse_function(call, inner)?),
            }
        }
        other => {
            return Err(format!(
                "{call}: unknown function '{other}' (linear, polynomial, constant, spline, multiplier)"
            ));
        }
    };
    f.validate().map_err(|e| format!("{call}: {e}"))?;
    Ok(f)
}

fn parse_wrap_surface(name: &str, opts: Map, pos: Position) -> Result<WrapSurface, String> {
    let call = format!("wrap_surface(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &[
            "body",
            "shape",
            "radius",
            "length",
            "radii",
            "inner_radius",
            "outer_radius",
            "translation",
            "orientation_deg",
            "side",
            "active",
        ],
    )?;
    let body = o
        .string("body")?
        .ok_or_else(|| format!("{call}: option 'body' is required"))?;
    let shape_name = o.string("shape")?.ok_or_else(|| {
        format!("{call}: option 'shape' is required (sphere, cylinder, ellipsoid, torus)")
    })?;
    let positive = |key: &str| -> Result<f64, String> {
        let v = o.number(key)?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!(
                "{call}: '{key}' must be a positive length in metres, got {v}"
            ))
        }
    };
    let shape = match shape_name.as_str() {
        "sphere" => WrapShape::Sphere(WrapSphere {
            radius: positive("radius")?,
        }),
        "cylinder" => WrapShape::Cylinder(WrapCylinder {
            radius: positive("radius")?,
            length: positive("length")?,
        }),
        "ellipsoid" => {
            let r = o.vec3_or("radii", DVec3::ZERO)?;
            if !(r.is_finite() && r.min_element() > 0.0) {
                return Err(format!(
                    "{call}: 'radii' must be three positive semi-axes in metres, got {r}"
                ));
            }
            WrapShape::Ellipsoid(WrapEllipsoid { radii: r })
        }
        "torus" => {
            let (inner, outer) = (positive("inner_radius")?, positive("outer_radius")?);
            if inner >= outer {
                return Err(format!(
                    "{call}: inner_radius ({inner}) must be smaller than outer_radius ({outer})"
                ));
            }
            WrapShape::Torus(WrapTorus {
                inner_radius: inner,
                outer_radius: outer,
            })
        }
        other => {
            return Err(format!(
                "{call}: unknown shape \"{other}\" (sphere, cylinder, ellipsoid, torus)"
            ));
        }
    };
    let side = match o.string("side")? {
        None => WrapSide::All,
        Some(s) => WrapSide::parse(&s).ok_or_else(|| {
            format!("{call}: side \"{s}\" is not one of +x, -x, +y, -y, +z, -z, all")
        })?,
    };
    Ok(WrapSurface {
        name: name.to_string(),
        body,
        shape,
        offset: Offset {
            translation: o.vec3_or("translation", DVec3::ZERO)?,
            orientation_xyz: o.vec3_or("orientation_deg", DVec3::ZERO)? * std::f64::consts::PI
                / 180.0,
        },
        side,
        active: o.bool_or("active", true)?,
        declared_at: source_pos(pos),
    })
}

fn parse_muscle(name: &str, opts: Map, model: &Model, pos: Position) -> Result<Muscle, String> {
    let call = format!("muscle(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &[
            "points",
            "wraps",
            "fmax",
            "optimal_fibre_length",
            "tendon_slack_length",
            "pennation_deg",
            "unit_of",
            "group",
            "inference",
            "provenance",
        ],
    )?;
    let point_maps = o.maps("points")?.ok_or_else(|| {
        format!("{call}: option 'points' is required (origin first, insertion last)")
    })?;
    let mut points = Vec::with_capacity(point_maps.len());
    for (i, m) in point_maps.into_iter().enumerate() {
        let pcall = format!("{call} point {}", i + 1);
        let p = Options::new(&pcall, m, &["name", "body", "at", "when", "moving"])?;
        let body = p
            .string("body")?
            .ok_or_else(|| format!("{pcall}: option 'body' is required"))?;
        let location = p.vec3_or("at", DVec3::NAN)?;
        if !location.is_finite() {
            return Err(format!(
                "{pcall}: option 'at' must be three finite numbers (m, body frame)"
            ));
        }
        let kind = match (p.map("when")?, p.map("moving")?) {
            (Some(_), Some(_)) => {
                return Err(format!(
                    "{pcall}: a point is either conditional ('when') or moving ('moving'), not both"
                ));
            }
            (Some(w), None) => {
                let wc = format!("{pcall} when");
                let coordinate = w
                    .get("coordinate")
                    .and_then(|v| v.clone().into_string().ok())
                    .ok_or_else(|| format!("{wc}: needs 'coordinate'"))?;
                let rotational = model
                    .coordinates
                    .iter()
                    .find(|c| c.name == coordinate)
                    .map(|c| c.kind == CoordinateKind::Rotational)
                    .unwrap_or(true);
                let (key, scale) = if rotational {
                    ("range_deg", std::f64::consts::PI / 180.0)
                } else {
                    ("range", 1.0)
                };
                let w = Options::new(&wc, w, &["coordinate", key])?;
                let r = w
                    .numbers(key, Some(2))?
                    .ok_or_else(|| format!("{wc}: needs '{key}'"))?;
                PathPointKind::Conditional {
                    coordinate,
                    range: [r[0] * scale, r[1] * scale],
                }
            }
            (None, Some(mv)) => {
                let mc = format!("{pcall} moving");
                let mv = Options::new(&mc, mv, &["x", "y", "z"])?;
                let component = |key: &str| -> Result<Option<MovingComponent>, String> {
                    let Some(c) = mv.map(key)? else {
                        return Ok(None);
                    };
                    let cc = format!("{mc} {key}");
                    let c = Options::new(&cc, c, &["coordinate", "function"])?;
                    let coordinate = c
                        .string("coordinate")?
                        .ok_or_else(|| format!("{cc}: needs 'coordinate'"))?;
                    let function = parse_function(
                        &cc,
                        c.map("function")?
                            .ok_or_else(|| format!("{cc}: needs 'function'"))?,
                    )?;
                    Ok(Some(MovingComponent {
                        coordinate,
                        function,
                    }))
                };
                PathPointKind::Moving {
                    x: component("x")?,
                    y: component("y")?,
                    z: component("z")?,
                }
            }
            (None, None) => PathPointKind::Fixed,
        };
        let pname = p
            .string("name")?
            .unwrap_or_else(|| format!("{name}-P{}", i + 1));
        points.push(PathPoint {
            name: pname,
            body,
            location,
            kind,
        });
    }
    let mut wraps = Vec::new();
    if let Some(v) = o.raw("wraps") {
        let list = v
            .clone()
            .try_cast::<rhai::Array>()
            .ok_or_else(|| format!("{call}: 'wraps' must be a list of surface names or maps"))?;
        for item in list {
            if let Ok(s) = item.clone().into_string() {
                wraps.push(PathWrap {
                    surface: s,
                    method: EllipsoidMethod::Hybrid,
                    range: None,
                });
                continue;
            }
            let m = item.try_cast::<Map>().ok_or_else(|| format!("{call}: every entry of 'wraps' is a surface name or #{{ surface, range, method }}"))?;
            let wc = format!("{call} wrap");
            let w = Options::new(&wc, m, &["surface", "range", "method"])?;
            let surface = w
                .string("surface")?
                .ok_or_else(|| format!("{wc}: needs 'surface'"))?;
            let range = w
                .numbers("range", Some(2))?
                .map(|r| [r[0] as i32, r[1] as i32]);
            let method = match w.string("method")?.as_deref() {
                None | Some("hybrid") => EllipsoidMethod::Hybrid,
                Some("midpoint") => EllipsoidMethod::Midpoint,
                Some("axial") => EllipsoidMethod::Axial,
                Some(other) => {
                    return Err(format!(
                        "{wc}: method \"{other}\" is not hybrid, midpoint or axial"
                    ));
                }
            };
            wraps.push(PathWrap {
                surface,
                method,
                range,
            });
        }
    }
    let provenance = match o.map("provenance")? {
        None => Provenance::default(),
        Some(m) => {
            let pc = format!("{call} provenance");
            let p = Options::new(
                &pc,
                m,
                &["fmax", "optimal_fibre_length", "tendon_slack_length"],
            )?;
            Provenance {
                fmax: p.string("fmax")?.unwrap_or_default(),
                optimal_fibre_length: p.string("optimal_fibre_length")?.unwrap_or_default(),
                tendon_slack_length: p.string("tendon_slack_length")?.unwrap_or_default(),
            }
        }
    };
    Ok(Muscle {
        name: name.to_string(),
        points,
        wraps,
        fmax: o.number_or("fmax", 0.0)?,
        optimal_fibre_length: o.number_or("optimal_fibre_length", 0.0)?,
        tendon_slack_length: o.number_or("tendon_slack_length", 0.0)?,
        pennation_angle: o.number_or("pennation_deg", 0.0)? * std::f64::consts::PI / 180.0,
        provenance,
        unit_of: o.string("unit_of")?,
        group: o.string("group")?,
        inference: o.string("inference")?,
        declared_at: source_pos(pos),
    })
}
