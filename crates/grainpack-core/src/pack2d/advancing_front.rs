//! The 2D advancing-front packer (seed thesis, chapter 4: Algorithms 2 and 3), with the
//! polygonal contact mesh built along (section 3.2) and the AF16 / AFMesh rankings
//! (section 4.2).
//!
//! Every particle is a front. The front at the head of the queue tries to place a disk of
//! a drawn radius tangent to itself and to a neighbour (the intersection of their halos,
//! [`crate::geometry::halo_intersection`]); valid candidates (no overlap beyond
//! `eps_o = r_min * 1e-10`, inside the container) are ranked and the best is inserted.
//! Radii that do not fit wait in the rejected-radius queues so that the achieved
//! distribution follows the target.

use super::neighborhood::{Fit, Neighborhood};
use super::params::{AfParams, Ranking};
use super::ranking::{self, Candidate};
use crate::domain::Domain2;
use crate::error::CoreError;
use crate::geometry::{halo_intersection, DVec2};
use crate::mesh::{ContactMesh, InsertPreview, OUTER};
use crate::polygon_contains::polygon_contains;
use crate::spatial::{HashGrid2, Periodicity};

use crate::progress::Progress;
use crate::psd::{Psd, RadiusQueues};
use crate::tolerance::{MESH_GAP_CAP_REL, OVERLAP_REL};
use crate::Rng;
use rand::Rng as _;
use serde::Serialize;
use smallvec::SmallVec;
use std::collections::VecDeque;
use std::time::Instant;

/// Counters of an advancing-front run (reported in `metrics.json`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct AfStats {
    /// Loop iterations (one radius tried at one front each).
    pub iterations: u64,
    /// Times a drawn radius found no valid position.
    pub rejected_radii: u64,
    /// Fronts removed from the queue.
    pub front_removals: u64,
    /// Disks inserted inside an existing polygon (IN candidates won).
    pub inside_insertions: u64,
    /// Radii left in the previously-rejected queue at the end (qpr).
    pub queue_prev: usize,
    /// Radii left in the newly-rejected queue at the end (qnr).
    pub queue_new: usize,
    /// Largest size the previously-rejected queue reached.
    pub queue_prev_max: usize,
    /// OLS relocations attempted and rolled back.
    pub relocations: u64,
    pub rollbacks: u64,
    /// Seconds spent in the generation loop.
    pub generation_s: f64,
    /// Disks placed by IS in polygon holes during generation.
    pub hole_insertions: u64,
    /// Disks added by BS after generation, and its time.
    pub boundary_insertions: u64,
    pub boundary_s: f64,
    /// Disks added by densification (holes, then boundary), and its time.
    pub densify_hole_insertions: u64,
    pub densify_boundary_insertions: u64,
    pub densify_s: f64,
    /// Particles and mean radius before densification (it lets the distribution drift).
    pub pre_densify_n: u64,
    pub pre_densify_mean_radius: f64,
    /// Seconds spent in OLS relocations.
    pub relocation_s: f64,
    /// Disks placed on one particle and the wall ([`AfParams::wall_candidates`]).
    pub wall_insertions: u64,
    /// Fronts started in empty regions after generation, the disks they placed (seeds
    /// included) and the seconds their search took ([`AfParams::reseed`]).
    pub reseeded_fronts: u64,
    pub reseed_insertions: u64,
    pub reseed_s: f64,
}

/// A 2D packing with its contact mesh.
#[derive(Debug, Clone)]
pub struct Packing2 {
    pub centers: Vec<DVec2>,
    pub radii: Vec<f64>,
    pub mesh: ContactMesh,
    /// Index of the first seed particle (the DF reference).
    pub first: u32,
    pub stats: AfStats,
    /// True when the run was interrupted and stopped early.
    pub partial: bool,
    /// Polygons of `mesh` that walk around a hole of the domain (not voids: left out of
    /// the polygon statistics, seed thesis section 6.10.2).
    pub hole_faces: Vec<u32>,
}

