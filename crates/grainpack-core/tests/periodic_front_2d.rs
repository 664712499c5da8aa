//! The 2D advancing front in a periodic cell (a torus, no walls), over the thesis's
//! variants and random cells:
//!
//! * every centre lies in the cell `[lo, hi)` and every radius in the distribution's range;
//! * no pair overlaps beyond the collision tolerance, measured by the minimum image (brute
//!   force over all pairs here, not the packer's grid);
//! * the contact mesh is consistent ([`ContactMesh::check`]: twins, sorted stars, every
//!   polygon's walk closes without going around the torus, positive area), every mesh edge
//!   is a contact by the minimum image, and edge sides add up;
//! * the mesh closes across the sides: some of its edges and polygons cross them, and once
//!   no edge faces the outer region it tiles the torus (Euler characteristic 0);
//! * the same seed gives the same packing bit for bit.
//!
//! Cases per property: `PROPTEST_CASES` when set, else the default below.

use grainpack_core::domain::{Box2, Domain2, PeriodicCell2};
use grainpack_core::mesh::{ContactMesh, OUTER};
use grainpack_core::pack2d::{pack_advancing_front, AfParams, Packing2, Variant};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::spatial::Periodicity;
use grainpack_core::tolerance::OVERLAP_REL;
use grainpack_core::{rng_from_seed, DVec2};
use proptest::prelude::*;

const VARIANTS: [Variant; 5] =
    [Variant::AF16, Variant::AFMesh, Variant::AFMeshIS, Variant::AFMeshOLS, Variant::AFMeshOLSIS];

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn uniform(r_min: f64, r_max: f64) -> Psd {
    Psd::new(PsdSpec { distribution: RadiusDistribution::Uniform { min: r_min, max: r_max }, basis: Basis::Number }, 2)
        .unwrap()
}

/// Every invariant of the module documentation; returns how many mesh edges cross a side
/// and how many edge sides face the outer region.
fn check(p: &Packing2, lo: DVec2, hi: DVec2, psd: &Psd, contact_rel: f64) -> Result<(usize, usize), String> {
    let cell = Periodicity::cell(lo.to_array(), hi.to_array()).unwrap();
    let n = p.centers.len();
    let eps = psd.r_min() * OVERLAP_REL;
    for (i, (c, &r)) in p.centers.iter().zip(&p.radii).enumerate() {
        if !(c.x >= lo.x && c.x < hi.x && c.y >= lo.y && c.y < hi.y) {
            return Err(format!("centre {i} {c} outside the cell"));
        }
        if !(r >= psd.r_min() && r <= psd.r_max()) {
            return Err(format!("radius {r} outside the distribution"));
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let gap = cell.delta2(p.centers[i], p.centers[j]).length() - p.radii[i] - p.radii[j];
            if gap < -eps {
                return Err(format!("particles {i} and {j} overlap by {}", -gap));
            }
        }
    }
    let mesh: &ContactMesh = &p.mesh;
    mesh.check(&p.centers)?;
    let mut crossing = 0;
    let mut outer = 0;
    for u in 0..n as u32 {
        for e in mesh.star(u) {
            let (a, b) = (p.centers[u as usize], p.centers[e.to as usize]);
            let s = p.radii[u as usize] + p.radii[e.to as usize];
            let gap = cell.delta2(b, a).length() - s;
            if gap > contact_rel * s + 1e-12 {
                return Err(format!("mesh edge {u}-{} has a gap of {gap}", e.to));
            }
            crossing += ((b - a).abs().cmpgt(0.5 * (hi - lo)).any() && u < e.to) as usize;
            outer += (e.face == OUTER) as usize;
        }
    }
    let sides: usize = mesh.faces().map(|(_, f)| f.sides()).sum();
    if sides + outer != 2 * mesh.edge_count() {
        return Err(format!("{sides} polygon sides + {outer} outer sides != 2 x {} edges", mesh.edge_count()));
    }
    if outer == 0 {
        let v = (0..n as u32).filter(|&v| mesh.degree(v) > 0).count() as i64;
        let chi = v - mesh.edge_count() as i64 + mesh.polygon_count() as i64;
        if chi != 0 {
            return Err(format!("closed mesh with V - E + F = {chi}, not the torus's 0"));
        }
    }
    Ok((crossing, outer))
}

