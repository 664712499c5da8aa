//! The halo of a tile: the particles already fixed around its region.

/// How far a tile packs beyond its faces towards the tiles packed after it, in largest
/// radii. Centres stop at the faces of the region a front packs, so a front piles a dense
/// layer of centres against them and the next one starts loose: a seam would be a wall.
/// Packing past the face and keeping the centres inside the tile leaves a cut through
/// the bulk instead, whose pockets the next tile's front fills as it fills its own.
pub const OVERPACK_RMAX: f64 = 6.0;

/// How far a tile packs back into the tiles packed before it, in largest radii. A cut
/// through the bulk has pockets whose smaller fillers would centre behind the cut; the
/// later tile may place them there (they are its particles).
pub const BACKFILL_RMAX: f64 = 2.0;

/// The narrowest tile, in largest radii: two tiles of one phase (one tile apart) must not
/// reach each other with their overpacking (`2 OVERPACK_RMAX + 2` largest radii) nor with
/// their backfill (`2 BACKFILL_RMAX + 2`).
pub const MIN_TILE_WIDTH_RMAX: f64 = 2.0 * OVERPACK_RMAX + 4.0;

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

/// The indices of the particles (`centres`) within `width` of the box `[lo, hi]` or
/// inside it: the halo of a tile packed in that box.
///
/// ```
/// use grainpack_core::tiles::halo_of;
/// let c = [[0.5, 0.5], [1.2, 0.5], [3.0, 0.5], [1.05, 1.05]];
/// assert_eq!(halo_of(&c, &[0.0, 0.0], &[1.0, 1.0], 0.3), vec![0, 1, 3]);
/// ```
pub fn halo_of<const D: usize>(centres: &[[f64; D]], lo: &[f64; D], hi: &[f64; D], width: f64) -> Vec<usize> {
    let w2 = width * width;
    centres
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            let d2: f64 = (0..D).map(|a| (lo[a] - c[a]).max(c[a] - hi[a]).max(0.0).powi(2)).sum();
            d2 <= w2
        })
        .map(|(i, _)| i)
        .collect()
}
