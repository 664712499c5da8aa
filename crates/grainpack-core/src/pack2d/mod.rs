//! 2D packers.

pub mod advancing_front;
mod apollonius;
mod boundary;
pub mod components;
mod densify;
mod internal;
mod neighborhood;
mod outer_loop;
pub mod params;
mod ranking;
mod reseed;
pub mod tile;
mod wall;

pub use advancing_front::{pack_advancing_front, AfStats, Packing2, PERIODIC_MIN_SIDE_RADII};
pub use components::{pack_components, ComponentResult, MIN_COMPONENT_PARTICLES};
pub use params::{AfParams, Densify, OlsTrigger, Ranking, Variant};
pub use tile::{pack_tile, TilePacking2, TileRegion2};
