//! `grainpack._grainpack`: the compiled part of the `grainpack` Python package.
//!
//! Everything goes through the same scenario reader and runner as the command line
//! (`grainpack_io::runner`), so a scenario packed from Python and with `grainpack run`
//! gives the same particles, bit for bit. The friendly Python API (`grainpack.pack` with
//! keyword overrides and a progress bar, `grainpack.measure`) and the Python `grainpack`
//! command (`grainpack.cli`) are in `python/grainpack/`; they call the functions here,
//! never the Rust command line crate.

mod arrays;
mod convert;
mod errors;
mod imported;
mod packing;
mod tiles;
mod watch;

use grainpack_io::estimate::check_resources;
use grainpack_io::run::{run_scenario, DEFAULT_SCENARIO as DEFAULT_TEXT};
use grainpack_io::scenario::{load_scenario, parse_scenario, scenario_from_table};
use grainpack_io::GrainpackError as RustError;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyMapping, PyString};
use std::path::PathBuf;
use toml::Table;

pub use errors::GrainpackError;
pub use packing::Packing;

/// Where a scenario comes from.
enum Source {
    Default,
    File(PathBuf),
    Table(Table),
}

/// Read the scenario argument (under the GIL).
fn source_of(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Source> {
    let Some(obj) = scenario.filter(|o| !o.is_none()) else { return Ok(Source::Default) };
    if let Ok(map) = obj.cast::<PyMapping>() {
        return convert::mapping_to_table(map, "")
            .map(Source::Table)
            .map_err(|(key, msg)| errors::input_problem(py, &key, msg));
    }
    if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__")? {
        if let Ok(p) = obj.extract::<PathBuf>() {
            return Ok(Source::File(p));
        }
    }
    let type_name = obj.get_type().name()?.to_string();
    Err(PyTypeError::new_err(format!(
        "scenario must be a path to a TOML file (str or os.PathLike), a dict, or None for the \
         built-in default, not {type_name}"
    )))
}

impl Source {
    /// The scenario it names, with `overrides`; a table's relative paths resolve against
    /// `base_dir`.
    fn load(
        self,
        overrides: &[String],
        base_dir: &std::path::Path,
    ) -> Result<grainpack_io::scenario::Scenario, RustError> {
        Ok(match self {
            Source::Default => parse_scenario(DEFAULT_TEXT, None, base_dir, overrides)?,
            Source::File(path) => load_scenario(&path, overrides)?,
            Source::Table(table) => scenario_from_table(table, None, base_dir, overrides)?,
        })
    }
}

/// The `base_dir` argument: the folder given, or the current one.
fn base_dir_or_cwd(base_dir: Option<PathBuf>) -> PathBuf {
    base_dir.unwrap_or_else(|| std::env::current_dir().unwrap_or_else(|_| PathBuf::from(".")))
}

/// Pack a scenario: the compiled core of :func:`grainpack.pack`.
///
/// `scenario` is a path (str / os.PathLike) to a TOML file, a dict with the same
/// structure, or None for the built-in default; `overrides` are ``KEY=VALUE`` strings
/// as for ``grainpack run --set``; relative paths in a dict scenario are resolved against
/// `base_dir` (default: the current folder). `progress` is None or a callable
/// ``progress(done, total, phase)``; `max_particles` refuses a scenario expected to pack
/// more particles (``grainpack run --max-particles``). The scenario is read and packed
/// with the GIL released.
#[pyfunction]
#[pyo3(signature = (scenario=None, overrides=None, *, base_dir=None, progress=None, max_particles=None))]
fn pack(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    overrides: Option<Vec<String>>,
    base_dir: Option<PathBuf>,
    progress: Option<Bound<'_, PyAny>>,
    max_particles: Option<u64>,
) -> PyResult<Packing> {
    let source = source_of(py, scenario)?;
    let overrides = overrides.unwrap_or_default();
    let base_dir = base_dir_or_cwd(base_dir);
    let watch = watch::RunWatch::new(progress_callback(progress)?);
    let result = py.detach(|| {
        // A panic is a bug in grainpack; it must not take the interpreter down with it,
        // and the packer's state is local to this call, so nothing is left half-changed.
        errors::catch_panic(|| -> Result<_, RustError> {
            let sc = source.load(&overrides, &base_dir)?;
            if max_particles.is_some() {
                check_resources(&sc, max_particles)?;
            }
            let out = run_scenario(&sc, &watch)?;
            Ok((sc, out))
        })
    });
    let raised = watch.take_raised();
    match (result, raised) {
        (Ok(Ok((sc, out))), None) => Packing::new(py, sc, out),
        (Ok(Ok((sc, out))), Some(cause)) => {
            let n = out.radii.len();
            let partial = Bound::new(py, Packing::new(py, sc, out)?)?;
            Err(errors::interrupted(py, partial.into_any(), n, cause))
        }
        // A signal handler raised (KeyboardInterrupt) and the run failed on its way out:
        // the signal is what the user is waiting for.
        (Ok(Err(_)) | Err(_), Some(cause)) => Err(cause),
        (Ok(Err(e)), None) => Err(errors::to_pyerr(py, e)),
        (Err(message), None) => Err(errors::internal(py, &message)),
    }
}

/// The `progress` argument: None, or a callable (anything else is a `TypeError`).
fn progress_callback(progress: Option<Bound<'_, PyAny>>) -> PyResult<Option<Py<PyAny>>> {
    match progress.filter(|p| !p.is_none()) {
        None => Ok(None),
        Some(p) if p.is_callable() => Ok(Some(p.unbind())),
        Some(p) => {
            let type_name = p.get_type().name()?.to_string();
            Err(PyTypeError::new_err(format!(
                "progress must be a callable progress(done, total, phase), True or None, not {type_name}"
            )))
        }
    }
}

/// The pictures of a finished run folder (``grainpack report DIR``): ``packing.png``
/// (2D) or ``slice.png`` (3D), ``psd.png`` and ``rose.png``, written into `out` (default
/// `run_dir`); returns the paths.
#[pyfunction]
#[pyo3(signature = (run_dir, out = None))]
fn report(py: Python<'_>, run_dir: PathBuf, out: Option<PathBuf>) -> PyResult<Vec<PathBuf>> {
    match py.detach(|| errors::catch_panic(|| grainpack_io::report::write_report(&run_dir, out.as_deref()))) {
        Ok(Ok(paths)) => Ok(paths),
        Ok(Err(e)) => Err(errors::to_pyerr(py, e)),
        Err(panic) => Err(errors::internal(py, &panic)),
    }
}

/// The compiled part of grainpack: dense random disk and sphere packings for DEM.
#[pymodule]
mod _grainpack {
    use super::*;

    #[pymodule_export]
    use super::tiles::{merge_tiles, pack_tile, run_tiles_local, tile_plan};
    #[pymodule_export]
    use super::{pack, report, GrainpackError, Packing};

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        let py = m.py();
        m.add("ScenarioError", errors::scenario_error(py)?)?;
        m.add("PackingError", errors::packing_error(py)?)?;
        m.add("PackingInterrupted", errors::packing_interrupted(py)?)?;
        m.add("DEFAULT_SCENARIO", DEFAULT_TEXT)?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}
