//! Spatial index of the inserted spheres (disks): one uniform grid per radius class, so
//! that a query among many small spheres does not scan cells sized for the largest. Class
//! `c` holds radii up to `R_c = 2^(c+1) r_min` (the last up to `r_max`) in cells of side
//! `R_c`. Each class stores its spheres' centres and radii contiguously in cell order
//! (compressed rows, cells sorted by a counting sort that keeps id order), which keeps the
//! scans of the prototype walk and of the neighbour search in cache.
//!
//! The index is built once per insertion round (O(n)); the union `Ω ∪ spheres` the walk
//! sees is `min(D_Ω, nearest sphere surface)`, so adding spheres never touches `D_Ω`.

use super::Periodicity;
use crate::vector::{norm, scale, sub};
use rayon::prelude::*;

/// Most cells one class grid may have; coarser cells beyond.
const MAX_CELLS_PER_CLASS: f64 = 2.0e6;
/// Spheres per parallel task when their cells are computed.
const KEY_CHUNK: usize = 4096;

/// A sphere as the index stores it.
#[derive(Debug, Clone, Copy)]
pub struct Item<const D: usize> {
    pub c: [f64; D],
    pub r: f64,
    pub id: u32,
}

struct Class<const D: usize> {
    r_max: f64,
    cell: f64,
    n: [usize; D],
    start: Vec<u32>,
    items: Vec<Item<D>>,
}

/// Multi-level grid over spheres.
pub struct SphereIndex<const D: usize> {
    lo: [f64; D],
    classes: Vec<Class<D>>,
}

/// Upper radius bound of every class for radii in `[r_min, r_max]`.
fn class_bounds(r_min: f64, r_max: f64) -> Vec<f64> {
    let mut bounds = Vec::new();
    let mut r = 2.0 * r_min;
    while r < r_max && bounds.len() < 30 {
        bounds.push(r);
        r *= 2.0;
    }
    bounds.push(r_max);
    bounds
}

impl<const D: usize> SphereIndex<D> {
    /// Index the spheres `centers`/`radii` over the box of their centres and the range of
    /// their radii.
    pub fn around(centers: &[[f64; D]], radii: &[f64]) -> Self {
        Self::around_in_coarse(centers, radii, &Periodicity::open(), 0.0, 1.0)
    }

    /// Index the spheres `centers`/`radii` (radii in `[r_min, r_max]`) over the box
    /// `[lo, hi]` (positions outside are clamped into the border cells).
    pub fn build(lo: [f64; D], hi: [f64; D], r_min: f64, r_max: f64, centers: &[[f64; D]], radii: &[f64]) -> Self {
        Self::build_with(lo, hi, r_min, r_max, centers, radii, &[], 1.0)
    }

    /// [`SphereIndex::around`] in `cell`: in a periodic cell, every sphere whose centre is
    /// within `reach + r_max` of a face is indexed a second time across it (with its image
    /// centre and its own id), so that queries from points in the cell within `reach` find
    /// their neighbours across the faces with the centres to measure from.
    pub fn around_in(centers: &[[f64; D]], radii: &[f64], cell: &Periodicity<D>, reach: f64) -> Self {
        Self::around_in_coarse(centers, radii, cell, reach, 1.0)
    }

