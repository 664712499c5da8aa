//! grainpack's Python exceptions and the one place a [`GrainpackError`] becomes one.
//!
//! ```text
//! Exception
//! └── GrainpackError
//!     ├── ScenarioError(GrainpackError, ValueError)     bad input, nothing was packed
//!     ├── PackingError(GrainpackError, RuntimeError)    a failure while running or writing
//!     └── PackingInterrupted(GrainpackError)            stopped early (Ctrl-C); `.packing`
//!                                                        holds the partial result
//! ```
//!
//! `create_exception!` gives a class a single base, so the three subclasses are made at
//! module initialisation by calling `type(name, bases, namespace)`, which is what a
//! `class` statement does; they are cached per process.

use grainpack_core::CoreError;
use grainpack_io::scenario::ScenarioError as ScenarioProblems;
use grainpack_io::GrainpackError as RustError;
use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyTuple, PyType};

pyo3::create_exception!(grainpack, GrainpackError, PyException, "Base class of every error grainpack raises.");

static SCENARIO_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static PACKING_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static PACKING_INTERRUPTED: PyOnceLock<Py<PyType>> = PyOnceLock::new();

const SCENARIO_DOC: &str = "The scenario is invalid (unknown key or type, a value out of range, a missing \
file, ...); nothing was packed.\n\nAlso a ValueError. ``str(err)`` has one line per problem, \
``FILE: KEY: MESSAGE``; ``err.problems`` lists them as ``(file, key, message)`` tuples \
(``key`` is the dotted scenario key, e.g. ``'radii.min'``, or ``''``).";
const PACKING_DOC: &str = "Packing or writing the results failed although the scenario was valid \
(for example an output folder that cannot be written). Also a RuntimeError.";
const INTERRUPTED_DOC: &str = "The packing was interrupted (Ctrl-C) and stopped at a consistent state. \
``err.packing`` is the partial :class:`Packing` (``partial`` is True), or None.";

/// `type(name, bases, {"__module__": "grainpack", "__doc__": doc})`.
fn make_class(py: Python<'_>, name: &str, bases: Bound<'_, PyTuple>, doc: &str) -> PyResult<Py<PyType>> {
    let ns = PyDict::new(py);
    ns.set_item("__module__", "grainpack")?;
    ns.set_item("__doc__", doc)?;
    let class = py.get_type::<PyType>().call1((name, bases, ns))?;
    Ok(class.cast_into::<PyType>()?.unbind())
}

/// `ScenarioError`, created on first use.
pub fn scenario_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    SCENARIO_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(py, [py.get_type::<GrainpackError>(), py.get_type::<PyValueError>()])?;
            make_class(py, "ScenarioError", bases, SCENARIO_DOC)
        })
        .map(|t| t.bind(py))
}

/// `PackingError`, created on first use.
pub fn packing_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    PACKING_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(py, [py.get_type::<GrainpackError>(), py.get_type::<PyRuntimeError>()])?;
            make_class(py, "PackingError", bases, PACKING_DOC)
        })
        .map(|t| t.bind(py))
}

/// `PackingInterrupted`, created on first use.
pub fn packing_interrupted(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    PACKING_INTERRUPTED
        .get_or_try_init(py, || {
            let bases = PyTuple::new(py, [py.get_type::<GrainpackError>()])?;
            make_class(py, "PackingInterrupted", bases, INTERRUPTED_DOC)
        })
        .map(|t| t.bind(py))
}

/// The `(file, key, message)` problems of an input error.
fn problems_of(err: &RustError) -> Vec<(String, String, String)> {
    match err {
        RustError::Scenario(s) => {
            s.problems().iter().map(|p| (p.file.clone(), p.key.clone(), p.message.clone())).collect()
        }
        RustError::Unsupported { file, key, message }
        | RustError::InputData { file, key, message }
        | RustError::Resources { file, key, message } => vec![(file.clone(), key.clone(), message.clone())],
        RustError::Core { file, source: CoreError::InvalidParameter { key, message } } => {
            vec![(file.clone(), key.clone(), message.clone())]
        }
        RustError::Core { file, source } => vec![(file.clone(), String::new(), source.to_string())],
        _ => Vec::new(),
    }
}

/// An instance of `class` with `message`.
fn instance<'py>(class: &Bound<'py, PyType>, message: String) -> PyResult<Bound<'py, PyAny>> {
    class.call1((message,))
}

/// THE mapping of grainpack's Rust errors to Python exceptions:
/// input errors ([`RustError::is_input_error`]) become `ScenarioError` (with
/// `.problems`), an interruption `PackingInterrupted` (with `.packing = None`; the
/// caller that has a partial packing uses [`interrupted`]), anything else `PackingError`.
pub fn to_pyerr(py: Python<'_>, err: RustError) -> PyErr {
    let built = (|| -> PyResult<PyErr> {
        let message = err.to_string();
        if matches!(err, RustError::Interrupted | RustError::Core { source: CoreError::Interrupted, .. }) {
            let e = instance(packing_interrupted(py)?, message)?;
            e.setattr("packing", py.None())?;
            return Ok(PyErr::from_value(e));
        }
        if err.is_input_error() {
            let e = instance(scenario_error(py)?, message)?;
            let problems = PyList::empty(py);
            for (file, key, msg) in problems_of(&err) {
                problems.append((file, key, msg))?;
            }
            e.setattr("problems", problems)?;
            return Ok(PyErr::from_value(e));
        }
        Ok(PyErr::from_value(instance(packing_error(py)?, message)?))
    })();
    built.unwrap_or_else(|e| e)
}

/// A scenario problem found on the Python side (a dict value with no TOML equivalent),
/// raised through [`to_pyerr`] like any other.
pub fn input_problem(py: Python<'_>, key: &str, message: String) -> PyErr {
    to_pyerr(py, RustError::Scenario(ScenarioProblems::single("<inline>", key, message)))
}

/// Runs `f`, turning a panic into its message (for [`internal`]).
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        if let Some(s) = payload.downcast_ref::<&str>() {
            (*s).to_string()
        } else if let Some(s) = payload.downcast_ref::<String>() {
            s.clone()
        } else {
            "unknown panic".to_string()
        }
    })
}

/// A panic inside grainpack (a bug) as a `PackingError`, so that `except Exception`
/// and `except grainpack.GrainpackError` see it (pyo3's `PanicException` is a
/// `BaseException`).
pub fn internal(py: Python<'_>, panic: &str) -> PyErr {
    let message = format!("internal error in grainpack (please report it): {panic}");
    match packing_error(py).and_then(|c| instance(c, message)) {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}

/// `PackingInterrupted` carrying the partial packing, caused by `cause` (the
/// `KeyboardInterrupt` that stopped the run).
pub fn interrupted(py: Python<'_>, packing: Bound<'_, PyAny>, n: usize, cause: PyErr) -> PyErr {
    let built = (|| -> PyResult<PyErr> {
        let msg = format!("interrupted: the packing stopped after {n} particles; the partial result is in `.packing`");
        let e = instance(packing_interrupted(py)?, msg)?;
        e.setattr("packing", packing)?;
        let err = PyErr::from_value(e);
        err.set_cause(py, Some(cause));
        Ok(err)
    })();
    built.unwrap_or_else(|e| e)
}
