//! Any 2D container ([`Domain2`]) sampled once onto a grid of nodes: bilinear interpolation
//! answers the many prototype queries, the exact domain the checks before an insertion.

use super::Field;
use crate::domain::Domain2;
use crate::DVec2;
use rayon::prelude::*;

/// A 2D domain sampled on a regular grid of nodes (the discrete field `D_Ω` in 2D).
pub struct DiscreteField2<'a> {
    domain: &'a dyn Domain2,
    origin: [f64; 2],
    h: f64,
    n: [usize; 2],
    sd: Vec<f64>,
}

impl<'a> DiscreteField2<'a> {
    /// Sample `domain` with `cells` cells along the longest side of its box (in parallel
    /// over rows).
    pub fn new(domain: &'a dyn Domain2, cells: usize) -> Self {
        let bb = domain.bounding_box();
        let ext = (bb.max.x - bb.min.x).max(bb.max.y - bb.min.y);
        let h = ext / cells.max(4) as f64;
        let pad = 2.0;
        let origin = [bb.min.x - pad * h, bb.min.y - pad * h];
        let n = [((bb.max.x - bb.min.x) / h).ceil() as usize + 5, ((bb.max.y - bb.min.y) / h).ceil() as usize + 5];
        let sd: Vec<f64> = (0..n[1])
            .into_par_iter()
            .flat_map_iter(|j| {
                (0..n[0]).map(move |i| {
                    domain.signed_distance(DVec2::new(origin[0] + i as f64 * h, origin[1] + j as f64 * h))
                })
            })
            .collect();
        DiscreteField2 { domain, origin, h, n, sd }
    }
    /// Grid spacing.
    pub fn cell(&self) -> f64 {
        self.h
    }
}

impl Field<2> for DiscreteField2<'_> {
    fn sdf(&self, p: &[f64; 2]) -> (f64, [f64; 2]) {
        let mut c = [0usize; 2];
        let mut f = [0.0; 2];
        let mut off = 0.0f64;
        for a in 0..2 {
            let x = (p[a] - self.origin[a]) / self.h;
            let xc = x.clamp(0.0, (self.n[a] - 1) as f64 - 1e-9);
            off += ((x - xc) * self.h).powi(2);
            c[a] = xc.floor() as usize;
            f[a] = xc - c[a] as f64;
        }
        let v = |di: usize, dj: usize| self.sd[(c[1] + dj) * self.n[0] + c[0] + di];
        let (v00, v10, v01, v11) = (v(0, 0), v(1, 0), v(0, 1), v(1, 1));
        let d0 = v00 + (v10 - v00) * f[0];
        let d1 = v01 + (v11 - v01) * f[0];
        let d = d0 + (d1 - d0) * f[1];
        let gx = (v10 - v00) + ((v11 - v01) - (v10 - v00)) * f[1];
        let gy = d1 - d0;
        let g = crate::vector::normalized(&[gx, gy]);
        (d - off.sqrt(), g)
    }
    fn sdf_exact(&self, p: &[f64; 2]) -> (f64, [f64; 2]) {
        let (_, g) = self.sdf(p);
        (self.domain.signed_distance(DVec2::new(p[0], p[1])), g)
    }
    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let bb = self.domain.bounding_box();
        ([bb.min.x, bb.min.y], [bb.max.x, bb.max.y])
    }
    fn measure(&self) -> f64 {
        self.domain.area()
    }
}
