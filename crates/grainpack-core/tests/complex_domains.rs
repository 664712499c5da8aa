//! Complex 2D containers (issue: polygons with holes, many components, narrow passages):
//! the adaptive distance field against brute force, and the advancing front's invariants
//! in such containers, with containment checked against the exact segment distance rather
//! than the field the packer used.

use grainpack_core::domain::{Domain2, Outline, PolygonDomain};
use grainpack_core::pack2d::{pack_advancing_front, pack_components, AfParams, ComponentResult, Packing2, Variant};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::tolerance::OVERLAP_REL;
use grainpack_core::{rng_from_seed, DVec2};
use proptest::prelude::*;

mod common;
use common::check_packing_with;

fn uniform(min: f64, max: f64) -> Psd {
    Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min, max }, basis: Basis::Number }, 2).unwrap()
}

/// A star-shaped ring around `c` with `n` spikes (counter-clockwise).
fn star(c: DVec2, n: usize, r0: f64, r1: f64, phase: f64) -> Vec<DVec2> {
    (0..2 * n)
        .map(|k| {
            let a = phase + std::f64::consts::PI * k as f64 / n as f64;
            let r = if k % 2 == 0 { r1 } else { r0 };
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<DVec2> {
    vec![DVec2::new(x0, y0), DVec2::new(x1, y0), DVec2::new(x1, y1), DVec2::new(x0, y1)]
}

/// Containment against the exact distance to the segments (not the field).
fn check_exact_containment(p: &Packing2, d: &PolygonDomain, eps: f64) -> Result<(), String> {
    for (i, (&c, &r)) in p.centers.iter().zip(&p.radii).enumerate() {
        let sd = d.segments().brute_force_signed_distance(c);
        if sd < r - eps {
            return Err(format!("particle {i} at {c} (r {r}) crosses the boundary by {}", r - sd));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(24), ..ProptestConfig::default() })]

    /// Inside the exact band the field equals the brute-force distance; beyond it, it is a
    /// lower bound no smaller than the band; outside it is negative.
    #[test]
    fn field_is_exact_in_the_band(n in 3usize..12, r0 in 2.0f64..6.0, k in 1.2f64..3.0, phase in 0.0f64..6.3,
                                  hole in 0.2f64..0.9, rmax in 0.05f64..1.0, seed in 0u64..1000) {
        let outer = star(DVec2::new(3.0, -2.0), n, r0, r0 * k, phase);
        let inner: Vec<DVec2> = star(DVec2::new(3.0, -2.0), n.max(3) - 1, r0 * hole * 0.3, r0 * hole * 0.6, -phase).into_iter().rev().collect();
        let mut o = Outline::single(outer, vec![inner]);
        o.normalize();
        let d = PolygonDomain::new(o, rmax * 0.2, rmax).unwrap();
        let band = grainpack_core::domain::EXACT_BAND_RADII * rmax;
        let bb = d.bounding_box().inflate(1.0);
        let mut rng = rng_from_seed(seed);
        use rand::Rng as _;
        for _ in 0..2000 {
            let p = bb.min + DVec2::new(rng.random::<f64>(), rng.random::<f64>()) * bb.size();
            let exact = d.segments().brute_force_signed_distance(p);
            let got = d.signed_distance(p);
            if (0.0..=band).contains(&exact) {
                prop_assert!((got - exact).abs() <= 1e-12 * (1.0 + exact.abs()), "p {} exact {} got {}", p, exact, got);
            } else if exact > band {
                prop_assert!(got >= band - 1e-12 && got <= exact + 1e-12, "p {} exact {} got {}", p, exact, got);
            } else {
                prop_assert!(got < 0.0 && got >= exact - 1e-12, "p {} exact {} got {}", p, exact, got);
            }
        }
    }

    /// Every variant in random star-shaped containers with a hole: the packing invariants,
    /// exact containment, and the same seed giving the same packing.
    #[test]
    fn packs_star_domains_with_holes(n in 3usize..9, r0 in 4.0f64..7.0, k in 1.2f64..2.0, phase in 0.0f64..6.3,
                                     rmin in 0.15f64..0.3, ratio in 1.0f64..3.0, variant in 0usize..6, seed in 0u64..1000) {
        let c = DVec2::new(-10.0, 40.0);
        let outer = star(c, n, r0, r0 * k, phase);
        let hole: Vec<DVec2> = rect(c.x - 1.0, c.y - 1.0, c.x + 1.0, c.y + 1.0).into_iter().rev().collect();
        let mut o = Outline::single(outer, vec![hole]);
        o.normalize();
        let psd = uniform(rmin, rmin * ratio);
        let d = PolygonDomain::new(o, rmin * 0.5, psd.r_max()).unwrap();
        let v = [Variant::AF16, Variant::AFMesh, Variant::AFMeshIS, Variant::AFMeshOLS, Variant::AFMeshOLSIS, Variant::AFMeshOLSISBS][variant];
        let mut params = AfParams::for_variant(v);
        params.boundary_min_radius = Some(rmin * 0.5);
        let a = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(seed), &NoProgress).unwrap();
        let lo = if params.boundary_strategy { rmin * 0.5 } else { rmin };
        check_packing_with(&a, &d, &psd, lo).map_err(TestCaseError::fail)?;
        check_exact_containment(&a, &d, psd.r_min() * OVERLAP_REL).map_err(TestCaseError::fail)?;
        let b = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(seed), &NoProgress).unwrap();
        prop_assert_eq!(&a.centers, &b.centers);
        prop_assert_eq!(&a.radii, &b.radii);
        // the front went all the way round the hole: a polygon encloses it
        prop_assert!(a.hole_faces.len() <= 1);
    }
}

