//! The front loop: the state of a run and the placement of one radius at one front.

use super::arcs::{CircleArcs, FrontArcs};
use super::candidates::{Scan, ScanSpec};
use super::grid::SphereGrid;
use super::helper::{serve, Channel, Helper};
use super::overlap::{clear_of, inside, nearness};
use super::params::{Af3dParams, Ranking3};
use super::stats::{Af3dPacking, Af3dStats};
use super::Field;
use crate::error::CoreError;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::psd::RadiusQueues;
use crate::spatial::Periodicity;
use crate::tiles::Region;
use crate::tolerance::OVERLAP_REL;
use crate::Rng;
use std::collections::VecDeque;
use std::time::Instant;

/// A wall candidate's distance to the wall may exceed its radius by at most this, relative
/// to the smallest radius (the root search's tolerance; never below the radius).
const WALL_TANGENCY_REL: f64 = 1e-9;
/// Reach of the wall distance kept for each sphere, in largest radii: beyond it a front
/// has no wall candidate and all its candidates are inside (a candidate lies within
/// `r_front + r` of the front's centre, and `r_front + 2 r` is at most three largest radii).
const WALL_REACH_PER_RMAX: f64 = 3.0;
/// A sphere's wall distance may be kept as the container's cheap lower bound
/// ([`Field::sdf_floor`]) where that is at least this many smallest radii: every test of
/// the distance is a bound (a lower value only makes a test look closer), and one between
/// spheres of the smallest radius asks for at most three of them.
const WALL_FLOOR_FROM_RMIN: f64 = 4.0;
/// Loop iterations between progress reports and cancellation checks.
const PROGRESS_EVERY: u64 = 4096;
/// Expected solid fraction, for the progress estimate only.
const EXPECTED_FRACTION: f64 = 0.58;
/// Fronts per parallel job of [`Front::rooms`] at least (each job tests on a copy of the
/// spheres) ...
const ROOMS_PER_JOB: usize = 4096;
/// ... and at most this many jobs per thread (so that a large packing is copied a few
/// times, not once per few thousand fronts).
const ROOM_JOBS_PER_THREAD: usize = 4;

/// Where a sphere goes: its centre, a lower bound of the centre's distance to the wall,
/// and whether it rests on the wall.
pub(super) struct Placement {
    pub p: [f64; 3],
    pub lower: f64,
    pub wall: bool,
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
    /// A lower bound of each centre's distance to the wall, capped at `wall_reach`: exact
    /// below it, or the container's cheap bound where that is far enough (`Front::wall_at`).
    pub wall: Vec<f64>,
    pub wall_reach: f64,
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
    /// Neighbours `[x, y, z, r, wall distance bound]` (in a periodic cell, at their images
    /// nearest the sphere they were gathered around).
    pub nb: Vec<[f64; 5]>,
    /// The squared centre distances of `nb` as gathered.
    nb_d2: Vec<f64>,
    /// The head front's neighbours within the largest radius's reach, nearest first, with
    /// their squared distances, for `near_key` (front, epoch).
    near: Vec<([f64; 5], f64)>,
    near_key: Option<(u32, u64)>,
    /// How space wraps (the field's): in a periodic cell the neighbours across the faces
    /// are gathered at their images and every centre is placed inside the cell.
    pub cell: Periodicity<3>,
    /// A tile's region: centres must lie in it ([`super::tile`]); `None` for a whole run.
    pub region: Option<Region<3>>,
    /// Spheres `0..fixed` are a tile's halo: fixed, left out of the tile's output.
    pub fixed: usize,
    /// The head front's neighbours prepared for the circles' arcs, and one circle's arcs.
    arcs: FrontArcs,
    scratch: CircleArcs,
    /// A second thread for half of each scan ([`Af3dParams::scan_helper`]).
    helper: Option<Helper<'a>>,
}

impl<'a, F: Field<3> + ?Sized> Front<'a, F> {
    pub fn new(field: &'a F, psd: &Psd, params: &'a Af3dParams) -> Self {
        Self::for_radii(field, psd.r_min(), psd.r_max(), params)
    }

