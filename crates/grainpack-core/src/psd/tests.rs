//! Statistical and property tests of the samplers and the fidelity measures.

use super::*;
use crate::rng_from_seed;
use proptest::prelude::*;
use rand::Rng as _;
use std::f64::consts::PI;

use RadiusDistribution::*;

fn psd(d: RadiusDistribution, basis: Basis, dim: u8) -> Psd {
    Psd::new(PsdSpec { distribution: d, basis }, dim).expect("valid spec")
}

fn draw(p: &Psd, n: usize, seed: u64) -> Vec<f64> {
    let mut rng = rng_from_seed(seed);
    (0..n).map(|_| p.sample(&mut rng)).collect()
}

const N: usize = 200_000;

fn number_cases() -> Vec<(&'static str, RadiusDistribution)> {
    vec![
        ("uniform", Uniform { min: 0.06, max: 0.42 }),
        ("lognormal", LogNormal { mu: -2.0, sigma: 0.5, min: 0.03, max: 0.5 }),
        // interval mostly above the mean: the reflected branch
        ("lognormal-upper-tail", LogNormal { mu: 0.0, sigma: 0.3, min: 1.2, max: 3.0 }),
        ("normal", Normal { mean: 1.0, std: 0.2, min: 0.5, max: 1.6 }),
        ("normal-upper-tail", Normal { mean: 1.0, std: 0.1, min: 1.25, max: 1.6 }),
        (
            "discrete",
            Discrete {
                values: vec![0.5, 0.1, 0.3, 0.2, 0.8, 0.6, 0.7, 0.4],
                weights: vec![1.0, 2.0, 3.0, 0.5, 1.5, 2.5, 0.25, 4.0],
            },
        ),
        (
            "histogram-benabbou",
            Histogram {
                edges: vec![2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0],
                weights: vec![15.8, 21.0, 20.2, 16.7, 10.0, 6.8, 4.0, 3.0, 0.8, 0.7, 0.6, 0.4],
            },
        ),
        ("histogram-zero-bins", Histogram { edges: vec![1.0, 2.0, 3.0, 4.0, 5.0], weights: vec![0.0, 2.0, 0.0, 1.0] }),
    ]
}

#[test]
fn number_distributions_match_their_targets_within_noise() {
    for dim in [2u8, 3] {
        for (name, d) in number_cases() {
            let p = psd(d, Basis::Number, dim);
            let r = draw(&p, N, 11);
            let f = fidelity(&p, &r).expect("fidelity");
            assert_eq!(f.basis, Basis::Number);
            assert_eq!(f.outside_range, 0, "{name}");
            let c = f.chi2_over_noise.unwrap();
            assert!(c < 3.0, "{name} (dim {dim}): chi2_over_noise = {c}, {f:?}");
            assert!(f.kullback_leibler.unwrap() < 1e-3 && f.jensen_shannon.unwrap() < 1e-3, "{name}: {f:?}");
        }
    }
}

#[test]
fn a_wrong_sampler_is_detected() {
    // the test above can fail: radii from the wrong law give a large chi2_over_noise
    let target = psd(Uniform { min: 1.0, max: 2.0 }, Basis::Number, 2);
    let other = psd(Uniform { min: 1.0, max: 2.0 }, Basis::Volume, 2);
    let r = draw(&other, N, 11);
    let f = fidelity(&target, &r).unwrap();
    assert!(f.chi2_over_noise.unwrap() > 100.0, "{f:?}");
}

#[test]
fn bidisperse_number_fractions() {
    let p = psd(Discrete { values: vec![0.2, 0.28], weights: vec![0.5, 0.5] }, Basis::Number, 2);
    let r = draw(&p, N, 3);
    let f = fidelity(&p, &r).unwrap();
    assert_eq!(f.bins, 2);
    assert_eq!(f.max_offset_from_values, Some(0.0));
    // one degree of freedom: chi2_over_noise ~ chi-square(1); 10 is beyond the 99.8th percentile
    assert!(f.chi2_over_noise.unwrap() < 10.0, "{f:?}");
}

