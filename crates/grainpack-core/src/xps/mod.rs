//! XProtoSphere (Wang, Fujisawa and Mikawa, *The Visual Computer* 2023, sections 4.1-4.4,
//! Algorithms 2 and 3): size-distribution-driven sphere packing in any container, with a
//! discrete-element relaxation between insertions. Generic over the dimension: `D = 3`
//! packs spheres in meshes and primitives, `D = 2` disks in any [`crate::domain::Domain2`]
//! (the paper's Figure 2).
//!
//! One round (an "insertion"):
//! 1. a prototype in every cell of a grid over the container (`grid` cells along the longest
//!    side), at a uniformly random point of its cell, with a target radius `r'` drawn from
//!    the distribution (Algorithm 3 lines 4-5); prototypes outside the container or inside
//!    a sphere are dropped at once;
//! 2. every prototype walks by Eq. 4 with the decay of Eq. 5 until its radius is within
//!    `radius_tolerance` of its target ([`prototype`]), on the first round in the randomly
//!    offset distance field of Eq. 6; in parallel (rayon), each prototype on its own;
//! 3. the converged prototypes are filtered and inserted ([`insertion`]): the union
//!    `Ω ∪ Ω_p` grows incrementally in a multi-level sphere grid ([`crate::spatial::sphere_index`]);
//! 4. with relaxation on, the discrete-element relaxation of [`crate::dem`] runs over all
//!    spheres (Algorithm 2), and the sphere grid is refreshed with the moved positions.
//!
//! Rounds repeat up to `insertions` times, or until [`STALL_ROUNDS`] rounds in a row insert
//! nothing. A last relaxation then removes what overlap it can; any pair still overlapping
//! by more than [`FINAL_OVERLAP_MAX`] loses its smaller sphere (counted in the statistics),
//! so that the packing handed to a DEM code starts without stored elastic energy.
//!
//! Compression by inflation (grainpack's addition, [`XpsParams::inflate`]; off by
//! default, [`INFLATE_DEFAULT`]): with relaxation, the rounds insert every drawn radius divided by `inflate` and stop at the
//! first round whose spheres mostly stick (the insert-and-relax protocol jams near solid
//! fraction 0.6 however long it runs); the relaxation then grows every sphere back to its
//! drawn radius in stages, and at jamming removes the smaller spheres of the worst pairs a
//! few at a time (`Run::inflate`); after every growth and before every removal (unless
//! [`XpsParams::swap_tries`] is 0) the compressed spheres trade radii with smaller ones
//! where that lowers the overlap energy ([`swap`], which keeps the radii's multiset).
//! Rounds at the drawn radii and the final
//! clean-up follow; the spheres then grow back into what room the clean-up freed
//! ([`regrow`]).
//!
//! Randomness: positions, targets and offsets are drawn from the caller's generator in cell
//! order before the parallel walk; the walk and the relaxation are per-particle
//! computations collected in index order, and the swaps' proposals come from streams of a
//! generator of their own (one draw from the caller's, only when they are on) and are made
//! in a fixed order, so a seed gives the same spheres whatever the number of threads.

pub mod insertion;
pub mod prototype;
pub mod swap;
pub mod targets;
#[cfg(test)]
mod tests;

use crate::dem::{DemParams, Relaxation};
use crate::field::Field;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::spatial::SphereIndex;
use crate::vector::{ball_measure, dot, norm, sub};
use crate::{CoreError, Rng};
use insertion::{Candidate, InsertionRule};
use prototype::{Prototype, WalkContext};
use rand::Rng as _;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Rounds in a row that add (almost) nothing after which the packing stops.
pub const STALL_ROUNDS: u32 = 3;
/// A round "adds almost nothing" when the count grows by less than this share.
pub const STALL_GROWTH: f64 = 1e-3;
/// Largest overlap, relative to `r_i + r_j`, that the final clean-up leaves in place.
pub const FINAL_OVERLAP_MAX: f64 = 1e-4;
/// The relaxation after each round stops once every overlap is below this (relative to
/// `r_i + r_j`); the final one goes on to [`RELAX_STOP_OVERLAP`].
pub const ROUND_STOP_OVERLAP: f64 = 1e-5;
/// With `local_reach` on, a round that inserted at most this share of the spheres relaxes
/// locally ([`relax_round`]).
pub const LOCAL_FRESH_MAX: f64 = 0.05;
/// The shell held around them: the spheres they could touch after moving this many largest
/// radii.
pub const LOCAL_SHELL_REL: f64 = 1.0;
/// A local relaxation that would move more than this share of the spheres relaxes them all.
pub const LOCAL_SHARE_MAX: f64 = 0.5;
/// Relax-and-relieve passes of the final stage.
pub const FINAL_PASSES: u32 = 8;
/// Between final passes, the worst pairs overlapping more than [`FINAL_OVERLAP_MAX`] that
/// cannot be relieved by shrinking (see [`SHRINK_MARGIN`]) lose their smaller sphere, at
/// most this share of the spheres at a time: in a jammed packing one removal frees the
/// neighbours of a few stuck pairs, which the next pass relaxes.
pub const FINAL_REMOVE_SHARE: f64 = 0.005;
/// Between final passes, both spheres of a pair still overlapping by more than
/// [`FINAL_OVERLAP_MAX`] shrink by the pair's relative overlap times this (together they
/// give up the overlap and a little more), each by at most `radius_tolerance` in all
/// (relative to its radius when the final passes begin) and never below the distribution's
/// `r_min`; only a pair that cannot be relieved so loses a sphere (grainpack's addition:
/// the sizes stay within the tolerance the insertion allows, and a removal gives up a whole
/// sphere). On the box of side 0.25 with distribution A (one thread, two seeds): porosity
/// 0.3496 and 0.3486 with removals only, 0.3478 and 0.3472 so (the first pass shrank 11,544
/// of 13,755 spheres and removed none; 389 removed before).
pub const SHRINK_MARGIN: f64 = 1.01;
/// Relaxation stops once every overlap is below this (relative to `r_i + r_j`).
pub const RELAX_STOP_OVERLAP: f64 = 1e-6;
/// After a round's relaxation, a pair still overlapping by more than this (relative to
/// `r_i + r_j`) is stuck: its newer sphere is withdrawn (grainpack's addition: the paper
/// keeps every insertion, and a sphere pushed into a full cage would stay overlapped).
pub const WITHDRAW_ABOVE: f64 = 5e-3;
/// Withdrawals after a round's relaxation, each but the last followed by a relaxation (of
/// the whole packing; see below for local ones): the holes the last one leaves are relaxed
/// with the next round's spheres (or by the final relaxation). Once the packing is jammed
/// the relaxation after the last withdrawal (of a few spheres) barely moved the largest
/// overlap (1.15e-2 to 1.16e-2 on xps-bunny-A) and took up to a thousand steps. Measured
/// against a relaxation after every withdrawal (porosity and relaxation steps):
/// xps-bunny-A 0.3341 in 28,200 steps against 0.3340 in 31,610; the bunny with
/// distribution A x2, seeds 1 to 3, 0.3458 in 20,497 steps on average against 0.3455 in
/// 22,070 (BENCHMARKS.md). One withdrawal without a relaxation
/// after it saved more steps (10,580 against 23,940, A x2) but porosity 0.3485 against
/// 0.3451: the relaxation after a withdrawal opens the next round's holes. With local
/// relaxations (`local_reach` > 0) the relaxation after the last withdrawal stays: without
/// it xps-bunny-A with `stall_steps` 100 and `local_reach` 2 packed to 0.3404 against
/// 0.3382 (the rounds inserted ever fewer spheres, 404, 263, 154, 143).
pub const WITHDRAW_PASSES: u32 = 2;
/// When a round withdraws more than this share of what it inserted, the packing is near
/// jamming: the growth cap is halved (and once it is at [`GROWTH_MIN`], `ξ`).
pub const WITHDRAW_SHARE_MAX: f64 = 0.5;
/// Smallest growth cap before `ξ` itself is halved.
pub const GROWTH_MIN: f64 = 0.01;
/// Growth cap factor after a round whose insertions stuck.
pub const GROWTH_RECOVERY: f64 = 1.25;
/// With relaxation, the first round inserts at most this share of the expected count
/// (`0.64 measure / E[particle measure]`).
pub const FIRST_ROUND_SHARE: f64 = 0.5;
/// With relaxation, a round after the first adds at most this share of the spheres
/// present (the growth cap's start and largest value): the relaxation has to make room for
/// what a round inserts with overlap.
pub const GROWTH_MAX: f64 = 0.25;
/// Below this `ξ` insertion stops overlapping at all.
pub const XI_MIN: f64 = 0.02;
/// Rounds without overlap (and without relaxation) that refill the holes the final
/// clean-up left.
pub const REFILL_ROUNDS: u32 = 8;
/// Radius growth of the first inflation stage (relative): small enough that the overlaps
/// it creates (about this share of `r_i + r_j` per contact) relax in a few hundred steps.
/// A stage that relaxes in under a quarter of the steps doubles it (up to
/// [`INFLATE_STEP_MAX`]); one that jams goes back to this.
pub const INFLATE_STEP: f64 = 0.004;
pub const INFLATE_STEP_MAX: f64 = 0.02;
/// Default inflation factor (radius): 1, off, the paper's protocol. Once the rounds
/// withdraw what does not fit ([`WITHDRAW_ABOVE`]) and the final passes shrink instead of
/// removing, rounds at the drawn radii pack denser than the inflation, keep the
/// distribution (the inflation removes mostly small spheres at jamming) and take a third
/// of the time. Measured with verify.py, seed 1, 1 against 1.08 (1.08 was the default
/// until 2026-12-19): xps-bunny-A porosity 0.3363 against 0.3382 (199,990 spheres against
/// 161,103; BHD 4.3e-5 against 1.8e-3; 2,775 s of CPU against 9,353 s), xps-box-3d 0.3815
/// against 0.3815, xps-armadillo-small 0.390 against 0.391, xps-bunny-2d 0.158 against
/// 0.159, bunny B and C in BENCHMARKS.md. (When 1.08 was chosen, before those changes,
/// xps-box-3d gave 0.391 with it against 0.401 without; 1.04 stopped short of jamming,
/// 0.417.)
pub const INFLATE_DEFAULT: f64 = 1.0;
/// Largest inflation factor a scenario may ask for.
pub const INFLATE_MAX: f64 = 1.5;
/// An inflation stage whose relaxation leaves a pair overlapping by more than this
/// (relative to `r_i + r_j`) has met jamming: the smaller spheres of the worst such pairs
/// go, [`INFLATE_REMOVE_SHARE`] at a time (the refill rounds at the end put small spheres
/// back where there is room). At 1e-3 the box with distribution A (side 0.25) came out at
/// porosity 0.355; at 3e-3 (with [`INFLATE_HOLD`] 6e-3) at 0.353, and 0.349 with the
/// smaller [`INFLATE_REMOVE_SHARE`]: the final relaxation clears what is left below it.
pub const INFLATE_JAMMED: f64 = 3e-3;
/// A stage still overlapping by more than this after its [`INFLATE_RETRIES`] does not grow
/// the next one (which only removes and relaxes). Between [`INFLATE_JAMMED`] and this the
/// inflation goes on compressed: the final relaxation clears such overlaps (xps-box-3d's
/// stages end at up to 2.3e-3, and holding there cost it 0.017 of porosity).
pub const INFLATE_HOLD: f64 = 6e-3;
/// Most such stages in one inflation (each removes up to `(1 + INFLATE_RETRIES)` times
/// [`INFLATE_REMOVE_SHARE`] of the spheres); past it the final passes deal with the rest.
/// (A quarter of the spheres may have to go when the rounds overshoot: bunny B lost 24%.)
pub const INFLATE_HOLDS_MAX: u32 = 256;
/// At jamming, one removal takes at most this share of the spheres (those of the worst
/// pairs) before the stage relaxes again. Smaller shares remove fewer spheres for the same
/// growth (each relaxation spreads the relief of the last removals before the next pick):
/// on the box with distribution A, 0.5% removed 2,863 spheres (porosity 0.355), 0.2% 2,729
/// (0.352) and 0.1% 2,598 (0.349), for more stages (20, 28, 44; wall time 1.7 times 0.5%'s).
pub const INFLATE_REMOVE_SHARE: f64 = 0.001;
/// Removal-and-relax retries of one jammed inflation stage.
pub const INFLATE_RETRIES: u32 = 4;

