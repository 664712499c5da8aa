//! The packing improvements of the seed thesis (chapter 5) on small versions of its
//! scenarios: IS (hole filling during generation) is denser than AFMesh and keeps the size
//! distribution; BS adds disks tangent to the wall; densification (IS over the final mesh,
//! then BS) raises the density with disks within the allowed range. Every packing keeps the
//! invariants: no overlap beyond the tolerance, every disk inside, a consistent mesh.

use grainpack_core::domain::{Box2, Circle, Domain2};
use grainpack_core::pack2d::{pack_advancing_front, AfParams, Densify, Packing2, Variant};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{fidelity, Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::tolerance::OVERLAP_REL;
use grainpack_core::{rng_from_seed, DVec2};
use std::time::Instant;

fn psd(d: RadiusDistribution) -> Psd {
    Psd::new(PsdSpec { distribution: d, basis: Basis::Number }, 2).unwrap()
}

fn density(p: &Packing2, dom: &dyn Domain2) -> f64 {
    p.radii.iter().map(|r| std::f64::consts::PI * r * r).sum::<f64>() / dom.area()
}

/// No overlap beyond `eps`, every disk inside, radii in `[lo, hi]`, mesh consistent with
/// every particle a vertex.
fn check(p: &Packing2, dom: &dyn Domain2, eps: f64, lo: f64, hi: f64) {
    let n = p.centers.len();
    assert_eq!(n, p.radii.len());
    for i in 0..n {
        let (c, r) = (p.centers[i], p.radii[i]);
        assert!(r >= lo && r <= hi, "radius {r} of {i} outside [{lo}, {hi}]");
        assert!(dom.signed_distance(c) >= r - eps, "particle {i} crosses the wall by {}", r - dom.signed_distance(c));
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| p.centers[a].x.total_cmp(&p.centers[b].x));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if p.centers[j].x - p.centers[i].x > 2.0 * hi {
                break;
            }
            let gap = (p.centers[i] - p.centers[j]).length() - (p.radii[i] + p.radii[j]);
            assert!(gap >= -eps, "particles {i} and {j} overlap by {}", -gap);
        }
    }
    p.mesh.check(&p.centers).unwrap();
    for v in 0..n as u32 {
        assert!(p.mesh.degree(v) > 0, "particle {v} has no contact in the mesh");
    }
}

fn run(dom: &dyn Domain2, psd: &Psd, params: &AfParams, seed: u64) -> (Packing2, f64) {
    let t = Instant::now();
    let p = pack_advancing_front(dom, psd, params, &mut rng_from_seed(seed), &NoProgress).unwrap();
    (p, t.elapsed().as_secs_f64())
}

#[test]
fn internal_strategy_is_denser_and_keeps_the_distribution() {
    let dom = Box2::new(DVec2::ZERO, DVec2::new(30.0, 30.0)).unwrap();
    let psd = psd(RadiusDistribution::Uniform { min: 0.06, max: 0.42 });
    let eps = psd.r_min() * OVERLAP_REL;
    for seed in [1, 2] {
        let (plain, t0) = run(&dom, &psd, &AfParams::for_variant(Variant::AFMesh), seed);
        let (is, t1) = run(&dom, &psd, &AfParams::for_variant(Variant::AFMeshIS), seed);
        let (d0, d1) = (density(&plain, &dom), density(&is, &dom));
        let f = fidelity(&psd, &is.radii).unwrap();
        eprintln!(
            "seed {seed}: AFMesh {d0:.4} ({} disks, {t0:.2}s), AFMeshIS {d1:.4} ({} disks, {} in holes, {t1:.2}s), chi2/noise {:.2}",
            plain.centers.len(),
            is.centers.len(),
            is.stats.hole_insertions,
            f.chi2_over_noise.unwrap()
        );
        check(&is, &dom, eps, psd.r_min(), psd.r_max());
        assert_eq!(plain.stats.hole_insertions, 0);
        assert!(is.stats.hole_insertions > 100, "{:?}", is.stats);
        assert!(d1 > d0 + 0.005, "AFMeshIS {d1} vs AFMesh {d0}");
        assert!(f.chi2_over_noise.unwrap() < 3.0, "{f:?}");
    }
}