/// Two rooms joined by a channel narrower than one largest disk: the front started in the
/// left room must fill the right one (seed thesis section 6.10.2: fronts spread through
/// narrow regions).
#[test]
fn front_flows_through_a_narrow_passage() {
    let w = 1.4; // radii up to 0.8: the channel is narrower than one largest disk
    let ring = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(20.0, 0.0),
        DVec2::new(20.0, 9.0),
        DVec2::new(40.0, 9.0),
        DVec2::new(40.0, 0.0),
        DVec2::new(60.0, 0.0),
        DVec2::new(60.0, 20.0),
        DVec2::new(40.0, 20.0),
        DVec2::new(40.0, 9.0 + w),
        DVec2::new(20.0, 9.0 + w),
        DVec2::new(20.0, 20.0),
        DVec2::new(0.0, 20.0),
    ];
    let mut o = Outline::single(ring, vec![]);
    o.normalize();
    let psd = uniform(0.2, 0.8);
    let d = PolygonDomain::new(o, 0.2, 0.8).unwrap();
    let mut params = AfParams::for_variant(Variant::AFMeshOLSIS);
    params.seed_position = Some(DVec2::new(5.0, 5.0));
    // the one front must get through (no front of its own in the right room)
    params.reseed = false;
    let p = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(1), &NoProgress).unwrap();
    check_packing_with(&p, &d, &psd, psd.r_min()).unwrap();
    let right: Vec<f64> = p.centers.iter().zip(&p.radii).filter(|(c, _)| c.x > 40.0).map(|(_, r)| *r).collect();
    let right_area: f64 = right.iter().map(|r| std::f64::consts::PI * r * r).sum();
    assert!(right_area / 400.0 > 0.78, "right room density {}", right_area / 400.0);
    assert!(p.stats.wall_insertions > 0);
    // without wall candidates the front cannot get in
    params.wall_candidates = false;
    let q = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(1), &NoProgress).unwrap();
    assert_eq!(q.centers.iter().filter(|c| c.x > 40.0).count(), 0);
}

/// A plate with two holes, AFMeshOLSISBS: the fronts merge around both holes, the
/// polygons around them are recognised, BS adds disks along the holes' walls, and the
/// density reaches what the box reaches.
#[test]
fn plate_with_holes_merges_and_fills_along_holes() {
    let mut o = Outline::single(
        rect(0.0, 0.0, 60.0, 30.0),
        vec![
            rect(10.0, 10.0, 20.0, 20.0).into_iter().rev().collect(),
            vec![DVec2::new(35.0, 8.0), DVec2::new(35.0, 22.0), DVec2::new(50.0, 15.0)],
        ],
    );
    o.normalize();
    let psd = uniform(0.15, 0.45);
    let d = PolygonDomain::new(o, 0.1, 0.45).unwrap();
    let mut params = AfParams::for_variant(Variant::AFMeshOLSISBS);
    params.boundary_min_radius = Some(0.1);
    let p = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(1), &NoProgress).unwrap();
    check_packing_with(&p, &d, &psd, 0.1).unwrap();
    check_exact_containment(&p, &d, psd.r_min() * OVERLAP_REL).unwrap();
    assert_eq!(p.hole_faces.len(), 2, "one polygon around each hole");
    // disks touching a hole's wall: within 1% of a radius of its boundary
    let near_hole = p
        .centers
        .iter()
        .zip(&p.radii)
        .filter(|(c, r)| {
            // distance from the centre to the square hole [10, 20]^2
            let q = c.clamp(DVec2::splat(10.0), DVec2::splat(20.0));
            (**c - q).length() < **r * 1.01
        })
        .count();
    assert!(near_hole > 40, "{near_hole} disks on the square hole's wall");
    let density: f64 = p.radii.iter().map(|r| std::f64::consts::PI * r * r).sum::<f64>() / d.area();
    assert!(density > 0.83, "density {density}");
}

/// Several components packed in parallel: each inside its own part, the tiny one reported
/// too small, and the whole independent of the thread count.
#[test]
fn components_pack_apart() {
    let mut o = Outline::single(rect(0.0, 0.0, 10.0, 10.0), vec![]);
    o.parts.push(grainpack_core::domain::PolygonWithHoles {
        outer: star(DVec2::new(30.0, 5.0), 5, 2.0, 5.0, 0.3),
        holes: vec![],
    });
    o.parts.push(grainpack_core::domain::PolygonWithHoles { outer: rect(50.0, 0.0, 50.3, 0.3), holes: vec![] });
    o.normalize();
    let psd = uniform(0.2, 0.5);
    let whole = PolygonDomain::new(o, 0.2, 0.5).unwrap();
    let comps = whole.components().unwrap();
    assert_eq!(comps.len(), 3);
    let refs: Vec<&dyn Domain2> = comps.iter().map(|c| c as &dyn Domain2).collect();
    let params = vec![AfParams::for_variant(Variant::AFMeshOLSIS); 3];
    let run = |t: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| pack_components(&refs, &params, &psd, 5, &NoProgress).unwrap())
    };
    let (a, b) = (run(1), run(2));
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        match (x, y) {
            (ComponentResult::Packed(p), ComponentResult::Packed(q)) => {
                assert_eq!(p.centers, q.centers);
                check_packing_with(p, &comps[k], &psd, psd.r_min()).unwrap();
                check_exact_containment(p, &comps[k], 1e-10).unwrap();
            }
            (ComponentResult::TooSmall(_), ComponentResult::TooSmall(_)) => assert_eq!(k, 2),
            _ => panic!("component {k}: different outcomes"),
        }
    }
}
