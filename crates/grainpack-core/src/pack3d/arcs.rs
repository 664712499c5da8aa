//! Candidates on one tangent circle, found by the arcs the neighbours block.
//!
//! The centres of a sphere of radius `r` tangent to the front `(c0, r0)` and to a neighbour
//! `(cj, rj)` form a circle ([`TangentCircle`]), `p(t) = m + rho (u cos t + v sin t)`. A
//! further neighbour `k` (centre `ck`, `d_k = r_k + r`) overlaps `p(t)` where
//! `|p(t) - ck| < d_k`; with `w = ck - m` that reads
//!
//! `(w.u) cos t + (w.v) sin t > (|w|^2 + rho^2 - d_k^2) / (2 rho)`,
//!
//! one arc of the circle, whose two ends are the centres tangent to the front, `j` and `k`
//! (what [`super::apollonius::tangent_to_three`] computes in closed form). Working on the
//! circle turns each neighbour into three numbers, so that
//!
//! * a neighbour whose sphere of radius `d_k` holds the whole circle rules out every
//!   candidate on it at once (the common case around a buried front, where a radius
//!   fails after testing hundreds of candidates one by one), and
//! * each candidate's overlap test is two products per neighbour instead of a distance,
//!   and no trigonometric function is evaluated.
//!
//! The overlap tolerance `eps` is carried in the blocking threshold (`d_k - eps`), so the
//! arcs agree with [`super::overlap::clear_of`]; the caller still confirms a winning
//! candidate in space.

use super::apollonius::{basis, TangentCircle};
use super::vec3::{axpy, dot, scale};

/// A circle shorter than this, relative to the distance from the front, holds no
/// candidate (the two spheres barely meet; the arcs' thresholds divide by the radius).
const MIN_CIRCLE_REL: f64 = 1e-9;

/// Which circles a scan works on: those of the neighbours `j` with `j % count == index`,
/// so that one scan can run on two cores.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Part {
    index: usize,
    count: usize,
}

impl Part {
    /// Every circle.
    pub const ALL: Part = Part { index: 0, count: 1 };

    /// The even (`0`) or odd (`1`) neighbours' circles.
    pub const fn half(index: usize) -> Part {
        Part { index, count: 2 }
    }

    /// The neighbours below `n` in this part.
    #[inline]
    pub fn of(self, n: usize) -> std::iter::StepBy<std::ops::Range<usize>> {
        (self.index..n).step_by(self.count)
    }
}

/// The arc of a circle that neighbour `k` blocks: where `a cos t + b sin t > c_eps`; its
/// ends (the tangent points) where `a cos t + b sin t = c`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Arc {
    a: f64,
    b: f64,
    c: f64,
    c_eps: f64,
    /// The neighbour's index in the caller's list.
    pub k: usize,
}

/// A point of the circle by the cosine and sine of its angle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OnCircle {
    pub cos: f64,
    pub sin: f64,
}

impl Arc {
    /// The (at most two) points of the circle tangent to this neighbour.
    #[inline]
    pub(crate) fn ends(&self) -> Option<[OnCircle; 2]> {
        let h2 = self.a * self.a + self.b * self.b;
        if h2.is_nan() || h2 <= 0.0 || self.c * self.c > h2 {
            return None;
        }
        let inv_h = 1.0 / h2.sqrt();
        let (cp, sp) = (self.a * inv_h, self.b * inv_h);
        let cd = self.c * inv_h;
        let sd = (1.0 - cd * cd).max(0.0).sqrt();
        Some([
            OnCircle { cos: cp * cd - sp * sd, sin: sp * cd + cp * sd },
            OnCircle { cos: cp * cd + sp * sd, sin: sp * cd - cp * sd },
        ])
    }

    /// Whether the point `q` of the circle lies in this arc (overlaps `k` beyond `eps`).
    #[inline]
    fn blocks(&self, q: &OnCircle) -> bool {
        self.a * q.cos + self.b * q.sin > self.c_eps
    }
}

