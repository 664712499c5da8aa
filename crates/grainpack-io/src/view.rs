//! [`PackingView`]: a packing as the writers, pictures and the report see it (borrowed
//! slices, nothing copied), with the consistency checks every writer runs first.

use std::io;

/// Material density written to the LIGGGHTS file when none is given (kg/m^3, quartz-like).
pub const DEFAULT_DENSITY: f64 = 2500.0;

/// A packing as the writers see it: borrowed slices, nothing copied.
#[derive(Debug, Clone, Copy)]
pub struct PackingView<'a> {
    /// 2 (disks) or 3 (spheres).
    pub dimension: u8,
    /// Particle centres; `z = 0` in 2D.
    pub centers: &'a [[f64; 3]],
    /// Particle radii, one per centre.
    pub radii: &'a [f64],
    /// Contacts as pairs of particle indices.
    pub contacts: &'a [(u32, u32)],
    /// Contacts per particle; one per particle, or empty when not computed (VTK then
    /// omits the `coordination` field).
    pub coordination: &'a [u32],
    /// Connected component (domain part) of each particle, when the domain has several.
    pub component: Option<&'a [u32]>,
    /// 2D contact polygons as loops of particle indices.
    pub polygons: Option<&'a [Vec<u32>]>,
    /// Material density for LIGGGHTS (default [`DEFAULT_DENSITY`]).
    pub density: f64,
    /// Bounding box of the container (`z` ignored in 2D), as `(min, max)`.
    pub bounds: ([f64; 3], [f64; 3]),
    /// The bounds are a periodic cell (`domain.type = "periodic"`): the writers that can
    /// carry one say so (LIGGGHTS's box and `boundary p p p`, YADE's periodic cell, VTK).
    pub periodic: bool,
}

impl<'a> PackingView<'a> {
    /// A view of particles alone: no contacts, coordination, components or polygons,
    /// the default density, and the particles' own bounding box (centres +- radii) as
    /// bounds. Set the other fields with struct update syntax.
    pub fn new(dimension: u8, centers: &'a [[f64; 3]], radii: &'a [f64]) -> Self {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for (c, &r) in centers.iter().zip(radii) {
            for k in 0..3 {
                lo[k] = lo[k].min(c[k] - r);
                hi[k] = hi[k].max(c[k] + r);
            }
        }
        if centers.is_empty() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        PackingView {
            dimension,
            centers,
            radii,
            contacts: &[],
            coordination: &[],
            component: None,
            polygons: None,
            density: DEFAULT_DENSITY,
            bounds: (lo, hi),
            periodic: false,
        }
    }

    /// The corners of a 2D contact polygon (`x`, `y`): in a periodic cell unwrapped corner
    /// by corner (each at the image of its centre nearest the previous corner), so that a
    /// polygon across the cell's sides is drawn whole beside the side it starts from.
    pub fn polygon_corners(&self, poly: &[u32]) -> Vec<[f64; 2]> {
        let xy = |v: u32| {
            let c = self.centers[v as usize];
            [c[0], c[1]]
        };
        if !self.periodic {
            return poly.iter().map(|&v| xy(v)).collect();
        }
        let len = [self.bounds.1[0] - self.bounds.0[0], self.bounds.1[1] - self.bounds.0[1]];
        let mut out: Vec<[f64; 2]> = Vec::with_capacity(poly.len());
        for &v in poly {
            let c = xy(v);
            out.push(match out.last() {
                None => c,
                Some(prev) => std::array::from_fn(|k| {
                    let d = c[k] - prev[k];
                    prev[k] + d - len[k] * (d / len[k]).round()
                }),
            });
        }
        out
    }

    /// The shifts by whole periods (`x`, `y`) that bring the box `[lo, hi]` over the
    /// periodic cell: every image of a shape that shows in the cell (just `[0, 0]` when
    /// the bounds are no periodic cell).
    pub fn images_in_cell(&self, lo: [f64; 2], hi: [f64; 2]) -> Vec<[f64; 2]> {
        if !self.periodic {
            return vec![[0.0, 0.0]];
        }
        let (clo, chi) = (self.bounds.0, self.bounds.1);
        let len = [chi[0] - clo[0], chi[1] - clo[1]];
        let mut out = Vec::new();
        for ky in [-1.0, 0.0, 1.0] {
            for kx in [-1.0, 0.0, 1.0] {
                let s = [kx * len[0], ky * len[1]];
                if (0..2).all(|a| lo[a] + s[a] < chi[a] && hi[a] + s[a] > clo[a]) {
                    out.push(s);
                }
            }
        }
        out
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.centers.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.centers.is_empty()
    }

    /// The largest radius (0 without particles).
    pub fn r_max(&self) -> f64 {
        self.radii.iter().copied().fold(0.0, f64::max)
    }

    /// Checks every field: dimension, lengths, finite values, indices in range.
    pub fn validate(&self) -> io::Result<()> {
        self.check_particles()?;
        self.check_contacts()?;
        self.check_extras()?;
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(invalid(format!("density must be positive, found {}", self.density)));
        }
        Ok(())
    }

    /// Dimension, one radius per centre, finite coordinates, non-negative radii.
    pub(crate) fn check_particles(&self) -> io::Result<()> {
        if self.dimension != 2 && self.dimension != 3 {
            return Err(invalid(format!("dimension must be 2 or 3, found {}", self.dimension)));
        }
        if self.radii.len() != self.centers.len() {
            return Err(invalid(format!("{} centres but {} radii", self.centers.len(), self.radii.len())));
        }
        for (i, (c, &r)) in self.centers.iter().zip(self.radii).enumerate() {
            if !c.iter().all(|x| x.is_finite()) {
                return Err(invalid(format!("particle {i} has a non-finite coordinate {c:?}")));
            }
            if !(r.is_finite() && r >= 0.0) {
                return Err(invalid(format!("particle {i} has radius {r}")));
            }
        }
        Ok(())
    }

    /// Contact indices in range and distinct.
    pub(crate) fn check_contacts(&self) -> io::Result<()> {
        let n = self.len();
        for (k, &(i, j)) in self.contacts.iter().enumerate() {
            if i as usize >= n || j as usize >= n {
                return Err(invalid(format!("contact {k} = ({i}, {j}) names a particle beyond the {n} there are")));
            }
            if i == j {
                return Err(invalid(format!("contact {k} joins particle {i} to itself")));
            }
        }
        Ok(())
    }

    /// Coordination, components and polygons consistent with the particles.
    pub(crate) fn check_extras(&self) -> io::Result<()> {
        let n = self.len();
        if !self.coordination.is_empty() && self.coordination.len() != n {
            return Err(invalid(format!("{n} particles but {} coordination numbers", self.coordination.len())));
        }
        if let Some(c) = self.component {
            if c.len() != n {
                return Err(invalid(format!("{n} particles but {} component ids", c.len())));
            }
        }
        if let Some(polys) = self.polygons {
            for (k, poly) in polys.iter().enumerate() {
                if poly.len() < 3 {
                    return Err(invalid(format!("polygon {k} has {} vertices; a polygon needs 3", poly.len())));
                }
                if let Some(&v) = poly.iter().find(|&&v| v as usize >= n) {
                    return Err(invalid(format!("polygon {k} names particle {v} beyond the {n} there are")));
                }
            }
        }
        Ok(())
    }

    /// The z coordinate of particle `i` as written (0 in 2D).
    pub(crate) fn z(&self, i: usize) -> f64 {
        if self.dimension == 2 {
            0.0
        } else {
            self.centers[i][2]
        }
    }
}

/// An `InvalidInput` error.
pub(crate) fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}