#[test]
fn volume_basis_discrete_is_four_to_one() {
    // 50/50 by mass, 2D, radii 1 and 2: number weights 0.5/1 : 0.5/4 = 4 : 1
    let p = psd(Discrete { values: vec![2.0, 1.0], weights: vec![1.0, 1.0] }, Basis::Volume, 2);
    assert_eq!(p.quantile(0.0), 1.0);
    assert_eq!(p.quantile(0.799_999), 1.0);
    assert_eq!(p.quantile(0.800_001), 2.0);
    assert_eq!(p.quantile(1.0), 2.0);
    let r = draw(&p, N, 5);
    let small = r.iter().filter(|&&x| x == 1.0).count() as f64 / N as f64;
    assert!((small - 0.8).abs() < 0.005, "{small}");
    // in 3D the number ratio is 8 : 1
    let p3 = psd(Discrete { values: vec![1.0, 2.0], weights: vec![1.0, 1.0] }, Basis::Volume, 3);
    assert!((p3.quantile(8.0 / 9.0 - 1e-9) - 1.0).abs() == 0.0);
    assert_eq!(p3.quantile(8.0 / 9.0 + 1e-9), 2.0);
    let f = fidelity(&p, &r).unwrap();
    assert_eq!(f.basis, Basis::Volume);
    assert!(f.max_abs_fraction_error.unwrap() < 0.01, "{f:?}");
}

#[test]
fn volume_basis_uniform_has_the_exact_number_law() {
    // mass uniform on [1, 2] in 2D: number density ∝ r^-2, F(x) = 2 (1 - 1/x), Q(u) = 1 / (1 - u/2)
    let p = psd(Uniform { min: 1.0, max: 2.0 }, Basis::Volume, 2);
    // in 3D: ∝ r^-3, F(x) = (1 - x^-2) / (1 - 1/4), Q(u) = (1 - 3u/4)^(-1/2)
    let p3 = psd(Uniform { min: 1.0, max: 2.0 }, Basis::Volume, 3);
    for i in 0..=100 {
        let u = i as f64 / 100.0;
        assert!((p.quantile(u) - 1.0 / (1.0 - u / 2.0)).abs() < 1e-13, "u {u}");
        assert!((p3.quantile(u) - (1.0 - 0.75 * u).powf(-0.5)).abs() < 1e-13, "u {u}");
    }
    // E[π r²] = π ∫ r² · 2 r^-2 dr = 2π
    assert!((p.mean_measure() - 2.0 * PI).abs() < 1e-12);
}

#[test]
fn volume_basis_lognormal_shifts_mu() {
    let (mu, sigma, min, max) = (-2.0, 0.5, 0.03, 0.5);
    for dim in [2u8, 3] {
        let p = psd(LogNormal { mu, sigma, min, max }, Basis::Volume, dim);
        let shifted = psd(LogNormal { mu: mu - f64::from(dim) * sigma * sigma, sigma, min, max }, Basis::Number, dim);
        for i in 0..=50 {
            let u = i as f64 / 50.0;
            assert_eq!(p.quantile(u), shifted.quantile(u));
        }
    }
}

/// Largest |z| of the mass fractions of `r` against the target bins, each fraction's
/// standard error from the delta method: `f_i = mean(w 1_i) / mean(w)`,
/// `Var f_i ≈ mean((w (1_i - f_i))²) / (N mean(w)²)`. Bins holding fewer than 30 samples
/// have no usable error estimate: there a deviation above 0.01 counts as infinitely far.
fn max_mass_z(r: &[f64], t: &TargetBins, dim: i32) -> f64 {
    let nb = t.len();
    let bin = |x: f64| -> usize {
        match &t.layout {
            BinLayout::Edges(e) => e.partition_point(|&v| v <= x).clamp(1, nb) - 1,
            BinLayout::Values(v) => (0..nb).min_by(|&a, &b| (x - v[a]).abs().total_cmp(&(x - v[b]).abs())).unwrap(),
        }
    };
    let n = r.len() as f64;
    let w: Vec<f64> = r.iter().map(|x| x.powi(dim)).collect();
    let idx: Vec<usize> = r.iter().map(|&x| bin(x)).collect();
    let mean_w = w.iter().sum::<f64>() / n;
    let mut worst: f64 = 0.0;
    for i in 0..nb {
        let count = idx.iter().filter(|&&j| j == i).count();
        let f = w.iter().zip(&idx).filter(|(_, &j)| j == i).map(|(w, _)| w).sum::<f64>() / n / mean_w;
        let dev = (f - t.expected[i]).abs();
        if count < 30 {
            if dev > 0.01 {
                return f64::INFINITY;
            }
            continue;
        }
        let var = w.iter().zip(&idx).map(|(w, &j)| (w * (if j == i { 1.0 } else { 0.0 } - f)).powi(2)).sum::<f64>() / n;
        let se = (var / n).sqrt() / mean_w;
        worst = worst.max(dev / se);
    }
    worst
}

