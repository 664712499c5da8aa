//! The local relaxation of the rounds near jamming (grainpack's addition, off by default,
//! `local_reach`): once the packing is jammed a round inserts a few hundred spheres into
//! its holes, and relaxing all of it for them is most of a large run's time. Only the
//! spheres near the fresh ones move, inside a held shell of the others they could touch;
//! the held frame makes less room for them, which is why it is off by default. No contact
//! is missed: a free sphere that moved farther than the shell allows is relaxed again with
//! the whole packing.

use super::relax::relax_all;
use super::stats::XpsStats;
use crate::dem::{DemParams, RelaxStats, Relaxation, EXACT_TAIL_STEPS};
use crate::field::Field;
use crate::progress::Progress;
use crate::spatial::SphereIndex;
use crate::vector::{dot, sub};
use rayon::prelude::*;

/// A round that inserted at most this share of the spheres relaxes locally.
pub(crate) const LOCAL_FRESH_MAX: f64 = 0.05;
/// The held shell: the spheres a free one could touch after moving this many largest radii.
pub(crate) const LOCAL_SHELL_REL: f64 = 1.0;
/// A local relaxation that would move more than this share of the spheres relaxes them all.
pub(crate) const LOCAL_SHARE_MAX: f64 = 0.5;

/// A round's relaxation (counted into `stats`), `(fresh_from, reach_rel)`: of the whole
/// packing unless `reach_rel` is positive and the spheres from `fresh_from` on (the ones
/// the round inserted) are at most [`LOCAL_FRESH_MAX`] of them; then only of the spheres
/// within `reach_rel` times the largest radius of a fresh one, inside a shell of the others
/// they could touch after moving [`LOCAL_SHELL_REL`] largest radii, held in place.
pub(crate) fn relax_round<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    (fresh_from, reach_rel): (usize, f64),
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
    stats: &mut XpsStats,
) -> RelaxStats {
    let n = centers.len();
    let whole = |centers: &mut Vec<[f64; D]>, stats: &mut XpsStats| {
        let st = relax_all(centers, radii, field, dem, progress);
        stats.count_relaxation(&st);
        st
    };
    let fresh = n - fresh_from.min(n);
    if reach_rel.is_nan()
        || reach_rel <= 0.0
        || fresh_from == 0
        || fresh == 0
        || fresh as f64 > LOCAL_FRESH_MAX * n as f64
    {
        return whole(centers, stats);
    }
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let (reach, shell) = (reach_rel * r_max, LOCAL_SHELL_REL * r_max);
    let cell = field.periodicity();
    let index = SphereIndex::<D>::around_in(centers, radii, &cell, reach.max(2.0 * r_max + shell));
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
    let st = r.run_with_tail(progress, EXACT_TAIL_STEPS, true);
    stats.count_relaxation(&st);
    stats.local_relaxations += 1;
    let mut farthest = 0.0f64;
    for (k, &i) in ids.iter().enumerate() {
        if free[i] {
            farthest = farthest.max(cell.distance(&r.x[k], &centers[i]));
            centers[i] = r.x[k];
        }
    }
    if farthest >= shell && !progress.cancelled() {
        stats.local_escapes += 1;
        let again = whole(centers, stats);
        return RelaxStats { steps: st.steps + again.steps, ..again };
    }
    st
}

/// Per sphere of `index` (centres `cs`), whether it lies within `reach(k, r_j)` (centre to
/// centre) of one of the spheres `sources` `k`, searched within `query(k)` of each; `skip`
/// leaves a sphere out.
pub(crate) fn near_any<const D: usize>(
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
