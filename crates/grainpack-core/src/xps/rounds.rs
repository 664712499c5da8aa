//! The round loop (Algorithm 3 with Algorithm 2's relaxation). One round (an "insertion"):
//! 1. a prototype in every cell of the [`super::grid`] with a target radius `r'` drawn from
//!    the distribution (Algorithm 3 lines 4-5);
//! 2. every prototype walks by Eq. 4 with the decay of Eq. 5 until its radius is within
//!    `radius_tolerance` of its target ([`super::prototype`]), on the first round in the
//!    randomly offset distance field of Eq. 6; in parallel, each prototype on its own;
//! 3. the converged prototypes are filtered and inserted ([`super::insertion`]);
//! 4. with relaxation on, the relaxation of [`crate::dem`] runs (of the whole packing, or
//!    [`super::local`]ly), and spheres it leaves stuck are withdrawn.
//!
//! Rounds repeat up to `insertions` times, or until [`STALL_ROUNDS`] rounds in a row insert
//! (almost) nothing; with inflation they stop at the first round whose spheres mostly
//! stick, the [`super::inflation`] follows, then rounds at the drawn radii. The
//! [`super::cleanup`] and refill rounds without overlap end the packing.

use super::grid::PrototypeGrid;
use super::inflation::InflateLimits;
use super::insertion::{self, Candidate, InsertionRule};
use super::local::relax_round;
use super::prototype::{self, Prototype, WalkContext};
use super::{remove_overlapping_in, solid_fraction, targets, RemovalPolicy, XpsPacking, XpsParams, XpsStats};
use super::{validate, CONTAINMENT_SLACK};
use crate::dem::DemParams;
use crate::field::Field;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::spatial::SphereIndex;
use crate::{CoreError, Rng};
use rand::Rng as _;
use rayon::prelude::*;
use std::time::Instant;

/// Rounds in a row that add (almost) nothing after which the packing stops.
pub(crate) const STALL_ROUNDS: u32 = 3;
/// A round "adds almost nothing" when the count grows by less than this share.
pub(crate) const STALL_GROWTH: f64 = 1e-3;
/// The relaxation after each round stops once every overlap is below this (relative).
pub(crate) const ROUND_STOP_OVERLAP: f64 = 1e-5;
/// After a round's relaxation, a pair overlapping more than this (relative) is stuck: its newer sphere goes.
pub(crate) const WITHDRAW_ABOVE: f64 = 5e-3;
/// Withdrawals after a round's relaxation, each but the last followed by a relaxation.
pub(crate) const WITHDRAW_PASSES: u32 = 2;
/// A round withdrawing more than this share of what it inserted is near jamming.
pub(crate) const WITHDRAW_SHARE_MAX: f64 = 0.5;
/// Smallest growth cap before `ξ` itself is halved.
pub(crate) const GROWTH_MIN: f64 = 0.01;
/// Growth cap factor after a round whose insertions stuck.
pub(crate) const GROWTH_RECOVERY: f64 = 1.25;
/// With relaxation, the first round inserts at most this share of the expected count.
pub(crate) const FIRST_ROUND_SHARE: f64 = 0.5;
/// With relaxation, a later round adds at most this share of the spheres present.
pub(crate) const GROWTH_MAX: f64 = 0.25;
/// Below this `ξ` insertion stops overlapping at all.
pub(crate) const XI_MIN: f64 = 0.02;
/// Rounds without overlap (and relaxation) that refill the holes the clean-up left.
pub(crate) const REFILL_ROUNDS: u32 = 8;
/// Solid fraction of the count the rounds expect (`0.64 measure / E[particle measure]`).
const EXPECTED_SOLID_FRACTION: f64 = 0.64;

