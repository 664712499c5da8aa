//! Tests of the XProtoSphere algorithm: the update rule (Eqs. 4-6), the insertion filter,
//! whole packings in 2D and 3D (no overlap, containment, determinism).

use super::cleanup::{regrow, relieve_worst};
use super::inflation::InflateLimits;
use super::insertion::{admissible, select, Candidate, InsertionRule};
use super::local::relax_round;
use super::prototype::{step_budget, Prototype, WalkContext};
use super::rounds::{pack_with, ROUND_STOP_OVERLAP};
use super::*;
use crate::dem::DemParams;
use crate::domain::{Box2, Circle};
use crate::domain3::{Box3, Domain3, Sphere3};
use crate::field::offset_distance;
use crate::field::{DiscreteField2, Field, Field3};
use crate::progress::NoProgress;
use crate::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use crate::spatial::sphere_index::SphereIndex;
use crate::spatial::Periodicity;
use crate::vector::{norm, sub};
use crate::{rng_from_seed, DVec2};
use rand::Rng as _;

fn uniform(lo: f64, hi: f64, dim: u8) -> Psd {
    Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min: lo, max: hi }, basis: Basis::Number }, dim)
        .unwrap()
}

fn params(relax: bool) -> XpsParams {
    XpsParams {
        insertions: 40,
        grid: 16,
        cooling_k: 0.01,
        radius_tolerance: 0.01,
        overlap_tolerance: 0.5,
        oddf: (0.04, 0.2),
        relax: relax.then_some(DemParams {
            steps: 300,
            stiffness: 1.0,
            damping: 0.2,
            restitution: 0.5,
            stop_overlap: RELAX_STOP_OVERLAP,
            stop_free: true,
            integrator: crate::dem::Integrator::Fire,
            fire_dt_max: crate::dem::fire::DT_MAX_REL,
            stall_steps: crate::dem::STALL_STEPS,
        }),
        inflate: super::INFLATE_DEFAULT,
        swap_tries: 0,
        local_reach: 0.0,
    }
}

#[test]
fn offset_field_is_the_distance_to_the_nearest_level() {
    let g = [1.0, 0.0, 0.0];
    for &(d, s) in &[(0.04, 0.1), (0.37, 0.1), (0.42, 0.1), (0.01, 0.3), (1.0, 0.25)] {
        let (o, go) = offset_distance(d, g, s);
        let lower = d - (d / s).floor() * s;
        let upper = (d / s).ceil() * s - d;
        assert!((o - d.min(lower).min(upper)).abs() < 1e-12, "d {d} s {s}: {o}");
        assert!(o <= d + 1e-15);
        // moving along the returned gradient increases the offset distance
        let (o2, _) = offset_distance(d + 1e-6 * go[0], g, s);
        assert!(o2 >= o - 1e-12, "d {d} s {s}");
    }
}

#[test]
fn a_prototype_walks_to_its_target_radius() {
    // Eq. 4 in an empty ball: the prototype reaches free radius r' (within tolerance)
    let ball = Sphere3::new([0.0; 3], 1.0).unwrap();
    let field = Field3(&ball);
    let index = SphereIndex::<3>::build([-1.0; 3], [1.0; 3], 0.1, 0.5, &[], &[]);
    let ctx = WalkContext {
        field: &field,
        index: &index,
        cooling_k: 0.01,
        radius_tolerance: 0.01,
        overlap: 0.0,
        budget: step_budget(0.01),
    };
    for &(target, start) in &[(0.3, [0.9, 0.0, 0.0]), (0.5, [0.0, 0.6, 0.0]), (0.2, [0.0, 0.0, 0.0])] {
        let (p, r) = ctx
            .walk(&Prototype { p: start, target, offset_spacing: None })
            .unwrap_or_else(|| panic!("{target} from {start:?} does not converge"));
        assert!((r / target - 1.0).abs() < 0.01, "target {target}: r {r}");
        assert!((ball.signed_distance(p) - r).abs() < 1e-12);
    }
    // a target larger than the container cannot converge
    assert!(ctx.walk(&Prototype { p: [0.0; 3], target: 1.5, offset_spacing: None }).is_none());
    // a prototype drawn outside (its cell only reaches into the container) starts inside
    for start in [[1.1, 0.0, 0.0], [0.0, -0.8, 0.8], [3.0, 3.0, 3.0]] {
        let (p, r) = ctx
            .walk(&Prototype { p: start, target: 0.3, offset_spacing: None })
            .unwrap_or_else(|| panic!("from {start:?} does not converge"));
        assert!((r / 0.3 - 1.0).abs() < 0.01 && (ball.signed_distance(p) - r).abs() < 1e-12, "from {start:?}: r {r}");
    }
}

