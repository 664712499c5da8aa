//! The end of a packing: the final relaxation passes (relax, then relieve what stays
//! overlapped by shrinking within the radius tolerance or removing the smaller sphere),
//! the unload of a jammed packing's pressure, the regrowth into the room that freed, and
//! the strict clean-up that makes containment and the overlap bound invariants of the
//! result, so that a packing handed to a DEM code starts without stored elastic energy.

use super::measure::mean_overlap_in;
use super::relax::relax_with;
use super::rounds::Run;
use crate::dem::{NeighborList, EXACT_TAIL_STEPS, WALL_PROJECTIONS};
use crate::field::Field;
use crate::progress::Progress;
use crate::spatial::Periodicity;
use crate::vector::ball_measure;
use rayon::prelude::*;
use std::time::Instant;

/// Largest overlap, relative to `r_i + r_j`, that the final clean-up leaves in place.
pub const FINAL_OVERLAP_MAX: f64 = 1e-4;
/// Containment slack of the exact check before an insertion, relative to the radius.
pub const CONTAINMENT_SLACK: f64 = 1e-6;
/// Relax-and-relieve passes of the final stage.
pub(crate) const FINAL_PASSES: u32 = 8;
/// Between final passes, the most spheres (a share) that unrelievable pairs lose at a time.
pub(crate) const FINAL_REMOVE_SHARE: f64 = 0.005;
/// Between final passes, an overlapping pair shrinks by its relative overlap times this.
pub(crate) const SHRINK_MARGIN: f64 = 1.01;
/// After the final passes, a mean overlap (per sphere, relative) above this unloads the packing.
pub(crate) const UNLOAD_ABOVE: f64 = 2e-6;
/// The unload shrinks every radius by this times the mean overlap...
pub(crate) const UNLOAD_FACTOR: f64 = 4.0;
/// ...and by at most this (relative; far inside `radius_tolerance`).
pub(crate) const UNLOAD_MAX: f64 = 2e-4;
/// Passes of [`regrow`] (each takes at most half the gaps left).
pub(crate) const REGROW_ITERATIONS: u32 = 12;
/// Share of its room a sphere takes in one pass of [`regrow`] (under all, so that rounding never closes a gap).
pub(crate) const REGROW_SHARE: f64 = 1.0 - 1e-9;

impl<const D: usize, F: Field<D>> Run<'_, D, F> {
    /// The final relaxation: where it cannot clear the overlaps (a jammed packing), the
    /// pairs left are relieved and it relaxes again, a few times ([`FINAL_PASSES`]); then
    /// the unload and the regrowth.
    pub(super) fn final_relaxation(&mut self, dem: &crate::dem::DemParams, progress: &dyn Progress) {
        let t2 = Instant::now();
        let start = self.final_passes(dem, progress);
        self.unload(dem, progress);
        // what the shrinks and the unload freed and nobody took, the spheres take back
        if !progress.cancelled() {
            let caps: Vec<f64> = start.iter().map(|s| s.1).collect();
            let (grown, before, after) = regrow(&self.centers, &mut self.radii, &caps, self.field);
            self.stats.regrown = grown;
            self.stats.regrow_solid_fraction = (after - before) / self.field.measure();
        }
        self.stats.time_relax_s += t2.elapsed().as_secs_f64();
    }

    /// Relax-and-relieve passes ([`relieve_worst`]); returns each sphere's floor and the
    /// radius it started the passes with.
    fn final_passes(&mut self, dem: &crate::dem::DemParams, progress: &dyn Progress) -> Vec<(f64, f64)> {
        // how far each sphere may shrink (SHRINK_MARGIN), and the radii it started from
        let tol = self.params.radius_tolerance;
        let r_min = self.r_min;
        let mut start: Vec<(f64, f64)> = self.radii.iter().map(|&r| ((r * (1.0 - tol)).max(r_min.min(r)), r)).collect();
        for pass in 0..FINAL_PASSES {
            let st = relax_with(&mut self.centers, &self.radii, self.field, dem, progress, EXACT_TAIL_STEPS, false);
            self.stats.count_relaxation(&st);
            self.stats.energy_start_last = st.energy_start;
            self.stats.energy_end_last = st.energy_end;
            if st.max_overlap_end <= FINAL_OVERLAP_MAX || pass + 1 == FINAL_PASSES || progress.cancelled() {
                break;
            }
            let (shrunk, removed) = relieve_worst(
                &mut self.centers,
                &mut self.radii,
                &mut start,
                FINAL_OVERLAP_MAX,
                FINAL_REMOVE_SHARE,
                &self.field.periodicity(),
            );
            self.stats.final_shrunk += shrunk;
            self.stats.removed_overlapping += removed;
        }
        self.stats.final_shrink_max = self.radii.iter().zip(&start).map(|(&r, s)| 1.0 - r / s.1).fold(0.0, f64::max);
        start
    }

    /// A jammed packing keeps small overlaps on most contacts (its pressure): every radius
    /// gives up a few times their mean (at most [`UNLOAD_MAX`], never below the
    /// distribution's `r_min`), and a last relaxation lets the packing settle unloaded.
    fn unload(&mut self, dem: &crate::dem::DemParams, progress: &dyn Progress) {
        let mean = mean_overlap_in(&self.centers, &self.radii, &self.field.periodicity());
        self.stats.mean_overlap_before_unload = mean;
        if mean > UNLOAD_ABOVE && !progress.cancelled() {
            let u = (UNLOAD_FACTOR * mean).min(UNLOAD_MAX);
            self.stats.unload = u;
            let floor = self.r_min;
            self.radii.iter_mut().for_each(|r| *r = (*r * (1.0 - u)).max(floor.min(*r)));
            let st = relax_with(&mut self.centers, &self.radii, self.field, dem, progress, EXACT_TAIL_STEPS, false);
            self.stats.count_relaxation(&st);
        }
    }

    /// The strict clean-up: spheres across the wall moved inside (with relaxation), then one
    /// sphere of every pair still overlapping by more than [`FINAL_OVERLAP_MAX`] removed.
    pub(super) fn clean_up(&mut self) {
        // the pair search sees the spheres near a face again across it only when every
        // centre is in the cell (insertions without a relaxation leave some outside it)
        self.field.periodicity().wrap_all(&mut self.centers);
        if self.params.relax.is_some() && !self.centers.is_empty() {
            let (c, r, outside, gone) =
                push_inside(std::mem::take(&mut self.centers), std::mem::take(&mut self.radii), self.field);
            (self.centers, self.radii) = (c, r);
            self.stats.outside_after_relax = outside;
            self.stats.outside_removed = gone;
        }
        let (c2, r2, removed, worst) = remove_overlapping_in(
            std::mem::take(&mut self.centers),
            std::mem::take(&mut self.radii),
            FINAL_OVERLAP_MAX,
            RemovalPolicy::Smaller,
            &self.field.periodicity(),
        );
        self.centers = c2;
        self.radii = r2;
        self.stats.removed_overlapping += removed;
        self.stats.max_overlap_before_cleanup = worst;
    }
}