#[test]
fn volume_basis_samples_have_the_target_mass_fractions() {
    let cases = [
        Uniform { min: 0.2, max: 1.2 },
        LogNormal { mu: -2.0, sigma: 0.5, min: 0.03, max: 0.5 },
        Normal { mean: 1.0, std: 0.3, min: 0.2, max: 2.0 },
        Normal { mean: 0.5, std: 0.5, min: 0.05, max: 1.0 },
        Histogram { edges: vec![0.3, 0.6, 1.0, 1.5], weights: vec![0.2, 0.3, 0.5] },
        Discrete { values: vec![0.5, 1.0, 1.5], weights: vec![1.0, 2.0, 3.0] },
    ];
    for dim in [2u8, 3] {
        for d in cases.iter() {
            let p = psd(d.clone(), Basis::Volume, dim);
            let r = draw(&p, N, 17);
            let f = fidelity(&p, &r).unwrap();
            assert_eq!(f.basis, Basis::Volume);
            assert!(f.chi2_over_noise.is_none() && f.bhattacharyya.is_none());
            assert_eq!(f.outside_range, 0);
            assert!(f.max_abs_fraction_error.unwrap() < 0.02, "{d:?} dim {dim}: {f:?}");
            let z = max_mass_z(&r, &p.target_bins(), i32::from(dim));
            assert!(z < 5.0, "{d:?} dim {dim}: a mass fraction is {z} standard errors off");
            // the number-basis reading of the same samples is far off (when the range is wide)
            let pn = psd(d.clone(), Basis::Number, dim);
            let fnum = fidelity(&pn, &r).unwrap();
            assert!(fnum.chi2_over_noise.unwrap() > 50.0, "{d:?}: {fnum:?}");
        }
    }
}

#[test]
fn volume_basis_normal_table_inverts_its_cdf() {
    // the tabulated inverse against an independent fine trapezoid CDF of N(1, 0.3) r^-3 on [0.2, 2]
    let p = psd(Normal { mean: 1.0, std: 0.3, min: 0.2, max: 2.0 }, Basis::Volume, 3);
    let dens = |r: f64| (-0.5 * ((r - 1.0) / 0.3f64).powi(2)).exp() * r.powi(-3);
    let m = 400_000;
    let h = 1.8 / m as f64;
    let mut cdf = vec![0.0; m + 1];
    for i in 0..m {
        let (a, b) = (0.2 + i as f64 * h, 0.2 + (i + 1) as f64 * h);
        cdf[i + 1] = cdf[i] + 0.5 * h * (dens(a) + dens(b));
    }
    let total = cdf[m];
    for k in 1..20 {
        let u = k as f64 / 20.0;
        let x = p.quantile(u);
        let i = (((x - 0.2) / h) as usize).min(m - 1);
        let f = (cdf[i] + (x - (0.2 + i as f64 * h)) * dens(x)) / total;
        assert!((f - u).abs() < 1e-6, "u {u}: x {x}, F(x) {f}");
    }
}

