//! The randomly offset distance field of XProtoSphere's first round (Eq. 6): the
//! container's distance folded at level sets `s` apart, so that the first prototypes spread
//! over the whole container instead of gathering at its deepest points.

use crate::vector::scale;

/// Eq. 6: the randomly offset distance and its gradient from the container's.
#[inline]
pub fn offset_distance<const D: usize>(d: f64, g: [f64; D], s: f64) -> (f64, [f64; D]) {
    if d <= 0.0 || s <= 0.0 {
        return (d, g);
    }
    let upper = (d / s).ceil() * s - d;
    let lower = d - (d / s).floor() * s;
    if d <= upper && d <= lower {
        (d, g)
    } else if lower <= upper {
        // distance grows inward from the lower level set
        (lower, g)
    } else {
        (upper, scale(&g, -1.0))
    }
}
