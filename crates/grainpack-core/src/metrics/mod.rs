//! Packing metrics (seed thesis section 6.1; XProtoSphere Table 1), one copy for every
//! dimension.
//!
//! Plain functions over arrays of centres (`[f64; D]`, `D = 2` for disks, `3` for spheres)
//! and radii, with the definitions of the independent checker `tools/verify.py`:
//!
//! * [`contacts`]: pairs closer than a relative gap, the contact graph every other metric
//!   reads; [`coordination`]: contacts per particle;
//! * [`fabric_tensor`], [`fabric_eigenvalues`]: the fabric tensor `phi_ab = <n_a n_b>` over
//!   contacts ([`symmetric_eigenvalues`] for its spectrum);
//! * [`contact_angle_histogram_2d`]: contact normal directions over `[0, 360)` degrees
//!   (2D only);
//! * [`overlap_stats`]: overlapping pairs and relative overlaps;
//! * [`solid_fraction`]: the share of the container the particles fill.
//!
//! Each has an `_in` form that takes a [`crate::spatial::Periodicity`]: in a periodic cell,
//! pairs across its faces by the minimum image.
//!
//! Particle ids are indices into the input arrays, as `u32`. The `metrics.json` record a
//! run writes from these is `grainpack_io::metrics::Metrics`.

mod angles;
mod density;
mod eigen;
mod fabric;
mod overlap;
mod pairs;

pub use angles::{contact_angle_histogram_2d, contact_angle_histogram_2d_in};
pub use density::solid_fraction;
pub use eigen::symmetric_eigenvalues;
pub use fabric::{fabric_eigenvalues, fabric_eigenvalues_in, fabric_tensor, fabric_tensor_in};
pub use overlap::{overlap_stats, overlap_stats_in, OverlapStats};
pub use pairs::{contacts, contacts_in, coordination};
