//! Where the front starts: the first seed (a given point, the centre of the container's
//! box, or the roomiest of random points), the two spheres resting on it, and the search
//! for free space once the front has died.

use super::apollonius::tangent_circle;
use super::front::Front;
use super::Field;
use crate::error::CoreError;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::Rng;
use rand::Rng as _;
use std::time::Instant;

/// Radii tried at a seed point before giving it up.
const SEED_RADIUS_TRIES: usize = 8;
/// Random directions tried for each sphere resting on a seed.
const SEED_DIRECTION_TRIES: usize = 64;
/// Random seed placement: points that fit kept before choosing the roomiest.
const SEED_CANDIDATES: usize = 32;
/// Random seed placement: draws in the bounding box at most.
const SEED_DRAWS: usize = 100_000;
/// Step of the walk from the box's corner to its centre for a seed at the wall, relative
/// to the smallest radius.
const SEED_WALK_STEP_REL: f64 = 0.25;
/// Spacing of the lattice searched for free space, relative to the largest radius.
const RESEED_SPACING_REL: f64 = 2.0;

/// A uniformly distributed unit vector.
fn random_direction(rng: &mut Rng) -> [f64; 3] {
    let z = 2.0 * rng.random::<f64>() - 1.0;
    let phi = std::f64::consts::TAU * rng.random::<f64>();
    let s = (1.0 - z * z).max(0.0).sqrt();
    [s * phi.cos(), s * phi.sin(), z]
}

