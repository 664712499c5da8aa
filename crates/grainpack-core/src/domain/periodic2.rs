//! The periodic cell in the plane: a representative area element with no walls.

use super::Domain2;
use crate::error::CoreError;
use crate::geometry::{Aabb2, DVec2};
use crate::spatial::Periodicity;

/// The periodic cell `[min, max)`: every disk fits (nothing bounds it), particles meet
/// across opposite sides by the minimum image, and centres are kept inside the cell.
///
/// ```
/// use grainpack_core::domain::{Domain2, PeriodicCell2};
/// use grainpack_core::DVec2;
///
/// let cell = PeriodicCell2::new(DVec2::ZERO, DVec2::new(4.0, 2.0)).unwrap();
/// assert!(cell.contains_disk(DVec2::new(0.0, 0.0), 0.5, 0.0));
/// assert_eq!(cell.area(), 8.0);
/// assert!(cell.periodicity().is_periodic());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicCell2 {
    aabb: Aabb2,
    cell: Periodicity<2>,
}

impl PeriodicCell2 {
    /// The cell from its corners; `min < max` on both axes.
    pub fn new(min: DVec2, max: DVec2) -> Result<Self, CoreError> {
        if !(min.is_finite() && max.is_finite()) {
            return Err(CoreError::param("domain.min", "corners must be finite numbers"));
        }
        let cell = Periodicity::cell(min.to_array(), max.to_array())?;
        Ok(PeriodicCell2 { aabb: Aabb2::new(min, max), cell })
    }
}

impl Domain2 for PeriodicCell2 {
    /// No wall anywhere: every point is infinitely deep.
    fn signed_distance(&self, _p: DVec2) -> f64 {
        f64::INFINITY
    }
    fn bounding_box(&self) -> Aabb2 {
        self.aabb
    }
    fn area(&self) -> f64 {
        self.aabb.area()
    }
    fn default_seed(&self) -> Option<DVec2> {
        Some(self.aabb.center())
    }
    fn kind(&self) -> &'static str {
        "periodic"
    }
    fn periodicity(&self) -> Periodicity<2> {
        self.cell
    }
}
