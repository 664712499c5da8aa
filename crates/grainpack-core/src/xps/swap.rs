//! Radius swaps at jamming: two spheres exchange their radii where that lowers the
//! packing's overlap energy. The radii as a multiset do not change, so the size
//! distribution is kept exactly, while a compressed sphere gives its place to a smaller
//! one and takes a cage that had room for it.
//!
//! This is the zero-temperature form of the swap move of polydisperse glass simulations
//! (Grigera and Parisi, *Phys. Rev. E* 63, 045102, 2001; Ninarello, Berthier and Coslovich,
//! *Phys. Rev. X* 7, 021039, 2017), where exchanging diameters lets a packing reach
//! densities that moving the particles alone does not. Here it runs between relaxations of
//! a jammed stage, before any sphere is removed.
//!
//! Energy: `Σ (δ / (r_i + r_j))²` over overlapping pairs plus `(δ_w / 2 r)²` for a sphere
//! across the wall by `δ_w` (the relative overlaps the jamming tests use). A pair's own
//! overlap depends on `r_i + r_j` only, which a swap keeps, so the change of a swap is the
//! change of the two spheres' energies against everything else.

use crate::field::Field;
use crate::spatial::sphere_index::{GrowingGrid, SphereIndex};
use crate::spatial::Periodicity;
use crate::Rng;
use rand::{Rng as _, SeedableRng};
use rayon::prelude::*;

/// Random partners tried for each compressed sphere, the default of `method.swap_tries`.
pub const SWAP_TRIES: u32 = 16;

/// What one sweep did.
#[derive(Debug, Clone, Copy, Default)]
pub struct SwapStats {
    /// Spheres with some overlap when the sweep began.
    pub compressed: u32,
    /// Swaps made.
    pub swapped: u32,
}

/// The spheres around fixed centres, with radii that may be exchanged.
struct Neighbourhood<'a, const D: usize> {
    centers: &'a [[f64; D]],
    /// The spheres at their radii when the sweep began (its classes bound those radii).
    index: SphereIndex<D>,
    /// Spheres that have grown since (the index would miss them) ...
    grown: Vec<bool>,
    /// ... kept in a grid of their own (none while the proposals are made).
    grown_grid: GrowingGrid<D>,
    any_grown: bool,
    r_max: f64,
    /// Signed distance of each centre to the wall (positive inside).
    wall: Vec<f64>,
    /// How space wraps (pairs by the minimum image in a periodic cell).
    cell: Periodicity<D>,
}

/// A sphere's contacts: `(k, r_k, distance)` of each sphere it overlaps.
type Contacts = Vec<(usize, f64, f64)>;

/// Contacts kept per sphere for the partners' bound ([`growth_lower`]).
const TIGHT: usize = 3;

/// A sphere's [`TIGHT`] deepest contacts `(k, r_k, distance)`, the deepest first (by
/// `distance - r_k`, how far its surface may reach); `k == usize::MAX` where it has fewer.
type Tightest = [(usize, f64, f64); TIGHT];

/// The deepest [`TIGHT`] of a sphere's contacts.
fn tightest(contacts: &Contacts) -> Tightest {
    let mut t = [(usize::MAX, 0.0, f64::INFINITY); TIGHT];
    for &(k, rk, d) in contacts {
        // insertion into the short sorted array (ties keep the earlier contact first)
        let reach = d - rk;
        if let Some(at) = t.iter().position(|&(_, r, dt)| reach < dt - r) {
            t[at..].rotate_right(1);
            t[at] = (k, rk, d);
        }
    }
    t
}

/// Relative overlap energy `(δ / s)²` of a pair at radius sum `s` and distance `d`.
#[inline]
fn pair_energy(s: f64, d: f64) -> f64 {
    if d < s {
        ((s - d) / s).powi(2)
    } else {
        0.0
    }
}

/// Share by which [`growth_lower`] is deflated, so that the rounding of the exact sums can
/// never put the bound above them.
const BOUND_SLACK: f64 = 1e-9;

