//! Reading MJCF attributes: the `<compiler>` settings, default classes (`<default class>`, nested,
//! with `childclass` on bodies), numbers that refuse NaN and infinities with a positioned error,
//! and MuJoCo's orientation forms (`quat`, `axisangle`, `euler` with `eulerseq`, `xyaxes`,
//! `zaxis`) as a unit quaternion.

use std::collections::HashMap;

use glam::{DMat3, DQuat, DVec3};

use super::error::MjcfImportError;
use super::tree::El;

/// MuJoCo's `inertiafromgeom`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InertiaFromGeom {
    /// Geoms give the mass only of bodies without `<inertial>` (MuJoCo's default).
    Auto,
    /// Geoms always give the mass, `<inertial>` is ignored.
    Always,
    /// Geoms never give mass.
    Never,
}

/// The `<compiler>` settings the importer uses (several `<compiler>` elements apply in order).
#[derive(Debug, Clone)]
pub struct Compiler {
    /// `angle="degree"` (MuJoCo's default): hinge ranges, `ref`, `axisangle` and `euler` in
    /// degrees; otherwise radians.
    pub degree: bool,
    /// `eulerseq`, three of x y z X Y Z (lower case: axes that move with the frame).
    pub eulerseq: [u8; 3],
    /// `meshdir` (or `assetdir`), relative to the main file's folder unless absolute.
    pub meshdir: Option<String>,
    /// `autolimits` (default true): a joint with a `range` is limited unless `limited="false"`.
    pub autolimits: bool,
    /// `inertiafromgeom`.
    pub inertia_from_geom: InertiaFromGeom,
    /// `inertiagrouprange`: geoms in these groups give mass.
    pub inertia_groups: [i64; 2],
    /// Warnings for the compiler's mass adjustments, which are not applied.
    pub not_applied: Vec<String>,
}

impl Default for Compiler {
    fn default() -> Compiler {
        Compiler {
            degree: true,
            eulerseq: *b"xyz",
            meshdir: None,
            autolimits: true,
            inertia_from_geom: InertiaFromGeom::Auto,
            inertia_groups: [0, 5],
            not_applied: Vec::new(),
        }
    }
}

impl Compiler {
    /// The settings of every `<compiler>` child of `root`, in order.
    pub fn from_root(root: &El) -> Result<Compiler, MjcfImportError> {
        let mut c = Compiler::default();
        for el in root.children_named("compiler") {
            if let Some(a) = el.attr("angle") {
                c.degree = match a {
                    "degree" => true,
                    "radian" => false,
                    _ => {
                        return Err(
                            el.error(format!("angle=\"{a}\": use \"degree\" or \"radian\""))
                        );
                    }
                };
            }
            if let Some(s) = el.attr("eulerseq") {
                let b = s.as_bytes();
                if b.len() != 3 || !b.iter().all(|ch| b"xyzXYZ".contains(ch)) {
                    return Err(el.error(format!(
                        "eulerseq=\"{s}\": give three of x, y, z (moving axes) or X, Y, Z (fixed axes)"
                    )));
                }
                c.eulerseq = [b[0], b[1], b[2]];
            }
            if let Some(d) = el.attr("meshdir").or(el.attr("assetdir")) {
                c.meshdir = Some(d.to_string());
            }
            if let Some(a) = el.attr("autolimits") {
                c.autolimits = boolean(el, "autolimits", a)?;
            }
            if let Some(a) = el.attr("inertiafromgeom") {
                c.inertia_from_geom = match a {
                    "auto" => InertiaFromGeom::Auto,
                    "true" => InertiaFromGeom::Always,
                    "false" => InertiaFromGeom::Never,
                    _ => {
                        return Err(el.error(format!(
                            "inertiafromgeom=\"{a}\": use \"auto\", \"true\" or \"false\""
                        )));
                    }
                };
            }
            if el.attr("inertiagrouprange").is_some() {
                let v = numbers(
                    el,
                    "inertiagrouprange",
                    el.attr("inertiagrouprange").unwrap(),
                )?;
                if v.len() != 2 {
                    return Err(el.error("inertiagrouprange needs two integers"));
                }
                c.inertia_groups = [v[0] as i64, v[1] as i64];
            }
            for adjust in [
                "settotalmass",
                "balanceinertia",
                "boundmass",
                "boundinertia",
            ] {
                if el.attr(adjust).is_some() {
                    c.not_applied.push(format!(
                        "{}:{}: compiler attribute {adjust} (MuJoCo's adjustment of masses and \
                         inertias at compile time) is not applied: the bodies keep the masses and \
                         inertias as written (paths do not depend on them)",
                        el.file, el.line
                    ));
                }
            }
            if let Some(a) = el.attr("coordinate")
                && a != "local"
            {
                return Err(el.error(format!(
                    "coordinate=\"{a}\" was removed from MuJoCo; only local coordinates are read"
                )));
            }
        }
        Ok(c)
    }

