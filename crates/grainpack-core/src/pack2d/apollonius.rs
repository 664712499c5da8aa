//! Circles tangent to three given circles (the problem of Apollonius), for IS holes.
//!
//! A circle `(x, r)` externally tangent to the circles `(c_i, r_i)` satisfies
//! `|x - c_i| = r + r_i` for `i = 1, 2, 3` (seed thesis, section 5.1.1). With circle 1
//! moved to the origin, subtracting equation 1 from equations 2 and 3 leaves two equations
//! linear in `(x, r)`:
//!
//! `p_i . x = b_i + e_i r`, with `p_i = c_i - c_1`, `b_i = (|p_i|^2 - r_i^2 + r_1^2) / 2`,
//! `e_i = r_1 - r_i`.
//!
//! When `p_2` and `p_3` are independent this gives `x = u + v r`, and equation 1 becomes the
//! quadratic `(v.v - 1) r^2 + 2 (u.v - r_1) r + (u.u - r_1^2) = 0`. When the centres are
//! collinear the 2x2 system is singular; in a frame whose first axis is the line of centres
//! the two equations fix the abscissa and `r` instead, and equation 1 gives the ordinate
//! (two mirror solutions). Every root is polished by Newton steps on the three original
//! equations and kept only when it satisfies them.
//!
//! Everything is computed relative to circle 1 and in units of the configuration's size,
//! so the thresholds are scale-free.

use crate::geometry::DVec2;
use smallvec::SmallVec;

/// Relative sine of the angle between `p_2` and `p_3` below which the centres are treated
/// as collinear (then solved in the rotated frame, then polished).
const COLLINEAR_SIN: f64 = 1e-7;
/// Residual (in units of the configuration's size) a returned circle may leave.
const RESIDUAL_TOL: f64 = 1e-9;
/// Radii below this (relative to the size) are not circles.
const MIN_RADIUS_REL: f64 = 1e-12;

/// All circles `(center, radius)` with `radius > 0` externally tangent to the three given
/// circles: `|center - c_i| = radius + r_i`. At most two exist (except in degenerate
/// configurations with infinitely many, for which none is returned).
pub(crate) fn tangent_circles(c: [(DVec2, f64); 3]) -> SmallVec<[(DVec2, f64); 2]> {
    let mut out = SmallVec::new();
    let (o, r1) = c[0];
    let scale = (c[1].0 - o).length().max((c[2].0 - o).length()).max(r1.abs()).max(c[1].1.abs()).max(c[2].1.abs());
    if !(scale > 0.0 && scale.is_finite()) {
        return out;
    }
    let inv = 1.0 / scale;
    // scaled, relative to circle 1
    let p2 = (c[1].0 - o) * inv;
    let p3 = (c[2].0 - o) * inv;
    let (r1, r2, r3) = (r1 * inv, c[1].1 * inv, c[2].1 * inv);
    let (l2, l3) = (p2.length(), p3.length());
    if l2 < 1e-14 || l3 < 1e-14 || (p2 - p3).length() < 1e-14 {
        return out; // coincident centres
    }
    let b2 = 0.5 * (p2.length_squared() - r2 * r2 + r1 * r1);
    let b3 = 0.5 * (p3.length_squared() - r3 * r3 + r1 * r1);
    let (e2, e3) = (r1 - r2, r1 - r3);
    let det = p2.perp_dot(p3);
    let mut raw: SmallVec<[(DVec2, f64); 2]> = SmallVec::new();
    if det.abs() > COLLINEAR_SIN * l2 * l3 {
        // x = u + v r from [p2; p3] x = b + e r
        let solve = |s2: f64, s3: f64| DVec2::new(p3.y * s2 - p2.y * s3, -p3.x * s2 + p2.x * s3) / det;
        let u = solve(b2, b3);
        let v = solve(e2, e3);
        let qa = v.length_squared() - 1.0;
        let qb = u.dot(v) - r1; // half the linear coefficient
        let qc = u.length_squared() - r1 * r1;
        for r in quadratic_roots(qa, qb, qc, 1.0 + v.length_squared()) {
            raw.push((u + v * r, r));
        }
    } else {
        // collinear: rotate so that the line of centres is the first axis
        let d = if l2 >= l3 { p2 / l2 } else { p3 / l3 };
        let n = d.perp();
        let (q2, q3) = (p2.dot(d), p3.dot(d));
        // [q2, -e2; q3, -e3] (x', r) = (b2, b3)
        let det2 = -q2 * e3 + e2 * q3;
        if det2.abs() > 1e-12 * (q2.abs() + q3.abs()) * (1.0 + e2.abs() + e3.abs()) {
            let xp = (-b2 * e3 + e2 * b3) / det2;
            let r = (q2 * b3 - q3 * b2) / det2;
            let y2 = (r + r1) * (r + r1) - xp * xp;
            if y2 >= -1e-12 {
                let y = y2.max(0.0).sqrt();
                raw.push((d * xp + n * y, r));
                if y > 0.0 {
                    raw.push((d * xp - n * y, r));
                }
            }
        }
    }
    let pts = [DVec2::ZERO, p2, p3];
    let rad = [r1, r2, r3];
    for (x, r) in raw {
        let Some((x, r)) = polish(x, r, &pts, &rad) else { continue };
        if r > MIN_RADIUS_REL && residual(x, r, &pts, &rad) <= RESIDUAL_TOL {
            // the two roots may coincide (double root): keep one
            if out.iter().any(|&(y, s): &(DVec2, f64)| {
                (y - (o + x * scale)).length() <= 1e-9 * scale && (s - r * scale).abs() <= 1e-9 * scale
            }) {
                continue;
            }
            out.push((o + x * scale, r * scale));
        }
    }
    out
}

