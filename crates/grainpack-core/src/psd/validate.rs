//! Validation of a [`PsdSpec`]: every error names the scenario key (`radii.min`, ...), the
//! offending value and what is allowed.

use super::math::TruncNormal;
use super::spec::{PsdSpec, RadiusDistribution};
use crate::error::CoreError;

/// Truncation intervals of the (log)normal holding less probability than this under the
/// untruncated law are rejected: their target fractions cannot be evaluated reliably in
/// double precision by an independent checker (`1 - Phi` cancels), and such a spec is almost
/// certainly a typo in `min`/`max`.
pub(crate) const MIN_TRUNCATION_MASS: f64 = 1e-12;

fn finite(key: &str, name: &str, v: f64) -> Result<f64, CoreError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CoreError::param(key, format!("{name} = {v} must be a finite number")))
    }
}

fn radius(key: &str, name: &str, v: f64) -> Result<f64, CoreError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CoreError::param(key, format!("{name} = {v} must be a finite radius > 0")))
    }
}

fn spread(key: &str, name: &str, v: f64) -> Result<f64, CoreError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CoreError::param(key, format!("{name} = {v} must be finite and > 0")))
    }
}

fn range(min: f64, max: f64) -> Result<(), CoreError> {
    radius("radii.min", "min", min)?;
    radius("radii.max", "max", max)?;
    if min < max {
        Ok(())
    } else {
        Err(CoreError::param("radii.max", format!("max = {max} must be greater than min = {min}")))
    }
}

/// Weights: finite, non-negative, not all zero, with a finite sum; `expected` entries.
fn weights(w: &[f64], expected: usize, what: &str) -> Result<(), CoreError> {
    let key = "radii.weights";
    if w.len() != expected {
        return Err(CoreError::param(key, format!("has {} entries; {what} needs exactly {expected}", w.len())));
    }
    for (i, &x) in w.iter().enumerate() {
        if !(x.is_finite() && x >= 0.0) {
            return Err(CoreError::param(key, format!("weights[{i}] = {x} must be finite and >= 0")));
        }
    }
    let s: f64 = w.iter().sum();
    if s <= 0.0 {
        return Err(CoreError::param(key, "all weights are zero; at least one must be > 0"));
    }
    if !s.is_finite() {
        return Err(CoreError::param(key, format!("the weights sum to {s}; their sum must be finite")));
    }
    Ok(())
}

/// The truncation check of the lognormal (`log = true`, in `ln r`) and normal laws.
fn truncation(mu: f64, sigma: f64, min: f64, max: f64, log: bool) -> Result<(), CoreError> {
    let (lo, hi) = if log { (min.ln(), max.ln()) } else { (min, max) };
    let t = TruncNormal::new(mu, sigma, lo, hi);
    let m = t.mass();
    if m >= MIN_TRUNCATION_MASS {
        return Ok(());
    }
    // blame the bound on the far side of the mean
    let key = if lo + hi > 2.0 * mu { "radii.min" } else { "radii.max" };
    let law = if log {
        format!("ln r ~ N(mu = {mu}, sigma = {sigma})")
    } else {
        format!("r ~ N(mean = {mu}, std = {sigma})")
    };
    Err(CoreError::param(
        key,
        format!(
            "the truncation interval [min, max] = [{min}, {max}] has probability {m:.3e} under {law}; \
             at least {MIN_TRUNCATION_MASS:e} is required (bring min/max toward the centre of the law)"
        ),
    ))
}

/// Check `spec` for a packing in `dimension` (2 or 3) dimensions.
pub(crate) fn validate(spec: &PsdSpec, dimension: u8) -> Result<(), CoreError> {
    if dimension != 2 && dimension != 3 {
        return Err(CoreError::param("dimension", format!("dimension = {dimension}; allowed: 2 or 3")));
    }
    match &spec.distribution {
        RadiusDistribution::Constant { value } => {
            radius("radii.value", "value", *value)?;
        }
        RadiusDistribution::Uniform { min, max } => range(*min, *max)?,
        RadiusDistribution::LogNormal { mu, sigma, min, max } => {
            finite("radii.mu", "mu", *mu)?;
            spread("radii.sigma", "sigma", *sigma)?;
            range(*min, *max)?;
            truncation(*mu, *sigma, *min, *max, true)?;
        }
        RadiusDistribution::Normal { mean, std, min, max } => {
            finite("radii.mean", "mean", *mean)?;
            spread("radii.std", "std", *std)?;
            range(*min, *max)?;
            truncation(*mean, *std, *min, *max, false)?;
        }
        RadiusDistribution::Discrete { values, weights: w } => discrete(values, w)?,
        RadiusDistribution::Histogram { edges, weights: w } => histogram(edges, w)?,
        RadiusDistribution::Sieve { diameters, passing } => sieve(diameters, passing)?,
    }
    Ok(())
}