    /// [`SphereIndex::around_in`] with the cells of every class `coarse` times as wide
    /// (at least 1): a query's candidates (a superset of what it looks for, as always)
    /// come in fewer rows of more spheres each, and in another order within a class.
    /// Where every query tests all of its candidates without a branch (a neighbour
    /// list), fewer and longer rows cost less than the default.
    ///
    /// ```
    /// use grainpack_core::spatial::{Periodicity, SphereIndex};
    /// let at = |k: usize| [(k % 10) as f64, (k / 10 % 10) as f64, (k / 100) as f64];
    /// let centers: Vec<[f64; 3]> = (0..1000).map(at).collect();
    /// let radii: Vec<f64> = (0..1000).map(|k| if k % 7 == 0 { 0.45 } else { 0.1 }).collect();
    /// let open = Periodicity::open();
    /// let (fine, coarse) = (
    ///     SphereIndex::around_in(&centers, &radii, &open, 1.0),
    ///     SphereIndex::around_in_coarse(&centers, &radii, &open, 1.0, 3.0),
    /// );
    /// // the spheres within 0.8 of a point, by either index (more candidates from the coarse one)
    /// let within = |index: &SphereIndex<3>, p: [f64; 3]| {
    ///     let (mut ids, mut seen) = (Vec::new(), 0);
    ///     index.for_each_candidate(&p, 0.8, |it| {
    ///         seen += 1;
    ///         let d = (0..3).map(|a| (p[a] - it.c[a]).powi(2)).sum::<f64>().sqrt();
    ///         if d - it.r < 0.8 {
    ///             ids.push(it.id);
    ///         }
    ///         true
    ///     });
    ///     ids.sort_unstable();
    ///     (ids, seen)
    /// };
    /// let (a, b) = (within(&fine, [4.5, 4.2, 3.9]), within(&coarse, [4.5, 4.2, 3.9]));
    /// assert!(!a.0.is_empty());
    /// assert_eq!(a.0, b.0);
    /// assert!(b.1 > a.1);
    /// ```
    pub fn around_in_coarse(
        centers: &[[f64; D]],
        radii: &[f64],
        cell: &Periodicity<D>,
        reach: f64,
        coarse: f64,
    ) -> Self {
        let r_min = radii.iter().copied().fold(f64::INFINITY, f64::min);
        let r_max = radii.iter().copied().fold(0.0, f64::max);
        match cell.bounds() {
            None => {
                // (the box of the centres)
                let mut lo = [f64::INFINITY; D];
                let mut hi = [f64::NEG_INFINITY; D];
                for p in centers {
                    for a in 0..D {
                        lo[a] = lo[a].min(p[a]);
                        hi[a] = hi[a].max(p[a]);
                    }
                }
                Self::build_with(lo, hi, r_min, r_max, centers, radii, &[], coarse)
            }
            Some((lo, hi)) => {
                let (lo, hi, ghosts) = Self::ghosts(lo, hi, r_max, centers, radii, cell, reach);
                Self::build_with(lo, hi, r_min, r_max, centers, radii, &ghosts, coarse)
            }
        }
    }

    /// The images of the spheres within `reach + r_max` of a face of the periodic `cell`
    /// (box `[lo, hi]`), and the box widened by that margin.
    #[allow(clippy::type_complexity)]
    fn ghosts(
        lo: [f64; D],
        hi: [f64; D],
        r_max: f64,
        centers: &[[f64; D]],
        radii: &[f64],
        cell: &Periodicity<D>,
        reach: f64,
    ) -> ([f64; D], [f64; D], Vec<Item<D>>) {
        let margin = reach + r_max;
        let mut ghosts = Vec::new();
        for (i, (c, &r)) in centers.iter().zip(radii).enumerate() {
            cell.for_each_image(c, margin, |q| ghosts.push(Item { c: q, r, id: i as u32 }));
        }
        (std::array::from_fn(|a| lo[a] - margin), std::array::from_fn(|a| hi[a] + margin), ghosts)
    }

    /// [`SphereIndex::build`] in `cell` (see [`SphereIndex::around_in`]; the box is the
    /// cell's, widened by the images' margin, when periodic).
    #[allow(clippy::too_many_arguments)]
    pub fn build_in(
        lo: [f64; D],
        hi: [f64; D],
        r_min: f64,
        r_max: f64,
        centers: &[[f64; D]],
        radii: &[f64],
        cell: &Periodicity<D>,
        reach: f64,
    ) -> Self {
        if !cell.is_periodic() {
            return Self::build(lo, hi, r_min, r_max, centers, radii);
        }
        let (lo, hi, ghosts) = Self::ghosts(lo, hi, r_max, centers, radii, cell, reach);
        Self::build_with(lo, hi, r_min, r_max, centers, radii, &ghosts, 1.0)
    }

