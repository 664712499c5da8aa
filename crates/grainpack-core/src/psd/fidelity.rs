//! How well a set of radii follows the target distribution, computed exactly as the
//! independent checker `tools/verify.py` does (same bins, same clipping, same formulas).
//!
//! * Number basis, continuous laws (`uniform`, `lognormal`, `normal`): 40 equal bins on
//!   `[min, max]` (edges as `numpy.linspace(min, max, 41)`), expected fractions = CDF
//!   differences of the spec's truncated law;
//! * `histogram`: its own edges and normalised weights;
//! * `discrete`: each radius counts for the nearest value (the first one on a tie);
//! * `sieve` and `basis = "volume"`: MASS fractions, each radius weighted by `r^d`
//!   (`d` = dimension), against the spec's fractions (sieve: `diff(passing) /
//!   (passing_last - passing_first)` on the edges `diameters / 2`).
//!
//! Radii are clipped into `[e_0, e_last - eps]` before binning with
//! `eps = 1e-9 (e_last - e_0)`; those beyond `eps` outside the range are counted in
//! `outside_range`. A bin holds `e_i <= r < e_{i+1}` (the last one closed).

use serde::Serialize;

use super::math::TruncNormal;
use super::sampler::Psd;
use super::spec::{Basis, RadiusDistribution};
use super::validate::sieve_ascending;

/// Where the target's bins lie.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BinLayout {
    /// Bin edges, strictly increasing radii: bin `i` is `[edges[i], edges[i+1])`, the last
    /// bin closed. One more edge than bins.
    Edges(Vec<f64>),
    /// Discrete radii (in the spec's order): a radius belongs to the nearest one.
    Values(Vec<f64>),
}

/// The target distribution as bins with their expected fractions, as the fidelity
/// measures (and plots) use it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetBins {
    /// What the fractions count: [`Basis::Number`] (particles) or [`Basis::Volume`]
    /// (mass, i.e. `r^d`-weighted). Sieve curves are always by volume.
    pub basis: Basis,
    /// The bins.
    pub layout: BinLayout,
    /// Expected fraction per bin, summing to 1 (`len` = number of bins).
    pub expected: Vec<f64>,
}

impl TargetBins {
    /// Number of bins.
    pub fn len(&self) -> usize {
        self.expected.len()
    }

    /// Whether there is no bin (never for a valid distribution).
    pub fn is_empty(&self) -> bool {
        self.expected.is_empty()
    }
}

/// Fidelity of achieved radii to the target PSD; the fields mirror `verify.py`'s `psd`
/// object (absent ones are `None` and skipped when serialised).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsdFidelity {
    /// Basis of the compared fractions: `number` (counts) or `volume` (mass-weighted;
    /// sieve curves and `basis = "volume"` specs).
    pub basis: Basis,
    /// Number of bins with a positive expected fraction (`k`).
    pub bins: usize,
    /// `sum (f_i - e_i)^2 / e_i` over bins with `e_i > 0`, `f` the observed and `e` the
    /// expected fractions (seed thesis' chi-square on fractions).
    pub chi2: f64,
    /// `chi2 · N / max(k - 1, 1)`: about 1 for pure sampling noise of `N` independent
    /// draws (number basis only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chi2_over_noise: Option<f64>,
    /// `-ln(max(sum sqrt(f_i e_i), 1e-300))` (number basis only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bhattacharyya: Option<f64>,
    /// `KL(f || m)/2 + KL(e || m)/2` with `m = (f + e)/2`, natural log (number basis only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jensen_shannon: Option<f64>,
    /// `KL(f || e) = sum f_i ln(f_i / e_i)` over bins where both are positive (number
    /// basis only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kullback_leibler: Option<f64>,
    /// `max_i |f_i - e_i|` over all bins (volume basis only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_abs_fraction_error: Option<f64>,
    /// Discrete targets: the largest `|r - nearest value|` (as verify's
    /// `max_offset_from_values`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_offset_from_values: Option<f64>,
    /// grainpack's addition, any basis: the Kolmogorov-Smirnov distance between the number
    /// CDF of the radii and the target's, `max |F_n(x) - F(x)|` over the target's
    /// quantiles at `k / 1000` (continuous targets only; `None` for `discrete` and
    /// `constant`). The bins above cannot see a drift inside a bin; this can.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ks_number: Option<f64>,
    /// grainpack's addition: the mean particle measure (`π r²` or `4/3 π r³`) of the radii
    /// over the target's expectation. 1 when the sizes follow the target; a container holds
    /// about `1 / ratio` times the count the target implies.
    pub mean_measure_ratio: f64,
    /// Radii more than `eps = 1e-9 (e_last - e_0)` outside the bin range (they still count,
    /// clipped into the end bins). Discrete targets: radii farther than
    /// `1e-9 · max(values)` from every value.
    pub outside_range: usize,
}

