//! The scenario runner: build the container, the size distribution and the packer from a
//! [`Scenario`], run it, measure it, and write what `[output] formats` asks. The CLI and
//! the Python API both go through here, so they produce the same packing for the same
//! scenario and seed.
//!
//! * [`run_scenario`]: pack and measure (nothing written), with progress and cancellation
//!   through a [`Progress`];
//! * [`write_outputs`]: write a finished (or interrupted) run, each file atomically;
//! * [`run_to_dir`]: both, the library entry of the CLI and of Python;
//! * [`domains`]: containers from a scenario; [`advancing_front`] and [`xprotosphere`]:
//!   each algorithm's glue.
//!
//! ```no_run
//! use grainpack_core::progress::CancelFlag;
//! use grainpack_io::run::{run_to_dir, CallbackProgress};
//! use grainpack_io::scenario::load_scenario;
//! use std::path::Path;
//! use std::sync::Arc;
//!
//! let scenario = load_scenario(Path::new("examples/box-2d.toml"), &[]).unwrap();
//! let cancel = Arc::new(CancelFlag::default()); // cancel() from elsewhere: a partial result is written
//! let progress = CallbackProgress::new(|phase: &str, done: u64, expected: u64| eprintln!("{phase} {done}/{expected}"), cancel);
//! let run = run_to_dir(&scenario, Path::new("out"), &progress).unwrap();
//! println!("{} particles, partial: {}, wrote {:?}", run.output.metrics.n, run.output.partial, run.written);
//! ```

pub mod advancing_front;
pub mod advancing_front3d;
pub mod domains;
mod outputs;
mod target;
pub mod tiles;
pub mod xprotosphere;

pub use domains::{build_domain_2d, build_domain_3d, build_polygon_domain, Built3, LOCAL_FRAME_RADII};
pub use outputs::write_outputs;

use crate::error::GrainpackError;
use crate::metrics::{measure_with_contacts, Container, Metrics};
use crate::scenario::{DomainSpec, MethodSpec, Scenario};
use crate::writers::PackingView;
use grainpack_core::progress::{CancelFlag, Progress};
use grainpack_core::psd::Psd;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The built-in default scenario (`grainpack run` without a file): the Bagi (2005) box,
/// uniform radii 0.06-0.42, AFMesh.
pub const DEFAULT_SCENARIO: &str = r#"# grainpack's built-in default: the Bagi (2005) benchmark box with AFMesh
name = "default-bagi2005"
dimension = 2
seed = 1

[domain]
type = "box"
min = [0.0, 0.0]
max = [100.0, 100.0]

[radii]
type = "uniform"
min = 0.06
max = 0.42

[method]
algorithm = "advancing-front"
variant = "AFMesh"

[output]
formats = ["csv", "json", "vtk"]
"#;

/// A finished (or interrupted) run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Spatial dimension (2 or 3).
    pub dimension: u8,
    /// Centres, `z = 0` in 2D.
    pub centers: Vec<[f64; 3]>,
    pub radii: Vec<f64>,
    /// Contacts at the scenario's contact threshold, `i < j`, sorted.
    pub contacts: Vec<(u32, u32)>,
    /// Contacts per particle.
    pub coordination: Vec<u32>,
    /// 2D: the void polygons of the contact mesh as vertex loops.
    pub polygons: Option<Vec<Vec<u32>>>,
    /// Connected component of each particle, when the container has several.
    pub component: Option<Vec<u32>>,
    /// Bounding box of the container.
    pub bounds: ([f64; 3], [f64; 3]),
    /// Everything `metrics.json` holds (its `scenario` key aside).
    pub metrics: Metrics,
    /// True when the run was interrupted before the packer finished.
    pub partial: bool,
}

impl RunOutput {
    /// A view for the writers.
    pub fn view(&self) -> PackingView<'_> {
        PackingView {
            dimension: self.dimension,
            centers: &self.centers,
            radii: &self.radii,
            contacts: &self.contacts,
            coordination: &self.coordination,
            component: self.component.as_deref(),
            polygons: self.polygons.as_deref(),
            density: 2500.0,
            bounds: self.bounds,
            periodic: self.metrics.domain.kind == "periodic",
        }
    }

    /// Particles that came from elsewhere as a run's output, measured with
    /// [`crate::metrics::measure`] (see there for the parameters), so that the writers and
    /// pictures work on them. The bounds are the box's for a box container, else those of
    /// the particles.
    ///
    /// ```
    /// use grainpack_io::metrics::Container;
    /// use grainpack_io::run::RunOutput;
    /// let out = RunOutput::from_particles(3, vec![[0.0; 3], [0.0, 0.0, 2.0]], vec![1.0, 1.0], Container::Measure(64.0), None, 0.05).unwrap();
    /// assert_eq!((out.contacts.clone(), out.coordination.clone()), (vec![(0, 1)], vec![1, 1]));
    /// assert_eq!(out.bounds, ([-1.0, -1.0, -1.0], [1.0, 1.0, 3.0]));
    /// assert_eq!(out.metrics.fabric_eigenvalues.len(), 3);
    /// ```
    pub fn from_particles(
        dimension: u8,
        centers: Vec<[f64; 3]>,
        radii: Vec<f64>,
        container: Container<'_>,
        target: Option<&Psd>,
        contact_tolerance: f64,
    ) -> Result<RunOutput, GrainpackError> {
        let m = measure_with_contacts(dimension, &centers, &radii, container, target, contact_tolerance)?;
        let bounds = match container {
            Container::Domain { spec: DomainSpec::Box { min, max } | DomainSpec::Periodic { min, max }, .. } => {
                let at = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(0.0);
                ([at(min, 0), at(min, 1), at(min, 2)], [at(max, 0), at(max, 1), at(max, 2)])
            }
            _ => particle_bounds(dimension, &centers, &radii),
        };
        Ok(RunOutput {
            dimension,
            centers,
            radii,
            contacts: m.contacts,
            coordination: m.coordination,
            polygons: None,
            component: None,
            bounds,
            metrics: m.metrics,
            partial: false,
        })
    }
}

