//! Discrete-element relaxation of overlapping spheres (XProtoSphere section 4.3,
//! Algorithm 2 lines 4-9), in 2D or 3D:
//!
//! * Eq. 7, normal elastic force only: `F = -k_n δ n` for each overlapping pair, with
//!   `δ = r_i + r_j - |x_j - x_i|`, `k_i = Y r_i^(D-2)` and `k_n = 2 k_i k_j / (k_i + k_j)`;
//!   masses by *density scaling*, `m_i = k_i r_min² / Y`: the relaxation is static (only its
//!   end state matters), so every sphere is given the same natural period `sqrt(m_i / k_i)`
//!   instead of `m_i = r_i^D`, whose large spheres would be `r_max / r_min` times slower
//!   than the step the smallest ones allow;
//! * Eq. 8, the sign-based energy damping of each acceleration component:
//!   `a ← a (1 - λ sgn(a (v + a Δt / 2)))`;
//! * Eq. 9, the boundary correction: a sphere that crosses the wall (`D(x) < r`) is moved
//!   back along the distance field's gradient, `x ← x + (r - D(x)) ∇D`, and its velocity,
//!   when moving outward, is reflected and scaled by the restitution `e`.
//!
//! The time step is derived from that period: `Δt = DT_FACTOR sqrt(m_i / k_i) =
//! DT_FACTOR r_min / sqrt(Y)`. Forces are gathered per particle over a Verlet
//! neighbour list (rebuilt when the two largest moves since add up to the skin, which
//! widens while lists last only a few steps, [`SKIN_MAX_REL`]), in parallel with
//! rayon; each particle sums its own contacts in a fixed order, so the result does not
//! depend on the number of threads. A relaxation stops early once the largest relative
//! overlap is below `stop_overlap`. With `stop_free`, a particle that touches nothing has
//! its velocity zeroed: without drag (Eq. 8 damps accelerations only) freed particles
//! would fly across the container and even out every hole.

mod neighbors;
#[cfg(test)]
mod tests;

pub use neighbors::NeighborList;

use crate::field::Field;
use crate::progress::Progress;
use crate::vector::{axpy, dot, norm, sub};
use rayon::prelude::*;
use serde::Serialize;

