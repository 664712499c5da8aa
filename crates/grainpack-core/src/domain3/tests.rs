//! Tests of the 3D containers: the mesh's discrete field against brute force on small
//! meshes built here (cube, icosphere, torus), the mesh checks and repairs, primitives.

use super::*;
use crate::geometry::PieceHint;
use crate::rng_from_seed;
use rand::Rng as _;

/// Brute force: exact distance to the nearest triangle, signed by the winding number.
fn brute(mesh: &TriMesh, p: [f64; 3]) -> f64 {
    let mut best = f64::INFINITY;
    for t in &mesh.triangles {
        let (q, _) = closest_point_on_triangle(
            p,
            mesh.vertices[t[0] as usize],
            mesh.vertices[t[1] as usize],
            mesh.vertices[t[2] as usize],
        );
        best = best.min(norm(sub(p, q)));
    }
    if winding_number(p, &mesh.vertices, &mesh.triangles) > 0.5 {
        best
    } else {
        -best
    }
}

pub(crate) fn cube_mesh(s: f64) -> TriMesh {
    let v: Vec<[f64; 3]> =
        (0..8).map(|i| [s * (i & 1) as f64, s * ((i >> 1) & 1) as f64, s * ((i >> 2) & 1) as f64]).collect();
    let t = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6], // z = 0 (outward -z), z = s
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7], // y = 0, y = s
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5], // x = 0, x = s
    ];
    TriMesh { vertices: v, triangles: t }
}

pub(crate) fn icosphere(r: f64, subdiv: usize) -> TriMesh {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<[f64; 3]> = vec![
        [-1.0, phi, 0.0],
        [1.0, phi, 0.0],
        [-1.0, -phi, 0.0],
        [1.0, -phi, 0.0],
        [0.0, -1.0, phi],
        [0.0, 1.0, phi],
        [0.0, -1.0, -phi],
        [0.0, 1.0, -phi],
        [phi, 0.0, -1.0],
        [phi, 0.0, 1.0],
        [-phi, 0.0, -1.0],
        [-phi, 0.0, 1.0],
    ];
    let mut t: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdiv {
        let mut mid = std::collections::HashMap::new();
        let mut nt = Vec::new();
        let mut m = |a: u32, b: u32, v: &mut Vec<[f64; 3]>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let p = scale(add(v[a as usize], v[b as usize]), 0.5);
                v.push(p);
                (v.len() - 1) as u32
            })
        };
        for tr in &t {
            let (a, b, c) = (tr[0], tr[1], tr[2]);
            let ab = m(a, b, &mut v);
            let bc = m(b, c, &mut v);
            let ca = m(c, a, &mut v);
            nt.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        t = nt;
    }
    for p in &mut v {
        *p = scale(normalized(*p), r);
    }
    TriMesh { vertices: v, triangles: t }
}

