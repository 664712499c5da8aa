//! The validity tests of a candidate sphere: clear of its neighbours, inside the wall.

use super::Field;
use crate::tolerance::METRIC_CONTACT_REL;

/// Whether `(p, r)` overlaps none of `nb` (`[x, y, z, r, ..]`) beyond `eps`. `blocker` is the
/// index of the sphere that refused the previous candidate, tried first (neighbouring
/// candidates are often refused by the same sphere); it is updated.
#[inline]
pub(crate) fn clear_of(nb: &[[f64; 5]], p: &[f64; 3], r: f64, eps: f64, blocker: &mut usize) -> bool {
    let overlaps = |s: &[f64; 5]| {
        let lim = s[3] + r - eps;
        let d = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < lim * lim
    };
    if nb.get(*blocker).is_some_and(overlaps) {
        return false;
    }
    match nb.iter().position(overlaps) {
        Some(i) => {
            *blocker = i;
            false
        }
        None => true,
    }
}

/// Whether a sphere `(p, r)` lies inside the container, to `eps`.
#[inline]
pub(crate) fn inside<F: Field<3> + ?Sized>(field: &F, p: &[f64; 3], r: f64, eps: f64) -> bool {
    field.sdf_within(p, r + eps).0 >= r - eps
}

/// Spheres of `nb` that `(p, r)` touches (gap below the metrics' contact tolerance).
pub(crate) fn touching(nb: &[[f64; 5]], p: &[f64; 3], r: f64) -> usize {
    nb.iter()
        .filter(|s| {
            let lim = (s[3] + r) * (1.0 + METRIC_CONTACT_REL);
            let d = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < lim * lim
        })
        .count()
}

/// The order of neighbours around a front at `c`, nearest first (the likeliest to refuse a
/// candidate tangent to the front): the power distance `|s - c|^2 - r_s^2`.
#[inline]
pub(crate) fn nearness(s: &[f64; 5], c: &[f64; 3]) -> f64 {
    (s[0] - c[0]).powi(2) + (s[1] - c[1]).powi(2) + (s[2] - c[2]).powi(2) - s[3] * s[3]
}
