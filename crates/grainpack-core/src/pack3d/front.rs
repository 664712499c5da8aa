//! The front loop: the state of a run and the placement of one radius at one front.

use super::apollonius::{tangent_circle, tangent_to_three};
use super::grid::SphereGrid;
use super::params::{Af3dParams, Ranking3};
use super::queues::RadiusQueues;
use super::stats::{Af3dPacking, Af3dStats};
use super::vec3::sub;
use super::wall::wall_points;
use super::Field;
use crate::error::CoreError;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::tolerance::{METRIC_CONTACT_REL, OVERLAP_REL};
use crate::Rng;
use std::collections::VecDeque;
use std::time::Instant;

/// A wall candidate's distance to the wall may exceed its radius by at most this, relative
/// to the smallest radius (the root search's tolerance; never below the radius).
const WALL_TANGENCY_REL: f64 = 1e-9;
/// Loop iterations between progress reports and cancellation checks.
const PROGRESS_EVERY: u64 = 4096;
/// Expected solid fraction, for the progress estimate only.
const EXPECTED_FRACTION: f64 = 0.58;

/// A candidate centre with its rank key (smaller is better).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    key: f64,
    p: [f64; 3],
    wall: bool,
}

/// What is known about the head front since the last placement: a radius at least
/// `fail_r` finds no place (fitting is monotone in the radius), and whether the smallest
/// radius still does.
#[derive(Debug, Clone, Copy)]
struct HeadCache {
    front: u32,
    epoch: u64,
    fail_r: f64,
    room: Option<bool>,
}

/// Mutable state of a run.
pub(super) struct Front<'a, F: Field<3> + ?Sized> {
    pub field: &'a F,
    pub params: &'a Af3dParams,
    /// Placed spheres `[x, y, z, r]`.
    pub spheres: Vec<[f64; 4]>,
    pub grid: SphereGrid,
    pub fronts: VecDeque<u32>,
    pub rejections: Vec<u32>,
    pub queues: RadiusQueues,
    /// The point the candidates are ranked around (the current seed).
    pub seed: [f64; 3],
    pub r_min: f64,
    pub r_max: f64,
    /// Overlap tolerance `r_min * 1e-10`.
    pub eps: f64,
    pub stats: Af3dStats,
    epoch: u64,
    head: HeadCache,
    pub nb: Vec<[f64; 4]>,
    cands: Vec<Candidate>,
}

impl<'a, F: Field<3> + ?Sized> Front<'a, F> {
    pub fn new(field: &'a F, psd: &Psd, params: &'a Af3dParams) -> Self {
        let (lo, hi) = field.bounds();
        Front {
            field,
            params,
            spheres: Vec::new(),
            grid: SphereGrid::new(lo, hi, 2.0 * psd.r_max()),
            fronts: VecDeque::new(),
            rejections: Vec::new(),
            queues: RadiusQueues::default(),
            seed: [0.0; 3],
            r_min: psd.r_min(),
            r_max: psd.r_max(),
            eps: psd.r_min() * OVERLAP_REL,
            stats: Af3dStats::default(),
            epoch: 0,
            head: HeadCache { front: u32::MAX, epoch: u64::MAX, fail_r: f64::INFINITY, room: None },
            nb: Vec::new(),
            cands: Vec::new(),
        }
    }

    /// Place sphere `(p, r)` and make it a front.
    pub fn insert(&mut self, p: [f64; 3], r: f64) -> u32 {
        let id = self.spheres.len() as u32;
        self.spheres.push([p[0], p[1], p[2], r]);
        self.grid.insert(id, &p);
        self.rejections.push(0);
        self.fronts.push_back(id);
        self.epoch += 1;
        id
    }

    /// The placed spheres within `gap` of the sphere `(p, r)`'s surface into `self.nb`.
    pub fn gather(&mut self, p: &[f64; 3], r: f64, gap: f64, skip: u32) {
        let mut nb = std::mem::take(&mut self.nb);
        nb.clear();
        let spheres = &self.spheres;
        self.grid.for_each_near(p, r + gap + self.r_max, |id| {
            let s = spheres[id as usize];
            let lim = r + s[3] + gap;
            let d = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
            if id != skip && d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < lim * lim {
                nb.push(s);
            }
        });
        self.nb = nb;
    }

