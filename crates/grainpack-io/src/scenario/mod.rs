//! Scenario files: reading, overriding and validating a packing job.
//!
//! A scenario (see `docs/scenarios.md`) is checked completely before any work starts: every
//! problem found is collected into one [`ScenarioError`] whose lines read
//! `FILE: KEY: MESSAGE`. Unknown keys are reported with the nearest valid name, unknown
//! names (types, variants, formats) with the list of what is allowed, and files are
//! resolved against the scenario's folder and checked to be readable.
//!
//! ```
//! use grainpack_io::scenario::{parse_scenario, DomainSpec};
//! use std::path::Path;
//!
//! let text = r#"
//!     [domain]
//!     type = "box"
//!     min = [0.0, 0.0]
//!     max = [10.0, 5.0]
//!     [radii]
//!     type = "uniform"
//!     min = 0.1
//!     max = 0.2
//! "#;
//! let sc = parse_scenario(text, None, Path::new("."), &["seed=7".to_string()]).unwrap();
//! assert_eq!(sc.seed, 7);
//! assert_eq!(sc.dimension, 2);
//! assert!(matches!(sc.domain.spec, DomainSpec::Box { .. }));
//!
//! let err = parse_scenario("dimenson = 2", None, Path::new("."), &[]).unwrap_err();
//! assert!(err.to_string().contains("<inline>: dimenson: unknown key; did you mean `dimension`?"));
//! ```

mod domain;
mod domain_volume;
mod error;
mod method;
mod method_af3d;
mod output;
pub mod overrides;
pub mod parallel;
mod radii;
mod reader;
pub mod target;

pub use domain::{DomainSpec, PolygonSource, RawDtype, RawLayout, Solid, DOMAIN_TYPES};
pub use domain_volume::{crop_outside, RawVolume, VolumeSpec, VoxelRule};
pub use error::{Problem, ScenarioError};
pub use method::{MethodSpec, XpsSpec, ALGORITHMS};
pub use method_af3d::{Af3dSpec, AF3D_KEYS};
pub use output::{Format, OutputSpec};
pub use parallel::{Engine, ParallelSpec};
pub use radii::RADII_TYPES;

use error::Problems;
use grainpack_core::psd::PsdSpec;
use reader::Section;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario file, when it came from one.
    pub file: Option<PathBuf>,
    /// The folder relative paths were resolved against.
    pub base_dir: PathBuf,
    /// Used for output names: `name`, else the file stem, else `scenario`.
    pub name: String,
    /// 2 (disks) or 3 (spheres).
    pub dimension: u8,
    /// Same seed + same input = same packing.
    pub seed: u64,
    /// The container and where packing starts.
    pub domain: Domain,
    /// The size distribution.
    pub radii: PsdSpec,
    /// The packer and its parameters.
    pub method: MethodSpec,
    /// What to write.
    pub output: OutputSpec,
    /// Figures a source reports for this case, free-form, never read by the packer.
    pub reference: Option<Table>,
    /// A solid fraction to reach instead of the densest packing (`[target]`).
    pub target: Option<target::TargetSpec>,
    /// `[parallel]`: the packing cut into tiles (absent: one run).
    pub parallel: Option<ParallelSpec>,
    /// The scenario table after overrides (as written, without defaults), for metadata.
    pub effective: Table,
}

impl Scenario {
    /// The scenario file as messages name it: its path, or `<inline>`.
    pub fn display_file(&self) -> String {
        origin_name(self.file.as_deref())
    }
}

/// The `[domain]` table: the container and the optional start point.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// The container.
    pub spec: DomainSpec,
    /// Where packing starts (`seed_position`), `dimension` coordinates; for the advancing
    /// front also copied into its parameters (`AfParams::seed_position`).
    pub seed_position: Option<Vec<f64>>,
}

/// Reads the scenario at `path`, applies `overrides` (`KEY=VALUE`, see [`overrides`]) and
/// validates it; relative paths inside are resolved from the file's folder.
pub fn load_scenario(path: &Path, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ScenarioError::single(path.display().to_string(), "", format!("cannot read the scenario file: {e}"))
    })?;
    let base_dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    parse_scenario(&text, Some(path), &base_dir, overrides)
}

/// Parses scenario `text`. `origin` names it in messages (`<inline>` when `None`) and
/// gives the default name; relative paths are resolved against `base_dir`.
pub fn parse_scenario(
    text: &str,
    origin: Option<&Path>,
    base_dir: &Path,
    overrides: &[String],
) -> Result<Scenario, ScenarioError> {
    let file = origin_name(origin);
    let table: Table = toml::from_str(text).map_err(|e| syntax_error(&file, text, &e))?;
    scenario_from_table(table, origin, base_dir, overrides)
}

