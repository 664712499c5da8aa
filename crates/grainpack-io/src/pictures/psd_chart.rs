//! The achieved particle size distribution over the target: a histogram (fraction per
//! bin, achieved as bars, target as a red step line) and the cumulative curves, side by
//! side. Bins, basis and weighting are those of the fidelity measures
//! ([`grainpack_core::psd::Psd::target_bins`]): by number, or by mass (`r^d`) for sieve
//! curves and `basis = "volume"`.

use super::canvas::{header, Canvas};
use super::colour::{Rgb, ACHIEVED, GREY, INK, TARGET};
use super::labels::{format_tick, LABEL_SIZE};
use super::plot::{render, rgb, text_style, Page, PlotResult};
use grainpack_core::psd::{Basis, BinLayout, TargetBins};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::io;

/// Bins of the histogram when there is no target to take them from.
const FALLBACK_BINS: usize = 40;
/// Width and height of the page, pixels: two panels side by side under the header.
const PAGE: (u32, u32) = (1860, 720);
/// Height of the header with the title and subtitle, pixels.
const HEADER: u32 = 100;
/// Vertices of the achieved cumulative curve, about (a stride over the sorted radii).
const CURVE_VERTICES: usize = 2000;

type PlotError = Box<dyn std::error::Error>;

/// Observed fractions in the target's bins, with the same clipping as the fidelity
/// measures; `weight(r)` is 1 (number) or `r^d` (volume).
pub fn observed_fractions(target: &TargetBins, radii: &[f64], dimension: u8) -> Vec<f64> {
    let volume = target.basis == Basis::Volume;
    let weight = |r: f64| if volume { r.powi(i32::from(dimension)) } else { 1.0 };
    let nb = target.len();
    let mut obs = vec![0.0; nb];
    match &target.layout {
        BinLayout::Edges(e) => {
            let (lo, hi) = (e[0], e[nb]);
            let eps = 1e-9 * (hi - lo);
            for &r in radii {
                let x = r.clamp(lo, hi - eps);
                let i = e.partition_point(|&edge| edge <= x).clamp(1, nb) - 1;
                obs[i] += weight(r);
            }
        }
        BinLayout::Values(v) => {
            for &r in radii {
                let mut best = 0;
                for (k, &val) in v.iter().enumerate() {
                    if (r - val).abs() < (r - v[best]).abs() {
                        best = k;
                    }
                }
                obs[best] += weight(r);
            }
        }
    }
    let total: f64 = obs.iter().sum();
    if total > 0.0 {
        obs.iter_mut().for_each(|x| *x /= total);
    }
    obs
}

/// Equal bins over the radii's own range, number basis: the chart without a target.
fn own_bins(radii: &[f64]) -> TargetBins {
    let (lo, hi) = radii.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| (a.min(r), b.max(r)));
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo * 0.9, lo * 1.1 + 1e-12)
    } else {
        (0.0, 1.0)
    };
    let step = (hi - lo) / FALLBACK_BINS as f64;
    let mut edges: Vec<f64> = (0..=FALLBACK_BINS).map(|i| lo + i as f64 * step).collect();
    edges[FALLBACK_BINS] = hi;
    TargetBins { basis: Basis::Number, layout: BinLayout::Edges(edges), expected: vec![0.0; FALLBACK_BINS] }
}

/// Where the bins lie on the radius axis: centres and widths, and the edges when the
/// bins are intervals (a discrete distribution has values, drawn as thin bars).
struct BinGeometry {
    centres: Vec<f64>,
    widths: Vec<f64>,
    edges: Option<Vec<f64>>,
}

fn bin_geometry(bins: &TargetBins) -> BinGeometry {
    match &bins.layout {
        BinLayout::Edges(e) => BinGeometry {
            centres: e.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect(),
            widths: e.windows(2).map(|w| w[1] - w[0]).collect(),
            edges: Some(e.clone()),
        },
        BinLayout::Values(v) => {
            let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let w = if hi > lo { (hi - lo) / (4.0 * v.len() as f64) } else { lo.abs().max(1e-12) * 0.1 };
            BinGeometry { centres: v.clone(), widths: vec![w; v.len()], edges: None }
        }
    }
}

/// A data range plotters can draw: empty or reversed ranges widen to a unit span.
fn drawable(range: (f64, f64)) -> (f64, f64) {
    let (a, b) = range;
    if !(a.is_finite() && b.is_finite()) {
        (0.0, 1.0)
    } else if b > a {
        (a, b)
    } else {
        (a - 0.5, a + 0.5)
    }
}

/// Everything both panels draw.
struct PsdData<'a> {
    radii: &'a [f64],
    dimension: u8,
    bins: &'a TargetBins,
    has_target: bool,
    observed: Vec<f64>,
    geometry: BinGeometry,
    /// The radius axis: every bin and every achieved radius (radii outside the target's
    /// range count in its end bins, as in the fidelity measures, but the cumulative
    /// curve shows where they lie).
    x: (f64, f64),
    /// "number" or "mass".
    basis: &'static str,
}

