//! One tile of a tiled 2D packing ([`crate::tiles`]): the advancing front in the tile's
//! region, grown from the halo of particles its neighbours already placed.
//!
//! The halo particles are fixed: they are obstacles, fronts and vertices of the contact
//! mesh, never withdrawn and not part of the tile's output. They join the mesh as the
//! front reaches them, one contact-connected group at a time, each particle inserted
//! touching at least one vertex already in the mesh, so that the mesh stays one connected
//! planar map as it does in a whole run. New particles must have their centres in the
//! region; they may reach into the neighbours' regions, where the halo keeps them clear.

use super::advancing_front::{AfState, AfStats};
use super::params::AfParams;
use crate::domain::Domain2;
use crate::error::CoreError;
use crate::geometry::DVec2;
use crate::mesh::OUTER;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::Rng;
use smallvec::SmallVec;
use std::collections::BTreeMap;

/// The region a tile's centres must lie in: `lo <= c < hi`, closed above along the axes
/// where `closed` (the container's upper faces).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TileRegion2 {
    pub lo: DVec2,
    pub hi: DVec2,
    pub closed: [bool; 2],
    /// The seams the tile grows from (`[axis][lower, upper]`: the coordinate of the face
    /// of a neighbour packed before): candidates nearest them rank first, so that the
    /// front goes on from the neighbours' surface layer by layer, as a whole run's front
    /// goes on from its seed. All `None`: ranked by the distance to the first particle.
    pub grow_from: [[Option<f64>; 2]; 2],
}

impl TileRegion2 {
    /// Whether centre `p` belongs to the region.
    #[inline]
    pub fn contains(&self, p: DVec2) -> bool {
        let ok = |x: f64, lo: f64, hi: f64, c: bool| x >= lo && (x < hi || (c && x <= hi));
        ok(p.x, self.lo.x, self.hi.x, self.closed[0]) && ok(p.y, self.lo.y, self.hi.y, self.closed[1])
    }

    /// The distance of `p` to the nearest seam it grows from, if any.
    #[inline]
    pub fn growth_distance(&self, p: DVec2) -> Option<f64> {
        let mut best: Option<f64> = None;
        for (a, faces) in self.grow_from.iter().enumerate() {
            for x in faces.iter().flatten() {
                let d = (p[a] - x).abs();
                best = Some(best.map_or(d, |b: f64| b.min(d)));
            }
        }
        best
    }

    /// Distance from `p` to the region's boundary, positive inside.
    #[inline]
    pub fn depth(&self, p: DVec2) -> f64 {
        (p.x - self.lo.x).min(self.hi.x - p.x).min(p.y - self.lo.y).min(self.hi.y - p.y)
    }
}

/// A packed tile: its own particles (the halo left out) and what the merged metrics need.
#[derive(Debug, Clone)]
pub struct TilePacking2 {
    pub centers: Vec<DVec2>,
    pub radii: Vec<f64>,
    pub stats: AfStats,
    /// Polygons of the contact mesh with at least one of the tile's particles, by number
    /// of sides (the polygons among halo particles only were counted by their tiles).
    pub polygon_sides: BTreeMap<usize, usize>,
    /// True when the run was interrupted.
    pub partial: bool,
}

