//! 3D containers for sphere packing (XProtoSphere): boxes, spheres and cylinders as exact
//! signed-distance functions, and closed triangle meshes through a discrete signed distance
//! field with closest triangles (the paper's `D_Ω`, [`MeshSdf`]), and the solid phase of 3D images
//! ([`VoxelVolume`]).
//!
//! Convention as for [`crate::domain::Domain2`]: the signed distance is positive inside,
//! zero on the boundary, negative outside; its gradient points inward at the boundary.

mod box3;
mod cylinder3;
mod mesh_sdf;
mod self_intersection;
mod sphere3;
mod triangle;
mod trimesh;
mod volume;
mod voxel_components;
mod winding;

pub use box3::Box3;
pub use cylinder3::Cylinder3;
pub use mesh_sdf::{InsideTest, MeshSdf, SdfBuildStats, HOLE_MARGIN_CELLS};
pub use self_intersection::{triangles_cross, SelfIntersections};
pub use sphere3::Sphere3;
pub use triangle::{closest_point_on_triangle, TriangleFeature};
pub use trimesh::{MeshDefect, MeshReport, TriMesh};
pub use volume::VoxelVolume;
pub use voxel_components::{label_components, volume_components, VoxelComponent};
pub use winding::winding_number;

use crate::geometry::PieceHint;

/// Step of the central differences of the default [`Domain3::distance_gradient`], relative
/// to the bounding-box diagonal.
pub const GRADIENT_STEP_REL: f64 = 1e-7;

/// A 3D container.
pub trait Domain3: Send + Sync {
    /// Signed distance from `p` to the boundary, positive inside.
    fn signed_distance(&self, p: [f64; 3]) -> f64;
    /// Signed distance and its unit gradient (the direction in which the distance grows;
    /// inward at the boundary). The default uses central differences.
    fn distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let (lo, hi) = self.bounding_box();
        let diag = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt();
        let h = GRADIENT_STEP_REL * diag.max(f64::MIN_POSITIVE);
        let d = self.signed_distance(p);
        let mut g = [0.0; 3];
        for a in 0..3 {
            let mut pp = p;
            let mut pm = p;
            pp[a] += h;
            pm[a] -= h;
            g[a] = (self.signed_distance(pp) - self.signed_distance(pm)) / (2.0 * h);
        }
        (d, normalized(g))
    }
    /// The exact signed distance and gradient where [`Domain3::distance_gradient`] is an
    /// approximation (meshes); the same by default.
    fn exact_distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        self.distance_gradient(p)
    }
    /// A bound on how fast the signed distance changes with the position (1 for a true
    /// distance; more for an interpolated field that can steepen).
    fn lipschitz(&self) -> f64 {
        1.0
    }
    /// As [`Domain3::exact_distance_gradient`] where the boundary is within `reach` of `p`
    /// (cheaper); otherwise may return the approximation.
    fn exact_within(&self, p: [f64; 3], _reach: f64) -> (f64, [f64; 3]) {
        self.exact_distance_gradient(p)
    }
    /// As [`Domain3::distance_gradient`] where the distance is below `cap`; beyond it, any
    /// value above `cap` may come back (cheaper: meshes skip their closest-triangle search
    /// far from the surface).
    fn distance_capped(&self, p: [f64; 3], _cap: f64) -> (f64, [f64; 3]) {
        self.distance_gradient(p)
    }
    /// A lower bound on the signed distance at `p` that needs no search of the boundary (a
    /// mesh's interpolated grid), where the domain has one cheaper than
    /// [`Domain3::exact_within`] and it is positive; `None` otherwise.
    fn distance_floor(&self, _p: [f64; 3]) -> Option<f64> {
        None
    }
    /// The pieces of the boundary (a mesh's triangles) within `reach` of `p` and within
    /// `slack` of the nearest one's distance, into `out` (cleared first) nearest first, and
    /// their distances from `p` into `dist`, for
    /// [`Domain3::nearest_piece`]: from any point within `slack / 2` of `p`, the boundary's
    /// nearest piece is among them wherever it is nearer than `reach - slack / 2`. False
    /// where the domain has no such pieces (exact primitives: their distance is already
    /// cheap) or cannot sign from them (open meshes); callers then use the distance queries
    /// above.
    fn pieces_within(&self, _p: [f64; 3], _reach: f64, _slack: f64, _out: &mut Vec<u32>, _dist: &mut Vec<f64>) -> bool {
        false
    }
    /// The signed distance and gradient to the nearest of `pieces` (from
    /// [`Domain3::pieces_within`]), `None` if there are none. Exact whenever the boundary's
    /// closest piece to `p` is among them. Beyond `signed_within` from it the sign is taken
    /// as inside (for callers that know it; `f64::INFINITY` always signs).
    fn nearest_piece(&self, _p: [f64; 3], _pieces: &[u32], _signed_within: f64) -> Option<(f64, [f64; 3])> {
        None
    }
    /// Ask the caches for piece `piece` (of [`Domain3::pieces_within`]) ahead of a search
    /// that will measure it: a hint only, which changes no answer (the default does
    /// nothing).
    fn prefetch_piece(&self, _piece: u32) {}
    /// [`Domain3::nearest_piece`] (the same answer, to the bit) from a point within `moved`
    /// of the point at which `pieces` were `built` away, nearest first
    /// ([`Domain3::pieces_within`]), helped by what the last search of the same list from
    /// nearby learnt (`hint`, updated; a default one knows nothing): faster where few
    /// pieces can have come nearer than the nearest. The default ignores `built`, `moved`
    /// and the hint.
    fn nearest_piece_moved(
        &self,
        p: [f64; 3],
        pieces: &[u32],
        _built: &[f64],
        _moved: f64,
        signed_within: f64,
        _hint: &mut PieceHint<3>,
    ) -> Option<(f64, [f64; 3])> {
        self.nearest_piece(p, pieces, signed_within)
    }
    /// A box `(min, max)` that contains the whole domain.
    fn bounding_box(&self) -> ([f64; 3], [f64; 3]);
    /// Volume of the domain.
    fn volume(&self) -> f64;
    /// Short description for reports ("box", "sphere", "mesh", ...).
    fn kind(&self) -> &'static str;
}

/// `v / |v|`, or the zero vector for a zero `v`.
pub(crate) fn normalized(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 0.0 {
        [v[0] / n, v[1] / n, v[2] / n]
    } else {
        [0.0; 3]
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
pub(crate) mod tests;
