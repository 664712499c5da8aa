//! `domain.type = "volume"`: reading (multi-page TIFF, a zip holding one, raw), the array
//! convention and the crop, the refusals, and packing by both methods (containment and
//! components), on small volumes written here.

use grainpack_core::progress::NoProgress;
use grainpack_io::run::run_scenario;
use grainpack_io::scenario::parse_scenario;
use grainpack_io::GrainpackError;
use std::io::{Cursor, Write};
use std::path::Path;

/// `n` voxels, 255 where `solid(x, y, z)`, else 0; x fastest, then y, then z.
fn voxels(n: [usize; 3], solid: impl Fn(usize, usize, usize) -> bool) -> Vec<u8> {
    let mut out = Vec::with_capacity(n[0] * n[1] * n[2]);
    for z in 0..n[2] {
        for y in 0..n[1] {
            for x in 0..n[0] {
                out.push(if solid(x, y, z) { 255 } else { 0 });
            }
        }
    }
    out
}

/// A multi-page 8-bit TIFF of `data` (one page a z slice).
fn tiff8(n: [usize; 3], data: &[u8]) -> Vec<u8> {
    let mut buf = Cursor::new(Vec::new());
    {
        let mut enc = tiff::encoder::TiffEncoder::new(&mut buf).unwrap();
        for page in data.chunks(n[0] * n[1]) {
            enc.write_image::<tiff::encoder::colortype::Gray8>(n[0] as u32, n[1] as u32, page).unwrap();
        }
    }
    buf.into_inner()
}

/// A zip holding `files`, deflated.
fn zip_of(files: &[(&str, &[u8])]) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in files {
        w.start_file(*name, opts).unwrap();
        w.write_all(bytes).unwrap();
    }
    w.finish().unwrap().into_inner()
}

fn scenario(dir: &Path, domain: &str, method: &str, radii: (f64, f64)) -> String {
    let text = format!(
        "name = \"v\"\ndimension = 3\nseed = 3\n[domain]\ntype = \"volume\"\n{domain}\n\
         [radii]\ntype = \"uniform\"\nmin = {}\nmax = {}\n[method]\nalgorithm = \"{method}\"\n",
        radii.0, radii.1
    );
    std::fs::write(dir.join("v.toml"), &text).unwrap();
    text
}

fn run(dir: &Path, domain: &str, method: &str, radii: (f64, f64)) -> Result<grainpack_io::run::RunOutput, String> {
    let text = scenario(dir, domain, method, radii);
    let sc = parse_scenario(&text, Some(&dir.join("v.toml")), dir, &[]).map_err(|e| e.to_string())?;
    run_scenario(&sc, &NoProgress).map_err(|e: GrainpackError| e.to_string())
}

/// Whether the sphere lies inside the box `[lo, hi]` (voxel units) to the tolerance.
fn in_box(c: &[f64; 3], r: f64, lo: [f64; 3], hi: [f64; 3]) -> bool {
    (0..3).all(|a| c[a] - r >= lo[a] - 1e-9 && c[a] + r <= hi[a] + 1e-9)
}

