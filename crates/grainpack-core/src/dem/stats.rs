//! What a relaxation did.

use serde::Serialize;

/// What a relaxation did.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct RelaxStats {
    pub steps: u32,
    /// Particles that were free to move (not held).
    pub moving: u32,
    pub dt: f64,
    pub neighbor_rebuilds: u32,
    pub max_overlap_start: f64,
    pub max_overlap_end: f64,
    /// Mean over the particles of `Σ_pairs δ / (r_i + r_j)` at the end (the pressure a
    /// jammed packing keeps; each pair counted once).
    pub mean_overlap_end: f64,
    /// Energies at the start and end (NaN where not measured: [`super::Relaxation::measure_energy`]).
    pub energy_start: f64,
    pub energy_end: f64,
}
