//! Pictures of a packing: the 2D packing (disks coloured by radius over the contact
//! polygons coloured by number of sides, as in the seed thesis's figures) and, for 3D,
//! sections through the middle of the packing along each axis.

use super::canvas::{Align, Canvas};
use super::colour::{polygon_fill, viridis, Rgb, GREY, INK, POLYGON_FILLS};
use super::labels::{format_tick, LABEL_SIZE, TITLE_SIZE};
use crate::view::PackingView;
use std::io;

/// Colour levels disks are grouped into (one fill per level: fast for 10^5 disks, and
/// closer than the eye can tell).
const COLOUR_LEVELS: usize = 64;
/// Disks drawn this large (pixels, radius) or larger get an outline.
const OUTLINE_MIN_PX: f32 = 2.5;
/// Space above the drawing for the title (pixels).
const TOP: f32 = 64.0;
/// Margin around the drawing (pixels).
const MARGIN: f32 = 24.0;
/// Width of the legend column (pixels).
const LEGEND: f32 = 280.0;

/// The container's outline, drawn over the particles when known.
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// An axis-aligned rectangle.
    Rect { min: [f64; 2], max: [f64; 2] },
    /// A circle.
    Circle { center: [f64; 2], radius: f64 },
}

/// What a packing picture shows.
#[derive(Debug, Clone)]
pub struct PictureOptions {
    /// The longest side of the drawing area, pixels.
    pub size: u32,
    /// Draw the contact polygons (2D, when the view has them).
    pub polygons: bool,
    /// Title line; a default one names the particle count.
    pub title: Option<String>,
    /// The container, drawn as a grey line.
    pub outline: Option<Outline>,
}

impl Default for PictureOptions {
    fn default() -> Self {
        PictureOptions { size: 1600, polygons: true, title: None, outline: None }
    }
}

/// A map from a 2D world rectangle onto a pixel rectangle, y up, same scale on both axes.
#[derive(Debug, Clone, Copy)]
struct Frame {
    lo: [f64; 2],
    hi: [f64; 2],
    scale: f64,
    left: f32,
    top: f32,
}

