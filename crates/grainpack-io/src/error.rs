//! The one error type of grainpack's front ends (CLI and Python). Every variant carries
//! what a user needs to fix the input: the file, the key, the problem.

use crate::scenario::ScenarioError;
use grainpack_core::CoreError;
use std::path::Path;
use thiserror::Error;

/// Errors of a grainpack run.
#[derive(Debug, Error)]
pub enum GrainpackError {
    /// The scenario is malformed (one line per problem).
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// The core refused a parameter or could not start.
    #[error("{file}: {source}")]
    Core { file: String, source: CoreError },
    /// A feature the scenario asks for is not available.
    #[error("{file}: {key}: {message}")]
    Unsupported { file: String, key: String, message: String },
    /// A data file the scenario names (a polygon file, an image) cannot be used; `message`
    /// names the data file and where in it the problem is.
    #[error("{file}: {key}: {message}")]
    InputData { file: String, key: String, message: String },
    /// The run would need more memory than is available, or more particles than the
    /// caller allows (`--max-particles`); `message` gives the estimate.
    #[error("{file}: {key}: {message}")]
    Resources { file: String, key: String, message: String },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// The run was interrupted; partial results were written.
    #[error("interrupted: partial results written")]
    Interrupted,
}

impl GrainpackError {
    /// A core error in the context of a file.
    pub fn core(file: &str, source: CoreError) -> Self {
        GrainpackError::Core { file: file.to_string(), source }
    }
    /// An unsupported feature.
    pub fn unsupported(file: &str, key: &str, message: String) -> Self {
        GrainpackError::Unsupported { file: file.to_string(), key: key.to_string(), message }
    }
    /// A problem with a data file that `key` of scenario `file` names.
    pub fn input_data(file: &str, key: &str, message: String) -> Self {
        GrainpackError::InputData { file: file.to_string(), key: key.to_string(), message }
    }
    /// A refusal on resources (see [`crate::estimate`]).
    pub fn resources(file: &str, key: &str, message: String) -> Self {
        GrainpackError::Resources { file: file.to_string(), key: key.to_string(), message }
    }
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        GrainpackError::Io { path: path.display().to_string(), source }
    }
    /// Whether the error is the user's input (exit code 2) rather than a failure.
    pub fn is_input_error(&self) -> bool {
        match self {
            GrainpackError::Scenario(_)
            | GrainpackError::Unsupported { .. }
            | GrainpackError::InputData { .. }
            | GrainpackError::Resources { .. } => true,
            GrainpackError::Core { source, .. } => {
                matches!(source, CoreError::InvalidParameter { .. } | CoreError::Domain(_))
            }
            _ => false,
        }
    }
}
