//! The validated size distribution [`Psd`] and its inverse-CDF samplers.
//!
//! Every distribution is turned into a NUMBER distribution (fractions by count of
//! particles), because a packer draws particles one at a time:
//!
//! * `basis = "volume"` weights describe mass, i.e. the `r^d`-weighted distribution
//!   (`d` = dimension); the number density is `∝ mass density · r^-d`;
//! * a sieve curve gives mass fractions per sieve interval, spread uniformly in `ln d`
//!   within the interval (a straight segment on the semi-log gradation chart), so the mass
//!   density in `r` is `∝ 1/r` and the number density `∝ r^-(1+d)`.
//!
//! Within a bin, a density `∝ r^-q` has the exact inverse CDF
//! `x = a · (1 + t((b/a)^(1-q) - 1))^(1/(1-q))` (`x = a (b/a)^t` for `q = 1`).

use super::math::{gauss_legendre5, int_pow, inv_pow, normal_mass, truncated_std_normal_moments, TruncNormal};
use super::spec::{Basis, PsdSpec, RadiusDistribution};
use super::validate::{sieve_ascending, validate};
use crate::error::CoreError;

/// Cells of the tabulated CDF of the volume-basis normal.
const TABLE_CELLS: usize = 4096;
/// The tabulated law ignores the Gaussian beyond this many standard deviations (its
/// density there is below `e^-800`, zero in double precision).
const TABLE_SIGMAS: f64 = 40.0;

/// A validated particle size distribution that draws radii by inverse CDF.
///
/// Built from a [`PsdSpec`] by [`Psd::new`]; the generator is always passed in, and each
/// [`Psd::sample`] consumes exactly one `f64` from it, so a seed fixes the whole radius
/// stream.
///
/// ```
/// use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
///
/// // bidisperse, half of the MASS in each size, disks (2D)
/// let spec = PsdSpec {
///     distribution: RadiusDistribution::Discrete { values: vec![1.0, 2.0], weights: vec![1.0, 1.0] },
///     basis: Basis::Volume,
/// };
/// let psd = Psd::new(spec, 2).unwrap();
/// let mut rng = grainpack_core::rng_from_seed(7);
/// let n = 100_000;
/// let small = (0..n).filter(|_| psd.sample(&mut rng) == 1.0).count();
/// // equal mass means four small disks for each large one: 80 % by number
/// assert!((small as f64 / n as f64 - 0.8).abs() < 0.01);
/// // the mean particle area is 0.8 π + 0.2 · 4π
/// assert!((psd.mean_measure() - 1.6 * std::f64::consts::PI).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    spec: PsdSpec,
    dimension: u8,
    r_min: f64,
    r_max: f64,
    sampler: Sampler,
    mean_measure: f64,
}

/// The number-distribution sampler a spec compiles to.
#[derive(Debug, Clone, PartialEq)]
enum Sampler {
    Constant(f64),
    /// Ascending values with the cumulative number fractions (`cum[last] = 1`).
    Discrete {
        values: Vec<f64>,
        cum: Vec<f64>,
    },
    /// Bins `[edges[i], edges[i+1]]` with density `∝ r^-power` inside; `cum` has one entry
    /// per edge, from 0 to 1.
    Bins {
        edges: Vec<f64>,
        cum: Vec<f64>,
        power: f64,
    },
    /// A truncated normal in `r` (`log = false`) or in `ln r` (`log = true`).
    Truncated {
        law: TruncNormal,
        log: bool,
    },
    /// Number density `∝ N(mean, std) · r^-dim` on `[lo, hi]`, tabulated.
    Table(Table),
}

/// Tabulated CDF of the density `exp(-(r - mean)^2 / (2 std^2) - dim ln r - shift)` on
/// equal cells of `[lo, hi]`, with exact within-cell inversion by safeguarded Newton.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    lo: f64,
    hi: f64,
    h: f64,
    mean: f64,
    std: f64,
    dim: f64,
    shift: f64,
    /// Unnormalised cumulative mass at each node (`TABLE_CELLS + 1` entries).
    cum: Vec<f64>,
}

