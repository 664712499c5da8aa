//! Periodic cells: the one place that knows how space wraps. A [`Periodicity`] is either
//! open (ordinary space: every operation is the plain one, to the bit) or a periodic cell
//! `[lo, hi)` along every axis (a torus: a representative volume element with no walls).
//!
//! Pairs are measured by the minimum image ([`Periodicity::delta`]); positions are written
//! inside the cell ([`Periodicity::wrap`]); spatial indexes see the spheres near a face a
//! second time across it ([`Periodicity::for_each_image`]), so that a query near a face finds
//! its neighbours on the other side with their image centres. Neighbour search, the
//! relaxation's forces, the packers and the metrics all take the same value.

use crate::geometry::DVec2;
use crate::CoreError;

/// Open space, or a periodic cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodicity<const D: usize> {
    lo: [f64; D],
    len: [f64; D],
    inv: [f64; D],
    periodic: bool,
}

impl<const D: usize> Default for Periodicity<D> {
    fn default() -> Self {
        Self::open()
    }
}

impl<const D: usize> Periodicity<D> {
    /// Ordinary space: no wrapping.
    pub const fn open() -> Self {
        Periodicity { lo: [0.0; D], len: [0.0; D], inv: [0.0; D], periodic: false }
    }

    /// The periodic cell `[lo, hi)`.
    pub fn cell(lo: [f64; D], hi: [f64; D]) -> Result<Self, CoreError> {
        let mut len = [0.0; D];
        for a in 0..D {
            len[a] = hi[a] - lo[a];
            if !(len[a].is_finite() && len[a] > 0.0 && lo[a].is_finite()) {
                return Err(CoreError::Domain(format!(
                    "a periodic cell needs min < max on every axis (axis {a}: {} .. {})",
                    lo[a], hi[a]
                )));
            }
        }
        Ok(Periodicity { lo, len, inv: std::array::from_fn(|a| 1.0 / len[a]), periodic: true })
    }

    /// Whether space wraps.
    #[inline]
    pub fn is_periodic(&self) -> bool {
        self.periodic
    }

    /// The cell's lower corner and side lengths (`None` when open).
    pub fn bounds(&self) -> Option<([f64; D], [f64; D])> {
        self.periodic.then(|| (self.lo, std::array::from_fn(|a| self.lo[a] + self.len[a])))
    }

    /// The cell's side lengths (zeros when open).
    pub fn lengths(&self) -> [f64; D] {
        self.len
    }

    /// `a - b` by the minimum image (the plain difference in open space).
    #[inline]
    pub fn delta(&self, a: &[f64; D], b: &[f64; D]) -> [f64; D] {
        let mut d: [f64; D] = std::array::from_fn(|q| a[q] - b[q]);
        if self.periodic {
            for (q, x) in d.iter_mut().enumerate() {
                *x -= self.len[q] * (*x * self.inv[q]).round();
            }
        }
        d
    }

