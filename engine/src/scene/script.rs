//! Running a scene script in a sandboxed Rhai engine and validating the model it declares.
//!
//! Sandbox: no `import` (modules cannot be loaded), no `eval`, and limits on operations (10 M),
//! call depth (64), expression depth (64), string length (64 KiB), array (1 M) and map (10 k)
//! sizes. The only files a scene touches are the assets it declares inside its folder.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use rhai::{Engine, EvalAltResult};

use crate::model::{self, Model, SourcePos};

use super::api::{SceneBuilder, register};
use super::diagnostics::{SceneError, SceneProblem};
use super::resume::{CompiledScript, Run};
use super::study_api::{SceneIo, register_study};
use crate::optimize::study::StudySpec;

/// A loaded, validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Scene name: the `model("…")` name, else the folder name.
    pub name: String,
    /// The scene folder (assets are relative to it).
    pub dir: PathBuf,
    /// The script file.
    pub file: PathBuf,
    /// The model the script declared (SI units, radians).
    pub model: Model,
    /// The maximal-load study, when the script declares one with `max_load_study`.
    pub study: Option<StudySpec>,
    /// What the build verbs derived (fits, frames, masses, the reference), for
    /// `build_report.json`; empty when the scene uses none.
    pub build: crate::build::BuildLog,
    /// The parameters the script declared with `param`, with the values used.
    pub params: Vec<super::param_api::ParamSpec>,
}

/// Builds the sandboxed engine with the builder API registered.
fn sandboxed_engine(builder: Rc<RefCell<SceneBuilder>>, io: Option<Rc<dyn SceneIo>>) -> Engine {
    let mut engine = Engine::new();
    engine
        .set_max_operations(10_000_000)
        .set_max_call_levels(64)
        .set_max_expr_depths(64, 32)
        .set_max_string_size(64 * 1024)
        .set_max_array_size(1_000_000)
        .set_max_map_size(10_000)
        .set_module_resolver(rhai::module_resolvers::DummyModuleResolver::new())
        .disable_symbol("eval");
    engine.on_print(|s| eprintln!("[scene] {s}"));
    engine.on_debug(|s, _, pos| eprintln!("[scene debug {pos}] {s}"));
    register(&mut engine, builder.clone());
    register_study(&mut engine, builder.clone(), io.clone());
    super::rom_api::register_rom(&mut engine, builder.clone());
    super::param_api::register_param(&mut engine, builder.clone());
    super::build_api::register_build(&mut engine, builder.clone(), io);
    super::segment_mass_api::register_segment_mass(&mut engine, builder.clone());
    super::mass_api::register_mass(&mut engine, builder);
    engine
}

/// A sandboxed engine with the API registered around one builder, and the scripts it compiled:
/// kept per thread so that loading the same scene again (a sweep sample, a sensitivity run)
/// neither registers the API nor parses the script again, and a load with overrides resumes
/// where the first overridden parameter is declared (`super::resume`). Each run starts from a
/// fresh [`SceneBuilder`] and a fresh Rhai scope (or copies of the state at the resume point),
/// so nothing carries over between loads.
struct SceneRunner {
    engine: Engine,
    builder: Rc<RefCell<SceneBuilder>>,
    io: Option<Rc<dyn SceneIo>>,
    /// Compiled scripts (at most [`MAX_CACHED_SCRIPTS`]).
    scripts: Vec<CompiledScript>,
}

/// How many compiled scripts a thread keeps (the oldest is dropped first).
const MAX_CACHED_SCRIPTS: usize = 8;

thread_local! {
    static RUNNER: RefCell<Option<SceneRunner>> = const { RefCell::new(None) };
}

/// Whether two optional readers are the same object (so a cached engine can serve both).
fn same_io(a: &Option<Rc<dyn SceneIo>>, b: &Option<Rc<dyn SceneIo>>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => std::ptr::addr_eq(Rc::as_ptr(a), Rc::as_ptr(b)),
        _ => false,
    }
}

impl SceneRunner {
    fn new(io: Option<Rc<dyn SceneIo>>) -> SceneRunner {
        let builder = Rc::new(RefCell::new(SceneBuilder::default()));
        SceneRunner {
            engine: sandboxed_engine(builder.clone(), io.clone()),
            builder,
            io,
            scripts: Vec::new(),
        }
    }