impl Frame {
    /// `lo..hi` drawn with its longer side `size` pixels.
    fn fit(lo: [f64; 2], hi: [f64; 2], size: u32, left: f32, top: f32) -> Frame {
        let wx = (hi[0] - lo[0]).max(f64::MIN_POSITIVE);
        let wy = (hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let scale = f64::from(size) / wx.max(wy);
        Frame { lo, hi, scale, left, top }
    }
    fn width(&self) -> f32 {
        ((self.hi[0] - self.lo[0]) * self.scale).max(1.0) as f32
    }
    fn height(&self) -> f32 {
        ((self.hi[1] - self.lo[1]) * self.scale).max(1.0) as f32
    }
    fn map(&self, x: f64, y: f64) -> (f32, f32) {
        (self.left + ((x - self.lo[0]) * self.scale) as f32, self.top + ((self.hi[1] - y) * self.scale) as f32)
    }
}

fn radius_range(radii: &[f64]) -> (f64, f64) {
    let (lo, hi) = radii.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| (a.min(r), b.max(r)));
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// Draws disks `(x, y, r)` in world units, each coloured by `colour_radius` on the
/// scale `[rmin, rmax]`.
fn draw_disks(c: &mut Canvas, f: &Frame, disks: &[(f64, f64, f64, f64)], rmin: f64, rmax: f64) {
    let span = if rmax > rmin { rmax - rmin } else { 1.0 };
    let mut levels: Vec<Vec<(f32, f32, f32)>> = vec![Vec::new(); COLOUR_LEVELS];
    let mut outlined = Vec::new();
    for &(x, y, r, colour_r) in disks {
        let (px, py) = f.map(x, y);
        let pr = (r * f.scale) as f32;
        let t = ((colour_r - rmin) / span).clamp(0.0, 1.0);
        let level = ((t * (COLOUR_LEVELS - 1) as f64).round() as usize).min(COLOUR_LEVELS - 1);
        levels[level].push((px, py, pr));
        if pr >= OUTLINE_MIN_PX {
            outlined.push((px, py, pr));
        }
    }
    for (k, circles) in levels.iter().enumerate() {
        c.fill_circles(circles, viridis(k as f64 / (COLOUR_LEVELS - 1) as f64));
    }
    c.stroke_circles(&outlined, INK, 0.8);
}

/// The colour bar of the radius scale with its end values, at `(x, y)`.
fn radius_legend(c: &mut Canvas, x: f32, y: f32, rmin: f64, rmax: f64, label: &str) -> f32 {
    c.text(x, y, label, LABEL_SIZE, INK, Align::Left);
    let (bar_top, bar_h, bar_w) = (y + 28.0, 300.0f32, 36.0f32);
    let steps = 100;
    for k in 0..steps {
        let t = 1.0 - k as f64 / (steps - 1) as f64;
        let yy = bar_top + bar_h * k as f32 / steps as f32;
        c.fill_rect(x, yy, bar_w, bar_h / steps as f32 + 1.0, viridis(t));
    }
    c.stroke_rect(x, bar_top, bar_w, bar_h, INK, 1.0);
    c.text(x + bar_w + 10.0, bar_top - 4.0, &format_tick(rmax), LABEL_SIZE, INK, Align::Left);
    c.text(x + bar_w + 10.0, bar_top + bar_h - 18.0, &format_tick(rmin), LABEL_SIZE, INK, Align::Left);
    bar_top + bar_h + 24.0
}

/// Swatches of the polygon colours, at `(x, y)`.
fn polygon_legend(c: &mut Canvas, x: f32, y: f32) {
    c.text(x, y, "polygon sides", LABEL_SIZE, INK, Align::Left);
    for (k, fill) in POLYGON_FILLS.iter().enumerate() {
        let yy = y + 32.0 + k as f32 * 30.0;
        c.fill_rect(x, yy, 36.0, 22.0, *fill);
        c.stroke_rect(x, yy, 36.0, 22.0, GREY, 1.0);
        let label = if k == POLYGON_FILLS.len() - 1 { format!("{}+", k + 3) } else { format!("{}", k + 3) };
        c.text(x + 46.0, yy - 1.0, &label, LABEL_SIZE, INK, Align::Left);
    }
}

fn draw_outline(c: &mut Canvas, f: &Frame, outline: &Outline) {
    match outline {
        Outline::Rect { min, max } => {
            let (a, b) = (f.map(min[0], max[1]), f.map(max[0], min[1]));
            c.stroke_rect(a.0, a.1, b.0 - a.0, b.1 - a.1, GREY, 2.0);
        }
        Outline::Circle { center, radius } => {
            let (x, y) = f.map(center[0], center[1]);
            c.stroke_circles(&[(x, y, (radius * f.scale) as f32)], GREY, 2.0);
        }
    }
}

/// The picture of a 2D packing: contact polygons (when asked and present) under the
/// disks, disks coloured by radius, the container outline, a title and legends.
pub fn packing_picture(view: &PackingView<'_>, opts: &PictureOptions) -> io::Result<Canvas> {
    view.validate()?;
    if view.dimension != 2 {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the packing picture is of 2D packings; use the slice picture in 3D",
        ));
    }
    let (mut lo, mut hi) = ([view.bounds.0[0], view.bounds.0[1]], [view.bounds.1[0], view.bounds.1[1]]);
    // the particles' own extent counts too (bounds may be the container's only)
    for (c, &r) in view.centers.iter().zip(view.radii) {
        for k in 0..2 {
            lo[k] = lo[k].min(c[k] - r);
            hi[k] = hi[k].max(c[k] + r);
        }
    }
    let f = Frame::fit(lo, hi, opts.size, MARGIN, TOP);
    let mut c =
        Canvas::new((MARGIN + f.width() + MARGIN + LEGEND) as u32, (TOP + f.height() + MARGIN).max(560.0) as u32)?;
    if opts.polygons {
        if let Some(polys) = view.polygons {
            let mut by_sides: Vec<Vec<Vec<(f32, f32)>>> = vec![Vec::new(); POLYGON_FILLS.len()];
            for poly in polys {
                // in a periodic cell, a polygon across a side shows on both sides
                let corners = view.polygon_corners(poly);
                let (lo, hi) = corners.iter().fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), p| {
                    ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
                });
                for s in view.images_in_cell(lo, hi) {
                    let pts: Vec<(f32, f32)> = corners.iter().map(|p| f.map(p[0] + s[0], p[1] + s[1])).collect();
                    by_sides[poly.len().clamp(3, 7) - 3].push(pts);
                }
            }
            for (k, group) in by_sides.iter().enumerate() {
                c.fill_polygons(group.iter().map(|p| p.as_slice()), polygon_fill(k + 3));
            }
        }
    }
    let (rmin, rmax) = radius_range(view.radii);
    // in a periodic cell, a disk across a side shows on both sides
    let disks: Vec<(f64, f64, f64, f64)> = view
        .centers
        .iter()
        .zip(view.radii)
        .flat_map(|(p, &r)| {
            let shifts = view.images_in_cell([p[0] - r, p[1] - r], [p[0] + r, p[1] + r]);
            shifts.into_iter().map(move |s| (p[0] + s[0], p[1] + s[1], r, r))
        })
        .collect();
    draw_disks(&mut c, &f, &disks, rmin, rmax);
    if let Some(o) = &opts.outline {
        draw_outline(&mut c, &f, o);
    }
    let title = opts.title.clone().unwrap_or_else(|| format!("{} disks", view.len()));
    c.text(MARGIN, 20.0, &title, TITLE_SIZE, INK, Align::Left);
    let lx = MARGIN + f.width() + MARGIN + 20.0;
    let below = radius_legend(&mut c, lx, TOP, rmin, rmax, "radius");
    if opts.polygons && view.polygons.is_some_and(|p| !p.is_empty()) {
        polygon_legend(&mut c, lx, below + 10.0);
    }
    Ok(c)
}

