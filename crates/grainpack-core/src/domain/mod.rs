//! Containers. A 2D domain is anything that answers an exact (or certified) signed distance:
//! positive inside, zero on the boundary, negative outside. Packers only ever ask
//! "does a disk of radius r at p fit", which is `signed_distance(p) >= r - tol`.
//!
//! Boxes and circles are exact. Polygons with holes (and image contours) answer through an
//! adaptive distance field ([`adf`], seed thesis section 3.3): exact within a band of
//! [`EXACT_BAND_RADII`] largest radii of the boundary, a certified bound beyond (a value
//! between the band and the true distance inside; negative outside), so that every test
//! `signed_distance(p) >= r` with `r` up to the band is exact. Each connected component
//! can be taken as a domain of its own, so that packers run the components apart.

pub mod adf;
mod box2;
mod circle;
pub mod outline;
mod periodic2;
mod polygon;
pub mod segments;

pub use box2::Box2;
pub use circle::Circle;
pub use outline::{Outline, OutlineError, PolygonWithHoles};
pub use periodic2::PeriodicCell2;
pub use polygon::{PolygonDomain, EXACT_BAND_RADII};

use crate::geometry::{Aabb2, DVec2};
use crate::spatial::Periodicity;

/// A 2D container.
pub trait Domain2: Send + Sync {
    /// Signed distance from `p` to the boundary, positive inside.
    fn signed_distance(&self, p: DVec2) -> f64;
    /// A box that contains the whole domain.
    fn bounding_box(&self) -> Aabb2;
    /// Area of the domain (holes excluded).
    fn area(&self) -> f64;
    /// Where the advancing front starts when the scenario gives no `seed_position`:
    /// the centre of mass when it is inside, else `None` (the packer then searches).
    fn default_seed(&self) -> Option<DVec2>;
    /// Whether a disk of radius `r` centred at `p` lies inside, with tolerance `tol`.
    fn contains_disk(&self, p: DVec2, r: f64, tol: f64) -> bool {
        self.signed_distance(p) >= r - tol
    }
    /// Short description for reports ("box", "circle", ...).
    fn kind(&self) -> &'static str;
    /// One point inside each hole of the domain, with the hole's area (none for simply
    /// connected domains): packers use them to tell a void polygon around a hole from a
    /// fillable one.
    fn hole_points(&self) -> Vec<(DVec2, f64)> {
        Vec::new()
    }
    /// How the plane wraps: open for every container but the periodic cell, whose
    /// particles meet across opposite sides ([`PeriodicCell2`]).
    fn periodicity(&self) -> Periodicity<2> {
        Periodicity::open()
    }
    /// The polygon domain behind this one, if it is one (for reports).
    fn as_polygon(&self) -> Option<&PolygonDomain> {
        None
    }
}
