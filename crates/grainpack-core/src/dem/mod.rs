//! Discrete-element relaxation of overlapping spheres (XProtoSphere section 4.3,
//! Algorithm 2 lines 4-9), in 2D or 3D:
//!
//! * Eq. 7, normal elastic force only: `F = -k_n δ n` for each overlapping pair, with
//!   `δ = r_i + r_j - |x_j - x_i|`, `k_i = Y r_i^(D-2)` and `k_n = 2 k_i k_j / (k_i + k_j)`;
//!   masses `m_i = r_i^D` (unit density: the relaxation is static, only ratios matter);
//! * Eq. 8, the sign-based energy damping of each acceleration component:
//!   `a ← a (1 - λ sgn(a (v + a Δt / 2)))`;
//! * Eq. 9, the boundary correction: a sphere that crosses the wall (`D(x) < r`) is moved
//!   back along the distance field's gradient, `x ← x + (r - D(x)) ∇D`, and its velocity,
//!   when moving outward, is reflected and scaled by the restitution `e`.
//!
//! The time step is derived from the smallest mass and the stiffest contact:
//! `Δt = DT_FACTOR sqrt(m_min / k_max)`. Forces are gathered per particle over a Verlet
//! neighbour list (rebuilt when a particle has moved half the skin), in parallel with
//! rayon; each particle sums its own contacts in a fixed order, so the result does not
//! depend on the number of threads. A relaxation stops early once the largest relative
//! overlap is below `stop_overlap`. With `stop_free`, a particle that touches nothing has
//! its velocity zeroed: without drag (Eq. 8 damps accelerations only) freed particles
//! would fly across the container and even out every hole.

mod neighbors;
#[cfg(test)]
mod tests;

pub use neighbors::NeighborList;

use crate::progress::Progress;
use crate::xps::field::Field;
use crate::xps::vector::{axpy, dot, norm, sub};
use rayon::prelude::*;
use serde::Serialize;

/// Fraction of the critical time step `sqrt(m/k)` used.
pub const DT_FACTOR: f64 = 0.2;
/// Verlet skin relative to the smallest radius.
pub const SKIN_REL: f64 = 0.3;
/// Within this multiple of the smallest radius of the wall (by the fast field), the
/// boundary correction asks the container for its exact distance.
pub const WALL_MARGIN_REL: f64 = 1.0;
/// Steps between two exact wall queries (the fast field in between).
pub const EXACT_WALL_EVERY: u32 = 10;
/// Steps with exact walls at the end of every relaxation.
pub const EXACT_TAIL_STEPS: u32 = 20;
/// Steps between two checks of the stopping criterion.
pub const CHECK_EVERY: u32 = 10;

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
}

/// What a relaxation did.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct RelaxStats {
    pub steps: u32,
    pub dt: f64,
    pub neighbor_rebuilds: u32,
    pub max_overlap_start: f64,
    pub max_overlap_end: f64,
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
    rebuilds: u32,
    wall_margin: f64,
    /// Whether this step asks the container for exact distances near the wall.
    exact_walls: bool,
    steps_done: u32,
}

impl<'a, const D: usize, F: Field<D>> Relaxation<'a, D, F> {
    /// Start a relaxation of spheres `x` with `radii` in `field`, at rest.
    pub fn new(x: Vec<[f64; D]>, radii: &'a [f64], field: &'a F, params: DemParams) -> Self {
        let r_min = radii.iter().copied().fold(f64::INFINITY, f64::min);
        let r_max = radii.iter().copied().fold(0.0, f64::max);
        let mass: Vec<f64> = radii.iter().map(|r| r.powi(D as i32)).collect();
        let stiff: Vec<f64> = radii.iter().map(|r| params.stiffness * r.powi(D as i32 - 2)).collect();
        let dt = if radii.is_empty() {
            0.0
        } else {
            DT_FACTOR * (r_min.powi(D as i32) / (params.stiffness * r_max.powi(D as i32 - 2))).sqrt()
        };
        let skin = SKIN_REL * if r_min.is_finite() { r_min } else { 0.0 };
        let list = NeighborList::build(&x, radii, skin);
        let n = x.len();
        Relaxation {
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
            rebuilds: 1,
            wall_margin: WALL_MARGIN_REL * if r_min.is_finite() { r_min } else { 0.0 },
            exact_walls: true,
            steps_done: 0,
        }
    }

