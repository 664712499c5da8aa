//! Boundary strategy (BS, seed thesis section 5.3).
//!
//! Each pass walks the outer loop of the contact mesh near the container walls, and the
//! polygons that walk around holes of the domain (whose void borders a hole's wall). For every
//! pair of consecutive particles `(a, b)`, and every pair at the ends of a consecutive
//! triplet `(a, b, c)` (which reaches into concave notches), the disk tangent to both on
//! the outer side is grown from the smallest radius at which it exists until it touches
//! the wall: the root of `f(r) = d(center(r)) - r`, with `d` the domain's signed distance
//! and `center(r)` the intersection of the halos `(a, r_a + r)` and `(b, r_b + r)` on the
//! outer side. Disks that would collide, or whose root is below the minimum radius or above
//! `r_max`, are discarded. The survivors are inserted largest first, each re-checked
//! against the disks inserted before it; passes repeat until one adds nothing.

use super::advancing_front::AfState;
use super::neighborhood::{Fit, Neighborhood};
use crate::geometry::{halo_intersection, DVec2, HaloIntersection};
use crate::mesh::OUTER;
use smallvec::SmallVec;

/// Samples of `f` on the radius range used to bracket its first root.
const BRACKET_SAMPLES: usize = 16;
/// Bisection steps (the bracket shrinks by 2^-60: below the f64 resolution of the radius).
const BISECTIONS: usize = 60;
/// Passes over the outer loop at most.
const MAX_PASSES: usize = 1000;

/// A disk tangent to particles `a`, `b` and to the wall.
#[derive(Debug, Clone, Copy)]
struct WallDisk {
    p: DVec2,
    r: f64,
    a: u32,
    b: u32,
    /// The face the disk goes into: the outer region, or a polygon around a domain hole.
    face: u32,
}

