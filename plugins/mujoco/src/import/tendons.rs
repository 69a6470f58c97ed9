//! Spatial tendons, their wrap geoms and side sites, muscle actuators and joint equalities.
//!
//! - A `<spatial>` tendon is a muscle path: each `<site>` a fixed path point, each `<geom>`
//!   between two sites a wrap surface limited to that segment. MuJoCo wraps only over spheres
//!   and cylinders (infinite, about the geom's z axis).
//! - A side site picks the side of MuJoCo's wrap: of the two taut-string candidates the one whose
//!   arc midpoint is nearer the site, which depends only on the site's direction from the centre
//!   (in the wrap plane). The wrap surface's frame is turned so that its +x axis points at the
//!   site (about z for a cylinder), which makes it the engine's `+x` side exactly. A side site
//!   inside the geom (MuJoCo's "inside" wrap) or on another body is refused with its position.
//! - A muscle actuator (`<muscle>`, or `<general>` with `gaintype="muscle"`) on a tendon gives the
//!   muscle its name, Fmax (`force`, gainprm[2]) and, through `lengthrange` and `range`, MuJoCo's
//!   L0 = (lr₁ − lr₀)/(r₁ − r₀) as the optimal fibre length and LT = lr₀ − r₀·L0 as the tendon
//!   slack length.
//! - A joint equality `joint1 = poly(joint2)` (MuJoCo: q₁ − q₁⁰ = Σ cₖ (q₂ − q₂⁰)ᵏ) becomes a
//!   coupler; one without `joint2` locks `joint1` at q₁⁰ + c₀.

use std::collections::HashMap;

use glam::{DQuat, DVec3};
use paleomech_engine::kinematics::CoordinateFunction;
use paleomech_engine::model::{
    CoordinateActuator, Coupler, EllipsoidMethod, Model, Muscle, Offset, PathPoint, PathPointKind,
    PathWrap, Provenance, WrapCylinder, WrapShape, WrapSide, WrapSphere, WrapSurface,
};

use super::attrs::{Defaults, View};
use super::bodies::{BodyTree, Geom};
use super::error::MjcfImportError;
use super::tree::El;

/// Reads tendons, actuators and equalities into `model`; warnings go to `tree.warnings`.
pub fn read_tendons(
    root: &El,
    defaults: &Defaults,
    tree: &mut BodyTree,
    model: &mut Model,
) -> Result<(), MjcfImportError> {
    let mut tendon_muscle: HashMap<String, usize> = HashMap::new();
    let mut surfaces: HashMap<(String, Option<String>), String> = HashMap::new();
    for section in root.children_named("tendon") {
        for (k, t) in section.children.iter().enumerate() {
            let name = t
                .attr("name")
                .map(str::to_string)
                .unwrap_or_else(|| format!("tendon{k}"));
            if t.name == "fixed" {
                tree.warnings.push(format!(
                    "{}:{}: fixed tendon '{name}' (a sum of joint values) has no path: not imported",
                    t.file, t.line
                ));
                continue;
            }
            if tendon_muscle.contains_key(&name) {
                return Err(t.error(format!("tendon '{name}' is defined twice")));
            }
            let muscle = spatial(t, &name, tree, model, &mut surfaces)?;
            tendon_muscle.insert(name, model.muscles.len());
            model.muscles.push(muscle);
        }
    }
    let mut actuated = vec![false; model.muscles.len()];
    for section in root.children_named("actuator") {
        for a in &section.children {
            actuator(a, defaults, tree, model, &tendon_muscle, &mut actuated)?;
        }
    }
    for (m, done) in model.muscles.iter().zip(&actuated) {
        if !done {
            tree.warnings.push(format!(
                "tendon '{}' has no muscle actuator: imported as a path with Fmax 0",
                m.name
            ));
        }
    }
    for section in root.children_named("equality") {
        for e in &section.children {
            equality(e, defaults, tree, model)?;
        }
    }
    Ok(())
}