/// The inflation's jamming limits (the constants above; tests change them to reach, in a
/// few hundred spheres, states that only large packings meet with the defaults).
#[derive(Debug, Clone, Copy)]
pub(crate) struct InflateLimits {
    pub jammed: f64,
    pub hold: f64,
    pub retries: u32,
    pub holds_max: u32,
    /// [`INFLATE_REMOVE_SHARE`].
    pub remove_share: f64,
}

impl Default for InflateLimits {
    fn default() -> Self {
        InflateLimits {
            jammed: INFLATE_JAMMED,
            hold: INFLATE_HOLD,
            retries: INFLATE_RETRIES,
            holds_max: INFLATE_HOLDS_MAX,
            remove_share: INFLATE_REMOVE_SHARE,
        }
    }
}
/// An inflation stage's relaxation stops once every overlap is below this (relative to
/// `r_i + r_j`): the next stage adds [`INFLATE_STEP`] anyway.
pub const INFLATE_STAGE_STOP: f64 = 1e-4;
/// After the final passes, a mean overlap (per sphere, relative) above this unloads the
/// packing: every radius shrinks by [`UNLOAD_FACTOR`] times the mean overlap, at most
/// [`UNLOAD_MAX`] (relative; far inside `radius_tolerance`, and the distribution's BHD
/// moves by about as much).
pub const UNLOAD_ABOVE: f64 = 2e-6;
pub const UNLOAD_FACTOR: f64 = 4.0;
pub const UNLOAD_MAX: f64 = 2e-4;
/// Containment slack of the exact check before an insertion, relative to the radius.
pub const CONTAINMENT_SLACK: f64 = 1e-6;

/// Automatic prototype grid (`grid = 0`): the finer of [`AUTO_GRID_CELLS`] cells along the
/// longest side and cells of this many mean radii (about one sphere's room, so that a round
/// can insert as many spheres as a large container holds), never finer than
/// [`PROTOTYPE_CELL_MIN_REL`] mean radii.
pub const PROTOTYPE_CELL_AUTO_REL: f64 = 2.0;
/// Cells along the longest side of the automatic grid, for containers a few tens of
/// spheres across.
pub const AUTO_GRID_CELLS: f64 = 64.0;
/// Most prototype cells over the container's box with the automatic grid.
pub const MAX_PROTOTYPE_CELLS: f64 = 4.0e6;
/// Smallest prototype cell relative to the mean radius of the distribution.
pub const PROTOTYPE_CELL_MIN_REL: f64 = 1.0;

/// Mean radius of the number distribution (by quantiles).
fn psd_mean_radius(psd: &Psd) -> f64 {
    const Q: usize = 256;
    (0..Q).map(|i| psd.quantile((i as f64 + 0.5) / Q as f64)).sum::<f64>() / Q as f64
}

