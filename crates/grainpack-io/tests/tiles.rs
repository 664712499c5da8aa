//! Tiled runs (`[parallel]`) through the local engine: the same bytes whatever the number
//! of threads, resumption, merged metrics equal to the metrics of all the particles, and
//! the refusals of the reader.

use grainpack_core::progress::NoProgress;
use grainpack_io::metrics::{measure, Container};
use grainpack_io::run::tiles::{partition_path, run_tiled_local, TilePlan};
use grainpack_io::scenario::parse_scenario;
use grainpack_io::writers::read_tile_parquet;
use std::path::Path;

fn scenario(dim: u8, extra: &str) -> String {
    let (lo, hi, radii) = if dim == 2 {
        ("[0.0, 0.0]", "[24.0, 18.0]", "min = 0.2\nmax = 0.4")
    } else {
        ("[0.0, 0.0, 0.0]", "[0.6, 0.5, 0.4]", "min = 0.008\nmax = 0.012")
    };
    let tiles = if dim == 2 { "[3, 2]" } else { "[2, 2, 2]" };
    format!(
        "name = \"t\"\ndimension = {dim}\nseed = 5\n[domain]\ntype = \"box\"\nmin = {lo}\nmax = {hi}\n[radii]\ntype = \"uniform\"\n{radii}\n\
         [method]\nalgorithm = \"advancing-front\"\n[parallel]\ntiles = {tiles}\n{extra}"
    )
}

fn all_particles(out: &Path, plan: &TilePlan) -> (Vec<[f64; 3]>, Vec<f64>) {
    let (mut c, mut r) = (Vec::new(), Vec::new());
    for t in 0..plan.len() {
        if plan.dimension == 2 {
            let (cc, rr) = read_tile_parquet::<2>(&partition_path(out, t)).unwrap();
            c.extend(cc.iter().map(|p| [p[0], p[1], 0.0]));
            r.extend(rr);
        } else {
            let (cc, rr) = read_tile_parquet::<3>(&partition_path(out, t)).unwrap();
            c.extend(cc);
            r.extend(rr);
        }
    }
    (c, r)
}

fn bytes(out: &Path, plan: &TilePlan) -> Vec<Vec<u8>> {
    (0..plan.len()).map(|t| std::fs::read(partition_path(out, t)).unwrap()).collect()
}

#[test]
fn threads_do_not_change_the_bytes_and_a_rerun_resumes() {
    for dim in [2u8, 3] {
        let s = parse_scenario(&scenario(dim, ""), None, Path::new("."), &[]).unwrap();
        let plan = TilePlan::of(&s).unwrap();
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        run_tiled_local(&s, a.path(), Some(1), &NoProgress).unwrap();
        run_tiled_local(&s, b.path(), Some(3), &NoProgress).unwrap();
        assert_eq!(bytes(a.path(), &plan), bytes(b.path(), &plan), "dimension {dim}");
        // a lost tile is packed again, the others kept
        std::fs::remove_file(partition_path(b.path(), plan.len() - 1)).unwrap();
        run_tiled_local(&s, b.path(), Some(2), &NoProgress).unwrap();
        assert_eq!(bytes(a.path(), &plan), bytes(b.path(), &plan), "dimension {dim}, resumed");
    }
}