    /// Whether `(p, r)` overlaps none of `self.nb` beyond the tolerance.
    #[inline]
    fn clear_of_neighbours(&self, p: &[f64; 3], r: f64) -> bool {
        self.nb.iter().all(|s| {
            let lim = s[3] + r - self.eps;
            let d = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= lim * lim
        })
    }

    /// Whether a sphere `(p, r)` lies inside the container (to the tolerance).
    #[inline]
    pub fn inside(&self, p: &[f64; 3], r: f64) -> bool {
        self.field.sdf_within(p, r + self.eps).0 >= r - self.eps
    }

    /// Whether `(p, r)` is inside and clear of every placed sphere (gathers around `p`).
    pub fn fits(&mut self, p: &[f64; 3], r: f64) -> bool {
        if !self.inside(p, r) {
            return false;
        }
        self.gather(p, r, 0.0, u32::MAX);
        self.clear_of_neighbours(p, r)
    }

    /// Candidates for radius `r` at front `cur` (tangent to it and two neighbours, or to
    /// it, a neighbour and the wall), ranked, into `self.cands`; `self.nb` holds every
    /// sphere a candidate could overlap.
    fn candidates(&mut self, cur: u32, r: f64) {
        let s0 = self.spheres[cur as usize];
        let c0 = [s0[0], s0[1], s0[2]];
        let d0 = s0[3] + r;
        self.gather(&c0, s0[3], 2.0 * r + self.eps, cur);
        let mut cands = std::mem::take(&mut self.cands);
        cands.clear();
        let seed = self.seed;
        let key = |p: &[f64; 3]| {
            let d = sub(p, &seed);
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
        };
        let nb = &self.nb;
        for (j, sj) in nb.iter().enumerate() {
            let cj = [sj[0], sj[1], sj[2]];
            for sk in &nb[j + 1..] {
                let lim = sj[3] + sk[3] + 2.0 * r + self.eps;
                let d = [sk[0] - cj[0], sk[1] - cj[1], sk[2] - cj[2]];
                if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= lim * lim {
                    continue;
                }
                if let Some(two) = tangent_to_three(c0, d0, cj, sj[3] + r, [sk[0], sk[1], sk[2]], sk[3] + r) {
                    cands.extend(two.iter().map(|p| Candidate { key: key(p), p: *p, wall: false }));
                }
            }
        }
        let near_wall = self.params.wall_candidates && self.field.sdf_within(&c0, d0 + r).0 < d0 + r;
        if near_wall {
            let tol = self.r_min * WALL_TANGENCY_REL;
            for sj in nb {
                if let Some(k) = tangent_circle(c0, d0, [sj[0], sj[1], sj[2]], sj[3] + r) {
                    wall_points(self.field, &k, r, tol, |p| cands.push(Candidate { key: key(&p), p, wall: true }));
                }
            }
        }
        self.stats.candidates += cands.len() as u64;
        cands.sort_by(|a, b| a.key.total_cmp(&b.key));
        self.cands = cands;
    }

    /// The best valid centre for radius `r` at front `cur`, and whether it rests on the wall.
    fn place(&mut self, cur: u32, r: f64) -> Option<([f64; 3], bool)> {
        self.candidates(cur, r);
        let mut best: Option<(usize, usize)> = None;
        for (i, c) in self.cands.iter().enumerate() {
            if !(self.clear_of_neighbours(&c.p, r) && self.inside(&c.p, r)) {
                self.stats.candidates_rejected += 1;
                continue;
            }
            match self.params.ranking {
                Ranking3::Df => {
                    best = Some((i, 0));
                    break;
                }
                Ranking3::Contacts => {
                    let n = self.contacts(&c.p, r);
                    if best.is_none_or(|(_, m)| n > m) {
                        best = Some((i, n));
                    }
                }
            }
        }
        best.map(|(i, _)| (self.cands[i].p, self.cands[i].wall))
    }