/// Parameters (scenario keys of `[method]`, defaults from the paper).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct XpsParams {
    /// Most insertion rounds (Algorithm 3's "maximum insertion number").
    pub insertions: u32,
    /// Prototype cells along the longest side of the container's box; 0: automatic (see
    /// [`PROTOTYPE_CELL_AUTO_REL`]; at most [`MAX_PROTOTYPE_CELLS`] cells).
    pub grid: u32,
    /// `k` of Eq. 5.
    pub cooling_k: f64,
    /// `ε` of Algorithm 3 line 18: `|r / r' - 1| < ε`.
    pub radius_tolerance: f64,
    /// `ξ` of section 4.3: overlap accepted at insertion, relative to the new sphere's
    /// radius (used only with relaxation; 0 otherwise).
    pub overlap_tolerance: f64,
    /// Range of `ρ` in Eq. 6.
    pub oddf: (f64, f64),
    /// The relaxation, `None` = off.
    pub relax: Option<DemParams>,
    /// Compression by inflation (grainpack's addition, used only with relaxation): the
    /// rounds insert radii divided by this factor, and once they stall the relaxation grows
    /// every sphere back to its drawn radius ([`INFLATE_STEP`] at a time), rearranging the
    /// packing towards jamming the way Lubachevsky-Stillinger compression does. 1 = off
    /// (the paper's protocol).
    pub inflate: f64,
    /// Radius swaps while inflating ([`swap`]): partners each compressed sphere tries after
    /// every growth and before every removal; 0 = off. Scenarios default to
    /// [`swap::SWAP_TRIES`].
    pub swap_tries: u32,
    /// Local relaxation of the rounds near jamming ([`relax_round`]): the spheres within
    /// this many largest radii of the ones a round inserted move, the rest is held; 0 = off
    /// (the default: the whole packing relaxes every round, which packs denser).
    pub local_reach: f64,
}

/// Counters and timings of a run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct XpsStats {
    pub rounds: u32,
    pub prototypes: u64,
    pub converged: u64,
    /// Spheres each round inserted (before withdrawals).
    pub inserted_per_round: Vec<u32>,
    /// Spheres each round's relaxation left stuck and withdrew ([`WITHDRAW_ABOVE`]).
    pub withdrawn_per_round: Vec<u32>,
    pub relax_steps: u64,
    /// Neighbour-list rebuilds over every relaxation (each relaxation's first build
    /// included): with `relax_steps`, how often the spheres moved the Verlet skin apart.
    pub relax_rebuilds: u64,
    pub relax_steps_per_round: Vec<u32>,
    /// Steps times the spheres each moved, over every relaxation (the work of the steps:
    /// a local relaxation moves only part of the packing).
    pub relax_sphere_steps: u64,
    /// Rounds' relaxations run locally ([`relax_round`]), and of those the ones where a
    /// sphere moved farther than the shell allows and the whole packing was relaxed after.
    pub local_relaxations: u32,
    pub local_escapes: u32,
    /// `ξ` in force after each round.
    pub overlap_tolerance_per_round: Vec<f64>,
    /// Solid fraction of the container after each round (its withdrawals done; with
    /// inflation, at the radii the round inserted): with `relax_steps_per_round`, what each
    /// round's relaxation bought.
    pub solid_fraction_per_round: Vec<f64>,
    /// Spheres the final clean-up removed.
    pub removed_overlapping: u32,
    /// Shrinks of the final passes ([`SHRINK_MARGIN`]: a sphere shrunk in two passes counts
    /// twice), and the largest relative shrink of one sphere over all of them.
    pub final_shrunk: u32,
    pub final_shrink_max: f64,
    /// Radius swaps of the inflation ([`swap`]; after every growth and before every removal).
    pub swapped: u64,
    /// Spheres that grew back into free room after the final passes ([`regrow`]), and the
    /// solid fraction that added.
    pub regrown: u32,
    pub regrow_solid_fraction: f64,
    /// Spheres the refill rounds after the clean-up inserted.
    pub refilled: u32,
    /// Spheres the exact container test found across the wall after the final relaxation
    /// (by more than [`CONTAINMENT_SLACK`] of the radius), and of those the ones that could
    /// not be moved back inside and were removed ([`push_inside`]).
    pub outside_after_relax: u32,
    pub outside_removed: u32,
    /// Inflation stages run, and spheres they removed at jamming.
    pub inflate_stages: u32,
    pub inflate_removed: u32,
    pub inflate_steps_per_stage: Vec<u32>,
    /// Stages that did not grow the radii (the one before was still jammed).
    pub inflate_held: u32,
    /// Largest and mean (per sphere) relative overlap each stage ended with.
    pub inflate_max_overlap_per_stage: Vec<f64>,
    pub inflate_mean_overlap_per_stage: Vec<f64>,
    /// Radius factor reached by inflation (1 when it completed, or without inflation).
    pub inflate_reached: f64,
    /// Solid fraction when the rounds stopped and after the inflation.
    pub solid_fraction_rounds: f64,
    pub solid_fraction_inflated: f64,
    pub time_inflate_s: f64,
    pub max_overlap_before_cleanup: f64,
    /// Mean overlap per sphere after the final passes, and the relative radius shrink that
    /// unloaded it (0: none needed).
    pub mean_overlap_before_unload: f64,
    pub unload: f64,
    pub time_prototypes_s: f64,
    pub time_insertion_s: f64,
    pub time_relax_s: f64,
    pub energy_start_last: f64,
    pub energy_end_last: f64,
}

impl XpsStats {
    /// Count one relaxation's steps and neighbour-list rebuilds.
    fn count_relaxation(&mut self, st: &crate::dem::RelaxStats) {
        self.relax_steps += st.steps as u64;
        self.relax_sphere_steps += st.steps as u64 * st.moving as u64;
        self.relax_rebuilds += st.neighbor_rebuilds as u64;
    }
}

/// A packing.
#[derive(Debug, Clone)]
pub struct XpsPacking<const D: usize> {
    pub centers: Vec<[f64; D]>,
    pub radii: Vec<f64>,
    pub partial: bool,
    pub stats: XpsStats,
}

/// Check parameters before any work.
pub fn validate(p: &XpsParams) -> Result<(), CoreError> {
    if !(p.cooling_k >= 0.0 && p.cooling_k.is_finite()) {
        return Err(CoreError::param("method.cooling_k", "must be a number >= 0"));
    }
    if !(p.radius_tolerance > 0.0 && p.radius_tolerance < 1.0) {
        return Err(CoreError::param("method.radius_tolerance", "must be in (0, 1)"));
    }
    if !(p.overlap_tolerance >= 0.0 && p.overlap_tolerance < 2.0) {
        return Err(CoreError::param("method.overlap_tolerance", "must be in [0, 2)"));
    }
    if !(p.oddf.0 > 0.0 && p.oddf.0 <= p.oddf.1 && p.oddf.1.is_finite()) {
        return Err(CoreError::param("method.oddf", "needs 0 < min <= max"));
    }
    if let Some(r) = &p.relax {
        if !(r.stiffness > 0.0 && r.stiffness.is_finite()) {
            return Err(CoreError::param("method.relax.stiffness", "must be a positive number"));
        }
        if !(0.0..1.0).contains(&r.damping) {
            return Err(CoreError::param("method.relax.damping", "must be in [0, 1)"));
        }
        if !(0.0..=1.0).contains(&r.restitution) {
            return Err(CoreError::param("method.relax.restitution", "must be in [0, 1]"));
        }
    }
    if !(p.inflate >= 1.0 && p.inflate <= INFLATE_MAX) {
        return Err(CoreError::param("method.inflate", format!("must be in [1, {INFLATE_MAX}]")));
    }
    Ok(())
}

/// Lower corner of cell `id` (x fastest) of the grid with `n` cells of side `cell` from `lo`.
fn cell_origin<const D: usize>(lo: &[f64; D], n: &[usize; D], cell: f64, id: usize) -> [f64; D] {
    let mut rest = id;
    std::array::from_fn(|a| {
        let c = rest % n[a];
        rest /= n[a];
        lo[a] + c as f64 * cell
    })
}

/// The state of one packing: the container, the prototype grid and the spheres so far.
struct Run<'a, const D: usize, F: Field<D>> {
    field: &'a F,
    params: &'a XpsParams,
    lo: [f64; D],
    hi: [f64; D],
    cell: f64,
    n: [usize; D],
    cells: Vec<u32>,
    d_max: f64,
    r_min: f64,
    r_max: f64,
    /// Inserted radii are the drawn ones times this (`1 / inflate` until the inflation).
    scale: f64,
    budget: Vec<f64>,
    targets: targets::TargetSampler<'a>,
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    stats: XpsStats,
    /// The radius swaps' own generator (drawn once from the caller's when inflating with
    /// swaps on).
    swap_rng: Option<Rng>,
}

