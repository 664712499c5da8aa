//! Pack a box, a sphere, a cylinder or a mesh (OBJ) with the 3D advancing front and write
//! `particles.csv` (`x,y,z,r`, full precision) for `shared/tools/verify.py`.
//!
//! ```text
//! cargo run --release -p grainpack-core --example af3d -- box [--side 1] [--rmin 0.02] [--rmax 0.04]
//!     [--seed 1] [--ranking df|contacts] [--no-wall] [--no-reseed] [--out particles.csv]
//! cargo run --release -p grainpack-core --example af3d -- mesh --file bunny.obj --fit 1 --rmin 0.002 --rmax 0.004
//! ```

use grainpack_core::domain3::{Box3, Cylinder3, Domain3, MeshSdf, Sphere3, TriMesh};
use grainpack_core::field::Field3;
use grainpack_core::pack3d::{self, Af3dParams, Ranking3};
use grainpack_core::progress::NoProgress;
use grainpack_core::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
use std::io::Write;
use std::time::Instant;

/// Mesh field resolution: cells of about the smallest radius, within these bounds.
const SDF_CELLS: (f64, f64) = (32.0, 256.0);
/// Exact band of the mesh field, in largest radii (plus a cell).
const SDF_BAND_PER_RMAX: f64 = 2.0;

/// A closed triangle mesh from the `v` and `f` lines of an OBJ file (faces fanned).
fn read_obj(path: &str) -> TriMesh {
    let text = std::fs::read_to_string(path).expect("readable OBJ file");
    let mut v = Vec::new();
    let mut t = Vec::new();
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let x: Vec<f64> = w.take(3).map(|s| s.parse().expect("a vertex coordinate")).collect();
                v.push([x[0], x[1], x[2]]);
            }
            Some("f") => {
                let idx: Vec<u32> = w
                    .map(|s| {
                        let i: i64 = s.split('/').next().unwrap_or("").parse().expect("a face index");
                        (if i < 0 { v.len() as i64 + i } else { i - 1 }) as u32
                    })
                    .collect();
                for k in 1..idx.len().saturating_sub(1) {
                    t.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    TriMesh::new(v, t).expect("a valid mesh").0
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn domain(kind: &str, args: &[String], r_min: f64, r_max: f64) -> Box<dyn Domain3> {
    let side: f64 = arg(args, "--side", 1.0);
    match kind {
        "box" => Box::new(Box3::new([0.0; 3], [side; 3]).expect("a box")),
        "sphere" => Box::new(Sphere3::new([0.0; 3], 0.5 * side).expect("a sphere")),
        "cylinder" => Box::new(Cylinder3::new([0.0; 3], 0.5 * side, side).expect("a cylinder")),
        "mesh" => {
            let mut mesh = read_obj(&arg(args, "--file", String::new()));
            let (lo, hi) = mesh.bounds();
            let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
            mesh.scale(arg(args, "--fit", 1.0) / ext);
            let report = mesh.check_and_repair(false).expect("a closed mesh");
            let (lo, hi) = mesh.bounds();
            let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
            let cells = (ext / r_min).ceil().clamp(SDF_CELLS.0, SDF_CELLS.1) as usize;
            let t = Instant::now();
            let sdf = MeshSdf::build(mesh, cells, SDF_BAND_PER_RMAX * r_max + ext / cells as f64, report.closed);
            eprintln!("mesh field: {cells} cells, {:.2} s", t.elapsed().as_secs_f64());
            Box::new(sdf)
        }
        other => panic!("unknown container {other} (box, sphere, cylinder, mesh)"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kind = args.first().cloned().unwrap_or_else(|| "box".into());
    let (r_min, r_max) = (arg(&args, "--rmin", 0.02), arg(&args, "--rmax", 0.04));
    let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: r_min, max: r_max }, basis: Basis::Number };
    let psd = Psd::new(spec, 3).expect("a valid distribution");
    let dom = domain(&kind, &args, r_min, r_max);
    let params = Af3dParams {
        ranking: Ranking3::from_name(&arg(&args, "--ranking", "df".to_string())).expect("df or contacts"),
        wall_candidates: !args.iter().any(|a| a == "--no-wall"),
        reseed: !args.iter().any(|a| a == "--no-reseed"),
        seed_at_wall: !args.iter().any(|a| a == "--centre"),
        max_rejections: arg(&args, "--max-rejections", Af3dParams::default().max_rejections),
        seed_position: args
            .iter()
            .position(|a| a == "--at")
            .map(|i| std::array::from_fn(|a| args[i + 1 + a].parse().expect("three coordinates after --at"))),
        ..Af3dParams::default()
    };
    let mut rng = grainpack_core::rng_from_seed(arg(&args, "--seed", 1));
    let t = Instant::now();
    let p = pack3d::pack(&Field3(dom.as_ref()), &psd, &params, &mut rng, &NoProgress).expect("a packing");
    let secs = t.elapsed().as_secs_f64();
    let solid: f64 = p.radii.iter().map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r).sum::<f64>() / dom.volume();
    println!(
        "{{\"spheres\": {}, \"solid_fraction\": {solid:.4}, \"seconds\": {secs:.3}, \"spheres_per_s\": {:.0}}}",
        p.centers.len(),
        p.centers.len() as f64 / secs
    );
    eprintln!("{:?}", p.stats);
    let out = arg(&args, "--out", "particles.csv".to_string());
    let mut w = std::io::BufWriter::new(std::fs::File::create(&out).expect("a writable output"));
    writeln!(w, "x,y,z,r").expect("write");
    for (c, r) in p.centers.iter().zip(&p.radii) {
        writeln!(w, "{},{},{},{}", c[0], c[1], c[2], r).expect("write");
    }
}
