//! The prototype grid (Algorithm 3 line 4): a prototype in every cell of a grid over the
//! container's box, at a uniformly random point of its cell; only the cells the container
//! reaches into take part.

use super::XpsParams;
use crate::field::Field;
use crate::psd::Psd;
use crate::CoreError;
use rayon::prelude::*;

/// Automatic grid (`grid = 0`): cells of this many mean radii (about one sphere's room)...
pub(crate) const PROTOTYPE_CELL_AUTO_REL: f64 = 2.0;
/// ...or this many cells along the longest side, whichever is finer.
pub(crate) const AUTO_GRID_CELLS: f64 = 64.0;
/// Most prototype cells over the container's box with the automatic grid.
pub(crate) const MAX_PROTOTYPE_CELLS: f64 = 4.0e6;
/// Smallest prototype cell relative to the mean radius of the distribution.
pub(crate) const PROTOTYPE_CELL_MIN_REL: f64 = 1.0;
/// Quantiles the mean radius of the distribution is taken over.
const MEAN_RADIUS_QUANTILES: usize = 256;

/// The cells of the grid over a container that can hold a prototype.
#[derive(Debug, Clone)]
pub(crate) struct PrototypeGrid<const D: usize> {
    /// The container's box.
    pub lo: [f64; D],
    pub hi: [f64; D],
    /// Side of a cell and cells along each axis.
    pub cell: f64,
    pub n: [usize; D],
    /// The cells the container reaches into (x fastest), in order.
    pub cells: Vec<u32>,
    /// The largest distance to the wall over the cells' centres (`d_max` of Eq. 6).
    pub d_max: f64,
}

impl<const D: usize> PrototypeGrid<D> {
    /// The grid over `field` for `params.grid` (0: automatic) and the distribution `psd`.
    pub fn new<F: Field<D>>(field: &F, psd: &Psd, params: &XpsParams) -> Result<Self, CoreError> {
        let (lo, hi) = field.bounds();
        let ext = (0..D).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        if ext.is_nan() || ext <= 0.0 {
            return Err(CoreError::Domain("the container has no extent".into()));
        }
        // a prototype cell is never smaller than the mean radius: more prototypes than
        // spheres that fit only converge onto the same holes
        let mean_r = psd_mean_radius(psd);
        let cell = if params.grid == 0 {
            let volume: f64 = (0..D).map(|a| hi[a] - lo[a]).product();
            (ext / AUTO_GRID_CELLS)
                .min(PROTOTYPE_CELL_AUTO_REL * mean_r)
                .max(PROTOTYPE_CELL_MIN_REL * mean_r)
                .max((volume / MAX_PROTOTYPE_CELLS).powf(1.0 / D as f64))
        } else {
            (ext / params.grid as f64).max(PROTOTYPE_CELL_MIN_REL * mean_r)
        };
        let n: [usize; D] = std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).ceil() as usize).max(1));
        let total: usize = n.iter().product();
        // cells that can hold a prototype: the container reaches into them
        let half_diag = 0.5 * cell * (D as f64).sqrt();
        let vals: Vec<(u32, f64)> = (0..total)
            .into_par_iter()
            .filter_map(|id| {
                let c = cell_origin(&lo, &n, cell, id);
                let mid: [f64; D] = std::array::from_fn(|a| c[a] + 0.5 * cell);
                let d = field.sdf(&mid).0;
                (d > -half_diag).then_some((id as u32, d))
            })
            .collect();
        let d_max = vals.iter().map(|v| v.1).fold(0.0, f64::max);
        let cells: Vec<u32> = vals.into_iter().map(|v| v.0).collect();
        if cells.is_empty() {
            return Err(CoreError::Domain("no prototype cell lies inside the container".into()));
        }
        Ok(PrototypeGrid { lo, hi, cell, n, cells, d_max })
    }

    /// Lower corner of cell `id`.
    pub fn cell_lo(&self, id: usize) -> [f64; D] {
        cell_origin(&self.lo, &self.n, self.cell, id)
    }
}

/// Mean radius of the number distribution (by quantiles).
fn psd_mean_radius(psd: &Psd) -> f64 {
    const Q: usize = MEAN_RADIUS_QUANTILES;
    (0..Q).map(|i| psd.quantile((i as f64 + 0.5) / Q as f64)).sum::<f64>() / Q as f64
}

/// Lower corner of cell `id` (x fastest) of the grid with `n` cells of side `cell` from `lo`.
fn cell_origin<const D: usize>(lo: &[f64; D], n: &[usize; D], cell: f64, id: usize) -> [f64; D] {
    let mut rest = id;
    std::array::from_fn(|a| {
        let c = rest % n[a];
        rest /= n[a];
        lo[a] + c as f64 * cell
    })
}