    /// Runs `text` for a scene in `dir` with `overrides` (see [`CompiledScript::run`]).
    fn run(
        &mut self,
        text: &str,
        dir: &Path,
        overrides: &BTreeMap<String, f64>,
        lend: bool,
    ) -> Result<Run, Box<EvalAltResult>> {
        let k = match self.scripts.iter().position(|s| s.text == text) {
            Some(k) => k,
            None => {
                refuse_lone_carriage_return(text)?;
                let compiled = CompiledScript::new(&self.engine, text)?;
                if self.scripts.len() == MAX_CACHED_SCRIPTS {
                    self.scripts.remove(0);
                }
                self.scripts.push(compiled);
                self.scripts.len() - 1
            }
        };
        let valid = |m: &Model| {
            let mut m = m.clone();
            name_model(&mut m, dir);
            model::validate(&m).is_empty()
        };
        self.scripts[k].run(&self.engine, &self.builder, dir, overrides, lend, valid)
    }
}

/// Refuses a script with a carriage return that no line feed follows (an old Mac OS line
/// ending), at the line and column of the first: Rhai counts it as a line break, so every later
/// problem would be placed on a line that `\n`-counting tools (editors, `grep -n`) do not show.
fn refuse_lone_carriage_return(text: &str) -> Result<(), Box<EvalAltResult>> {
    let bytes = text.as_bytes();
    let Some(k) = (0..bytes.len()).find(|&k| bytes[k] == b'\r' && bytes.get(k + 1) != Some(&b'\n'))
    else {
        return Ok(());
    };
    let before = &text[..k];
    let line = 1 + before.matches('\n').count();
    let column = 1 + before.rsplit('\n').next().map_or(0, |l| l.chars().count());
    let clamp = |n: usize| u16::try_from(n).unwrap_or(u16::MAX);
    Err(Box::new(EvalAltResult::ErrorRuntime(
        "a carriage return without a line feed (an old Mac OS line ending) is here; save the scene \
         with \\n or \\r\\n line endings"
            .into(),
        rhai::Position::new(clamp(line), clamp(column)),
    )))
}

/// Runs the script `text` for a scene in `dir` with `overrides` on this thread's cached engine
/// (built on first use, or again when `io` is another reader); a nested load on the same thread
/// (while the cached engine is busy) gets an engine of its own. Returns the builder after the
/// script.
fn run_script(
    text: &str,
    dir: &Path,
    overrides: &BTreeMap<String, f64>,
    io: Option<Rc<dyn SceneIo>>,
    lend: bool,
) -> Result<Run, Box<EvalAltResult>> {
    RUNNER.with(|cell| match cell.try_borrow_mut() {
        Ok(mut slot) => {
            if !slot.as_ref().is_some_and(|r| same_io(&r.io, &io)) {
                *slot = Some(SceneRunner::new(io));
            }
            match slot.as_mut() {
                Some(runner) => runner.run(text, dir, overrides, lend),
                None => SceneRunner::new(None).run(text, dir, overrides, false),
            }
        }
        Err(_) => SceneRunner::new(io).run(text, dir, overrides, false),
    })
}

/// Gives a model lent by [`run_script`] back to this thread's compiled `text`.
fn give_back(text: &str, dir: &Path, model: Model) {
    RUNNER.with(|cell| {
        if let Ok(mut slot) = cell.try_borrow_mut()
            && let Some(runner) = slot.as_mut()
            && let Some(script) = runner.scripts.iter_mut().find(|s| s.text == text)
        {
            script.give_back(dir, model);
        }
    });
}

/// Names an unnamed model after its scene folder (else "scene").
fn name_model(model: &mut Model, dir: &Path) {
    if model.name.is_empty() {
        model.name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
    }
}

/// Loads `path` (a scene folder containing `scene.rhai`, or a `.rhai` file) without external
/// file formats (`import_osim` and `motion_pose` fail with a message).
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with(path, None)
}

/// Loads `path` with `io` reading the model and motion files the script asks for.
pub fn load_scene_with(path: &Path, io: Option<Rc<dyn SceneIo>>) -> Result<Scene, SceneError> {
    let (file, dir, text) = read_scene(path)?;
    load_scene_source_with(&file, &dir, &text, io)
}

