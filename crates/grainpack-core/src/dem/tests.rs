//! Tests of the relaxation: energy decreases, overlaps are resolved where room allows, and
//! no sphere leaves the container.

use super::relaxation::top_two;
use super::*;
use crate::domain3::{Box3, Domain3, MeshSdf, Sphere3};
use crate::field::Field;
use crate::field::Field3;
use crate::progress::NoProgress;
use crate::vector::{norm, sub};

fn params(steps: u32) -> DemParams {
    DemParams {
        steps,
        stiffness: 1.0,
        damping: 0.2,
        restitution: 0.5,
        stop_overlap: 1e-9,
        stop_free: true,
        integrator: Integrator::Paper,
        fire_dt_max: fire::DT_MAX_REL,
        stall_steps: STALL_STEPS,
    }
}

/// A stream of numbers uniform in `[0, 1)` from `seed` (a fixed generator: the tests'
/// spheres do not change with the `rand` crate).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A cluster of strongly overlapping spheres in a box with room to spare.
fn cluster(n: usize) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut x = Vec::new();
    let mut r = Vec::new();
    let mut next = uniform(12345u64);
    for _ in 0..n {
        x.push([0.4 + 0.2 * next(), 0.4 + 0.2 * next(), 0.4 + 0.2 * next()]);
        r.push(0.04 + 0.03 * next());
    }
    (x, r)
}

#[test]
fn energy_decreases_and_overlaps_resolve() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = cluster(60);
    let mut relax = Relaxation::new(x, &r, &f, params(20_000));
    let e0 = relax.energy();
    let m0 = relax.max_overlap();
    let st = relax.run(&NoProgress);
    assert!(st.energy_end < 1e-3 * e0, "energy {e0} -> {}", st.energy_end);
    assert!(st.max_overlap_end < 1e-6 * m0.max(1.0), "overlap {m0} -> {}", st.max_overlap_end);
}

#[test]
fn no_sphere_leaves_the_container() {
    let ball = Sphere3::new([0.5; 3], 0.5).unwrap();
    let f = Field3(&ball);
    // a crowded ball: overlaps cannot all resolve, walls are pushed hard
    let (x, r) = cluster(300);
    let x: Vec<[f64; 3]> = x.iter().map(|p| [p[0] * 1.5 - 0.25, p[1] * 1.5 - 0.25, p[2] * 1.5 - 0.25]).collect();
    let mut relax = Relaxation::new(x, &r, &f, params(2000));
    for _ in 0..2000 {
        relax.step();
        for (p, &ri) in relax.x.iter().zip(&r) {
            assert!(
                ball.signed_distance(*p) >= ri * (1.0 - 1e-6) - 1e-12,
                "sphere left: d {} r {ri}",
                ball.signed_distance(*p)
            );
        }
    }
}

#[test]
fn energy_never_grows_much_step_to_step() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = cluster(40);
    let mut relax = Relaxation::new(x, &r, &f, params(1));
    let mut e = relax.energy();
    let e0 = e;
    for _ in 0..500 {
        relax.step();
        let e2 = relax.energy();
        assert!(e2 <= e + 0.05 * e0, "energy jumped {e} -> {e2}");
        e = e2;
    }
    assert!(e < e0);
}

#[test]
fn two_dimensional_relaxation_works_too() {
    use crate::domain::Box2;
    use crate::field::DiscreteField2;
    use crate::DVec2;
    let b = Box2::new(DVec2::new(0.0, 0.0), DVec2::new(10.0, 10.0)).unwrap();
    let f = DiscreteField2::new(&b, 64);
    let x = vec![[5.0, 5.0], [5.5, 5.0], [5.0, 5.6]];
    let r = vec![0.5, 0.5, 0.5];
    let mut relax = Relaxation::new(x, &r, &f, params(20_000));
    let st = relax.run(&NoProgress);
    assert!(st.max_overlap_end < 1e-9);
}

/// `n` random spheres (radii 0.02-0.04) in the unit box up to solid fraction `phi`.
fn random_box_packing(phi: f64, seed: u64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut next = uniform(seed);
    let (mut x, mut r, mut vol) = (Vec::new(), Vec::new(), 0.0);
    while vol < phi {
        let ri = 0.02 + 0.02 * next();
        x.push([ri + (1.0 - 2.0 * ri) * next(), ri + (1.0 - 2.0 * ri) * next(), ri + (1.0 - 2.0 * ri) * next()]);
        r.push(ri);
        vol += 4.0 / 3.0 * std::f64::consts::PI * ri * ri * ri;
    }
    (x, r)
}