impl AfState<'_> {
    /// Add a halo particle: in the pack and the grid, not a front, not in the mesh yet.
    fn push_fixed(&mut self, p: DVec2, r: f64) {
        let id = self.centers.len() as u32;
        self.centers.push(p);
        self.radii.push(r);
        self.alive.push(true);
        self.grid.insert(id, p);
        self.rejections.push(0);
    }

    /// Whether halo particle `h` is not yet a vertex of the mesh.
    pub(crate) fn detached(&self, h: u32) -> bool {
        h < self.fixed && self.mesh.degree(h) == 0
    }

    /// The particles within mesh-contact range of particle `i` (alive, not `i`).
    fn touching(&self, i: u32) -> SmallVec<[u32; 8]> {
        let (c, r) = (self.centers[i as usize], self.radii[i as usize]);
        let mut out = SmallVec::new();
        let half = r + 2.0 * self.r_max;
        self.grid.for_each_in_box(c - DVec2::splat(half), c + DVec2::splat(half), |q| {
            if q == i || !self.alive[q as usize] {
                return;
            }
            let sum = r + self.radii[q as usize];
            let hi = sum + (self.contact_rel * sum).min(self.mesh_gap_cap);
            if (self.centers[q as usize] - c).length_squared() < hi * hi {
                out.push(q);
            }
        });
        out.sort_unstable();
        out
    }

    /// Insert particle `id` (already in the pack) into the mesh when halo particles are
    /// about: the detached halo particles among `contacts` are left out of its edges and
    /// join the mesh after it, with their groups.
    pub(crate) fn insert_beside_halo(&mut self, id: u32, contacts: &[u32]) -> u32 {
        let (attached, detached): (SmallVec<[u32; 8]>, SmallVec<[u32; 8]>) =
            contacts.iter().copied().partition(|&c| !self.detached(c));
        let (host, created) = self.mesh.insert_vertex(id, &attached, &self.centers, &self.radii);
        self.last_host = (host != OUTER && !created.is_empty()).then_some(host);
        self.last_created.clear();
        self.last_created.extend_from_slice(&created);
        if !self.relocating {
            for h in detached {
                self.join_group(h);
            }
        }
        id
    }

    /// Bring halo particle `h` and every detached halo particle contact-connected to it
    /// into the mesh (breadth first, each touching a vertex already there) and make them
    /// fronts: the tile's front resumes from the surface its neighbours left.
    fn join_group(&mut self, h: u32) {
        let mut queue = std::collections::VecDeque::from([h]);
        while let Some(x) = queue.pop_front() {
            if !self.detached(x) {
                continue;
            }
            let near = self.touching(x);
            let attached: SmallVec<[u32; 8]> = near.iter().copied().filter(|&q| !self.detached(q)).collect();
            if attached.is_empty() {
                continue;
            }
            let (host, created) = self.mesh.insert_vertex(x, &attached, &self.centers, &self.radii);
            if self.mesh.degree(x) == 0 {
                continue;
            }
            if self.track_holes {
                let destroyed: SmallVec<[u32; 1]> =
                    (host != OUTER && !created.is_empty()).then_some(host).into_iter().collect();
                self.update_holes(&created, &destroyed);
            }
            self.epoch += 1;
            self.fronts.push_back(x);
            queue.extend(near.into_iter().filter(|&q| self.detached(q)));
        }
    }

    /// Start the front from the halo (where no seed fits in the region): the halo particle
    /// nearest the region's centre with a halo contact is the first, their contact the
    /// seed edge. Returns false when no halo particle touches another.
    fn start_from_halo(&mut self, centre: DVec2) -> bool {
        let mut order: Vec<u32> = (0..self.fixed).collect();
        order.sort_by(|&a, &b| {
            let da = (self.centers[a as usize] - centre).length_squared();
            let db = (self.centers[b as usize] - centre).length_squared();
            da.total_cmp(&db).then(a.cmp(&b))
        });
        for h in order {
            let Some(&g) = self.touching(h).iter().find(|&&q| q < self.fixed) else { continue };
            self.mesh.add_seed_edge(h, g, &self.centers);
            self.first = h;
            self.fronts.push_back(h);
            self.fronts.push_back(g);
            for q in self.touching(h).into_iter().chain(self.touching(g)) {
                self.join_group(q);
            }
            return true;
        }
        false
    }
}

/// The generation and post-passes of a tile (see [`pack_tile`]): the state with the halo
/// first, and whether the run was interrupted.
fn grow_tile<'a>(
    domain: &'a dyn Domain2,
    psd: &Psd,
    params: &'a AfParams,
    region: TileRegion2,
    halo: &[(DVec2, f64)],
    rng: &mut Rng,
    progress: &dyn Progress,
) -> (AfState<'a>, bool) {
    let mut st = AfState::new(domain, psd, params);
    // the grid over the region and its halo, not the whole container
    let reach = DVec2::splat(crate::tiles::HALO_WIDTH_RMAX * psd.r_max() + 2.0 * psd.r_max());
    st.grid =
        crate::spatial::HashGrid2::new(crate::Aabb2::new(region.lo - reach, region.hi + reach), 2.0 * psd.r_max());
    st.region = Some(region);
    for &(c, r) in halo {
        st.push_fixed(c, r);
    }
    st.fixed = halo.len() as u32;
    // a tile with a halo grows from it, on; one without starts at its centre as a whole
    // run does
    let centre = 0.5 * (region.lo + region.hi);
    let started = st.fixed > 0 && st.start_from_halo(centre);
    if !started {
        let seed = if st.fits(centre, psd.r_min()) && domain.signed_distance(centre) >= psd.r_min() {
            Some(centre)
        } else {
            st.random_seed_point(psd.r_min(), rng)
        };
        if seed.is_none_or(|s| st.place_seeds_at(s, psd, rng).is_err()) {
            st.fronts.clear(); // an empty tile: nothing fits
        }
    }
    let expected = (region.hi - region.lo).element_product() * 0.9 / psd.mean_measure();
    let interrupted = st.generate(psd, rng, progress, expected.ceil() as u64);
    let interrupted = st.post_passes(psd, interrupted, progress);
    (st, interrupted)
}

