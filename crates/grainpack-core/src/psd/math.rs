//! Numerical building blocks of the samplers: the truncated (log)normal with tail-accurate
//! probabilities, the power-law bin `r^-q` with its exact inverse CDF, and Gauss-Legendre
//! quadrature.

use statrs::distribution::{ContinuousCDF, Normal};

/// The standard normal distribution (statrs): `Phi` and `Phi^-1` are computed through
/// `erfc` and `erfc_inv`, hence accurate in the lower tail.
fn std_normal() -> Normal {
    Normal::new(0.0, 1.0).expect("N(0, 1) is a valid normal distribution")
}

/// Standard normal density.
pub(crate) fn std_normal_pdf(z: f64) -> f64 {
    const INV_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
    INV_SQRT_2PI * (-0.5 * z * z).exp()
}

/// `Phi(b) - Phi(a)` for `a <= b`, evaluated on the lower-tail side so that intervals far
/// in either tail keep their relative precision.
pub(crate) fn normal_mass(a: f64, b: f64) -> f64 {
    let n = std_normal();
    if a + b > 0.0 {
        n.cdf(-a) - n.cdf(-b)
    } else {
        n.cdf(b) - n.cdf(a)
    }
}

/// A normal `N(mu, sigma)` truncated to `[lo, hi]` (in the variable the normal describes:
/// `r` for the normal, `ln r` for the lognormal).
///
/// Internally the interval is reflected into the lower half (`z -> -z`) when it lies mostly
/// above the mean, so that `Phi` and `Phi^-1` work where they are accurate. The quantile is
/// increasing in `u` either way.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TruncNormal {
    mu: f64,
    sigma: f64,
    reflect: bool,
    /// `Phi` at the lower and upper ends of the working (possibly reflected) interval.
    p_lo: f64,
    p_hi: f64,
}

impl TruncNormal {
    /// The truncated normal; `mass()` may be 0 when the interval is too far in a tail.
    pub(crate) fn new(mu: f64, sigma: f64, lo: f64, hi: f64) -> Self {
        let a = (lo - mu) / sigma;
        let b = (hi - mu) / sigma;
        let reflect = a + b > 0.0;
        let (wa, wb) = if reflect { (-b, -a) } else { (a, b) };
        let n = std_normal();
        TruncNormal { mu, sigma, reflect, p_lo: n.cdf(wa), p_hi: n.cdf(wb) }
    }

    /// Probability of the truncation interval under the untruncated normal.
    pub(crate) fn mass(&self) -> f64 {
        self.p_hi - self.p_lo
    }

    /// Inverse CDF of the truncated law, `u` in `[0, 1]`; not clamped.
    pub(crate) fn quantile(&self, u: f64) -> f64 {
        let v = if self.reflect { 1.0 - u } else { u };
        let p = (self.p_lo + v * (self.p_hi - self.p_lo)).clamp(self.p_lo, self.p_hi);
        let z = std_normal().inverse_cdf(p.clamp(0.0, 1.0));
        let z = if self.reflect { -z } else { z };
        self.mu + self.sigma * z
    }

    /// CDF of the truncated law at `x`, in `[0, 1]` (exactly 0 at `lo`, 1 at `hi`).
    pub(crate) fn cdf(&self, x: f64) -> f64 {
        let z = (x - self.mu) / self.sigma;
        let n = std_normal();
        let m = self.mass();
        let c = if self.reflect { (self.p_hi - n.cdf(-z)) / m } else { (n.cdf(z) - self.p_lo) / m };
        c.clamp(0.0, 1.0)
    }
}

/// Truncated standard-normal moments `E[z^k]`, `k = 0..=K`, on `[a, b]`, by the recursion
/// `m_k = (k-1) m_{k-2} + (a^{k-1} phi(a) - b^{k-1} phi(b)) / Z`.
pub(crate) fn truncated_std_normal_moments<const K: usize>(a: f64, b: f64) -> [f64; K] {
    let z = normal_mass(a, b);
    let term = |x: f64, k: usize| {
        let p = std_normal_pdf(x);
        if p == 0.0 {
            0.0
        } else {
            x.powi(k as i32 - 1) * p
        }
    };
    let mut m = [0.0; K];
    for k in 0..K {
        m[k] = match k {
            0 => 1.0,
            1 => (term(a, 1) - term(b, 1)) / z,
            _ => (k - 1) as f64 * m[k - 2] + (term(a, k) - term(b, k)) / z,
        };
    }
    m
}

/// `int_a^b r^-q dr` for `0 < a <= b`, stable when `q` is near 1 and for large ratios.
pub(crate) fn int_pow(a: f64, b: f64, q: f64) -> f64 {
    let s = 1.0 - q;
    let l = (b / a).ln();
    if s == 0.0 {
        l
    } else if q == 0.0 {
        b - a
    } else {
        a.powf(s) * (s * l).exp_m1() / s
    }
}

