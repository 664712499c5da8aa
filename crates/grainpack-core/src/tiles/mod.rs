//! One packing cut into tiles, packed as independent tasks with seams no one can find.
//!
//! A [`TileLayout`] cuts the container's bounding box into `tiles[a]` equal slabs along
//! each axis. A tile owns the particles whose centres lie in its half-open region
//! `[lo, hi)` (the last tile along an axis also owns its upper face). Tiles are packed in
//! `2^D` phases: the phase of a tile is the parity of its index along each axis
//! ([`TileLayout::phase`]), so two tiles of one phase never touch, not even at a corner,
//! and pack side by side. A tile of a later phase packs with the particles of its
//! already packed neighbours near its region (its halo, [`halo_of`]) fixed as obstacles
//! and as the front it grows from: the packing continues across the seam as it would
//! inside one run.
//!
//! The schedule depends on the layout only; each tile's generator comes from the seed
//! and the tile's index ([`tile_seed`]), so the result is the same bytes whatever the
//! number of workers and the order in which tiles of one phase finish.
//!
//! ```
//! use grainpack_core::tiles::TileLayout;
//! let l = TileLayout::new([0.0, 0.0], [8.0, 4.0], [4, 2]).unwrap();
//! assert_eq!(l.len(), 8);
//! assert_eq!(l.region(5), ([2.0, 2.0], [4.0, 4.0]));
//! // neighbours never share a phase
//! for t in 0..l.len() {
//!     assert!(l.neighbours(t).iter().all(|&u| l.phase(u) != l.phase(t)));
//! }
//! assert_eq!(l.phases().iter().map(|p| p.len()).sum::<usize>(), 8);
//! ```

mod halo;

pub use halo::{halo_of, Region, BACKFILL_RMAX, HALO_WIDTH_RMAX, MIN_TILE_WIDTH_RMAX, OVERPACK_RMAX};

use crate::error::CoreError;

/// The tiles of one packing: a grid over a box.
#[derive(Debug, Clone, PartialEq)]
pub struct TileLayout<const D: usize> {
    pub lo: [f64; D],
    pub hi: [f64; D],
    pub tiles: [usize; D],
}