/// A lower bound on how much the energy of a sphere with deepest contacts `tight` rises
/// when it grows from radius `from` to `to` against every sphere but `skip`: the rise
/// against those contacts alone (every pair's energy grows with the radius, so the others
/// only add to it).
#[inline]
fn growth_lower(tight: &Tightest, skip: usize, from: f64, to: f64) -> f64 {
    let mut rise = 0.0;
    for &(k, rk, d) in tight {
        if k != skip && k != usize::MAX {
            rise += pair_energy(to + rk, d) - pair_energy(from + rk, d);
        }
    }
    rise * (1.0 - BOUND_SLACK)
}

impl<const D: usize> Neighbourhood<'_, D> {
    /// The spheres but `i` and `skip` that overlap sphere `i` at radius `r`, with the
    /// current `radii` (spheres grown since the sweep began included), into `out`.
    fn contacts(&self, radii: &[f64], i: usize, skip: usize, r: f64, out: &mut Contacts) {
        out.clear();
        let c = &self.centers[i];
        let mut offer = |k: usize, ck: &[f64; D]| {
            let d = self.cell.distance(c, ck);
            if d < r + radii[k] {
                out.push((k, radii[k], d));
            }
        };
        // the index holds the radii the sweep began with; the grown spheres, the grid
        self.index.for_each_candidate(c, r, |it| {
            let k = it.id as usize;
            if k != i && k != skip && !self.grown[k] {
                offer(k, &it.c);
            }
            true
        });
        if !self.any_grown {
            return;
        }
        self.grown_grid.for_each_near(c, r + self.r_max, |k| {
            let k = k as usize;
            if k != i && k != skip {
                offer(k, &self.centers[k]);
            }
            true
        });
    }

    /// Energy of sphere `i` at radius `r` (at most the radius `around` was gathered at)
    /// against the spheres of `around` but `skip`, and the wall.
    fn energy_of(&self, around: &[(usize, f64, f64)], i: usize, skip: usize, r: f64) -> f64 {
        let mut e = 0.0;
        for &(k, rk, d) in around {
            if k != skip {
                e += pair_energy(r + rk, d);
            }
        }
        e + self.wall_energy(i, r)
    }

    /// Energy of sphere `i` at radius `r` against the wall.
    #[inline]
    fn wall_energy(&self, i: usize, r: f64) -> f64 {
        if self.wall[i] < r {
            ((r - self.wall[i]) / (2.0 * r)).powi(2)
        } else {
            0.0
        }
    }

    /// Energy of sphere `i` at radius `a` and at radius `b` against every sphere but `i`
    /// and `skip` (with the current `radii`; `buf` is scratch).
    fn energies(&self, radii: &[f64], i: usize, skip: usize, a: f64, b: f64, buf: &mut Contacts) -> (f64, f64) {
        self.contacts(radii, i, skip, a.max(b), buf);
        (self.energy_of(buf, i, usize::MAX, a), self.energy_of(buf, i, usize::MAX, b))
    }
}

/// One sweep of swaps over `radii` (spheres at `centers` in `field`): each sphere that
/// overlapped something when the sweep began draws `tries` partners uniformly from all
/// spheres (a partner not smaller than it is skipped: the compressed sphere has to get
/// smaller) and proposes the exchange that lowers the energy most, if any does. Centres do
/// not move.
///
/// The proposals are evaluated in parallel against the radii the sweep began with, each
/// sphere from its own stream of one generator drawn from `rng` (so the proposals do not
/// depend on the thread count). They are then taken in order, the most compressed sphere
/// first, each re-evaluated against the radii as the swaps before it left them and made
/// only if it still lowers the energy. A partner already swapped is no longer smaller, so
/// it is skipped. (A sequential sweep that tried every partner against the current radii
/// spent much of an inflation in its energy sums.)
pub fn swap_sweep<const D: usize, F: Field<D>>(
    centers: &[[f64; D]],
    radii: &mut [f64],
    field: &F,
    tries: u32,
    rng: &mut Rng,
) -> SwapStats {
    sweep(centers, radii, field, tries, rng, true)
}