    /// A run for radii in `[r_min, r_max]` (every sphere it will hold, placed or given).
    pub fn for_radii(field: &'a F, r_min: f64, r_max: f64, params: &'a Af3dParams) -> Self {
        let (lo, hi) = field.bounds();
        Front {
            field,
            params,
            spheres: Vec::new(),
            wall: Vec::new(),
            wall_reach: WALL_REACH_PER_RMAX * r_max,
            grid: SphereGrid::new(lo, hi, 2.0 * r_max),
            fronts: VecDeque::new(),
            rejections: Vec::new(),
            queues: RadiusQueues::default(),
            seed: [0.0; 3],
            r_min,
            r_max,
            eps: r_min * OVERLAP_REL,
            stats: Af3dStats::default(),
            epoch: 0,
            head: HeadCache { front: u32::MAX, epoch: u64::MAX, fail_r: f64::INFINITY, room: None },
            nb: Vec::new(),
            nb_d2: Vec::new(),
            near: Vec::new(),
            near_key: None,
            cell: field.periodicity(),
            region: None,
            fixed: 0,
            arcs: FrontArcs::default(),
            scratch: Default::default(),
            helper: None,
        }
    }

    /// A copy of the placed spheres with scratch of its own, which tests places (a probe
    /// places nothing: its spheres are those of `self` when it was made).
    fn probe(&self) -> Self {
        let mut p = Self::for_radii(self.field, self.r_min, self.r_max, self.params);
        p.spheres.clone_from(&self.spheres);
        p.wall.clone_from(&self.wall);
        p.grid = self.grid.clone();
        p.seed = self.seed;
        p.region = self.region;
        p.fixed = self.fixed;
        p.epoch = self.epoch;
        p
    }

    /// Whether radius `r` finds a place at each of the `fronts`, with the spheres placed
    /// now, tested in parallel (the same answers whatever the thread count). A placement
    /// only takes room, and fitting is monotone in the radius: a front without room for
    /// `r` now has none for `r` or more later.
    pub(super) fn rooms(&self, fronts: &[u32], r: f64) -> Vec<bool> {
        use rayon::prelude::*;
        let per_job = ROOMS_PER_JOB.max(fronts.len() / (ROOM_JOBS_PER_THREAD * rayon::current_num_threads()));
        fronts
            .par_iter()
            .with_min_len(per_job)
            .map_init(|| self.probe(), |p, &f| p.place(f, r, true).is_some())
            .collect()
    }

    /// Place sphere `(p, r)` and make it a front; `lower` bounds its centre's distance to
    /// the wall from below (`f64::NEG_INFINITY` when nothing is known).
    pub fn insert(&mut self, p: [f64; 3], r: f64, lower: f64) -> u32 {
        let p = self.cell.wrap(&p);
        let wall = self.wall_at(&p, lower);
        self.push(p, r, wall)
    }

    /// The wall distance kept for a centre `p` whose distance is at least `lower`: exact
    /// below the reach, or a lower bound where the container gives one for free and it is
    /// far enough for every test ([`WALL_FLOOR_FROM_RMIN`]), capped at the reach.
    fn wall_at(&self, p: &[f64; 3], lower: f64) -> f64 {
        let reach = self.wall_reach;
        if lower >= reach {
            return reach;
        }
        match self.field.sdf_floor(p) {
            Some(floor) if floor >= WALL_FLOOR_FROM_RMIN * self.r_min => floor.min(reach),
            _ => self.field.sdf_within(p, reach).0.min(reach),
        }
    }

    /// Add sphere `(p, r)` (`p` in the cell) with wall distance bound `wall` as a front.
    fn push(&mut self, p: [f64; 3], r: f64, wall: f64) -> u32 {
        let id = self.spheres.len() as u32;
        self.spheres.push([p[0], p[1], p[2], r]);
        self.wall.push(wall);
        self.grid.insert(id, &p);
        self.rejections.push(0);
        self.fronts.push_back(id);
        self.epoch += 1;
        id
    }

    /// [`Front::insert`] every sphere `(centre, radius)` of `given`, in order, nothing known
    /// of their wall distances (found in parallel).
    pub fn insert_all(&mut self, given: Vec<([f64; 3], f64)>) {
        use rayon::prelude::*;
        let this = &*self;
        let placed: Vec<([f64; 3], f64, f64)> = given
            .into_par_iter()
            .map(|(p, r)| {
                let p = this.cell.wrap(&p);
                (p, r, this.wall_at(&p, f64::NEG_INFINITY))
            })
            .collect();
        for (p, r, wall) in placed {
            self.push(p, r, wall);
        }
    }

