//! The halo of a tile: the particles already fixed around its region.

/// Width of the halo band around a tile's region, in largest radii. A particle of radius
/// at most `r_max` centred in the region can touch a particle of the band only if that
/// particle's centre lies within `2 r_max` (times the contact threshold) of the region;
/// the band is a little wider, so that the contacts across the seam, and the fronts that
/// grow from the band, are all there.
pub const HALO_WIDTH_RMAX: f64 = 2.5;

/// The region a tile's centres lie in: `lo <= c < hi`, closed above along the axes where
/// `closed[a]` (the container's upper faces).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region<const D: usize> {
    pub lo: [f64; D],
    pub hi: [f64; D],
    pub closed: [bool; D],
}

impl<const D: usize> Region<D> {
    /// Whether centre `c` belongs to the region.
    #[inline]
    pub fn contains(&self, c: &[f64; D]) -> bool {
        (0..D).all(|a| c[a] >= self.lo[a] && (c[a] < self.hi[a] || (self.closed[a] && c[a] <= self.hi[a])))
    }

    /// Distance from `c` to the region's boundary, positive inside.
    #[inline]
    pub fn depth(&self, c: &[f64; D]) -> f64 {
        (0..D).map(|a| (c[a] - self.lo[a]).min(self.hi[a] - c[a])).fold(f64::INFINITY, f64::min)
    }

    /// The centre of the region.
    pub fn centre(&self) -> [f64; D] {
        std::array::from_fn(|a| 0.5 * (self.lo[a] + self.hi[a]))
    }
}

/// The indices of the particles (`centres`) within `width` of the box `[lo, hi]` and
/// outside it: the halo of a tile with that region.
///
/// ```
/// use grainpack_core::tiles::halo_of;
/// let c = [[0.5, 0.5], [1.2, 0.5], [3.0, 0.5], [1.05, 1.05]];
/// assert_eq!(halo_of(&c, &[0.0, 0.0], &[1.0, 1.0], 0.3), vec![1, 3]);
/// ```
pub fn halo_of<const D: usize>(centres: &[[f64; D]], lo: &[f64; D], hi: &[f64; D], width: f64) -> Vec<usize> {
    let w2 = width * width;
    centres
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            let mut d2 = 0.0;
            let mut outside = false;
            for a in 0..D {
                let d = (lo[a] - c[a]).max(c[a] - hi[a]).max(0.0);
                outside |= c[a] < lo[a] || c[a] >= hi[a];
                d2 += d * d;
            }
            outside && d2 <= w2
        })
        .map(|(i, _)| i)
        .collect()
}