/// `numpy.linspace(lo, hi, n + 1)`, bit for bit: `i · step + lo`, the last edge `hi`.
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let step = (hi - lo) / n as f64;
    let mut e: Vec<f64> = (0..=n).map(|i| i as f64 * step + lo).collect();
    e[n] = hi;
    e
}

/// Bins of the continuous laws.
const CONTINUOUS_BINS: usize = 40;
/// Quantiles at which [`PsdFidelity::ks_number`] compares the CDFs.
const KS_POINTS: usize = 1000;

/// `max_k |F_n(q(k / KS_POINTS)) - k / KS_POINTS|`, `q` the target's inverse CDF.
fn ks_number(psd: &Psd, radii: &[f64]) -> Option<f64> {
    if matches!(psd.spec().distribution, RadiusDistribution::Discrete { .. } | RadiusDistribution::Constant { .. }) {
        return None;
    }
    let mut r = radii.to_vec();
    r.sort_by(f64::total_cmp);
    let n = r.len() as f64;
    let d = (1..KS_POINTS)
        .map(|k| {
            let u = k as f64 / KS_POINTS as f64;
            let x = psd.quantile(u);
            (r.partition_point(|&v| v <= x) as f64 / n - u).abs()
        })
        .fold(0.0, f64::max);
    Some(d)
}

/// Mean particle measure of `radii` over the target's.
fn mean_measure_ratio(psd: &Psd, radii: &[f64]) -> f64 {
    let (k, c) = (i32::from(psd.dimension()), super::sampler::unit_measure(psd.dimension()));
    let mean = radii.iter().map(|r| c * r.powi(k)).sum::<f64>() / radii.len() as f64;
    mean / psd.mean_measure()
}

impl Psd {
    /// The target bins and expected fractions of the ORIGINAL specification, as
    /// [`fidelity`] and `verify.py` use them (see the module documentation). A constant
    /// distribution gives one value with fraction 1.
    pub fn target_bins(&self) -> TargetBins {
        let spec = self.spec();
        let basis = spec.basis;
        let diffs = |c: Vec<f64>| c.windows(2).map(|w| w[1] - w[0]).collect::<Vec<f64>>();
        let normalised = |w: &[f64]| {
            let s: f64 = w.iter().sum();
            w.iter().map(|x| x / s).collect::<Vec<f64>>()
        };
        match &spec.distribution {
            RadiusDistribution::Constant { value } => {
                TargetBins { basis, layout: BinLayout::Values(vec![*value]), expected: vec![1.0] }
            }
            RadiusDistribution::Discrete { values, weights } => {
                TargetBins { basis, layout: BinLayout::Values(values.clone()), expected: normalised(weights) }
            }
            RadiusDistribution::Histogram { edges, weights } => {
                TargetBins { basis, layout: BinLayout::Edges(edges.clone()), expected: normalised(weights) }
            }
            RadiusDistribution::Sieve { diameters, passing } => {
                let (edges, p) = sieve_ascending(diameters, passing);
                let span = p[p.len() - 1] - p[0];
                let expected = p.windows(2).map(|w| (w[1] - w[0]) / span).collect();
                TargetBins { basis: Basis::Volume, layout: BinLayout::Edges(edges), expected }
            }
            RadiusDistribution::Uniform { min, max } => {
                let e = linspace(*min, *max, CONTINUOUS_BINS);
                let c = e.iter().map(|x| (x - min) / (max - min)).collect();
                TargetBins { basis, expected: diffs(c), layout: BinLayout::Edges(e) }
            }
            RadiusDistribution::LogNormal { mu, sigma, min, max } => {
                let e = linspace(*min, *max, CONTINUOUS_BINS);
                let law = TruncNormal::new(*mu, *sigma, min.ln(), max.ln());
                let c = e.iter().map(|x| law.cdf(x.ln())).collect();
                TargetBins { basis, expected: diffs(c), layout: BinLayout::Edges(e) }
            }
            RadiusDistribution::Normal { mean, std, min, max } => {
                let e = linspace(*min, *max, CONTINUOUS_BINS);
                let law = TruncNormal::new(*mean, *std, *min, *max);
                let c = e.iter().map(|&x| law.cdf(x)).collect();
                TargetBins { basis, expected: diffs(c), layout: BinLayout::Edges(e) }
            }
        }
    }
}

