//! Packing metrics (seed thesis section 6.1; XProtoSphere Table 1).
//!
//! Plain functions over arrays of centres and radii, with the definitions of the
//! independent checker `tools/verify.py`:
//!
//! * [`contacts_2d`]: pairs closer than a relative gap, the contact graph every other
//!   metric reads; [`coordination`]: contacts per particle;
//! * [`fabric_tensor_2d`], [`fabric_eigenvalues_2d`]: the fabric tensor
//!   `phi_ij = <n_i n_j>` over contacts;
//! * [`contact_angle_histogram_2d`]: contact normal directions over `[0, 360)` degrees;
//! * [`overlap_stats_2d`]: overlapping pairs and relative overlaps;
//! * [`density_2d`]: solid fraction.
//!
//! Functions with the `_2d` suffix take `DVec2` centres; 3D versions (`_3d`, `DVec3`)
//! follow the same signatures. Particle ids are indices into the input arrays, as `u32`.

mod angles;
mod contacts;
mod contacts_nd;
mod density;
mod fabric;
mod overlap;

pub use angles::contact_angle_histogram_2d;
pub use contacts::{contacts_2d, coordination};
pub use contacts_nd::{contacts_nd, fabric_eigenvalues_3d, overlap_stats_nd, symmetric_eigenvalues_3};
pub use density::density_2d;
pub use fabric::{fabric_eigenvalues_2d, fabric_tensor_2d};
pub use overlap::{overlap_stats_2d, OverlapStats};