pub(crate) fn torus(big: f64, small: f64, nu: usize, nv: usize) -> TriMesh {
    let mut v = Vec::new();
    for i in 0..nu {
        let u = i as f64 / nu as f64 * std::f64::consts::TAU;
        for j in 0..nv {
            let w = j as f64 / nv as f64 * std::f64::consts::TAU;
            v.push([(big + small * w.cos()) * u.cos(), (big + small * w.cos()) * u.sin(), small * w.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
    let mut t = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh { vertices: v, triangles: t }
}

fn check_field(mut mesh: TriMesh, cells: usize, band: f64, samples: usize, seed: u64) {
    let rep = mesh.check_and_repair(false).expect("test mesh is closed");
    assert!(rep.closed);
    let reference = mesh.clone();
    let sdf = MeshSdf::build(mesh, cells, band, true);
    let (lo, hi) = reference.bounds();
    let mut rng = rng_from_seed(seed);
    let mut worst_band = 0.0f64;
    let mut exact_count = 0usize;
    let mut band_count = 0usize;
    let mut floors = 0usize;
    for _ in 0..samples {
        let p: [f64; 3] =
            std::array::from_fn(|a| lo[a] - 0.1 * (hi[a] - lo[a]) + rng.random::<f64>() * 1.2 * (hi[a] - lo[a]));
        let exact = brute(&reference, p);
        // the cheap floor is a positive lower bound, given deep inside
        if let Some(floor) = sdf.distance_floor(p) {
            assert!(floor > 0.0 && floor <= exact, "floor {floor} at {p:?}, where the distance is {exact}");
            floors += 1;
        }
        assert!(
            sdf.distance_floor(p).is_some() || exact < 5.0 * sdf.cell() + 0.1 * exact,
            "no floor at {p:?}, {exact} deep"
        );
        let got = sdf.signed_distance(p);
        let refined = sdf.exact_distance_gradient(p).0;
        assert!(
            (refined - exact).abs() < 1e-9 || exact.abs() > 0.5 * sdf.stats.band,
            "exact query at {p:?}: {refined} vs {exact}"
        );
        if exact.abs() < 0.5 * sdf.stats.band {
            worst_band = worst_band.max((got - exact).abs());
            band_count += 1;
            exact_count += usize::from((got - exact).abs() < 1e-9);
        } else {
            // far field: chamfer distance, same sign, a few per cent
            assert_eq!(got > 0.0, exact > 0.0, "sign at {p:?}: got {got}, exact {exact}");
            assert!(
                (got - exact).abs() < 0.1 * exact.abs() + 2.0 * sdf.cell(),
                "far field at {p:?}: got {got}, exact {exact}"
            );
        }
    }
    assert!(exact_count as f64 >= 0.85 * band_count as f64, "{exact_count} of {band_count} exact");
    // (where the container has room for points that deep)
    let deep = reference.bounds();
    let room = (0..3).map(|a| deep.1[a] - deep.0[a]).fold(f64::INFINITY, f64::min) > 20.0 * sdf.cell();
    assert!(!room || floors * 20 > samples, "a floor at only {floors} of {samples} points");
    // the closest triangles of the cell's corners contain the true one almost always; at
    // sharp edges a point may be nearer a triangle none of them holds (error << cell)
    assert!(worst_band < 0.1 * sdf.cell(), "band error {worst_band} (cell {})", sdf.cell());
}

#[test]
fn cube_field_matches_brute_force() {
    check_field(cube_mesh(1.0), 24, 0.2, 3000, 1);
}

#[test]
fn icosphere_field_matches_brute_force() {
    check_field(icosphere(0.5, 2), 32, 0.15, 2000, 2);
}

#[test]
fn torus_field_matches_brute_force() {
    check_field(torus(1.0, 0.35, 24, 12), 40, 0.3, 2000, 3);
}

/// `triangles_within` is the brute-force set, and the nearest of it is the exact signed
/// distance (pseudo-normal sign at any distance within the reach) with a unit gradient
/// that points from the closest point.
fn check_pieces(mut mesh: TriMesh, cells: usize, samples: usize, seed: u64) {
    mesh.check_and_repair(false).expect("test mesh is closed");
    let sdf = MeshSdf::build(mesh, cells, 0.2, true);
    // (the field's triangles, in its own order)
    let reference = sdf.mesh().clone();
    let (lo, hi) = reference.bounds();
    let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let mut rng = rng_from_seed(seed);
    let (mut out, mut dists) = (Vec::new(), Vec::new());
    let mut near = 0;
    for _ in 0..samples {
        let p: [f64; 3] =
            std::array::from_fn(|a| lo[a] - 0.1 * (hi[a] - lo[a]) + rng.random::<f64>() * 1.2 * (hi[a] - lo[a]));
        let reach = ext * (0.01 + 0.2 * rng.random::<f64>());
        let slack = if rng.random::<f64>() < 0.5 { f64::INFINITY } else { reach * rng.random::<f64>() };
        assert!(Domain3::pieces_within(&sdf, p, reach, slack, &mut out, &mut dists));
        let dist = |t: u32| {
            let v = reference.triangles[t as usize].map(|i| reference.vertices[i as usize]);
            norm(sub(p, closest_point_on_triangle(p, v[0], v[1], v[2]).0))
        };
        let nearest = (0..reference.triangles.len() as u32).map(dist).fold(f64::INFINITY, f64::min);
        let want: Vec<u32> =
            (0..reference.triangles.len() as u32).filter(|&t| dist(t) <= reach && dist(t) <= nearest + slack).collect();
        let mut by_index = out.clone();
        by_index.sort_unstable();
        assert_eq!(by_index, want, "triangles within {reach} (slack {slack}) of {p:?}");
        assert_eq!(dists.len(), out.len());
        for (&t, &d) in out.iter().zip(&dists) {
            assert!((d - dist(t)).abs() < 1e-12, "distance of triangle {t} from {p:?}: {d} vs {}", dist(t));
        }
        // nearest first, equally near ones in index order
        for k in 1..out.len() {
            assert!((dists[k - 1], out[k - 1]) < (dists[k], out[k]), "order at {k} from {p:?}: {out:?} {dists:?}");
        }
        let exact = brute(&reference, p);
        // (inside points far from the wall are signed without the pseudo-normal)
        let signed_within = if exact > 0.0 { 0.5 * reach * rng.random::<f64>() } else { f64::INFINITY };
        match Domain3::nearest_piece(&sdf, p, &out, signed_within) {
            None => assert!(exact.abs() > reach, "no piece but the surface is {exact} from {p:?}"),
            Some((d, g)) => {
                near += 1;
                assert!((d - exact).abs() < 1e-12, "at {p:?}: {d} vs {exact}");
                assert!((norm(g) - 1.0).abs() < 1e-9);
                // one step back along the gradient reaches the surface
                if exact.abs() > 1e-9 {
                    let q = [p[0] - d * g[0], p[1] - d * g[1], p[2] - d * g[2]];
                    assert!(brute(&reference, q).abs() < 1e-9, "closest point of {p:?}");
                }
            }
        }
    }
    assert!(near * 4 > samples, "only {near} of {samples} points near the surface");
}

/// From points moved away from where a list was gathered, the search that skips pieces
/// by their old distances gives `nearest_piece`'s answer to the bit, and so does the one
/// helped by the last search's hint along a walk of small steps.
fn check_moved_pieces(mut mesh: TriMesh, cells: usize, samples: usize, seed: u64) {
    mesh.check_and_repair(false).expect("test mesh is closed");
    let (lo, hi) = mesh.bounds();
    let sdf = MeshSdf::build(mesh, cells, 0.2, true);
    let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let mut rng = rng_from_seed(seed);
    let (mut out, mut built) = (Vec::new(), Vec::new());
    let mut compared = 0;
    let (mut walked, mut from_hint) = (0, 0);
    for _ in 0..samples {
        let p: [f64; 3] = std::array::from_fn(|a| lo[a] + rng.random::<f64>() * (hi[a] - lo[a]));
        let reach = ext * (0.02 + 0.2 * rng.random::<f64>());
        let slack = reach * rng.random::<f64>();
        assert!(Domain3::pieces_within(&sdf, p, reach, slack, &mut out, &mut built));
        assert_eq!(built.len(), out.len());
        for _ in 0..8 {
            // a move up to the slack, sometimes none (and a point on the list's own spot)
            let step = if rng.random::<f64>() < 0.2 { 0.0 } else { slack * rng.random::<f64>() };
            let dir: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>() - 0.5);
            let q = if norm(dir) > 0.0 { add(p, scale(dir, step / norm(dir))) } else { p };
            let moved = norm(sub(q, p));
            let signed_within = if rng.random::<f64>() < 0.5 { f64::INFINITY } else { 0.5 * slack };
            let full = Domain3::nearest_piece(&sdf, q, &out, signed_within);
            let fast =
                Domain3::nearest_piece_moved(&sdf, q, &out, &built, moved, signed_within, &mut PieceHint::default());
            let bits = |v: Option<(f64, [f64; 3])>| v.map(|(d, g)| (d.to_bits(), g.map(f64::to_bits)));
            assert_eq!(bits(full), bits(fast), "from {q:?}, {moved} from {p:?}");
            compared += full.is_some() as usize;
        }
        // a walk of small steps from the list's spot, each searched with the last one's
        // hint: the same answers, most of them from the hint alone
        let mut hint = PieceHint::default();
        let mut q = p;
        let step = slack * 10f64.powf(-1.0 - 3.0 * rng.random::<f64>()) / WALK_STEPS as f64;
        for _ in 0..WALK_STEPS {
            let dir: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>() - 0.5);
            if norm(dir) > 0.0 {
                q = add(q, scale(dir, step / norm(dir)));
            }
            let moved = norm(sub(q, p));
            let before = hint;
            let full = Domain3::nearest_piece(&sdf, q, &out, f64::INFINITY);
            let hinted = Domain3::nearest_piece_moved(&sdf, q, &out, &built, moved, f64::INFINITY, &mut hint);
            let bits = |v: Option<(f64, [f64; 3])>| v.map(|(d, g)| (d.to_bits(), g.map(f64::to_bits)));
            assert_eq!(bits(full), bits(hinted), "walk at {q:?}, {moved} from {p:?}");
            // (a search renews the hint where it is; one the hint answered leaves it)
            walked += 1;
            from_hint += (hint == before && hint.count > 0) as usize;
        }
    }
    assert!(compared * 2 > samples * 8, "only {compared} answers compared");
    assert!(from_hint * 4 > walked, "only {from_hint} of {walked} answered by the hint");
}

/// Steps of each walk of `check_moved_pieces`.
const WALK_STEPS: usize = 24;

#[test]
fn moved_points_find_the_same_nearest_piece() {
    check_moved_pieces(cube_mesh(1.0), 24, 300, 21);
    check_moved_pieces(icosphere(0.5, 3), 32, 300, 22);
    check_moved_pieces(torus(1.0, 0.35, 24, 12), 40, 300, 23);
}

#[test]
fn pieces_within_reach_give_the_exact_distance() {
    check_pieces(cube_mesh(1.0), 24, 400, 11);
    check_pieces(icosphere(0.5, 2), 32, 400, 12);
    check_pieces(torus(1.0, 0.35, 24, 12), 40, 400, 13);
}

#[test]
fn prefetching_a_piece_changes_no_answer() {
    let mut m = icosphere(0.5, 2);
    m.check_and_repair(false).unwrap();
    let sdf = MeshSdf::build(m, 32, 0.2, true);
    let n = sdf.mesh().triangles.len() as u32;
    let (mut out, mut dists) = (Vec::new(), Vec::new());
    let p = [0.1, 0.38, -0.2];
    assert!(Domain3::pieces_within(&sdf, p, 0.3, f64::INFINITY, &mut out, &mut dists));
    let before = Domain3::nearest_piece(&sdf, p, &out, f64::INFINITY);
    // every piece, and indices past the mesh's (a hint only: nothing is read)
    for t in (0..n + 8).chain([u32::MAX]) {
        sdf.prefetch_piece(t);
    }
    let after = Domain3::nearest_piece(&sdf, p, &out, f64::INFINITY);
    assert!(before.is_some());
    assert_eq!(format!("{before:?}"), format!("{after:?}"));
}

#[test]
fn open_meshes_offer_no_pieces() {
    let mut m = cube_mesh(1.0);
    m.triangles.pop();
    let sdf = MeshSdf::build(m, 16, 0.3, false);
    assert!(!Domain3::pieces_within(&sdf, [0.5, 0.5, 0.1], 0.2, f64::INFINITY, &mut Vec::new(), &mut Vec::new()));
    let b = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    assert!(!b.pieces_within([0.5, 0.5, 0.1], 0.2, f64::INFINITY, &mut Vec::new(), &mut Vec::new()));
}

#[test]
fn gradient_points_inward_at_the_wall() {
    let mut m = icosphere(1.0, 2);
    m.check_and_repair(false).unwrap();
    let sdf = MeshSdf::build(m, 32, 0.3, true);
    let (d, g) = sdf.distance_gradient([0.9, 0.0, 0.0]);
    assert!(d > 0.0 && d < 0.15);
    assert!(g[0] < -0.95, "{g:?}");
}

#[test]
fn open_mesh_is_refused_unless_allowed() {
    let mut m = cube_mesh(1.0);
    m.triangles.pop();
    let err = m.clone().check_and_repair(false).unwrap_err();
    assert!(matches!(err, MeshDefect::NotClosed { boundary_edges: 3, .. }), "{err}");
    assert!(err.to_string().contains("allow_open"));
    let rep = m.check_and_repair(true).unwrap();
    assert!(!rep.closed && rep.boundary_edges == 3);
}

#[test]
fn open_mesh_field_uses_the_winding_number() {
    let mut m = icosphere(1.0, 1);
    let popped = m.triangles.pop().unwrap();
    m.check_and_repair(true).unwrap();
    let sdf = MeshSdf::build(m, 16, 0.3, false);
    // inside, though the surface that closes the hole (three cells away) is nearer than
    // the triangles
    let d0 = sdf.signed_distance([0.0, 0.0, 0.0]);
    assert!(d0 > 0.3 && d0 < 0.9, "{d0}");
    assert!(sdf.signed_distance([1.5, 0.0, 0.0]) < 0.0);
    assert!(sdf.stats.hole_nodes > 0);
    // just inside the hole's centre: not inside (the hole's closing surface is a wall)
    let c: [f64; 3] =
        std::array::from_fn(|a| popped.iter().map(|&i| sdf.mesh().vertices[i as usize][a]).sum::<f64>() / 3.0);
    assert!(sdf.signed_distance(scale(c, 0.9)) <= 0.0);
}

#[test]
fn inward_mesh_is_flipped_and_flaps_dropped() {
    let mut m = cube_mesh(1.0);
    for t in &mut m.triangles {
        t.swap(1, 2);
    }
    // a back-to-back flap on an edge
    m.vertices.push([0.5, -0.5, 0.0]);
    m.triangles.push([0, 1, 8]);
    m.triangles.push([0, 8, 1]);
    let rep = m.check_and_repair(false).unwrap();
    assert!(rep.flipped);
    assert_eq!(rep.flaps_dropped, 2);
    assert!((rep.volume - 1.0).abs() < 1e-12);
    assert!(m.signed_volume() > 0.0);
}

#[test]
fn one_inconsistent_triangle_is_reoriented() {
    let mut m = icosphere(1.0, 1);
    m.triangles[3].swap(1, 2);
    let rep = m.check_and_repair(false).unwrap();
    assert_eq!(rep.reoriented, 1);
    assert!(!rep.flipped);
}

#[test]
fn welding_merges_duplicate_vertices() {
    let c = cube_mesh(1.0);
    // every triangle with its own copies of its vertices
    let mut v = Vec::new();
    let mut t = Vec::new();
    for tr in &c.triangles {
        let b = v.len() as u32;
        for &i in tr {
            v.push(c.vertices[i as usize]);
        }
        t.push([b, b + 1, b + 2]);
    }
    let (mut m, welded) = TriMesh::new(v, t).unwrap();
    assert_eq!(m.vertices.len(), 8);
    assert_eq!(welded, 36 - 8);
    assert!(m.check_and_repair(false).unwrap().closed);
}

/// The field keeps the mesh's triangles (the same ones, orientation included) in Z-order
/// of their centroids, and its volume.
#[test]
fn field_orders_triangles_along_a_z_curve() {
    let mut m = torus(1.0, 0.3, 24, 12);
    m.check_and_repair(false).unwrap();
    let sdf = MeshSdf::build(m.clone(), 24, 0.2, true);
    let got = sdf.mesh();
    assert_eq!(got.vertices, m.vertices);
    let canon = |t: &[u32; 3]| {
        let k = (0..3).min_by_key(|&k| t[k]).unwrap();
        [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
    };
    let mut a: Vec<[u32; 3]> = m.triangles.iter().map(canon).collect();
    let mut b: Vec<[u32; 3]> = got.triangles.iter().map(canon).collect();
    assert_ne!(got.triangles, m.triangles, "the torus's ring order is not a Z-order");
    a.sort();
    b.sort();
    assert_eq!(a, b);
    assert_eq!(sdf.volume(), m.signed_volume().abs());
    // the centroids' Z-order keys (over the mesh's box, 21 bits an axis) never decrease
    let (lo, hi) = got.bounds();
    let q = ((1u64 << 21) - 1) as f64 / (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let keys: Vec<u64> = got
        .triangles
        .iter()
        .map(|t| {
            let v = t.map(|i| got.vertices[i as usize]);
            crate::spatial::morton::<3>(
                std::array::from_fn(|a| ((v[0][a] + v[1][a] + v[2][a]) / 3.0 - lo[a]) * q).map(|c| c.max(0.0) as u64),
            )
        })
        .collect();
    assert!(keys.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn primitives_are_exact() {
    let b = Box3::new([0.0; 3], [1.0, 2.0, 3.0]).unwrap();
    assert!((b.signed_distance([0.5, 0.5, 0.5]) - 0.5).abs() < 1e-15);
    assert!((b.signed_distance([-1.0, 0.5, 0.5]) + 1.0).abs() < 1e-15);
    assert!((b.volume() - 6.0).abs() < 1e-15);
    let s = Sphere3::new([0.0; 3], 2.0).unwrap();
    assert!((s.signed_distance([1.0, 0.0, 0.0]) - 1.0).abs() < 1e-15);
    let c = Cylinder3::new([0.0; 3], 1.0, 2.0).unwrap();
    assert!((c.signed_distance([0.0, 0.0, 1.0]) - 1.0).abs() < 1e-15);
    assert!((c.signed_distance([0.5, 0.0, 0.2]) - 0.2).abs() < 1e-15);
    assert!((c.signed_distance([2.0, 0.0, 1.0]) + 1.0).abs() < 1e-15);
    let (_, g) = c.distance_gradient([0.9, 0.0, 1.0]);
    assert!(g[0] < -0.99);
    assert!(Box3::new([0.0; 3], [0.0, 1.0, 1.0]).is_err());
}

/// Two unit cubes as one mesh, the second moved by `shift`.
fn two_cubes(shift: [f64; 3]) -> TriMesh {
    let a = cube_mesh(1.0);
    let mut v = a.vertices.clone();
    v.extend(a.vertices.iter().map(|p| add(*p, shift)));
    let mut t = a.triangles.clone();
    t.extend(a.triangles.iter().map(|tr| tr.map(|i| i + 8)));
    TriMesh { vertices: v, triangles: t }
}

#[test]
fn overlapping_parts_are_found_and_apart_ones_are_not() {
    let mut one = cube_mesh(1.0);
    one.check_and_repair(false).unwrap();
    assert_eq!(one.self_intersections().pairs, 0);
    // two separate cubes: closed, no crossing
    let mut apart = two_cubes([1.5, 0.2, 0.3]);
    apart.check_and_repair(false).unwrap();
    assert_eq!(apart.self_intersections(), crate::domain3::SelfIntersections { pairs: 0, at: None });
    // pushed into each other: the faces cross along the overlap's edges
    let mut overlapping = two_cubes([0.5, 0.25, 0.35]);
    let rep = overlapping.check_and_repair(false).unwrap();
    assert!(rep.closed);
    let s = overlapping.self_intersections();
    assert!(s.pairs >= 4, "{s:?}");
    let at = s.at.unwrap();
    // the crossing lies on both cubes' surfaces
    let on_surface = |p: [f64; 3], lo: f64, hi: f64, sh: [f64; 3]| {
        let q = sub(p, sh);
        q.iter().all(|&c| c >= lo - 1e-9 && c <= hi + 1e-9)
            && q.iter().any(|&c| (c - lo).abs() < 1e-9 || (c - hi).abs() < 1e-9)
    };
    assert!(on_surface(at, 0.0, 1.0, [0.0; 3]) && on_surface(at, 0.0, 1.0, [0.5, 0.25, 0.35]), "{at:?}");
    let err = MeshDefect::SelfIntersecting { pairs: s.pairs, at };
    assert!(err.to_string().contains("intersects itself") && err.to_string().contains("allow_self_intersection"));
    // touching along a face plane (coplanar, no crossing) is not an intersection
    let mut touching = two_cubes([1.0, 0.3, 0.3]);
    touching.check_and_repair(false).unwrap();
    assert_eq!(touching.self_intersections().pairs, 0);
}
