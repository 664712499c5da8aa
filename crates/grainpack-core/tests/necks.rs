//! Regions behind necks narrower than one particle (issue 32): after the front stops at a
//! neck, every region that can still hold disks of the distribution gets a front of its
//! own. Checked on generated containers: the largest empty disk inside the container
//! (computed here on a fine grid over the container's box, against the exact segment
//! distance) is at most r_max, no overlap, everything inside, the contact mesh consistent
//! with one component per front, and the same seed giving the same packing.

use grainpack_core::domain::{Domain2, Outline, PolygonDomain};
use grainpack_core::geometry::halo_intersection;
use grainpack_core::mesh::ContactMesh;
use grainpack_core::pack2d::{pack_advancing_front, AfParams, Packing2, Variant};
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

/// `rooms` square rooms of side `side` in a row, each joined to the next by a channel of
/// width `w` and length `len` at mid height (counter-clockwise).
fn rooms_in_a_row(rooms: usize, side: f64, w: f64, len: f64) -> Vec<DVec2> {
    let (y0, y1) = (0.5 * (side - w), 0.5 * (side + w));
    let step = side + len;
    let mut bottom = Vec::new();
    let mut top = Vec::new();
    for k in 0..rooms {
        let x0 = k as f64 * step;
        let x1 = x0 + side;
        if k > 0 {
            bottom.push(DVec2::new(x0, y0));
            top.push(DVec2::new(x0, y1));
        }
        bottom.push(DVec2::new(x0, 0.0));
        bottom.push(DVec2::new(x1, 0.0));
        top.push(DVec2::new(x0, side));
        top.push(DVec2::new(x1, side));
        if k + 1 < rooms {
            bottom.push(DVec2::new(x1, y0));
            top.push(DVec2::new(x1, y1));
        }
    }
    bottom.extend(top.into_iter().rev());
    bottom
}

/// Two disks of radius `big` whose centres are `gap` apart, joined by a channel of width
/// `w`: a dumbbell (counter-clockwise, `n` vertices per disk).
fn dumbbell(big: f64, gap: f64, w: f64, n: usize) -> Vec<DVec2> {
    let a0 = (0.5 * w / big).asin();
    let arc = |c: DVec2, start: f64| -> Vec<DVec2> {
        (0..=n)
            .map(|k| {
                let a = start + a0 + (std::f64::consts::TAU - 2.0 * a0) * k as f64 / n as f64;
                c + big * DVec2::new(a.cos(), a.sin())
            })
            .collect()
    };
    let mut ring = arc(DVec2::ZERO, 0.0);
    ring.extend(arc(DVec2::new(gap, 0.0), std::f64::consts::PI));
    ring
}

fn domain(ring: Vec<DVec2>, psd: &Psd) -> PolygonDomain {
    let mut o = Outline::single(ring, vec![]);
    o.normalize();
    PolygonDomain::new(o, psd.r_min(), psd.r_max()).unwrap()
}

/// Radius of the largest disk inside `d` touching no particle, on a grid of spacing `h`
/// over the container's box (a lower bound within `h / sqrt 2` of the truth), by the
/// exact segment distance; with where it is.
fn largest_empty(p: &Packing2, d: &PolygonDomain, h: f64) -> (f64, DVec2) {
    let bb = d.bounding_box();
    let r_max = p.radii.iter().cloned().fold(0.0, f64::max);
    let cell = 2.0 * r_max;
    let nx = (bb.size().x / cell).ceil() as usize + 1;
    let ny = (bb.size().y / cell).ceil() as usize + 1;
    let mut buckets = vec![Vec::new(); nx * ny];
    let key = |c: DVec2| {
        let q = ((c - bb.min) / cell).floor().max(DVec2::ZERO);
        ((q.x as usize).min(nx - 1), (q.y as usize).min(ny - 1))
    };
    for (i, &c) in p.centers.iter().enumerate() {
        let (a, b) = key(c);
        buckets[b * nx + a].push(i);
    }
    let mut best = (0.0, bb.min);
    let (mx, my) = ((bb.size().x / h) as usize + 1, (bb.size().y / h) as usize + 1);
    for j in 0..my {
        for i in 0..mx {
            let q = bb.min + DVec2::new(i as f64, j as f64) * h;
            let mut free = d.segments().brute_force_signed_distance(q);
            if free <= best.0 {
                continue;
            }
            // rings of buckets outwards until no closer particle can be found
            let (a, b) = key(q);
            for ring in 0..nx.max(ny) {
                if (ring as f64 - 1.0) * cell - r_max > free {
                    break;
                }
                for bj in b.saturating_sub(ring)..=(b + ring).min(ny - 1) {
                    for bi in a.saturating_sub(ring)..=(a + ring).min(nx - 1) {
                        if bi.abs_diff(a) != ring && bj.abs_diff(b) != ring {
                            continue;
                        }
                        for &k in &buckets[bj * nx + bi] {
                            free = free.min((q - p.centers[k]).length() - p.radii[k]);
                        }
                    }
                }
            }
            if free > best.0 {
                best = (free, q);
            }
        }
    }
    best
}

