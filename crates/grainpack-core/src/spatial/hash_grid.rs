//! Spatial hash grid for neighbour search and collision tests (seed thesis, section 3.1).
//!
//! A particle is referenced only by the cell holding its centre; a query visits every cell
//! that meets the query box. Cells are stored densely when the domain's bounding box is
//! known and small enough, else in a hash map created on demand (the "hash grid").
//! Each cell is the head of an intrusive singly linked list through `next`, so the grid
//! costs 4 bytes per cell plus 4 bytes per particle, and insertions and removals never
//! allocate per cell. (No crate offers this exact trade-off for dynamic disk sets with
//! removals, which OLS needs; kiddo/rstar are static or tree-based.)

use super::Periodicity;
use crate::geometry::{Aabb2, DVec2};
use rustc_hash::FxHashMap;

const NIL: u32 = u32::MAX;
/// Beyond this many cells the dense layout gives way to the hash map.
const MAX_DENSE_CELLS: u64 = 1 << 26;

#[derive(Debug, Clone, PartialEq)]
enum Cells {
    Dense { heads: Vec<u32>, nx: i64, ny: i64 },
    Sparse(FxHashMap<(i64, i64), u32>),
}

/// Undo log of a tentative edit: original cell heads and links, saved on first touch.
#[derive(Debug, Clone, PartialEq)]
struct GridJournal {
    heads: FxHashMap<(i64, i64), u32>,
    next: FxHashMap<u32, u32>,
    next_len: usize,
    len: usize,
    /// The cells as they were, if the layout changed from dense to hashed during the edit.
    cells_backup: Option<Cells>,
}

/// A uniform grid of square cells over the plane holding particle ids.
#[derive(Debug, Clone, PartialEq)]
pub struct HashGrid2 {
    origin: DVec2,
    inv_cell: f64,
    cell: f64,
    cells: Cells,
    next: Vec<u32>,
    len: usize,
    journal: Option<Box<GridJournal>>,
    /// How the plane wraps: in a periodic cell the centres are stored inside it and the
    /// queries of [`Self::for_each_image_in_box`] see them across the faces too.
    wrap: Periodicity<2>,
}

impl HashGrid2 {
    /// A grid with square cells of side `cell` (the thesis uses `2 r_max`) covering `bounds`
    /// densely when that is cheap; points outside `bounds` still work (hashed layout).
    pub fn new(bounds: Aabb2, cell: f64) -> Self {
        assert!(cell > 0.0 && cell.is_finite(), "grid cell size must be positive");
        let origin = bounds.min - DVec2::splat(cell);
        let size = bounds.size() + DVec2::splat(2.0 * cell);
        let nx = (size.x / cell).ceil() as i64 + 1;
        let ny = (size.y / cell).ceil() as i64 + 1;
        let cells = if nx > 0 && ny > 0 && (nx as u64).saturating_mul(ny as u64) <= MAX_DENSE_CELLS {
            Cells::Dense { heads: vec![NIL; (nx * ny) as usize], nx, ny }
        } else {
            Cells::Sparse(FxHashMap::default())
        };
        HashGrid2 {
            origin,
            inv_cell: 1.0 / cell,
            cell,
            cells,
            next: Vec::new(),
            len: 0,
            journal: None,
            wrap: Periodicity::open(),
        }
    }

    /// A grid over the periodic cell `wrap` (its bounds), or over `bounds` in open space.
    pub fn in_cell(bounds: Aabb2, cell: f64, wrap: Periodicity<2>) -> Self {
        let bounds = match wrap.bounds() {
            Some((lo, hi)) => Aabb2::new(DVec2::from_array(lo), DVec2::from_array(hi)),
            None => bounds,
        };
        HashGrid2 { wrap, ..Self::new(bounds, cell) }
    }

    /// How the plane wraps.
    pub fn periodicity(&self) -> &Periodicity<2> {
        &self.wrap
    }

    /// Side of a cell.
    pub fn cell_size(&self) -> f64 {
        self.cell
    }

    /// Number of particles stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the grid holds no particle.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[inline]
    fn key(&self, p: DVec2) -> (i64, i64) {
        (((p.x - self.origin.x) * self.inv_cell).floor() as i64, ((p.y - self.origin.y) * self.inv_cell).floor() as i64)
    }

    #[inline]
    fn head(&self, k: (i64, i64)) -> u32 {
        match &self.cells {
            Cells::Dense { heads, nx, ny } => {
                if k.0 < 0 || k.1 < 0 || k.0 >= *nx || k.1 >= *ny {
                    NIL
                } else {
                    heads[(k.0 + k.1 * nx) as usize]
                }
            }
            Cells::Sparse(m) => m.get(&k).copied().unwrap_or(NIL),
        }
    }

    /// Start recording an edit that [`Self::rollback`] undoes exactly.
    pub fn begin_journal(&mut self) {
        assert!(self.journal.is_none(), "grid: nested journals are not supported");
        self.journal = Some(Box::new(GridJournal {
            heads: FxHashMap::default(),
            next: FxHashMap::default(),
            next_len: self.next.len(),
            len: self.len,
            cells_backup: None,
        }));
    }