#[test]
fn a_prototype_keeps_its_distance_to_inserted_spheres() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let centers = [[0.5, 0.5, 0.5]];
    let radii = [0.2];
    let index = SphereIndex::<3>::build([0.0; 3], [1.0; 3], 0.05, 0.2, &centers, &radii);
    let ctx = WalkContext {
        field: &field,
        index: &index,
        cooling_k: 0.01,
        radius_tolerance: 0.01,
        overlap: 0.0,
        budget: step_budget(0.01),
    };
    let (p, r) = ctx.walk(&Prototype { p: [0.5, 0.72, 0.5], target: 0.08, offset_spacing: None }).expect("converges");
    let gap = crate::vector::norm(&crate::vector::sub(&p, &centers[0])) - radii[0];
    assert!(gap >= r - 1e-12 && b.signed_distance(p) >= r - 1e-12);
    // with overlap ξ the sphere may end up to ξ r' inside the inserted one, never more
    let ctx = WalkContext { overlap: 0.5, ..ctx };
    let (p, r) = ctx.walk(&Prototype { p: [0.5, 0.72, 0.5], target: 0.08, offset_spacing: None }).expect("converges");
    let gap = crate::vector::norm(&crate::vector::sub(&p, &centers[0])) - radii[0];
    assert!(gap >= r - 0.5 * 0.08 - 1e-9, "gap {gap} r {r}");
}

#[test]
fn insertion_filter_sorts_and_rejects() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let c = |p: [f64; 3], r: f64, t: f64, id| Candidate { p, r, target: t, id };
    let cands = vec![
        c([0.3, 0.5, 0.5], 0.10, 0.10, 0),
        c([0.5, 0.5, 0.5], 0.15, 0.15, 1),  // largest: first
        c([0.7, 0.5, 0.5], 0.10, 0.12, 2),  // off target by 17%: rejected
        c([0.5, 0.5, 0.7], 0.10, 0.10, 3),  // overlaps 1 by 0.05 = 0.5 r
        c([0.95, 0.5, 0.5], 0.10, 0.10, 4), // outside the box
    ];
    let rule = InsertionRule {
        radius_tolerance: 0.01,
        overlap_tolerance: 0.0,
        r_min: 0.05,
        r_max: 0.2,
        containment_slack: 1e-6,
    };
    let mut cands = admissible(cands, &rule, &field);
    assert_eq!(cands.len(), 3, "off target and outside go first");
    let got = select(&mut cands, &rule, None);
    assert_eq!(got.len(), 1, "{got:?}"); // 0 touches 1 at gap 0.05? no: |0.3-0.5| = 0.2 < 0.25
    assert!((got[0].1 - 0.15).abs() < 1e-15);
    let rule = InsertionRule { overlap_tolerance: 0.6, ..rule };
    let got = select(&mut cands, &rule, None);
    let radii: Vec<f64> = got.iter().map(|g| g.1).collect();
    assert_eq!(radii, vec![0.15, 0.10, 0.10]);
}

fn assert_valid<const D: usize, F: Field<D>>(p: &XpsPacking<D>, field: &F, max_rel_overlap: f64) {
    assert!(!p.radii.is_empty());
    let s = crate::metrics::overlap_stats(&p.centers, &p.radii);
    assert!(s.max_rel <= max_rel_overlap, "overlap {}", s.max_rel);
    for (c, &r) in p.centers.iter().zip(&p.radii) {
        assert!(field.exact_distance(c) >= r * (1.0 - 1e-3), "sphere outside: d {} r {r}", field.exact_distance(c));
    }
}

#[test]
fn packs_a_box_without_overlap_or_relaxation() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let psd = uniform(0.06, 0.1, 3);
    let p = pack::<3, _>(&field, &psd, &params(false), &mut rng_from_seed(3), &NoProgress).unwrap();
    assert_valid(&p, &field, 1e-12);
    assert!(solid_fraction::<3>(&p.radii, 1.0) > 0.3);
}

