//! Periodic cells (a torus, no walls): the neighbour search finds every pair across the
//! faces by the minimum image, and XProtoSphere in a cell keeps its invariants there:
//!
//! * no pair overlaps by more than [`xps::FINAL_OVERLAP_MAX`] of `r_i + r_j`, measured by
//!   the minimum image (brute force over all pairs here, not the packer's lists);
//! * every centre lies in the cell `[lo, hi)`;
//! * every radius lies in `[r_min, r_max]`;
//! * the same seed gives the same packing bit for bit, whatever the number of threads.
//!
//! Cases per property: `PROPTEST_CASES` when set, else the default below.

use grainpack_core::dem::{DemParams, Integrator, NeighborList};
use grainpack_core::field::PeriodicField;
use grainpack_core::metrics::{contacts_in, overlap_stats_in};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use grainpack_core::rng_from_seed;
use grainpack_core::spatial::Periodicity;
use grainpack_core::xps::{self, XpsPacking, XpsParams, FINAL_OVERLAP_MAX, RELAX_STOP_OVERLAP};
use proptest::prelude::*;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn uniform(r_min: f64, r_max: f64, dim: u8) -> Psd {
    let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: r_min, max: r_max }, basis: Basis::Number };
    Psd::new(spec, dim).unwrap()
}

fn params(relax: bool) -> XpsParams {
    XpsParams {
        insertions: 12,
        grid: 0,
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
            integrator: Integrator::Fire,
            fire_dt_max: grainpack_core::dem::fire::DT_MAX_REL,
            stall_steps: grainpack_core::dem::STALL_STEPS,
        }),
        inflate: 1.02,
        swap_tries: 0,
        local_reach: 0.0,
    }
}

/// Brute-force minimum-image pairs within `reach` of touching.
fn brute<const D: usize>(c: &[[f64; D]], r: &[f64], cell: &Periodicity<D>, reach: f64) -> Vec<(u32, u32)> {
    let mut out = vec![];
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            if cell.distance(&c[i], &c[j]) < r[i] + r[j] + reach {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

fn check<const D: usize>(p: &XpsPacking<D>, lo: [f64; D], hi: [f64; D], psd: &Psd) {
    let cell = Periodicity::cell(lo, hi).unwrap();
    for c in &p.centers {
        assert!((0..D).all(|a| c[a] >= lo[a] && c[a] < hi[a]), "centre {c:?} outside the cell");
    }
    for &r in &p.radii {
        assert!(r >= psd.r_min() * (1.0 - 1e-9) && r <= psd.r_max() * (1.0 + 1e-9));
    }
    for (i, j) in brute(&p.centers, &p.radii, &cell, 0.0) {
        let (i, j) = (i as usize, j as usize);
        let s = p.radii[i] + p.radii[j];
        let rel = (s - cell.distance(&p.centers[i], &p.centers[j])) / s;
        assert!(rel <= FINAL_OVERLAP_MAX, "pair {i} {j} overlaps by {rel}");
    }
}

#[test]
fn a_cell_packs_across_its_faces() {
    let psd = uniform(0.05, 0.1, 3);
    let (lo, hi) = ([0.0; 3], [1.0, 0.8, 0.9]);
    let field = PeriodicField::<3>::new(lo, hi).unwrap();
    let p = xps::pack::<3, _>(&field, &psd, &params(true), &mut rng_from_seed(3), &NoProgress).unwrap();
    check(&p, lo, hi, &psd);
    let cell = Periodicity::cell(lo, hi).unwrap();
    // contacts across the faces exist: some pair is closer by the minimum image than plainly
    let across = contacts_in(&p.centers, &p.radii, 0.05, &cell)
        .iter()
        .filter(|&&(i, j)| {
            let (a, b) = (&p.centers[i as usize], &p.centers[j as usize]);
            let plain = (0..3).map(|q| (a[q] - b[q]).powi(2)).sum::<f64>().sqrt();
            cell.distance(a, b) < plain - 1e-12
        })
        .count();
    assert!(across > 10, "only {across} contacts across the faces");
    assert!(xps::solid_fraction::<3>(&p.radii, 0.72) > 0.5);
    assert!(overlap_stats_in(&p.centers, &p.radii, &cell).max_rel <= FINAL_OVERLAP_MAX);
}

#[test]
fn same_seed_same_bytes_whatever_the_threads() {
    let psd = uniform(0.04, 0.08, 3);
    let field = PeriodicField::<3>::new([0.0; 3], [0.7; 3]).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let p = pool.install(|| xps::pack::<3, _>(&field, &psd, &params(true), &mut rng_from_seed(9), &NoProgress));
        let p = p.unwrap();
        (
            p.centers.iter().map(|c| c.map(f64::to_bits)).collect::<Vec<_>>(),
            p.radii.iter().map(|r| r.to_bits()).collect::<Vec<_>>(),
        )
    };
    assert_eq!(run(1), run(3));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), .. ProptestConfig::default() })]

    /// The periodic neighbour list holds exactly the minimum-image pairs within reach.
    #[test]
    fn neighbour_lists_wrap(
        balls in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.02f64..0.1), 2..120),
        side in prop::array::uniform3(0.8f64..2.0),
        skin in 0.0f64..0.05,
    ) {
        let c: Vec<[f64; 3]> = balls.iter().map(|b| [b.0 * side[0], b.1 * side[1], b.2 * side[2]]).collect();
        let r: Vec<f64> = balls.iter().map(|b| b.3).collect();
        let cell = Periodicity::cell([0.0; 3], side).unwrap();
        let list = NeighborList::build_in(&c, &r, skin, &cell);
        let mut got = vec![];
        for i in 0..c.len() {
            for &j in list.neighbors(i) {
                if j as usize > i {
                    got.push((i as u32, j));
                }
            }
        }
        prop_assert_eq!(got, brute(&c, &r, &cell, skin));
    }

    /// XProtoSphere in small 2D and 3D cells keeps every invariant.
    #[test]
    fn small_cells_keep_every_invariant(
        side in prop::array::uniform3(0.5f64..1.0),
        relax in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let psd = uniform(0.05, 0.1, 3);
        let field = PeriodicField::<3>::new([0.0; 3], side).unwrap();
        let p = xps::pack::<3, _>(&field, &psd, &params(relax), &mut rng_from_seed(seed), &NoProgress).unwrap();
        check(&p, [0.0; 3], side, &psd);
        let lo2 = [-0.5, 0.25];
        let hi2 = [-0.5 + side[0], 0.25 + side[1]];
        let psd2 = uniform(0.03, 0.06, 2);
        let f2 = PeriodicField::<2>::new(lo2, hi2).unwrap();
        let p2 = xps::pack::<2, _>(&f2, &psd2, &params(relax), &mut rng_from_seed(seed), &NoProgress).unwrap();
        check(&p2, lo2, hi2, &psd2);
    }
}