/// Mixes a tile's index into the scenario's seed (a splitmix64 step, so that neighbouring
/// indices give unrelated streams).
pub fn tile_seed(seed: u64, tile: usize) -> u64 {
    let mut z = seed ^ (tile as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl<const D: usize> TileLayout<D> {
    /// A layout of `tiles[a]` slabs along axis `a` over the box `[lo, hi]`.
    ///
    /// # Errors
    /// An axis with no tile, or a box that is empty or not finite.
    pub fn new(lo: [f64; D], hi: [f64; D], tiles: [usize; D]) -> Result<Self, CoreError> {
        if tiles.contains(&0) {
            return Err(CoreError::param("parallel.tiles", "every axis needs at least one tile"));
        }
        if (0..D).any(|a| !(lo[a].is_finite() && hi[a].is_finite() && hi[a] > lo[a])) {
            return Err(CoreError::param("parallel.tiles", "the container's bounding box is empty"));
        }
        Ok(TileLayout { lo, hi, tiles })
    }

    /// Number of tiles.
    pub fn len(&self) -> usize {
        self.tiles.iter().product()
    }

    /// Whether the layout has no tile (never: [`Self::new`] refuses it).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid index of tile `t` (axis 0 varies fastest).
    pub fn index(&self, t: usize) -> [usize; D] {
        let mut rest = t;
        std::array::from_fn(|a| {
            let i = rest % self.tiles[a];
            rest /= self.tiles[a];
            i
        })
    }

    /// The tile at grid index `ix`.
    pub fn tile_at(&self, ix: [usize; D]) -> usize {
        (0..D).rev().fold(0, |acc, a| acc * self.tiles[a] + ix[a])
    }

    /// Edge of slab `i` along axis `a` (`i = tiles[a]` is the upper face).
    fn edge(&self, a: usize, i: usize) -> f64 {
        if i == self.tiles[a] {
            return self.hi[a];
        }
        self.lo[a] + (self.hi[a] - self.lo[a]) * i as f64 / self.tiles[a] as f64
    }

    /// The region of tile `t`: centres `c` with `lo <= c < hi` belong to it (`c <= hi` on
    /// the container's upper faces).
    pub fn region(&self, t: usize) -> ([f64; D], [f64; D]) {
        let ix = self.index(t);
        (std::array::from_fn(|a| self.edge(a, ix[a])), std::array::from_fn(|a| self.edge(a, ix[a] + 1)))
    }

    /// Whether the upper face of tile `t` along each axis is the container's.
    pub fn closed_above(&self, t: usize) -> [bool; D] {
        let ix = self.index(t);
        std::array::from_fn(|a| ix[a] + 1 == self.tiles[a])
    }

    /// Tile `t`'s region, its upper faces closed where they are the container's.
    pub fn tile_region(&self, t: usize) -> Region<D> {
        let (lo, hi) = self.region(t);
        Region { lo, hi, closed: self.closed_above(t) }
    }

    /// Where tile `t` packs: its region grown by `overpack` across every inner face whose
    /// neighbour packs later (along axis `a`, the tiles of even index; the particles there
    /// are dropped, see [`OVERPACK_RMAX`]) and by `backfill` across every inner face whose
    /// neighbour packed before (odd index; the particles there are the tile's, see
    /// [`BACKFILL_RMAX`]). With `overpack = 0`: the centres the tile keeps.
    pub fn packing_region(&self, t: usize, overpack: f64, backfill: f64) -> Region<D> {
        let ix = self.index(t);
        let mut g = self.tile_region(t);
        for (a, &i) in ix.iter().enumerate() {
            let m = if i % 2 == 0 { overpack } else { backfill };
            if i > 0 {
                g.lo[a] -= m;
            }
            if i + 1 < self.tiles[a] {
                g.hi[a] += m;
            }
        }
        g
    }

    /// The narrowest tile's width.
    pub fn min_width(&self) -> f64 {
        (0..D).map(|a| (self.hi[a] - self.lo[a]) / self.tiles[a] as f64).fold(f64::INFINITY, f64::min)
    }

    /// The phase of tile `t`: the parity of its index along each axis, as bits.
    pub fn phase(&self, t: usize) -> usize {
        let ix = self.index(t);
        (0..D).map(|a| (ix[a] % 2) << a).sum()
    }

    /// The tiles of each phase, in packing order; tiles within a phase are independent.
    pub fn phases(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); 1 << D];
        for t in 0..self.len() {
            out[self.phase(t)].push(t);
        }
        out.retain(|p| !p.is_empty());
        out
    }

    /// The tiles that share a face, an edge or a corner with tile `t`, by index.
    pub fn neighbours(&self, t: usize) -> Vec<usize> {
        let ix = self.index(t);
        let mut out = Vec::new();
        for k in 0..3usize.pow(D as u32) {
            let mut rest = k;
            let mut jx = ix;
            let mut ok = true;
            for a in 0..D {
                let d = (rest % 3) as isize - 1;
                rest /= 3;
                let j = ix[a] as isize + d;
                if j < 0 || j >= self.tiles[a] as isize {
                    ok = false;
                }
                jx[a] = j.max(0) as usize;
            }
            if ok && jx != ix {
                out.push(self.tile_at(jx));
            }
        }
        out.sort_unstable();
        out
    }

    /// The neighbours of tile `t` packed before it (an earlier phase).
    pub fn earlier_neighbours(&self, t: usize) -> Vec<usize> {
        // phases pack in the order of their number
        let pt = self.phase(t);
        self.neighbours(t).into_iter().filter(|&u| self.phase(u) < pt).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_tile_the_box_and_indices_round_trip() {
        let l = TileLayout::new([0.0, -1.0, 2.0], [3.0, 1.0, 3.0], [3, 2, 1]).unwrap();
        let mut vol = 0.0;
        for t in 0..l.len() {
            assert_eq!(l.tile_at(l.index(t)), t);
            let (a, b) = l.region(t);
            vol += (0..3).map(|k| b[k] - a[k]).product::<f64>();
        }
        assert!((vol - 6.0).abs() < 1e-12);
        assert_eq!(l.region(5).1, [3.0, 1.0, 3.0]);
    }

    #[test]
    fn phases_are_independent_and_cover() {
        let l = TileLayout::new([0.0; 2], [1.0; 2], [5, 3]).unwrap();
        let ph = l.phases();
        assert_eq!(ph.len(), 4);
        for p in &ph {
            for &t in p {
                assert!(l.neighbours(t).iter().all(|u| !p.contains(u)));
            }
        }
        assert_eq!(l.neighbours(l.tile_at([2, 1])).len(), 8);
        // even tiles pack past the faces towards their (later) neighbours, odd ones do not
        let g = l.packing_region(l.tile_at([2, 1]), 0.01, 0.001);
        assert_eq!((g.lo, g.hi), ([0.39, 1.0 / 3.0 - 0.001], [0.61, 2.0 / 3.0 + 0.001]));
        assert_eq!(l.packing_region(0, 0.01, 0.001).hi, [0.2 + 0.01, 1.0 / 3.0 + 0.01]);
        assert_eq!(l.neighbours(0).len(), 3);
        assert!(l.earlier_neighbours(0).is_empty());
        assert_eq!(l.earlier_neighbours(l.tile_at([1, 1])).len(), 8);
    }

    #[test]
    fn tile_seeds_differ() {
        let s: Vec<u64> = (0..64).map(|t| tile_seed(1, t)).collect();
        let mut d = s.clone();
        d.sort_unstable();
        d.dedup();
        assert_eq!(d.len(), 64);
    }

    #[test]
    fn bad_layouts_are_refused() {
        assert!(TileLayout::new([0.0; 2], [1.0; 2], [0, 2]).is_err());
        assert!(TileLayout::new([0.0; 2], [0.0, 1.0], [1, 2]).is_err());
    }
}
