//! Polygonal outlines: the input form of every polygon and image container.
//!
//! An [`Outline`] is a set of parts; each part is one connected region, given as an outer
//! ring and zero or more holes ([`PolygonWithHoles`]). Readers (inline rings, GeoJSON, WKT,
//! SVG, image contours) all produce an `Outline`; [`Outline::normalize`] then makes outer
//! rings counter-clockwise and holes clockwise whatever the input's winding, and
//! [`Outline::validate`] refuses what cannot be packed, saying which part and ring.
//!
//! Rings are open: the last point is not a repeat of the first (readers drop a closing
//! duplicate).

use crate::geometry::{Aabb2, DVec2};
use std::fmt;

mod check;

/// One connected region: an outer ring and the holes inside it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PolygonWithHoles {
    /// The outer boundary (counter-clockwise after [`Outline::normalize`]).
    pub outer: Vec<DVec2>,
    /// Holes (clockwise after [`Outline::normalize`]).
    pub holes: Vec<Vec<DVec2>>,
}

/// A set of polygons with holes; each part is packed as its own component.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outline {
    pub parts: Vec<PolygonWithHoles>,
}

/// Why an outline was refused: `part` and `ring` (0 = the outer ring, `k` = hole `k`)
/// locate the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct OutlineError {
    pub part: usize,
    pub ring: usize,
    pub message: String,
}

impl fmt::Display for OutlineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.ring == 0 {
            write!(f, "part {}, outer ring: {}", self.part, self.message)
        } else {
            write!(f, "part {}, hole {}: {}", self.part, self.ring, self.message)
        }
    }
}

impl std::error::Error for OutlineError {}

/// Signed area of a closed ring (positive when counter-clockwise).
pub fn ring_signed_area(ring: &[DVec2]) -> f64 {
    let n = ring.len();
    if n < 3 {
        return 0.0;
    }
    let o = ring[0];
    let mut s = 0.0;
    for i in 1..n - 1 {
        s += (ring[i] - o).perp_dot(ring[i + 1] - o);
    }
    0.5 * s
}

impl PolygonWithHoles {
    /// Area of the outer ring less the holes.
    pub fn area(&self) -> f64 {
        ring_signed_area(&self.outer).abs() - self.holes.iter().map(|h| ring_signed_area(h).abs()).sum::<f64>()
    }

    /// Every ring, the outer first.
    pub fn rings(&self) -> impl Iterator<Item = &Vec<DVec2>> {
        std::iter::once(&self.outer).chain(self.holes.iter())
    }
}

impl Outline {
    /// An outline of one part.
    pub fn single(outer: Vec<DVec2>, holes: Vec<Vec<DVec2>>) -> Self {
        Outline { parts: vec![PolygonWithHoles { outer, holes }] }
    }

    /// Total area (holes excluded).
    pub fn area(&self) -> f64 {
        self.parts.iter().map(PolygonWithHoles::area).sum()
    }

    /// Multiply every coordinate by `s` (about the origin).
    pub fn scale(&mut self, s: f64) {
        for part in &mut self.parts {
            for p in part.outer.iter_mut().chain(part.holes.iter_mut().flatten()) {
                *p *= s;
            }
        }
    }

    /// Move every point by `d`.
    pub fn translate(&mut self, d: DVec2) {
        for part in &mut self.parts {
            for p in part.outer.iter_mut().chain(part.holes.iter_mut().flatten()) {
                *p += d;
            }
        }
    }

    /// Bounding box of every ring (`None` when there is no point).
    pub fn bounding_box(&self) -> Option<Aabb2> {
        let mut it = self.parts.iter().flat_map(|p| p.rings()).flatten();
        let first = *it.next()?;
        let (mut lo, mut hi) = (first, first);
        for &p in it {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        Some(Aabb2::new(lo, hi))
    }

    /// Drop a closing point equal to the first, and consecutive duplicate points; make
    /// outer rings counter-clockwise and holes clockwise.
    pub fn normalize(&mut self) {
        for part in &mut self.parts {
            clean_ring(&mut part.outer);
            if ring_signed_area(&part.outer) < 0.0 {
                part.outer.reverse();
            }
            for h in &mut part.holes {
                clean_ring(h);
                if ring_signed_area(h) > 0.0 {
                    h.reverse();
                }
            }
        }
    }

    /// Refuse outlines that cannot be packed: no part, a ring with fewer than 3 distinct
    /// points, non-finite coordinates or zero area, a ring that crosses or touches itself,
    /// rings that cross or overlap one another (touching at single points is allowed
    /// between different rings), a hole outside its outer ring or inside another hole, and
    /// parts that overlap. Call after [`Outline::normalize`].
    ///
    /// Segment contacts are found with a uniform grid (see the `check` submodule), so
    /// the cost grows about linearly with the number of segments.
    pub fn validate(&self) -> Result<(), OutlineError> {
        if self.parts.is_empty() {
            return Err(OutlineError { part: 0, ring: 0, message: "the outline has no polygon".into() });
        }
        for (pi, part) in self.parts.iter().enumerate() {
            for (ri, ring) in part.rings().enumerate() {
                let err = |message: String| OutlineError { part: pi, ring: ri, message };
                if let Some(k) = ring.iter().position(|p| !p.is_finite()) {
                    return Err(err(format!("point {k} is not a finite number")));
                }
                if ring.len() < 3 {
                    return Err(err(format!("a ring needs at least 3 distinct points, this one has {}", ring.len())));
                }
                if ring_signed_area(ring) == 0.0 {
                    return Err(err("the ring has zero area".into()));
                }
            }
        }
        check::check_contacts(self)?;
        check::check_nesting(self)
    }
}

fn clean_ring(ring: &mut Vec<DVec2>) {
    ring.dedup();
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_orients_and_closes() {
        let sq = |o: f64, s: f64| {
            vec![
                DVec2::new(o, o),
                DVec2::new(o, o + s),
                DVec2::new(o + s, o + s),
                DVec2::new(o + s, o),
                DVec2::new(o, o),
            ]
        };
        let mut out = Outline::single(sq(0.0, 10.0), vec![sq(2.0, 1.0).into_iter().rev().collect()]);
        out.normalize();
        assert_eq!(out.parts[0].outer.len(), 4);
        assert!(ring_signed_area(&out.parts[0].outer) > 0.0);
        assert!(ring_signed_area(&out.parts[0].holes[0]) < 0.0);
        assert!((out.area() - 99.0).abs() < 1e-12);
        assert!(out.validate().is_ok());
    }

    #[test]
    fn too_few_points_is_refused_with_its_place() {
        let mut out =
            Outline::single(vec![DVec2::ZERO, DVec2::X, DVec2::Y], vec![vec![DVec2::splat(0.1), DVec2::splat(0.2)]]);
        out.normalize();
        let e = out.validate().unwrap_err();
        assert_eq!((e.part, e.ring), (0, 1));
        assert!(e.to_string().contains("hole 1"));
    }
}