/// The script file, its folder and its text for a scene folder or a `.rhai` file.
fn read_scene(path: &Path) -> Result<(PathBuf, PathBuf, String), SceneError> {
    let file = if path.is_dir() {
        path.join("scene.rhai")
    } else {
        path.to_path_buf()
    };
    let text = std::fs::read_to_string(&file).map_err(|e| {
        SceneError::plain(file.clone(), format!("cannot read the scene script ({e}); give a scene folder with a scene.rhai or a .rhai file"))
    })?;
    let dir = file
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    Ok((file, dir, text))
}

/// Runs the script `text` (named `file` in messages, assets relative to `dir`) and validates it.
pub fn load_scene_source(file: &Path, dir: &Path, text: &str) -> Result<Scene, SceneError> {
    load_scene_source_with(file, dir, text, None)
}

/// [`load_scene_source`] with `io` for external model and motion files.
pub fn load_scene_source_with(
    file: &Path,
    dir: &Path,
    text: &str,
    io: Option<Rc<dyn SceneIo>>,
) -> Result<Scene, SceneError> {
    load_scene_source_with_params(file, dir, text, io, &BTreeMap::new())
}

/// [`load_scene_with`] with `overrides` replacing the nominal values of the named `param`s.
/// Errors as [`load_scene_with`], and when an override names no declared parameter.
pub fn load_scene_with_params(
    path: &Path,
    io: Option<Rc<dyn SceneIo>>,
    overrides: &BTreeMap<String, f64>,
) -> Result<Scene, SceneError> {
    let (file, dir, text) = read_scene(path)?;
    load_scene_source_with_params(&file, &dir, &text, io, overrides)
}

/// [`load_scene_source_with`] with parameter overrides (see [`load_scene_with_params`]).
pub fn load_scene_source_with_params(
    file: &Path,
    dir: &Path,
    text: &str,
    io: Option<Rc<dyn SceneIo>>,
    overrides: &BTreeMap<String, f64>,
) -> Result<Scene, SceneError> {
    load_source(file, dir, text, io, overrides, false).map(|(scene, _)| scene)
}

/// [`load_scene_source_with_params`] for a caller that needs the scene only while `f` runs (a
/// sweep sample): the scene is the same, but a load that resumes the script where the first
/// overridden parameter is declared may lend `f` the model this thread kept at that point
/// instead of a copy, and takes it back afterwards.
pub fn with_scene_source_with_params<R>(
    file: &Path,
    dir: &Path,
    text: &str,
    io: Option<Rc<dyn SceneIo>>,
    overrides: &BTreeMap<String, f64>,
    f: impl FnOnce(&Scene) -> R,
) -> Result<R, SceneError> {
    let (scene, lent) = load_source(file, dir, text, io, overrides, true)?;
    let out = f(&scene);
    if lent {
        give_back(text, dir, scene.model);
    }
    Ok(out)
}

/// The scene of `text` with `overrides`, and whether its model is lent (see
/// [`with_scene_source_with_params`]).
fn load_source(
    file: &Path,
    dir: &Path,
    text: &str,
    io: Option<Rc<dyn SceneIo>>,
    overrides: &BTreeMap<String, f64>,
    lend: bool,
) -> Result<(Scene, bool), SceneError> {
    let error = |problems| SceneError::new(file.to_path_buf(), text.to_string(), problems);
    let Run {
        builder,
        valid,
        lent,
    } = run_script(text, dir, overrides, io, lend).map_err(|e| error(vec![script_problem(&e)]))?;
    let SceneBuilder {
        mut model,
        study,
        build,
        params,
        ..
    } = builder;
    let study = study.spec;
    if let Some(unknown) = overrides
        .keys()
        .find(|k| !params.iter().any(|p| &p.name == *k))
    {
        let declared: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
        return Err(SceneError::plain(
            file.to_path_buf(),
            format!(
                "the scene declares no parameter \"{unknown}\" (its parameters: {})",
                if declared.is_empty() {
                    "none".to_string()
                } else {
                    declared.join(", ")
                }
            ),
        ));
    }
    name_model(&mut model, dir);
    let issues = if valid {
        Vec::new()
    } else {
        model::validate(&model)
    };
    if !issues.is_empty() {
        return Err(error(
            issues
                .into_iter()
                .map(|i| SceneProblem {
                    message: i.message,
                    at: i.at,
                })
                .collect(),
        ));
    }
    let scene = Scene {
        name: model.name.clone(),
        dir: dir.to_path_buf(),
        file: file.to_path_buf(),
        model,
        study,
        build,
        params,
    };
    Ok((scene, lent))
}