/// Validates a scenario given as a TOML table (the Python API converts a dict to one);
/// arguments as for [`parse_scenario`].
pub fn scenario_from_table(
    mut table: Table,
    origin: Option<&Path>,
    base_dir: &Path,
    overrides: &[String],
) -> Result<Scenario, ScenarioError> {
    let mut p = Problems::new(origin_name(origin));
    overrides::apply_all(&mut table, overrides, &mut p);
    let scenario = validate(&table, origin, base_dir, &mut p);
    p.finish(scenario)
}

fn origin_name(origin: Option<&Path>) -> String {
    origin.map_or_else(|| "<inline>".to_string(), |o| o.display().to_string())
}

/// A TOML syntax error as a problem at `line L, column C`.
fn syntax_error(file: &str, text: &str, e: &toml::de::Error) -> ScenarioError {
    let key = match e.span() {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            format!("line {line}, column {col}")
        }
        None => String::new(),
    };
    let msg = e.message().trim().replace('\n', "; ");
    ScenarioError::single(file, key, format!("TOML syntax error: {msg}"))
}

/// 1-based line and column (in characters) of byte `offset`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn validate(table: &Table, origin: Option<&Path>, base_dir: &Path, p: &mut Problems) -> Option<Scenario> {
    let mut top = Section::new("", table);
    for (k, section) in [
        ("seed_position", "domain"),
        ("algorithm", "method"),
        ("variant", "method"),
        ("formats", "output"),
        ("type", "domain] or [radii"),
    ] {
        top.hint(k, format!("`{k}` goes in the [{section}] table"));
    }

    let name = match top.str(p, "name") {
        Some(n) => check_name(p, n),
        None if top.table_has("name") => None,
        None => Some(
            origin
                .and_then(|o| o.file_stem())
                .map_or_else(|| "scenario".to_string(), |s| s.to_string_lossy().into_owned()),
        ),
    };

    let (dimension, dimension_defaulted) = read_dimension(&mut top, p);
    let seed = read_seed(&mut top, p);

    // Without a usable dimension the domain is still read (for its own problems), but
    // not compared with the dimension.
    let dim = dimension.unwrap_or(2);
    let (domain, seed_position) = match top.table(p, "domain") {
        Some(s) => {
            let cx = domain::DomainContext {
                dimension: dim,
                dimension_known: dimension.is_some(),
                dimension_defaulted,
                base_dir,
            };
            domain::parse(s, &cx, p)
        }
        None => {
            if !top.table_has("domain") {
                top.missing(p, "domain", "a table: [domain] type = \"box\" | \"circle\" | ...");
            }
            (None, None)
        }
    };

    let radii = match top.table(p, "radii") {
        Some(s) => radii::parse(s, p),
        None => {
            if !top.table_has("radii") {
                top.missing(p, "radii", "a table: [radii] type = \"uniform\" | \"histogram\" | ...");
            }
            None
        }
    };

    let empty = Table::new();
    let method = match top.table(p, "method") {
        Some(s) => Some(s),
        None if top.table_has("method") => None,
        None => Some(Section::new("method", &empty)),
    }
    .and_then(|s| {
        let cx = method::MethodContext { dimension: dim, seed_position: seed_position.as_deref() };
        method::parse(s, &cx, p)
    });

    let output = match top.table(p, "output") {
        Some(s) => output::parse(s, p),
        None if top.table_has("output") => None,
        None => Some(OutputSpec::default()),
    };

    let reference = read_reference(&mut top, p);
    let target = read_target(&mut top, p, method.as_ref(), dimension);
    let parallel = read_parallel(&mut top, p, method.as_ref(), domain.as_ref(), dim);
    check_tiled(p, &parallel, &target, &output);

    top.finish(p);

    Some(Scenario {
        file: origin.map(Path::to_path_buf),
        base_dir: base_dir.to_path_buf(),
        name: name?,
        dimension: dimension?,
        seed: seed?,
        domain: Domain { spec: domain?, seed_position },
        radii: radii?,
        method: method?,
        output: output?,
        reference: reference?,
        target: target?,
        parallel: parallel?,
        effective: table.clone(),
    })
}

/// `dimension`: 2 or 3 (2 when absent), and whether it was defaulted.
fn read_dimension(top: &mut Section<'_>, p: &mut Problems) -> (Option<u8>, bool) {
    match top.int(p, "dimension", i64::MIN, i64::MAX) {
        Some(d @ (2 | 3)) => (Some(d as u8), false),
        Some(d) => {
            p.push("dimension", format!("must be 2 (disks) or 3 (spheres), found {d}"));
            (None, false)
        }
        None if top.table_has("dimension") => (None, false),
        None => (Some(2), true),
    }
}

