//! The container as the algorithm sees it: a signed distance with its unit gradient
//! (closest boundary point `q_c = p - d ∇d`), in any dimension. 3D containers are
//! [`Domain3`]s (exact primitives, or the mesh's discrete field); 2D containers are any
//! [`Domain2`] sampled once onto a discrete field ([`DiscreteField2`]) whose bilinear
//! interpolation answers the many prototype queries, with the exact domain checked again
//! before a disk is inserted.

use crate::domain::Domain2;
use crate::domain3::Domain3;
use crate::DVec2;
use rayon::prelude::*;

/// A container in dimension `D`.
pub trait Field<const D: usize>: Sync {
    /// Signed distance (positive inside) and its unit gradient at `p`.
    fn sdf(&self, p: &[f64; D]) -> (f64, [f64; D]);
    /// The exact signed distance where [`Field::sdf`] is an approximation.
    fn exact_distance(&self, p: &[f64; D]) -> f64 {
        self.sdf_exact(p).0
    }
    /// Exact signed distance and gradient (slower; near walls).
    fn sdf_exact(&self, p: &[f64; D]) -> (f64, [f64; D]) {
        self.sdf(p)
    }
    /// Exact where the boundary is nearer than `reach`, else possibly approximate.
    fn sdf_within(&self, p: &[f64; D], _reach: f64) -> (f64, [f64; D]) {
        self.sdf_exact(p)
    }
    /// As [`Field::sdf`] where the distance is below `cap`; beyond, any value above `cap`
    /// (cheaper for meshes far from their surface).
    fn sdf_capped(&self, p: &[f64; D], _cap: f64) -> (f64, [f64; D]) {
        self.sdf(p)
    }
    /// The boundary's pieces within `reach` of `p` into `out` and their distances into
    /// `dist` (see [`Domain3::pieces_within`]); false where the container has none.
    fn pieces_within(
        &self,
        _p: &[f64; D],
        _reach: f64,
        _slack: f64,
        _out: &mut Vec<u32>,
        _dist: &mut Vec<f64>,
    ) -> bool {
        false
    }
    /// The signed distance and gradient to the nearest of `pieces` (see
    /// [`Domain3::nearest_piece`]).
    fn nearest_piece(&self, _p: &[f64; D], _pieces: &[u32], _signed_within: f64) -> Option<(f64, [f64; D])> {
        None
    }
    /// [`Field::nearest_piece`] from near where `pieces` were `built` away (see
    /// [`Domain3::nearest_piece_moved`]).
    fn nearest_piece_moved(
        &self,
        p: &[f64; D],
        pieces: &[u32],
        _built: &[f64],
        _moved: f64,
        signed_within: f64,
    ) -> Option<(f64, [f64; D])> {
        self.nearest_piece(p, pieces, signed_within)
    }
    /// A box `(min, max)` that contains the container.
    fn bounds(&self) -> ([f64; D], [f64; D]);
    /// Area (2D) or volume (3D).
    fn measure(&self) -> f64;
}

/// A 3D domain as a field.
pub struct Field3<'a>(pub &'a dyn Domain3);

impl Field<3> for Field3<'_> {
    fn sdf(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
        self.0.distance_gradient(*p)
    }
    fn sdf_exact(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
        self.0.exact_distance_gradient(*p)
    }
    fn sdf_within(&self, p: &[f64; 3], reach: f64) -> (f64, [f64; 3]) {
        self.0.exact_within(*p, reach)
    }
    fn sdf_capped(&self, p: &[f64; 3], cap: f64) -> (f64, [f64; 3]) {
        self.0.distance_capped(*p, cap)
    }
    fn pieces_within(&self, p: &[f64; 3], reach: f64, slack: f64, out: &mut Vec<u32>, dist: &mut Vec<f64>) -> bool {
        self.0.pieces_within(*p, reach, slack, out, dist)
    }
    fn nearest_piece(&self, p: &[f64; 3], pieces: &[u32], signed_within: f64) -> Option<(f64, [f64; 3])> {
        self.0.nearest_piece(*p, pieces, signed_within)
    }
    fn nearest_piece_moved(
        &self,
        p: &[f64; 3],
        pieces: &[u32],
        built: &[f64],
        moved: f64,
        signed_within: f64,
    ) -> Option<(f64, [f64; 3])> {
        self.0.nearest_piece_moved(*p, pieces, built, moved, signed_within)
    }
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        self.0.bounding_box()
    }
    fn measure(&self) -> f64 {
        self.0.volume()
    }
}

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
        let g = super::vector::normalized(&[gx, gy]);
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
