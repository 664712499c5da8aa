//! The rose of contact orientations: how many contacts point in each direction, as
//! wedges whose length is the fraction of contacts in that angular bin. A contact has
//! no sense (i-j and j-i are the same), so each counts at `theta` and `theta + 180`
//! degrees and the rose is point-symmetric.

use super::canvas::{header, Canvas};
use super::colour::{Rgb, ACHIEVED, GREY, INK};
use super::labels::{format_tick, LABEL_SIZE, TITLE_SIZE};
use super::plot::{render, rgb, text_style_at, Page, PlotResult};
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use std::io;

/// Angular bins over the full circle (10 degrees each).
pub const ROSE_BINS: usize = 36;
/// Radius of the longest wedge, pixels.
const RADIUS: i32 = 360;
/// Height of the rose's centre on the page, pixels from the top.
const CENTRE_Y: i32 = 540;
/// Straight pieces of a wedge's arc.
const WEDGE_STEPS: usize = 8;
/// Reference circles at round fractions, about.
const REFERENCE_CIRCLES: usize = 4;

/// Counts of contact directions per [`ROSE_BINS`] bin, counter-clockwise from +x, each
/// direction counted at `theta` and `theta + 180`. Bin `k` is centred on `k * 10`
/// degrees (`[k * 10 - 5, k * 10 + 5)`), so the axes fall in the middle of bins.
/// `directions` are `(dx, dy)` branch vectors; zero vectors are skipped.
pub fn rose_counts(directions: &[(f64, f64)]) -> Vec<u64> {
    let mut counts = vec![0u64; ROSE_BINS];
    let bin = 2.0 * PI / ROSE_BINS as f64;
    for &(dx, dy) in directions {
        if !(dx.is_finite() && dy.is_finite()) || (dx == 0.0 && dy == 0.0) {
            continue;
        }
        let theta = dy.atan2(dx).rem_euclid(2.0 * PI);
        for t in [theta, (theta + PI).rem_euclid(2.0 * PI)] {
            let k = ((t / bin + 0.5).floor() as usize) % ROSE_BINS;
            counts[k] += 1;
        }
    }
    counts
}

/// The wedge of bin `k` reaching `r` pixels from the centre `(cx, cy)`, as a polygon
/// in page pixels (y down).
fn wedge(k: usize, r: f64, (cx, cy): (f64, f64)) -> Vec<(i32, i32)> {
    let bin = 2.0 * PI / ROSE_BINS as f64;
    let mut pts = vec![(cx.round() as i32, cy.round() as i32)];
    for s in 0..=WEDGE_STEPS {
        let a = (k as f64 - 0.5 + s as f64 / WEDGE_STEPS as f64) * bin;
        // y up on the page: subtract the sine
        pts.push(((cx + r * a.cos()).round() as i32, (cy - r * a.sin()).round() as i32));
    }
    pts
}

/// The axes through the centre, with their angles at the ends.
fn draw_axes(page: &Page<'_>, (cx, cy): (i32, i32)) -> PlotResult {
    let reach = RADIUS + 20;
    let grey = rgb(GREY);
    page.draw(&PathElement::new(vec![(cx - reach, cy), (cx + reach, cy)], grey))?;
    page.draw(&PathElement::new(vec![(cx, cy - reach), (cx, cy + reach)], grey))?;
    let out = RADIUS + 30;
    for (deg, (x, y), h, v) in [
        (0, (cx + out, cy), HPos::Left, VPos::Center),
        (90, (cx, cy - out), HPos::Center, VPos::Bottom),
        (180, (cx - out, cy), HPos::Right, VPos::Center),
        (270, (cx, cy + out), HPos::Center, VPos::Top),
    ] {
        page.draw(&Text::new(format!("{deg}°"), (x, y), text_style_at(LABEL_SIZE, INK, h, v)))?;
    }
    Ok(())
}

