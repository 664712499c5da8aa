//! The scenario runner: build the domain, the size distribution and the packer from a
//! [`Scenario`], run it, compute the metrics, and write what `[output] formats` asks.
//! The CLI and the Python API both go through here, so they produce the same packing for
//! the same scenario and seed.

use crate::error::GrainpackError;
use crate::scenario::{DomainSpec, Format, MethodSpec, Scenario};
use crate::writers::{self, PackingView};
use grainpack_core::domain::{Box2, Circle, Domain2};
use grainpack_core::pack2d::{pack_advancing_front, Packing2};
use grainpack_core::progress::Progress;
use grainpack_core::psd::{fidelity, Psd};
use grainpack_core::{metrics, rng_from_seed, DVec2};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    /// Bounding box of the container.
    pub bounds: ([f64; 3], [f64; 3]),
    /// Everything `metrics.json` holds.
    pub metrics: Value,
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
            component: None,
            polygons: self.polygons.as_deref(),
            density: 2500.0,
            bounds: self.bounds,
        }
    }
}

/// Build a 2D domain from its specification.
pub fn build_domain_2d(scenario: &Scenario) -> Result<Box<dyn Domain2>, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    match &scenario.domain.spec {
        DomainSpec::Box { min, max } => {
            Ok(Box::new(Box2::new(DVec2::new(min[0], min[1]), DVec2::new(max[0], max[1])).map_err(core)?))
        }
        DomainSpec::Circle { center, radius } => {
            Ok(Box::new(Circle::new(DVec2::new(center[0], center[1]), *radius).map_err(core)?))
        }
        other => Err(GrainpackError::unsupported(
            &file,
            "domain.type",
            format!("domain type '{}' is not available in this version of grainpack yet (2D: box, circle)", other.type_name()),
        )),
    }
}

/// Run a scenario: pack, measure, and return everything (nothing is written here).
pub fn run_scenario(scenario: &Scenario, progress: &dyn Progress) -> Result<RunOutput, GrainpackError> {
    let t_total = Instant::now();
    let file = scenario.display_file();
    // refuse what cannot be written before any packing starts
    if scenario.output.formats.contains(&Format::Png) {
        return Err(GrainpackError::unsupported(
            &file,
            "output.formats",
            "format 'png' is not available in this version of grainpack yet (use 'svg' for a picture)".into(),
        ));
    }
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
    match &scenario.method {
        MethodSpec::AdvancingFront(params) => {
            if scenario.dimension != 2 {
                return Err(GrainpackError::unsupported(&file, "method.algorithm", "advancing-front packs disks (dimension = 2)".into()));
            }
            let t_setup = Instant::now();
            let domain = build_domain_2d(scenario)?;
            let setup_s = t_setup.elapsed().as_secs_f64();
            let mut rng = rng_from_seed(scenario.seed);
            let t_pack = Instant::now();
            let packing = pack_advancing_front(domain.as_ref(), &psd, params, &mut rng, progress)
                .map_err(|e| GrainpackError::core(&file, e))?;
            let pack_s = t_pack.elapsed().as_secs_f64();
            let t_metrics = Instant::now();
            let mut out = measure_2d(scenario, domain.as_ref(), &psd, &packing, params.contact_tolerance);
            let metrics_s = t_metrics.elapsed().as_secs_f64();
            let times = json!({
                "total": t_total.elapsed().as_secs_f64(),
                "setup": setup_s,
                "packing": pack_s,
                "generation": packing.stats.generation_s,
                "relocation": packing.stats.relocation_s,
                "boundary": packing.stats.boundary_s,
                "densify": packing.stats.densify_s,
                "metrics": metrics_s,
            });
            out.metrics["time_s"] = times;
            Ok(out)
        }
        MethodSpec::XProtoSphere(spec) => crate::run_xps::run_xps(scenario, spec, &psd, progress),
    }
}

