//! The scene verb `rom(joint, #{ … })`: a collision-based range-of-motion map of one joint
//! (docs/algorithms.md §D) made while the scene builds, the same engine functions as `paleomech
//! rom`; `write_ranges: true` sets the joint's coordinate ranges from the viable region connected
//! to the neutral pose. Without `ignore_within`, `articular` and `translations` the default of
//! [`crate::rom::auto`] applies (bones touching at neutral: the contact zone left out of the
//! collision test, Demuth et al.'s articulation rule on the child's vertices there), and the build
//! report's `roms[…]` entry names it (`default_applied`, `settings`). A map with no viable pose
//! is an error that says why (where the bones touch at the neutral pose, or that the default
//! found nothing) and what to set.
//!
//! ```rhai
//! rom("R_hip", #{ step_deg: 10, ignore_within: 0.03, write_ranges: true });
//! ```

use std::cell::RefCell;
use std::rc::Rc;

use rhai::{Engine, EvalAltResult, Map, NativeCallContext, Position};

use super::api::SceneBuilder;
use super::options::Options;
use crate::build::RomRecord;
use crate::model::CoordinateKind;
use crate::rom::{
    ArticularOptions, AutoOptions, JcsMapping, MapOptions, RomGrid, apply_ranges, map_rom,
    no_viable_advice, prepare_joint_default, prepare_joint_with, suggested_ranges,
};

type CallResult<T> = Result<T, Box<EvalAltResult>>;

fn fail<T>(message: String, pos: Position) -> CallResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(message.into(), pos)))
}

/// Runs the map for `rom(name, opts)` on the builder's model; returns the record it logs.
fn rom_verb(name: &str, opts: Map, b: &mut SceneBuilder) -> Result<RomRecord, String> {
    let call = format!("rom(\"{name}\")");
    let o = Options::new(
        &call,
        opts,
        &[
            "step_deg",
            "ignore_within",
            "articular",
            "articular_radius",
            "articular_target",
            "translations",
            "translation_box",
            "write_ranges",
        ],
    )?;
    let model = &b.model;
    let joint = model
        .joints
        .iter()
        .find(|j| j.name == name)
        .ok_or_else(|| format!("{call}: there is no joint \"{name}\""))?;
    let step = o.number_or("step_deg", 5.0)?;
    let ignore_within = o.number_or("ignore_within", 0.0)?;
    if !(ignore_within.is_finite() && ignore_within >= 0.0) {
        return Err(format!(
            "{call}: ignore_within must be a distance >= 0 m, got {ignore_within}"
        ));
    }
    let positive = |key: &str| -> Result<Option<f64>, String> {
        match o.has(key) {
            false => Ok(None),
            true => {
                let v = o.number(key)?;
                if v.is_finite() && v > 0.0 {
                    Ok(Some(v))
                } else {
                    Err(format!("{call}: {key} must be a distance > 0 m, got {v}"))
                }
            }
        }
    };
    let articular = positive("articular")?.map(|within| ArticularOptions {
        within,
        radius: None,
        target: None,
    });
    let articular = match articular {
        Some(mut a) => {
            a.radius = positive("articular_radius")?;
            a.target = positive("articular_target")?;
            Some(a)
        }
        None if o.has("articular_radius") || o.has("articular_target") => {
            return Err(format!(
                "{call}: articular_radius and articular_target refine 'articular', which is not given"
            ));
        }
        None => None,
    };
    let translations = if o.bool_or("translations", false)? {
        if articular.is_none() {
            return Err(format!(
                "{call}: translations need 'articular' (the translation keeps the articular surfaces at their spacing; e.g. articular: 0.01)"
            ));
        }
        Some(positive("translation_box")?.unwrap_or(0.003))
    } else {
        None
    };
    let grid = RomGrid::with_step(step).map_err(|e| format!("{call}: {e}"))?;
    let jcs = JcsMapping::of(joint).map_err(|e| format!("{call}: {e}"))?;
    let explicit = ["ignore_within", "articular", "translations"]
        .iter()
        .any(|k| o.has(k));
    let prepared = if explicit {
        prepare_joint_with(model, joint, ignore_within, articular, translations)
    } else {
        prepare_joint_default(model, joint, AutoOptions::default())
    }
    .map_err(|e| format!("{call}: {e}"))?;
    let mut map = map_rom(&prepared.joint, &grid, MapOptions::default());
    map.summary.default_applied = prepared.default.map(|d| d.describe());
    let s = &map.summary;
    let Some(connected) = s.connected else {
        return Err(format!(
            "{call}: none of the {} poses is viable: {}",
            s.poses,
            no_viable_advice(&prepared)
        ));
    };
    let suggested = suggested_ranges(model, joint, &jcs, Some(connected.extremes));
    let ranges_deg: Vec<(String, [f64; 2])> = suggested
        .iter()
        .filter_map(|r| {
            let (c, x) = (r.coordinate.clone()?, r.range_rad?);
            let rotational = model
                .coordinates
                .iter()
                .any(|k| k.name == c && k.kind == CoordinateKind::Rotational);
            rotational.then(|| (c, [x[0].to_degrees(), x[1].to_degrees()]))
        })
        .collect();
    let written = o.bool_or("write_ranges", false)?;
    let record = RomRecord {
        joint: name.to_string(),
        ranges_deg,
        viable: s.viable,
        poses: s.poses,
        written,
        settings: match &prepared.default {
            Some(d) => format!("step {step}°, {}", d.describe()),
            None => format!(
                "step {step}°, ignore_within {ignore_within} m, articular {:?} m, translations {:?} m",
                articular.map(|a| a.within),
                translations
            ),
        },
        default_applied: prepared.default.map(|d| d.name().to_string()),
    };
    if written {
        apply_ranges(&mut b.model, &suggested);
    }
    Ok(record)
}

/// Registers `rom` on `engine`.
pub fn register_rom(engine: &mut Engine, builder: Rc<RefCell<SceneBuilder>>) {
    engine.register_fn(
        "rom",
        move |ctx: NativeCallContext, name: &str, opts: Map| -> CallResult<()> {
            let mut b = builder.borrow_mut();
            let record = rom_verb(name, opts, &mut b).or_else(|e| fail(e, ctx.call_position()))?;
            b.build.roms.push(record);
            Ok(())
        },
    );
}
