//! Verlet neighbour lists in compressed rows: particle `i`'s neighbours are every `j != i`
//! with `|x_i - x_j| < r_i + r_j + skin`, sorted, found through the multi-level sphere grid.

use crate::xps::sphere_index::SphereIndex;
use crate::xps::vector::{norm, sub};
use rayon::prelude::*;

/// Neighbours per particle (symmetric: `j` lists `i` when `i` lists `j`).
pub struct NeighborList {
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl NeighborList {
    /// Build the list of spheres `x` with `radii` for the given `skin`.
    pub fn build<const D: usize>(x: &[[f64; D]], radii: &[f64], skin: f64) -> Self {
        if x.is_empty() {
            return NeighborList { start: vec![0], ids: Vec::new() };
        }
        let index = SphereIndex::<D>::around(x, radii);
        let rows: Vec<Vec<u32>> = (0..x.len())
            .into_par_iter()
            .map(|i| {
                let mut v = Vec::new();
                index.for_each_candidate(&x[i], radii[i] + skin, |it| {
                    if it.id as usize != i {
                        let d = norm(&sub(&x[i], &it.c));
                        if d < radii[i] + it.r + skin {
                            v.push(it.id);
                        }
                    }
                    true
                });
                v.sort_unstable();
                v
            })
            .collect();
        let mut start = Vec::with_capacity(x.len() + 1);
        start.push(0u32);
        let mut ids = Vec::with_capacity(rows.iter().map(Vec::len).sum());
        for r in rows {
            ids.extend_from_slice(&r);
            start.push(ids.len() as u32);
        }
        NeighborList { start, ids }
    }

    /// Mean over the particles `x` (with `radii`, the ones the list was built for) of
    /// their relative overlaps, `Σ_pairs δ / (r_i + r_j) / n`, each pair counted once.
    pub fn mean_overlap<const D: usize>(&self, x: &[[f64; D]], radii: &[f64]) -> f64 {
        if x.is_empty() {
            return 0.0;
        }
        let sum: f64 = (0..x.len())
            .into_par_iter()
            .map(|i| {
                let mut s = 0.0;
                for &j in self.neighbors(i) {
                    let j = j as usize;
                    if j > i {
                        let t = radii[i] + radii[j];
                        s += ((t - norm(&sub(&x[j], &x[i]))) / t).max(0.0);
                    }
                }
                s
            })
            // (summed in order: a parallel sum's rounding would depend on the scheduling)
            .collect::<Vec<f64>>()
            .iter()
            .sum();
        sum / x.len() as f64
    }

    /// Neighbours of particle `i`.
    #[inline]
    pub fn neighbors(&self, i: usize) -> &[u32] {
        &self.ids[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Number of (directed) entries.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether no particle has a neighbour.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }
}
