//! Loads the outline of a polygon or image scenario and prints its size and the time the
//! loading took (read, contour, normalize, validate), median of 5 runs.
//!
//! cargo run --release -p grainpack-io --example outline_stats -- SCENARIO.toml

use grainpack_io::readers::load_outline;
use grainpack_io::scenario::load_scenario;
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let Some(path) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: outline_stats SCENARIO.toml");
        std::process::exit(2);
    };
    let scen = match load_scenario(&path, &[]) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut times = Vec::new();
    let mut outline = None;
    for _ in 0..5 {
        let t = Instant::now();
        match load_outline(&scen.domain.spec, &path) {
            Ok(o) => outline = Some(o),
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        }
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let Some(o) = outline else { return };
    let holes: usize = o.parts.iter().map(|p| p.holes.len()).sum();
    let segs: usize = o.parts.iter().flat_map(|p| p.rings()).map(Vec::len).sum();
    let t = Instant::now();
    let ok = o.validate().is_ok();
    let validate_s = t.elapsed().as_secs_f64();
    println!(
        "{}: {} parts, {holes} holes, {segs} segments, area {:.4}; load {:.2} ms (median of 5), validate alone {:.2} ms ({})",
        path.display(),
        o.parts.len(),
        o.area(),
        times[2] * 1e3,
        validate_s * 1e3,
        if ok { "valid" } else { "INVALID" }
    );
}
