//! The 3D advancing front in a volume: the solid phase split into its face-connected
//! components ([`volume_components`]), each packed by a front of its own, in parallel
//! ([`pack3d::pack_components`]); components too thin for the smallest radius are left
//! empty and counted.

use super::domains::{read_voxels, too_thin};
use super::front3_measure::{measure_front, Front3, Setup};
use super::xprotosphere::worst_containment;
use super::RunOutput;
use crate::error::GrainpackError;
use crate::metrics::ComponentMetrics;
use crate::scenario::{Af3dSpec, Scenario, VolumeSpec};
use grainpack_core::domain3::{volume_components, Domain3, VoxelVolume};
use grainpack_core::field::{Field, Field3};
use grainpack_core::pack3d::{self, Af3dComponent, Af3dParams, Af3dStats};
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::spatial::Periodicity;
use std::time::Instant;

/// Run the 3D advancing front in a volume.
pub(super) fn run_volume_front(
    scenario: &Scenario,
    spec: &Af3dSpec,
    psd: &Psd,
    v: &VolumeSpec,
    progress: &dyn Progress,
    t_total: Instant,
) -> Result<RunOutput, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    if spec.compact.is_some() {
        return Err(GrainpackError::unsupported(
            &file,
            "method.compact",
            "compaction is not available in a volume yet; pack the volume without compact".to_string(),
        ));
    }
    let t_setup = Instant::now();
    let (voxels, voxel_metrics) = read_voxels(scenario, v)?;
    let n = voxels.n;
    let parts = volume_components(&voxels.solid, n, v.voxel_size).map_err(core)?;
    drop(voxels);
    let components = parts.len();
    let volume: f64 = parts.iter().map(|p| p.volume()).sum();
    let deepest = parts.iter().map(|p| p.max_distance()).fold(0.0, f64::max);
    // (original component number, container) of the components a sphere fits in
    let fits: Vec<(u32, VoxelVolume)> = parts
        .into_iter()
        .enumerate()
        .filter(|(_, p)| p.max_distance() >= psd.r_min())
        .map(|(k, p)| (k as u32, p))
        .collect();
    if fits.is_empty() {
        return Err(too_thin(scenario, v, psd, deepest));
    }
    let params = component_params(scenario, spec, &fits)?;
    let fields: Vec<Field3<'_>> = fits.iter().map(|(_, p)| Field3(p)).collect();
    let refs: Vec<&dyn Field<3>> = fields.iter().map(|f| f as &dyn Field<3>).collect();
    let setup_s = t_setup.elapsed().as_secs_f64();

    let t_pack = Instant::now();
    let results = pack3d::pack_components(&refs, &params, psd, scenario.seed, progress).map_err(core)?;
    let mut front = Front3 {
        centers: Vec::new(),
        radii: Vec::new(),
        stats: Af3dStats::default(),
        partial: false,
        compaction: None,
        pack_s: 0.0,
        worst_out: 0.0,
        component: Some(Vec::new()),
    };
    let mut cm = ComponentMetrics { components, components_too_small: components - fits.len(), ..Default::default() };
    for (k, r) in results.into_iter().enumerate() {
        match r {
            Af3dComponent::Packed(p) => {
                front.worst_out = front.worst_out.max(worst_containment(&fields[k], &p.centers, &p.radii));
                cm.components_packed += 1;
                cm.component_particles.push((fits[k].0, p.centers.len()));
                cm.component_time_s.push((fits[k].0, p.stats.generation_s + p.stats.reseed_s));
                front.stats.accumulate(&p.stats);
                front.partial |= p.partial;
                if let Some(c) = front.component.as_mut() {
                    c.extend(std::iter::repeat_n(fits[k].0, p.centers.len()));
                }
                front.centers.extend(p.centers);
                front.radii.extend(p.radii);
            }
            Af3dComponent::TooSmall(_) => cm.components_too_small += 1,
        }
    }
    front.pack_s = t_pack.elapsed().as_secs_f64();
    let setup = Setup {
        kind: "volume",
        mesh: None,
        sdf: None,
        seconds: setup_s,
        components: Some(cm),
        voxels: Some(voxel_metrics),
    };
    let bounds = ([0.0; 3], n.map(|x| x as f64 * v.voxel_size));
    Ok(measure_front(scenario, spec, psd, front, setup, (volume, Periodicity::default(), bounds), t_total))
}

/// The front's parameters in each component: the scenario's `seed_position` only in the
/// component that holds it (refused when none does).
fn component_params(
    scenario: &Scenario,
    spec: &Af3dSpec,
    fits: &[(u32, VoxelVolume)],
) -> Result<Vec<Af3dParams>, GrainpackError> {
    let seed = spec.params.seed_position;
    let params: Vec<Af3dParams> = fits
        .iter()
        .map(|(_, p)| {
            let mut q = spec.params.clone();
            q.seed_position = seed.filter(|&s| p.signed_distance(s) > 0.0);
            q
        })
        .collect();
    if let Some(s) = seed {
        if params.iter().all(|q| q.seed_position.is_none()) {
            return Err(GrainpackError::unsupported(
                &scenario.display_file(),
                "domain.seed_position",
                format!("{s:?} is not inside a component of the solid phase that holds a sphere of the distribution"),
            ));
        }
    }
    Ok(params)
}
