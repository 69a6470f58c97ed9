//! Re-running a scene script with parameter overrides from where the first overridden parameter
//! is declared. Nothing a script does before its first `param` call that names an overridden
//! parameter can depend on that parameter's value, so the state at that point (the Rhai scope of
//! top-level variables and the builder) is the same for every load that overrides the same
//! parameters (the others keep their nominal values): it is kept once per thread, and a load
//! with new values of those parameters restores it and runs the remaining top-level statements
//! only. The statements are the ones compiled from the whole script, evaluated in the same order
//! on the same scope, so the scene is the same to the last bit as the whole script's. The model
//! at that point is kept with whether it passes validation: a load whose remaining statements
//! leave it unchanged skips validating it again, and a caller that needs the scene only for a
//! while can borrow the kept copy instead of a new one ([`CompiledScript::give_back`]).
//!
//! A script is run whole instead when resuming could change what it does: a top-level `return`
//! (it would stop one statement, not the script), `exit`, `global::` constants (kept by Rhai
//! outside the scope), or shared (closure-captured) values in the scope at the resume point
//! (a copy of the scope would share them). Two things differ from a whole run and cannot
//! change a scene that loads: `print` and `debug` in the skipped part print once per thread,
//! and the sandbox's operation limit counts the statements actually run.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rhai::{AST, ASTNode, Array, Dynamic, Engine, EvalAltResult, Expr, FnPtr, Map, Scope, Stmt};

use super::api::SceneBuilder;
use crate::model::Model;

/// The state before the first top-level statement that declares an overridden parameter.
struct Checkpoint {
    /// The scene folder the state was made for (assets are read relative to it).
    dir: PathBuf,
    /// The names of the overridden parameters, sorted.
    keys: Vec<String>,
    /// Top-level variables after the skipped statements.
    scope: Scope<'static>,
    /// The builder after the skipped statements, without its model.
    builder: SceneBuilder,
    /// The model after the skipped statements.
    model: Model,
    /// Whether `model`, named as the loader names it, passes validation.
    model_valid: bool,
    /// A copy of `model` to lend (taken by a borrowing load, given back after).
    spare: Option<Model>,
    /// The remaining top-level statements (with the script's functions).
    rest: AST,
}

/// A compiled scene script and, after its first load with overrides, the state to resume from.
pub(super) struct CompiledScript {
    /// The script's source text.
    pub(super) text: String,
    ast: AST,
    /// Each top-level statement as its own AST: `None` until a load with overrides needs them,
    /// `Some(None)` when the script must run whole (see the module docs).
    statements: Option<Option<Vec<AST>>>,
    checkpoint: Option<Checkpoint>,
}

/// What a run of the script gives.
pub(super) struct Run {
    /// The builder's final state.
    pub(super) builder: SceneBuilder,
    /// Whether the model is known to pass validation (it is the kept model, unchanged).
    pub(super) valid: bool,
    /// Whether the model is the kept copy, lent to be given back.
    pub(super) lent: bool,
}

type Outcome = Result<Run, Box<EvalAltResult>>;

impl CompiledScript {
    /// Compiles `text` on `engine`.
    pub(super) fn new(engine: &Engine, text: &str) -> Result<CompiledScript, Box<EvalAltResult>> {
        Ok(CompiledScript {
            text: text.to_string(),
            ast: engine.compile(text)?,
            statements: None,
            checkpoint: None,
        })
    }