fn with(integrator: Integrator, steps: u32) -> DemParams {
    DemParams { integrator, ..params(steps) }
}

#[test]
fn fire_resolves_overlaps_and_keeps_spheres_inside() {
    let ball = Sphere3::new([0.5; 3], 0.5).unwrap();
    let f = Field3(&ball);
    let (x, r) = cluster(300);
    let x: Vec<[f64; 3]> = x.iter().map(|p| [p[0] * 1.5 - 0.25, p[1] * 1.5 - 0.25, p[2] * 1.5 - 0.25]).collect();
    let mut relax = Relaxation::new(x, &r, &f, with(Integrator::Fire, 1));
    let e0 = relax.energy();
    for _ in 0..1500 {
        relax.step();
        for (p, &ri) in relax.x.iter().zip(&r) {
            assert!(
                ball.signed_distance(*p) >= ri * (1.0 - 1e-6) - 1e-12,
                "sphere left: d {} r {ri}",
                ball.signed_distance(*p)
            );
        }
    }
    assert!(relax.energy() < 1e-3 * e0, "energy {e0} -> {}", relax.energy());
    // a loose cluster in a big box: every overlap goes
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let fb = Field3(&b);
    let (x, r) = cluster(60);
    let mut relax = Relaxation::new(x, &r, &fb, with(Integrator::Fire, 20_000));
    let st = relax.run(&NoProgress);
    assert!(st.max_overlap_end < 1e-9, "overlap left {}", st.max_overlap_end);
    assert!(st.steps < 2000, "FIRE took {} steps", st.steps);
}

#[test]
fn fire_step_stays_under_its_ceiling() {
    // the cap binds: with the default ceiling the step grows past 1.2 stable steps, with a
    // ceiling of 1.2 never, and both still resolve the overlaps (random spheres at solid
    // fraction 0.55)
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let fb = Field3(&b);
    let (x, r) = random_box_packing(0.55, 99);
    let mut largest = Vec::new();
    for dt_max in [fire::DT_MAX_REL, 1.2] {
        let mut relax =
            Relaxation::new(x.clone(), &r, &fb, DemParams { fire_dt_max: dt_max, ..with(Integrator::Fire, 1) });
        let mut top = 0.0f64;
        for _ in 0..2000 {
            relax.step();
            top = top.max(relax.fire_dt / relax.dt());
            assert!(relax.fire_dt <= dt_max * relax.dt() * (1.0 + 1e-12), "step {} over {dt_max}", relax.fire_dt);
        }
        assert!(relax.max_overlap() < 1e-6, "overlap left {} with dt_max {dt_max}", relax.max_overlap());
        largest.push(top);
    }
    assert!(largest[0] > 1.2, "the default ceiling never bound: largest step {}", largest[0]);
}

#[test]
fn a_warm_start_goes_on_at_the_step_reached() {
    // random spheres past jamming (solid fraction 0.64) relaxed 400 steps, then relaxed on
    // from those positions at rest, as the compaction's settles go on: a warm start keeps
    // the step the first run had grown to through its first restarts (a cold one begins at
    // 1 and is cut to half on the first), and in 40 steps it lowers the mean overlap by a
    // quarter more than the cold start does (about 1.6 times as much here)
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let fb = Field3(&b);
    let (x, r) = random_box_packing(0.64, 5);
    let p = with(Integrator::Fire, 1);
    let mut first = Relaxation::new(x, &r, &fb, p);
    for _ in 0..400 {
        first.step();
    }
    let reached = first.fire_dt_rel();
    assert!(reached > 1.5, "the first run's step only grew to {reached}");
    let on = |warm: bool| {
        let mut relax = Relaxation::new(first.x.clone(), &r, &fb, p);
        if warm {
            relax.warm_start(reached);
        }
        relax.step();
        let after_one = relax.fire_dt_rel();
        for _ in 1..40 {
            relax.step();
        }
        (after_one, relax.mean_overlap())
    };
    let ((warm_dt, warm), (cold_dt, cold)) = (on(true), on(false));
    assert!((warm_dt - reached).abs() < 1e-12 * reached, "warm start's step {warm_dt} against {reached}");
    assert!((cold_dt - 0.5).abs() < 1e-12, "cold start's step {cold_dt}");
    let m0 = first.mean_overlap();
    assert!(m0 - warm > 1.25 * (m0 - cold), "mean overlap {m0:e}, after 40 steps: warm {warm:e}, cold {cold:e}");
    // and the clamp: a warm start stays inside FIRE's range
    let mut relax = Relaxation::new(first.x.clone(), &r, &fb, p);
    relax.warm_start(0.0);
    assert!((relax.fire_dt_rel() - fire::DT_MIN_REL).abs() < 1e-12);
    relax.warm_start(1e9);
    assert!((relax.fire_dt_rel() - p.fire_dt_max).abs() < 1e-12 * p.fire_dt_max);
}

