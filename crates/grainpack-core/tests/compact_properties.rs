//! Invariants of the compaction after the 3D advancing front ([`grainpack_core::compact`])
//! over random small scenarios (boxes and spheres; uniform radii with `r_max / r_min` up to
//! 4):
//!
//! * no pair overlaps by more than the clean-up's bound ([`FINAL_OVERLAP_MAX`] of `r_i + r_j`);
//! * every sphere is inside the container's exact geometry (computed here), within
//!   [`CONTAINMENT_SLACK`] of its radius;
//! * every radius is a drawn one (given up at most the unload's share) and inside the
//!   distribution's bounds, and the radii follow the distribution (Kolmogorov-Smirnov);
//! * the solid fraction is above the front's at the drawn radii, and the packing is not
//!   partial;
//! * the same seed gives the same bits, on one thread and on two.
//!
//! Cases per property: `PROPTEST_CASES` when set, else a few (a few seconds each).

use grainpack_core::compact::{self, CompactParams, UNLOAD_MAX};
use grainpack_core::domain3::{Box3, Domain3, Sphere3};
use grainpack_core::field::{Field, Field3};
use grainpack_core::metrics::solid_fraction;
use grainpack_core::pack3d::{self, Af3dParams};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::rng_from_seed;
use grainpack_core::xps::{CONTAINMENT_SLACK, FINAL_OVERLAP_MAX};
use proptest::prelude::*;

/// Kolmogorov-Smirnov distance allowed, times `sqrt(n)` (p below 1e-5 for a true match).
const KS_SQRT_N: f64 = 2.5;
/// Round-off allowed on top of the stated bounds, relative.
const ROUND_OFF: f64 = 1e-12;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

type Exact = Box<dyn Fn([f64; 3]) -> f64>;

fn container(sphere: bool, size: f64) -> (Box<dyn Domain3>, Exact) {
    if sphere {
        let r = 0.5 * size;
        (
            Box::new(Sphere3::new([0.0; 3], r).unwrap()),
            Box::new(move |p: [f64; 3]| r - (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()),
        )
    } else {
        (
            Box::new(Box3::new([0.0; 3], [size; 3]).unwrap()),
            Box::new(move |p: [f64; 3]| (0..3).map(|a| p[a].min(size - p[a])).fold(f64::INFINITY, f64::min)),
        )
    }
}

/// Front and compaction as `grainpack run` chains them; returns the solid fraction of the
/// front alone (at the drawn radii), the compacted packing and the distribution.
fn run(sphere: bool, size: f64, ratio: f64, seed: u64) -> (f64, compact::Compacted<3>, Psd) {
    run_with(sphere, size, ratio, seed, &CompactParams::default())
}

/// [`run`] with the compaction's `params`.
fn run_with(
    sphere: bool,
    size: f64,
    ratio: f64,
    seed: u64,
    params: &CompactParams,
) -> (f64, compact::Compacted<3>, Psd) {
    let (domain, _) = container(sphere, size);
    let field = Field3(domain.as_ref());
    let spec =
        PsdSpec { distribution: RadiusDistribution::Uniform { min: 1.0 / ratio, max: 1.0 }, basis: Basis::Number };
    let psd = Psd::new(spec, 3).unwrap();
    let mut rng = rng_from_seed(seed);
    let front = pack3d::pilot_solid_fraction(&psd, &Af3dParams::default(), &mut rng_from_seed(seed + 1)).unwrap();
    let s = compact::shrink_for(front, params.aim, 3);
    let p = pack3d::pack(&field, &psd.scaled(s).unwrap(), &Af3dParams::default(), &mut rng, &NoProgress).unwrap();
    // the front alone, at the drawn radii
    let alone = pack3d::pack(&field, &psd, &Af3dParams::default(), &mut rng_from_seed(seed), &NoProgress).unwrap();
    let front_fraction = solid_fraction::<3>(&alone.radii, field.measure());
    let holes = pack3d::FrontFill { field: &field, params: &Af3dParams::default() };
    let bounds = (psd.r_min(), psd.r_max());
    let c = compact::compact(p.centers, p.radii, s, bounds, &field, params, Some(&holes), &mut rng, &NoProgress);
    (front_fraction, c, psd)
}

fn ks_distance(radii: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut r = radii.to_vec();
    r.sort_by(f64::total_cmp);
    let n = r.len() as f64;
    r.iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n).abs().max((f - (i + 1) as f64 / n).abs())
        })
        .fold(0.0, f64::max)
}