/// Discrete radii: positive, distinct, with one weight each.
fn discrete(values: &[f64], w: &[f64]) -> Result<(), CoreError> {
    if values.is_empty() {
        return Err(CoreError::param("radii.values", "is empty; give at least one radius"));
    }
    for (i, &v) in values.iter().enumerate() {
        radius("radii.values", &format!("values[{i}]"), v)?;
    }
    for i in 0..values.len() {
        for j in 0..i {
            if values[i] == values[j] {
                return Err(CoreError::param(
                    "radii.values",
                    format!("values[{j}] and values[{i}] are both {}; values must be distinct", values[i]),
                ));
            }
        }
    }
    weights(w, values.len(), "one weight per entry of values")?;
    Ok(())
}

/// Histogram edges: positive, strictly increasing, with one weight per bin.
fn histogram(edges: &[f64], w: &[f64]) -> Result<(), CoreError> {
    if edges.len() < 2 {
        return Err(CoreError::param(
            "radii.edges",
            format!("has {} entries; a histogram needs at least 2 edges", edges.len()),
        ));
    }
    for (i, &e) in edges.iter().enumerate() {
        radius("radii.edges", &format!("edges[{i}]"), e)?;
    }
    for i in 1..edges.len() {
        if edges[i] <= edges[i - 1] {
            return Err(CoreError::param(
                "radii.edges",
                format!(
                    "edges[{i}] = {} does not exceed edges[{}] = {}; edges must be strictly increasing",
                    edges[i],
                    i - 1,
                    edges[i - 1]
                ),
            ));
        }
    }
    weights(w, edges.len() - 1, "one weight per bin (edges minus one)")?;
    Ok(())
}

/// A sieve curve: diameters strictly monotonic, one percentage passing per sieve in
/// `[0, 100]`, not decreasing as the opening grows, and rising overall.
fn sieve(diameters: &[f64], passing: &[f64]) -> Result<(), CoreError> {
    let n = diameters.len();
    if n < 2 {
        return Err(CoreError::param(
            "radii.diameters",
            format!("has {n} entries; a gradation curve needs at least 2 sieves"),
        ));
    }
    for (i, &d) in diameters.iter().enumerate() {
        radius("radii.diameters", &format!("diameters[{i}]"), d)?;
    }
    let ascending = diameters[1] > diameters[0];
    for i in 1..n {
        let ok = if ascending { diameters[i] > diameters[i - 1] } else { diameters[i] < diameters[i - 1] };
        if !ok {
            return Err(CoreError::param(
                "radii.diameters",
                format!(
                    "diameters[{i}] = {} after diameters[{}] = {}; diameters must be strictly increasing or strictly decreasing",
                    diameters[i],
                    i - 1,
                    diameters[i - 1]
                ),
            ));
        }
    }
    if passing.len() != n {
        return Err(CoreError::param(
            "radii.passing",
            format!("has {} entries; one per sieve in diameters ({n}) is needed", passing.len()),
        ));
    }
    for (i, &p) in passing.iter().enumerate() {
        if !(p.is_finite() && (0.0..=100.0).contains(&p)) {
            return Err(CoreError::param(
                "radii.passing",
                format!("passing[{i}] = {p} must be a percentage in [0, 100]"),
            ));
        }
    }
    // non-decreasing with diameter
    for i in 1..n {
        let (prev, cur) = (i - 1, i);
        let (finer, coarser) = if ascending { (prev, cur) } else { (cur, prev) };
        if passing[coarser] < passing[finer] {
            return Err(CoreError::param(
                "radii.passing",
                format!(
                    "passing[{coarser}] = {} (diameter {}) is below passing[{finer}] = {} (diameter {}); \
                     the percentage passing must not decrease as the sieve opening grows",
                    passing[coarser], diameters[coarser], passing[finer], diameters[finer]
                ),
            ));
        }
    }
    let (first, last) = if ascending { (passing[0], passing[n - 1]) } else { (passing[n - 1], passing[0]) };
    if last <= first {
        return Err(CoreError::param(
            "radii.passing",
            format!("all entries equal {first}; the curve must rise between the finest and the coarsest sieve"),
        ));
    }
    Ok(())
}

