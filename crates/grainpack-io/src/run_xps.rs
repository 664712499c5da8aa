//! Runner glue for XProtoSphere: build the container (3D primitives, a triangle mesh with
//! its discrete signed distance field, or any 2D domain sampled onto a discrete field),
//! pack with the scenario's [`grainpack_core::xps::XpsParams`], and measure (Table 1 of the
//! paper: count, porosity, overlaps, BHD / JSD / KLD, plus coordination and fabric).

use crate::error::GrainpackError;
use crate::readers::mesh::{apply_fit_scale, read_mesh};
use crate::runner::{build_domain_2d, RunOutput};
use crate::scenario::{DomainSpec, Scenario, XpsSpec};
use grainpack_core::domain3::{Box3, Cylinder3, Domain3, MeshDefect, MeshReport, MeshSdf, Sphere3};
use grainpack_core::field::{DiscreteField2, Field, Field3};
use grainpack_core::progress::Progress;
use grainpack_core::psd::{fidelity, Psd};
use grainpack_core::xps::{self, XpsPacking};
use grainpack_core::{metrics, rng_from_seed};
use serde_json::{json, Value};
use std::time::Instant;

/// Default resolution of the discrete fields: cells along the longest side such that a
/// cell is `SDF_CELL_PER_RMIN_*` times the smallest radius, clamped to these bounds.
const SDF_CELLS_3D: (f64, f64) = (32.0, 256.0);
const SDF_CELLS_2D: (f64, f64) = (64.0, 2048.0);
/// 3D: cell = the smallest radius; 2D: half of it.
const SDF_CELL_PER_RMIN_3D: f64 = 1.0;
const SDF_CELL_PER_RMIN_2D: f64 = 0.5;
/// Exact band of the mesh field: up to this multiple of the largest radius (plus a cell).
const SDF_BAND_PER_RMAX: f64 = 2.0;

fn resolution(spec: &XpsSpec, extent: f64, r_min: f64, per_rmin: f64, bounds: (f64, f64)) -> usize {
    match spec.sdf_resolution {
        Some(n) => n.max(4) as usize,
        None => (extent / (per_rmin * r_min)).ceil().clamp(bounds.0, bounds.1) as usize,
    }
}

/// A 3D container and what building it reported.
pub struct Built3 {
    pub domain: Box<dyn Domain3>,
    pub mesh_report: Option<MeshReport>,
    pub sdf_stats: Value,
}

/// Build the 3D container of a scenario (mesh: read, check, repair, field).
pub fn build_domain_3d(scenario: &Scenario, spec: &XpsSpec, psd: &Psd) -> Result<Built3, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    let plain = |d: Box<dyn Domain3>| Built3 { domain: d, mesh_report: None, sdf_stats: Value::Null };
    match &scenario.domain.spec {
        DomainSpec::Box { min, max } if min.len() == 3 && max.len() == 3 => {
            Ok(plain(Box::new(Box3::new([min[0], min[1], min[2]], [max[0], max[1], max[2]]).map_err(core)?)))
        }
        DomainSpec::Sphere { center, radius } => Ok(plain(Box::new(Sphere3::new(*center, *radius).map_err(core)?))),
        DomainSpec::Cylinder { center, radius, height } => {
            Ok(plain(Box::new(Cylinder3::new(*center, *radius, *height).map_err(core)?)))
        }
        DomainSpec::Mesh { file: path, fit, scale, allow_open, allow_self_intersection } => {
            let bad = |m: String| GrainpackError::unsupported(&file, "domain.file", format!("{}: {m}", path.display()));
            let loaded = read_mesh(path).map_err(bad)?;
            let mut mesh = loaded.mesh;
            apply_fit_scale(&mut mesh, *fit, *scale).map_err(bad)?;
            let mut report = mesh.check_and_repair(*allow_open).map_err(|e| bad(e.to_string()))?;
            report.welded_vertices = loaded.welded;
            let crossing = mesh.self_intersections();
            report.self_intersecting_pairs = crossing.pairs;
            if let (Some(at), false) = (crossing.at, *allow_self_intersection) {
                return Err(bad(MeshDefect::SelfIntersecting { pairs: crossing.pairs, at }.to_string()));
            }
            let (lo, hi) = mesh.bounds();
            let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
            let cells = resolution(spec, ext, psd.r_min(), SDF_CELL_PER_RMIN_3D, SDF_CELLS_3D);
            let band = SDF_BAND_PER_RMAX * psd.r_max() + ext / cells as f64;
            let mut sdf = MeshSdf::build(mesh, cells, band, report.closed);
            sdf.set_wall_lists(report.self_intersecting_pairs == 0);
            if sdf.max_distance() < psd.r_min() {
                return Err(bad(format!(
                    "the mesh is too thin for the smallest radius {} (its deepest point is {:.3e} from the surface)",
                    psd.r_min(),
                    sdf.max_distance()
                )));
            }
            let stats = serde_json::to_value(&sdf.stats).unwrap_or(Value::Null);
            Ok(Built3 { domain: Box::new(sdf), mesh_report: Some(report), sdf_stats: stats })
        }
        other => Err(GrainpackError::unsupported(
            &file,
            "domain.type",
            format!("domain type '{}' is not a 3D container (3D: box, sphere, cylinder, mesh)", other.type_name()),
        )),
    }
}