    /// [`SphereIndex::build`] with extra items (periodic images) after the spheres, and
    /// cells `coarse` times the class's radius bound.
    #[allow(clippy::too_many_arguments)]
    fn build_with(
        lo: [f64; D],
        hi: [f64; D],
        r_min: f64,
        r_max: f64,
        centers: &[[f64; D]],
        radii: &[f64],
        ghosts: &[Item<D>],
        coarse: f64,
    ) -> Self {
        let bounds = class_bounds(r_min.max(f64::MIN_POSITIVE), r_max.max(r_min));
        let mut classes: Vec<Class<D>> = bounds
            .iter()
            .map(|&rc| {
                let mut cell = rc * coarse.max(1.0);
                let count = |cell: f64| (0..D).map(|a| ((hi[a] - lo[a]) / cell).ceil().max(1.0) + 1.0).product::<f64>();
                while count(cell) > MAX_CELLS_PER_CLASS {
                    cell *= 1.25;
                }
                let n = std::array::from_fn(|a| ((hi[a] - lo[a]) / cell).ceil().max(1.0) as usize + 1);
                Class { r_max: rc, cell, n, start: Vec::new(), items: Vec::new() }
            })
            .collect();
        // class and cell of every sphere (in parallel: the relaxation builds an index at
        // every neighbour list, and the rest of a build is a few passes over memory)
        let keys: Vec<(u32, u32)> = centers
            .par_iter()
            .zip(radii.par_iter())
            .with_min_len(KEY_CHUNK)
            .map(|(c, &r)| {
                let k = bounds.iter().position(|&b| r <= b).unwrap_or(bounds.len() - 1);
                (k as u32, Self::flat(&classes[k], &lo, c) as u32)
            })
            .collect();
        let mut counts: Vec<Vec<u32>> = Vec::with_capacity(classes.len());
        for cl in &classes {
            counts.push(vec![0u32; cl.n.iter().product::<usize>() + 1]);
        }
        let ghost_keys: Vec<(u32, u32)> = ghosts
            .iter()
            .map(|g| {
                let k = bounds.iter().position(|&b| g.r <= b).unwrap_or(bounds.len() - 1);
                (k as u32, Self::flat(&classes[k], &lo, &g.c) as u32)
            })
            .collect();
        for &(k, flat) in keys.iter().chain(&ghost_keys) {
            counts[k as usize][flat as usize + 1] += 1;
        }
        for (cl, mut cnt) in classes.iter_mut().zip(counts) {
            for i in 1..cnt.len() {
                cnt[i] += cnt[i - 1];
            }
            let total = *cnt.last().unwrap_or(&0) as usize;
            cl.items = vec![Item { c: [0.0; D], r: 0.0, id: 0 }; total];
            cl.start = cnt;
        }
        let mut fill: Vec<Vec<u32>> = classes.iter().map(|cl| cl.start.clone()).collect();
        for (i, &(k, flat)) in keys.iter().enumerate() {
            let slot = &mut fill[k as usize][flat as usize];
            classes[k as usize].items[*slot as usize] = Item { c: centers[i], r: radii[i], id: i as u32 };
            *slot += 1;
        }
        for (g, &(k, flat)) in ghosts.iter().zip(&ghost_keys) {
            let slot = &mut fill[k as usize][flat as usize];
            classes[k as usize].items[*slot as usize] = *g;
            *slot += 1;
        }
        SphereIndex { lo, classes }
    }

    #[inline]
    fn coord(cl: &Class<D>, lo: &[f64; D], x: f64, a: usize) -> usize {
        // `as` truncates towards zero and saturates (negative and NaN to 0), which for the
        // non-negative quotients is the floor, and for the negative ones the clamp: the same
        // cell as `floor().clamp(..)` without the libm call (three classes by six bounds a
        // query, in the neighbour-list build)
        (((x - lo[a]) / cl.cell) as usize).min(cl.n[a] - 1)
    }

    #[inline]
    fn flat(cl: &Class<D>, lo: &[f64; D], c: &[f64; D]) -> usize {
        let mut flat = 0usize;
        for a in (0..D).rev() {
            flat = flat * cl.n[a] + Self::coord(cl, lo, c[a], a);
        }
        flat
    }

    /// Call `f(item)` for every sphere that may have `|p - c_j| - r_j < reach` (a
    /// superset; the caller tests), class by class, cell by cell, in id order within a
    /// cell. Stops when `f` returns false.
    #[inline]
    pub fn for_each_candidate(&self, p: &[f64; D], reach: f64, mut f: impl FnMut(&Item<D>) -> bool) {
        self.for_each_run(p, reach, |run| run.iter().all(&mut f));
    }

