//! The contact graph: pairs whose gap is below a fraction of their summed radii.

use crate::dem::NeighborList;
use crate::spatial::Periodicity;
#[cfg(test)]
use crate::vector::{norm, sub};

/// Extra reach of the candidate search, relative to the largest radius: the neighbour list
/// keeps pairs closer than `r_i + r_j + skin` by a squared test, so a pair exactly at the
/// threshold could be lost to rounding without it; the exact test decides afterwards.
const CANDIDATE_MARGIN_REL: f64 = 1e-9;

/// Call `f(i, j, distance, r_i + r_j)` for every pair `i < j` with
/// `|c_i - c_j| - (r_i + r_j) < rel · (r_i + r_j)`, in ascending `(i, j)` order.
///
/// Candidates come from a [`NeighborList`] whose skin is the largest reach of a contact,
/// `2 r_max max(rel, 0)`, plus [`CANDIDATE_MARGIN_REL`]` r_max`.
///
/// # Panics
/// If the slices differ in length, hold more than `u32::MAX` particles, a radius is
/// negative or not finite, the largest radius is not positive, or `rel` is not a finite
/// number above -1.
pub(crate) fn for_each_close_pair<const D: usize>(
    centers: &[[f64; D]],
    radii: &[f64],
    rel: f64,
    cell: &Periodicity<D>,
    mut f: impl FnMut(u32, u32, f64, f64),
) {
    assert_eq!(centers.len(), radii.len(), "one radius per centre");
    assert!(rel.is_finite() && rel > -1.0, "relative gap must be finite and > -1, got {rel}");
    let n = centers.len();
    if n < 2 {
        return;
    }
    assert!(n <= u32::MAX as usize, "too many particles for u32 ids");
    assert!(radii.iter().all(|r| r.is_finite() && *r >= 0.0), "radii must be finite and >= 0");
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    assert!(r_max > 0.0, "the largest radius must be positive");
    let skin = (2.0 * rel.max(0.0) + CANDIDATE_MARGIN_REL) * r_max;
    let list = NeighborList::build_in(centers, radii, skin, cell);
    for i in 0..n {
        // the list's rows are sorted: the pairs come in ascending (i, j) order
        for &j in list.neighbors(i).iter().filter(|&&j| j as usize > i) {
            let s = radii[i] + radii[j as usize];
            let d = cell.distance(&centers[i], &centers[j as usize]);
            if d - s < rel * s {
                f(i as u32, j, d, s);
            }
        }
    }
}

/// All contacts of a disk (`D = 2`) or sphere (`D = 3`) packing.
///
/// # Parameters
/// * `centers`: particle centres, length `n`;
/// * `radii`: particle radii (same length unit), length `n`, all `>= 0` with a positive
///   largest one;
/// * `rel`: relative gap threshold (dimensionless, `> -1`); the seed thesis and
///   `verify.py` use `0.05` ([`crate::tolerance::METRIC_CONTACT_REL`]).
///
/// # Returns
/// Every pair `(i, j)`, `i < j`, with gap `|c_i - c_j| - (r_i + r_j) < rel · (r_i + r_j)`,
/// sorted ascending by `i` then `j` (so the output is deterministic).
///
/// # Panics
/// If the lengths differ, a radius is negative or not finite, all radii are zero, or
/// `rel` is not finite and above -1.
///
/// ```
/// use grainpack_core::metrics::contacts;
/// let c = [[0.0, 0.0], [2.05, 0.0], [5.0, 0.0]];
/// // gap 0.05 < 0.05 · 2 = 0.1: a contact; the third disk is 0.95 away
/// assert_eq!(contacts(&c, &[1.0, 1.0, 1.0], 0.05), vec![(0, 1)]);
/// let s = [[0.0, 0.0, 0.0], [0.0, 0.0, 2.01]];
/// assert_eq!(contacts(&s, &[1.0, 1.0], 0.05), vec![(0, 1)]);
/// ```
pub fn contacts<const D: usize>(centers: &[[f64; D]], radii: &[f64], rel: f64) -> Vec<(u32, u32)> {
    contacts_in(centers, radii, rel, &Periodicity::open())
}

/// [`contacts`] in `cell`: in a periodic cell, pairs across its faces by the minimum image.
pub fn contacts_in<const D: usize>(
    centers: &[[f64; D]],
    radii: &[f64],
    rel: f64,
    cell: &Periodicity<D>,
) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for_each_close_pair(centers, radii, rel, cell, |i, j, _, _| out.push((i, j)));
    out
}

