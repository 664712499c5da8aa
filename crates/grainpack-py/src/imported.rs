//! Particles that came from elsewhere (a YADE or LIGGGHTS dump, another packer): the
//! scenario that describes them and their metrics, so that `Packing`'s writers and
//! pictures work on them as on a packing made here.
//!
//! The measurement binds the library's metric functions one by one, in the keys of a
//! run's `metrics.json`; [`measure_imported`] is the one place to re-point when the
//! library measures particles itself.

use grainpack_core::psd::Psd;
use grainpack_core::DVec2;
use grainpack_io::metrics::Container as Place;
use grainpack_io::run::{build_domain_2d, build_domain_3d, RunOutput};
use grainpack_io::scenario::{scenario_from_table, MethodSpec, Scenario};
use grainpack_io::GrainpackError;
use std::path::Path;
use toml::{Table, Value as Toml};

/// Bins of the histogram that stands for the target distribution when none is given
/// (what the scenario's `[radii]` and the size-distribution picture show).
const IMPORTED_TARGET_BINS: usize = 32;

/// What the caller knows of imported particles besides the arrays.
pub struct Imported {
    /// The `[domain]` table.
    pub domain: Table,
    /// The `[radii]` table the radii were drawn from, if known.
    pub target: Option<Table>,
    /// `method.contact_tolerance`: the gap, relative to `r_i + r_j`, below which two
    /// particles touch.
    pub contact_tolerance: f64,
    /// The scenario's name (output file names).
    pub name: String,
}

/// The `[radii]` table of a histogram of `radii` (a constant when they are all equal).
fn histogram_of(radii: &[f64]) -> Table {
    let lo = radii.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = radii.iter().copied().fold(0.0, f64::max);
    let mut t = Table::new();
    if lo >= hi {
        t.insert("type".into(), Toml::String("constant".into()));
        t.insert("value".into(), Toml::Float(lo));
        return t;
    }
    let k = IMPORTED_TARGET_BINS;
    let width = (hi - lo) / k as f64;
    let mut counts = vec![0i64; k];
    for &r in radii {
        counts[(((r - lo) / width) as usize).min(k - 1)] += 1;
    }
    let edges = (0..=k).map(|i| Toml::Float(if i == k { hi } else { lo + width * i as f64 })).collect();
    t.insert("type".into(), Toml::String("histogram".into()));
    t.insert("edges".into(), Toml::Array(edges));
    t.insert("weights".into(), Toml::Array(counts.into_iter().map(Toml::Integer).collect()));
    t
}

/// The validated scenario of imported particles: their container, their target
/// distribution (or a histogram of their radii) and the contact tolerance.
pub fn imported_scenario(
    what: Imported,
    dimension: u8,
    radii: &[f64],
    base_dir: &Path,
) -> Result<Scenario, GrainpackError> {
    let algorithm = if dimension == 2 { "advancing-front" } else { "xprotosphere" };
    let mut method = Table::new();
    method.insert("algorithm".into(), Toml::String(algorithm.into()));
    method.insert("contact_tolerance".into(), Toml::Float(what.contact_tolerance));
    let mut table = Table::new();
    table.insert("name".into(), Toml::String(what.name));
    table.insert("dimension".into(), Toml::Integer(i64::from(dimension)));
    table.insert("domain".into(), Toml::Table(what.domain));
    table.insert("radii".into(), Toml::Table(what.target.unwrap_or_else(|| histogram_of(radii))));
    table.insert("method".into(), Toml::Table(method));
    Ok(scenario_from_table(table, None, base_dir, &[])?)
}

/// The container's box and how far the particles reach across its wall.
struct Container {
    bounds: ([f64; 3], [f64; 3]),
    /// Largest `(r - signed distance of the centre) / r` over the particles, 0 when all
    /// lie inside.
    worst_out: f64,
}

/// Builds the container of `scenario` and measures how far the particles stick out.
fn container(scenario: &Scenario, centers: &[[f64; 3]], radii: &[f64]) -> Result<Container, GrainpackError> {
    let out_rel = |sd: f64, r: f64| ((r - sd) / r).max(0.0);
    if scenario.dimension == 2 {
        let domain = build_domain_2d(scenario)?;
        let worst_out = centers
            .iter()
            .zip(radii)
            .map(|(c, &r)| out_rel(domain.signed_distance(DVec2::new(c[0], c[1])), r))
            .fold(0.0, f64::max);
        let bb = domain.bounding_box();
        let bounds = ([bb.min.x, bb.min.y, 0.0], [bb.max.x, bb.max.y, 0.0]);
        return Ok(Container { bounds, worst_out });
    }
    let file = scenario.display_file();
    let MethodSpec::XProtoSphere(spec) = &scenario.method else {
        unreachable!("imported_scenario gives 3D particles the xprotosphere method")
    };
    let psd = Psd::new(scenario.radii.clone(), 3).map_err(|e| GrainpackError::core(&file, e))?;
    let domain = build_domain_3d(scenario, spec, &psd)?.domain;
    let worst_out = centers.iter().zip(radii).map(|(c, &r)| out_rel(domain.signed_distance(*c), r)).fold(0.0, f64::max);
    Ok(Container { bounds: domain.bounding_box(), worst_out })
}

/// The metrics of imported particles in `scenario`'s container, in the keys of a run's
/// `metrics.json` (`algorithm` is `"imported"`; `psd` is absent unless `has_target`),
/// measured by the library's [`RunOutput::from_particles`], plus how far the particles
/// reach across the container's wall (`containment_worst_rel`).
pub fn measure_imported(
    scenario: &Scenario,
    centers: Vec<[f64; 3]>,
    radii: Vec<f64>,
    has_target: bool,
) -> Result<RunOutput, GrainpackError> {
    let file = scenario.display_file();
    let d = scenario.dimension;
    let box_ = container(scenario, &centers, &radii)?;
    let psd = match has_target {
        true => Some(Psd::new(scenario.radii.clone(), d).map_err(|e| GrainpackError::core(&file, e))?),
        false => None,
    };
    let origin = Path::new(&file);
    let place = Place::Domain { spec: &scenario.domain.spec, file: origin };
    let mut out =
        RunOutput::from_particles(d, centers, radii, place, psd.as_ref(), scenario.method.contact_tolerance())?;
    out.metrics.name = Some(scenario.name.clone());
    out.metrics.algorithm = Some("imported".into());
    out.metrics.containment_worst_rel = Some(box_.worst_out);
    out.bounds = box_.bounds;
    Ok(out)
}