#[test]
fn merged_metrics_are_the_metrics_of_all_the_particles() {
    for dim in [2u8, 3] {
        let s = parse_scenario(&scenario(dim, ""), None, Path::new("."), &[]).unwrap();
        let plan = TilePlan::of(&s).unwrap();
        let out = tempfile::tempdir().unwrap();
        run_tiled_local(&s, out.path(), Some(2), &NoProgress).unwrap();
        let merged: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.path().join("metrics.json")).unwrap()).unwrap();
        let (c, r) = all_particles(out.path(), &plan);
        let spec = &s.domain.spec;
        let m = measure(dim, &c, &r, Container::Domain { spec, file: Path::new("t.toml") }, None, 0.05).unwrap();
        assert_eq!(merged["n"].as_u64().unwrap() as usize, m.n);
        assert_eq!(merged["contacts"].as_u64().unwrap() as usize, m.contacts, "dimension {dim}");
        let close =
            |k: &str, v: f64| assert!((merged[k].as_f64().unwrap() - v).abs() < 1e-12, "{k}: {} vs {v}", merged[k]);
        close("density", m.density);
        close("coordination", m.coordination);
        assert_eq!(m.overlap.count, 0);
        for (a, b) in merged["fabric_eigenvalues"].as_array().unwrap().iter().zip(&m.fabric_eigenvalues) {
            assert!((a.as_f64().unwrap() - b).abs() < 1e-12);
        }
        if dim == 2 {
            let counts: Vec<u64> =
                merged["contact_angles"]["counts"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
            assert_eq!(counts, m.contact_angles.unwrap().counts);
        }
        // every particle inside the box
        let hi = if dim == 2 { [24.0, 18.0, 0.0] } else { [0.6, 0.5, 0.4] };
        for (p, rr) in c.iter().zip(&r) {
            assert!((0..dim as usize).all(|a| p[a] >= rr - 1e-9 && p[a] <= hi[a] - rr + 1e-9));
        }
        assert_eq!(merged["tiles"]["count"].as_u64().unwrap() as usize, plan.len());
    }
}

#[test]
fn bad_parallel_tables_are_refused_with_the_key() {
    let cases = [
        (scenario(2, "").replace("tiles = [3, 2]", "tiles = [3]"), "parallel.tiles: needs 2 numbers"),
        (scenario(2, "").replace("tiles = [3, 2]", "tiles = [3, 0]"), "parallel.tiles: every entry"),
        (scenario(2, "engine = \"mpi\""), "parallel.engine: unknown engine `mpi`"),
        (scenario(2, "scheduler = \"tcp://a:1\""), "parallel.scheduler: "),
        (scenario(2, "workers = 0"), "parallel.workers"),
        (scenario(2, "nodes = 3"), "parallel.nodes: unknown key"),
        (scenario(2, "").replace("algorithm = \"advancing-front\"", "algorithm = \"xprotosphere\""), "parallel: "),
        (scenario(2, "").replace("type = \"box\"", "type = \"periodic\""), "parallel: a periodic cell"),
        (
            scenario(3, "")
                .replace("algorithm = \"advancing-front\"", "algorithm = \"advancing-front\"\ncompact = true"),
            "parallel: ",
        ),
        (format!("{}\n[target]\nporosity = 0.3\n", scenario(2, "")), "parallel: a tiled packing cannot aim"),
        (format!("{}\n[output]\nformats = [\"vtk\"]\n", scenario(2, "")), "output.formats: a tiled run writes"),
    ];
    for (text, want) in cases {
        let e = parse_scenario(&text, Some(Path::new("t.toml")), Path::new("."), &[]).unwrap_err().to_string();
        assert!(e.contains(&format!("t.toml: {want}")), "{want}\n{e}");
    }
    // tiles narrower than 16 largest radii: refused before any packing, with the key
    let s = parse_scenario(
        &scenario(2, "").replace("tiles = [3, 2]", "tiles = [6, 2]"),
        Some(Path::new("t.toml")),
        Path::new("."),
        &[],
    )
    .unwrap();
    let e = TilePlan::of(&s).unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().starts_with("t.toml: parallel.tiles: tiles 4 wide are too narrow"),
        "{e}"
    );
}

/// A scenario in `domain` (a TOML `[domain]` body) with the given radii and tiles.
fn shaped(dim: u8, domain: &str, radii: (f64, f64), tiles: Option<&str>) -> String {
    let parallel = tiles.map_or(String::new(), |t| format!("[parallel]\ntiles = {t}\n"));
    format!(
        "name = \"shape\"\ndimension = {dim}\nseed = 9\n[domain]\n{domain}\n[radii]\ntype = \"uniform\"\nmin = {}\nmax = {}\n\
         [method]\nalgorithm = \"advancing-front\"\n{parallel}",
        radii.0, radii.1
    )
}

