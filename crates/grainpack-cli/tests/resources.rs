//! Resource refusals of the `grainpack` binary: estimates above the memory or the
//! `--max-particles` limit stop before packing with exit code 2 and the estimate.

use std::process::{Command, Output};

const SMALL: &str = r#"
name = "small"
dimension = 2
seed = 3

[domain]
type = "box"
min = [0.0, 0.0]
max = [12.0, 8.0]

[radii]
type = "uniform"
min = 0.15
max = 0.45

[method]
algorithm = "advancing-front"
variant = "AFMesh"
"#;

fn grainpack(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainpack")).args(args).output().expect("run grainpack")
}

#[test]
fn huge_box_with_tiny_radii_is_refused_with_the_estimate() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = tmp.path().join("huge.toml");
    let text = SMALL
        .replace("max = [12.0, 8.0]", "max = [1e7, 1e7]")
        .replace("min = 0.15", "min = 0.001")
        .replace("max = 0.45", "max = 0.002");
    std::fs::write(&scen, text).unwrap();
    let out = tmp.path().join("out");
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    let err = String::from_utf8_lossy(&o.stderr);
    if grainpack_io::estimate::mem_available().is_none() {
        eprintln!("skipped: /proc/meminfo cannot be read here");
        return;
    }
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("huge.toml: domain: the run would pack about") && err.contains("particles (box area"),
        "{err}"
    );
    assert!(err.contains("GiB of memory") && err.contains("is available"), "{err}");
    assert!(!out.exists(), "nothing is written for a refused run");
}

#[test]
fn max_particles_refuses_a_normal_scenario_and_admits_it_when_high() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = tmp.path().join("small.toml");
    std::fs::write(&scen, SMALL).unwrap();
    let out = tmp.path().join("out");
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q", "--max-particles", "100"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("small.toml: --max-particles: the run would pack about") && err.contains("limit of 100"),
        "{err}"
    );
    assert!(!out.exists());
    let o =
        grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q", "--max-particles", "100000"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("particles.csv").exists());
}

#[test]
fn huge_sdf_resolution_is_refused_before_the_field_is_built() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = tmp.path().join("fine.toml");
    let text = SMALL.replace(
        "algorithm = \"advancing-front\"\nvariant = \"AFMesh\"",
        "algorithm = \"xprotosphere\"\nsdf_resolution = 4294967295",
    );
    assert!(text.contains("sdf_resolution"));
    std::fs::write(&scen, text).unwrap();
    let out = tmp.path().join("out");
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    let err = String::from_utf8_lossy(&o.stderr);
    if grainpack_io::estimate::mem_available().is_none() {
        eprintln!("skipped: /proc/meminfo cannot be read here");
        return;
    }
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("fine.toml: method.sdf_resolution: a distance field of 4294967295 cells"), "{err}");
    assert!(!out.exists(), "nothing is written for a refused run");
}