/// What is known about the front at the head of the queue since the last insertion
/// anywhere. Fitting is monotone in the radius (a disk that fits tangent to the front
/// contains a smaller one that fits, which rolls around the front onto a neighbour; only
/// near a wall can the roll end on the wall instead), so once radius `fail_r` found no
/// position, every radius at least as large is taken to fail too, without geometry.
#[derive(Debug, Clone, Copy, Default)]
struct HeadCache {
    front: u32,
    epoch: u64,
    valid: bool,
    fail_r: f64,
    room: Option<bool>,
}

/// Mutable state of a run; shared with the improvement strategies.
pub(crate) struct AfState<'a> {
    pub domain: &'a dyn Domain2,
    /// How the plane wraps (the domain's): in a periodic cell centres are kept inside it
    /// and every pair is taken by the minimum image.
    pub cell: Periodicity<2>,
    pub params: &'a AfParams,
    pub centers: Vec<DVec2>,
    pub radii: Vec<f64>,
    pub grid: HashGrid2,
    pub mesh: ContactMesh,
    pub fronts: VecDeque<u32>,
    pub rejections: Vec<u32>,
    pub queues: RadiusQueues,
    pub first: u32,
    pub r_max: f64,
    pub eps: f64,
    /// Mesh contacts: gap < min(contact_rel * (ri + rj), mesh_gap_cap).
    pub contact_rel: f64,
    pub mesh_gap_cap: f64,
    pub stats: AfStats,
    pub r_min: f64,
    /// False for particles withdrawn by OLS and not placed again.
    pub alive: Vec<bool>,
    /// Polygon holes for IS (and densification).
    pub holes: super::internal::HoleSet,
    /// Whether holes are kept up to date (IS during generation, or densification).
    pub track_holes: bool,
    /// True while OLS relocates (no nested IS/OLS reactions).
    pub relocating: bool,
    /// True once generation is over: BS and densification do not trigger OLS.
    pub post_processing: bool,
    /// Polygons created by the last insertion, and the polygon it split (if inside one).
    pub last_created: Vec<u32>,
    pub last_host: Option<u32>,
    /// Insertions so far (any strategy); invalidates [`HeadCache`].
    pub epoch: u64,
    head: HeadCache,
    nb: Neighborhood,
    scratch_partners: Vec<u32>,
    scratch_star: Vec<u32>,
    scratch_valid: Vec<Candidate>,
    /// (point inside, area) of each hole of the domain, by increasing area: polygons
    /// around them are not voids.
    pub(crate) domain_holes: Vec<(DVec2, f64)>,
    /// A tile's region: centres must lie in it ([`super::tile`]); `None` for a whole run.
    pub region: Option<super::tile::TileRegion2>,
    /// Particles `0..fixed` are a tile's halo: fixed obstacles, never withdrawn.
    pub fixed: u32,
}

/// A periodic cell is at least this many largest radii wide on every axis: contacts are
/// then far shorter than half the cell (the minimum image of the mesh's directions), and no
/// disk can touch two images of one particle (the mesh is a simple graph).
pub const PERIODIC_MIN_SIDE_RADII: f64 = 8.0;

/// Random seed placement: points that fit kept before choosing the roomiest.
const SEED_CANDIDATES: usize = 32;
/// Random seed placement: draws in the bounding box at most.
const SEED_DRAWS: usize = 100_000;

/// Why the seeds could not be placed.
fn seed_error(msg: String) -> CoreError {
    CoreError::Domain(msg)
}

impl<'a> AfState<'a> {
    pub(crate) fn new(domain: &'a dyn Domain2, psd: &Psd, params: &'a AfParams) -> Self {
        let r_max = psd.r_max();
        let bounds = domain.bounding_box();
        let cell = domain.periodicity();
        AfState {
            domain,
            cell,
            params,
            centers: Vec::new(),
            radii: Vec::new(),
            grid: HashGrid2::in_cell(bounds, 2.0 * r_max, cell),
            mesh: ContactMesh::in_cell(cell),
            fronts: VecDeque::new(),
            rejections: Vec::new(),
            queues: RadiusQueues::default(),
            first: 0,
            r_max,
            eps: psd.r_min() * OVERLAP_REL,
            contact_rel: params.contact_tolerance,
            mesh_gap_cap: params.smallest_radius(psd) * MESH_GAP_CAP_REL,
            stats: AfStats::default(),
            r_min: psd.r_min(),
            alive: Vec::new(),
            holes: Default::default(),
            track_holes: params.internal_strategy,
            relocating: false,
            post_processing: false,
            last_created: Vec::new(),
            last_host: None,
            epoch: 0,
            head: HeadCache::default(),
            nb: Neighborhood::default(),
            scratch_partners: Vec::new(),
            scratch_star: Vec::new(),
            scratch_valid: Vec::new(),
            domain_holes: {
                let mut h = domain.hole_points();
                h.sort_by(|a, b| a.1.total_cmp(&b.1));
                h
            },
            region: None,
            fixed: 0,
        }
    }

