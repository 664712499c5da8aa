//! The shake's drift: a smooth displacement field that would even out the coarse density
//! of the particles, `u = ∇ψ` with `Δψ = ρ / ρ̄ - 1` on a grid over the container (no flux
//! through its walls, wrapped in a periodic cell), so that `∇·u` is positive where the
//! particles are denser than on average: moved a little along it, a dense region spreads
//! and a loose one is filled, while neighbours, moved alike, keep their arrangement.
//!
//! The density is the particles' measure spread over the cells by multilinear weights
//! (cloud in cell), each cell's share counted where its centre lies inside the container;
//! the Poisson problem is solved by conjugate gradients, sequentially (the same bytes on
//! any number of threads).

use crate::field::Field;
use crate::spatial::Periodicity;
use crate::vector::ball_measure;

/// Conjugate-gradient iterations at most.
const CG_MAX: usize = 500;
/// The solve stops once the residual is below this share of the source (2-norm).
const CG_TOL: f64 = 1e-6;
/// Cells of the grid at most (the memory and the solve's time stay bounded for large
/// specimens; the cells are coarser beyond).
pub(crate) const CELLS_MAX: usize = 1 << 20;

/// The drift on a grid of cells.
pub(crate) struct Drift<const D: usize> {
    lo: [f64; D],
    h: [f64; D],
    n: [usize; D],
    periodic: bool,
    inside: Vec<bool>,
    u: Vec<[f64; D]>,
}