impl<const D: usize, F: Field<D>> Run<'_, D, F> {
    fn cell_lo(&self, id: usize) -> [f64; D] {
        cell_origin(&self.lo, &self.n, self.cell, id)
    }

    /// Remove the smaller sphere of the worst pairs overlapping by more than `max_rel`, at
    /// most `share` of the spheres (at least one). Returns how many went.
    ///
    /// Always the smaller: it frees the least volume that unjams the pair. Taking instead
    /// the sphere whose fine size bin was fullest (to keep the distribution) cost the box
    /// with distribution A 0.009 of porosity (0.364 against 0.355): a large sphere's hole is
    /// more room than the jam needed, and the refill does not put that much volume back.
    /// The distribution is restored by the fine-bin quotas of the rounds and the refill.
    fn drop_worst(&mut self, max_rel: f64, share: f64) -> u32 {
        self.swap();
        let most = ((share * self.radii.len() as f64).ceil() as usize).max(1);
        let (c, r, removed, _) =
            remove_worst(std::mem::take(&mut self.centers), std::mem::take(&mut self.radii), max_rel, Smaller, most);
        self.centers = c;
        self.radii = r;
        removed
    }

    /// One sweep of radius swaps ([`swap`]) while inflating.
    fn swap(&mut self) {
        if let Some(rng) = self.swap_rng.as_mut() {
            let st = swap::swap_sweep(&self.centers, &mut self.radii, self.field, self.params.swap_tries, rng);
            self.stats.swapped += st.swapped as u64;
        }
    }

    /// Reorder the spheres along a Z-order curve of the prototype grid (ties keep their
    /// order). The relaxations gather each sphere's neighbours: in insertion order
    /// (each round by radius) they are scattered over memory, and past a few tens of
    /// thousands of spheres most of a step is cache misses.
    fn sort_spatially(&mut self) {
        let (lo, cell) = (self.lo, self.cell);
        let mut keyed: Vec<(u64, [f64; D], f64)> = self
            .centers
            .iter()
            .zip(&self.radii)
            .map(|(c, &r)| {
                let k: [u64; D] = std::array::from_fn(|a| ((c[a] - lo[a]) / cell).max(0.0) as u64);
                (crate::geometry::morton(k), *c, r)
            })
            .collect();
        keyed.sort_by_key(|e| e.0);
        self.centers = keyed.iter().map(|e| e.1).collect();
        self.radii = keyed.iter().map(|e| e.2).collect();
    }

    /// Count the spheres per bin of the distribution (at their drawn radii).
    fn recount(&mut self) {
        if self.scale == 1.0 {
            self.targets.recount(&self.radii);
        } else {
            let drawn: Vec<f64> = self.radii.iter().map(|r| r / self.scale).collect();
            self.targets.recount(&drawn);
        }
    }

    /// The figures of a round that withdrew `withdrawn` spheres and left `ξ` at `xi`.
    fn record_round(&mut self, withdrawn: usize, xi: f64) {
        self.stats.withdrawn_per_round.push(withdrawn as u32);
        self.stats.overlap_tolerance_per_round.push(xi);
        self.stats.solid_fraction_per_round.push(solid_fraction::<D>(&self.radii, self.field.measure()));
    }

    /// One insertion (Algorithm 3 lines 4-19) with overlap `xi` (relative to the new
    /// sphere's radius), at most `cap` spheres. Returns how many were inserted.
    fn insert(&mut self, round: u32, xi: f64, cap: Option<u64>, rng: &mut Rng) -> usize {
        // 1. prototypes (sequential draws, cell order)
        let t0 = Instant::now();
        let protos: Vec<Prototype<D>> = self
            .cells
            .iter()
            .map(|&id| {
                let c = self.cell_lo(id as usize);
                let p: [f64; D] = std::array::from_fn(|a| c[a] + rng.random::<f64>() * self.cell);
                let target = self.targets.sample(rng) * self.scale;
                let offset_spacing = if round == 0 {
                    let rho = self.params.oddf.0 + (self.params.oddf.1 - self.params.oddf.0) * rng.random::<f64>();
                    Some(rho * self.d_max)
                } else {
                    None
                };
                Prototype { p, target, offset_spacing }
            })
            .collect();
        // 2. walks (parallel, per prototype) against Ω ∪ spheres
        let (r_min, r_max) = (self.r_min * self.scale, self.r_max * self.scale);
        let index = SphereIndex::<D>::build(self.lo, self.hi, r_min, r_max, &self.centers, &self.radii);
        let ctx = WalkContext {
            field: self.field,
            index: &index,
            cooling_k: self.params.cooling_k,
            radius_tolerance: self.params.radius_tolerance,
            overlap: xi,
            budget: self.budget.clone(),
        };
        let mut cands: Vec<Candidate<D>> = protos
            .par_iter()
            .enumerate()
            .filter_map(|(i, pr)| ctx.walk(pr).map(|(p, r)| Candidate { p, r, target: pr.target, id: i as u32 }))
            .collect();
        self.stats.prototypes += protos.len() as u64;
        self.stats.converged += cands.len() as u64;
        self.stats.time_prototypes_s += t0.elapsed().as_secs_f64();
        // 3. insertion: the greedy count sets the round's total, the quotas its sizes
        let t1 = Instant::now();
        let rule = InsertionRule {
            radius_tolerance: self.params.radius_tolerance,
            overlap_tolerance: xi,
            r_min,
            r_max,
            containment_slack: CONTAINMENT_SLACK,
        };
        let mut cands = insertion::admissible(std::mem::take(&mut cands), &rule, self.field);
        let greedy = insertion::select(&mut cands, &rule, None).len() as u64;
        let cap = cap.map_or(greedy, |c| c.min(greedy));
        let targets = &self.targets;
        let scale = self.scale;
        let bin = |r: f64| targets.bin_of(r / scale);
        let accepted = match targets.quotas(targets.count() + cap) {
            Some(left) => insertion::select(&mut cands, &rule, Some(insertion::Quotas { bin: &bin, left })),
            None => insertion::select(&mut cands, &rule, None).into_iter().take(cap as usize).collect(),
        };
        for (c, r) in &accepted {
            self.centers.push(*c);
            self.radii.push(*r);
        }
        self.stats.time_insertion_s += t1.elapsed().as_secs_f64();
        accepted.len()
    }
}

