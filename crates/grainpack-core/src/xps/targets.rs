//! Target radii for the prototypes (Algorithm 3 line 5), drawn from the distribution with
//! the bins re-weighted by what the packing still lacks.
//!
//! Prototypes with small targets converge more often than large ones (small holes are
//! everywhere, large ones rare), so plain draws from `f(r)` make the inserted sizes drift
//! towards the small end. Like the reference implementation, which keeps a "current" bin
//! distribution apart from the predefined one, grainpack draws the bin of each target with
//! weight `max(0, e_b (N + M) - c_b)`: `e_b` the bin's expected number fraction, `c_b` the
//! spheres it holds, `N` their total and `M` the insertions expected next round. Within a
//! bin the radius follows `f(r)` exactly (inverse CDF on the bin's slice of `[0, 1]`). When
//! every bin has its share (or for volume-basis distributions) the draw is plain `f(r)`.

use crate::psd::{Basis, BinLayout, Psd};
use crate::Rng;
use rand::Rng as _;

/// Largest factor by which a bin's weight is raised (or lowered).
pub const CORRECTION_LIMIT: f64 = 20.0;

/// Bin-deficit weighted sampler.
pub struct TargetSampler<'a> {
    psd: &'a Psd,
    /// Cumulative expected number fraction at each bin's start (and 1 at the end).
    cum: Vec<f64>,
    expected: Vec<f64>,
    layout: BinLayout,
    weights: Vec<f64>,
    counts: Vec<u64>,
    adaptive: bool,
}

impl<'a> TargetSampler<'a> {
    /// A sampler over `psd`; `adaptive = false` always draws plain `f(r)`.
    pub fn new(psd: &'a Psd, adaptive: bool) -> Self {
        let tb = psd.target_bins();
        let adaptive = adaptive && tb.basis == Basis::Number && tb.len() > 1;
        let mut cum = vec![0.0];
        for e in &tb.expected {
            cum.push(cum.last().copied().unwrap_or(0.0) + e);
        }
        let nb = tb.len();
        TargetSampler {
            psd,
            cum,
            expected: tb.expected.clone(),
            layout: tb.layout,
            weights: tb.expected,
            counts: vec![0; nb],
            adaptive,
        }
    }

    /// Per-bin insertion quotas for a round that would bring the packing to `total`
    /// spheres: `ceil(e_b total) - c_b` (`None` when the sampler is not adaptive).
    pub fn quotas(&self, total: u64) -> Option<Vec<i64>> {
        self.adaptive.then(|| {
            self.expected.iter().zip(&self.counts).map(|(e, &c)| (e * total as f64).ceil() as i64 - c as i64).collect()
        })
    }

    /// Spheres inserted so far.
    pub fn count(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The bin of radius `r`.
    pub fn bin_of(&self, r: f64) -> usize {
        match &self.layout {
            BinLayout::Edges(e) => {
                let nb = e.len() - 1;
                e.partition_point(|&x| x <= r).clamp(1, nb) - 1
            }
            BinLayout::Values(v) => {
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
