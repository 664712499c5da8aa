//! Distance fields: the container as the packers and the relaxation see it: a signed distance with its unit gradient
//! (closest boundary point `q_c = p - d ∇d`), in any dimension. 3D containers are
//! [`Domain3`]s (exact primitives, or the mesh's discrete field); 2D containers are any
//! [`Domain2`] sampled once onto a discrete field ([`DiscreteField2`]) whose bilinear
//! interpolation answers the many prototype queries, with the exact domain checked again
//! before a disk is inserted.

mod discrete2;
mod domain3;
mod offset;
mod periodic;

pub use discrete2::DiscreteField2;
pub use domain3::Field3;
pub use offset::offset_distance;
pub use periodic::PeriodicField;

#[cfg(doc)]
use crate::domain::Domain2;
#[cfg(doc)]
use crate::domain3::Domain3;
use crate::geometry::PieceHint;
use crate::spatial::Periodicity;

/// A container in dimension `D`.
pub trait Field<const D: usize>: Sync {
    /// Signed distance (positive inside) and its unit gradient at `p`.
    fn sdf(&self, p: &[f64; D]) -> (f64, [f64; D]);
    /// The exact signed distance where [`Field::sdf`] is an approximation.
    fn exact_distance(&self, p: &[f64; D]) -> f64 {
        self.sdf_exact(p).0
    }
    /// Exact signed distance and gradient (slower; near walls).
    fn sdf_exact(&self, p: &[f64; D]) -> (f64, [f64; D]) {
        self.sdf(p)
    }
    /// Exact where the boundary is nearer than `reach`, else possibly approximate.
    fn sdf_within(&self, p: &[f64; D], _reach: f64) -> (f64, [f64; D]) {
        self.sdf_exact(p)
    }
    /// As [`Field::sdf`] where the distance is below `cap`; beyond, any value above `cap`
    /// (cheaper for meshes far from their surface).
    fn sdf_capped(&self, p: &[f64; D], _cap: f64) -> (f64, [f64; D]) {
        self.sdf(p)
    }
    /// A positive lower bound on the signed distance at `p` found without a search of the
    /// boundary (see [`Domain3::distance_floor`]); `None` where the container has none.
    fn sdf_floor(&self, _p: &[f64; D]) -> Option<f64> {
        None
    }
    /// The boundary's pieces within `reach` of `p` into `out` and their distances into
    /// `dist` (see [`Domain3::pieces_within`]); false where the container has none.
    fn pieces_within(
        &self,
        _p: &[f64; D],
        _reach: f64,
        _slack: f64,
        _out: &mut Vec<u32>,
        _dist: &mut Vec<f64>,
    ) -> bool {
        false
    }
    /// The signed distance and gradient to the nearest of `pieces` (see
    /// [`Domain3::nearest_piece`]).
    fn nearest_piece(&self, _p: &[f64; D], _pieces: &[u32], _signed_within: f64) -> Option<(f64, [f64; D])> {
        None
    }
    /// Ask the caches for boundary piece `piece` ahead of a search that will measure it
    /// (see [`Domain3::prefetch_piece`]; a hint only, nothing changes).
    fn prefetch_piece(&self, _piece: u32) {}
    /// [`Field::nearest_piece`] from near where `pieces` were `built` away, helped by the
    /// last search's `hint` (see [`Domain3::nearest_piece_moved`]).
    fn nearest_piece_moved(
        &self,
        p: &[f64; D],
        pieces: &[u32],
        _built: &[f64],
        _moved: f64,
        signed_within: f64,
        _hint: &mut PieceHint<D>,
    ) -> Option<(f64, [f64; D])> {
        self.nearest_piece(p, pieces, signed_within)
    }
    /// A bound on how fast [`Field::sdf`] changes with the position: 1 for a distance
    /// (every container but an interpolated voxel field); the packers' lower bounds of the
    /// wall distance from a nearby known one use it.
    fn lipschitz(&self) -> f64 {
        1.0
    }
    /// A box `(min, max)` that contains the container.
    fn bounds(&self) -> ([f64; D], [f64; D]);
    /// How space wraps: open for every walled container, the cell for a
    /// [`PeriodicField`].
    fn periodicity(&self) -> Periodicity<D> {
        Periodicity::open()
    }
    /// Area (2D) or volume (3D).
    fn measure(&self) -> f64;
}