/// Fraction of the critical time step `sqrt(m/k)` used.
pub const DT_FACTOR: f64 = 0.2;
/// Verlet skin relative to the smallest radius: the first list's, and the smallest the skin
/// adapts to ([`SKIN_MAX_REL`]). A rebuild (neighbour lists, which spheres
/// are clear of the wall, the wall lists) cost about six steps before the rebuilds of
/// 2026-12-19 (clearance bounds, triangles in Z-order, BENCHMARKS.md); 0.6 halves the rebuilds
/// against 0.3 (the value until 2026-12-18). Measured at dt_max 2.5, seed 1, one thread:
/// xps-bunny-A porosity 0.3335 against 0.3339 by verify.py, user time 2,268 s against
/// 3,272 s (the latter with another packing beside it for the whole run); the bunny with
/// distribution A times 2 (one run after the other) 293.8 s against 363.2 s, porosity
/// 0.3458 against 0.3450; xps-box-3d the same packing to the bit.
pub const SKIN_REL: f64 = 0.6;
/// Largest Verlet skin relative to the smallest radius: the skin grows (by
/// [`SKIN_FACTOR`]) while lists last fewer than [`SKIN_GROW_BELOW`] steps, and shrinks back
/// towards [`SKIN_REL`] once they last more than [`SKIN_SHRINK_ABOVE`]. The forces are the
/// same whatever the skin (every touching pair is listed); what changes is how often the
/// lists are built against how many entries a step visits. When a round starts, its fresh
/// spheres push hard and the lists of a bunny's 200,000 spheres lasted 2 to 3 steps (190
/// builds in 490 steps), and the builds cost more than the forces. At most twice the
/// smallest radius: a wall list serves half the skin, and a sphere smaller than that gets
/// none.
pub const SKIN_MAX_REL: f64 = 2.0;
/// Factor of a change of the skin.
pub const SKIN_FACTOR: f64 = 1.5;
/// The skin grows after a list that lasted fewer steps than this...
pub const SKIN_GROW_BELOW: u32 = 20;
/// ...and shrinks after one that lasted more than this.
pub const SKIN_SHRINK_ABOVE: u32 = 60;
/// Within this multiple of the smallest radius of the wall (by the fast field), the
/// boundary correction asks the container for its exact distance.
pub const WALL_MARGIN_REL: f64 = 1.0;
/// Most wall corrections of one sphere in one step (edges and corners need more than one).
pub const WALL_PROJECTIONS: u32 = 16;
/// Relative margin of the wall lists' distance bound (see `WallLists::listed`).
const NEAR_MARGIN_REL: f64 = 1e-9;
/// A sphere keeps its wall list through a neighbour-list rebuild while it is within this
/// multiple of the skin of where the list was gathered (a list serves up to half the skin
/// from there). Most spheres at the wall move far less than that between two rebuilds,
/// which the largest moves of a few set off. Gathering every list again at every rebuild
/// (a search of the mesh's buckets and the clearance query of the grid) was 21% of a late
/// round of the bunny with distribution A x2, of the rebuilds' 35%; keeping them took a
/// third off its CPU per sphere-step (BENCHMARKS.md, "Cheaper mesh walls").
pub const WALL_KEEP_REL: f64 = 0.25;
/// Steps with exact walls at the end of every relaxation.
pub const EXACT_TAIL_STEPS: u32 = 20;
/// Steps between two checks of the stopping criterion.
pub const CHECK_EVERY: u32 = 10;
/// Particles per chunk of the per-step sums (fixed, so that the sums do not depend on the
/// number of threads).
pub const SUM_CHUNK: usize = 1024;
/// A relaxation stops early when its largest overlap has not fallen by [`STALL_GAIN`]
/// (relative) over this many steps: a jammed packing keeps its overlaps however long it
/// relaxes, and the callers (withdrawal, inflation) deal with what is left. The default of
/// `method.relax.stall_steps`. A round's relaxation after the packing has jammed creeps at
/// about 1% per 100 steps (its largest overlap near 1e-2 on the bunny), so a shorter window
/// saves most of the late rounds' steps, for a little density: at 100, seed 1, xps-bunny-A
/// 0.3360 by verify.py in 912 s on both cores against 0.3335 in 1,437 s, xps-box-3d 0.3787
/// against 0.3774, xps-bunny-2d 0.1584 against 0.1548 (with 10,642 pairs left overlapping
/// by up to 1e-4 and more steps), xps-armadillo-small 0.3839 against 0.3849 (BENCHMARKS.md).
pub const STALL_STEPS: u32 = 200;
pub const STALL_GAIN: f64 = 0.02;

/// How one step turns forces into velocities (the integrator, with FIRE's state for the
/// step).
#[derive(Clone, Copy)]
enum Kick {
    Paper,
    Fire { restart: bool, dt: f64, alpha: f64, mix: f64 },
}

/// Relaxation parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemParams {
    /// Most steps of one relaxation.
    pub steps: u32,
    /// Young-like modulus `Y` of `k_i = Y r_i^(D-2)`.
    pub stiffness: f64,
    /// Damping `λ` of Eq. 8, in [0, 1).
    pub damping: f64,
    /// Restitution `e` of the boundary correction (Eq. 9), in [0, 1].
    pub restitution: f64,
    /// Stop once the largest overlap relative to `r_i + r_j` is below this.
    pub stop_overlap: f64,
    /// Stop a particle that touches nothing (grainpack's addition to Eqs. 7-9: the
    /// relaxation removes overlaps by the smallest moves instead of stirring the packing
    /// into a gas that closes every hole the next insertion could fill).
    pub stop_free: bool,
    /// How velocities are damped.
    pub integrator: Integrator,
    /// FIRE's largest time step, relative to the stable step of the plain integrator
    /// (default [`fire::DT_MAX_REL`]; at least [`fire::DT_MIN_REL`]).
    pub fire_dt_max: f64,
    /// A relaxation run with the stall stop ends once its largest overlap has not fallen by
    /// [`STALL_GAIN`] over this many steps (default [`STALL_STEPS`]; checked every
    /// [`CHECK_EVERY`] steps).
    pub stall_steps: u32,
}

