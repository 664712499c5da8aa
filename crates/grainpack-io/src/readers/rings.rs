//! Rings to outlines: inline scenario rings, and loose rings (SVG subpaths) grouped into
//! shells and holes by containment.

use grainpack_core::domain::outline::ring_signed_area;
use grainpack_core::domain::{Outline, PolygonWithHoles};
use grainpack_core::polygon_contains::polygon_contains;
use grainpack_core::DVec2;

/// Inline `rings = [[[x, y], ...], ...]`: the first ring is the outer one, the rest holes.
pub fn to_outline(rings: &[Vec<[f64; 2]>]) -> Outline {
    let mut it = rings.iter().map(|r| r.iter().map(|p| DVec2::new(p[0], p[1])).collect::<Vec<_>>());
    let outer = it.next().unwrap_or_default();
    Outline::single(outer, it.collect())
}

/// Groups rings by nesting, as the even-odd fill rule reads them: a ring inside an even
/// number of others is a shell (a part), one inside an odd number is a hole of the
/// smallest ring that contains it. Rings must not cross (validation refuses crossings
/// afterwards, naming the rings as grouped here).
pub fn group_by_containment(rings: Vec<Vec<DVec2>>) -> Outline {
    let n = rings.len();
    let boxes: Vec<(DVec2, DVec2)> = rings
        .iter()
        .map(|r| r.iter().fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p))))
        .collect();
    let areas: Vec<f64> = rings.iter().map(|r| ring_signed_area(r).abs()).collect();
    // parent[i]: the smallest ring that contains ring i.
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        let Some(&q) = rings[i].first() else { continue };
        for j in 0..n {
            if i == j || areas[j] <= areas[i] {
                continue;
            }
            let (lo, hi) = boxes[j];
            if q.x < lo.x || q.x > hi.x || q.y < lo.y || q.y > hi.y || !polygon_contains(&rings[j], q) {
                continue;
            }
            if parent[i].is_none_or(|p| areas[j] < areas[p]) {
                parent[i] = Some(j);
            }
        }
    }
    let depth = |mut i: usize| {
        let mut d = 0usize;
        while let Some(p) = parent[i] {
            d += 1;
            i = p;
            if d > n {
                break;
            }
        }
        d
    };
    let depths: Vec<usize> = (0..n).map(depth).collect();
    let mut part_of = vec![usize::MAX; n];
    let mut parts = Vec::new();
    for i in 0..n {
        if depths[i] % 2 == 0 {
            part_of[i] = parts.len();
            parts.push(PolygonWithHoles { outer: rings[i].clone(), holes: Vec::new() });
        }
    }
    for i in 0..n {
        if depths[i] % 2 == 1 {
            if let Some(p) = parent[i] {
                parts[part_of[p]].holes.push(rings[i].clone());
            }
        }
    }
    Outline { parts }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![DVec2::new(x, y), DVec2::new(x + s, y), DVec2::new(x + s, y + s), DVec2::new(x, y + s)]
    }

    #[test]
    fn nesting_alternates_shells_and_holes() {
        // Outer 10, hole 6 inside, island 2 inside the hole, separate square outside.
        let o = group_by_containment(vec![sq(2., 2., 6.), sq(4., 4., 2.), sq(0., 0., 10.), sq(20., 0., 1.)]);
        assert_eq!(o.parts.len(), 3);
        let big = o.parts.iter().find(|p| p.outer == sq(0., 0., 10.)).unwrap();
        assert_eq!(big.holes, vec![sq(2., 2., 6.)]);
        assert!(o.parts.iter().any(|p| p.outer == sq(4., 4., 2.) && p.holes.is_empty()));
    }
}