impl Table {
    fn new(mean: f64, std: f64, dim: f64, lo: f64, hi: f64) -> Option<Table> {
        let lo = lo.max(mean - TABLE_SIGMAS * std);
        let hi = hi.min(mean + TABLE_SIGMAS * std);
        if lo >= hi {
            return None;
        }
        let h = (hi - lo) / TABLE_CELLS as f64;
        let mut t = Table { lo, hi, h, mean, std, dim, shift: 0.0, cum: Vec::new() };
        t.shift = (0..=TABLE_CELLS).map(|j| t.log_density(t.node(j))).fold(f64::NEG_INFINITY, f64::max);
        let mut cum = Vec::with_capacity(TABLE_CELLS + 1);
        let mut s = 0.0;
        cum.push(0.0);
        for j in 0..TABLE_CELLS {
            s += t.integral(t.node(j), t.node(j + 1));
            cum.push(s);
        }
        t.cum = cum;
        (s > 0.0 && s.is_finite()).then_some(t)
    }

    fn node(&self, j: usize) -> f64 {
        if j == TABLE_CELLS {
            self.hi
        } else {
            self.lo + j as f64 * self.h
        }
    }

    fn log_density(&self, r: f64) -> f64 {
        let z = (r - self.mean) / self.std;
        -0.5 * z * z - self.dim * r.ln()
    }

    fn density(&self, r: f64) -> f64 {
        (self.log_density(r) - self.shift).exp()
    }

    fn integral(&self, a: f64, b: f64) -> f64 {
        gauss_legendre5(a, b, |r| self.density(r))
    }

    fn total(&self) -> f64 {
        self.cum[TABLE_CELLS]
    }

    fn quantile(&self, u: f64) -> f64 {
        let target = u * self.total();
        let j = self.cum.partition_point(|&c| c <= target).clamp(1, TABLE_CELLS) - 1;
        let (a, b) = (self.node(j), self.node(j + 1));
        let need = (target - self.cum[j]).max(0.0);
        let cell = self.cum[j + 1] - self.cum[j];
        if cell <= 0.0 {
            return a;
        }
        // safeguarded Newton on G(x) = int_a^x f - need, bracketed in [lo_b, hi_b]
        let (mut lo_b, mut hi_b) = (a, b);
        let mut x = a + (b - a) * (need / cell).clamp(0.0, 1.0);
        for _ in 0..30 {
            let g = self.integral(a, x) - need;
            if g.abs() <= 1e-14 * cell {
                break;
            }
            if g > 0.0 {
                hi_b = x;
            } else {
                lo_b = x;
            }
            let f = self.density(x);
            let newton = x - g / f;
            x = if f > 0.0 && newton > lo_b && newton < hi_b { newton } else { 0.5 * (lo_b + hi_b) };
            if hi_b - lo_b <= 4.0 * f64::EPSILON * hi_b.abs() {
                break;
            }
        }
        x
    }

    /// `E[r^k]` under the tabulated law.
    fn moment(&self, k: i32) -> f64 {
        let mut s = 0.0;
        for j in 0..TABLE_CELLS {
            s += gauss_legendre5(self.node(j), self.node(j + 1), |r| self.density(r) * r.powi(k));
        }
        s / self.total()
    }
}

/// Measure of a particle of radius 1: π (disk) or 4π/3 (sphere).
pub(crate) fn unit_measure(dimension: u8) -> f64 {
    if dimension == 2 {
        std::f64::consts::PI
    } else {
        4.0 / 3.0 * std::f64::consts::PI
    }
}

/// Normalised running sums, the last forced to exactly 1.
fn cumulative(w: &[f64]) -> Vec<f64> {
    let total: f64 = w.iter().sum();
    let mut s = 0.0;
    let mut c: Vec<f64> = w
        .iter()
        .map(|x| {
            s += x;
            s / total
        })
        .collect();
    if let Some(last) = c.last_mut() {
        *last = 1.0;
    }
    c
}