/// The three sections of a 3D packing through the middle of its bounds: normal to z
/// (x-y plane), to y (x-z) and to x (y-z), side by side. A sphere cut by a plane shows
/// as a disk of radius `sqrt(r^2 - d^2)` (`d` its centre's distance to the plane),
/// coloured by the sphere's radius.
pub fn slice_picture(view: &PackingView<'_>, opts: &PictureOptions) -> io::Result<Canvas> {
    view.check_particles()?;
    if view.dimension != 3 {
        return Err(io::Error::new(io::ErrorKind::InvalidInput, "slice pictures are of 3D packings"));
    }
    let (mut lo, mut hi) = view.bounds;
    for (c, &r) in view.centers.iter().zip(view.radii) {
        for k in 0..3 {
            lo[k] = lo[k].min(c[k] - r);
            hi[k] = hi[k].max(c[k] + r);
        }
    }
    let panel = (opts.size / 2).max(200);
    // (normal axis, horizontal axis, vertical axis, name)
    let planes = [(2usize, 0usize, 1usize, "x-y", "z"), (1, 0, 2, "x-z", "y"), (0, 1, 2, "y-z", "x")];
    let frames: Vec<Frame> = {
        let mut left = MARGIN;
        planes
            .iter()
            .map(|&(_, a, b, _, _)| {
                let f = Frame::fit([lo[a], lo[b]], [hi[a], hi[b]], panel, left, TOP + 36.0);
                left += f.width() + MARGIN * 2.0;
                f
            })
            .collect()
    };
    let right = frames.last().map_or(MARGIN, |f| f.left + f.width());
    let tallest = frames.iter().map(Frame::height).fold(0.0, f32::max);
    let mut c = Canvas::new((right + MARGIN + LEGEND) as u32, (TOP + 36.0 + tallest + MARGIN).max(560.0) as u32)?;
    let (rmin, rmax) = radius_range(view.radii);
    for (f, &(n, a, b, name, axis)) in frames.iter().zip(&planes) {
        let mid = 0.5 * (lo[n] + hi[n]);
        let disks: Vec<(f64, f64, f64, f64)> = view
            .centers
            .iter()
            .zip(view.radii)
            .filter_map(|(p, &r)| {
                let d = p[n] - mid;
                (d.abs() < r).then(|| (p[a], p[b], (r * r - d * d).sqrt(), r))
            })
            .collect();
        c.stroke_rect(f.left, f.top, f.width(), f.height(), GREY, 1.0);
        draw_disks(&mut c, f, &disks, rmin, rmax);
        let label = format!("{name} at {axis} = {} ({} cut)", format_tick(mid), disks.len());
        c.text(f.left, TOP, &label, LABEL_SIZE, INK, Align::Left);
    }
    let title = opts.title.clone().unwrap_or_else(|| format!("{} spheres: sections through the middle", view.len()));
    c.text(MARGIN, 20.0, &title, TITLE_SIZE, INK, Align::Left);
    radius_legend(&mut c, right + MARGIN + 20.0, TOP, rmin, rmax, "sphere radius");
    Ok(c)
}

/// Statistics of a picture that tell a real picture from a blank or broken one.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelStats {
    /// Pixels that are not the white background.
    pub inked_fraction: f64,
    /// Variance of the grey level (0 to 255) over all pixels.
    pub grey_variance: f64,
}

