//! A 3D container ([`Domain3`]: an exact primitive or a mesh's discrete field) as a [`Field`].

use super::Field;
use crate::domain3::Domain3;
use crate::geometry::PieceHint;

/// A 3D domain as a field.
pub struct Field3<'a>(pub &'a dyn Domain3);

impl Field<3> for Field3<'_> {
    fn sdf(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
        self.0.distance_gradient(*p)
    }
    fn sdf_exact(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
        self.0.exact_distance_gradient(*p)
    }
    fn sdf_within(&self, p: &[f64; 3], reach: f64) -> (f64, [f64; 3]) {
        self.0.exact_within(*p, reach)
    }
    fn sdf_capped(&self, p: &[f64; 3], cap: f64) -> (f64, [f64; 3]) {
        self.0.distance_capped(*p, cap)
    }
    fn sdf_floor(&self, p: &[f64; 3]) -> Option<f64> {
        self.0.distance_floor(*p)
    }
    fn pieces_within(&self, p: &[f64; 3], reach: f64, slack: f64, out: &mut Vec<u32>, dist: &mut Vec<f64>) -> bool {
        self.0.pieces_within(*p, reach, slack, out, dist)
    }
    fn nearest_piece(&self, p: &[f64; 3], pieces: &[u32], signed_within: f64) -> Option<(f64, [f64; 3])> {
        self.0.nearest_piece(*p, pieces, signed_within)
    }
    fn prefetch_piece(&self, piece: u32) {
        self.0.prefetch_piece(piece);
    }
    fn nearest_piece_moved(
        &self,
        p: &[f64; 3],
        pieces: &[u32],
        built: &[f64],
        moved: f64,
        signed_within: f64,
        hint: &mut PieceHint<3>,
    ) -> Option<(f64, [f64; 3])> {
        self.0.nearest_piece_moved(*p, pieces, built, moved, signed_within, hint)
    }
    fn lipschitz(&self) -> f64 {
        self.0.lipschitz()
    }
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        self.0.bounding_box()
    }
    fn measure(&self) -> f64 {
        self.0.volume()
    }
}
