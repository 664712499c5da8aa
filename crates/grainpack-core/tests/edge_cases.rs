//! Numerical edge cases of the 2D advancing front: monodisperse packs (degenerate halo
//! intersections), extreme radius ratios, containers barely larger than one particle,
//! coordinates far from the origin, tiny and huge units.

use grainpack_core::domain::{Box2, Circle, Domain2};
use grainpack_core::pack2d::{pack_advancing_front, AfParams, Packing2, Variant};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::{rng_from_seed, DVec2};

mod common;
use common::check_packing;

fn psd(d: RadiusDistribution) -> Psd {
    Psd::new(PsdSpec { distribution: d, basis: Basis::Number }, 2).unwrap()
}

fn density(p: &Packing2, d: &dyn Domain2) -> f64 {
    p.radii.iter().map(|r| std::f64::consts::PI * r * r).sum::<f64>() / d.area()
}

fn pack(d: &dyn Domain2, psd: &Psd, v: Variant) -> Packing2 {
    pack_advancing_front(d, psd, &AfParams::for_variant(v), &mut rng_from_seed(3), &NoProgress).unwrap()
}

#[test]
fn monodisperse_packs_without_overlap() {
    let d = Box2::new(DVec2::ZERO, DVec2::new(20.0, 20.0)).unwrap();
    let s = psd(RadiusDistribution::Constant { value: 0.25 });
    for v in [Variant::AF16, Variant::AFMesh, Variant::AFMeshOLSIS, Variant::AFMeshOLSISBS] {
        let p = pack(&d, &s, v);
        check_packing(&p, &d, &s).unwrap();
        assert!(density(&p, &d) > 0.75, "{v:?}: {}", density(&p, &d));
    }
}

#[test]
fn radius_ratio_one_to_fifty() {
    let d = Circle::new(DVec2::new(1.0, -2.0), 12.0).unwrap();
    let s = psd(RadiusDistribution::Uniform { min: 0.02, max: 1.0 });
    for v in [Variant::AF16, Variant::AFMeshOLSIS] {
        let p = pack(&d, &s, v);
        check_packing(&p, &d, &s).unwrap();
        assert!(density(&p, &d) > 0.75, "{v:?}: {}", density(&p, &d));
    }
}

#[test]
fn container_barely_larger_than_one_particle_is_refused_clearly() {
    let s = psd(RadiusDistribution::Constant { value: 1.0 });
    let d = Box2::new(DVec2::ZERO, DVec2::new(2.05, 2.05)).unwrap();
    let e = pack_advancing_front(&d, &s, &AfParams::for_variant(Variant::AFMesh), &mut rng_from_seed(1), &NoProgress)
        .unwrap_err();
    assert!(e.to_string().contains("two touching particles"), "{e}");
    // room for two side by side around the centre: both are placed, nothing overlaps
    let d = Box2::new(DVec2::ZERO, DVec2::new(6.1, 2.05)).unwrap();
    let p = pack(&d, &s, Variant::AFMesh);
    assert!((2..=3).contains(&p.centers.len()), "{} disks", p.centers.len());
    check_packing(&p, &d, &s).unwrap();
}

#[test]
fn tiny_and_huge_units_give_the_same_packing_shape() {
    let base = {
        let d = Box2::new(DVec2::ZERO, DVec2::new(10.0, 10.0)).unwrap();
        let s = psd(RadiusDistribution::Uniform { min: 0.1, max: 0.3 });
        let p = pack(&d, &s, Variant::AFMesh);
        check_packing(&p, &d, &s).unwrap();
        (p.centers.len(), density(&p, &d))
    };
    for k in [1e-6, 1e6] {
        let d = Box2::new(DVec2::ZERO, DVec2::new(10.0 * k, 10.0 * k)).unwrap();
        let s = psd(RadiusDistribution::Uniform { min: 0.1 * k, max: 0.3 * k });
        let p = pack(&d, &s, Variant::AFMesh);
        check_packing(&p, &d, &s).unwrap();
        let n = p.centers.len() as f64;
        assert!((n / base.0 as f64 - 1.0).abs() < 0.02, "scale {k}: {n} disks against {}", base.0);
        assert!((density(&p, &d) - base.1).abs() < 0.01, "scale {k}");
    }
}
