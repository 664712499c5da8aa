//! A raster page to draw on: anti-aliased shapes through tiny-skia, text in an 8x8
//! bitmap font, and an atomic PNG write.

use super::colour::{Rgb, WHITE};
use crate::atomic::write_atomic;
use std::io;
use std::path::Path;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, PremultipliedColorU8, Rect, Stroke, Transform};

/// Pixels of one glyph cell of the bitmap font (before scaling).
const GLYPH: usize = 8;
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

    /// Width in pixels of `text` at `scale` (each glyph `8 * scale` pixels square).
    pub fn text_width(text: &str, scale: u32) -> f32 {
        (text.chars().count() * GLYPH * scale as usize) as f32
    }

    /// Writes `text` with its top edge at `y` and its anchor at `x`, glyphs `8 * scale`
    /// pixels square (ASCII; other characters are drawn as `?`). Pixels beyond the page
    /// are skipped.
    pub fn text(&mut self, x: f32, y: f32, text: &str, scale: u32, colour: Rgb, align: Align) {
        let scale = scale.max(1) as i64;
        let w = Self::text_width(text, scale as u32);
        let x0 = match align {
            Align::Left => x,
            Align::Centre => x - w / 2.0,
            Align::Right => x - w,
        }
        .round() as i64;
        let y0 = y.round() as i64;
        let (pw, ph) = (i64::from(self.width()), i64::from(self.height()));
        let px = PremultipliedColorU8::from_rgba(colour.0, colour.1, colour.2, 255)
            .unwrap_or(PremultipliedColorU8::TRANSPARENT);
        let pixels = self.pixmap.pixels_mut();
        for (k, ch) in text.chars().enumerate() {
            let code = if ch.is_ascii() { ch as usize } else { '?' as usize };
            let glyph = font8x8::legacy::BASIC_LEGACY[code];
            let gx = x0 + (k * GLYPH) as i64 * scale;
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..GLYPH {
                    // bit 0 is the leftmost pixel of a row
                    if bits & (1 << col) == 0 {
                        continue;
                    }
                    for dy in 0..scale {
                        let yy = y0 + row as i64 * scale + dy;
                        if yy < 0 || yy >= ph {
                            continue;
                        }
                        for dx in 0..scale {
                            let xx = gx + col as i64 * scale + dx;
                            if xx >= 0 && xx < pw {
                                pixels[(yy * pw + xx) as usize] = px;
                            }
                        }
                    }
                }
            }
        }
    }

    /// `text` rotated a quarter turn counter-clockwise (reading upward), centred on
    /// `(x, y)`: the label of a vertical axis.
    pub fn text_vertical(&mut self, x: f32, y: f32, text: &str, scale: u32, colour: Rgb) {
        let scale_i = scale.max(1) as i64;
        let len = (text.chars().count() * GLYPH) as i64 * scale_i;
        let x0 = x.round() as i64 - (GLYPH as i64 * scale_i) / 2;
        let y_bottom = y.round() as i64 + len / 2;
        let (pw, ph) = (i64::from(self.width()), i64::from(self.height()));
        let px = PremultipliedColorU8::from_rgba(colour.0, colour.1, colour.2, 255)
            .unwrap_or(PremultipliedColorU8::TRANSPARENT);
        let pixels = self.pixmap.pixels_mut();
        for (k, ch) in text.chars().enumerate() {
            let code = if ch.is_ascii() { ch as usize } else { '?' as usize };
            let glyph = font8x8::legacy::BASIC_LEGACY[code];
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..GLYPH {
                    if bits & (1 << col) == 0 {
                        continue;
                    }
                    // glyph pixel (col, row) goes to (row, -col - k * 8) from the bottom
                    for d1 in 0..scale_i {
                        for d2 in 0..scale_i {
                            let xx = x0 + row as i64 * scale_i + d1;
                            let yy = y_bottom - ((k * GLYPH + col) as i64 * scale_i + d2) - 1;
                            if xx >= 0 && xx < pw && yy >= 0 && yy < ph {
                                pixels[(yy * pw + xx) as usize] = px;
                            }
                        }
                    }
                }
            }
        }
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

#[cfg(test)]
mod tests {
    use super::super::colour::{INK, TARGET};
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
        c.text(100.0, 10.0, "AB", 2, INK, Align::Centre);
        let w = Canvas::text_width("AB", 2);
        assert_eq!(w, 32.0);
        let mut inked = 0;
        for y in 0..40 {
            for x in 0..200 {
                if c.pixel(x, y) == Some(INK) {
                    inked += 1;
                    assert!((84..116).contains(&x) && (10..26).contains(&y), "pixel ({x}, {y}) outside the text box");
                }
            }
        }
        assert!(inked > 50);
        // off-page text is clipped, not a panic
        c.text(-50.0, -5.0, "clipped", 3, INK, Align::Left);
        c.text_vertical(5.0, 20.0, "vertical", 2, INK);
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
