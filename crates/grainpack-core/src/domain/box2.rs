//! Axis-aligned rectangle.

use super::Domain2;
use crate::error::CoreError;
use crate::geometry::{Aabb2, DVec2};

/// An axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Box2 {
    pub aabb: Aabb2,
}

impl Box2 {
    /// A box from its corners; `min < max` on both axes.
    pub fn new(min: DVec2, max: DVec2) -> Result<Self, CoreError> {
        if !(min.is_finite() && max.is_finite()) {
            return Err(CoreError::param("domain.min", "corners must be finite numbers"));
        }
        if !(min.x < max.x && min.y < max.y) {
            return Err(CoreError::param(
                "domain.max",
                format!(
                    "must be greater than domain.min on every axis (min = [{}, {}], max = [{}, {}])",
                    min.x, min.y, max.x, max.y
                ),
            ));
        }
        Ok(Box2 { aabb: Aabb2::new(min, max) })
    }
}

impl Domain2 for Box2 {
    /// Exact signed distance: inside, the distance to the nearest side; outside, the
    /// Euclidean distance to the box, negated.
    fn signed_distance(&self, p: DVec2) -> f64 {
        let lo = p - self.aabb.min;
        let hi = self.aabb.max - p;
        let inner = lo.x.min(lo.y).min(hi.x).min(hi.y);
        if inner >= 0.0 {
            inner
        } else {
            let q = DVec2::new(lo.x.min(hi.x).min(0.0), lo.y.min(hi.y).min(0.0));
            -q.length()
        }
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
        "box"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn distances() {
        let b = Box2::new(DVec2::ZERO, DVec2::new(4.0, 2.0)).unwrap();
        assert_eq!(b.signed_distance(DVec2::new(1.0, 1.0)), 1.0);
        assert_eq!(b.signed_distance(DVec2::new(3.5, 1.0)), 0.5);
        assert_eq!(b.signed_distance(DVec2::new(5.0, 1.0)), -1.0);
        assert!((b.signed_distance(DVec2::new(7.0, 6.0)) + 5.0).abs() < 1e-15);
        assert!(Box2::new(DVec2::ONE, DVec2::ZERO).is_err());
    }
}