fn measure_2d(scenario: &Scenario, domain: &dyn Domain2, psd: &Psd, p: &Packing2, contact_rel: f64) -> RunOutput {
    let n = p.centers.len();
    let contacts = metrics::contacts_2d(&p.centers, &p.radii, contact_rel);
    let (z, per) = metrics::coordination(n, &contacts);
    let fabric = metrics::fabric_eigenvalues_2d(&p.centers, &contacts);
    let angles = metrics::contact_angle_histogram_2d(&p.centers, &contacts, 36);
    let overlap = metrics::overlap_stats_2d(&p.centers, &p.radii);
    let area = domain.area();
    let density = metrics::density_2d(&p.radii, area);
    let fid = fidelity(psd, &p.radii);
    let mut sides = Map::new();
    for (k, v) in p.mesh.polygon_sides() {
        sides.insert(k.to_string(), json!(v));
    }
    let polygons: Vec<Vec<u32>> = p.mesh.faces().map(|(_, f)| f.verts.clone()).collect();
    let mean_porosity = if polygons.is_empty() {
        0.0
    } else {
        p.mesh.faces().map(|(_, f)| f.porosity()).sum::<f64>() / polygons.len() as f64
    };
    let (rmin, rmax, rmean) = radius_summary(&p.radii);
    let densify = if p.stats.pre_densify_n > 0 {
        let below = p.radii.iter().filter(|&&r| r < psd.r_min()).count();
        json!({
            "particles_before": p.stats.pre_densify_n,
            "particles_added": n as u64 - p.stats.pre_densify_n,
            "mean_radius_before": p.stats.pre_densify_mean_radius,
            "mean_radius_after": rmean,
            "fraction_below_psd_min": below as f64 / n.max(1) as f64,
        })
    } else {
        Value::Null
    };
    let metrics = json!({
        "name": scenario.name,
        "grainpack_version": env!("CARGO_PKG_VERSION"),
        "dimension": 2,
        "seed": scenario.seed,
        "algorithm": "advancing-front",
        "variant": match &scenario.method { MethodSpec::AdvancingFront(a) => a.variant.name(), _ => "" },
        "partial": p.partial,
        "n": n,
        "domain": { "type": domain.kind(), "area": area },
        "density": density,
        "porosity": 1.0 - density,
        "coordination": z,
        "contact_threshold": contact_rel,
        "contacts": contacts.len(),
        "fabric_eigenvalues": fabric,
        "contact_angles": { "bin_width_deg": 10.0, "counts": angles },
        "overlap": { "count": overlap.count, "max_rel": overlap.max_rel, "mean_rel": overlap.mean_rel },
        "psd": fid,
        "radius": { "min": rmin, "max": rmax, "mean": rmean },
        "polygons": sides,
        "polygon_count": polygons.len(),
        "polygon_mean_porosity": mean_porosity,
        "relocations": p.stats.relocations,
        "rollbacks": p.stats.rollbacks,
        "queue_sizes": { "prev": p.stats.queue_prev, "new": p.stats.queue_new, "prev_max": p.stats.queue_prev_max },
        "densify": densify,
        "insertions": {
            "holes": p.stats.hole_insertions,
            "boundary": p.stats.boundary_insertions,
            "densify_holes": p.stats.densify_hole_insertions,
            "densify_boundary": p.stats.densify_boundary_insertions,
        },
        "front": {
            "iterations": p.stats.iterations,
            "rejected_radii": p.stats.rejected_radii,
            "front_removals": p.stats.front_removals,
            "inside_insertions": p.stats.inside_insertions,
        },
        "memory_bytes": { "mesh": p.mesh.memory_bytes() },
    });
    let bb = domain.bounding_box();
    RunOutput {
        dimension: 2,
        centers: p.centers.iter().map(|c| [c.x, c.y, 0.0]).collect(),
        radii: p.radii.clone(),
        contacts,
        coordination: per,
        polygons: Some(polygons),
        bounds: ([bb.min.x, bb.min.y, 0.0], [bb.max.x, bb.max.y, 0.0]),
        metrics,
        partial: p.partial,
    }
}

fn radius_summary(r: &[f64]) -> (f64, f64, f64) {
    if r.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let min = r.iter().copied().fold(f64::INFINITY, f64::min);
    let max = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (min, max, r.iter().sum::<f64>() / r.len() as f64)
}

/// Write `particles.csv`, `metrics.json` and every format the scenario names into `dir`
/// (created if needed). Each file is written atomically. Returns the paths written.
pub fn write_outputs(scenario: &Scenario, out: &RunOutput, dir: &Path) -> Result<Vec<PathBuf>, GrainpackError> {
    std::fs::create_dir_all(dir).map_err(|e| GrainpackError::io(dir, e))?;
    let view = out.view();
    let mut written = Vec::new();
    let mut formats = scenario.output.formats.clone();
    for f in [Format::Csv, Format::Json] {
        if !formats.contains(&f) {
            formats.push(f);
        }
    }
    // metrics.json last, so that a reader seeing it knows the rest is there
    formats.sort_by_key(|f| matches!(f, Format::Json));
    for f in formats {
        let path = match f {
            Format::Csv => dir.join("particles.csv"),
            Format::Json => dir.join("metrics.json"),
            Format::Vtk => dir.join(format!("{}.vtk", scenario.name)),
            Format::Contacts => dir.join("contacts.csv"),
            Format::Liggghts => dir.join(format!("{}.data", scenario.name)),
            Format::Yade => dir.join(format!("{}.yade.txt", scenario.name)),
            Format::Svg => dir.join(format!("{}.svg", scenario.name)),
            Format::Png => {
                return Err(GrainpackError::unsupported(
                    &scenario.display_file(),
                    "output.formats",
                    format!("format '{}' is not available in this version of grainpack yet", f.name()),
                ))
            }
        };
        let res = match f {
            Format::Csv => writers::write_particles_csv(&path, &view),
            Format::Json => {
                let mut m = out.metrics.clone();
                m["scenario"] = serde_json::to_value(&scenario.effective).unwrap_or(Value::Null);
                writers::write_json(&path, &m)
            }
            Format::Vtk => writers::write_vtk(&path, &view),
            Format::Contacts => writers::write_contacts_csv(&path, &view),
            Format::Liggghts => writers::write_liggghts(&path, &view),
            Format::Yade => writers::write_yade(&path, &view),
            Format::Svg => writers::write_svg(&path, &view),
            Format::Png => unreachable!(),
        };
        res.map_err(|e| GrainpackError::io(&path, e))?;
        written.push(path);
    }
    Ok(written)
}