/// Run an XProtoSphere scenario.
pub fn run_xps(
    scenario: &Scenario,
    spec: &XpsSpec,
    psd: &Psd,
    progress: &dyn Progress,
) -> Result<RunOutput, GrainpackError> {
    let t_total = Instant::now();
    let file = scenario.display_file();
    // (checked by the reader, and again by the packer)
    let params = spec.params;
    let mut rng = rng_from_seed(scenario.seed);
    match scenario.dimension {
        3 => {
            let t_setup = Instant::now();
            let built = build_domain_3d(scenario, spec, psd)?;
            let setup_s = t_setup.elapsed().as_secs_f64();
            let field = Field3(built.domain.as_ref());
            let t_pack = Instant::now();
            let packing = xps::pack::<3, _>(&field, psd, &params, &mut rng, progress)
                .map_err(|e| GrainpackError::core(&file, e))?;
            let pack_s = t_pack.elapsed().as_secs_f64();
            let extra = json!({
                "domain": { "type": built.domain.kind(), "volume": field.measure() },
                "mesh": built.mesh_report.as_ref().map(|r| serde_json::to_value(r).unwrap_or(Value::Null)),
                "sdf": built.sdf_stats,
            });
            Ok(measure(scenario, spec, psd, &field, packing, extra, (t_total, setup_s, pack_s)))
        }
        2 => {
            let t_setup = Instant::now();
            let domain = build_domain_2d(scenario)?;
            let bb = domain.bounding_box();
            let ext = (bb.max.x - bb.min.x).max(bb.max.y - bb.min.y);
            let cells = resolution(spec, ext, psd.r_min(), SDF_CELL_PER_RMIN_2D, SDF_CELLS_2D);
            let field = DiscreteField2::new(domain.as_ref(), cells);
            let setup_s = t_setup.elapsed().as_secs_f64();
            let t_pack = Instant::now();
            let packing = xps::pack::<2, _>(&field, psd, &params, &mut rng, progress)
                .map_err(|e| GrainpackError::core(&file, e))?;
            let pack_s = t_pack.elapsed().as_secs_f64();
            let extra = json!({
                "domain": { "type": domain.kind(), "area": field.measure() },
                "sdf": { "cells": cells, "cell": field.cell() },
            });
            Ok(measure(scenario, spec, psd, &field, packing, extra, (t_total, setup_s, pack_s)))
        }
        d => {
            Err(GrainpackError::unsupported(&file, "dimension", format!("dimension {d}: xprotosphere packs in 2 or 3")))
        }
    }
}