/// The 3D advancing front in a periodic cell: no overlap by the minimum image, every
/// centre in the cell, contacts across the faces.
#[test]
fn the_3d_front_packs_a_cell() {
    use grainpack_core::pack3d::{self, Af3dParams};
    let psd = uniform(0.04, 0.08, 3);
    let (lo, hi) = ([0.0; 3], [0.9, 1.0, 0.8]);
    let field = PeriodicField::<3>::new(lo, hi).unwrap();
    let p = pack3d::pack(&field, &psd, &Af3dParams::default(), &mut rng_from_seed(2), &NoProgress).unwrap();
    let cell = Periodicity::cell(lo, hi).unwrap();
    for c in &p.centers {
        assert!((0..3).all(|a| c[a] >= lo[a] && c[a] < hi[a]), "centre {c:?} outside the cell");
    }
    for (i, j) in brute(&p.centers, &p.radii, &cell, 0.0) {
        let (i, j) = (i as usize, j as usize);
        let s = p.radii[i] + p.radii[j];
        assert!(cell.distance(&p.centers[i], &p.centers[j]) >= s * (1.0 - 1e-9), "pair {i} {j} overlaps");
    }
    let fraction = xps::solid_fraction::<3>(&p.radii, 0.72);
    assert!(fraction > 0.55, "solid fraction {fraction}");
    let z = 2.0 * contacts_in(&p.centers, &p.radii, 0.05, &cell).len() as f64 / p.centers.len() as f64;
    assert!(z > 5.0, "coordination {z}");
    // half of each scan on a helper thread: the same packing
    let helped = Af3dParams { scan_helper: true, ..Af3dParams::default() };
    let q = pack3d::pack(&field, &psd, &helped, &mut rng_from_seed(2), &NoProgress).unwrap();
    assert_eq!((&p.centers, &p.radii, p.stats.candidates), (&q.centers, &q.radii, q.stats.candidates));
}
