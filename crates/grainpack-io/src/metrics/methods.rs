//! The sections of `metrics.json` that one method writes.

use grainpack_core::domain3::SdfBuildStats;
use serde::Serialize;
use std::collections::BTreeMap;

/// The advancing front's counters (2D), at the top level of `metrics.json`.
#[derive(Debug, Clone, Default, Serialize)]
pub struct AdvancingFrontMetrics {
    /// Void polygons of the contact mesh by number of sides (the key, as a string).
    pub polygons: BTreeMap<String, usize>,
    /// Void polygons (those around holes of the container left out).
    pub polygon_count: usize,
    /// Polygons around holes of the container.
    pub hole_polygons: usize,
    /// Mean porosity of the void polygons.
    pub polygon_mean_porosity: f64,
    /// Particles relocated to close a gap of the front.
    pub relocations: u64,
    /// Placements undone.
    pub rollbacks: u64,
    /// Sizes of the front's queues.
    pub queue_sizes: QueueSizes,
    /// The densification pass, when the scenario asks for it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub densify: Option<DensifyMetrics>,
    /// Particles each kind of insertion placed.
    pub insertions: InsertionCounts,
    /// The front's own counters.
    pub front: FrontCounters,
    /// Bytes held by the packer's structures.
    pub memory_bytes: MemoryBytes,
}

/// Sizes of the advancing front's queues.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct QueueSizes {
    /// The previous front at the end.
    pub prev: usize,
    /// The new front at the end.
    pub new: usize,
    /// The largest previous front.
    pub prev_max: usize,
}

/// What the densification pass added.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct DensifyMetrics {
    pub particles_before: u64,
    pub particles_added: u64,
    pub mean_radius_before: f64,
    pub mean_radius_after: f64,
    /// Share of the particles below the distribution's smallest radius.
    pub fraction_below_psd_min: f64,
}

/// Particles each kind of insertion placed.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct InsertionCounts {
    pub holes: u64,
    pub boundary: u64,
    pub wall: u64,
    pub densify_holes: u64,
    pub densify_boundary: u64,
    /// Fronts started in regions the first front left empty (behind necks).
    pub reseed: u64,
}

/// The advancing front's own counters.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct FrontCounters {
    pub iterations: u64,
    pub rejected_radii: u64,
    pub front_removals: u64,
    pub inside_insertions: u64,
    pub reseeded_fronts: u64,
}

/// Bytes held by the packer's structures.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct MemoryBytes {
    /// The contact mesh.
    pub mesh: usize,
}

/// The adaptive distance fields of a polygon or image container, summed over its
/// components.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct DistanceFieldMetrics {
    pub nodes: usize,
    pub leaves: FieldLeaves,
    pub candidates: usize,
    /// The deepest level over the components.
    pub depth: u32,
    pub exact_samples: usize,
    /// Build times summed over the components, in seconds.
    pub build_s_sum: f64,
    pub memory_bytes: usize,
    /// Distance from the boundary within which distances are exact.
    pub exact_band: f64,
}

/// Leaves of the adaptive distance fields by kind.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct FieldLeaves {
    pub outer: usize,
    pub far: usize,
    pub affine: usize,
    pub exact: usize,
}

/// XProtoSphere's discrete distance field.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum SdfMetrics {
    /// 3D: the field of a triangle mesh.
    Mesh(SdfBuildStats),
    /// 2D: a uniform grid sampled from the container.
    Grid {
        /// Cells along the longest side.
        cells: usize,
        /// Side of a cell.
        cell: f64,
    },
}

/// `[target]`: the dense pass that was shrunk and the shake that evened it out.
#[derive(Debug, Clone, Default, Serialize)]
pub struct TargetMetrics {
    /// The solid fraction asked for.
    pub solid_fraction: f64,
    /// The factor every radius of the dense pass was multiplied by.
    pub scale: f64,
    /// Dense passes packed (each corrects the scale from the density the last one reached).
    pub passes: u32,
    /// The shake (absent with `shake = 0`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shake: Option<ShakeMetrics>,
}

/// What the shake of a `[target]` specimen did.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ShakeMetrics {
    /// Sweeps run.
    pub sweeps: u32,
    /// Share of the moves kept.
    pub accepted: f64,
    /// Drift field solves.
    pub drift_solves: u32,
    /// Root mean square displacement of the particles, over their mean radius.
    pub rms_displacement_rel: f64,
    /// Wall-clock seconds (the container built again included).
    pub seconds: f64,
}
