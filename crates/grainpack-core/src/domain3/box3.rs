//! Axis-aligned box.

use super::{normalized, Domain3};
use crate::CoreError;

/// An axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Box3 {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

impl Box3 {
    /// A box; every side must be positive and finite.
    pub fn new(min: [f64; 3], max: [f64; 3]) -> Result<Self, CoreError> {
        for a in 0..3 {
            if !(min[a].is_finite() && max[a].is_finite() && max[a] > min[a]) {
                return Err(CoreError::param("domain.max", "each max must be greater than min"));
            }
        }
        Ok(Box3 { min, max })
    }
}

impl Domain3 for Box3 {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.distance_gradient(p).0
    }
    fn distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let mut outside = [0.0; 3];
        let mut is_out = false;
        for a in 0..3 {
            if p[a] < self.min[a] {
                outside[a] = p[a] - self.min[a];
                is_out = true;
            } else if p[a] > self.max[a] {
                outside[a] = p[a] - self.max[a];
                is_out = true;
            }
        }
        if is_out {
            let d = (outside[0].powi(2) + outside[1].powi(2) + outside[2].powi(2)).sqrt();
            let g = normalized([-outside[0], -outside[1], -outside[2]]);
            return (-d, g);
        }
        // inside: the nearest face, lowest axis and the min side first on ties
        let mut best = f64::INFINITY;
        let mut g = [0.0; 3];
        for a in 0..3 {
            let dl = p[a] - self.min[a];
            if dl < best {
                best = dl;
                g = [0.0; 3];
                g[a] = 1.0;
            }
            let dh = self.max[a] - p[a];
            if dh < best {
                best = dh;
                g = [0.0; 3];
                g[a] = -1.0;
            }
        }
        (best, g)
    }
    fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        (self.min, self.max)
    }
    fn volume(&self) -> f64 {
        (0..3).map(|a| self.max[a] - self.min[a]).product()
    }
    fn kind(&self) -> &'static str {
        "box"
    }
}