#[test]
fn sieve_sample_mass_fractions_match_the_curve() {
    // a gradation curve with a gap-graded (zero) interval, listed from coarse to fine
    let d = Sieve { diameters: vec![4.0, 2.0, 1.0, 0.5, 0.25], passing: vec![100.0, 70.0, 70.0, 20.0, 5.0] };
    for dim in [2u8, 3] {
        let p = psd(d.clone(), Basis::Number, dim);
        assert_eq!((p.r_min(), p.r_max()), (0.125, 2.0));
        let r = draw(&p, N, 23);
        let f = fidelity(&p, &r).unwrap();
        assert_eq!(f.basis, Basis::Volume);
        assert_eq!(f.bins, 3);
        assert!(f.max_abs_fraction_error.unwrap() < 0.01, "dim {dim}: {f:?}");
        let z = max_mass_z(&r, &p.target_bins(), i32::from(dim));
        assert!(z < 5.0, "dim {dim}: a mass fraction is {z} standard errors off");
        assert!(!r.iter().any(|&x| x > 0.5 && x < 1.0), "nothing in the gap-graded interval");
        // the mass is spread uniformly in ln d within an interval: half of [1, 2] (radius)
        // lies below sqrt(2); passing spans 5..100 %
        let halves = TargetBins {
            basis: Basis::Volume,
            layout: BinLayout::Edges(vec![0.125, 0.25, 0.5, 1.0, 2f64.sqrt(), 2.0]),
            expected: vec![15.0 / 95.0, 50.0 / 95.0, 0.0, 15.0 / 95.0, 15.0 / 95.0],
        };
        let z = max_mass_z(&r, &halves, i32::from(dim));
        assert!(z < 5.0, "dim {dim}: {z}");
        // ... and not uniformly in r (which would put 41 % of [1, 2]'s mass below sqrt(2) in 2D)
        let linear = TargetBins {
            expected: vec![15.0 / 95.0, 50.0 / 95.0, 0.0, 30.0 / 95.0 * 0.41, 30.0 / 95.0 * 0.59],
            ..halves.clone()
        };
        if dim == 2 {
            let zl = max_mass_z(&r, &linear, 2);
            assert!(zl > 6.0, "{zl}");
        }
    }
}

#[test]
fn sieve_listing_order_does_not_matter() {
    let a = psd(Sieve { diameters: vec![0.5, 1.0, 2.0], passing: vec![0.0, 40.0, 100.0] }, Basis::Number, 2);
    let b = psd(Sieve { diameters: vec![2.0, 1.0, 0.5], passing: vec![100.0, 40.0, 0.0] }, Basis::Volume, 2);
    assert_eq!(draw(&a, 1000, 1), draw(&b, 1000, 1));
    assert_eq!(a.target_bins().expected, b.target_bins().expected);
}

#[test]
fn one_random_number_per_sample() {
    for (_, d) in number_cases().into_iter().chain([("constant", Constant { value: 0.3 })]) {
        let p = psd(d, Basis::Number, 2);
        let mut a = rng_from_seed(99);
        let mut b = rng_from_seed(99);
        for _ in 0..100 {
            let u: f64 = b.random::<f64>();
            assert_eq!(p.sample(&mut a), p.quantile(u));
        }
        assert_eq!(a.random::<u64>(), b.random::<u64>());
    }
}

#[test]
fn mean_measure_matches_sample_means() {
    let mut cases: Vec<(RadiusDistribution, Basis)> =
        number_cases().into_iter().map(|(_, d)| (d, Basis::Number)).collect();
    cases.push((Constant { value: 0.3 }, Basis::Number));
    cases.push((Normal { mean: 1.0, std: 0.3, min: 0.2, max: 2.0 }, Basis::Volume));
    cases.push((Uniform { min: 0.2, max: 1.2 }, Basis::Volume));
    cases.push((LogNormal { mu: -2.0, sigma: 0.5, min: 0.03, max: 0.5 }, Basis::Volume));
    cases.push((Histogram { edges: vec![0.3, 0.6, 1.0, 1.5], weights: vec![0.2, 0.3, 0.5] }, Basis::Volume));
    cases.push((Sieve { diameters: vec![0.25, 0.5, 2.0, 4.0], passing: vec![0.0, 30.0, 60.0, 100.0] }, Basis::Number));
    for (d, basis) in cases {
        for dim in [2u8, 3] {
            let p = psd(d.clone(), basis, dim);
            let unit = if dim == 2 { PI } else { 4.0 / 3.0 * PI };
            let r = draw(&p, N, 31);
            let m: Vec<f64> = r.iter().map(|x| unit * x.powi(i32::from(dim))).collect();
            let mc = m.iter().sum::<f64>() / N as f64;
            let se = (m.iter().map(|x| (x - mc).powi(2)).sum::<f64>() / (N * N) as f64).sqrt();
            let dev = (p.mean_measure() - mc).abs();
            assert!(
                dev <= 5.0 * se + 1e-9 * mc,
                "{d:?} {basis:?} dim {dim}: mean_measure {} vs sample {mc} ± {se}",
                p.mean_measure()
            );
            assert!(dev < 0.03 * mc);
        }
    }
    // exact values
    let c = psd(Constant { value: 2.0 }, Basis::Number, 3);
    assert!((c.mean_measure() - 32.0 / 3.0 * PI).abs() < 1e-12);
    let u = psd(Uniform { min: 1.0, max: 2.0 }, Basis::Number, 2);
    assert!((u.mean_measure() - 7.0 / 3.0 * PI).abs() < 1e-12);
    let n = psd(Normal { mean: 1.0, std: 0.1, min: 1e-3, max: 10.0 }, Basis::Number, 2);
    assert!((n.mean_measure() - 1.01 * PI).abs() < 1e-9, "{}", n.mean_measure());
}

