//! Report tests over synthetic run folders (2D and 3D) and bad folders.

use super::*;
use crate::pictures::colour::viridis;
use std::fs;

/// A square lattice of touching disks (radius 0.5 and 0.25 alternating by column
/// pairs) in a box, written as a run folder would be.
fn run_2d(dir: &Path, with_contacts: bool) {
    let mut csv = String::from("x,y,r\n");
    for i in 0..20 {
        for j in 0..20 {
            let r = if (i / 2) % 2 == 0 { 0.5 } else { 0.25 };
            csv += &format!("{},{},{}\n", 0.5 + i as f64, 0.5 + j as f64, r);
        }
    }
    fs::write(dir.join("particles.csv"), csv).unwrap();
    let metrics = serde_json::json!({
        "name": "lattice", "dimension": 2, "n": 400, "density": 0.5, "coordination": 3.0,
        "contact_threshold": 0.05, "fabric_eigenvalues": [0.5, 0.5],
        "psd": { "chi2": 0.25 },
        "scenario": {
            "name": "lattice", "dimension": 2,
            "domain": { "type": "box", "min": [0.0, 0.0], "max": [20.0, 20.0] },
            "radii": { "type": "discrete", "values": [0.25, 0.5], "weights": [1.0, 1.0] },
            "method": { "algorithm": "advancing-front", "variant": "AFMesh" }
        }
    });
    fs::write(dir.join("metrics.json"), serde_json::to_string_pretty(&metrics).unwrap()).unwrap();
    if with_contacts {
        fs::write(dir.join("contacts.csv"), "i,j,branch_x,branch_y,distance,gap\n0,1,0,1,1,0\n0,20,1,0,1,0\n").unwrap();
    }
}

/// A cubic lattice of spheres (x,y,z,r) and its metrics, as a 3D run would write them.
fn run_3d(dir: &Path) {
    let mut csv = String::from("x,y,z,r\n");
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                let r = if (i + j + k) % 2 == 0 { 0.01 } else { 0.005 };
                csv += &format!(
                    "{},{},{},{}\n",
                    0.01 + 0.02 * i as f64,
                    0.01 + 0.02 * j as f64,
                    0.01 + 0.02 * k as f64,
                    r
                );
            }
        }
    }
    fs::write(dir.join("particles.csv"), csv).unwrap();
    let metrics = serde_json::json!({
        "name": "cubic", "dimension": 3, "n": 343,
        "scenario": {
            "dimension": 3,
            "domain": { "type": "mesh", "file": "../data/meshes/nowhere.obj", "fit": 1.0 },
            "radii": { "type": "histogram", "edges": [0.003, 0.006, 0.010, 0.015], "weights": [0.90, 0.09, 0.01] },
            "method": { "algorithm": "xprotosphere" }
        }
    });
    fs::write(dir.join("metrics.json"), serde_json::to_string(&metrics).unwrap()).unwrap();
}

fn load(path: &Path) -> tiny_skia::Pixmap {
    tiny_skia::Pixmap::load_png(path).unwrap()
}

fn count(img: &tiny_skia::Pixmap, rgb: (u8, u8, u8)) -> usize {
    img.pixels().iter().filter(|p| (p.red(), p.green(), p.blue()) == rgb).count()
}

#[test]
fn report_2d_writes_three_real_pictures() {
    let tmp = tempfile::tempdir().unwrap();
    run_2d(tmp.path(), false);
    let written = write_report(tmp.path(), None).unwrap();
    let names: Vec<String> = written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["packing.png", "psd.png", "rose.png"]);
    let packing = load(&written[0]);
    assert!(packing.width() >= 1600 && packing.height() >= 1600);
    let big = viridis(1.0);
    let small = viridis(0.0);
    assert!(count(&packing, (big.0, big.1, big.2)) > 10_000, "large disks in the top colour");
    assert!(count(&packing, (small.0, small.1, small.2)) > 2_000, "small disks in the bottom colour");
    let psd = load(&written[1]);
    let (a, t) = (crate::pictures::colour::ACHIEVED, crate::pictures::colour::TARGET);
    assert!(count(&psd, (a.0, a.1, a.2)) > 5_000 && count(&psd, (t.0, t.1, t.2)) > 100);
    let rose = load(&written[2]);
    assert!(count(&rose, (a.0, a.1, a.2)) > 5_000);
    // the lattice's contacts are horizontal and vertical only: the rose's diagonal is empty
    let (cx, cy) = (rose.width() / 2, 540u32);
    let p = rose.pixel(cx + 150, cy - 150).unwrap();
    assert_ne!((p.red(), p.green(), p.blue()), (a.0, a.1, a.2));
    // 190 vertical contacts (the full radius, 360 px) and 100 horizontal ones (190 px)
    let p = rose.pixel(cx - 12, cy - 300).unwrap();
    assert_eq!((p.red(), p.green(), p.blue()), (a.0, a.1, a.2));
    let p = rose.pixel(cx + 150, cy - 12).unwrap();
    assert_eq!((p.red(), p.green(), p.blue()), (a.0, a.1, a.2));
}

