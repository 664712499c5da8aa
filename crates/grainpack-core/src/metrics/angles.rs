//! Distribution of contact normal directions.

use crate::geometry::{angle_of, DVec2};
use crate::spatial::Periodicity;

/// Histogram of contact directions over `[0, 360)` degrees.
///
/// Each contact `(i, j)` adds its direction `θ` (of `c_j - c_i`, counter-clockwise from
/// `+x`) and the opposite one `θ + 180°`, so the histogram is centrally symmetric and sums
/// to `2 · len(contacts)`. Bin `k` covers `[k · 360/bins, (k + 1) · 360/bins)` degrees.
///
/// # Parameters
/// * `centers`: particle centres;
/// * `contacts`: pairs of indices into `centers`;
/// * `bins`: number of bins (0 gives an empty histogram).
///
/// # Returns
/// `bins` counts. A contact between coincident centres has no direction and is skipped.
///
/// # Panics
/// If an index is out of range.
///
/// ```
/// use grainpack_core::metrics::contact_angle_histogram_2d;
/// let c = [[0.0, 0.0], [0.0, 2.0]];
/// // one vertical contact: 90° and 270°
/// assert_eq!(contact_angle_histogram_2d(&c, &[(0, 1)], 4), vec![0, 1, 0, 1]);
/// ```
pub fn contact_angle_histogram_2d(centers: &[[f64; 2]], contacts: &[(u32, u32)], bins: usize) -> Vec<u64> {
    contact_angle_histogram_2d_in(centers, contacts, bins, &Periodicity::open())
}

/// [`contact_angle_histogram_2d`] in `cell` (directions across a periodic cell's faces by
/// the minimum image).
pub fn contact_angle_histogram_2d_in(
    centers: &[[f64; 2]],
    contacts: &[(u32, u32)],
    bins: usize,
    cell: &Periodicity<2>,
) -> Vec<u64> {
    let mut h = vec![0u64; bins];
    if bins == 0 {
        return h;
    }
    let bin = |deg: f64| ((deg / 360.0 * bins as f64).floor() as usize).min(bins - 1);
    for &(i, j) in contacts {
        let v = DVec2::from(cell.delta(&centers[j as usize], &centers[i as usize]));
        if v == DVec2::ZERO {
            continue;
        }
        let theta = angle_of(v).to_degrees().min(360.0);
        let opposite = if theta >= 180.0 { theta - 180.0 } else { theta + 180.0 };
        h[bin(theta)] += 1;
        h[bin(opposite)] += 1;
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn horizontal_chain_fills_0_and_180() {
        let c: Vec<[f64; 2]> = (0..5).map(|i| [2.0 * i as f64, 0.0]).collect();
        let contacts = [(0, 1), (1, 2), (2, 3), (3, 4)];
        assert_eq!(contact_angle_histogram_2d(&c, &contacts, 4), vec![4, 0, 4, 0]);
        assert_eq!(contact_angle_histogram_2d(&c, &contacts, 0), Vec::<u64>::new());
    }

    #[test]
    fn direction_order_does_not_matter() {
        let c = [[0.0, 0.0], [1.0, 1.0]]; // 45° and 225°
        let a = contact_angle_histogram_2d(&c, &[(0, 1)], 12);
        let b = contact_angle_histogram_2d(&c, &[(1, 0)], 12);
        assert_eq!(a, b);
        assert_eq!(a[1] + a[7], 2);
    }

    proptest! {
        #[test]
        fn symmetric_and_complete(pts in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 2..30), half in 1usize..20) {
            let c: Vec<[f64; 2]> = pts.iter().map(|p| [p.0, p.1]).collect();
            let contacts: Vec<(u32, u32)> = (1..c.len() as u32).map(|j| (0, j)).filter(|&(_, j)| c[j as usize] != c[0]).collect();
            let bins = 2 * half + 1;
            let h = contact_angle_histogram_2d(&c, &contacts, bins);
            prop_assert_eq!(h.iter().sum::<u64>(), 2 * contacts.len() as u64);
            // independently: the two directions as atan2 of v and of -v, in degrees
            let mut want = vec![0u64; bins];
            for &(i, j) in &contacts {
                let v = DVec2::from(c[j as usize]) - DVec2::from(c[i as usize]);
                for w in [v, -v] {
                    let deg = w.y.atan2(w.x).to_degrees().rem_euclid(360.0);
                    want[((deg * bins as f64 / 360.0).floor() as usize).min(bins - 1)] += 1;
                }
            }
            prop_assert_eq!(h, want);
        }
    }
}
