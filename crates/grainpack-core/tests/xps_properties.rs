//! Invariants of XProtoSphere over thousands of random tiny scenarios (a few tens of
//! spheres or disks each, milliseconds per packing):
//!
//! * no pair overlaps by more than [`xps::FINAL_OVERLAP_MAX`] of `r_i + r_j`;
//! * every sphere lies inside the container, checked against the container's exact
//!   geometry computed here (not the packer's field): the signed distance of its centre is
//!   at least `r (1 - 1e-6)` (the insertion's slack), `r (1 - 5e-5)` for relaxed
//!   packings (acute mesh corners; the right-angled regression cases of the last test
//!   meet the insertion's slack);
//! * every radius lies in `[r_min, r_max]` of the distribution (to 1e-9 relative, the
//!   insertion filter's tolerance);
//! * the same seed gives the same packing bit for bit.
//!
//! 3D containers: boxes, spheres, cylinders and closed triangle meshes (a perturbed
//! tetrahedron, a sheared box, an octahedron; all convex, so that the exact distance of an
//! inside point is the smallest distance to a face plane) through the mesh's signed
//! distance field. 2D: boxes and circles through `DiscreteField2`. Radii from uniform and
//! histogram distributions with `r_max / r_min` up to 5; relaxation on and off.
//!
//! Cases per property: `PROPTEST_CASES` when set, else 1000 for each invariant property
//! (3D, 2D) and 500 for each determinism property (two packings per case).

use grainpack_core::dem::{DemParams, Integrator};
use grainpack_core::domain::{Box2, Circle};
use grainpack_core::domain3::{Box3, Cylinder3, Domain3, MeshSdf, Sphere3, TriMesh};
use grainpack_core::field::{DiscreteField2, Field3};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::xps::{self, XpsPacking, XpsParams, FINAL_OVERLAP_MAX, RELAX_STOP_OVERLAP};
use grainpack_core::{rng_from_seed, DVec2};
use proptest::prelude::*;

/// Containment tolerance relative to the radius: the insertion check's slack
/// ([`xps::CONTAINMENT_SLACK`]).
const CONTAINMENT_REL: f64 = xps::CONTAINMENT_SLACK;
/// The same after a relaxation. The boundary correction repeats at edges and corners
/// (dem::WALL_PROJECTIONS) and every relaxation ends with exact walls, which brought the
/// right-angled cases of the last test within the insertion's slack; at the acute corners
/// of a sheared box the alternating corrections still stop a few 1e-6 r short (2.5e-6 r
/// seen), so relaxed packings keep this bound.
const RELAXED_CONTAINMENT_REL: f64 = 5e-5;
/// Radii may leave `[r_min, r_max]` by this much, relative (the insertion filter's `eps`).
const RADIUS_REL: f64 = 1e-9;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

// ---------------------------------------------------------------------------------------
// scenarios

/// A radius distribution on `[r_min, r_min * ratio]`.
#[derive(Debug, Clone)]
enum Dist {
    Uniform,
    /// Bin weights of a histogram with equal-width bins.
    Histogram(Vec<f64>),
}

fn dist_strategy() -> impl Strategy<Value = (Dist, f64, bool)> {
    let dist = prop_oneof![
        Just(Dist::Uniform),
        prop::collection::vec(0.0f64..1.0, 1..5).prop_map(|mut w| {
            w[0] += 0.05; // at least one bin has weight
            Dist::Histogram(w)
        }),
    ];
    // ratio r_max / r_min up to 5; volume basis sometimes
    (dist, 1.0f64..5.0, any::<bool>())
}

fn make_psd(dist: &Dist, r_min: f64, ratio: f64, volume_basis: bool, dim: u8) -> Psd {
    let r_max = r_min * ratio.max(1.0 + 1e-3);
    let distribution = match dist {
        Dist::Uniform => RadiusDistribution::Uniform { min: r_min, max: r_max },
        Dist::Histogram(w) => {
            let n = w.len();
            let edges = (0..=n).map(|i| r_min + (r_max - r_min) * i as f64 / n as f64).collect();
            RadiusDistribution::Histogram { edges, weights: w.clone() }
        }
    };
    let basis = if volume_basis { Basis::Volume } else { Basis::Number };
    Psd::new(PsdSpec { distribution, basis }, dim).expect("a valid distribution")
}

