//! Target radii for the prototypes (Algorithm 3 line 5), drawn from the distribution with
//! the bins re-weighted by what the packing still lacks.
//!
//! Prototypes with small targets converge more often than large ones (small holes are
//! everywhere, large ones rare), and the insertion filter takes the largest candidates
//! first, so plain draws from `f(r)` make the inserted sizes drift. Like the reference
//! implementation, which keeps a "current" bin distribution apart from the predefined one,
//! grainpack draws the bin of each target with weight `max(0, e_b (N + M) - c_b)`: `e_b`
//! the bin's expected number fraction, `c_b` the spheres it holds, `N` their total and `M`
//! the insertions expected next round. Within a bin the radius follows `f(r)` exactly
//! (inverse CDF on the bin's slice of `[0, 1]`).
//!
//! The bins are finer than the scenario's: each of its bins is split into slices of equal
//! number probability, [`FINE_BINS`] in all at least. With only the scenario's bins the
//! drift happens inside them: the spheres crowd one end of each bin, the mean sphere volume
//! drifts from the target's and a container holds fewer spheres than the distribution
//! implies while the coarse BHD stays small (docs/xps-tuning.md). The fine bins hold the
//! whole curve (their counts are what the removals at jamming balance too), for number and
//! volume bases alike: the bins count spheres by number, as [`Psd::quantile`] draws them.

use crate::psd::{Basis, BinLayout, Psd};
use crate::Rng;
use rand::Rng as _;

/// Largest factor by which a bin's weight is raised (or lowered).
pub const CORRECTION_LIMIT: f64 = 20.0;
/// Fewest bins of a continuous target: each scenario bin is split into
/// `ceil(FINE_BINS / bins)` slices of equal number probability (distribution A's three
/// bins into 16 each; the 40 bins of a `uniform` law stay as they are).
pub const FINE_BINS: usize = 48;
/// Bisection steps of [`number_cdf`] (to the last bit of `[0, 1]`).
const CDF_BISECTIONS: u32 = 60;

/// The number-CDF of `psd` at radius `x`, `inf { u : quantile(u) >= x }`, by bisection on
/// the inverse CDF (the only form every distribution has; exact to 1e-18 here).
pub fn number_cdf(psd: &Psd, x: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..CDF_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if psd.quantile(mid) < x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// Where the sampler's bins lie: ascending radius edges (one more than bins), or the
/// discrete values of the spec (a radius belongs to the nearest).
enum Layout {
    Edges(Vec<f64>),
    Values(Vec<f64>),
}

/// Bin-deficit weighted sampler.
pub struct TargetSampler<'a> {
    psd: &'a Psd,
    /// Cumulative expected number fraction at each bin's start (and 1 at the end).
    cum: Vec<f64>,
    expected: Vec<f64>,
    layout: Layout,
    weights: Vec<f64>,
    counts: Vec<u64>,
    adaptive: bool,
}

impl<'a> TargetSampler<'a> {
    /// A sampler over `psd`; `adaptive = false` always draws plain `f(r)`.
    pub fn new(psd: &'a Psd, adaptive: bool) -> Self {
        let tb = psd.target_bins();
        let (layout, cum, adaptive) = match tb.layout {
            BinLayout::Values(v) => {
                // discrete sizes: the spec's values, re-weighted only by number
                let mut cum = vec![0.0];
                for e in &tb.expected {
                    cum.push(cum.last().copied().unwrap_or(0.0) + e);
                }
                let ok = adaptive && tb.basis == Basis::Number && v.len() > 1;
                (Layout::Values(v), cum, ok)
            }
            BinLayout::Edges(e) => {
                let nb = e.len() - 1;
                let per = FINE_BINS.div_ceil(nb).max(1);
                let u_at: Vec<f64> = (0..=nb)
                    .map(|i| match i {
                        0 => 0.0,
                        i if i == nb => 1.0,
                        i => number_cdf(psd, e[i]),
                    })
                    .collect();
                let mut edges = vec![e[0]];
                let mut cum = vec![0.0];
                for b in 0..nb {
                    let (a, c) = (u_at[b], u_at[b + 1]);
                    // a bin without weight stays whole (nothing is drawn there)
                    let k = if c > a { per } else { 1 };
                    for s in 1..=k {
                        let u = if s == k { c } else { a + (c - a) * s as f64 / k as f64 };
                        edges.push(if s == k { e[b + 1] } else { psd.quantile(u) });
                        cum.push(u);
                    }
                }
                let ok = adaptive && edges.len() > 2;
                (Layout::Edges(edges), cum, ok)
            }
        };
        let expected: Vec<f64> = cum.windows(2).map(|w| (w[1] - w[0]).max(0.0)).collect();
        let nb = expected.len();
        TargetSampler { psd, cum, weights: expected.clone(), expected, layout, counts: vec![0; nb], adaptive }
    }

    /// Number of bins (the fine ones).
    pub fn bins(&self) -> usize {
        self.expected.len()
    }

