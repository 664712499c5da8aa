//! Meshes with defects pack by default (issue 32): a closed mesh of two boxes that pass
//! through each other packs as their union, and a box with a small hole as the inside its
//! winding number gives, by XProtoSphere and by the 3D advancing front, with every sphere
//! inside by the generalized winding number (at least 1/2 over its surface, as
//! `verify.py --winding` judges it) and no overlap; the defects are named in the metrics.
//! A scenario that sets `allow_open` / `allow_self_intersection` to false still refuses them.

use grainpack_core::domain3::winding_number;
use grainpack_core::progress::NoProgress;
use grainpack_io::metrics::SdfMetrics;
use grainpack_io::run::{run_scenario, RunOutput};
use grainpack_io::scenario::parse_scenario;
use std::fmt::Write as _;
use std::path::Path;

/// Overlap allowed between two spheres, relative to the smaller radius: the front's
/// contacts are within rounding of touching, XProtoSphere's relaxation ends within about
/// 1e-6 of it.
const OVERLAP_REL_MAX: f64 = 1e-4;
/// Points of a sphere's surface at which the winding number is checked (golden spiral).
const SURFACE_POINTS: usize = 48;

/// The 12 triangles of the axis-aligned box `[lo, hi]`, outward, as OBJ lines from vertex `base`.
fn box_obj(out: &mut String, lo: [f64; 3], hi: [f64; 3], base: usize) {
    for k in 0..8 {
        let p: [f64; 3] = std::array::from_fn(|a| if k >> a & 1 == 1 { hi[a] } else { lo[a] });
        writeln!(out, "v {} {} {}", p[0], p[1], p[2]).unwrap();
    }
    // corner index bits: x = 1, y = 2, z = 4
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    for q in quads {
        let v = q.map(|i| i + base + 1);
        writeln!(out, "f {} {} {}\nf {} {} {}", v[0], v[1], v[2], v[0], v[2], v[3]).unwrap();
    }
}

/// The unit cube with each face cut into `n x n` squares (two triangles each), outward,
/// without the triangles of the squares `holes` (face 0 is z = 0; `(i, j)` on it).
fn subdivided_cube(n: usize, holes: &[(usize, usize)]) -> String {
    let mut out = String::new();
    let mut count = 0;
    // each face: an origin and two edge directions whose cross product points outward
    let faces: [([f64; 3], [f64; 3], [f64; 3]); 6] = [
        ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
    ];
    for (f, (o, u, v)) in faces.iter().enumerate() {
        for j in 0..n {
            for i in 0..n {
                if f == 0 && holes.contains(&(i, j)) {
                    continue;
                }
                let at = |a: usize, b: usize| -> [f64; 3] {
                    std::array::from_fn(|k| o[k] + u[k] * a as f64 / n as f64 + v[k] * b as f64 / n as f64)
                };
                for p in [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)] {
                    writeln!(out, "v {} {} {}", p[0], p[1], p[2]).unwrap();
                }
                let b = count + 1;
                writeln!(out, "f {} {} {}\nf {} {} {}", b, b + 1, b + 2, b, b + 2, b + 3).unwrap();
                count += 4;
            }
        }
    }
    out
}

/// The vertices and triangles of an OBJ text written by the functions above.
fn parse_obj(text: &str) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (mut v, mut t) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push(std::array::from_fn(|k| w[k + 1].parse().unwrap())),
            Some(&"f") => t.push(std::array::from_fn(|k| w[k + 1].parse::<u32>().unwrap() - 1)),
            _ => {}
        }
    }
    (v, t)
}

fn scenario(dir: &Path, mesh: &str, method: &str, extra: &str) -> String {
    format!(
        "name = \"defect\"\ndimension = 3\nseed = 3\n[domain]\ntype = \"mesh\"\nfile = \"{}\"\n{extra}\n\
         [radii]\ntype = \"uniform\"\nmin = 0.045\nmax = 0.06\n[method]\n{method}\n",
        dir.join(mesh).display()
    )
}

fn run(text: &str) -> Result<RunOutput, String> {
    let sc = parse_scenario(text, None, Path::new("."), &[]).map_err(|e| e.to_string())?;
    run_scenario(&sc, &NoProgress).map_err(|e| e.to_string())
}