/// Method parameters: a few rounds, a coarse prototype grid, a short relaxation.
#[derive(Debug, Clone, Copy)]
struct Method {
    insertions: u32,
    grid: u32,
    radius_tolerance: f64,
    overlap_tolerance: f64,
    relax_steps: Option<u32>,
    /// Inflation factor (1 = off).
    inflate: f64,
}

fn method_strategy() -> impl Strategy<Value = Method> {
    (
        3u32..8,
        3u32..10,
        prop_oneof![Just(0.01), Just(0.05)],
        0.0f64..0.6,
        prop::option::of(100u32..400),
        prop_oneof![Just(1.0), 1.0f64..1.06],
    )
        .prop_map(|(insertions, grid, radius_tolerance, overlap_tolerance, relax_steps, inflate)| Method {
            insertions,
            grid,
            radius_tolerance,
            overlap_tolerance,
            relax_steps,
            inflate,
        })
}

fn params(m: &Method) -> XpsParams {
    XpsParams {
        insertions: m.insertions,
        grid: m.grid,
        cooling_k: 0.01,
        radius_tolerance: m.radius_tolerance,
        overlap_tolerance: m.overlap_tolerance,
        oddf: (0.04, 0.2),
        relax: m.relax_steps.map(|steps| DemParams {
            steps,
            stiffness: 1.0,
            damping: 0.2,
            restitution: 0.5,
            stop_overlap: RELAX_STOP_OVERLAP,
            stop_free: true,
            integrator: Integrator::Fire,
            fire_dt_max: grainpack_core::dem::fire::DT_MAX_REL,
            stall_steps: grainpack_core::dem::STALL_STEPS,
        }),
        inflate: m.inflate,
        swap_tries: 0,
        local_reach: 0.0,
    }
}

/// A 3D container, sized in units of the largest radius.
#[derive(Debug, Clone)]
enum Shape3 {
    Box {
        size: [f64; 3],
    },
    Sphere {
        radius: f64,
    },
    Cylinder {
        radius: f64,
        height: f64,
    },
    /// A regular tetrahedron of circumradius `size`, its corners moved by `jitter`
    /// (fractions of `size`).
    Tetrahedron {
        size: f64,
        jitter: [[f64; 3]; 4],
    },
    /// A box of sides `size` sheared by `shear` (off-diagonal terms).
    Sheared {
        size: [f64; 3],
        shear: [f64; 3],
    },
    /// The octahedron with corners `±semi[a]` on each axis.
    Octahedron {
        semi: [f64; 3],
    },
}

fn shape3_strategy() -> impl Strategy<Value = Shape3> {
    let side = 4.0f64..7.0;
    let jitter = prop::array::uniform4(prop::array::uniform3(-0.12f64..0.12));
    prop_oneof![
        prop::array::uniform3(side.clone()).prop_map(|size| Shape3::Box { size }),
        (2.2f64..3.5).prop_map(|radius| Shape3::Sphere { radius }),
        (2.2f64..3.5, 4.0f64..7.0).prop_map(|(radius, height)| Shape3::Cylinder { radius, height }),
        (5.0f64..7.0, jitter).prop_map(|(size, jitter)| Shape3::Tetrahedron { size, jitter }),
        (prop::array::uniform3(side.clone()), prop::array::uniform3(-0.3f64..0.3))
            .prop_map(|(size, shear)| Shape3::Sheared { size, shear }),
        prop::array::uniform3(2.8f64..4.5).prop_map(|semi| Shape3::Octahedron { semi }),
    ]
}