    /// [`Front::insert`] a sphere placed at the head front `cur` (centre `p` as found,
    /// near the head's): it joins the head's gathered neighbours (it touches the head)
    /// rather than have them gathered again.
    pub(super) fn insert_at_head(&mut self, cur: u32, p: [f64; 3], r: f64, lower: f64) {
        let key = Some((cur, self.epoch));
        let id = self.insert(p, r, lower);
        if self.near_key == key {
            let s0 = self.spheres[cur as usize];
            let c0 = [s0[0], s0[1], s0[2]];
            let e = [p[0], p[1], p[2], r, self.wall[id as usize]];
            let d2 = (p[0] - c0[0]).powi(2) + (p[1] - c0[1]).powi(2) + (p[2] - c0[2]).powi(2);
            let ne = nearness(&e, &c0);
            let at = self.near.partition_point(|(s, _)| nearness(s, &c0) <= ne);
            self.near.insert(at, (e, d2));
            self.near_key = Some((cur, self.epoch));
        }
    }

    /// The placed spheres within `gap` of the sphere `(p, r)`'s surface into `self.nb`
    /// (their squared centre distances into `self.nb_d2`).
    pub fn gather(&mut self, p: &[f64; 3], r: f64, gap: f64, skip: u32) {
        let mut nb = std::mem::take(&mut self.nb);
        let mut nb_d2 = std::mem::take(&mut self.nb_d2);
        nb.clear();
        nb_d2.clear();
        let (spheres, wall) = (&self.spheres, &self.wall);
        let reach = r + gap + self.r_max;
        // from `p` and, in a periodic cell, from its images across the faces: a sphere
        // near an image `q` is one across the faces, gathered at `s + (p - q)`
        let mut from = |q: &[f64; 3]| {
            let shift = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
            self.grid.for_each_near(q, reach, |id| {
                let s = spheres[id as usize];
                let lim = r + s[3] + gap;
                let d = [s[0] - q[0], s[1] - q[1], s[2] - q[2]];
                let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if id != skip && d2 < lim * lim {
                    nb.push([s[0] + shift[0], s[1] + shift[1], s[2] + shift[2], s[3], wall[id as usize]]);
                    nb_d2.push(d2);
                }
            });
        };
        from(p);
        self.cell.for_each_image(p, reach, |q| from(&q));
        self.nb = nb;
        self.nb_d2 = nb_d2;
    }

    /// Whether a sphere `(p, r)` lies inside the container (to the tolerance).
    #[inline]
    pub fn inside(&self, p: &[f64; 3], r: f64) -> bool {
        self.region.is_none_or(|g| g.contains(p)) && inside(self.field, p, r, self.eps)
    }

    /// Whether `(p, r)` is inside and clear of every placed sphere (gathers around `p`).
    pub fn fits(&mut self, p: &[f64; 3], r: f64) -> bool {
        if !self.inside(p, r) {
            return false;
        }
        self.gather(p, r, 0.0, u32::MAX);
        clear_of(&self.nb, p, r, self.eps, &mut 0)
    }

    /// The best valid centre for radius `r` at front `cur` (a valid one when `any`), and
    /// whether it rests on the wall. Candidates tangent to the front, a neighbour and the
    /// wall come first: a valid one is placed before any tangent to three spheres, which
    /// builds the layer along the wall ([`Scan`]).
    pub(super) fn place(&mut self, cur: u32, r: f64, any: bool) -> Option<Placement> {
        let s0 = self.spheres[cur as usize];
        let c0 = [s0[0], s0[1], s0[2]];
        let d0 = s0[3] + r;
        self.neighbours(cur, &c0, s0[3], 2.0 * r + self.eps);
        self.arcs.prepare(c0, d0, &self.nb, r, self.eps);
        let tol = self.r_min * WALL_TANGENCY_REL;
        let w0 = self.wall[cur as usize];
        let spec = ScanSpec {
            c0,
            r,
            d0,
            w0,
            eps: self.eps,
            tol,
            seed: self.seed,
            cell: self.cell,
            region: self.region,
            near_wall: self.params.wall_candidates && w0 - self.field.lipschitz() * d0 < r + tol,
            contacts: self.params.ranking == Ranking3::Contacts,
            any,
        };
        let scan = Scan { field: self.field, nb: &self.nb, arcs: &self.arcs, s: spec };
        let found = match &mut self.helper {
            Some(h) => h.run(&scan, &mut self.scratch),
            None => scan.run(&mut self.scratch),
        };
        self.stats.candidates += found.tried;
        match found.wall {
            Some((_, p)) => Some(Placement { p, lower: r, wall: true }),
            None => found.triple.map(|b| Placement { p: b.2, lower: b.3, wall: false }),
        }
    }