    /// Runs the script on `engine`, whose API writes into `builder`, for a scene in `dir` with
    /// `overrides`. `lend`: the caller gives the model back after use ([`Self::give_back`]), so
    /// a resumed run may hand it the kept copy. `valid` names the model as the loader does and
    /// validates it (for the kept model, once).
    pub(super) fn run(
        &mut self,
        engine: &Engine,
        builder: &RefCell<SceneBuilder>,
        dir: &Path,
        overrides: &BTreeMap<String, f64>,
        lend: bool,
        valid: impl Fn(&Model) -> bool,
    ) -> Outcome {
        let fresh = || SceneBuilder {
            dir: dir.to_path_buf(),
            param_overrides: overrides.clone(),
            ..SceneBuilder::default()
        };
        if let Some(c) = &mut self.checkpoint
            && c.dir == dir
            && c.keys.iter().eq(overrides.keys())
        {
            let spare = if lend { c.spare.take() } else { None };
            let lent = spare.is_some();
            let mut b = c.builder.clone();
            b.model = spare.unwrap_or_else(|| c.model.clone());
            b.param_overrides = overrides.clone();
            *builder.borrow_mut() = b;
            let mut scope = c.scope.clone();
            let outcome = engine.run_ast_with_scope(&mut scope, &c.rest);
            let done = std::mem::take(&mut *builder.borrow_mut());
            outcome?;
            let unchanged = done.model == c.model;
            if lent && !unchanged {
                c.spare = Some(c.model.clone());
            }
            return Ok(Run {
                valid: unchanged && c.model_valid,
                lent: lent && unchanged,
                builder: done,
            });
        }
        if overrides.is_empty() {
            *builder.borrow_mut() = fresh();
            let outcome = engine.run_ast(&self.ast);
            return finish(builder, outcome);
        }
        let ast = &self.ast;
        let Some(statements) = self.statements.get_or_insert_with(|| split(ast)) else {
            *builder.borrow_mut() = fresh();
            let outcome = engine.run_ast(&self.ast);
            return finish(builder, outcome);
        };
        // This load: statement by statement, noting the first that declares an overridden
        // parameter.
        *builder.borrow_mut() = fresh();
        let mut scope = Scope::new();
        let mut first = None;
        for (i, s) in statements.iter().enumerate() {
            let before = builder.borrow().params.len();
            let outcome = engine.run_ast_with_scope(&mut scope, s);
            if first.is_none()
                && builder.borrow().params[before..]
                    .iter()
                    .any(|p| overrides.contains_key(&p.name))
            {
                first = Some(i);
            }
            if outcome.is_err() {
                return finish(builder, outcome);
            }
        }
        let done = std::mem::take(&mut *builder.borrow_mut());
        let done = Run {
            builder: done,
            valid: false,
            lent: false,
        };
        // The state before that statement, for the next loads with these parameters.
        let at = first.unwrap_or(statements.len());
        if at > 0 {
            *builder.borrow_mut() = fresh();
            let mut scope = Scope::new();
            let prefix_ok = statements[..at]
                .iter()
                .all(|s| engine.run_ast_with_scope(&mut scope, s).is_ok());
            let mut b = std::mem::take(&mut *builder.borrow_mut());
            if prefix_ok && !scope.iter_raw().any(|(_, _, v)| has_shared(v)) {
                let rest = AST::new(
                    self.ast.statements()[at..].iter().cloned(),
                    self.ast.shared_lib().clone(),
                );
                let model = std::mem::take(&mut b.model);
                self.checkpoint = Some(Checkpoint {
                    dir: dir.to_path_buf(),
                    keys: overrides.keys().cloned().collect(),
                    scope,
                    builder: b,
                    model_valid: valid(&model),
                    spare: Some(model.clone()),
                    model,
                    rest,
                });
            }
        }
        Ok(done)
    }
}

impl CompiledScript {
    /// Takes back a model lent by [`Self::run`] (kept when it is still the checkpoint's: the
    /// loader names an unnamed model, and the checkpoint may have been replaced meanwhile).
    pub(super) fn give_back(&mut self, dir: &Path, model: Model) {
        if let Some(c) = &mut self.checkpoint
            && c.dir == dir
            && c.spare.is_none()
            && model == c.model
        {
            c.spare = Some(model);
        }
    }
}

/// The builder after a whole run, or the run's error.
fn finish(builder: &RefCell<SceneBuilder>, outcome: Result<(), Box<EvalAltResult>>) -> Outcome {
    let done = std::mem::take(&mut *builder.borrow_mut());
    outcome.map(|()| Run {
        builder: done,
        valid: false,
        lent: false,
    })
}

/// Each top-level statement of `ast` as an AST with the script's functions, or `None` when the
/// script must run whole: a top-level `return`, a call of `exit` (or the string "exit", which
/// `Fn("exit")` would call), or a `global::` variable anywhere.
fn split(ast: &AST) -> Option<Vec<AST>> {
    let mut resumable = true;
    ast.walk(&mut |path: &[ASTNode]| {
        let bad = match path.last() {
            Some(ASTNode::Expr(Expr::FnCall(f, _) | Expr::MethodCall(f, _))) => f.name == "exit",
            Some(ASTNode::Expr(Expr::StringConstant(s, _))) => s.as_str() == "exit",
            Some(ASTNode::Expr(Expr::Variable(v, ..))) => !v.2.is_empty(),
            _ => false,
        };
        resumable &= !bad;
        resumable
    });
    let top_level_return = ast.statements().iter().any(|s| {
        let mut found = false;
        s.walk(&mut Vec::new(), &mut |path: &[ASTNode]| {
            found |= matches!(path.last(), Some(ASTNode::Stmt(Stmt::Return(..))));
            !found
        });
        found
    });
    (resumable && !top_level_return).then(|| {
        ast.statements()
            .iter()
            .map(|s| AST::new([s.clone()], ast.shared_lib().clone()))
            .collect()
    })
}