#[test]
fn tiles_fill_curved_and_holed_containers_as_one_run_does() {
    // (dimension, domain, radii, tiles, signed distance of a centre to the wall)
    type Depth = fn([f64; 3]) -> f64;
    type Case = (u8, &'static str, (f64, f64), &'static str, Depth);
    let cases: [Case; 4] = [
        (2, "type = \"circle\"\ncenter = [10.0, 10.0]\nradius = 10.0", (0.2, 0.4), "[3, 3]", |p| {
            10.0 - ((p[0] - 10.0).powi(2) + (p[1] - 10.0).powi(2)).sqrt()
        }),
        (
            2,
            "type = \"polygon\"\nrings = [[[0.0, 0.0], [24.0, 0.0], [24.0, 24.0], [0.0, 24.0]], \
             [[9.0, 9.0], [15.0, 9.0], [15.0, 15.0], [9.0, 15.0]]]",
            (0.2, 0.4),
            "[3, 3]",
            |p| {
                let outer = p[0].min(p[1]).min(24.0 - p[0]).min(24.0 - p[1]);
                let (dx, dy) = ((p[0] - 12.0).abs() - 3.0, (p[1] - 12.0).abs() - 3.0);
                let hole = if dx > 0.0 || dy > 0.0 { dx.max(0.0).hypot(dy.max(0.0)) } else { dx.max(dy) };
                outer.min(hole)
            },
        ),
        (3, "type = \"sphere\"\ncenter = [0.3, 0.3, 0.3]\nradius = 0.3", (0.008, 0.012), "[2, 2, 2]", |p| {
            0.3 - ((p[0] - 0.3).powi(2) + (p[1] - 0.3).powi(2) + (p[2] - 0.3).powi(2)).sqrt()
        }),
        (
            3,
            "type = \"cylinder\"\ncenter = [0.25, 0.25, 0.0]\nradius = 0.25\nheight = 0.5",
            (0.008, 0.012),
            "[2, 2, 2]",
            |p| (0.25 - (p[0] - 0.25).hypot(p[1] - 0.25)).min(p[2]).min(0.5 - p[2]),
        ),
    ];
    for (dim, domain, radii, tiles, depth) in cases {
        let s = parse_scenario(&shaped(dim, domain, radii, Some(tiles)), None, Path::new("."), &[]).unwrap();
        let plan = TilePlan::of(&s).unwrap();
        let out = tempfile::tempdir().unwrap();
        run_tiled_local(&s, out.path(), Some(2), &NoProgress).unwrap();
        let (c, r) = all_particles(out.path(), &plan);
        let spec = &s.domain.spec;
        let m = measure(dim, &c, &r, Container::Domain { spec, file: Path::new("t.toml") }, None, 0.05).unwrap();
        assert_eq!(m.overlap.count, 0, "{domain}");
        for (p, rr) in c.iter().zip(&r) {
            assert!(depth(*p) >= rr - 1e-9, "{domain}: a particle at {p:?} (r {rr}) crosses the wall");
        }
        let whole = parse_scenario(&shaped(dim, domain, radii, None), None, Path::new("."), &[]).unwrap();
        let one = grainpack_io::run::run_scenario(&whole, &NoProgress).unwrap();
        // tiles of about 20 largest radii are mostly seam, so the tiled packing is a little
        // looser than one run here; the seams' own bound (0.005) is asserted at scale in
        // python/tests/test_tiles.py
        let tol = 0.02;
        assert!(
            (m.density - one.metrics.density).abs() < tol,
            "{domain}: tiled {} against one run {}",
            m.density,
            one.metrics.density
        );
    }
}