/// Compare achieved `radii` with the target of `psd` (see the module documentation for
/// the bins).
///
/// Returns `None` for a `constant` specification (nothing to compare, as `verify.py`)
/// and for an empty `radii`. Number-basis targets fill every field but
/// `max_abs_fraction_error`; volume-basis targets (sieve, `basis = "volume"`) fill
/// `chi2`, `max_abs_fraction_error` and `outside_range` only, like verify's
/// `mass_fidelity`. (For a volume-basis `discrete` spec verify reports nothing; here the
/// mass fractions per nearest value are compared.)
///
/// ```
/// use grainpack_core::psd::{fidelity, Basis, Psd, PsdSpec, RadiusDistribution};
/// let spec = PsdSpec {
///     distribution: RadiusDistribution::Histogram { edges: vec![1.0, 2.0, 3.0], weights: vec![1.0, 3.0] },
///     basis: Basis::Number,
/// };
/// let psd = Psd::new(spec, 2).unwrap();
/// // 1 of 4 radii in [1, 2), 3 in [2, 3]: a perfect match
/// let f = fidelity(&psd, &[1.5, 2.0, 2.5, 3.0]).unwrap();
/// assert_eq!(f.bins, 2);
/// assert!(f.chi2.abs() < 1e-15 && f.outside_range == 0);
/// ```
pub fn fidelity(psd: &Psd, radii: &[f64]) -> Option<PsdFidelity> {
    if matches!(psd.spec().distribution, RadiusDistribution::Constant { .. }) || radii.is_empty() {
        return None;
    }
    let target = psd.target_bins();
    let volume = target.basis == Basis::Volume;
    let dim = i32::from(psd.dimension());
    let weight = |r: f64| if volume { r.powi(dim) } else { 1.0 };
    let nb = target.len();
    let mut obs = vec![0.0; nb];
    let mut outside = 0usize;
    let mut max_offset = None;
    match &target.layout {
        BinLayout::Edges(e) => {
            let (lo, hi) = (e[0], e[nb]);
            let eps = 1e-9 * (hi - lo);
            for &r in radii {
                if r < lo - eps || r > hi + eps {
                    outside += 1;
                }
                let x = r.max(lo).min(hi - eps);
                let i = (e.partition_point(|&edge| edge <= x).max(1) - 1).min(nb - 1);
                obs[i] += weight(r);
            }
        }
        BinLayout::Values(v) => {
            let tol = 1e-9 * v.iter().copied().fold(0.0, f64::max);
            let mut worst: f64 = 0.0;
            for &r in radii {
                let mut best = 0;
                let mut best_d = f64::INFINITY;
                for (j, &vj) in v.iter().enumerate() {
                    let d = (r - vj).abs();
                    if d < best_d {
                        best_d = d;
                        best = j;
                    }
                }
                worst = worst.max(best_d);
                if best_d > tol {
                    outside += 1;
                }
                obs[best] += weight(r);
            }
            max_offset = Some(worst);
        }
    }
    let total: f64 = obs.iter().sum();
    let f: Vec<f64> = obs.iter().map(|o| o / total).collect();
    let e = &target.expected;
    let keep: Vec<usize> = (0..nb).filter(|&i| e[i] > 0.0).collect();
    let chi2: f64 = keep.iter().map(|&i| (f[i] - e[i]).powi(2) / e[i]).sum();
    let k = keep.len();
    if volume {
        let max_abs = (0..nb).map(|i| (f[i] - e[i]).abs()).fold(0.0, f64::max);
        return Some(PsdFidelity {
            basis: Basis::Volume,
            bins: k,
            chi2,
            chi2_over_noise: None,
            bhattacharyya: None,
            jensen_shannon: None,
            kullback_leibler: None,
            max_abs_fraction_error: Some(max_abs),
            max_offset_from_values: max_offset,
            ks_number: ks_number(psd, radii),
            mean_measure_ratio: mean_measure_ratio(psd, radii),
            outside_range: outside,
        });
    }
    let n = total;
    let kl = |a: &[f64], b: &[f64]| -> f64 {
        a.iter().zip(b).filter(|(x, y)| **x > 0.0 && **y > 0.0).map(|(x, y)| x * (x / y).ln()).sum()
    };
    let m: Vec<f64> = f.iter().zip(e).map(|(a, b)| 0.5 * (a + b)).collect();
    let bc: f64 = f.iter().zip(e).map(|(a, b)| (a * b).sqrt()).sum();
    Some(PsdFidelity {
        basis: Basis::Number,
        bins: k,
        chi2,
        chi2_over_noise: Some(chi2 * n / (k.saturating_sub(1).max(1)) as f64),
        bhattacharyya: Some(-(bc.max(1e-300)).ln()),
        jensen_shannon: Some(0.5 * kl(&f, &m) + 0.5 * kl(e, &m)),
        kullback_leibler: Some(kl(&f, e)),
        max_abs_fraction_error: None,
        max_offset_from_values: max_offset,
        ks_number: ks_number(psd, radii),
        mean_measure_ratio: mean_measure_ratio(psd, radii),
        outside_range: outside,
    })
}
