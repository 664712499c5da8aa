//! Tiled runs from Python: the plan, one tile as a task, and the merge. The Dask engine
//! (`grainpack.tiles`) schedules these; each runs with the GIL released.

use super::{base_dir_or_cwd, errors, source_of};
use grainpack_io::run::tiles::{merge_tiles as merge_run, pack_one_tile, run_tiled_local, TilePlan};
use grainpack_io::scenario::Engine;
use grainpack_io::scenario::Scenario;
use grainpack_io::GrainpackError as RustError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Run `f` on the scenario with the GIL released, errors mapped once.
fn detached<T: Send>(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    overrides: Option<Vec<String>>,
    base_dir: Option<PathBuf>,
    f: impl FnOnce(&Scenario) -> Result<T, RustError> + Send,
) -> PyResult<T> {
    let source = source_of(py, scenario)?;
    let overrides = overrides.unwrap_or_default();
    let base_dir = base_dir_or_cwd(base_dir);
    match py.detach(|| errors::catch_panic(|| source.load(&overrides, &base_dir).and_then(|s| f(&s)))) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(errors::to_pyerr(py, e)),
        Err(panic) => Err(errors::internal(py, &panic)),
    }
}

/// The tiles of a scenario with `[parallel]`: a dict with `phases` (lists of tile
/// indices, in packing order), `earlier` (each tile's neighbours of earlier phases, all
/// it waits for), `tiles` (per axis), `engine`, `scheduler` and `workers`.
#[pyfunction]
#[pyo3(signature = (scenario=None, overrides=None, *, base_dir=None))]
pub fn tile_plan<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    overrides: Option<Vec<String>>,
    base_dir: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let (plan, par) = detached(py, scenario, overrides, base_dir, |s| Ok((TilePlan::of(s)?, s.parallel.clone())))?;
    let d = PyDict::new(py);
    d.set_item("phases", plan.phases.clone())?;
    d.set_item("earlier", plan.earlier.clone())?;
    d.set_item("tiles", plan.tiles.clone())?;
    d.set_item("engine", par.as_ref().map(|p| p.engine.name()))?;
    d.set_item("scheduler", par.as_ref().and_then(|p| p.scheduler.clone()))?;
    d.set_item("workers", par.as_ref().and_then(|p| p.workers))?;
    Ok(d)
}

/// Pack tile `tile` into run folder `out` (its earlier neighbours packed there); returns
/// its particle count, or None when interrupted.
#[pyfunction]
#[pyo3(signature = (scenario, out, tile, overrides=None, *, base_dir=None))]
pub fn pack_tile(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    out: PathBuf,
    tile: usize,
    overrides: Option<Vec<String>>,
    base_dir: Option<PathBuf>,
) -> PyResult<Option<usize>> {
    detached(py, scenario, overrides, base_dir, |s| {
        Ok(pack_one_tile(s, &out, tile, &grainpack_core::progress::NoProgress)?.map(|t| t.n))
    })
}

/// Merge the tiles packed in `out` by the Dask engine into `metrics.json` (and
/// `particles.csv` if asked); returns the paths written.
#[pyfunction]
#[pyo3(signature = (scenario, out, overrides=None, *, base_dir=None, workers=None))]
pub fn merge_tiles(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    out: PathBuf,
    overrides: Option<Vec<String>>,
    base_dir: Option<PathBuf>,
    workers: Option<usize>,
) -> PyResult<Vec<PathBuf>> {
    detached(py, scenario, overrides, base_dir, |s| merge_run(s, &out, workers, Engine::Dask))
}

/// The local engine (threads of this process) on a tiled scenario; returns the paths.
#[pyfunction]
#[pyo3(signature = (scenario, out, overrides=None, *, base_dir=None, workers=None))]
pub fn run_tiles_local(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    out: PathBuf,
    overrides: Option<Vec<String>>,
    base_dir: Option<PathBuf>,
    workers: Option<usize>,
) -> PyResult<Vec<PathBuf>> {
    detached(py, scenario, overrides, base_dir, |s| {
        run_tiled_local(s, &out, workers, &grainpack_core::progress::NoProgress)
    })
}
