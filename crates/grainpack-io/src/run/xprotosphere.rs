//! Runner glue for XProtoSphere: build the container (3D primitives, a triangle mesh with
//! its discrete signed distance field, or any 2D domain sampled onto a discrete field),
//! pack with the scenario's [`grainpack_core::xps::XpsParams`], and measure (Table 1 of the
//! paper: count, porosity, overlaps, BHD / JSD / KLD, plus coordination and fabric).

use super::domains::{build_domain_2d, build_domain_3d, resolution_2d};
use super::RunOutput;
use crate::error::GrainpackError;
use crate::metrics::{measure, DomainMetrics, Metrics, SdfMetrics, Times, XpsTimes};
use crate::scenario::{DomainSpec, Scenario, XpsSpec};
use grainpack_core::domain3::MeshReport;
use grainpack_core::field::{DiscreteField2, Field, Field3, PeriodicField};
use grainpack_core::metrics;
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::rng_from_seed;
use grainpack_core::xps::{self, XpsPacking};
use std::time::Instant;

/// What the container's building reported, for `metrics.json`.
struct Setup {
    domain: DomainMetrics,
    mesh: Option<MeshReport>,
    sdf: Option<SdfMetrics>,
    /// Seconds the container took.
    seconds: f64,
}

/// Run an XProtoSphere scenario (2D or 3D).
pub fn run_xprotosphere(
    scenario: &Scenario,
    spec: &XpsSpec,
    psd: &Psd,
    progress: &dyn Progress,
) -> Result<RunOutput, GrainpackError> {
    let t_total = Instant::now();
    let file = scenario.display_file();
    // validated by the scenario reader (the core's ranges), checked again by the packer
    let params = spec.params;
    let mut rng = rng_from_seed(scenario.seed);
    let core = |e| GrainpackError::core(&file, e);
    let domain = |kind: &str, m: f64, flat: bool| DomainMetrics {
        kind: kind.to_string(),
        area: flat.then_some(m),
        volume: (!flat).then_some(m),
        components: None,
        voxels: None,
    };
    if let DomainSpec::Periodic { min, max } = &scenario.domain.spec {
        return match scenario.dimension {
            3 => run_periodic::<3>(scenario, spec, psd, progress, (min, max), t_total),
            _ => run_periodic::<2>(scenario, spec, psd, progress, (min, max), t_total),
        };
    }
    match scenario.dimension {
        3 => {
            let t_setup = Instant::now();
            let built = build_domain_3d(scenario, spec, psd)?;
            let field = Field3(built.domain.as_ref());
            let setup = Setup {
                domain: DomainMetrics {
                    voxels: built.voxels.clone(),
                    ..domain(built.domain.kind(), field.measure(), false)
                },
                mesh: built.mesh_report.clone(),
                sdf: built.sdf_stats.clone(),
                seconds: t_setup.elapsed().as_secs_f64(),
            };
            let t_pack = Instant::now();
            let packing = xps::pack::<3, _>(&field, psd, &params, &mut rng, progress).map_err(core)?;
            let pack_s = t_pack.elapsed().as_secs_f64();
            Ok(measure_xps(scenario, spec, psd, &field, packing, setup, (t_total, pack_s)))
        }
        2 => {
            let t_setup = Instant::now();
            let area_domain = build_domain_2d(scenario)?;
            let cells = resolution_2d(spec, &area_domain.bounding_box(), psd);
            let field = DiscreteField2::new(area_domain.as_ref(), cells);
            let setup = Setup {
                domain: domain(area_domain.kind(), field.measure(), true),
                mesh: None,
                sdf: Some(SdfMetrics::Grid { cells, cell: field.cell() }),
                seconds: t_setup.elapsed().as_secs_f64(),
            };
            let t_pack = Instant::now();
            let packing = xps::pack::<2, _>(&field, psd, &params, &mut rng, progress).map_err(core)?;
            let pack_s = t_pack.elapsed().as_secs_f64();
            Ok(measure_xps(scenario, spec, psd, &field, packing, setup, (t_total, pack_s)))
        }
        d => {
            Err(GrainpackError::unsupported(&file, "dimension", format!("dimension {d}: xprotosphere packs in 2 or 3")))
        }
    }
}

