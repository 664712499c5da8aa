//! Overlaps between particles.

use serde::Serialize;

use super::pairs::for_each_close_pair;
use crate::spatial::Periodicity;

/// Overlap statistics of a packing, as `verify.py` reports them.
///
/// The relative overlap of a pair is `max(0, -gap) / (r_i + r_j)` with
/// `gap = |c_i - c_j| - (r_i + r_j)` (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct OverlapStats {
    /// Pairs overlapping beyond round-off: `gap < -(1e-9 r_min + 1e-9 (r_i + r_j))`, `r_min`
    /// the smallest radius of the packing.
    pub count: usize,
    /// Largest relative overlap over all pairs (0 without overlap).
    pub max_rel: f64,
    /// Sum of the relative overlaps of all pairs divided by the number of PARTICLES
    /// (verify's `mean_rel_over_all_particles`; 0 for an empty packing).
    pub mean_rel: f64,
    /// Mean relative overlap of the `count` pairs (verify's `mean_rel_over_overlapping`;
    /// 0 when `count = 0`).
    pub mean_rel_over_overlapping: f64,
}

/// Overlap statistics of a disk (`D = 2`) or sphere (`D = 3`) packing.
///
/// # Parameters
/// * `centers`: particle centres, length `n`;
/// * `radii`: particle radii (same length unit), length `n`, all `>= 0` with a positive
///   largest one when `n >= 2`.
///
/// # Panics
/// If the lengths differ or the radii are invalid (see [`super::contacts`]).
///
/// ```
/// use grainpack_core::metrics::overlap_stats;
/// // two unit disks 1.8 apart: overlap 0.2, relative 0.1
/// let s = overlap_stats(&[[0.0, 0.0], [1.8, 0.0]], &[1.0, 1.0]);
/// assert_eq!(s.count, 1);
/// assert!((s.max_rel - 0.1).abs() < 1e-15 && (s.mean_rel - 0.05).abs() < 1e-15);
/// // the same pair of spheres, and a third one apart
/// let s = overlap_stats(&[[0.0, 0.0, 0.0], [1.8, 0.0, 0.0], [5.0, 0.0, 0.0]], &[1.0; 3]);
/// assert!((s.mean_rel - 0.1 / 3.0).abs() < 1e-15 && s.mean_rel_over_overlapping == s.max_rel);
/// ```
pub fn overlap_stats<const D: usize>(centers: &[[f64; D]], radii: &[f64]) -> OverlapStats {
    overlap_stats_in(centers, radii, &Periodicity::open())
}

/// [`overlap_stats`] in `cell` (pairs across a periodic cell's faces too).
pub fn overlap_stats_in<const D: usize>(centers: &[[f64; D]], radii: &[f64], cell: &Periodicity<D>) -> OverlapStats {
    let n = centers.len();
    if n == 0 {
        return OverlapStats::default();
    }
    let tol = 1e-9 * radii.iter().copied().fold(f64::INFINITY, f64::min);
    let mut s = OverlapStats::default();
    let mut sum_all = 0.0;
    let mut sum_counted = 0.0;
    // rel = 0: exactly the pairs with gap < 0, the only ones with a positive overlap
    for_each_close_pair(centers, radii, 0.0, cell, |_, _, d, sum_r| {
        let gap = d - sum_r;
        let rel = (-gap / sum_r).max(0.0);
        sum_all += rel;
        s.max_rel = s.max_rel.max(rel);
        if gap < -tol - 1e-9 * sum_r {
            s.count += 1;
            sum_counted += rel;
        }
    });
    s.mean_rel = sum_all / n as f64;
    if s.count > 0 {
        s.mean_rel_over_overlapping = sum_counted / s.count as f64;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_only_overlaps_beyond_round_off() {
        let c = [
            [0.0, 0.0],
            [1.8, 0.0], // overlaps disk 0 by 0.2 (rel 0.1)
            [10.0, 0.0],
            [12.0 - 1e-9, 0.0], // gap -1e-9 > -(1e-9 · 1 + 1e-9 · 2): round-off
            [20.0, 0.0],
            [22.0 - 4e-9, 0.0], // gap -4e-9: counted
        ];
        let r = [1.0; 6];
        let s = overlap_stats(&c, &r);
        assert_eq!(s.count, 2);
        assert!((s.max_rel - 0.1).abs() < 1e-15);
        let tiny = 1e-9 / 2.0;
        let counted = 4e-9 / 2.0;
        assert!((s.mean_rel - (0.1 + tiny + counted) / 6.0).abs() < 1e-12, "{s:?}");
        assert!((s.mean_rel_over_overlapping - (0.1 + counted) / 2.0).abs() < 1e-12);
    }

    #[test]
    fn touching_and_apart_disks_do_not_overlap() {
        let c = [[0.0, 0.0], [2.0, 0.0], [4.5, 0.0]];
        assert_eq!(overlap_stats(&c, &[1.0, 1.0, 1.0]), OverlapStats::default());
        assert_eq!(overlap_stats::<3>(&[], &[]), OverlapStats::default());
    }

    #[test]
    fn unequal_radii_and_nesting() {
        // a small sphere inside a large one: gap = 0.5 - 3 = -2.5, rel = 2.5 / 3
        let s = overlap_stats(&[[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]], &[2.0, 1.0]);
        assert_eq!(s.count, 1);
        assert!((s.max_rel - 2.5 / 3.0).abs() < 1e-15);
    }
}
