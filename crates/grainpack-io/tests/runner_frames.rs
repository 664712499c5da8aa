//! The runner packs containers far from the origin in a local frame: the packing keeps
//! the collision tolerance there, up to the rounding of the output coordinates.

use grainpack_core::progress::NoProgress;
use grainpack_io::parse_scenario;
use grainpack_io::run::run_scenario;

fn worst_overlap(c: &[[f64; 3]], r: &[f64]) -> f64 {
    let mut order: Vec<usize> = (0..r.len()).collect();
    order.sort_by(|&a, &b| c[a][0].total_cmp(&c[b][0]));
    let rmax = r.iter().copied().fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if c[j][0] - c[i][0] > 2.0 * rmax {
                break;
            }
            let d = ((c[i][0] - c[j][0]).powi(2) + (c[i][1] - c[j][1]).powi(2)).sqrt();
            worst = worst.max(r[i] + r[j] - d);
        }
    }
    worst
}

fn run(domain: &str) -> grainpack_io::run::RunOutput {
    let text = format!(
        "name = \"far\"\ndimension = 2\nseed = 2\n[domain]\n{domain}\n[radii]\ntype = \"uniform\"\nmin = 0.1\nmax = 0.3\n\
         [method]\nalgorithm = \"advancing-front\"\nvariant = \"AFMeshOLSISBS\"\n"
    );
    let sc = parse_scenario(&text, None, std::path::Path::new("."), &[]).unwrap();
    run_scenario(&sc, &NoProgress).unwrap()
}

#[test]
fn far_from_the_origin_box_circle_and_polygon() {
    // the output's own rounding: a few units in the last place of 1e6
    let rounding = 8.0 * 1.0e6 * f64::EPSILON;
    for dom in [
        "type = \"box\"\nmin = [1000000.0, -1000000.0]\nmax = [1000015.0, -999990.0]",
        "type = \"circle\"\ncenter = [-2000000.0, 3000000.0]\nradius = 7.0",
        "type = \"polygon\"\nrings = [[[1000000, 1000000], [1000012, 1000000], [1000012, 1000012], [1000000, 1000012]], \
         [[1000004, 1000004], [1000004, 1000007], [1000007, 1000007], [1000007, 1000004]]]",
    ] {
        let out = run(dom);
        assert!(out.radii.len() > 500, "{dom}: {} disks", out.radii.len());
        let w = worst_overlap(&out.centers, &out.radii);
        assert!(w <= 0.1 * 1e-10 + rounding, "{dom}: overlap {w}");
        let d = out.metrics.density;
        assert!(d > 0.8, "{dom}: density {d}");
        // the particles are where the container is
        let (lo, hi) = out.bounds;
        assert!(out.centers.iter().all(|c| c[0] >= lo[0] && c[0] <= hi[0] && c[1] >= lo[1] && c[1] <= hi[1]));
    }
}
