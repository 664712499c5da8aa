//! The `[parallel]` table: one packing cut into tiles, packed as tasks by threads of this
//! process or on a Dask cluster.

use super::error::Problems;
use super::reader::{describe, unknown_name, Section};
use toml::Value;

/// Where the tiles are packed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Engine {
    /// Threads of this process.
    Local,
    /// A dask.distributed cluster (a `LocalCluster` when no scheduler is given).
    Dask,
}

impl Engine {
    /// The names as written in scenarios.
    pub const NAMES: [&'static str; 2] = ["local", "dask"];

    /// The name as written in scenarios.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// The most tiles along one axis: far beyond any machine's use, a guard against typing
/// errors that would start millions of tasks.
pub const MAX_TILES_PER_AXIS: i64 = 4096;

/// A tiled packing's layout and engine.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParallelSpec {
    /// Tiles along each axis (`dimension` numbers).
    pub tiles: Vec<usize>,
    pub engine: Engine,
    /// The Dask scheduler's address (`tcp://host:8786`); `None`: a LocalCluster.
    pub scheduler: Option<String>,
    /// Threads (local) or LocalCluster worker processes; never changes the result.
    pub workers: Option<usize>,
}

/// Reads `[parallel]` for a scenario of dimension `dim`.
pub(crate) fn parse(mut s: Section<'_>, dim: u8, p: &mut Problems) -> Option<ParallelSpec> {
    let tiles = match s.value("tiles") {
        None => {
            p.push(
                s.key("tiles"),
                format!("missing: [parallel] takes tiles = [{}]", vec!["2"; dim as usize].join(", ")),
            );
            None
        }
        Some(Value::Array(a)) => {
            let v: Vec<Option<usize>> = a
                .iter()
                .map(|x| match x {
                    Value::Integer(i) if (1..=MAX_TILES_PER_AXIS).contains(i) => Some(*i as usize),
                    _ => None,
                })
                .collect();
            if a.len() != dim as usize {
                p.push(s.key("tiles"), format!("needs {dim} numbers (one per axis), found {}", a.len()));
                None
            } else if v.iter().any(Option::is_none) {
                p.push(s.key("tiles"), format!("every entry must be an integer from 1 to {MAX_TILES_PER_AXIS}"));
                None
            } else {
                Some(v.into_iter().flatten().collect())
            }
        }
        Some(other) => {
            p.push(s.key("tiles"), format!("expected an array of integers, found {}", describe(other)));
            None
        }
    };
    let engine = match s.str(p, "engine") {
        None => Some(Engine::Local),
        Some("local") => Some(Engine::Local),
        Some("dask") => Some(Engine::Dask),
        Some(other) => {
            p.push(s.key("engine"), unknown_name("engine", other, &Engine::NAMES));
            None
        }
    };
    let scheduler = s.str(p, "scheduler").map(str::to_string);
    if let (Some(a), Some(Engine::Local)) = (&scheduler, engine) {
        p.push(s.key("scheduler"), format!("`{a}` is a Dask scheduler: it needs engine = \"dask\""));
    }
    let workers = s.int(p, "workers", 1, 4096).map(|w| w as usize);
    s.finish(p);
    Some(ParallelSpec { tiles: tiles?, engine: engine?, scheduler, workers })
}