/// One spatial tendon as a muscle path (strength set by its actuator).
fn spatial(
    t: &El,
    name: &str,
    tree: &BodyTree,
    model: &mut Model,
    surfaces: &mut HashMap<(String, Option<String>), String>,
) -> Result<Muscle, MjcfImportError> {
    let mut points: Vec<PathPoint> = Vec::new();
    let mut wraps = Vec::new();
    let items = &t.children;
    for (i, c) in items.iter().enumerate() {
        match c.name.as_str() {
            "site" => {
                let s = c
                    .attr("site")
                    .ok_or_else(|| c.error("<site> in a tendon needs site=\"name\""))?;
                let site = tree.sites.get(s).ok_or_else(|| {
                    c.error(format!(
                        "tendon '{name}' references site '{s}', which does not exist"
                    ))
                })?;
                points.push(PathPoint {
                    name: s.to_string(),
                    body: site.body.clone(),
                    location: site.pos,
                    kind: PathPointKind::Fixed,
                });
            }
            "geom" => {
                let g = c
                    .attr("geom")
                    .ok_or_else(|| c.error("<geom> in a tendon needs geom=\"name\""))?;
                let between_sites = i > 0
                    && items[i - 1].name == "site"
                    && items.get(i + 1).is_some_and(|n| n.name == "site");
                if !between_sites {
                    return Err(c.error(format!(
                        "tendon '{name}': wrap geom '{g}' must lie between two sites"
                    )));
                }
                let geom = tree.geoms.get(g).ok_or_else(|| {
                    c.error(format!(
                        "tendon '{name}' references geom '{g}', which does not exist"
                    ))
                })?;
                let side = c.attr("sidesite");
                let key = (g.to_string(), side.map(str::to_string));
                let surface = match surfaces.get(&key) {
                    Some(s) => s.clone(),
                    None => {
                        let s = wrap_surface(c, g, geom, side, tree, model)?;
                        surfaces.insert(key, s.clone());
                        s
                    }
                };
                // The segment from the site before (point n, 1-based) to the site after.
                let n = points.len() as i32;
                wraps.push(PathWrap {
                    surface,
                    method: EllipsoidMethod::default(),
                    range: Some([n, n + 1]),
                });
            }
            _ => {
                return Err(c.error(format!(
                    "tendon '{name}': <pulley> (a branching tendon) is not imported; split the \
                     tendon into one spatial tendon per branch"
                )));
            }
        }
    }
    if points.len() < 2 {
        return Err(t.error(format!(
            "tendon '{name}' has {} site(s); a path needs at least two",
            points.len()
        )));
    }
    Ok(Muscle {
        name: name.to_string(),
        points,
        wraps,
        fmax: 0.0,
        optimal_fibre_length: 0.0,
        tendon_slack_length: 0.0,
        pennation_angle: 0.0,
        provenance: Provenance {
            fmax: format!(
                "no muscle actuator on MJCF tendon '{name}' ({}:{})",
                t.file, t.line
            ),
            optimal_fibre_length: String::new(),
            tendon_slack_length: String::new(),
        },
        unit_of: None,
        group: None,
        inference: None,
        declared_at: None,
    })
}