/// Real roots of `a r^2 + 2 b r + c = 0` (`norm` measures the size of `a`'s terms, to tell
/// a vanishing `a` from cancellation noise).
fn quadratic_roots(a: f64, b: f64, c: f64, norm: f64) -> SmallVec<[f64; 2]> {
    let mut out = SmallVec::new();
    if a.abs() <= 1e-13 * norm {
        // linear: 2 b r + c = 0
        if b != 0.0 {
            out.push(-c / (2.0 * b));
        }
        return out;
    }
    let mut disc = b * b - a * c;
    if disc < 0.0 {
        if disc >= -1e-12 * (b * b + (a * c).abs()) {
            disc = 0.0;
        } else {
            return out;
        }
    }
    let s = disc.sqrt();
    // stable form: q = -(b + sign(b) s), roots q / a and c / q
    let q = -(b + if b >= 0.0 { s } else { -s });
    if q != 0.0 {
        out.push(q / a);
        out.push(c / q);
    } else {
        out.push(0.0);
    }
    out
}

/// Largest violation of `|x - c_i| = r + r_i`.
fn residual(x: DVec2, r: f64, pts: &[DVec2; 3], rad: &[f64; 3]) -> f64 {
    (0..3).map(|i| ((x - pts[i]).length() - r - rad[i]).abs()).fold(0.0, f64::max)
}

/// Newton steps on `F_i = |x - c_i| - r - r_i`; returns the polished root, or the input when
/// a step does not reduce the residual. `None` when the input is not finite.
fn polish(mut x: DVec2, mut r: f64, pts: &[DVec2; 3], rad: &[f64; 3]) -> Option<(DVec2, f64)> {
    if !(x.is_finite() && r.is_finite()) {
        return None;
    }
    let mut res = residual(x, r, pts, rad);
    for _ in 0..6 {
        if res <= 1e-15 {
            break;
        }
        let mut jac = [[0.0; 3]; 3];
        let mut f = [0.0; 3];
        for i in 0..3 {
            let d = x - pts[i];
            let l = d.length();
            if l == 0.0 {
                return Some((x, r));
            }
            jac[i] = [d.x / l, d.y / l, -1.0];
            f[i] = l - r - rad[i];
        }
        let Some(step) = solve3(jac, f) else { break };
        let (nx, nr) = (x - DVec2::new(step[0], step[1]), r - step[2]);
        let nres = residual(nx, nr, pts, rad);
        // stop unless the residual fell (a NaN stops too)
        if nres.is_nan() || res.is_nan() || nres >= res {
            break;
        }
        x = nx;
        r = nr;
        res = nres;
    }
    Some((x, r))
}