/// Every sphere inside by the winding number over its surface, no two overlapping.
fn check(out: &RunOutput, verts: &[[f64; 3]], tris: &[[u32; 3]], what: &str) {
    let n = out.radii.len();
    assert!(n > 30, "{what}: only {n} spheres");
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    for (c, &r) in out.centers.iter().zip(&out.radii) {
        for s in 0..SURFACE_POINTS {
            let z = 1.0 - 2.0 * (s as f64 + 0.5) / SURFACE_POINTS as f64;
            let rho = (1.0 - z * z).sqrt();
            let a = golden * s as f64;
            let p = [c[0] + r * rho * a.cos(), c[1] + r * rho * a.sin(), c[2] + r * z];
            let w = winding_number(p, verts, tris);
            assert!(w >= 0.5, "{what}: sphere at {c:?} r {r}: winding number {w} at {p:?}");
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (out.centers[i], out.centers[j]);
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            let gap = d - out.radii[i] - out.radii[j];
            assert!(
                gap >= -OVERLAP_REL_MAX * out.radii[i].min(out.radii[j]),
                "{what}: spheres {i}, {j} overlap by {gap}"
            );
        }
    }
}

const METHODS: [&str; 2] =
    ["algorithm = \"xprotosphere\"\ninsertions = 8\nrelax = { steps = 300 }", "algorithm = \"advancing-front\""];

#[test]
fn crossing_boxes_pack_as_their_union() {
    let dir = tempfile::tempdir().unwrap();
    let mut obj = String::new();
    box_obj(&mut obj, [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], 0);
    box_obj(&mut obj, [0.6, 0.25, 0.25], [1.6, 0.75, 0.75], 8);
    std::fs::write(dir.path().join("two.obj"), &obj).unwrap();
    let (v, t) = parse_obj(&obj);
    for m in METHODS {
        let out = run(&scenario(dir.path(), "two.obj", m, "")).unwrap();
        let mesh = out.metrics.mesh.as_ref().unwrap();
        assert!(mesh.self_intersecting_pairs > 0 && mesh.inside_test == "signed_crossings", "{mesh:?}");
        assert!(mesh.defects.iter().any(|d| d.contains("cross")), "{:?}", mesh.defects);
        check(&out, &v, &t, m);
        // the overlap of the two boxes is inside (ray parity called it outside)
        let in_overlap = out.centers.iter().filter(|c| c[0] > 0.65 && c[0] < 0.95).count();
        assert!(in_overlap > 0, "{m}: nothing in the overlap");
        // and the part of the second box outside the first is packed too
        assert!(out.centers.iter().any(|c| c[0] > 1.1), "{m}: nothing in the second box");
    }
    let refused = run(&scenario(dir.path(), "two.obj", METHODS[0], "allow_self_intersection = false")).unwrap_err();
    assert!(refused.contains("intersects itself"), "{refused}");
}

#[test]
fn a_box_with_a_small_hole_packs_inside_its_winding_number() {
    let dir = tempfile::tempdir().unwrap();
    let obj = subdivided_cube(8, &[(3, 3), (4, 3), (3, 4), (4, 4)]);
    std::fs::write(dir.path().join("holed.obj"), &obj).unwrap();
    let (v, t) = parse_obj(&obj);
    for m in METHODS {
        let out = run(&scenario(dir.path(), "holed.obj", m, "")).unwrap();
        let mesh = out.metrics.mesh.as_ref().unwrap();
        assert!(!mesh.closed && mesh.inside_test == "generalized_winding", "{mesh:?}");
        assert!(mesh.defects.iter().any(|d| d.contains("not closed")), "{:?}", mesh.defects);
        // the hole is wider than a cell: its closing surface is a wall of its own
        let Some(SdfMetrics::Mesh(sdf)) = &out.metrics.sdf else { panic!("no mesh field") };
        assert!(sdf.hole_nodes > 0, "{sdf:?}");
        check(&out, &v, &t, m);
    }
    let refused = run(&scenario(dir.path(), "holed.obj", METHODS[0], "allow_open = false")).unwrap_err();
    assert!(refused.contains("not closed"), "{refused}");
}