    /// [`SphereIndex::for_each_candidate`] by runs: `f(items)` for each run of candidates
    /// that lie contiguously in the index (one row of cells of one class), in the same
    /// order. Stops when `f` returns false. (The neighbour-list build tests a whole run in
    /// a loop without branches.)
    #[inline]
    pub fn for_each_run(&self, p: &[f64; D], reach: f64, mut f: impl FnMut(&[Item<D>]) -> bool) {
        for cl in &self.classes {
            if cl.items.is_empty() {
                continue;
            }
            let ext = reach + cl.r_max;
            let mut lo = [0usize; D];
            let mut hi = [0usize; D];
            for a in 0..D {
                lo[a] = Self::coord(cl, &self.lo, p[a] - ext, a);
                hi[a] = Self::coord(cl, &self.lo, p[a] + ext, a);
            }
            // rows along axis 0 are contiguous: one range per row
            let mut cur = lo;
            loop {
                let mut base = 0usize;
                for a in (1..D).rev() {
                    base = base * cl.n[a] + cur[a];
                }
                base *= cl.n[0];
                let s = cl.start[base + lo[0]] as usize;
                let e = cl.start[base + hi[0] + 1] as usize;
                if s < e && !f(&cl.items[s..e]) {
                    return;
                }
                let mut a = 1;
                while a < D {
                    cur[a] += 1;
                    if cur[a] <= hi[a] {
                        break;
                    }
                    cur[a] = lo[a];
                    a += 1;
                }
                if a >= D {
                    break;
                }
            }
        }
    }

    /// The nearest sphere surface closer than `limit` to `p`: its signed distance
    /// `|p - c_j| - r_j` and the unit direction `(p - c_j) / |p - c_j|`. Stops at the first
    /// sphere whose distance is `<= exit_below` (0: a sphere that contains `p`).
    pub fn nearest_surface(&self, p: &[f64; D], limit: f64, exit_below: f64) -> Option<(f64, [f64; D])> {
        let mut best = limit;
        let mut best_item: Option<Item<D>> = None;
        self.for_each_candidate(p, limit, |it| {
            let v = sub(p, &it.c);
            let d = norm(&v) - it.r;
            if d < best || (d == best && best_item.is_some_and(|b| it.id < b.id)) {
                best = d;
                best_item = Some(*it);
            }
            d > exit_below
        });
        let it = best_item?;
        let v = sub(p, &it.c);
        let l = norm(&v);
        let g = if l > 0.0 { scale(&v, 1.0 / l) } else { [0.0; D] };
        Some((best, g))
    }
}

/// A growing hash grid of spheres (the spheres accepted within one round).
pub struct GrowingGrid<const D: usize> {
    cell: f64,
    map: rustc_hash::FxHashMap<[i64; D], Vec<u32>>,
    /// In a periodic cell the spheres are inserted inside it and queries look across the
    /// faces too (callers measure by the minimum image).
    wrap: Periodicity<D>,
}

impl<const D: usize> GrowingGrid<D> {
    /// An empty grid with cells of side `cell`.
    pub fn new(cell: f64) -> Self {
        GrowingGrid { cell, map: Default::default(), wrap: Periodicity::open() }
    }
    /// [`GrowingGrid::new`] in `wrap` (open space or a periodic cell).
    pub fn new_in(cell: f64, wrap: &Periodicity<D>) -> Self {
        GrowingGrid { cell, map: Default::default(), wrap: *wrap }
    }
    fn key(&self, p: &[f64; D]) -> [i64; D] {
        std::array::from_fn(|a| (p[a] / self.cell).floor() as i64)
    }
    /// Add sphere `id` at `p`.
    pub fn insert(&mut self, id: u32, p: &[f64; D]) {
        let k = self.key(p);
        self.map.entry(k).or_default().push(id);
    }
    /// Ids of every sphere whose centre may lie within `dist` of `p`; stops when `f`
    /// returns false.
    pub fn for_each_near(&self, p: &[f64; D], dist: f64, mut f: impl FnMut(u32) -> bool) {
        if !self.scan(p, dist, &mut f) || !self.wrap.is_periodic() {
            return;
        }
        let mut go = true;
        self.wrap.for_each_image(p, dist, |q| {
            if go {
                go = self.scan(&q, dist, &mut f);
            }
        });
    }

    /// [`GrowingGrid::for_each_near`] without the images; false when `f` stopped it.
    fn scan(&self, p: &[f64; D], dist: f64, f: &mut impl FnMut(u32) -> bool) -> bool {
        let lo: [i64; D] = std::array::from_fn(|a| ((p[a] - dist) / self.cell).floor() as i64);
        let hi: [i64; D] = std::array::from_fn(|a| ((p[a] + dist) / self.cell).floor() as i64);
        let mut cur = lo;
        loop {
            if let Some(v) = self.map.get(&cur) {
                for &id in v {
                    if !f(id) {
                        return false;
                    }
                }
            }
            let mut a = 0;
            while a < D {
                cur[a] += 1;
                if cur[a] <= hi[a] {
                    break;
                }
                cur[a] = lo[a];
                a += 1;
            }
            if a >= D {
                break;
            }
        }
        true
    }
}
