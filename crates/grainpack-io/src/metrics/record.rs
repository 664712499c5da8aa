//! The `metrics.json` record: the keys every run has, whatever its method and dimension.

use super::methods::{AdvancingFrontMetrics, DistanceFieldMetrics, SdfMetrics, TargetMetrics};
use grainpack_core::compact::CompactStats;
use grainpack_core::domain3::MeshReport;
use grainpack_core::metrics::OverlapStats;
use grainpack_core::pack3d::Af3dStats;
use grainpack_core::psd::PsdFidelity;
use grainpack_core::xps::XpsStats;
use serde::Serialize;

/// Everything `metrics.json` holds (`docs/metrics.md` documents every key), for every
/// algorithm and dimension: the keys a quantity has are the same in 2D and 3D, and the
/// sections of one method (`None` here) are absent from the file.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Metrics {
    /// The scenario's name (absent for particles measured with [`super::measure`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The grainpack version that wrote the record.
    pub grainpack_version: String,
    /// 2 (disks) or 3 (spheres).
    pub dimension: u8,
    /// The scenario's seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// `advancing-front` or `xprotosphere`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub algorithm: Option<String>,
    /// The advancing front's variant (`AFMesh`, `AF16`, ...).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// True when the run was interrupted and these are the particles placed so far.
    pub partial: bool,
    /// Number of particles.
    pub n: usize,
    /// The container.
    pub domain: DomainMetrics,
    /// Solid fraction: particle area (volume) over the container's.
    pub density: f64,
    /// `1 - density`.
    pub porosity: f64,
    /// Mean contacts per particle.
    pub coordination: f64,
    /// Relative gap below which two particles are in contact.
    pub contact_threshold: f64,
    /// Number of contacts.
    pub contacts: usize,
    /// Eigenvalues of the fabric tensor, ascending (`dimension` of them).
    pub fabric_eigenvalues: Vec<f64>,
    /// 2D: the histogram of contact directions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_angles: Option<ContactAngles>,
    /// Overlaps between particles.
    pub overlap: OverlapStats,
    /// XProtoSphere: the largest depth of a particle across the container wall, relative
    /// to its radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub containment_worst_rel: Option<f64>,
    /// Fidelity of the radii to the target distribution (absent for constant radii or
    /// without a target).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub psd: Option<PsdFidelity>,
    /// The radii placed.
    pub radius: RadiusSummary,
    /// The advancing front's counters (its keys sit at the top level).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub advancing_front: Option<AdvancingFrontMetrics>,
    /// The advancing front in a polygon or image: its distance fields.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance_field: Option<DistanceFieldMetrics>,
    /// XProtoSphere's counters.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub xprotosphere: Option<XpsStats>,
    /// The 3D advancing front's counters.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front3d: Option<Af3dStats>,
    /// The 3D advancing front with `compact = true`: the growth towards jamming.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compaction: Option<CompactStats>,
    /// `[target]`: the shrink and the shake.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<TargetMetrics>,
    /// A tiled run (`[parallel]`): the layout, the engine and what each tile did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tiles: Option<TilesMetrics>,
    /// XProtoSphere in a mesh: what the checks found and repaired.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshReport>,
    /// XProtoSphere: the discrete distance field (2D, any container; 3D, a mesh).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sdf: Option<SdfMetrics>,
    /// Wall-clock times in seconds.
    pub time_s: Times,
}

/// The container of a packing.
#[derive(Debug, Clone, Default, Serialize)]
pub struct DomainMetrics {
    /// The scenario's `domain.type` (`box`, `circle`, `polygon`, `image`, `sphere`,
    /// `cylinder`, `mesh`), or `measure` for a container given by its measure only.
    #[serde(rename = "type")]
    pub kind: String,
    /// 2D: the container's area.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub area: Option<f64>,
    /// 3D: the container's volume.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub volume: Option<f64>,
    /// The advancing front in a polygon, image or volume: its connected components.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub components: Option<ComponentMetrics>,
    /// A volume: its voxels.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub voxels: Option<VoxelMetrics>,
}

