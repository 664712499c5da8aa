//! The solid phase of a 3D image (a micro-CT volume) as a container: the signed distance at
//! every voxel centre from the exact Euclidean distance transform ([`crate::spatial::edt3`])
//! of the other phase, moved half a voxel so that the surface lies halfway between solid and
//! pore voxel centres (as the 2D images' contours do), and interpolated trilinearly between
//! the centres. Everything outside the image is pore: a solid voxel on the image's side is
//! bounded by its face there.
//!
//! Interpolated, the distance overshoots where the pore is concave (a single pore voxel, a
//! pore edge): it can be positive inside a pore voxel. Within [`PORE_CAP_REACH`] of a pore
//! voxel the value is therefore capped by [`PORE_CAP_SLOPE`] times the exact distance to the
//! pore voxels' cubes of the 3 x 3 x 3 voxels around the point (a cube outside that block is
//! at least that far), and is negative inside a pore voxel, so that no point of a pore
//! voxel is ever inside. At the reach the cap is above the interpolation (which overshoots
//! the cubes' distance by well under a voxel), so the two meet continuously. The field is
//! not a distance: its slope is up to `sqrt(3)` (trilinear interpolation of samples that
//! differ by at most a voxel between neighbours) or the cap's; [`VOXEL_LIPSCHITZ`] bounds it
//! for the packers.

use super::{norm, normalized, sub, Domain3};
use crate::CoreError;

/// Reach (in voxels) of the cap by the pore voxels' cubes: the distance to a cube outside
/// the 3 x 3 x 3 voxels around a point is at least this.
pub const PORE_CAP_REACH: f64 = 1.0;
/// The cap is this times the distance to the pore voxels' cubes.
pub const PORE_CAP_SLOPE: f64 = 1.9;
/// Bound on the field's slope (see the module's notes).
pub const VOXEL_LIPSCHITZ: f64 = 2.0;
/// A voxel whose centre value (voxels) is at most this has a pore voxel among its 26
/// neighbours: the nearest pore centre is within `sqrt(3)` (offsets of squared length at
/// most 3 have no component above 1), less the half voxel of the surface, plus rounding.
const PORE_NEIGHBOUR_VALUE: f32 = 1.732_051 - 0.5 + 1e-4;

/// A voxel image's solid phase.
pub struct VoxelVolume {
    /// Voxels along x, y, z, with a border of one pore voxel on every side.
    n: [usize; 3],
    voxel: f64,
    /// Centre of padded voxel (0, 0, 0).
    origin: [f64; 3],
    /// Lower corner of voxel (0, 0, 0) of the image (not padded).
    corner: [f64; 3],
    /// Signed distance (voxel units, positive in the solid) at each padded voxel centre.
    sd: Vec<f32>,
    solid_voxels: usize,
    max_distance: f64,
}

impl VoxelVolume {
    /// The solid phase of the `n[0] x n[1] x n[2]` flags `solid` (x fastest); voxel
    /// `(i, j, k)` covers `[i, i + 1] x [j, j + 1] x [k, k + 1] * voxel`. Refused without a
    /// solid voxel or with a voxel size that is not positive.
    pub fn new(solid: &[bool], n: [usize; 3], voxel: f64) -> Result<VoxelVolume, CoreError> {
        VoxelVolume::at_corner(solid, n, voxel, [0.0; 3])
    }

    /// [`VoxelVolume::new`] with voxel `(0, 0, 0)`'s lower corner at `corner` (a part of a
    /// larger image: voxel `(i, j, k)` covers `corner + [i, i + 1] x ... * voxel`).
    pub fn at_corner(solid: &[bool], n: [usize; 3], voxel: f64, corner: [f64; 3]) -> Result<VoxelVolume, CoreError> {
        if !(voxel.is_finite() && voxel > 0.0) {
            return Err(CoreError::param("domain.voxel_size", "must be a positive number"));
        }
        assert_eq!(solid.len(), n[0] * n[1] * n[2], "VoxelVolume: flags and shape");
        let solid_voxels = solid.iter().filter(|&&s| s).count();
        if solid_voxels == 0 {
            return Err(CoreError::param("domain", "the volume has no solid voxel"));
        }
        let p = [n[0] + 2, n[1] + 2, n[2] + 2];
        let mut padded = vec![false; p[0] * p[1] * p[2]];
        for k in 0..n[2] {
            for j in 0..n[1] {
                let src = (k * n[1] + j) * n[0];
                let dst = ((k + 1) * p[1] + j + 1) * p[0] + 1;
                padded[dst..dst + n[0]].copy_from_slice(&solid[src..src + n[0]]);
            }
        }
        // distance of solid centres to the nearest pore centre, then of pore centres to
        // the nearest solid one, half a voxel less: the surface halfway between them
        let pore: Vec<bool> = padded.iter().map(|s| !s).collect();
        let mut sd = crate::spatial::edt3(&pore, p);
        drop(pore);
        let to_solid = crate::spatial::edt3(&padded, p);
        for ((d, &s), &e) in sd.iter_mut().zip(&padded).zip(&to_solid) {
            *d = if s { *d - 0.5 } else { 0.5 - e };
        }
        let max_distance = sd.iter().copied().fold(0.0f32, f32::max) as f64 * voxel;
        let origin = corner.map(|c| c - 0.5 * voxel);
        Ok(VoxelVolume { n: p, voxel, origin, corner, sd, solid_voxels, max_distance })
    }

