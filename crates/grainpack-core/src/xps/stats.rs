//! The counters and timings of a run (the `xprotosphere` object of `metrics.json`).

#[cfg(doc)]
use super::{push_inside, swap, CONTAINMENT_SLACK};
use serde::Serialize;

/// Counters and timings of a run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct XpsStats {
    pub rounds: u32,
    pub prototypes: u64,
    pub converged: u64,
    /// Spheres each round inserted (before withdrawals).
    pub inserted_per_round: Vec<u32>,
    /// Spheres each round's relaxation left stuck and withdrew (`WITHDRAW_ABOVE`).
    pub withdrawn_per_round: Vec<u32>,
    pub relax_steps: u64,
    /// Neighbour-list rebuilds over every relaxation (each relaxation's first build
    /// included): with `relax_steps`, how often the spheres moved the Verlet skin apart.
    pub relax_rebuilds: u64,
    pub relax_steps_per_round: Vec<u32>,
    /// Steps times the spheres each moved, over every relaxation (the work of the steps:
    /// a local relaxation moves only part of the packing).
    pub relax_sphere_steps: u64,
    /// Rounds' relaxations run locally ([`super::local`]), and of those the ones where a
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
    /// Shrinks of the final passes (`SHRINK_MARGIN`: a sphere shrunk in two passes counts
    /// twice), and the largest relative shrink of one sphere over all of them.
    pub final_shrunk: u32,
    pub final_shrink_max: f64,
    /// Radius swaps of the inflation ([`swap`]; after every growth and before every removal).
    pub swapped: u64,
    /// Spheres that grew back into free room after the final passes (the regrowth of [`super::cleanup`]), and the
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
    pub(crate) fn count_relaxation(&mut self, st: &crate::dem::RelaxStats) {
        self.relax_steps += st.steps as u64;
        self.relax_sphere_steps += st.steps as u64 * st.moving as u64;
        self.relax_rebuilds += st.neighbor_rebuilds as u64;
    }
}
