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

/// Angular samples used to bracket the arc ends where a disk on the circle meets the wall.
const ANGLE_SAMPLES: usize = 48;
/// Bisection steps per arc end (the bracket shrinks by 2^-52 of a sample step).
const BISECTIONS: usize = 52;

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
        let mut prev_t = 0.0;
        let mut prev_g = g(0.0);
        for k in 1..=ANGLE_SAMPLES {
            let t = k as f64 * step;
            let gt = if k == ANGLE_SAMPLES { g(0.0) } else { g(t) };
            if (prev_g >= 0.0) != (gt >= 0.0) {
                // bisect, keeping the inside end
                let (mut tin, mut tout) = if prev_g >= 0.0 { (prev_t, t) } else { (t, prev_t) };
                for _ in 0..BISECTIONS {
                    let mid = 0.5 * (tin + tout);
                    if g(mid) >= 0.0 {
                        tin = mid;
                    } else {
                        tout = mid;
                    }
                }
                out.push(at(tin));
            }
            prev_t = t;
            prev_g = gt;
        }
    }
}
