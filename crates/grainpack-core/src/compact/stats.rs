//! What a compaction did (for `metrics.json`).

use serde::Serialize;

/// Counters of a compaction.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CompactStats {
    /// The radius factor the packer packed at (the spheres grow from it to 1).
    pub scale_start: f64,
    /// The factor reached (1 unless interrupted).
    pub scale_reached: f64,
    /// Solid fraction before the growth (the packer's spheres at `scale_start`).
    pub solid_fraction_start: f64,
    /// Growth stages run.
    pub stages: u32,
    /// Relaxation steps over the compaction.
    pub steps: u64,
    /// Settling rounds run at the drawn radii (at most [`super::CompactParams::settle_max`]).
    pub settle_rounds: u32,
    /// Times the growth met jamming.
    pub jams: u32,
    /// Radius swaps made at jamming.
    pub swapped: u64,
    /// Spheres removed at jamming (by radius strata).
    pub removed: u64,
    /// Removed spheres put back into holes ([`super::HoleFill`]).
    pub refilled: u64,
    /// Spheres the strict clean-up found across the wall (and moved inside), and those it
    /// removed (still across, or overlapping by more than the clean-up's bound).
    pub pushed_inside: u32,
    pub removed_cleanup: u32,
    /// The relative radius every sphere gave up to unload a jammed end (0: none).
    pub unload: f64,
    /// Largest and mean relative overlap after the final relaxation (before the clean-up).
    pub max_overlap_end: f64,
    pub mean_overlap_end: f64,
    /// Seconds spent.
    pub time_s: f64,
    /// Of those: in relaxations, in radius swaps and in refills.
    pub time_relax_s: f64,
    pub time_swap_s: f64,
    pub time_fill_s: f64,
}