/// Two solid blocks (x in [1, 5) and x in [9, 13), y in [2, 6), z in [1, 5)) in a
/// 14 x 8 x 6 volume: packed by component (AF) and in one field (XPS), every sphere in one
/// of the blocks, both blocks packed; the same from TIFF, zip and raw, with and without a
/// crop that moves the origin.
#[test]
fn blocks_are_packed_where_their_voxels_are() {
    let dir = tempfile::tempdir().unwrap();
    let n = [14, 8, 6];
    let data = voxels(n, |x, y, z| {
        (1..5).contains(&z) && (2..6).contains(&y) && ((1..5).contains(&x) || (9..13).contains(&x))
    });
    std::fs::write(dir.path().join("v.tif"), tiff8(n, &data)).unwrap();
    std::fs::write(dir.path().join("v.zip"), zip_of(&[("readme.txt", b"x"), ("v.tif", &tiff8(n, &data))])).unwrap();
    std::fs::write(dir.path().join("v.raw"), &data).unwrap();
    let blocks = [([1.0, 2.0, 1.0], [5.0, 6.0, 5.0]), ([9.0, 2.0, 1.0], [13.0, 6.0, 5.0])];
    for file in ["file = \"v.tif\"", "file = \"v.zip\"", "file = \"v.raw\"\nshape = [14, 8, 6]"] {
        for method in ["advancing-front", "xprotosphere"] {
            let out = run(dir.path(), &format!("{file}\nsolid = 255"), method, (0.4, 0.6)).unwrap();
            let mut per = [0usize; 2];
            for (c, &r) in out.centers.iter().zip(&out.radii) {
                let k = blocks.iter().position(|(lo, hi)| in_box(c, r, *lo, *hi));
                per[k.unwrap_or_else(|| panic!("{file} {method}: sphere {c:?} r {r} outside the blocks"))] += 1;
            }
            assert!(per[0] > 5 && per[1] > 5, "{file} {method}: {per:?}");
            let d = &out.metrics.domain;
            assert_eq!(d.volume, Some(128.0));
            let v = d.voxels.as_ref().unwrap();
            assert_eq!((v.voxels, v.solid_voxels, v.voxel_shape), (14 * 8 * 6, 128, n));
            if method == "advancing-front" {
                let c = d.components.as_ref().unwrap();
                assert_eq!((c.components, c.components_packed), (2, 2));
            }
        }
    }
    // a crop of the second block alone, voxel size 0.5: its corner is the origin
    let crop = "file = \"v.tif\"\nsolid = 255\nvoxel_size = 0.5\ncrop = [[8, 14], [0, 8], [0, 6]]";
    let out = run(dir.path(), crop, "advancing-front", (0.2, 0.3)).unwrap();
    assert!(out.radii.len() > 5);
    for (c, &r) in out.centers.iter().zip(&out.radii) {
        assert!(in_box(c, r, [0.5, 1.0, 0.5], [2.5, 3.0, 2.5]), "{c:?} {r}");
    }
}

/// Threshold rule on a 16-bit raw; a single-voxel-wide wall between two parts makes two
/// components; a component too thin for the smallest radius is counted, not packed.
#[test]
fn threshold_components_and_thin_parts() {
    let dir = tempfile::tempdir().unwrap();
    let n = [12, 6, 6];
    let vals: Vec<u16> = voxels(n, |x, _, _| x != 5 && x != 10)
        .iter()
        .zip(0..)
        .map(|(&v, i)| if v > 0 { 1000 + (i % 7) as u16 } else { 999 })
        .collect();
    let bytes: Vec<u8> = vals.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(dir.path().join("t.raw"), bytes).unwrap();
    let domain = "file = \"t.raw\"\nshape = [12, 6, 6]\ndtype = \"uint16\"\nthreshold = 1000";
    let out = run(dir.path(), domain, "advancing-front", (0.5, 0.7)).unwrap();
    let c = out.metrics.domain.components.as_ref().unwrap();
    // x in [0, 5), [6, 10) and the slab x = 11 (one voxel thick: no sphere of radius 0.5 fits)
    assert_eq!((c.components, c.components_packed, c.components_too_small), (3, 2, 1));
    for (p, &r) in out.centers.iter().zip(&out.radii) {
        assert!(in_box(p, r, [0.0; 3], [5.0, 6.0, 6.0]) || in_box(p, r, [6.0, 0.0, 0.0], [10.0, 6.0, 6.0]), "{p:?}");
    }
}