    /// Whether a disk of radius `r` at `p` lies in the container (and its centre in the
    /// tile's region).
    #[inline]
    pub(crate) fn fits(&self, p: DVec2, r: f64) -> bool {
        self.region.as_ref().is_none_or(|g| g.contains(p)) && self.domain.contains_disk(p, r, self.eps)
    }

    /// Whether a disk of radius `r` at `p` overlaps no particle (a tile's halo; nothing
    /// in a whole run when the seeds go in).
    fn clear_of_particles(&self, p: DVec2, r: f64) -> bool {
        let half = DVec2::splat(r + self.r_max);
        let mut clear = true;
        self.grid.for_each_image_in_box(p - half, p + half, |q, shift| {
            let lim = r + self.radii[q as usize] - self.eps;
            clear &= (self.centers[q as usize] + shift - p).length_squared() >= lim * lim;
        });
        clear
    }

    /// `a - b`, by the minimum image in a periodic cell.
    #[inline]
    pub(crate) fn rel(&self, a: DVec2, b: DVec2) -> DVec2 {
        self.cell.delta2(a, b)
    }

    /// The image of `p` nearest `of` (`p` itself in open space).
    #[inline]
    pub(crate) fn image_near(&self, p: DVec2, of: DVec2) -> DVec2 {
        if self.cell.is_periodic() {
            of + self.cell.delta2(p, of)
        } else {
            p
        }
    }

    /// How deep `p` lies in the container and the tile's region: every centre within this
    /// distance of `p` is in both (a lower bound near the tile's faces).
    #[inline]
    pub(crate) fn depth(&self, p: DVec2) -> f64 {
        let d = self.domain.signed_distance(p);
        match &self.region {
            Some(g) => d.min(g.depth(p)),
            None => d,
        }
    }

    pub(crate) fn push_particle(&mut self, p: DVec2, r: f64) -> u32 {
        // candidates beside a periodic cell's side are placed by their image inside it
        let p = self.cell.wrap2(p);
        let id = self.centers.len() as u32;
        self.centers.push(p);
        self.radii.push(r);
        self.alive.push(true);
        self.grid.insert(id, p);
        self.rejections.push(0);
        self.fronts.push_back(id);
        id
    }

    /// Place the two tangent seed particles (Algorithm 2, line 2).
    pub(crate) fn place_seeds(&mut self, psd: &Psd, rng: &mut Rng) -> Result<(), CoreError> {
        let seed = match self.params.seed_position {
            Some(s) => s,
            None => match self.domain.default_seed().filter(|&c| self.domain.signed_distance(c) >= psd.r_min()) {
                Some(c) => c,
                // the centre of mass is outside, or too close to the boundary: a random
                // valid placement instead
                None => self.random_seed_point(psd.r_min(), rng).ok_or_else(|| {
                    seed_error(format!(
                        "no disk of the size distribution fits: no point of the container (area {}) is farther than the smallest radius {} from its boundary",
                        self.domain.area(),
                        psd.r_min()
                    ))
                })?,
            },
        };
        if self.domain.signed_distance(seed) < 0.0 {
            return Err(CoreError::param(
                "domain.seed_position",
                format!("[{}, {}] is outside the container", seed.x, seed.y),
            ));
        }
        self.place_seeds_at(seed, psd, rng)
    }