#[test]
fn report_reads_contacts_and_polygons_when_present() {
    let tmp = tempfile::tempdir().unwrap();
    run_2d(tmp.path(), true);
    fs::write(tmp.path().join("lattice.vtk"), "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 0 double\nCELLS 2 7\n1 0\n4 0 1 21 20\nCELL_TYPES 2\n1\n7\n").unwrap();
    let run = RunFolder::read(tmp.path()).unwrap();
    assert!(run.contacts_from_file);
    assert_eq!(run.contacts, vec![(0, 1), (0, 20)]);
    assert_eq!(run.polygons, Some(vec![vec![0, 1, 21, 20]]));
    let t = run.target().unwrap();
    assert_eq!(t.expected, vec![0.5, 0.5]);
    assert!(matches!(run.outline(), Some(crate::pictures::Outline::Rect { .. })));
    write_report(tmp.path(), Some(&tmp.path().join("pics"))).unwrap();
    if let Ok(keep) = std::env::var("GRAINPACK_KEEP_PICTURES") {
        for f in ["packing.png", "psd.png", "rose.png"] {
            fs::copy(tmp.path().join("pics").join(f), Path::new(&keep).join(format!("lattice-{f}"))).unwrap();
        }
    }
    assert!(tmp.path().join("pics/packing.png").is_file());
}

#[test]
fn report_3d_has_a_slice_and_the_target_despite_a_missing_mesh() {
    let tmp = tempfile::tempdir().unwrap();
    run_3d(tmp.path());
    let run = RunFolder::read(tmp.path()).unwrap();
    assert_eq!(run.dimension, 3);
    assert_eq!(run.radii.len(), 343);
    // cubic lattice spacing 0.02: neighbours at 0.02 apart with r = 0.01 + 0.005 = 0.015
    // are not in contact; nothing touches
    assert!(run.contacts.is_empty());
    let t = run.target().expect("the target comes from [radii] alone");
    assert_eq!(t.len(), 3);
    let written = write_report(tmp.path(), None).unwrap();
    let names: Vec<String> = written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["slice.png", "psd.png", "rose.png"]);
    let slice = load(&written[0]);
    assert!(slice.width() > 1500);
    let big = viridis(1.0);
    assert!(count(&slice, (big.0, big.1, big.2)) > 1_000, "spheres cut through the middle show");
}

#[test]
fn bad_folders_are_input_errors_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let e = write_report(tmp.path(), None).unwrap_err();
    assert!(e.is_input_error());
    assert!(e.to_string().contains("metrics.json"), "{e}");
    run_2d(tmp.path(), false);
    fs::write(tmp.path().join("particles.csv"), "x,y,r\n1,2,3\n1,oops,3\n").unwrap();
    let e = write_report(tmp.path(), None).unwrap_err();
    assert!(e.is_input_error());
    assert!(e.to_string().contains("particles.csv: line 3: not a number"), "{e}");
    fs::write(tmp.path().join("particles.csv"), "a,b\n").unwrap();
    assert!(write_report(tmp.path(), None).unwrap_err().to_string().contains("header"));
    fs::write(tmp.path().join("particles.csv"), "x,y,z,r\n1,2,3,4\n").unwrap();
    assert!(write_report(tmp.path(), None).unwrap_err().to_string().contains("dimension"));
    run_2d(tmp.path(), true);
    fs::write(tmp.path().join("contacts.csv"), "i,j\n0,999\n").unwrap();
    assert!(write_report(tmp.path(), None).unwrap_err().to_string().contains("contacts.csv: line 2"));
    // no picture is left behind by a failed report
    assert!(!tmp.path().join("packing.png").exists());
}

#[test]
fn report_without_a_scenario_still_draws_the_achieved_distribution() {
    let tmp = tempfile::tempdir().unwrap();
    run_2d(tmp.path(), false);
    let m = serde_json::json!({ "name": "lattice", "dimension": 2 });
    fs::write(tmp.path().join("metrics.json"), m.to_string()).unwrap();
    let run = RunFolder::read(tmp.path()).unwrap();
    assert!(run.target().unwrap_err().contains("no \"scenario\""));
    assert!(run.outline().is_none());
    let written = write_report(tmp.path(), None).unwrap();
    let psd = load(&written[1]);
    let (a, t) = (crate::pictures::colour::ACHIEVED, crate::pictures::colour::TARGET);
    assert!(count(&psd, (a.0, a.1, a.2)) > 5_000);
    assert_eq!(count(&psd, (t.0, t.1, t.2)), 0, "no target line without a target");
}
