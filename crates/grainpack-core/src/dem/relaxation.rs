//! The state of a relaxation and its driver: one step (forces, the integrator, walls,
//! the Verlet list's adaptive skin) and a run (steps until the overlaps are resolved, the
//! relaxation stalls or the caller cancels, then a tail of exact-wall steps).

use super::fire;
use super::neighbors::NeighborList;
use super::params::{DemParams, Integrator};
use super::stats::RelaxStats;
use super::walls::{WallLists, WALL_KEEP_REL, WALL_MARGIN_REL};
use crate::field::Field;
use crate::geometry::PieceHint;
use crate::progress::Progress;
use crate::spatial::Periodicity;
use crate::vector::{axpy, dot, norm, sub};
use rayon::prelude::*;

/// How many particles ahead a step's loops ask the caches for what they will read at
/// random (the neighbours' positions, the wall's nearest triangle): the loads a list
/// entry waits for were most of the force loop's time.
pub(super) const PREFETCH_AHEAD: usize = 8;
/// Fraction of the critical time step `sqrt(m/k)` used.
pub const DT_FACTOR: f64 = 0.2;
/// Verlet skin relative to the smallest radius: the first list's, and the smallest the skin adapts to.
pub const SKIN_REL: f64 = 0.6;
/// Largest Verlet skin relative to the smallest radius (a wall list serves half the skin).
pub const SKIN_MAX_REL: f64 = 2.0;
/// Factor of a change of the skin.
pub(crate) const SKIN_FACTOR: f64 = 1.5;
/// The skin grows after a list that lasted fewer steps than this...
pub(crate) const SKIN_GROW_BELOW: u32 = 20;
/// ...and shrinks after one that lasted more than this.
pub(crate) const SKIN_SHRINK_ABOVE: u32 = 60;
/// Steps with exact walls at the end of every relaxation.
pub const EXACT_TAIL_STEPS: u32 = 20;
/// Steps between two checks of the stopping criterion.
pub const CHECK_EVERY: u32 = 10;
/// Particles per chunk of the per-step sums (fixed: the sums do not depend on the threads).
pub(crate) const SUM_CHUNK: usize = 1024;
/// A relaxation with the stall stop ends when its largest overlap has not fallen by this
/// share over `stall_steps` steps.
pub const STALL_GAIN: f64 = 0.02;

/// How one step turns forces into velocities (the integrator, with FIRE's state for the
/// step).
#[derive(Clone, Copy)]
pub(super) enum Kick {
    Paper,
    Fire { restart: bool, dt: f64, alpha: f64, mix: f64 },
}