#[test]
fn relaxed_packing_is_denser_and_clean() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let psd = uniform(0.06, 0.1, 3);
    let plain = pack::<3, _>(&field, &psd, &params(false), &mut rng_from_seed(3), &NoProgress).unwrap();
    let relaxed = pack::<3, _>(&field, &psd, &params(true), &mut rng_from_seed(3), &NoProgress).unwrap();
    assert_valid(&relaxed, &field, FINAL_OVERLAP_MAX);
    assert!(
        solid_fraction::<3>(&relaxed.radii, 1.0) > solid_fraction::<3>(&plain.radii, 1.0),
        "relaxation should densify"
    );
    // the figures per round: one entry a round; without inflation a round only adds (its
    // withdrawals take its own spheres), so the solid fraction never falls (but for the
    // rounding of a sum over spheres that each round sorts anew), and the last one is
    // where the rounds ended
    let s = &relaxed.stats;
    let sf = &s.solid_fraction_per_round;
    assert!(s.rounds > 1, "{} rounds", s.rounds);
    assert_eq!(sf.len(), s.rounds as usize);
    assert_eq!(s.inserted_per_round.len(), sf.len());
    assert!(sf.windows(2).all(|w| w[1] >= w[0] - 1e-12), "solid fraction per round {sf:?}");
    assert_eq!(sf.last().copied(), Some(s.solid_fraction_rounds));
}

#[test]
fn no_sphere_fills_nothing() {
    let sf = solid_fraction::<3>(&[], 1.0);
    assert!(sf == 0.0 && sf.is_sign_positive(), "solid fraction of no sphere {sf:?}");
    let r = [0.1, 0.2];
    let disks = solid_fraction::<2>(&r, 2.0);
    assert!((disks - std::f64::consts::PI * 0.05 / 2.0).abs() < 1e-15, "two disks fill {disks}");
}

#[test]
fn same_seed_same_spheres_whatever_the_threads() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let psd = uniform(0.06, 0.1, 3);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| pack::<3, _>(&field, &psd, &params(true), &mut rng_from_seed(11), &NoProgress).unwrap())
    };
    let a = run(1);
    let b2 = run(2);
    let c = run(2);
    assert_eq!(a.centers, b2.centers);
    assert_eq!(a.radii, b2.radii);
    assert_eq!(b2.centers, c.centers);
}

#[test]
fn packs_2d_box_and_circle() {
    let psd = uniform(1.0, 2.0, 2);
    let bx = Box2::new(DVec2::new(0.0, 0.0), DVec2::new(40.0, 30.0)).unwrap();
    let f = DiscreteField2::new(&bx, 160);
    let p = pack::<2, _>(&f, &psd, &params(true), &mut rng_from_seed(5), &NoProgress).unwrap();
    assert_valid(&p, &f, FINAL_OVERLAP_MAX);
    assert!(solid_fraction::<2>(&p.radii, 1200.0) > 0.3, "{}", solid_fraction::<2>(&p.radii, 1200.0));
    let circle = Circle::new(DVec2::new(0.0, 0.0), 20.0).unwrap();
    let f = DiscreteField2::new(&circle, 160);
    let p = pack::<2, _>(&f, &psd, &params(false), &mut rng_from_seed(5), &NoProgress).unwrap();
    assert_valid(&p, &f, 1e-12);
}

#[test]
fn cancelled_run_is_partial_and_consistent() {
    struct Stop;
    impl crate::progress::Progress for Stop {
        fn cancelled(&self) -> bool {
            true
        }
    }
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let p = pack::<3, _>(&field, &uniform(0.06, 0.1, 3), &params(true), &mut rng_from_seed(1), &Stop).unwrap();
    assert!(p.partial);
}

#[test]
fn bad_parameters_are_refused() {
    let mut p = params(true);
    p.radius_tolerance = 0.0;
    assert!(validate(&p).is_err());
    let mut p = params(true);
    p.oddf = (0.3, 0.1);
    assert!(validate(&p).is_err());
}