/// Everything the issue asks of a packing of a container with necks.
fn check_necks(p: &Packing2, d: &PolygonDomain, psd: &Psd, lo: f64) -> Result<(), String> {
    check_packing_with(p, d, psd, lo)?;
    let eps = psd.r_min() * OVERLAP_REL;
    for (i, (&c, &r)) in p.centers.iter().zip(&p.radii).enumerate() {
        if d.segments().brute_force_signed_distance(c) < r - eps {
            return Err(format!("particle {i} at {c} crosses the boundary"));
        }
    }
    let (e, at) = largest_empty(p, d, 0.25 * psd.r_min());
    if e > psd.r_max() {
        return Err(format!("an empty disk of radius {e} at {at} (r_max {})", psd.r_max()));
    }
    Ok(())
}

#[test]
fn rooms_behind_necks_get_fronts_of_their_own() {
    let psd = uniform(0.3, 0.5);
    // channels 0.4 wide: narrower than the smallest disk's diameter 0.6
    let d = domain(rooms_in_a_row(3, 12.0, 0.4, 4.0), &psd);
    for v in [Variant::AF16, Variant::AFMesh, Variant::AFMeshOLSISBS] {
        let mut params = AfParams::for_variant(v);
        params.seed_position = Some(DVec2::new(6.0, 6.0));
        let p = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(2), &NoProgress).unwrap();
        check_necks(&p, &d, &psd, psd.r_min()).unwrap_or_else(|e| panic!("{v:?}: {e}"));
        assert_eq!(p.stats.reseeded_fronts, 2, "{v:?}: {:?}", p.stats);
        for room in 0..3 {
            let x0 = room as f64 * 16.0;
            let area: f64 = p
                .centers
                .iter()
                .zip(&p.radii)
                .filter(|(c, _)| c.x > x0 && c.x < x0 + 12.0)
                .map(|(_, r)| std::f64::consts::PI * r * r)
                .sum();
            assert!(area / 144.0 > 0.75, "{v:?}: room {room} density {}", area / 144.0);
        }
        let again = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(2), &NoProgress).unwrap();
        assert_eq!(p.centers, again.centers);
        assert_eq!(p.radii, again.radii);
        // without reseeding the front stays in the first room
        params.reseed = false;
        let q = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(2), &NoProgress).unwrap();
        assert_eq!(q.centers.iter().filter(|c| c.x > 12.0).count(), 0, "{v:?}");
        assert_eq!(q.stats.reseeded_fronts, 0);
    }
}

#[test]
fn dumbbell_with_a_thin_neck_fills_both_ends() {
    let psd = uniform(0.3, 0.6);
    let d = domain(dumbbell(8.0, 24.0, 0.5, 96), &psd);
    let mut params = AfParams::for_variant(Variant::AFMeshOLSISBS);
    params.boundary_min_radius = Some(0.15);
    let p = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(5), &NoProgress).unwrap();
    check_necks(&p, &d, &psd, 0.15).unwrap();
    assert!(p.stats.reseeded_fronts >= 1, "{:?}", p.stats);
    let left = p.centers.iter().filter(|c| c.x < 8.0).count();
    let right = p.centers.iter().filter(|c| c.x > 16.0).count();
    assert!(left > 200 && right > 200, "left {left}, right {right}");
}

