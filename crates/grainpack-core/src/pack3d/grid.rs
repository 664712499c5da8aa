//! A dense hash grid of the placed spheres: one linked list per cell (a head per cell, a
//! next per sphere), which grows with the packing at four bytes per sphere.

/// Largest number of cells; coarser cells beyond it.
const MAX_CELLS: usize = 1 << 26;
/// No sphere.
const NONE: u32 = u32::MAX;

/// Spheres `[x, y, z, r]` bucketed by centre.
#[derive(Clone)]
pub(crate) struct SphereGrid {
    origin: [f64; 3],
    inv_h: f64,
    n: [usize; 3],
    head: Vec<u32>,
    next: Vec<u32>,
}

impl SphereGrid {
    /// A grid over the box `[lo, hi]` with cells of side at least `cell`.
    pub fn new(lo: [f64; 3], hi: [f64; 3], cell: f64) -> Self {
        let mut h = cell;
        let count =
            |h: f64| -> [usize; 3] { std::array::from_fn(|a| ((hi[a] - lo[a]) / h).ceil().max(1.0) as usize + 2) };
        while count(h).iter().product::<usize>() > MAX_CELLS {
            h *= 1.25;
        }
        let n = count(h);
        let origin = std::array::from_fn(|a| lo[a] - h);
        SphereGrid { origin, inv_h: 1.0 / h, n, head: vec![NONE; n[0] * n[1] * n[2]], next: Vec::new() }
    }

    #[inline]
    fn coord(&self, x: f64, a: usize) -> usize {
        (((x - self.origin[a]) * self.inv_h).floor().max(0.0) as usize).min(self.n[a] - 1)
    }

    /// Add sphere `id` (ids come in order 0, 1, 2, ...) centred at `p`.
    pub fn insert(&mut self, id: u32, p: &[f64; 3]) {
        debug_assert_eq!(id as usize, self.next.len());
        let c = (self.coord(p[2], 2) * self.n[1] + self.coord(p[1], 1)) * self.n[0] + self.coord(p[0], 0);
        self.next.push(self.head[c]);
        self.head[c] = id;
    }

    /// Every sphere whose centre may lie within `reach` of `p` (a superset), by id: the
    /// spheres of the cells that reach into the ball.
    #[inline]
    pub fn for_each_near(&self, p: &[f64; 3], reach: f64, mut f: impl FnMut(u32)) {
        let lo: [usize; 3] = std::array::from_fn(|a| self.coord(p[a] - reach, a));
        let hi: [usize; 3] = std::array::from_fn(|a| self.coord(p[a] + reach, a));
        // the squared distance from p to cell c along axis a (0 in the cell holding p)
        let h = 1.0 / self.inv_h;
        let gap2 = |c: usize, a: usize| {
            let x = p[a] - (self.origin[a] + c as f64 * h);
            let d = if x < 0.0 { -x } else { (x - h).max(0.0) };
            d * d
        };
        let reach2 = reach * reach;
        for k in lo[2]..=hi[2] {
            let dz = gap2(k, 2);
            for j in lo[1]..=hi[1] {
                let dyz = dz + gap2(j, 1);
                if dyz > reach2 {
                    continue;
                }
                let row = (k * self.n[1] + j) * self.n[0];
                for i in lo[0]..=hi[0] {
                    if dyz + gap2(i, 0) > reach2 {
                        continue;
                    }
                    let mut id = self.head[row + i];
                    while id != NONE {
                        f(id);
                        id = self.next[id as usize];
                    }
                }
            }
        }
    }
}
