//! `paleomech.Model`: a loaded scene or OpenSim model, its names, and its muscle lengths and
//! moment arms at one pose or a batch of poses as NumPy arrays.
//!
//! The numbers are the engine's, bit for bit: [`PathModel::evaluate_values`] per pose (the
//! lengths and virtual-work moment arms r = −∂L/∂q that `paleomech moment-arms` writes as
//! `length_m` and `moment_arm_m`), or [`PathModel::evaluate_many`] across rayon's threads.

use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use paleomech_engine::model::{Model as EngineModel, WrapMode};
use paleomech_engine::optimize::StudySpec;
use paleomech_engine::paths::{PathModel, PathScratch, PathValues, WrapHistory, uniform_poses};
use paleomech_engine::scene::SceneIo;
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::study::{results_to_python, solve_combinations};
use crate::{InputError, ModelError, SceneError, StudyError};

/// What a loaded model holds: the engine model, its path model and, for a scene, its study.
pub(crate) struct Loaded {
    pub(crate) model: EngineModel,
    paths: PathModel,
    pub(crate) study: Option<StudySpec>,
    file: PathBuf,
    source: &'static str,
    warnings: Vec<String>,
}

/// A musculoskeletal model loaded from a scene (`Model.from_scene`) or an OpenSim `.osim` file
/// (`Model.from_osim`). Coordinates are in radians (rotations) or metres (translations), lengths
/// and moment arms in metres (moment arms about translational coordinates are dimensionless).
#[pyclass(module = "paleomech._native", frozen)]
pub struct Model {
    inner: Arc<Loaded>,
}

/// Loads the scene at `path` (a folder with scene.rhai or a .rhai file) with the OpenSim
/// plugin's file access (`import_osim` in scenes).
pub(crate) fn load_scene(path: &Path) -> PyResult<paleomech_engine::scene::Scene> {
    if paleomech::cli::is_osim(path) {
        return Err(SceneError::new_err(format!(
            "{} is an OpenSim model, not a scene: use Model.from_osim",
            path.display()
        )));
    }
    if !path.exists() {
        return Err(SceneError::new_err(format!(
            "{} does not exist; give a scene folder (with scene.rhai) or a .rhai file",
            path.display()
        )));
    }
    let io: Rc<dyn SceneIo> = Rc::new(paleomech::FileIo);
    paleomech_engine::scene::load_scene_with(path, Some(io))
        .map_err(|e| SceneError::new_err(e.to_string().trim_end().to_string()))
}

fn path_model(model: &EngineModel, file: &Path) -> PyResult<PathModel> {
    PathModel::new(model)
        .map_err(|e| ModelError::new_err(format!("{}: muscle paths: {e}", file.display())))
}

/// The poses of a call: one pose (`batch` false) or `count` poses, each `n` values.
struct Poses {
    values: Vec<f64>,
    count: usize,
    batch: bool,
}

/// Reads `q` as float64 of shape (n,) or (poses, n), every value finite.
fn read_poses(q: &Bound<'_, PyAny>, names: &[String]) -> PyResult<Poses> {
    let py = q.py();
    let array = py
        .import("numpy")?
        .call_method1("ascontiguousarray", (q, "float64"))
        .map_err(|e| InputError::new_err(format!("q: not an array of numbers ({e})")))?;
    let array = array.cast_into::<numpy::PyArrayDyn<f64>>().map_err(|_| {
        InputError::new_err("q: numpy.ascontiguousarray did not give a float64 array")
    })?;
    let n = names.len();
    let shape = array.shape().to_vec();
    let (count, batch) = match shape.as_slice() {
        [k] if *k == n => (1, false),
        [p, k] if *k == n => (*p, true),
        _ => {
            return Err(InputError::new_err(format!(
                "q has shape ({}{}); expected ({n},) for one pose or (poses, {n}) for a batch, \
                 coordinates in Model.coordinates order",
                shape
                    .iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                if shape.len() == 1 { "," } else { "" }
            )));
        }
    };
    let values = array.readonly().as_slice()?.to_vec();
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        let (pose, k) = (i / n.max(1), i % n.max(1));
        return Err(InputError::new_err(format!(
            "q[{}{k}] (coordinate {}) is {}; every coordinate must be a finite number",
            if batch {
                format!("{pose}, ")
            } else {
                String::new()
            },
            names[k],
            values[i]
        )));
    }
    Ok(Poses {
        values,
        count,
        batch,
    })
}

