//! The rose of contact orientations: how many contacts point in each direction, as
//! wedges whose length is the fraction of contacts in that angular bin. A contact has
//! no sense (i-j and j-i are the same), so each counts at `theta` and `theta + 180`
//! degrees and the rose is point-symmetric.

use super::canvas::{Align, Canvas};
use super::chart::{format_tick, LABEL_SCALE, TITLE_SCALE};
use super::colour::{Rgb, ACHIEVED, GREY, INK};
use std::f64::consts::PI;
use std::io;

/// Angular bins over the full circle (10 degrees each).
pub const ROSE_BINS: usize = 36;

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

/// The rose picture of `directions`; `subtitle` goes under the title.
pub fn rose_chart(directions: &[(f64, f64)], title: &str, subtitle: &str) -> io::Result<Canvas> {
    let counts = rose_counts(directions);
    let total: u64 = counts.iter().sum();
    let fractions: Vec<f64> = counts.iter().map(|&k| if total > 0 { k as f64 / total as f64 } else { 0.0 }).collect();
    let fmax = fractions.iter().copied().fold(0.0, f64::max).max(1e-12);
    let text_w = Canvas::text_width(subtitle, LABEL_SCALE).max(Canvas::text_width(title, TITLE_SCALE)) + 48.0;
    let (w, h) = ((text_w as u32).max(1120), 1000u32);
    let mut c = Canvas::new(w, h)?;
    c.text(24.0, 18.0, title, TITLE_SCALE, INK, Align::Left);
    c.text(24.0, 54.0, subtitle, LABEL_SCALE, INK, Align::Left);
    let (cx, cy, radius) = (f64::from(w) / 2.0, 540.0f64, 360.0f64);
    c.line(((cx - radius - 20.0) as f32, cy as f32), ((cx + radius + 20.0) as f32, cy as f32), GREY, 1.0);
    c.line((cx as f32, (cy - radius - 20.0) as f32), (cx as f32, (cy + radius + 20.0) as f32), GREY, 1.0);
    let bin = 2.0 * PI / ROSE_BINS as f64;
    let mut wedges: Vec<Vec<(f32, f32)>> = Vec::new();
    for (k, &f) in fractions.iter().enumerate() {
        if f <= 0.0 {
            continue;
        }
        let r = f / fmax * radius;
        let mut pts = vec![(cx as f32, cy as f32)];
        for s in 0..=8 {
            let a = (k as f64 - 0.5 + s as f64 / 8.0) * bin;
            // y up on the page: subtract the sine
            pts.push(((cx + r * a.cos()) as f32, (cy - r * a.sin()) as f32));
        }
        wedges.push(pts);
    }
    c.fill_polygons(wedges.iter().map(|p| p.as_slice()), ACHIEVED);
    for p in &wedges {
        c.polyline(p, INK, 1.0, true);
    }
    // reference circles at round fractions, over the wedges
    for &f in super::chart::nice_ticks(0.0, fmax, 4).iter().filter(|&&f| f > 0.0) {
        let r = (f / fmax * radius) as f32;
        c.stroke_circles(&[(cx as f32, cy as f32, r)], Rgb(200, 200, 200), 1.0);
        c.text(
            cx as f32 + r * 0.707 + 4.0,
            cy as f32 - r * 0.707 - 16.0,
            &format_tick(f),
            LABEL_SCALE,
            GREY,
            Align::Left,
        );
    }
    for (deg, dx, dy, align) in [
        (0, 1.0, 0.0, Align::Left),
        (90, 0.0, 1.0, Align::Centre),
        (180, -1.0, 0.0, Align::Right),
        (270, 0.0, -1.0, Align::Centre),
    ] {
        let (x, y) = (cx + (radius + 30.0) * dx, cy - (radius + 30.0) * dy);
        let y = if dy > 0.0 {
            y - 16.0
        } else if dy < 0.0 {
            y
        } else {
            y - 8.0
        };
        c.text(x as f32, y as f32, &format!("{deg} deg"), LABEL_SCALE, INK, align);
    }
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