/// A dead end behind a neck that holds small disks but no largest one: still reseeded
/// (the front never reached it).
#[test]
fn narrow_dead_end_behind_a_neck_is_filled() {
    let psd = uniform(0.3, 0.9);
    // a room, a neck 0.4 wide, then a corridor 1.4 wide (two smallest disks, no largest one)
    let ring = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(10.0, 4.8),
        DVec2::new(11.0, 4.8),
        DVec2::new(11.0, 4.3),
        DVec2::new(30.0, 4.3),
        DVec2::new(30.0, 5.7),
        DVec2::new(11.0, 5.7),
        DVec2::new(11.0, 5.2),
        DVec2::new(10.0, 5.2),
        DVec2::new(10.0, 10.0),
        DVec2::new(0.0, 10.0),
    ];
    let d = domain(ring, &psd);
    let params = AfParams::for_variant(Variant::AFMesh);
    let p = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(7), &NoProgress).unwrap();
    check_necks(&p, &d, &psd, psd.r_min()).unwrap();
    assert!(p.stats.reseeded_fronts >= 1);
    let n = p.centers.iter().filter(|c| c.x > 11.0).count();
    assert!(n > 15, "{n} disks in the corridor, {:?}", p.stats);
}

/// Two clusters of the contact mesh (two seed edges) joined by a disk touching both: the
/// mesh stays consistent, and the joined loop is one outer boundary.
#[test]
fn mesh_components_join() {
    let mut pts = vec![DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(12.0, 0.0)];
    let mut radii = vec![1.0; 4];
    let mut m = ContactMesh::new();
    m.add_seed_edge(0, 1, &pts);
    m.add_seed_edge(2, 3, &pts);
    m.check(&pts).unwrap();
    // grow each cluster by a disk on its pair, then bridge them
    for (a, b) in [(0u32, 1u32), (2, 3)] {
        let c = halo_intersection(pts[a as usize], 2.0, pts[b as usize], 2.0, 1e-12).points().next().unwrap();
        pts.push(c);
        radii.push(1.0);
        let id = pts.len() as u32 - 1;
        m.insert_vertex(id, &[a, b], &pts, &radii);
        m.check(&pts).unwrap();
    }
    // a disk of radius 3.5 below, touching 1 and 2 (centres 8 apart, halos 4.5)
    let (c1, c2) = (pts[1], pts[2]);
    let bridge: Vec<DVec2> = halo_intersection(c1, 4.5, c2, 4.5, 1e-12).points().collect();
    let p = *bridge.iter().min_by(|a, b| a.y.total_cmp(&b.y)).unwrap();
    pts.push(p);
    radii.push(3.5);
    assert_eq!(m.polygon_count(), 2, "a triangle in each cluster");
    m.insert_vertex(pts.len() as u32 - 1, &[1, 2], &pts, &radii);
    m.check(&pts).unwrap();
    assert_eq!(m.polygon_count(), 2, "a bridge closes no polygon");
    // one outer loop now walks round both clusters
    let e = m.star(0).iter().find(|e| e.face == grainpack_core::mesh::OUTER).unwrap();
    let walk = m.trace(0, e.to);
    assert!((0..pts.len() as u32).all(|v| walk.contains(&v)), "{walk:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(8), ..ProptestConfig::default() })]

    /// Random rooms and necks narrower than the smallest disk, every variant: the largest
    /// empty disk is at most r_max, no overlap, all inside, the mesh consistent.
    #[test]
    fn necks_leave_no_region_empty(rooms in 2usize..4, side in 5.0f64..9.0, w_rel in 0.2f64..0.95,
                                   len in 0.5f64..3.0, rmin in 0.2f64..0.35, ratio in 1.0f64..2.5,
                                   variant in 0usize..6, seed in 0u64..1000) {
        let psd = uniform(rmin, rmin * ratio);
        let d = domain(rooms_in_a_row(rooms, side, w_rel * 2.0 * rmin, len), &psd);
        let v = [Variant::AF16, Variant::AFMesh, Variant::AFMeshIS, Variant::AFMeshOLS, Variant::AFMeshOLSIS, Variant::AFMeshOLSISBS][variant];
        let mut params = AfParams::for_variant(v);
        params.boundary_min_radius = Some(rmin * 0.5);
        let p = pack_advancing_front(&d, &psd, &params, &mut rng_from_seed(seed), &NoProgress).unwrap();
        let lo = if params.boundary_strategy { rmin * 0.5 } else { rmin };
        check_necks(&p, &d, &psd, lo).map_err(TestCaseError::fail)?;
        prop_assert!(p.stats.reseeded_fronts as usize >= rooms - 1, "{:?}", p.stats);
    }
}

/// Two boxes joined by a square tube narrower than the smallest sphere, as one 3D domain:
/// the union's signed distance (the largest of the parts' distances: exact outside, a
/// lower bound inside, so containment by it is strict).
struct Rooms3 {
    parts: [([f64; 3], [f64; 3]); 3],
}

fn box_sd(p: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    let mut out = 0.0f64;
    let mut inside = f64::INFINITY;
    for a in 0..3 {
        let d = (lo[a] - p[a]).max(p[a] - hi[a]);
        out += d.max(0.0).powi(2);
        inside = inside.min(-d);
    }
    if out > 0.0 {
        -out.sqrt()
    } else {
        inside
    }
}

impl grainpack_core::domain3::Domain3 for Rooms3 {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.parts.iter().map(|&(lo, hi)| box_sd(p, lo, hi)).fold(f64::NEG_INFINITY, f64::max)
    }
    fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        ([0.0, 0.0, 0.0], [20.0, 8.0, 8.0])
    }
    fn volume(&self) -> f64 {
        2.0 * 512.0 + 4.0 * 0.16
    }
    fn kind(&self) -> &'static str {
        "rooms"
    }
}

