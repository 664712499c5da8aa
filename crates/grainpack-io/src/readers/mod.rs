//! Readers of container geometry files.

pub mod mesh;
