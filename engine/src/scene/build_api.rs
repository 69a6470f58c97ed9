//! The scene verbs of the build steps (Bishop et al. 2021 steps 1–5): `mesh`, `select`,
//! `centroid`, `landmark`, `fit_sphere` / `fit_cylinder` / `fit_plane` / `fit_ellipsoid`,
//! `frame`, `place_joint`, `articulate` and `reference_osim` (the mass verbs are in
//! [`super::segment_mass_api`] and [`super::mass_api`], `rom` in [`super::rom_api`]). Each is a thin
//! binding over [`crate::build`]; every result is also written to the scene's build log, from
//! which `paleomech run` writes `build_report.json`.
//!
//! ```rhai
//! let femur = mesh("bones/femur.stl", #{ units: "mm", body: "femur" });
//! let head = fit_sphere(select(femur, #{ sphere: [[0.0, 0.21, 0.02], 0.03] }), #{ label: "femoral head" });
//! let condyles = fit_cylinder(select(femur, #{ box: [[-0.03, -0.02, -0.03], [0.03, 0.02, 0.03]] }),
//!     #{ label: "condyles" });
//! let knee = frame(#{ name: "knee (femur)", origin: condyles, z: condyles, z_toward: [0, 0, 1],
//!     x: [0.0, 1.0, 0.0] });
//! ```
//!
//! Points (`origin`, `child_frame` origins) are `[x, y, z]`, a fit (its centre) or a pair of fits
//! (their centres' midpoint); directions are `[x, y, z]`, a cylinder fit (its axis), a plane fit
//! (its normal) or a pair of fits (from the first centre to the second).

use std::cell::RefCell;
use std::rc::Rc;

use glam::{DMat3, DVec3};
use rhai::{Array, Dynamic, Engine, EvalAltResult, Map, NativeCallContext, Position};
use serde_json::Value;

use super::api::{SceneBuilder, resolve_asset};
use super::options::{Options, number, numbers};
use super::study_api::SceneIo;
use crate::build::{
    BoneMesh, FitGeometry, FitMethod, FitShape, FrameEntry, FrameRecord, JointSource, Reference,
    SelectionRule, fit_points, frame_from_axes, place_joint,
};
use crate::geometry::acs::AnatomicalFrame;
use crate::geometry::mesh::LengthUnit;
use crate::geometry::selection::parse_index_file;
use crate::model::MeshUnits;

type CallResult<T> = Result<T, Box<EvalAltResult>>;

fn fail<T>(message: String, pos: Position) -> CallResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(message.into(), pos)))
}

/// A bone mesh in a scene.
#[derive(Debug, Clone)]
pub struct MeshValue(pub Rc<BoneMesh>);

/// A vertex selection of a bone mesh.
#[derive(Debug, Clone)]
pub struct SelectionValue {
    /// The mesh.
    pub mesh: Rc<BoneMesh>,
    /// Selected vertex indices.
    pub indices: Rc<Vec<u32>>,
    /// The rules, described.
    pub rules: String,
}

fn vec3(call: &str, key: &str, v: &Dynamic) -> Result<DVec3, String> {
    let n = numbers(v, Some(3)).map_err(|e| format!("{call}: '{key}' {e}"))?;
    let p = DVec3::new(n[0], n[1], n[2]);
    if !p.is_finite() {
        return Err(format!("{call}: '{key}' is not finite ({p})"));
    }
    Ok(p)
}