    /// Factor from the file's angle unit to radians.
    pub fn angle_factor(&self) -> f64 {
        if self.degree {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        }
    }
}

/// Parses `true`/`false`.
pub fn boolean(el: &El, key: &str, v: &str) -> Result<bool, MjcfImportError> {
    match v {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(el.error(format!("{key}=\"{v}\": use \"true\" or \"false\""))),
    }
}

/// Whitespace-separated finite numbers of attribute `key` of `el`.
pub fn numbers(el: &El, key: &str, v: &str) -> Result<Vec<f64>, MjcfImportError> {
    v.split_whitespace()
        .map(|t| match t.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(el.error(format!(
                "{key}=\"{v}\": '{t}' is not a finite number; give finite values"
            ))),
            Err(_) => Err(el.error(format!("{key}=\"{v}\": '{t}' is not a number"))),
        })
        .collect()
}

/// One default class: its parent and the attributes it sets per element kind.
#[derive(Debug, Default)]
struct Class {
    parent: Option<String>,
    elements: HashMap<String, Vec<(String, String)>>,
}

/// The default classes of a model (`main` is the top-level `<default>`).
#[derive(Debug)]
pub struct Defaults {
    classes: HashMap<String, Class>,
}

impl Defaults {
    /// Collects every `<default>` below `root`.
    pub fn from_root(root: &El) -> Result<Defaults, MjcfImportError> {
        let mut d = Defaults {
            classes: HashMap::new(),
        };
        d.classes.insert("main".into(), Class::default());
        for el in root.children_named("default") {
            if let Some(c) = el.attr("class")
                && c != "main"
            {
                return Err(el.error(format!(
                    "the top-level <default> is class \"main\", not \"{c}\"; nest other classes \
                     inside it"
                )));
            }
            d.collect(el, "main", None)?;
        }
        Ok(d)
    }

    fn collect(
        &mut self,
        el: &El,
        class: &str,
        parent: Option<&str>,
    ) -> Result<(), MjcfImportError> {
        let entry = self.classes.entry(class.to_string()).or_default();
        if parent.is_some() {
            entry.parent = parent.map(str::to_string);
        }
        for c in &el.children {
            if c.name == "default" {
                let Some(name) = c.attr("class") else {
                    return Err(c.error("a nested <default> needs a class attribute"));
                };
                if self.classes.contains_key(name) {
                    return Err(c.error(format!("default class '{name}' is defined twice")));
                }
                self.classes.insert(name.to_string(), Class::default());
                self.collect(c, name, Some(class))?;
            } else {
                let entry = self.classes.get_mut(class).expect("class inserted above");
                let attrs = entry.elements.entry(c.name.clone()).or_default();
                attrs.extend(c.attrs.iter().cloned());
            }
        }
        Ok(())
    }

    /// Whether class `name` exists.
    pub fn has(&self, name: &str) -> bool {
        self.classes.contains_key(name)
    }

    /// The value class `class` (or the nearest ancestor that sets it) gives attribute `key` of
    /// element kind `kind`.
    pub fn lookup(&self, class: &str, kind: &str, key: &str) -> Option<&str> {
        let mut at = Some(class);
        while let Some(name) = at {
            let c = self.classes.get(name)?;
            if let Some(attrs) = c.elements.get(kind)
                && let Some((_, v)) = attrs.iter().rev().find(|(k, _)| k == key)
            {
                return Some(v);
            }
            at = c.parent.as_deref();
        }
        None
    }
}

/// An element seen through its default class: an attribute is the element's own, else its
/// class's (for element kind `kind`).
pub struct View<'a> {
    /// The element.
    pub el: &'a El,
    class: String,
    kind: &'a str,
    defaults: &'a Defaults,
}