impl<const D: usize, F: Field<D>> Run<'_, D, F> {
    /// Grow every sphere from `scale` times its drawn radius back to the drawn radius,
    /// [`INFLATE_STEP`] at a time, relaxing after each stage; at jamming the smaller sphere
    /// of each pair the relaxation cannot separate goes. Returns false when interrupted
    /// (the packing is then the last completed stage's, its radii still scaled).
    fn inflate(&mut self, dem: &DemParams, lim: InflateLimits, progress: &dyn Progress) -> bool {
        let t = Instant::now();
        // stages stop at a looser overlap than the rounds, and only the final relaxation
        // asks for exact walls
        let stage_dem = DemParams { stop_overlap: dem.stop_overlap.max(INFLATE_STAGE_STOP), ..*dem };
        let mut step = INFLATE_STEP;
        self.sort_spatially();
        // the rounds may end with stuck pairs (up to WITHDRAW_ABOVE): they go first, so that
        // a jam below means the growth
        let st = relax_with(&mut self.centers, &self.radii, self.field, &stage_dem, progress, 0, true);
        self.stats.count_relaxation(&st);
        if st.max_overlap_end > lim.jammed && !progress.cancelled() {
            self.stats.inflate_removed += self.drop_worst(lim.jammed, 1.0);
        }
        let mut done = true;
        // a stage still jammed after its retries does not grow the next one: it only
        // removes and relaxes, until the packing has room again (growing a jammed packing
        // only compresses it: bunny C with radii x3 ended its inflation with pairs 2.8%
        // overlapping and lost a third of its spheres in the clean-up)
        let mut held = false;
        // (also at the drawn radii: the last stage must not leave the packing jammed)
        while self.scale < 1.0 || (held && self.stats.inflate_held < lim.holds_max) {
            let saved = (self.centers.clone(), self.radii.clone(), self.scale);
            if held && self.stats.inflate_held < lim.holds_max {
                self.stats.inflate_held += 1;
                self.stats.inflate_removed += self.drop_worst(lim.jammed, lim.remove_share);
            } else {
                let next = (self.scale * (1.0 + step)).min(1.0);
                let f = next / self.scale;
                self.radii.iter_mut().for_each(|r| *r *= f);
                self.scale = next;
                // the grown packing's compressed spheres trade radii first (swap.rs)
                self.swap();
            }
            let mut st = relax_with(&mut self.centers, &self.radii, self.field, &stage_dem, progress, 0, true);
            self.stats.count_relaxation(&st);
            self.stats.inflate_stages += 1;
            let mut stage_steps = st.steps;
            let jammed = st.max_overlap_end > lim.jammed;
            for _ in 0..lim.retries {
                if st.max_overlap_end <= lim.jammed || progress.cancelled() {
                    break;
                }
                self.stats.inflate_removed += self.drop_worst(lim.jammed, lim.remove_share);
                st = relax_with(&mut self.centers, &self.radii, self.field, &stage_dem, progress, 0, true);
                self.stats.count_relaxation(&st);
                stage_steps += st.steps;
            }
            held = st.max_overlap_end > lim.hold;
            self.stats.inflate_steps_per_stage.push(stage_steps);
            self.stats.inflate_max_overlap_per_stage.push(st.max_overlap_end);
            self.stats.inflate_mean_overlap_per_stage.push(st.mean_overlap_end);
            // the growth rate follows how hard the stage was
            if jammed {
                step = INFLATE_STEP;
            } else if stage_steps < dem.steps / 4 {
                step = (step * 2.0).min(INFLATE_STEP_MAX);
            }
            if progress.cancelled() {
                (self.centers, self.radii, self.scale) = saved;
                done = false;
                break;
            }
            progress.update("inflation", (self.scale * 1000.0).round() as u64, 1000);
        }
        self.stats.inflate_reached = self.scale;
        self.stats.time_inflate_s += t.elapsed().as_secs_f64();
        done
    }
}

