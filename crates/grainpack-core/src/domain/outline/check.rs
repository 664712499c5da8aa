//! The topological checks of [`Outline::validate`]: rings that cross or touch, holes
//! outside their shell, nested holes, overlapping parts.
//!
//! Segment contacts use a uniform grid over the outline's bounding box: each segment is
//! entered in every cell its bounding box covers, and a pair of segments is tested once, in
//! the cell that holds the lower corner of the overlap of their boxes. With cells about the
//! size of a segment, the work grows about linearly with the number of segments (100k+
//! segments take a fraction of a second). Nesting is then decided by point-in-ring tests on
//! candidate pairs found by a sweep over bounding boxes.
//!
//! The predicates are plain `f64` orientation tests (no exact arithmetic): inputs come from
//! files and image contours, where exactly degenerate configurations are either deliberate
//! (shared vertices) or the errors this module exists to report.

use super::{Outline, OutlineError};
use crate::geometry::DVec2;
use crate::polygon_contains::crosses_ray;

/// Grid cells per segment, about: more cells mean fewer pairs per cell but more entries.
const CELLS_PER_SEGMENT: f64 = 1.0;
/// The most cells along one axis (bounds memory for outlines with a few huge segments).
const MAX_CELLS_PER_AXIS: usize = 4096;

/// Where a segment sits: part, ring (0 = outer, k = hole k), index in the ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct SegId {
    part: u32,
    ring: u32,
    seg: u32,
}