impl<const D: usize> Drift<D> {
    /// The grid over `field`, cells of about `cell` a side (at most [`CELLS_MAX`] of
    /// them, coarser beyond), with no drift yet.
    pub(crate) fn grid<F: Field<D>>(field: &F, cell: f64) -> Self {
        let wrap = field.periodicity();
        let periodic = wrap.is_periodic();
        let (lo, hi) = wrap.bounds().unwrap_or_else(|| field.bounds());
        let volume: f64 = (0..D).map(|a| hi[a] - lo[a]).product();
        let cell = cell.max((volume / CELLS_MAX as f64).powf(1.0 / D as f64));
        let n: [usize; D] = std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).round() as usize).max(2));
        let h: [f64; D] = std::array::from_fn(|a| (hi[a] - lo[a]) / n[a] as f64);
        let total: usize = n.iter().product();
        let mut g = Drift { lo, h, n, periodic, inside: vec![false; total], u: vec![[0.0; D]; total] };
        for c in 0..total {
            let p = g.center(c);
            g.inside[c] = periodic || field.sdf(&p).0 > 0.0;
        }
        g
    }

    /// Solve the drift of `centers` (radii `radii`).
    pub(crate) fn solve(&mut self, centers: &[[f64; D]], radii: &[f64], wrap: &Periodicity<D>) {
        let source = self.source(centers, radii, wrap);
        let psi = self.poisson(&source);
        self.gradient(&psi);
    }

    fn coords(&self, mut c: usize) -> [usize; D] {
        std::array::from_fn(|a| {
            let k = c % self.n[a];
            c /= self.n[a];
            k
        })
    }

    fn index(&self, k: &[usize; D]) -> usize {
        let mut c = 0;
        for a in (0..D).rev() {
            c = c * self.n[a] + k[a];
        }
        c
    }

    fn center(&self, c: usize) -> [f64; D] {
        let k = self.coords(c);
        std::array::from_fn(|a| self.lo[a] + (k[a] as f64 + 0.5) * self.h[a])
    }

    /// The neighbour of cell `k` one step along axis `a` (`up` or down), if inside.
    fn step(&self, k: &[usize; D], a: usize, up: bool) -> Option<usize> {
        let mut m = *k;
        if up {
            if m[a] + 1 < self.n[a] {
                m[a] += 1;
            } else if self.periodic {
                m[a] = 0;
            } else {
                return None;
            }
        } else if m[a] > 0 {
            m[a] -= 1;
        } else if self.periodic {
            m[a] = self.n[a] - 1;
        } else {
            return None;
        }
        let c = self.index(&m);
        self.inside[c].then_some(c)
    }

    /// The cells and multilinear weights around `p` (cell centres as nodes), the cells
    /// outside the container left out and the others' weights renormalised.
    fn weights(&self, p: &[f64; D], out: &mut Vec<(usize, f64)>) {
        out.clear();
        let mut base = [0isize; D];
        let mut f = [0.0; D];
        for a in 0..D {
            let g = (p[a] - self.lo[a]) / self.h[a] - 0.5;
            let b = g.floor();
            base[a] = b as isize;
            f[a] = g - b;
        }
        let mut sum = 0.0;
        for corner in 0..(1usize << D) {
            let mut k = [0usize; D];
            let mut w = 1.0;
            let mut ok = true;
            for a in 0..D {
                let up = corner >> a & 1 == 1;
                let mut i = base[a] + isize::from(up);
                let na = self.n[a] as isize;
                if self.periodic {
                    i = i.rem_euclid(na);
                } else {
                    i = i.clamp(0, na - 1);
                }
                ok &= (0..na).contains(&i);
                k[a] = i as usize;
                w *= if up { f[a] } else { 1.0 - f[a] };
            }
            let c = self.index(&k);
            if ok && self.inside[c] && w > 0.0 {
                out.push((c, w));
                sum += w;
            }
        }
        if sum > 0.0 {
            for (_, w) in out.iter_mut() {
                *w /= sum;
            }
        }
    }

    /// `ρ / ρ̄ - 1` per inside cell (zero outside), with a zero mean over the inside.
    fn source(&self, centers: &[[f64; D]], radii: &[f64], wrap: &Periodicity<D>) -> Vec<f64> {
        let mut rho = vec![0.0; self.inside.len()];
        let mut w = Vec::new();
        for (p, &r) in centers.iter().zip(radii) {
            self.weights(&wrap.wrap(p), &mut w);
            let m = ball_measure::<D>(r);
            for &(c, x) in &w {
                rho[c] += m * x;
            }
        }
        let cells = self.inside.iter().filter(|&&i| i).count().max(1) as f64;
        let mean = rho.iter().sum::<f64>() / cells;
        if mean <= 0.0 {
            return vec![0.0; rho.len()];
        }
        for (x, &i) in rho.iter_mut().zip(&self.inside) {
            *x = if i { *x / mean - 1.0 } else { 0.0 };
        }
        let avg = rho.iter().sum::<f64>() / cells;
        for (x, &i) in rho.iter_mut().zip(&self.inside) {
            if i {
                *x -= avg;
            }
        }
        rho
    }

    /// `-Δ ψ` of the grid's Laplacian with no flux through the walls (in cell units).
    fn minus_laplacian(&self, psi: &[f64], out: &mut [f64]) {
        for c in 0..psi.len() {
            if !self.inside[c] {
                out[c] = 0.0;
                continue;
            }
            let k = self.coords(c);
            let mut s = 0.0;
            for a in 0..D {
                let w = 1.0 / (self.h[a] * self.h[a]);
                for up in [false, true] {
                    if let Some(m) = self.step(&k, a, up) {
                        s += w * (psi[c] - psi[m]);
                    }
                }
            }
            out[c] = s;
        }
    }

    /// `ψ` with `Δψ = source` (conjugate gradients on `-Δ ψ = -source`, the mean kept zero).
    fn poisson(&self, source: &[f64]) -> Vec<f64> {
        let len = source.len();
        let mut x = vec![0.0; len];
        let mut r: Vec<f64> = source.iter().map(|s| -s).collect();
        let norm0 = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm0 == 0.0 {
            return x;
        }
        let mut p = r.clone();
        let mut ap = vec![0.0; len];
        let mut rr = r.iter().map(|v| v * v).sum::<f64>();
        for _ in 0..CG_MAX {
            self.minus_laplacian(&p, &mut ap);
            let pap: f64 = p.iter().zip(&ap).map(|(a, b)| a * b).sum();
            if pap <= 0.0 {
                break;
            }
            let alpha = rr / pap;
            for i in 0..len {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            let rr_new = r.iter().map(|v| v * v).sum::<f64>();
            if rr_new.sqrt() < CG_TOL * norm0 {
                break;
            }
            let beta = rr_new / rr;
            rr = rr_new;
            for i in 0..len {
                p[i] = r[i] + beta * p[i];
            }
        }
        x
    }

    /// `u = ∇ψ` per inside cell, by central differences (one-sided beside a wall).
    fn gradient(&mut self, psi: &[f64]) {
        for c in 0..psi.len() {
            if !self.inside[c] {
                continue;
            }
            let k = self.coords(c);
            let mut g = [0.0; D];
            for (a, ga) in g.iter_mut().enumerate() {
                let up = self.step(&k, a, true);
                let down = self.step(&k, a, false);
                *ga = match (down, up) {
                    (Some(d), Some(u)) => (psi[u] - psi[d]) / (2.0 * self.h[a]),
                    (None, Some(u)) => (psi[u] - psi[c]) / self.h[a],
                    (Some(d), None) => (psi[c] - psi[d]) / self.h[a],
                    (None, None) => 0.0,
                };
            }
            self.u[c] = g;
        }
    }

    /// The drift at `p` (interpolated between the cells' centres).
    pub(crate) fn at(&self, p: &[f64; D], wrap: &Periodicity<D>, scratch: &mut Vec<(usize, f64)>) -> [f64; D] {
        self.weights(&wrap.wrap(p), scratch);
        let mut v = [0.0; D];
        for &(c, w) in scratch.iter() {
            for (x, u) in v.iter_mut().zip(&self.u[c]) {
                *x += w * u;
            }
        }
        v
    }
}
