//! Eq. 7, the normal elastic forces, gathered per particle with the sums FIRE needs.

use super::relaxation::{Relaxation, PREFETCH_AHEAD, SUM_CHUNK};
use crate::field::Field;
use crate::prefetch::prefetch;
use crate::vector::{axpy, dot};
use rayon::prelude::*;

impl<const D: usize, F: Field<D>> Relaxation<'_, D, F> {
    /// Eq. 7: the elastic force on particle `i` and whether it touches another.
    ///
    /// Without a branch per list entry: every entry's force is computed and masked to zero
    /// where the pair does not touch (an entry touches or not nearly at random, about two
    /// in three of a jammed packing's entries do, and the mispredicted branches threw away
    /// the square roots and divisions in flight; docs/xps-tuning.md). One division per entry:
    /// `k_n (s - d) / d` with `k_n = 2 k_i k_j / (k_i + k_j)` over one denominator.
    ///
    /// With `OVERLAP`, also the largest relative overlap `δ / (r_i + r_j)` over `i`'s list
    /// (from 0; 0 without it), computed as [`Relaxation::max_overlap`] computes it.
    #[inline]
    pub(super) fn force_on<const OVERLAP: bool>(&self, i: usize) -> ([f64; D], bool, f64) {
        let xi = self.x[i];
        let ri = self.radii[i];
        let ki = self.stiff[i];
        let mut f = [0.0; D];
        let mut touching = false;
        let mut most = 0.0f64;
        for &j in self.list.neighbors(i) {
            let j = j as usize;
            let dij = self.cell.delta(&self.x[j], &xi);
            let s = ri + self.radii[j];
            let kj = self.stiff[j];
            let d2 = dot(&dij, &dij);
            let hit = (d2 < s * s) & (d2 > 0.0);
            // (the floor keeps the quotient finite for coincident centres, which do not
            // count as touching; above it, the exact distance)
            let root = d2.sqrt();
            if OVERLAP {
                most = most.max((s - root) / s);
            }
            let d = root.max(s * f64::EPSILON);
            // masked by a product, not a select or a mask of bits: the compiler turns those
            // back into a branch around the division
            let c = -2.0 * ki * kj * (s - d) / ((ki + kj) * d) * (hit as u8 as f64);
            touching |= hit;
            f = axpy(&f, c, &dij);
        }
        (f, touching, most)
    }

    /// Ask the caches for the neighbours of particle `i` (if any) ahead of their use.
    #[inline]
    fn prefetch(&self, i: usize) {
        if i < self.x.len() {
            for &j in self.list.neighbors(i) {
                let j = j as usize;
                prefetch(&self.x[j]);
                prefetch(&self.radii[j]);
                prefetch(&self.stiff[j]);
            }
        }
    }

    /// Forces on every particle into `self.forces`, with the sums FIRE needs:
    /// `[Σ F·v, Σ |v₀|², Σ v₀·a, Σ |a|²]`, `v₀` the velocity of a particle that keeps it.
    /// Summed per fixed chunk, then the chunks in order: the same figures whatever the
    /// number of threads.
    pub(super) fn gather(&mut self) -> [f64; 4] {
        self.gather_with::<false>().0
    }

    /// [`Relaxation::gather`], with (when `OVERLAP`) the largest relative overlap over
    /// every pair but those of two held particles: [`Relaxation::max_overlap`] at no extra
    /// pass over the lists (a pair with one held particle is in the other's list).
    pub(super) fn gather_with<const OVERLAP: bool>(&mut self) -> ([f64; 4], f64) {
        let mut buf = std::mem::take(&mut self.forces);
        buf.resize(self.x.len(), ([0.0; D], false));
        let this = &*self;
        let parts: Vec<([f64; 4], f64)> = buf
            .par_chunks_mut(SUM_CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut sums = [0.0; 4];
                let mut most = 0.0f64;
                for (k, slot) in chunk.iter_mut().enumerate() {
                    let i = c * SUM_CHUNK + k;
                    this.prefetch(i + PREFETCH_AHEAD);
                    if this.held[i] {
                        *slot = ([0.0; D], false);
                        continue;
                    }
                    let (f, touching, m) = this.force_on::<OVERLAP>(i);
                    most = most.max(m);
                    *slot = (f, touching);
                    let v = &this.v[i];
                    let a: [f64; D] = std::array::from_fn(|q| f[q] / this.mass[i]);
                    sums[0] += dot(&f, v);
                    if touching || !this.params.stop_free {
                        sums[1] += dot(v, v);
                        sums[2] += dot(v, &a);
                    }
                    sums[3] += dot(&a, &a);
                }
                (sums, most)
            })
            .collect();
        self.forces = buf;
        let sums = parts.iter().fold([0.0; 4], |s, p| std::array::from_fn(|q| s[q] + p.0[q]));
        (sums, parts.iter().fold(0.0, |m, p| m.max(p.1)))
    }
}
