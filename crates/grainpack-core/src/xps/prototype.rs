//! One prototype's radius-seeking walk (paper, section 4.1, Algorithm 3 lines 10-16):
//!
//! * `r = D(p)`, the distance to the nearest surface of `Ω ∪ spheres` (closest point
//!   `q_c = p - r ∇D`);
//! * Eq. 4: `p ← p + ε(t) (r' - r) (p - q_c) / |p - q_c|`, away from `q_c` while the
//!   prototype is smaller than its target `r'`, towards it while larger;
//! * Eq. 5: `ε(t) = ε(t-1) / (1 + k t)`, `ε(0) = 1`;
//! * converged when `|r' - r| < tol r'`; given up when the walk leaves the container or
//!   enters a sphere, or after [`MAX_ITERATIONS`];
//! * grainpack's addition: a prototype drawn outside the container (its grid cell only
//!   reaches into it) is first moved `r' - D(p)` along the gradient, to `r'` inside a flat
//!   wall, instead of being given up at once.
//!
//! On the first insertion the distance is the randomly offset field of Eq. 6 (section 4.2):
//! `D' = min(D, O^u, O^l)` with `O^u = ⌈D / s⌉ s - D`, `O^l = D - ⌊D / s⌋ s` and
//! `s = ρ d_max`, `ρ` drawn per prototype: the distance to the nearest offset level set,
//! so that first prototypes settle at random depths rather than along the wall.

use crate::field::offset_distance;
use crate::field::Field;
use crate::spatial::sphere_index::SphereIndex;
use crate::vector::axpy;

/// Iterations of one walk before it is given up (the reference code uses 200).
pub const MAX_ITERATIONS: u32 = 200;
/// A walk whose step factor `ε(t)` has decayed below this cannot move any more.
pub const MIN_STEP_FACTOR: f64 = 1e-9;
/// Sphere surfaces are searched up to this multiple of the target radius; beyond it the
/// prototype is "far from everything" and walks towards the container wall.
pub const SEARCH_REACH_REL: f64 = 1.5;

/// The inputs every prototype of a round shares.
pub struct WalkContext<'a, const D: usize, F: Field<D>> {
    pub field: &'a F,
    pub index: &'a SphereIndex<D>,
    pub cooling_k: f64,
    pub radius_tolerance: f64,
    /// Overlap with the spheres already inserted that a prototype may end with, relative
    /// to its target (`ξ` of section 4.3 while relaxation is on, else 0): the spheres are
    /// seen shrunk by `overlap × r'`.
    pub overlap: f64,
    /// `budget[t] = sum over s >= t of prod_{u=t+1..s} 1 / (1 + k u)`: the most the
    /// remaining steps from iteration `t` can add up to, in units of the current step
    /// factor times the current radius gap ([`step_budget`]).
    pub budget: Vec<f64>,
}

/// The step budget table of [`WalkContext::budget`] for cooling constant `k`.
pub fn step_budget(k: f64) -> Vec<f64> {
    let n = MAX_ITERATIONS as usize + 1;
    let mut b = vec![0.0; n + 1];
    for t in (0..n).rev() {
        // budget[t] = 1 + budget[t+1] / (1 + k (t+1))
        b[t] = 1.0 + b[t + 1] / (1.0 + k * (t + 1) as f64);
    }
    b
}

/// A prototype at the start of its walk.
#[derive(Debug, Clone, Copy)]
pub struct Prototype<const D: usize> {
    pub p: [f64; D],
    /// Target radius `r'`.
    pub target: f64,
    /// Level spacing `s = ρ d_max` of the offset field (Eq. 6), first insertion only.
    pub offset_spacing: Option<f64>,
}

impl<const D: usize, F: Field<D>> WalkContext<'_, D, F> {
    /// Distance from `p` to `Ω ∪ spheres` and its gradient, searched up to `reach`.
    #[inline]
    pub fn distance(&self, p: &[f64; D], reach: f64, offset: Option<f64>, shrink: f64) -> (f64, [f64; D]) {
        // beyond the search reach the distance is capped anyway (the offset field of the
        // first round needs the distance itself)
        let (mut d, mut g) = if offset.is_some() { self.field.sdf(p) } else { self.field.sdf_capped(p, reach) };
        if let Some(s) = offset {
            (d, g) = offset_distance(d, g, s);
        }
        let limit = d.min(reach);
        if limit <= 0.0 {
            return (d, g);
        }
        // spheres seen shrunk by `shrink`: true distances below `limit - shrink` matter
        match self.index.nearest_surface(p, limit - shrink, -shrink) {
            Some((ds, gs)) => (ds + shrink, gs),
            None if d > reach => (reach, g),
            None => (d, g),
        }
    }

    /// Walk prototype `proto`; `Some((p, r))` when it converged to within tolerance.
    pub fn walk(&self, proto: &Prototype<D>) -> Option<([f64; D], f64)> {
        let target = proto.target;
        let reach = SEARCH_REACH_REL * target;
        let shrink = self.overlap * target;
        let mut p = proto.p;
        // a prototype drawn outside the container (its cell only reaches into it) starts
        // from the wall's inside instead, `r'` deep along the gradient: in a container a
        // few cells across most draws fall outside, and an octahedron three cells wide that
        // fits the sphere twice over got none in three rounds
        let (d0, g0) = self.field.sdf(&p);
        if d0 < 0.0 {
            p = axpy(&p, target - d0, &g0);
        }
        let mut lr = 1.0f64;
        let cell = self.field.periodicity();
        for t in 0..MAX_ITERATIONS {
            let (r, g) = self.distance(&p, reach, proto.offset_spacing, shrink);
            // outside the container, or inside a (shrunk) sphere: given up
            if r <= 0.0 {
                return None;
            }
            // in a periodic cell (no wall to walk towards) a prototype with nothing within
            // its reach fits where it is, at its target
            if cell.is_periodic() && r >= target && g.iter().all(|&c| c == 0.0) {
                return Some((p, target));
            }
            if (target - r).abs() < target * self.radius_tolerance {
                // the offset field never exceeds the real distance, so the sphere fits
                return Some((p, r));
            }
            lr /= 1.0 + self.cooling_k * t as f64;
            if lr < MIN_STEP_FACTOR {
                return None;
            }
            // the walk moves `r` by at most its step length, and the steps left sum to at most
            // `budget(t) |r' - r|`: when even that cannot close the gap, give up now
            // (not while the distance is capped at the search reach: it does not move then)
            let gap = (target - r).abs() - target * self.radius_tolerance;
            if r < reach && self.budget[t as usize] * lr * (target - r).abs() < gap {
                return None;
            }
            let step = lr * (target - r);
            // a step longer than the free radius could jump over a surface: it is shortened
            // to the free radius (the reference code skips it, which stalls walks that start
            // near a wall)
            p = cell.wrap(&axpy(&p, step.clamp(-r, r), &g));
        }
        None
    }
}