/// Pack `field` with radii from `psd` (XProtoSphere, Algorithms 2 and 3).
pub fn pack<const D: usize, F: Field<D>>(
    field: &F,
    psd: &Psd,
    params: &XpsParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<XpsPacking<D>, CoreError> {
    pack_with(field, psd, params, InflateLimits::default(), rng, progress)
}

/// [`pack`] with the given inflation thresholds.
pub(crate) fn pack_with<const D: usize, F: Field<D>>(
    field: &F,
    psd: &Psd,
    params: &XpsParams,
    limits: InflateLimits,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<XpsPacking<D>, CoreError> {
    validate(params)?;
    let (lo, hi) = field.bounds();
    let ext = (0..D).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    if !(ext > 0.0) {
        return Err(CoreError::Domain("the container has no extent".into()));
    }
    let (r_min, r_max) = (psd.r_min(), psd.r_max());
    // a prototype cell is never smaller than the mean radius: more prototypes than spheres
    // that fit only converge onto the same holes
    let mean_r = psd_mean_radius(psd);
    let cell = if params.grid == 0 {
        let volume: f64 = (0..D).map(|a| hi[a] - lo[a]).product();
        (ext / AUTO_GRID_CELLS)
            .min(PROTOTYPE_CELL_AUTO_REL * mean_r)
            .max(PROTOTYPE_CELL_MIN_REL * mean_r)
            .max((volume / MAX_PROTOTYPE_CELLS).powf(1.0 / D as f64))
    } else {
        (ext / params.grid as f64).max(PROTOTYPE_CELL_MIN_REL * mean_r)
    };
    let n: [usize; D] = std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).ceil() as usize).max(1));
    let total: usize = n.iter().product();
    // cells that can hold a prototype: the container reaches into them
    let half_diag = 0.5 * cell * (D as f64).sqrt();
    let (cells, d_max): (Vec<u32>, f64) = {
        let vals: Vec<(u32, f64)> = (0..total)
            .into_par_iter()
            .filter_map(|id| {
                let c = cell_origin(&lo, &n, cell, id);
                let mid: [f64; D] = std::array::from_fn(|a| c[a] + 0.5 * cell);
                let d = field.sdf(&mid).0;
                (d > -half_diag).then_some((id as u32, d))
            })
            .collect();
        let dm = vals.iter().map(|v| v.1).fold(0.0, f64::max);
        (vals.into_iter().map(|v| v.0).collect(), dm)
    };
    if cells.is_empty() {
        return Err(CoreError::Domain("no prototype cell lies inside the container".into()));
    }
    // with inflation the rounds insert spheres `inflate^D` times smaller
    let inflate = if params.relax.is_some() { params.inflate } else { 1.0 };
    let shrink = inflate.powi(D as i32);
    let expected = (field.measure() * 0.64 * shrink / psd.mean_measure()).max(1.0) as u64;
    let mut run = Run {
        field,
        params,
        lo,
        hi,
        cell,
        n,
        cells,
        d_max,
        r_min,
        r_max,
        scale: 1.0 / inflate,
        budget: prototype::step_budget(params.cooling_k),
        targets: targets::TargetSampler::new(psd, true),
        centers: Vec::new(),
        radii: Vec::new(),
        stats: XpsStats::default(),
        swap_rng: None,
    };
    if params.relax.is_some() && run.scale < 1.0 && params.swap_tries > 0 {
        use rand::SeedableRng as _;
        run.swap_rng = Some(Rng::seed_from_u64(rng.random::<u64>()));
    }
    let mut partial = false;
    let mut stall = 0;
    // ξ in force: halved whenever a round's relaxation leaves too many spheres stuck
    let mut xi = if params.relax.is_some() { params.overlap_tolerance } else { 0.0 };
    let mut growth = GROWTH_MAX;
    let inflating = params.relax.is_some() && run.scale < 1.0;
    let mut round = 0;
    // with inflation: rounds at the shrunk radii until they jam, the inflation, and rounds
    // at the drawn radii into what room it left (until they jam too)
    for phase in 0..if inflating { 2 } else { 1 } {
        if phase == 1 {
            run.stats.solid_fraction_rounds = solid_fraction::<D>(&run.radii, field.measure());
            if partial || run.centers.is_empty() {
                break;
            }
            if let Some(dem) = &params.relax {
                partial = !run.inflate(dem, limits, progress);
                run.recount();
            }
            run.stats.solid_fraction_inflated = solid_fraction::<D>(&run.radii, field.measure());
            if partial {
                break;
            }
            stall = 0;
            growth = GROWTH_MAX;
        }
        while round < params.insertions {
            if progress.cancelled() {
                partial = true;
                break;
            }
            let before = run.centers.len();
            let cap = params.relax.is_some().then(|| {
                if before == 0 {
                    (FIRST_ROUND_SHARE * expected as f64).ceil() as u64
                } else {
                    (growth * before as f64).ceil() as u64
                }
            });
            // the state before the round: an interrupted relaxation goes back to it (its
            // overlaps would cost far more spheres in the clean-up than the round added)
            run.sort_spatially();
            let saved = params.relax.is_some().then(|| (run.centers.clone(), run.radii.clone()));
            let inserted = run.insert(round, xi, cap, rng);
            round += 1;
            run.stats.rounds = round;
            run.stats.inserted_per_round.push(inserted as u32);
            // 4. relaxation (Algorithm 2 lines 4-9); spheres it leaves stuck are withdrawn and
            // the rest relaxed again, and those this leaves stuck withdrawn too
            // (WITHDRAW_PASSES)
            let mut withdrawn = 0;
            if let Some(dem) = &params.relax {
                if inserted > 0 && dem.steps > 0 && xi > 0.0 {
                    let t2 = Instant::now();
                    let round_dem = DemParams { stop_overlap: dem.stop_overlap.max(ROUND_STOP_OVERLAP), ..*dem };
                    let mut steps = 0;
                    let relax = |c: &mut Vec<[f64; D]>, r: &[f64], s: &mut XpsStats| {
                        relax_round(c, r, (before, params.local_reach), field, &round_dem, progress, s)
                    };
                    let mut st = relax(&mut run.centers, &run.radii, &mut run.stats);
                    steps += st.steps;
                    for pass in 0..WITHDRAW_PASSES {
                        if st.max_overlap_end <= WITHDRAW_ABOVE || progress.cancelled() {
                            break;
                        }
                        let (c2, r2, w, _) = remove_overlapping(
                            std::mem::take(&mut run.centers),
                            std::mem::take(&mut run.radii),
                            WITHDRAW_ABOVE,
                            RemovalPolicy::Newest { from: before },
                        );
                        run.centers = c2;
                        run.radii = r2;
                        withdrawn += w as usize;
                        // (with local relaxations the last one stays: without it the faster
                        // settings lost density, WITHDRAW_PASSES)
                        let last = pass + 1 == WITHDRAW_PASSES && !(params.local_reach > 0.0);
                        if w == 0 || last {
                            break;
                        }
                        st = relax(&mut run.centers, &run.radii, &mut run.stats);
                        steps += st.steps;
                    }
                    run.stats.relax_steps_per_round.push(steps);
                    if progress.cancelled() {
                        // (the first round has nothing to go back to: the clean-up prunes it)
                        if let Some((c, r)) = saved.filter(|s| !s.0.is_empty()) {
                            run.centers = c;
                            run.radii = r;
                        }
                        run.stats.time_relax_s += t2.elapsed().as_secs_f64();
                        partial = true;
                        break;
                    }
                    if withdrawn as f64 > WITHDRAW_SHARE_MAX * inserted as f64 && inflating {
                        // near jamming: the inflation takes over (or, after it, the end).
                        // After the inflation such a round goes back to the state before
                        // it: what it leaves overlapping cost the clean-up far more spheres
                        // than it kept (bunny C with radii x2: 7,798 removed)
                        if phase == 1 {
                            if let Some((c, r)) = saved {
                                run.centers = c;
                                run.radii = r;
                            }
                        }
                        run.stats.time_relax_s += t2.elapsed().as_secs_f64();
                        run.record_round(withdrawn, xi);
                        break;
                    }
                    if withdrawn as f64 > WITHDRAW_SHARE_MAX * inserted as f64 {
                        growth *= 0.5;
                        if growth < GROWTH_MIN {
                            growth = GROWTH_MIN;
                            xi *= 0.5;
                            if xi < XI_MIN {
                                xi = 0.0;
                            }
                        }
                    } else {
                        growth = (growth * GROWTH_RECOVERY).min(GROWTH_MAX);
                    }
                    run.stats.time_relax_s += t2.elapsed().as_secs_f64();
                }
            }
            run.record_round(withdrawn, xi);
            run.recount();
            progress.update("xprotosphere", run.centers.len() as u64, expected);
            let grown = run.centers.len() as f64 - before as f64;
            if grown < (STALL_GROWTH * before as f64).max(1.0) {
                stall += 1;
                if stall >= STALL_ROUNDS {
                    break;
                }
            } else {
                stall = 0;
            }
        }
    }
    if !inflating {
        run.stats.solid_fraction_rounds = solid_fraction::<D>(&run.radii, field.measure());
        run.stats.solid_fraction_inflated = run.stats.solid_fraction_rounds;
        run.stats.inflate_reached = run.scale;
    }
    // final relaxation; where it cannot clear the overlaps (a jammed packing), the spheres
    // of the worst pairs go and it relaxes again, a few times, before the strict clean-up
    if let Some(dem) = &params.relax {
        if !partial && !run.centers.is_empty() && dem.steps > 0 {
            let t2 = Instant::now();
            // how far each sphere may shrink (SHRINK_MARGIN), and the radii it started from
            let tol = params.radius_tolerance;
            let mut start: Vec<(f64, f64)> =
                run.radii.iter().map(|&r| ((r * (1.0 - tol)).max(run.r_min.min(r)), r)).collect();
            for pass in 0..FINAL_PASSES {
                let st =
                    relax_with(&mut run.centers, &run.radii, field, dem, progress, crate::dem::EXACT_TAIL_STEPS, false);
                run.stats.count_relaxation(&st);
                run.stats.energy_start_last = st.energy_start;
                run.stats.energy_end_last = st.energy_end;
                if st.max_overlap_end <= FINAL_OVERLAP_MAX || pass + 1 == FINAL_PASSES || progress.cancelled() {
                    break;
                }
                let (shrunk, removed) =
                    relieve_worst(&mut run.centers, &mut run.radii, &mut start, FINAL_OVERLAP_MAX, FINAL_REMOVE_SHARE);
                run.stats.final_shrunk += shrunk;
                run.stats.removed_overlapping += removed;
            }
            run.stats.final_shrink_max = run.radii.iter().zip(&start).map(|(&r, s)| 1.0 - r / s.1).fold(0.0, f64::max);
            // a jammed packing keeps small overlaps on most contacts (its pressure): every
            // radius gives up a few times their mean (at most UNLOAD_MAX, never below the
            // distribution's r_min), and a last relaxation lets the packing settle unloaded
            let mean = mean_overlap(&run.centers, &run.radii);
            run.stats.mean_overlap_before_unload = mean;
            if mean > UNLOAD_ABOVE && !progress.cancelled() {
                let u = (UNLOAD_FACTOR * mean).min(UNLOAD_MAX);
                run.stats.unload = u;
                let floor = run.r_min;
                run.radii.iter_mut().for_each(|r| *r = (*r * (1.0 - u)).max(floor.min(*r)));
                let st =
                    relax_with(&mut run.centers, &run.radii, field, dem, progress, crate::dem::EXACT_TAIL_STEPS, false);
                run.stats.count_relaxation(&st);
            }
            // what the shrinks and the unload freed and nobody took, the spheres take back
            if !progress.cancelled() {
                let caps: Vec<f64> = start.iter().map(|s| s.1).collect();
                let (grown, before, after) = regrow(&run.centers, &mut run.radii, &caps, field);
                run.stats.regrown = grown;
                run.stats.regrow_solid_fraction = (after - before) / field.measure();
            }
            run.stats.time_relax_s += t2.elapsed().as_secs_f64();
        }
    }
    if params.relax.is_some() && !run.centers.is_empty() {
        let (c, r, outside, gone) = push_inside(run.centers, run.radii, field);
        (run.centers, run.radii) = (c, r);
        run.stats.outside_after_relax = outside;
        run.stats.outside_removed = gone;
    }
    let (c2, r2, removed, worst) = remove_overlapping(run.centers, run.radii, FINAL_OVERLAP_MAX, Smaller);
    run.centers = c2;
    run.radii = r2;
    run.stats.removed_overlapping += removed;
    run.stats.max_overlap_before_cleanup = worst;
    // refill the holes the inflation's removals and the clean-up left, without overlap
    // (nothing to relax); the rounds' last relaxations also open room
    if params.relax.is_some() && !partial {
        run.recount();
        for k in 0..REFILL_ROUNDS {
            if progress.cancelled() {
                partial = true;
                break;
            }
            let added = run.insert(params.insertions + k, 0.0, None, rng);
            run.stats.refilled += added as u32;
            run.recount();
            if (added as f64) < (STALL_GROWTH * run.centers.len() as f64).max(1.0) {
                break;
            }
        }
    }
    Ok(XpsPacking { centers: run.centers, radii: run.radii, partial, stats: run.stats })
}