/// Solve `m s = f` by Cramer's rule; `None` when singular.
fn solve3(m: [[f64; 3]; 3], f: [f64; 3]) -> Option<[f64; 3]> {
    let det3 = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det3(m);
    if d.is_nan() || d.abs() <= 1e-300 {
        return None;
    }
    let mut s = [0.0; 3];
    for (k, sk) in s.iter_mut().enumerate() {
        let mut a = m;
        for i in 0..3 {
            a[i][k] = f[i];
        }
        *sk = det3(a) / d;
    }
    s.iter().all(|v| v.is_finite()).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn res(c: &[(DVec2, f64); 3], x: DVec2, r: f64) -> f64 {
        c.iter().map(|&(ci, ri)| ((x - ci).length() - r - ri).abs()).fold(0.0, f64::max)
    }

    /// Three mutually tangent circles with radii `r`, circle 1 at `o`, circle 2 along `dir`.
    fn tangent_triplet(o: DVec2, dir: f64, r: [f64; 3]) -> [(DVec2, f64); 3] {
        let a = DVec2::new(dir.cos(), dir.sin());
        let c2 = o + a * (r[0] + r[1]);
        // third centre: intersection of circles |x - o| = r0 + r2, |x - c2| = r1 + r2
        let (d1, d2, d) = (r[0] + r[2], r[1] + r[2], r[0] + r[1]);
        let along = (d1 * d1 - d2 * d2 + d * d) / (2.0 * d);
        let h = (d1 * d1 - along * along).sqrt();
        let c3 = o + a * along + a.perp() * h;
        [(o, r[0]), (c2, r[1]), (c3, r[2])]
    }

    #[test]
    fn descartes_inner_soddy_circle() {
        for (r, o, dir) in [
            ([1.0, 1.0, 1.0], DVec2::ZERO, 0.0),
            ([0.42, 0.06, 0.2], DVec2::new(97.3, 12.1), 1.3),
            ([0.3, 0.3, 0.07], DVec2::new(-5.0, 40.0), 4.0),
            ([1e-3, 2e-3, 5e-4], DVec2::new(1.0, 1.0), 2.2),
            ([250.0, 40.0, 90.0], DVec2::new(-1e3, 2e3), 0.4),
        ] {
            let c = tangent_triplet(o, dir, r);
            let k: Vec<f64> = r.iter().map(|x| 1.0 / x).collect();
            let k4 = k[0] + k[1] + k[2] + 2.0 * (k[0] * k[1] + k[1] * k[2] + k[2] * k[0]).sqrt();
            let want = 1.0 / k4;
            let sols = tangent_circles(c);
            let best = sols.iter().map(|s| (s.1 - want).abs() / want).fold(f64::INFINITY, f64::min);
            assert!(best < 1e-9, "{r:?}: {sols:?} want {want}");
            // the inner circle lies inside the triangle of centres
            let inner = sols.iter().find(|s| (s.1 - want).abs() / want < 1e-9).unwrap();
            let (a, b, cc) = (c[0].0, c[1].0, c[2].0);
            let side = |p: DVec2, q: DVec2| (q - p).perp_dot(inner.0 - p);
            assert!(side(a, b) > 0.0 && side(b, cc) > 0.0 && side(cc, a) > 0.0);
            for s in &sols {
                assert!(res(&c, s.0, s.1) < 1e-9 * r.iter().fold(0.0f64, |m, x| m.max(*x)));
            }
        }
    }

    #[test]
    fn outer_soddy_circle_when_it_is_external() {
        // k1 + k2 + k3 - 2 sqrt(...) > 0: the outer Soddy circle is externally tangent too
        let r = [1.0, 1.0, 0.01];
        let c = tangent_triplet(DVec2::ZERO, 0.7, r);
        let k: Vec<f64> = r.iter().map(|x| 1.0 / x).collect();
        let s = (k[0] * k[1] + k[1] * k[2] + k[2] * k[0]).sqrt();
        let outer = k[0] + k[1] + k[2] - 2.0 * s;
        assert!(outer > 0.0);
        let sols = tangent_circles(c);
        assert_eq!(sols.len(), 2, "{sols:?}");
        let mut got: Vec<f64> = sols.iter().map(|s| s.1).collect();
        got.sort_by(f64::total_cmp);
        let mut want = [1.0 / (k[0] + k[1] + k[2] + 2.0 * s), 1.0 / outer];
        want.sort_by(f64::total_cmp);
        for i in 0..2 {
            assert!((got[i] - want[i]).abs() < 1e-9 * want[i], "{got:?} vs {want:?}");
        }
    }

    #[test]
    fn three_equal_circles_apart() {
        // equilateral triangle of side 3, unit circles: r = sqrt 3 - 1 at the circumcentre
        let c = [(DVec2::ZERO, 1.0), (DVec2::new(3.0, 0.0), 1.0), (DVec2::new(1.5, 1.5 * 3f64.sqrt()), 1.0)];
        let sols = tangent_circles(c);
        assert_eq!(sols.len(), 1, "{sols:?}");
        assert!((sols[0].1 - (3f64.sqrt() - 1.0)).abs() < 1e-12);
        assert!((sols[0].0 - DVec2::new(1.5, 0.5 * 3f64.sqrt())).length() < 1e-12);
    }

    #[test]
    fn collinear_centres() {
        // (0,0) r 1, (3,0) r 0.5, (6,0) r 1: x = 3, y = +-8.75, r = 8.25
        for (o, rot) in [(DVec2::ZERO, 0.0), (DVec2::new(50.0, -20.0), 0.9)] {
            let a = DVec2::new(f64::cos(rot), f64::sin(rot));
            let m = |x: f64, y: f64| o + a * x + a.perp() * y;
            let c = [(m(0.0, 0.0), 1.0), (m(3.0, 0.0), 0.5), (m(6.0, 0.0), 1.0)];
            let sols = tangent_circles(c);
            assert_eq!(sols.len(), 2, "{sols:?}");
            for s in &sols {
                assert!((s.1 - 8.25).abs() < 1e-9, "{s:?}");
                let near = (s.0 - m(3.0, 8.75)).length().min((s.0 - m(3.0, -8.75)).length());
                assert!(near < 1e-9, "{s:?}");
            }
            assert!((sols[0].0 - sols[1].0).length() > 17.0);
            // equal radii, equally spaced: no circle
            let c = [(m(0.0, 0.0), 1.0), (m(3.0, 0.0), 1.0), (m(6.0, 0.0), 1.0)];
            assert!(tangent_circles(c).is_empty());
        }
        // nearly collinear: still correct, by substitution
        let c = [(DVec2::ZERO, 1.0), (DVec2::new(3.0, 1e-9), 0.5), (DVec2::new(6.0, 0.0), 1.0)];
        let sols = tangent_circles(c);
        assert_eq!(sols.len(), 2, "{sols:?}");
        for s in &sols {
            assert!(res(&c, s.0, s.1) < 1e-10, "{s:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, .. ProptestConfig::default() })]

        /// Any three circles: every returned circle satisfies the three tangency equations.
        #[test]
        fn returned_circles_are_tangent(
            x in prop::array::uniform3(-10.0f64..10.0), y in prop::array::uniform3(-10.0f64..10.0),
            r in prop::array::uniform3(0.01f64..3.0), off in -1e3f64..1e3,
        ) {
            let c = [0, 1, 2].map(|i| (DVec2::new(x[i] + off, y[i] - off), r[i]));
            let size = 20.0 + 3.0;
            for s in tangent_circles(c) {
                prop_assert!(s.1 > 0.0);
                prop_assert!(res(&c, s.0, s.1) < 1e-8 * size, "{:?} -> {:?}", c, s);
            }
        }

        /// A circle touched from outside by three random circles is found again.
        #[test]
        fn known_circle_is_recovered(
            cx in -50.0f64..50.0, cy in -50.0f64..50.0, r in 0.01f64..2.0,
            a in prop::array::uniform3(0.0f64..std::f64::consts::TAU),
            ri in prop::array::uniform3(0.01f64..2.0),
        ) {
            let x = DVec2::new(cx, cy);
            let dirs = a.map(|t| DVec2::new(t.cos(), t.sin()));
            // skip near-degenerate directions (two contacts almost at the same point)
            for i in 0..3 {
                for j in i + 1..3 {
                    prop_assume!((dirs[i] - dirs[j]).length() > 0.05);
                }
            }
            let c = [0, 1, 2].map(|i| (x + dirs[i] * (r + ri[i]), ri[i]));
            let sols = tangent_circles(c);
            let scale = r + 4.0;
            let hit = sols.iter().any(|s| (s.0 - x).length() < 1e-6 * scale && (s.1 - r).abs() < 1e-6 * scale);
            prop_assert!(hit, "{:?}: {:?} not in {:?}", c, (x, r), sols);
        }
    }
}