/// Adds the wrap surface for geom `g` seen with side site `side`; returns its name.
fn wrap_surface(
    c: &El,
    g: &str,
    geom: &Geom,
    side: Option<&str>,
    tree: &BodyTree,
    model: &mut Model,
) -> Result<String, MjcfImportError> {
    let radius = geom.size.first().copied().unwrap_or(0.0);
    if radius <= 0.0 {
        return Err(c.error(format!("wrap geom '{g}' has no positive radius (size)")));
    }
    let cylinder = match geom.kind.as_str() {
        "sphere" => false,
        "cylinder" => true,
        other => {
            return Err(c.error(format!(
                "wrap geom '{g}' is a {other}; MuJoCo wraps tendons only over spheres and cylinders"
            )));
        }
    };
    let mut quat = geom.quat;
    let name = match side {
        None => g.to_string(),
        Some(s) => {
            let site = tree
                .sites
                .get(s)
                .ok_or_else(|| c.error(format!("side site '{s}' of geom '{g}' does not exist")))?;
            if site.body != geom.body {
                return Err(c.error(format!(
                    "side site '{s}' is on body '{}' and geom '{g}' on '{}': a side site that moves \
                     relative to its geom is not imported; put the site on the geom's body",
                    site.body, geom.body
                )));
            }
            let mut d = geom.quat.inverse() * (site.pos - geom.pos);
            if cylinder {
                d.z = 0.0;
            }
            if d.length() < radius {
                return Err(c.error(format!(
                    "side site '{s}' is inside geom '{g}' ({:.6} m from its {}, radius {radius} m): \
                     MuJoCo's inside wrap is not imported; move the site outside the geom",
                    d.length(),
                    if cylinder { "axis" } else { "centre" }
                )));
            }
            // Turn the frame so that its +x axis points at the site (about z for a cylinder).
            let turn = if cylinder {
                DQuat::from_rotation_z(d.y.atan2(d.x))
            } else {
                DQuat::from_rotation_arc(DVec3::X, d.normalize())
            };
            quat = (geom.quat * turn).normalize();
            format!("{g}@{s}")
        }
    };
    // Unique among the model's surfaces (a geom may itself be named like `<geom>@<site>`).
    let name = if model.wrap_surfaces.iter().any(|w| w.name == name) {
        (2..)
            .map(|k| format!("{name}#{k}"))
            .find(|n| !model.wrap_surfaces.iter().any(|w| &w.name == n))
            .expect("an unused name")
    } else {
        name
    };
    let shape = if cylinder {
        let half = geom
            .size
            .get(1)
            .copied()
            .filter(|h| *h > 0.0)
            .unwrap_or(radius);
        WrapShape::Cylinder(WrapCylinder {
            radius,
            length: 2.0 * half,
        })
    } else {
        WrapShape::Sphere(WrapSphere { radius })
    };
    model.wrap_surfaces.push(WrapSurface {
        name: name.clone(),
        body: geom.body.clone(),
        shape,
        offset: Offset {
            translation: geom.pos,
            orientation_xyz: super::joint_runs::xyz_angles(quat),
        },
        side: match side {
            Some(_) => WrapSide::Constrained {
                axis: paleomech_engine::model::Axis::X,
                sign: 1,
            },
            None => WrapSide::All,
        },
        active: true,
        declared_at: None,
    });
    Ok(name)
}