/// The state of a relaxation.
pub struct Relaxation<'a, const D: usize, F: Field<D>> {
    pub x: Vec<[f64; D]>,
    pub v: Vec<[f64; D]>,
    pub(super) radii: &'a [f64],
    pub(super) mass: Vec<f64>,
    pub(super) stiff: Vec<f64>,
    pub(super) field: &'a F,
    /// How space wraps (the field's): pairs by the minimum image in a periodic cell.
    pub(super) cell: Periodicity<D>,
    pub(super) params: DemParams,
    pub(super) dt: f64,
    pub(super) list: NeighborList,
    pub(super) x_at_build: Vec<[f64; D]>,
    pub(super) skin: f64,
    /// The bounds of the skin ([`SKIN_REL`], [`SKIN_MAX_REL`] times the smallest radius).
    pub(super) skin_range: (f64, f64),
    /// Steps since the neighbour list was built.
    pub(super) list_age: u32,
    pub(super) rebuilds: u32,
    pub(super) wall_margin: f64,
    /// Whether this step asks the container for exact distances near the wall.
    pub(super) exact_walls: bool,
    /// Per particle: farther from the wall than it can move before the next neighbour
    /// list (so its wall test is skipped until then).
    pub(super) wall_clear: Vec<bool>,
    /// Per particle: a lower bound on its clearance (distance to the wall less its radius)
    /// where it was last measured, `clear_at` (see [`Relaxation::refresh_walls`]).
    pub(super) clearance: Vec<f64>,
    pub(super) clear_at: Vec<[f64; D]>,
    /// The wall lists (a Verlet list against the boundary's pieces, meshes only).
    pub(super) walls: WallLists<D>,
    /// Per particle: what the last search of its wall list learnt.
    pub(super) wall_hints: Vec<PieceHint<D>>,
    /// Wall lists kept through the rebuilds so far (summed over the rebuilds).
    pub(super) walls_kept: u64,
    /// How far (a multiple of the skin) a particle may be from where its wall list was
    /// gathered and keep it through a rebuild ([`WALL_KEEP_REL`]).
    pub(super) wall_keep: f64,
    /// FIRE state: time step, mixing factor, steps since the power was last negative.
    pub(super) fire_dt: f64,
    pub(super) fire_alpha: f64,
    pub(super) fire_positive: u32,
    /// FIRE steps still to come that do not cut the time step on a restart
    /// ([`Relaxation::warm_start`]).
    pub(super) fire_hold: u32,
    /// The step's forces and whether each particle touches another (kept between steps
    /// to save the allocation).
    pub(super) forces: Vec<([f64; D], bool)>,
    /// Per particle: held in place (an obstacle to the others that never moves; see
    /// [`Relaxation::holding`]).
    pub(super) held: Vec<bool>,
    /// FIRE's sums of forces already gathered (into `forces`) at the current positions,
    /// for the next step ([`Relaxation::run_with_tail`]'s checks gather them early).
    pub(super) gathered: Option<[f64; 4]>,
    /// Whether a run measures the energy at its start and end ([`Relaxation::measure_energy`]).
    pub(super) energy: bool,
}

impl<'a, const D: usize, F: Field<D>> Relaxation<'a, D, F> {
    /// Start a relaxation of spheres `x` with `radii` in `field`, at rest.
    pub fn new(x: Vec<[f64; D]>, radii: &'a [f64], field: &'a F, params: DemParams) -> Self {
        let n = x.len();
        Self::holding(x, radii, field, params, vec![false; n])
    }

    /// [`Relaxation::new`] with the particles marked in `held` held in place: they push the
    /// others (which feel their contacts as usual) but never move, feel no force, take no
    /// part in FIRE's sums and are left out of the overlap checks among themselves (a
    /// relaxation of a region of a packing inside a shell of its frozen neighbours).
    ///
    /// # Panics
    ///
    /// If `held` does not have one flag per particle.
    pub fn holding(x: Vec<[f64; D]>, radii: &'a [f64], field: &'a F, params: DemParams, held: Vec<bool>) -> Self {
        assert_eq!(held.len(), x.len(), "one held flag per particle");
        let r_min = radii.iter().copied().fold(f64::INFINITY, f64::min);
        let stiff: Vec<f64> = radii.iter().map(|r| params.stiffness * r.powi(D as i32 - 2)).collect();
        // (no spheres: every length is 0)
        let r_ref = if r_min.is_finite() { r_min } else { 0.0 };
        let mass: Vec<f64> = stiff.iter().map(|k| k * r_ref * r_ref / params.stiffness).collect();
        let dt = DT_FACTOR * r_ref / params.stiffness.sqrt();
        let skin = SKIN_REL * r_ref;
        let cell = field.periodicity();
        let mut x = x;
        cell.wrap_all(&mut x);
        let list = NeighborList::build_in(&x, radii, skin, &cell);
        let n = x.len();
        let wall_margin = WALL_MARGIN_REL * r_ref;
        let mut r = Relaxation {
            wall_clear: vec![false; n],
            clearance: vec![f64::NEG_INFINITY; n],
            clear_at: x.clone(),
            walls: WallLists::default(),
            wall_hints: vec![PieceHint::default(); n],
            walls_kept: 0,
            wall_keep: WALL_KEEP_REL,
            fire_dt: dt,
            fire_alpha: fire::ALPHA_START,
            fire_positive: 0,
            fire_hold: 0,
            forces: Vec::new(),
            held,
            gathered: None,
            energy: true,
            x_at_build: x.clone(),
            x,
            v: vec![[0.0; D]; n],
            radii,
            mass,
            stiff,
            field,
            cell,
            params,
            dt,
            list,
            skin,
            skin_range: (skin, SKIN_MAX_REL * r_ref),
            list_age: 0,
            rebuilds: 1,
            wall_margin,
            exact_walls: true,
        };
        r.refresh_walls();
        r
    }