impl Loaded {
    /// Lengths (poses × muscles) and moment arms (poses × muscles × coordinates), flat.
    fn evaluate(&self, poses: &Poses, parallel: bool) -> (Vec<f64>, Vec<f64>) {
        let (m, n) = (self.paths.muscle_count(), self.model.coordinates.len());
        let mut lengths = Vec::with_capacity(poses.count * m);
        let mut arms = Vec::with_capacity(poses.count * m * n);
        let rows = poses.values.chunks_exact(n.max(1)).take(poses.count);
        if parallel {
            let qs: Vec<Vec<f64>> = rows.map(<[f64]>::to_vec).collect();
            for v in self.paths.evaluate_many(&qs) {
                lengths.extend_from_slice(&v.lengths);
                arms.extend_from_slice(&v.moment_arms);
            }
        } else {
            let mut history = WrapHistory::new(&self.paths);
            let mut scratch = PathScratch::new();
            let mut out = PathValues::new(&self.paths);
            for q in rows {
                self.paths
                    .evaluate_values(q, &mut history, &mut scratch, &mut out);
                lengths.extend_from_slice(&out.lengths);
                arms.extend_from_slice(&out.moment_arms);
            }
        }
        (lengths, arms)
    }
}

impl Model {
    fn arrays<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        parallel: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let poses = read_poses(q, &self.coordinate_names())?;
        let inner = &*self.inner;
        let (lengths, arms) = py.detach(|| inner.evaluate(&poses, parallel));
        let (m, n) = (inner.paths.muscle_count(), inner.model.coordinates.len());
        let lengths = PyArray1::from_vec(py, lengths);
        let arms = PyArray1::from_vec(py, arms);
        Ok(if poses.batch {
            (
                lengths.reshape([poses.count, m])?.into_any(),
                arms.reshape([poses.count, m, n])?.into_any(),
            )
        } else {
            (lengths.into_any(), arms.reshape([m, n])?.into_any())
        })
    }

    fn coordinate_names(&self) -> Vec<String> {
        self.inner
            .model
            .coordinates
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }
}

#[pymethods]
impl Model {
    /// Loads a scene: a folder with scene.rhai, or a .rhai file (its `import_osim` and mesh
    /// paths resolve against the scene's folder). Raises SceneError with file:line:column
    /// messages.
    #[staticmethod]
    fn from_scene(path: PathBuf) -> PyResult<Model> {
        let scene = load_scene(&path)?;
        let paths = path_model(&scene.model, &scene.file)?;
        Ok(Model {
            inner: Arc::new(Loaded {
                paths,
                model: scene.model,
                study: scene.study,
                file: scene.file,
                source: "scene",
                warnings: Vec::new(),
            }),
        })
    }

    /// Imports an OpenSim .osim model (OpenSim wrap mode, as `paleomech moment-arms` uses for
    /// .osim files). Raises ModelError naming the file, line and element. Elements that were
    /// not imported are listed in `warnings`.
    #[staticmethod]
    fn from_osim(path: PathBuf) -> PyResult<Model> {
        if !path.is_file() {
            return Err(ModelError::new_err(format!(
                "{} does not exist; give an OpenSim .osim file",
                path.display()
            )));
        }
        let report =
            paleomech_osim::import_osim(&path).map_err(|e| ModelError::new_err(e.to_string()))?;
        let warnings = report
            .warnings
            .iter()
            .filter(|w| w.kind == paleomech_osim::WarningKind::Unsupported)
            .map(|w| w.to_string())
            .collect();
        let mut model = report.model;
        model.wrap_mode = WrapMode::OpenSim;
        let paths = path_model(&model, &path)?;
        Ok(Model {
            inner: Arc::new(Loaded {
                paths,
                model,
                study: None,
                file: path,
                source: "osim",
                warnings,
            }),
        })
    }

