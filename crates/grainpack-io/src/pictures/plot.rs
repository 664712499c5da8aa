//! Charts drawn by plotters' bitmap backend onto a [`Canvas`]: the page, the colours
//! and text styles in plotters' terms.

use super::canvas::Canvas;
use super::colour::Rgb;
use super::font;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::io;

/// The drawing area of a chart page, in pixels from the top-left corner.
pub type Page<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// What drawing a chart can fail with.
pub type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// A white `width x height` page on which `draw` draws with plotters, as a [`Canvas`].
pub fn render(width: u32, height: u32, draw: impl FnOnce(&Page<'_>) -> PlotResult) -> io::Result<Canvas> {
    // the same limits as any page, before allocating the buffer
    Canvas::new(width, height)?;
    font::register_with_plotters();
    let mut rgb = vec![255u8; 3 * width as usize * height as usize];
    {
        let page = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        draw(&page).map_err(|e| io::Error::other(format!("drawing the chart failed: {e}")))?;
        page.present().map_err(|e| io::Error::other(format!("drawing the chart failed: {e}")))?;
    }
    Canvas::from_rgb(width, height, &rgb)
}

/// A colour of [`super::colour`] as plotters' colour.
pub fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Text `size` pixels high in `colour`, anchored at its top-left corner.
pub fn text_style(size: f32, colour: Rgb) -> TextStyle<'static> {
    TextStyle {
        font: (font::FAMILY, f64::from(size)).into_font(),
        color: rgb(colour).to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

/// [`text_style`] anchored at `h` horizontally and `v` vertically.
pub fn text_style_at(size: f32, colour: Rgb, h: HPos, v: VPos) -> TextStyle<'static> {
    text_style(size, colour).pos(Pos::new(h, v))
}

#[cfg(test)]
mod tests {
    use super::super::colour::{INK, TARGET, WHITE};
    use super::*;

    #[test]
    fn plotters_draws_onto_a_canvas() {
        let c = render(120, 60, |page| {
            page.draw(&Rectangle::new([(10, 10), (30, 30)], rgb(TARGET).filled()))?;
            page.draw(&Text::new("Ag", (60, 10), text_style(24.0, INK)))?;
            Ok(())
        })
        .unwrap();
        assert_eq!(c.pixel(20, 20), Some(TARGET));
        assert_eq!(c.pixel(5, 50), Some(WHITE));
        let inked = (55..120).flat_map(|x| (0..60).map(move |y| (x, y))).filter(|&(x, y)| c.pixel(x, y) != Some(WHITE));
        assert!(inked.count() > 40, "the text shows");
        assert!(render(0, 10, |_| Ok(())).is_err());
    }
}
