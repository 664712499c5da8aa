//! Plot axes on a [`Canvas`]: a data rectangle mapped to a pixel rectangle, with a
//! frame, "nice" tick marks and labels, axis titles and a legend.
//!
//! Drawn here rather than with a charting crate: the charting crates render text through
//! system fonts (or a TrueType file shipped with the program), whereas these pictures
//! use the built-in bitmap font of [`Canvas::text`] and look the same everywhere.

use super::canvas::{Align, Canvas};
use super::colour::{Rgb, GREY, INK};

/// Text scale of tick labels (16 px glyphs).
pub const LABEL_SCALE: u32 = 2;
/// Text scale of titles (24 px glyphs).
pub const TITLE_SCALE: u32 = 3;

/// A linear map from a data rectangle onto a pixel rectangle (y up on the page).
#[derive(Debug, Clone, Copy)]
pub struct Axes {
    /// Pixel rectangle: left, top, width, height.
    pub px: (f32, f32, f32, f32),
    /// Data range along x.
    pub x: (f64, f64),
    /// Data range along y.
    pub y: (f64, f64),
}

impl Axes {
    /// Axes over `x` and `y` (empty or reversed ranges are widened to a unit span).
    pub fn new(px: (f32, f32, f32, f32), x: (f64, f64), y: (f64, f64)) -> Axes {
        let fix = |(a, b): (f64, f64)| {
            if !(a.is_finite() && b.is_finite()) {
                (0.0, 1.0)
            } else if b > a {
                (a, b)
            } else {
                (a - 0.5, a + 0.5)
            }
        };
        Axes { px, x: fix(x), y: fix(y) }
    }

    /// Page position of data point `(x, y)`.
    pub fn map(&self, x: f64, y: f64) -> (f32, f32) {
        let (l, t, w, h) = self.px;
        let fx = (x - self.x.0) / (self.x.1 - self.x.0);
        let fy = (y - self.y.0) / (self.y.1 - self.y.0);
        (l + (fx as f32) * w, t + h - (fy as f32) * h)
    }

    /// Frame, ticks with labels and grid lines, and the axis titles.
    pub fn draw_frame(&self, c: &mut Canvas, x_title: &str, y_title: &str) {
        let (l, t, w, h) = self.px;
        for v in nice_ticks(self.x.0, self.x.1, 6) {
            let (px, _) = self.map(v, self.y.0);
            c.line((px, t), (px, t + h), Rgb(230, 230, 230), 1.0);
            c.line((px, t + h), (px, t + h + 6.0), INK, 2.0);
            c.text(px, t + h + 10.0, &format_tick(v), LABEL_SCALE, INK, Align::Centre);
        }
        for v in nice_ticks(self.y.0, self.y.1, 5) {
            let (_, py) = self.map(self.x.0, v);
            c.line((l, py), (l + w, py), Rgb(230, 230, 230), 1.0);
            c.line((l - 6.0, py), (l, py), INK, 2.0);
            c.text(l - 10.0, py - 8.0, &format_tick(v), LABEL_SCALE, INK, Align::Right);
        }
        c.stroke_rect(l, t, w, h, INK, 2.0);
        c.text(l + w / 2.0, t + h + 36.0, x_title, LABEL_SCALE, INK, Align::Centre);
        c.text_vertical(l - 100.0, t + h / 2.0, y_title, LABEL_SCALE, INK);
    }

    /// A legend box in the top-left corner of the axes: one swatch and label per entry.
    pub fn legend(&self, c: &mut Canvas, entries: &[(Rgb, &str)]) {
        self.legend_at(c, entries, false);
    }

    /// A legend box in the top-left corner, or the bottom-right one when
    /// `bottom_right` (where rising cumulative curves leave room).
    pub fn legend_at(&self, c: &mut Canvas, entries: &[(Rgb, &str)], bottom_right: bool) {
        let width = entries.iter().map(|(_, s)| Canvas::text_width(s, LABEL_SCALE)).fold(0.0, f32::max) + 56.0;
        let height = entries.len() as f32 * 24.0 + 12.0;
        let (l, t) = if bottom_right {
            (self.px.0 + self.px.2 - width - 24.0, self.px.1 + self.px.3 - height - 24.0)
        } else {
            (self.px.0, self.px.1)
        };
        c.fill_rect(l + 12.0, t + 12.0, width, height, Rgb(255, 255, 255));
        c.stroke_rect(l + 12.0, t + 12.0, width, height, GREY, 1.0);
        for (k, (colour, label)) in entries.iter().enumerate() {
            let y = t + 20.0 + k as f32 * 24.0;
            c.fill_rect(l + 20.0, y + 2.0, 24.0, 12.0, *colour);
            c.text(l + 52.0, y, label, LABEL_SCALE, INK, Align::Left);
        }
    }
}

/// Round tick values covering `[lo, hi]`, about `target` of them: steps of 1, 2 or 5
/// times a power of ten.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || target == 0 {
        return vec![];
    }
    let raw = (hi - lo) / target as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| raw <= *s).unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).map(|v| if v.abs() < step * 1e-9 { 0.0 } else { v }).collect()
}

/// A tick label: up to 4 significant digits, scientific for very small or large values.
pub fn format_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(nice_ticks(0.0, 1.0, 5), vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]);
        let t = nice_ticks(0.06, 0.42, 6);
        assert!(t.len() >= 3 && t.iter().all(|&v| (0.06..=0.42).contains(&v)));
        assert_eq!(nice_ticks(1.0, 1.0, 5), Vec::<f64>::new());
        assert_eq!(nice_ticks(-30.0, 30.0, 6), vec![-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0]);
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(format_tick(0.0), "0");
        assert_eq!(format_tick(0.2), "0.2");
        assert_eq!(format_tick(0.6000000000000001), "0.6");
        assert_eq!(format_tick(100.0), "100");
        assert_eq!(format_tick(0.015), "0.015");
        assert_eq!(format_tick(2.5e-5), "2.5e-5");
    }

    #[test]
    fn map_puts_y_up() {
        let a = Axes::new((100.0, 50.0, 200.0, 100.0), (0.0, 1.0), (0.0, 10.0));
        assert_eq!(a.map(0.0, 0.0), (100.0, 150.0));
        assert_eq!(a.map(1.0, 10.0), (300.0, 50.0));
        let degenerate = Axes::new((0.0, 0.0, 10.0, 10.0), (2.0, 2.0), (f64::NAN, 1.0));
        assert_eq!(degenerate.x, (1.5, 2.5));
        assert_eq!(degenerate.y, (0.0, 1.0));
    }
}
