//! The 3D advancing front: dense random sphere packings by constructive placement, each
//! new sphere tangent to three placed spheres or to two spheres and the container's wall
//! (the seed thesis's chapter 4 carried into 3D, its section 7.1).
//!
//! Every placed sphere is a front. The front at the head of the queue gathers its
//! neighbours from a hash grid and tries a radius drawn from the size distribution: the
//! candidate centres are the closed-form solutions tangent to the front and two
//! neighbours ([`apollonius`]), and, near the wall, the positions tangent to the front,
//! one neighbour and the wall, found by a bracketed root search of the container's signed
//! distance along the circle of positions tangent to the two spheres ([`wall`]). Valid
//! candidates (no overlap beyond `r_min * 1e-10`, inside the container) are ranked
//! ([`Ranking3`]) and the best is placed. Radii that find no place wait in the
//! rejected-radius queues, as in 2D, so that the placed radii follow the distribution; a
//! front is removed once it has no room for the smallest radius or has been rejected
//! [`Af3dParams::max_rejections`] times.
//!
//! ```
//! use grainpack_core::domain3::Box3;
//! use grainpack_core::pack3d::{self, Af3dParams};
//! use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
//! use grainpack_core::progress::NoProgress;
//! use grainpack_core::field::Field3;
//!
//! let cube = Box3::new([0.0; 3], [0.3; 3]).unwrap();
//! let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.02, max: 0.04 }, basis: Basis::Number };
//! let psd = Psd::new(spec, 3).unwrap();
//! let mut rng = grainpack_core::rng_from_seed(1);
//! let p = pack3d::pack(&Field3(&cube), &psd, &Af3dParams::default(), &mut rng, &NoProgress).unwrap();
//! assert!(p.centers.len() > 50);
//! for (c, r) in p.centers.iter().zip(&p.radii) {
//!     assert!(c.iter().all(|&x| x >= r - 1e-12 && x <= 0.3 - r + 1e-12));
//! }
//! ```

mod apollonius;
mod arcs;
mod candidates;
mod components;
mod fill;
mod front;
mod grid;
mod helper;
mod overlap;
mod params;
mod pilot;
mod seeds;
mod stats;
mod tile;
mod wall;

// The shared geometry this module builds on, named once here.
pub(crate) use crate::field::Field;
pub(crate) use crate::vector as vec3;

pub use apollonius::{tangent_circle, tangent_to_three, TangentCircle};
pub use components::{pack_components, Af3dComponent};
pub use fill::{fill_holes, FrontFill};
pub use front::pack;
pub use params::{Af3dParams, Ranking3};
pub use pilot::{pilot_solid_fraction, PILOT_MARGIN, PILOT_SPHERES};
pub use stats::{Af3dPacking, Af3dStats};
pub use tile::pack_tile;