/// The state of one packing: the container, the prototype grid and the spheres so far.
pub(crate) struct Run<'a, const D: usize, F: Field<D>> {
    pub field: &'a F,
    pub params: &'a XpsParams,
    pub grid: PrototypeGrid<D>,
    pub r_min: f64,
    pub r_max: f64,
    /// Inserted radii are the drawn ones times this (`1 / inflate` until the inflation).
    pub scale: f64,
    pub budget: Vec<f64>,
    pub targets: targets::TargetSampler<'a>,
    /// The count the rounds expect (for the first round's cap and the progress).
    pub expected: u64,
    pub centers: Vec<[f64; D]>,
    pub radii: Vec<f64>,
    pub stats: XpsStats,
    /// The radius swaps' own generator (drawn once from the caller's when inflating with
    /// swaps on).
    pub swap_rng: Option<Rng>,
}

/// What the rounds carry from one to the next.
struct RoundState {
    /// Rounds so far.
    round: u32,
    /// `ξ` in force: halved whenever a round's relaxation leaves too many spheres stuck.
    xi: f64,
    /// The growth cap (a share of the spheres present).
    growth: f64,
    /// Rounds in a row that added (almost) nothing.
    stall: u32,
    /// Interrupted.
    partial: bool,
}

impl RoundState {
    /// After a relaxed round: halve the growth cap (and, at its floor, `ξ`) when the
    /// round's spheres mostly stuck, else let it recover.
    fn adapt(&mut self, stuck: bool) {
        if stuck {
            self.growth *= 0.5;
            if self.growth < GROWTH_MIN {
                self.growth = GROWTH_MIN;
                self.xi *= 0.5;
                if self.xi < XI_MIN {
                    self.xi = 0.0;
                }
            }
        } else {
            self.growth = (self.growth * GROWTH_RECOVERY).min(GROWTH_MAX);
        }
    }

    /// Count a round that grew the packing from `before` to `after` spheres; true once
    /// [`STALL_ROUNDS`] rounds in a row added (almost) nothing.
    fn stalled(&mut self, before: usize, after: usize) -> bool {
        let grown = after as f64 - before as f64;
        if grown < (STALL_GROWTH * before as f64).max(1.0) {
            self.stall += 1;
            self.stall >= STALL_ROUNDS
        } else {
            self.stall = 0;
            false
        }
    }
}

