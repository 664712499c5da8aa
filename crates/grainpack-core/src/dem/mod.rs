//! Discrete-element relaxation of overlapping spheres (XProtoSphere section 4.3,
//! Algorithm 2 lines 4-9), in 2D or 3D:
//!
//! * Eq. 7, normal elastic force only: `F = -k_n δ n` for each overlapping pair, with
//!   `δ = r_i + r_j - |x_j - x_i|`, `k_i = Y r_i^(D-2)` and `k_n = 2 k_i k_j / (k_i + k_j)`;
//!   masses by *density scaling*, `m_i = k_i r_min² / Y`: the relaxation is static (only its
//!   end state matters), so every sphere is given the same natural period `sqrt(m_i / k_i)`
//!   instead of `m_i = r_i^D`, whose large spheres would be `r_max / r_min` times slower
//!   than the step the smallest ones allow;
//! * Eq. 8, the sign-based energy damping of each acceleration component:
//!   `a ← a (1 - λ sgn(a (v + a Δt / 2)))`;
//! * Eq. 9, the boundary correction: a sphere that crosses the wall (`D(x) < r`) is moved
//!   back along the distance field's gradient, `x ← x + (r - D(x)) ∇D`, and its velocity,
//!   when moving outward, is reflected and scaled by the restitution `e`.
//!
//! The time step is derived from that period: `Δt = DT_FACTOR sqrt(m_i / k_i) =
//! DT_FACTOR r_min / sqrt(Y)`. Forces are gathered per particle over a Verlet
//! neighbour list (rebuilt when the two largest moves since add up to the skin, which
//! widens while lists last only a few steps, [`SKIN_MAX_REL`]), in parallel with
//! rayon; each particle sums its own contacts in a fixed order, so the result does not
//! depend on the number of threads. A relaxation stops early once the largest relative
//! overlap is below `stop_overlap`. With `stop_free`, a particle that touches nothing has
//! its velocity zeroed: without drag (Eq. 8 damps accelerations only) freed particles
//! would fly across the container and even out every hole.
//!
//! The concepts, one file each: [`params`] (the settings and their ranges),
//! [`relaxation`] (the state and the driver: steps, stopping), [`forces`] (Eq. 7),
//! [`fire`] (the FIRE integrator's control), [`walls`] (Eq. 9 and the wall lists),
//! [`neighbors`] (the Verlet lists), [`stats`] (what a relaxation did). The tuning
//! constants, and what was measured when each was chosen, are tabled in
//! `docs/xps-tuning.md`.

pub mod fire;
mod forces;
mod neighbors;
pub mod params;
pub mod relaxation;
pub mod stats;
#[cfg(test)]
mod tests;
pub mod walls;

pub use neighbors::NeighborList;
pub use params::{DemParams, Integrator, STALL_STEPS};
pub use relaxation::{Relaxation, CHECK_EVERY, DT_FACTOR, EXACT_TAIL_STEPS, SKIN_MAX_REL, SKIN_REL, STALL_GAIN};
pub use stats::RelaxStats;
pub use walls::{WALL_MARGIN_REL, WALL_PROJECTIONS};