/// Vertices and triangles of a mesh.
type Soup = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// A convex polyhedron: vertices and outward triangles.
fn polyhedron(shape: &Shape3, unit: f64, at: [f64; 3]) -> Option<Soup> {
    let (mut v, faces): (Vec<[f64; 3]>, Vec<Vec<u32>>) = match shape {
        Shape3::Tetrahedron { size, jitter } => {
            let s = size / 3f64.sqrt();
            let base = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
            let v = (0..4).map(|i| std::array::from_fn(|a| s * base[i][a] + size * jitter[i][a])).collect();
            (v, vec![vec![0, 1, 2], vec![0, 1, 3], vec![0, 2, 3], vec![1, 2, 3]])
        }
        Shape3::Sheared { size, shear } => {
            let v = (0..8)
                .map(|i| {
                    let u =
                        [(i & 1) as f64 * size[0], ((i >> 1) & 1) as f64 * size[1], ((i >> 2) & 1) as f64 * size[2]];
                    [u[0] + shear[0] * u[1], u[1] + shear[1] * u[2], u[2] + shear[2] * u[0]]
                })
                .collect();
            let quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
            (v, quads.iter().flat_map(|q| [vec![q[0], q[1], q[2]], vec![q[0], q[2], q[3]]]).collect())
        }
        Shape3::Octahedron { semi } => {
            let mut v = Vec::new();
            for a in 0..3 {
                for s in [1.0, -1.0] {
                    let mut p = [0.0; 3];
                    p[a] = s * semi[a];
                    v.push(p);
                }
            }
            let mut f = Vec::new();
            for x in [0, 1] {
                for y in [2, 3] {
                    for z in [4, 5] {
                        f.push(vec![x, y, z]);
                    }
                }
            }
            (v, f)
        }
        _ => return None,
    };
    for p in &mut v {
        for a in 0..3 {
            p[a] = at[a] + unit * p[a];
        }
    }
    // wind every face away from the centroid
    let c: [f64; 3] = std::array::from_fn(|a| v.iter().map(|p| p[a]).sum::<f64>() / v.len() as f64);
    let tris = faces
        .iter()
        .map(|f| {
            let (a, b, cc) = (v[f[0] as usize], v[f[1] as usize], v[f[2] as usize]);
            let n = cross(sub(b, a), sub(cc, a));
            if dot(n, sub(a, c)) > 0.0 {
                [f[0], f[1], f[2]]
            } else {
                [f[0], f[2], f[1]]
            }
        })
        .collect();
    Some((v, tris))
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// The exact signed distance of a container, computed here from its definition.
enum Exact3 {
    Box {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    Sphere {
        c: [f64; 3],
        r: f64,
    },
    Cylinder {
        c: [f64; 3],
        r: f64,
        h: f64,
    },
    /// Outward unit normals and a point of every face plane (convex: inside, the distance
    /// is the smallest plane distance; outside it is negative).
    Convex(Vec<([f64; 3], [f64; 3])>),
}

impl Exact3 {
    fn inside_distance(&self, p: [f64; 3]) -> f64 {
        match self {
            Exact3::Box { lo, hi } => (0..3).map(|a| (p[a] - lo[a]).min(hi[a] - p[a])).fold(f64::INFINITY, f64::min),
            Exact3::Sphere { c, r } => r - dot(sub(p, *c), sub(p, *c)).sqrt(),
            Exact3::Cylinder { c, r, h } => {
                let rho = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
                (r - rho).min(p[2] - c[2]).min(c[2] + h - p[2])
            }
            Exact3::Convex(planes) => planes.iter().map(|(n, q)| dot(*n, sub(*q, p))).fold(f64::INFINITY, f64::min),
        }
    }
}

/// The container for the packer (with what it needs kept alive) and its exact geometry.
struct Container3 {
    domain: Box<dyn Domain3>,
    exact: Exact3,
    extent: f64,
}

fn container3(shape: &Shape3, unit: f64, at: [f64; 3], r_min: f64, r_max: f64) -> Container3 {
    let scale = |x: f64| unit * x;
    match shape {
        Shape3::Box { size } => {
            let hi = std::array::from_fn(|a| at[a] + scale(size[a]));
            Container3 {
                domain: Box::new(Box3::new(at, hi).unwrap()),
                exact: Exact3::Box { lo: at, hi },
                extent: scale(size[0].max(size[1]).max(size[2])),
            }
        }
        Shape3::Sphere { radius } => {
            let r = scale(*radius);
            Container3 {
                domain: Box::new(Sphere3::new(at, r).unwrap()),
                exact: Exact3::Sphere { c: at, r },
                extent: 2.0 * r,
            }
        }
        Shape3::Cylinder { radius, height } => {
            let (r, h) = (scale(*radius), scale(*height));
            Container3 {
                domain: Box::new(Cylinder3::new(at, r, h).unwrap()),
                exact: Exact3::Cylinder { c: at, r, h },
                extent: h.max(2.0 * r),
            }
        }
        _ => {
            let (v, tris) = polyhedron(shape, unit, at).expect("a polyhedron");
            let planes = tris
                .iter()
                .map(|t| {
                    let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
                    let n = cross(sub(b, a), sub(c, a));
                    let l = dot(n, n).sqrt();
                    ([n[0] / l, n[1] / l, n[2] / l], a)
                })
                .collect();
            let (mut mesh, _) = TriMesh::new(v, tris).expect("a valid mesh");
            let rep = mesh.check_and_repair(false).expect("a closed polyhedron");
            assert!(!rep.flipped && rep.reoriented == 0, "the test built an inward face: {rep:?}");
            let (lo, hi) = mesh.bounds();
            let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
            // as the runner chooses: a cell of about r_min (here at most 48 cells), a band of 2 r_max
            let cells = (ext / r_min).ceil().clamp(16.0, 48.0) as usize;
            let band = 2.0 * r_max + ext / cells as f64;
            Container3 {
                domain: Box::new(MeshSdf::build(mesh, cells, band, true)),
                exact: Exact3::Convex(planes),
                extent: ext,
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// checks

/// The invariants of a packing; `nonempty`: it must hold a sphere (without relaxation a
/// container that fits the largest sphere twice over always gets one; with a short
/// relaxation every round may be undone as jammed, which leaves none).
fn check_packing<const D: usize>(
    p: &XpsPacking<D>,
    psd: &Psd,
    inside: &dyn Fn(&[f64; D]) -> f64,
    extent: f64,
    nonempty: bool,
    containment_rel: f64,
) -> Result<(), TestCaseError> {
    prop_assert!(!p.partial);
    prop_assert_eq!(p.centers.len(), p.radii.len());
    prop_assert!(!nonempty || !p.radii.is_empty(), "no sphere at all");
    let (r_min, r_max) = (psd.r_min(), psd.r_max());
    for (i, (c, &r)) in p.centers.iter().zip(&p.radii).enumerate() {
        prop_assert!(
            r >= r_min * (1.0 - RADIUS_REL) && r <= r_max * (1.0 + RADIUS_REL),
            "sphere {i}: radius {r} outside [{r_min}, {r_max}]"
        );
        let d = inside(c);
        // the rounding of the distance itself, relative to the container's size
        let slack = r * containment_rel + 1e-12 * extent;
        prop_assert!(d >= r - slack, "sphere {i} at {c:?} (r {r}) crosses the wall by {:e} r", (r - d) / r);
    }
    for i in 0..p.radii.len() {
        for j in i + 1..p.radii.len() {
            let s = p.radii[i] + p.radii[j];
            let d2: f64 = (0..D).map(|a| (p.centers[i][a] - p.centers[j][a]).powi(2)).sum();
            let overlap = (s - d2.sqrt()) / s;
            prop_assert!(overlap <= FINAL_OVERLAP_MAX, "spheres {i} and {j} overlap by {overlap:e} of r_i + r_j");
        }
    }
    Ok(())
}

fn bits<const D: usize>(p: &XpsPacking<D>) -> (Vec<[u64; D]>, Vec<u64>) {
    (p.centers.iter().map(|c| c.map(f64::to_bits)).collect(), p.radii.iter().map(|r| r.to_bits()).collect())
}

/// A 2D container: a box (`round = false`) of sides `size`, or a circle of radius `size[0] / 2`.
fn exact2(round: bool, size: [f64; 2], at: [f64; 2]) -> impl Fn(&[f64; 2]) -> f64 {
    move |p: &[f64; 2]| {
        if round {
            let r = 0.5 * size[0];
            r - ((p[0] - at[0]).powi(2) + (p[1] - at[1]).powi(2)).sqrt()
        } else {
            (p[0] - at[0]).min(at[0] + size[0] - p[0]).min(p[1] - at[1]).min(at[1] + size[1] - p[1])
        }
    }
}

fn pack2(round: bool, size: [f64; 2], at: [f64; 2], psd: &Psd, m: &Method, seed: u64) -> XpsPacking<2> {
    let dom: Box<dyn grainpack_core::domain::Domain2> = if round {
        Box::new(Circle::new(DVec2::new(at[0], at[1]), 0.5 * size[0]).unwrap())
    } else {
        Box::new(Box2::new(DVec2::new(at[0], at[1]), DVec2::new(at[0] + size[0], at[1] + size[1])).unwrap())
    };
    // as the runner chooses: a cell of half the smallest radius (here 32-256 cells)
    let ext = size[0].max(size[1]);
    let cells = (ext / (0.5 * psd.r_min())).ceil().clamp(32.0, 256.0) as usize;
    let field = DiscreteField2::new(dom.as_ref(), cells);
    xps::pack::<2, _>(&field, psd, &params(m), &mut rng_from_seed(seed), &NoProgress).expect("a 2D packing")
}

/// One 3D scenario: pack and check (containment to [`CONTAINMENT_REL`], or
/// [`RELAXED_CONTAINMENT_REL`] with relaxation).
#[allow(clippy::too_many_arguments)]
fn case_3d(
    shape: &Shape3,
    dist: &Dist,
    ratio: f64,
    volume_basis: bool,
    method: &Method,
    r_min: f64,
    at: [f64; 3],
    seed: u64,
) -> Result<(), TestCaseError> {
    let containment = if method.relax_steps.is_some() { RELAXED_CONTAINMENT_REL } else { CONTAINMENT_REL };
    case_3d_with(shape, dist, ratio, volume_basis, method, r_min, at, seed, containment)
}

#[allow(clippy::too_many_arguments)]
fn case_3d_with(
    shape: &Shape3,
    dist: &Dist,
    ratio: f64,
    volume_basis: bool,
    method: &Method,
    r_min: f64,
    at: [f64; 3],
    seed: u64,
    containment_rel: f64,
) -> Result<(), TestCaseError> {
    let psd = make_psd(dist, r_min, ratio, volume_basis, 3);
    let at = at.map(|x| x * r_min);
    let c = container3(shape, psd.r_max(), at, psd.r_min(), psd.r_max());
    let field = Field3(c.domain.as_ref());
    let p = xps::pack::<3, _>(&field, &psd, &params(method), &mut rng_from_seed(seed), &NoProgress)
        .map_err(|e| TestCaseError::fail(format!("packing refused: {e}")))?;
    check_packing(
        &p,
        &psd,
        &|x: &[f64; 3]| c.exact.inside_distance(*x),
        c.extent,
        method.relax_steps.is_none(),
        containment_rel,
    )
}

/// One 2D scenario (sizes in units of the largest radius, `at` of the smallest): pack and
/// check.
#[allow(clippy::too_many_arguments)]
fn case_2d(
    round: bool,
    size: [f64; 2],
    dist: &Dist,
    ratio: f64,
    volume_basis: bool,
    method: &Method,
    r_min: f64,
    at: [f64; 2],
    seed: u64,
    containment_rel: f64,
) -> Result<(), TestCaseError> {
    let psd = make_psd(dist, r_min, ratio, volume_basis, 2);
    let size = size.map(|x| x * psd.r_max());
    let at = at.map(|x| x * r_min);
    let p = pack2(round, size, at, &psd, method, seed);
    check_packing(
        &p,
        &psd,
        &exact2(round, size, at),
        size[0].max(size[1]),
        method.relax_steps.is_none(),
        containment_rel,
    )
}

// ---------------------------------------------------------------------------------------
// properties

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(1000), .. ProptestConfig::default() })]

    /// 3D containers: overlap, containment (exact geometry), radii.
    #[test]
    fn packings_3d_keep_every_invariant(
        shape in shape3_strategy(),
        (dist, ratio, volume_basis) in dist_strategy(),
        method in method_strategy(),
        r_min in 0.05f64..2.0,
        at in prop::array::uniform3(-10.0f64..10.0),
        seed in 0u64..10_000,
    ) {
        case_3d(&shape, &dist, ratio, volume_basis, &method, r_min, at, seed)?;
    }

    /// 2D containers through the discrete field: overlap, containment (exact), radii.
    #[test]
    fn packings_2d_keep_every_invariant(
        round in any::<bool>(),
        size in prop::array::uniform2(4.0f64..9.0),
        (dist, ratio, volume_basis) in dist_strategy(),
        method in method_strategy(),
        r_min in 0.05f64..2.0,
        at in prop::array::uniform2(-10.0f64..10.0),
        seed in 0u64..10_000,
    ) {
        let containment = if method.relax_steps.is_some() { RELAXED_CONTAINMENT_REL } else { CONTAINMENT_REL };
        case_2d(round, size, &dist, ratio, volume_basis, &method, r_min, at, seed, containment)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(500), .. ProptestConfig::default() })]

    /// The same seed gives the same packing bit for bit (3D, every kind of container).
    #[test]
    fn same_seed_same_packing_3d(
        shape in shape3_strategy(),
        (dist, ratio, volume_basis) in dist_strategy(),
        method in method_strategy(),
        seed in 0u64..10_000,
    ) {
        let psd = make_psd(&dist, 0.3, ratio, volume_basis, 3);
        let c = container3(&shape, psd.r_max(), [0.5, -1.0, 2.0], psd.r_min(), psd.r_max());
        let field = Field3(c.domain.as_ref());
        let run = || xps::pack::<3, _>(&field, &psd, &params(&method), &mut rng_from_seed(seed), &NoProgress).unwrap();
        let (a, b) = (run(), run());
        prop_assert_eq!(bits(&a), bits(&b));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(500), .. ProptestConfig::default() })]

    /// The same seed gives the same packing bit for bit (2D).
    #[test]
    fn same_seed_same_packing_2d(
        round in any::<bool>(),
        size in prop::array::uniform2(4.0f64..9.0),
        (dist, ratio, volume_basis) in dist_strategy(),
        method in method_strategy(),
        seed in 0u64..10_000,
    ) {
        let psd = make_psd(&dist, 0.3, ratio, volume_basis, 2);
        let size = size.map(|x| x * psd.r_max());
        let (a, b) = (pack2(round, size, [1.0, 2.0], &psd, &method, seed), pack2(round, size, [1.0, 2.0], &psd, &method, seed));
        prop_assert_eq!(bits(&a), bits(&b));
    }
}

