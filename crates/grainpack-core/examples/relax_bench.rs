//! Timing of the relaxation on a real packing, without walls: the neighbour-list build
//! and the steps (forces, advance) of spheres read from a `particles.csv` (`x,y,z,r`, as
//! `grainpack run` writes it), their radii grown by a factor so that they overlap as in a
//! jammed round.
//!
//! ```text
//! cargo run --release -p grainpack-core --example relax_bench -- PARTICLES.csv [GROW] [STEPS]
//! ```
//!
//! Prints the median of five list builds and the time per sphere-step (run it with
//! `RAYON_NUM_THREADS=1` for the figures of one core). BENCHMARKS.md quotes it on a
//! packing of xps-bunny-A grown by 0.3%.

use grainpack_core::dem::{fire, DemParams, Integrator, NeighborList, Relaxation, SKIN_REL};
use grainpack_core::field::Field;
use std::time::Instant;

/// A container whose wall is everywhere far away (the bench times the spheres only).
struct NoWall;

impl Field<3> for NoWall {
    fn sdf(&self, _p: &[f64; 3]) -> (f64, [f64; 3]) {
        (1e9, [1.0, 0.0, 0.0])
    }
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        ([-1e9; 3], [1e9; 3])
    }
    fn measure(&self) -> f64 {
        f64::INFINITY
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        eprintln!("usage: relax_bench PARTICLES.csv [GROW] [STEPS]");
        std::process::exit(2);
    };
    let number = |k: usize, default: f64| -> f64 {
        args.get(k).map_or(default, |s| {
            s.parse().unwrap_or_else(|_| {
                eprintln!("relax_bench: argument {k} ({s:?}) is not a number");
                std::process::exit(2)
            })
        })
    };
    let grow = number(2, 1.003);
    let steps = number(3, 200.0) as u32;
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| {
        eprintln!("relax_bench: {path}: {e}");
        std::process::exit(2)
    });
    let (mut x, mut r) = (Vec::new(), Vec::new());
    for (k, line) in text.lines().enumerate().skip(1) {
        let v: Vec<f64> = line.split(',').filter_map(|s| s.trim().parse().ok()).collect();
        if v.len() < 4 {
            eprintln!("relax_bench: {path}: line {}: expected x,y,z,r", k + 1);
            std::process::exit(2);
        }
        x.push([v[0], v[1], v[2]]);
        r.push(v[3] * grow);
    }
    let n = x.len() as f64;
    let r_min = r.iter().copied().fold(f64::INFINITY, f64::min);
    let mut times = Vec::new();
    let mut entries = 0;
    for _ in 0..5 {
        let t = Instant::now();
        let list = NeighborList::build(&x, &r, SKIN_REL * r_min);
        times.push(t.elapsed().as_secs_f64());
        entries = list.len();
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} spheres, {:.2} list entries each at the smallest skin; build median {:.1} ms, {:.0} ns per sphere",
        x.len(),
        entries as f64 / n,
        times[2] * 1e3,
        times[2] / n * 1e9
    );
    let params = DemParams {
        steps,
        stiffness: 1.0,
        damping: 0.3,
        restitution: 0.5,
        stop_overlap: 0.0,
        stop_free: true,
        integrator: Integrator::Fire,
        fire_dt_max: fire::DT_MAX_REL,
        stall_steps: u32::MAX,
    };
    let mut relax = Relaxation::new(x, &r, &NoWall, params);
    let t = Instant::now();
    for _ in 0..steps {
        relax.step();
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{steps} steps in {dt:.2} s: {:.0} ns per sphere-step; {} lists built, skin now {:.2} r_min, largest overlap {:.2e}",
        dt / (n * steps.max(1) as f64) * 1e9,
        relax.rebuilds(),
        relax.skin() / r_min,
        relax.max_overlap()
    );
}