impl Psd {
    /// Validate `spec` for packings of the given `dimension` (2 for disks, 3 for spheres)
    /// and compile it to a number-distribution sampler.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] whose key is the scenario key at fault
    /// (`radii.min`, `radii.max`, `radii.value`, `radii.mu`, `radii.sigma`, `radii.mean`,
    /// `radii.std`, `radii.values`, `radii.weights`, `radii.edges`, `radii.diameters`,
    /// `radii.passing`, or `dimension`), with the value and what is allowed: numbers must be
    /// finite, radii `> 0`, `min < max`, `sigma`/`std > 0`, weights `>= 0` and not all zero,
    /// `len(edges) = len(weights) + 1`, `len(values) = len(weights)`,
    /// `len(passing) = len(diameters)`, histogram edges strictly increasing, sieve diameters
    /// strictly monotone (either direction), passing within `[0, 100]`, non-decreasing
    /// with the diameter and not constant. A truncated (log)normal whose interval holds
    /// less than `1e-12` of the untruncated probability is rejected.
    ///
    /// `basis` is ignored for `constant` (irrelevant) and `sieve` (always by mass).
    pub fn new(spec: PsdSpec, dimension: u8) -> Result<Psd, CoreError> {
        validate(&spec, dimension)?;
        let d = f64::from(dimension);
        let volume = spec.basis == Basis::Volume;
        let sampler = match &spec.distribution {
            RadiusDistribution::Constant { value } => Sampler::Constant(*value),
            RadiusDistribution::Uniform { min, max } => {
                Sampler::Bins { edges: vec![*min, *max], cum: vec![0.0, 1.0], power: if volume { d } else { 0.0 } }
            }
            RadiusDistribution::LogNormal { mu, sigma, min, max } => {
                // mass lognormal(mu, sigma) <=> number lognormal(mu - d sigma^2, sigma)
                let mu_n = if volume { mu - d * sigma * sigma } else { *mu };
                let law = TruncNormal::new(mu_n, *sigma, min.ln(), max.ln());
                if law.mass().is_nan() || law.mass() <= 1e-300 {
                    return Err(CoreError::param(
                        "radii.sigma",
                        format!(
                            "with basis = volume the number distribution ln r ~ N(mu - {dimension} sigma^2 = {mu_n}, \
                             sigma = {sigma}) has probability {:.3e} on [{min}, {max}]; use a smaller sigma or \
                             a wider [min, max]",
                            law.mass()
                        ),
                    ));
                }
                Sampler::Truncated { law, log: true }
            }
            RadiusDistribution::Normal { mean, std, min, max } => {
                if volume {
                    let t = Table::new(*mean, *std, d, *min, *max).ok_or_else(|| {
                        CoreError::param(
                            "radii.std",
                            format!(
                                "with basis = volume the number density N({mean}, {std}) r^-{dimension} cannot be \
                                 tabulated on [{min}, {max}]"
                            ),
                        )
                    })?;
                    Sampler::Table(t)
                } else {
                    Sampler::Truncated { law: TruncNormal::new(*mean, *std, *min, *max), log: false }
                }
            }
            RadiusDistribution::Discrete { values, weights } => {
                let r_ref = values.iter().copied().fold(0.0, f64::max);
                let mut vw: Vec<(f64, f64)> = values
                    .iter()
                    .zip(weights)
                    .map(|(&v, &w)| (v, if volume { w * (r_ref / v).powf(d) } else { w }))
                    .collect();
                vw.sort_by(|a, b| a.0.total_cmp(&b.0));
                let w: Vec<f64> = vw.iter().map(|p| p.1).collect();
                number_weights_ok(&w)?;
                Sampler::Discrete { values: vw.iter().map(|p| p.0).collect(), cum: cumulative(&w) }
            }
            RadiusDistribution::Histogram { edges, weights } => {
                let r_ref = edges[edges.len() - 1];
                let w: Vec<f64> = if volume {
                    // mass W_i spread uniformly on the bin: number ∝ W_i / (b - a) · int r^-d
                    (0..weights.len())
                        .map(|i| {
                            let (a, b) = (edges[i] / r_ref, edges[i + 1] / r_ref);
                            weights[i] * int_pow(a, b, d) / (b - a)
                        })
                        .collect()
                } else {
                    weights.clone()
                };
                number_weights_ok(&w)?;
                let mut cum = vec![0.0];
                cum.extend(cumulative(&w));
                Sampler::Bins { edges: edges.clone(), cum, power: if volume { d } else { 0.0 } }
            }
            RadiusDistribution::Sieve { diameters, passing } => {
                let (edges, p) = sieve_ascending(diameters, passing);
                let r_ref = edges[edges.len() - 1];
                let span = p[p.len() - 1] - p[0];
                // mass M_i uniform in ln r on the bin: number ∝ M_i / ln(b/a) · int r^-(1+d)
                let w: Vec<f64> = (0..edges.len() - 1)
                    .map(|i| {
                        let m = (p[i + 1] - p[i]) / span;
                        let (a, b) = (edges[i] / r_ref, edges[i + 1] / r_ref);
                        m * int_pow(a, b, 1.0 + d) / (b / a).ln()
                    })
                    .collect();
                number_weights_ok(&w)?;
                let mut cum = vec![0.0];
                cum.extend(cumulative(&w));
                Sampler::Bins { edges, cum, power: 1.0 + d }
            }
        };
        let (r_min, r_max) = support(&spec.distribution, &sampler);
        let mut psd = Psd { spec, dimension, r_min, r_max, sampler, mean_measure: 0.0 };
        psd.mean_measure = psd.compute_mean_measure();
        Ok(psd)
    }

