//! Pictures a person looks at instead of reading numbers: the packing itself (2D) or
//! sections through it (3D), the achieved size distribution over the target, and the
//! rose of contact orientations. Packings are drawn through tiny-skia (anti-aliased
//! disks and polygons by the hundred thousand), the charts through plotters; all text
//! is in one typeface embedded in the binary ([`font`]), so the pictures need no
//! system fonts.

pub mod canvas;
pub mod colour;
pub mod font;
pub mod labels;
pub mod packing;
pub mod plot;
pub mod psd_chart;
pub mod rose;

pub use canvas::Canvas;
pub use packing::{packing_picture, pixel_stats, slice_picture, Outline, PictureOptions, PixelStats};
pub use psd_chart::psd_chart;
pub use rose::rose_chart;