    /// Per-bin insertion quotas for a round that would bring the packing to `total`
    /// spheres: `ceil(e_b total) - c_b` (`None` when the sampler is not adaptive).
    pub fn quotas(&self, total: u64) -> Option<Vec<i64>> {
        self.adaptive.then(|| {
            self.expected.iter().zip(&self.counts).map(|(e, &c)| (e * total as f64).ceil() as i64 - c as i64).collect()
        })
    }

    /// Spheres counted so far.
    pub fn count(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// Spheres counted per bin, and each bin's expected number fraction.
    pub fn counts(&self) -> (&[u64], &[f64]) {
        (&self.counts, &self.expected)
    }

    /// The bin of radius `r`.
    pub fn bin_of(&self, r: f64) -> usize {
        match &self.layout {
            Layout::Edges(e) => {
                let nb = e.len() - 1;
                e.partition_point(|&x| x <= r).clamp(1, nb) - 1
            }
            Layout::Values(v) => {
                let mut best = 0;
                for (i, x) in v.iter().enumerate() {
                    if (x - r).abs() < (v[best] - r).abs() {
                        best = i;
                    }
                }
                best
            }
        }
    }

    /// Count inserted radii and re-weight the bins for the next round.
    pub fn record(&mut self, inserted: &[f64]) {
        for &r in inserted {
            let b = self.bin_of(r);
            self.counts[b] += 1;
        }
        if !self.adaptive {
            return;
        }
        let n: u64 = self.counts.iter().sum();
        if n == 0 {
            return;
        }
        self.weights = self
            .expected
            .iter()
            .zip(&self.counts)
            .map(|(e, &c)| {
                let ratio = e * n as f64 / (c as f64).max(0.5);
                e * (ratio * ratio).clamp(1.0 / CORRECTION_LIMIT, CORRECTION_LIMIT)
            })
            .collect();
    }

    /// Count the spheres `radii` afresh (after spheres were removed) and re-weight.
    pub fn recount(&mut self, radii: &[f64]) {
        self.counts.iter_mut().for_each(|c| *c = 0);
        self.record(radii);
    }

    /// Draw one target radius (two uniforms).
    pub fn sample(&self, rng: &mut Rng) -> f64 {
        let u1: f64 = rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        if !self.adaptive {
            return self.psd.quantile(u1);
        }
        let total: f64 = self.weights.iter().sum();
        let mut acc = 0.0;
        let mut b = self.weights.len() - 1;
        for (i, w) in self.weights.iter().enumerate() {
            acc += w / total;
            if u1 < acc {
                b = i;
                break;
            }
        }
        let (lo, hi) = (self.cum[b], self.cum[b + 1]);
        // stay strictly inside the bin's slice so that the quantile lands in the bin
        let u = lo + (hi - lo) * (1e-12 + (1.0 - 2e-12) * u2);
        self.psd.quantile(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::psd::{PsdSpec, RadiusDistribution};

    fn psd_a() -> Psd {
        let spec = PsdSpec {
            distribution: RadiusDistribution::Histogram {
                edges: vec![0.003, 0.006, 0.010, 0.015],
                weights: vec![0.90, 0.09, 0.01],
            },
            basis: Basis::Number,
        };
        Psd::new(spec, 3).unwrap()
    }

    #[test]
    fn number_cdf_inverts_the_quantile() {
        let psd = psd_a();
        assert!((number_cdf(&psd, 0.006) - 0.90).abs() < 1e-12);
        assert!((number_cdf(&psd, 0.010) - 0.99).abs() < 1e-12);
        // uniform inside the first bin
        assert!((number_cdf(&psd, 0.0045) - 0.45).abs() < 1e-12);
    }

    #[test]
    fn scenario_bins_split_into_equal_number_slices() {
        let psd = psd_a();
        let t = TargetSampler::new(&psd, true);
        assert_eq!(t.bins(), 48);
        let (_, e) = t.counts();
        assert!((e[0] - 0.90 / 16.0).abs() < 1e-12 && (e[47] - 0.01 / 16.0).abs() < 1e-12);
        // a slice of the first bin is 3e-3 / 16 wide in radius; the scenario edges stay edges
        assert_eq!(t.bin_of(0.003 + 0.5 * 3e-3 / 16.0), 0);
        assert_eq!(t.bin_of(0.0059999), 15);
        assert_eq!(t.bin_of(0.006), 16);
        assert_eq!(t.bin_of(0.015), 47);
    }

    #[test]
    fn deficit_weights_pull_draws_into_the_empty_slices() {
        let psd = psd_a();
        let mut t = TargetSampler::new(&psd, true);
        // the top half of the first bin is full, its lower half empty
        let full: Vec<f64> = (0..900).map(|i| 0.0045 + 1.5e-3 * (i as f64 + 0.5) / 900.0).collect();
        t.record(&full);
        let mut rng = crate::rng_from_seed(3);
        let low = (0..10_000).filter(|_| t.sample(&mut rng) < 0.0045).count();
        // plain draws would put 45% there
        assert!(low > 8_000, "{low}");
    }
}
