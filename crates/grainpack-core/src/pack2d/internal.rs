//! Internal strategy (IS, seed thesis section 5.1): polygon holes registered as polygons
//! are created, queried by radius, filled during generation.
//!
//! The hole of a polygon is the largest disk tangent to three of its particles (a circle of
//! Apollonius, [`super::apollonius::tangent_circles`]) whose centre lies inside the polygon
//! and which overlaps no particle; it is registered when its radius is at least the
//! smallest radius of the distribution, capped at the largest (a larger hole takes a disk
//! of `r_max` tangent to two of its three particles). The set is ordered by radius so that
//! a drawn radius finds, in `O(log n)`, the smallest hole that can take it.
//!
//! Holes are only meaningful for polygons that do not enclose a hole of the domain (a
//! polygon walking around an obstacle of a multiply-connected container has no void to
//! fill there): such polygons are skipped here and by OLS
//! ([`AfState::encloses_domain_hole`], from the domain's hole points).

use super::advancing_front::AfState;
use super::apollonius::tangent_circles;
use super::neighborhood::{Fit, Neighborhood};
use crate::geometry::{halo_intersection, DVec2};
use crate::polygon_contains::polygon_contains;
use smallvec::SmallVec;
use std::collections::BTreeMap;

/// Polygons with up to this many distinct particles try every triplet.
const ALL_TRIPLETS_MAX: usize = 16;
/// Larger polygons try every (edge, vertex) triplet up to this size, and only the vertices
/// within [`TRIPLET_WINDOW`] walk positions of the edge beyond it.
const EDGE_TRIPLETS_MAX: usize = 96;
const TRIPLET_WINDOW: usize = 24;
/// Holes tried per IS query before giving up on the drawn radius.
const HOLE_TRIES: usize = 4;

/// The largest disk a polygon admits: tangent to the particles of `triplet`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Hole {
    /// Polygon (face id of the contact mesh).
    pub face: u32,
    /// Registered radius: `min(tangent_radius, r_max)`.
    pub radius: f64,
    /// Radius and centre of the circle tangent to the triplet.
    pub tangent_radius: f64,
    pub center: DVec2,
    pub triplet: [u32; 3],
}

/// Total order key of a radius: the bits of a positive finite `f64` sort like the value.
#[inline]
fn radius_key(r: f64) -> u64 {
    debug_assert!(r >= 0.0 && r.is_finite());
    r.to_bits()
}

const NO_KEY: u64 = u64::MAX; // a NaN pattern: never the key of a radius

/// The set of polygon holes, sorted by the radius of the largest disk they admit.
#[derive(Debug, Clone, Default)]
pub(crate) struct HoleSet {
    by_radius: BTreeMap<(u64, u32), Hole>,
    /// Face id -> radius key of its hole ([`NO_KEY`] when it has none).
    key_of: Vec<u64>,
    /// Smallest tangent radius registered; `None` = the distribution's `r_min`.
    pub min_radius: Option<f64>,
    /// Scratch space, reused across queries.
    nb: Neighborhood,
    cands: Vec<(f64, DVec2, [u32; 3])>,
}

impl PartialEq for HoleSet {
    fn eq(&self, other: &Self) -> bool {
        self.by_radius == other.by_radius && self.min_radius == other.min_radius
    }
}

impl HoleSet {
    /// Number of registered holes.
    #[allow(dead_code)] // tests; OLS bookkeeping
    pub fn len(&self) -> usize {
        self.by_radius.len()
    }
    /// Whether no hole is registered.
    #[allow(dead_code)] // tests; OLS bookkeeping
    pub fn is_empty(&self) -> bool {
        self.by_radius.is_empty()
    }
    /// Forget every hole.
    pub fn clear(&mut self) {
        self.by_radius.clear();
        self.key_of.clear();
    }
    /// The hole of polygon `face`.
    #[allow(dead_code)] // tests; OLS bookkeeping
    pub fn get(&self, face: u32) -> Option<&Hole> {
        let k = *self.key_of.get(face as usize)?;
        if k == NO_KEY {
            return None;
        }
        self.by_radius.get(&(k, face))
    }
    /// Register `h`, replacing the hole of its polygon.
    pub fn insert(&mut self, h: Hole) {
        self.remove(h.face);
        let k = radius_key(h.radius);
        let i = h.face as usize;
        if self.key_of.len() <= i {
            self.key_of.resize(i + 1, NO_KEY);
        }
        self.key_of[i] = k;
        self.by_radius.insert((k, h.face), h);
    }
    /// Drop the hole of polygon `face`, if any.
    pub fn remove(&mut self, face: u32) -> Option<Hole> {
        let slot = self.key_of.get_mut(face as usize)?;
        let k = std::mem::replace(slot, NO_KEY);
        if k == NO_KEY {
            return None;
        }
        self.by_radius.remove(&(k, face))
    }
    /// The hole with the largest radius (ties: the largest face id).
    pub fn largest(&self) -> Option<&Hole> {
        self.by_radius.last_key_value().map(|(_, h)| h)
    }
    /// The hole with the smallest radius at least `r` (ties: the smallest face id).
    pub fn smallest_at_least(&self, r: f64) -> Option<&Hole> {
        self.by_radius.range((radius_key(r.max(0.0)), 0)..).next().map(|(_, h)| h)
    }
    /// Holes in increasing radius.
    #[allow(dead_code)] // tests; OLS bookkeeping
    pub fn iter(&self) -> impl Iterator<Item = &Hole> {
        self.by_radius.values()
    }
}

