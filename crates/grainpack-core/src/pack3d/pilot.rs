//! A pilot packing that measures the solid fraction the front reaches for a distribution
//! away from walls: the front packs a cube holding about [`PILOT_SPHERES`] spheres, and the
//! density is counted over the spheres whose centres lie in the inner cube [`PILOT_MARGIN`]
//! largest radii from the faces. (Counting whole spheres by their centres is unbiased over
//! a region many diameters wide.) [`crate::compact`] shrinks the radii it hands the front by
//! the factor this estimate gives.

use super::front::pack;
use super::params::Af3dParams;
use crate::domain3::Box3;
use crate::error::CoreError;
use crate::field::Field3;
use crate::progress::NoProgress;
use crate::psd::Psd;
use crate::Rng;

/// Spheres the pilot cube holds, about.
pub const PILOT_SPHERES: f64 = 3000.0;
/// The inner cube's distance from the faces, in largest radii.
pub const PILOT_MARGIN: f64 = 3.0;
/// Solid fraction the cube's side is sized with.
const PILOT_SIZING_FRACTION: f64 = 0.6;

/// The front's solid fraction for `psd` with `params`, away from walls (see the module).
///
/// ```
/// use grainpack_core::pack3d::{pilot_solid_fraction, Af3dParams};
/// use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
/// let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 1.0, max: 2.0 }, basis: Basis::Number };
/// let psd = Psd::new(spec, 3).unwrap();
/// let phi = pilot_solid_fraction(&psd, &Af3dParams::default(), &mut grainpack_core::rng_from_seed(1)).unwrap();
/// assert!(phi > 0.55 && phi < 0.66, "{phi}");
/// ```
pub fn pilot_solid_fraction(psd: &Psd, params: &Af3dParams, rng: &mut Rng) -> Result<f64, CoreError> {
    let r_max = psd.r_max();
    let margin = PILOT_MARGIN * r_max;
    // the cube whose inner part holds about PILOT_SPHERES spheres
    let inner = (PILOT_SPHERES * psd.mean_measure() / PILOT_SIZING_FRACTION).cbrt();
    let side = inner + 2.0 * margin;
    let cube = Box3::new([0.0; 3], [side; 3])?;
    let p = pack(&Field3(&cube), psd, &Af3dParams { seed_position: None, ..params.clone() }, rng, &NoProgress)?;
    let volume: f64 = p
        .centers
        .iter()
        .zip(&p.radii)
        .filter(|(c, _)| c.iter().all(|&x| x >= margin && x <= side - margin))
        .map(|(_, r)| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
        .sum();
    Ok(volume / inner.powi(3))
}