    /// Spheres of `self.nb` that `(p, r)` touches (gap below the metrics' contact tolerance).
    fn contacts(&self, p: &[f64; 3], r: f64) -> usize {
        self.nb
            .iter()
            .filter(|s| {
                let lim = (s[3] + r) * (1.0 + METRIC_CONTACT_REL);
                let d = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < lim * lim
            })
            .count()
    }

    /// Whether front `cur` is done with radius `r` failing there: no room for the smallest
    /// radius, or rejected too often.
    fn exhausted(&mut self, cur: u32, r: f64) -> bool {
        let room = match self.head.room {
            Some(room) => room,
            None => {
                let room = r > self.r_min && self.place(cur, self.r_min).is_some();
                self.head.room = Some(room);
                room
            }
        };
        self.rejections[cur as usize] += 1;
        !room || self.rejections[cur as usize] >= self.params.max_rejections
    }

    /// Run the front until every front is removed (Algorithm 2 with the removal rule of
    /// Algorithm 3). Returns true when cancelled.
    pub fn run(&mut self, psd: &Psd, rng: &mut Rng, progress: &dyn Progress) -> bool {
        let t0 = Instant::now();
        let expected = (self.field.measure() * EXPECTED_FRACTION / psd.mean_measure()).ceil() as u64;
        let mut cancelled = false;
        while let Some(&cur) = self.fronts.front() {
            self.stats.iterations += 1;
            if self.stats.iterations % PROGRESS_EVERY == 0 {
                progress.update("generation", self.spheres.len() as u64, expected);
                if progress.cancelled() {
                    cancelled = true;
                    break;
                }
            }
            if !(self.head.front == cur && self.head.epoch == self.epoch) {
                self.head = HeadCache { front: cur, epoch: self.epoch, fail_r: f64::INFINITY, room: None };
            }
            let r = self.queues.next(psd, rng);
            let placed = if r >= self.head.fail_r { None } else { self.place(cur, r) };
            match placed {
                Some((p, wall)) => {
                    self.insert(p, r);
                    self.queues.flush();
                    if wall {
                        self.stats.wall_placements += 1;
                    } else {
                        self.stats.triple_placements += 1;
                    }
                }
                None => {
                    self.head.fail_r = self.head.fail_r.min(r);
                    self.stats.rejected_radii += 1;
                    self.queues.reject(r, self.params.max_queue_size);
                    if self.exhausted(cur, r) {
                        self.fronts.pop_front();
                        self.stats.front_removals += 1;
                    }
                }
            }
        }
        self.stats.generation_s += t0.elapsed().as_secs_f64();
        cancelled
    }

    /// The packing, with the queues' final sizes in the counters.
    pub fn finish(mut self, partial: bool) -> Af3dPacking {
        self.stats.queue_prev = self.queues.prev.len();
        self.stats.queue_new = self.queues.newly.len();
        self.stats.queue_prev_max = self.queues.prev_max;
        Af3dPacking {
            centers: self.spheres.iter().map(|s| [s[0], s[1], s[2]]).collect(),
            radii: self.spheres.iter().map(|s| s[3]).collect(),
            stats: self.stats,
            partial,
        }
    }
}

/// Pack spheres into `field` following `psd` with the 3D advancing front.
///
/// Deterministic for a given generator state. On cancellation through `progress`, the
/// packing so far comes back with `partial = true`.
pub fn pack<F: Field<3> + ?Sized>(
    field: &F,
    psd: &Psd,
    params: &Af3dParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<Af3dPacking, CoreError> {
    if psd.dimension() != 3 {
        return Err(CoreError::param("dimension", "the 3D advancing front packs spheres: dimension must be 3"));
    }
    params.validate()?;
    let mut st = Front::new(field, psd, params);
    let start = st.first_seed(psd, rng)?;
    st.start_at(start, psd, rng);
    let mut cancelled = st.run(psd, rng, progress);
    if params.reseed && !cancelled {
        cancelled = st.reseed(psd, rng, progress);
    }
    progress.update("generation", st.spheres.len() as u64, st.spheres.len() as u64);
    Ok(st.finish(cancelled))
}