    /// `|a - b|` by the minimum image.
    #[inline]
    pub fn distance(&self, a: &[f64; D], b: &[f64; D]) -> f64 {
        let d = self.delta(a, b);
        d.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// `p` moved into the cell `[lo, hi)` by whole periods (unchanged in open space).
    #[inline]
    pub fn wrap(&self, p: &[f64; D]) -> [f64; D] {
        if !self.periodic {
            return *p;
        }
        std::array::from_fn(|q| {
            let (lo, len) = (self.lo[q], self.len[q]);
            let mut x = p[q] - len * ((p[q] - lo) * self.inv[q]).floor();
            // rounding can land exactly on the upper face (or a hair below `lo`)
            if x >= lo + len {
                x -= len;
            }
            if x < lo {
                x = lo;
            }
            x
        })
    }

    /// Wrap every position of `xs` into the cell (nothing in open space).
    pub fn wrap_all(&self, xs: &mut [[f64; D]]) {
        if self.periodic {
            for x in xs.iter_mut() {
                *x = self.wrap(x);
            }
        }
    }

    /// Call `f(image)` for every image of `p` other than `p` itself that lies within
    /// `margin` outside the cell, `p` being (about) inside it: the shifts by one period along
    /// each subset of the axes along which `p` is within `margin` of a face. Nothing in open
    /// space. (With `margin` below half of every side an image is never given twice.)
    pub fn for_each_image(&self, p: &[f64; D], margin: f64, mut f: impl FnMut([f64; D])) {
        if !self.periodic {
            return;
        }
        // per axis: the shift that brings `p` within `margin` of the far side, if any
        let mut shift = [0.0; D];
        let mut axes = 0usize;
        for q in 0..D {
            if p[q] - self.lo[q] < margin {
                shift[q] = self.len[q];
            } else if self.lo[q] + self.len[q] - p[q] < margin {
                shift[q] = -self.len[q];
            }
            if shift[q] != 0.0 {
                axes |= 1 << q;
            }
        }
        // every non-empty subset of the shifted axes
        let mut sub = axes;
        while sub != 0 {
            f(std::array::from_fn(|q| if sub & (1 << q) != 0 { p[q] + shift[q] } else { p[q] }));
            sub = (sub - 1) & axes;
        }
    }

    /// Measure (area, volume) of the cell; `None` when open.
    pub fn measure(&self) -> Option<f64> {
        self.periodic.then(|| self.len.iter().product())
    }
}

/// The plane's forms of the same operations, on [`DVec2`] (the 2D advancing front's type).
impl Periodicity<2> {
    /// `a - b` by the minimum image (the plain difference in open space, to the bit).
    #[inline]
    pub fn delta2(&self, a: DVec2, b: DVec2) -> DVec2 {
        if !self.periodic {
            return a - b;
        }
        let d = self.delta(&a.to_array(), &b.to_array());
        DVec2::new(d[0], d[1])
    }

    /// `p` moved into the cell by whole periods (unchanged in open space).
    #[inline]
    pub fn wrap2(&self, p: DVec2) -> DVec2 {
        if !self.periodic {
            return p;
        }
        DVec2::from_array(self.wrap(&p.to_array()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_space_is_plain() {
        let p = Periodicity::<3>::open();
        let (a, b) = ([0.3, -2.0, 7.5], [1.1, 4.0, -0.25]);
        assert_eq!(p.delta(&a, &b), [a[0] - b[0], a[1] - b[1], a[2] - b[2]]);
        assert_eq!(p.wrap(&a), a);
        let mut n = 0;
        p.for_each_image(&a, 10.0, |_| n += 1);
        assert_eq!(n, 0);
    }

    #[test]
    fn minimum_image_and_wrap() {
        let p = Periodicity::cell([0.0, 0.0], [1.0, 2.0]).unwrap();
        let d = p.delta(&[0.05, 1.9], &[0.95, 0.1]);
        assert!((d[0] - 0.1).abs() < 1e-12 && (d[1] + 0.2).abs() < 1e-12);
        assert_eq!(p.wrap(&[1.25, -0.5]), [0.25, 1.5]);
        let w = p.wrap(&[-1e-18, 2.0]);
        assert!(w[0] >= 0.0 && w[0] < 1.0 && w[1] >= 0.0 && w[1] < 2.0);
    }

    #[test]
    fn images_near_a_corner() {
        let p = Periodicity::cell([0.0; 3], [1.0; 3]).unwrap();
        let mut imgs = Vec::new();
        p.for_each_image(&[0.05, 0.97, 0.5], 0.1, |q| imgs.push(q));
        assert_eq!(imgs.len(), 3);
        assert!(imgs.iter().any(|q| (q[0] - 1.05).abs() < 1e-12 && (q[1] + 0.03).abs() < 1e-12));
    }

    #[test]
    fn a_bad_cell_is_refused() {
        assert!(Periodicity::cell([0.0, 1.0], [1.0, 1.0]).is_err());
    }
}