#[test]
fn inflation_grows_spheres_back_to_their_drawn_radii() {
    // a box of a few hundred spheres: the rounds insert radii / 1.08, the inflation grows
    // them to the distribution's range, without overlap, inside the box
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let psd = uniform(0.05, 0.08, 3);
    let mut with = params(true);
    with.inflate = 1.08;
    let p = pack::<3, _>(&field, &psd, &with, &mut rng_from_seed(4), &NoProgress).unwrap();
    assert_valid(&p, &field, FINAL_OVERLAP_MAX);
    assert_eq!(p.stats.inflate_reached, 1.0);
    assert!(p.stats.inflate_stages > 0);
    let eps = 1e-9;
    assert!(p.radii.iter().all(|&r| r >= 0.05 * (1.0 - eps) && r <= 0.08 * (1.0 + eps)), "radii outside [0.05, 0.08]");
    let bhd = crate::psd::fidelity(&psd, &p.radii).and_then(|f| f.bhattacharyya).unwrap();
    assert!(bhd < 0.05, "BHD {bhd}");
    // (whether it is denser than the paper's protocol depends on the container's size in
    // spheres: BENCHMARKS.md; a floor here)
    let fp = solid_fraction::<3>(&p.radii, 1.0);
    assert!(fp > 0.5, "solid fraction {fp}");
    // without inflation nothing is scaled
    let mut without = params(true);
    without.inflate = 1.0;
    let q = pack::<3, _>(&field, &psd, &without, &mut rng_from_seed(4), &NoProgress).unwrap();
    assert_eq!(q.stats.inflate_stages, 0);
    assert_valid(&q, &field, FINAL_OVERLAP_MAX);
}

#[test]
fn inflation_factor_is_checked() {
    for bad in [0.99, INFLATE_MAX + 0.01, f64::NAN] {
        let mut p = params(true);
        p.inflate = bad;
        assert!(validate(&p).is_err(), "inflate {bad} accepted");
    }
}

#[test]
fn a_jammed_inflation_stops_growing_until_it_has_room() {
    // a narrow distribution inflated 1.25x: the rounds at radii / 1.25 hold more volume
    // than jammed spheres at the drawn radii can, so the inflation jams long before the
    // end. A few hundred spheres relax out of it within a stage's retries (only large
    // packings stay jammed, BENCHMARKS.md); here relaxations are short and there are no
    // retries, so that the holding stages are what clears the jam. A stage
    // left jammed must not be grown again (that only compresses the packing until the
    // clean-up loses most of it)
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let psd = uniform(0.07, 0.075, 3);
    let mut p = params(true);
    p.inflate = 1.25;
    p.relax.as_mut().unwrap().steps = 80;
    // (limits of its own: 80-step final relaxations clear what a 1e-3 hold leaves)
    let lim = InflateLimits { jammed: 1e-3, hold: 1e-3, retries: 0, holds_max: 1000, remove_share: 0.005 };
    let k = pack_with::<3, _>(&field, &psd, &p, lim, &mut rng_from_seed(2), &NoProgress).unwrap();
    assert_valid(&k, &field, FINAL_OVERLAP_MAX);
    let s = &k.stats;
    assert_eq!(s.inflate_reached, 1.0);
    assert!(s.inflate_held > 0, "no stage held");
    assert!(s.inflate_held < lim.holds_max);
    assert_eq!(s.inflate_max_overlap_per_stage.len(), s.inflate_stages as usize);
    let last = *s.inflate_max_overlap_per_stage.last().unwrap();
    assert!(last <= lim.hold, "the inflation ended at overlap {last}");
    let fp = solid_fraction::<3>(&k.radii, 1.0);
    assert!(fp > 0.5, "solid fraction {fp} (removed {}, refilled {})", s.removed_overlapping, s.refilled);
    assert!(s.removed_overlapping <= 2, "the clean-up removed {}", s.removed_overlapping);
}

#[test]
fn morton_keys_interleave_the_cell_coordinates() {
    assert_eq!(crate::spatial::morton([1u64, 0, 0]), 1);
    assert_eq!(crate::spatial::morton([0u64, 1, 0]), 2);
    assert_eq!(crate::spatial::morton([0u64, 0, 1]), 4);
    assert_eq!(crate::spatial::morton([3u64, 0, 0]), 0b1001);
    assert_eq!(crate::spatial::morton([1u64, 1]), 0b11);
    assert_eq!(crate::spatial::morton([2u64, 1]), 0b110);
    // neighbouring cells of a 2x2x2 block come before the next block
    assert!(crate::spatial::morton([1u64, 1, 1]) < crate::spatial::morton([2u64, 0, 0]));
}