#[test]
fn fire_compacts_a_crowded_box_faster_than_eq8() {
    // random spheres at solid fraction 0.55 (below jamming): after the same number of
    // steps FIRE leaves overlaps at least 10 times smaller than the paper's damping (about
    // 30 times here)
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = random_box_packing(0.55, 99);
    let run = |integ| {
        let mut relax = Relaxation::new(x.clone(), &r, &f, with(integ, 1));
        for _ in 0..1000 {
            relax.step();
        }
        relax.max_overlap()
    };
    let (fire, paper) = (run(Integrator::Fire), run(Integrator::Paper));
    assert!(fire < 0.1 * paper && fire < 1e-6, "FIRE {fire:e}, Eq. 8 {paper:e}");
}

#[test]
fn relaxation_does_not_depend_on_the_thread_count() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = random_box_packing(0.5, 7);
    let run = |threads: usize, integ| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut relax = Relaxation::new(x.clone(), &r, &f, with(integ, 300));
            relax.run(&NoProgress);
            relax.x
        })
    };
    for integ in [Integrator::Fire, Integrator::Paper] {
        let one = run(1, integ);
        let three = run(3, integ);
        assert!(
            one.iter().zip(&three).all(|(a, b)| a.iter().zip(b).all(|(u, v)| u.to_bits() == v.to_bits())),
            "{integ:?}"
        );
    }
}

#[test]
fn a_jammed_relaxation_stops_once_its_overlap_stalls() {
    // random spheres at solid fraction 0.8 in the unit box cannot all fit: FIRE stalls with
    // overlaps left, and the stall rule ends the run long before its step budget
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = random_box_packing(0.8, 5);
    let budget = 20_000;
    let mut relax = Relaxation::new(x.clone(), &r, &f, with(Integrator::Fire, budget));
    let st = relax.run_with_tail(&NoProgress, 0, true);
    assert!(st.steps >= STALL_STEPS && st.steps < budget / 2, "stopped after {} steps", st.steps);
    assert!(st.max_overlap_end > 1e-3, "a box this full cannot clear its overlaps: {}", st.max_overlap_end);
    // the same steps one by one: over the last STALL_STEPS the largest overlap (at each
    // check) never fell by STALL_GAIN below the best before them
    let mut twin = Relaxation::new(x.clone(), &r, &f, with(Integrator::Fire, budget));
    let mut checks = Vec::new();
    for s in 1..=st.steps {
        twin.step();
        if s % CHECK_EVERY == 0 {
            checks.push((s, twin.max_overlap()));
        }
    }
    assert_eq!(twin.max_overlap().to_bits(), st.max_overlap_end.to_bits());
    let before =
        checks.iter().filter(|c| c.0 <= st.steps - STALL_STEPS).map(|c| c.1).fold(st.max_overlap_start, f64::min);
    for &(s, m) in checks.iter().filter(|c| c.0 > st.steps - STALL_STEPS) {
        assert!(m >= before * (1.0 - STALL_GAIN), "step {s}: {m} fell below {before} (it was still improving)");
    }
    // without the stall rule the same relaxation spends its whole budget
    let mut full = Relaxation::new(x, &r, &f, with(Integrator::Fire, st.steps + 500));
    assert_eq!(full.run_with_tail(&NoProgress, 0, false).steps, st.steps + 500);
}