    /// Draw one radius, consuming exactly one `rng.random::<f64>()` (also for a constant
    /// distribution, so that streams stay aligned whatever the spec). The result lies in
    /// `[r_min(), r_max()]`.
    pub fn sample<R: rand::Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let u: f64 = rng.random::<f64>();
        self.quantile(u)
    }

    /// The inverse CDF of the number distribution: the radius at cumulative number
    /// fraction `u` (clamped to `[0, 1]`). Non-decreasing in `u`; the result lies in
    /// `[r_min(), r_max()]`. [`Psd::sample`] is `quantile(u)` with `u` uniform in `[0, 1)`.
    pub fn quantile(&self, u: f64) -> f64 {
        let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, 1.0) };
        let x = match &self.sampler {
            Sampler::Constant(v) => *v,
            Sampler::Discrete { values, cum } => {
                let i = cum.partition_point(|&c| c <= u).min(values.len() - 1);
                values[i]
            }
            Sampler::Bins { edges, cum, power } => {
                let nb = edges.len() - 1;
                let i = cum.partition_point(|&c| c <= u).clamp(1, nb) - 1;
                let width = cum[i + 1] - cum[i];
                let t = if width > 0.0 { ((u - cum[i]) / width).clamp(0.0, 1.0) } else { 0.0 };
                inv_pow(edges[i], edges[i + 1], *power, t)
            }
            Sampler::Truncated { law, log } => {
                let x = law.quantile(u);
                if *log {
                    x.exp()
                } else {
                    x
                }
            }
            Sampler::Table(t) => t.quantile(u),
        };
        x.clamp(self.r_min, self.r_max)
    }

    /// The same distribution with every radius multiplied by `factor` (> 0): the shape, the
    /// basis and the dimension kept. A packing of the scaled distribution grown by
    /// `1 / factor` follows this one ([`crate::compact`] packs so).
    ///
    /// ```
    /// use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
    /// let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 1.0, max: 2.0 }, basis: Basis::Number };
    /// let psd = Psd::new(spec, 3).unwrap();
    /// let half = psd.scaled(0.5).unwrap();
    /// assert_eq!((half.r_min(), half.r_max()), (0.5, 1.0));
    /// assert!((half.mean_measure() - psd.mean_measure() / 8.0).abs() < 1e-12);
    /// ```
    pub fn scaled(&self, factor: f64) -> Result<Psd, CoreError> {
        if !(factor > 0.0 && factor.is_finite()) {
            return Err(CoreError::param("radii", format!("scale factor must be a positive number, found {factor}")));
        }
        let distribution = self.spec.distribution.scaled(factor);
        Psd::new(PsdSpec { distribution, basis: self.spec.basis }, self.dimension)
    }

    /// Smallest radius [`Psd::sample`] can return: the lower truncation bound of a
    /// continuous law, the smallest value (discrete) or left edge (histogram, sieve)
    /// carrying positive weight.
    pub fn r_min(&self) -> f64 {
        self.r_min
    }

    /// Largest radius [`Psd::sample`] can return (see [`Psd::r_min`]).
    pub fn r_max(&self) -> f64 {
        self.r_max
    }

    /// Dimension the distribution was compiled for: 2 (disks) or 3 (spheres).
    pub fn dimension(&self) -> u8 {
        self.dimension
    }

    /// The specification this distribution was built from.
    pub fn spec(&self) -> &PsdSpec {
        &self.spec
    }

    /// Expected measure of one particle under the NUMBER distribution: `E[π r²]` (area,
    /// 2D) or `E[4/3 π r³]` (volume, 3D), in length units squared or cubed. Dividing the
    /// solid measure to fill by it estimates the number of particles.
    pub fn mean_measure(&self) -> f64 {
        self.mean_measure
    }

    /// Whether every sample has the same radius: `constant`, or `discrete` with a single
    /// value carrying all the weight.
    pub fn is_constant(&self) -> bool {
        self.r_min == self.r_max
    }

    fn compute_mean_measure(&self) -> f64 {
        let k = i32::from(self.dimension);
        let m = match &self.sampler {
            Sampler::Constant(v) => v.powi(k),
            Sampler::Discrete { values, cum } => {
                let mut prev = 0.0;
                values
                    .iter()
                    .zip(cum)
                    .map(|(v, &c)| {
                        let p = c - prev;
                        prev = c;
                        p * v.powi(k)
                    })
                    .sum()
            }
            Sampler::Bins { edges, cum, power } => {
                let r_ref = edges[edges.len() - 1];
                (0..edges.len() - 1)
                    .map(|i| {
                        let p = cum[i + 1] - cum[i];
                        if p == 0.0 {
                            return 0.0;
                        }
                        let (a, b) = (edges[i] / r_ref, edges[i + 1] / r_ref);
                        p * r_ref.powi(k) * int_pow(a, b, power - f64::from(k)) / int_pow(a, b, *power)
                    })
                    .sum()
            }
            Sampler::Truncated { .. } => self.truncated_moment(k),
            Sampler::Table(t) => t.moment(k),
        };
        let lo = self.r_min.powi(k);
        let hi = self.r_max.powi(k);
        let m = if m.is_finite() && m >= lo * (1.0 - 1e-12) && m <= hi * (1.0 + 1e-12) {
            m
        } else {
            self.quantile_moment(k)
        };
        unit_measure(self.dimension) * m.clamp(lo, hi)
    }

    /// `E[r^k]` of the truncated normal / lognormal in closed form.
    fn truncated_moment(&self, k: i32) -> f64 {
        let kf = f64::from(k);
        match &self.spec.distribution {
            RadiusDistribution::LogNormal { mu, sigma, min, max } => {
                let mu_n =
                    if self.spec.basis == Basis::Volume { mu - f64::from(self.dimension) * sigma * sigma } else { *mu };
                let a = (min.ln() - mu_n) / sigma;
                let b = (max.ln() - mu_n) / sigma;
                // E[r^k] = exp(k mu + k² σ²/2) · P[a - kσ, b - kσ] / P[a, b]
                let num = normal_mass(a - kf * sigma, b - kf * sigma);
                let den = normal_mass(a, b);
                (kf * mu_n + 0.5 * kf * kf * sigma * sigma + num.ln() - den.ln()).exp()
            }
            RadiusDistribution::Normal { mean, std, min, max } => {
                let a = (min - mean) / std;
                let b = (max - mean) / std;
                let m: [f64; 4] = truncated_std_normal_moments(a, b);
                // E[(mean + std z)^k] by the binomial expansion
                let mut s = 0.0;
                let mut binom = 1.0;
                for (j, mj) in m.iter().enumerate().take(k as usize + 1) {
                    s += binom * mean.powi(k - j as i32) * std.powi(j as i32) * mj;
                    binom = binom * (k as usize - j) as f64 / (j + 1) as f64;
                }
                s
            }
            _ => f64::NAN,
        }
    }

    /// `E[r^k] = int_0^1 Q(u)^k du` by composite Gauss-Legendre (fallback when a closed
    /// form under/overflows).
    fn quantile_moment(&self, k: i32) -> f64 {
        let n = 4096;
        (0..n)
            .map(|i| {
                let (u0, u1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
                gauss_legendre5(u0, u1, |u| self.quantile(u).powi(k))
            })
            .sum()
    }
}