/// The checks catch what they claim to: a packing with an overlapping pair, a sphere across
/// the wall or a radius out of range is refused.
#[test]
fn the_checks_can_fail() {
    let psd = make_psd(&Dist::Uniform, 1.0, 2.0, false, 3);
    let exact = Exact3::Box { lo: [0.0; 3], hi: [10.0; 3] };
    let inside = |x: &[f64; 3]| exact.inside_distance(*x);
    let good = XpsPacking::<3> {
        centers: vec![[2.0; 3], [5.0, 2.0, 2.0]],
        radii: vec![1.5, 1.5],
        partial: false,
        stats: Default::default(),
    };
    assert!(check_packing(&good, &psd, &inside, 10.0, true, CONTAINMENT_REL).is_ok());
    let mut overlapping = good.clone();
    overlapping.centers[1][0] = 4.99;
    assert!(check_packing(&overlapping, &psd, &inside, 10.0, true, CONTAINMENT_REL).is_err());
    let mut outside = good.clone();
    outside.centers[0][2] = 1.49;
    assert!(check_packing(&outside, &psd, &inside, 10.0, true, CONTAINMENT_REL).is_err());
    let mut too_big = good.clone();
    too_big.radii[0] = 2.01;
    assert!(check_packing(&too_big, &psd, &inside, 10.0, true, CONTAINMENT_REL).is_err());
    // the exact distances of the mesh shapes agree with the primitives where they coincide
    let c = container3(&Shape3::Sheared { size: [4.0, 5.0, 6.0], shear: [0.0; 3] }, 1.0, [1.0, 2.0, 3.0], 0.2, 0.5);
    let b = Exact3::Box { lo: [1.0, 2.0, 3.0], hi: [5.0, 7.0, 9.0] };
    for p in [[2.0, 3.0, 4.0], [4.9, 6.0, 8.5], [3.0, 4.5, 6.0], [0.0, 0.0, 0.0]] {
        assert!((c.exact.inside_distance(p) - b.inside_distance(p)).abs() < 1e-12 || b.inside_distance(p) < 0.0);
    }
    let mesh_d = c.domain.exact_distance_gradient([2.0, 3.0, 4.0]).0;
    assert!((mesh_d - 1.0).abs() < 1e-9, "{mesh_d}");
}