/// The message and position of a script error (syntax, runtime, limit exceeded).
fn script_problem(e: &EvalAltResult) -> SceneProblem {
    let pos = e.position();
    let at = pos.line().map(|line| SourcePos {
        line,
        column: pos.position().unwrap_or(1),
    });
    let message = match e {
        // `throw`, `throw ()` or `throw ""` (fuzz crash 10): a problem must say something.
        EvalAltResult::ErrorRuntime(v, _) if v.to_string().trim().is_empty() => {
            "the script threw an error without a message (`throw` with no value or an empty \
             one); give it one, e.g. `throw \"the femur mesh is missing\"`"
                .to_string()
        }
        EvalAltResult::ErrorRuntime(v, _) => v.to_string(),
        EvalAltResult::ErrorInFunctionCall(_, _, inner, _) => return script_problem(inner),
        other => {
            // Rhai appends " (line L, position C)"; the position is reported separately.
            let s = other.to_string();
            let s = s.split(" (line ").next().unwrap_or(&s).trim().to_string();
            if s.is_empty() {
                format!("the script failed and Rhai gave no message ({other:?})")
            } else {
                s
            }
        }
    };
    SceneProblem { message, at }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<Scene, SceneError> {
        load_scene_source(
            Path::new("test.rhai"),
            Path::new("/nonexistent-scene-dir"),
            text,
        )
    }

    fn first_problem(text: &str) -> SceneProblem {
        let err = load(text).expect_err("scene should fail");
        err.problems()[0].clone()
    }

    const GOOD: &str = r#"
model("two links");
let upper = body("upper", #{ mass: 1.0, com: [0.0, -0.2, 0.0], inertia: [0.01, 0.001, 0.01, 0, 0, 0] });
let lower = body("lower", #{ mass: 0.5, com: [0.0, -0.15, 0.0] });
joint("shoulder", #{ type: "pin", parent: "ground", child: upper,
    coordinates: [#{ name: "q1", range_deg: [-90, 90], default_deg: 30 }] });
joint("elbow", #{ type: "pin", parent: upper, child: lower, parent_frame: #{ translation: [0.0, -0.4, 0.0] },
    coordinates: [#{ name: "q2", range_deg: [0, 150] }] });
"#;

    #[test]
    fn good_scene_builds_a_model_in_si_units() {
        let scene = load(GOOD).unwrap();
        assert_eq!(scene.name, "two links");
        assert_eq!(scene.model.bodies.len(), 2);
        assert_eq!(scene.model.joints.len(), 2);
        let q1 = &scene.model.coordinates[0];
        assert!((q1.default - 30f64.to_radians()).abs() < 1e-15);
        assert!((q1.range[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(
            scene.model.joints[1].parent_offset.translation,
            glam::DVec3::new(0.0, -0.4, 0.0)
        );
        assert_eq!(
            scene.model.bodies[0].declared_at,
            Some(SourcePos {
                line: 3,
                column: 13
            })
        );
    }

    #[test]
    fn a_lone_carriage_return_is_refused_at_its_line() {
        let p = first_problem("model(\"m\");\r\nlet a = 1;\n// note\rlet b = 2;\n");
        assert!(p.message.contains("carriage return"), "{}", p.message);
        assert_eq!(p.at, Some(SourcePos { line: 3, column: 8 }));
        // \r\n line endings are fine.
        assert!(load("model(\"m\");\r\nlet a = 1;\r\n").is_ok());
    }

    #[test]
    fn unknown_parent_reports_its_line() {
        let p = first_problem(
            "let a = body(\"a\", #{ mass: 1.0 });\n\njoint(\"j\", #{ type: \"pin\", parent: \"grond\", child: a, coordinates: [#{ name: \"q\" }] });\n",
        );
        assert!(
            p.message.contains("unknown parent body 'grond'"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(3));
    }

    #[test]
    fn duplicate_name_reports_the_second_line() {
        let p = first_problem(
            "body(\"a\", #{ mass: 1.0 });\nbody(\"b\", #{});\nbody(\"a\", #{ mass: 2.0 });\n",
        );
        assert!(
            p.message.contains("duplicate body name 'a'") && p.message.contains("line 1"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(3));
    }

    #[test]
    fn cycle_reports_a_joint_line() {
        let text = "body(\"a\", #{});\nbody(\"b\", #{});\njoint(\"ab\", #{ type: \"weld\", parent: \"a\", child: \"b\" });\njoint(\"ba\", #{ type: \"weld\", parent: \"b\", child: \"a\" });\n";
        let p = first_problem(text);
        assert!(p.message.contains("cycle"), "{}", p.message);
        assert_eq!(p.at.map(|a| a.line), Some(3));
    }

    #[test]
    fn inverted_range_reports_its_line() {
        let text = "body(\"a\", #{});\n\n\njoint(\"j\", #{ type: \"pin\", parent: \"ground\", child: \"a\", coordinates: [#{ name: \"q\", range_deg: [40, -40] }] });\n";
        let p = first_problem(text);
        assert!(
            p.message.contains("min") && p.message.contains("> max"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(4));
    }

    #[test]
    fn non_finite_number_reports_its_line() {
        let p = first_problem("let x = 1.0 / 0.0;\nbody(\"a\", #{ mass: x });\n");
        assert!(
            p.message
                .contains("option 'mass' is inf, not a finite number"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(2));
    }

    #[test]
    fn missing_asset_reports_its_line() {
        let p = first_problem(
            "\nbody(\"femur\", #{ mass: 1.0, mesh: \"meshes/femur.stl\", units: \"mm\" });\n",
        );
        assert!(
            p.message.contains("mesh 'meshes/femur.stl' not found"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(2));
    }

    #[test]
    fn asset_outside_the_scene_folder_is_refused() {
        let p = first_problem("body(\"femur\", #{ mesh: \"../../etc/passwd\" });\n");
        assert!(
            p.message.contains("inside the scene folder"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(1));
    }

    #[test]
    fn unknown_option_and_syntax_errors_have_positions() {
        let p = first_problem("\n\nbody(\"a\", #{ mas: 1.0 });\n");
        assert!(p.message.contains("unknown option 'mas'"), "{}", p.message);
        assert_eq!(p.at.map(|a| a.line), Some(3));
        let p = first_problem("let a = ;\n");
        assert_eq!(p.at.map(|a| a.line), Some(1));
    }

    #[test]
    fn sandbox_limits_stop_runaway_scripts_and_imports() {
        let p = first_problem("let i = 0;\nloop { i += 1; }\n");
        assert!(
            p.message.to_lowercase().contains("too many operations"),
            "{}",
            p.message
        );
        let p = first_problem("import \"std\" as s;\n");
        assert_eq!(p.at.map(|a| a.line), Some(1));
        let p = first_problem("eval(\"1\");\n");
        assert_eq!(p.at.map(|a| a.line), Some(1));
    }

    #[test]
    fn custom_joint_with_spline_translation() {
        let text = r#"
body("b", #{ mass: 1.0 });
joint("cj", #{ type: "custom", parent: "ground", child: "b",
  coordinates: [#{ name: "flex", range_deg: [-90, 90] }],
  transform: #{ rotation1: #{ axis: [0, 0, 1], coordinate: "flex" },
                translation1: #{ axis: [1, 0, 0], coordinate: "flex",
                                 function: #{ spline: #{ x: [-1, 0, 1, 2], y: [-0.01, 0, 0.02, 0.01] } } } } });
"#;
        let scene = load(text).unwrap();
        assert_eq!(
            scene.model.coordinates[0].kind,
            crate::model::CoordinateKind::Rotational
        );
        let t = &scene.model.joints[0].transform;
        let pose = t.pose(&[0.3]);
        assert!((pose.translation.x - 0.00677).abs() < 5e-6);
    }

    const LIMB: &str = r#"
body("femur", #{ mass: 1.0 });
body("tibia", #{ mass: 0.5 });
joint("knee", #{ type: "pin", parent: "femur", child: "tibia", parent_frame: #{ translation: [0, -0.4, 0] },
    coordinates: [#{ name: "knee_flexion", range_deg: [-150, 0] }] });
joint("hip", #{ type: "weld", parent: "ground", child: "femur" });
"#;

    fn limb_with(extra: &str) -> String {
        format!("{LIMB}{extra}")
    }

    #[test]
    fn muscles_and_wraps_build() {
        let text = limb_with(
            r#"wrap_mode("opensim");
wrap_surface("knee_cyl", #{ body: "femur", shape: "cylinder", radius: 0.03, length: 0.1, translation: [0, -0.4, 0], side: "+x" });
muscle("quad", #{ points: [#{ body: "femur", at: [0.03, -0.1, 0] },
                           #{ body: "tibia", at: [0.035, -0.05, 0], when: #{ coordinate: "knee_flexion", range_deg: [-150, -10] } },
                           #{ body: "tibia", at: [0.02, -0.1, 0] }],
                  wraps: ["knee_cyl"], fmax: 500.0, optimal_fibre_length: 0.08, tendon_slack_length: 0.2, group: "knee extensor", inference: "I" });
"#,
        );
        let scene = load(&text).unwrap();
        assert_eq!(scene.model.wrap_mode, crate::paths::wrap::WrapMode::OpenSim);
        let m = &scene.model.muscles[0];
        assert_eq!(m.points.len(), 3);
        assert!(
            matches!(m.points[1].kind, crate::model::PathPointKind::Conditional { range, .. } if (range[1] + 10f64.to_radians()).abs() < 1e-15)
        );
        assert_eq!(
            scene.model.wrap_surfaces[0].side,
            crate::paths::wrap::WrapSide::parse("+x").unwrap()
        );
    }

    fn limb_problem(extra: &str) -> SceneProblem {
        first_problem(&limb_with(extra))
    }

    #[test]
    fn zero_radius_wrap_reports_its_line() {
        let p = limb_problem(
            "\nwrap_surface(\"w\", #{ body: \"femur\", shape: \"sphere\", radius: 0.0 });\n",
        );
        assert!(p.message.contains("positive length"), "{}", p.message);
        assert_eq!(p.at.map(|a| a.line), Some(8));
    }

    #[test]
    fn wrap_on_unknown_body_reports_its_line() {
        let p = limb_problem(
            "wrap_surface(\"w\", #{ body: \"fibula\", shape: \"sphere\", radius: 0.02 });\n",
        );
        assert!(p.message.contains("unknown body 'fibula'"), "{}", p.message);
        assert_eq!(p.at.map(|a| a.line), Some(7));
    }

    #[test]
    fn one_point_path_reports_its_line() {
        let p = limb_problem(
            "\n\nmuscle(\"m\", #{ points: [#{ body: \"femur\", at: [0, 0, 0] }], fmax: 10.0 });\n",
        );
        assert!(
            p.message.contains("needs an origin and an insertion"),
            "{}",
            p.message
        );
        assert_eq!(p.at.map(|a| a.line), Some(9));
    }

    #[test]
    fn bad_side_string_reports_its_line() {
        let p = limb_problem(
            "wrap_surface(\"w\", #{ body: \"femur\", shape: \"sphere\", radius: 0.02, side: \"+q\" });\n",
        );
        assert!(p.message.contains("side \"+q\""), "{}", p.message);
        assert_eq!(p.at.map(|a| a.line), Some(7));
    }

    /// The per-thread engine and compiled script serve repeated loads without carrying state:
    /// every load sees its own overrides, a failing load between two good ones leaves nothing
    /// behind, and a second scene text is compiled beside the first.
    #[test]
    fn repeated_loads_on_the_cached_engine_are_independent() {
        let text = r#"
let m = param("mass", #{ nominal: 2.0, lo: 1.0, hi: 3.0, unit: "kg", source: "assumption" });
let a = body("a", #{ mass: m });
joint("j", #{ type: "pin", parent: "ground", child: a, coordinates: [#{ name: "q" }] });
"#;
        let at = |mass: Option<f64>| {
            let overrides: BTreeMap<String, f64> =
                mass.map(|m| ("mass".to_string(), m)).into_iter().collect();
            load_scene_source_with_params(
                Path::new("p.rhai"),
                Path::new("/nonexistent-scene-dir"),
                text,
                None,
                &overrides,
            )
        };
        assert_eq!(at(Some(2.5)).unwrap().model.bodies[0].mass, 2.5);
        assert_eq!(at(None).unwrap().model.bodies[0].mass, 2.0);
        let bad =
            first_problem("let a = body(\"a\", #{ mass: 1.0 });\nbody(\"a\", #{ mass: 1.0 });\n");
        assert_eq!(bad.at.map(|p| p.line), Some(2), "{}", bad.message);
        let again = at(Some(1.5)).unwrap();
        assert_eq!(again.model.bodies.len(), 1);
        assert_eq!(again.model.bodies[0].mass, 1.5);
        assert_eq!(again.params.len(), 1);
        assert_eq!(load(GOOD).unwrap().model.bodies.len(), 2);
        let syntax = first_problem("let a = ;");
        assert_eq!(syntax.at.map(|p| p.line), Some(1), "{}", syntax.message);
    }
}
