//! Solid fraction.

use crate::vector::ball_measure;

/// Solid fraction of a packing: `sum(ball(r_i)) / measure`, `ball(r)` the area `π r²`
/// (`D = 2`) or the volume `4/3 π r³` (`D = 3`) of a particle.
///
/// # Parameters
/// * `radii`: particle radii (length unit `L`);
/// * `measure`: area (`L²`) or volume (`L³`) of the container.
///
/// Porosity is `1 - solid_fraction(..)`. Particles crossing the container boundary count
/// whole. The sum starts from `+0` (a float sum starts at `-0`, which would print as
/// `-0.0` for no particle).
///
/// ```
/// use grainpack_core::metrics::solid_fraction;
/// let d = solid_fraction::<2>(&[1.0, 1.0], 4.0 * std::f64::consts::PI);
/// assert!((d - 0.5).abs() < 1e-15);
/// let d = solid_fraction::<3>(&[1.0], 8.0);
/// assert!((d - std::f64::consts::PI / 6.0).abs() < 1e-15);
/// assert_eq!(solid_fraction::<3>(&[], 1.0).to_bits(), 0.0f64.to_bits());
/// ```
pub fn solid_fraction<const D: usize>(radii: &[f64], measure: f64) -> f64 {
    radii.iter().fold(0.0, |s, &r| s + ball_measure::<D>(r)) / measure
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hexagonal_packing_density() {
        // one disk of radius 1 per rhombic cell of side 2: area 2 · sqrt(3)
        let d = solid_fraction::<2>(&[1.0], 2.0 * 3f64.sqrt());
        assert!((d - std::f64::consts::PI / (2.0 * 3f64.sqrt())).abs() < 1e-15);
        assert!((d - 0.906_899_682_117_108_9).abs() < 1e-15);
        assert_eq!(solid_fraction::<2>(&[], 1.0), 0.0);
    }
}
