//! End-to-end tests of the `grainpack` binary.

use std::path::Path;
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

fn write_scenario(dir: &Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("scenario.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn metrics(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap()
}

fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,r"));
    lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
}

#[test]
fn run_writes_particles_and_metrics() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = write_scenario(tmp.path(), SMALL);
    let out = tmp.path().join("out");
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = read_csv(&out.join("particles.csv"));
    let m = metrics(&out);
    assert_eq!(m["n"].as_u64().unwrap() as usize, rows.len());
    assert!(rows.len() > 100);
    for r in &rows {
        assert!(r[2] >= 0.15 && r[2] <= 0.45);
        assert!(r[0] - r[2] >= -1e-9 && r[0] + r[2] <= 12.0 + 1e-9);
        assert!(r[1] - r[2] >= -1e-9 && r[1] + r[2] <= 8.0 + 1e-9);
    }
    for key in [
        "density",
        "porosity",
        "coordination",
        "fabric_eigenvalues",
        "overlap",
        "psd",
        "time_s",
        "polygons",
        "relocations",
        "rollbacks",
        "queue_sizes",
    ] {
        assert!(!m[key].is_null(), "metrics.json lacks {key}");
    }
    assert!((m["density"].as_f64().unwrap() + m["porosity"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(m["variant"], "AFMesh");
    assert_eq!(m["partial"], false);
    // piped stderr: no progress bar escape codes
    assert!(!String::from_utf8_lossy(&o.stderr).contains('\u{1b}'));
}

#[test]
fn overrides_change_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = write_scenario(tmp.path(), SMALL);
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", a.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success());
    let o = grainpack(&[
        "run",
        scen.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--quiet",
        "--set",
        "method.variant=AF16",
        "--set",
        "seed=7",
        "--set",
        r#"output.formats=["csv","vtk","contacts"]"#,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (ma, mb) = (metrics(&a), metrics(&b));
    assert_eq!(mb["variant"], "AF16");
    assert_eq!(mb["seed"], 7);
    assert_ne!(ma["n"], mb["n"]);
    assert!(b.join("small.vtk").exists());
    assert!(b.join("contacts.csv").exists());
    assert!(!a.join("small.vtk").exists());
}

#[test]
fn same_seed_gives_identical_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = write_scenario(tmp.path(), SMALL);
    let mut files = vec![];
    for d in ["x", "y"] {
        let out = tmp.path().join(d);
        assert!(grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]).status.success());
        files.push(std::fs::read(out.join("particles.csv")).unwrap());
    }
    assert_eq!(files[0], files[1]);
}