impl AfState<'_> {
    /// Register the holes of the polygons `created` and forget those of `destroyed`.
    pub(crate) fn update_holes(&mut self, created: &[u32], destroyed: &[u32]) {
        // a created polygon may reuse the id of a destroyed one: drop first, then register
        for &f in destroyed.iter().chain(created) {
            self.holes.remove(f);
        }
        for &f in created {
            if let Some(h) = self.compute_hole(f) {
                self.holes.insert(h);
            }
        }
    }

    /// Whether a disk at `p` of radius `r` overlaps no live particle beyond `eps`.
    pub(crate) fn disk_is_free(&self, p: DVec2, r: f64) -> bool {
        let mut free = true;
        let (centers, radii, alive, eps) = (&self.centers, &self.radii, &self.alive, self.eps);
        let reach = DVec2::splat(r + self.r_max + eps);
        self.grid.for_each_image_in_box(p - reach, p + reach, |q, shift| {
            let q = q as usize;
            if free && alive[q] {
                let lo = r + radii[q] - eps;
                if lo > 0.0 && (centers[q] + shift - p).length_squared() < lo * lo {
                    free = false;
                }
            }
        });
        free
    }

    /// The hole of polygon `face`: the largest valid circle tangent to three of its
    /// particles, if at least the registration radius.
    pub(crate) fn compute_hole(&mut self, face: u32) -> Option<Hole> {
        let min_r = self.holes.min_radius.unwrap_or(self.r_min);
        let f = self.mesh.face(face)?;
        // A free disk inside the polygon lies in its void (the polygon less the vertex
        // sectors), so a void smaller than the smallest disk holds none: most triangles.
        if f.area - f.solid < std::f64::consts::PI * min_r * min_r {
            return None;
        }
        if self.encloses_domain_hole(face) {
            return None;
        }
        let walk: SmallVec<[u32; 16]> = f.verts.iter().copied().collect();
        // the polygon's corners unwrapped along its walk (in a periodic cell it may cross a
        // side; in open space, the centres themselves)
        let mut poly: SmallVec<[DVec2; 16]> = SmallVec::new();
        for &v in &walk {
            let c = self.centers[v as usize];
            poly.push(poly.last().map_or(c, |&prev| self.image_near(c, prev)));
        }
        let mut uniq: SmallVec<[u32; 16]> = SmallVec::new();
        for &v in &walk {
            if !uniq.contains(&v) {
                uniq.push(v);
            }
        }
        let n = uniq.len();
        if n < 3 {
            return None;
        }
        let mut cands = std::mem::take(&mut self.holes.cands);
        cands.clear();
        let radii = &self.radii;
        let (centers, periodic) = (&self.centers, self.cell.is_periodic());
        let at = |v: u32| {
            if periodic {
                poly[walk.iter().position(|&u| u == v).expect("a vertex of the walk")]
            } else {
                centers[v as usize]
            }
        };
        let mut consider = |t: [u32; 3]| {
            let c = t.map(|v| (at(v), radii[v as usize]));
            for (x, r) in tangent_circles(c) {
                if r >= min_r && polygon_contains(&poly, x) {
                    cands.push((r, x, t));
                }
            }
        };
        if n <= ALL_TRIPLETS_MAX {
            for i in 0..n {
                for j in i + 1..n {
                    for k in j + 1..n {
                        consider([uniq[i], uniq[j], uniq[k]]);
                    }
                }
            }
        } else {
            // the largest disk touching an edge's two particles is bounded by a third one
            // (thesis, Figure 5.1): every edge with every (nearby) vertex of the walk
            // (vertex offsets from the edge's first end: 2 .. m - 1 for all; within
            // TRIPLET_WINDOW ahead of the edge or behind it for the largest polygons)
            let m = walk.len();
            let all = n <= EDGE_TRIPLETS_MAX || m <= 2 * TRIPLET_WINDOW + 2;
            for i in 0..m {
                let (a, b) = (walk[i], walk[(i + 1) % m]);
                if a == b {
                    continue;
                }
                for s in 2..m {
                    if !all && s > TRIPLET_WINDOW + 1 && s < m - TRIPLET_WINDOW {
                        continue;
                    }
                    let c = walk[(i + s) % m];
                    if c != a && c != b {
                        consider([a, b, c]);
                    }
                }
            }
        }
        // largest first; the first free one is the hole (deterministic order on ties)
        cands.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.2.cmp(&b.2)));
        let mut hole = None;
        for &(r, x, t) in &cands {
            if self.depth(x) > 0.0 && self.disk_is_free(x, r) {
                hole = Some(Hole { face, radius: r.min(self.r_max), tangent_radius: r, center: x, triplet: t });
                break;
            }
        }
        self.holes.cands = cands;
        hole
    }

    /// The contacts of a disk at `p` of radius `r` whose first contact is `first` (and
    /// second `second`, when given): `None` when it collides.
    fn hole_contacts(&mut self, p: DVec2, r: f64, first: u32, second: Option<u32>) -> Option<SmallVec<[u32; 8]>> {
        let mut nb = std::mem::take(&mut self.holes.nb);
        nb.gather(&self.grid, &self.centers, &self.radii, p, r + self.mesh_gap_cap + self.eps, self.r_max, first);
        let mut contacts: SmallVec<[u32; 8]> = SmallVec::new();
        contacts.push(first);
        let skip = match second {
            Some(s) => {
                contacts.push(s);
                nb.index_of(s).unwrap_or(usize::MAX)
            }
            None => usize::MAX,
        };
        // dead particles (withdrawn by OLS) are not in the grid
        let fit = nb.fit(p, r, skip, self.eps, self.contact_rel, self.mesh_gap_cap, &mut contacts);
        self.holes.nb = nb;
        match fit {
            Fit::Collides => None,
            Fit::Free => Some(contacts),
        }
    }

    /// Whether the hole is still usable: its polygon alive and its particles alive.
    fn hole_is_current(&self, h: &Hole) -> bool {
        self.mesh.face(h.face).is_some() && h.triplet.iter().all(|&v| self.alive[v as usize])
    }

    /// The best position for a disk of radius `r` in hole `h`: tangent to two particles of
    /// the triplet, inside the domain, free, hosted by the hole's polygon with at least two
    /// contacts on it; most contacts first, then closest to the tangent circle's centre.
    pub(crate) fn hole_position(&mut self, h: &Hole, r: f64) -> Option<(DVec2, SmallVec<[u32; 8]>)> {
        if !self.hole_is_current(h) {
            return None;
        }
        let mut best: Option<(DVec2, SmallVec<[u32; 8]>)> = None;
        let t = h.triplet;
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let (a, b) = (t[i], t[j]);
            let ca = self.image_near(self.centers[a as usize], h.center);
            let cb = self.image_near(self.centers[b as usize], ca);
            for p in
                halo_intersection(ca, self.radii[a as usize] + r, cb, self.radii[b as usize] + r, self.eps).points()
            {
                if !self.fits(p, r) {
                    continue;
                }
                let Some(mut contacts) = self.hole_contacts(p, r, a, Some(b)) else { continue };
                if self.mesh.host_and_filter(p, &mut contacts, &self.centers) != h.face || contacts.len() < 2 {
                    continue;
                }
                let better = match &best {
                    None => true,
                    Some((q, cq)) => {
                        contacts.len() > cq.len()
                            || (contacts.len() == cq.len()
                                && (p - h.center).length_squared() < (*q - h.center).length_squared())
                    }
                };
                if better {
                    best = Some((p, contacts));
                }
            }
        }
        best
    }

    /// The tangent circle of hole `h` itself, if it is still free and inside: its contacts.
    pub(crate) fn hole_exact(&mut self, h: &Hole) -> Option<SmallVec<[u32; 8]>> {
        if !self.hole_is_current(h) || !self.fits(h.center, h.tangent_radius) {
            return None;
        }
        let mut contacts = self.hole_contacts(h.center, h.tangent_radius, h.triplet[0], None)?;
        if self.mesh.host_and_filter(h.center, &mut contacts, &self.centers) != h.face || contacts.len() < 2 {
            return None;
        }
        Some(contacts)
    }

    /// IS: place a disk of radius `r` in a registered hole; true when one was inserted.
    ///
    /// The smallest hole that can take `r` is tried first ("a valid hole with a radius
    /// value close to r_new"); a hole that gives no valid position is dropped and the next
    /// larger one tried, a few times.
    pub(crate) fn try_hole(&mut self, r: f64) -> bool {
        for _ in 0..HOLE_TRIES {
            let Some(h) = self.holes.smallest_at_least(r).copied() else { return false };
            self.holes.remove(h.face);
            if let Some((p, contacts)) = self.hole_position(&h, r) {
                self.insert(p, r, &contacts);
                self.stats.hole_insertions += 1;
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hole(face: u32, r: f64) -> Hole {
        Hole { face, radius: r, tangent_radius: r, center: DVec2::ZERO, triplet: [0, 1, 2] }
    }

    use crate::domain::Box2;
    use crate::pack2d::params::{AfParams, Variant};
    use crate::psd::{Basis, Psd, PsdSpec, RadiusDistribution};

    /// Six disks of radius 1.5 on a ring of radius 3 around the origin: a hexagon whose
    /// hole is the radius-1.5 circle at the centre.
    fn hexagon<'a>(dom: &'a Box2, psd: &Psd, params: &'a AfParams) -> AfState<'a> {
        let mut st = AfState::new(dom, psd, params);
        let ring = |i: u32| {
            let a = i as f64 * std::f64::consts::TAU / 6.0;
            DVec2::new(3.0 * a.cos(), 3.0 * a.sin())
        };
        st.insert(ring(0), 1.5, &[]);
        for i in 1..5 {
            st.insert(ring(i), 1.5, &[i - 1]);
        }
        assert!(st.holes.is_empty());
        st.insert(ring(5), 1.5, &[4, 0]);
        st
    }

    #[test]
    fn hexagon_hole_is_registered_and_filled() {
        let dom = Box2::new(DVec2::splat(-10.0), DVec2::splat(10.0)).unwrap();
        let psd = Psd::new(
            PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.5, max: 1.5 }, basis: Basis::Number },
            2,
        )
        .unwrap();
        let params = AfParams::for_variant(Variant::AFMeshIS);
        let mut st = hexagon(&dom, &psd, &params);
        assert_eq!(st.mesh.polygon_count(), 1);
        let face = st.mesh.faces().next().unwrap().0;
        assert_eq!(st.holes.len(), 1);
        let h = *st.holes.get(face).unwrap();
        assert!((h.tangent_radius - 1.5).abs() < 1e-12 && h.center.length() < 1e-12, "{h:?}");
        assert_eq!(h.radius, 1.5);
        // larger than every hole: no insertion
        assert!(!st.try_hole(1.6));
        assert_eq!(st.centers.len(), 6);
        // a radius-1 disk goes in, tangent to two ring disks, and splits the hexagon
        assert!(st.try_hole(1.0));
        assert_eq!(st.stats.hole_insertions, 1);
        let (p, r) = (st.centers[6], st.radii[6]);
        assert_eq!(r, 1.0);
        let touching = (0..6).filter(|&i| ((st.centers[i] - p).length() - 2.5).abs() < 1e-9).count();
        assert_eq!(touching, 2);
        assert!(st.mesh.face(face).is_none_or(|f| f.verts.contains(&6)));
        assert_eq!(st.mesh.polygon_count(), 2);
        st.mesh.check(&st.centers).unwrap();
        // the hexagon's hole is gone; the pieces have their own (smaller) holes
        for h in st.holes.iter() {
            assert!(h.tangent_radius < 1.5 - 1e-6);
            assert!(h.triplet.contains(&6) || st.mesh.face(h.face).unwrap().verts.contains(&6));
        }
    }

    #[test]
    fn hole_avoids_a_particle_dangling_inside() {
        let dom = Box2::new(DVec2::splat(-10.0), DVec2::splat(10.0)).unwrap();
        let psd = Psd::new(
            PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.2, max: 1.5 }, basis: Basis::Number },
            2,
        )
        .unwrap();
        let params = AfParams::for_variant(Variant::AFMeshIS);
        let mut st = hexagon(&dom, &psd, &params);
        let face = st.mesh.faces().next().unwrap().0;
        // a disk hanging from ring disk 0 into the hexagon: the face keeps its id
        st.insert(DVec2::new(1.0, 0.0), 0.5, &[0]);
        assert_eq!(st.mesh.faces().next().unwrap().0, face);
        assert!(st.mesh.face(face).unwrap().verts.contains(&6));
        let h = st.compute_hole(face).unwrap();
        assert!(h.tangent_radius < 1.5 - 0.1, "{h:?}");
        for i in 0..7 {
            let gap = (st.centers[i] - h.center).length() - st.radii[i] - h.tangent_radius;
            assert!(gap > -1e-9, "hole overlaps {i} by {}", -gap);
        }
        // it touches three particles
        let touching = (0..7)
            .filter(|&i| ((st.centers[i] - h.center).length() - st.radii[i] - h.tangent_radius).abs() < 1e-9)
            .count();
        assert!(touching >= 3, "{h:?}");
    }

    #[test]
    fn densify_fills_the_hexagon_largest_first() {
        let dom = Box2::new(DVec2::splat(-10.0), DVec2::splat(10.0)).unwrap();
        let psd = Psd::new(
            PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.1, max: 1.5 }, basis: Basis::Number },
            2,
        )
        .unwrap();
        let params = AfParams::for_variant(Variant::AFMesh);
        let mut st = hexagon(&dom, &psd, &params);
        assert!(st.holes.is_empty()); // no IS: nothing tracked
        let added = st.densify_holes(0.1, 1.5);
        // the centre disk (six contacts), then the inner Soddy circle of each of the six
        // triangles of touching radius-1.5 disks: r = 1.5 / (3 + 2 sqrt 3)
        assert_eq!(st.radii[6], 1.5);
        assert!(st.centers[6].length() < 1e-12);
        for v in 0..6 {
            assert!(st.mesh.star(6).iter().any(|e| e.to == v), "centre disk not touching {v}");
        }
        let soddy = 1.5 / (3.0 + 2.0 * 3f64.sqrt());
        for i in 7..13 {
            assert!((st.radii[i] - soddy).abs() < 1e-12, "{i}: {}", st.radii[i]);
        }
        // the next generation, tangent to two ring disks and a Soddy circle, is below 0.1
        assert_eq!(added, 7);
        assert!(st.radii.iter().all(|&r| r >= 0.1));
        st.mesh.check(&st.centers).unwrap();
        // nothing of radius >= 0.1 is left: every remaining registered hole is smaller
        assert!(st.holes.largest().is_none_or(|h| h.tangent_radius < 0.1));
        for i in 0..st.centers.len() {
            for j in i + 1..st.centers.len() {
                let gap = (st.centers[i] - st.centers[j]).length() - st.radii[i] - st.radii[j];
                assert!(gap > -st.eps, "{i} {j} {gap}");
            }
        }
        // going on to 0.05 adds that generation (18 disks of radius 0.094) and the next
        // (18 disks of 0.051 between two ring disks and one of those)
        let more = st.densify_holes(0.05, 1.5);
        assert_eq!(more, 36, "{:?}", &st.radii[13..]);
        assert!(st.radii[13..].iter().all(|&r| (0.05..0.1).contains(&r)));
        st.mesh.check(&st.centers).unwrap();
    }

    #[test]
    fn hole_set_orders_by_radius_and_drops_by_face() {
        let mut s = HoleSet::default();
        for (f, r) in [(3, 0.2), (0, 0.07), (9, 0.42), (4, 0.2), (1, 0.1)] {
            s.insert(hole(f, r));
        }
        assert_eq!(s.len(), 5);
        assert_eq!(s.largest().unwrap().face, 9);
        assert_eq!(s.smallest_at_least(0.15).unwrap().face, 3);
        assert_eq!(s.smallest_at_least(0.2).unwrap().face, 3);
        assert_eq!(s.smallest_at_least(0.05).unwrap().face, 0);
        assert!(s.smallest_at_least(0.5).is_none());
        // re-registering a face replaces its hole
        s.insert(hole(3, 0.3));
        assert_eq!(s.len(), 5);
        assert_eq!(s.smallest_at_least(0.15).unwrap().face, 4);
        assert_eq!(s.remove(4).unwrap().radius, 0.2);
        assert!(s.remove(4).is_none());
        assert_eq!(s.smallest_at_least(0.15).unwrap().face, 3);
        assert!(s.get(3).is_some() && s.get(4).is_none() && s.get(1000).is_none());
        let radii: Vec<f64> = s.iter().map(|h| h.radius).collect();
        assert_eq!(radii, vec![0.07, 0.1, 0.3, 0.42]);
        s.clear();
        assert!(s.is_empty() && s.largest().is_none());
    }
}