    /// Place the two tangent seed particles at `seed` (inside the container). A first
    /// radius next to which no second disk fits (a container only a few particles wide)
    /// waits in the rejected-radius queue and another is drawn.
    pub(crate) fn place_seeds_at(&mut self, seed: DVec2, psd: &Psd, rng: &mut Rng) -> Result<(), CoreError> {
        const TRIES: usize = 64;
        let mut any_first = false;
        for _ in 0..TRIES {
            let mut r0 = None;
            for _ in 0..TRIES {
                let r = self.queues.next(psd, rng);
                if self.fits(seed, r) && self.clear_of_particles(seed, r) {
                    r0 = Some(r);
                    break;
                }
                self.queues.newly.push(r);
            }
            let Some(r0) = r0 else { break };
            any_first = true;
            self.queues.flush();
            for _ in 0..TRIES {
                let r1 = self.queues.next(psd, rng);
                for _ in 0..TRIES {
                    let a = rng.random::<f64>() * std::f64::consts::TAU;
                    let p = seed + (r0 + r1) * DVec2::new(a.cos(), a.sin());
                    // the second touches the first (not yet placed) by construction
                    if self.fits(p, r1) && self.clear_of_particles(p, r1) {
                        self.first = self.push_particle(seed, r0);
                        let id = self.push_particle(p, r1);
                        self.mesh.add_seed_edge(self.first, id, &self.centers);
                        self.queues.flush();
                        return Ok(());
                    }
                }
                self.queues.newly.push(r1);
            }
            self.queues.newly.push(r0);
        }
        if !any_first {
            return Err(seed_error(format!(
                "no disk of the size distribution fits at the seed position [{}, {}] (distance to the boundary {})",
                seed.x,
                seed.y,
                self.domain.signed_distance(seed)
            )));
        }
        Err(seed_error(format!(
            "the container cannot hold two touching particles at the seed position [{}, {}]",
            seed.x, seed.y
        )))
    }