fn to_dynamic(v: &Value) -> Dynamic {
    match v {
        Value::Null => Dynamic::UNIT,
        Value::Bool(b) => Dynamic::from(*b),
        Value::Number(n) => match n.as_i64() {
            Some(i) => Dynamic::from(i),
            None => Dynamic::from(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::String(s) => Dynamic::from(s.clone()),
        Value::Array(a) => Dynamic::from(a.iter().map(to_dynamic).collect::<Array>()),
        Value::Object(o) => Dynamic::from(
            o.iter()
                .map(|(k, v)| (k.as_str().into(), to_dynamic(v)))
                .collect::<Map>(),
        ),
    }
}

pub(super) fn array3(p: DVec3) -> Dynamic {
    Dynamic::from(vec![
        Dynamic::from(p.x),
        Dynamic::from(p.y),
        Dynamic::from(p.z),
    ])
}

/// The fit index stored in a fit map (`fit` key), if `v` is one.
fn fit_index(v: &Dynamic) -> Option<usize> {
    let m = v.read_lock::<Map>()?;
    let i = m.get("fit")?.as_int().ok()?;
    usize::try_from(i).ok()
}

/// A point argument: `[x, y, z]`, a fit (centre) or two fits (midpoint). Returns the point, its
/// standard error per axis and its source in words.
fn point_arg(
    call: &str,
    key: &str,
    v: &Dynamic,
    b: &SceneBuilder,
) -> Result<(DVec3, DVec3, String), String> {
    if let Some(i) = fit_index(v) {
        let f = &b.build.fits[i];
        return Ok((
            f.centre(),
            f.centre_sigma,
            format!("fit '{}' centre", f.label),
        ));
    }
    if let Some(pair) = v.read_lock::<Array>()
        && pair.len() == 2
        && let (Some(i), Some(j)) = (fit_index(&pair[0]), fit_index(&pair[1]))
    {
        let (f, g) = (&b.build.fits[i], &b.build.fits[j]);
        let sigma =
            (f.centre_sigma * f.centre_sigma + g.centre_sigma * g.centre_sigma).powf(0.5) * 0.5;
        return Ok((
            (f.centre() + g.centre()) * 0.5,
            sigma,
            format!("midpoint of fits '{}' and '{}'", f.label, g.label),
        ));
    }
    let p =
        vec3(call, key, v).map_err(|e| format!("{e} (give [x, y, z], a fit or a pair of fits)"))?;
    Ok((
        p,
        DVec3::ZERO,
        format!("given point [{}, {}, {}]", p.x, p.y, p.z),
    ))
}

/// A direction argument: `[x, y, z]`, a cylinder fit (axis), a plane fit (normal) or two fits
/// (first centre → second). Returns the direction, its angular standard error (rad) and its
/// source in words.
fn axis_arg(
    call: &str,
    key: &str,
    v: &Dynamic,
    b: &SceneBuilder,
) -> Result<(DVec3, f64, String), String> {
    if let Some(i) = fit_index(v) {
        let f = &b.build.fits[i];
        return match f.geometry {
            FitGeometry::Cylinder { axis, .. } => {
                Ok((axis, f.axis_sigma_rad, format!("fit '{}' axis", f.label)))
            }
            FitGeometry::Plane { normal, .. } => Ok((
                normal,
                f.axis_sigma_rad,
                format!("fit '{}' normal", f.label),
            )),
            _ => Err(format!(
                "{call}: '{key}': a {} fit ('{}') has no single axis; give a cylinder or plane fit, a pair of fits or [x, y, z]",
                f.shape.name(),
                f.label
            )),
        };
    }
    if let Some(pair) = v.read_lock::<Array>()
        && pair.len() == 2
        && let (Some(i), Some(j)) = (fit_index(&pair[0]), fit_index(&pair[1]))
    {
        let (f, g) = (&b.build.fits[i], &b.build.fits[j]);
        let d = g.centre() - f.centre();
        let len = d.length();
        if len == 0.0 {
            return Err(format!(
                "{call}: '{key}': fits '{}' and '{}' have the same centre, so no axis",
                f.label, g.label
            ));
        }
        let sigma =
            (f.centre_sigma.length_squared() + g.centre_sigma.length_squared()).sqrt() / len;
        return Ok((
            d / len,
            sigma,
            format!("from fit '{}' centre to fit '{}' centre", f.label, g.label),
        ));
    }
    let d = vec3(call, key, v)
        .map_err(|e| format!("{e} (give [x, y, z], a cylinder or plane fit or a pair of fits)"))?;
    Ok((
        d,
        0.0,
        format!("given direction [{}, {}, {}]", d.x, d.y, d.z),
    ))
}

fn rules_of(
    call: &str,
    opts: Map,
    mesh: &BoneMesh,
    b: &SceneBuilder,
) -> Result<Vec<SelectionRule>, String> {
    let o = Options::new(
        call,
        opts,
        &[
            "sphere", "box", "vertices", "group", "normal", "plane", "planes",
        ],
    )?;
    let pair = |key: &str| -> Result<Option<(Dynamic, Dynamic)>, String> {
        let Some(v) = o.raw(key) else {
            return Ok(None);
        };
        let a = v
            .read_lock::<Array>()
            .filter(|a| a.len() == 2)
            .ok_or_else(|| format!("{call}: '{key}' must be a pair [a, b]"))?;
        Ok(Some((a[0].clone(), a[1].clone())))
    };
    let mut rules = Vec::new();
    if let Some((c, r)) = pair("sphere")? {
        let radius = number(&r).ok_or_else(|| format!("{call}: sphere radius must be a number"))?;
        rules.push(SelectionRule::Sphere {
            centre: point_arg(call, "sphere", &c, b)?.0,
            radius,
        });
    }
    if let Some((lo, hi)) = pair("box")? {
        rules.push(SelectionRule::Box {
            min: vec3(call, "box", &lo)?,
            max: vec3(call, "box", &hi)?,
        });
    }
    if let Some((d, deg)) = pair("normal")? {
        rules.push(SelectionRule::Normal {
            direction: axis_arg(call, "normal", &d, b)?.0,
            max_deg: number(&deg)
                .ok_or_else(|| format!("{call}: normal angle must be a number"))?,
        });
    }
    if let Some((p, n)) = pair("plane")? {
        rules.push(SelectionRule::Plane {
            point: point_arg(call, "plane", &p, b)?.0,
            normal: axis_arg(call, "plane", &n, b)?.0,
        });
    }
    if let Some(list) = o.raw("planes") {
        let list = list
            .read_lock::<Array>()
            .map(|a| a.clone())
            .ok_or_else(|| format!("{call}: 'planes' must be a list of [point, normal] pairs"))?;
        for pair in list {
            let a = pair
                .read_lock::<Array>()
                .filter(|a| a.len() == 2)
                .map(|a| a.clone())
                .ok_or_else(|| {
                    format!("{call}: each of 'planes' must be a pair [point, normal]")
                })?;
            rules.push(SelectionRule::Plane {
                point: point_arg(call, "planes", &a[0], b)?.0,
                normal: axis_arg(call, "planes", &a[1], b)?.0,
            });
        }
    }
    if let Some(g) = o.string("group")? {
        rules.push(SelectionRule::Group(g));
    }
    if let Some(v) = o.raw("vertices") {
        let n = mesh.mesh.vertices.len();
        let indices = if let Ok(file) = v.clone().into_string() {
            let path = resolve_asset(&b.dir, &file).map_err(|e| format!("{call}: {e}"))?;
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("{call}: cannot read vertex list {file}: {e}"))?;
            parse_index_file(&text, n).map_err(|e| format!("{call}: {file}: {e}"))?
        } else {
            let a = v.read_lock::<Array>().ok_or_else(|| {
                format!("{call}: 'vertices' must be a file name or a list of indices")
            })?;
            a.iter()
                .map(|d| {
                    d.as_int()
                        .ok()
                        .and_then(|i| u32::try_from(i).ok())
                        .ok_or_else(|| {
                            format!("{call}: 'vertices' must hold non-negative integers")
                        })
                })
                .collect::<Result<Vec<_>, _>>()?
        };
        rules.push(SelectionRule::Vertices(indices));
    }
    Ok(rules)
}

fn fit_verb(
    engine: &mut Engine,
    builder: &Rc<RefCell<SceneBuilder>>,
    name: &'static str,
    shape: FitShape,
) {
    let run = move |b: &Rc<RefCell<SceneBuilder>>,
                    sel: &SelectionValue,
                    opts: Map,
                    pos: Position|
          -> CallResult<Map> {
        let call = format!("{name}(…)");
        let go = || -> Result<Map, String> {
            let o = Options::new(&call, opts, &["label", "method"])?;
            let label = o.string("label")?.unwrap_or_else(|| {
                format!("{} #{}", shape.name(), b.borrow().build.fits.len() + 1)
            });
            let method = match o.string("method")? {
                None => FitMethod::Algebraic,
                Some(m) => FitMethod::parse(&m).ok_or_else(|| {
                    format!(
                        "{call}: method \"{m}\" is unknown (use \"algebraic\" or \"geometric\")"
                    )
                })?,
            };
            let points: Vec<DVec3> = sel
                .indices
                .iter()
                .map(|&i| sel.mesh.mesh.vertices[i as usize])
                .collect();
            let record =
                fit_points(&points, shape, method, &label, &sel.mesh.label).map_err(|e| {
                    format!(
                        "{call} '{label}' on {} ({}): {e}",
                        sel.mesh.label, sel.rules
                    )
                })?;
            let mut bb = b.borrow_mut();
            let index = bb.build.fits.len();
            let mut json = record.cli_json();
            if let Value::Object(o) = &mut json {
                o.insert("label".into(), Value::from(label.clone()));
                o.insert("fit".into(), Value::from(index));
            }
            bb.build.fits.push(record);
            Ok(to_dynamic(&json).cast::<Map>())
        };
        go().or_else(|e| fail(e, pos))
    };
    let b = builder.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, sel: SelectionValue, opts: Map| -> CallResult<Map> {
            run(&b, &sel, opts, ctx.call_position())
        },
    );
    let b = builder.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, sel: SelectionValue| -> CallResult<Map> {
            run(&b, &sel, Map::new(), ctx.call_position())
        },
    );
}

