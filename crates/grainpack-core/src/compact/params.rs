//! The compaction's settings ([`CompactParams`]) and its tuning constants.

use crate::dem::DemParams;
use crate::error::CoreError;
use serde::Serialize;

/// Solid fraction the packer's spheres are shrunk to aim at by default: well above what
/// the growth reaches before jamming in a container, so that the compaction starts far
/// past jamming and ends at it (the spheres the jam cannot hold go, by radius strata, see
/// [`super::removal`], and the holes they leave take back what fits). A deeper start
/// jams denser (docs/af3d.md has the measurements).
pub const AIM_DEFAULT: f64 = 0.75;
/// Radius growth of one growth stage (relative): larger than any shrink [`shrink_for`]
/// gives from a front's solid fraction, so the spheres reach their drawn radii in one
/// stage. Growing in small stages, each relaxed, jammed at the same solid fraction
/// (docs/af3d.md) for more steps.
pub(crate) const GROW_STEP: f64 = 0.1;
/// Steps of a growth stage's relaxation (it stops earlier once every overlap is below
/// [`STAGE_STOP`]): the settling that follows finishes the work.
pub(crate) const STAGE_STEPS: u32 = 300;
/// A growth stage's relaxation stops once every overlap is below this (relative to `r_i + r_j`).
pub(crate) const STAGE_STOP: f64 = 1e-3;
/// The settling relaxations stop once the largest overlap is below this (relative).
pub(crate) const FINAL_STOP: f64 = 1e-5;
/// A settling relaxation that stalls (see [`crate::dem::STALL_GAIN`]) above this largest
/// overlap is jammed: this many times its mean overlap per sphere is the share of spheres
/// removed (an overlap of `ε` on each of a sphere's contacts is a volume excess of about
/// the sum of its relative overlaps).
pub(crate) const REMOVE_PER_OVERLAP: f64 = 1.0;
/// Before a removal, every compressed sphere tries this many swaps of radius with a smaller
/// neighbour ([`crate::xps::swap`]) (docs/af3d.md: what more tries bought in density and
/// cost in steps).
pub(crate) const SWAP_TRIES: u32 = 32;
/// The swaps unjammed the packing when its mean overlap fell below this share of what it
/// was (or its largest below [`UNLOAD_FROM`]): no sphere goes this time.
pub(crate) const SWAP_EASED: f64 = 0.7;
/// Smallest share of the spheres one removal takes.
pub(crate) const REMOVE_SHARE_MIN: f64 = 1e-4;
/// Largest share of the spheres one removal takes (far past jamming the first removals
/// take many; the fills give back what the holes hold).
pub(crate) const REMOVE_SHARE_MAX: f64 = 0.2;
/// Default of the compaction's `relax.stall_steps`: a settling relaxation is jammed once
/// its largest overlap has not fallen by 2 % over this many steps (the removals and fills
/// that follow do more than longer waits: docs/af3d.md).
pub const SETTLE_STALL_STEPS: u32 = 50;
/// Quantiles by number, and as many by volume, that cut the radii into the strata whose
/// removals and put-backs are kept in balance ([`crate::psd::RadiusBalance`]): as many as
/// the bins of the PSD fidelity metric.
pub(crate) const FILL_STRATA: usize = 40;
/// How far a stratum's put-backs may run ahead of the others, in square roots of its
/// count: within the sampling noise of the stratum's count.
pub(crate) const FILL_SLACK: f64 = 1.0;
/// Default of [`CompactParams::settle_max`]: settling rounds at most.
pub const SETTLE_MAX: u32 = 30;
/// Over the last this many settling rounds, each removal at jamming takes twice the share
/// the one before would have (at most [`REMOVE_SHARE_MAX`]): a jam that outlasts the rounds
/// would leave the strict clean-up to take what it still holds, the fewest spheres that
/// leave no pair overlapping by more than its bound, which in a jammed packing is thousands
/// of spheres where removals by strata take tens (docs/af3d.md).
pub(crate) const REMOVE_RAMP_ROUNDS: u32 = 5;
/// Once the settling's largest overlap is below this, the packing unloads (below).
pub(crate) const UNLOAD_FROM: f64 = 1e-3;
/// The unload shrinks every radius by this times the mean overlap per sphere...
pub(crate) const UNLOAD_FACTOR: f64 = 4.0;
/// ...and by at most this (relative): the residual pressure of a packing at jamming, which
/// relaxations would take thousands of steps to clear, goes at once.
pub const UNLOAD_MAX: f64 = 2e-4;

/// Settings of a compaction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CompactParams {
    /// Solid fraction the shrunken packing is aimed at ([`shrink_for`]).
    pub aim: f64,
    /// The relaxation of every stage (FIRE, mesh walls, neighbour lists: [`crate::dem`]).
    pub relax: DemParams,
    /// Settling rounds at most at the drawn radii (each a relaxation, and at a jam the
    /// swaps, a removal and a fill; [`SETTLE_MAX`] by default).
    pub settle_max: u32,
}

impl Default for CompactParams {
    fn default() -> Self {
        CompactParams {
            aim: AIM_DEFAULT,
            relax: DemParams { stall_steps: SETTLE_STALL_STEPS, ..DemParams::default() },
            settle_max: SETTLE_MAX,
        }
    }
}

impl CompactParams {
    /// Every problem with these settings, the relaxation's keys named under `prefix` (the
    /// scenario's `method`), `aim` and `settle_max` by their field names (no scenario sets
    /// them); empty when they are usable.
    ///
    /// ```
    /// use grainpack_core::compact::CompactParams;
    /// assert!(CompactParams::default().problems("method").is_empty());
    /// let none = CompactParams { settle_max: 0, ..CompactParams::default() };
    /// let p = none.problems("method");
    /// assert_eq!(p.len(), 1);
    /// assert!(p[0].to_string().contains("settle_max"), "{}", p[0]);
    /// ```
    pub fn problems(&self, prefix: &str) -> Vec<CoreError> {
        let mut out = self.relax.problems(&format!("{prefix}.relax"));
        let a = self.aim;
        if !(a > 0.0 && a < 1.0) {
            out.push(CoreError::param("aim", format!("must lie in (0, 1), found {a}")));
        }
        if self.settle_max == 0 {
            out.push(CoreError::param("settle_max", "must be at least 1, found 0"));
        }
        out
    }
}

/// The factor the packer's radii are multiplied by so that, grown back to the drawn radii,
/// a packing of solid fraction `front` reaches `aim`: `(front / aim)^(1/D)`, at most 1.
///
/// ```
/// use grainpack_core::compact::shrink_for;
/// let s = shrink_for(0.6, 0.66, 3);
/// assert!((0.6 / s.powi(3) - 0.66).abs() < 1e-12);
/// assert_eq!(shrink_for(0.6, 0.5, 3), 1.0);
/// ```
pub fn shrink_for(front: f64, aim: f64, dimension: u8) -> f64 {
    (front / aim).powf(1.0 / f64::from(dimension)).min(1.0)
}