/// XProtoSphere in a periodic cell `[min, max)` (no walls: pairs across the faces by the
/// minimum image, every centre written inside the cell).
fn run_periodic<const D: usize>(
    scenario: &Scenario,
    spec: &XpsSpec,
    psd: &Psd,
    progress: &dyn Progress,
    (min, max): (&[f64], &[f64]),
    t_total: Instant,
) -> Result<RunOutput, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    let t_setup = Instant::now();
    let field =
        PeriodicField::<D>::new(std::array::from_fn(|a| min[a]), std::array::from_fn(|a| max[a])).map_err(core)?;
    let m = field.measure();
    let setup = Setup {
        domain: DomainMetrics {
            kind: "periodic".into(),
            area: (D == 2).then_some(m),
            volume: (D == 3).then_some(m),
            components: None,
            voxels: None,
        },
        mesh: None,
        sdf: None,
        seconds: t_setup.elapsed().as_secs_f64(),
    };
    let mut rng = rng_from_seed(scenario.seed);
    let t_pack = Instant::now();
    let packing = xps::pack::<D, _>(&field, psd, &spec.params, &mut rng, progress).map_err(core)?;
    let pack_s = t_pack.elapsed().as_secs_f64();
    Ok(measure_xps(scenario, spec, psd, &field, packing, setup, (t_total, pack_s)))
}

/// Worst containment against the exact field, relative to the radius (exact wherever the
/// wall is within 2 r, which covers every sphere that could cross it).
pub(super) fn worst_containment<const D: usize, F: Field<D>>(field: &F, centers: &[[f64; D]], radii: &[f64]) -> f64 {
    use rayon::prelude::*;
    centers
        .par_iter()
        .zip(radii)
        .map(|(c, &r)| ((r - field.sdf_within(c, 2.0 * r).0) / r).max(0.0))
        .reduce(|| 0.0, f64::max)
}

fn measure_xps<const D: usize, F: Field<D>>(
    scenario: &Scenario,
    spec: &XpsSpec,
    psd: &Psd,
    field: &F,
    p: XpsPacking<D>,
    setup: Setup,
    (t_total, pack_s): (Instant, f64),
) -> RunOutput {
    let t_metrics = Instant::now();
    let cell = field.periodicity();
    let contacts = metrics::contacts_in(&p.centers, &p.radii, spec.contact_tolerance, &cell);
    let (common, per) =
        measure::common(&p.centers, &p.radii, &contacts, setup.domain, Some(psd), spec.contact_tolerance, &cell);
    let worst_out = worst_containment(field, &p.centers, &p.radii);
    let metrics_s = t_metrics.elapsed().as_secs_f64();
    let st = &p.stats;
    let times = Times {
        total: t_total.elapsed().as_secs_f64(),
        setup: Some(setup.seconds),
        packing: Some(pack_s),
        metrics: metrics_s,
        advancing_front: None,
        xprotosphere: Some(XpsTimes {
            prototypes: st.time_prototypes_s,
            insertion: st.time_insertion_s,
            relaxation: st.time_relax_s,
        }),
    };
    let m = Metrics {
        name: Some(scenario.name.clone()),
        seed: Some(scenario.seed),
        algorithm: Some("xprotosphere".into()),
        partial: p.partial,
        containment_worst_rel: Some(worst_out),
        xprotosphere: Some(p.stats.clone()),
        mesh: setup.mesh,
        sdf: setup.sdf,
        time_s: times,
        ..common
    };
    let (lo, hi) = field.bounds();
    let b3 = |v: &[f64; D]| [v[0], v[1], if D == 3 { v[D - 1] } else { 0.0 }];
    RunOutput {
        dimension: D as u8,
        centers: p.centers.iter().map(b3).collect(),
        radii: p.radii,
        contacts,
        coordination: per,
        polygons: None,
        component: None,
        bounds: (b3(&lo), b3(&hi)),
        metrics: m,
        partial: p.partial,
    }
}