/// How two closed segments meet.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Contact {
    None,
    /// The interiors cross at one point.
    Cross(DVec2),
    /// They share exactly one point, an endpoint of at least one of them.
    Touch(DVec2),
    /// Collinear and sharing a piece of positive length (starting at the point).
    Overlap(DVec2),
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Classifies how segments `ab` and `cd` meet.
fn contact(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> Contact {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 == 0.0 && o2 == 0.0 {
        // Collinear (or degenerate): project on the longer direction.
        let dir = if (b - a).length_squared() >= (d - c).length_squared() { b - a } else { d - c };
        if dir == DVec2::ZERO {
            return if a == c { Contact::Touch(a) } else { Contact::None };
        }
        let t = |p: DVec2| p.dot(dir);
        let (lo1, hi1) = (t(a).min(t(b)), t(a).max(t(b)));
        let (lo2, hi2) = (t(c).min(t(d)), t(c).max(t(d)));
        let (lo, hi) = (lo1.max(lo2), hi1.min(hi2));
        if lo > hi {
            return Contact::None;
        }
        let start = [a, b, c, d].into_iter().find(|p| t(*p) == lo).unwrap_or(a);
        return if lo == hi { Contact::Touch(start) } else { Contact::Overlap(start) };
    }
    if (o1 > 0.0 && o2 < 0.0 || o1 < 0.0 && o2 > 0.0) && (o3 > 0.0 && o4 < 0.0 || o3 < 0.0 && o4 > 0.0) {
        let t = o1 / (o1 - o2);
        return Contact::Cross(c + (d - c) * t);
    }
    for (z, p, s0, s1) in [(o1, c, a, b), (o2, d, a, b), (o3, a, c, d), (o4, b, c, d)] {
        if z == 0.0 && on_segment(s0, s1, p) {
            return Contact::Touch(p);
        }
    }
    Contact::None
}

fn ring_of(outline: &Outline, part: usize, ring: usize) -> &[DVec2] {
    let p = &outline.parts[part];
    if ring == 0 {
        &p.outer
    } else {
        &p.holes[ring - 1]
    }
}

fn ring_name(part: usize, ring: usize) -> String {
    if ring == 0 {
        format!("the outer ring of part {part}")
    } else {
        format!("hole {ring} of part {part}")
    }
}

fn pt(p: DVec2) -> String {
    format!("({}, {})", p.x, p.y)
}

/// Refuses crossings, self-touching rings and overlapping segments.
pub(super) fn check_contacts(outline: &Outline) -> Result<(), OutlineError> {
    let mut segs: Vec<(SegId, DVec2, DVec2)> = Vec::new();
    for (pi, part) in outline.parts.iter().enumerate() {
        for (ri, ring) in part.rings().enumerate() {
            let n = ring.len();
            for k in 0..n {
                let id = SegId { part: pi as u32, ring: ri as u32, seg: k as u32 };
                segs.push((id, ring[k], ring[(k + 1) % n]));
            }
        }
    }
    let Some(bb) = outline.bounding_box() else { return Ok(()) };
    let n = segs.len();
    let size = bb.size().max(DVec2::splat(f64::MIN_POSITIVE));
    let mean_len = segs.iter().map(|(_, a, b)| (*b - *a).abs().max_element()).sum::<f64>() / n as f64;
    let h = (size.x * size.y / (CELLS_PER_SEGMENT * n as f64))
        .sqrt()
        .max(mean_len)
        .max(size.max_element() / MAX_CELLS_PER_AXIS as f64);
    let nx = ((size.x / h) as usize + 1).min(MAX_CELLS_PER_AXIS);
    let ny = ((size.y / h) as usize + 1).min(MAX_CELLS_PER_AXIS);
    let cell = |p: DVec2| -> (usize, usize) {
        let q = (p - bb.min) / h;
        ((q.x.max(0.0) as usize).min(nx - 1), (q.y.max(0.0) as usize).min(ny - 1))
    };
    // Counting sort of (cell, segment) entries.
    let mut start = vec![0u32; nx * ny + 1];
    let span = |a: DVec2, b: DVec2| (cell(a.min(b)), cell(a.max(b)));
    for (_, a, b) in &segs {
        let ((x0, y0), (x1, y1)) = span(*a, *b);
        for y in y0..=y1 {
            for x in x0..=x1 {
                start[y * nx + x + 1] += 1;
            }
        }
    }
    for i in 0..nx * ny {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut entries = vec![0u32; start[nx * ny] as usize];
    for (si, (_, a, b)) in segs.iter().enumerate() {
        let ((x0, y0), (x1, y1)) = span(*a, *b);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * nx + x;
                entries[fill[c] as usize] = si as u32;
                fill[c] += 1;
            }
        }
    }
    let mut worst: Option<(SegId, SegId, Contact)> = None;
    for cy in 0..ny {
        for cx in 0..nx {
            let c = cy * nx + cx;
            let list = &entries[start[c] as usize..start[c + 1] as usize];
            for (k, &i) in list.iter().enumerate() {
                let (ia, a0, a1) = segs[i as usize];
                for &j in &list[k + 1..] {
                    let (ib, b0, b1) = segs[j as usize];
                    // Test each pair once: in the cell of the lower corner of the boxes' overlap.
                    let lo = a0.min(a1).max(b0.min(b1));
                    let hi = a0.max(a1).min(b0.max(b1));
                    if lo.x > hi.x || lo.y > hi.y || cell(lo) != (cx, cy) {
                        continue;
                    }
                    let ct = contact(a0, a1, b0, b1);
                    if ct == Contact::None || allowed(outline, ia, ib, ct) {
                        continue;
                    }
                    let (x, y) = if ia < ib { (ia, ib) } else { (ib, ia) };
                    if worst.is_none_or(|(w, v, _)| (x, y) < (w, v)) {
                        worst = Some((x, y, ct));
                    }
                }
            }
        }
    }
    match worst {
        None => Ok(()),
        Some((a, b, ct)) => Err(contact_error(a, b, ct)),
    }
}

/// Contacts that are fine: neighbours in a ring meeting at their shared vertex, and
/// different rings touching at single points.
fn allowed(outline: &Outline, a: SegId, b: SegId, ct: Contact) -> bool {
    if (a.part, a.ring) != (b.part, b.ring) {
        return matches!(ct, Contact::Touch(_));
    }
    let n = ring_of(outline, a.part as usize, a.ring as usize).len() as u32;
    let adjacent = (a.seg + 1) % n == b.seg || (b.seg + 1) % n == a.seg;
    adjacent && matches!(ct, Contact::Touch(_))
}

