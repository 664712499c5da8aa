//! Wall-tangent candidates: disks resting on one particle and the container wall.
//!
//! The advancing front places every new disk tangent to two particles, so a front that
//! enters a channel narrower than about two largest disks finds no pair whose tangent disk
//! stays inside, and stops (a 1.5-wide strip of radii up to 0.42 stalls after a few dozen
//! disks). When a front near the wall has no valid pair candidate, grainpack also tries the
//! disks of the drawn radius tangent to the front particle and to the wall: the centres on
//! the circle of radius `r_c + r` around the front particle where the signed distance
//! equals `r`. They let the front creep along walls and through narrow passages (seed
//! thesis section 6.10.2 shows fronts spreading through tentacles), and they are ranked
//! with the pair candidates' rules.

use super::advancing_front::AfState;
use crate::geometry::DVec2;
use smallvec::SmallVec;

/// Ternary-search steps for a short inside arc between two samples (the bracket shrinks
/// by (2/3)^40, about 1e-7 of two sample steps).
const TERNARY_STEPS: usize = 40;
/// Angular samples used to bracket the arc ends where a disk on the circle meets the wall.
const ANGLE_SAMPLES: usize = 32;
/// Bisection steps per arc end: the bracket shrinks to 2^-44 of a sample step, about
/// 1e-14 of the circle's radius, far below the contact threshold (the kept end is always
/// the inside one, so a coarser bracket only leaves a tiny gap to the wall).
const BISECTIONS: usize = 44;

impl AfState<'_> {
    /// Centres of the disks of radius `r` tangent to the particle at `c` (radius `rc`) and
    /// to the wall: the ends of the arcs of the circle `|p - c| = rc + r` where
    /// `signed_distance(p) >= r`, each returned on the inside (`signed_distance >= r`).
    pub(crate) fn wall_tangent_points(&self, c: DVec2, rc: f64, r: f64, out: &mut SmallVec<[DVec2; 4]>) {
        out.clear();
        let big = rc + r;
        let at = |t: f64| c + big * DVec2::new(t.cos(), t.sin());
        let g = |t: f64| self.domain.signed_distance(at(t)) - r;
        let step = std::f64::consts::TAU / ANGLE_SAMPLES as f64;
        let mut gs = [0.0f64; ANGLE_SAMPLES];
        for (k, gk) in gs.iter_mut().enumerate() {
            *gk = g(k as f64 * step);
        }
        // the end of an inside arc between an inside angle and an outside one
        let edge = |tin: f64, tout: f64| {
            let (mut tin, mut tout) = (tin, tout);
            for _ in 0..BISECTIONS {
                let mid = 0.5 * (tin + tout);
                if g(mid) >= 0.0 {
                    tin = mid;
                } else {
                    tout = mid;
                }
            }
            at(tin)
        };
        for k in 0..ANGLE_SAMPLES {
            let (t0, t1) = (k as f64 * step, (k + 1) as f64 * step);
            let (g0, g1) = (gs[k], gs[(k + 1) % ANGLE_SAMPLES]);
            if (g0 >= 0.0) != (g1 >= 0.0) {
                out.push(if g0 >= 0.0 { edge(t0, t1) } else { edge(t1, t0) });
            }
        }
        // an inside arc shorter than a sample step hides between two outside samples: g
        // is (rc + r)-Lipschitz in the angle, so look for one only next to a local maximum
        // close enough to zero, by a ternary search for the maximum
        for k in 0..ANGLE_SAMPLES {
            let (gp, gk, gn) = (gs[(k + ANGLE_SAMPLES - 1) % ANGLE_SAMPLES], gs[k], gs[(k + 1) % ANGLE_SAMPLES]);
            if gk >= 0.0 || gk < gp || gk < gn || gk + big * step < 0.0 {
                continue;
            }
            let t = k as f64 * step;
            let (mut lo, mut hi) = (t - step, t + step);
            for _ in 0..TERNARY_STEPS {
                let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                if g(m1) < g(m2) {
                    lo = m1;
                } else {
                    hi = m2;
                }
            }
            let tm = 0.5 * (lo + hi);
            if g(tm) >= 0.0 {
                out.push(edge(tm, t - step));
                out.push(edge(tm, t + step));
            }
        }
    }
}