#[test]
fn held_spheres_push_but_never_move() {
    // a crowded cluster with every other sphere held: the held ones stay put to the bit
    // though they are pushed hard, the others move, and the overlaps among the held ones
    // (which nothing can resolve) are left out of the largest overlap
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = cluster(80);
    let held: Vec<bool> = (0..x.len()).map(|i| i % 2 == 0).collect();
    let mut relax = Relaxation::holding(x.clone(), &r, &f, with(Integrator::Fire, 3000), held.clone());
    let st = relax.run(&NoProgress);
    assert_eq!(st.moving as usize, x.len() / 2);
    for (i, (a, b)) in x.iter().zip(&relax.x).enumerate() {
        assert_eq!(held[i], a == b, "sphere {i} (held: {})", held[i]);
    }
    let mut held_pairs = 0.0f64;
    let mut others = 0.0f64;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let s = r[i] + r[j];
            let rel = (s - norm(&sub(&relax.x[i], &relax.x[j]))) / s;
            if held[i] && held[j] {
                held_pairs = held_pairs.max(rel);
            } else {
                others = others.max(rel);
            }
        }
    }
    assert!(held_pairs > 0.1, "the held spheres overlap each other: {held_pairs}");
    assert_eq!(others.max(0.0).to_bits(), st.max_overlap_end.to_bits(), "{others} against {}", st.max_overlap_end);
}

/// The largest overlap the run's checks take from a step's gathering of forces is
/// `max_overlap`'s, and `overlaps` is `max_overlap` and `mean_overlap`, to the bit: open
/// and periodic, with held spheres, as the packing moves.
#[test]
fn the_gathered_overlap_is_max_overlap() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let boxed = Field3(&b);
    let cell = crate::field::PeriodicField::new([0.0; 3], [1.0; 3]).unwrap();
    for seed in 1..4u64 {
        let (x, r) = random_box_packing(0.45, seed);
        let held: Vec<bool> = (0..x.len()).map(|i| (i as u64 + seed) % 5 == 0).collect();
        let mut a = Relaxation::holding(x.clone(), &r, &boxed, with(Integrator::Fire, 100), held.clone());
        let mut p = Relaxation::holding(x, &r, &cell, with(Integrator::Fire, 100), held);
        for step in 0..40 {
            for m in [a.max_overlap(), p.max_overlap()] {
                assert!(m > 0.0, "seed {seed}, step {step}: nothing overlaps");
            }
            assert_eq!(a.gather_with::<true>().1.to_bits(), a.max_overlap().to_bits(), "seed {seed}, step {step}");
            assert_eq!(p.gather_with::<true>().1.to_bits(), p.max_overlap().to_bits(), "seed {seed}, step {step}");
            for (both, max, mean) in
                [(a.overlaps(), a.max_overlap(), a.mean_overlap()), (p.overlaps(), p.max_overlap(), p.mean_overlap())]
            {
                assert_eq!(
                    (both.0.to_bits(), both.1.to_bits()),
                    (max.to_bits(), mean.to_bits()),
                    "seed {seed}, step {step}"
                );
            }
            a.step();
            p.step();
        }
    }
}

/// The unit cube as a mesh field and as the exact box.
fn unit_cube_mesh_and_box() -> (MeshSdf, Box3) {
    let mut m = crate::domain3::tests::cube_mesh(1.0);
    m.check_and_repair(false).unwrap();
    (MeshSdf::build(m, 32, 0.3, true), Box3::new([0.0; 3], [1.0; 3]).unwrap())
}

/// A cube mesh (its field and wall lists) and the analytic box it bounds give the same
/// relaxation: the wall lists are exact where a sphere touches the wall. The spheres are
/// crowded into the cube so that many press on its faces, edges and corners.
#[test]
fn wall_lists_of_a_mesh_match_the_exact_box() {
    let (mesh, b) = unit_cube_mesh_and_box();
    let (fm, fb) = (Field3(&mesh), Field3(&b));
    let (x, r) = random_box_packing(0.62, 5);
    let mut rm = Relaxation::new(x.clone(), &r, &fm, params(300));
    let mut rb = Relaxation::new(x, &r, &fb, params(300));
    assert!(rm.walls.listed.iter().filter(|&&l| l).count() > 20, "few spheres near the walls have lists");
    for _ in 0..300 {
        rm.step();
        rb.step();
        for (p, &ri) in rm.x.iter().zip(&r) {
            assert!(b.signed_distance(*p) >= ri * (1.0 - 1e-9), "sphere left the cube mesh: {p:?} r {ri}");
        }
    }
    let worst = rm.x.iter().zip(&rb.x).map(|(p, q)| norm(&sub(p, q))).fold(0.0, f64::max);
    // (rounding differs between the closest points and the box's planes, and the crowded
    // packing amplifies it: 3.8e-10 after these 300 steps, 1e-6 after 350 and 2e-5 after
    // 400, the same whatever the skin; a wall answered wrongly moves spheres by a good part
    // of the overlaps, 1e-3 here)
    assert!(worst < 1e-7, "mesh and box relaxations differ by {worst}");
}