impl PsdData<'_> {
    fn weight(&self, r: f64) -> f64 {
        if self.bins.basis == Basis::Volume {
            r.powi(i32::from(self.dimension))
        } else {
            1.0
        }
    }
}

type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel's axes over `x` and `y`: ticks with labels, light grid lines, axis titles.
fn axes<'a, 'b>(area: &'a Page<'b>, x: (f64, f64), y: (f64, f64), y_title: &str) -> Result<Chart<'a, 'b>, PlotError> {
    let (x, y) = (drawable(x), drawable(y));
    let mut chart = ChartBuilder::on(area)
        .margin_top(10)
        .margin_right(40)
        .x_label_area_size(80)
        .y_label_area_size(120)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    chart
        .configure_mesh()
        .x_labels(7)
        .y_labels(6)
        .max_light_lines(0)
        .bold_line_style(rgb(Rgb(230, 230, 230)))
        .axis_style(rgb(INK).stroke_width(2))
        .x_label_formatter(&|v| format_tick(*v))
        .y_label_formatter(&|v| format_tick(*v))
        .label_style(text_style(LABEL_SIZE, INK))
        .axis_desc_style(text_style(LABEL_SIZE, INK))
        .x_desc("radius")
        .y_desc(y_title)
        .draw()?;
    Ok(chart)
}

fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, position: SeriesLabelPosition) -> PlotResult {
    chart
        .configure_series_labels()
        .position(position)
        .margin(16)
        .background_style(WHITE)
        .border_style(rgb(GREY))
        .label_font(text_style(LABEL_SIZE, INK))
        .draw()?;
    Ok(())
}

/// A legend swatch of `colour` at the legend's anchor.
fn swatch(colour: Rgb) -> impl Fn((i32, i32)) -> Rectangle<(i32, i32)> {
    move |(x, y)| Rectangle::new([(x, y - 7), (x + 26, y + 7)], rgb(colour).filled())
}

