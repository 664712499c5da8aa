//! Runner glue for the 3D advancing front: build the container (3D primitives, or a
//! triangle mesh with its discrete signed distance field), pack it with
//! [`grainpack_core::pack3d::pack`], and measure (volumes, packed by component, in
//! [`super::volume3d`]).

use super::domains::build_domain_3d;
use super::front3_measure::{measure_front, Front3, Setup};
use super::volume3d::run_volume_front;
use super::xprotosphere::worst_containment;
use super::RunOutput;
use crate::error::GrainpackError;
use crate::scenario::{Af3dSpec, DomainSpec, Scenario, XpsSpec};
use grainpack_core::compact;
use grainpack_core::field::{Field, Field3, PeriodicField};
use grainpack_core::pack3d::{self, Af3dPacking, Af3dParams};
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
        let seconds = t_setup.elapsed().as_secs_f64();
        let setup = Setup { kind: "periodic", mesh: None, sdf: None, seconds, components: None, voxels: None };
        return pack_and_measure(scenario, spec, psd, &cell, setup, progress, t_total);
    }
    if let DomainSpec::Volume(v) = &scenario.domain.spec {
        return run_volume_front(scenario, spec, psd, v, progress, t_total);
    }
    // the mesh field's resolution follows the same automatic rule as XProtoSphere's
    let built = build_domain_3d(scenario, &XpsSpec::default(), psd)?;
    let field = Field3(built.domain.as_ref());
    let setup = Setup {
        kind: built.domain.kind(),
        mesh: built.mesh_report.clone(),
        sdf: built.sdf_stats.clone(),
        seconds: t_setup.elapsed().as_secs_f64(),
        components: None,
        voxels: None,
    };
    pack_and_measure(scenario, spec, psd, &field, setup, progress, t_total)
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
    let front = pack_front(scenario, spec, psd, field, progress)?;
    let container = (field.measure(), field.periodicity(), field.bounds());
    Ok(measure_front(scenario, spec, psd, front, setup, container, t_total))
}

/// The front (and the compaction, when asked for) in `field`.
fn pack_front<F: Field<3>>(
    scenario: &Scenario,
    spec: &Af3dSpec,
    psd: &Psd,
    field: &F,
    progress: &dyn Progress,
) -> Result<Front3, GrainpackError> {
    let file = scenario.display_file();
    let mut rng = rng_from_seed(scenario.seed);
    let t_pack = Instant::now();
    // one front alone (and its pilot): half of each scan on a second core where there is one
    let params = Af3dParams { scan_helper: rayon::current_num_threads() >= 2, ..spec.params.clone() };
    // with compaction the front packs the radii shrunk so that, grown back, they aim at
    // the compaction's solid fraction
    let shrink = match spec.compact {
        Some(c) => {
            let mut pilot_rng = rng_from_seed(scenario.seed ^ PILOT_SEED_MIX);
            let front = pack3d::pilot_solid_fraction(psd, &params, &mut pilot_rng)
                .map_err(|e| GrainpackError::core(&file, e))?;
            compact::shrink_for(front, c.aim, 3)
        }
        None => 1.0,
    };
    let packed_psd =
        if shrink < 1.0 { psd.scaled(shrink).map_err(|e| GrainpackError::core(&file, e))? } else { psd.clone() };
    let packing =
        pack3d::pack(field, &packed_psd, &params, &mut rng, progress).map_err(|e| GrainpackError::core(&file, e))?;
    let Af3dPacking { centers, radii, stats, mut partial } = packing;
    let mut compaction = None;
    let (centers, radii) = match spec.compact {
        Some(cp) if !partial => {
            let bounds = (psd.r_min(), psd.r_max());
            let holes = pack3d::FrontFill { field, params: &spec.params };
            let c = compact::compact(centers, radii, shrink, bounds, field, &cp, Some(&holes), &mut rng, progress);
            partial = c.partial;
            compaction = Some(c.stats);
            (c.centers, c.radii)
        }
        _ => (centers, radii),
    };
    let pack_s = t_pack.elapsed().as_secs_f64();
    let worst_out = worst_containment(field, &centers, &radii);
    Ok(Front3 { centers, radii, stats, partial, compaction, pack_s, worst_out, component: None })
}