/// One relief between the final passes of [`super::pack`] ([`SHRINK_MARGIN`]): every sphere of a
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
    cell: &Periodicity<D>,
) -> (u32, u32) {
    let (cs, rs): (&[[f64; D]], &[f64]) = (centers, radii);
    let pairs = overlapping_pairs(cs, rs, max_rel, cell);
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
    if centers.is_empty() || room.is_nan() || room <= 0.0 {
        return (0, before, before);
    }
    let cell = field.periodicity();
    let list = NeighborList::build_in(centers, radii, 2.0 * room, &cell);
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
                    g = g.min(0.5 * (cell.distance(&centers[i], &centers[j]) - r[i] - r[j]));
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

/// Every pair overlapping by more than `max_rel` (relative to `r_i + r_j`) as
/// `(relative overlap, i, j)` with `i < j`, the largest overlaps first (ties by index, so
/// the order does not depend on the thread count).
pub(crate) fn overlapping_pairs<const D: usize>(
    centers: &[[f64; D]],
    radii: &[f64],
    max_rel: f64,
    cell: &Periodicity<D>,
) -> Vec<(f64, u32, u32)> {
    if centers.is_empty() {
        return Vec::new();
    }
    let list = NeighborList::build_in(centers, radii, 0.0, cell);
    let mut pairs: Vec<(f64, u32, u32)> = (0..centers.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let list = &list;
            list.neighbors(i).iter().filter(move |&&j| (j as usize) > i).filter_map(move |&j| {
                let s = radii[i] + radii[j as usize];
                let rel = (s - cell.distance(&centers[i], &centers[j as usize])) / s;
                (rel > max_rel).then_some((rel, i as u32, j))
            })
        })
        .collect();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    pairs
}

/// The smaller sphere of pair `(i, j)`; of two equal ones the later.
pub(crate) fn smaller_of(radii: &[f64], i: usize, j: usize) -> usize {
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

/// [`remove_overlapping`] in `cell` (pairs across a periodic cell's faces too).
pub fn remove_overlapping_in<const D: usize>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    max_rel: f64,
    policy: RemovalPolicy,
    cell: &Periodicity<D>,
) -> (Vec<[f64; D]>, Vec<f64>, u32, f64) {
    remove_worst_in(centers, radii, max_rel, policy, usize::MAX, cell)
}

/// [`remove_overlapping`] removing at most `most` spheres (those of the worst pairs).
pub fn remove_worst<const D: usize>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    max_rel: f64,
    policy: RemovalPolicy,
    most: usize,
) -> (Vec<[f64; D]>, Vec<f64>, u32, f64) {
    remove_worst_in(centers, radii, max_rel, policy, most, &Periodicity::open())
}

/// [`remove_worst`] in `cell` (pairs across a periodic cell's faces too).
pub fn remove_worst_in<const D: usize>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    max_rel: f64,
    policy: RemovalPolicy,
    most: usize,
    cell: &Periodicity<D>,
) -> (Vec<[f64; D]>, Vec<f64>, u32, f64) {
    let pairs = overlapping_pairs(&centers, &radii, max_rel, cell);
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
            RemovalPolicy::Smaller => smaller_of(&radii, i, j),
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
/// sphere inside almost everywhere, but not on meshes whose parts overlap. This makes
/// containment an invariant of the result.
pub fn push_inside<const D: usize, F: Field<D>>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    field: &F,
) -> (Vec<[f64; D]>, Vec<f64>, u32, u32) {
    let moves = WALL_PROJECTIONS as usize;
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
