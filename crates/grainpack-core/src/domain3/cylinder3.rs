//! Upright circular cylinder (axis along z).

use super::Domain3;
use crate::CoreError;

/// A cylinder with base centre `center`, radius `radius` and height `height` along +z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder3 {
    pub center: [f64; 3],
    pub radius: f64,
    pub height: f64,
}

impl Cylinder3 {
    /// A cylinder; radius and height must be positive and finite.
    pub fn new(center: [f64; 3], radius: f64, height: f64) -> Result<Self, CoreError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(CoreError::param("domain.radius", "must be a positive number"));
        }
        if !(height.is_finite() && height > 0.0) {
            return Err(CoreError::param("domain.height", "must be a positive number"));
        }
        Ok(Cylinder3 { center, radius, height })
    }
}

impl Domain3 for Cylinder3 {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        // exact: the distance in the (rho, z) half-plane to the rectangle [0, R] x [z0, z1]
        let dx = p[0] - self.center[0];
        let dy = p[1] - self.center[1];
        let rho = (dx * dx + dy * dy).sqrt();
        let dr = rho - self.radius;
        let dz = (self.center[2] - p[2]).max(p[2] - (self.center[2] + self.height));
        let out = (dr.max(0.0).powi(2) + dz.max(0.0).powi(2)).sqrt();
        let inside = dr.max(dz).min(0.0);
        -(out + inside)
    }
    fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        let c = self.center;
        let r = self.radius;
        ([c[0] - r, c[1] - r, c[2]], [c[0] + r, c[1] + r, c[2] + self.height])
    }
    fn volume(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius * self.height
    }
    fn kind(&self) -> &'static str {
        "cylinder"
    }
}
