//! Scenario files, readers, writers and the runner.
//!
//! * [`scenario`]: reading, overriding and validating scenario files (`docs/scenarios.md`);
//! * [`view`]: [`PackingView`], a packing as writers and pictures see it;
//! * [`writers`]: particles/contacts CSV, VTK, LIGGGHTS, YADE and JSON output;
//! * [`pictures`]: PNG pictures of packings, size distributions and contact roses;
//! * [`report`]: `grainpack report DIR`, the pictures of a finished run;
//! * [`atomic`]: all-or-nothing file writes;
//! * [`readers`]: polygon files and images to outlines;
//! * [`estimate`]: particle count and memory estimates, refused before packing;
//! * [`run`]: the runner (pack, measure, write), the library entry of the CLI and Python;
//! * [`metrics`]: `metrics.json` as one typed record, and [`metrics::measure`] for
//!   particles that came from elsewhere.

pub mod atomic;
pub mod estimate;
pub mod pictures;
pub mod readers;
pub mod report;
pub mod scenario;
pub mod view;
pub mod writers;

pub use scenario::{load_scenario, parse_scenario, scenario_from_table, Scenario, ScenarioError};
pub use view::PackingView;

pub mod error;
pub mod metrics;
pub mod run;

pub use error::GrainpackError;
pub use metrics::{measure, Metrics};
pub use run::{run_scenario, run_to_dir, write_outputs, RunOutput};
