//! The boundary of a polygonal domain as a flat set of directed segments, with the normals
//! that give the sign of a distance.
//!
//! Rings are oriented so that the domain lies to the left of every segment (outer rings
//! counter-clockwise, holes clockwise, as [`crate::domain::Outline::normalize`] leaves
//! them). The sign of the distance to the closest segment comes from the outward normal of
//! the closest feature: the segment's own normal when the closest point is inside the
//! segment, the angle-weighted pseudo-normal of the vertex (the normalised sum of the two
//! edge normals, which in 2D weighs both sides equally) when it is an endpoint. This is
//! exact whichever of several equally close features is taken.
//!
//! An R*-tree (`rstar`) over the segments answers the nearest-segment and
//! segments-within-a-distance queries that building the distance field needs.

use crate::geometry::{Aabb2, DVec2};
use rstar::primitives::{GeomWithData, Line};
use rstar::RTree;

/// A segment in the R*-tree, tagged with its index.
type IndexedLine = GeomWithData<Line<[f64; 2]>, u32>;

/// The directed boundary segments of a domain.
#[derive(Debug, Clone, Default)]
pub struct Segments {
    /// Start points.
    a: Vec<DVec2>,
    /// `b - a`.
    d: Vec<DVec2>,
    /// `1 / |b - a|^2`.
    inv_len2: Vec<f64>,
    /// Outward unit normal of the segment (to the right of `a -> b`).
    n: Vec<DVec2>,
    /// Outward pseudo-normal at `a`.
    na: Vec<DVec2>,
    /// Outward pseudo-normal at `b`.
    nb: Vec<DVec2>,
}

/// The closest point of a segment set to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Index of the closest segment.
    pub segment: u32,
    /// Signed distance, positive inside.
    pub distance: f64,
    /// The closest boundary point.
    pub point: DVec2,
}

impl Segments {
    /// The segments of closed rings (each ring open: the last point is not a repeat of
    /// the first; consecutive points distinct).
    pub fn from_rings<'r>(rings: impl IntoIterator<Item = &'r Vec<DVec2>>) -> Self {
        let mut s = Segments::default();
        for ring in rings {
            let m = ring.len();
            if m < 2 {
                continue;
            }
            let start = s.a.len();
            for i in 0..m {
                let (p, q) = (ring[i], ring[(i + 1) % m]);
                let d = q - p;
                let l2 = d.length_squared();
                s.a.push(p);
                s.d.push(d);
                s.inv_len2.push(if l2 > 0.0 { 1.0 / l2 } else { 0.0 });
                s.n.push(DVec2::new(d.y, -d.x).normalize_or_zero());
            }
            for i in 0..m {
                let prev = start + (i + m - 1) % m;
                let cur = start + i;
                let pn = (s.n[prev] + s.n[cur]).normalize_or(s.n[cur]);
                s.na.push(pn);
            }
            for i in 0..m {
                let next = start + (i + 1) % m;
                let pn = s.na[next];
                s.nb.push(pn);
            }
        }
        s
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// Whether there is no segment.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    /// Endpoints of segment `i`.
    pub fn endpoints(&self, i: u32) -> (DVec2, DVec2) {
        let i = i as usize;
        (self.a[i], self.a[i] + self.d[i])
    }

    /// Bounding box of every segment (`None` when empty).
    pub fn bounding_box(&self) -> Option<Aabb2> {
        let first = *self.a.first()?;
        let (lo, hi) = self.a.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        Some(Aabb2::new(lo, hi))
    }

    /// Parameter of the closest point on segment `i` (clamped to `[0, 1]`) and the
    /// squared distance to it.
    #[inline]
    pub fn project(&self, i: u32, p: DVec2) -> (f64, f64) {
        let i = i as usize;
        let w = p - self.a[i];
        let t = (w.dot(self.d[i]) * self.inv_len2[i]).clamp(0.0, 1.0);
        let q = w - t * self.d[i];
        (t, q.length_squared())
    }

    /// Signed distance from `p` to segment `i`'s closest point, the sign taken from the
    /// closest feature's outward normal (positive inside).
    #[inline]
    pub fn signed_distance_to(&self, i: u32, p: DVec2) -> f64 {
        let (t, d2) = self.project(i, p);
        self.sign(i, p, t) * d2.sqrt()
    }

    #[inline]
    fn sign(&self, i: u32, p: DVec2, t: f64) -> f64 {
        let k = i as usize;
        let q = self.a[k] + t * self.d[k];
        let n = if t <= 0.0 {
            self.na[k]
        } else if t >= 1.0 {
            self.nb[k]
        } else {
            self.n[k]
        };
        if (p - q).dot(n) > 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The closest of the segments `ids` to `p` (`None` when `ids` is empty).
    #[inline]
    pub fn closest_among(&self, ids: &[u32], p: DVec2) -> Option<Closest> {
        let mut best = (f64::INFINITY, u32::MAX, 0.0);
        for &i in ids {
            let (t, d2) = self.project(i, p);
            if d2 < best.0 {
                best = (d2, i, t);
            }
        }
        if best.1 == u32::MAX {
            return None;
        }
        let (d2, i, t) = best;
        let k = i as usize;
        Some(Closest { segment: i, distance: self.sign(i, p, t) * d2.sqrt(), point: self.a[k] + t * self.d[k] })
    }

    /// Signed distance by brute force over every segment (tests and small domains).
    pub fn brute_force_signed_distance(&self, p: DVec2) -> f64 {
        let ids: Vec<u32> = (0..self.len() as u32).collect();
        self.closest_among(&ids, p).map_or(f64::NEG_INFINITY, |c| c.distance)
    }

    /// Outward normal of segment `i`.
    pub fn normal(&self, i: u32) -> DVec2 {
        self.n[i as usize]
    }

    /// Bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.a.capacity() * 16 * 5 + self.inv_len2.capacity() * 8
    }
}

