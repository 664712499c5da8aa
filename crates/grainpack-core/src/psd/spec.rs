//! What a user writes for a particle size distribution. Validation and sampling live in
//! [`super::Psd`]; this is the plain description, shared by the scenario parser and the
//! Python API.

use serde::Serialize;

/// A radius distribution as a scenario states it (all values are radii, except
/// `Sieve::diameters`, which are sieve openings, i.e. diameters).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum RadiusDistribution {
    /// Every particle has radius `value`.
    Constant { value: f64 },
    /// Uniform density on `[min, max]`.
    Uniform { min: f64, max: f64 },
    /// `ln r ~ N(mu, sigma)` truncated to `[min, max]`.
    #[serde(rename = "lognormal")]
    LogNormal { mu: f64, sigma: f64, min: f64, max: f64 },
    /// `r ~ N(mean, std)` truncated to `[min, max]`.
    Normal { mean: f64, std: f64, min: f64, max: f64 },
    /// Radius `values[i]` with relative weight `weights[i]` (bidisperse = two values).
    Discrete { values: Vec<f64>, weights: Vec<f64> },
    /// Piecewise-constant density: weight `weights[i]` spread uniformly on `[edges[i], edges[i+1]]`.
    Histogram { edges: Vec<f64>, weights: Vec<f64> },
    /// A gradation curve: percent by mass `passing[i]` finer than sieve opening `diameters[i]`.
    Sieve { diameters: Vec<f64>, passing: Vec<f64> },
}

impl RadiusDistribution {
    /// The same distribution of `k` times the radii (`k > 0`): every radius, bound, edge
    /// and sieve opening times `k`; a log-normal's `mu` moves by `ln k`.
    pub fn scaled(&self, k: f64) -> Self {
        use RadiusDistribution::*;
        let all = |v: &[f64]| v.iter().map(|x| x * k).collect::<Vec<f64>>();
        match self {
            Constant { value } => Constant { value: value * k },
            Uniform { min, max } => Uniform { min: min * k, max: max * k },
            LogNormal { mu, sigma, min, max } => {
                LogNormal { mu: mu + k.ln(), sigma: *sigma, min: min * k, max: max * k }
            }
            Normal { mean, std, min, max } => Normal { mean: mean * k, std: std * k, min: min * k, max: max * k },
            Discrete { values, weights } => Discrete { values: all(values), weights: weights.clone() },
            Histogram { edges, weights } => Histogram { edges: all(edges), weights: weights.clone() },
            Sieve { diameters, passing } => Sieve { diameters: all(diameters), passing: passing.clone() },
        }
    }
}

/// What the weights of a distribution count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Basis {
    /// Fractions by number of particles (the default).
    #[default]
    Number,
    /// Fractions by mass (area in 2D, volume in 3D).
    Volume,
}

/// A distribution with its basis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsdSpec {
    pub distribution: RadiusDistribution,
    pub basis: Basis,
}
