//! Scenario files, readers, writers and the runner.
//!
//! * [`scenario`]: reading, overriding and validating scenario files (`SCENARIOS.md`);
//! * [`writers`]: particles/contacts CSV, VTK, LIGGGHTS, YADE and JSON output;
//! * [`atomic`]: all-or-nothing file writes.

pub mod atomic;
pub mod scenario;
pub mod writers;

pub use scenario::{load_scenario, parse_scenario, scenario_from_table, Scenario, ScenarioError};
pub use writers::PackingView;

pub mod error;
pub mod readers;
pub mod run_xps;
pub mod runner;

pub use error::GrainpackError;