/// Every bad input is one `FILE: KEY: MESSAGE` before packing.
#[test]
fn bad_volumes_are_refused_with_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let n = [4, 4, 3];
    let data = voxels(n, |x, _, _| x < 2);
    std::fs::write(dir.path().join("v.tif"), tiff8(n, &data)).unwrap();
    std::fs::write(dir.path().join("v.raw"), &data).unwrap();
    std::fs::write(dir.path().join("none.zip"), zip_of(&[("a.txt", b"x")])).unwrap();
    let two = tiff8(n, &data);
    std::fs::write(dir.path().join("two.zip"), zip_of(&[("a.tif", &two), ("b.tif", &two)])).unwrap();
    std::fs::write(dir.path().join("bad.tif"), b"not a tiff").unwrap();
    let cases = [
        ("file = \"nowhere.tif\"\nsolid = 255", "domain.file", "not found"),
        ("file = \"v.png\"\nsolid = 255", "domain.file", "must be .tif, .tiff, .zip, .raw"),
        ("file = \"v.tif\"\nsolid = 255\nthreshold = 3", "domain.solid", "not both"),
        ("file = \"v.tif\"", "domain.solid", "missing"),
        ("file = \"v.tif\"\nsolid = \"white\"", "domain.solid", "a number such as 255"),
        ("file = \"v.tif\"\nsolid = 7", "domain.solid", "no voxel is solid: solid = 7 selects v == 7"),
        ("file = \"v.tif\"\nthreshold = 256", "domain.threshold", "values from 0 to 255"),
        ("file = \"v.tif\"\nsolid = 255\ncrop = [[0, 4], [0, 4], [0, 4]]", "domain.crop", "beyond the volume"),
        ("file = \"v.tif\"\nsolid = 255\ncrop = [[2, 2], [0, 4], [0, 3]]", "domain.crop[0]", "below its end"),
        ("file = \"v.tif\"\nsolid = 255\ncrop = [0, 4]", "domain.crop", "expected [[x0, x1]"),
        ("file = \"v.tif\"\nsolid = 255\nshape = [4, 4, 3]", "domain.shape", "only a .raw volume"),
        ("file = \"v.tif\"\nsolid = 255\nvoxel_size = 0", "domain.voxel_size", "must be positive"),
        ("file = \"v.raw\"\nsolid = 255", "domain.shape", "missing"),
        (
            "file = \"v.raw\"\nsolid = 255\nshape = [4, 4, 4]",
            "domain.file",
            "the file has 48 bytes, but shape 4 x 4 x 4",
        ),
        (
            "file = \"v.raw\"\nsolid = 255\nshape = [4, 4, 3]\ndtype = \"int9\"",
            "domain.dtype",
            "unknown raw sample type",
        ),
        ("file = \"v.raw\"\nsolid = 255\nshape = [4, 4, 3]\ncrop = [[0, 5], [0, 1], [0, 1]]", "domain.crop", "on x"),
        ("file = \"none.zip\"\nsolid = 255", "domain.file", "holds no .tif"),
        ("file = \"two.zip\"\nsolid = 255", "domain.file", "holds 2 TIFF files"),
        ("file = \"bad.tif\"\nsolid = 255", "domain.file", "cannot decode the TIFF"),
    ];
    for (domain, key, fragment) in cases {
        let m = run(dir.path(), domain, "advancing-front", (0.3, 0.4)).map(|_| ()).unwrap_err();
        let want = format!("{}: {key}: ", dir.path().join("v.toml").display());
        assert!(m.lines().any(|l| l.starts_with(&want) && l.contains(fragment)), "{domain}: {m}");
    }
    // too thin for the radii: refused by both methods
    for method in ["advancing-front", "xprotosphere"] {
        let m = run(dir.path(), "file = \"v.tif\"\nsolid = 255", method, (3.0, 4.0)).map(|_| ()).unwrap_err();
        assert!(m.contains("domain.file") && m.contains("too thin"), "{m}");
    }
}

/// The same volume gives the same bytes on one thread and on two.
#[test]
fn same_bytes_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let n = [10, 10, 8];
    let data = voxels(n, |x, y, z| (x + y + z) % 9 != 0 && !(x == 5 && y < 9));
    std::fs::write(dir.path().join("v.raw"), &data).unwrap();
    let domain = "file = \"v.raw\"\nshape = [10, 10, 8]\nsolid = 255";
    let once = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let out = pool.install(|| run(dir.path(), domain, "advancing-front", (0.3, 0.6)).unwrap());
        out.centers.iter().flatten().chain(&out.radii).map(|x| x.to_bits()).collect::<Vec<u64>>()
    };
    let one = once(1);
    assert!(one.len() > 100);
    assert_eq!(one, once(2));
}
