//! Compaction towards jamming (issue 30's `method.compact`): a packer packs the drawn radii
//! shrunk by a factor `s` ([`shrink_for`]), then every sphere grows back to its drawn radius
//! in stages, each followed by the relaxation of [`crate::dem`] (FIRE, mesh walls, Verlet
//! lists), which pushes the spheres into the denser arrangement the growth needs. A
//! constructive packing starts near solid fraction 0.58-0.60, so the growth is a few
//! percent of the radius instead of XProtoSphere's hundreds of insert-and-relax rounds.
//!
//! Where the packing is jammed (a settling relaxation stalls with overlaps left), the
//! spheres that cannot be held go, by radius strata ([`removal`]), so that the radii still
//! follow the distribution, and it settles again; with a [`HoleFill`], the holes the
//! settling leaves around them then take back those of the removed radii that fit, as a
//! [`crate::psd::RadiusBalance`] allows. Near the end, the residual pressure of the jammed
//! packing goes by an unload (every radius gives up a few times the mean overlap, at most
//! [`UNLOAD_MAX`]), then a last relaxation with exact walls and the strict clean-up
//! (spheres across the wall pushed in, then the fewest spheres that leave no pair
//! overlapping by more than [`crate::xps::FINAL_OVERLAP_MAX`]) make containment and the
//! overlap bound invariants of the result; a last fill of the holes it left follows.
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
//! let c = compact::compact(centers, radii, 0.9, (0.1, 0.1), &Field3(&cube), &CompactParams::default(), None, &mut rng, &NoProgress);
//! assert!(c.radii.iter().all(|&r| (r - 0.1).abs() < 1e-12));
//! assert!(!c.partial && c.stats.max_overlap_end < 1e-4);
//! ```

mod params;
pub(crate) mod removal;
mod stats;

pub use params::{shrink_for, CompactParams, AIM_DEFAULT, SETTLE_MAX, SETTLE_STALL_STEPS, UNLOAD_MAX};
pub use stats::CompactStats;

use params::{
    FILL_SLACK, FILL_STRATA, FINAL_STOP, GROW_STEP, REMOVE_PER_OVERLAP, REMOVE_RAMP_ROUNDS, REMOVE_SHARE_MAX,
    REMOVE_SHARE_MIN, STAGE_STEPS, STAGE_STOP, SWAP_EASED, SWAP_TRIES, UNLOAD_FACTOR, UNLOAD_FROM,
};
use removal::{cover_overlaps, retain_unmarked, strata_to_remove};

use crate::dem::{DemParams, RelaxStats, Relaxation, EXACT_TAIL_STEPS};
use crate::field::Field;
use crate::metrics::solid_fraction;
use crate::progress::Progress;
use crate::psd::RadiusBalance;
use crate::xps::swap::swap_sweep;
use crate::xps::{push_inside, FINAL_OVERLAP_MAX};
use crate::Rng;
use std::time::Instant;

