//! PNG picture of a packing (`output.formats = ["png"]`): in 2D the disks coloured by
//! radius over the contact polygons coloured by number of sides; in 3D sections through
//! the middle along each axis.

use super::PackingView;
use crate::pictures::{packing_picture, slice_picture, PictureOptions};
use std::io;
use std::path::Path;

/// Writes the picture of `view` with the default options (1600 px drawing).
pub fn write_png(path: &Path, view: &PackingView<'_>) -> io::Result<()> {
    write_png_with(path, view, &PictureOptions::default())
}

/// Writes the picture of `view` as PNG, atomically: [`packing_picture`] in 2D,
/// [`slice_picture`] in 3D.
pub fn write_png_with(path: &Path, view: &PackingView<'_>, opts: &PictureOptions) -> io::Result<()> {
    let canvas = if view.dimension == 3 { slice_picture(view, opts)? } else { packing_picture(view, opts)? };
    canvas.write_png(path)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    fn decode(path: &Path) -> tiny_skia::Pixmap {
        tiny_skia::Pixmap::load_png(path).unwrap()
    }

    #[test]
    fn png_2d_and_3d_are_real_pictures() {
        let dir = tempfile::tempdir().unwrap();
        for (dim, s) in [(2u8, Sample::new_2d()), (3, Sample::new_3d())] {
            let path = dir.path().join(format!("p{dim}.png"));
            write_png(&path, &s.view(dim)).unwrap();
            let img = decode(&path);
            assert!(img.width() >= 1000 && img.height() >= 500, "{dim}D: {} x {}", img.width(), img.height());
            let distinct: std::collections::HashSet<[u8; 4]> =
                img.pixels().iter().map(|p| [p.red(), p.green(), p.blue(), p.alpha()]).collect();
            assert!(distinct.len() > 20, "{dim}D: only {} colours", distinct.len());
        }
    }

    #[test]
    fn png_failure_leaves_no_partial_file() {
        let s = Sample::new_2d();
        let polys = vec![vec![0u32, 1, 77]];
        assert_failure_leaves_no_partial_file("packing.png", |p| {
            write_png(p, &PackingView { polygons: Some(&polys), ..s.view(2) })
        });
    }
}