    /// Keep the edit.
    pub fn commit(&mut self) {
        self.journal = None;
    }

    /// Undo the edit: the grid equals, element by element, the grid at
    /// [`Self::begin_journal`].
    pub fn rollback(&mut self) {
        let Some(j) = self.journal.take() else { return };
        if let Some(c) = j.cells_backup {
            self.cells = c;
        }
        for (k, h) in j.heads {
            let outside_dense = match &self.cells {
                Cells::Dense { nx, ny, .. } => k.0 < 0 || k.1 < 0 || k.0 >= *nx || k.1 >= *ny,
                Cells::Sparse(_) => false,
            };
            if !outside_dense {
                self.raw_set_head(k, h);
            }
        }
        for (id, n) in j.next {
            self.next[id as usize] = n;
        }
        self.next.truncate(j.next_len);
        self.len = j.len;
    }

    fn touch_next(&mut self, id: u32) {
        if let Some(j) = self.journal.as_mut() {
            if (id as usize) < j.next_len && !j.next.contains_key(&id) {
                j.next.insert(id, self.next[id as usize]);
            }
        }
    }

    fn set_head(&mut self, k: (i64, i64), v: u32) {
        let old = self.head(k);
        if let Some(j) = self.journal.as_mut() {
            j.heads.entry(k).or_insert(old);
        }
        self.raw_set_head(k, v);
    }

    fn raw_set_head(&mut self, k: (i64, i64), v: u32) {
        let to_sparse = match &self.cells {
            Cells::Dense { nx, ny, .. } => k.0 < 0 || k.1 < 0 || k.0 >= *nx || k.1 >= *ny,
            Cells::Sparse(_) => false,
        };
        if to_sparse {
            self.make_sparse();
        }
        match &mut self.cells {
            Cells::Dense { heads, nx, .. } => heads[(k.0 + k.1 * *nx) as usize] = v,
            Cells::Sparse(m) => {
                if v == NIL {
                    m.remove(&k);
                } else {
                    m.insert(k, v);
                }
            }
        }
    }

    fn make_sparse(&mut self) {
        if let Some(j) = self.journal.as_mut() {
            if j.cells_backup.is_none() {
                j.cells_backup = Some(self.cells.clone());
            }
        }
        if let Cells::Dense { heads, nx, .. } = &self.cells {
            let mut m = FxHashMap::default();
            for (i, &h) in heads.iter().enumerate() {
                if h != NIL {
                    let i = i as i64;
                    m.insert((i % nx, i / nx), h);
                }
            }
            self.cells = Cells::Sparse(m);
        }
    }

    /// Store particle `id` with centre `p`. Ids are small dense integers (indices).
    pub fn insert(&mut self, id: u32, p: DVec2) {
        let k = self.key(p);
        if self.next.len() <= id as usize {
            self.next.resize(id as usize + 1, NIL);
        }
        let h = self.head(k);
        self.touch_next(id);
        self.next[id as usize] = h;
        self.set_head(k, id);
        self.len += 1;
    }

    /// Remove particle `id` that was inserted with centre `p`. Returns whether it was found.
    pub fn remove(&mut self, id: u32, p: DVec2) -> bool {
        let k = self.key(p);
        let mut cur = self.head(k);
        let mut prev = NIL;
        while cur != NIL {
            if cur == id {
                let nx = self.next[cur as usize];
                if prev == NIL {
                    self.set_head(k, nx);
                } else {
                    self.touch_next(prev);
                    self.next[prev as usize] = nx;
                }
                self.touch_next(cur);
                self.next[cur as usize] = NIL;
                self.len -= 1;
                return true;
            }
            prev = cur;
            cur = self.next[cur as usize];
        }
        false
    }