    /// The spheres within `gap` of front `cur`'s surface (centre `c0`, radius `r0`) into
    /// `self.nb`, nearest first. The head front is tried with several radii between
    /// placements: its neighbours within the largest radius's reach are gathered and sorted
    /// once (until the next placement), and filtered for each radius as [`Front::gather`]
    /// would select them.
    fn neighbours(&mut self, cur: u32, c0: &[f64; 3], r0: f64, gap: f64) {
        if self.near_key != Some((cur, self.epoch)) {
            self.gather(c0, r0, 2.0 * self.r_max + self.eps, cur);
            self.near.clear();
            self.near.extend(self.nb.iter().zip(&self.nb_d2).map(|(s, d2)| (*s, *d2)));
            self.near.sort_unstable_by(|a, b| nearness(&a.0, c0).total_cmp(&nearness(&b.0, c0)));
            self.near_key = Some((cur, self.epoch));
        }
        self.nb.clear();
        self.nb.extend(
            self.near
                .iter()
                .filter(|(s, d2)| {
                    let lim = r0 + s[3] + gap;
                    *d2 < lim * lim
                })
                .map(|(s, _)| *s),
        );
    }

    /// Whether the smallest radius still finds a place at the head front `cur` (known
    /// until the next placement).
    fn room(&mut self, cur: u32) -> bool {
        match self.head.room {
            Some(room) => room,
            None => {
                let room = self.place(cur, self.r_min, true).is_some();
                self.head.room = Some(room);
                room
            }
        }
    }

    /// Whether front `cur` is done with radius `r` failing there: no room for the smallest
    /// radius, or rejected too often.
    fn exhausted(&mut self, cur: u32, r: f64) -> bool {
        // a radius no larger than the smallest failed: nothing smaller is drawn
        let room = r > self.r_min && self.room(cur);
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
            if self.head.front != cur {
                self.head = HeadCache { front: cur, epoch: self.epoch, fail_r: f64::INFINITY, room: None };
            } else if self.head.epoch != self.epoch {
                // a placement only adds spheres: a radius that found no place still finds none
                self.head.epoch = self.epoch;
                self.head.room = None;
            }
            let r = self.queues.next(psd, rng);
            let placed = if r >= self.head.fail_r { None } else { self.place(cur, r, false) };
            match placed {
                Some(Placement { p, lower, wall }) => {
                    self.insert_at_head(cur, p, r, lower);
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
        let own = &self.spheres[self.fixed..];
        Af3dPacking {
            centers: own.iter().map(|s| [s[0], s[1], s[2]]).collect(),
            radii: own.iter().map(|s| s[3]).collect(),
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
    if !params.scan_helper {
        return front_run(field, psd, params, rng, progress, None);
    }
    let chan = Channel::default();
    std::thread::scope(|s| {
        let spawned = std::thread::Builder::new().name("grainpack-scan".into()).spawn_scoped(s, || serve(&chan, field));
        let Ok(handle) = spawned else {
            // no second thread to be had: the same packing on this one
            return front_run(field, psd, params, rng, progress, None);
        };
        let _stop = StopHelper(&chan, handle.thread().clone());
        front_run(field, psd, params, rng, progress, Some(Helper::new(&chan, handle.thread().clone())))
    })
}

/// Stops the helper thread when the front is done (or unwinds).
struct StopHelper<'c>(&'c Channel, std::thread::Thread);

impl Drop for StopHelper<'_> {
    fn drop(&mut self) {
        self.0.stop(&self.1);
    }
}

/// Seed, run and reseed the front (with `helper` for half of each scan).
fn front_run<'a, F: Field<3> + ?Sized>(
    field: &'a F,
    psd: &Psd,
    params: &'a Af3dParams,
    rng: &mut Rng,
    progress: &dyn Progress,
    helper: Option<Helper<'a>>,
) -> Result<Af3dPacking, CoreError> {
    let mut st = Front::new(field, psd, params);
    st.helper = helper;
    let start = st.first_seed(psd, rng)?;
    st.start_at(start, psd, rng);
    let mut cancelled = st.run(psd, rng, progress);
    if params.reseed && !cancelled {
        cancelled = st.reseed(psd, rng, progress);
    }
    progress.update("generation", st.spheres.len() as u64, st.spheres.len() as u64);
    Ok(st.finish(cancelled))
}
