//! `grainpack run` on a tiled scenario: the local engine in this process, or the Dask
//! engine through the `grainpack` Python package (`python -m grainpack.tiles`).

use super::Tiled;
use grainpack_core::progress::Progress;
use grainpack_io::run::tiles::run_tiled_local;
use grainpack_io::scenario::{Engine, Scenario};
use grainpack_io::GrainpackError;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// The Python interpreter that runs the Dask engine: `GRAINPACK_PYTHON`, else `python3`.
fn python() -> String {
    std::env::var("GRAINPACK_PYTHON").unwrap_or_else(|_| "python3".to_string())
}

/// Pack the tiles of `scen` into `out`; returns the paths written.
pub(crate) fn run_tiled(
    scen: &Scenario,
    file: Option<&Path>,
    set: &[String],
    out: &Path,
    tiled: &Tiled,
    progress: &dyn Progress,
) -> Result<Vec<PathBuf>, GrainpackError> {
    let par = scen.parallel.as_ref().expect("a tiled scenario");
    let dask = tiled.scheduler.is_some() || par.engine == Engine::Dask;
    if !dask {
        return run_tiled_local(scen, out, tiled.workers, progress);
    }
    let name = scen.display_file();
    // refuse what the engine would refuse (tiles too narrow, ...) before starting Python
    grainpack_io::run::tiles::TilePlan::of(scen)?;
    let Some(file) = file else {
        return Err(GrainpackError::unsupported(
            &name,
            "parallel.engine",
            "the Dask engine runs a scenario file (the built-in default is not tiled)".into(),
        ));
    };
    let mut cmd = Command::new(python());
    cmd.env("GRAINPACK_PARENT_PID", std::process::id().to_string());
    cmd.args(["-m", "grainpack.tiles"]).arg(file).arg("--out").arg(out);
    for s in set {
        cmd.arg("--set").arg(s);
    }
    if let Some(a) = &tiled.scheduler {
        cmd.arg("--scheduler").arg(a);
    }
    if let Some(w) = tiled.workers {
        cmd.arg("--workers").arg(w.to_string());
    }
    let status = cmd.status().map_err(|e| {
        GrainpackError::unsupported(
            &name,
            "parallel.engine",
            format!(
                "engine = \"dask\" runs through Python ({}: {e}); install the grainpack package with \
                 dask.distributed, set GRAINPACK_PYTHON, or use engine = \"local\"",
                python()
            ),
        )
    })?;
    match status.code() {
        Some(0) => Ok(vec![out.join("particles.parquet"), out.join("metrics.json")]),
        Some(130) => Err(GrainpackError::Interrupted),
        Some(2) => Err(GrainpackError::unsupported(
            &name,
            "parallel.engine",
            "the Dask engine refused the scenario (its message is above)".into(),
        )),
        _ => Err(GrainpackError::io(
            out,
            std::io::Error::other(format!("the Dask engine ({}) failed: {status}", python())),
        )),
    }
}

/// The summary line of a finished tiled run.
pub(crate) fn report(scen: &Scenario, written: Vec<PathBuf>, quiet: bool) -> Result<ExitCode, GrainpackError> {
    if !quiet {
        let metrics = written.iter().find(|p| p.ends_with("metrics.json"));
        let m: serde_json::Value = metrics
            .and_then(|p| std::fs::read_to_string(p).ok())
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        eprintln!(
            "{}: {} particles in {} tiles, density {:.4}, coordination {:.3}",
            scen.name,
            m["n"],
            m["tiles"]["count"],
            m["density"].as_f64().unwrap_or(f64::NAN),
            m["coordination"].as_f64().unwrap_or(f64::NAN)
        );
        for w in &written {
            eprintln!("  wrote {}", w.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