    /// Whether a run measures the energy at its start and end (on by default; off, the
    /// stats' energies are NaN and a run saves two passes over the lists).
    pub fn measure_energy(&mut self, on: bool) {
        self.energy = on;
    }

    /// Time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Neighbour lists built so far (the first one included).
    pub fn rebuilds(&self) -> u32 {
        self.rebuilds
    }

    /// The Verlet skin of the current neighbour list (it adapts, see [`SKIN_MAX_REL`]).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Kinetic plus elastic energy (`Σ ½ m v² + Σ_pairs ½ k_n δ²`).
    pub fn energy(&self) -> f64 {
        let kin: f64 = self.v.iter().zip(&self.mass).map(|(v, m)| 0.5 * m * dot(v, v)).sum();
        let el: f64 = (0..self.x.len())
            .into_par_iter()
            .map(|i| {
                let mut e = 0.0;
                for &j in self.list.neighbors(i) {
                    let j = j as usize;
                    if j <= i {
                        continue;
                    }
                    let d = self.cell.distance(&self.x[j], &self.x[i]);
                    let pen = self.radii[i] + self.radii[j] - d;
                    if pen > 0.0 {
                        e += 0.5 * self.pair_k(i, j) * pen * pen;
                    }
                }
                e
            })
            .sum();
        kin + el
    }

    #[inline]
    fn pair_k(&self, i: usize, j: usize) -> f64 {
        let (a, b) = (self.stiff[i], self.stiff[j]);
        2.0 * a * b / (a + b)
    }

    /// Largest relative overlap `δ / (r_i + r_j)` over all pairs.
    pub fn max_overlap(&self) -> f64 {
        (0..self.x.len()).into_par_iter().map(|i| self.overlaps_of::<false>(i).0).reduce(|| 0.0, f64::max)
    }

    /// Particle `i`'s share of [`Relaxation::max_overlap`] (the largest relative overlap
    /// over its list, from 0, pairs of two held particles left out) and, with `SUM`, of
    /// [`Relaxation::mean_overlap`] (the sum of its relative overlaps with the later
    /// particles; 0 without `SUM`).
    #[inline]
    fn overlaps_of<const SUM: bool>(&self, i: usize) -> (f64, f64) {
        let (mut most, mut sum) = (0.0f64, 0.0);
        let held = self.held[i];
        for &j in self.list.neighbors(i) {
            let j = j as usize;
            let pair_held = held && self.held[j];
            if pair_held && !(SUM && j > i) {
                continue;
            }
            let s = self.radii[i] + self.radii[j];
            let dij = self.cell.delta(&self.x[j], &self.x[i]);
            // (no branch on touching: a pair apart has a negative overlap, which the
            // maximum, from 0, ignores)
            let rel = (s - dot(&dij, &dij).sqrt()) / s;
            if !pair_held {
                most = most.max(rel);
            }
            if SUM && j > i {
                // (the distance as `NeighborList::mean_overlap_in` measures it, to the bit)
                sum += rel.max(0.0);
            }
        }
        (most, sum)
    }

    /// Mean relative overlap per particle, `Σ_pairs δ / (r_i + r_j) / n`.
    pub fn mean_overlap(&self) -> f64 {
        self.list.mean_overlap_in(&self.x, self.radii, &self.cell)
    }

