//! Whether a point lies inside a polygon: the crossing-number (even-odd) test, the one
//! every 2D caller uses (the advancing front's hole tests, outline checks, grouping of
//! loose rings into shells and holes).

use crate::DVec2;

/// Whether the edge `a -> b` crosses the horizontal ray from `q` toward `+x`.
///
/// Half-open in `y` (an endpoint counts when it lies strictly above `q`), so a ray
/// through a vertex counts the two edges that meet there once between them, and a
/// horizontal edge never crosses. A point exactly on the edge does not cross it (the
/// intercept must lie strictly to the right of `q`).
///
/// ```
/// use grainpack_core::polygon_contains::crosses_ray;
/// use grainpack_core::DVec2;
/// let (a, b) = (DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0));
/// assert!(crosses_ray(a, b, DVec2::new(0.0, 0.0)));
/// assert!(!crosses_ray(a, b, DVec2::new(2.0, 0.0)));
/// ```
#[inline]
pub fn crosses_ray(a: DVec2, b: DVec2, q: DVec2) -> bool {
    (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x)
}

/// Whether `q` lies inside the closed walk `poly` (the last vertex joins the first) by
/// the even-odd rule: an odd number of edges cross the ray from `q` toward `+x`. A walk
/// that passes a vertex twice where it pinches counts each pass; points on the boundary
/// fall on either side.
///
/// ```
/// use grainpack_core::polygon_contains::polygon_contains;
/// use grainpack_core::DVec2;
/// let square = [DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0), DVec2::new(0.0, 2.0)];
/// assert!(polygon_contains(&square, DVec2::new(1.0, 1.0)));
/// assert!(!polygon_contains(&square, DVec2::new(3.0, 1.0)));
/// ```
pub fn polygon_contains(poly: &[DVec2], q: DVec2) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        if crosses_ray(poly[i], poly[(i + 1) % n], q) {
            inside = !inside;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn square_pinched_walk_and_degenerate_input() {
        let sq = [v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)];
        assert!(polygon_contains(&sq, v(1.0, 1.0)));
        assert!(!polygon_contains(&sq, v(3.0, 1.0)));
        assert!(!polygon_contains(&sq, v(-0.1, 1.0)));
        // the ray through a vertex (y = 0 and y = 2 lines) counts once
        assert!(!polygon_contains(&sq, v(-1.0, 2.0)));
        // clockwise gives the same answer
        let cw: Vec<DVec2> = sq.iter().rev().copied().collect();
        assert!(polygon_contains(&cw, v(1.0, 1.0)));
        // a walk with a spike out and back along the same edge (a pinched polygon)
        let spiked = [v(0.0, 0.0), v(2.0, 0.0), v(2.0, 1.0), v(4.0, 1.0), v(2.0, 1.0), v(2.0, 2.0), v(0.0, 2.0)];
        assert!(polygon_contains(&spiked, v(0.5, 1.0)));
        assert!(!polygon_contains(&spiked, v(3.0, 1.0)));
        assert!(!polygon_contains(&[], v(0.0, 0.0)));
        assert!(!polygon_contains(&[v(0.0, 0.0), v(1.0, 1.0)], v(0.5, 0.5)));
    }
}
