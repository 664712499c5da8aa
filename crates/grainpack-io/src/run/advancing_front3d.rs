//! Runner glue for the 3D advancing front: build the container (3D primitives, or a
//! triangle mesh with its discrete signed distance field), pack it with
//! [`grainpack_core::pack3d::pack`], and measure.

use super::domains::build_domain_3d;
use super::xprotosphere::worst_containment;
use super::RunOutput;
use crate::error::GrainpackError;
use crate::metrics::{measure, DomainMetrics, Metrics, Times};
use crate::scenario::{Af3dSpec, Scenario, XpsSpec};
use grainpack_core::field::{Field, Field3};
use grainpack_core::metrics;
use grainpack_core::pack3d::{self, Af3dPacking};
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::rng_from_seed;
use std::time::Instant;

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
    // the mesh field's resolution follows the same automatic rule as XProtoSphere's
    let built = build_domain_3d(scenario, &XpsSpec::default(), psd)?;
    let field = Field3(built.domain.as_ref());
    let setup_s = t_setup.elapsed().as_secs_f64();
    let mut rng = rng_from_seed(scenario.seed);
    let t_pack = Instant::now();
    let packing =
        pack3d::pack(&field, psd, &spec.params, &mut rng, progress).map_err(|e| GrainpackError::core(&file, e))?;
    let pack_s = t_pack.elapsed().as_secs_f64();

    let t_metrics = Instant::now();
    let Af3dPacking { centers, radii, stats, partial } = packing;
    let contacts = metrics::contacts(&centers, &radii, spec.contact_tolerance);
    let domain = DomainMetrics {
        kind: built.domain.kind().to_string(),
        area: None,
        volume: Some(field.measure()),
        components: None,
    };
    let (common, per) =
        measure::common(&centers, &radii, &contacts, domain, Some(psd), spec.contact_tolerance, &Default::default());
    let worst_out = worst_containment(&field, &centers, &radii);
    let times = Times {
        total: t_total.elapsed().as_secs_f64(),
        setup: Some(setup_s),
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
        mesh: built.mesh_report.clone(),
        sdf: built.sdf_stats.clone(),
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
