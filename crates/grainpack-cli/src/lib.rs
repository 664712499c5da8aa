//! The `grainpack` command line: dense random particle packings for DEM, from a scenario file.
//!
//! ```text
//! grainpack run SCENARIO.toml --out DIR [--set key=value ...]
//! grainpack run --out DIR                 # the built-in default scenario
//! grainpack report DIR [--out PICS]       # pictures of a finished run
//! grainpack default-scenario              # print the built-in default
//! ```
//! Exit codes: 0 success, 1 failure while running, 2 bad input (nothing was packed),
//! 130 interrupted (partial results written, `metrics.json` has `"partial": true`).

use clap::{Parser, Subcommand};
use grainpack_core::progress::{CancelFlag, Progress};
use grainpack_io::report::write_report;
use grainpack_io::run::{run_to_dir, DEFAULT_SCENARIO};
use grainpack_io::scenario::{load_scenario, parse_scenario};
use grainpack_io::GrainpackError;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

#[derive(Parser)]
#[command(name = "grainpack", version, about = "Dense random disk and sphere packings for DEM, from a scenario file")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Pack a scenario and write particles.csv, metrics.json and the requested formats.
    Run {
        /// Scenario file (TOML). Without it, the built-in default scenario runs.
        scenario: Option<PathBuf>,
        /// Output folder.
        #[arg(long, short, default_value = "out")]
        out: PathBuf,
        /// Override a scenario key: `--set method.variant=AF16`, `--set seed=7`,
        /// `--set 'output.formats=["csv","vtk"]'` (value read as TOML, else as a string).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// No progress bar or summary.
        #[arg(long, short)]
        quiet: bool,
        /// Refuse (exit code 2) a scenario expected to pack more than N particles.
        #[arg(long, value_name = "N")]
        max_particles: Option<u64>,
        /// A tiled scenario (`[parallel]`): pack its tiles on this Dask scheduler
        /// (`tcp://host:8786`; implies engine = "dask").
        #[arg(long, value_name = "ADDRESS")]
        scheduler: Option<String>,
        /// A tiled scenario: threads (local engine) or LocalCluster worker processes.
        #[arg(long, value_name = "N")]
        workers: Option<usize>,
    },
    /// Pictures of a finished run: packing.png (2D) or slice.png (3D), psd.png (size
    /// distribution over the target) and rose.png (contact orientations).
    Report {
        /// The run's output folder (with particles.csv and metrics.json).
        dir: PathBuf,
        /// Where to write the pictures (default: DIR).
        #[arg(long, short)]
        out: Option<PathBuf>,
        /// Do not list the files written.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Print the built-in default scenario.
    DefaultScenario,
}

mod tiles;

/// The command line's settings of a tiled run.
pub(crate) struct Tiled {
    scheduler: Option<String>,
    workers: Option<usize>,
}

struct Bar {
    bar: Option<ProgressBar>,
    cancel: Arc<CancelFlag>,
}

impl Progress for Bar {
    fn update(&self, phase: &str, done: u64, expected: u64) {
        if let Some(b) = &self.bar {
            b.set_length(expected.max(done));
            b.set_position(done);
            b.set_message(phase.to_string());
        }
    }
    fn cancelled(&self) -> bool {
        self.cancel.is_cancelled()
    }
}

/// A second SIGINT/SIGTERM this soon after the first is taken for the same request.
const SECOND_SIGNAL_GRACE: std::time::Duration = std::time::Duration::from_secs(2);