/// The `x` in `[a, b]` with `int_a^x r^-q dr = t * int_a^b r^-q dr`, `t` in `[0, 1]`: the
/// exact inverse CDF of the density `∝ r^-q` on `[a, b]`. Not clamped.
pub(crate) fn inv_pow(a: f64, b: f64, q: f64, t: f64) -> f64 {
    let s = 1.0 - q;
    if q == 0.0 {
        a + t * (b - a)
    } else if s == 0.0 {
        a * (t * (b / a).ln()).exp()
    } else {
        let e = (s * (b / a).ln()).exp_m1();
        a * ((t * e).ln_1p() / s).exp()
    }
}

/// Five-point Gauss-Legendre rule on `[a, b]`.
pub(crate) fn gauss_legendre5(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 5] =
        [0.0, -0.538_469_310_105_683_1, 0.538_469_310_105_683_1, -0.906_179_845_938_664, 0.906_179_845_938_664];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut s = 0.0;
    for k in 0..5 {
        s += W[k] * f(c + h * X[k]);
    }
    s * h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_mass_is_accurate_in_the_upper_tail() {
        // Phi(-9) - Phi(-10) = 1.1285884059538407e-19 - 7.619853024160527e-24 (reference
        // values); the naive 1 - 1 would give 0
        let m = normal_mass(9.0, 10.0);
        assert!((m / 1.128_512_207_423_599e-19 - 1.0).abs() < 1e-9, "{m}");
        // statrs 0.19's erfc carries ~1e-11 absolute error near 1/sqrt(2) (Phi(1) is off by
        // 1.4e-11): harmless for sampling and fidelity, but it bounds what can be asserted
        let m = normal_mass(-1.0, 1.0);
        assert!((m - 0.682_689_492_137_086).abs() < 1e-10, "{m:e}");
    }

    #[test]
    fn trunc_normal_quantile_inverts_cdf_both_sides() {
        for (mu, lo, hi) in [(0.0, -1.0, 2.0), (0.0, 3.0, 6.0), (0.0, -6.0, -3.0), (5.0, 0.0, 1.0)] {
            let t = TruncNormal::new(mu, 1.0, lo, hi);
            assert_eq!(t.cdf(lo), 0.0);
            assert_eq!(t.cdf(hi), 1.0);
            let mut prev = f64::NEG_INFINITY;
            for i in 0..=20 {
                let u = i as f64 / 20.0;
                let x = t.quantile(u);
                assert!(x >= prev, "quantile must increase");
                prev = x;
                assert!((t.cdf(x) - u).abs() < 1e-9, "mu {mu} [{lo},{hi}] u {u} x {x} cdf {}", t.cdf(x));
            }
        }
    }

    #[test]
    fn power_bins_inverse_matches_integral() {
        for q in [0.0, 1.0, 2.0, 3.0, 4.0, 0.999_999_999] {
            let (a, b) = (0.3, 7.0);
            let total = int_pow(a, b, q);
            let num = gauss_legendre5(a, b, |r| r.powf(-q));
            // a 5-point rule is not exact for r^-q on a wide range, so compare on many panels
            let mut fine = 0.0;
            let n = 2000;
            for i in 0..n {
                let x0 = a + (b - a) * i as f64 / n as f64;
                let x1 = a + (b - a) * (i + 1) as f64 / n as f64;
                fine += gauss_legendre5(x0, x1, |r| r.powf(-q));
            }
            assert!((fine / total - 1.0).abs() < 1e-12, "q {q}: {fine} vs {total} (coarse {num})");
            for t in [0.0, 0.1, 0.5, 0.9, 1.0] {
                let x = inv_pow(a, b, q, t);
                assert!((int_pow(a, x, q) / total - t).abs() < 1e-12, "q {q} t {t}");
            }
        }
    }

    #[test]
    fn truncated_moments_match_quadrature() {
        let (a, b) = (-0.7, 2.3);
        let m: [f64; 4] = truncated_std_normal_moments(a, b);
        let z = normal_mass(a, b);
        for (k, mk) in m.iter().enumerate() {
            let n = 1000;
            let mut s = 0.0;
            for i in 0..n {
                let x0 = a + (b - a) * i as f64 / n as f64;
                let x1 = a + (b - a) * (i + 1) as f64 / n as f64;
                s += gauss_legendre5(x0, x1, |x| x.powi(k as i32) * std_normal_pdf(x));
            }
            assert!((s / z - mk).abs() < 1e-12, "k {k}: {} vs {mk}", s / z);
        }
    }
}