/// The neighbours of one front, prepared for one radius: the arcs they block on each
/// tangent circle come from [`FrontArcs::circle`].
///
/// [`FrontArcs::prepare`] takes the front and its neighbours once; [`FrontArcs::circle`]
/// then gives neighbour `j`'s circle and fills a [`CircleArcs`] with the arcs on it. The
/// per-neighbour numbers are kept as separate arrays so that one circle's arcs are a few
/// products over each array (loops the compiler vectorizes). Preparing is `&mut`, the
/// circles are `&self`: several circles can be worked on at once, each with its own arcs.
#[derive(Debug, Default)]
pub(crate) struct FrontArcs {
    c0: [f64; 3],
    d0: f64,
    /// Neighbour centres relative to the front's.
    gx: Vec<f64>,
    gy: Vec<f64>,
    gz: Vec<f64>,
    /// `|g|^2 + d0^2 - d_k^2` and the same with `d_k - eps`.
    q: Vec<f64>,
    qe: Vec<f64>,
}

/// The arcs the neighbours block on one circle (scratch reused from circle to circle).
#[derive(Debug, Default)]
pub(crate) struct CircleArcs {
    /// `g.u`, `g.v`, `c` and `c_eps` of every neighbour.
    ta: Vec<f64>,
    tb: Vec<f64>,
    tc: Vec<f64>,
    tce: Vec<f64>,
    arcs: Vec<Arc>,
    /// Where the arcs of neighbours after the circle's own begin.
    later: usize,
    /// The arc that blocked the last point tested, tried first.
    blocker: usize,
    /// Whether the last circle was found covered by one neighbour.
    covered: bool,
}

impl FrontArcs {
    /// Take the front `(c0, d0 = r0 + r)` and its neighbours `nb` (`[x, y, z, r, ..]`) for a
    /// sphere of radius `r`, overlap tolerance `eps`.
    pub(crate) fn prepare(&mut self, c0: [f64; 3], d0: f64, nb: &[[f64; 5]], r: f64, eps: f64) {
        self.c0 = c0;
        self.d0 = d0;
        let n = nb.len();
        for v in [&mut self.gx, &mut self.gy, &mut self.gz, &mut self.q, &mut self.qe] {
            v.clear();
            v.reserve(n);
        }
        for s in nb {
            let g = [s[0] - c0[0], s[1] - c0[1], s[2] - c0[2]];
            let g2 = dot(&g, &g) + d0 * d0;
            let (dk, dke) = (s[3] + r, s[3] + r - eps);
            self.gx.push(g[0]);
            self.gy.push(g[1]);
            self.gz.push(g[2]);
            self.q.push(g2 - dk * dk);
            self.qe.push(g2 - dke * dke);
        }
    }

    /// The circle of centres tangent to the front and neighbour `j`, its arcs filled;
    /// `None` when no candidate lies on it: the two spheres do not meet, the circle is too
    /// small, or one neighbour blocks all of it.
    pub(crate) fn circle(&self, j: usize, out: &mut CircleArcs) -> Option<TangentCircle> {
        self.circle_among(j, self.gx.len(), out)
    }

    /// [`FrontArcs::circle`] with only the first `n` neighbours (`j < n`).
    fn circle_among(&self, j: usize, n: usize, out: &mut CircleArcs) -> Option<TangentCircle> {
        out.start(n);
        let d0 = self.d0;
        let g = [self.gx[j], self.gy[j], self.gz[j]];
        let l = dot(&g, &g).sqrt();
        if l.is_nan() || l <= 0.0 {
            return None;
        }
        let e = scale(&g, 1.0 / l);
        // x = (d0^2 - d_j^2 + l^2) / 2l, and d_j^2 = l^2 + d0^2 - q_j
        let x = self.q[j] / (2.0 * l);
        let rho2 = d0 * d0 - x * x;
        if rho2.is_nan() || rho2 <= 0.0 {
            return None;
        }
        let rho = rho2.sqrt();
        if rho.is_nan() || rho <= MIN_CIRCLE_REL * d0 {
            return None;
        }
        let (u, v) = basis(&e);
        let inv = 0.5 / rho;
        if self.numbers(j, n, &e, &u, &v, 2.0 * x, inv, out) {
            out.covered = true;
            return None;
        }
        // the arcs of the neighbours whose spheres of radius d_k reach the circle (j's own
        // passes through it)
        let (ta, tb, tc, tce) = (&out.ta[..n], &out.tb[..n], &out.tc[..n], &out.tce[..n]);
        // without branches: every arc is written and kept (the count moved on) when its
        // sphere reaches the circle
        out.arcs.resize(n, Arc { a: 0.0, b: 0.0, c: 0.0, c_eps: 0.0, k: 0 });
        let arcs = &mut out.arcs[..n];
        let mut kept = 0;
        for i in 0..n {
            let (a, b, c) = (ta[i], tb[i], tc[i]);
            arcs[kept] = Arc { a, b, c, c_eps: tce[i], k: i };
            let reaches = (c < 0.0) | (c * c < a * a + b * b);
            kept += (reaches & (i != j)) as usize;
            if i == j {
                out.later = kept;
            }
        }
        out.arcs.truncate(kept);
        Some(TangentCircle { center: axpy(&self.c0, x, &e), radius: rho, u, v })
    }