impl<F: Field<3> + ?Sized> Front<'_, F> {
    /// The first seed point.
    pub fn first_seed(&self, psd: &Psd, rng: &mut Rng) -> Result<[f64; 3], CoreError> {
        if let Some(s) = self.params.seed_position {
            if self.field.exact_distance(&s) < psd.r_min() {
                return Err(CoreError::param(
                    "domain.seed_position",
                    format!("[{}, {}, {}] is outside the container or too near its wall", s[0], s[1], s[2]),
                ));
            }
            return Ok(s);
        }
        let (lo, hi) = self.field.bounds();
        let centre: [f64; 3] = std::array::from_fn(|a| 0.5 * (lo[a] + hi[a]));
        if self.params.seed_at_wall {
            let diagonal = (0..3).map(|a| (hi[a] - lo[a]).powi(2)).sum::<f64>().sqrt();
            let steps = (0.5 * diagonal / (SEED_WALK_STEP_REL * psd.r_min())).ceil().min(1e6) as usize;
            for s in 1..=steps {
                let t = 0.5 * s as f64 / steps as f64;
                let p = std::array::from_fn(|a| lo[a] + t * (hi[a] - lo[a]));
                if self.field.exact_distance(&p) >= psd.r_max() {
                    return Ok(p);
                }
            }
        }
        if self.field.exact_distance(&centre) >= psd.r_max() {
            return Ok(centre);
        }
        let mut best: Option<(f64, [f64; 3])> = None;
        let mut found = 0;
        for _ in 0..SEED_DRAWS {
            let p: [f64; 3] = std::array::from_fn(|a| lo[a] + rng.random::<f64>() * (hi[a] - lo[a]));
            let d = self.field.exact_distance(&p);
            if d >= psd.r_min() {
                found += 1;
                if best.is_none_or(|(bd, _)| d > bd) {
                    best = Some((d, p));
                }
                if found >= SEED_CANDIDATES {
                    break;
                }
            }
        }
        best.map(|(_, p)| p).ok_or_else(|| {
            CoreError::Domain(format!(
                "no sphere of the size distribution fits: no point of the container (volume {}) is farther than the smallest radius {} from its wall",
                self.field.measure(),
                psd.r_min()
            ))
        })
    }

    /// Start a front at `p`: a sphere of a queued radius there and, where it has fewer than
    /// two neighbours to build on, one or two spheres resting on it. False when no radius
    /// tried fits at `p`.
    pub fn start_at(&mut self, p: [f64; 3], psd: &Psd, rng: &mut Rng) -> bool {
        let mut r0 = None;
        for _ in 0..SEED_RADIUS_TRIES {
            let r = self.queues.next(psd, rng);
            if self.fits(&p, r) {
                r0 = Some(r);
                break;
            }
            self.queues.reject(r, self.params.max_queue_size);
        }
        self.queues.flush();
        let Some(r0) = r0 else { return false };
        self.seed = p;
        self.stats.seedings += 1;
        let id0 = self.insert(p, r0, f64::NEG_INFINITY);
        self.gather(&p, r0, 2.0 * self.r_max + self.eps, id0);
        let mut partner = match self.nb.len() {
            0 => None,
            1 => Some(self.nb[0]),
            _ => return true,
        };
        if partner.is_none() {
            partner = self.rest_on_one(p, r0, psd, rng);
        }
        if let Some(b) = partner {
            self.rest_on_two(p, r0, [b[0], b[1], b[2]], b[3], psd, rng);
        }
        true
    }

    /// A sphere tangent to `(p, r0)` in a random direction; the sphere placed.
    fn rest_on_one(&mut self, p: [f64; 3], r0: f64, psd: &Psd, rng: &mut Rng) -> Option<[f64; 5]> {
        for _ in 0..SEED_RADIUS_TRIES {
            let r = self.queues.next(psd, rng);
            for _ in 0..SEED_DIRECTION_TRIES {
                let u = random_direction(rng);
                let q: [f64; 3] = std::array::from_fn(|a| p[a] + (r0 + r) * u[a]);
                if self.fits(&q, r) {
                    self.insert(q, r, f64::NEG_INFINITY);
                    self.queues.flush();
                    return Some([q[0], q[1], q[2], r, 0.0]);
                }
            }
            self.queues.reject(r, self.params.max_queue_size);
        }
        None
    }

    /// A sphere tangent to `(p, r0)` and `(q, r1)` at a random angle around them.
    fn rest_on_two(&mut self, p: [f64; 3], r0: f64, q: [f64; 3], r1: f64, psd: &Psd, rng: &mut Rng) {
        for _ in 0..SEED_RADIUS_TRIES {
            let r = self.queues.next(psd, rng);
            if let Some(k) = tangent_circle(p, r0 + r, q, r1 + r) {
                for _ in 0..SEED_DIRECTION_TRIES {
                    let x = k.at(std::f64::consts::TAU * rng.random::<f64>());
                    if self.fits(&x, r) {
                        self.insert(x, r, f64::NEG_INFINITY);
                        self.queues.flush();
                        return;
                    }
                }
            }
            self.queues.reject(r, self.params.max_queue_size);
        }
    }

    /// Whether a sphere of the smallest radius fits at `p` (inside, clear of every sphere).
    fn free(&mut self, p: &[f64; 3]) -> bool {
        let r = self.r_min;
        let spheres = &self.spheres;
        let mut clear = true;
        let mut from = |q: &[f64; 3]| {
            self.grid.for_each_near(q, r + self.r_max, |id| {
                let s = spheres[id as usize];
                let lim = s[3] + r;
                let d = [s[0] - q[0], s[1] - q[1], s[2] - q[2]];
                clear &= d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= lim * lim;
            });
        };
        from(p);
        // (and across a periodic cell's faces)
        self.cell.for_each_image(p, r + self.r_max, |q| from(&q));
        clear && self.inside(p, r)
    }

    /// Seed the front again at each point of a lattice where a sphere of the smallest
    /// radius still fits, running it until it dies each time. True when cancelled.
    pub fn reseed(&mut self, psd: &Psd, rng: &mut Rng, progress: &dyn Progress) -> bool {
        let t0 = Instant::now();
        let (mut lo, mut hi) = self.field.bounds();
        if let Some(g) = &self.region {
            lo = std::array::from_fn(|a| lo[a].max(g.lo[a]));
            hi = std::array::from_fn(|a| hi[a].min(g.hi[a]));
        }
        let h = RESEED_SPACING_REL * self.r_max;
        let n: [usize; 3] = std::array::from_fn(|a| ((hi[a] - lo[a]) / h).ceil().max(1.0) as usize);
        let mut cancelled = false;
        'scan: for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let p = [lo[0] + (i as f64 + 0.5) * h, lo[1] + (j as f64 + 0.5) * h, lo[2] + (k as f64 + 0.5) * h];
                    if !self.free(&p) || !self.start_at(p, psd, rng) {
                        continue;
                    }
                    let t = self.stats.generation_s;
                    cancelled = self.run(psd, rng, progress);
                    // the front's own time is generation, not search
                    self.stats.reseed_s -= self.stats.generation_s - t;
                    if cancelled {
                        break 'scan;
                    }
                }
            }
        }
        self.stats.reseed_s += t0.elapsed().as_secs_f64();
        cancelled
    }
}