#[test]
fn accessors() {
    let c = psd(Constant { value: 0.25 }, Basis::Number, 2);
    assert!(c.is_constant());
    assert_eq!((c.r_min(), c.r_max(), c.dimension()), (0.25, 0.25, 2));
    assert!(fidelity(&c, &[0.25, 0.25]).is_none());
    let h = psd(Histogram { edges: vec![1.0, 2.0, 3.0, 4.0], weights: vec![0.0, 1.0, 0.0] }, Basis::Number, 3);
    assert_eq!((h.r_min(), h.r_max()), (2.0, 3.0));
    assert!(!h.is_constant());
    let one = psd(Discrete { values: vec![1.0, 2.0], weights: vec![0.0, 1.0] }, Basis::Number, 3);
    assert!(one.is_constant());
    assert_eq!(one.sample(&mut rng_from_seed(0)), 2.0);
    assert!(matches!(h.spec().distribution, Histogram { .. }));
}

#[test]
fn fidelity_by_hand() {
    // histogram edges [1, 2, 4], weights 1 : 3. Radii: 1.0 and 1.5 in bin 0, 2.0, 4.0 and
    // 4.0 + 1e-12 (within eps = 3e-9) in bin 1, 0.5 and 5.0 outside (clipped into the ends)
    let p = psd(Histogram { edges: vec![1.0, 2.0, 4.0], weights: vec![1.0, 3.0] }, Basis::Number, 2);
    let r = [1.0, 1.5, 2.0, 4.0, 4.0 + 1e-12, 0.5, 5.0];
    let f = fidelity(&p, &r).unwrap();
    assert_eq!(f.outside_range, 2);
    assert_eq!(f.bins, 2);
    // observed 3/7 and 4/7 against 1/4 and 3/4
    let (f0, f1) = (3.0 / 7.0, 4.0 / 7.0);
    let chi2 = (f0 - 0.25f64).powi(2) / 0.25 + (f1 - 0.75f64).powi(2) / 0.75;
    assert!((f.chi2 - chi2).abs() < 1e-15);
    assert!((f.chi2_over_noise.unwrap() - chi2 * 7.0).abs() < 1e-13);
    let bc = (f0 * 0.25f64).sqrt() + (f1 * 0.75f64).sqrt();
    assert!((f.bhattacharyya.unwrap() + bc.ln()).abs() < 1e-15);
    let kl = f0 * (f0 / 0.25).ln() + f1 * (f1 / 0.75).ln();
    assert!((f.kullback_leibler.unwrap() - kl).abs() < 1e-15);
    let (m0, m1) = (0.5 * (f0 + 0.25), 0.5 * (f1 + 0.75));
    let js =
        0.5 * (f0 * (f0 / m0).ln() + f1 * (f1 / m1).ln()) + 0.5 * (0.25 * (0.25 / m0).ln() + 0.75 * (0.75 / m1).ln());
    assert!((f.jensen_shannon.unwrap() - js).abs() < 1e-15);
    assert!(fidelity(&p, &[]).is_none());

    // the same radii as mass fractions (basis volume, 2D): weights r²
    let pv = psd(Histogram { edges: vec![1.0, 2.0, 4.0], weights: vec![1.0, 3.0] }, Basis::Volume, 2);
    let fv = fidelity(&pv, &r).unwrap();
    let m_lo = 1.0 + 2.25 + 0.25;
    let m_hi = 4.0 + 16.0 + (4.0f64 + 1e-12).powi(2) + 25.0;
    let (g0, g1) = (m_lo / (m_lo + m_hi), m_hi / (m_lo + m_hi));
    assert!((fv.max_abs_fraction_error.unwrap() - (g0 - 0.25f64).abs().max((g1 - 0.75f64).abs())).abs() < 1e-15);
    assert!((fv.chi2 - ((g0 - 0.25f64).powi(2) / 0.25 + (g1 - 0.75f64).powi(2) / 0.75)).abs() < 1e-15);
    assert_eq!(fv.outside_range, 2);
}