    /// Largest distance from the surface inside the solid (the radius of the largest ball
    /// centred on a voxel centre).
    pub fn max_distance(&self) -> f64 {
        self.max_distance
    }

    /// Solid voxels.
    pub fn solid_voxels(&self) -> usize {
        self.solid_voxels
    }

    /// The exact signed distance from `p` to the pore voxels' cubes among the 3 x 3 x 3
    /// voxels around it, with its gradient, where it is below `d` (see the module's notes).
    fn pore_cap(&self, p: [f64; 3], d: f64) -> Option<(f64, [f64; 3])> {
        // padded voxel holding p (padded voxel i covers [i - 1, i] * voxel from the corner)
        let q = [0, 1, 2].map(|a| (p[a] - self.corner[a]) / self.voxel + 1.0);
        let v = q.map(|x| x.floor().max(0.0) as usize);
        if (0..3).any(|a| v[a] >= self.n[a]) {
            return None;
        }
        if self.at(v[0], v[1], v[2]) as f32 > PORE_NEIGHBOUR_VALUE {
            return None;
        }
        let own_pore = self.at(v[0], v[1], v[2]) < 0.0;
        let mut best = (PORE_CAP_REACH, [0.0; 3]);
        if own_pore {
            // inside a pore cube: minus the distance to its nearest face
            let mut depth = f64::INFINITY;
            let mut grad = [0.0; 3];
            for a in 0..3 {
                let f = q[a] - v[a] as f64;
                let (near, dir) = if f < 0.5 { (f, 1.0) } else { (1.0 - f, -1.0) };
                if near < depth {
                    depth = near;
                    grad = [0.0; 3];
                    grad[a] = -dir;
                }
            }
            best = (-depth, grad);
        } else {
            for dk in 0..3 {
                for dj in 0..3 {
                    for di in 0..3 {
                        let w = [v[0] + di, v[1] + dj, v[2] + dk];
                        if w.iter().zip(&self.n).any(|(&x, &m)| x < 1 || x > m) {
                            continue;
                        }
                        let w = w.map(|x| x - 1);
                        if self.at(w[0], w[1], w[2]) >= 0.0 {
                            continue;
                        }
                        // p's offset out of the pore cube [w, w + 1] (padded voxel units)
                        let off = [0, 1, 2].map(|a| {
                            let lo = w[a] as f64;
                            if q[a] < lo {
                                q[a] - lo
                            } else if q[a] > lo + 1.0 {
                                q[a] - lo - 1.0
                            } else {
                                0.0
                            }
                        });
                        let dist = norm(off);
                        if dist < best.0 {
                            best = (dist, normalized(off));
                        }
                    }
                }
            }
        }
        let cap = if best.0 > 0.0 { PORE_CAP_SLOPE * best.0 } else { best.0 } * self.voxel;
        (best.0 < PORE_CAP_REACH && cap < d).then_some((cap, best.1))
    }

    fn at(&self, i: usize, j: usize, k: usize) -> f64 {
        self.sd[(k * self.n[1] + j) * self.n[0] + i] as f64
    }
}

