//! Fronts of their own for the regions the first front never reached.
//!
//! The front can die at a neck narrower than a particle and leave the region beyond it
//! empty. After generation, the empty regions are found on a grid, and each gets a seed
//! pair and the same generation loop, the radius queues continuing so that the
//! distribution stays followed. This repeats until no region is left.
//!
//! The search: grid points of spacing `RESEED_SPACING_REL * r_min` over the domain's box.
//! The points with a signed distance of at least `r_min` (the domain shrunk to where a
//! disk of `r_min` may be centred) are split into connected parts; a part holding no
//! particle's centre is one the front never reached (it lies behind a neck narrower than
//! `2 r_min`). Each particle blocks the points closer than `r + r_min - h` to its centre;
//! the points of the shrunk domain left are the candidates. Connected clusters of candidates are measured exactly (the
//! clearance `min(sd, |p - c_i| - r_i)` at each point, refined by a pattern search at the
//! best). A cluster is a region when its best point holds `r_min` and another point of it,
//! at least `2 r_min` away, does too (the set of free centres is connected, so two
//! touching disks fit), and when it lies in a part the first front never reached or its best
//! point holds `r_max`. Gaps in reached parts that hold less than `r_max` are left to the
//! boundary strategy and the densification, as the variant says: so boxes and circles,
//! whose shrunk domain is one part, keep their packings, and nothing is drawn from the
//! generator unless a region is found.
//!
//! The mesh: a region outside the contact mesh's outer loop gets a seed edge of its own
//! (a new component of the mesh; [`crate::mesh::ContactMesh`] joins components when a disk
//! touches two). A region inside a polygon of the mesh (only possible around a hole of the
//! domain) is left to the hole filling: a polygon cannot hold a second component.

use super::advancing_front::AfState;
use crate::geometry::DVec2;
use crate::mesh::OUTER;
use crate::polygon_contains::polygon_contains;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::Rng;
use smallvec::SmallVec;
use std::time::Instant;

/// Grid spacing of the empty-region search, relative to the smallest radius.
pub(crate) const RESEED_SPACING_REL: f64 = 0.5;
/// Most grid points of one search; a larger domain gets a coarser grid (the clusters are
/// still measured exactly).
const MAX_GRID_POINTS: u64 = 1 << 24;
/// Search rounds at most (each round seeds every region it found).
const MAX_ROUNDS: usize = 64;
/// Radii offered to a seed position (waiting ones first, then fresh draws), and
/// directions tried for the second seed.
const SEED_TRIES: usize = 64;
/// Steps of the pattern search that refines a cluster's best point.
const REFINE_STEPS: usize = 12;

/// An empty region: its roomiest point and a far point of it.
#[derive(Debug, Clone, Copy)]
struct Region {
    at: DVec2,
    far: DVec2,
}

/// The parts of the shrunk domain: a label per grid point (`NONE` outside), and whether
/// the first front reached each part.
struct Parts {
    label: Vec<u32>,
    reached: Vec<bool>,
}

/// The candidate grid of one search.
struct Grid {
    origin: DVec2,
    h: f64,
    nx: usize,
    ny: usize,
}

/// Label of a grid point outside the shrunk domain, and of one not yet labelled.
const NONE: u32 = u32::MAX;
const UNLABELLED: u32 = u32::MAX - 1;

impl Grid {
    fn point(&self, i: usize, j: usize) -> DVec2 {
        self.origin + DVec2::new(i as f64, j as f64) * self.h
    }

    /// The grid point nearest to `p`, if `p` lies over the grid.
    fn nearest(&self, p: DVec2) -> Option<usize> {
        let q = ((p - self.origin) / self.h).round();
        (q.x >= 0.0 && q.y >= 0.0 && (q.x as usize) < self.nx && (q.y as usize) < self.ny)
            .then(|| q.y as usize * self.nx + q.x as usize)
    }

    /// The 8 neighbours of point `k` on the grid.
    fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
        [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)].into_iter().filter_map(
            move |(di, dj)| {
                let (a, b) = (i + di, j + dj);
                (a >= 0 && b >= 0 && (a as usize) < self.nx && (b as usize) < self.ny)
                    .then(|| b as usize * self.nx + a as usize)
            },
        )
    }
}

