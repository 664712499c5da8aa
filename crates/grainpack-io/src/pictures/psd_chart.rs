//! The achieved particle size distribution over the target: a histogram (fraction per
//! bin, achieved as bars, target as a red step line) and the cumulative curves, side by
//! side. Bins, basis and weighting are those of the fidelity measures
//! ([`grainpack_core::psd::Psd::target_bins`]): by number, or by mass (`r^d`) for sieve
//! curves and `basis = "volume"`.

use super::canvas::{Align, Canvas};
use super::chart::{Axes, TITLE_SCALE};
use super::colour::{ACHIEVED, INK, TARGET};
use grainpack_core::psd::{Basis, BinLayout, TargetBins};
use std::io;

/// Bins of the histogram when there is no target to take them from.
const FALLBACK_BINS: usize = 40;
/// Width and height of one panel, pixels.
const PANEL: (f32, f32) = (760.0, 520.0);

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
    let has_target = target.is_some_and(|t| !t.is_empty());
    let obs = observed_fractions(bins, radii, dimension);
    let basis = if bins.basis == Basis::Volume { "mass" } else { "number" };
    let (left_margin, top) = (130.0f32, 110.0f32);
    let left2 = left_margin * 2.0 + PANEL.0 + 40.0;
    let mut c = Canvas::new((left2 + PANEL.0 + 40.0) as u32, (top + PANEL.1 + 90.0) as u32)?;
    c.text(24.0, 18.0, title, TITLE_SCALE, INK, Align::Left);
    c.text(24.0, 54.0, subtitle, 2, INK, Align::Left);

    // positions of bins on the radius axis
    let (centres, widths, edges): (Vec<f64>, Vec<f64>, Option<&Vec<f64>>) = match &bins.layout {
        BinLayout::Edges(e) => {
            (e.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect(), e.windows(2).map(|w| w[1] - w[0]).collect(), Some(e))
        }
        BinLayout::Values(v) => {
            let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let w = if hi > lo { (hi - lo) / (4.0 * v.len() as f64) } else { lo.abs().max(1e-12) * 0.1 };
            (v.clone(), vec![w; v.len()], None)
        }
    };
    // the radius axis spans the bins and every achieved radius (radii outside the
    // target's range count in its end bins, as in the fidelity measures, but the
    // cumulative curve shows where they lie)
    let xr = centres
        .iter()
        .zip(&widths)
        .map(|(&m, &w)| (m - w, m + w))
        .chain(radii.iter().filter(|r| r.is_finite()).map(|&r| (r, r)))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (lo, hi)| (a.min(lo), b.max(hi)));
    // headroom above the tallest bar for the legend
    let ymax = obs.iter().chain(bins.expected.iter()).copied().fold(0.0, f64::max) * 1.3;

    // histogram
    let h = Axes::new((left_margin, top, PANEL.0, PANEL.1), xr, (0.0, ymax.max(1e-12)));
    h.draw_frame(&mut c, "radius", &format!("{basis} fraction per bin"));
    for ((&m, &w), &f) in centres.iter().zip(&widths).zip(&obs) {
        let (x0, y0) = h.map(m - 0.45 * w, f);
        let (x1, y1) = h.map(m + 0.45 * w, 0.0);
        c.fill_rect(x0, y0, x1 - x0, y1 - y0, ACHIEVED);
    }
    if has_target {
        match edges {
            Some(e) => {
                let mut pts = vec![h.map(e[0], 0.0)];
                for (i, &f) in bins.expected.iter().enumerate() {
                    pts.push(h.map(e[i], f));
                    pts.push(h.map(e[i + 1], f));
                }
                pts.push(h.map(e[e.len() - 1], 0.0));
                c.polyline(&pts, TARGET, 3.0, false);
            }
            None => {
                for (&m, &f) in centres.iter().zip(&bins.expected) {
                    let (x, y) = h.map(m, f);
                    c.fill_rect(x - 7.0, y - 7.0, 14.0, 14.0, TARGET);
                }
            }
        }
        h.legend(&mut c, &[(ACHIEVED, "achieved"), (TARGET, "target")]);
    } else {
        h.legend(&mut c, &[(ACHIEVED, "achieved (no target known)")]);
    }

    // cumulative
    let cu = Axes::new((left2, top, PANEL.0, PANEL.1), xr, (0.0, 1.0));
    cu.draw_frame(&mut c, "radius", &format!("cumulative {basis} fraction"));
    let volume = bins.basis == Basis::Volume;
    let mut sorted: Vec<f64> = radii.iter().copied().filter(|r| r.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let weight = |r: f64| if volume { r.powi(i32::from(dimension)) } else { 1.0 };
    let total: f64 = sorted.iter().map(|&r| weight(r)).sum();
    if total > 0.0 {
        // an empirical curve with at most ~2000 vertices
        let stride = (sorted.len() / 2000).max(1);
        let mut acc = 0.0;
        let mut pts = vec![cu.map(xr.0, 0.0)];
        for (k, &r) in sorted.iter().enumerate() {
            acc += weight(r);
            if k % stride == 0 || k + 1 == sorted.len() {
                pts.push(cu.map(r, acc / total));
            }
        }
        pts.push(cu.map(xr.1, 1.0));
        c.polyline(&pts, ACHIEVED, 5.0, false);
    }
    if has_target {
        let mut acc = 0.0;
        let pts: Vec<(f32, f32)> = match edges {
            Some(e) => {
                let mut pts = vec![cu.map(e[0], 0.0)];
                for (i, &f) in bins.expected.iter().enumerate() {
                    acc += f;
                    pts.push(cu.map(e[i + 1], acc));
                }
                pts
            }
            None => {
                let mut pts = vec![cu.map(xr.0, 0.0)];
                for (&m, &f) in centres.iter().zip(&bins.expected) {
                    pts.push(cu.map(m, acc));
                    acc += f;
                    pts.push(cu.map(m, acc));
                }
                pts.push(cu.map(xr.1, acc));
                pts
            }
        };
        c.polyline(&pts, TARGET, 2.0, false);
        cu.legend_at(&mut c, &[(ACHIEVED, "achieved"), (TARGET, "target")], true);
    }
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
