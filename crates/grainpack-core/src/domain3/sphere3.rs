//! Ball.

use super::{norm, sub, Domain3};
use crate::CoreError;

/// A ball of radius `radius` about `center`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere3 {
    pub center: [f64; 3],
    pub radius: f64,
}

impl Sphere3 {
    /// A ball; the radius must be positive and finite.
    pub fn new(center: [f64; 3], radius: f64) -> Result<Self, CoreError> {
        if !(radius.is_finite() && radius > 0.0) || center.iter().any(|c| !c.is_finite()) {
            return Err(CoreError::param("domain.radius", "must be a positive number"));
        }
        Ok(Sphere3 { center, radius })
    }
}

impl Domain3 for Sphere3 {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.radius - norm(sub(p, self.center))
    }
    fn distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let v = sub(p, self.center);
        let l = norm(v);
        let g = if l > 0.0 { [-v[0] / l, -v[1] / l, -v[2] / l] } else { [0.0, 0.0, 1.0] };
        (self.radius - l, g)
    }
    fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        let r = self.radius;
        let c = self.center;
        ([c[0] - r, c[1] - r, c[2] - r], [c[0] + r, c[1] + r, c[2] + r])
    }
    fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
    fn kind(&self) -> &'static str {
        "sphere"
    }
}