/// The damping of the relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// The paper's sign-based damping of Eq. 8 at a fixed time step.
    Paper,
    /// FIRE (Bitzek et al., *Phys. Rev. Lett.* 97, 170201, 2006, with the FIRE 2.0 restart
    /// of Guénolé et al., *Comput. Mater. Sci.* 175, 2020): velocities are mixed towards
    /// the forces, the time step grows while the power `F · v` stays positive, and every
    /// particle stops when it turns negative. Same forces (Eq. 7) and walls (Eq. 9); an
    /// energy minimiser that compacts a crowded packing in far fewer steps than Eq. 8.
    Fire,
}

/// FIRE constants (the published defaults).
pub mod fire {
    /// Steps of positive power before the time step may grow.
    pub const N_DELAY: u32 = 5;
    pub const F_INC: f64 = 1.1;
    pub const F_DEC: f64 = 0.5;
    pub const ALPHA_START: f64 = 0.1;
    pub const F_ALPHA: f64 = 0.99;
    /// Largest time step, relative to the stable step of the plain integrator (the
    /// default of [`super::DemParams::fire_dt_max`]). Measured against 5 (the default
    /// until 2026-12-18), seed 1, one thread, porosity by verify.py: xps-bunny-A 0.3339
    /// against 0.3363 (30,420 relaxation steps against 38,630), the bunny with
    /// distribution A times 2 0.3450 against 0.3472 (23,300 steps against 29,110, but
    /// user time 459 s against 420 s, run one after the other), xps-box-3d 0.3774 against
    /// 0.3815, xps-armadillo-small 0.3888 against 0.3902, xps-bunny-2d 0.1548 against
    /// 0.1577; 1.5 and 10 packed less densely than 2.5 (BENCHMARKS.md).
    pub const DT_MAX_REL: f64 = 2.5;
    /// Smallest time step, relative to it.
    pub const DT_MIN_REL: f64 = 0.02;
}

/// What a relaxation did.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct RelaxStats {
    pub steps: u32,
    /// Particles that were free to move (not held).
    pub moving: u32,
    pub dt: f64,
    pub neighbor_rebuilds: u32,
    pub max_overlap_start: f64,
    pub max_overlap_end: f64,
    /// Mean over the particles of `Σ_pairs δ / (r_i + r_j)` at the end (the pressure a
    /// jammed packing keeps; each pair counted once).
    pub mean_overlap_end: f64,
    pub energy_start: f64,
    pub energy_end: f64,
}

