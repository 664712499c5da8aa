//! Hard-particle Monte Carlo (a "shake"): every particle in turn is offered a small random
//! move, kept only when it overlaps nothing it did not overlap already and leaves no wall
//! further crossed. The radii never change, nothing that was inside leaves the container,
//! and a pair apart stays apart; what changes is the arrangement. `[target]` uses it on a
//! specimen whose radii were shrunk, where every particle has room to move, to even out the
//! density the packer left graded (the 3D front is denser near its seed and looser where
//! it meets itself across a periodic cell; the 2D front leaves a loose layer along walls).
//!
//! Random moves alone relax a density gradient of wavelength `λ` in about
//! `λ² / (4π² D_c)` sweeps (`D_c` the collective diffusion of the hard-particle fluid), which
//! is thousands of sweeps across a cell of a few tens of diameters, and they take the
//! arrangement to the fluid's own fluctuations. So each move also carries a *drift*
//! (`drift.rs`): every [`ShakeParams::drift_every`] sweeps, the displacement field that would
//! even out the particles' coarse density (a Poisson problem on a grid of
//! [`ShakeParams::drift_cell`] mean radii, no flux through the walls) is solved, and each
//! move adds [`ShakeParams::drift`] of it, at most [`DRIFT_STEP_SHARE`] of the step:
//! neighbours drift alike, so a dense region spreads and a loose one fills in without the
//! arrangement being scrambled.
//!
//! A move of particle `i` draws its random part uniformly in the cube of half side
//! `step r_i` (the gaps a uniform shrink leaves are proportional to the radii). After each
//! sweep the step is scaled towards the acceptance [`ShakeParams::acceptance`], within
//! [`STEP_MIN`] and [`STEP_MAX`]. Pairs come from a Verlet list ([`NeighborList`]) with a
//! skin of [`SKIN_MOVES`] largest moves each side, rebuilt before a move would take a
//! particle beyond half the skin from where the list saw it; the wall is measured exactly
//! ([`Field::exact_distance`]) only for a particle whose clearance at the last rebuild,
//! less its displacement since (times the field's [`Field::lipschitz`] bound), leaves no
//! margin. A periodic cell wraps by the minimum image ([`Periodicity`]) and the positions
//! come back inside it.
//!
//! The sweep is sequential over the particles in their order, with every draw from the
//! generator passed in: the same input and seed give the same bytes on any number of
//! threads (the list's build is parallel but its rows do not depend on the thread count;
//! the drift is solved sequentially).

mod drift;
#[cfg(test)]
mod tests;

use crate::dem::NeighborList;
use crate::field::Field;
use crate::progress::Progress;
use crate::spatial::Periodicity;
use crate::vector::{dot, sub};
use crate::Rng;
use drift::Drift;
use rand::Rng as _;
use rayon::prelude::*;

/// Smallest step, relative to the radius (a packing so tight that no move of this size is
/// ever accepted gains nothing from a smaller one).
pub const STEP_MIN: f64 = 1e-4;
/// Largest step, relative to the radius.
pub const STEP_MAX: f64 = 0.5;
/// Half the Verlet skin, in largest moves (`step r_max (sqrt(D) + DRIFT_STEP_SHARE)`).
pub const SKIN_MOVES: f64 = 4.0;
/// The drift of one move is at most this share of the step (`step r_i`): a particle the
/// drift presses against a wall or a neighbour still moves at random.
pub const DRIFT_STEP_SHARE: f64 = 0.5;
/// The acceptance aimed at when [`ShakeParams::acceptance`] lies outside (0, 1).
const ACCEPTANCE_FALLBACK: f64 = 0.4;
/// The step's change after one sweep is at most this factor either way.
const STEP_GAIN_MAX: f64 = 1.5;

/// How a shake runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShakeParams {
    /// Sweeps: each particle is offered one move per sweep.
    pub sweeps: u32,
    /// The first step, relative to each particle's radius, in `[STEP_MIN, STEP_MAX]`.
    pub step: f64,
    /// The share of accepted moves the step adapts towards, in (0, 1).
    pub acceptance: f64,
    /// The share of the drift field each move adds (0: random moves only).
    pub drift: f64,
    /// Sweeps between two solves of the drift field (>= 1).
    pub drift_every: u32,
    /// The drift grid's cell side, in mean radii.
    pub drift_cell: f64,
}

