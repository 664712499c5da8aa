//! Invariants of the 2D advancing front over random scenarios: no overlap beyond the
//! collision tolerance, every disk inside the container, a consistent contact mesh, radii
//! within the distribution's range, and the same seed giving the same packing bit for bit.

use grainpack_core::domain::{Box2, Circle, Domain2};
use grainpack_core::pack2d::{pack_advancing_front, AfParams, Packing2, Variant};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};

use grainpack_core::{rng_from_seed, DVec2};
use proptest::prelude::*;

mod common;
use common::check_packing;

fn dist_strategy() -> impl Strategy<Value = RadiusDistribution> {
    prop_oneof![
        (0.1f64..0.4).prop_map(|v| RadiusDistribution::Constant { value: v }),
        (0.08f64..0.3, 1.2f64..7.0).prop_map(|(a, k)| RadiusDistribution::Uniform { min: a, max: a * k }),
        (0.5f64..0.8).prop_map(|s| RadiusDistribution::LogNormal { mu: -1.8, sigma: s, min: 0.06, max: 0.5 }),
        (0.1f64..0.2, 1.2f64..2.0, 0.1f64..0.9)
            .prop_map(|(a, k, w)| RadiusDistribution::Discrete { values: vec![a, a * k], weights: vec![w, 1.0 - w] }),
    ]
}

fn domain_strategy() -> impl Strategy<Value = (u8, f64, f64, f64, f64)> {
    (0u8..2, -50.0f64..50.0, -50.0f64..50.0, 3.0f64..12.0, 3.0f64..12.0)
}

fn build(kind: u8, x: f64, y: f64, a: f64, b: f64) -> Box<dyn Domain2> {
    if kind == 0 {
        Box::new(Box2::new(DVec2::new(x, y), DVec2::new(x + a, y + b)).unwrap())
    } else {
        Box::new(Circle::new(DVec2::new(x, y), 0.5 * a).unwrap())
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(200), .. ProptestConfig::default() })]

    #[test]
    fn random_scenarios_keep_every_invariant(
        (kind, x, y, a, b) in domain_strategy(),
        dist in dist_strategy(),
        variant in 0usize..6,
        seed in 0u64..1000,
    ) {
        let dom = build(kind, x, y, a, b);
        let psd = Psd::new(PsdSpec { distribution: dist, basis: Basis::Number }, 2).unwrap();
        let variant = [Variant::AF16, Variant::AFMesh, Variant::AFMeshIS, Variant::AFMeshOLS, Variant::AFMeshOLSIS, Variant::AFMeshOLSISBS][variant];
        let params = AfParams::for_variant(variant);
        let p = match pack_advancing_front(dom.as_ref(), &psd, &params, &mut rng_from_seed(seed), &NoProgress) {
            Ok(p) => p,
            Err(e) => {
                // only a container too small for two touching disks may refuse
                let bb = dom.bounding_box().size();
                prop_assert!(bb.x.min(bb.y) < 4.0 * psd.r_max(), "{e}");
                return Ok(());
            }
        };
        if let Err(e) = check_packing(&p, dom.as_ref(), &psd) {
            return Err(TestCaseError::fail(e));
        }
        // containers many particles wide are filled, not just seeded
        let bb = dom.bounding_box().size();
        let big = std::f64::consts::PI * psd.r_max() * psd.r_max();
        if bb.x.min(bb.y) >= 12.0 * psd.r_max() && dom.area() >= 150.0 * big {
            let solid: f64 = p.radii.iter().map(|r| std::f64::consts::PI * r * r).sum();
            prop_assert!(solid / dom.area() > 0.6, "density {}", solid / dom.area());
        }
    }
}

