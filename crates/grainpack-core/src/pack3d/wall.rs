//! Centres tangent to two spheres and the wall: on the circle of positions tangent to the
//! two spheres ([`TangentCircle`]), the angles where the container's signed distance
//! equals the radius, bracketed by sampling the circle and refined by the Illinois
//! variant of regula falsi. Exact planes (a box's faces) and curved or meshed walls are
//! served alike through the container's field.

use super::apollonius::TangentCircle;
use super::Field;

/// Angles at which the circle is sampled to bracket the wall crossings.
const WALL_SAMPLES: usize = 16;
const _: () = assert!(WALL_SAMPLES == 16, "SAMPLE_COS_SIN is built for sixteen samples");
/// `(cos, sin)` of the sample angles `2 π s / WALL_SAMPLES`, by the half- and
/// double-angle identities from the exact values at the quarter turns.
const SAMPLE_COS_SIN: [(f64, f64); WALL_SAMPLES] = {
    // cos and sin of 22.5 degrees and 45 degrees
    const C1: f64 = 0.923_879_532_511_286_7;
    const S1: f64 = 0.382_683_432_365_089_8;
    const H: f64 = std::f64::consts::FRAC_1_SQRT_2;
    let first: [(f64, f64); 5] = [(1.0, 0.0), (C1, S1), (H, H), (S1, C1), (0.0, 1.0)];
    let mut out = [(0.0, 0.0); WALL_SAMPLES];
    let mut s = 0;
    while s < WALL_SAMPLES {
        let (q, m) = (s / 4, s % 4);
        let (c, si) = first[m];
        // rotate by q quarter turns
        out[s] = match q {
            0 => (c, si),
            1 => (-si, c),
            2 => (-c, -si),
            _ => (si, -c),
        };
        s += 1;
    }
    out
};
/// Iterations of one bracketed root search at most.
const ROOT_ITERATIONS: usize = 64;

/// Signed distance from `p` minus `r`, exact wherever the wall is within `2 r` (beyond,
/// any larger value: only the sign matters there).
#[inline]
fn excess<F: Field<3> + ?Sized>(field: &F, p: &[f64; 3], r: f64) -> f64 {
    field.sdf_within(p, 2.0 * r).0 - r
}

/// Calls `out` with every point of `k` found at distance `r` from the wall (to `tol`,
/// never outside: the point kept is on the inside of the crossing).
pub(crate) fn wall_points<F: Field<3> + ?Sized>(
    field: &F,
    k: &TangentCircle,
    r: f64,
    tol: f64,
    mut out: impl FnMut([f64; 3]),
) {
    // no point of the circle comes within r of the wall (the field is 1-Lipschitz)
    let reach = r + k.radius + tol;
    let dc = field.sdf_within(&k.center, reach).0;
    if dc - k.radius > r + tol || dc + k.radius < r - tol {
        return;
    }
    let step = std::f64::consts::TAU / WALL_SAMPLES as f64;
    let g0 = excess(field, &k.at_cos_sin(1.0, 0.0), r);
    let (mut ta, mut ga) = (0.0, g0);
    for s in 1..=WALL_SAMPLES {
        let tb = s as f64 * step;
        let gb = if s == WALL_SAMPLES {
            g0
        } else {
            let (c, si) = SAMPLE_COS_SIN[s];
            excess(field, &k.at_cos_sin(c, si), r)
        };
        if (ga >= 0.0) != (gb >= 0.0) {
            if let Some(t) = bracketed_root(field, k, r, tol, (ta, ga), (tb, gb)) {
                out(k.at(t));
            }
        }
        (ta, ga) = (tb, gb);
    }
}

/// The angle in `[a, b]` (excess of opposite signs at the ends) where the excess crosses
/// zero, on the inside side within `tol`.
fn bracketed_root<F: Field<3> + ?Sized>(
    field: &F,
    k: &TangentCircle,
    r: f64,
    tol: f64,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
) -> Option<f64> {
    let mut side = 0i8;
    for _ in 0..ROOT_ITERATIONS {
        let (t_in, g_in) = if ga >= 0.0 { (a, ga) } else { (b, gb) };
        if g_in <= 0.25 * tol || (b - a).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0) {
            return (g_in >= 0.0 && g_in <= tol).then_some(t_in);
        }
        let t = (a * gb - b * ga) / (gb - ga);
        let t = if t.is_finite() && t > a.min(b) && t < a.max(b) { t } else { 0.5 * (a + b) };
        let g = excess(field, &k.at(t), r);
        if (g >= 0.0) == (ga >= 0.0) {
            (a, ga) = (t, g);
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            (b, gb) = (t, g);
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
    }
    let (t_in, g_in) = if ga >= 0.0 { (a, ga) } else { (b, gb) };
    (g_in >= 0.0 && g_in <= tol).then_some(t_in)
}