/// A muscle actuator sets its tendon's strength; a motor on a joint becomes a coordinate
/// actuator; anything else is reported and skipped.
fn actuator(
    a: &El,
    defaults: &Defaults,
    tree: &mut BodyTree,
    model: &mut Model,
    tendon_muscle: &HashMap<String, usize>,
    actuated: &mut [bool],
) -> Result<(), MjcfImportError> {
    let v = View::new(a, &a.name, "main", defaults)?;
    let name = a.attr("name").unwrap_or("").to_string();
    let gear = v
        .numbers("gear")?
        .and_then(|g| g.first().copied())
        .unwrap_or(1.0);
    let is_muscle =
        a.name == "muscle" || (a.name == "general" && v.raw("gaintype") == Some("muscle"));
    if is_muscle {
        let Some(tendon) = v.raw("tendon") else {
            tree.warnings.push(format!(
                "{}:{}: muscle actuator '{name}' does not act on a tendon: not imported",
                a.file, a.line
            ));
            return Ok(());
        };
        let &m = tendon_muscle.get(tendon).ok_or_else(|| {
            a.error(format!(
                "muscle '{name}' acts on tendon '{tendon}', which does not exist"
            ))
        })?;
        if actuated[m] {
            return Err(a.error(format!("tendon '{tendon}' has two muscle actuators")));
        }
        actuated[m] = true;
        // [range₀, range₁, force, scale, …]: <muscle>'s attributes or <general>'s gainprm.
        let (range, force, what) = if a.name == "muscle" {
            let r = v.fixed("range", 2)?.unwrap_or(vec![0.75, 1.05]);
            (r, v.f64_or("force", -1.0)?, "force")
        } else {
            let g = v.numbers("gainprm")?.unwrap_or_default();
            let at = |i: usize, d: f64| g.get(i).copied().unwrap_or(d);
            (
                vec![at(0, 0.75), at(1, 1.05)],
                at(2, -1.0),
                "gainprm[2] (force)",
            )
        };
        let lr = v.fixed("lengthrange", 2)?.unwrap_or(vec![0.0, 0.0]);
        let here = format!("{}:{}", a.file, a.line);
        if !name.is_empty()
            && model
                .muscles
                .iter()
                .enumerate()
                .any(|(k, o)| k != m && o.name == name)
        {
            return Err(a.error(format!(
                "muscle actuator '{name}' names its muscle, and another muscle (a tendon or an \
                 earlier actuator) already has that name; rename one"
            )));
        }
        let muscle = &mut model.muscles[m];
        if !name.is_empty() {
            muscle.name = name.clone();
        }
        if force > 0.0 {
            muscle.fmax = force * gear.abs();
            muscle.provenance.fmax = if gear == 1.0 {
                format!("MJCF <{}> '{name}' {what} ({here})", a.name)
            } else {
                format!("MJCF <{}> '{name}' {what} × |gear| {gear} ({here})", a.name)
            };
        } else {
            muscle.provenance.fmax = format!(
                "MJCF <{}> '{name}' ({here}): force {force} (MuJoCo computes it from scale and \
                 the mass matrix, which is not imported): Fmax 0",
                a.name
            );
            tree.warnings.push(format!(
                "{here}: muscle '{name}' has force {force}: MuJoCo derives Fmax from `scale` and \
                 the mass matrix, which is not imported; Fmax set to 0 (give force=\"N\")"
            ));
        }
        if lr[1] > lr[0] && range[1] > range[0] {
            let l0 = (lr[1] - lr[0]) / (range[1] - range[0]);
            let lt = lr[0] - range[0] * l0;
            muscle.optimal_fibre_length = l0;
            muscle.provenance.optimal_fibre_length = format!(
                "MuJoCo L0 = (lengthrange₁ − lengthrange₀)/(range₁ − range₀) = ({} − {})/({} − {}) ({here})",
                lr[1], lr[0], range[1], range[0]
            );
            if lt >= 0.0 {
                muscle.tendon_slack_length = lt;
                muscle.provenance.tendon_slack_length = format!(
                    "MuJoCo LT = lengthrange₀ − range₀·L0 = {} − {}·L0 ({here})",
                    lr[0], range[0]
                );
            } else {
                muscle.provenance.tendon_slack_length =
                    format!("MuJoCo LT = {lt} m is negative: set to 0 ({here})");
                tree.warnings.push(format!(
                    "{here}: muscle '{name}': MuJoCo's LT = lengthrange₀ − range₀·L0 is {lt} m; set to 0"
                ));
            }
        } else {
            tree.warnings.push(format!(
                "{here}: muscle '{name}' has no lengthrange (MuJoCo computes it by simulation at \
                 compile time, which is not imported): optimal fibre and tendon slack lengths set to 0"
            ));
            muscle.provenance.optimal_fibre_length = format!("no lengthrange ({here}): 0");
            muscle.provenance.tendon_slack_length = format!("no lengthrange ({here}): 0");
        }
        return Ok(());
    }
    if let Some(joint) = v.raw("joint")
        && a.name == "motor"
    {
        let info = tree.joints.get(joint).ok_or_else(|| {
            a.error(format!(
                "motor '{name}' acts on joint '{joint}', which does not exist"
            ))
        })?;
        if info.coordinates.len() == 1 {
            // ctrllimited "auto" (MuJoCo's default, with autolimits): limited iff ctrlrange is given.
            let limited = match v.raw("ctrllimited").unwrap_or("auto") {
                "auto" => v.raw("ctrlrange").is_some(),
                other => super::attrs::boolean(a, "ctrllimited", other)?,
            };
            let range = match (limited, v.fixed("ctrlrange", 2)?) {
                (true, Some(r)) if r[0] < r[1] => r,
                (true, _) => {
                    return Err(a.error(format!(
                        "motor '{name}' is ctrllimited but has no ctrlrange with lower < upper; \
                         give ctrlrange=\"lo hi\""
                    )));
                }
                // Unbounded controls, as OpenSim's default (±inf).
                (false, _) => vec![f64::NEG_INFINITY, f64::INFINITY],
            };
            model.actuators.push(CoordinateActuator {
                name: if name.is_empty() {
                    format!("{joint}_motor")
                } else {
                    name
                },
                coordinate: info.coordinates[0].clone(),
                optimal_force: gear,
                min_control: range[0],
                max_control: range[1],
            });
            return Ok(());
        }
    }
    tree.warnings.push(format!(
        "{}:{}: actuator <{}> '{name}' is not a muscle on a tendon or a motor on a hinge or slide: not imported",
        a.file, a.line, a.name
    ));
    Ok(())
}

