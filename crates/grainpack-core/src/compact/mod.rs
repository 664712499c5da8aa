//! Compaction towards jamming (issue 30's `method.compact`): a packer packs the drawn radii
//! shrunk by a factor `s` ([`shrink_for`]), then every sphere grows back to its drawn radius
//! in stages, each followed by the relaxation of [`crate::dem`] (FIRE, mesh walls, Verlet
//! lists), which pushes the spheres into the denser arrangement the growth needs. A
//! constructive packing starts near solid fraction 0.58-0.60, so the growth is a few
//! percent of the radius instead of XProtoSphere's hundreds of insert-and-relax rounds.
//!
//! Where the packing is jammed (a settling relaxation stalls with overlaps left), the
//! spheres that cannot be held go, by radius strata ([`removal`]), so that the radii still
//! follow the distribution, and it settles again. Near the end, the residual pressure of
//! the jammed packing goes by an unload (every radius gives up a few times the mean
//! overlap, at most [`UNLOAD_MAX`]), then a last relaxation with exact walls and the strict
//! clean-up of XProtoSphere (spheres across the wall pushed in, pairs overlapping by more
//! than [`crate::xps::FINAL_OVERLAP_MAX`] relieved of a sphere) make containment and the
//! overlap bound invariants of the result.
//!
//! ```
//! use grainpack_core::compact::{self, CompactParams};
//! use grainpack_core::domain3::Box3;
//! use grainpack_core::field::Field3;
//! use grainpack_core::progress::NoProgress;
//! // a loose cubic lattice of radius 0.09 spheres, grown to radius 0.1
//! let cube = Box3::new([0.0; 3], [1.0; 3]).unwrap();
//! let mut centers = Vec::new();
//! for i in 0..5 { for j in 0..5 { for k in 0..5 {
//!     centers.push([0.1 + 0.2 * i as f64, 0.1 + 0.2 * j as f64, 0.1 + 0.2 * k as f64]);
//! }}}
//! let radii = vec![0.09; centers.len()];
//! let mut rng = grainpack_core::rng_from_seed(1);
//! let c = compact::compact(centers, radii, 0.9, (0.1, 0.1), &Field3(&cube), &CompactParams::default(), &mut rng, &NoProgress);
//! assert!(c.radii.iter().all(|&r| (r - 0.1).abs() < 1e-12));
//! assert!(!c.partial && c.stats.max_overlap_end < 1e-4);
//! ```

mod params;
pub(crate) mod removal;
mod stats;

pub use params::{shrink_for, CompactParams, AIM_DEFAULT, UNLOAD_MAX};
pub use stats::CompactStats;

use params::{
    FINAL_STOP, GROW_STEP, REMOVE_PER_OVERLAP, REMOVE_SHARE_MAX, REMOVE_SHARE_MIN, SETTLE_MAX, STAGE_STEPS, STAGE_STOP,
    SWAP_EASED, SWAP_TRIES, UNLOAD_FACTOR, UNLOAD_FROM,
};
use removal::{retain_unmarked, strata_to_remove};

use crate::dem::{DemParams, RelaxStats, Relaxation, EXACT_TAIL_STEPS};
use crate::field::Field;
use crate::metrics::solid_fraction;
use crate::progress::Progress;
use crate::xps::swap::swap_sweep;
use crate::xps::{push_inside, remove_overlapping_in, RemovalPolicy, FINAL_OVERLAP_MAX};
use crate::Rng;
use std::time::Instant;

/// A compacted packing.
#[derive(Debug, Clone, PartialEq)]
pub struct Compacted<const D: usize> {
    pub centers: Vec<[f64; D]>,
    /// The drawn radii (scaled by `stats.scale_reached` when interrupted).
    pub radii: Vec<f64>,
    pub stats: CompactStats,
    /// True when cancelled before the spheres reached their drawn radii.
    pub partial: bool,
}

/// Grow spheres packed at `scale` times their drawn radii (`radii`, as packed) back to the
/// drawn radii in `field`, relaxing after every stage (see the module's documentation).
/// `bounds` is the distribution's `(r_min, r_max)`: a drawn radius recovered by dividing by
/// `scale` is clamped into it (a last-digit rounding must not leave the distribution).
#[allow(clippy::too_many_arguments)]
pub fn compact<const D: usize, F: Field<D>>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    scale: f64,
    bounds: (f64, f64),
    field: &F,
    params: &CompactParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Compacted<D> {
    let t = Instant::now();
    let mut g = Growth {
        drawn: radii.iter().map(|r| (r / scale).clamp(bounds.0, bounds.1)).collect(),
        centers,
        scale,
        field,
        relax: params.relax,
        bounds,
        stats: CompactStats {
            scale_start: scale,
            solid_fraction_start: solid_fraction::<D>(&radii, field.measure()),
            ..Default::default()
        },
    };
    g.sort_spatially();
    let grown = g.grow(progress);
    if grown {
        g.finish(rng, progress);
    }
    g.stats.scale_reached = g.scale;
    g.stats.time_s = t.elapsed().as_secs_f64();
    let radii = g.current();
    Compacted { centers: g.centers, radii, stats: g.stats, partial: !grown || progress.cancelled() }
}

/// The state of a compaction.
struct Growth<'a, const D: usize, F: Field<D>> {
    centers: Vec<[f64; D]>,
    /// The radii the spheres grow to.
    drawn: Vec<f64>,
    /// The current radii are `drawn` times this.
    scale: f64,
    field: &'a F,
    relax: DemParams,
    /// The distribution's `(r_min, r_max)`.
    bounds: (f64, f64),
    stats: CompactStats,
}

