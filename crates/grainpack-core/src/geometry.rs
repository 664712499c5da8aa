//! Shared geometry: vectors (from `glam`), axis-aligned boxes and the halo intersection
//! kernel of the advancing front (seed thesis, section 4.1.2, Eqs. 4-1 to 4-6).

pub use glam::{DVec2, DVec3};

/// Most pieces a [`PieceHint`] names.
pub const PIECE_HINT_MAX: usize = 4;

/// What a search for the nearest of a list of boundary pieces learnt for the next search
/// of the same list from nearby (see [`crate::domain3::Domain3::nearest_piece_moved`]):
/// at `at`, every piece of the list but the first `count` of `near` (places in the list)
/// was farther than `clear`. The default names none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PieceHint<const D: usize> {
    pub at: [f64; D],
    pub near: [u32; PIECE_HINT_MAX],
    pub count: u32,
    pub clear: f64,
}

impl<const D: usize> Default for PieceHint<D> {
    fn default() -> Self {
        PieceHint { at: [0.0; D], near: [0; PIECE_HINT_MAX], count: 0, clear: f64::NEG_INFINITY }
    }
}

/// An axis-aligned rectangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb2 {
    pub min: DVec2,
    pub max: DVec2,
}

impl Aabb2 {
    /// A box from its corners.
    pub fn new(min: DVec2, max: DVec2) -> Self {
        Aabb2 { min, max }
    }
    /// Width and height.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }
    /// Centre point.
    pub fn center(&self) -> DVec2 {
        0.5 * (self.min + self.max)
    }
    /// Area.
    pub fn area(&self) -> f64 {
        let s = self.size();
        s.x * s.y
    }
    /// The box grown by `d` on every side.
    pub fn inflate(&self, d: f64) -> Self {
        Aabb2 { min: self.min - DVec2::splat(d), max: self.max + DVec2::splat(d) }
    }
    /// Whether `p` lies inside or on the boundary.
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// Result of intersecting two circles (halos).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HaloIntersection {
    /// The circles are apart (or one contains the other): no candidate.
    None,
    /// The circles touch within the tolerance: one candidate.
    One(DVec2),
    /// Two crossing points; the first is to the left of `a -> b`.
    Two(DVec2, DVec2),
}

impl HaloIntersection {
    /// The intersection points (none, one or two).
    pub fn points(self) -> impl Iterator<Item = DVec2> {
        let (a, b) = match self {
            HaloIntersection::None => (None, None),
            HaloIntersection::One(p) => (Some(p), None),
            HaloIntersection::Two(p, q) => (Some(p), Some(q)),
        };
        a.into_iter().chain(b)
    }
}

/// Intersection of circle `(ca, ra)` with circle `(cb, rb)`.
///
/// `eps` is the tangency tolerance: with `w = |cb - ca| - (ra + rb)`,
/// `w > eps` gives no point, `|w| <= eps` one point, `w < -eps` two points
/// (seed thesis, Eq. 4-2). A circle strictly inside the other gives no point,
/// as do concentric circles.
///
/// ```
/// use grainpack_core::geometry::{halo_intersection, HaloIntersection, DVec2};
/// // halos of two unit disks 2 apart, new radius 1: both radii 2
/// let h = halo_intersection(DVec2::ZERO, 2.0, DVec2::new(2.0, 0.0), 2.0, 1e-12);
/// match h {
///     HaloIntersection::Two(p, q) => {
///         assert!((p - DVec2::new(1.0, 3f64.sqrt())).length() < 1e-12);
///         assert!((q - DVec2::new(1.0, -(3f64.sqrt()))).length() < 1e-12);
///     }
///     _ => panic!("expected two points"),
/// }
/// ```
pub fn halo_intersection(ca: DVec2, ra: f64, cb: DVec2, rb: f64, eps: f64) -> HaloIntersection {
    let d = cb - ca;
    let dist2 = d.length_squared();
    if dist2 == 0.0 {
        return HaloIntersection::None;
    }
    let dist = dist2.sqrt();
    let w = dist - (ra + rb);
    if w > eps {
        return HaloIntersection::None;
    }
    // one circle inside the other (internal tangency included is not a packing candidate)
    if dist < (ra - rb).abs() - eps {
        return HaloIntersection::None;
    }
    // Eq. 4-4: the foot of the chord, measured from ca along d
    let alpha = 0.5 * (1.0 - (rb * rb - ra * ra) / dist2);
    let cm = ca + alpha * d;
    let am = alpha * dist;
    let h2 = ra * ra - am * am;
    if w >= -eps || h2 <= 0.0 {
        return HaloIntersection::One(cm);
    }
    let h = h2.sqrt();
    let perp = DVec2::new(-d.y, d.x) / dist;
    HaloIntersection::Two(cm + h * perp, cm - h * perp)
}