/// [`PixelStats`] of a canvas.
pub fn pixel_stats(c: &Canvas) -> PixelStats {
    let (w, h) = (c.width(), c.height());
    let (mut inked, mut sum, mut sum2) = (0u64, 0.0f64, 0.0f64);
    for y in 0..h {
        for x in 0..w {
            let p = c.pixel(x, y).unwrap_or(Rgb(255, 255, 255));
            if p != Rgb(255, 255, 255) {
                inked += 1;
            }
            let g = (u32::from(p.0) + u32::from(p.1) + u32::from(p.2)) as f64 / 3.0;
            sum += g;
            sum2 += g * g;
        }
    }
    let n = f64::from(w) * f64::from(h);
    let mean = sum / n;
    PixelStats { inked_fraction: inked as f64 / n, grey_variance: (sum2 / n - mean * mean).max(0.0) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::writers::test_support::Sample;

    #[test]
    fn packing_picture_shows_disks_polygons_and_the_scale() {
        let s = Sample::new_2d();
        let opts = PictureOptions {
            size: 400,
            outline: Some(Outline::Rect { min: [0.0, 0.0], max: [2.0, 2.0] }),
            ..Default::default()
        };
        let c = packing_picture(&s.view(2), &opts).unwrap();
        assert!(c.width() > 400 && c.height() >= 400);
        // bounds: x from 0.3 - 1/3 to 2, y from 0 to 2; scale = 400 / 2 px per unit
        let f = Frame::fit([0.3 - 1.0 / 3.0, 0.0], [2.0, 2.0], 400, MARGIN, TOP);
        let at = |x: f64, y: f64| {
            let (px, py) = f.map(x, y);
            c.pixel(px.round() as u32, py.round() as u32).unwrap()
        };
        // the big disks are the brightest colour, the small one the darkest
        assert_eq!(at(0.5, 0.5), viridis(1.0));
        assert_eq!(at(0.3, 1.5), viridis(0.0));
        // the quad 0-1-2-3 shows between the disks in the quad colour
        assert_eq!(at(1.0, 1.0), polygon_fill(4));
        let st = pixel_stats(&c);
        assert!(st.inked_fraction > 0.3 && st.grey_variance > 100.0, "{st:?}");
    }

    #[test]
    fn packing_picture_without_polygons_and_refusing_3d() {
        let s = Sample::new_2d();
        let c =
            packing_picture(&s.view(2), &PictureOptions { size: 300, polygons: false, ..Default::default() }).unwrap();
        let f = Frame::fit([0.3 - 1.0 / 3.0, 0.0], [2.0, 2.0], 300, MARGIN, TOP);
        let (px, py) = f.map(1.0, 1.0);
        assert_eq!(c.pixel(px as u32, py as u32), Some(Rgb(255, 255, 255)));
        let s3 = Sample::new_3d();
        assert!(packing_picture(&s3.view(3), &PictureOptions::default()).is_err());
    }

    #[test]
    fn slice_picture_cuts_the_spheres_through_the_middle() {
        // a 4 x 4 x 4 cubic lattice of unit spheres, spacing 2: the middle planes pass
        // between layers (z = 4 at bounds 0..8), cutting the spheres at d = 1: nothing;
        // shift by half a spacing so the planes pass through centres
        let mut centers = vec![];
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..5 {
                    centers.push([1.0 + 2.0 * i as f64, 1.0 + 2.0 * j as f64, 1.0 + 2.0 * k as f64]);
                }
            }
        }
        let radii: Vec<f64> = (0..centers.len()).map(|i| if i % 2 == 0 { 1.0 } else { 0.5 }).collect();
        let view = PackingView::new(3, &centers, &radii);
        let c = slice_picture(&view, &PictureOptions { size: 600, ..Default::default() }).unwrap();
        let st = pixel_stats(&c);
        assert!(st.inked_fraction > 0.1 && st.grey_variance > 100.0, "{st:?}");
        // the x-y section at z = 5 (bounds z 0..10) passes through the third layer's
        // centres: a full-size sphere of radius 1 at (1, 1) shows in the brightest colour
        let f = Frame::fit([0.0, 0.0], [8.0, 8.0], 300, MARGIN, TOP + 36.0);
        let (px, py) = f.map(1.0, 1.0);
        let p = c.pixel(px as u32, py as u32).unwrap();
        assert!(p == viridis(1.0) || p == viridis(0.0), "{p:?}");
        assert!(slice_picture(&Sample::new_2d().view(2), &PictureOptions::default()).is_err());
    }
}
