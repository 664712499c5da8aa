//! The calls into the relaxation of [`crate::dem`] that every stage makes.

use crate::dem::{DemParams, RelaxStats, Relaxation, EXACT_TAIL_STEPS};
use crate::field::Field;
use crate::progress::Progress;

/// Relax `centers` (Algorithm 2 lines 4-9) ending with [`EXACT_TAIL_STEPS`]
/// exact-wall steps and stopping when stalled.
pub(super) fn relax_all<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
) -> RelaxStats {
    relax_with(centers, radii, field, dem, progress, EXACT_TAIL_STEPS, true)
}

/// [`relax_all`] with `tail` exact-wall steps at the end and the stall stop on or off
/// (off: the final relaxation spends its whole budget on the last overlaps).
pub(super) fn relax_with<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
    tail: u32,
    stall_stop: bool,
) -> RelaxStats {
    let mut r = Relaxation::new(std::mem::take(centers), radii, field, *dem);
    let st = r.run_with_tail(progress, tail, stall_stop);
    *centers = r.x;
    st
}