    /// Time step.
    pub fn dt(&self) -> f64 {
        self.dt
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
                for &j in self.list.neighbors(i) {
                    let j = j as usize;
                    let s = self.radii[i] + self.radii[j];
                    let d = norm(&sub(&self.x[j], &self.x[i]));
                    m = m.max((s - d) / s);
                }
                m
            })
            .reduce(|| 0.0, f64::max)
    }

    /// One step: forces (Eq. 7), damped accelerations (Eq. 8), advance, boundary (Eq. 9).
    pub fn step(&mut self) {
        self.exact_walls = self.steps_done % EXACT_WALL_EVERY == 0;
        self.steps_done += 1;
        self.step_inner();
    }

    /// One step with exact wall distances.
    pub fn step_exact(&mut self) {
        self.exact_walls = true;
        self.steps_done += 1;
        self.step_inner();
    }

    fn step_inner(&mut self) {
        let dt = self.dt;
        let lambda = self.params.damping;
        let e = self.params.restitution;
        let this = &*self;
        let updated: Vec<([f64; D], [f64; D])> = (0..this.x.len())
            .into_par_iter()
            .map(|i| {
                let xi = this.x[i];
                let ri = this.radii[i];
                let mut f = [0.0; D];
                let mut touching = false;
                for &j in this.list.neighbors(i) {
                    let j = j as usize;
                    let dij = sub(&this.x[j], &xi);
                    let d = norm(&dij);
                    let pen = ri + this.radii[j] - d;
                    if pen > 0.0 && d > 0.0 {
                        touching = true;
                        let k = this.pair_k(i, j);
                        f = axpy(&f, -k * pen / d, &dij);
                    }
                }
                // no free flight: a particle that touches nothing stops
                let mut v = if touching || !this.params.stop_free { this.v[i] } else { [0.0; D] };
                for a in 0..D {
                    let acc = f[a] / this.mass[i];
                    let s = acc * (v[a] + 0.5 * acc * dt);
                    let damped = acc * (1.0 - lambda * s.signum() * (s != 0.0) as i32 as f64);
                    v[a] += damped * dt;
                }
                let mut x = axpy(&xi, dt, &v);
                let (mut sd, mut g) = this.field.sdf(&x);
                if this.exact_walls && sd < ri + this.wall_margin {
                    // near the wall: the exact distance (meshes: closest triangle)
                    (sd, g) = this.field.sdf_within(&x, ri);
                }
                if sd < ri {
                    x = axpy(&x, ri - sd, &g);
                    let vn = dot(&v, &g);
                    if vn < 0.0 {
                        v = axpy(&v, -2.0 * vn, &g);
                        for c in v.iter_mut() {
                            *c *= e;
                        }
                    }
                }
                (x, v)
            })
            .collect();
        for (i, (x, v)) in updated.into_iter().enumerate() {
            self.x[i] = x;
            self.v[i] = v;
        }
        // Verlet list still valid?
        let half = 0.5 * self.skin;
        let moved = (0..self.x.len()).into_par_iter().any(|i| norm(&sub(&self.x[i], &self.x_at_build[i])) > half);
        if moved {
            self.list = NeighborList::build(&self.x, self.radii, self.skin);
            self.x_at_build.clone_from(&self.x);
            self.rebuilds += 1;
        }
    }

    /// Run up to `params.steps` steps, stopping early when overlaps are resolved or when
    /// `progress` asks to stop (the state is consistent after every step).
    pub fn run(&mut self, progress: &dyn Progress) -> RelaxStats {
        let mut st = RelaxStats { dt: self.dt, ..Default::default() };
        st.max_overlap_start = self.max_overlap();
        st.energy_start = self.energy();
        let mut steps = 0;
        if st.max_overlap_start > self.params.stop_overlap {
            while steps < self.params.steps {
                self.step();
                steps += 1;
                if steps % CHECK_EVERY == 0 {
                    if progress.cancelled() || self.max_overlap() <= self.params.stop_overlap {
                        break;
                    }
                }
            }
        }
        // a last few steps with exact walls, so that nothing is left across a wall that the
        // fast field misjudged
        if steps > 0 {
            for _ in 0..EXACT_TAIL_STEPS {
                self.step_exact();
            }
            steps += EXACT_TAIL_STEPS;
        }
        st.steps = steps;
        st.neighbor_rebuilds = self.rebuilds;
        st.max_overlap_end = self.max_overlap();
        st.energy_end = self.energy();
        st
    }
}