fn contact_error(a: SegId, b: SegId, ct: Contact) -> OutlineError {
    let (what, p) = match ct {
        Contact::Cross(p) => ("crosses", p),
        Contact::Touch(p) => ("touches", p),
        Contact::Overlap(p) => ("runs along (overlaps)", p),
        Contact::None => ("meets", DVec2::ZERO),
    };
    let other = if (a.part, a.ring) == (b.part, b.ring) {
        format!("segment {} of the same ring", b.seg)
    } else {
        format!("segment {} of {}", b.seg, ring_name(b.part as usize, b.ring as usize))
    };
    let problem = if (a.part, a.ring) == (b.part, b.ring) { "the ring is not simple: " } else { "" };
    OutlineError {
        part: a.part as usize,
        ring: a.ring as usize,
        message: format!("{problem}segment {} {what} {other} at {}", a.seg, pt(p)),
    }
}

/// Where a point lies with respect to a ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Inside,
    Outside,
    Boundary,
}

/// A ring indexed by horizontal slabs for repeated point-in-ring queries: each segment is
/// listed in every slab its y-range meets, so a query at `y` scans one slab, not the ring.
struct RingIndex<'a> {
    ring: &'a [DVec2],
    y0: f64,
    y1: f64,
    inv_h: f64,
    start: Vec<u32>,
    segs: Vec<u32>,
}

/// Segments per slab, about.
const SEGMENTS_PER_SLAB: usize = 8;

impl<'a> RingIndex<'a> {
    fn new(ring: &'a [DVec2]) -> Self {
        let n = ring.len();
        let (lo, hi) = bbox(ring);
        let nb = (n / SEGMENTS_PER_SLAB).clamp(1, 1 << 20);
        let inv_h = if hi.y > lo.y { nb as f64 / (hi.y - lo.y) } else { 0.0 };
        let slab = |y: f64| (((y - lo.y) * inv_h).max(0.0) as usize).min(nb - 1);
        let range = |k: usize| {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            (slab(a.y.min(b.y)), slab(a.y.max(b.y)))
        };
        let mut start = vec![0u32; nb + 1];
        for k in 0..n {
            let (s0, s1) = range(k);
            for b in s0..=s1 {
                start[b + 1] += 1;
            }
        }
        for b in 0..nb {
            start[b + 1] += start[b];
        }
        let mut fill = start.clone();
        let mut segs = vec![0u32; start[nb] as usize];
        for k in 0..n {
            let (s0, s1) = range(k);
            for b in s0..=s1 {
                segs[fill[b] as usize] = k as u32;
                fill[b] += 1;
            }
        }
        RingIndex { ring, y0: lo.y, y1: hi.y, inv_h, start, segs }
    }

    /// Crossing-number point-in-ring test that tells points on the boundary apart.
    fn side(&self, q: DVec2) -> Side {
        let nb = self.start.len() - 1;
        let (n, ring) = (self.ring.len(), self.ring);
        if q.y < self.y0 || q.y > self.y1 {
            return Side::Outside;
        }
        let b = (((q.y - self.y0) * self.inv_h).max(0.0) as usize).min(nb - 1);
        let mut inside = false;
        for &k in &self.segs[self.start[b] as usize..self.start[b + 1] as usize] {
            let (a, c) = (ring[k as usize], ring[(k as usize + 1) % n]);
            if orient(a, c, q) == 0.0 && on_segment(a, c, q) {
                return Side::Boundary;
            }
            if crosses_ray(a, c, q) {
                inside = !inside;
            }
        }
        if inside {
            Side::Inside
        } else {
            Side::Outside
        }
    }

    /// Where `ring` lies relative to this ring, given that they do not cross: the side of
    /// the first of its vertices (or edge midpoints) that is not on this ring's boundary.
    fn ring_side(&self, ring: &[DVec2]) -> Side {
        let n = ring.len();
        let candidates = ring.iter().copied().chain((0..n).map(|i| 0.5 * (ring[i] + ring[(i + 1) % n])));
        for q in candidates {
            match self.side(q) {
                Side::Boundary => continue,
                s => return s,
            }
        }
        Side::Boundary
    }
}