#[test]
fn same_seed_same_packing_bit_for_bit() {
    let dom = Box2::new(DVec2::ZERO, DVec2::new(20.0, 12.0)).unwrap();
    let psd =
        Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.1, max: 0.5 }, basis: Basis::Number }, 2)
            .unwrap();
    for v in [Variant::AF16, Variant::AFMesh, Variant::AFMeshOLSIS, Variant::AFMeshOLSISBS] {
        let params = AfParams::for_variant(v);
        let a = pack_advancing_front(&dom, &psd, &params, &mut rng_from_seed(9), &NoProgress).unwrap();
        let b = pack_advancing_front(&dom, &psd, &params, &mut rng_from_seed(9), &NoProgress).unwrap();
        let c = pack_advancing_front(&dom, &psd, &params, &mut rng_from_seed(10), &NoProgress).unwrap();
        let bits = |p: &Packing2| {
            p.centers.iter().zip(&p.radii).map(|(c, r)| (c.x.to_bits(), c.y.to_bits(), r.to_bits())).collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b));
        assert_ne!(bits(&a), bits(&c));
        assert_eq!(a.mesh, b.mesh);
    }
}

#[test]
fn monodisperse_circle_is_hexagonal_and_consistent() {
    // degenerate halo intersections everywhere: every new disk touches three at once
    let dom = Circle::new(DVec2::ZERO, 10.0).unwrap();
    let psd = Psd::new(PsdSpec { distribution: RadiusDistribution::Constant { value: 0.25 }, basis: Basis::Number }, 2)
        .unwrap();
    let p =
        pack_advancing_front(&dom, &psd, &AfParams::for_variant(Variant::AFMesh), &mut rng_from_seed(1), &NoProgress)
            .unwrap();
    check_packing(&p, &dom, &psd).unwrap();
    let sides = p.mesh.polygon_sides();
    let tri = *sides.get(&3).unwrap_or(&0) as f64;
    assert!(tri / p.mesh.polygon_count() as f64 > 0.95, "{sides:?}");
    let solid: f64 = p.radii.iter().map(|r| std::f64::consts::PI * r * r).sum();
    // the thesis: 0.870 before the boundary strategy
    assert!(solid / dom.area() > 0.86, "density {}", solid / dom.area());
}

#[test]
fn queues_keep_the_distribution() {
    // a container barely wider than the largest disk rejects large radii often; the
    // rejected-radius queues must bring them back so that nothing is silently dropped
    let dom = Box2::new(DVec2::ZERO, DVec2::new(60.0, 2.0)).unwrap();
    let psd =
        Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.1, max: 0.7 }, basis: Basis::Number }, 2)
            .unwrap();
    let p =
        pack_advancing_front(&dom, &psd, &AfParams::for_variant(Variant::AFMesh), &mut rng_from_seed(3), &NoProgress)
            .unwrap();
    let f = grainpack_core::psd::fidelity(&psd, &p.radii).unwrap();
    assert!(f.chi2_over_noise.unwrap() < 3.0, "{f:?}");
    assert!(p.stats.queue_prev + p.stats.queue_new <= 2 * AfParams::for_variant(Variant::AFMesh).max_queue_size + 2);
}

#[test]
fn seed_outside_is_refused() {
    let dom = Box2::new(DVec2::ZERO, DVec2::new(5.0, 5.0)).unwrap();
    let psd =
        Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.1, max: 0.2 }, basis: Basis::Number }, 2)
            .unwrap();
    let mut params = AfParams::for_variant(Variant::AFMesh);
    params.seed_position = Some(DVec2::new(-1.0, 2.0));
    let e = pack_advancing_front(&dom, &psd, &params, &mut rng_from_seed(1), &NoProgress).unwrap_err();
    assert!(e.to_string().contains("seed_position"), "{e}");
    // a container smaller than one disk
    let tiny = Box2::new(DVec2::ZERO, DVec2::new(0.15, 0.15)).unwrap();
    let e =
        pack_advancing_front(&tiny, &psd, &AfParams::for_variant(Variant::AFMesh), &mut rng_from_seed(1), &NoProgress)
            .unwrap_err();
    assert!(e.to_string().contains("fits"), "{e}");
}