fn pack(dom: &dyn Domain2, psd: &Psd, variant: Variant, seed: u64) -> Packing2 {
    pack_advancing_front(dom, psd, &AfParams::for_variant(variant), &mut rng_from_seed(seed), &NoProgress).unwrap()
}

#[test]
fn every_variant_packs_a_cell_and_closes_its_mesh_across_the_sides() {
    let (lo, hi) = (DVec2::new(-1.0, 2.0), DVec2::new(11.0, 12.0));
    let cell = PeriodicCell2::new(lo, hi).unwrap();
    let psd = uniform(0.2, 0.4);
    for variant in VARIANTS {
        let p = pack(&cell, &psd, variant, 7);
        let params = AfParams::for_variant(variant);
        let (crossing, outer) =
            check(&p, lo, hi, &psd, params.contact_tolerance).unwrap_or_else(|e| panic!("{variant:?}: {e}"));
        assert!(crossing > 10, "{variant:?}: only {crossing} mesh edges cross the sides");
        // the pack wraps both ways: no outer region is left, the polygons tile the torus
        assert_eq!(outer, 0, "{variant:?}: {outer} edge sides still face the outer region");
        if variant != Variant::AF16 {
            // the polygons that cross a side are polygons like the others
            let across = p.mesh.faces().filter(|(_, f)| {
                f.verts
                    .iter()
                    .any(|&v| (p.centers[v as usize] - p.centers[f.verts[0] as usize]).abs().max_element() > 5.0)
            });
            assert!(across.count() > 5, "{variant:?}: no polygon crosses the sides");
        }
        let fraction: f64 = p.radii.iter().map(|r| std::f64::consts::PI * r * r).sum::<f64>() / cell.area();
        // without walls the cell packs at least as densely as a box of the same size
        let bx = Box2::new(lo, hi).unwrap();
        let q = pack(&bx, &psd, variant, 7);
        let box_fraction: f64 = q.radii.iter().map(|r| std::f64::consts::PI * r * r).sum::<f64>() / bx.area();
        assert!(fraction > box_fraction, "{variant:?}: cell {fraction} against box {box_fraction}");
        assert!(fraction > 0.80, "{variant:?}: solid fraction {fraction}");
    }
}

#[test]
fn the_same_seed_gives_the_same_bits() {
    let cell = PeriodicCell2::new(DVec2::ZERO, DVec2::new(8.0, 6.0)).unwrap();
    let psd = uniform(0.1, 0.3);
    let a = pack(&cell, &psd, Variant::AFMeshOLSIS, 3);
    let b = pack(&cell, &psd, Variant::AFMeshOLSIS, 3);
    let bits = |p: &Packing2| p.centers.iter().flat_map(|c| [c.x.to_bits(), c.y.to_bits()]).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.radii, b.radii);
    assert_ne!(bits(&a), bits(&pack(&cell, &psd, Variant::AFMeshOLSIS, 4)));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(96), .. ProptestConfig::default() })]

    #[test]
    fn random_cells_keep_every_invariant(
        x in -30.0f64..30.0,
        y in -30.0f64..30.0,
        w in 10.0f64..30.0,
        h in 10.0f64..30.0,
        r_min in 0.2f64..0.5,
        ratio in 1.0f64..5.0,
        variant in 0usize..5,
        seed in 0u64..1000,
    ) {
        let r_max = r_min * ratio;
        let (lo, hi) = (DVec2::new(x, y), DVec2::new(x + w * r_max, y + h * r_max));
        let cell = PeriodicCell2::new(lo, hi).unwrap();
        let psd = uniform(r_min, r_max.max(r_min * 1.0001));
        let p = pack(&cell, &psd, VARIANTS[variant], seed);
        let rel = AfParams::for_variant(VARIANTS[variant]).contact_tolerance;
        prop_assert!(check(&p, lo, hi, &psd, rel).is_ok(), "{:?}", check(&p, lo, hi, &psd, rel));
    }
}