/// The voxels of a volume container (the crop the scenario names).
#[derive(Debug, Clone, Default, Serialize)]
pub struct VoxelMetrics {
    /// Voxels of the crop, `nx * ny * nz`.
    pub voxels: usize,
    /// `[nx, ny, nz]` of the crop.
    pub voxel_shape: [usize; 3],
    /// Solid voxels.
    pub solid_voxels: usize,
    /// Solid voxels over all voxels of the crop.
    pub solid_voxel_fraction: f64,
    /// Edge of a voxel.
    pub voxel_size: f64,
}

/// The connected components of a polygon, image or volume container (advancing front).
#[derive(Debug, Clone, Default, Serialize)]
pub struct ComponentMetrics {
    /// Components of the container.
    pub components: usize,
    /// Components that were packed.
    pub components_packed: usize,
    /// Components too small for the distribution, left empty.
    pub components_too_small: usize,
    /// `(component, particles)` of each packed component.
    pub component_particles: Vec<(u32, usize)>,
    /// `(component, seconds)` the front spent in each packed component.
    pub component_time_s: Vec<(u32, f64)>,
    /// Holes of all components together.
    pub holes: usize,
    /// Boundary segments of all components together.
    pub segments: usize,
}

/// The histogram of 2D contact directions.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ContactAngles {
    /// Width of a bin in degrees.
    pub bin_width_deg: f64,
    /// Contacts per bin over `[0, 360)`, each contact in its direction and the opposite one.
    pub counts: Vec<u64>,
}

/// Smallest, largest and mean radius.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct RadiusSummary {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
}

impl RadiusSummary {
    /// The summary of `radii` (zeros when empty).
    pub fn of(radii: &[f64]) -> Self {
        if radii.is_empty() {
            return RadiusSummary::default();
        }
        RadiusSummary {
            min: radii.iter().copied().fold(f64::INFINITY, f64::min),
            max: radii.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean: radii.iter().sum::<f64>() / radii.len() as f64,
        }
    }
}

/// Wall-clock times in seconds: `total` and `metrics` always, the rest per method.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Times {
    /// The whole run.
    pub total: f64,
    /// Building the container (and its distance field).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub setup: Option<f64>,
    /// The packer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub packing: Option<f64>,
    /// Computing these metrics.
    pub metrics: f64,
    /// Advancing front: its phases.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub advancing_front: Option<AdvancingFrontTimes>,
    /// XProtoSphere: its phases.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub xprotosphere: Option<XpsTimes>,
}

/// The advancing front's phases, in seconds.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct AdvancingFrontTimes {
    pub generation: f64,
    pub relocation: f64,
    pub boundary: f64,
    pub densify: f64,
    pub reseed: f64,
}

/// XProtoSphere's phases, in seconds.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct XpsTimes {
    pub prototypes: f64,
    pub insertion: f64,
    pub relaxation: f64,
}

impl Metrics {
    /// The record as a JSON value (keys sorted), as `metrics.json` holds it before the
    /// run's `scenario` is added.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

/// The `tiles` section of a tiled run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TilesMetrics {
    /// Tiles along each axis.
    pub layout: Vec<usize>,
    /// Number of tiles, and of phases they packed in.
    pub count: usize,
    pub phases: usize,
    /// `local` or `dask`; threads or worker processes (neither changes the packing).
    pub engine: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub workers: Option<usize>,
    /// The Parquet dataset folder, relative to the run folder.
    pub dataset: String,
    /// Particles per tile, in tile order.
    pub particles: Vec<usize>,
    /// Halo particles each tile packed against.
    pub halo: Vec<usize>,
    /// Seconds each tile took (its task's own time).
    pub seconds: Vec<f64>,
    /// 2D: the contact mesh's polygons by number of sides, over all tiles.
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub polygons: std::collections::BTreeMap<usize, usize>,
    /// The largest peak resident memory of any process of the run (the tiles' workers and
    /// the merge), in bytes; absent where the system does not tell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_process_bytes: Option<u64>,
}