#[test]
fn sizes_follow_the_distribution_inside_its_bins() {
    // distribution A's three bins: with only those bins as quotas, the largest candidates
    // won each bin and the mean sphere volume came out 1.41 times the target's (KS 0.16);
    // with the fine bins 1.16 (KS 0.11: the removals at jamming take small spheres), 1.20
    // and 0.131 after the smaller removals at jamming, 1.21 and 0.142 with the final
    // passes' shrinks (SHRINK_MARGIN: radii up to 1% smaller, which moves the number CDF
    // by up to 0.018 here)
    let spec = PsdSpec {
        distribution: RadiusDistribution::Histogram {
            edges: vec![0.003, 0.006, 0.010, 0.015],
            weights: vec![0.9, 0.09, 0.01],
        },
        basis: Basis::Number,
    };
    let psd = Psd::new(spec, 3).unwrap();
    let b = Box3::new([0.0; 3], [0.12; 3]).unwrap();
    let p = XpsParams { grid: 0, ..params(true) };
    let out = pack::<3, _>(&Field3(&b), &psd, &p, &mut rng_from_seed(5), &NoProgress).unwrap();
    let f = crate::psd::fidelity(&psd, &out.radii).unwrap();
    assert!(out.radii.len() > 1000, "{}", out.radii.len());
    assert!(f.ks_number.unwrap() < 0.15, "{f:?}");
    assert!((f.mean_measure_ratio - 1.0).abs() < 0.25, "{f:?}");
    assert!(f.bhattacharyya.unwrap() < 5e-3, "{f:?}");
}

#[test]
fn spheres_across_the_wall_are_moved_inside_or_removed() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&b);
    let centers = vec![[0.5, 0.5, 0.5], [0.05, 0.5, 0.5], [0.5, 0.99, 0.5], [0.5, 0.5, 0.5]];
    let radii = vec![0.1, 0.1, 0.1, 0.6];
    let (c, r, outside, removed) = push_inside(centers, radii, &field);
    // the first stays, the next two are moved in, the last cannot fit at all
    assert_eq!((outside, removed), (3, 1));
    assert_eq!(r, vec![0.1, 0.1, 0.1]);
    assert_eq!(c[0], [0.5, 0.5, 0.5]);
    for (p, &ri) in c.iter().zip(&r) {
        assert!(field.sdf_exact(p).0 >= ri * (1.0 - CONTAINMENT_SLACK), "{p:?}");
    }
}

/// The final passes' relief: a pair within the shrink budget gives up its overlap with
/// both spheres, a pair beyond it loses its smaller sphere, floors hold, and every pair
/// that overlapped either lost a sphere or no longer overlaps (random clusters).
#[test]
fn relief_shrinks_within_the_budget_or_removes_the_smaller() {
    // rel overlap 0.4%, budget 1%: both shrink, nothing goes
    let mut c = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 2.0 * (1.0 - 0.004)]];
    let mut r = vec![1.0, 1.0];
    let mut start: Vec<(f64, f64)> = r.iter().map(|&r| (0.99 * r, r)).collect();
    let (shrunk, removed) = relieve_worst(&mut c, &mut r, &mut start, 1e-4, 0.5, &Periodicity::open());
    assert_eq!((shrunk, removed), (2, 0));
    assert!(r[0] + r[1] < norm(&sub(&c[0], &c[1])), "still overlapping: {r:?}");
    assert!(r.iter().zip(&start).all(|(r, s)| *r >= s.0));
    // rel overlap 3% between a small and a large sphere: the small one goes
    let mut c = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 1.5 * (1.0 - 0.03)]];
    let mut r = vec![1.0, 0.5];
    let mut start: Vec<(f64, f64)> = r.iter().map(|&r| (0.99 * r, r)).collect();
    let (shrunk, removed) = relieve_worst(&mut c, &mut r, &mut start, 1e-4, 0.5, &Periodicity::open());
    assert_eq!((shrunk, removed, r.clone(), start.len()), (0, 1, vec![1.0], 1));

    let mut rng = rng_from_seed(7);
    for case in 0..40 {
        let n = 30 + case * 5;
        let mut c: Vec<[f64; 3]> = (0..n).map(|_| std::array::from_fn(|_| rng.random::<f64>() * 6.0)).collect();
        let mut r: Vec<f64> = (0..n).map(|_| 0.5 + 0.5 * rng.random::<f64>()).collect();
        let tol = 0.005 + 0.03 * rng.random::<f64>();
        let mut start: Vec<(f64, f64)> = r.iter().map(|&r| ((1.0 - tol) * r, r)).collect();
        // a tag per sphere to follow it through the filter
        start.iter_mut().enumerate().for_each(|(k, s)| s.1 = k as f64);
        let tags_before = start.clone();
        let (c0, r0) = (c.clone(), r.clone());
        let (_, removed) = relieve_worst(&mut c, &mut r, &mut start, 1e-4, 1.0, &Periodicity::open());
        let kept: Vec<usize> = start.iter().map(|s| s.1 as usize).collect();
        assert_eq!(kept.len() + removed as usize, n);
        let mut at = vec![usize::MAX; n];
        kept.iter().enumerate().for_each(|(new, &old)| at[old] = new);
        for (new, &old) in kept.iter().enumerate() {
            assert_eq!(c[new], c0[old]);
            assert!(r[new] <= r0[old] && r[new] >= tags_before[old].0, "case {case}: floor broken");
        }
        for i in 0..n {
            for j in i + 1..n {
                let d = norm(&sub(&c0[i], &c0[j]));
                if (r0[i] + r0[j] - d) / (r0[i] + r0[j]) <= 1e-4 || at[i] == usize::MAX || at[j] == usize::MAX {
                    continue;
                }
                assert!(r[at[i]] + r[at[j]] < d, "case {case}: pair {i},{j} kept and still overlapping");
            }
        }
    }
}