impl AfState<'_> {
    /// Seed every empty region left after generation and run the front in it, until no
    /// region is left. Returns whether the run was interrupted.
    pub(crate) fn reseed(&mut self, psd: &Psd, rng: &mut Rng, progress: &dyn Progress, expected: u64) -> bool {
        let first = self.first;
        let mut interrupted = false;
        let t = Instant::now();
        let g = self.search_grid(self.r_min);
        // the parts reached by the first front: the others keep being seeded until no
        // region is left in them, even where a later front dies early
        let parts = self.eroded_parts(&g);
        self.stats.reseed_s += t.elapsed().as_secs_f64();
        'rounds: for _ in 0..MAX_ROUNDS {
            let t = Instant::now();
            let regions = self.empty_regions(&g, parts.as_ref());
            self.stats.reseed_s += t.elapsed().as_secs_f64();
            let mut seeded = false;
            for reg in regions {
                // an earlier region's front may have filled this one
                let (c, near) = self.clearance(reg.at);
                if c < self.r_min + self.eps || self.inside_polygon(reg.at, near) {
                    continue;
                }
                let n0 = self.centers.len();
                let Some(a) = self.seed_pair(reg.at, c, reg.far, psd, rng) else { continue };
                seeded = true;
                self.stats.reseeded_fronts += 1;
                // the new front ranks its candidates by the distance to its own seed
                self.first = a;
                interrupted = self.generate(psd, rng, progress, expected);
                self.first = first;
                self.stats.reseed_insertions += (self.centers.len() - n0) as u64;
                if interrupted {
                    break 'rounds;
                }
            }
            if !seeded {
                break;
            }
        }
        interrupted
    }

    /// Exact clearance at `p`: the radius of the largest disk centred there inside the
    /// domain and touching no particle, capped at `r_max + 2 r_min`; with the particle
    /// nearest by surface distance, if one lies within the cap.
    fn clearance(&self, p: DVec2) -> (f64, Option<u32>) {
        let mut c = self.domain.signed_distance(p).min(self.r_max + 2.0 * self.r_min);
        let mut near = None;
        if c <= 0.0 {
            return (c, None);
        }
        self.grid.for_each_near(p, c + self.r_max, |id| {
            if self.alive[id as usize] {
                let g = (p - self.centers[id as usize]).length() - self.radii[id as usize];
                if g < c {
                    c = g;
                    near = Some(id);
                }
            }
        });
        (c, near)
    }

    /// Whether `p`, a point free of particles, lies inside a polygon of the contact mesh.
    /// The segment from `p` to the particle nearest by surface distance crosses no mesh
    /// edge (an edge lies within its two touching disks, which would then overlap the
    /// nearest one), so the polygon is the one in that particle's sector towards `p`.
    fn inside_polygon(&self, p: DVec2, near: Option<u32>) -> bool {
        match near {
            Some(q) => self.mesh.face_towards(q, p, &self.centers) != OUTER,
            None => self.mesh.faces().any(|(_, f)| {
                let poly: SmallVec<[DVec2; 32]> = f.verts.iter().map(|&v| self.centers[v as usize]).collect();
                polygon_contains(&poly, p)
            }),
        }
    }

    /// The grid of a search for disks of radius `level` over the domain's box.
    fn search_grid(&self, level: f64) -> Grid {
        let bb = self.domain.bounding_box();
        let size = bb.size();
        let area = size.x.max(0.0) * size.y.max(0.0);
        let h = (RESEED_SPACING_REL * level).max((area / MAX_GRID_POINTS as f64).sqrt());
        let nx = (size.x / h).ceil() as usize + 1;
        let ny = (size.y / h).ceil() as usize + 1;
        Grid { origin: bb.min, h, nx, ny }
    }

    /// The grid points of the domain shrunk by `r_min` (where the centre of a disk of
    /// `r_min` may lie), labelled by connected component (8-connected; `NONE` outside),
    /// and whether a particle's centre lies in each component (the front reached it).
    /// `None` for a box or a circle: convex, so the shrunk domain is one part, which holds
    /// the first seed.
    fn eroded_parts(&self, g: &Grid) -> Option<Parts> {
        if matches!(self.domain.kind(), "box" | "circle") {
            return None;
        }
        let mut label = vec![NONE; g.nx * g.ny];
        for j in 0..g.ny {
            // along the row, the points within |sd - r_min| of a point are on its side
            // (the distance is 1-Lipschitz): one evaluation covers them
            let mut i = 0;
            while i < g.nx {
                let s = self.domain.signed_distance(g.point(i, j));
                let run = ((s - self.r_min).abs() / g.h).floor().min(g.nx as f64) as usize;
                let end = (i + run).min(g.nx - 1);
                if s >= self.r_min {
                    label[j * g.nx + i..=j * g.nx + end].fill(UNLABELLED);
                }
                i = end + 1;
            }
        }
        let mut count = 0u32;
        let mut stack = Vec::new();
        for start in 0..label.len() {
            if label[start] != UNLABELLED {
                continue;
            }
            label[start] = count;
            stack.push(start);
            while let Some(k) = stack.pop() {
                for n in g.neighbours(k) {
                    if label[n] == UNLABELLED {
                        label[n] = count;
                        stack.push(n);
                    }
                }
            }
            count += 1;
        }
        let mut reached = vec![false; count as usize];
        for (k, &c) in self.centers.iter().enumerate() {
            // the centre of a disk against the wall may lie between shrunk-domain points:
            // the ring of points around its nearest one counts too
            if let (true, Some(n)) = (self.alive[k], g.nearest(c)) {
                for m in std::iter::once(n).chain(g.neighbours(n)) {
                    if label[m] != NONE {
                        reached[label[m] as usize] = true;
                    }
                }
            }
        }
        Some(Parts { label, reached })
    }

    /// Candidate points for the centre of a disk of radius `level`: in the domain shrunk by
    /// `level - h` (and in the shrunk domain of `parts`, if given), and not blocked by a
    /// particle.
    fn candidates(&self, g: &Grid, parts: Option<&Parts>, level: f64) -> Vec<bool> {
        let mut free: Vec<bool> = match parts {
            Some(pt) => pt.label.iter().map(|&l| l != NONE).collect(),
            None => vec![true; g.nx * g.ny],
        };
        let h = g.h;
        for (k, (&c, &r)) in self.centers.iter().zip(&self.radii).enumerate() {
            if !self.alive[k] {
                continue;
            }
            let reach = r + level - h;
            if reach <= 0.0 {
                continue;
            }
            let lo = ((c - g.origin) / h - DVec2::splat(reach / h)).ceil().max(DVec2::ZERO);
            let hi = ((c - g.origin) / h + DVec2::splat(reach / h)).floor();
            if hi.x < 0.0 || hi.y < 0.0 {
                continue;
            }
            let (i1, j1) = ((hi.x as usize).min(g.nx - 1), (hi.y as usize).min(g.ny - 1));
            for j in lo.y as usize..=j1 {
                for i in lo.x as usize..=i1 {
                    if (g.point(i, j) - c).length_squared() < reach * reach {
                        free[j * g.nx + i] = false;
                    }
                }
            }
        }
        if parts.is_none() || level > self.r_min {
            for j in 0..g.ny {
                for i in 0..g.nx {
                    let k = j * g.nx + i;
                    if free[k] && self.domain.signed_distance(g.point(i, j)) < level - h {
                        free[k] = false;
                    }
                }
            }
        }
        free
    }

    /// The empty regions, in grid order: those that can hold two touching disks of
    /// `r_min` in a part of the domain the first front never reached (`parts`), and those that can hold one of `r_max` (a particle of the distribution
    /// could still have been placed).
    fn empty_regions(&self, g_min: &Grid, parts: Option<&Parts>) -> Vec<Region> {
        // where every part was reached only gaps holding `r_max` count: a coarser grid and
        // far fewer candidates
        let coarse;
        let (g, parts, level) = match parts {
            Some(pt) if pt.reached.iter().any(|r| !r) => (g_min, Some(pt), self.r_min),
            _ => {
                coarse = self.search_grid(self.r_max);
                (&coarse, None, self.r_max)
            }
        };
        let mut free = self.candidates(g, parts, level);
        let mut out = Vec::new();
        let mut stack = Vec::new();
        let mut cluster = Vec::new();
        for start in 0..free.len() {
            if !free[start] {
                continue;
            }
            free[start] = false;
            stack.push(start);
            cluster.clear();
            while let Some(k) = stack.pop() {
                cluster.push(k);
                for n in g.neighbours(k) {
                    if free[n] {
                        free[n] = false;
                        stack.push(n);
                    }
                }
            }
            cluster.sort_unstable();
            let unreached = parts.is_some_and(|pt| pt.label[start] != NONE && !pt.reached[pt.label[start] as usize]);
            if let Some(r) = self.measure_cluster(g, &cluster, unreached) {
                out.push(r);
            }
        }
        out
    }

    /// A cluster of candidate points measured exactly: a region when it holds two touching
    /// disks of `r_min` and, in a part of the domain the front reached, one of `r_max`.
    fn measure_cluster(&self, g: &Grid, cluster: &[usize], unreached: bool) -> Option<Region> {
        let need = self.r_min + self.eps;
        let pts: Vec<(DVec2, f64)> = cluster
            .iter()
            .map(|&k| {
                let p = g.point(k % g.nx, k / g.nx);
                (p, self.clearance(p).0)
            })
            .collect();
        let &(mut at, mut best) = pts.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
        // pattern search around the best grid point
        let mut step = 0.5 * g.h;
        for _ in 0..REFINE_STEPS {
            let mut moved = false;
            for d in [DVec2::X, DVec2::NEG_X, DVec2::Y, DVec2::NEG_Y] {
                let q = at + d * step;
                let c = self.clearance(q).0;
                if c > best {
                    (at, best, moved) = (q, c, true);
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        if best < need || !unreached && best < self.r_max + self.eps {
            return None;
        }
        let far = pts.iter().filter(|(p, c)| *c >= need && (*p - at).length() >= 2.0 * self.r_min).map(|&(p, _)| p);
        let far = far.max_by(|a, b| (*a - at).length_squared().total_cmp(&(*b - at).length_squared()))?;
        Some(Region { at, far })
    }

    /// Place two touching seeds in a region: the first at `at` (clearance `c`), the second
    /// towards `far` or, failing that, in another direction. Returns the first seed's id.
    fn seed_pair(&mut self, at: DVec2, c: f64, far: DVec2, psd: &Psd, rng: &mut Rng) -> Option<u32> {
        let eps = self.eps;
        let r0 = self.take_radius(psd, rng, |_, r| (c >= r - eps).then_some(at))?.0;
        let a0 = (far - at).y.atan2((far - at).x);
        let placed = self.take_radius(psd, rng, |st, r| {
            (0..SEED_TRIES).find_map(|k| {
                let a = a0 + std::f64::consts::TAU * k as f64 / SEED_TRIES as f64;
                let p = at + (r0 + r) * DVec2::new(a.cos(), a.sin());
                let (cl, _) = st.clearance(p);
                (cl >= r - eps && (p - at).length() - r0 >= r - eps).then_some(p)
            })
        });
        let Some((r1, p1)) = placed else {
            // the first radius goes back to wait
            self.queues.prev.push_front(r0);
            return None;
        };
        let a = self.push_particle(at, r0);
        let b = self.push_particle(p1, r1);
        self.mesh.add_seed_edge(a, b, &self.centers);
        self.epoch += 1;
        self.queues.flush();
        Some(a)
    }

    /// A radius with a position from `fits`: the waiting radii first (the first
    /// [`SEED_TRIES`]), then fresh draws, the ones that do not fit left waiting.
    fn take_radius(
        &mut self,
        psd: &Psd,
        rng: &mut Rng,
        fits: impl Fn(&Self, f64) -> Option<DVec2>,
    ) -> Option<(f64, DVec2)> {
        for i in 0..self.queues.prev.len().min(SEED_TRIES) {
            let r = self.queues.prev[i];
            if let Some(p) = fits(self, r) {
                self.queues.prev.remove(i);
                return Some((r, p));
            }
        }
        for _ in 0..SEED_TRIES {
            let r = psd.sample(rng);
            if let Some(p) = fits(self, r) {
                return Some((r, p));
            }
            self.queues.newly.push(r);
        }
        None
    }
}