fn run(
    scenario: Option<&Path>,
    out: &Path,
    set: &[String],
    quiet: bool,
    max_particles: Option<u64>,
    tiled: &Tiled,
) -> Result<ExitCode, GrainpackError> {
    let scen = match scenario {
        Some(p) => load_scenario(p, set)?,
        None => parse_scenario(DEFAULT_SCENARIO, None, Path::new("."), set)?,
    };
    if scen.parallel.is_none() && (tiled.scheduler.is_some() || tiled.workers.is_some()) {
        return Err(GrainpackError::unsupported(
            &scen.display_file(),
            "parallel",
            "--scheduler and --workers apply to tiled scenarios: add a [parallel] table".into(),
        ));
    }
    if max_particles.is_some() {
        grainpack_io::estimate::check_resources(&scen, max_particles)?;
    }
    let cancel = Arc::new(CancelFlag::default());
    {
        let c = cancel.clone();
        // SIGINT and SIGTERM stop the packer at a consistent state; a second signal kills,
        // unless it comes within SECOND_SIGNAL_GRACE of the first: one Ctrl-C or `timeout`
        // often reaches the process twice (once directly, once through its process group)
        let first: std::sync::Mutex<Option<std::time::Instant>> = std::sync::Mutex::new(None);
        let _ = ctrlc::set_handler(move || {
            let mut at = first.lock().unwrap_or_else(|e| e.into_inner());
            match *at {
                Some(t) if t.elapsed() >= SECOND_SIGNAL_GRACE => std::process::exit(130),
                Some(_) => {}
                None => *at = Some(std::time::Instant::now()),
            }
            c.cancel();
        });
    }
    let bar = if !quiet && std::io::stderr().is_terminal() {
        let b = ProgressBar::new(1);
        b.set_style(
            ProgressStyle::with_template("{spinner} {msg:>10} [{bar:40}] {pos}/{len} particles ({per_sec}, {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        Some(b)
    } else {
        None
    };
    let progress = Bar { bar, cancel };
    if scen.parallel.is_some() {
        let r = tiles::run_tiled(&scen, scenario, set, out, tiled, &progress);
        if let Some(b) = &progress.bar {
            b.finish_and_clear();
        }
        return tiles::report(&scen, r?, quiet);
    }
    let result = run_to_dir(&scen, out, &progress);
    if let Some(b) = &progress.bar {
        b.finish_and_clear();
    }
    let finished = result?;
    let output = &finished.output;
    if let Some(mesh) = output.metrics.mesh.as_ref().filter(|m| !m.defects.is_empty()) {
        // one line, whether quiet or not: the packing is not of the mesh as written
        eprintln!("grainpack: warning: {}: domain.file: {}", scen.display_file(), mesh.defects.join("; "));
    }
    if !quiet {
        let m = &output.metrics;
        eprintln!(
            "{}: {} particles, density {:.4}, coordination {:.3}, {:.2} s{}",
            scen.name,
            m.n,
            m.density,
            m.coordination,
            m.time_s.total,
            if output.partial { " (interrupted: partial)" } else { "" }
        );
        for w in &finished.written {
            eprintln!("  wrote {}", w.display());
        }
    }
    Ok(if output.partial { ExitCode::from(130) } else { ExitCode::SUCCESS })
}

/// Run the command line `args` (the first item is the program name) and return the exit
/// code. The `grainpack` binary calls this; libraries run scenarios through
/// [`grainpack_io::run`] instead (no command-line dependencies).
pub fn main_with_args<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match cli.command {
        Command::DefaultScenario => {
            print!("{DEFAULT_SCENARIO}");
            ExitCode::SUCCESS
        }
        Command::Run { scenario, out, set, quiet, max_particles, scheduler, workers } => {
            let tiled = Tiled { scheduler, workers };
            finish(run(scenario.as_deref(), &out, &set, quiet, max_particles, &tiled))
        }
        Command::Report { dir, out, quiet } => finish(write_report(&dir, out.as_deref()).map(|written| {
            if !quiet {
                for w in &written {
                    eprintln!("  wrote {}", w.display());
                }
            }
            ExitCode::SUCCESS
        })),
    }
}

/// The exit code of a command's result; errors are printed (2 for bad input, else 1).
fn finish(result: Result<ExitCode, GrainpackError>) -> ExitCode {
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("grainpack: error: {e}");
            if e.is_input_error() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
