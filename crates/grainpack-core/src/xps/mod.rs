//! XProtoSphere (Wang, Fujisawa and Mikawa, *The Visual Computer* 2023, sections 4.1-4.4,
//! Algorithms 2 and 3): size-distribution-driven sphere packing in any container, with a
//! discrete-element relaxation between insertions. Generic over the dimension: `D = 3`
//! packs spheres in meshes and primitives, `D = 2` disks in any [`crate::domain::Domain2`]
//!
//! The stages, one file each: [`params`] (the settings and their one validation),
//! [`grid`] (the prototype grid), [`rounds`] (the round loop), [`prototype`] (a
//! prototype's walk), [`insertion`] (the filter and the greedy insertion), [`targets`]
//! (target radii by the distribution's bins), [`local`] (the local relaxation of small
//! rounds), [`inflation`] and [`swap`] (compression by inflation), [`cleanup`] (the final
//! passes and the strict clean-up), [`stats`] (the run's counters), [`measure`] (the two
//! figures the rounds track). The tuning constants, and what was measured when each was
//! chosen, are tabled in `docs/xps-tuning.md`.

pub mod cleanup;
pub mod grid;
pub mod inflation;
pub mod insertion;
pub mod local;
pub mod measure;
pub mod params;
pub mod prototype;
mod relax;
pub mod rounds;
pub mod stats;
pub mod swap;
pub mod targets;
#[cfg(test)]
mod tests;

pub use cleanup::{
    push_inside, remove_overlapping, remove_overlapping_in, remove_worst, remove_worst_in, RemovalPolicy,
    CONTAINMENT_SLACK, FINAL_OVERLAP_MAX,
};
pub use measure::{mean_overlap, mean_overlap_in, solid_fraction};
pub use params::{validate, XpsParams, INFLATE_DEFAULT, INFLATE_MAX, RELAX_STOP_OVERLAP};
pub use stats::XpsStats;

use crate::field::Field;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::{CoreError, Rng};

/// A packing.
#[derive(Debug, Clone)]
pub struct XpsPacking<const D: usize> {
    pub centers: Vec<[f64; D]>,
    pub radii: Vec<f64>,
    pub partial: bool,
    pub stats: XpsStats,
}

/// Pack `field` with radii from `psd` (XProtoSphere, Algorithms 2 and 3).
pub fn pack<const D: usize, F: Field<D>>(
    field: &F,
    psd: &Psd,
    params: &XpsParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<XpsPacking<D>, CoreError> {
    rounds::pack_with(field, psd, params, inflation::InflateLimits::default(), rng, progress)
}