impl<'a> View<'a> {
    /// `el` with class = its `class` attribute, else `inherited` (a body's `childclass`, or
    /// `main`); defaults looked up for element kind `kind`.
    pub fn new(
        el: &'a El,
        kind: &'a str,
        inherited: &str,
        defaults: &'a Defaults,
    ) -> Result<View<'a>, MjcfImportError> {
        let class = el.attr("class").unwrap_or(inherited).to_string();
        if !defaults.has(&class) {
            return Err(el.error(format!(
                "class '{class}' is not defined; declare it with <default class=\"{class}\">"
            )));
        }
        Ok(View {
            el,
            class,
            kind,
            defaults,
        })
    }

    /// The attribute as written or inherited.
    pub fn raw(&self, key: &str) -> Option<&str> {
        self.el
            .attr(key)
            .or_else(|| self.defaults.lookup(&self.class, self.kind, key))
    }

    /// A list of numbers, `None` when absent.
    pub fn numbers(&self, key: &str) -> Result<Option<Vec<f64>>, MjcfImportError> {
        self.raw(key).map(|v| numbers(self.el, key, v)).transpose()
    }

    /// Exactly `n` numbers (`None` when absent).
    pub fn fixed(&self, key: &str, n: usize) -> Result<Option<Vec<f64>>, MjcfImportError> {
        match self.numbers(key)? {
            Some(v) if v.len() != n => Err(self
                .el
                .error(format!("{key} has {} number(s); it needs {n}", v.len()))),
            other => Ok(other),
        }
    }

    /// One number, or `default` when absent.
    pub fn f64_or(&self, key: &str, default: f64) -> Result<f64, MjcfImportError> {
        Ok(self.fixed(key, 1)?.map_or(default, |v| v[0]))
    }

    /// A 3-vector, or `default` when absent.
    pub fn vec3_or(&self, key: &str, default: DVec3) -> Result<DVec3, MjcfImportError> {
        Ok(self
            .fixed(key, 3)?
            .map_or(default, |v| DVec3::new(v[0], v[1], v[2])))
    }

    /// A boolean (`true`/`false`), `None` when absent.
    pub fn flag(&self, key: &str) -> Result<Option<bool>, MjcfImportError> {
        self.raw(key).map(|v| boolean(self.el, key, v)).transpose()
    }

    /// The frame orientation from whichever of `quat`, `axisangle`, `euler`, `xyaxes`, `zaxis`
    /// is given (identity when none); two of them is an error, as in MuJoCo.
    pub fn orientation(&self, compiler: &Compiler) -> Result<DQuat, MjcfImportError> {
        let forms = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];
        let given: Vec<&str> = forms
            .iter()
            .copied()
            .filter(|k| self.el.attr(k).is_some())
            .collect();
        if given.len() > 1 {
            return Err(self.el.error(format!(
                "orientation given twice ({}); keep one",
                given.join(" and ")
            )));
        }
        let Some(&form) = given.first() else {
            return Ok(DQuat::IDENTITY);
        };
        let bad = |what: &str| self.el.error(format!("{form}: {what}"));
        match form {
            "quat" => {
                let v = self.fixed("quat", 4)?.expect("present");
                let q = DQuat::from_xyzw(v[1], v[2], v[3], v[0]);
                if q.length() < 1e-12 {
                    return Err(bad("the quaternion is zero; give w x y z of a rotation"));
                }
                Ok(q.normalize())
            }
            "axisangle" => {
                let v = self.fixed("axisangle", 4)?.expect("present");
                let axis = DVec3::new(v[0], v[1], v[2]);
                if axis.length() < 1e-12 {
                    return Err(bad("the axis is zero"));
                }
                Ok(DQuat::from_axis_angle(
                    axis.normalize(),
                    v[3] * compiler.angle_factor(),
                ))
            }
            "euler" => {
                let v = self.fixed("euler", 3)?.expect("present");
                let mut q = DQuat::IDENTITY;
                for (ch, angle) in compiler.eulerseq.iter().zip(v) {
                    let axis = match ch.to_ascii_lowercase() {
                        b'x' => DVec3::X,
                        b'y' => DVec3::Y,
                        _ => DVec3::Z,
                    };
                    let r = DQuat::from_axis_angle(axis, angle * compiler.angle_factor());
                    q = if ch.is_ascii_lowercase() {
                        q * r
                    } else {
                        r * q
                    };
                }
                Ok(q.normalize())
            }
            "xyaxes" => {
                let v = self.fixed("xyaxes", 6)?.expect("present");
                let x = DVec3::new(v[0], v[1], v[2]);
                let y = DVec3::new(v[3], v[4], v[5]);
                if x.length() < 1e-12 {
                    return Err(bad("the x axis is zero"));
                }
                let x = x.normalize();
                let y = y - x * x.dot(y);
                if y.length() < 1e-12 {
                    return Err(bad("the y axis is zero or parallel to x"));
                }
                let y = y.normalize();
                Ok(DQuat::from_mat3(&DMat3::from_cols(x, y, x.cross(y))).normalize())
            }
            _ => {
                let z = self.vec3_or("zaxis", DVec3::Z)?;
                if z.length() < 1e-12 {
                    return Err(bad("the axis is zero"));
                }
                Ok(DQuat::from_rotation_arc(DVec3::Z, z.normalize()))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tree::parse_tree;
    use super::*;

    fn first_body(text: &str) -> (El, Defaults, Compiler) {
        let root = parse_tree(text, "m.xml", None).unwrap();
        let d = Defaults::from_root(&root).unwrap();
        let c = Compiler::from_root(&root).unwrap();
        let wb = root.children_named("worldbody").next().unwrap().clone();
        (wb.children[0].clone(), d, c)
    }

    /// Same rotation, to 1e-12 in every matrix element.
    fn same(a: DQuat, b: DQuat) -> bool {
        (DMat3::from_quat(a) - DMat3::from_quat(b))
            .to_cols_array()
            .iter()
            .all(|e| e.abs() < 1e-12)
    }

    #[test]
    fn orientation_forms_agree() {
        // A rotation of 90° about z, written five ways (degrees by default).
        let forms = [
            "quat=\"0.7071067811865476 0 0 0.7071067811865476\"",
            "axisangle=\"0 0 1 90\"",
            "euler=\"0 0 90\"",
            "xyaxes=\"0 1 0 -1 0 0\"",
        ];
        let expected = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
        for f in forms {
            let (b, d, c) = first_body(&format!(
                "<mujoco><worldbody><body {f}/></worldbody></mujoco>"
            ));
            let q = View::new(&b, "body", "main", &d)
                .unwrap()
                .orientation(&c)
                .unwrap();
            assert!(same(q, expected), "{f}: {q:?}");
        }
        // zaxis: the shortest rotation taking z to x is 90° about y.
        let (b, d, c) =
            first_body("<mujoco><worldbody><body zaxis=\"1 0 0\"/></worldbody></mujoco>");
        let q = View::new(&b, "body", "main", &d)
            .unwrap()
            .orientation(&c)
            .unwrap();
        assert!(same(q, DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2)));
    }

    #[test]
    fn euler_sequences_follow_mujoco() {
        // Moving axes "xyz": R = Rx·Ry·Rz; fixed axes "XYZ": R = Rz·Ry·Rx.
        let a = [30.0_f64, 40.0, 50.0].map(f64::to_radians);
        for (seq, expected) in [
            (
                "xyz",
                DQuat::from_rotation_x(a[0])
                    * DQuat::from_rotation_y(a[1])
                    * DQuat::from_rotation_z(a[2]),
            ),
            (
                "XYZ",
                DQuat::from_rotation_z(a[2])
                    * DQuat::from_rotation_y(a[1])
                    * DQuat::from_rotation_x(a[0]),
            ),
        ] {
            let text = format!(
                "<mujoco><compiler eulerseq=\"{seq}\"/><worldbody><body euler=\"30 40 50\"/></worldbody></mujoco>"
            );
            let (b, d, c) = first_body(&text);
            let q = View::new(&b, "body", "main", &d)
                .unwrap()
                .orientation(&c)
                .unwrap();
            assert!(same(q, expected), "{seq}");
        }
    }

    #[test]
    fn classes_inherit_and_elements_override() {
        let text = "<mujoco><default><joint damping=\"1\" axis=\"1 0 0\"/>\
            <default class=\"a\"><joint axis=\"0 1 0\"/><default class=\"b\"><joint range=\"0 1\"/></default></default>\
            </default><worldbody><body childclass=\"b\"><joint axis=\"0 0 1\"/></body></worldbody></mujoco>";
        let (b, d, _) = first_body(text);
        let j = &b.children[0];
        let v = View::new(j, "joint", "b", &d).unwrap();
        assert_eq!(v.raw("range"), Some("0 1"));
        assert_eq!(v.raw("axis"), Some("0 0 1"));
        assert_eq!(v.raw("damping"), Some("1"));
        let v = View::new(j, "joint", "a", &d).unwrap();
        assert_eq!(v.raw("range"), None);
        assert!(View::new(j, "joint", "nope", &d).is_err());
    }

    #[test]
    fn bad_numbers_and_double_orientations_are_positioned() {
        let (b, d, c) = first_body(
            "<mujoco><worldbody>\n<body pos=\"0 nan 0\" quat=\"1 0 0 0\" euler=\"0 0 0\"/></worldbody></mujoco>",
        );
        let v = View::new(&b, "body", "main", &d).unwrap();
        let s = v.vec3_or("pos", DVec3::ZERO).unwrap_err().to_string();
        assert!(
            s.starts_with("m.xml:2:1: pos=\"0 nan 0\": 'nan' is not a finite number"),
            "{s}"
        );
        let s = v.orientation(&c).unwrap_err().to_string();
        assert!(
            s.contains("orientation given twice (quat and euler)"),
            "{s}"
        );
    }
}
