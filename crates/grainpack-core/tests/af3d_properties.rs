//! Invariants of the 3D advancing front over random small scenarios (boxes, spheres,
//! cylinders and convex meshes through their signed distance field; uniform radii with
//! `r_max / r_min` up to 10):
//!
//! * no pair overlaps by more than `1e-9 r_min`;
//! * every sphere is inside, by the container's exact geometry computed here: the signed
//!   distance of its centre is at least `r - 1e-9 r_min`;
//! * the radii follow the distribution (Kolmogorov-Smirnov distance within noise, plus
//!   the share of the radii left waiting in the rejected-radius queues);
//! * the same seed gives the same packing bit for bit, with or without the helper thread
//!   that takes half of each candidate scan, and components packed in parallel give the
//!   same bits on one thread and on two.
//!
//! Cases per property: `PROPTEST_CASES` when set, else a few dozen (a few seconds).

use grainpack_core::domain3::{Box3, Cylinder3, Domain3, MeshSdf, Sphere3, TriMesh};
use grainpack_core::field::{Field, Field3};
use grainpack_core::pack3d::{self, Af3dComponent, Af3dPacking, Af3dParams, Ranking3};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{fidelity, Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::rng_from_seed;
use proptest::prelude::*;

/// Overlap and containment tolerance, relative to the smallest radius.
const TOL_REL: f64 = 1e-9;
/// Kolmogorov-Smirnov distance allowed, times `sqrt(n)` (p below 1e-5 for a true match).
const KS_SQRT_N: f64 = 2.5;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

#[derive(Debug, Clone)]
enum Shape {
    Box([f64; 3]),
    Sphere(f64),
    Cylinder(f64, f64),
    /// The octahedron with corners `±semi[a]` on each axis, as a triangle mesh.
    Octahedron([f64; 3]),
}

fn shape_strategy() -> impl Strategy<Value = Shape> {
    prop_oneof![
        prop::array::uniform3(4.0f64..7.0).prop_map(Shape::Box),
        (2.2f64..3.5).prop_map(Shape::Sphere),
        (2.2f64..3.5, 4.0f64..7.0).prop_map(|(r, h)| Shape::Cylinder(r, h)),
        prop::array::uniform3(3.5f64..5.0).prop_map(Shape::Octahedron),
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A container's exact signed distance, computed here from its definition.
type Exact = Box<dyn Fn([f64; 3]) -> f64>;

/// The container for the packer and its exact signed distance.
fn container(shape: &Shape, r_min: f64) -> (Box<dyn Domain3>, Exact) {
    match *shape {
        Shape::Box(s) => (Box::new(Box3::new([0.0; 3], s).unwrap()), {
            Box::new(move |p: [f64; 3]| (0..3).map(|a| p[a].min(s[a] - p[a])).fold(f64::INFINITY, f64::min))
        }),
        Shape::Sphere(r) => (Box::new(Sphere3::new([0.0; 3], r).unwrap()), Box::new(move |p| r - dot(p, p).sqrt())),
        Shape::Cylinder(r, h) => (
            Box::new(Cylinder3::new([0.0; 3], r, h).unwrap()),
            Box::new(move |p: [f64; 3]| (r - p[0].hypot(p[1])).min(p[2]).min(h - p[2])),
        ),
        Shape::Octahedron(semi) => {
            let mut v = Vec::new();
            for a in 0..3 {
                for s in [1.0, -1.0] {
                    let mut p = [0.0; 3];
                    p[a] = s * semi[a];
                    v.push(p);
                }
            }
            let mut tris = Vec::new();
            let mut planes = Vec::new();
            for x in [0u32, 1] {
                for y in [2u32, 3] {
                    for z in [4u32, 5] {
                        // outward when the corners' signs give a right-handed order
                        let flip = (x + y + z) % 2 == 0;
                        tris.push(if flip { [x, z, y] } else { [x, y, z] });
                        let sg = [1.0 - 2.0 * x as f64, 1.0 - 2.0 * (y - 2) as f64, 1.0 - 2.0 * (z - 4) as f64];
                        let n: [f64; 3] = std::array::from_fn(|a| sg[a] / semi[a]);
                        let l = dot(n, n).sqrt();
                        planes.push((n.map(|c| c / l), 1.0 / l));
                    }
                }
            }
            let (mut mesh, _) = TriMesh::new(v, tris).expect("a valid mesh");
            mesh.check_and_repair(false).expect("a closed octahedron");
            let ext = 2.0 * semi.iter().fold(0.0f64, |m, &s| m.max(s));
            let cells = (ext / r_min).ceil().clamp(16.0, 48.0) as usize;
            let sdf = MeshSdf::build(mesh, cells, 2.0 + ext / cells as f64, true);
            // inside a convex polyhedron the distance is the smallest to a face plane
            // (unit normal n, at offset h from the centre)
            let exact = move |p: [f64; 3]| planes.iter().map(|(n, h)| h - dot(*n, p)).fold(f64::INFINITY, f64::min);
            (Box::new(sdf), Box::new(exact))
        }
    }
}

fn uniform(r_min: f64, r_max: f64) -> Psd {
    let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: r_min, max: r_max }, basis: Basis::Number };
    Psd::new(spec, 3).unwrap()
}

/// No overlap, all inside, radii in range and distributed as the target.
fn check(p: &Af3dPacking, psd: &Psd, exact: &dyn Fn([f64; 3]) -> f64) -> Result<(), TestCaseError> {
    let tol = TOL_REL * psd.r_min();
    prop_assert!(!p.centers.is_empty(), "no sphere");
    for (i, (c, r)) in p.centers.iter().zip(&p.radii).enumerate() {
        prop_assert!(*r >= psd.r_min() && *r <= psd.r_max());
        let d = exact(*c);
        prop_assert!(d >= r - tol, "sphere {i} sticks out by {}", r - d);
        for (j, (cj, rj)) in p.centers.iter().zip(&p.radii).enumerate().skip(i + 1) {
            let dist = (0..3).map(|a| (c[a] - cj[a]).powi(2)).sum::<f64>().sqrt();
            prop_assert!(dist >= r + rj - tol, "spheres {i} and {j} overlap by {}", r + rj - dist);
        }
    }
    let f = fidelity(psd, &p.radii).expect("a continuous target");
    let ks = f.ks_number.expect("a KS distance");
    // the radii still waiting in the rejected-radius queues at the end were drawn and not
    // placed (the largest, mostly): each moves the placed radii's distribution by at most
    // one sphere's share, which a small packing feels
    let n = p.radii.len() as f64;
    let waiting = (p.stats.queue_prev + p.stats.queue_new) as f64;
    let bound = KS_SQRT_N / n.sqrt() + waiting / n;
    prop_assert!(ks <= bound, "KS distance {ks} over {bound} for {n} spheres ({waiting} radii waiting)");
    Ok(())
}

fn bits(p: &Af3dPacking) -> Vec<u64> {
    p.centers.iter().zip(&p.radii).flat_map(|(c, r)| [c[0], c[1], c[2], *r]).map(f64::to_bits).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(40)))]

    #[test]
    fn packings_keep_every_invariant(shape in shape_strategy(), ratio in 1.2f64..10.0, seed in 0u64..1000, wall in any::<bool>()) {
        let psd = uniform(1.0 / ratio, 1.0);
        let (dom, exact) = container(&shape, psd.r_min());
        let params = Af3dParams { wall_candidates: wall, ..Af3dParams::default() };
        let p = pack3d::pack(&Field3(dom.as_ref()), &psd, &params, &mut rng_from_seed(seed), &NoProgress).unwrap();
        check(&p, &psd, exact.as_ref())?;
    }

    #[test]
    fn same_seed_same_packing(shape in shape_strategy(), ratio in 1.2f64..10.0, seed in 0u64..1000) {
        let psd = uniform(1.0 / ratio, 1.0);
        let (dom, _) = container(&shape, psd.r_min());
        let run = || pack3d::pack(&Field3(dom.as_ref()), &psd, &Af3dParams::default(), &mut rng_from_seed(seed), &NoProgress).unwrap();
        prop_assert_eq!(bits(&run()), bits(&run()));
    }

    #[test]
    fn the_scan_helper_changes_no_bit(
        shape in shape_strategy(),
        ratio in 1.2f64..10.0,
        seed in 0u64..1000,
        wall in any::<bool>(),
        contacts in any::<bool>(),
    ) {
        let psd = uniform(1.0 / ratio, 1.0);
        let (dom, _) = container(&shape, psd.r_min());
        let ranking = if contacts { Ranking3::Contacts } else { Ranking3::Df };
        let run = |scan_helper: bool| {
            let params = Af3dParams { wall_candidates: wall, ranking, scan_helper, ..Af3dParams::default() };
            pack3d::pack(&Field3(dom.as_ref()), &psd, &params, &mut rng_from_seed(seed), &NoProgress).unwrap()
        };
        let (alone, helped) = (run(false), run(true));
        prop_assert_eq!(&alone.stats.candidates, &helped.stats.candidates);
        // the invariants follow from the other properties: the same bits
        prop_assert_eq!(bits(&alone), bits(&helped));
    }
}