/// Brute-force energy of [`swap`]: `Σ (δ / (r_i + r_j))²` over pairs, `(δ_w / 2 r)²` at the walls.
fn swap_energy<F: Field<3>>(c: &[[f64; 3]], r: &[f64], field: &F) -> f64 {
    let mut e = 0.0;
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let (d, s) = (norm(&sub(&c[i], &c[j])), r[i] + r[j]);
            if d < s {
                e += ((s - d) / s).powi(2);
            }
        }
        let w = field.sdf(&c[i]).0;
        if w < r[i] {
            e += ((r[i] - w) / (2.0 * r[i])).powi(2);
        }
    }
    e
}

/// Radius swaps: a large sphere squeezed between two others trades radii with a small one
/// rattling in a roomy cage; over random clusters the radii stay the same multiset, the
/// centres do not move and the energy never rises; same seed, same swaps on any thread
/// count.
#[test]
fn swaps_keep_the_radii_and_lower_the_energy() {
    let b = Box3::new([0.0; 3], [10.0; 3]).unwrap();
    let field = Field3(&b);
    // sphere 0 (radius 1) between 1 and 2 with 0.8 of room; sphere 3 (radius 0.5) alone
    let c = vec![[5.0, 5.0, 5.0], [5.0, 5.0, 4.0], [5.0, 5.0, 6.0], [5.0, 5.0, 8.0]];
    let mut r = vec![1.0, 0.2, 0.2, 0.5];
    let before = swap_energy(&c, &r, &field);
    let st = swap::swap_sweep(&c, &mut r, &field, 64, &mut rng_from_seed(1));
    assert_eq!(st.swapped, 1);
    assert_eq!(r, vec![0.5, 0.2, 0.2, 1.0]);
    assert!(before > 0.0 && swap_energy(&c, &r, &field) == 0.0);

    let mut rng = rng_from_seed(11);
    for case in 0..30 {
        let n = 40 + case * 7;
        let c: Vec<[f64; 3]> = (0..n).map(|_| std::array::from_fn(|_| 0.3 + rng.random::<f64>() * 4.0)).collect();
        let r0: Vec<f64> = (0..n).map(|_| 0.2 + 0.5 * rng.random::<f64>()).collect();
        let field = Field3(&Box3::new([0.0; 3], [4.6; 3]).unwrap());
        let mut r = r0.clone();
        let seed = rng.random::<u64>();
        let st = swap::swap_sweep(&c, &mut r, &field, swap::SWAP_TRIES, &mut rng_from_seed(seed));
        let (e0, e1) = (swap_energy(&c, &r0, &field), swap_energy(&c, &r, &field));
        assert!(e1 <= e0 * (1.0 + 1e-12), "case {case}: energy rose from {e0} to {e1}");
        assert!(st.swapped == 0 || e1 < e0, "case {case}: {} swaps, no gain", st.swapped);
        let (mut a, mut b) = (r0.clone(), r.clone());
        a.sort_by(f64::total_cmp);
        b.sort_by(f64::total_cmp);
        assert_eq!(a, b, "case {case}: the radii changed");
        // the proposals are evaluated in parallel: any thread count, the same swaps
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut again = r0.clone();
            pool.install(|| swap::swap_sweep(&c, &mut again, &field, swap::SWAP_TRIES, &mut rng_from_seed(seed)));
            assert_eq!(again, r, "case {case}: not deterministic on {threads} threads");
        }
    }
}

