//! A raster page to draw on: anti-aliased shapes through tiny-skia, text in the
//! embedded typeface of [`font`], and an atomic PNG write.

use super::colour::{Rgb, INK, WHITE};
use super::font;
use super::labels::{LABEL_SIZE, TITLE_SIZE};
use crate::atomic::write_atomic;
use std::io;
use std::path::Path;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, PremultipliedColorU8, Rect, Stroke, Transform};

/// The largest page side accepted (pixels); bigger pages would take gigabytes.
pub const MAX_SIDE: u32 = 16_384;

/// Where a text's anchor point lies on it horizontally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Left,
    Centre,
    Right,
}

/// A white page of `width x height` pixels; y grows downward (screen convention).
pub struct Canvas {
    pixmap: Pixmap,
}

fn paint(c: Rgb) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, 255);
    p.anti_alias = true;
    p
}

impl Canvas {
    /// A white page. Sides must be 1 to [`MAX_SIDE`] pixels.
    pub fn new(width: u32, height: u32) -> io::Result<Canvas> {
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("a picture of {width} x {height} pixels is not possible (1 to {MAX_SIDE} per side)"),
            ));
        }
        let mut pixmap = Pixmap::new(width, height).ok_or_else(|| io::Error::other("cannot allocate the picture"))?;
        pixmap.fill(tiny_skia::Color::from_rgba8(WHITE.0, WHITE.1, WHITE.2, 255));
        Ok(Canvas { pixmap })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.pixmap.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.pixmap.height()
    }

    /// The colour at pixel `(x, y)` (tests and checks); `None` outside the page.
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb> {
        if x >= self.width() || y >= self.height() {
            return None;
        }
        self.pixmap.pixel(x, y).map(|p| {
            let c = p.demultiply();
            Rgb(c.red(), c.green(), c.blue())
        })
    }

    /// Fills every circle `(cx, cy, r)` with one colour (one path: fast for many).
    pub fn fill_circles(&mut self, circles: &[(f32, f32, f32)], colour: Rgb) {
        let mut pb = PathBuilder::new();
        for &(x, y, r) in circles {
            if r > 0.0 && x.is_finite() && y.is_finite() && r.is_finite() {
                pb.push_circle(x, y, r);
            }
        }
        if let Some(path) = pb.finish() {
            self.pixmap.fill_path(&path, &paint(colour), FillRule::Winding, Transform::identity(), None);
        }
    }

    /// Outlines every circle with a line `width` pixels wide.
    pub fn stroke_circles(&mut self, circles: &[(f32, f32, f32)], colour: Rgb, width: f32) {
        let mut pb = PathBuilder::new();
        for &(x, y, r) in circles {
            if r > 0.0 && x.is_finite() && y.is_finite() && r.is_finite() {
                pb.push_circle(x, y, r);
            }
        }
        if let Some(path) = pb.finish() {
            let stroke = Stroke { width, ..Stroke::default() };
            self.pixmap.stroke_path(&path, &paint(colour), &stroke, Transform::identity(), None);
        }
    }

    /// Fills closed polygons (each a vertex loop) with one colour.
    pub fn fill_polygons<'a>(&mut self, polygons: impl IntoIterator<Item = &'a [(f32, f32)]>, colour: Rgb) {
        let mut pb = PathBuilder::new();
        for poly in polygons {
            if poly.len() < 3 {
                continue;
            }
            pb.move_to(poly[0].0, poly[0].1);
            for p in &poly[1..] {
                pb.line_to(p.0, p.1);
            }
            pb.close();
        }
        if let Some(path) = pb.finish() {
            self.pixmap.fill_path(&path, &paint(colour), FillRule::EvenOdd, Transform::identity(), None);
        }
    }

    /// A polyline through `points`, `width` pixels wide; closed when `close`.
    pub fn polyline(&mut self, points: &[(f32, f32)], colour: Rgb, width: f32, close: bool) {
        if points.len() < 2 {
            return;
        }
        let mut pb = PathBuilder::new();
        pb.move_to(points[0].0, points[0].1);
        for p in &points[1..] {
            pb.line_to(p.0, p.1);
        }
        if close {
            pb.close();
        }
        if let Some(path) = pb.finish() {
            let stroke = Stroke { width, ..Stroke::default() };
            self.pixmap.stroke_path(&path, &paint(colour), &stroke, Transform::identity(), None);
        }
    }

    /// A straight line.
    pub fn line(&mut self, a: (f32, f32), b: (f32, f32), colour: Rgb, width: f32) {
        self.polyline(&[a, b], colour, width, false);
    }

    /// A filled axis-aligned rectangle with corner `(x, y)`.
    pub fn fill_rect(&mut self, x: f32, y: f32, w: f32, h: f32, colour: Rgb) {
        if let Some(r) = Rect::from_xywh(x, y, w.max(0.0), h.max(0.0)) {
            self.pixmap.fill_rect(r, &paint(colour), Transform::identity(), None);
        }
    }

    /// The outline of an axis-aligned rectangle.
    pub fn stroke_rect(&mut self, x: f32, y: f32, w: f32, h: f32, colour: Rgb, width: f32) {
        self.polyline(&[(x, y), (x + w, y), (x + w, y + h), (x, y + h)], colour, width, true);
    }

    /// Width in pixels of `text` set at `size` pixels.
    pub fn text_width(text: &str, size: f32) -> f32 {
        font::text_width(text, size)
    }

    /// Writes `text` in the pictures' typeface ([`font`]), `size` pixels high, with the
    /// top of its line at `y` and its anchor at `x`, anti-aliased over what is there.
    /// Pixels beyond the page are skipped.
    pub fn text(&mut self, x: f32, y: f32, text: &str, size: f32, colour: Rgb, align: Align) {
        let w = Self::text_width(text, size);
        let x0 = match align {
            Align::Left => x,
            Align::Centre => x - w / 2.0,
            Align::Right => x - w,
        };
        let (pw, ph) = (i64::from(self.width()), i64::from(self.height()));
        let pixels = self.pixmap.pixels_mut();
        font::rasterise(text, size, x0.round(), y.round(), |xx, yy, coverage| {
            if xx < 0 || xx >= pw || yy < 0 || yy >= ph {
                return;
            }
            let p = &mut pixels[(yy * pw + xx) as usize];
            let a = coverage.clamp(0.0, 1.0);
            // the page is opaque: premultiplied and straight colour agree
            let mix = |under: u8, over: u8| (f32::from(under) * (1.0 - a) + f32::from(over) * a).round() as u8;
            if let Some(c) = PremultipliedColorU8::from_rgba(
                mix(p.red(), colour.0),
                mix(p.green(), colour.1),
                mix(p.blue(), colour.2),
                255,
            ) {
                *p = c;
            }
        });
    }

    /// A page from rows of RGB bytes (`3 * width * height` of them), as plotters'
    /// bitmap backend draws them.
    pub fn from_rgb(width: u32, height: u32, rgb: &[u8]) -> io::Result<Canvas> {
        let mut c = Canvas::new(width, height)?;
        if rgb.len() != 3 * width as usize * height as usize {
            return Err(io::Error::other(format!("{} bytes are not a {width} x {height} RGB picture", rgb.len())));
        }
        for (p, px) in c.pixmap.pixels_mut().iter_mut().zip(rgb.chunks_exact(3)) {
            if let Some(q) = PremultipliedColorU8::from_rgba(px[0], px[1], px[2], 255) {
                *p = q;
            }
        }
        Ok(c)
    }

    /// The page as PNG bytes.
    pub fn encode_png(&self) -> io::Result<Vec<u8>> {
        self.pixmap.encode_png().map_err(|e| io::Error::other(format!("PNG encoding failed: {e}")))
    }

    /// Writes the page as a PNG file, atomically.
    pub fn write_png(&self, path: &Path) -> io::Result<()> {
        let bytes = self.encode_png()?;
        write_atomic(path, |w| w.write_all(&bytes))
    }
}