    /// Whether the first `m` neighbours leave no room on the front: their spheres of radius
    /// `d_k - eps` hold every point at distance `d0` from the front's centre, so that no
    /// sphere of radius `r` touching the front fits anywhere. Shown when every one of
    /// their circles lies in the others' arcs (one covers it, or every arc end lies in
    /// another arc): the union of their caps on that sphere then has no boundary, and is
    /// the whole sphere. `false` where that is not shown (a circle with a clear point, or
    /// with no arc at all), which says nothing.
    #[cfg(test)]
    pub(crate) fn covered_by_first(&self, m: usize, out: &mut CircleArcs) -> bool {
        self.covered_by_first_part(m, Part::ALL, out, &|| false)
    }

    /// [`FrontArcs::covered_by_first`] on the circles of `part` alone (true: every one of
    /// them lies in the others' arcs); `stop` is asked before each circle, and a `true`
    /// from it ends the work with `false` (nothing shown).
    pub(crate) fn covered_by_first_part(
        &self,
        m: usize,
        part: Part,
        out: &mut CircleArcs,
        stop: &dyn Fn() -> bool,
    ) -> bool {
        let m = m.min(self.gx.len());
        let d0 = self.d0;
        for j in part.of(m) {
            if stop() {
                return false;
            }
            let l = (self.gx[j].powi(2) + self.gy[j].powi(2) + self.gz[j].powi(2)).sqrt();
            // d_j^2 = l^2 + d0^2 - q_j; the same with d_j - eps from qe_j
            let dje2 = l * l + d0 * d0 - self.qe[j];
            if dje2 > 0.0 && l + d0 < dje2.sqrt() {
                // the front's whole sphere of centres lies within d_j - eps of c_j
                return true;
            }
            let dj2 = l * l + d0 * d0 - self.q[j];
            if dj2.is_nan() || dj2 <= 0.0 || l >= d0 + dj2.sqrt() || l <= (d0 - dj2.sqrt()).abs() {
                // j's cap is empty (or degenerate): it has no circle to cover
                continue;
            }
            let Some(_) = self.circle_among(j, m, out) else {
                if out.covered {
                    continue;
                }
                return false;
            };
            if out.arcs.is_empty() {
                return false;
            }
            // the ends of an earlier neighbour's arc were tested on its own circle (the
            // same points of the front's sphere), or that circle is covered, and so are they
            for i in out.later..out.arcs.len() {
                let Some(ends) = out.arcs[i].ends() else { return false };
                if ends.iter().any(|q| out.clear(q)) {
                    return false;
                }
            }
        }
        m > 0
    }

    /// Every neighbour's `a`, `b`, `c` and `c_eps` on the circle of axis `e`, basis `u, v`
    /// (offset `x2 / 2` from the front, `inv = 1 / (2 rho)`) into the scratch arrays;
    /// whether one of them but `j` (whose sphere passes through the circle) covers it. A
    /// plain loop over arrays, which the compiler vectorizes (the same operations in the
    /// same order as the scalar code: the same bits on every machine).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn numbers(
        &self,
        j: usize,
        n: usize,
        e: &[f64; 3],
        u: &[f64; 3],
        v: &[f64; 3],
        x2: f64,
        inv: f64,
        out: &mut CircleArcs,
    ) -> bool {
        let (gx, gy, gz, q, qe) = (&self.gx[..n], &self.gy[..n], &self.gz[..n], &self.q[..n], &self.qe[..n]);
        let (ta, tb, tc, tce) = (&mut out.ta[..n], &mut out.tb[..n], &mut out.tc[..n], &mut out.tce[..n]);
        let mut covered = false;
        for i in 0..n {
            let (px, py, pz) = (gx[i], gy[i], gz[i]);
            let te = px * e[0] + py * e[1] + pz * e[2];
            let a = px * u[0] + py * u[1] + pz * u[2];
            let b = px * v[0] + py * v[1] + pz * v[2];
            let c_eps = (qe[i] - x2 * te) * inv;
            ta[i] = a;
            tb[i] = b;
            tc[i] = (q[i] - x2 * te) * inv;
            tce[i] = c_eps;
            covered |= (c_eps < 0.0) & (c_eps * c_eps > a * a + b * b) & (i != j);
        }
        covered
    }
}