    /// [`Relaxation::max_overlap`] and [`Relaxation::mean_overlap`] in one pass over the
    /// lists (the same figures, to the bit).
    pub fn overlaps(&self) -> (f64, f64) {
        if self.x.is_empty() {
            return (0.0, 0.0);
        }
        let rows: Vec<(f64, f64)> = (0..self.x.len()).into_par_iter().map(|i| self.overlaps_of::<true>(i)).collect();
        let most = rows.iter().fold(0.0f64, |m, r| m.max(r.0));
        // (summed in order, as `mean_overlap` sums)
        (most, rows.iter().map(|r| r.1).sum::<f64>() / self.x.len() as f64)
    }

    /// One step: forces (Eq. 7), damped accelerations (Eq. 8), advance, boundary (Eq. 9).
    pub fn step(&mut self) {
        // the fast field (exact near mesh surfaces, where its corner triangles are the
        // closest ones); the exact search only in the tail of a run
        self.exact_walls = false;
        self.step_inner();
    }

    /// One step with exact wall distances.
    pub fn step_exact(&mut self) {
        self.exact_walls = true;
        self.step_inner();
    }

    fn step_inner(&mut self) {
        let sums = match self.gathered.take() {
            Some(sums) => sums,
            None => self.gather(),
        };
        let kick = match self.params.integrator {
            Integrator::Paper => Kick::Paper,
            Integrator::Fire => {
                let (restart, dt, alpha, mix) = self.fire_control(sums);
                Kick::Fire { restart, dt, alpha, mix }
            }
        };
        let (mut xs, mut vs) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
        let mut hints = std::mem::take(&mut self.wall_hints);
        let this = &*self;
        // advance, walls (Eq. 9), and the two largest moves since the Verlet list
        let (m1, m2) = xs
            .par_iter_mut()
            .zip(vs.par_iter_mut())
            .zip(hints.par_iter_mut())
            .enumerate()
            .map(|(i, ((x, v), hint))| {
                this.walls.prefetch(this.field, i + PREFETCH_AHEAD);
                if this.held[i] {
                    return (0.0, 0.0);
                }
                let (mut xn, mut vn) = this.advance(kick, i, x, v);
                this.wall(i, &mut xn, &mut vn, hint);
                (*x, *v) = (xn, vn);
                (norm(&sub(&xn, &this.x_at_build[i])), 0.0)
            })
            .reduce(|| (0.0, 0.0), top_two);
        (self.x, self.v, self.wall_hints) = (xs, vs, hints);
        // a pair the list lacks was a skin beyond contact and has closed by at most the sum
        // of its two moves (rather than twice the largest move: the fastest sphere alone,
        // often one just inserted, no longer forces a rebuild for all; those past half the
        // skin leave the wall shortcuts, which assume it, for the general query)
        let moved = m1 + m2 > self.skin;
        self.list_age += 1;
        if moved {
            // the skin for the next list, from how long this one lasted (a step count: the
            // same whatever the threads)
            let (lo, hi) = self.skin_range;
            let skin = if self.list_age < SKIN_GROW_BELOW {
                (self.skin * SKIN_FACTOR).min(hi)
            } else if self.list_age > SKIN_SHRINK_ABOVE {
                (self.skin / SKIN_FACTOR).max(lo)
            } else {
                self.skin
            };
            if skin != self.skin {
                // a wall list serves half the skin it was gathered with: none is kept
                self.skin = skin;
                self.walls = WallLists::default();
            }
            self.list_age = 0;
            // (in a periodic cell the positions go back inside it with each list: the
            // moves since are measured from there)
            self.cell.wrap_all(&mut self.x);
            self.list = NeighborList::build_in(&self.x, self.radii, self.skin, &self.cell);
            self.x_at_build.clone_from(&self.x);
            self.refresh_walls();
            self.rebuilds += 1;
        }
    }

