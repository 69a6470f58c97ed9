//! `paleomech._native`: the Rust extension behind `import paleomech`.
//!
//! A thin shell over the engine and the plugins, like the CLI: [`model::Model`] wraps a loaded
//! scene or OpenSim model and its [`PathModel`](paleomech_engine::paths::PathModel) (lengths and
//! moment arms as NumPy arrays, the GIL released while Rust works); [`study`] runs the scene's
//! maximal-load study and the sweep, handing back the same JSON the CLI writes. The Python
//! package `paleomech` (python/paleomech/) re-exports these and adds the pandas helpers.
//!
//! Errors become Python exceptions whose message is the CLI's (file, line, entity): scene
//! problems [`SceneError`], OpenSim import and motion problems [`ModelError`], bad arguments
//! (shapes, non-finite numbers, unknown names) [`InputError`], study failures [`StudyError`]; all
//! derive from [`PaleomechError`].

mod model;
mod study;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _native,
    PaleomechError,
    PyException,
    "Base class of every Paleomech error."
);
create_exception!(
    _native,
    SceneError,
    PaleomechError,
    "A scene script that could not be loaded; the message lists file:line:column: problem."
);
create_exception!(
    _native,
    ModelError,
    PaleomechError,
    "An OpenSim model or motion file that could not be read; the message names file, line and element."
);
create_exception!(
    _native,
    InputError,
    PyValueError,
    "A bad argument: wrong array shape, a non-finite number, an unknown name."
);
create_exception!(
    _native,
    StudyError,
    PaleomechError,
    "A study or sweep that could not be run (no study declared, solver failure, …)."
);

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PaleomechError", py.get_type::<PaleomechError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("StudyError", py.get_type::<StudyError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(study::run_study, m)?)?;
    m.add_function(wrap_pyfunction!(study::sweep, m)?)?;
    Ok(())
}