/// The contact bound on the partners of a swap only skips evaluations that could not win:
/// over random compressed clusters (many spheres, radii 1:4, with and without walls in
/// reach), the same swaps with the bound as without it.
#[test]
fn the_swap_bound_keeps_the_swaps() {
    let mut rng = rng_from_seed(29);
    let mut swapped = 0;
    for case in 0..24 {
        let n = 150 + case * 20;
        let side = 3.0 + 0.05 * case as f64;
        let c: Vec<[f64; 3]> = (0..n).map(|_| std::array::from_fn(|_| rng.random::<f64>() * side)).collect();
        let r0: Vec<f64> = (0..n).map(|_| 0.1 + 0.3 * rng.random::<f64>().powi(2)).collect();
        let field = Field3(&Box3::new([0.0; 3], [side; 3]).unwrap());
        let seed = rng.random::<u64>();
        let (mut a, mut b) = (r0.clone(), r0.clone());
        let sa = swap::sweep(&c, &mut a, &field, swap::SWAP_TRIES, &mut rng_from_seed(seed), true);
        let sb = swap::sweep(&c, &mut b, &field, swap::SWAP_TRIES, &mut rng_from_seed(seed), false);
        assert_eq!(a, b, "case {case}: the bound changed the swaps");
        assert_eq!(sa.swapped, sb.swapped);
        swapped += sa.swapped;
    }
    assert!(swapped > 100, "too few swaps to test the bound: {swapped}");
}

/// Regrowth: two spheres with a gap close it (each by half) up to their caps; over random
/// clusters nothing grows past its cap or the wall, nothing shrinks, and no pair that did
/// not overlap comes to overlap.
#[test]
fn regrowth_fills_gaps_within_the_caps() {
    let b = Box3::new([0.0; 3], [10.0; 3]).unwrap();
    let field = Field3(&b);
    let c = vec![[5.0, 5.0, 4.0], [5.0, 5.0, 6.0]];
    let mut r = vec![0.9, 0.9];
    let (grown, before, after) = regrow(&c, &mut r, &[1.5, 0.95], &field);
    assert_eq!(grown, 2);
    assert!(after > before);
    assert!(r[1] <= 0.95 && r[1] > 0.95 - 1e-12, "{r:?}");
    // sphere 0 takes half the gap left at each pass: 0.05 / 2^11 is left after 12
    assert!(r[0] + r[1] < 2.0 && r[0] + r[1] > 2.0 - 0.05 / 2f64.powi(10), "{r:?}");

    let mut rng = rng_from_seed(5);
    for case in 0..30 {
        let n = 30 + case * 6;
        let c: Vec<[f64; 3]> = (0..n).map(|_| std::array::from_fn(|_| 0.2 + rng.random::<f64>() * 4.2)).collect();
        let r0: Vec<f64> = (0..n).map(|_| 0.2 + 0.3 * rng.random::<f64>()).collect();
        let caps: Vec<f64> = r0.iter().map(|&r| r * (1.0 + 0.05 * rng.random::<f64>())).collect();
        let field = Field3(&Box3::new([0.0; 3], [4.6; 3]).unwrap());
        let mut r = r0.clone();
        regrow(&c, &mut r, &caps, &field);
        for i in 0..n {
            assert!(r[i] >= r0[i] && r[i] <= caps[i], "case {case}: sphere {i} out of [r, cap]");
            let w = field.sdf_exact(&c[i]).0;
            assert!(w >= r0[i] || r[i] == r0[i], "case {case}: sphere {i} grew across the wall");
            assert!(r[i] <= w.max(r0[i]), "case {case}: sphere {i} grew past the wall");
            for j in i + 1..n {
                let d = norm(&sub(&c[i], &c[j]));
                if d >= r0[i] + r0[j] {
                    assert!(r[i] + r[j] <= d, "case {case}: pair {i},{j} made to overlap");
                }
            }
        }
    }
}