/// Builds a frame from `frame(#{…})` options and logs it; returns the frame map.
fn frame_verb(opts: Map, b: &mut SceneBuilder) -> Result<Map, String> {
    let call = "frame(#{…})";
    let o = Options::new(
        call,
        opts,
        &[
            "name",
            "origin",
            "z",
            "y",
            "x",
            "from_points",
            "z_toward",
            "y_toward",
            "x_toward",
        ],
    )?;
    let name = o
        .string("name")?
        .unwrap_or_else(|| format!("frame #{}", b.build.frames.len() + 1));
    let mut sources = Vec::new();
    let mut axes: [Option<DVec3>; 3] = [None; 3];
    let mut z_sigma = 0.0;
    let (origin, origin_sigma) = if let Some(points) = o.raw("from_points") {
        let a = points
            .read_lock::<Array>()
            .filter(|a| a.len() == 3)
            .ok_or_else(|| format!("{call}: 'from_points' must be three points [a, b, c]"))?
            .clone();
        let p: Vec<(DVec3, DVec3, String)> = a
            .iter()
            .map(|v| point_arg(call, "from_points", v, b))
            .collect::<Result<_, _>>()?;
        axes[2] = Some(p[1].0 - p[0].0);
        axes[1] = Some(p[2].0 - p[0].0);
        sources.push(format!("z: {} → {}; y towards {}", p[0].2, p[1].2, p[2].2));
        match o.raw("origin") {
            Some(v) => {
                let (q, s, src) = point_arg(call, "origin", v, b)?;
                sources.insert(0, format!("origin: {src}"));
                (q, s)
            }
            None => {
                sources.insert(0, format!("origin: {}", p[0].2));
                (p[0].0, p[0].1)
            }
        }
    } else {
        let v = o
            .raw("origin")
            .ok_or_else(|| format!("{call}: 'origin' is required (or give 'from_points')"))?;
        let (q, s, src) = point_arg(call, "origin", v, b)?;
        sources.push(format!("origin: {src}"));
        for (k, key) in ["x", "y", "z"].iter().enumerate() {
            if let Some(v) = o.raw(key) {
                let (d, sigma, src) = axis_arg(call, key, v, b)?;
                axes[k] = Some(d);
                if k == 2 {
                    z_sigma = sigma;
                }
                sources.push(format!("{key}: {src}"));
            }
        }
        (q, s)
    };
    for (k, key) in ["x_toward", "y_toward", "z_toward"].iter().enumerate() {
        if let Some(v) = o.raw(key) {
            let r = vec3(call, key, v)?;
            match &mut axes[k] {
                Some(d) if d.dot(r) < 0.0 => *d = -*d,
                Some(_) => {}
                None => {
                    return Err(format!(
                        "{call}: '{key}' orients the {} axis, which is not given",
                        &key[..1]
                    ));
                }
            }
        }
    }
    let frame: AnatomicalFrame = frame_from_axes(origin, axes[2], axes[1], axes[0])
        .map_err(|e| format!("{call} \"{name}\": {e}"))?;
    // The body: that of the first fit named in the options.
    let body = ["origin", "from_points", "z", "y", "x"]
        .iter()
        .filter_map(|k| o.raw(k))
        .flat_map(|v| {
            let mut ids = Vec::new();
            if let Some(i) = fit_index(v) {
                ids.push(i);
            }
            if let Some(a) = v.read_lock::<Array>() {
                ids.extend(a.iter().filter_map(fit_index));
            }
            ids
        })
        .find_map(|i| {
            let label = &b.build.fits[i].mesh;
            b.build
                .meshes
                .iter()
                .find(|m| &m.label == label)?
                .body
                .clone()
        });
    let index = b.build.frames.len();
    b.build.frames.push(FrameEntry {
        record: FrameRecord {
            name: name.clone(),
            frame,
            source: sources.join("; "),
        },
        origin_sigma,
        z_sigma_rad: z_sigma,
        body,
    });
    let r = frame.rotation;
    let mut m = Map::new();
    m.insert("name".into(), Dynamic::from(name));
    m.insert("origin".into(), array3(frame.origin));
    m.insert("x".into(), array3(r.x_axis));
    m.insert("y".into(), array3(r.y_axis));
    m.insert("z".into(), array3(r.z_axis));
    m.insert("frame".into(), Dynamic::from(index as i64));
    Ok(m)
}