/// A validated sieve curve as ascending radii (`diameters / 2`) and matching passing
/// percentages.
pub(crate) fn sieve_ascending(diameters: &[f64], passing: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut r: Vec<f64> = diameters.iter().map(|d| d / 2.0).collect();
    let mut p = passing.to_vec();
    if r.len() >= 2 && r[1] < r[0] {
        r.reverse();
        p.reverse();
    }
    (r, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::psd::{Basis, Psd};

    fn key_of(d: RadiusDistribution, dim: u8) -> String {
        match Psd::new(PsdSpec { distribution: d, basis: Basis::Number }, dim) {
            Err(CoreError::InvalidParameter { key, .. }) => key,
            other => panic!("expected an invalid parameter, got {other:?}"),
        }
    }

    fn message_of(d: RadiusDistribution) -> String {
        match Psd::new(PsdSpec { distribution: d, basis: Basis::Number }, 2) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("expected an error"),
        }
    }

    use RadiusDistribution::*;

    #[test]
    fn dimension_must_be_2_or_3() {
        assert_eq!(key_of(Constant { value: 1.0 }, 4), "dimension");
        assert_eq!(key_of(Constant { value: 1.0 }, 1), "dimension");
    }

    #[test]
    fn constant_and_ranges() {
        assert_eq!(key_of(Constant { value: 0.0 }, 2), "radii.value");
        assert_eq!(key_of(Constant { value: f64::NAN }, 2), "radii.value");
        assert_eq!(key_of(Uniform { min: -1.0, max: 1.0 }, 2), "radii.min");
        assert_eq!(key_of(Uniform { min: 1.0, max: f64::INFINITY }, 2), "radii.max");
        assert_eq!(key_of(Uniform { min: 2.0, max: 1.0 }, 2), "radii.max");
        assert_eq!(key_of(Uniform { min: 1.0, max: 1.0 }, 3), "radii.max");
        let m = message_of(Uniform { min: 2.0, max: 1.0 });
        assert!(m.contains("radii.max") && m.contains("max = 1") && m.contains("min = 2"), "{m}");
    }

    #[test]
    fn lognormal_and_normal_parameters() {
        assert_eq!(key_of(LogNormal { mu: f64::NAN, sigma: 1.0, min: 0.1, max: 1.0 }, 2), "radii.mu");
        assert_eq!(key_of(LogNormal { mu: 0.0, sigma: 0.0, min: 0.1, max: 1.0 }, 2), "radii.sigma");
        assert_eq!(key_of(LogNormal { mu: 0.0, sigma: -1.0, min: 0.1, max: 1.0 }, 2), "radii.sigma");
        assert_eq!(key_of(Normal { mean: f64::INFINITY, std: 1.0, min: 0.1, max: 1.0 }, 2), "radii.mean");
        assert_eq!(key_of(Normal { mean: 1.0, std: 0.0, min: 0.1, max: 1.0 }, 2), "radii.std");
        assert_eq!(key_of(Normal { mean: 1.0, std: 0.1, min: 0.0, max: 1.0 }, 2), "radii.min");
    }

    #[test]
    fn truncation_with_zero_probability_is_rejected() {
        // 20 standard deviations above the mean: the lower bound is at fault
        let k = key_of(Normal { mean: 1.0, std: 0.01, min: 1.2, max: 1.3 }, 2);
        assert_eq!(k, "radii.min");
        // far below the mean: the upper bound
        assert_eq!(key_of(Normal { mean: 10.0, std: 0.1, min: 0.1, max: 1.0 }, 2), "radii.max");
        assert_eq!(key_of(LogNormal { mu: 0.0, sigma: 0.01, min: 2.0, max: 3.0 }, 2), "radii.min");
        let m = message_of(Normal { mean: 1.0, std: 0.01, min: 1.2, max: 1.3 });
        assert!(m.contains("probability"), "{m}");
        // 5 standard deviations is unusual but fine
        let spec = PsdSpec { distribution: Normal { mean: 1.0, std: 0.01, min: 1.05, max: 1.3 }, basis: Basis::Number };
        assert!(Psd::new(spec, 2).is_ok());
    }

    #[test]
    fn discrete_checks() {
        assert_eq!(key_of(Discrete { values: vec![], weights: vec![] }, 2), "radii.values");
        assert_eq!(key_of(Discrete { values: vec![1.0, -2.0], weights: vec![1.0, 1.0] }, 2), "radii.values");
        assert_eq!(key_of(Discrete { values: vec![1.0, 1.0], weights: vec![1.0, 1.0] }, 2), "radii.values");
        assert_eq!(key_of(Discrete { values: vec![1.0, 2.0], weights: vec![1.0] }, 2), "radii.weights");
        assert_eq!(key_of(Discrete { values: vec![1.0, 2.0], weights: vec![1.0, -0.5] }, 2), "radii.weights");
        assert_eq!(key_of(Discrete { values: vec![1.0, 2.0], weights: vec![0.0, 0.0] }, 2), "radii.weights");
        assert_eq!(key_of(Discrete { values: vec![1.0, 2.0], weights: vec![1.0, f64::NAN] }, 2), "radii.weights");
        let m = message_of(Discrete { values: vec![1.0, 2.0], weights: vec![1.0, -0.5] });
        assert!(m.contains("weights[1] = -0.5") && m.contains(">= 0"), "{m}");
    }

    #[test]
    fn histogram_checks() {
        assert_eq!(key_of(Histogram { edges: vec![1.0], weights: vec![] }, 2), "radii.edges");
        assert_eq!(key_of(Histogram { edges: vec![1.0, 2.0, 2.0], weights: vec![1.0, 1.0] }, 2), "radii.edges");
        assert_eq!(key_of(Histogram { edges: vec![0.0, 2.0], weights: vec![1.0] }, 2), "radii.edges");
        assert_eq!(key_of(Histogram { edges: vec![1.0, 2.0, 3.0], weights: vec![1.0] }, 2), "radii.weights");
        assert_eq!(key_of(Histogram { edges: vec![1.0, 2.0, 3.0], weights: vec![0.0, 0.0] }, 2), "radii.weights");
    }

    #[test]
    fn sieve_checks() {
        assert_eq!(key_of(Sieve { diameters: vec![1.0], passing: vec![100.0] }, 2), "radii.diameters");
        assert_eq!(
            key_of(Sieve { diameters: vec![1.0, 2.0, 1.5], passing: vec![0.0, 50.0, 100.0] }, 2),
            "radii.diameters"
        );
        assert_eq!(key_of(Sieve { diameters: vec![1.0, 2.0], passing: vec![0.0] }, 2), "radii.passing");
        assert_eq!(key_of(Sieve { diameters: vec![1.0, 2.0], passing: vec![0.0, 101.0] }, 2), "radii.passing");
        assert_eq!(key_of(Sieve { diameters: vec![1.0, 2.0], passing: vec![-1.0, 100.0] }, 2), "radii.passing");
        // decreasing passing with growing diameter, in either listing order
        assert_eq!(key_of(Sieve { diameters: vec![1.0, 2.0], passing: vec![60.0, 40.0] }, 2), "radii.passing");
        assert_eq!(key_of(Sieve { diameters: vec![2.0, 1.0], passing: vec![40.0, 60.0] }, 2), "radii.passing");
        assert_eq!(key_of(Sieve { diameters: vec![1.0, 2.0], passing: vec![30.0, 30.0] }, 2), "radii.passing");
        // descending listing with passing decreasing along the list is fine
        let ok = PsdSpec {
            distribution: Sieve { diameters: vec![2.0, 1.0], passing: vec![100.0, 0.0] },
            basis: Basis::Number,
        };
        assert!(Psd::new(ok, 3).is_ok());
    }
}