/// Whether `v` is or holds a shared value (which a copy of the scope would not copy).
fn has_shared(v: &Dynamic) -> bool {
    if v.is_shared() {
        return true;
    }
    if let Some(a) = v.read_lock::<Array>() {
        return a.iter().any(has_shared);
    }
    if let Some(m) = v.read_lock::<Map>() {
        return m.values().any(has_shared);
    }
    if let Some(f) = v.read_lock::<FnPtr>() {
        return f.curry().iter().any(has_shared);
    }
    false
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::path::Path;

    use crate::scene::{
        Scene, SceneError, load_scene_source_with_params, with_scene_source_with_params,
    };

    const DIR: &str = "/nonexistent-scene-dir";

    fn load(text: &str, overrides: &[(&str, f64)]) -> Result<Scene, SceneError> {
        let o: BTreeMap<String, f64> = overrides.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        load_scene_source_with_params(Path::new("s.rhai"), Path::new(DIR), text, None, &o)
    }

    fn borrowed(text: &str, overrides: &[(&str, f64)]) -> Result<Scene, SceneError> {
        let o: BTreeMap<String, f64> = overrides.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        with_scene_source_with_params(Path::new("s.rhai"), Path::new(DIR), text, None, &o, |s| {
            s.clone()
        })
    }

    /// A scene whose `strength` parameter is declared after the bodies and joints (so a load
    /// that overrides it resumes there) and whose mass parameter comes first.
    fn scene(strength_nominal: f64, extra: &str) -> String {
        format!(
            r#"
print("prefix");
let m = param("mass", #{{ nominal: 2.0, lo: 1.0, hi: 3.0, unit: "kg", source: "assumption" }});
fn twice(x) {{ 2.0 * x }}
let a = body("a", #{{ mass: twice(m) }});
joint("j", #{{ type: "pin", parent: "ground", child: a, coordinates: [#{{ name: "q" }}] }});
let s = param("strength", #{{ nominal: {strength_nominal:?}, lo: 0.5, hi: 4.0, unit: "1", source: "assumption" }});
{extra}
"#
        )
    }

    fn same(a: &Scene, b: &Scene) {
        assert_eq!(a.model, b.model);
        assert_eq!(a.study, b.study);
        assert_eq!(a.build, b.build);
        let values = |s: &Scene| {
            s.params
                .iter()
                .map(|p| (p.name.clone(), p.value))
                .collect::<Vec<_>>()
        };
        assert_eq!(values(a), values(b));
    }

    /// Loads that override `strength` (the first learns the resume point, the next resume
    /// there, borrowing or not) give the scenes of the whole script with that value as nominal;
    /// a model changed after the resume point, another set of overrides and a return to the
    /// first set all stay exact.
    #[test]
    fn resumed_loads_equal_whole_runs() {
        let extra = r#"let b = body("b", #{ mass: s * m });
joint("k", #{ type: "pin", parent: a, child: b, coordinates: [#{ name: "r" }] });"#;
        let text = scene(1.0, extra);
        for v in [1.7, 2.5, 1.7, 0.75, 2.5] {
            let whole = load(&scene(v, extra), &[]).unwrap();
            same(&load(&text, &[("strength", v)]).unwrap(), &whole);
            same(&borrowed(&text, &[("strength", v)]).unwrap(), &whole);
            same(&borrowed(&text, &[("strength", v)]).unwrap(), &whole);
        }
        let whole = load(&text, &[("mass", 2.5)]).unwrap();
        assert_eq!(whole.model.bodies[0].mass, 5.0);
        same(&borrowed(&text, &[("mass", 2.5)]).unwrap(), &whole);
        let v = load(&scene(3.0, extra), &[("mass", 1.5)]).unwrap();
        same(
            &borrowed(&text, &[("mass", 1.5), ("strength", 3.0)]).unwrap(),
            &v,
        );
        same(
            &borrowed(&text, &[("strength", 1.7)]).unwrap(),
            &load(&scene(1.7, extra), &[]).unwrap(),
        );
    }

    /// An error after the resume point is reported at its line on every load, and the next
    /// good load is unaffected.
    #[test]
    fn errors_after_the_resume_point_keep_their_lines() {
        let text = scene(1.0, "let b = body(\"b\", #{ mass: s - 2.0 });");
        for _ in 0..3 {
            let e = load(&text, &[("strength", 1.0)]).unwrap_err();
            assert_eq!(e.problems()[0].at.map(|p| p.line), Some(8), "{e}");
            assert_eq!(
                load(&text, &[("strength", 3.0)]).unwrap().model.bodies[1].mass,
                1.0
            );
        }
        let e = load(&text, &[("nope", 1.0)]).unwrap_err();
        assert!(e.to_string().contains("no parameter \"nope\""), "{e}");
    }

    /// A top-level `return` (which would stop one statement, not the script) and values a
    /// closure shares make the script run whole, so each load still sees only its own values.
    #[test]
    fn scripts_that_cannot_resume_run_whole() {
        let text = scene(1.0, "if s > 2.0 { return; }\nbody(\"b\", #{ mass: 1.0 });");
        for _ in 0..2 {
            assert_eq!(
                load(&text, &[("strength", 2.5)])
                    .unwrap()
                    .model
                    .bodies
                    .len(),
                1
            );
            assert_eq!(
                borrowed(&text, &[("strength", 1.5)])
                    .unwrap()
                    .model
                    .bodies
                    .len(),
                2
            );
        }
        let shared = r#"let seen = [];
let note = |x| seen.push(x);
"#;
        let text = scene(
            1.0,
            "note.call(s);\nbody(\"b\", #{ mass: seen.len().to_float() });",
        )
        .replace("print(\"prefix\");", shared);
        for v in [1.5, 2.5, 1.5] {
            let s = borrowed(&text, &[("strength", v)]).unwrap();
            assert_eq!(s.model.bodies[1].mass, 1.0);
        }
    }
}