/// The frame index of a frame map (`frame` key).
pub(super) fn frame_index(m: &Map) -> Option<usize> {
    m.get("frame")?
        .as_int()
        .ok()
        .and_then(|i| usize::try_from(i).ok())
}

/// A frame map's frame (origin and axes), for joint offsets.
pub(super) fn frame_of_map(call: &str, m: &Map) -> Result<AnatomicalFrame, String> {
    let get = |k: &str| {
        m.get(k)
            .ok_or_else(|| format!("{call}: a frame needs '{k}' (make it with frame(#{{…}}))"))
            .and_then(|v| vec3(call, k, v))
    };
    let rotation = DMat3::from_cols(get("x")?, get("y")?, get("z")?);
    crate::geometry::acs::check_rotation(&rotation).map_err(|e| format!("{call}: {e}"))?;
    Ok(AnatomicalFrame {
        origin: get("origin")?,
        rotation,
    })
}

/// Registers the build verbs on `engine`, writing into `builder`.
pub fn register_build(
    engine: &mut Engine,
    builder: Rc<RefCell<SceneBuilder>>,
    io: Option<Rc<dyn SceneIo>>,
) {
    engine.register_type_with_name::<MeshValue>("Mesh");
    engine.register_type_with_name::<SelectionValue>("Selection");
    engine.register_get("n_points", |s: &mut SelectionValue| s.indices.len() as i64);
    engine.register_get("n_vertices", |m: &mut MeshValue| {
        m.0.mesh.vertices.len() as i64
    });

    let b = builder.clone();
    let load_mesh = move |file: &str, opts: Map, pos: Position| -> CallResult<MeshValue> {
        let call = format!("mesh(\"{file}\")");
        let go = || -> Result<MeshValue, String> {
            let o = Options::new(&call, opts, &["units", "body"])?;
            let dir = b.borrow().dir.clone();
            let path = resolve_asset(&dir, file).map_err(|e| format!("{call}: {e}"))?;
            let body = o.string("body")?;
            // A mesh the body already carries (e.g. from an OpenSim model) is mapped into the
            // body frame with that mesh's offset and, unless given, its units.
            let carried = body.as_ref().and_then(|name| {
                let bb = b.borrow();
                let body = bb.model.bodies.iter().find(|x| &x.name == name)?;
                body.meshes.iter().find(|m| m.path == path).cloned()
            });
            if let Some(name) = &body
                && !b.borrow().model.bodies.iter().any(|x| &x.name == name)
            {
                return Err(format!(
                    "{call}: there is no body \"{name}\" yet (declare or import it first)"
                ));
            }
            let unit = match o.string("units")? {
                Some(u) => LengthUnit::parse(&u).ok_or_else(|| {
                    format!("{call}: units must be \"mm\", \"cm\" or \"m\", got \"{u}\"")
                })?,
                None => match carried.as_ref().map(|m| m.units) {
                    Some(MeshUnits::Millimetre) => LengthUnit::Millimetre,
                    Some(MeshUnits::Centimetre) => LengthUnit::Centimetre,
                    _ => LengthUnit::Metre,
                },
            };
            let to_body = carried.map(|m| m.offset.to_affine());
            let mesh =
                BoneMesh::load(&path, file, unit, body, to_body).map_err(|e| e.to_string())?;
            b.borrow_mut().build.add_mesh(&mesh);
            Ok(MeshValue(Rc::new(mesh)))
        };
        go().or_else(|e| fail(e, pos))
    };
    let lm = Rc::new(load_mesh);
    let l = lm.clone();
    engine.register_fn(
        "mesh",
        move |ctx: NativeCallContext, file: &str, opts: Map| l(file, opts, ctx.call_position()),
    );
    let l = lm;
    engine.register_fn("mesh", move |ctx: NativeCallContext, file: &str| {
        l(file, Map::new(), ctx.call_position())
    });

    let b = builder.clone();
    engine.register_fn(
        "select",
        move |ctx: NativeCallContext, m: MeshValue, opts: Map| -> CallResult<SelectionValue> {
            let pos = ctx.call_position();
            let call = format!("select({}, #{{…}})", m.0.label);
            let rules = rules_of(&call, opts, &m.0, &b.borrow()).or_else(|e| fail(e, pos))?;
            let indices = crate::build::select(&m.0.mesh, &rules)
                .or_else(|e| fail(format!("{call}: {e}"), pos))?;
            Ok(SelectionValue {
                mesh: m.0.clone(),
                indices: Rc::new(indices),
                rules: rules
                    .iter()
                    .map(SelectionRule::describe)
                    .collect::<Vec<_>>()
                    .join(" ∩ "),
            })
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "select",
        move |ctx: NativeCallContext, s: SelectionValue, opts: Map| -> CallResult<SelectionValue> {
            let pos = ctx.call_position();
            let call = format!("select(selection of {}, #{{…}})", s.mesh.label);
            let mut rules =
                rules_of(&call, opts, &s.mesh, &b.borrow()).or_else(|e| fail(e, pos))?;
            rules.insert(0, SelectionRule::Vertices(s.indices.to_vec()));
            let indices = crate::build::select(&s.mesh.mesh, &rules)
                .or_else(|e| fail(format!("{call}: {e}"), pos))?;
            let more: Vec<String> = rules[1..].iter().map(SelectionRule::describe).collect();
            Ok(SelectionValue {
                mesh: s.mesh.clone(),
                indices: Rc::new(indices),
                rules: format!("{} ∩ {}", s.rules, more.join(" ∩ ")),
            })
        },
    );
    engine.register_fn(
        "centroid",
        |ctx: NativeCallContext, s: SelectionValue| -> CallResult<Dynamic> {
            crate::build::centroid(&s.mesh.mesh, &s.indices)
                .map(array3)
                .or_else(|e| fail(format!("centroid: {e}"), ctx.call_position()))
        },
    );
    engine.register_fn(
        "landmark",
        |ctx: NativeCallContext, m: MeshValue, i: i64| -> CallResult<Dynamic> {
            let n = m.0.mesh.vertices.len();
            usize::try_from(i)
                .ok()
                .and_then(|i| m.0.mesh.vertices.get(i).copied())
                .map(array3)
                .ok_or(())
                .or_else(|_| {
                    fail(
                        format!(
                            "landmark({}, {i}): the mesh has vertices 0..{}",
                            m.0.label,
                            n.saturating_sub(1)
                        ),
                        ctx.call_position(),
                    )
                })
        },
    );
    fit_verb(engine, &builder, "fit_sphere", FitShape::Sphere);
    fit_verb(engine, &builder, "fit_cylinder", FitShape::Cylinder);
    fit_verb(engine, &builder, "fit_plane", FitShape::Plane);
    fit_verb(engine, &builder, "fit_ellipsoid", FitShape::Ellipsoid);

    let b = builder.clone();
    engine.register_fn(
        "frame",
        move |ctx: NativeCallContext, opts: Map| -> CallResult<Map> {
            frame_verb(opts, &mut b.borrow_mut()).or_else(|e| fail(e, ctx.call_position()))
        },
    );

    let b = builder.clone();
    engine.register_fn(
        "place_joint",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<()> {
            let pos = ctx.call_position();
            let call = format!("place_joint(\"{name}\")");
            let go = || -> Result<(), String> {
                let o = Options::new(&call, opts, &["parent_frame", "child_frame"])?;
                let parent = o
                    .map("parent_frame")?
                    .ok_or_else(|| format!("{call}: 'parent_frame' is required"))?;
                let pi = frame_index(&parent).ok_or_else(|| {
                    format!("{call}: 'parent_frame' must come from frame(#{{…}})")
                })?;
                let child = o.map("child_frame")?;
                let ci = match &child {
                    Some(c) => Some(frame_index(c).ok_or_else(|| {
                        format!("{call}: 'child_frame' must come from frame(#{{…}})")
                    })?),
                    None => None,
                };
                let mut bb = b.borrow_mut();
                let pf = bb.build.frames[pi].clone();
                let cf = ci.map(|i| bb.build.frames[i].clone());
                let (p, c) = place_joint(
                    &bb.model,
                    name,
                    pf.record.frame.origin,
                    Some(pf.record.frame.rotation.z_axis),
                    cf.as_ref().map(|f| f.record.frame.origin),
                )
                .map_err(|e| format!("{call}: {e}"))?;
                let j = bb
                    .model
                    .joints
                    .iter_mut()
                    .find(|j| j.name == name)
                    .expect("place_joint found the joint");
                j.parent_offset = p;
                j.child_offset = c;
                bb.build.joints.push(JointSource {
                    name: name.to_string(),
                    parent_frame_source: format!(
                        "frame '{}' ({})",
                        pf.record.name, pf.record.source
                    ),
                    child_frame_source: match &cf {
                        Some(f) => format!(
                            "origin of frame '{}' ({}); orientation keeps the neutral pose",
                            f.record.name, f.record.source
                        ),
                        None => "keeps the child bone's neutral pose".into(),
                    },
                    centre_sigma: pf.origin_sigma,
                    axis_sigma_rad: pf.z_sigma_rad,
                });
                Ok(())
            };
            go().or_else(|e| fail(e, pos))
        },
    );

    let b = builder.clone();
    engine.register_fn(
        "articulate",
        move |ctx: NativeCallContext, opts: Map| -> CallResult<()> {
            let pos = ctx.call_position();
            let call = "articulate(#{…})";
            let go = || -> Result<(), String> {
                let o = Options::new(call, opts, &["spacing"])?;
                let spacing = o.map("spacing")?.ok_or_else(|| {
                    format!("{call}: 'spacing' is required: #{{ knee: 0.075, … }}")
                })?;
                let mut bb = b.borrow_mut();
                for (joint, v) in spacing {
                    let f = number(&v).ok_or_else(|| {
                        format!("{call}: spacing of \"{joint}\" must be a number (a fraction)")
                    })?;
                    let s = crate::build::space_joint(&mut bb.model, &joint, f)
                        .map_err(|e| format!("{call}: {e}"))?;
                    bb.build.spacings.push(s);
                }
                Ok(())
            };
            go().or_else(|e| fail(e, pos))
        },
    );

    let b = builder;
    engine.register_fn(
        "reference_osim",
        move |ctx: NativeCallContext, file: &str| -> CallResult<()> {
            let pos = ctx.call_position();
            let model = super::study_api::import_model_file(
                "reference_osim",
                file,
                &b.borrow(),
                io.as_deref(),
            )
            .or_else(|e| fail(e, pos))?;
            b.borrow_mut().build.reference = Some(Reference {
                label: file.to_string(),
                model,
            });
            Ok(())
        },
    );
}

#[cfg(test)]
#[path = "build_api_tests.rs"]
mod tests;