/// The 3D front's reseeding (`pack3d`, every lattice point where a smallest sphere still
/// fits) fills the box behind a tube narrower than one sphere: the largest empty ball,
/// on a grid over the container's box, is at most r_max.
#[test]
fn rooms_behind_a_neck_in_3d_are_filled() {
    use grainpack_core::domain3::Domain3;
    use grainpack_core::field::Field3;
    use grainpack_core::pack3d::{self, Af3dParams};
    let dom = Rooms3 {
        parts: [
            ([0.0, 0.0, 0.0], [8.0, 8.0, 8.0]),
            ([8.0, 3.8, 3.8], [12.0, 4.2, 4.2]),
            ([12.0, 0.0, 0.0], [20.0, 8.0, 8.0]),
        ],
    };
    let (rmin, rmax) = (0.3, 0.5);
    let psd = Psd::new(
        PsdSpec { distribution: RadiusDistribution::Uniform { min: rmin, max: rmax }, basis: Basis::Number },
        3,
    )
    .unwrap();
    let p = pack3d::pack(&Field3(&dom), &psd, &Af3dParams::default(), &mut rng_from_seed(1), &NoProgress).unwrap();
    let n = p.centers.len();
    let tol = rmin * 1e-9;
    for i in 0..n {
        assert!(dom.signed_distance(p.centers[i]) >= p.radii[i] - tol, "sphere {i} outside");
        for j in i + 1..n {
            let d: f64 = (0..3).map(|a| (p.centers[i][a] - p.centers[j][a]).powi(2)).sum::<f64>().sqrt();
            assert!(d >= p.radii[i] + p.radii[j] - tol, "spheres {i} and {j} overlap");
        }
    }
    assert!(p.centers.iter().filter(|c| c[0] > 12.0).count() > 500, "the far box is packed");
    // the largest empty ball, on a grid of spacing r_min / 2
    let h = 0.5 * rmin;
    let mut worst = (0.0f64, [0.0; 3]);
    for i in 0..=(20.0 / h) as usize {
        for j in 0..=(8.0 / h) as usize {
            for k in 0..=(8.0 / h) as usize {
                let q = [i as f64 * h, j as f64 * h, k as f64 * h];
                let mut free = dom.signed_distance(q);
                if free <= worst.0 {
                    continue;
                }
                for (c, r) in p.centers.iter().zip(&p.radii) {
                    let d = (0..3).map(|a| (c[a] - q[a]).powi(2)).sum::<f64>().sqrt() - r;
                    free = free.min(d);
                    if free <= worst.0 {
                        break;
                    }
                }
                if free > worst.0 {
                    worst = (free, q);
                }
            }
        }
    }
    assert!(worst.0 <= rmax, "an empty ball of radius {} at {:?}", worst.0, worst.1);
    // without reseeding the front stays in the box it started in
    let params = Af3dParams { reseed: false, ..Af3dParams::default() };
    let q = pack3d::pack(&Field3(&dom), &psd, &params, &mut rng_from_seed(1), &NoProgress).unwrap();
    let (near, far) =
        (q.centers.iter().filter(|c| c[0] < 8.0).count(), q.centers.iter().filter(|c| c[0] > 12.0).count());
    assert!(near.min(far) == 0 && near.max(far) > 500, "{near} and {far} spheres in the two boxes");
}
