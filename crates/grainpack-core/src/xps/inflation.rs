//! Compression by inflation (grainpack's addition, [`XpsParams::inflate`]; off by default,
//! [`super::INFLATE_DEFAULT`]): with relaxation, the rounds insert every drawn radius divided
//! by `inflate` and stop at the first round whose spheres mostly stick (the insert-and-relax
//! protocol jams near solid fraction 0.6 however long it runs); the relaxation then grows
//! every sphere back to its drawn radius in stages, and at jamming removes the smaller
//! spheres of the worst pairs a few at a time; after every growth and before every removal
//! (unless [`XpsParams::swap_tries`] is 0) the compressed spheres trade radii with smaller
//! ones where that lowers the overlap energy ([`super::swap`], which keeps the radii's
//! multiset).

use super::cleanup::{remove_worst_in, RemovalPolicy};
use super::relax::relax_with;
use super::rounds::Run;
#[cfg(doc)]
use super::XpsParams;
use crate::dem::DemParams;
use crate::field::Field;
use crate::progress::Progress;
use std::time::Instant;

/// Radius growth of the first inflation stage (relative); a fast stage doubles it.
pub(crate) const INFLATE_STEP: f64 = 0.004;
/// Largest radius growth of one inflation stage.
pub(crate) const INFLATE_STEP_MAX: f64 = 0.02;
/// A stage ending with a pair overlapping more than this (relative) has met jamming.
pub(crate) const INFLATE_JAMMED: f64 = 3e-3;
/// A stage still overlapping more than this after its retries does not grow the next one.
pub(crate) const INFLATE_HOLD: f64 = 6e-3;
/// Most stages of one inflation that only remove and relax.
pub(crate) const INFLATE_HOLDS_MAX: u32 = 256;
/// At jamming, the share of the spheres (those of the worst pairs) one removal takes.
pub(crate) const INFLATE_REMOVE_SHARE: f64 = 0.001;
/// Removal-and-relax retries of one jammed inflation stage.
pub(crate) const INFLATE_RETRIES: u32 = 4;
/// An inflation stage's relaxation stops once every overlap is below this (relative).
pub(crate) const INFLATE_STAGE_STOP: f64 = 1e-4;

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

impl<const D: usize, F: Field<D>> Run<'_, D, F> {
    /// Remove the smaller sphere of the worst pairs overlapping by more than `max_rel`, at
    /// most `share` of the spheres (at least one). Returns how many went.
    ///
    /// Always the smaller: it frees the least volume that unjams the pair. Taking instead
    /// the sphere whose fine size bin was fullest (to keep the distribution) cost porosity
    /// (docs/xps-tuning.md): a large sphere's hole is
    /// more room than the jam needed, and the refill does not put that much volume back.
    /// The distribution is restored by the fine-bin quotas of the rounds and the refill.
    fn drop_worst(&mut self, max_rel: f64, share: f64) -> u32 {
        self.swap();
        let most = ((share * self.radii.len() as f64).ceil() as usize).max(1);
        let (c, r, removed, _) = remove_worst_in(
            std::mem::take(&mut self.centers),
            std::mem::take(&mut self.radii),
            max_rel,
            RemovalPolicy::Smaller,
            most,
            &self.field.periodicity(),
        );
        self.centers = c;
        self.radii = r;
        removed
    }

    /// One sweep of radius swaps ([`swap`]) while inflating.
    fn swap(&mut self) {
        if let Some(rng) = self.swap_rng.as_mut() {
            let st = super::swap::swap_sweep(&self.centers, &mut self.radii, self.field, self.params.swap_tries, rng);
            self.stats.swapped += st.swapped as u64;
        }
    }
}

impl<const D: usize, F: Field<D>> Run<'_, D, F> {
    /// Grow every sphere from `scale` times its drawn radius back to the drawn radius,
    /// [`INFLATE_STEP`] at a time, relaxing after each stage; at jamming the smaller sphere
    /// of each pair the relaxation cannot separate goes. Returns false when interrupted
    /// (the packing is then the last completed stage's, its radii still scaled).
    pub(super) fn inflate(&mut self, dem: &DemParams, lim: InflateLimits, progress: &dyn Progress) -> bool {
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
        // only compresses it, and the clean-up then loses many spheres)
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