/// `seed`: a non-negative integer, 1 when absent.
fn read_seed(top: &mut Section<'_>, p: &mut Problems) -> Option<u64> {
    match top.value("seed") {
        None => Some(1),
        Some(Value::Integer(i)) if *i >= 0 => Some(*i as u64),
        Some(Value::Integer(i)) => {
            p.push("seed", format!("must be a non-negative integer, found {i}"));
            None
        }
        Some(other) => {
            p.push("seed", format!("expected a non-negative integer, found {}", reader::describe(other)));
            None
        }
    }
}

/// What a tiled run cannot have: a `[target]`, formats that need every particle at once.
fn check_tiled(
    p: &mut Problems,
    parallel: &Option<Option<ParallelSpec>>,
    target: &Option<Option<target::TargetSpec>>,
    output: &Option<OutputSpec>,
) {
    if !matches!(parallel, Some(Some(_))) {
        return;
    }
    if let Some(Some(_)) = target {
        p.push("parallel", "a tiled packing cannot aim at a [target] yet: remove one of the two tables");
    }
    let tiled = [Format::Csv, Format::Json, Format::Parquet];
    if let Some(f) = output.as_ref().and_then(|o| o.formats.iter().find(|f| !tiled.contains(f))) {
        p.push(
            "output.formats",
            format!(
                "a tiled run writes csv, json and parquet, not `{}` (its particles are never in one process)",
                f.name()
            ),
        );
    }
}

/// `[parallel]`, or none; only the advancing front (2D, and 3D without `compact`) packs
/// tiles, in any container but a periodic cell.
fn read_parallel(
    top: &mut Section<'_>,
    p: &mut Problems,
    method: Option<&MethodSpec>,
    domain: Option<&DomainSpec>,
    dim: u8,
) -> Option<Option<ParallelSpec>> {
    let spec = match top.table(p, "parallel") {
        Some(s) => parallel::parse(s, dim, p)?,
        None if top.table_has("parallel") => return None,
        None => return Some(None),
    };
    match method {
        Some(MethodSpec::AdvancingFront(_)) => {}
        Some(MethodSpec::AdvancingFront3(s)) if s.compact.is_none() => {}
        Some(MethodSpec::AdvancingFront3(_)) => {
            p.push(
                "parallel",
                "tiles pack by the advancing front alone: method.compact = true needs the whole specimen",
            );
            return None;
        }
        Some(MethodSpec::XProtoSphere(_)) => {
            p.push("parallel", "tiles are packed by the advancing front: set method.algorithm = \"advancing-front\"");
            return None;
        }
        None => return None,
    }
    if let Some(DomainSpec::Periodic { .. }) = domain {
        p.push("parallel", "a periodic cell is packed as one run: remove [parallel]");
        return None;
    }
    Some(Some(spec))
}

/// `[target]`, or none; checked against what `method` reaches in dimension `dim`.
fn read_target(
    top: &mut Section<'_>,
    p: &mut Problems,
    method: Option<&MethodSpec>,
    dim: Option<u8>,
) -> Option<Option<target::TargetSpec>> {
    let target = match top.table(p, "target") {
        Some(s) => target::parse(s, p).map(Some),
        None if top.table_has("target") => None,
        None => Some(None),
    };
    if let (Some(Some(t)), Some(m), Some(d)) = (&target, method, dim) {
        if let Some(msg) = target::check_reachable(t, m, d) {
            p.push(format!("target.{}", t.key), msg);
        }
    }
    target
}

/// `[reference]`: a free-form table, or none.
fn read_reference(top: &mut Section<'_>, p: &mut Problems) -> Option<Option<Table>> {
    match top.value("reference") {
        None => Some(None),
        Some(Value::Table(t)) => Some(Some(t.clone())),
        Some(other) => {
            p.push("reference", format!("expected a table, found {}", reader::describe(other)));
            None
        }
    }
}

/// A name usable as a file name part.
fn check_name(p: &mut Problems, n: &str) -> Option<String> {
    if n.trim().is_empty() {
        p.push("name", "must not be empty");
        None
    } else if n.contains(['/', '\\']) || n == "." || n == ".." {
        p.push("name", format!("is used in output file names and must not contain path separators, found {n:?}"));
        None
    } else {
        Some(n.to_string())
    }
}

#[cfg(test)]
mod tests;
