//! Verlet neighbour lists in compressed rows: particle `i`'s neighbours are every `j != i`
//! with `|x_i - x_j| < r_i + r_j + skin`, sorted, found through the multi-level sphere grid.

use crate::spatial::sphere_index::SphereIndex;
use crate::spatial::Periodicity;
use crate::vector::{dot, sub};
use rayon::prelude::*;

/// Particles per task of a build (fixed: the list does not depend on the thread count).
const BUILD_CHUNK: usize = 256;
/// The index a build searches has cells this many times the default width: fewer rows
/// per query, of more candidates each, which the build tests without branches (the same
/// list, in less time: docs/xps-tuning.md).
const BUILD_COARSE: f64 = 2.0;

/// Neighbours per particle (symmetric: `j` lists `i` when `i` lists `j`).
pub struct NeighborList {
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl NeighborList {
    /// Build the list of spheres `x` with `radii` for the given `skin`.
    pub fn build<const D: usize>(x: &[[f64; D]], radii: &[f64], skin: f64) -> Self {
        Self::build_in(x, radii, skin, &Periodicity::open())
    }

    /// [`NeighborList::build`] in `cell`: in a periodic cell, pairs across the faces by the
    /// minimum image (`x` about inside the cell).
    pub fn build_in<const D: usize>(x: &[[f64; D]], radii: &[f64], skin: f64, cell: &Periodicity<D>) -> Self {
        if x.is_empty() {
            return NeighborList { start: vec![0], ids: Vec::new() };
        }
        let r_max = radii.iter().copied().fold(0.0, f64::max);
        let index = SphereIndex::<D>::around_in_coarse(x, radii, cell, r_max + skin, BUILD_COARSE);
        let periodic = cell.is_periodic();
        // rows gathered per fixed chunk into one buffer each (a list is rebuilt every few
        // dozen steps, and one allocation per particle showed in the relaxation's time)
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..x.len().div_ceil(BUILD_CHUNK))
            .into_par_iter()
            .map(|c| {
                let rows = c * BUILD_CHUNK..((c + 1) * BUILD_CHUNK).min(x.len());
                let mut len = Vec::with_capacity(rows.len());
                let mut ids = Vec::new();
                for i in rows {
                    let from = ids.len();
                    let (xi, reach) = (&x[i], radii[i] + skin);
                    index.for_each_run(xi, reach, |run| {
                        // every candidate of the run written, kept by advancing the length
                        // only when it is within reach (about a fifth are), without a branch;
                        // the test squared (a square root per candidate was a quarter of the
                        // search)
                        let mut n = ids.len();
                        ids.resize(n + run.len(), 0);
                        for it in run {
                            let s = reach + it.r;
                            let v = sub(xi, &it.c);
                            ids[n] = it.id;
                            n += ((dot(&v, &v) < s * s) & (it.id as usize != i)) as usize;
                        }
                        ids.truncate(n);
                        true
                    });
                    ids[from..].sort_unstable();
                    if periodic {
                        // (a sphere and its image both within reach: only in a cell
                        // narrower than twice the reach)
                        let mut row = ids.split_off(from);
                        row.dedup();
                        ids.extend_from_slice(&row);
                    }
                    len.push((ids.len() - from) as u32);
                }
                (len, ids)
            })
            .collect();
        let mut start = Vec::with_capacity(x.len() + 1);
        start.push(0u32);
        let mut ids = Vec::with_capacity(chunks.iter().map(|c| c.1.len()).sum());
        for (len, part) in chunks {
            for l in len {
                start.push(start[start.len() - 1] + l);
            }
            ids.extend_from_slice(&part);
        }
        NeighborList { start, ids }
    }

    /// Mean over the particles `x` (with `radii`, the ones the list was built for) of
    /// their relative overlaps, `Σ_pairs δ / (r_i + r_j) / n`, each pair counted once.
    pub fn mean_overlap<const D: usize>(&self, x: &[[f64; D]], radii: &[f64]) -> f64 {
        self.mean_overlap_in(x, radii, &Periodicity::open())
    }

    /// [`NeighborList::mean_overlap`] in `cell` (by the minimum image).
    pub fn mean_overlap_in<const D: usize>(&self, x: &[[f64; D]], radii: &[f64], cell: &Periodicity<D>) -> f64 {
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
                        s += ((t - cell.distance(&x[j], &x[i])) / t).max(0.0);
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