/// The bits of every position of a relaxation (to compare two relaxations exactly).
fn position_bits<F: Field<3>>(r: &Relaxation<'_, 3, F>) -> Vec<u64> {
    r.x.iter().flat_map(|p| p.map(f64::to_bits)).collect()
}

/// A wall list kept through a rebuild answers as one gathered anew would: the same
/// relaxation, to the bit, as when every list is gathered again at every rebuild.
#[test]
fn kept_wall_lists_give_the_same_relaxation() {
    let (mesh, _) = unit_cube_mesh_and_box();
    let f = Field3(&mesh);
    let (x, r) = random_box_packing(0.62, 6);
    for integrator in [Integrator::Paper, Integrator::Fire] {
        let mut kept = Relaxation::new(x.clone(), &r, &f, with(integrator, 300));
        let mut fresh = Relaxation::new(x.clone(), &r, &f, with(integrator, 300));
        // (no list is kept, not even a resting sphere's)
        fresh.wall_keep = -1.0;
        for _ in 0..300 {
            kept.step();
            fresh.step();
        }
        let (n, k) = (kept.rebuilds, kept.walls_kept);
        assert_eq!(n, fresh.rebuilds, "{integrator:?}");
        assert!(n > 2 && k > 100, "{integrator:?}: {n} rebuilds, {k} lists kept");
        assert_eq!(fresh.walls_kept, 0);
        assert!(position_bits(&kept) == position_bits(&fresh), "{integrator:?}: the kept lists changed the relaxation");
    }
}

/// The skin grows while the lists last only a few steps (a crowded start) and shrinks back
/// later, and the relaxation is the same, to the bit, as with a fixed skin: every touching
/// pair is listed whatever the skin, and a box's walls are exact on every path.
#[test]
fn the_skin_adapts_without_changing_the_relaxation() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = random_box_packing(0.62, 11);
    for integrator in [Integrator::Paper, Integrator::Fire] {
        let mut adaptive = Relaxation::new(x.clone(), &r, &f, with(integrator, 600));
        let mut fixed = Relaxation::new(x.clone(), &r, &f, with(integrator, 600));
        let skin0 = fixed.skin;
        fixed.skin_range = (skin0, skin0);
        let mut widest = skin0;
        for _ in 0..600 {
            adaptive.step();
            fixed.step();
            widest = widest.max(adaptive.skin());
        }
        assert_eq!(fixed.skin(), skin0);
        assert!(widest > 1.4 * skin0, "{integrator:?}: the skin never grew ({widest} against {skin0})");
        assert!(widest <= adaptive.skin_range.1 * (1.0 + 1e-12));
        assert!(
            adaptive.rebuilds < fixed.rebuilds,
            "{integrator:?}: {} lists against {} with the fixed skin",
            adaptive.rebuilds,
            fixed.rebuilds
        );
        assert!(position_bits(&adaptive) == position_bits(&fixed), "{integrator:?}: the skin changed the relaxation");
    }
}

/// Spheres with the same centre feel no force from each other (no direction to push
/// along) and nothing turns into NaN; the others push them apart as usual.
#[test]
fn coincident_centres_stay_finite() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let x = vec![[0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0.55, 0.5, 0.5]];
    let r = vec![0.05, 0.04, 0.05];
    for integrator in [Integrator::Paper, Integrator::Fire] {
        let mut relax = Relaxation::new(x.clone(), &r, &f, with(integrator, 200));
        let (force, touching, _) = relax.force_on::<false>(0);
        assert!(touching && force.iter().all(|c| c.is_finite()) && force[0] < 0.0, "{force:?}");
        for _ in 0..200 {
            relax.step();
        }
        assert!(relax.x.iter().flatten().all(|c| c.is_finite()), "{integrator:?}: {:?}", relax.x);
        assert!(relax.max_overlap().is_finite());
    }
}