fn measure<const D: usize, F: Field<D>>(
    scenario: &Scenario,
    spec: &XpsSpec,
    psd: &Psd,
    field: &F,
    p: XpsPacking<D>,
    extra: Value,
    times: (Instant, f64, f64),
) -> RunOutput {
    let t_metrics = Instant::now();
    let n = p.radii.len();
    let contacts = metrics::contacts_nd(&p.centers, &p.radii, spec.contact_tolerance);
    let (z, per) = metrics::coordination(n, &contacts);
    let centers3: Vec<[f64; 3]> = p.centers.iter().map(|c| [c[0], c[1], if D == 3 { c[D - 1] } else { 0.0 }]).collect();
    let fabric: Vec<f64> = if D == 3 {
        metrics::fabric_eigenvalues_3d(&centers3, &contacts).to_vec()
    } else {
        let c2: Vec<grainpack_core::DVec2> = p.centers.iter().map(|c| grainpack_core::DVec2::new(c[0], c[1])).collect();
        metrics::fabric_eigenvalues_2d(&c2, &contacts).to_vec()
    };
    let overlap = metrics::overlap_stats_nd(&p.centers, &p.radii);
    let measure = field.measure();
    let density = xps::solid_fraction::<D>(&p.radii, measure);
    let fid = fidelity(psd, &p.radii);
    // worst containment against the exact field, relative to the radius
    // (exact wherever the wall is within 2 r, which covers every sphere that could cross it)
    let worst_out = {
        use rayon::prelude::*;
        p.centers
            .par_iter()
            .zip(&p.radii)
            .map(|(c, &r)| ((r - field.sdf_within(c, 2.0 * r).0) / r).max(0.0))
            .reduce(|| 0.0, f64::max)
    };
    let (rmin, rmax, rmean) = if n == 0 {
        (0.0, 0.0, 0.0)
    } else {
        (
            p.radii.iter().copied().fold(f64::INFINITY, f64::min),
            p.radii.iter().copied().fold(0.0, f64::max),
            p.radii.iter().sum::<f64>() / n as f64,
        )
    };
    let metrics_s = t_metrics.elapsed().as_secs_f64();
    let (t_total, setup_s, pack_s) = times;
    let mut m = json!({
        "name": scenario.name,
        "grainpack_version": env!("CARGO_PKG_VERSION"),
        "dimension": D,
        "seed": scenario.seed,
        "algorithm": "xprotosphere",
        "partial": p.partial,
        "n": n,
        "density": density,
        "porosity": 1.0 - density,
        "coordination": z,
        "contact_threshold": spec.contact_tolerance,
        "contacts": contacts.len(),
        "fabric_eigenvalues": fabric,
        "overlap": {
            "count": overlap.count,
            "max_rel": overlap.max_rel,
            "mean_rel": overlap.mean_rel,
            "mean_rel_over_overlapping": overlap.mean_rel_over_overlapping,
        },
        "containment_worst_rel": worst_out,
        "psd": fid,
        "radius": { "min": rmin, "max": rmax, "mean": rmean },
        "xprotosphere": p.stats,
        "time_s": {
            "total": t_total.elapsed().as_secs_f64(),
            "setup": setup_s,
            "packing": pack_s,
            "prototypes": p.stats.time_prototypes_s,
            "insertion": p.stats.time_insertion_s,
            "relaxation": p.stats.time_relax_s,
            "metrics": metrics_s,
        },
    });
    if let (Value::Object(dst), Value::Object(src)) = (&mut m, extra) {
        for (k, v) in src {
            dst.insert(k, v);
        }
    }
    let (lo, hi) = field.bounds();
    let b3 = |v: [f64; D]| [v[0], v[1], if D == 3 { v[D - 1] } else { 0.0 }];
    RunOutput {
        dimension: D as u8,
        centers: centers3,
        radii: p.radii,
        contacts,
        coordination: per,
        polygons: None,
        component: None,
        bounds: (b3(lo), b3(hi)),
        metrics: m,
        partial: p.partial,
    }
}
