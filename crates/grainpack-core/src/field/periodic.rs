//! A periodic cell as a field: no wall anywhere (the distance to the boundary is a
//! constant far beyond any sphere), the cell as the bounds, and its [`Periodicity`] for
//! the neighbour search, the relaxation and the packers to wrap by.

use super::Field;
use crate::spatial::Periodicity;
use crate::CoreError;

/// The "distance to the wall" everywhere in a periodic cell, relative to its longest side:
/// larger than any reach a packer or the relaxation asks for, and finite (sums and
/// differences of it stay numbers).
pub const NO_WALL_REL: f64 = 1e3;

/// A periodic cell `[lo, hi)` (2D or 3D).
#[derive(Debug, Clone, Copy)]
pub struct PeriodicField<const D: usize> {
    cell: Periodicity<D>,
    lo: [f64; D],
    hi: [f64; D],
    far: f64,
}

impl<const D: usize> PeriodicField<D> {
    /// The cell `[lo, hi)`.
    pub fn new(lo: [f64; D], hi: [f64; D]) -> Result<Self, CoreError> {
        let cell = Periodicity::cell(lo, hi)?;
        let ext = (0..D).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        Ok(PeriodicField { cell, lo, hi, far: NO_WALL_REL * ext })
    }
}

impl<const D: usize> Field<D> for PeriodicField<D> {
    fn sdf(&self, _p: &[f64; D]) -> (f64, [f64; D]) {
        (self.far, [0.0; D])
    }
    fn bounds(&self) -> ([f64; D], [f64; D]) {
        (self.lo, self.hi)
    }
    fn measure(&self) -> f64 {
        (0..D).map(|a| self.hi[a] - self.lo[a]).product()
    }
    fn periodicity(&self) -> Periodicity<D> {
        self.cell
    }
}
