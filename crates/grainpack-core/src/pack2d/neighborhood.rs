//! The particles around a front, copied into contiguous arrays once per iteration so that
//! the many candidate tests run over cache-friendly data.

use crate::geometry::DVec2;
use crate::spatial::HashGrid2;
use smallvec::SmallVec;

/// Local copy of the particles near a point.
#[derive(Debug, Default, Clone)]
pub(crate) struct Neighborhood {
    pub ids: Vec<u32>,
    pub pos: Vec<DVec2>,
    pub rad: Vec<f64>,
    /// Squared collision and contact distances for the radius last passed to
    /// [`Neighborhood::prepare`].
    lo2: Vec<f64>,
    hi2: Vec<f64>,
}

/// Outcome of testing a candidate disk against the neighbourhood.
pub(crate) enum Fit {
    /// Overlaps a particle beyond the tolerance.
    Collides,
    /// Fits; contacts were appended.
    Free,
}

impl Neighborhood {
    /// Gather the particles `q != skip` whose centres lie within `reach + r_q` of `center`
    /// (a disk tangent to a front of radius `r_c` with radius `r` can only touch or hit
    /// particles with `|c_q - c| < r_c + 2 r + r_q`: pass `reach = r_c + 2 r + eps`).
    /// `r_max` bounds the radii, for the grid box.
    #[allow(clippy::too_many_arguments)] // the packer's borrowed state, on the hot path
    pub fn gather(
        &mut self,
        grid: &HashGrid2,
        centers: &[DVec2],
        radii: &[f64],
        center: DVec2,
        reach: f64,
        r_max: f64,
        skip: u32,
    ) {
        self.ids.clear();
        self.pos.clear();
        self.rad.clear();
        let half = reach + r_max;
        // in a periodic cell the particles across a side come at their image beside `center`
        grid.for_each_image_in_box(center - DVec2::splat(half), center + DVec2::splat(half), |q, shift| {
            if q != skip {
                let (c, r) = (centers[q as usize], radii[q as usize]);
                let c = if shift == DVec2::ZERO { c } else { c + shift };
                let lim = reach + r;
                if (c - center).length_squared() <= lim * lim {
                    self.ids.push(q);
                    self.pos.push(c);
                    self.rad.push(r);
                }
            }
        });
    }

    /// Add one particle.
    pub fn push(&mut self, id: u32, p: DVec2, r: f64) {
        self.ids.push(id);
        self.pos.push(p);
        self.rad.push(r);
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Local index of particle `id`.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.ids.iter().position(|&q| q == id)
    }

    /// Test a disk at `p` of radius `r` against every particle but local index `skip`:
    /// overlap beyond `eps` collides; gaps below `min(contact_rel * (r + r_q), cap)` are
    /// appended to `contacts` (as particle ids).
    #[inline]
    #[allow(clippy::too_many_arguments)] // the packer's borrowed state, on the hot path
    pub fn fit(
        &self,
        p: DVec2,
        r: f64,
        skip: usize,
        eps: f64,
        contact_rel: f64,
        cap: f64,
        contacts: &mut SmallVec<[u32; 8]>,
    ) -> Fit {
        for i in 0..self.pos.len() {
            let sum = r + self.rad[i];
            let gap_tol = contact_rel * sum;
            let hi = sum + if gap_tol < cap { gap_tol } else { cap };
            let d2 = (p - self.pos[i]).length_squared();
            // most particles are beyond contact range: one comparison
            if d2 >= hi * hi || i == skip {
                continue;
            }
            let lo = sum - eps;
            if d2 < lo * lo {
                return Fit::Collides;
            }
            contacts.push(self.ids[i]);
        }
        Fit::Free
    }

    /// Precompute the squared distances [`Self::fit_prepared`] compares against, for disks
    /// of radius `r` (same arithmetic as [`Self::fit`], so the same answers).
    pub fn prepare(&mut self, r: f64, eps: f64, contact_rel: f64, cap: f64) {
        self.lo2.clear();
        self.hi2.clear();
        for &rq in &self.rad {
            let sum = r + rq;
            let gap_tol = contact_rel * sum;
            let hi = sum + if gap_tol < cap { gap_tol } else { cap };
            let lo = sum - eps;
            self.lo2.push(lo * lo);
            self.hi2.push(hi * hi);
        }
    }

    /// [`Self::fit`] for the radius of the last [`Self::prepare`].
    #[inline]
    pub fn fit_prepared(&self, p: DVec2, skip: usize, contacts: &mut SmallVec<[u32; 8]>) -> Fit {
        debug_assert_eq!(self.hi2.len(), self.pos.len(), "prepare() after gather()");
        for i in 0..self.pos.len() {
            let d2 = (p - self.pos[i]).length_squared();
            if d2 >= self.hi2[i] || i == skip {
                continue;
            }
            if d2 < self.lo2[i] {
                return Fit::Collides;
            }
            contacts.push(self.ids[i]);
        }
        Fit::Free
    }

    /// Whether a disk at `p` of radius `r` overlaps any particle but local index `skip`.
    #[inline]
    pub fn collides(&self, p: DVec2, r: f64, skip: usize, eps: f64) -> bool {
        for i in 0..self.pos.len() {
            if i == skip {
                continue;
            }
            let lo = r + self.rad[i] - eps;
            if (p - self.pos[i]).length_squared() < lo * lo {
                return true;
            }
        }
        false
    }
}