/// One relief between the final passes of [`pack`] ([`SHRINK_MARGIN`]): every sphere of a
/// pair overlapping by more than `max_rel` (relative to `r_i + r_j`) shrinks by the
/// largest relative overlap of its pairs (times the margin) if that keeps it at or above
/// its floor `start[k].0`; the smaller sphere of the worst pairs of which a sphere cannot
/// shrink so goes, at most `share` of the spheres (at least one). `start` is filtered with
/// the spheres (`.1` rides along). Returns how many shrank and how many went.
pub(crate) fn relieve_worst<const D: usize>(
    centers: &mut Vec<[f64; D]>,
    radii: &mut Vec<f64>,
    start: &mut Vec<(f64, f64)>,
    max_rel: f64,
    share: f64,
) -> (u32, u32) {
    let (cs, rs): (&[[f64; D]], &[f64]) = (centers, radii);
    let pairs = overlapping_pairs(cs, rs, max_rel);
    // each sphere's relative shrink: the largest of its pairs'
    let mut need = vec![0.0f64; rs.len()];
    for &(rel, i, j) in &pairs {
        for k in [i as usize, j as usize] {
            need[k] = need[k].max(rel * SHRINK_MARGIN);
        }
    }
    let can = |k: usize| rs[k] * (1.0 - need[k]) >= start[k].0;
    let most = ((share * rs.len() as f64).ceil() as usize).max(1);
    let mut gone = vec![false; rs.len()];
    let mut removed = 0u32;
    for &(_, i, j) in &pairs {
        let (i, j) = (i as usize, j as usize);
        if gone[i] || gone[j] || (can(i) && can(j)) {
            continue;
        }
        if removed as usize >= most {
            break;
        }
        let k = smaller_of(rs, i, j);
        gone[k] = true;
        removed += 1;
    }
    let mut shrunk = 0u32;
    let n = rs.len();
    let (mut c2, mut r2, mut f2) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for k in (0..n).filter(|&k| !gone[k]) {
        let mut r = rs[k];
        if need[k] > 0.0 && can(k) {
            r *= 1.0 - need[k];
            shrunk += 1;
        }
        c2.push(cs[k]);
        r2.push(r);
        f2.push(start[k]);
    }
    *centers = c2;
    *radii = r2;
    *start = f2;
    (shrunk, removed)
}

/// Regrowth after the final passes: every sphere grows into the room around it, by at
/// most half of each gap to a neighbour (so that two neighbours growing at once still do
/// not touch) and never past the wall or its cap `caps[k]` (its radius before the final
/// passes shrank it), a few times over. Returns how many grew and the measure before and after.
pub(crate) fn regrow<const D: usize, F: Field<D>>(
    centers: &[[f64; D]],
    radii: &mut [f64],
    caps: &[f64],
    field: &F,
) -> (u32, f64, f64) {
    let before: f64 = radii.iter().map(|&r| ball_measure::<D>(r)).sum();
    let room = radii.iter().zip(caps).map(|(r, c)| c - r).fold(0.0, f64::max);
    if centers.is_empty() || !(room > 0.0) {
        return (0, before, before);
    }
    let list = crate::dem::NeighborList::build(centers, radii, 2.0 * room);
    let wall: Vec<f64> = centers.par_iter().zip(&*radii).map(|(c, &r)| field.sdf_within(c, r + room).0).collect();
    let start = radii.to_vec();
    for _ in 0..REGROW_ITERATIONS {
        let r: &[f64] = radii;
        let grow: Vec<f64> = (0..centers.len())
            .into_par_iter()
            .map(|i| {
                let mut g = (caps[i] - r[i]).min(wall[i] - r[i]);
                for &j in list.neighbors(i) {
                    let j = j as usize;
                    g = g.min(0.5 * (norm(&sub(&centers[i], &centers[j])) - r[i] - r[j]));
                }
                g.max(0.0) * REGROW_SHARE
            })
            .collect();
        radii.iter_mut().zip(&grow).for_each(|(r, g)| *r += g);
    }
    let grown = radii.iter().zip(&start).filter(|(a, b)| a > b).count() as u32;
    let after: f64 = radii.iter().map(|&r| ball_measure::<D>(r)).sum();
    (grown, before, after)
}

/// Passes of [`regrow`] (each takes at most half the gaps left).
pub const REGROW_ITERATIONS: u32 = 12;
/// Share of its room a sphere takes in one pass of [`regrow`] (a little under all of it,
/// so that rounding never closes a gap).
pub const REGROW_SHARE: f64 = 1.0 - 1e-9;

/// Relax `centers` (Algorithm 2 lines 4-9) ending with [`crate::dem::EXACT_TAIL_STEPS`]
/// exact-wall steps and stopping when stalled.
fn relax_all<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
) -> crate::dem::RelaxStats {
    relax_with(centers, radii, field, dem, progress, crate::dem::EXACT_TAIL_STEPS, true)
}

/// A round's relaxation (counted into `stats`), `(fresh_from, reach_rel)`: of the whole
/// packing unless `reach_rel` is positive and the spheres from `fresh_from` on (the ones
/// the round inserted) are at most [`LOCAL_FRESH_MAX`] of them; then only of the spheres
/// within `reach_rel` times the largest radius of a fresh one, inside a shell of the others
/// they could touch after moving [`LOCAL_SHELL_REL`] largest radii, held in place
/// (grainpack's addition, off by default: once the packing is jammed a round inserts a few
/// hundred spheres into its holes, and relaxing all of it for them is most of a bunny's
/// time, but the held frame makes less room for them: xps-bunny-A at reach 2 packed to
/// porosity 0.3391 in 540 s against 0.3360 in 912 s, both with `stall_steps` 100 on both
/// cores, BENCHMARKS.md). No contact is missed: a free sphere that moved that far is
/// relaxed again with the whole packing.
fn relax_round<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    (fresh_from, reach_rel): (usize, f64),
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
    stats: &mut XpsStats,
) -> crate::dem::RelaxStats {
    let n = centers.len();
    let whole = |centers: &mut Vec<[f64; D]>, stats: &mut XpsStats| {
        let st = relax_all(centers, radii, field, dem, progress);
        stats.count_relaxation(&st);
        st
    };
    let fresh = n - fresh_from.min(n);
    if !(reach_rel > 0.0) || fresh_from == 0 || fresh == 0 || fresh as f64 > LOCAL_FRESH_MAX * n as f64 {
        return whole(centers, stats);
    }
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let (reach, shell) = (reach_rel * r_max, LOCAL_SHELL_REL * r_max);
    let index = SphereIndex::<D>::around(centers, radii);
    let cs: &[[f64; D]] = centers;
    // free: within `reach` (centre to centre) of a fresh sphere; held: every other sphere
    // a free one could touch after moving `shell`
    let fresh: Vec<usize> = (fresh_from..n).collect();
    let free = near_any(&index, cs, &fresh, |_| reach, |_, _| reach, |_| false);
    let n_free = free.iter().filter(|f| **f).count();
    if n_free as f64 > LOCAL_SHARE_MAX * n as f64 {
        return whole(centers, stats);
    }
    let free_ids: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
    let held = near_any(&index, cs, &free_ids, |i| radii[i] + shell, |i, r| radii[i] + r + shell, |j| free[j]);
    // the region in index order (the packing's spatial order)
    let ids: Vec<usize> = (0..n).filter(|&i| free[i] || held[i]).collect();
    let rs: Vec<f64> = ids.iter().map(|&i| radii[i]).collect();
    let mut r = Relaxation::holding(
        ids.iter().map(|&i| cs[i]).collect(),
        &rs,
        field,
        *dem,
        ids.iter().map(|&i| held[i]).collect(),
    );
    let st = r.run_with_tail(progress, crate::dem::EXACT_TAIL_STEPS, true);
    stats.count_relaxation(&st);
    stats.local_relaxations += 1;
    let mut farthest = 0.0f64;
    for (k, &i) in ids.iter().enumerate() {
        if free[i] {
            farthest = farthest.max(norm(&sub(&r.x[k], &centers[i])));
            centers[i] = r.x[k];
        }
    }
    if farthest >= shell && !progress.cancelled() {
        stats.local_escapes += 1;
        let again = whole(centers, stats);
        return crate::dem::RelaxStats { steps: st.steps + again.steps, ..again };
    }
    st
}