impl CircleArcs {
    /// Empty, sized for `n` neighbours.
    fn start(&mut self, n: usize) {
        self.arcs.clear();
        self.later = 0;
        self.blocker = 0;
        self.covered = false;
        for v in [&mut self.ta, &mut self.tb, &mut self.tc, &mut self.tce] {
            v.resize(n, 0.0);
        }
    }

    /// The arcs of neighbours after `j` on `j`'s circle: their ends are
    /// the candidates not already met on an earlier neighbour's circle.
    pub(crate) fn later(&self) -> &[Arc] {
        &self.arcs[self.later..]
    }

    /// Whether point `q` of the circle lies in no arc.
    #[inline]
    pub(crate) fn clear(&mut self, q: &OnCircle) -> bool {
        if self.arcs.get(self.blocker).is_some_and(|a| a.blocks(q)) {
            return false;
        }
        match self.arcs.iter().position(|a| a.blocks(q)) {
            Some(i) => {
                self.blocker = i;
                false
            }
            None => true,
        }
    }
}

/// The point of circle `k` at `q`.
#[inline]
pub(crate) fn point(k: &TangentCircle, q: &OnCircle) -> [f64; 3] {
    axpy(&axpy(&k.center, k.radius * q.cos, &k.u), k.radius * q.sin, &k.v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pack3d::apollonius::tangent_circle;
    use crate::pack3d::overlap::clear_of;
    use crate::pack3d::tangent_to_three;
    use rand::{Rng as _, SeedableRng};

    fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    #[test]
    fn ends_are_the_closed_form_tangent_points() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut checked = 0;
        for _ in 0..2000 {
            let mut c = [[0.0; 3]; 3];
            let mut rr = [0.0; 3];
            for i in 0..3 {
                c[i] = [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
                rr[i] = rng.random_range(0.5..1.5);
            }
            let r = rng.random_range(0.5..1.5);
            let d = [rr[0] + r, rr[1] + r, rr[2] + r];
            let nb = [[c[1][0], c[1][1], c[1][2], rr[1], 0.0], [c[2][0], c[2][1], c[2][2], rr[2], 0.0]];
            let (mut front, mut arcs) = (FrontArcs::default(), CircleArcs::default());
            front.prepare(c[0], d[0], &nb, r, 0.0);
            let closed = tangent_to_three(c[0], d[0], c[1], d[1], c[2], d[2]);
            let Some(k) = front.circle(0, &mut arcs) else {
                // the front and j do not meet, or k holds their whole circle: nothing is
                // tangent to all three
                assert!(closed.is_none(), "{closed:?}");
                continue;
            };
            let ends = arcs.later().first().and_then(|a| a.ends());
            match (closed, ends) {
                (Some(two), Some(ends)) => {
                    for q in ends {
                        let p = point(&k, &q);
                        for i in 0..3 {
                            assert!((dist(&p, &c[i]) - d[i]).abs() < 1e-9, "{p:?} {i}");
                        }
                        assert!(two.iter().any(|x| dist(x, &p) < 1e-7));
                    }
                    checked += 1;
                }
                (None, None) => {}
                // one finds a point where the spheres only graze (rounding): it is tangent
                (a, b) => {
                    let p = a.map(|t| t[0]).or(b.map(|e| point(&k, &e[0]))).unwrap();
                    for i in 0..3 {
                        assert!((dist(&p, &c[i]) - d[i]).abs() < 1e-6, "{a:?} {b:?}");
                    }
                }
            }
        }
        assert!(checked > 200, "{checked}");
    }

    #[test]
    fn arcs_agree_with_the_overlap_test_and_a_covering_sphere_rules_out_the_circle() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let eps = 1e-10;
        let (mut covered, mut points) = (0, 0);
        for _ in 0..500 {
            let c0 = [0.0; 3];
            let cj = [rng.random_range(1.0..2.5), 0.0, 0.0];
            let (r0, rj, r) = (1.0, rng.random_range(0.5..1.5), rng.random_range(0.3..1.0));
            let Some(k) = tangent_circle(c0, r0 + r, cj, rj + r) else { continue };
            let mut nb: Vec<[f64; 5]> = (0..12)
                .map(|_| {
                    [
                        rng.random_range(-2.5..3.5),
                        rng.random_range(-2.5..2.5),
                        rng.random_range(-2.5..2.5),
                        rng.random_range(0.3..1.2),
                        0.0,
                    ]
                })
                .collect();
            nb.insert(0, [cj[0], cj[1], cj[2], rj, 0.0]);
            let (mut front, mut arcs) = (FrontArcs::default(), CircleArcs::default());
            front.prepare(c0, r0 + r, &nb, r, eps);
            let circle = front.circle(0, &mut arcs);
            let open = circle.is_some();
            if let Some(c) = circle {
                assert!(dist(&c.center, &k.center) < 1e-12 && (c.radius - k.radius).abs() < 1e-12);
            }
            for t in 0..64 {
                let t = t as f64 * std::f64::consts::TAU / 64.0;
                let q = OnCircle { cos: t.cos(), sin: t.sin() };
                let p = point(&k, &q);
                let clear = clear_of(&nb[1..], &p, r, eps, &mut 0);
                if open {
                    assert_eq!(arcs.clear(&q), clear, "t {t}");
                    points += 1;
                } else {
                    assert!(!clear, "a covered circle has a clear point at t {t}");
                    covered += 1;
                }
            }
        }
        assert!(covered > 100 && points > 1000, "{covered} {points}");
    }

    /// Points on the sphere of radius `d0` around the origin, near-uniform.
    fn sphere_points(d0: f64, n: usize) -> Vec<[f64; 3]> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let s = (1.0 - z * z).sqrt();
                let t = golden * i as f64;
                [d0 * s * t.cos(), d0 * s * t.sin(), d0 * z]
            })
            .collect()
    }

    #[test]
    fn a_front_shown_covered_has_no_clear_position_and_a_buried_one_is_shown() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let eps = 1e-10;
        let (mut shown, mut open) = (0, 0);
        for case in 0..400 {
            let (r0, r) = (1.0, rng.random_range(0.3..1.0));
            let d0 = r0 + r;
            // neighbours touching the front, more of them in later cases (buried fronts)
            let count = 6 + case % 40;
            let mut nb: Vec<[f64; 5]> = Vec::new();
            for _ in 0..count {
                let rk: f64 = rng.random_range(0.5..1.5);
                let dir = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0f64)];
                let l = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
                let at = (r0 + rk) * rng.random_range(1.0..1.15);
                nb.push([dir[0] / l * at, dir[1] / l * at, dir[2] / l * at, rk, 0.0]);
            }
            let mut front = FrontArcs::default();
            front.prepare([0.0; 3], d0, &nb, r, eps);
            let mut arcs = CircleArcs::default();
            let covered = front.covered_by_first(nb.len(), &mut arcs);
            let clear = sphere_points(d0, 4000).into_iter().filter(|p| clear_of(&nb, p, r, eps, &mut 0)).count();
            if covered {
                assert_eq!(clear, 0, "case {case}: shown covered, yet {clear} positions are clear");
                shown += 1;
            } else if clear > 0 {
                open += 1;
            }
        }
        assert!(shown > 50 && open > 50, "{shown} {open}");
        // twelve unit spheres around a unit front (an FCC shell) leave no room for 0.5
        let s = 2f64.sqrt();
        let shell: Vec<[f64; 5]> =
            [[1.0, 1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 1.0, 1.0], [0.0, 1.0, -1.0]]
                .iter()
                .flat_map(|&[x, y, z]| [[x * s, y * s, z * s, 1.0, 0.0], [-x * s, -y * s, -z * s, 1.0, 0.0]])
                .collect();
        let mut front = FrontArcs::default();
        front.prepare([0.0; 3], 1.5, &shell, 0.5, eps);
        assert!(front.covered_by_first(12, &mut CircleArcs::default()));
        // with one of them gone, a sphere of 0.5 fits in the gap
        front.prepare([0.0; 3], 1.5, &shell[1..], 0.5, eps);
        assert!(!front.covered_by_first(11, &mut CircleArcs::default()));
    }
}
