//! Spatial index of the inserted spheres (disks), with one uniform grid per radius class so
//! that a query near many small spheres does not scan cells sized for the largest: class
//! `c` holds radii up to `R_c = 2^(c+1) r_min` (the last up to `r_max`) in cells of side
//! `2 R_c`. Insertion is incremental (the union `Ω ∪ Ω_p` grows sphere by sphere).

use super::vector::{norm, scale, sub};

/// Most cells one class grid may have; coarser cells beyond.
const MAX_CELLS_PER_CLASS: f64 = 4.0e6;

struct Class<const D: usize> {
    r_max: f64,
    cell: f64,
    n: [usize; D],
    cells: Vec<Vec<u32>>,
}

/// Multi-level grid over sphere ids; positions and radii live with the caller.
pub struct SphereIndex<const D: usize> {
    lo: [f64; D],
    classes: Vec<Class<D>>,
}

impl<const D: usize> SphereIndex<D> {
    /// An empty index over the box `[lo, hi]` for radii in `[r_min, r_max]`.
    pub fn new(lo: [f64; D], hi: [f64; D], r_min: f64, r_max: f64) -> Self {
        let mut bounds = Vec::new();
        let mut r = 2.0 * r_min;
        while r < r_max {
            bounds.push(r);
            r *= 2.0;
        }
        bounds.push(r_max);
        let classes = bounds
            .into_iter()
            .map(|rc| {
                let mut cell = 2.0 * rc;
                let count = |cell: f64| (0..D).map(|a| ((hi[a] - lo[a]) / cell).ceil().max(1.0) + 1.0).product::<f64>();
                while count(cell) > MAX_CELLS_PER_CLASS {
                    cell *= 1.25;
                }
                let n = std::array::from_fn(|a| ((hi[a] - lo[a]) / cell).ceil().max(1.0) as usize + 1);
                let total = n.iter().product();
                Class { r_max: rc, cell, n, cells: vec![Vec::new(); total] }
            })
            .collect();
        SphereIndex { lo, classes }
    }

    fn class_of(&self, r: f64) -> usize {
        self.classes.iter().position(|c| r <= c.r_max).unwrap_or(self.classes.len() - 1)
    }

    #[inline]
    fn coord(c: &Class<D>, lo: &[f64; D], p: &[f64; D], a: usize) -> isize {
        let x = ((p[a] - lo[a]) / c.cell).floor();
        x.clamp(0.0, (c.n[a] - 1) as f64) as isize
    }

    /// Add sphere `id` (centre `c`, radius `r`).
    pub fn insert(&mut self, id: u32, c: &[f64; D], r: f64) {
        let k = self.class_of(r);
        let lo = self.lo;
        let cl = &mut self.classes[k];
        let mut flat = 0usize;
        for a in (0..D).rev() {
            flat = flat * cl.n[a] + Self::coord(cl, &lo, c, a) as usize;
        }
        cl.cells[flat].push(id);
    }

    /// Remove every sphere.
    pub fn clear(&mut self) {
        for c in &mut self.classes {
            for v in &mut c.cells {
                v.clear();
            }
        }
    }

    /// Call `f(id)` for every sphere that may have `|p - c_j| - r_j < reach`: a superset;
    /// the caller tests. Ids come class by class, cell by cell, in insertion order.
    pub fn for_each_candidate(&self, p: &[f64; D], reach: f64, mut f: impl FnMut(u32) -> bool) {
        for cl in &self.classes {
            let ext = reach + cl.r_max;
            let mut lo = [0isize; D];
            let mut hi = [0isize; D];
            for a in 0..D {
                let mut q = *p;
                q[a] -= ext;
                lo[a] = Self::coord(cl, &self.lo, &q, a);
                q[a] = p[a] + ext;
                hi[a] = Self::coord(cl, &self.lo, &q, a);
            }
            let mut cur = lo;
            loop {
                let mut flat = 0usize;
                for a in (0..D).rev() {
                    flat = flat * cl.n[a] + cur[a] as usize;
                }
                for &id in &cl.cells[flat] {
                    if !f(id) {
                        return;
                    }
                }
                // odometer over the cell box
                let mut a = 0;
                loop {
                    if a == D {
                        break;
                    }
                    cur[a] += 1;
                    if cur[a] <= hi[a] {
                        break;
                    }
                    cur[a] = lo[a];
                    a += 1;
                }
                if a == D {
                    break;
                }
            }
        }
    }

    /// The nearest sphere surface closer than `limit` to `p`: its signed distance
    /// `|p - c_j| - r_j` and the unit direction `(p - c_j) / |p - c_j|`. Stops at the first
    /// sphere that contains `p` (distance <= 0).
    pub fn nearest_surface(&self, p: &[f64; D], limit: f64, centers: &[[f64; D]], radii: &[f64]) -> Option<(f64, [f64; D])> {
        let mut best = limit;
        let mut best_id = u32::MAX;
        self.for_each_candidate(p, limit, |id| {
            let v = sub(p, &centers[id as usize]);
            let l = norm(&v);
            let d = l - radii[id as usize];
            if d < best || (d == best && id < best_id) {
                best = d;
                best_id = id;
            }
            d > 0.0
        });
        if best_id == u32::MAX {
            return None;
        }
        let v = sub(p, &centers[best_id as usize]);
        let l = norm(&v);
        let g = if l > 0.0 { scale(&v, 1.0 / l) } else { [0.0; D] };
        Some((best, g))
    }
}