/// Two components packed in parallel: the same bits on one thread and on two.
#[test]
fn components_do_not_depend_on_the_thread_count() {
    let psd = uniform(0.3, 1.0);
    let a = Box3::new([0.0; 3], [6.0, 5.0, 4.0]).unwrap();
    let b = Sphere3::new([20.0, 0.0, 0.0], 3.0).unwrap();
    let (fa, fb) = (Field3(&a), Field3(&b));
    let fields: [&dyn Field<3>; 2] = [&fa, &fb];
    let params = vec![Af3dParams::default(); 2];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| pack3d::pack_components(&fields, &params, &psd, 7, &NoProgress).unwrap())
    };
    let packed = |c: &[Af3dComponent]| -> Vec<Vec<u64>> {
        c.iter()
            .map(|c| match c {
                Af3dComponent::Packed(p) => bits(p),
                Af3dComponent::TooSmall(why) => panic!("a component was too small: {why}"),
            })
            .collect()
    };
    let (one, two) = (packed(&run(1)), packed(&run(2)));
    assert_eq!(one, two);
    assert!(one.iter().all(|b| b.len() > 40));
    // component 0 is the single-container run from stream 0
    let single = pack3d::pack(&fa, &psd, &params[0], &mut rng_from_seed(7), &NoProgress).unwrap();
    assert_eq!(one[0], bits(&single));
}

/// The unit box of `af3d-box` at reduced size reaches the density target region.
#[test]
fn a_box_is_packed_densely() {
    let psd = uniform(0.02, 0.04);
    let cube = Box3::new([0.0; 3], [0.6; 3]).unwrap();
    let p = pack3d::pack(&Field3(&cube), &psd, &Af3dParams::default(), &mut rng_from_seed(1), &NoProgress).unwrap();
    let solid: f64 = p.radii.iter().map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).sum::<f64>() / 0.216;
    assert!(solid > 0.55, "solid fraction {solid}");
    assert!(!p.partial);
}