#[test]
fn continuous_target_bins_are_linspace_edges() {
    let p = psd(Uniform { min: 0.06, max: 0.42 }, Basis::Number, 2);
    let t = p.target_bins();
    let BinLayout::Edges(e) = &t.layout else { panic!("edges expected") };
    assert_eq!(e.len(), 41);
    assert_eq!((e[0], e[40]), (0.06, 0.42));
    // numpy.linspace: i * step + start
    let step = (0.42 - 0.06) / 40.0;
    assert_eq!(e[17], 17.0 * step + 0.06);
    assert!((t.expected.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    assert!(t.expected.iter().all(|x| (x - 1.0 / 40.0).abs() < 1e-12));
    // the normal's expected fractions are CDF differences of the truncated law
    let n = psd(Normal { mean: 1.0, std: 0.2, min: 0.5, max: 1.6 }, Basis::Number, 2);
    let t = n.target_bins();
    let BinLayout::Edges(e) = &t.layout else { panic!("edges expected") };
    let phi = |x: f64| 0.5 * statrs::function::erf::erfc(-(x - 1.0) / 0.2 / std::f64::consts::SQRT_2);
    let z = phi(1.6) - phi(0.5);
    for i in 0..40 {
        assert!((t.expected[i] - (phi(e[i + 1]) - phi(e[i])) / z).abs() < 1e-14, "bin {i}");
    }
}

fn valid_spec() -> impl Strategy<Value = (RadiusDistribution, Basis, u8)> {
    let range = (1e-3f64..10.0, 1.0001f64..50.0).prop_map(|(lo, ratio)| (lo, lo * ratio));
    let dist = prop_oneof![
        (1e-3f64..10.0).prop_map(|value| Constant { value }),
        range.clone().prop_map(|(min, max)| Uniform { min, max }),
        (range.clone(), 0.01f64..2.0, -1.0f64..1.0).prop_map(|((min, max), sigma, t)| {
            // mu somewhere around the interval (in log space)
            let mu = 0.5 * (min.ln() + max.ln()) + t * (max.ln() - min.ln());
            LogNormal { mu, sigma, min, max }
        }),
        (range.clone(), 0.01f64..2.0, -0.5f64..1.5).prop_map(|((min, max), s, t)| {
            let std = s * (max - min);
            Normal { mean: min + t * (max - min), std, min, max }
        }),
        prop::collection::vec((1e-3f64..10.0, 0.0f64..5.0), 1..8).prop_map(|vw| {
            let mut values: Vec<f64> = vw.iter().map(|p| p.0).collect();
            values.dedup();
            let mut weights: Vec<f64> = vw.iter().take(values.len()).map(|p| p.1).collect();
            weights[0] += 0.1;
            Discrete { values, weights }
        }),
        (1e-3f64..10.0, prop::collection::vec((0.01f64..2.0, 0.0f64..5.0), 1..10)).prop_map(|(e0, bins)| {
            let mut edges = vec![e0];
            for (w, _) in &bins {
                edges.push(edges[edges.len() - 1] * (1.0 + w));
            }
            let mut weights: Vec<f64> = bins.iter().map(|b| b.1).collect();
            weights[0] += 0.1;
            Histogram { edges, weights }
        }),
        (1e-3f64..10.0, prop::collection::vec((0.01f64..2.0, 0.0f64..30.0), 1..8), any::<bool>()).prop_map(
            |(d0, steps, descending)| {
                let mut diameters = vec![d0];
                let mut passing = vec![0.0];
                for (w, dp) in &steps {
                    diameters.push(diameters[diameters.len() - 1] * (1.0 + w));
                    passing.push(passing[passing.len() - 1] + dp);
                }
                let top = passing[passing.len() - 1].max(1e-3);
                let mut passing: Vec<f64> = passing.iter().map(|p| (p / top * 100.0).min(100.0)).collect();
                if passing.iter().all(|&p| p == passing[0]) {
                    *passing.last_mut().unwrap() = 100.0;
                }
                if descending {
                    diameters.reverse();
                    passing.reverse();
                }
                Sieve { diameters, passing }
            }
        ),
    ];
    (dist, prop_oneof![Just(Basis::Number), Just(Basis::Volume)], prop_oneof![Just(2u8), Just(3u8)])
}

/// The spec's own bounds (whatever the weights).
fn spec_bounds(d: &RadiusDistribution) -> (f64, f64) {
    let mm = |v: &[f64]| (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(0.0, f64::max));
    match d {
        Constant { value } => (*value, *value),
        Uniform { min, max } | LogNormal { min, max, .. } | Normal { min, max, .. } => (*min, *max),
        Discrete { values, .. } => mm(values),
        Histogram { edges, .. } => mm(edges),
        Sieve { diameters, .. } => {
            let (a, b) = mm(diameters);
            (a / 2.0, b / 2.0)
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn samples_stay_in_range((d, basis, dim) in valid_spec(), seed in any::<u64>()) {
        let p = match Psd::new(PsdSpec { distribution: d.clone(), basis }, dim) {
            Ok(p) => p,
            Err(e) => {
                // only the (log)normal tail checks may refuse a generated spec
                prop_assert!(matches!(d, LogNormal { .. } | Normal { .. }), "{d:?}: {e}");
                return Ok(());
            }
        };
        let (lo, hi) = spec_bounds(&d);
        prop_assert!(p.r_min() >= lo && p.r_max() <= hi && p.r_min() <= p.r_max());
        let mut rng = rng_from_seed(seed);
        for _ in 0..200 {
            let r = p.sample(&mut rng);
            prop_assert!(r >= p.r_min() && r <= p.r_max(), "{d:?} {basis:?}: {r} not in [{}, {}]", p.r_min(), p.r_max());
        }
        // the quantile is monotone and reaches both ends
        let mut prev = 0.0;
        for i in 0..=64 {
            let r = p.quantile(i as f64 / 64.0);
            prop_assert!(r >= prev, "{d:?}: quantile decreased");
            prev = r;
        }
        let m = p.mean_measure();
        let unit = if dim == 2 { PI } else { 4.0 / 3.0 * PI };
        let k = i32::from(dim);
        prop_assert!(m >= unit * p.r_min().powi(k) * (1.0 - 1e-9) && m <= unit * p.r_max().powi(k) * (1.0 + 1e-9));
        let t = p.target_bins();
        prop_assert!((t.expected.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    }
}

/// `lo - 0.05 w + frac(i φ) 1.1 w` for `i < 500`, `w = hi - lo`: deterministic radii that
/// spill 5 % past both ends (the same expression in Python gives the same floats).
fn golden_radii(lo: f64, hi: f64) -> Vec<f64> {
    let g = 0.618_033_988_749_894_9;
    let w = hi - lo;
    (0..500).map(|i| lo - 0.05 * w + (i as f64 * g).fract() * 1.1 * w).collect()
}

#[test]
fn fidelity_reproduces_verify_py() {
    // reference values printed by tools/verify.py's psd_fidelity for golden_radii(...)
    // (numpy 2 / scipy); the continuous laws differ by ~1e-10 because statrs' erfc does
    let close = |a: f64, b: f64, what: &str| assert!((a - b).abs() <= 1e-8 * b.abs(), "{what}: {a} vs verify {b}");
    let number = |d: RadiusDistribution, dim: u8, lo: f64, hi: f64, want: [f64; 5], bins: usize| {
        let f = fidelity(&psd(d.clone(), Basis::Number, dim), &golden_radii(lo, hi)).unwrap();
        assert_eq!((f.bins, f.outside_range), (bins, 45), "{d:?}");
        close(f.chi2, want[0], "chi2");
        close(f.chi2_over_noise.unwrap(), want[1], "chi2_over_noise");
        close(f.bhattacharyya.unwrap(), want[2], "bhattacharyya");
        close(f.jensen_shannon.unwrap(), want[3], "jensen_shannon");
        close(f.kullback_leibler.unwrap(), want[4], "kullback_leibler");
    };
    number(
        LogNormal { mu: -2.0, sigma: 0.5, min: 0.03, max: 0.5 },
        2,
        0.03,
        0.5,
        [11.201832422996082, 143.61323619225746, 0.20553869019057305, 0.1698606651094423, 1.0473975117329057],
        40,
    );
    number(
        Normal { mean: 1.0, std: 0.2, min: 0.5, max: 1.6 },
        3,
        0.5,
        1.6,
        [9.000734525820286, 115.39403238231135, 0.13711564084650463, 0.11634301055038208, 0.7633329622490171],
        40,
    );
    number(
        Histogram {
            edges: vec![2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0],
            weights: vec![15.8, 21.0, 20.2, 16.7, 10.0, 6.8, 4.0, 3.0, 0.8, 0.7, 0.6, 0.4],
        },
        2,
        2.0,
        8.0,
        [5.8383074165529365, 265.37760984331527, 0.15798537858156622, 0.134227392979279, 0.8162113431004911],
        12,
    );
    let mass =
        |d: RadiusDistribution, basis: Basis, dim: u8, lo: f64, hi: f64, chi2: f64, max_abs: f64, bins: usize| {
            let f = fidelity(&psd(d, basis, dim), &golden_radii(lo, hi)).unwrap();
            assert_eq!((f.basis, f.bins, f.outside_range), (Basis::Volume, bins, 45));
            close(f.chi2, chi2, "mass chi2");
            close(f.max_abs_fraction_error.unwrap(), max_abs, "max_abs_fraction_error");
        };
    mass(
        Sieve { diameters: vec![0.25, 0.5, 1.0, 2.0, 4.0], passing: vec![5.0, 20.0, 70.0, 70.0, 100.0] },
        Basis::Number,
        3,
        0.125,
        2.0,
        1.9430338284972728,
        0.6321277275400223,
        3,
    );
    mass(Uniform { min: 0.2, max: 1.2 }, Basis::Volume, 2, 0.2, 1.2, 1.210373063202024, 0.1443367359497001, 40);
}

#[test]
fn ks_and_mean_measure_see_a_drift_inside_the_bins() {
    let spec = PsdSpec {
        distribution: RadiusDistribution::Histogram { edges: vec![1.0, 2.0, 3.0], weights: vec![0.9, 0.1] },
        basis: Basis::Number,
    };
    let psd = Psd::new(spec, 3).unwrap();
    let n = 10_000;
    // the target's own quantiles: every measure close to perfect
    let exact: Vec<f64> = (0..n).map(|i| psd.quantile((i as f64 + 0.5) / n as f64)).collect();
    let f = fidelity(&psd, &exact).unwrap();
    assert!(f.ks_number.unwrap() < 2e-3, "{f:?}");
    assert!((f.mean_measure_ratio - 1.0).abs() < 1e-3, "{f:?}");
    // the same bin counts, each radius moved to the top quarter of its bin: the bins see
    // nothing, the CDF and the mean volume do
    let top: Vec<f64> = exact.iter().map(|&r| r.floor() + 0.75 + 0.25 * r.fract()).collect();
    let g = fidelity(&psd, &top).unwrap();
    assert!(g.chi2 < 1e-6, "{g:?}");
    assert!(g.ks_number.unwrap() > 0.5, "{g:?}");
    assert!(g.mean_measure_ratio > 1.5, "{g:?}");
    // no CDF distance for discrete sizes
    let d = PsdSpec {
        distribution: RadiusDistribution::Discrete { values: vec![1.0, 2.0], weights: vec![1.0, 1.0] },
        basis: Basis::Number,
    };
    assert_eq!(fidelity(&Psd::new(d, 2).unwrap(), &[1.0, 2.0]).unwrap().ks_number, None);
}
