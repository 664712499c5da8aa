//! Centres tangent to two spheres and the wall: on the circle of positions tangent to the
//! two spheres ([`TangentCircle`]), the angles where the container's signed distance
//! equals the radius. The wall near the circle is first taken as the plane through the
//! closest boundary point of the circle's centre, which gives the crossings in closed form;
//! each is then refined on the true field by Newton's method along the circle (the field's
//! gradient gives the derivative), until the distance lies in `[r, r + tol]`. Exact planes
//! (a box's faces) converge at once; curved and meshed walls in a few steps.

use super::apollonius::TangentCircle;
use super::vec3::{dot, sub};
use super::Field;

/// Newton steps along the circle at most.
const NEWTON_ITERATIONS: usize = 8;
/// Largest Newton step, in radians (a larger one leaves the crossing's neighbourhood).
const NEWTON_MAX_STEP: f64 = 0.5;

/// Calls `out` with every point of `k` found at distance `r` to `r + tol` from the wall,
/// refining only the plane's crossings that `worth` accepts (the caller's cheap test that
/// a candidate near the guess could be valid and win).
pub(crate) fn wall_points<F: Field<3> + ?Sized>(
    field: &F,
    k: &TangentCircle,
    r: f64,
    tol: f64,
    mut worth: impl FnMut(&[f64; 3]) -> bool,
    mut out: impl FnMut([f64; 3]),
) {
    // the field's quick answer (a mesh's nearby triangles): only a first guess, refined below
    let (dc, n) = field.sdf(&k.center);
    // the field is Lipschitz (1 for a distance): no point of the circle comes within r of
    // the wall
    let lip = field.lipschitz();
    if dc - lip * k.radius > r + tol || dc + lip * k.radius < r {
        return;
    }
    // the plane through the closest point, normal n (inward): n.(x - centre) = r - dc on
    // the crossings, i.e. a cos t + b sin t = c
    let (a, b, c) = (k.radius * dot(&n, &k.u), k.radius * dot(&n, &k.v), r + 0.5 * tol - dc);
    let h = a.hypot(b);
    if h.is_nan() || h <= 0.0 || c.abs() > h {
        return;
    }
    let phi = b.atan2(a);
    let spread = (c / h).acos();
    for t0 in [phi - spread, phi + spread] {
        if !worth(&k.at(t0)) {
            continue;
        }
        if let Some(p) = refine(field, k, r, tol, t0) {
            out(p);
        }
        if spread == 0.0 {
            break;
        }
    }
}

/// Newton's method from angle `t` on `sdf(k(t)) = r + tol / 2`, stopping inside the band
/// `[r, r + tol]`; `None` when it does not get there. The steps use the field's quick
/// answer while it is outside the band, the exact distance once it is inside.
fn refine<F: Field<3> + ?Sized>(field: &F, k: &TangentCircle, r: f64, tol: f64, mut t: f64) -> Option<[f64; 3]> {
    let band = 0.0..=tol;
    let mut exact = false;
    for _ in 0..=NEWTON_ITERATIONS {
        let (s, co) = t.sin_cos();
        let p = k.at_cos_sin(co, s);
        let (mut d, mut g) = if exact { field.sdf_within(&p, 2.0 * r + tol) } else { field.sdf(&p) };
        if !exact && band.contains(&(d - r)) {
            exact = true;
            (d, g) = field.sdf_within(&p, 2.0 * r + tol);
        }
        let excess = d - r;
        if exact && band.contains(&excess) {
            return Some(p);
        }
        // d/dt of the point on the circle
        let dp = sub(&k.at_cos_sin(co - s, s + co), &p);
        let slope = dot(&g, &dp);
        if slope.is_nan() || slope == 0.0 {
            return None;
        }
        let step = (excess - 0.5 * tol) / slope;
        t -= step.clamp(-NEWTON_MAX_STEP, NEWTON_MAX_STEP);
    }
    None
}