/// The state of a relaxation.
pub struct Relaxation<'a, const D: usize, F: Field<D>> {
    pub x: Vec<[f64; D]>,
    pub v: Vec<[f64; D]>,
    radii: &'a [f64],
    mass: Vec<f64>,
    stiff: Vec<f64>,
    field: &'a F,
    params: DemParams,
    dt: f64,
    list: NeighborList,
    x_at_build: Vec<[f64; D]>,
    skin: f64,
    /// The bounds of the skin ([`SKIN_REL`], [`SKIN_MAX_REL`] times the smallest radius).
    skin_range: (f64, f64),
    /// Steps since the neighbour list was built.
    list_age: u32,
    rebuilds: u32,
    wall_margin: f64,
    /// Whether this step asks the container for exact distances near the wall.
    exact_walls: bool,
    /// Per particle: farther from the wall than it can move before the next neighbour
    /// list (so its wall test is skipped until then).
    wall_clear: Vec<bool>,
    /// Per particle: a lower bound on its clearance (distance to the wall less its radius)
    /// where it was last measured, `clear_at` (see [`Relaxation::refresh_walls`]).
    clearance: Vec<f64>,
    clear_at: Vec<[f64; D]>,
    /// The wall lists (a Verlet list against the boundary's pieces, meshes only).
    walls: WallLists<D>,
    /// Wall lists kept through the rebuilds so far (summed over the rebuilds).
    walls_kept: u64,
    /// How far (a multiple of the skin) a particle may be from where its wall list was
    /// gathered and keep it through a rebuild ([`WALL_KEEP_REL`]).
    wall_keep: f64,
    /// FIRE state: time step, mixing factor, steps since the power was last negative.
    fire_dt: f64,
    fire_alpha: f64,
    fire_positive: u32,
    /// The step's forces and whether each particle touches another (kept between steps
    /// to save the allocation).
    forces: Vec<([f64; D], bool)>,
    /// Per particle: held in place (an obstacle to the others that never moves; see
    /// [`Relaxation::holding`]).
    held: Vec<bool>,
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
        let list = NeighborList::build(&x, radii, skin);
        let n = x.len();
        let wall_margin = WALL_MARGIN_REL * r_ref;
        let mut r = Relaxation {
            wall_clear: vec![false; n],
            clearance: vec![f64::NEG_INFINITY; n],
            clear_at: x.clone(),
            walls: WallLists::default(),
            walls_kept: 0,
            wall_keep: WALL_KEEP_REL,
            fire_dt: dt,
            fire_alpha: fire::ALPHA_START,
            fire_positive: 0,
            forces: Vec::new(),
            held,
            x_at_build: x.clone(),
            x,
            v: vec![[0.0; D]; n],
            radii,
            mass,
            stiff,
            field,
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

    /// Which particles cannot reach the wall while they stay within half the skin of where
    /// they are (`wall_clear`), and their wall lists. The distance field is 1-Lipschitz and
    /// `wall_margin` covers its approximation error, so a particle measured at `clear_at`
    /// with clearance `c` (less the margin) keeps at least `c - m` after moving `m`: only
    /// those that bound no longer clears are measured again. (Measuring every particle at
    /// every neighbour list, most of them deep inside, was a fifth of a bunny's relaxation.)
    /// A particle that keeps its wall list ([`WALL_KEEP_REL`]) is not measured either: the
    /// list answers for its wall.
    fn refresh_walls(&mut self) {
        let half = 0.5 * self.skin;
        let keep = self.wall_keep * self.skin;
        let (field, margin, walls) = (self.field, self.wall_margin, &self.walls);
        // per particle: whether it keeps its list, else a lower bound on its signed distance
        // for a new one (a centre surely inside needs no field query to be signed; None:
        // no list)
        let plan: Vec<WallPlan> = self
            .x
            .par_iter()
            .enumerate()
            .zip(self.radii)
            .zip(self.clear_at.par_iter_mut())
            .zip(self.clearance.par_iter_mut())
            .zip(self.wall_clear.par_iter_mut())
            .zip(&self.held)
            .map(|((((((i, p), &r), at), c), clear), &held)| {
                if held {
                    *clear = true;
                    return WallPlan::None;
                }
                if walls.keeps(i, p, keep) {
                    *clear = false;
                    return WallPlan::Keep;
                }
                let mut kept = *c - norm(&sub(p, at));
                if kept <= half {
                    *c = field.sdf(p).0 - r - margin;
                    *at = *p;
                    kept = *c;
                }
                *clear = kept > half;
                if *clear {
                    WallPlan::None
                } else {
                    WallPlan::Gather(kept + r)
                }
            })
            .collect();
        self.walls = self.walls.refresh(self.field, &self.x, self.radii, self.skin, &plan);
        self.walls_kept += plan.iter().filter(|p| matches!(p, WallPlan::Keep)).count() as u64;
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
                    let d = norm(&sub(&self.x[j], &self.x[i]));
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
        (0..self.x.len())
            .into_par_iter()
            .map(|i| {
                let mut m = 0.0f64;
                let held = self.held[i];
                for &j in self.list.neighbors(i) {
                    let j = j as usize;
                    if held && self.held[j] {
                        continue;
                    }
                    let s = self.radii[i] + self.radii[j];
                    let dij = sub(&self.x[j], &self.x[i]);
                    // (no branch on touching: a pair apart has a negative overlap, which the
                    // maximum, from 0, ignores)
                    m = m.max((s - dot(&dij, &dij).sqrt()) / s);
                }
                m
            })
            .reduce(|| 0.0, f64::max)
    }

    /// Mean relative overlap per particle, `Σ_pairs δ / (r_i + r_j) / n`.
    pub fn mean_overlap(&self) -> f64 {
        self.list.mean_overlap(&self.x, self.radii)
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

    /// Eq. 7: the elastic force on particle `i` and whether it touches another.
    ///
    /// Without a branch per list entry: every entry's force is computed and masked to zero
    /// where the pair does not touch (an entry touches or not nearly at random, about two
    /// in three of a jammed packing's entries do, and the mispredicted branches threw away
    /// the square roots and divisions in flight: a probe of the loop alone took 112 ns a
    /// sphere with the branch against 64 ns without on a full-size bunny packing, one
    /// thread; BENCHMARKS.md). One division per entry:
    /// `k_n (s - d) / d` with `k_n = 2 k_i k_j / (k_i + k_j)` over one denominator.
    #[inline]
    fn force_on(&self, i: usize) -> ([f64; D], bool) {
        let xi = self.x[i];
        let ri = self.radii[i];
        let ki = self.stiff[i];
        let mut f = [0.0; D];
        let mut touching = false;
        for &j in self.list.neighbors(i) {
            let j = j as usize;
            let dij = sub(&self.x[j], &xi);
            let s = ri + self.radii[j];
            let kj = self.stiff[j];
            let d2 = dot(&dij, &dij);
            let hit = (d2 < s * s) & (d2 > 0.0);
            // (the floor keeps the quotient finite for coincident centres, which do not
            // count as touching; above it, the exact distance)
            let d = d2.sqrt().max(s * f64::EPSILON);
            // masked by a product, not a select or a mask of bits: the compiler turns those
            // back into a branch around the division
            let c = -2.0 * ki * kj * (s - d) / ((ki + kj) * d) * (hit as u8 as f64);
            touching |= hit;
            f = axpy(&f, c, &dij);
        }
        (f, touching)
    }

    /// Forces on every particle into `self.forces`, with the sums FIRE needs:
    /// `[Σ F·v, Σ |v₀|², Σ v₀·a, Σ |a|²]`, `v₀` the velocity of a particle that keeps it.
    /// Summed per fixed chunk, then the chunks in order: the same figures whatever the
    /// number of threads.
    fn gather(&mut self) -> [f64; 4] {
        let mut buf = std::mem::take(&mut self.forces);
        buf.resize(self.x.len(), ([0.0; D], false));
        let this = &*self;
        let parts: Vec<[f64; 4]> = buf
            .par_chunks_mut(SUM_CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut sums = [0.0; 4];
                for (k, slot) in chunk.iter_mut().enumerate() {
                    let i = c * SUM_CHUNK + k;
                    if this.held[i] {
                        *slot = ([0.0; D], false);
                        continue;
                    }
                    let (f, touching) = this.force_on(i);
                    *slot = (f, touching);
                    let v = &this.v[i];
                    let a: [f64; D] = std::array::from_fn(|q| f[q] / this.mass[i]);
                    sums[0] += dot(&f, v);
                    if touching || !this.params.stop_free {
                        sums[1] += dot(v, v);
                        sums[2] += dot(v, &a);
                    }
                    sums[3] += dot(&a, &a);
                }
                sums
            })
            .collect();
        self.forces = buf;
        parts.iter().fold([0.0; 4], |s, p| std::array::from_fn(|q| s[q] + p[q]))
    }

    /// Eq. 9 for particle `i` at the new position `x` with velocity `v`. At an edge or a
    /// corner one move along the gradient can leave the sphere across the other wall, so
    /// the correction is repeated (up to [`WALL_PROJECTIONS`] times).
    #[inline]
    fn wall(&self, i: usize, x: &mut [f64; D], v: &mut [f64; D]) {
        // clear of the wall while within half the skin of the list's position (a fast
        // particle may have left that ball within this step)
        if self.wall_clear[i] && norm(&sub(x, &self.x_at_build[i])) <= 0.5 * self.skin {
            return;
        }
        let ri = self.radii[i];
        for _ in 0..WALL_PROJECTIONS {
            let (sd, g) = match self.walls.listed(self.field, i, x, ri, self.skin) {
                Some(Some(near)) => near,
                Some(None) => return,
                None => {
                    let (mut sd, mut g) = self.field.sdf_capped(x, ri + self.wall_margin);
                    if self.exact_walls && sd < ri + self.wall_margin {
                        // near the wall: the exact distance (meshes: closest triangle)
                        (sd, g) = self.field.sdf_within(x, ri);
                    }
                    (sd, g)
                }
            };
            if sd >= ri {
                return;
            }
            let pushed = axpy(x, ri - sd, &g);
            // a correction below the rounding of the position leaves it where it was, and so
            // would every one after it (the same position, the same distance): on a mesh's
            // wall most spheres end a step there, and repeated all sixteen corrections
            // (57.5 of the 83.3 million wall-list queries of the bunny with A x3)
            let stuck = pushed == *x;
            *x = pushed;
            let vn = dot(v, &g);
            if vn < 0.0 {
                match self.params.integrator {
                    Integrator::Paper => {
                        *v = axpy(v, -2.0 * vn, &g);
                        for c in v.iter_mut() {
                            *c *= self.params.restitution;
                        }
                    }
                    // a minimiser slides along the wall: the outward part of the velocity
                    // goes (a reflection would turn the power negative at every wall
                    // contact and make FIRE restart at each step)
                    Integrator::Fire => *v = axpy(v, -vn, &g),
                }
            }
            if stuck {
                return;
            }
        }
    }

    fn step_inner(&mut self) {
        let sums = self.gather();
        let kick = match self.params.integrator {
            Integrator::Paper => Kick::Paper,
            Integrator::Fire => {
                let (restart, dt, alpha, mix) = self.fire_control(sums);
                Kick::Fire { restart, dt, alpha, mix }
            }
        };
        let (mut xs, mut vs) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
        let this = &*self;
        // advance, walls (Eq. 9), and the two largest moves since the Verlet list
        let (m1, m2) = xs
            .par_iter_mut()
            .zip(vs.par_iter_mut())
            .enumerate()
            .map(|(i, (x, v))| {
                if this.held[i] {
                    return (0.0, 0.0);
                }
                let (mut xn, mut vn) = this.advance(kick, i, x, v);
                this.wall(i, &mut xn, &mut vn);
                (*x, *v) = (xn, vn);
                (norm(&sub(&xn, &this.x_at_build[i])), 0.0)
            })
            .reduce(|| (0.0, 0.0), top_two);
        (self.x, self.v) = (xs, vs);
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
            self.list = NeighborList::build(&self.x, self.radii, self.skin);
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

    /// FIRE's global control from the step's sums ([`Relaxation::gather`]): whether it
    /// restarts, the time step, the mixing factor α and the force weight of the mix,
    /// `α |v| / |a|` over the kicked velocities.
    fn fire_control(&mut self, sums: [f64; 4]) -> (bool, f64, f64, f64) {
        use fire::*;
        let [power, vv0, va0, aa] = sums;
        let restart = power <= 0.0;
        if restart {
            self.fire_positive = 0;
            self.fire_dt = (self.fire_dt * F_DEC).max(DT_MIN_REL * self.dt);
            self.fire_alpha = ALPHA_START;
        } else {
            self.fire_positive += 1;
            if self.fire_positive > N_DELAY {
                self.fire_dt = (self.fire_dt * F_INC).min(self.params.fire_dt_max.max(DT_MIN_REL) * self.dt);
                self.fire_alpha *= F_ALPHA;
            }
        }
        let (dt, alpha) = (self.fire_dt, self.fire_alpha);
        // |v₀ + dt a|² summed, expanded (a restart zeroes every v₀)
        let vv = if restart { dt * dt * aa } else { (vv0 + 2.0 * dt * va0 + dt * dt * aa).max(0.0) };
        let mix = if aa > 0.0 { alpha * (vv / aa).sqrt() } else { 0.0 };
        (restart, dt, alpha, mix)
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
        st.max_overlap_start = self.max_overlap();
        st.energy_start = self.energy();
        let mut steps = 0;
        if st.max_overlap_start > self.params.stop_overlap {
            // the best largest overlap so far, and when it last improved by STALL_GAIN
            let (mut best, mut best_at) = (st.max_overlap_start, 0);
            while steps < self.params.steps {
                self.step();
                steps += 1;
                if steps % CHECK_EVERY == 0 {
                    let m = self.max_overlap();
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
        st.steps = steps;
        st.moving = self.held.iter().filter(|h| !**h).count() as u32;
        st.neighbor_rebuilds = self.rebuilds;
        st.max_overlap_end = self.max_overlap();
        st.mean_overlap_end = self.mean_overlap();
        st.energy_end = self.energy();
        st
    }
}

/// The two largest of two pairs `(largest, second)`.
#[inline]
fn top_two(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    if a.0 >= b.0 {
        (a.0, a.1.max(b.0))
    } else {
        (b.0, b.1.max(a.0))
    }
}

/// What a neighbour-list rebuild does with a particle's wall list.
#[derive(Debug, Clone, Copy)]
enum WallPlan {
    /// No list (clear of the wall, or held).
    None,
    /// The list it has.
    Keep,
    /// A new list where it is, given a lower bound on its signed distance (-∞ where
    /// unknown).
    Gather(f64),
}

/// Per particle near a mesh wall, the wall's triangles within its radius plus half the
/// skin of where the list was gathered (its anchor), and within the skin of the nearest
/// one's distance: until it moves farther than half the skin from there, every triangle
/// that can be the nearest within its radius is in its list, so the nearest of them is
/// the exact distance wherever the sphere touches the wall. Written here because the mesh
/// field's fast query (the closest triangles of the 27 grid nodes around the sphere)
/// gathers from a grid far larger than the caches and cost a bunny relaxation most of
/// its time, and is exact only near the surface.
#[derive(Debug, Default)]
struct WallLists<const D: usize> {
    /// Whether particle `i` has a list (inside the container where the list was gathered,
    /// not clear of the wall, and the container has pieces).
    listed: Vec<bool>,
    /// Per particle with a list, where it was gathered.
    anchor: Vec<[f64; D]>,
    /// Compressed rows: particle `i`'s pieces are `pieces[start[i]..start[i + 1]]`, nearest
    /// first, each `built` away from its anchor (so the first is the nearest to it).
    start: Vec<u32>,
    pieces: Vec<u32>,
    built: Vec<f64>,
}

impl<const D: usize> WallLists<D> {
    /// Whether particle `i`, now at `x`, has a list gathered within `keep` of `x`.
    fn keeps(&self, i: usize, x: &[f64; D], keep: f64) -> bool {
        self.listed.get(i).copied().unwrap_or(false) && norm(&sub(x, &self.anchor[i])) <= keep
    }

    /// The lists of the particles at `x` after a rebuild that follows `plan`: the kept ones
    /// as they are, new ones gathered where the particles are now.
    fn refresh<F: Field<D>>(&self, field: &F, x: &[[f64; D]], radii: &[f64], skin: f64, plan: &[WallPlan]) -> Self {
        let half = 0.5 * skin;
        let rows: Vec<Option<(Vec<u32>, Vec<f64>)>> = x
            .par_iter()
            .zip(radii)
            .zip(plan)
            .map_init(
                || (Vec::new(), Vec::new()),
                |(buf, dist), ((p, &r), &plan)| {
                    let WallPlan::Gather(depth) = plan else {
                        return None;
                    };
                    // a sphere smaller than half the skin could cross the wall unseen
                    // (pieces within the skin of the nearest: one of them stays the nearest while
                    // the sphere moves up to half the skin)
                    if r < half || !field.pieces_within(p, r + half, skin, buf, dist) {
                        return None;
                    }
                    // only spheres whose centre is inside (exactly signed by the pieces when
                    // the wall is within reach); a centre outside keeps the general query
                    let inside = match field.nearest_piece_moved(p, buf, dist, 0.0, f64::INFINITY) {
                        Some((sd, _)) => sd > 0.0,
                        None => depth > 0.0 || field.sdf(p).0 > 0.0,
                    };
                    inside.then(|| (buf.clone(), dist.clone()))
                },
            )
            .collect();
        let mut w = WallLists {
            listed: Vec::with_capacity(x.len()),
            anchor: Vec::with_capacity(x.len()),
            start: Vec::with_capacity(x.len() + 1),
            pieces: Vec::with_capacity(self.pieces.len()),
            built: Vec::with_capacity(self.built.len()),
        };
        w.start.push(0);
        for (i, (row, p)) in rows.into_iter().zip(x).enumerate() {
            let kept = matches!(plan[i], WallPlan::Keep);
            w.listed.push(kept || row.is_some());
            w.anchor.push(if kept { self.anchor[i] } else { *p });
            if kept {
                let old = self.start[i] as usize..self.start[i + 1] as usize;
                w.pieces.extend_from_slice(&self.pieces[old.clone()]);
                w.built.extend_from_slice(&self.built[old]);
            } else if let Some((r, d)) = row {
                w.pieces.extend_from_slice(&r);
                w.built.extend_from_slice(&d);
            }
            w.start.push(w.pieces.len() as u32);
        }
        w
    }

    /// Particle `i`'s wall from its list at `x`: `Some(Some(distance, gradient))` when a
    /// piece is within `r` (exact), `Some(None)` when none is (inside and clear of the
    /// wall), `None` when it has no list or has moved too far from its anchor for it.
    #[inline]
    fn listed<F: Field<D>>(
        &self,
        field: &F,
        i: usize,
        x: &[f64; D],
        r: f64,
        skin: f64,
    ) -> Option<Option<(f64, [f64; D])>> {
        if !self.listed.get(i).copied().unwrap_or(false) {
            return None;
        }
        let moved = norm(&sub(x, &self.anchor[i]));
        if moved > 0.5 * skin {
            return None;
        }
        let rows = self.start[i] as usize..self.start[i + 1] as usize;
        // the distance to the pieces is 1-Lipschitz: still farther than r from the nearest
        // (the first; none in an empty list), with a margin far above the rounding of either
        // distance, so the search would say the same
        let near = if rows.is_empty() { f64::INFINITY } else { self.built[rows.start] };
        if near - moved > r * (1.0 + NEAR_MARGIN_REL) {
            return Some(None);
        }
        // the centre was inside at the anchor and has moved at most half the skin: it is
        // still inside wherever the wall is farther than that (no pseudo-normal needed)
        let near = field.nearest_piece_moved(x, &self.pieces[rows.clone()], &self.built[rows], moved, 0.5 * skin);
        Some(near.filter(|(sd, _)| sd.abs() <= r))
    }
}