/// Puts spheres of given radii back into the holes of a packing, inside the container (the
/// 3D front's [`crate::pack3d::FrontFill`]): how the compaction gives back the spheres it
/// removed at jamming.
pub trait HoleFill<const D: usize>: Sync {
    /// Place as many of the `spare` radii as fit among the spheres `centers`, `radii`
    /// (those placed taken out of `spare`), without overlap and each allowed by `balance`
    /// (which records it): near the holes the spheres `around` (centre, radius) left, or
    /// anywhere when `around` is empty. The new spheres `(centre, radius)`.
    fn fill(
        &self,
        centers: &[[f64; D]],
        radii: &[f64],
        spare: &mut Vec<f64>,
        around: &[([f64; D], f64)],
        balance: &mut RadiusBalance,
    ) -> Vec<([f64; D], f64)>;
}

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
/// With `holes`, the spheres removed at jamming go back into the holes where they fit.
#[allow(clippy::too_many_arguments)]
pub fn compact<const D: usize, F: Field<D>>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    scale: f64,
    bounds: (f64, f64),
    field: &F,
    params: &CompactParams,
    holes: Option<&dyn HoleFill<D>>,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Compacted<D> {
    let t = Instant::now();
    let drawn: Vec<f64> = radii.iter().map(|r| (r / scale).clamp(bounds.0, bounds.1)).collect();
    let mut g = Growth {
        balance: RadiusBalance::new(&drawn, D as i32, FILL_STRATA, FILL_SLACK),
        drawn,
        centers,
        scale,
        field,
        relax: params.relax,
        settle_max: params.settle_max,
        bounds,
        holes,
        spare: Vec::new(),
        removed_at: Vec::new(),
        warm: 0.0,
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

/// The factor of a removal's share with `left` settling rounds after its own: 1, doubled
/// over each of the last [`REMOVE_RAMP_ROUNDS`] rounds (a jam has to be gone before the
/// rounds are).
fn ramp(left: u32) -> f64 {
    f64::from(1u32 << REMOVE_RAMP_ROUNDS.saturating_sub(left))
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
    /// Settling rounds at most ([`CompactParams::settle_max`]).
    settle_max: u32,
    /// The distribution's `(r_min, r_max)`.
    bounds: (f64, f64),
    /// What puts removed spheres back into holes; the drawn radii of the removed spheres
    /// not put back, and the spheres removed since the last fill.
    holes: Option<&'a dyn HoleFill<D>>,
    spare: Vec<f64>,
    removed_at: Vec<([f64; D], f64)>,
    /// The removals and put-backs per stratum of radii (the distribution kept).
    balance: RadiusBalance,
    /// FIRE's time step at the end of the last relaxation (relative; 0 before the first).
    warm: f64,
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
        let t = Instant::now();
        let radii = self.current();
        let mut r = Relaxation::new(std::mem::take(&mut self.centers), &radii, self.field, dem);
        // (the energies go unread here: two passes over the lists saved per relaxation)
        r.measure_energy(false);
        // (each relaxation goes on with the last one's work: FIRE starts at the step it had
        // reached, rather than growing it again over forty steps; docs/af3d.md)
        if self.warm > 0.0 {
            r.warm_start(self.warm);
        }
        let st = r.run_with_tail(progress, tail, stall);
        self.warm = r.fire_dt_rel();
        self.centers = r.x;
        self.stats.steps += u64::from(st.steps);
        self.stats.time_relax_s += t.elapsed().as_secs_f64();
        st
    }

    /// Take out the spheres marked in `gone` (at the drawn radii: the scale is 1), keeping
    /// them as spare; the number taken.
    fn take_out(&mut self, gone: &[bool]) -> u64 {
        for ((c, &r), _) in self.centers.iter().zip(&self.drawn).zip(gone).filter(|(_, g)| **g) {
            self.spare.push(r);
            self.removed_at.push((*c, r));
            self.balance.removed(r);
        }
        retain_unmarked(&mut self.centers, gone);
        retain_unmarked(&mut self.drawn, gone);
        gone.iter().filter(|&&g| g).count() as u64
    }

    /// Remove `share` of the spheres by radius strata.
    fn remove(&mut self, share: f64, rng: &mut Rng) {
        let count = ((share * self.centers.len() as f64).ceil() as usize).max(1);
        let gone = strata_to_remove(&self.centers, &self.current(), count, &self.field.periodicity(), rng);
        self.stats.removed += self.take_out(&gone);
    }

    /// Put spare spheres back into holes (at the drawn radii: the scale is 1): near the
    /// spheres removed since the last fill (`local`), or anywhere.
    fn refill(&mut self, local: bool) {
        let around = std::mem::take(&mut self.removed_at);
        let Some(h) = self.holes else { return };
        if local && around.is_empty() {
            return;
        }
        let t = Instant::now();
        let around = if local { &around[..] } else { &[] };
        let new = h.fill(&self.centers, &self.drawn, &mut self.spare, around, &mut self.balance);
        self.stats.time_fill_s += t.elapsed().as_secs_f64();
        self.stats.refilled += new.len() as u64;
        for (c, r) in new {
            self.centers.push(c);
            self.drawn.push(r);
        }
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

    /// At the drawn radii: settle (removing by strata while jammed, and putting spheres
    /// back where the removals left room), unload, a last relaxation with exact walls, and
    /// the strict clean-up.
    fn finish(&mut self, rng: &mut Rng, progress: &dyn Progress) {
        let dem = DemParams { stop_overlap: FINAL_STOP, ..self.relax };
        let mut st = self.relax(dem, 0, true, progress);
        self.stats.settle_rounds = 1;
        for round in 1..self.settle_max {
            if st.max_overlap_end <= UNLOAD_FROM || progress.cancelled() {
                break;
            }
            self.stats.settle_rounds += 1;
            // stopped short of its step budget with overlaps left: stalled, jammed
            if st.steps < dem.steps {
                // first the compressed spheres trade radii with smaller neighbours where that
                // lowers the overlap energy (the radii's multiset kept); only if that does not
                // unjam the packing do spheres go
                let t = Instant::now();
                let sw = swap_sweep(&self.centers, &mut self.drawn, self.field, SWAP_TRIES, rng);
                self.stats.swapped += u64::from(sw.swapped);
                self.stats.time_swap_s += t.elapsed().as_secs_f64();
                let after = self.relax(dem, 0, true, progress);
                let eased =
                    after.max_overlap_end <= UNLOAD_FROM || after.mean_overlap_end < SWAP_EASED * st.mean_overlap_end;
                st = after;
                if eased || progress.cancelled() {
                    continue;
                }
                self.stats.jams += 1;
                let share = REMOVE_PER_OVERLAP * st.mean_overlap_end * ramp(self.settle_max - 1 - round);
                self.remove(share.clamp(REMOVE_SHARE_MIN, REMOVE_SHARE_MAX), rng);
            }
            st = self.relax(dem, 0, true, progress);
            // the relaxation closed the removed spheres' holes around the jam; what room
            // is left there takes spare spheres
            self.refill(true);
        }
        if st.max_overlap_end > 2.0 * FINAL_STOP && !progress.cancelled() {
            let u = (UNLOAD_FACTOR * st.mean_overlap_end).min(UNLOAD_MAX);
            let floor = self.bounds.0;
            self.drawn.iter_mut().for_each(|r| *r = (*r * (1.0 - u)).max(floor.min(*r)));
            self.stats.unload = u;
        }
        st = self.relax(dem, EXACT_TAIL_STEPS, true, progress);
        // the strict clean-up (the drawn radii are the radii now: the scale is 1): spheres
        // across the wall pushed in (or removed), then the fewest spheres that leave no
        // pair overlapping by more than the bound
        let (c, r, outside, gone) =
            push_inside(std::mem::take(&mut self.centers), std::mem::take(&mut self.drawn), self.field);
        (self.centers, self.drawn) = (c, r);
        let over = cover_overlaps(&self.centers, &self.drawn, FINAL_OVERLAP_MAX, &self.field.periodicity());
        let covered = self.take_out(&over);
        // and the holes the clean-up left take spare spheres without overlap: around the
        // spheres it removed (the room the unload opens elsewhere seldom holds a sphere, and
        // a fill of the whole packing costs as much as the largest local one: docs/af3d.md),
        // or everywhere when a sphere across the wall went (its hole is not on record)
        self.refill(gone == 0);
        self.stats.pushed_inside = outside;
        self.stats.removed_cleanup = gone + covered as u32;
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