#[test]
fn boundary_strategy_adds_wall_disks() {
    // the thesis's section 6.4 scenario: radius-0.25 disks in a circle of radius 10, then
    // BS down to 0.15 (0.870 -> 0.883, 36 disks added)
    let dom = Circle::new(DVec2::ZERO, 10.0).unwrap();
    let psd = psd(RadiusDistribution::Constant { value: 0.25 });
    let eps = psd.r_min() * OVERLAP_REL;
    let base = AfParams::for_variant(Variant::AFMesh);
    let mut bs = base.clone();
    bs.boundary_strategy = true;
    bs.boundary_min_radius = Some(0.15);
    let (plain, _) = run(&dom, &psd, &base, 1);
    let (p, t) = run(&dom, &psd, &bs, 1);
    let (d0, d1) = (density(&plain, &dom), density(&p, &dom));
    let added = p.centers.len() - plain.centers.len();
    eprintln!("mono circle: {d0:.4} -> {d1:.4}, {added} BS disks ({:?}), {t:.3}s", p.stats.boundary_insertions);
    assert_eq!(p.stats.boundary_insertions as usize, added);
    assert!(added >= 10, "{added}");
    // generation is the same: BS only appends
    assert_eq!(&p.centers[..plain.centers.len()], &plain.centers[..]);
    check(&p, &dom, eps, 0.15, 0.25);
    for i in plain.centers.len()..p.centers.len() {
        let (c, r) = (p.centers[i], p.radii[i]);
        let gap = dom.signed_distance(c) - r;
        assert!(gap.abs() < 1e-9, "BS disk {i} (r {r}) is {gap} from the wall");
        assert!(p.mesh.degree(i as u32) >= 2, "BS disk {i} touches {} particles", p.mesh.degree(i as u32));
    }
    assert!(d1 > d0 + 0.003, "{d0} -> {d1}");
    // a minimum radius above the PSD's adds nothing in a monodisperse pack
    let mut big = bs.clone();
    big.boundary_min_radius = Some(0.25);
    let (q, _) = run(&dom, &psd, &big, 1);
    assert!(q.radii.iter().all(|&r| r == 0.25));
}

#[test]
fn boundary_strategy_on_a_box() {
    let dom = Box2::new(DVec2::new(-3.0, 2.0), DVec2::new(17.0, 14.0)).unwrap();
    let psd = psd(RadiusDistribution::Uniform { min: 0.1, max: 0.4 });
    let eps = psd.r_min() * OVERLAP_REL;
    let mut bs = AfParams::for_variant(Variant::AFMesh);
    bs.boundary_strategy = true;
    bs.boundary_min_radius = Some(0.05);
    let (plain, _) = run(&dom, &psd, &AfParams::for_variant(Variant::AFMesh), 4);
    let (p, _) = run(&dom, &psd, &bs, 4);
    // BS runs last: its disks are the last ones (the generation itself may differ from the
    // plain run, since the mesh gap cap follows the smallest radius BS may add)
    let added = p.stats.boundary_insertions as usize;
    eprintln!("box: {:.4} -> {:.4}, {} BS disks", density(&plain, &dom), density(&p, &dom), added);
    assert!(added > 10);
    check(&p, &dom, eps, 0.05, 0.4);
    for i in p.centers.len() - added..p.centers.len() {
        assert!((dom.signed_distance(p.centers[i]) - p.radii[i]).abs() < 1e-9);
    }
    assert!(density(&p, &dom) > density(&plain, &dom));
}

#[test]
fn densification_fills_holes_within_the_range() {
    // a 30 x 30 version of Bagi's densification test (thesis Table 6.15): AFMesh, then
    // holes and BS down to 0.065
    let dom = Box2::new(DVec2::ZERO, DVec2::new(30.0, 30.0)).unwrap();
    let psd = psd(RadiusDistribution::Uniform { min: 0.06, max: 0.42 });
    let eps = psd.r_min() * OVERLAP_REL;
    let base = AfParams::for_variant(Variant::AFMesh);
    let mut dens = base.clone();
    dens.densify = Some(Densify { holes: true, boundary_min_radius: Some(0.065) });
    let (plain, _) = run(&dom, &psd, &base, 1);
    let (p, t) = run(&dom, &psd, &dens, 1);
    let (d0, d1) = (density(&plain, &dom), density(&p, &dom));
    let n0 = plain.centers.len();
    eprintln!(
        "densify: {d0:.4} ({n0}) -> {d1:.4} ({}), holes {}, boundary {}, {t:.2}s (densify {:.3}s)",
        p.centers.len(),
        p.stats.densify_hole_insertions,
        p.stats.densify_boundary_insertions,
        p.stats.densify_s
    );
    assert_eq!(&p.centers[..n0], &plain.centers[..]);
    check(&p, &dom, eps, psd.r_min(), psd.r_max());
    assert!(p.stats.densify_hole_insertions > (n0 / 10) as u64, "{:?}", p.stats);
    assert_eq!(p.stats.densify_hole_insertions + p.stats.densify_boundary_insertions, (p.centers.len() - n0) as u64);
    // every added disk within [0.065, 0.42]; the boundary rounds' disks touch a wall
    // (rounds of holes and boundary alternate, so the two kinds interleave)
    let mut on_wall = 0;
    for i in n0..p.centers.len() {
        let r = p.radii[i];
        assert!((0.065..=0.42).contains(&r), "{r}");
        if (dom.signed_distance(p.centers[i]) - r).abs() < 1e-9 {
            on_wall += 1;
        }
    }
    assert!(on_wall >= p.stats.densify_boundary_insertions, "{on_wall} wall disks, {:?}", p.stats);
    assert!(d1 > d0 + 0.03, "{d0} -> {d1}");
    // holes are filled down to the minimum radius: no free circle of radius >= 0.065
    // tangent to three particles is left (checked on a sample of the final polygons)
    let faces: Vec<_> = p.mesh.faces().map(|(_, f)| f.verts.clone()).collect();
    let mut left = 0;
    for verts in faces.iter().filter(|v| v.len() == 3).take(2000) {
        let c: Vec<(DVec2, f64)> = verts.iter().map(|&v| (p.centers[v as usize], p.radii[v as usize])).collect();
        // inner Soddy circle bound: a triangle of mutually touching disks admits at most it
        let k: Vec<f64> = c.iter().map(|x| 1.0 / x.1).collect();
        let soddy = 1.0 / (k[0] + k[1] + k[2] + 2.0 * (k[0] * k[1] + k[1] * k[2] + k[2] * k[0]).sqrt());
        if soddy >= 0.07 {
            left += 1;
        }
    }
    assert!(left < 20, "{left} triangles of touching disks still admit a 0.07 disk");
}