/// [`swap_sweep`], with or without the contact bound on the partners (the same swaps
/// either way: the bound only skips exact evaluations that could not win).
pub(super) fn sweep<const D: usize, F: Field<D>>(
    centers: &[[f64; D]],
    radii: &mut [f64],
    field: &F,
    tries: u32,
    rng: &mut Rng,
    prune: bool,
) -> SwapStats {
    let n = centers.len();
    let mut stats = SwapStats::default();
    if n < 2 {
        return stats;
    }
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let cell = field.periodicity();
    let mut hood = Neighbourhood {
        centers,
        index: SphereIndex::<D>::around_in(centers, radii, &cell, r_max),
        grown: vec![false; n],
        grown_grid: GrowingGrid::new_in(2.0 * r_max, &cell),
        any_grown: false,
        cell,
        r_max,
        wall: centers.par_iter().map(|c| field.sdf(c).0).collect(),
    };
    // each sphere's energy, and its tightest contacts (for the partners' bounds below)
    let (start, tight): (Vec<f64>, Vec<Tightest>) = (0..n)
        .into_par_iter()
        .map_init(Vec::new, |buf, i| {
            hood.contacts(radii, i, usize::MAX, radii[i], buf);
            (hood.energy_of(buf, i, usize::MAX, radii[i]), tightest(buf))
        })
        .unzip();
    let mut compressed: Vec<u32> = (0..n).filter(|&i| start[i] > 0.0).map(|i| i as u32).collect();
    compressed.sort_by(|&a, &b| start[b as usize].total_cmp(&start[a as usize]).then(a.cmp(&b)));
    stats.compressed = compressed.len() as u32;
    let key: <Rng as SeedableRng>::Seed = rng.random();
    let frozen: &[f64] = radii;
    let proposals: Vec<Option<usize>> = compressed
        .par_iter()
        .map_init(
            || (Vec::new(), Vec::new(), Vec::new()),
            |(around, buf, bounds), &i| {
                let i = i as usize;
                let mut own = Rng::from_seed(key);
                own.set_stream(i as u64);
                let ri = frozen[i];
                // i's overlaps at ri (a partner's smaller radius overlaps a subset of them)
                hood.contacts(frozen, i, usize::MAX, ri, around);
                // each partner's change of energy is at least i's own change plus j's
                // against the wall and against its tightest contacts (j's overlaps only
                // grow with its radius): the partners by that bound, the most promising
                // first, and the exact change only while the bound could beat the best so far
                bounds.clear();
                for draw in 0..tries {
                    let j = own.random_range(0..n);
                    let rj = frozen[j];
                    if rj >= ri || j == i {
                        continue;
                    }
                    let ei_old = hood.energy_of(around, i, j, ri);
                    let ei_new = hood.energy_of(around, i, j, rj);
                    let lower = (ei_new - ei_old)
                        + (hood.wall_energy(j, ri) - hood.wall_energy(j, rj))
                        + if prune { growth_lower(&tight[j], i, rj, ri) } else { 0.0 };
                    bounds.push((lower, draw, j, ei_new - ei_old));
                }
                bounds.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                // (the best: the lowest change, of equal ones the earliest drawn)
                let mut best: Option<(f64, u32, usize)> = None;
                for &(lower, draw, j, di) in bounds.iter() {
                    if best.map_or(lower >= 0.0, |b| lower > b.0) {
                        break;
                    }
                    let (ej_old, ej_new) = hood.energies(frozen, j, i, frozen[j], ri, buf);
                    let delta = di + (ej_new - ej_old);
                    let better = match best {
                        None => delta < 0.0,
                        Some((bd, bdraw, _)) => delta < bd || (delta == bd && draw < bdraw),
                    };
                    if better {
                        best = Some((delta, draw, j));
                    }
                }
                best.map(|b| b.2)
            },
        )
        .collect();
    let mut buf = Vec::new();
    for (&i, j) in compressed.iter().zip(proposals) {
        let (i, Some(j)) = (i as usize, j) else { continue };
        let (ri, rj) = (radii[i], radii[j]);
        if rj >= ri {
            continue;
        }
        let (ei_old, ei_new) = hood.energies(radii, i, j, ri, rj, &mut buf);
        let (ej_old, ej_new) = hood.energies(radii, j, i, rj, ri, &mut buf);
        if (ei_new + ej_new) - (ei_old + ej_old) < 0.0 {
            radii.swap(i, j);
            // j took i's larger radius
            if !hood.grown[j] {
                hood.grown[j] = true;
                hood.grown_grid.insert(j as u32, &centers[j]);
                hood.any_grown = true;
            }
            stats.swapped += 1;
        }
    }
    stats
}