/// Signed area of a closed polygon (positive when counter-clockwise), shoelace formula.
pub fn signed_area(points: &[DVec2]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        s += a.perp_dot(b);
    }
    0.5 * s
}

/// Angle of `v` in `[0, 2 pi)`.
pub fn angle_of(v: DVec2) -> f64 {
    let a = v.y.atan2(v.x);
    if a < 0.0 {
        a + std::f64::consts::TAU
    } else {
        a
    }
}

/// A pseudo-angle of `v` in `[0, 4)`: increases with the polar angle (counter-clockwise
/// from +x) like `angle_of`, without a transcendental call. Used to sort and search
/// directions around a vertex.
///
/// ```
/// use grainpack_core::geometry::{pseudo_angle, DVec2};
/// let dirs = [DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(-1.0, 0.1), DVec2::new(-1.0, -1.0), DVec2::new(0.5, -1.0)];
/// for w in dirs.windows(2) {
///     assert!(pseudo_angle(w[0]) < pseudo_angle(w[1]));
/// }
/// ```
#[inline]
pub fn pseudo_angle(v: DVec2) -> f64 {
    let s = v.x.abs() + v.y.abs();
    if s == 0.0 {
        return 0.0;
    }
    let t = v.y / s; // in [-1, 1]
    if v.x >= 0.0 {
        if t >= 0.0 {
            t
        } else {
            4.0 + t
        }
    } else {
        2.0 - t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pseudo_angle_is_monotone_in_the_polar_angle() {
        let mut prev = -1.0;
        for i in 0..3600 {
            let a = i as f64 * std::f64::consts::TAU / 3600.0;
            let k = pseudo_angle(DVec2::new(a.cos(), a.sin()));
            assert!((0.0..4.0).contains(&k));
            assert!(k > prev, "not increasing at {i}");
            prev = k;
        }
    }

    #[test]
    fn halo_tangent_gives_one_point() {
        let h = halo_intersection(DVec2::ZERO, 1.0, DVec2::new(3.0, 0.0), 2.0, 1e-10);
        assert_eq!(h, HaloIntersection::One(DVec2::new(1.0, 0.0)));
    }

    #[test]
    fn halo_apart_gives_none() {
        let h = halo_intersection(DVec2::ZERO, 1.0, DVec2::new(3.0 + 1e-6, 0.0), 2.0, 1e-10);
        assert_eq!(h, HaloIntersection::None);
    }

    #[test]
    fn halo_nested_gives_none() {
        let h = halo_intersection(DVec2::ZERO, 5.0, DVec2::new(1.0, 0.0), 1.0, 1e-10);
        assert_eq!(h, HaloIntersection::None);
    }

    #[test]
    fn halo_points_lie_on_both_circles() {
        let ca = DVec2::new(0.3, -1.2);
        let cb = DVec2::new(1.1, 0.4);
        let (ra, rb) = (1.3, 0.9);
        match halo_intersection(ca, ra, cb, rb, 1e-12) {
            HaloIntersection::Two(p, q) => {
                for x in [p, q] {
                    assert!(((x - ca).length() - ra).abs() < 1e-12);
                    assert!(((x - cb).length() - rb).abs() < 1e-12);
                }
                // first point to the left of a -> b
                assert!((cb - ca).perp_dot(p - ca) > 0.0);
                assert!((cb - ca).perp_dot(q - ca) < 0.0);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn shoelace_orientation() {
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        assert!((signed_area(&sq) - 1.0).abs() < 1e-15);
        let rev: Vec<_> = sq.iter().rev().copied().collect();
        assert!((signed_area(&rev) + 1.0).abs() < 1e-15);
    }
}