/// The rose picture of `directions`; `subtitle` goes under the title.
pub fn rose_chart(directions: &[(f64, f64)], title: &str, subtitle: &str) -> io::Result<Canvas> {
    let counts = rose_counts(directions);
    let total: u64 = counts.iter().sum();
    let fractions: Vec<f64> = counts.iter().map(|&k| if total > 0 { k as f64 / total as f64 } else { 0.0 }).collect();
    let fmax = fractions.iter().copied().fold(0.0, f64::max).max(1e-12);
    let text_w = Canvas::text_width(subtitle, LABEL_SIZE).max(Canvas::text_width(title, TITLE_SIZE)) + 48.0;
    let (w, h) = ((text_w as u32).max(1120), 1000u32);
    let centre = (i32::try_from(w / 2).unwrap_or(i32::MAX), CENTRE_Y);
    let scale = f64::from(RADIUS) / fmax;
    let mut c = render(w, h, |page| {
        draw_axes(page, centre)?;
        let c = (f64::from(centre.0), f64::from(centre.1));
        let wedges: Vec<Vec<(i32, i32)>> =
            fractions.iter().enumerate().filter(|&(_, &f)| f > 0.0).map(|(k, &f)| wedge(k, f * scale, c)).collect();
        for p in &wedges {
            page.draw(&Polygon::new(p.clone(), rgb(ACHIEVED).filled()))?;
        }
        for p in &wedges {
            let mut closed = p.clone();
            closed.push(p[0]);
            page.draw(&PathElement::new(closed, rgb(INK)))?;
        }
        // reference circles at round fractions (plotters' tick values), over the wedges
        let ticks = RangedCoordf64::from(0.0..fmax).key_points(REFERENCE_CIRCLES);
        for f in ticks.into_iter().filter(|&f| f > 0.0 && f <= fmax) {
            let r = f * scale;
            page.draw(&Circle::new(centre, r.round() as i32, rgb(Rgb(200, 200, 200))))?;
            let at = ((c.0 + r * FRAC_1_SQRT_2) as i32 + 4, (c.1 - r * FRAC_1_SQRT_2) as i32 - 4);
            page.draw(&Text::new(format_tick(f), at, text_style_at(LABEL_SIZE, INK, HPos::Left, VPos::Bottom)))?;
        }
        Ok(())
    })?;
    header(&mut c, title, subtitle);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_axial_and_binned() {
        let c = rose_counts(&[(1.0, 0.0), (0.0, 2.0), (1.0, 0.5), (0.0, 0.0), (f64::NAN, 1.0), (1.0, -0.04)]);
        assert_eq!(c.iter().sum::<u64>(), 8, "four valid contacts, each counted twice");
        assert_eq!(c[0], 2); // 0 deg and -2.3 deg
        assert_eq!(c[18], 2); // 180 deg and 177.7 deg
        assert_eq!(c[9], 1); // 90 deg
        assert_eq!(c[27], 1); // 270 deg
        assert_eq!(c[3], 1); // 26.6 deg
        assert_eq!(c[21], 1); // 206.6 deg
                              // symmetric: bin k and k + 18 always agree
        for k in 0..18 {
            assert_eq!(c[k], c[k + 18]);
        }
    }

    #[test]
    fn horizontal_contacts_draw_a_horizontal_rose() {
        let dirs: Vec<(f64, f64)> = (0..100).map(|k| (1.0, 0.01 * (k as f64 - 50.0) / 50.0)).collect();
        let c = rose_chart(&dirs, "rose", "").unwrap();
        // far right on the horizontal axis is the wedge colour; far up is not
        let cx = c.width() / 2;
        assert_eq!(c.pixel(cx + 300, 540 - 3), Some(ACHIEVED));
        assert_ne!(c.pixel(cx + 2, 540 - 300), Some(ACHIEVED));
        assert!(rose_chart(&[], "empty", "").is_ok());
    }
}