fn check(sphere: bool, size: f64, ratio: f64, seed: u64) -> Result<(), TestCaseError> {
    let (front_fraction, c, psd) = run(sphere, size, ratio, seed);
    let (domain, exact) = container(sphere, size);
    let field = Field3(domain.as_ref());
    prop_assert!(!c.partial);
    let n = c.centers.len();
    prop_assert!(n > 50, "{n} spheres");
    // radii: drawn ones, at most the unload's share smaller
    for &r in &c.radii {
        prop_assert!(r <= psd.r_max() * (1.0 + ROUND_OFF) && r >= psd.r_min() * (1.0 - UNLOAD_MAX - ROUND_OFF), "{r}");
    }
    let (lo, hi) = (psd.r_min(), psd.r_max());
    let ks = ks_distance(&c.radii, |x| ((x - lo) / (hi - lo)).clamp(0.0, 1.0));
    prop_assert!(ks * (n as f64).sqrt() < KS_SQRT_N, "KS {ks} over {n}");
    // containment by the exact geometry
    for (p, &r) in c.centers.iter().zip(&c.radii) {
        prop_assert!(exact(*p) >= r * (1.0 - CONTAINMENT_SLACK) - ROUND_OFF, "sphere at {p:?} r {r} crosses the wall");
    }
    // overlaps, every pair (small n)
    for i in 0..n {
        for j in i + 1..n {
            let d = (0..3).map(|a| (c.centers[i][a] - c.centers[j][a]).powi(2)).sum::<f64>().sqrt();
            let s = c.radii[i] + c.radii[j];
            prop_assert!((s - d) / s <= FINAL_OVERLAP_MAX * (1.0 + ROUND_OFF), "pair {i} {j} overlaps {}", (s - d) / s);
        }
    }
    let phi = solid_fraction::<3>(&c.radii, field.measure());
    prop_assert!(phi > front_fraction, "compacted {phi}, the front alone {front_fraction}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(4), ..ProptestConfig::default() })]

    #[test]
    fn compaction_keeps_the_invariants(sphere in any::<bool>(), size in 10.0f64..14.0, ratio in 1.2f64..4.0, seed in 0u64..1000) {
        check(sphere, size, ratio, seed)?;
    }
}

#[test]
fn same_seed_same_bits_on_one_thread_and_two() {
    let go = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| run(false, 11.0, 2.0, 7).1)
    };
    let (a, b, c) = (go(1), go(2), go(2));
    for other in [&b, &c] {
        assert_eq!(a.centers, other.centers);
        assert_eq!(a.radii, other.radii);
        assert_eq!((a.stats.steps, a.stats.removed), (other.stats.steps, other.stats.removed));
    }
}

#[test]
fn compaction_densifies_a_box() {
    let (_, c, _) = run(false, 14.0, 2.0, 3);
    let field_box = Box3::new([0.0; 3], [14.0; 3]).unwrap();
    let phi = solid_fraction::<3>(&c.radii, Field3(&field_box).measure());
    // the front alone reaches about 0.56 in so small a box
    assert!(phi > 0.58, "{phi}");
}

/// A case the property above found: the last relaxation did not settle below the
/// clean-up's bound, and removing the smaller sphere of every pair over it left the
/// packing below the front alone. The clean-up now takes the fewest spheres that clear
/// the bound and the holes take back what fits.
#[test]
fn compaction_beats_the_front_in_a_box_of_side_12_1() {
    check(false, 12.102787535049123, 1.7323030658535759, 386).unwrap();
}

/// With too few settling rounds for the jam to go by the usual removals (three here, where
/// this box takes 9-13), the last rounds remove more, and the strict clean-up has little
/// left to take: without that, it took 542 spheres (the last fill gave some back) and left
/// the packing at 0.53, below the front alone (0.55).
#[test]
fn a_compaction_with_few_settling_rounds_still_beats_the_front() {
    let params = CompactParams { settle_max: 3, ..CompactParams::default() };
    let (front_fraction, c, _) = run_with(false, 14.0, 2.0, 1, &params);
    assert!(c.stats.settle_rounds <= 3);
    let n = c.centers.len();
    assert!(c.stats.removed_cleanup as usize * 100 <= n, "the clean-up removed {} of {n}", c.stats.removed_cleanup);
    let cube = Box3::new([0.0; 3], [14.0; 3]).unwrap();
    let phi = solid_fraction::<3>(&c.radii, Field3(&cube).measure());
    assert!(phi > front_fraction, "compacted {phi}, the front alone {front_fraction}");
}