#[test]
fn same_seed_same_packing_with_every_improvement() {
    let dom = Box2::new(DVec2::ZERO, DVec2::new(14.0, 9.0)).unwrap();
    let psd = psd(RadiusDistribution::Uniform { min: 0.08, max: 0.5 });
    let mut params = AfParams::for_variant(Variant::AFMeshIS);
    params.boundary_strategy = true;
    params.boundary_min_radius = Some(0.06);
    params.densify = Some(Densify { holes: true, boundary_min_radius: Some(0.07) });
    let bits = |p: &Packing2| {
        p.centers.iter().zip(&p.radii).map(|(c, r)| (c.x.to_bits(), c.y.to_bits(), r.to_bits())).collect::<Vec<_>>()
    };
    let (a, _) = run(&dom, &psd, &params, 5);
    let (b, _) = run(&dom, &psd, &params, 5);
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.mesh, b.mesh);
    assert_eq!(a.stats.hole_insertions, b.stats.hole_insertions);
    assert!(
        a.stats.hole_insertions > 0 && a.stats.boundary_insertions > 0 && a.stats.densify_hole_insertions > 0,
        "{:?}",
        a.stats
    );
}

mod random {
    use super::*;
    use proptest::prelude::*;

    fn dist() -> impl Strategy<Value = RadiusDistribution> {
        prop_oneof![
            (0.1f64..0.4).prop_map(|v| RadiusDistribution::Constant { value: v }),
            (0.06f64..0.2, 1.5f64..8.0).prop_map(|(a, k)| RadiusDistribution::Uniform { min: a, max: a * k }),
            (0.5f64..0.8).prop_map(|s| RadiusDistribution::LogNormal { mu: -1.8, sigma: s, min: 0.05, max: 0.5 }),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

        /// IS during generation, BS after it and densification keep every invariant, and
        /// never lose density.
        #[test]
        fn improvements_keep_every_invariant(
            circle in any::<bool>(), x in -30.0f64..30.0, y in -30.0f64..30.0,
            a in 3.0f64..10.0, b in 3.0f64..10.0, d in dist(), seed in 0u64..500,
            is in any::<bool>(), bs in any::<bool>(), dens in any::<bool>(), lo_rel in 0.4f64..1.0,
        ) {
            let dom: Box<dyn Domain2> = if circle {
                Box::new(Circle::new(DVec2::new(x, y), 0.5 * a).unwrap())
            } else {
                Box::new(Box2::new(DVec2::new(x, y), DVec2::new(x + a, y + b)).unwrap())
            };
            let psd = psd(d);
            let lo = psd.r_min() * lo_rel;
            let mut params = AfParams::for_variant(if is { Variant::AFMeshIS } else { Variant::AFMesh });
            params.boundary_strategy = bs;
            params.boundary_min_radius = Some(lo);
            if dens {
                params.densify = Some(Densify { holes: true, boundary_min_radius: Some(lo) });
            }
            let (p, _) = run(dom.as_ref(), &psd, &params, seed);
            let (q, _) = run(dom.as_ref(), &psd, &AfParams::for_variant(Variant::AFMesh), seed);
            let eps = psd.r_min() * OVERLAP_REL;
            check(&p, dom.as_ref(), eps, lo.min(psd.r_min()), psd.r_max()); // panics are failures
            if !is {
                prop_assert!(density(&p, dom.as_ref()) >= density(&q, dom.as_ref()));
            }
            if !bs && !dens {
                prop_assert_eq!(p.stats.boundary_insertions + p.stats.densify_hole_insertions + p.stats.densify_boundary_insertions, 0);
            }
        }
    }
}