impl AfState<'_> {
    /// The centre of the disk of radius `r` tangent to `a` and `b` on the left of `a -> b`.
    fn left_center(&self, a: u32, b: u32, r: f64) -> Option<DVec2> {
        let ca = self.centers[a as usize];
        let cb = self.image_near(self.centers[b as usize], ca);
        match halo_intersection(ca, self.radii[a as usize] + r, cb, self.radii[b as usize] + r, 0.0) {
            HaloIntersection::Two(p, _) => Some(p),
            HaloIntersection::One(p) => Some(p),
            HaloIntersection::None => None,
        }
    }

    /// The wall disk of the pair `(a, b)` on the left of `a -> b`, with radius in
    /// `[r_lo, r_max]`: the first root of `f(r) = d(center(r)) - r` from the smallest
    /// radius at which the disk exists. `None` when there is no root in range, the disk
    /// overlaps a particle, or it would not lie in the outer region.
    fn wall_disk(&mut self, a: u32, b: u32, face: u32, r_lo: f64) -> Option<WallDisk> {
        let r_hi = self.r_max;
        let ca = self.centers[a as usize];
        let cb = self.image_near(self.centers[b as usize], ca);
        let d = (cb - ca).length();
        // the halos meet when r >= (d - ra - rb) / 2
        let r_meet = 0.5 * (d - self.radii[a as usize] - self.radii[b as usize]);
        let start = r_lo.max(r_meet * (1.0 + 1e-12) + 1e-15);
        if start > r_hi {
            return None;
        }
        let f = |s: &Self, r: f64| s.left_center(a, b, r).map(|p| s.domain.signed_distance(p) - r);
        let f0 = f(self, start)?;
        if f0 < 0.0 {
            return None; // even the smallest disk crosses the wall
        }
        // first sign change on a grid of radii, then bisection keeping f(lo) >= 0
        let (mut lo, mut hi) = (start, f64::NAN);
        if f0 > 0.0 {
            for k in 1..=BRACKET_SAMPLES {
                let r = start + (r_hi - start) * k as f64 / BRACKET_SAMPLES as f64;
                let fr = f(self, r)?;
                if fr <= 0.0 {
                    hi = r;
                    break;
                }
                lo = r;
            }
            if hi.is_nan() {
                return None; // an r_max disk does not reach the wall: not a wall gap
            }
            for _ in 0..BISECTIONS {
                let mid = 0.5 * (lo + hi);
                if !(mid > lo && mid < hi) {
                    break;
                }
                if f(self, mid)? >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        let r = lo;
        if r < r_lo || r > r_hi {
            return None;
        }
        let p = self.left_center(a, b, r)?;
        if !self.disk_is_free(p, r) {
            return None;
        }
        // in the wall face as seen from both particles
        if self.mesh.face_towards(a, p, &self.centers) != face || self.mesh.face_towards(b, p, &self.centers) != face {
            return None;
        }
        Some(WallDisk { p, r, a, b, face })
    }

    /// Insert `w` if it still fits (re-checked against the particles inserted since it was
    /// computed). Returns whether it went in.
    fn insert_wall_disk(&mut self, w: &WallDisk, nb: &mut Neighborhood) -> bool {
        if !self.alive[w.a as usize] || !self.alive[w.b as usize] || !self.fits(w.p, w.r) {
            return false;
        }
        nb.gather(&self.grid, &self.centers, &self.radii, w.p, w.r + self.mesh_gap_cap + self.eps, self.r_max, w.a);
        let mut contacts: SmallVec<[u32; 8]> = SmallVec::new();
        contacts.push(w.a);
        contacts.push(w.b);
        let skip = nb.index_of(w.b).unwrap_or(usize::MAX);
        let fit = nb.fit(w.p, w.r, skip, self.eps, self.contact_rel, self.mesh_gap_cap, &mut contacts);
        if let Fit::Collides = fit {
            return false;
        }
        let mut kept = contacts.clone();
        if self.mesh.host_and_filter(w.p, &mut kept, &self.centers) != w.face || kept.len() < 2 {
            return false;
        }
        self.insert(w.p, w.r, &contacts);
        true
    }

    /// Fill the gaps between the outer loop (and the polygons around domain holes) and the
    /// container walls with disks tangent to
    /// two particles and the wall, largest first, down to radius `r_lo`, until nothing fits.
    /// Returns the number of disks added.
    pub(crate) fn boundary_strategy(&mut self, r_lo: f64) -> usize {
        if r_lo.is_nan() || r_lo <= 0.0 || r_lo > self.r_max {
            return 0;
        }
        let mut total = 0;
        let mut pairs: Vec<(u32, u32, u32)> = Vec::new();
        let mut disks: Vec<WallDisk> = Vec::new();
        let mut nb = Neighborhood::default();
        for _ in 0..MAX_PASSES {
            // the wall faces: the outer region and the polygons around domain holes
            let hole_faces = self.domain_hole_faces();
            let is_wall = |f: u32| f == OUTER || hole_faces.binary_search(&f).is_ok();
            // pairs of a wall face near the walls: a -> b with the face on its left, and
            // a -> c across the next vertex b -> c of the face
            pairs.clear();
            let reach = 2.0 * self.r_max;
            for v in 0..self.centers.len() as u32 {
                if !self.alive[v as usize] {
                    continue;
                }
                let (cv, rv) = (self.centers[v as usize], self.radii[v as usize]);
                if self.domain.signed_distance(cv) >= rv + reach {
                    continue;
                }
                for e in self.mesh.star(v) {
                    if !is_wall(e.face) {
                        continue;
                    }
                    pairs.push((v, e.to, e.face));
                    let c = self.mesh.next_in_face(v, e.to);
                    if c != v && c != e.to {
                        pairs.push((v, c, e.face));
                    }
                }
            }
            disks.clear();
            for &(a, b, face) in &pairs {
                if let Some(w) = self.wall_disk(a, b, face, r_lo) {
                    disks.push(w);
                }
            }
            disks.sort_by(|x, y| y.r.total_cmp(&x.r).then((x.a, x.b).cmp(&(y.a, y.b))));
            let mut added = 0;
            for w in &disks {
                if self.insert_wall_disk(w, &mut nb) {
                    added += 1;
                }
            }
            total += added;
            if added == 0 {
                break;
            }
        }
        total
    }
}
