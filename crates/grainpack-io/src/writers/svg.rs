//! SVG picture of a 2D packing: disks coloured by radius and, underneath, the contact
//! polygons coloured by number of sides (the palette of the seed thesis's figures:
//! triangles, quads, pentagons, hexagons, larger). Plain text, so no drawing crate is
//! needed; a vector picture stays sharp at any zoom, which matters for 10^5 disks.

use super::PackingView;
use crate::atomic::write_atomic;
use crate::pictures::colour::{polygon_fill, viridis};
use std::io;
use std::path::Path;

/// A perceptual (viridis-like) colour for `t` in `[0, 1]`, as `#rrggbb` (the scale of
/// every picture: [`crate::pictures::colour::viridis`]).
pub fn radius_colour(t: f64) -> String {
    viridis(t).hex()
}

/// Write `view` (2D) as an SVG picture 1000 px wide; y grows upward as in the packing.
pub fn write_svg(path: &Path, view: &PackingView<'_>) -> io::Result<()> {
    write_atomic(path, |w| {
        view.validate()?;
        if view.dimension != 2 {
            return Err(io::Error::new(io::ErrorKind::InvalidInput, "svg pictures are of 2D packings"));
        }
        let (lo, hi) = view.bounds;
        let (wx, wy) = ((hi[0] - lo[0]).max(f64::MIN_POSITIVE), (hi[1] - lo[1]).max(f64::MIN_POSITIVE));
        let px_w = 1000.0;
        let px_h = (px_w * wy / wx).clamp(50.0, 20000.0);
        let (rmin, rmax) =
            view.radii.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| (a.min(r), b.max(r)));
        let span = if rmax > rmin { rmax - rmin } else { 1.0 };
        // flip y: a point (x, y) is drawn at (x, lo_y + hi_y - y)
        let fy = |y: f64| lo[1] + hi[1] - y;
        writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
        writeln!(
            w,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{px_w}" height="{px_h:.0}" viewBox="{} {} {} {}">"#,
            lo[0], lo[1], wx, wy
        )?;
        writeln!(w, "<title>{} disks, radii {} to {} (colour: radius)</title>", view.len(), rmin, rmax)?;
        writeln!(w, r##"<rect x="{}" y="{}" width="{wx}" height="{wy}" fill="#ffffff"/>"##, lo[0], lo[1])?;
        if let Some(polys) = view.polygons {
            writeln!(w, r#"<g id="polygons" stroke="none">"#)?;
            for poly in polys {
                let fill = polygon_fill(poly.len()).hex();
                // in a periodic cell a polygon across a side shows on both sides (the view
                // box is the cell)
                let corners = view.polygon_corners(poly);
                let (plo, phi) = corners.iter().fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(a, b), p| {
                    ([a[0].min(p[0]), a[1].min(p[1])], [b[0].max(p[0]), b[1].max(p[1])])
                });
                for s in view.images_in_cell(plo, phi) {
                    write!(w, r#"<polygon fill="{fill}" points=""#)?;
                    for c in &corners {
                        write!(w, "{},{} ", c[0] + s[0], fy(c[1] + s[1]))?;
                    }
                    writeln!(w, r#""/>"#)?;
                }
            }
            writeln!(w, "</g>")?;
        }
        let stroke = (rmin * 0.08).max(wx * 1e-5);
        writeln!(w, r##"<g id="disks" stroke="#202020" stroke-width="{stroke}" fill-opacity="0.85">"##)?;
        for (c, &r) in view.centers.iter().zip(view.radii) {
            for s in view.images_in_cell([c[0] - r, c[1] - r], [c[0] + r, c[1] + r]) {
                writeln!(
                    w,
                    r#"<circle cx="{}" cy="{}" r="{r}" fill="{}"/>"#,
                    c[0] + s[0],
                    fy(c[1] + s[1]),
                    radius_colour((r - rmin) / span)
                )?;
            }
        }
        writeln!(w, "</g>\n</svg>")?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn svg_has_every_disk_and_polygon_with_y_up() {
        let s = Sample::new_2d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.svg");
        write_svg(&path, &s.view(2)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"));
        assert_eq!(text.matches("<circle ").count(), 4);
        assert_eq!(text.matches("<polygon ").count(), 1);
        // the quad is drawn in the quad colour
        assert!(text.contains(&polygon_fill(4).hex()));
        // disk 0 at y = 0.5 in bounds [0, 2] is drawn at y = 1.5 (y grows upward)
        assert!(text.contains(r#"cx="0.5" cy="1.5""#), "{text}");
        // smallest radius darkest, largest brightest
        assert!(text.contains(&radius_colour(0.0)) && text.contains(&radius_colour(1.0)));
    }

    #[test]
    fn colours_run_from_dark_to_bright() {
        assert_eq!(radius_colour(0.0), "#440154");
        assert_eq!(radius_colour(1.0), "#fde725");
        assert_eq!(radius_colour(f64::NAN), "#440154");
    }

    #[test]
    fn svg_refuses_3d_and_leaves_nothing() {
        let s = Sample::new_3d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.svg");
        assert!(write_svg(&path, &s.view(3)).is_err());
        assert!(!path.exists());
        assert_eq!(entries(dir.path()), Vec::<String>::new());
    }
}
