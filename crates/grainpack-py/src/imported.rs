//! Particles that came from elsewhere (a YADE or LIGGGHTS dump, another packer): the
//! scenario that describes them and their metrics, so that `Packing`'s writers and
//! pictures work on them as on a packing made here.
//!
//! The measurement binds the library's metric functions one by one, in the keys of a
//! run's `metrics.json`; [`measure_imported`] is the one place to re-point when the
//! library measures particles itself.

use grainpack_core::metrics::{self, OverlapStats};
use grainpack_core::psd::{fidelity, Psd};
use grainpack_core::{xps, DVec2};
use grainpack_io::run_xps::build_domain_3d;
use grainpack_io::runner::{build_domain_2d, RunOutput};
use grainpack_io::scenario::{scenario_from_table, MethodSpec, Scenario};
use grainpack_io::GrainpackError;
use serde_json::json;
use std::path::Path;
use std::time::Instant;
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

/// The container as the metrics need it.
struct Container {
    kind: &'static str,
    /// Area (2D) or volume (3D).
    measure: f64,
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
        return Ok(Container { kind: domain.kind(), measure: domain.area(), bounds, worst_out });
    }
    let file = scenario.display_file();
    let MethodSpec::XProtoSphere(spec) = &scenario.method else {
        unreachable!("imported_scenario gives 3D particles the xprotosphere method")
    };
    let psd = Psd::new(scenario.radii.clone(), 3).map_err(|e| GrainpackError::core(&file, e))?;
    let domain = build_domain_3d(scenario, spec, &psd)?.domain;
    let worst_out = centers.iter().zip(radii).map(|(c, &r)| out_rel(domain.signed_distance(*c), r)).fold(0.0, f64::max);
    Ok(Container { kind: domain.kind(), measure: domain.volume(), bounds: domain.bounding_box(), worst_out })
}

/// Contacts, fabric, overlaps, solid fraction and (2D) the contact angle histogram.
struct Measured {
    contacts: Vec<(u32, u32)>,
    fabric: Vec<f64>,
    overlap: OverlapStats,
    density: f64,
    angles: Option<Vec<u64>>,
}

fn measure_particles(dimension: u8, centers: &[[f64; 3]], radii: &[f64], measure: f64, rel: f64) -> Measured {
    if dimension == 2 {
        let c2: Vec<DVec2> = centers.iter().map(|c| DVec2::new(c[0], c[1])).collect();
        let contacts = metrics::contacts_2d(&c2, radii, rel);
        Measured {
            fabric: metrics::fabric_eigenvalues_2d(&c2, &contacts).to_vec(),
            overlap: metrics::overlap_stats_2d(&c2, radii),
            density: metrics::density_2d(radii, measure),
            angles: Some(metrics::contact_angle_histogram_2d(&c2, &contacts, 36)),
            contacts,
        }
    } else {
        let contacts = metrics::contacts_nd(centers, radii, rel);
        Measured {
            fabric: metrics::fabric_eigenvalues_3d(centers, &contacts).to_vec(),
            overlap: metrics::overlap_stats_nd(centers, radii),
            density: xps::solid_fraction::<3>(radii, measure),
            angles: None,
            contacts,
        }
    }
}

/// The metrics of imported particles in `scenario`'s container, in the keys of a run's
/// `metrics.json` (`algorithm` is `"imported"`; `psd` is null unless `has_target`).
pub fn measure_imported(
    scenario: &Scenario,
    centers: Vec<[f64; 3]>,
    radii: Vec<f64>,
    has_target: bool,
) -> Result<RunOutput, GrainpackError> {
    let t0 = Instant::now();
    let file = scenario.display_file();
    let d = scenario.dimension;
    let rel = scenario.method.contact_tolerance();
    let box_ = container(scenario, &centers, &radii)?;
    let m = measure_particles(d, &centers, &radii, box_.measure, rel);
    let (z, per) = metrics::coordination(radii.len(), &m.contacts);
    let psd = match has_target {
        true => fidelity(&Psd::new(scenario.radii.clone(), d).map_err(|e| GrainpackError::core(&file, e))?, &radii),
        false => None,
    };
    let n = radii.len();
    let (rmin, rmax) = radii.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    let measure_key = if d == 2 { "area" } else { "volume" };
    let mut metrics = json!({
        "name": scenario.name,
        "grainpack_version": env!("CARGO_PKG_VERSION"),
        "dimension": d,
        "algorithm": "imported",
        "partial": false,
        "n": n,
        "domain": { "type": box_.kind, measure_key: box_.measure },
        "density": m.density,
        "porosity": 1.0 - m.density,
        "coordination": z,
        "contact_threshold": rel,
        "contacts": m.contacts.len(),
        "fabric_eigenvalues": m.fabric,
        "overlap": {
            "count": m.overlap.count,
            "max_rel": m.overlap.max_rel,
            "mean_rel": m.overlap.mean_rel,
            "mean_rel_over_overlapping": m.overlap.mean_rel_over_overlapping,
        },
        "containment_worst_rel": box_.worst_out,
        "psd": psd,
        "radius": { "min": rmin, "max": rmax, "mean": radii.iter().sum::<f64>() / n as f64 },
    });
    if let Some(counts) = m.angles {
        metrics["contact_angles"] = json!({ "bin_width_deg": 10.0, "counts": counts });
    }
    let elapsed = t0.elapsed().as_secs_f64();
    metrics["time_s"] = json!({ "total": elapsed, "metrics": elapsed });
    Ok(RunOutput {
        dimension: d,
        centers,
        radii,
        contacts: m.contacts,
        coordination: per,
        polygons: None,
        component: None,
        bounds: box_.bounds,
        metrics,
        partial: false,
    })
}
