//! The metrics of a 3D advancing front's packing (one container, or the components of a
//! volume packed apart).

use super::RunOutput;
use crate::metrics::{measure, ComponentMetrics, DomainMetrics, Metrics, SdfMetrics, Times, VoxelMetrics};
use crate::scenario::{Af3dSpec, Scenario};
use grainpack_core::compact::CompactStats;
use grainpack_core::domain3::MeshReport;
use grainpack_core::metrics;
use grainpack_core::pack3d::Af3dStats;
use grainpack_core::psd::Psd;
use grainpack_core::spatial::Periodicity;
use std::time::Instant;

/// What the container's building reported.
pub(super) struct Setup {
    pub kind: &'static str,
    pub mesh: Option<MeshReport>,
    pub sdf: Option<SdfMetrics>,
    pub seconds: f64,
    /// A volume: its components and voxels.
    pub components: Option<ComponentMetrics>,
    pub voxels: Option<VoxelMetrics>,
}

/// A front's packing, before it is measured.
pub(super) struct Front3 {
    pub centers: Vec<[f64; 3]>,
    pub radii: Vec<f64>,
    pub stats: Af3dStats,
    pub partial: bool,
    pub compaction: Option<CompactStats>,
    /// Seconds of packing (and compaction).
    pub pack_s: f64,
    /// Worst relative protrusion of a sphere out of the container.
    pub worst_out: f64,
    /// The component of each sphere, when the container has several.
    pub component: Option<Vec<u32>>,
}

/// The metrics of a front's packing in a container of `measure`, `cell` and `bounds`.
pub(super) fn measure_front(
    scenario: &Scenario,
    spec: &Af3dSpec,
    psd: &Psd,
    front: Front3,
    setup: Setup,
    (volume, cell, (lo, hi)): (f64, Periodicity<3>, ([f64; 3], [f64; 3])),
    t_total: Instant,
) -> RunOutput {
    let t_metrics = Instant::now();
    let Front3 { centers, radii, stats, partial, compaction, pack_s, worst_out, component } = front;
    let contacts = metrics::contacts_in(&centers, &radii, spec.contact_tolerance, &cell);
    let domain = DomainMetrics {
        kind: setup.kind.to_string(),
        area: None,
        volume: Some(volume),
        components: setup.components,
        voxels: setup.voxels,
    };
    let (common, per) = measure::common(&centers, &radii, &contacts, domain, Some(psd), spec.contact_tolerance, &cell);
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
    RunOutput {
        dimension: 3,
        centers,
        radii,
        contacts,
        coordination: per,
        polygons: None,
        component,
        bounds: (lo, hi),
        metrics: m,
        partial,
    }
}