impl Default for ShakeParams {
    fn default() -> Self {
        ShakeParams {
            sweeps: 300,
            step: 0.05,
            acceptance: ACCEPTANCE_FALLBACK,
            drift: 0.1,
            drift_every: 10,
            drift_cell: 3.0,
        }
    }
}

/// What a shake did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShakeStats {
    /// Sweeps run (fewer than asked when cancelled).
    pub sweeps: u32,
    /// Moves offered and kept.
    pub moves: u64,
    pub accepted: u64,
    /// Verlet list builds.
    pub rebuilds: u32,
    /// Drift field solves.
    pub drift_solves: u32,
    /// Wall distances measured exactly for a move.
    pub wall_checks: u64,
    /// The step at the end, relative to the radius.
    pub step: f64,
    /// Root mean square displacement of the particles from where they started.
    pub rms_displacement: f64,
}

/// The neighbour list with the positions and wall clearances it was built from; `img[k]`
/// is the whole periods (per axis) that bring the `k`-th neighbour of the list to its image
/// nearest the particle of its row (none in open space), which holds until the next
/// build (no particle moves by half a cell meanwhile).
pub(crate) struct Verlet<const D: usize> {
    list: NeighborList,
    start: Vec<u32>,
    img: Vec<[i8; D]>,
    len: [f64; D],
    pub(crate) built: Vec<[f64; D]>,
    pub(crate) clearance: Vec<f64>,
    pub(crate) half_skin: f64,
}

impl<const D: usize> Verlet<D> {
    pub(crate) fn build<F: Field<D>>(x: &mut [[f64; D]], radii: &[f64], field: &F, half_skin: f64) -> Self {
        let cell = field.periodicity();
        cell.wrap_all(x);
        let list = NeighborList::build_in(x, radii, 2.0 * half_skin, &cell);
        let clearance = x.par_iter().zip(radii).map(|(p, r)| field.exact_distance(p) - r).collect();
        let len = cell.lengths();
        let mut start = Vec::with_capacity(x.len() + 1);
        let mut img = Vec::with_capacity(if cell.is_periodic() { list.len() } else { 0 });
        start.push(0);
        for (i, xi) in x.iter().enumerate() {
            let row = list.neighbors(i);
            if cell.is_periodic() {
                for &j in row {
                    let xj = &x[j as usize];
                    let d = cell.delta(xi, xj);
                    img.push(std::array::from_fn(|a| ((xi[a] - d[a] - xj[a]) / len[a]).round() as i8));
                }
            }
            start.push(start[i] + row.len() as u32);
        }
        Verlet { list, start, img, len, built: x.to_vec(), clearance, half_skin }
    }

    /// The neighbours of `i`, and in a periodic cell the periods to their images.
    #[inline]
    pub(crate) fn row(&self, i: usize) -> (&[u32], Option<&[[i8; D]]>) {
        let (a, b) = (self.start[i] as usize, self.start[i + 1] as usize);
        (self.list.neighbors(i), (!self.img.is_empty()).then(|| &self.img[a..b]))
    }
}