/// [`super::pack`] with the given inflation thresholds.
pub(crate) fn pack_with<const D: usize, F: Field<D>>(
    field: &F,
    psd: &Psd,
    params: &XpsParams,
    limits: InflateLimits,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<XpsPacking<D>, CoreError> {
    validate(params)?;
    let mut run = Run::new(field, psd, params, rng)?;
    let mut partial = run.rounds(limits, rng, progress);
    if let Some(dem) = &params.relax {
        if !partial && !run.centers.is_empty() && dem.steps > 0 {
            run.final_relaxation(dem, progress);
        }
    }
    run.clean_up();
    if params.relax.is_some() && !partial {
        partial = run.refill(rng, progress);
    }
    // (in a periodic cell every centre is written inside it)
    field.periodicity().wrap_all(&mut run.centers);
    Ok(XpsPacking { centers: run.centers, radii: run.radii, partial, stats: run.stats })
}

impl<'a, const D: usize, F: Field<D>> Run<'a, D, F> {
    /// The prototype grid over `field` and no sphere yet; with inflation and swaps, the
    /// swaps' generator (one draw from `rng`).
    fn new(field: &'a F, psd: &'a Psd, params: &'a XpsParams, rng: &mut Rng) -> Result<Self, CoreError> {
        let grid = PrototypeGrid::new(field, psd, params)?;
        // with inflation the rounds insert spheres `inflate^D` times smaller
        let inflate = if params.relax.is_some() { params.inflate } else { 1.0 };
        let shrink = inflate.powi(D as i32);
        let expected = (field.measure() * EXPECTED_SOLID_FRACTION * shrink / psd.mean_measure()).max(1.0) as u64;
        let mut run = Run {
            field,
            params,
            grid,
            r_min: psd.r_min(),
            r_max: psd.r_max(),
            scale: 1.0 / inflate,
            budget: prototype::step_budget(params.cooling_k),
            targets: targets::TargetSampler::new(psd, true),
            expected,
            centers: Vec::new(),
            radii: Vec::new(),
            stats: XpsStats::default(),
            swap_rng: None,
        };
        if params.relax.is_some() && run.scale < 1.0 && params.swap_tries > 0 {
            use rand::SeedableRng as _;
            run.swap_rng = Some(Rng::seed_from_u64(rng.random::<u64>()));
        }
        Ok(run)
    }
}

impl<const D: usize, F: Field<D>> Run<'_, D, F> {
    /// The rounds: with inflation, rounds at the shrunk radii until they jam, the
    /// inflation, and rounds at the drawn radii into what room it left (until they jam
    /// too). Returns whether the packing was interrupted.
    fn rounds(&mut self, limits: InflateLimits, rng: &mut Rng, progress: &dyn Progress) -> bool {
        let relax = self.params.relax.is_some();
        let inflating = relax && self.scale < 1.0;
        let xi = if relax { self.params.overlap_tolerance } else { 0.0 };
        let mut st = RoundState { round: 0, xi, growth: GROWTH_MAX, stall: 0, partial: false };
        for phase in 0..if inflating { 2 } else { 1 } {
            if phase == 1 && !self.inflation_phase(limits, progress, &mut st) {
                break;
            }
            while st.round < self.params.insertions {
                if progress.cancelled() {
                    st.partial = true;
                    break;
                }
                if !self.round(phase, inflating, rng, progress, &mut st) {
                    break;
                }
            }
        }
        if !inflating {
            self.stats.solid_fraction_rounds = solid_fraction::<D>(&self.radii, self.field.measure());
            self.stats.solid_fraction_inflated = self.stats.solid_fraction_rounds;
            self.stats.inflate_reached = self.scale;
        }
        st.partial
    }

    /// Between the two phases of an inflating run: the inflation. Returns whether the
    /// rounds go on.
    fn inflation_phase(&mut self, limits: InflateLimits, progress: &dyn Progress, st: &mut RoundState) -> bool {
        self.stats.solid_fraction_rounds = solid_fraction::<D>(&self.radii, self.field.measure());
        if st.partial || self.centers.is_empty() {
            return false;
        }
        if let Some(dem) = &self.params.relax {
            st.partial = !self.inflate(dem, limits, progress);
            self.recount();
        }
        self.stats.solid_fraction_inflated = solid_fraction::<D>(&self.radii, self.field.measure());
        if st.partial {
            return false;
        }
        st.stall = 0;
        st.growth = GROWTH_MAX;
        true
    }

    /// One round: insertion, relaxation and withdrawals, the round's figures. Returns
    /// whether the rounds go on.
    fn round(
        &mut self,
        phase: u32,
        inflating: bool,
        rng: &mut Rng,
        progress: &dyn Progress,
        st: &mut RoundState,
    ) -> bool {
        let before = self.centers.len();
        let cap = self.params.relax.is_some().then(|| {
            if before == 0 {
                (FIRST_ROUND_SHARE * self.expected as f64).ceil() as u64
            } else {
                (st.growth * before as f64).ceil() as u64
            }
        });
        // the state before the round: an interrupted relaxation goes back to it (its
        // overlaps would cost far more spheres in the clean-up than the round added)
        self.sort_spatially();
        let saved = self.params.relax.is_some().then(|| (self.centers.clone(), self.radii.clone()));
        let inserted = self.insert(st.round, st.xi, cap, rng);
        st.round += 1;
        self.stats.rounds = st.round;
        self.stats.inserted_per_round.push(inserted as u32);
        let mut withdrawn = 0;
        if let Some(dem) = self.params.relax.filter(|d| inserted > 0 && d.steps > 0 && st.xi > 0.0) {
            let t2 = Instant::now();
            let steps;
            (withdrawn, steps) = self.settle(before, &dem, progress);
            self.stats.relax_steps_per_round.push(steps);
            if progress.cancelled() {
                // (the first round has nothing to go back to: the clean-up prunes it)
                if let Some((c, r)) = saved.filter(|s| !s.0.is_empty()) {
                    (self.centers, self.radii) = (c, r);
                }
                self.stats.time_relax_s += t2.elapsed().as_secs_f64();
                st.partial = true;
                return false;
            }
            let stuck = withdrawn as f64 > WITHDRAW_SHARE_MAX * inserted as f64;
            if stuck && inflating {
                // near jamming: the inflation takes over (or, after it, the end). After the
                // inflation such a round goes back to the state before it: what it leaves
                // overlapping cost the clean-up far more spheres than it kept
                if phase == 1 {
                    if let Some((c, r)) = saved {
                        (self.centers, self.radii) = (c, r);
                    }
                }
                self.stats.time_relax_s += t2.elapsed().as_secs_f64();
                self.record_round(withdrawn, st.xi);
                return false;
            }
            st.adapt(stuck);
            self.stats.time_relax_s += t2.elapsed().as_secs_f64();
        }
        self.record_round(withdrawn, st.xi);
        self.recount();
        progress.update("xprotosphere", self.centers.len() as u64, self.expected);
        !st.stalled(before, self.centers.len())
    }

    /// A round's relaxation (Algorithm 2 lines 4-9); spheres it leaves stuck are withdrawn
    /// and the rest relaxed again, and those this leaves stuck withdrawn too
    /// ([`WITHDRAW_PASSES`]). Returns how many were withdrawn and the steps relaxed.
    fn settle(&mut self, before: usize, dem: &DemParams, progress: &dyn Progress) -> (usize, u32) {
        let round_dem = DemParams { stop_overlap: dem.stop_overlap.max(ROUND_STOP_OVERLAP), ..*dem };
        let reach = self.params.local_reach;
        let field = self.field;
        let mut st =
            relax_round(&mut self.centers, &self.radii, (before, reach), field, &round_dem, progress, &mut self.stats);
        let mut steps = st.steps;
        let mut withdrawn = 0;
        for pass in 0..WITHDRAW_PASSES {
            if st.max_overlap_end <= WITHDRAW_ABOVE || progress.cancelled() {
                break;
            }
            let (c2, r2, w, _) = remove_overlapping_in(
                std::mem::take(&mut self.centers),
                std::mem::take(&mut self.radii),
                WITHDRAW_ABOVE,
                RemovalPolicy::Newest { from: before },
                &field.periodicity(),
            );
            (self.centers, self.radii) = (c2, r2);
            withdrawn += w as usize;
            // (with local relaxations the last one stays: without it the faster settings
            // lost density)
            let last = pass + 1 == WITHDRAW_PASSES && (reach.is_nan() || reach <= 0.0);
            if w == 0 || last {
                break;
            }
            st = relax_round(
                &mut self.centers,
                &self.radii,
                (before, reach),
                field,
                &round_dem,
                progress,
                &mut self.stats,
            );
            steps += st.steps;
        }
        (withdrawn, steps)
    }

    /// Refill the holes the inflation's removals and the clean-up left, without overlap
    /// (nothing to relax; the rounds' last relaxations also open room). Returns whether it
    /// was interrupted.
    fn refill(&mut self, rng: &mut Rng, progress: &dyn Progress) -> bool {
        self.recount();
        for k in 0..REFILL_ROUNDS {
            if progress.cancelled() {
                return true;
            }
            let added = self.insert(self.params.insertions + k, 0.0, None, rng);
            self.stats.refilled += added as u32;
            self.recount();
            if (added as f64) < (STALL_GROWTH * self.centers.len() as f64).max(1.0) {
                break;
            }
        }
        false
    }

    /// Reorder the spheres along a Z-order curve of the prototype grid (ties keep their
    /// order). The relaxations gather each sphere's neighbours: in insertion order
    /// (each round by radius) they are scattered over memory, and past a few tens of
    /// thousands of spheres most of a step is cache misses.
    pub(super) fn sort_spatially(&mut self) {
        let order = crate::spatial::morton_order(&self.centers, self.grid.lo, self.grid.cell);
        self.centers = order.iter().map(|&i| self.centers[i]).collect();
        self.radii = order.iter().map(|&i| self.radii[i]).collect();
    }

    /// Count the spheres per bin of the distribution (at their drawn radii).
    pub(super) fn recount(&mut self) {
        if self.scale == 1.0 {
            self.targets.recount(&self.radii);
        } else {
            let drawn: Vec<f64> = self.radii.iter().map(|r| r / self.scale).collect();
            self.targets.recount(&drawn);
        }
    }

    /// The figures of a round that withdrew `withdrawn` spheres and left `ξ` at `xi`.
    pub(super) fn record_round(&mut self, withdrawn: usize, xi: f64) {
        self.stats.withdrawn_per_round.push(withdrawn as u32);
        self.stats.overlap_tolerance_per_round.push(xi);
        self.stats.solid_fraction_per_round.push(solid_fraction::<D>(&self.radii, self.field.measure()));
    }

    /// One insertion (Algorithm 3 lines 4-19) with overlap `xi` (relative to the new
    /// sphere's radius), at most `cap` spheres. Returns how many were inserted.
    pub(super) fn insert(&mut self, round: u32, xi: f64, cap: Option<u64>, rng: &mut Rng) -> usize {
        // 1. prototypes (sequential draws, cell order); in a periodic cell no offset field
        // (there is no wall for its levels to follow)
        let t0 = Instant::now();
        let cell = self.field.periodicity();
        let protos: Vec<Prototype<D>> = self
            .grid
            .cells
            .iter()
            .map(|&id| {
                let c = self.grid.cell_lo(id as usize);
                let p: [f64; D] = std::array::from_fn(|a| c[a] + rng.random::<f64>() * self.grid.cell);
                let target = self.targets.sample(rng) * self.scale;
                let offset_spacing = if round == 0 && !cell.is_periodic() {
                    let rho = self.params.oddf.0 + (self.params.oddf.1 - self.params.oddf.0) * rng.random::<f64>();
                    Some(rho * self.grid.d_max)
                } else {
                    None
                };
                Prototype { p, target, offset_spacing }
            })
            .collect();
        // 2. walks (parallel, per prototype) against Ω ∪ spheres
        let (r_min, r_max) = (self.r_min * self.scale, self.r_max * self.scale);
        let reach = prototype::SEARCH_REACH_REL * r_max;
        let index = SphereIndex::<D>::build_in(
            self.grid.lo,
            self.grid.hi,
            r_min,
            r_max,
            &self.centers,
            &self.radii,
            &cell,
            reach,
        );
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
        let greedy = insertion::select_in(&mut cands, &rule, None, &cell).len() as u64;
        let cap = cap.map_or(greedy, |c| c.min(greedy));
        let targets = &self.targets;
        let scale = self.scale;
        let bin = |r: f64| targets.bin_of(r / scale);
        let accepted = match targets.quotas(targets.count() + cap) {
            Some(left) => insertion::select_in(&mut cands, &rule, Some(insertion::Quotas { bin: &bin, left }), &cell),
            None => insertion::select_in(&mut cands, &rule, None, &cell).into_iter().take(cap as usize).collect(),
        };
        for (c, r) in &accepted {
            self.centers.push(*c);
            self.radii.push(*r);
        }
        self.stats.time_insertion_s += t1.elapsed().as_secs_f64();
        accepted.len()
    }
}
