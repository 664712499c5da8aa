//! Generalized winding number (Jacobson et al., 2013): the sum of the signed solid angles
//! of the triangles seen from a point, over 4π. About 1 inside a closed outward mesh, 0
//! outside, and a smooth in-between value near holes, which makes it the inside test of
//! meshes that are not closed ([`super::InsideTest::GeneralizedWinding`]).

use super::{cross, dot, norm, sub};

/// Winding number of the triangles `tris` over `verts` at `p`.
pub fn winding_number(p: [f64; 3], verts: &[[f64; 3]], tris: &[[u32; 3]]) -> f64 {
    let mut sum = 0.0;
    for t in tris {
        let a = sub(verts[t[0] as usize], p);
        let b = sub(verts[t[1] as usize], p);
        let c = sub(verts[t[2] as usize], p);
        let (la, lb, lc) = (norm(a), norm(b), norm(c));
        // Van Oosterom and Strackee (1983)
        let num = dot(a, cross(b, c));
        let den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
        sum += 2.0 * num.atan2(den);
    }
    sum / (4.0 * std::f64::consts::PI)
}