    /// Imports an MJCF (MuJoCo XML) model (MuJoCo wrap mode, as the CLI uses for .xml files).
    /// Raises ModelError naming the file, line and column. What was not imported or changed is
    /// listed in `warnings`.
    #[staticmethod]
    fn from_mjcf(path: PathBuf) -> PyResult<Model> {
        if !path.is_file() {
            return Err(ModelError::new_err(format!(
                "{} does not exist; give an MJCF .xml file",
                path.display()
            )));
        }
        let imported =
            paleomech_mujoco::import_mjcf(&path).map_err(|e| ModelError::new_err(e.to_string()))?;
        let model = imported.model;
        let paths = path_model(&model, &path)?;
        Ok(Model {
            inner: Arc::new(Loaded {
                paths,
                model,
                study: None,
                file: path,
                source: "mjcf",
                warnings: imported.warnings,
            }),
        })
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.model.name.clone()
    }

    /// The file it was loaded from (the scene.rhai or the .osim).
    #[getter]
    fn file(&self) -> PathBuf {
        self.inner.file.clone()
    }

    /// "scene" or "osim".
    #[getter]
    fn source(&self) -> &'static str {
        self.inner.source
    }

    /// "opensim" (OpenSim 4.6's wrapping algorithms), "geodesic" (exact shortest paths) or
    /// "mujoco" (MuJoCo's side-site rule for sphere and cylinder wraps).
    #[getter]
    fn wrap_mode(&self) -> &'static str {
        match self.inner.model.wrap_mode {
            WrapMode::OpenSim => "opensim",
            WrapMode::Geodesic => "geodesic",
            WrapMode::MuJoCo => "mujoco",
        }
    }

    /// Coordinate names, in the order of every pose vector and moment-arm column.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.coordinate_names()
    }

    /// Muscle names, in the order of every length and moment-arm row.
    #[getter]
    fn muscles(&self) -> Vec<String> {
        self.inner
            .model
            .muscles
            .iter()
            .map(|m| m.name.clone())
            .collect()
    }

    /// Body names, in model order (ground first when the model has one).
    #[getter]
    fn bodies(&self) -> Vec<String> {
        self.inner
            .model
            .bodies
            .iter()
            .map(|b| b.name.clone())
            .collect()
    }

    /// Whether each coordinate is locked (its value should stay at its default).
    #[getter]
    fn locked(&self) -> Vec<bool> {
        self.inner
            .model
            .coordinates
            .iter()
            .map(|c| c.locked)
            .collect()
    }

    /// The default pose, shape (n_coords,), rad or m.
    #[getter]
    fn default_pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.model.default_coordinates())
    }

    /// Coordinate ranges, shape (n_coords, 2): [lower, upper], rad or m.
    #[getter]
    fn coordinate_ranges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self
            .inner
            .model
            .coordinates
            .iter()
            .flat_map(|c| c.range)
            .collect();
        let n = self.inner.model.coordinates.len();
        Ok(PyArray1::from_vec(py, flat).reshape([n, 2])?.into_any())
    }

    /// Total mass of the model's bodies, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.model.total_mass()
    }

    /// Elements of an .osim file that were not imported (empty for scenes).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }

    /// Whether the scene declares a maximal-load study (an .osim model never does).
    #[getter]
    fn has_study(&self) -> bool {
        self.inner.study.is_some()
    }

    /// MTU lengths, m: shape (n_muscles,) for one pose q of shape (n_coords,), or
    /// (n_poses, n_muscles) for a batch (n_poses, n_coords). A batch is evaluated in order with
    /// one wrap history, like the frames of a motion in `paleomech moment-arms`; with
    /// `parallel=True` every pose is evaluated on its own across rayon's threads (each from an
    /// empty history: a single pose's numbers, for any thread count).
    #[pyo3(signature = (q, *, parallel = false))]
    fn lengths<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.arrays(py, q, parallel)?.0)
    }

    /// Virtual-work moment arms r = −∂L/∂q (m; dimensionless about translational coordinates):
    /// shape (n_muscles, n_coords) for one pose, (n_poses, n_muscles, n_coords) for a batch.
    /// Exactly zero for coordinates outside the muscle's branch of the kinematic tree. Batches as
    /// in `lengths`.
    #[pyo3(signature = (q, *, parallel = false))]
    fn moment_arms<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.arrays(py, q, parallel)?.1)
    }

    /// Both `lengths(q)` and `moment_arms(q)` from one evaluation, as a tuple.
    #[pyo3(signature = (q, *, parallel = false))]
    fn lengths_and_moment_arms<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        parallel: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        self.arrays(py, q, parallel)
    }

    /// Reads an OpenSim .mot/.sto motion (degrees or radians per its header) or a CSV of
    /// coordinates: returns (time of shape (frames,), s; poses of shape (frames, n_coords), rad
    /// or m), coordinates the file lacks and locked coordinates at their defaults, exactly as
    /// `paleomech moment-arms --motion` poses them.
    fn read_motion<'py>(
        &self,
        py: Python<'py>,
        path: PathBuf,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let model = &self.inner.model;
        let motion = paleomech_osim::read_motion(&path, model)
            .map_err(|e| ModelError::new_err(e.to_string()))?;
        let poses = motion.poses_with_locks(model);
        let frames = poses.len();
        let flat: Vec<f64> = poses.into_iter().flatten().collect();
        Ok((
            PyArray1::from_vec(py, motion.time).into_any(),
            PyArray1::from_vec(py, flat)
                .reshape([frames, model.coordinates.len()])?
                .into_any(),
        ))
    }

    /// `n` poses uniform in the coordinate ranges (locked coordinates at their default), shape
    /// (n, n_coords): the same poses as the Rust benchmarks' `uniform_poses(model, n, seed)`.
    #[pyo3(signature = (n, seed = 0))]
    fn random_poses<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let poses = uniform_poses(&self.inner.model, n, seed);
        let flat: Vec<f64> = poses.into_iter().flatten().collect();
        Ok(PyArray1::from_vec(py, flat)
            .reshape([n, self.inner.model.coordinates.len()])?
            .into_any())
    }

    /// The maximal vertical GRF of the scene's study (the exact LP of `paleomech run`) for
    /// every combination, or only `posture` and/or `variant`: a list of the combination dicts of
    /// results.json (`max_vertical_grf_bw`, `weak_link`, `activations`, …). Raises StudyError
    /// for a model without a study and InputError for an unknown posture or variant.
    #[pyo3(signature = (posture = None, variant = None))]
    fn max_load<'py>(
        &self,
        py: Python<'py>,
        posture: Option<String>,
        variant: Option<String>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inner = &*self.inner;
        let spec = inner.study.as_ref().ok_or_else(|| {
            StudyError::new_err(format!(
                "{} declares no study (max_load_study); an .osim model never has one: write a \
                 scene that imports it and declares a study",
                inner.file.display()
            ))
        })?;
        let results = solve_combinations(py, &inner.model, spec, posture, variant)?;
        let all = results_to_python(py, &results)?;
        all.get_item("combinations")
    }

    fn __repr__(&self) -> String {
        let m = &self.inner.model;
        format!(
            "<paleomech.Model '{}' from {} ({}): {} bodies, {} coordinates, {} muscles>",
            m.name,
            self.inner.file.display(),
            self.inner.source,
            m.bodies.len(),
            m.coordinates.len(),
            m.muscles.len()
        )
    }
}