fn bbox(ring: &[DVec2]) -> (DVec2, DVec2) {
    ring.iter()
        .fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Pairs `(i, j)`, `i < j`, of boxes that overlap, by a sweep along x.
fn overlapping_pairs(boxes: &[(DVec2, DVec2)]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x));
    let mut out = Vec::new();
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let (lo, hi) = boxes[i];
        active.retain(|&j| boxes[j].1.x >= lo.x);
        for &j in &active {
            let (lo2, hi2) = boxes[j];
            if lo2.y <= hi.y && lo.y <= hi2.y {
                out.push((i.min(j), i.max(j)));
            }
        }
        active.push(i);
    }
    out.sort_unstable();
    out
}

/// Refuses holes outside their shell, holes inside other holes and overlapping parts.
/// Assumes [`check_contacts`] passed (no ring crosses another).
pub(super) fn check_nesting(outline: &Outline) -> Result<(), OutlineError> {
    for (pi, part) in outline.parts.iter().enumerate() {
        let (slo, shi) = bbox(&part.outer);
        let shell = RingIndex::new(&part.outer);
        for (hi, hole) in part.holes.iter().enumerate() {
            let (lo, up) = bbox(hole);
            let outside =
                lo.x < slo.x || lo.y < slo.y || up.x > shi.x || up.y > shi.y || shell.ring_side(hole) == Side::Outside;
            if outside {
                return Err(OutlineError {
                    part: pi,
                    ring: hi + 1,
                    message: format!("the hole lies outside the outer ring (its point {} is outside)", pt(hole[0])),
                });
            }
        }
        let boxes: Vec<_> = part.holes.iter().map(|h| bbox(h)).collect();
        for (i, j) in overlapping_pairs(&boxes) {
            let (a, b) = (&part.holes[i], &part.holes[j]);
            let a_in_b = RingIndex::new(b).ring_side(a) == Side::Inside;
            if a_in_b || RingIndex::new(a).ring_side(b) == Side::Inside {
                let (inner, outer) = if a_in_b { (i, j) } else { (j, i) };
                return Err(OutlineError {
                    part: pi,
                    ring: inner + 1,
                    message: format!(
                        "the hole lies inside hole {} of the same part; holes must not overlap",
                        outer + 1
                    ),
                });
            }
        }
    }
    let boxes: Vec<_> = outline.parts.iter().map(|p| bbox(&p.outer)).collect();
    let mut shells: Vec<Option<RingIndex<'_>>> = (0..outline.parts.len()).map(|_| None).collect();
    for (i, j) in overlapping_pairs(&boxes) {
        for (a, b) in [(i, j), (j, i)] {
            let (pa, pb) = (&outline.parts[a], &outline.parts[b]);
            let shell_b = shells[b].get_or_insert_with(|| RingIndex::new(&pb.outer));
            // `a` overlaps `b` when its shell lies inside `b`'s shell but in none of its holes.
            if shell_b.ring_side(&pa.outer) == Side::Inside
                && !pb.holes.iter().any(|h| {
                    // Only a hole whose box holds `a`'s box can hold `a`.
                    let ((hl, hh), (al, ah)) = (bbox(h), boxes[a]);
                    hl.x <= al.x
                        && hl.y <= al.y
                        && hh.x >= ah.x
                        && hh.y >= ah.y
                        && RingIndex::new(h).ring_side(&pa.outer) == Side::Inside
                })
            {
                return Err(OutlineError {
                    part: a,
                    ring: 0,
                    message: format!(
                        "the part lies inside part {b} (its point {} is inside); parts must not overlap",
                        pt(pa.outer[0])
                    ),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::PolygonWithHoles;

    fn sq(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![DVec2::new(x, y), DVec2::new(x + s, y), DVec2::new(x + s, y + s), DVec2::new(x, y + s)]
    }
    fn validated(mut o: Outline) -> Result<(), OutlineError> {
        o.normalize();
        o.validate()
    }

    #[test]
    fn contact_kinds() {
        let p = DVec2::new;
        assert!(matches!(contact(p(0., 0.), p(2., 2.), p(0., 2.), p(2., 0.)), Contact::Cross(q) if q == p(1., 1.)));
        assert_eq!(contact(p(0., 0.), p(2., 0.), p(1., 0.), p(1., 1.)), Contact::Touch(p(1., 0.)));
        assert_eq!(contact(p(0., 0.), p(2., 0.), p(1., 0.), p(3., 0.)), Contact::Overlap(p(1., 0.)));
        assert_eq!(contact(p(0., 0.), p(1., 0.), p(1., 0.), p(3., 0.)), Contact::Touch(p(1., 0.)));
        assert_eq!(contact(p(0., 0.), p(1., 0.), p(2., 0.), p(3., 0.)), Contact::None);
        assert_eq!(contact(p(0., 0.), p(1., 1.), p(0., 1.), p(0.4, 0.6)), Contact::None);
    }

    #[test]
    fn bow_tie_is_refused_with_the_crossing_point() {
        let ring = vec![DVec2::new(0., 0.), DVec2::new(2., 2.), DVec2::new(2., 0.), DVec2::new(0., 3.)];
        let e = Outline::single(ring, vec![]).validate().unwrap_err();
        assert_eq!((e.part, e.ring), (0, 0));
        assert!(e.message.contains("crosses") && e.message.contains("(1.2"), "{e}");
    }

    #[test]
    fn self_touching_ring_is_refused() {
        // Two squares joined at the vertex (1, 1), traced as one ring.
        let p = DVec2::new;
        let ring = vec![p(0., 0.), p(1., 0.), p(1., 1.), p(2., 1.), p(2., 2.), p(1., 2.), p(1., 1.), p(0., 1.)];
        let e = validated(Outline::single(ring, vec![])).unwrap_err();
        assert!(e.message.contains("not simple") && e.message.contains("touches"), "{e}");
    }

    #[test]
    fn spike_is_refused() {
        let p = DVec2::new;
        let ring = vec![p(0., 0.), p(2., 0.), p(3., 0.), p(2., 0.), p(2., 2.), p(0., 2.)];
        let e = Outline::single(ring, vec![]).validate().unwrap_err();
        assert!(e.message.contains("not simple"), "{e}");
    }

    #[test]
    fn hole_crossing_shell_is_refused() {
        let e = validated(Outline::single(sq(0., 0., 10.), vec![sq(8., 8., 4.)])).unwrap_err();
        assert_eq!((e.part, e.ring), (0, 0));
        assert!(e.message.contains("hole 1 of part 0") && e.message.contains("crosses"), "{e}");
    }

    #[test]
    fn hole_outside_is_refused() {
        let e = validated(Outline::single(sq(0., 0., 10.), vec![sq(20., 0., 1.)])).unwrap_err();
        assert_eq!((e.part, e.ring), (0, 1));
        assert!(e.message.contains("outside the outer ring"), "{e}");
        // Inside the shell's box but outside the (L-shaped) shell.
        let p = DVec2::new;
        let l = vec![p(0., 0.), p(10., 0.), p(10., 2.), p(2., 2.), p(2., 10.), p(0., 10.)];
        let e = validated(Outline::single(l, vec![sq(5., 5., 1.)])).unwrap_err();
        assert!(e.message.contains("outside the outer ring"), "{e}");
    }

    #[test]
    fn nested_and_crossing_holes_are_refused() {
        let e = validated(Outline::single(sq(0., 0., 10.), vec![sq(1., 1., 5.), sq(2., 2., 1.)])).unwrap_err();
        assert_eq!((e.part, e.ring), (0, 2));
        assert!(e.message.contains("inside hole 1"), "{e}");
        let e = validated(Outline::single(sq(0., 0., 10.), vec![sq(1., 1., 3.), sq(2., 2., 3.)])).unwrap_err();
        assert!(e.message.contains("hole 2 of part 0"), "{e}");
    }

    #[test]
    fn touching_rings_are_allowed_but_shared_edges_are_not() {
        // A hole touching the shell at one vertex is a valid polygon.
        let p = DVec2::new;
        let tri_hole = vec![p(0., 5.), p(3., 4.), p(3., 6.)];
        assert!(validated(Outline::single(sq(0., 0., 10.), vec![tri_hole])).is_ok());
        // Two parts sharing an edge piece overlap along it.
        let o = Outline {
            parts: vec![
                PolygonWithHoles { outer: sq(0., 0., 1.), holes: vec![] },
                PolygonWithHoles { outer: sq(1., 0.5, 1.), holes: vec![] },
            ],
        };
        let e = validated(o).unwrap_err();
        assert!(e.message.contains("overlaps") && e.message.contains("part 1"), "{e}");
    }

    #[test]
    fn overlapping_parts_are_refused_islands_in_holes_are_not() {
        let two = |inner: Vec<DVec2>, holes: Vec<Vec<DVec2>>| Outline {
            parts: vec![
                PolygonWithHoles { outer: sq(0., 0., 10.), holes },
                PolygonWithHoles { outer: inner, holes: vec![] },
            ],
        };
        let e = validated(two(sq(2., 2., 1.), vec![])).unwrap_err();
        assert_eq!(e.part, 1);
        assert!(e.message.contains("inside part 0"), "{e}");
        assert!(validated(two(sq(2., 2., 1.), vec![sq(1., 1., 5.)])).is_ok());
    }

    #[test]
    fn many_segments_validate_quickly() {
        // A 200k-gon with 1000 small polygonal holes: must not be quadratic.
        let n = 200_000;
        let outer: Vec<DVec2> = (0..n)
            .map(|k| {
                let t = k as f64 / n as f64 * std::f64::consts::TAU;
                DVec2::new(t.cos(), t.sin()) * 100.0
            })
            .collect();
        let holes: Vec<Vec<DVec2>> = (0..1000)
            .map(|k| {
                let c = DVec2::new((k % 40) as f64 * 3.0 - 60.0, (k / 40) as f64 * 3.0 - 40.0);
                (0..16).map(|j| c + DVec2::from_angle(j as f64 / 16.0 * std::f64::consts::TAU)).rev().collect()
            })
            .collect();
        let o = Outline::single(outer, holes);
        assert!(o.validate().is_ok());
    }

    /// The grid finds a refused contact exactly when a test of every pair does.
    fn brute_force_has_contact(o: &Outline) -> bool {
        let mut segs = Vec::new();
        for (pi, part) in o.parts.iter().enumerate() {
            for (ri, ring) in part.rings().enumerate() {
                for k in 0..ring.len() {
                    let id = SegId { part: pi as u32, ring: ri as u32, seg: k as u32 };
                    segs.push((id, ring[k], ring[(k + 1) % ring.len()]));
                }
            }
        }
        for i in 0..segs.len() {
            for j in i + 1..segs.len() {
                let ct = contact(segs[i].1, segs[i].2, segs[j].1, segs[j].2);
                if ct != Contact::None && !allowed(o, segs[i].0, segs[j].0, ct) {
                    return true;
                }
            }
        }
        false
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(500))]
        #[test]
        fn grid_agrees_with_all_pairs(
            rings in proptest::collection::vec(proptest::collection::vec((0i32..6, 0i32..6), 3..9), 1..4),
        ) {
            let rings: Vec<Vec<DVec2>> =
                rings.into_iter().map(|r| r.into_iter().map(|(x, y)| DVec2::new(x as f64, y as f64)).collect()).collect();
            let o = Outline { parts: rings.into_iter().map(|r| PolygonWithHoles { outer: r, holes: vec![] }).collect() };
            proptest::prop_assert_eq!(check_contacts(&o).is_err(), brute_force_has_contact(&o));
        }
    }
}
