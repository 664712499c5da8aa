//! Removal at jamming that keeps the size distribution: the spheres are ranked by radius
//! and cut into as many strata of consecutive radii as spheres must go; each stratum gives
//! up the sphere under the most pressure (the sum of its relative overlaps), ties broken
//! at random. The radii removed are then spread over the distribution as evenly as the
//! count allows (taking the smaller sphere of the worst pairs, XProtoSphere's clean-up,
//! would take mostly small spheres), and each is one whose leaving unjams its neighbours.

use crate::dem::NeighborList;
use crate::spatial::Periodicity;
use crate::Rng;
use ordered_float::OrderedFloat;
use rand::Rng as _;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Which `count` spheres (at most all) go: one per stratum of consecutive radii, the most
/// pressed of each (`true`: removed).
pub(crate) fn strata_to_remove<const D: usize>(
    centers: &[[f64; D]],
    radii: &[f64],
    count: usize,
    cell: &Periodicity<D>,
    rng: &mut Rng,
) -> Vec<bool> {
    let n = centers.len();
    let count = count.min(n);
    let mut gone = vec![false; n];
    if count == 0 {
        return gone;
    }
    let pressure = pressures(centers, radii, cell);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| radii[a].total_cmp(&radii[b]).then(a.cmp(&b)));
    // one random tie-break per sphere, drawn in index order (the same whatever the threads)
    let ties: Vec<u64> = (0..n).map(|_| rng.random()).collect();
    for g in 0..count {
        let stratum = &order[g * n / count..(g + 1) * n / count];
        let pick =
            stratum.iter().copied().max_by(|&a, &b| pressure[a].total_cmp(&pressure[b]).then(ties[a].cmp(&ties[b])));
        if let Some(i) = pick {
            gone[i] = true;
        }
    }
    gone
}

/// Which spheres go so that no pair overlaps by more than `max_rel` (relative to
/// `r_i + r_j`), fewest first: while such a pair is left, the sphere in the most of them
/// goes (ties: the larger sum of their overlaps, then the lower index). Removing the
/// smaller sphere of every such pair, as XProtoSphere's clean-up does, takes a sphere per
/// pair where one sphere pressed by its whole cage would do.
pub(crate) fn cover_overlaps<const D: usize>(
    centers: &[[f64; D]],
    radii: &[f64],
    max_rel: f64,
    cell: &Periodicity<D>,
) -> Vec<bool> {
    let pairs = crate::xps::cleanup::overlapping_pairs(centers, radii, max_rel, cell);
    let n = centers.len();
    let mut gone = vec![false; n];
    // per sphere: its bad pairs (the other sphere, the overlap)
    let mut bad: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    for &(rel, i, j) in &pairs {
        bad[i as usize].push((j, rel));
        bad[j as usize].push((i, rel));
    }
    // (count, overlap sum, lower index first): the most involved sphere on top
    let key = |bad: &[(u32, f64)], gone: &[bool]| {
        bad.iter().filter(|(k, _)| !gone[*k as usize]).fold((0u32, 0.0f64), |(c, s), (_, rel)| (c + 1, s + rel))
    };
    let mut heap: BinaryHeap<(u32, OrderedFloat<f64>, Reverse<u32>)> = BinaryHeap::new();
    for (i, b) in bad.iter().enumerate() {
        if !b.is_empty() {
            let (c, s) = key(b, &gone);
            heap.push((c, OrderedFloat(s), Reverse(i as u32)));
        }
    }
    while let Some((c, s, Reverse(i))) = heap.pop() {
        let i = i as usize;
        if gone[i] {
            continue;
        }
        let now = key(&bad[i], &gone);
        if now.0 == 0 {
            continue;
        }
        if (now.0, OrderedFloat(now.1)) != (c, s) {
            // stale: a neighbour went since this entry was pushed
            heap.push((now.0, OrderedFloat(now.1), Reverse(i as u32)));
            continue;
        }
        gone[i] = true;
    }
    gone
}

/// Keep the items of `v` not marked in `gone`, in order.
pub(crate) fn retain_unmarked<T>(v: &mut Vec<T>, gone: &[bool]) {
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        !gone[k - 1]
    });
}

/// Per sphere, the sum of its relative overlaps `δ / (r_i + r_j)` (by the minimum image
/// in a periodic cell).
fn pressures<const D: usize>(centers: &[[f64; D]], radii: &[f64], cell: &Periodicity<D>) -> Vec<f64> {
    let list = NeighborList::build_in(centers, radii, 0.0, cell);
    (0..centers.len())
        .map(|i| {
            list.neighbors(i)
                .iter()
                .map(|&j| {
                    let j = j as usize;
                    let s = radii[i] + radii[j];
                    ((s - cell.distance(&centers[j], &centers[i])) / s).max(0.0)
                })
                .sum()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng_from_seed;

    #[test]
    fn one_sphere_per_stratum_goes_and_the_most_pressed_first() {
        // ten spheres apart, radii 1..10; spheres 0 and 1 (radii 1, 2) overlap
        let mut c: Vec<[f64; 3]> = (0..10).map(|i| [i as f64 * 100.0, 0.0, 0.0]).collect();
        c[1] = [2.5, 0.0, 0.0];
        let mut r: Vec<f64> = (1..=10).map(f64::from).collect();
        let gone = strata_to_remove(&c, &r, 2, &Periodicity::open(), &mut rng_from_seed(3));
        assert_eq!(gone.iter().filter(|&&g| g).count(), 2);
        retain_unmarked(&mut c, &gone);
        retain_unmarked(&mut r, &gone);
        assert_eq!(r.len(), 8);
        // the first stratum (radii 1-5) gives up an overlapping one, the second one of 6-10
        assert!(r.contains(&1.0) != r.contains(&2.0), "{r:?}");
        assert_eq!(r.iter().filter(|&&x| x > 5.5).count(), 4);
        assert_eq!(c.len(), r.len());
    }

    #[test]
    fn removal_is_seeded() {
        let c: Vec<[f64; 2]> = (0..50).map(|i| [i as f64 * 3.0, 0.0]).collect();
        let r = vec![1.0; 50];
        let run = |seed| {
            let mut c = c.clone();
            let gone = strata_to_remove(&c, &r, 5, &Periodicity::open(), &mut rng_from_seed(seed));
            retain_unmarked(&mut c, &gone);
            c
        };
        assert_eq!(run(1), run(1));
        assert_eq!(run(1).len(), 45);
    }
}
