//! The 3D Apollonius kernels: centres of a sphere of radius `r` tangent to placed spheres.
//! Tangent to spheres `(c_i, r_i)` means at distance `d_i = r_i + r` from `c_i`, so the
//! centres are the intersections of three spheres of radii `d_i` (two points, closed
//! form) or, for two spheres, a circle.

use super::vec3::{axpy, dot, norm, scale, sub};

/// `a × b`.
#[inline]
pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// The two points at distances `d0, d1, d2` from `c0, c1, c2` (mirror images through the
/// centres' plane), or `None` where the three spheres do not meet or the centres are
/// collinear.
///
/// ```
/// use grainpack_core::pack3d::tangent_to_three;
/// // unit spheres at three corners of a triangle; a fourth one resting on them
/// let c = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 3f64.sqrt(), 0.0]];
/// let [p, q] = tangent_to_three(c[0], 2.0, c[1], 2.0, c[2], 2.0).unwrap();
/// for x in [p, q] {
///     for ci in c {
///         let d = ((x[0] - ci[0]).powi(2) + (x[1] - ci[1]).powi(2) + (x[2] - ci[2]).powi(2)).sqrt();
///         assert!((d - 2.0).abs() < 1e-14);
///     }
/// }
/// assert!((p[2] + q[2]).abs() < 1e-14 && p[2].abs() > 1.0);
/// ```
#[inline]
pub fn tangent_to_three(c0: [f64; 3], d0: f64, c1: [f64; 3], d1: f64, c2: [f64; 3], d2: f64) -> Option<[[f64; 3]; 2]> {
    PairFrame::new(c0, d0, c1, d1)?.third(c2, d2)
}

/// What [`tangent_to_three`] computes from its first two spheres alone, kept while the
/// third one varies.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairFrame {
    c0: [f64; 3],
    d0: f64,
    l: f64,
    ex: [f64; 3],
    x: f64,
}

impl PairFrame {
    /// The frame of spheres `(c0, d0)` and `(c1, d1)`; `None` for coincident centres.
    #[inline]
    pub(crate) fn new(c0: [f64; 3], d0: f64, c1: [f64; 3], d1: f64) -> Option<PairFrame> {
        let a = sub(&c1, &c0);
        let l = norm(&a);
        if l <= 0.0 {
            return None;
        }
        let ex = scale(&a, 1.0 / l);
        let x = (d0 * d0 - d1 * d1 + l * l) / (2.0 * l);
        Some(PairFrame { c0, d0, l, ex, x })
    }

    /// The two points also at distance `d2` from `c2`.
    #[inline]
    pub(crate) fn third(&self, c2: [f64; 3], d2: f64) -> Option<[[f64; 3]; 2]> {
        let PairFrame { c0, d0, l, ex, x } = *self;
        let b = sub(&c2, &c0);
        let i = dot(&ex, &b);
        let by = axpy(&b, -i, &ex);
        let j = norm(&by);
        if j <= 1e-12 * l {
            return None;
        }
        let ey = scale(&by, 1.0 / j);
        let ez = cross(&ex, &ey);
        let y = (d0 * d0 - d2 * d2 + i * i + j * j - 2.0 * i * x) / (2.0 * j);
        let z2 = d0 * d0 - x * x - y * y;
        if z2.is_nan() || z2 < 0.0 {
            return None;
        }
        let z = z2.sqrt();
        let base = axpy(&axpy(&c0, x, &ex), y, &ey);
        Some([axpy(&base, z, &ez), axpy(&base, -z, &ez)])
    }
}

/// The circle of points at distances `d0` from `c0` and `d1` from `c1`: centre, radius
/// and two unit vectors spanning its plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentCircle {
    pub center: [f64; 3],
    pub radius: f64,
    pub u: [f64; 3],
    pub v: [f64; 3],
}

impl TangentCircle {
    /// The point at angle `t`.
    #[inline]
    pub fn at(&self, t: f64) -> [f64; 3] {
        let (s, c) = t.sin_cos();
        self.at_cos_sin(c, s)
    }
    /// The point at the angle of cosine `c` and sine `s`.
    #[inline]
    pub fn at_cos_sin(&self, c: f64, s: f64) -> [f64; 3] {
        axpy(&axpy(&self.center, self.radius * c, &self.u), self.radius * s, &self.v)
    }
}

/// The circle of centres tangent to two spheres (distances `d0`, `d1`), `None` where the
/// spheres of radii `d0`, `d1` do not meet.
///
/// ```
/// use grainpack_core::pack3d::tangent_circle;
/// let k = tangent_circle([0.0; 3], 2.0, [2.0, 0.0, 0.0], 2.0).unwrap();
/// assert!((k.radius - 3f64.sqrt()).abs() < 1e-15 && (k.center[0] - 1.0).abs() < 1e-15);
/// let p = k.at(0.7);
/// assert!(((p[0] - 2.0).powi(2) + p[1] * p[1] + p[2] * p[2] - 4.0).abs() < 1e-14);
/// ```
pub fn tangent_circle(c0: [f64; 3], d0: f64, c1: [f64; 3], d1: f64) -> Option<TangentCircle> {
    let a = sub(&c1, &c0);
    let l = norm(&a);
    if l <= 0.0 {
        return None;
    }
    let e = scale(&a, 1.0 / l);
    let x = (d0 * d0 - d1 * d1 + l * l) / (2.0 * l);
    let rho2 = d0 * d0 - x * x;
    if rho2.is_nan() || rho2 <= 0.0 {
        return None;
    }
    let (u, v) = basis(&e);
    Some(TangentCircle { center: axpy(&c0, x, &e), radius: rho2.sqrt(), u, v })
}

/// Two unit vectors spanning the plane normal to unit `e`: the first is `e` crossed with
/// the axis `e` is least aligned with.
#[inline]
pub(crate) fn basis(e: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
    let mut k = [0.0; 3];
    let m = (0..3).min_by(|&p, &q| e[p].abs().total_cmp(&e[q].abs())).unwrap_or(0);
    k[m] = 1.0;
    let u = cross(e, &k);
    let u = scale(&u, 1.0 / norm(&u));
    (u, cross(e, &u))
}