impl Domain3 for VoxelVolume {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.distance_gradient(p).0
    }

    fn distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let mut c = [0usize; 3];
        let mut f = [0.0; 3];
        let mut off = [0.0; 3];
        for a in 0..3 {
            let x = (p[a] - self.origin[a]) / self.voxel;
            let top = (self.n[a] - 1) as f64;
            let xc = x.clamp(0.0, top - 1e-9);
            off[a] = (x - x.clamp(0.0, top)) * self.voxel;
            c[a] = xc.floor() as usize;
            f[a] = xc - c[a] as f64;
        }
        let v = |di: usize, dj: usize, dk: usize| self.at(c[0] + di, c[1] + dj, c[2] + dk);
        let l = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let (c000, c100, c010, c110) = (v(0, 0, 0), v(1, 0, 0), v(0, 1, 0), v(1, 1, 0));
        let (c001, c101, c011, c111) = (v(0, 0, 1), v(1, 0, 1), v(0, 1, 1), v(1, 1, 1));
        let (x00, x10) = (l(c000, c100, f[0]), l(c010, c110, f[0]));
        let (x01, x11) = (l(c001, c101, f[0]), l(c011, c111, f[0]));
        let (y0, y1) = (l(x00, x10, f[1]), l(x01, x11, f[1]));
        let d = l(y0, y1, f[2]) * self.voxel;
        let gx = l(l(c100 - c000, c110 - c010, f[1]), l(c101 - c001, c111 - c011, f[1]), f[2]);
        let g = normalized([gx, l(x10 - x00, x11 - x01, f[2]), y1 - y0]);
        let out = norm(off);
        if out > 0.0 {
            // beyond the padded grid: pore, farther by the distance to it
            return (d.min(0.0) - out, normalized(sub([0.0; 3], off)));
        }
        if d > -PORE_CAP_REACH * self.voxel {
            if let Some((cap, cg)) = self.pore_cap(p, d) {
                return (cap, cg);
            }
        }
        (d, g)
    }

    fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        let hi = [0, 1, 2].map(|a| self.corner[a] + (self.n[a] - 2) as f64 * self.voxel);
        (self.corner, hi)
    }

    fn volume(&self) -> f64 {
        self.solid_voxels as f64 * self.voxel.powi(3)
    }

    fn kind(&self) -> &'static str {
        "volume"
    }

    fn lipschitz(&self) -> f64 {
        VOXEL_LIPSCHITZ
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ball of `radius` voxels in a `size^3` image.
    fn ball(size: usize, radius: f64) -> (Vec<bool>, [usize; 3]) {
        let c = size as f64 / 2.0;
        let flags = (0..size * size * size)
            .map(|id| {
                let q = [id % size, (id / size) % size, id / (size * size)].map(|x| x as f64 + 0.5 - c);
                (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt() <= radius
            })
            .collect();
        (flags, [size; 3])
    }

    #[test]
    fn a_voxel_ball_is_about_a_ball() {
        let (flags, n) = ball(24, 8.0);
        let v = VoxelVolume::new(&flags, n, 0.5).unwrap();
        let c = [6.0; 3];
        // centre: about the radius (8 voxels of 0.5) deep; the interpolation between the
        // centres cuts the peak of the distance there (by up to a voxel's half-diagonal)
        let d = v.signed_distance(c);
        assert!(d > 3.0 && d < 4.25, "{d}");
        // the surface within a voxel of the ball's sphere, the gradient inward
        for dir in [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.577, 0.577, 0.577]] {
            let p = [c[0] + 4.0 * dir[0], c[1] + 4.0 * dir[1], c[2] + 4.0 * dir[2]];
            let (d, g) = v.distance_gradient(p);
            assert!(d.abs() < 0.5, "{d} at {p:?}");
            assert!(g[0] * dir[0] + g[1] * dir[1] + g[2] * dir[2] < -0.8, "{g:?}");
        }
        assert!(v.signed_distance([-1.0, 6.0, 6.0]) < -1.0);
        assert!(v.signed_distance([100.0, 6.0, 6.0]) < -85.0);
    }

    #[test]
    fn a_flat_face_is_halfway_between_voxel_centres() {
        // solid where x < 4 in an 8 x 3 x 3 image: the face at x = 4 (and the image's sides)
        let n = [8, 3, 3];
        let flags: Vec<bool> = (0..72).map(|id| id % 8 < 4).collect();
        let v = VoxelVolume::new(&flags, n, 1.0).unwrap();
        assert!(v.signed_distance([4.0, 1.5, 1.5]).abs() < 1e-6);
        assert!((v.signed_distance([3.25, 1.5, 1.5]) - 0.75).abs() < 1e-6);
        assert!((v.signed_distance([4.5, 1.5, 1.5]) + 0.5).abs() < 1e-6);
        // the image's side is a face too
        assert!(v.signed_distance([2.0, 0.0, 1.5]).abs() < 1e-6);
        assert_eq!(v.volume(), 36.0);
    }

    #[test]
    fn no_point_of_a_pore_voxel_is_inside() {
        // a 7^3 solid block with one pore voxel at (3, 3, 3) and a pore edge pair
        let n = [7, 7, 7];
        let pore = |x: usize, y: usize, z: usize| (x, y, z) == (3, 3, 3) || (z == 1 && y == 1 && x <= 1);
        let flags: Vec<bool> = (0..343).map(|id| !pore(id % 7, (id / 7) % 7, id / 49)).collect();
        let v = VoxelVolume::new(&flags, n, 2.0).unwrap();
        for t in 0..=10 {
            for u in 0..=10 {
                let (a, b) = (t as f64 / 10.0, u as f64 / 10.0);
                for p in [[3.0 + a, 3.0 + b, 3.0], [3.0 + a, 3.0, 3.0 + b], [3.0 + a, 3.0 + b, 3.5], [a, 1.0 + b, 1.99]]
                {
                    let d = v.signed_distance(p.map(|x| x * 2.0));
                    assert!(d <= 1e-9, "{d} at {p:?}");
                }
            }
        }
        // near the single pore voxel: at most the cap
        let d = v.signed_distance([3.5 * 2.0, 3.5 * 2.0, 4.3 * 2.0]);
        assert!(d <= PORE_CAP_SLOPE * 0.3 * 2.0 + 1e-9 && d > 0.0, "{d}");
    }

    #[test]
    fn no_solid_is_refused() {
        assert!(VoxelVolume::new(&[false; 8], [2, 2, 2], 1.0).is_err());
        assert!(VoxelVolume::new(&[true; 8], [2, 2, 2], 0.0).is_err());
    }
}