/// Regression cases proptest once shrank to: after a relaxation a sphere near an edge or
/// corner stayed across a wall by a few 1e-6 of its radius (3.2e-6 r in a cylinder, 1.6e-6 r
/// in a box, 2.6e-6 r for a disk in a square), more than the insertion's slack, because the
/// boundary correction (Eq. 9) moved a sphere once, along the nearest wall's gradient only.
/// The correction now repeats until the sphere is inside (dem::WALL_PROJECTIONS) and every
/// relaxation ends with exact walls.
#[test]
fn relaxed_spheres_stay_within_the_insertion_slack() {
    let m = Method {
        insertions: 2,
        grid: 5,
        radius_tolerance: 0.01,
        overlap_tolerance: 0.13236043943409082,
        relax_steps: Some(45),
        inflate: 1.0,
    };
    let cylinder = Shape3::Cylinder { radius: 2.2279724978945343, height: 5.752604808017325 };
    let a =
        case_3d_with(&cylinder, &Dist::Uniform, 1.0492678255501364, false, &m, 0.05, [0.0; 3], 5682, CONTAINMENT_REL);
    let m = Method {
        insertions: 3,
        grid: 7,
        radius_tolerance: 0.05,
        overlap_tolerance: 0.3711743075609921,
        relax_steps: Some(265),
        inflate: 1.0,
    };
    let cuboid = Shape3::Box { size: [6.030409812746155, 4.839805625704709, 6.168997640784309] };
    let hist = Dist::Histogram(vec![0.5405420583103427, 0.8969800240378516]);
    let b = case_3d_with(&cuboid, &hist, 1.285065678829246, true, &m, 0.05, [0.0; 3], 1344, CONTAINMENT_REL);
    // 2D, a disk in the corner of a box (2.6e-6 r)
    let m = Method {
        insertions: 6,
        grid: 6,
        radius_tolerance: 0.01,
        overlap_tolerance: 0.2400905954194313,
        relax_steps: Some(281),
        inflate: 1.0,
    };
    let hist = Dist::Histogram(vec![0.7827225289424705, 0.4636757497224361]);
    let c = case_2d(
        false,
        [5.808288098597464, 4.499874849504497],
        &hist,
        3.2904407280924977,
        false,
        &m,
        0.05,
        [0.0; 2],
        7158,
        CONTAINMENT_REL,
    );
    assert!(a.is_ok() && b.is_ok() && c.is_ok(), "cylinder: {a:?}; box: {b:?}; square: {c:?}");
}
