//! Spatial indexes for neighbour search: the hash grid of the 2D advancing front
//! ([`HashGrid2`]) and the multi-level sphere grid of XProtoSphere, the relaxation's
//! neighbour lists and the metrics ([`SphereIndex`], any dimension).

pub mod hash_grid;
pub mod sphere_index;

pub use hash_grid::HashGrid2;
pub use sphere_index::{GrowingGrid, Item, SphereIndex};