#[test]
fn bad_scenario_is_refused_before_work() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = write_scenario(
        tmp.path(),
        &SMALL
            .replace("max = 0.45", "max = 0.05")
            .replace("variant = \"AFMesh\"", "variant = \"AFMesh\"\nmax_rejection = 3"),
    );
    let out = tmp.path().join("out");
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("scenario.toml"), "{err}");
    assert!(err.contains("radii.min") && err.contains("below max"), "{err}");
    assert!(err.contains("max_rejection"), "{err}");
    assert!(err.contains("max_rejections"), "no suggestion in: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "output written for a refused scenario");
    // a bad override names itself
    let scen = write_scenario(tmp.path(), SMALL);
    let o = grainpack(&["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "--set", "method.variant=AF17"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("method.variant") && err.contains("AFMesh"), "{err}");
    // an unknown output format is refused before packing
    let o = grainpack(&[
        "run",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        r#"output.formats=["csv","gif"]"#,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("output.formats") && err.contains("gif"), "{err}");
    assert!(!out.exists(), "output written for a refused format");
    // a missing file
    let o = grainpack(&["run", tmp.path().join("nope.toml").to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nope.toml"));
}

#[test]
fn default_scenario_prints_and_parses() {
    let o = grainpack(&["default-scenario"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let t: toml::Table = text.parse().unwrap();
    assert_eq!(t["domain"]["type"].as_str(), Some("box"));
}

#[test]
fn sigint_stops_at_a_consistent_state_and_marks_the_output_partial() {
    let tmp = tempfile::tempdir().unwrap();
    // large enough to still be packing when the signal arrives
    let scen = write_scenario(tmp.path(), &SMALL.replace("max = [12.0, 8.0]", "max = [1200.0, 800.0]"));
    let out = tmp.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_grainpack"))
        .args(["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"])
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "interrupted runs exit 130");
    let m = metrics(&out);
    assert_eq!(m["partial"], true);
    let rows = read_csv(&out.join("particles.csv"));
    assert_eq!(rows.len() as u64, m["n"].as_u64().unwrap());
    assert!(rows.len() > 100);
    assert_eq!(m["overlap"]["count"], 0);
    // no temporary files left behind
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.starts_with('.'), "leftover {name}");
    }
}

#[test]
fn a_doubled_signal_still_writes_the_partial_packing() {
    // `timeout` and a terminal's Ctrl-C can deliver the signal twice at once (to the
    // process and to its group); that is one request, not "kill now" (3D, XProtoSphere)
    let tmp = tempfile::tempdir().unwrap();
    let scen = tmp.path().join("ball.toml");
    std::fs::write(
        &scen,
        "name = \"ball\"\ndimension = 3\nseed = 2\n[domain]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\n\
         [radii]\ntype = \"uniform\"\nmin = 0.012\nmax = 0.02\n[method]\nalgorithm = \"xprotosphere\"\nrelax = { steps = 1000 }\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_grainpack"))
        .args(["run", scen.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"])
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(4000));
    for sig in ["-INT", "-TERM"] {
        assert!(Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap().success());
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "interrupted runs exit 130");
    let m = metrics(&out);
    assert_eq!(m["partial"], true);
    let text = std::fs::read_to_string(out.join("particles.csv")).unwrap();
    assert!(text.starts_with("x,y,z,r\n"));
    assert_eq!(text.lines().count() as u64 - 1, m["n"].as_u64().unwrap());
    assert!(m["overlap"]["max_rel"].as_f64().unwrap() <= 1e-4, "{}", m["overlap"]);
    assert!(m["n"].as_u64().unwrap() > 1000, "the partial packing keeps what was packed: {}", m["n"]);
}

/// Width, height and file size of a PNG.
fn png_stats(path: &Path) -> (u32, u32, usize) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is a PNG", path.display());
    // IHDR: width and height as big-endian u32 at bytes 16..24
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h, bytes.len())
}

#[test]
fn png_format_and_report_make_pictures() {
    let tmp = tempfile::tempdir().unwrap();
    let scen = write_scenario(tmp.path(), SMALL);
    let out = tmp.path().join("out");
    let o = grainpack(&[
        "run",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        r#"output.formats=["csv","json","png","vtk","contacts"]"#,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, len) = png_stats(&out.join("small.png"));
    assert!(w >= 1600 && h >= 1000 && len > 20_000, "{w} x {h}, {len} bytes");

    let o = grainpack(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stderr);
    for name in ["packing.png", "psd.png", "rose.png"] {
        assert!(said.contains(name), "{said}");
        let (w, h, len) = png_stats(&out.join(name));
        assert!(w >= 900 && h >= 600 && len > 10_000, "{name}: {w} x {h}, {len} bytes");
    }
    // --out puts them elsewhere
    let pics = tmp.path().join("pics");
    let o = grainpack(&["report", out.to_str().unwrap(), "--out", pics.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success());
    assert!(o.stderr.is_empty());
    assert!(pics.join("rose.png").is_file());
}

#[test]
fn report_of_a_folder_that_is_no_run_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let o = grainpack(&["report", tmp.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("metrics.json") && !err.contains("panicked"), "{err}");
}