/// An R*-tree over the segments of a [`Segments`] set (which it does not borrow).
#[derive(Debug, Clone)]
pub struct SegmentTree {
    tree: RTree<IndexedLine>,
}

impl SegmentTree {
    /// Bulk-load the tree.
    pub fn new(segs: &Segments) -> Self {
        let items: Vec<IndexedLine> = (0..segs.len() as u32)
            .map(|i| {
                let (a, b) = segs.endpoints(i);
                GeomWithData::new(Line::new([a.x, a.y], [b.x, b.y]), i)
            })
            .collect();
        SegmentTree { tree: RTree::bulk_load(items) }
    }

    /// The exact signed distance at `p` to `segs`, the set the tree was built from
    /// (`-inf` when there is no segment).
    pub fn signed_distance(&self, segs: &Segments, p: DVec2) -> f64 {
        match self.tree.nearest_neighbor(&[p.x, p.y]) {
            Some(l) => segs.signed_distance_to(l.data, p),
            None => f64::NEG_INFINITY,
        }
    }

    /// Indices of the segments within distance `r` of `p`, sorted.
    pub fn within(&self, p: DVec2, r: f64, out: &mut Vec<u32>) {
        out.clear();
        out.extend(self.tree.locate_within_distance([p.x, p.y], r * r).map(|l| l.data));
        out.sort_unstable();
    }

    /// Approximate bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.tree.size() * (std::mem::size_of::<IndexedLine>() + 16)
    }
}

/// A [`SegmentTree`] with its segments, for the queries made while building a distance
/// field; dropped afterwards.
pub struct SegmentIndex<'s> {
    segs: &'s Segments,
    tree: SegmentTree,
}

impl<'s> SegmentIndex<'s> {
    /// Bulk-load the tree.
    pub fn new(segs: &'s Segments) -> Self {
        SegmentIndex { segs, tree: SegmentTree::new(segs) }
    }

    /// The exact signed distance at `p` (`-inf` when there is no segment).
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        self.tree.signed_distance(self.segs, p)
    }

    /// Indices of the segments within distance `r` of `p`, sorted.
    pub fn within(&self, p: DVec2, r: f64, out: &mut Vec<u32>) {
        self.tree.within(p, r, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(o: f64, s: f64, ccw: bool) -> Vec<DVec2> {
        let mut r = vec![DVec2::new(o, o), DVec2::new(o + s, o), DVec2::new(o + s, o + s), DVec2::new(o, o + s)];
        if !ccw {
            r.reverse();
        }
        r
    }

    #[test]
    fn signs_around_a_square_with_a_hole() {
        let outer = square(0.0, 10.0, true);
        let hole = square(4.0, 2.0, false);
        let s = Segments::from_rings([&outer, &hole]);
        assert_eq!(s.len(), 8);
        let sd = |x: f64, y: f64| s.brute_force_signed_distance(DVec2::new(x, y));
        assert!((sd(1.0, 5.0) - 1.0).abs() < 1e-12);
        assert!((sd(-1.0, 5.0) + 1.0).abs() < 1e-12);
        // outside a convex corner: the vertex pseudo-normal gives the sign
        assert!((sd(-3.0, -4.0) + 5.0).abs() < 1e-12);
        // inside the hole (outside the domain)
        assert!((sd(5.0, 5.0) + 1.0).abs() < 1e-12);
        // near the hole's corner, in the domain
        assert!((sd(3.0, 3.0) - 2f64.sqrt()).abs() < 1e-12);
        let idx = SegmentIndex::new(&s);
        for &(x, y) in &[(1.0, 5.0), (-3.0, -4.0), (5.0, 5.0), (3.0, 3.0), (7.5, 6.5)] {
            assert_eq!(idx.signed_distance(DVec2::new(x, y)), sd(x, y));
        }
    }
}