/// The box around the particles (`z = 0` in 2D).
fn particle_bounds(dimension: u8, centers: &[[f64; 3]], radii: &[f64]) -> ([f64; 3], [f64; 3]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for (c, r) in centers.iter().zip(radii) {
        for a in 0..3 {
            lo[a] = lo[a].min(c[a] - r);
            hi[a] = hi[a].max(c[a] + r);
        }
    }
    if centers.is_empty() {
        (lo, hi) = ([0.0; 3], [0.0; 3]);
    }
    if dimension == 2 {
        (lo[2], hi[2]) = (0.0, 0.0);
    }
    (lo, hi)
}

/// Run a scenario: pack, measure, and return everything (nothing is written here).
///
/// `progress` hears the packer's phases and counts; when its
/// [`cancelled`](Progress::cancelled) turns true the packer stops at a consistent state and
/// the particles placed so far come back with `partial` set.
pub fn run_scenario(scenario: &Scenario, progress: &dyn Progress) -> Result<RunOutput, GrainpackError> {
    let file = scenario.display_file();
    crate::estimate::check_resources(scenario, None)?; // too many particles for the memory: refuse now
    if let Some(t) = &scenario.target {
        return target::run_to_target(scenario, t, progress);
    }
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
    match &scenario.method {
        MethodSpec::AdvancingFront(params) => advancing_front::run_advancing_front(scenario, params, &psd, progress),
        MethodSpec::XProtoSphere(spec) => xprotosphere::run_xprotosphere(scenario, spec, &psd, progress),
        MethodSpec::AdvancingFront3(spec) => advancing_front3d::run_advancing_front3d(scenario, spec, &psd, progress),
    }
}

/// A run written to its folder: the output and the paths written.
#[derive(Debug, Clone)]
pub struct FinishedRun {
    pub output: RunOutput,
    /// Every file written, `metrics.json` last.
    pub written: Vec<PathBuf>,
}

/// Run a scenario and write its outputs into `dir` (created if needed, each file
/// atomically): [`run_scenario`] then [`write_outputs`]. An interrupted run (see
/// [`run_scenario`]) writes its partial result too, with `"partial": true` in
/// `metrics.json`; check `output.partial`.
pub fn run_to_dir(scenario: &Scenario, dir: &Path, progress: &dyn Progress) -> Result<FinishedRun, GrainpackError> {
    let output = run_scenario(scenario, progress)?;
    let written = write_outputs(scenario, &output, dir)?;
    Ok(FinishedRun { output, written })
}

/// A [`Progress`] from a callback `(phase, done, expected)` and a cancellation flag: how
/// a caller without a terminal (Python, a GUI) follows and interrupts a run.
///
/// ```
/// use grainpack_core::progress::{CancelFlag, Progress};
/// use grainpack_io::run::CallbackProgress;
/// use std::sync::{Arc, Mutex};
/// let seen = Mutex::new(Vec::new());
/// let cancel = Arc::new(CancelFlag::default());
/// let p = CallbackProgress::new(|phase: &str, done, _| seen.lock().unwrap().push((phase.to_string(), done)), cancel.clone());
/// p.update("packing", 10, 100);
/// assert!(!p.cancelled());
/// cancel.cancel();
/// assert!(p.cancelled());
/// assert_eq!(seen.lock().unwrap()[0], ("packing".to_string(), 10));
/// ```
pub struct CallbackProgress<F> {
    callback: F,
    cancel: Arc<CancelFlag>,
}

impl<F: Fn(&str, u64, u64) + Sync> CallbackProgress<F> {
    /// Report to `callback`; the run stops when `cancel` is set.
    pub fn new(callback: F, cancel: Arc<CancelFlag>) -> Self {
        CallbackProgress { callback, cancel }
    }
}

impl<F: Fn(&str, u64, u64) + Sync> Progress for CallbackProgress<F> {
    fn update(&self, phase: &str, done: u64, expected: u64) {
        (self.callback)(phase, done, expected);
    }
    fn cancelled(&self) -> bool {
        self.cancel.is_cancelled()
    }
}