/// Coordination numbers from a contact list (any dimension).
///
/// # Parameters
/// * `n`: number of particles; every id in `contacts` must be `< n`;
/// * `contacts`: pairs of particle ids, each contact listed once.
///
/// # Returns
/// `(mean, per_particle)`: the number of contacts of each particle (length `n`) and their
/// mean, `2 · len(contacts) / n` (0 for `n = 0`).
///
/// # Panics
/// If an id is `>= n`.
///
/// ```
/// use grainpack_core::metrics::coordination;
/// assert_eq!(coordination(3, &[(0, 1), (1, 2)]), (4.0 / 3.0, vec![1, 2, 1]));
/// ```
pub fn coordination(n: usize, contacts: &[(u32, u32)]) -> (f64, Vec<u32>) {
    let mut deg = vec![0u32; n];
    for &(i, j) in contacts {
        deg[i as usize] += 1;
        deg[j as usize] += 1;
    }
    let mean = if n == 0 { 0.0 } else { deg.iter().map(|&d| f64::from(d)).sum::<f64>() / n as f64 };
    (mean, deg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A triangular lattice of touching unit disks, `rows` × `cols`.
    fn hex_patch(rows: usize, cols: usize) -> Vec<[f64; 2]> {
        let mut c = Vec::new();
        for j in 0..rows {
            for i in 0..cols {
                let x = 2.0 * i as f64 + if j % 2 == 1 { 1.0 } else { 0.0 };
                c.push([x, j as f64 * 3f64.sqrt()]);
            }
        }
        c
    }

    #[test]
    fn hexagonal_patch_interior_has_six_contacts() {
        let (rows, cols) = (7, 8);
        let c = hex_patch(rows, cols);
        let r = vec![1.0; c.len()];
        let contacts = contacts(&c, &r, 0.05);
        let (mean, deg) = coordination(c.len(), &contacts);
        for j in 0..rows {
            for i in 0..cols {
                let k = j * cols + i;
                let interior = j > 0 && j + 1 < rows && i > 0 && i + 1 < cols;
                if interior {
                    assert_eq!(deg[k], 6, "particle {k} at ({i}, {j})");
                } else {
                    assert!(deg[k] >= 2 && deg[k] < 6, "boundary particle {k}: {}", deg[k]);
                }
            }
        }
        assert!((mean - 2.0 * contacts.len() as f64 / c.len() as f64).abs() < 1e-15);
        // sorted, i < j, no duplicates
        assert!(contacts.windows(2).all(|w| w[0] < w[1]));
        assert!(contacts.iter().all(|(i, j)| i < j));
    }

    #[test]
    fn threshold_is_strict_and_relative() {
        let c = [[0.0, 0.0], [3.0 + 0.25, 0.0]];
        let r = [1.0, 2.0];
        // gap 0.25 = rel · 3 at rel = 1/12: not a contact (strict), a contact just above
        assert!(contacts(&c, &r, 0.25 / 3.0 - 1e-12).is_empty());
        assert_eq!(contacts(&c, &r, 0.25 / 3.0 + 1e-12), vec![(0, 1)]);
        assert!(contacts(&c, &r, 0.0).is_empty());
        // negative rel: only overlaps deeper than |rel| (r_i + r_j)
        let c = [[0.0, 0.0], [2.9, 0.0]];
        assert_eq!(contacts(&c, &r, -0.03), vec![(0, 1)]);
        assert!(contacts(&c, &r, -0.04).is_empty());
    }

    #[test]
    fn far_apart_clusters() {
        let mut c = hex_patch(3, 3);
        let far: Vec<[f64; 2]> = c.iter().map(|p| [p[0] + 1e9, p[1] - 1e9]).collect();
        c.extend(far);
        let contacts = contacts(&c, &vec![1.0; c.len()], 0.05);
        assert_eq!(contacts.len(), 2 * 16);
        assert!(contacts.iter().all(|&(i, j)| (i < 9) == (j < 9)));
    }

    #[test]
    fn empty_and_single() {
        assert!(contacts::<2>(&[], &[], 0.05).is_empty());
        assert!(contacts(&[[0.0, 0.0, 0.0]], &[1.0], 0.05).is_empty());
        assert_eq!(coordination(0, &[]), (0.0, vec![]));
    }

    fn brute<const D: usize>(centers: &[[f64; D]], radii: &[f64], rel: f64) -> Vec<(u32, u32)> {
        let mut out = vec![];
        for i in 0..centers.len() {
            for j in i + 1..centers.len() {
                let s = radii[i] + radii[j];
                if norm(&sub(&centers[i], &centers[j])) - s < rel * s {
                    out.push((i as u32, j as u32));
                }
            }
        }
        out
    }

    proptest! {
        #[test]
        fn contacts_equal_brute_force_2d(
            disks in prop::collection::vec((0.0f64..10.0, 0.0f64..10.0, 0.05f64..1.0), 0..80),
            rel in 0.0f64..0.3,
        ) {
            let c: Vec<[f64; 2]> = disks.iter().map(|d| [d.0, d.1]).collect();
            let r: Vec<f64> = disks.iter().map(|d| d.2).collect();
            prop_assert_eq!(contacts(&c, &r, rel), brute(&c, &r, rel));
        }

        #[test]
        fn contacts_equal_brute_force_3d(
            balls in prop::collection::vec((0.0f64..6.0, 0.0f64..6.0, 0.0f64..6.0, 0.05f64..1.0), 0..60),
            rel in -0.2f64..0.3,
        ) {
            let c: Vec<[f64; 3]> = balls.iter().map(|d| [d.0, d.1, d.2]).collect();
            let r: Vec<f64> = balls.iter().map(|d| d.3).collect();
            prop_assert_eq!(contacts(&c, &r, rel), brute(&c, &r, rel));
        }
    }
}
