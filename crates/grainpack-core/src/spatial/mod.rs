//! Spatial indexes for neighbour search: the hash grid of the 2D advancing front
//! ([`HashGrid2`]) and the multi-level sphere grid of XProtoSphere, the relaxation's
//! neighbour lists and the metrics ([`SphereIndex`], any dimension), and the Z-order
//! keys that sort spheres and triangles for the caches ([`morton`]), the exact Euclidean
//! distance transform of a 3D grid ([`edt3`]), and the periodic cell they all wrap by
//! ([`Periodicity`]).

mod edt;
pub mod hash_grid;
mod morton;
pub mod periodicity;
pub mod sphere_index;

pub use edt::edt3;
pub use hash_grid::HashGrid2;
pub use morton::{morton, morton_order};
pub use periodicity::Periodicity;
pub use sphere_index::{GrowingGrid, Item, SphereIndex};