    /// Whether polygon `f` of the contact mesh walks around a hole of the domain (then it
    /// has no void to fill or relocate: seed thesis section 3.3, domain holes).
    pub(crate) fn encloses_domain_hole(&self, f: u32) -> bool {
        if self.domain_holes.is_empty() {
            return false;
        }
        let Some(face) = self.mesh.face(f) else { return false };
        // the polygon joins touching disks, which lie in the domain: it contains the whole
        // hole, so it is larger than the hole (most polygons are smaller than any hole)
        if face.area <= self.domain_holes[0].1 {
            return false;
        }
        let poly: SmallVec<[DVec2; 32]> = face.verts.iter().map(|&v| self.centers[v as usize]).collect();
        let (lo, hi) = poly.iter().fold((poly[0], poly[0]), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        self.domain_holes
            .iter()
            .take_while(|h| h.1 < face.area)
            .any(|&(h, _)| h.cmpge(lo).all() && h.cmple(hi).all() && polygon_contains(&poly, h))
    }

    /// The polygons that enclose a hole of the domain, sorted.
    pub(crate) fn domain_hole_faces(&self) -> Vec<u32> {
        if self.domain_holes.is_empty() {
            return Vec::new();
        }
        // a polygon around a hole is larger than the hole: skip the small ones cheaply
        let mut v: Vec<u32> = self
            .mesh
            .faces()
            .filter(|(_, f)| f.sides() > 3)
            .map(|(id, _)| id)
            .filter(|&id| self.encloses_domain_hole(id))
            .collect();
        v.sort_unstable();
        v
    }

    /// A random point where a disk of radius `r` fits: uniform draws in the bounding box,
    /// keeping the roomiest of the first [`SEED_CANDIDATES`] that fit (so that the seeds
    /// do not start in a corner), or `None` after [`SEED_DRAWS`] draws without one.
    pub(crate) fn random_seed_point(&self, r: f64, rng: &mut Rng) -> Option<DVec2> {
        let mut bb = self.domain.bounding_box();
        if let Some(g) = &self.region {
            bb = crate::Aabb2::new(bb.min.max(g.lo), bb.max.min(g.hi));
        }
        let mut best: Option<(f64, DVec2)> = None;
        let mut found = 0;
        for _ in 0..SEED_DRAWS {
            let p = bb.min + DVec2::new(rng.random::<f64>(), rng.random::<f64>()) * bb.size();
            let d = self.domain.signed_distance(p);
            if d >= r && self.region.as_ref().is_none_or(|g| g.contains(p)) {
                found += 1;
                if best.is_none_or(|(bd, _)| d > bd) {
                    best = Some((d, p));
                }
                if found >= SEED_CANDIDATES {
                    break;
                }
            }
        }
        best.map(|(_, p)| p)
    }

    /// Try to place a disk of radius `r_new` at front `cur`: candidates are the halo
    /// intersections of `cur` with each partner; the valid ones (inside, no overlap) are
    /// ranked and the best is inserted. Returns the number of valid candidates and whether
    /// any candidate crossed the boundary. The neighbourhood stays in `self.nb` (with the
    /// inserted disk) for [`Self::front_has_room`].
    fn try_front(&mut self, cur: u32, r_new: f64) -> (usize, bool) {
        let cc = self.centers[cur as usize];
        let rc = self.radii[cur as usize];
        let reach = rc + 2.0 * r_new + self.eps;
        let mut nb = std::mem::take(&mut self.nb);
        let mut partners = std::mem::take(&mut self.scratch_partners);
        let mut valid = std::mem::take(&mut self.scratch_valid);
        nb.gather(&self.grid, &self.centers, &self.radii, cc, reach, self.r_max, cur);
        nb.prepare(r_new, self.eps, self.contact_rel, self.mesh_gap_cap);
        partners.clear();
        valid.clear();
        let mesh_ranking = self.params.ranking != Ranking::Df;
        // partners as local indices into `nb`
        if mesh_ranking && !self.mesh.is_boundary_vertex(cur) {
            let mut star = std::mem::take(&mut self.scratch_star);
            star.clear();
            self.mesh.vertex_star(cur, &mut star);
            partners.extend(star.iter().filter_map(|&v| nb.index_of(v).map(|i| i as u32)));
            self.scratch_star = star;
        } else {
            // every gathered particle is within halo reach
            partners.extend(0..nb.len() as u32);
        }
        let mut has_border = false;
        let first_c = self.centers[self.first as usize];
        // signed distances are 1-Lipschitz: a front this far from the wall has every
        // candidate (at distance rc + r_new) inside
        let all_inside = self.depth(cc) >= rc + 2.0 * r_new + self.eps;
        for &si in &partners {
            let si = si as usize;
            let (cs, rs, s) = (nb.pos[si], nb.rad[si], nb.ids[si]);
            for p in halo_intersection(cc, rc + r_new, cs, rs + r_new, self.eps).points() {
                if !all_inside && !self.fits(p, r_new) {
                    has_border = true;
                    continue;
                }
                let mut contacts: SmallVec<[u32; 8]> = SmallVec::new();
                contacts.push(cur);
                contacts.push(s);
                valid.extend(self.candidate(&nb, p, contacts, si, mesh_ranking, first_c));
            }
        }
        if valid.is_empty() && !all_inside && self.params.wall_candidates {
            // no pair works near the wall: disks on `cur` and the wall
            let mut pts: SmallVec<[DVec2; 4]> = SmallVec::new();
            self.wall_tangent_points(cc, rc, r_new, &mut pts);
            for &p in &pts {
                if !self.fits(p, r_new) {
                    continue;
                }
                let mut contacts: SmallVec<[u32; 8]> = SmallVec::new();
                contacts.push(cur);
                valid.extend(self.candidate(&nb, p, contacts, usize::MAX, mesh_ranking, first_c));
            }
            self.stats.wall_insertions += !valid.is_empty() as u64;
        }
        let n_valid = valid.len();
        if n_valid > 0 {
            let b = ranking::best(&valid, self.params.ranking, r_new);
            let c = valid.swap_remove(b);
            if c.preview.inside() {
                self.stats.inside_insertions += 1;
            }
            let id = self.insert(c.p, r_new, &c.contacts);
            nb.push(id, c.p, r_new);
        }
        self.nb = nb;
        self.scratch_partners = partners;
        self.scratch_valid = valid;
        (n_valid, has_border)
    }

    /// A candidate disk at `p` (radius of the last `nb.prepare`) touching `contacts`, the
    /// particles it rests on (`skip`: the local index of a partner already in them, or
    /// `usize::MAX`), or `None` when it collides; with the mesh preview the ranking needs.
    fn candidate(
        &self,
        nb: &Neighborhood,
        p: DVec2,
        mut contacts: SmallVec<[u32; 8]>,
        skip: usize,
        mesh_ranking: bool,
        first_c: DVec2,
    ) -> Option<Candidate> {
        if let Fit::Collides = nb.fit_prepared(p, skip, &mut contacts) {
            return None;
        }
        let preview = if mesh_ranking && self.fixed > 0 {
            // beside a tile's halo: the mesh sees the contacts already in it
            let mut attached: SmallVec<[u32; 8]> = contacts.iter().copied().filter(|&c| !self.detached(c)).collect();
            let host = self.mesh.host_and_filter(p, &mut attached, &self.centers);
            self.mesh.preview(p, host, &attached, &self.centers)
        } else if mesh_ranking {
            let host = self.mesh.host_and_filter(p, &mut contacts, &self.centers);
            self.mesh.preview(p, host, &contacts, &self.centers)
        } else {
            InsertPreview { host: OUTER, contacts: contacts.len(), new_polygons: 0, max_sides: 0 }
        };
        let df =
            self.region.as_ref().and_then(|g| g.growth_distance(p)).unwrap_or_else(|| self.rel(p, first_c).length());
        Some(Candidate { p, contacts, df, preview })
    }

    /// Room for `r_min` at the head front `cur`, cached until the next insertion.
    fn head_has_room(&mut self, cur: u32) -> bool {
        if let Some(r) = self.head.room {
            return r;
        }
        let room = if self.r_min >= self.head.fail_r {
            false
        } else {
            let (cc, rc) = (self.centers[cur as usize], self.radii[cur as usize]);
            let mut nb = std::mem::take(&mut self.nb);
            nb.gather(&self.grid, &self.centers, &self.radii, cc, rc + 2.0 * self.r_min + self.eps, self.r_max, cur);
            self.nb = nb;
            self.front_has_room(cur, self.r_min)
        };
        if self.head.front == cur && self.head.epoch == self.epoch {
            self.head.room = Some(room);
        }
        room
    }

    /// Whether front `cur` still has room for a disk of radius `r` given the neighbourhood
    /// gathered in `self.nb` for a radius of at least `r`.
    fn front_has_room(&self, cur: u32, r: f64) -> bool {
        let nb = &self.nb;
        let cc = self.centers[cur as usize];
        let rc = self.radii[cur as usize];
        let reach = rc + 2.0 * r + self.eps;
        for si in 0..nb.len() {
            let (cs, rs) = (nb.pos[si], nb.rad[si]);
            if (cs - cc).length() > reach + rs {
                continue;
            }
            for p in halo_intersection(cc, rc + r, cs, rs + r, self.eps).points() {
                if self.fits(p, r) && !nb.collides(p, r, si, self.eps) {
                    return true;
                }
            }
        }
        if self.params.wall_candidates && self.domain.signed_distance(cc) < reach {
            let mut pts: SmallVec<[DVec2; 4]> = SmallVec::new();
            self.wall_tangent_points(cc, rc, r, &mut pts);
            return pts.iter().any(|&p| self.fits(p, r) && !nb.collides(p, r, usize::MAX, self.eps));
        }
        false
    }

    /// Insert a particle in the pack, the grid, the front queue and the mesh.
    /// Returns the new particle's id. New polygons get their holes registered (IS) and may
    /// trigger a relocation (OLS).
    pub(crate) fn insert(&mut self, p: DVec2, r: f64, contacts: &[u32]) -> u32 {
        let id = self.insert_plain(p, r, contacts);
        if !self.relocating {
            let created = std::mem::take(&mut self.last_created);
            if self.track_holes {
                let destroyed: SmallVec<[u32; 1]> = self.last_host.into_iter().collect();
                self.update_holes(&created, &destroyed);
            }
            if self.params.outer_loop_strategy && !self.post_processing {
                self.maybe_relocate(id, &created);
            }
            self.last_created = created;
        }
        id
    }

    /// Insert without the IS/OLS reactions; `last_created` / `last_host` tell what changed.
    pub(crate) fn insert_plain(&mut self, p: DVec2, r: f64, contacts: &[u32]) -> u32 {
        self.epoch += 1;
        let id = self.push_particle(p, r);
        if self.fixed > 0 {
            return self.insert_beside_halo(id, contacts);
        }
        let (host, created) = self.mesh.insert_vertex(id, contacts, &self.centers, &self.radii);
        self.last_host = (host != OUTER && !created.is_empty()).then_some(host);
        self.last_created.clear();
        self.last_created.extend_from_slice(&created);
        id
    }

    /// The generation loop (Algorithm 2) with the front removal logic (Algorithm 3).
    pub(crate) fn generate(&mut self, psd: &Psd, rng: &mut Rng, progress: &dyn Progress, expected: u64) -> bool {
        let t0 = Instant::now();
        let mut interrupted = false;
        while let Some(&cur) = self.fronts.front() {
            self.stats.iterations += 1;
            if self.stats.iterations % 4096 == 0 {
                progress.update("generation", self.centers.len() as u64, expected);
                if progress.cancelled() {
                    interrupted = true;
                    break;
                }
            }
            if !self.alive[cur as usize] {
                self.fronts.pop_front();
                continue;
            }
            let r_new = self.queues.next(psd, rng);
            if self.params.internal_strategy && self.try_hole(r_new) {
                // IS: the radius went into a polygon hole; the front stays as it is
                self.queues.flush();
                continue;
            }
            if !(self.head.valid && self.head.front == cur && self.head.epoch == self.epoch) {
                self.head = HeadCache { front: cur, epoch: self.epoch, valid: true, fail_r: f64::INFINITY, room: None };
            }
            // the shortcut loses `has_border`, which only the thesis's rule needs
            let (n_valid, has_border) = if self.params.room_rejections > 0 && r_new >= self.head.fail_r {
                (0, false)
            } else {
                self.try_front(cur, r_new)
            };
            if n_valid == 0 {
                self.head.fail_r = self.head.fail_r.min(r_new);
            }
            if n_valid > 0 {
                self.queues.flush();
            } else {
                self.stats.rejected_radii += 1;
                self.queues.newly.push(r_new);
                if self.queues.newly.len() > self.params.max_queue_size {
                    self.queues.flush();
                }
            }
            if n_valid < 2 {
                let p = self.params;
                let rej = self.rejections[cur as usize];
                let remove = if p.room_rejections > 0 {
                    // grainpack: keep a front while it has room for the smallest disk
                    let budget = p.room_rejections.max(if has_border { p.max_rejections } else { 0 });
                    !(rej < budget && self.head_has_room(cur))
                } else if p.max_rejections > 0 && has_border {
                    // Algorithm 3: spare a front whose candidates hit the boundary
                    rej >= p.max_rejections
                } else {
                    true
                };
                if !remove {
                    self.rejections[cur as usize] += 1;
                }
                if remove {
                    self.fronts.pop_front();
                    self.stats.front_removals += 1;
                }
            }
        }
        self.stats.generation_s += t0.elapsed().as_secs_f64();
        interrupted
    }

    pub(crate) fn finish(mut self, partial: bool) -> Packing2 {
        if self.alive.iter().any(|a| !a) {
            // particles withdrawn by OLS and never placed again: drop them, renumber the rest
            let mut map = vec![u32::MAX; self.alive.len()];
            let mut next = 0u32;
            for (i, &a) in self.alive.iter().enumerate() {
                if a {
                    map[i] = next;
                    next += 1;
                }
            }
            fn keep<T: Copy>(v: &[T], alive: &[bool]) -> Vec<T> {
                v.iter().zip(alive).filter(|(_, &a)| a).map(|(x, _)| *x).collect()
            }
            self.centers = keep(&self.centers, &self.alive);
            self.radii = keep(&self.radii, &self.alive);
            self.mesh = self.mesh.renumbered(&map);
            self.first = map[self.first as usize];
        }
        self.stats.queue_prev = self.queues.prev.len();
        self.stats.queue_new = self.queues.newly.len();
        self.stats.queue_prev_max = self.queues.prev_max;
        let hole_faces = self.domain_hole_faces();
        Packing2 {
            centers: self.centers,
            radii: self.radii,
            mesh: self.mesh,
            first: self.first,
            stats: self.stats,
            partial,
            hole_faces,
        }
    }
}

/// Pack disks into `domain` following `psd` with the advancing front.
///
/// The run is deterministic for a given generator state. On cancellation through
/// `progress`, the packing so far is returned with `partial = true`.
pub fn pack_advancing_front(
    domain: &dyn Domain2,
    psd: &Psd,
    params: &AfParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<Packing2, CoreError> {
    if psd.dimension() != 2 {
        return Err(CoreError::param("dimension", "the advancing front packs disks: dimension must be 2"));
    }
    let cell = domain.periodicity();
    let narrow = cell.lengths().iter().copied().fold(f64::INFINITY, f64::min);
    if cell.is_periodic() && narrow < PERIODIC_MIN_SIDE_RADII * psd.r_max() {
        return Err(CoreError::param(
            "domain.max",
            format!(
                "the periodic cell is {narrow} wide, under {PERIODIC_MIN_SIDE_RADII} largest radii ({}): a disk would \
                 touch two images of one particle",
                PERIODIC_MIN_SIDE_RADII * psd.r_max()
            ),
        ));
    }
    let mut st = AfState::new(domain, psd, params);
    st.place_seeds(psd, rng)?;
    let expected = (domain.area() * 0.9 / psd.mean_measure()).ceil() as u64;
    let mut interrupted = st.generate(psd, rng, progress, expected);
    // a torus has no necks for the front to stop behind: nothing to reseed
    if !interrupted && params.reseed && !st.cell.is_periodic() {
        interrupted = st.reseed(psd, rng, progress, expected);
    }
    progress.update("generation", st.centers.len() as u64, st.centers.len() as u64);
    st.close_periodic_mesh();
    let interrupted = st.post_passes(psd, interrupted, progress);
    Ok(st.finish(interrupted))
}

impl AfState<'_> {
    /// In a periodic cell, the voids left in the outer region once the pack wraps around
    /// the cell become polygons (their holes registered when IS or densification keeps
    /// them), so that the contact mesh tiles the torus.
    pub(crate) fn close_periodic_mesh(&mut self) {
        let created = self.mesh.close_outer_walks(&self.centers, &self.radii);
        if self.track_holes && !created.is_empty() {
            self.update_holes(&created, &[]);
        }
    }

    /// After generation: the boundary strategy and densification the parameters ask for.
    /// Returns whether the run was (or is now) interrupted.
    pub(crate) fn post_passes(&mut self, psd: &Psd, mut interrupted: bool, progress: &dyn Progress) -> bool {
        let params = self.params;
        let st = self;
        st.post_processing = true;
        if !interrupted && params.boundary_strategy {
            let t = Instant::now();
            let lo = params.boundary_min_radius.unwrap_or(psd.r_min());
            st.stats.boundary_insertions += st.boundary_strategy(lo) as u64;
            st.stats.boundary_s += t.elapsed().as_secs_f64();
            interrupted = progress.cancelled();
        }
        if let (false, Some(d)) = (interrupted, params.densify) {
            let t = Instant::now();
            st.stats.pre_densify_n = st.alive.iter().filter(|&&a| a).count() as u64;
            st.stats.pre_densify_mean_radius =
                st.radii.iter().zip(&st.alive).filter(|(_, &a)| a).map(|(r, _)| *r).sum::<f64>()
                    / st.stats.pre_densify_n.max(1) as f64;
            // the thesis fills holes and the boundary down to the same Br_min (Table 6.15)
            let lo = d.boundary_min_radius.or(params.boundary_min_radius).unwrap_or(psd.r_min());
            // holes, then the boundary; the boundary disks close new polygons whose holes the
            // next round fills, until a round adds nothing
            for _ in 0..8 {
                let h = if d.holes { st.densify_holes(lo, psd.r_max()) } else { 0 };
                let b = st.boundary_strategy(lo);
                st.stats.densify_hole_insertions += h as u64;
                st.stats.densify_boundary_insertions += b as u64;
                if h + b == 0 || progress.cancelled() {
                    break;
                }
            }
            st.stats.densify_s += t.elapsed().as_secs_f64();
            interrupted = progress.cancelled();
        }
        interrupted
    }
}
