//! Runner glue for the 3D advancing front: build the container (3D primitives, or a
//! triangle mesh with its discrete signed distance field), pack it with
//! [`grainpack_core::pack3d::pack`], and measure.

use super::domains::build_domain_3d;
use super::xprotosphere::worst_containment;
use super::RunOutput;
use crate::error::GrainpackError;
use crate::metrics::SdfMetrics;
use crate::metrics::{measure, DomainMetrics, Metrics, Times};
use crate::scenario::{Af3dSpec, DomainSpec, Scenario, XpsSpec};
use grainpack_core::compact;
use grainpack_core::domain3::MeshReport;
use grainpack_core::field::{Field, Field3, PeriodicField};
use grainpack_core::metrics;
use grainpack_core::pack3d::{self, Af3dPacking};
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::rng_from_seed;
use std::time::Instant;

/// The pilot packing's generator is seeded from the scenario's seed mixed with this (its own
/// stream: the front's draws stay those of the seed).
const PILOT_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// Run a 3D advancing-front scenario.
pub fn run_advancing_front3d(
    scenario: &Scenario,
    spec: &Af3dSpec,
    psd: &Psd,
    progress: &dyn Progress,
) -> Result<RunOutput, GrainpackError> {
    let t_total = Instant::now();
    let file = scenario.display_file();
    let t_setup = Instant::now();
    if let DomainSpec::Periodic { min, max } = &scenario.domain.spec {
        let cell = PeriodicField::<3>::new([min[0], min[1], min[2]], [max[0], max[1], max[2]])
            .map_err(|e| GrainpackError::core(&file, e))?;
        let setup = Setup { kind: "periodic", mesh: None, sdf: None, seconds: t_setup.elapsed().as_secs_f64() };
        return pack_and_measure(scenario, spec, psd, &cell, setup, progress, t_total);
    }
    // the mesh field's resolution follows the same automatic rule as XProtoSphere's
    let built = build_domain_3d(scenario, &XpsSpec::default(), psd)?;
    let field = Field3(built.domain.as_ref());
    let setup = Setup {
        kind: built.domain.kind(),
        mesh: built.mesh_report.clone(),
        sdf: built.sdf_stats.clone(),
        seconds: t_setup.elapsed().as_secs_f64(),
    };
    pack_and_measure(scenario, spec, psd, &field, setup, progress, t_total)
}

/// What the container's building reported.
struct Setup {
    kind: &'static str,
    mesh: Option<MeshReport>,
    sdf: Option<SdfMetrics>,
    seconds: f64,
}

/// Pack `field` and measure the packing (by the minimum image in a periodic cell).
fn pack_and_measure<F: Field<3>>(
    scenario: &Scenario,
    spec: &Af3dSpec,
    psd: &Psd,
    field: &F,
    setup: Setup,
    progress: &dyn Progress,
    t_total: Instant,
) -> Result<RunOutput, GrainpackError> {
    let file = scenario.display_file();
    let mut rng = rng_from_seed(scenario.seed);
    let t_pack = Instant::now();
    // with compaction the front packs the radii shrunk so that, grown back, they aim at
    // the compaction's solid fraction
    let shrink = match spec.compact {
        Some(c) => {
            let mut pilot_rng = rng_from_seed(scenario.seed ^ PILOT_SEED_MIX);
            let front = pack3d::pilot_solid_fraction(psd, &spec.params, &mut pilot_rng)
                .map_err(|e| GrainpackError::core(&file, e))?;
            compact::shrink_for(front, c.aim, 3)
        }
        None => 1.0,
    };
    let packed_psd =
        if shrink < 1.0 { psd.scaled(shrink).map_err(|e| GrainpackError::core(&file, e))? } else { psd.clone() };
    let packing = pack3d::pack(field, &packed_psd, &spec.params, &mut rng, progress)
        .map_err(|e| GrainpackError::core(&file, e))?;
    let Af3dPacking { centers, radii, stats, mut partial } = packing;
    let mut compaction = None;
    let (centers, radii) = match spec.compact {
        Some(cp) if !partial => {
            let bounds = (psd.r_min(), psd.r_max());
            let c = compact::compact(centers, radii, shrink, bounds, field, &cp, &mut rng, progress);
            partial = c.partial;
            compaction = Some(c.stats);
            (c.centers, c.radii)
        }
        _ => (centers, radii),
    };
    let pack_s = t_pack.elapsed().as_secs_f64();

    let t_metrics = Instant::now();
    let cell = field.periodicity();
    let contacts = metrics::contacts_in(&centers, &radii, spec.contact_tolerance, &cell);
    let domain =
        DomainMetrics { kind: setup.kind.to_string(), area: None, volume: Some(field.measure()), components: None };
    let (common, per) = measure::common(&centers, &radii, &contacts, domain, Some(psd), spec.contact_tolerance, &cell);
    let worst_out = worst_containment(field, &centers, &radii);
    let times = Times {
        total: t_total.elapsed().as_secs_f64(),
        setup: Some(setup.seconds),
        packing: Some(pack_s),
        metrics: t_metrics.elapsed().as_secs_f64(),
        advancing_front: None,
        xprotosphere: None,
    };
    let m = Metrics {
        name: Some(scenario.name.clone()),
        seed: Some(scenario.seed),
        algorithm: Some("advancing-front".into()),
        partial,
        containment_worst_rel: Some(worst_out),
        front3d: Some(stats),
        compaction,
        mesh: setup.mesh,
        sdf: setup.sdf,
        time_s: times,
        ..common
    };
    let (lo, hi) = field.bounds();
    Ok(RunOutput {
        dimension: 3,
        centers,
        radii,
        contacts,
        coordination: per,
        polygons: None,
        component: None,
        bounds: (lo, hi),
        metrics: m,
        partial,
    })
}