/// After conversion to number weights: reject a distribution whose weights all underflow.
fn number_weights_ok(w: &[f64]) -> Result<(), CoreError> {
    let s: f64 = w.iter().sum();
    if s > 0.0 && s.is_finite() {
        Ok(())
    } else {
        Err(CoreError::param(
            "radii.weights",
            format!("the number weights derived from these weights sum to {s}; the radii span too wide a range"),
        ))
    }
}

/// `[r_min, r_max]` reachable by the sampler.
fn support(dist: &RadiusDistribution, sampler: &Sampler) -> (f64, f64) {
    match sampler {
        Sampler::Constant(v) => (*v, *v),
        Sampler::Discrete { values, cum } => {
            let mut prev = 0.0;
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for (v, &c) in values.iter().zip(cum) {
                if c > prev {
                    lo = lo.min(*v);
                    hi = hi.max(*v);
                }
                prev = c;
            }
            (lo, hi)
        }
        Sampler::Bins { edges, cum, .. } => {
            let nb = edges.len() - 1;
            let first = (0..nb).find(|&i| cum[i + 1] > cum[i]).unwrap_or(0);
            let last = (0..nb).rev().find(|&i| cum[i + 1] > cum[i]).unwrap_or(nb - 1);
            (edges[first], edges[last + 1])
        }
        Sampler::Truncated { .. } | Sampler::Table(_) => match dist {
            RadiusDistribution::LogNormal { min, max, .. } | RadiusDistribution::Normal { min, max, .. } => {
                (*min, *max)
            }
            _ => unreachable!("truncated samplers come from (log)normal specs"),
        },
    }
}