/// The title line and the subtitle under it in the top-left corner of a chart (drawn
/// here rather than by plotters, whose glyph placement drops the side bearings and
/// spaces longer lines unevenly).
pub fn header(c: &mut Canvas, title: &str, subtitle: &str) {
    c.text(24.0, 16.0, title, TITLE_SIZE, INK, Align::Left);
    c.text(24.0, 56.0, subtitle, LABEL_SIZE, INK, Align::Left);
}

#[cfg(test)]
mod tests {
    use super::super::colour::TARGET;
    use super::*;

    #[test]
    fn shapes_land_where_drawn() {
        let mut c = Canvas::new(100, 50).unwrap();
        assert_eq!(c.pixel(10, 10), Some(WHITE));
        c.fill_circles(&[(25.0, 25.0, 10.0)], TARGET);
        assert_eq!(c.pixel(25, 25), Some(TARGET));
        assert_eq!(c.pixel(40, 25), Some(WHITE));
        c.fill_rect(60.0, 10.0, 20.0, 20.0, INK);
        assert_eq!(c.pixel(70, 20), Some(INK));
        assert_eq!(c.pixel(100, 0), None);
        c.fill_polygons([&[(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)][..]], INK);
        assert_eq!(c.pixel(2, 2), Some(INK));
    }

    #[test]
    fn text_sets_pixels_inside_its_box_only() {
        let mut c = Canvas::new(200, 40).unwrap();
        c.text(100.0, 10.0, "AB", 16.0, INK, Align::Centre);
        let w = Canvas::text_width("AB", 16.0);
        assert!(w > 16.0 && w < 32.0, "{w}");
        let (x0, x1) = ((100.0 - w / 2.0).floor() as u32, (100.0 + w / 2.0).ceil() as u32);
        let mut inked = 0;
        for y in 0..40 {
            for x in 0..200 {
                if c.pixel(x, y) != Some(WHITE) {
                    inked += 1;
                    assert!((x0..=x1).contains(&x) && (10..27).contains(&y), "pixel ({x}, {y}) outside the text box");
                }
            }
        }
        assert!(inked > 50);
        // off-page text is clipped, not a panic
        c.text(-50.0, -5.0, "clipped", 24.0, INK, Align::Left);
    }

    #[test]
    fn rgb_rows_become_a_page() {
        let mut rgb = vec![255u8; 3 * 4 * 2];
        rgb[3 * 5..3 * 6].copy_from_slice(&[TARGET.0, TARGET.1, TARGET.2]);
        let c = Canvas::from_rgb(4, 2, &rgb).unwrap();
        assert_eq!(c.pixel(1, 1), Some(TARGET));
        assert_eq!(c.pixel(0, 0), Some(WHITE));
        assert!(Canvas::from_rgb(4, 2, &rgb[1..]).is_err());
    }

    #[test]
    fn refuses_impossible_pages_and_round_trips_png() {
        assert!(Canvas::new(0, 10).is_err());
        assert!(Canvas::new(10, MAX_SIDE + 1).is_err());
        let mut c = Canvas::new(30, 20).unwrap();
        c.fill_rect(0.0, 0.0, 10.0, 20.0, TARGET);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        c.write_png(&path).unwrap();
        let back = Pixmap::load_png(&path).unwrap();
        assert_eq!((back.width(), back.height()), (30, 20));
        let p = back.pixel(5, 5).unwrap();
        assert_eq!((p.red(), p.green(), p.blue()), (TARGET.0, TARGET.1, TARGET.2));
    }
}