    /// Particle `i`'s new position and velocity (before the walls) from its force, at
    /// position `x` with velocity `v`.
    #[inline]
    fn advance(&self, kick: Kick, i: usize, x: &[f64; D], v: &[f64; D]) -> ([f64; D], [f64; D]) {
        let (f, touching) = &self.forces[i];
        let a: [f64; D] = std::array::from_fn(|k| f[k] / self.mass[i]);
        // no free flight: a particle that touches nothing stops (keeps the holes)
        let keeps = *touching || !self.params.stop_free;
        match kick {
            Kick::Paper => {
                // Eq. 8
                let (dt, lambda) = (self.dt, self.params.damping);
                let mut v = if keeps { *v } else { [0.0; D] };
                for k in 0..D {
                    let s = a[k] * (v[k] + 0.5 * a[k] * dt);
                    let damped = a[k] * (1.0 - lambda * s.signum() * (s != 0.0) as i32 as f64);
                    v[k] += damped * dt;
                }
                (axpy(x, dt, &v), v)
            }
            Kick::Fire { restart, dt, alpha, mix } => {
                let v0 = if restart || !keeps { [0.0; D] } else { *v };
                let kicked = axpy(&v0, dt, &a);
                let vn: [f64; D] = std::array::from_fn(|k| (1.0 - alpha) * kicked[k] + mix * a[k]);
                // FIRE 2.0: on a restart, half a step back along the old velocity
                let x0 = if restart { axpy(x, -0.5 * dt, v) } else { *x };
                (axpy(&x0, dt, &vn), vn)
            }
        }
    }

    /// Run up to `params.steps` steps, stopping early when overlaps are resolved or when
    /// `progress` asks to stop (the state is consistent after every step), then
    /// [`EXACT_TAIL_STEPS`] steps with exact walls.
    pub fn run(&mut self, progress: &dyn Progress) -> RelaxStats {
        self.run_with_tail(progress, EXACT_TAIL_STEPS, true)
    }

    /// [`Relaxation::run`] ending with `tail` steps with exact walls (0: none, for a
    /// relaxation that another one follows).
    /// With `stall_stop`, it also stops once the largest overlap stops falling
    /// (`params.stall_steps`).
    pub fn run_with_tail(&mut self, progress: &dyn Progress, tail: u32, stall_stop: bool) -> RelaxStats {
        let mut st = RelaxStats { dt: self.dt, ..Default::default() };
        // (the largest overlap from the first step's gathering of forces)
        let (sums, start) = self.gather_with::<true>();
        self.gathered = Some(sums);
        st.max_overlap_start = start;
        st.energy_start = if self.energy { self.energy() } else { f64::NAN };
        let mut steps = 0;
        if st.max_overlap_start > self.params.stop_overlap {
            // the best largest overlap so far, and when it last improved by STALL_GAIN
            let (mut best, mut best_at) = (st.max_overlap_start, 0);
            while steps < self.params.steps {
                self.step();
                steps += 1;
                if steps % CHECK_EVERY == 0 {
                    // the largest overlap from the next step's gathering of forces (the
                    // same figure as `max_overlap`, without a pass of its own)
                    let (sums, m) = self.gather_with::<true>();
                    self.gathered = Some(sums);
                    if progress.cancelled() || m <= self.params.stop_overlap {
                        break;
                    }
                    if m < best * (1.0 - STALL_GAIN) {
                        (best, best_at) = (m, steps);
                    } else if stall_stop && steps - best_at >= self.params.stall_steps {
                        // stuck (a jammed packing): more steps would not clear it
                        break;
                    }
                }
            }
        }
        // a last few steps with exact walls, so that nothing is left across a wall that the
        // fast field misjudged (also after no step: the spheres may come from an earlier run)
        if !self.x.is_empty() {
            for _ in 0..tail {
                self.step_exact();
            }
            steps += tail;
        }
        // (forces gathered by a last check and not used: the caller may move the particles)
        self.gathered = None;
        st.steps = steps;
        st.moving = self.held.iter().filter(|h| !**h).count() as u32;
        st.neighbor_rebuilds = self.rebuilds;
        (st.max_overlap_end, st.mean_overlap_end) = self.overlaps();
        st.energy_end = if self.energy { self.energy() } else { f64::NAN };
        st
    }
}

/// The two largest of two pairs `(largest, second)`.
#[inline]
pub(super) fn top_two(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    if a.0 >= b.0 {
        (a.0, a.1.max(b.0))
    } else {
        (b.0, b.1.max(a.0))
    }
}