/// Every pair of `centers` overlapping, brute force: the largest relative overlap.
fn brute_max_overlap<const D: usize>(centers: &[[f64; D]], radii: &[f64]) -> f64 {
    let mut m = 0.0f64;
    for i in 0..centers.len() {
        for j in i + 1..centers.len() {
            let s = radii[i] + radii[j];
            m = m.max((s - norm(&sub(&centers[i], &centers[j]))) / s);
        }
    }
    m
}

/// `m`³ spheres of radius `r` on a cubic lattice of `spacing` from `first` on every axis.
fn cubic_lattice(m: usize, spacing: f64, first: f64, r: f64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let at = |a: usize| first + spacing * a as f64;
    let c: Vec<[f64; 3]> = (0..m * m * m).map(|q| [at(q / (m * m)), at(q / m % m), at(q % m)]).collect();
    let n = c.len();
    (c, vec![r; n])
}

fn round_dem() -> DemParams {
    DemParams { stop_overlap: ROUND_STOP_OVERLAP, ..params(true).relax.unwrap() }
}

#[test]
fn a_round_relaxes_only_around_its_fresh_spheres() {
    // a cubic lattice of spheres 0.001 apart, and three fresh spheres each a little too big
    // for the hole at the centre of a lattice cube
    let b = Box3::new([0.0; 3], [0.6; 3]).unwrap();
    let f = Field3(&b);
    let (mut c, mut r) = cubic_lattice(15, 0.04, 0.02, 0.0195);
    let fresh_from = c.len();
    for h in [[3, 4, 5], [9, 9, 2], [6, 11, 10]] {
        c.push(h.map(|a| 0.04 + 0.04 * a as f64));
        r.push(0.0158);
    }
    let start = c.clone();
    let before = brute_max_overlap(&c, &r);
    let mut stats = XpsStats::default();
    // off: the whole packing
    let mut whole = c.clone();
    let off = relax_round(&mut whole, &r, (fresh_from, 0.0), &f, &round_dem(), &NoProgress, &mut stats);
    assert_eq!((stats.local_relaxations, off.moving as usize), (0, c.len()));
    let st = relax_round(&mut c, &r, (fresh_from, 2.0), &f, &round_dem(), &NoProgress, &mut stats);
    assert_eq!((stats.local_relaxations, stats.local_escapes), (1, 0));
    // only the fresh spheres and the lattice spheres around them moved
    let moved = c.iter().zip(&start).filter(|(a, b)| a != b).count();
    assert!(moved > 3 && moved <= 3 * 9, "{moved} spheres moved");
    assert!((st.moving as usize) < c.len() / 10, "{} free spheres", st.moving);
    // what the local relaxation reports is the whole packing's largest overlap (nothing
    // outside its region was missed), and it went down
    let after = brute_max_overlap(&c, &r);
    assert_eq!(after.to_bits(), st.max_overlap_end.to_bits(), "whole {after}, local {}", st.max_overlap_end);
    assert!(after < 0.01 * before, "largest overlap {before} -> {after}");
    for (p, &ri) in c.iter().zip(&r) {
        assert!(b.signed_distance(*p) >= ri * (1.0 - 1e-6), "a sphere left the box");
    }
}

#[test]
fn a_local_relaxation_that_moves_too_far_relaxes_everything() {
    // spheres 0.05 apart, and two fresh ones on top of one of them: the three fly apart
    // by more than the shell, so the whole packing is relaxed after the local run
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (mut c, mut r) = cubic_lattice(12, 0.05, 0.1, 0.01);
    let fresh_from = c.len();
    let p = c[6 * 144 + 6 * 12 + 6];
    c.push([p[0] + 1e-4, p[1], p[2]]);
    c.push([p[0], p[1] + 1e-4, p[2]]);
    r.extend([0.01, 0.01]);
    let mut stats = XpsStats::default();
    let st = relax_round(&mut c, &r, (fresh_from, 2.0), &f, &round_dem(), &NoProgress, &mut stats);
    assert_eq!((stats.local_relaxations, stats.local_escapes), (1, 1));
    assert_eq!(st.moving as usize, c.len(), "the second relaxation moves every sphere");
    let after = brute_max_overlap(&c, &r);
    assert!(after <= ROUND_STOP_OVERLAP, "overlap left {after}");
    assert_eq!(after.to_bits(), st.max_overlap_end.to_bits());
}
