//! grainpack-core: the pure computational core of grainpack.
//!
//! * [`geometry`]: 2D and 3D vectors, boxes, the halo (circle-circle) intersection kernel;
//! * [`vector`]: helpers over `[f64; D]`, so that the D-generic algorithms are written once;
//! * [`spatial`]: spatial indexes (the 2D hash grid, the multi-level sphere grid);
//! * [`field`]: distance fields, the container as the packers and the relaxation see it
//!   (the [`field::Field`] trait over any dimension, the 2D discrete field, the offset field);
//! * [`psd`]: particle size distributions (specification, inverse-CDF sampling, fidelity);
//! * [`domain`]: containers as exact signed-distance functions;
//! * [`mesh`]: the polygonal contact mesh built during generation;
//! * [`polygon_contains`]: the point-in-polygon (crossing-number) test;
//! * [`pack2d`]: 2D packers (advancing front: AF16, AFMesh and its improvements);
//! * [`metrics`]: density, coordination, fabric, contact angles, overlaps;
//! * [`domain3`]: 3D containers (primitives, triangle meshes with a discrete signed
//!   distance field);
//! * [`dem`]: the discrete-element relaxation of overlapping spheres (disks);
//! * [`compact`]: growth and relaxation of a constructive packing towards jamming, the
//!   radii kept to the distribution;
//! * [`shake`]: hard-particle Monte Carlo with a density-evening drift, the radii kept
//!   (`[target]`'s loose specimens);
//! * [`tiles`]: one packing cut into tiles packed as tasks (layout, schedule, halos);
//! * [`xps`]: XProtoSphere, size-distribution-driven sphere (disk) packing in 3D (2D), with
//!   the relaxation of [`dem`].
//!
//! Dependencies run one way: `vector`, `spatial` and `field` know nothing of the
//! packers; `dem` builds on them; `xps` on `dem`; `metrics` on the shared modules only.
//!
//! Every random choice draws from a generator passed in explicitly; nothing is global.

pub mod compact;
pub mod dem;
pub mod domain;
pub mod domain3;
pub mod error;
pub mod field;
pub mod geometry;
pub mod mesh;
pub mod metrics;
pub mod pack2d;
pub mod pack3d;
pub mod polygon_contains;
pub(crate) mod prefetch;
pub mod progress;
pub mod psd;
pub mod shake;
pub mod spatial;
pub mod tiles;
pub mod tolerance;
pub mod vector;
pub mod xps;

pub use error::CoreError;
pub use geometry::{Aabb2, DVec2, DVec3};

/// The random generator used everywhere: ChaCha8 is portable and its stream is
/// stable across platforms and crate versions, which the same-seed-same-packing
/// guarantee needs.
pub type Rng = rand_chacha::ChaCha8Rng;

/// A generator from a user seed.
pub fn rng_from_seed(seed: u64) -> Rng {
    use rand::SeedableRng;
    rand_chacha::ChaCha8Rng::seed_from_u64(seed)
}