impl<const D: usize, F: Field<D>> Growth<'_, D, F> {
    fn current(&self) -> Vec<f64> {
        if self.scale == 1.0 {
            self.drawn.clone()
        } else {
            self.drawn.iter().map(|r| r * self.scale).collect()
        }
    }

    /// Relax at the current radii with `dem`, ending with `tail` exact-wall steps.
    fn relax(&mut self, dem: DemParams, tail: u32, stall: bool, progress: &dyn Progress) -> RelaxStats {
        let radii = self.current();
        let mut r = Relaxation::new(std::mem::take(&mut self.centers), &radii, self.field, dem);
        let st = r.run_with_tail(progress, tail, stall);
        self.centers = r.x;
        self.stats.steps += u64::from(st.steps);
        st
    }

    /// Remove `share` of the spheres by radius strata.
    fn remove(&mut self, share: f64, rng: &mut Rng) {
        let count = ((share * self.centers.len() as f64).ceil() as usize).max(1);
        let gone = strata_to_remove(&self.centers, &self.current(), count, &self.field.periodicity(), rng);
        retain_unmarked(&mut self.centers, &gone);
        retain_unmarked(&mut self.drawn, &gone);
        self.stats.removed += gone.iter().filter(|&&g| g).count() as u64;
    }

    /// The growth stages up to the drawn radii. False when interrupted (the state is then
    /// the last completed stage's).
    fn grow(&mut self, progress: &dyn Progress) -> bool {
        let stage =
            DemParams { stop_overlap: self.relax.stop_overlap.max(STAGE_STOP), steps: STAGE_STEPS, ..self.relax };
        while self.scale < 1.0 {
            let saved = (self.centers.clone(), self.drawn.clone(), self.scale);
            self.scale = (self.scale * (1.0 + GROW_STEP)).min(1.0);
            self.relax(stage, 0, false, progress);
            self.stats.stages += 1;
            if progress.cancelled() {
                (self.centers, self.drawn, self.scale) = saved;
                return false;
            }
            progress.update("compaction", (self.scale * 1000.0).round() as u64, 1000);
        }
        true
    }

    /// At the drawn radii: settle (removing by strata while jammed), unload, a last
    /// relaxation with exact walls, and the strict clean-up.
    fn finish(&mut self, rng: &mut Rng, progress: &dyn Progress) {
        let dem = DemParams { stop_overlap: FINAL_STOP, ..self.relax };
        let mut st = self.relax(dem, 0, true, progress);
        for _ in 1..SETTLE_MAX {
            if st.max_overlap_end <= UNLOAD_FROM || progress.cancelled() {
                break;
            }
            // stopped short of its step budget with overlaps left: stalled, jammed
            if st.steps < dem.steps {
                // first the compressed spheres trade radii with smaller neighbours where that
                // lowers the overlap energy (the radii's multiset kept); only if that does not
                // unjam the packing do spheres go
                let sw = swap_sweep(&self.centers, &mut self.drawn, self.field, SWAP_TRIES, rng);
                self.stats.swapped += u64::from(sw.swapped);
                let after = self.relax(dem, 0, true, progress);
                let eased =
                    after.max_overlap_end <= UNLOAD_FROM || after.mean_overlap_end < SWAP_EASED * st.mean_overlap_end;
                st = after;
                if eased || progress.cancelled() {
                    continue;
                }
                self.stats.jams += 1;
                self.remove((REMOVE_PER_OVERLAP * st.mean_overlap_end).clamp(REMOVE_SHARE_MIN, REMOVE_SHARE_MAX), rng);
            }
            st = self.relax(dem, 0, true, progress);
        }
        if st.max_overlap_end > 2.0 * FINAL_STOP && !progress.cancelled() {
            let u = (UNLOAD_FACTOR * st.mean_overlap_end).min(UNLOAD_MAX);
            let floor = self.bounds.0;
            self.drawn.iter_mut().for_each(|r| *r = (*r * (1.0 - u)).max(floor.min(*r)));
            self.stats.unload = u;
        }
        st = self.relax(dem, EXACT_TAIL_STEPS, true, progress);
        // the strict clean-up (the drawn radii are the radii now: the scale is 1)
        let (c, r, outside, gone) =
            push_inside(std::mem::take(&mut self.centers), std::mem::take(&mut self.drawn), self.field);
        let (c, r, removed, _) =
            remove_overlapping_in(c, r, FINAL_OVERLAP_MAX, RemovalPolicy::Smaller, &self.field.periodicity());
        (self.centers, self.drawn) = (c, r);
        self.stats.pushed_inside = outside;
        self.stats.removed_cleanup = gone + removed;
        self.stats.max_overlap_end = st.max_overlap_end;
        self.stats.mean_overlap_end = st.mean_overlap_end;
    }

    /// Order the spheres along a Morton curve (neighbours close in memory for the
    /// relaxation's lists; a constructive packer's order follows its front instead).
    fn sort_spatially(&mut self) {
        let (lo, _) = self.field.bounds();
        let cell = 2.0 * self.drawn.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let order = crate::spatial::morton_order(&self.centers, lo, cell);
        self.centers = order.iter().map(|&i| self.centers[i]).collect();
        self.drawn = order.iter().map(|&i| self.drawn[i]).collect();
    }
}
