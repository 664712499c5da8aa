//! The one typeface of every picture: DejaVu Sans (free licence, from the `dejavu`
//! crate), embedded in the binary so pictures need no system fonts and look the same
//! on every machine. Text is laid out and rasterised by `ab_glyph`, for the charts
//! through plotters and for the packing pictures directly.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

/// The family name under which the typeface is known to plotters.
pub const FAMILY: &str = "sans-serif";

/// DejaVu Sans Regular, parsed once.
pub fn sans() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        // the bytes are the crate's own TTF, so parsing them cannot fail at run time
        FontRef::try_from_slice(dejavu::sans::regular()).expect("the embedded DejaVu Sans parses")
    })
}

/// Makes [`FAMILY`] available to plotters' text styles. Plotters keeps its fonts in a
/// process-wide table of its own; registering is idempotent and cheap after the first
/// call, so every chart calls this before drawing.
pub fn register_with_plotters() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        // the same bytes as `sans()`, so this does not fail; were it to, plotters would
        // report the family as unavailable and the chart would fail with that error
        let _ = plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Width in pixels of `text` set at `size` pixels (the line height, as in CSS).
pub fn text_width(text: &str, size: f32) -> f32 {
    let font = sans().as_scaled(PxScale::from(size));
    let mut width = 0.0;
    let mut prev = None;
    for ch in text.chars() {
        let id = font.glyph_id(ch);
        if let Some(p) = prev {
            width += font.kern(p, id);
        }
        width += font.h_advance(id);
        prev = Some(id);
    }
    width
}

/// Every inked pixel of `text` set at `size` pixels with the top of its line at `(x, y)`:
/// `(column, row, coverage in 0..=1)`, in left-to-right order.
pub fn rasterise(text: &str, size: f32, x: f32, y: f32, mut pixel: impl FnMut(i64, i64, f32)) {
    let font = sans();
    let scaled = font.as_scaled(PxScale::from(size));
    let baseline = y + scaled.ascent();
    let mut caret = x;
    let mut prev = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(p) = prev {
            caret += scaled.kern(p, id);
        }
        prev = Some(id);
        let glyph = id.with_scale_and_position(size, ab_glyph::point(caret, baseline));
        caret += scaled.h_advance(id);
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|gx, gy, c| pixel(b.min.x as i64 + i64::from(gx), b.min.y as i64 + i64::from(gy), c));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_has_width_and_ink() {
        let w = text_width("radius", 20.0);
        assert!(w > 40.0 && w < 90.0, "{w}");
        assert!(text_width("radius radius", 20.0) > 2.0 * w);
        assert_eq!(text_width("", 20.0), 0.0);
        let mut inked = 0;
        let mut right = 0;
        rasterise("Ag", 20.0, 10.0, 5.0, |x, y, c| {
            assert!((5..30).contains(&y), "row {y}");
            if c > 0.5 {
                inked += 1;
            }
            right = right.max(x);
        });
        assert!(inked > 30, "{inked}");
        assert!(right as f32 <= 10.0 + text_width("Ag", 20.0) + 1.0);
        register_with_plotters();
        register_with_plotters();
    }
}