#[test]
fn top_two_is_the_two_largest_in_any_order() {
    let mut next = uniform(99u64);
    for n in 1..40 {
        let v: Vec<f64> = (0..n).map(|_| (next() * 8.0).floor()).collect();
        let mut sorted = v.clone();
        sorted.sort_by(|a, b| b.total_cmp(a));
        let want = (sorted[0], sorted.get(1).copied().unwrap_or(0.0));
        let forward = v.iter().fold((0.0, 0.0), |acc, &x| top_two(acc, (x, 0.0)));
        let backward = v.iter().rev().fold((0.0, 0.0), |acc, &x| top_two((x, 0.0), acc));
        // a tree of pairs, as a parallel reduction splits it
        let mut level: Vec<(f64, f64)> = v.iter().map(|&x| (x, 0.0)).collect();
        while level.len() > 1 {
            level = level.chunks(2).map(|c| if c.len() == 2 { top_two(c[0], c[1]) } else { c[0] }).collect();
        }
        assert_eq!(forward, want, "{v:?}");
        assert_eq!(backward, want, "{v:?}");
        assert_eq!(level[0], want, "{v:?}");
    }
}

/// The Verlet list holds every touching pair at every step, rebuilt only when the two
/// largest moves together exceed the skin.
#[test]
fn verlet_list_holds_every_contact() {
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let f = Field3(&b);
    let (x, r) = random_box_packing(0.55, 11);
    for integ in [Integrator::Fire, Integrator::Paper] {
        let mut relax = Relaxation::new(x.clone(), &r, &f, with(integ, 200));
        for _ in 0..200 {
            relax.step();
            for i in 0..r.len() {
                for j in 0..r.len() {
                    if i != j && norm(&sub(&relax.x[i], &relax.x[j])) < r[i] + r[j] {
                        assert!(relax.list.neighbors(i).contains(&(j as u32)), "{integ:?}: contact {i}-{j} missing");
                    }
                }
            }
        }
        assert!(relax.rebuilds > 1, "{integ:?}: the list was never rebuilt");
    }
}

/// A sphere marked clear of the wall is farther from it (exactly) than its radius plus
/// half the skin, at every neighbour list, though most are not measured again.
#[test]
fn clear_marks_are_conservative() {
    let (mesh, b) = unit_cube_mesh_and_box();
    let f = Field3(&mesh);
    let (x, r) = random_box_packing(0.6, 3);
    let mut relax = Relaxation::new(x, &r, &f, with(Integrator::Fire, 300));
    let (mut builds, mut kept) = (0, 0);
    let mut seen = relax.rebuilds;
    let check = |relax: &Relaxation<'_, 3, Field3<'_>>| {
        let mut kept = 0;
        for (i, &ri) in r.iter().enumerate() {
            if relax.wall_clear[i] {
                let d = b.signed_distance(relax.x_at_build[i]);
                assert!(d - ri > 0.5 * relax.skin, "sphere {i} marked clear at {d} from the wall (radius {ri})");
            }
            kept += (relax.clear_at[i] != relax.x_at_build[i]) as usize;
        }
        kept
    };
    check(&relax);
    for _ in 0..300 {
        relax.step();
        if relax.rebuilds != seen {
            seen = relax.rebuilds;
            builds += 1;
            kept += check(&relax);
        }
    }
    assert!(builds > 3, "only {builds} rebuilds");
    assert!(kept > 0, "every sphere was measured again at every rebuild");
}

/// A list row is exactly every other sphere within the two radii and the skin, sorted
/// (the build searches an index of coarse cells: the same list), in open space and in a
/// periodic cell, over radii of several classes of the index.
#[test]
fn list_rows_are_every_sphere_within_reach() {
    let mut next = uniform(7u64);
    let x: Vec<[f64; 3]> = (0..600).map(|_| [next(), next(), next()]).collect();
    let r: Vec<f64> = (0..600).map(|k| if k % 10 == 0 { 0.03 + 0.03 * next() } else { 0.01 + 0.01 * next() }).collect();
    let skin = 0.006;
    for cell in [crate::spatial::Periodicity::open(), crate::spatial::Periodicity::cell([0.0; 3], [1.0; 3]).unwrap()] {
        let list = NeighborList::build_in(&x, &r, skin, &cell);
        for i in 0..x.len() {
            let want: Vec<u32> = (0..x.len())
                .filter(|&j| j != i && cell.distance(&x[i], &x[j]) < r[i] + r[j] + skin)
                .map(|j| j as u32)
                .collect();
            assert_eq!(list.neighbors(i), &want[..], "sphere {i}, periodic {}", cell.is_periodic());
        }
    }
}