    /// Call `f` for every particle whose centre lies in a cell meeting the box `[lo, hi]`.
    /// The caller filters by exact distance.
    #[inline]
    pub fn for_each_in_box(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(u32)) {
        let (i0, j0) = self.key(lo);
        let (i1, j1) = self.key(hi);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let mut cur = self.head((i, j));
                while cur != NIL {
                    f(cur);
                    cur = self.next[cur as usize];
                }
            }
        }
    }

    /// Call `f(id, shift)` for every particle whose centre, moved by `shift` (a whole number
    /// of periods; zero in open space), lies in a cell meeting the box `[lo, hi]`: in a
    /// periodic cell the particles across the sides come with the shift that brings them
    /// into the box. The box may stick out of the cell; narrower than the cell, it meets
    /// each particle at one image at most.
    #[inline]
    pub fn for_each_image_in_box(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(u32, DVec2)) {
        let Some((clo, chi)) = self.wrap.bounds() else {
            self.for_each_in_box(lo, hi, |q| f(q, DVec2::ZERO));
            return;
        };
        let (clo, chi) = (DVec2::from_array(clo), DVec2::from_array(chi));
        let len = chi - clo;
        // the shifts by -1, 0 or +1 period per axis whose pull-back of the box meets the cell
        let range = |a: f64, b: f64, c0: f64, c1: f64, l: f64| {
            [-1.0f64, 0.0, 1.0].into_iter().filter(move |k| a - k * l <= c1 && b - k * l >= c0).map(move |k| k * l)
        };
        for sy in range(lo.y, hi.y, clo.y, chi.y, len.y) {
            for sx in range(lo.x, hi.x, clo.x, chi.x, len.x) {
                let s = DVec2::new(sx, sy);
                self.for_each_in_box(lo - s, hi - s, |q| f(q, s));
            }
        }
    }

    /// Call `f` for every particle whose centre may lie within `r` of `p`.
    #[inline]
    pub fn for_each_near(&self, p: DVec2, r: f64, f: impl FnMut(u32)) {
        self.for_each_in_box(p - DVec2::splat(r), p + DVec2::splat(r), f)
    }

    /// Approximate heap memory in bytes.
    pub fn memory_bytes(&self) -> usize {
        let cells = match &self.cells {
            Cells::Dense { heads, .. } => heads.capacity() * 4,
            Cells::Sparse(m) => m.capacity() * 24,
        };
        cells + self.next.capacity() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Images found in a periodic cell are exactly the brute-force ones: every particle
    /// whose image (shift by -1, 0 or 1 period per axis) lies in the query box, once.
    #[test]
    fn periodic_queries_see_across_the_sides() {
        let (lo, hi) = (DVec2::new(-2.0, 1.0), DVec2::new(8.0, 7.0));
        let wrap = Periodicity::cell(lo.to_array(), hi.to_array()).unwrap();
        let mut g = HashGrid2::in_cell(Aabb2::new(lo, hi), 0.8, wrap);
        let pts: Vec<DVec2> = (0..400u32)
            .map(|i| lo + DVec2::new((i * 37 % 101) as f64 / 101.0, (i * 53 % 97) as f64 / 97.0) * (hi - lo))
            .collect();
        for (i, &p) in pts.iter().enumerate() {
            g.insert(i as u32, p);
        }
        let len = hi - lo;
        for q in [DVec2::new(-1.9, 1.2), DVec2::new(7.9, 6.8), DVec2::new(3.0, 4.0), DVec2::new(-2.5, 7.3)] {
            let half = DVec2::splat(1.3);
            let mut found: Vec<(u32, i64, i64)> = Vec::new();
            g.for_each_image_in_box(q - half, q + half, |id, s| {
                let c = pts[id as usize] + s;
                if (c - q).abs().cmple(half).all() {
                    found.push((id, (s.x / len.x).round() as i64, (s.y / len.y).round() as i64));
                }
            });
            let mut expect = Vec::new();
            for (i, &p) in pts.iter().enumerate() {
                for ky in -1..=1i64 {
                    for kx in -1..=1i64 {
                        let c = p + DVec2::new(kx as f64 * len.x, ky as f64 * len.y);
                        if (c - q).abs().cmple(half).all() {
                            expect.push((i as u32, kx, ky));
                        }
                    }
                }
            }
            found.sort_unstable();
            expect.sort_unstable();
            assert!(!expect.is_empty());
            assert_eq!(found, expect, "query at {q}");
        }
    }

    #[test]
    fn rollback_restores_exactly() {
        let mut g = HashGrid2::new(Aabb2::new(DVec2::ZERO, DVec2::splat(4.0)), 1.0);
        for i in 0..20u32 {
            g.insert(i, DVec2::new((i % 5) as f64 * 0.7, (i / 5) as f64 * 0.9));
        }
        let before = g.clone();
        g.begin_journal();
        assert!(g.remove(3, DVec2::new(3.0 * 0.7, 0.0)));
        assert!(g.remove(7, DVec2::new(2.0 * 0.7, 0.9)));
        g.insert(3, DVec2::new(1.5, 1.5));
        g.insert(20, DVec2::new(2.5, 2.5));
        g.insert(21, DVec2::new(50.0, 50.0)); // forces the hashed layout
        assert_ne!(g, before);
        g.rollback();
        assert_eq!(g, before);
    }

    #[test]
    fn insert_query_remove() {
        let mut g = HashGrid2::new(Aabb2::new(DVec2::ZERO, DVec2::splat(10.0)), 1.0);
        let pts = [DVec2::new(0.5, 0.5), DVec2::new(0.6, 0.4), DVec2::new(5.0, 5.0), DVec2::new(-3.0, 20.0)];
        for (i, p) in pts.iter().enumerate() {
            g.insert(i as u32, *p);
        }
        let mut found = vec![];
        g.for_each_near(DVec2::new(0.5, 0.5), 0.2, |i| found.push(i));
        found.sort();
        assert_eq!(found, vec![0, 1]);
        let mut far = vec![];
        g.for_each_near(DVec2::new(-3.0, 20.0), 0.1, |i| far.push(i));
        assert_eq!(far, vec![3]);
        assert!(g.remove(1, pts[1]));
        assert!(!g.remove(1, pts[1]));
        let mut found = vec![];
        g.for_each_near(DVec2::new(0.5, 0.5), 0.2, |i| found.push(i));
        assert_eq!(found, vec![0]);
        assert_eq!(g.len(), 3);
    }
}