/// The histogram: achieved fraction per bin as bars, the target as a step line (or
/// squares for discrete values).
fn histogram(area: &Page<'_>, d: &PsdData<'_>) -> PlotResult {
    // headroom above the tallest bar for the legend
    let ymax = d.observed.iter().chain(d.bins.expected.iter()).copied().fold(0.0, f64::max) * 1.3;
    let mut chart = axes(area, d.x, (0.0, ymax.max(1e-12)), &format!("{} fraction per bin", d.basis))?;
    let g = &d.geometry;
    let bars = g
        .centres
        .iter()
        .zip(&g.widths)
        .zip(&d.observed)
        .map(|((&m, &w), &f)| Rectangle::new([(m - 0.45 * w, 0.0), (m + 0.45 * w, f)], rgb(ACHIEVED).filled()));
    let label = if d.has_target { "achieved" } else { "achieved (no target known)" };
    chart.draw_series(bars)?.label(label).legend(swatch(ACHIEVED));
    if d.has_target {
        let expected = &d.bins.expected;
        match &g.edges {
            Some(e) => {
                let mut steps = vec![(e[0], 0.0)];
                for (i, &f) in expected.iter().enumerate() {
                    steps.extend([(e[i], f), (e[i + 1], f)]);
                }
                steps.push((e[e.len() - 1], 0.0));
                chart.draw_series(LineSeries::new(steps, rgb(TARGET).stroke_width(3)))?
            }
            None => {
                chart.draw_series(g.centres.iter().zip(expected).map(|(&m, &f)| {
                    EmptyElement::at((m, f)) + Rectangle::new([(-7, -7), (7, 7)], rgb(TARGET).filled())
                }))?
            }
        }
        .label("target")
        .legend(swatch(TARGET));
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

/// The empirical cumulative curve of the achieved radii, at most about
/// [`CURVE_VERTICES`] vertices.
fn achieved_cumulative(d: &PsdData<'_>) -> Vec<(f64, f64)> {
    let mut sorted: Vec<f64> = d.radii.iter().copied().filter(|r| r.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let total: f64 = sorted.iter().map(|&r| d.weight(r)).sum();
    if total <= 0.0 {
        return vec![];
    }
    let stride = (sorted.len() / CURVE_VERTICES).max(1);
    let mut acc = 0.0;
    let mut pts = vec![(d.x.0, 0.0)];
    for (k, &r) in sorted.iter().enumerate() {
        acc += d.weight(r);
        if k % stride == 0 || k + 1 == sorted.len() {
            pts.push((r, acc / total));
        }
    }
    pts.push((d.x.1, 1.0));
    pts
}

/// The target's cumulative curve: through the bins' upper edges, or steps at the
/// discrete values.
fn target_cumulative(d: &PsdData<'_>) -> Vec<(f64, f64)> {
    let mut acc = 0.0;
    let expected = &d.bins.expected;
    match &d.geometry.edges {
        Some(e) => std::iter::once((e[0], 0.0))
            .chain(expected.iter().enumerate().map(|(i, &f)| {
                acc += f;
                (e[i + 1], acc)
            }))
            .collect(),
        None => {
            let mut pts = vec![(d.x.0, 0.0)];
            for (&m, &f) in d.geometry.centres.iter().zip(expected) {
                pts.push((m, acc));
                acc += f;
                pts.push((m, acc));
            }
            pts.push((d.x.1, acc));
            pts
        }
    }
}

fn cumulative(area: &Page<'_>, d: &PsdData<'_>) -> PlotResult {
    let mut chart = axes(area, d.x, (0.0, 1.0), &format!("cumulative {} fraction", d.basis))?;
    let achieved = achieved_cumulative(d);
    if !achieved.is_empty() {
        chart
            .draw_series(LineSeries::new(achieved, rgb(ACHIEVED).stroke_width(5)))?
            .label("achieved")
            .legend(swatch(ACHIEVED));
    }
    if d.has_target {
        chart
            .draw_series(LineSeries::new(target_cumulative(d), rgb(TARGET).stroke_width(2)))?
            .label("target")
            .legend(swatch(TARGET));
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    Ok(())
}

/// The chart. `target` None draws the achieved distribution alone (equal bins over
/// its range); `subtitle` goes under the title (e.g. the chi-square).
pub fn psd_chart(
    radii: &[f64],
    dimension: u8,
    target: Option<&TargetBins>,
    title: &str,
    subtitle: &str,
) -> io::Result<Canvas> {
    let own;
    let bins = match target {
        Some(t) if !t.is_empty() => t,
        _ => {
            own = own_bins(radii);
            &own
        }
    };
    let geometry = bin_geometry(bins);
    let x = geometry
        .centres
        .iter()
        .zip(&geometry.widths)
        .map(|(&m, &w)| (m - w, m + w))
        .chain(radii.iter().filter(|r| r.is_finite()).map(|&r| (r, r)))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (lo, hi)| (a.min(lo), b.max(hi)));
    let data = PsdData {
        radii,
        dimension,
        bins,
        has_target: target.is_some_and(|t| !t.is_empty()),
        observed: observed_fractions(bins, radii, dimension),
        geometry,
        x,
        basis: if bins.basis == Basis::Volume { "mass" } else { "number" },
    };
    let mut c = render(PAGE.0, PAGE.1, |page| {
        let (_, body) = page.split_vertically(HEADER);
        let (left, right) = body.split_horizontally(PAGE.0 / 2);
        histogram(&left.margin(0, 0, 20, 0), &data)?;
        cumulative(&right.margin(0, 0, 20, 0), &data)
    })?;
    header(&mut c, title, subtitle);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pictures::packing::pixel_stats;
    use grainpack_core::psd::{Psd, PsdSpec, RadiusDistribution};

    fn uniform(lo: f64, hi: f64) -> Psd {
        Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min: lo, max: hi }, basis: Basis::Number }, 2)
            .unwrap()
    }

    #[test]
    fn observed_fractions_match_the_bins() {
        let psd = uniform(1.0, 2.0);
        let t = psd.target_bins();
        assert_eq!(t.len(), 40);
        // 4 radii: one in the first bin, two in the last (2.0 is clipped into it), one in the middle
        let f = observed_fractions(&t, &[1.0, 1.51, 1.99, 2.0], 2);
        assert_eq!(f[0], 0.25);
        assert_eq!(f[39], 0.5);
        assert_eq!(f[20], 0.25);
        assert!((f.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let d =
            TargetBins { basis: Basis::Volume, layout: BinLayout::Values(vec![1.0, 2.0]), expected: vec![0.5, 0.5] };
        // by mass in 2D: 1 radius of 1 (mass 1) and 1 of 2 (mass 4)
        assert_eq!(observed_fractions(&d, &[1.0, 2.0], 2), vec![0.2, 0.8]);
        // each radius counts for the nearest value, weighted by its own mass
        assert_eq!(observed_fractions(&d, &[1.4, 1.6], 3)[1], 1.6f64.powi(3) / (1.4f64.powi(3) + 1.6f64.powi(3)));
    }

    #[test]
    fn chart_has_both_colours() {
        let psd = uniform(0.06, 0.42);
        let radii: Vec<f64> = (0..1000).map(|k| psd.quantile((k as f64 + 0.5) / 1000.0)).collect();
        let c = psd_chart(&radii, 2, Some(&psd.target_bins()), "size distribution", "chi2 = 0").unwrap();
        let (mut blue, mut red) = (0, 0);
        for y in 0..c.height() {
            for x in 0..c.width() {
                match c.pixel(x, y) {
                    Some(p) if p == ACHIEVED => blue += 1,
                    Some(p) if p == TARGET => red += 1,
                    _ => {}
                }
            }
        }
        assert!(blue > 10_000, "achieved bars: {blue} pixels");
        assert!(red > 1_000, "target lines: {red} pixels");
        assert!(pixel_stats(&c).grey_variance > 100.0);
        // without a target, and with a single radius: still a chart, no panic
        let c = psd_chart(&[0.5; 10], 3, None, "t", "s").unwrap();
        assert!(pixel_stats(&c).inked_fraction > 0.01);
        let c = psd_chart(&[], 2, None, "t", "s").unwrap();
        assert!(c.width() > 0);
    }
}