/// Per sphere of `index` (centres `cs`), whether it lies within `reach(k, r_j)` (centre to
/// centre) of one of the spheres `sources` `k`, searched within `query(k)` of each; `skip`
/// leaves a sphere out.
fn near_any<const D: usize>(
    index: &SphereIndex<D>,
    cs: &[[f64; D]],
    sources: &[usize],
    query: impl Fn(usize) -> f64 + Sync,
    reach: impl Fn(usize, f64) -> f64 + Sync,
    skip: impl Fn(usize) -> bool + Sync,
) -> Vec<bool> {
    let ids: Vec<u32> = sources
        .par_iter()
        .flat_map_iter(|&k| {
            let mut ids = Vec::new();
            index.for_each_candidate(&cs[k], query(k), |it| {
                let (s, v) = (reach(k, it.r), sub(&cs[k], &it.c));
                if !skip(it.id as usize) && dot(&v, &v) < s * s {
                    ids.push(it.id);
                }
                true
            });
            ids
        })
        .collect();
    let mut mark = vec![false; cs.len()];
    ids.iter().for_each(|&i| mark[i as usize] = true);
    mark
}

/// [`relax_all`] with `tail` exact-wall steps at the end and the stall stop on or off
/// (off: the final relaxation spends its whole budget on the last overlaps).
fn relax_with<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
    tail: u32,
    stall_stop: bool,
) -> crate::dem::RelaxStats {
    let mut r = Relaxation::new(std::mem::take(centers), radii, field, *dem);
    let st = r.run_with_tail(progress, tail, stall_stop);
    *centers = r.x;
    st
}

/// Every pair overlapping by more than `max_rel` (relative to `r_i + r_j`) as
/// `(relative overlap, i, j)` with `i < j`, the largest overlaps first (ties by index, so
/// the order does not depend on the thread count).
fn overlapping_pairs<const D: usize>(centers: &[[f64; D]], radii: &[f64], max_rel: f64) -> Vec<(f64, u32, u32)> {
    if centers.is_empty() {
        return Vec::new();
    }
    let list = crate::dem::NeighborList::build(centers, radii, 0.0);
    let mut pairs: Vec<(f64, u32, u32)> = (0..centers.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let list = &list;
            list.neighbors(i).iter().filter(move |&&j| (j as usize) > i).filter_map(move |&j| {
                let s = radii[i] + radii[j as usize];
                let rel = (s - norm(&sub(&centers[i], &centers[j as usize]))) / s;
                (rel > max_rel).then_some((rel, i as u32, j))
            })
        })
        .collect();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    pairs
}

/// The smaller sphere of pair `(i, j)`; of two equal ones the later.
fn smaller_of(radii: &[f64], i: usize, j: usize) -> usize {
    if radii[i] < radii[j] || (radii[i] == radii[j] && i > j) {
        i
    } else {
        j
    }
}

/// Which sphere of an overlapping pair [`remove_overlapping`] removes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RemovalPolicy {
    /// The smaller (ties: the later one).
    Smaller,
    /// The later one in the list (the one inserted last), only if its index is at least
    /// `from`: pairs of older spheres stay.
    Newest { from: usize },
}
use RemovalPolicy::Smaller;

/// Remove one sphere of every pair overlapping by more than `max_rel` (relative to
/// `r_i + r_j`), largest overlaps first, chosen by `policy`. Returns the kept spheres (in
/// their original order), the number removed and the largest overlap found.
pub fn remove_overlapping<const D: usize>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    max_rel: f64,
    policy: RemovalPolicy,
) -> (Vec<[f64; D]>, Vec<f64>, u32, f64) {
    remove_worst(centers, radii, max_rel, policy, usize::MAX)
}

/// [`remove_overlapping`] removing at most `most` spheres (those of the worst pairs).
pub fn remove_worst<const D: usize>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    max_rel: f64,
    policy: RemovalPolicy,
    most: usize,
) -> (Vec<[f64; D]>, Vec<f64>, u32, f64) {
    let pairs = overlapping_pairs(&centers, &radii, max_rel);
    let worst = pairs.first().map_or(0.0, |p| p.0);
    let mut gone = vec![false; centers.len()];
    let mut removed = 0;
    for (_, i, j) in pairs {
        if removed as usize >= most {
            break;
        }
        let (i, j) = (i as usize, j as usize);
        if gone[i] || gone[j] {
            continue;
        }
        let k = match policy {
            Smaller => smaller_of(&radii, i, j),
            RemovalPolicy::Newest { from } if i.max(j) >= from => i.max(j),
            RemovalPolicy::Newest { .. } => continue,
        };
        gone[k] = true;
        removed += 1;
    }
    let mut c2 = Vec::with_capacity(centers.len());
    let mut r2 = Vec::with_capacity(centers.len());
    for (i, (c, r)) in centers.into_iter().zip(radii).enumerate() {
        if !gone[i] {
            c2.push(c);
            r2.push(r);
        }
    }
    (c2, r2, removed, worst)
}

/// Spheres across the wall of `field` by more than [`CONTAINMENT_SLACK`] of their radius
/// (exact test) are moved inside along the exact gradient, up to
/// [`crate::dem::WALL_PROJECTIONS`] times; those still across are removed. Returns the
/// kept spheres, how many were across and how many went.
///
/// The relaxation's walls use the fast field and end with exact steps, which leaves every
/// sphere inside almost everywhere; on cow.obj (whose parts overlap) one sphere stayed 5%
/// of its radius across. This makes containment an invariant of the result.
pub fn push_inside<const D: usize, F: Field<D>>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    field: &F,
) -> (Vec<[f64; D]>, Vec<f64>, u32, u32) {
    let moves = crate::dem::WALL_PROJECTIONS as usize;
    // per sphere: whether it was across, and where it ends (None: removed)
    let fixed: Vec<(bool, Option<[f64; D]>)> = centers
        .par_iter()
        .zip(&radii)
        .map(|(c, &r)| {
            let mut p = *c;
            for k in 0..=moves {
                let (d, g) = field.sdf_within(&p, 2.0 * r);
                if d >= r * (1.0 - CONTAINMENT_SLACK) {
                    return (k > 0, Some(p));
                }
                // a little past the wall, so that rounding does not leave it on the line
                p = std::array::from_fn(|a| p[a] + (r - d + CONTAINMENT_SLACK * r) * g[a]);
            }
            (true, None)
        })
        .collect();
    let outside = fixed.iter().filter(|f| f.0).count() as u32;
    let removed = fixed.iter().filter(|f| f.1.is_none()).count() as u32;
    let (c2, r2) = fixed.into_iter().zip(radii).filter_map(|((_, p), r)| p.map(|p| (p, r))).unzip();
    (c2, r2, outside, removed)
}

/// Mean over the spheres of their relative overlaps, `Σ_pairs δ / (r_i + r_j)` divided by
/// the number of spheres (the figure the paper and `verify.py` report).
pub fn mean_overlap<const D: usize>(centers: &[[f64; D]], radii: &[f64]) -> f64 {
    crate::dem::NeighborList::build(centers, radii, 0.0).mean_overlap(centers, radii)
}

/// Solid fraction of spheres (disks) in a container of measure `measure`.
pub fn solid_fraction<const D: usize>(radii: &[f64], measure: f64) -> f64 {
    // (a fold from +0: a float sum starts at -0, which metrics.json would print for a
    // round that inserted nothing; the same value to the bit otherwise)
    radii.iter().fold(0.0, |s, &r| s + ball_measure::<D>(r)) / measure
}
