//! Pictures a person looks at instead of reading numbers: the packing itself (2D) or
//! sections through it (3D), the achieved size distribution over the target, and the
//! rose of contact orientations. Raster PNG through tiny-skia; labels in a built-in
//! bitmap font, so the pictures need no system fonts.

pub mod canvas;
pub mod chart;
pub mod colour;
pub mod packing;
pub mod psd_chart;
pub mod rose;

pub use canvas::Canvas;
pub use packing::{packing_picture, pixel_stats, slice_picture, Outline, PictureOptions, PixelStats};
pub use psd_chart::psd_chart;
pub use rose::rose_chart;