/// Shake the particles `centers` (radii `radii`, every one inside `field` and apart from
/// the others, or else never made worse) for `params.sweeps` sweeps; `centers` are moved in
/// place. Stops after the sweep in which `progress` asks to cancel.
pub fn shake<const D: usize, F: Field<D>>(
    centers: &mut [[f64; D]],
    radii: &[f64],
    field: &F,
    params: &ShakeParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> ShakeStats {
    let n = centers.len();
    let mut stats = ShakeStats { step: params.step.clamp(STEP_MIN, STEP_MAX), ..ShakeStats::default() };
    if n == 0 || params.sweeps == 0 {
        return stats;
    }
    let cell = field.periodicity();
    let lip = field.lipschitz().max(1.0);
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let r_mean = radii.iter().sum::<f64>() / n as f64;
    let reach = ((D as f64).sqrt() + DRIFT_STEP_SHARE) * r_max;
    let start = centers.to_vec();
    let mut step = stats.step;
    let aim = if params.acceptance > 0.0 && params.acceptance < 1.0 { params.acceptance } else { ACCEPTANCE_FALLBACK };
    let mut pushes = vec![[0.0; D]; n];
    let mut grid = (params.drift > 0.0).then(|| Drift::grid(field, params.drift_cell * r_mean));
    let mut v = Verlet::build(centers, radii, field, SKIN_MOVES * step * reach);
    stats.rebuilds = 1;
    for sweep in 0..params.sweeps {
        if progress.cancelled() {
            break;
        }
        if let Some(g) = grid.as_mut().filter(|_| sweep % params.drift_every.max(1) == 0) {
            drift_pushes(g, centers, radii, params, &cell, &mut pushes);
            stats.drift_solves += 1;
        }
        let mut kept = 0u64;
        for i in 0..n {
            let h = step * radii[i];
            let p = &pushes[i];
            let (pl, cap) = (dot(p, p).sqrt(), DRIFT_STEP_SHARE * h);
            let k = if pl > cap { cap / pl } else { 1.0 };
            let dx: [f64; D] = std::array::from_fn(|a| k * p[a] + h * (2.0 * rng.random::<f64>() - 1.0));
            let mut q: [f64; D] = std::array::from_fn(|a| centers[i][a] + dx[a]);
            if distance(&q, &v.built[i]) > v.half_skin {
                // (the rebuild wraps the positions: the move is made again from where `i` is now)
                v = Verlet::build(centers, radii, field, SKIN_MOVES * step * reach);
                stats.rebuilds += 1;
                q = std::array::from_fn(|a| centers[i][a] + dx[a]);
            }
            let moved = distance(&q, &v.built[i]);
            // (a move longer than the skin would miss pairs the list does not hold)
            if moved <= v.half_skin && try_move(centers, radii, field, &v, i, q, moved * lip, &mut stats) {
                kept += 1;
            }
        }
        stats.moves += n as u64;
        stats.accepted += kept;
        stats.sweeps = sweep + 1;
        let rate = kept as f64 / n as f64;
        let gain = (rate / aim).clamp(1.0 / STEP_GAIN_MAX, STEP_GAIN_MAX);
        step = (step * gain).clamp(STEP_MIN, STEP_MAX);
        progress.update("shake", u64::from(sweep + 1), u64::from(params.sweeps));
    }
    cell.wrap_all(centers);
    stats.step = step;
    let sq: f64 = centers
        .iter()
        .zip(&start)
        .map(|(p, s)| {
            let d = cell.delta(p, s);
            dot(&d, &d)
        })
        .sum();
    stats.rms_displacement = (sq / n as f64).sqrt();
    stats
}

/// Each particle's drift: `params.drift` times the field that evens out the density.
fn drift_pushes<const D: usize>(
    grid: &mut Drift<D>,
    centers: &[[f64; D]],
    radii: &[f64],
    params: &ShakeParams,
    cell: &Periodicity<D>,
    pushes: &mut [[f64; D]],
) {
    grid.solve(centers, radii, cell);
    let mut scratch = Vec::new();
    for (p, d) in centers.iter().zip(pushes.iter_mut()) {
        let u = grid.at(p, cell, &mut scratch);
        *d = std::array::from_fn(|a| params.drift * u[a]);
    }
}

/// `|a - b|`, plain (positions are not wrapped between the list's builds).
#[inline]
pub(crate) fn distance<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let d = sub(a, b);
    dot(&d, &d).sqrt()
}

/// Move particle `i` to `q` if that overlaps nothing newly (or more) and crosses no wall
/// newly (or further); `moved` bounds how far the wall may have come since the list's
/// build (the displacement times the field's Lipschitz bound).
#[allow(clippy::too_many_arguments)]
fn try_move<const D: usize, F: Field<D>>(
    centers: &mut [[f64; D]],
    radii: &[f64],
    field: &F,
    v: &Verlet<D>,
    i: usize,
    q: [f64; D],
    moved: f64,
    stats: &mut ShakeStats,
) -> bool {
    let ri = radii[i];
    if v.clearance[i] - moved < 0.0 {
        stats.wall_checks += 1;
        let c = field.exact_distance(&q) - ri;
        if c < 0.0 && c < field.exact_distance(&centers[i]) - ri {
            return false;
        }
    }
    let (ids, img) = v.row(i);
    for (k, &j) in ids.iter().enumerate() {
        let j = j as usize;
        let s = ri + radii[j];
        let xj: [f64; D] = match img {
            Some(o) => std::array::from_fn(|a| centers[j][a] + f64::from(o[k][a]) * v.len[a]),
            None => centers[j],
        };
        let d = sub(&q, &xj);
        let d2 = dot(&d, &d);
        if d2 < s * s {
            let d0 = sub(&centers[i], &xj);
            if d2 < dot(&d0, &d0) {
                return false;
            }
        }
    }
    centers[i] = q;
    true
}