/// Pack one tile: disks centred in `region` of `domain`, following `psd`, grown from the
/// fixed `halo` particles `(centre, radius)` (none: from seeds in the region, as a whole
/// run starts); the disks centred in `owned` (within `region`) are the tile's. The
/// generator and parameters play their roles as in [`super::pack_advancing_front`]; an
/// empty tile (no disk fits in its part of the container) is not an error.
#[allow(clippy::too_many_arguments)] // the tile's geometry, its halo and the run's settings
pub fn pack_tile(
    domain: &dyn Domain2,
    psd: &Psd,
    params: &AfParams,
    region: TileRegion2,
    owned: TileRegion2,
    halo: &[(DVec2, f64)],
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<TilePacking2, CoreError> {
    if psd.dimension() != 2 {
        return Err(CoreError::param("dimension", "the advancing front packs disks: dimension must be 2"));
    }
    let (st, interrupted) = grow_tile(domain, psd, params, region, halo, rng, progress);
    let fixed = st.fixed as usize;
    let hole_faces = st.domain_hole_faces();
    let kept = |v: u32| (v as usize) < fixed || (st.alive[v as usize] && owned.contains(st.centers[v as usize]));
    // the polygons of the specimen this tile closed: every vertex kept, one of them its own
    let mut polygon_sides = BTreeMap::new();
    for (id, f) in st.mesh.faces() {
        if f.verts.iter().all(|&v| kept(v))
            && f.verts.iter().any(|&v| v as usize >= fixed)
            && hole_faces.binary_search(&id).is_err()
        {
            *polygon_sides.entry(f.sides()).or_insert(0) += 1;
        }
    }
    let p = st.finish(interrupted);
    let (mut centers, mut radii) = (Vec::new(), Vec::new());
    for (c, r) in p.centers[fixed..].iter().zip(&p.radii[fixed..]) {
        if owned.contains(*c) {
            centers.push(*c);
            radii.push(*r);
        }
    }
    Ok(TilePacking2 { centers, radii, stats: p.stats, polygon_sides, partial: p.partial })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Box2;
    use crate::pack2d::{pack_advancing_front, Variant};
    use crate::progress::NoProgress;
    use crate::psd::{Basis, PsdSpec, RadiusDistribution};
    use crate::rng_from_seed;
    use std::f64::consts::PI;

    /// Solid fraction of the disks centred in `[x0, x1) x [y0, y1)`.
    fn density(c: &[DVec2], r: &[f64], x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
        let inside = |p: &DVec2| p.x >= x0 && p.x < x1 && p.y >= y0 && p.y < y1;
        c.iter().zip(r).filter(|(p, _)| inside(p)).map(|(_, q)| PI * q * q).sum::<f64>() / ((x1 - x0) * (y1 - y0))
    }

    #[test]
    fn two_tiles_meet_as_densely_as_one_run() {
        let (w, h) = (60.0, 30.0);
        let dom = Box2::new(DVec2::ZERO, DVec2::new(w, h)).unwrap();
        let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.2, max: 0.4 }, basis: Basis::Number };
        let psd = Psd::new(spec, 2).unwrap();
        for v in [Variant::AFMesh, Variant::AFMeshOLSIS] {
            let params = AfParams::for_variant(v);
            let left = TileRegion2 {
                lo: DVec2::ZERO,
                hi: DVec2::new(w / 2.0, h),
                closed: [false, true],
                grow_from: [[None; 2]; 2],
            };
            let wide = TileRegion2 { hi: DVec2::new(w / 2.0 + 2.4, h), ..left };
            let a = pack_tile(&dom, &psd, &params, wide, left, &[], &mut rng_from_seed(1), &NoProgress).unwrap();
            let halo: Vec<(DVec2, f64)> =
                a.centers.iter().zip(&a.radii).filter(|(c, _)| c.x >= w / 2.0 - 1.0).map(|(c, r)| (*c, *r)).collect();
            let right = TileRegion2 {
                lo: DVec2::new(w / 2.0, 0.0),
                hi: DVec2::new(w, h),
                closed: [true, true],
                grow_from: [[Some(w / 2.0), None], [None; 2]],
            };
            let b = pack_tile(&dom, &psd, &params, right, right, &halo, &mut rng_from_seed(2), &NoProgress).unwrap();
            assert!(a.centers.iter().all(|&c| left.contains(c)) && b.centers.iter().all(|&c| right.contains(c)));
            let c: Vec<DVec2> = a.centers.iter().chain(&b.centers).copied().collect();
            let r: Vec<f64> = a.radii.iter().chain(&b.radii).copied().collect();
            assert!(c.iter().zip(&r).all(|(&p, &q)| dom.contains_disk(p, q, 1e-9)));
            let grid = crate::spatial::HashGrid2::new(dom.bounding_box(), 0.8);
            let mut grid = grid;
            for (i, &p) in c.iter().enumerate() {
                grid.insert(i as u32, p);
            }
            for (i, &p) in c.iter().enumerate() {
                grid.for_each_in_box(p - DVec2::splat(0.8), p + DVec2::splat(0.8), |j| {
                    let j = j as usize;
                    assert!(j == i || (c[j] - p).length() >= r[i] + r[j] - 1e-9, "{v:?}: {i} and {j} overlap");
                });
            }
            let whole = pack_advancing_front(&dom, &psd, &params, &mut rng_from_seed(1), &NoProgress).unwrap();
            let all = |c: &[DVec2], r: &[f64]| density(c, r, 0.0, w, 0.0, h);
            assert!(all(&c, &r) > all(&whole.centers, &whole.radii) - 0.005, "{v:?}");
            // a band of four largest diameters around the seam, away from the walls
            let seam = density(&c, &r, w / 2.0 - 1.6, w / 2.0 + 1.6, 3.2, h - 3.2);
            let inner = density(&c, &r, 3.2, w / 2.0 - 1.6, 3.2, h - 3.2);
            assert!((seam - inner).abs() < 0.015, "{v:?}: seam {seam} interior {inner}");
        }
    }

    #[test]
    fn a_tile_enclosed_by_its_halo_keeps_a_consistent_mesh() {
        // the last phase's tile: packed neighbours on every side, so the halo closes a ring
        // of the mesh around the tile, a polygon as long as the tile's perimeter, which the
        // tile's disks then split one by one
        let w = 60.0;
        let dom = Box2::new(DVec2::ZERO, DVec2::new(w, w)).unwrap();
        let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.2, max: 0.4 }, basis: Basis::Number };
        let psd = Psd::new(spec, 2).unwrap();
        for v in [Variant::AFMesh, Variant::AFMeshOLSIS] {
            let params = AfParams::for_variant(v);
            let whole = pack_advancing_front(&dom, &psd, &params, &mut rng_from_seed(3), &NoProgress).unwrap();
            let (lo, hi) = (DVec2::splat(20.0), DVec2::splat(40.0));
            let outside = |c: DVec2| c.x < lo.x || c.y < lo.y || c.x >= hi.x || c.y >= hi.y;
            let near = |c: DVec2| c.cmpgt(lo - 1.0).all() && c.cmplt(hi + 1.0).all();
            let halo: Vec<(DVec2, f64)> = whole
                .centers
                .iter()
                .zip(&whole.radii)
                .filter(|(c, _)| outside(**c) && near(**c))
                .map(|(c, r)| (*c, *r))
                .collect();
            let region = TileRegion2 {
                lo,
                hi,
                closed: [false; 2],
                grow_from: [[Some(lo.x), Some(hi.x)], [Some(lo.y), Some(hi.y)]],
            };
            let (st, partial) = grow_tile(&dom, &psd, &params, region, &halo, &mut rng_from_seed(4), &NoProgress);
            assert!(!partial);
            st.mesh.check(&st.centers).unwrap();
            let longest = st.mesh.faces().map(|(_, f)| f.sides()).max().unwrap();
            let own = st.centers.len() - halo.len();
            assert!(own > 1000, "{own} disks");
            // the ring polygon was long and is gone: what is left are the tile's voids
            assert!(longest < crate::mesh::SPLICE_MIN_SIDES, "a polygon of {longest} sides is left");
            let c = &st.centers[halo.len()..];
            let r = &st.radii[halo.len()..];
            let d = density(c, r, lo.x + 1.0, hi.x - 1.0, lo.y + 1.0, hi.y - 1.0);
            assert!(d > 0.80, "density {d}");
        }
    }
}