/// `Σ cₖ (x − shift)ᵏ` (coefficients lowest order first) as a polynomial in x, highest first.
fn shifted_polynomial(c: &[f64], shift: f64) -> Vec<f64> {
    let n = c.len();
    let mut out = vec![0.0; n];
    // (x − s)^k = Σ_j C(k, j) x^j (−s)^(k−j)
    for (k, ck) in c.iter().enumerate() {
        let mut binom = 1.0;
        for (j, o) in out.iter_mut().enumerate().take(k + 1) {
            if j > 0 {
                binom = binom * (k + 1 - j) as f64 / j as f64;
            }
            *o += ck * binom * (-shift).powi((k - j) as i32);
        }
    }
    out.reverse();
    out
}

fn equality(
    e: &El,
    defaults: &Defaults,
    tree: &mut BodyTree,
    model: &mut Model,
) -> Result<(), MjcfImportError> {
    let name = e.attr("name").unwrap_or("").to_string();
    if e.name != "joint" {
        tree.warnings.push(format!(
            "{}:{}: <{}> equality '{name}' does not change paths at given coordinates: not imported",
            e.file, e.line, e.name
        ));
        return Ok(());
    }
    let v = View::new(e, "equality", "main", defaults)?;
    if v.flag("active")? == Some(false) {
        tree.warnings.push(format!(
            "{}:{}: joint equality '{name}' is inactive: not imported",
            e.file, e.line
        ));
        return Ok(());
    }
    let single = |key: &str| -> Result<Option<(String, f64)>, MjcfImportError> {
        let Some(j) = e.attr(key) else {
            return Ok(None);
        };
        let info = tree
            .joints
            .get(j)
            .ok_or_else(|| e.error(format!("{key}=\"{j}\" names no joint")))?;
        if info.coordinates.len() != 1 {
            return Err(e.error(format!(
                "{key}=\"{j}\" is a {} joint; joint equalities between hinges and slides only are imported",
                info.kind
            )));
        }
        Ok(Some((info.coordinates[0].clone(), info.reference)))
    };
    let (dependent, ref1) =
        single("joint1")?.ok_or_else(|| e.error("joint equality needs joint1"))?;
    let mut c = v.numbers("polycoef")?.unwrap_or(vec![0.0, 1.0]);
    c.resize(5, 0.0);
    match single("joint2")? {
        None => {
            let k = model.coordinate_index(&dependent).expect("recorded");
            model.coordinates[k].default = ref1 + c[0];
            model.coordinates[k].locked = true;
        }
        Some((independent, ref2)) => {
            let mut coefficients = shifted_polynomial(&c, ref2);
            *coefficients.last_mut().expect("five coefficients") += ref1;
            model.couplers.push(Coupler {
                name: if name.is_empty() {
                    format!("{dependent}_follows_{independent}")
                } else {
                    name
                },
                dependent,
                independent,
                function: CoordinateFunction::Polynomial(coefficients),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::shifted_polynomial;

    #[test]
    fn shifted_polynomials_expand_binomially() {
        // 1 + 2(x − 1) + 3(x − 1)² = 3x² − 4x + 2
        let p = shifted_polynomial(&[1.0, 2.0, 3.0], 1.0);
        assert_eq!(p, vec![3.0, -4.0, 2.0]);
        assert_eq!(
            shifted_polynomial(&[5.0, 0.0, 0.0], 7.0),
            vec![0.0, 0.0, 5.0]
        );
    }
}
