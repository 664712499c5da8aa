//! The polygonal contact mesh built during generation (seed thesis, section 3.2).
//!
//! Vertices are particles, edges are contacts (gap below the contact threshold, capped by
//! [`crate::tolerance::MESH_GAP_CAP_REL`]), and faces are the void polygons
//! enclosed by loops of contacts. The unbounded face is the region outside the pack; its
//! boundary walk is the "outer loop" of the thesis.
//!
//! Representation: a rotation system. Each vertex keeps its incident edges sorted
//! counter-clockwise by direction, and each directed edge `u -> v` records the face on its
//! left. Bounded faces are walked counter-clockwise, the outer loop clockwise. Walking a
//! face is the thesis's "left-hand rule": from `u -> v` the next edge is `v -> t` with `t`
//! the neighbour of `v` immediately clockwise from `u`.
//!
//! Contact graphs of non-overlapping disks are planar, so every insertion of a disk that
//! touches `k` particles on the boundary of one face splits that face: a bounded polygon
//! into `k` polygons, the outer region into `k - 1` polygons plus the outer region.

mod contact_mesh;
mod journal;
mod removal;
mod split;

pub use contact_mesh::{ContactMesh, Face, HalfEdge, InsertPreview, OUTER};
pub use journal::MeshChanges;
pub use split::SPLICE_MIN_SIDES;
