//! Writes the seed corpora of the fuzz targets into `CORPUS_DIR/TARGET/`: small generated
//! inputs of every format, plus what `SHARED_DIR` (../shared) holds when it is there
//! (scenarios, GeoJSON silhouettes, 48x48 tiles of the Berea slices, the meshes of at most
//! 200 KiB). Nothing of it is
//! committed; scripts/fuzz.sh runs this before fuzzing.
//!
//! Usage: cargo run --release -p grainpack-io --example fuzz_seeds -- CORPUS_DIR [SHARED_DIR]
//! (an example of grainpack-io, not of the fuzz crate, so that it builds on the release
//! build the tests already made instead of a second, instrumented one).

use std::fs;
use std::path::{Path, PathBuf};

fn put(dir: &Path, name: &str, bytes: &[u8]) {
    fs::create_dir_all(dir).expect("create corpus folder");
    fs::write(dir.join(name), bytes).expect("write seed");
}

fn copy_matching(from: &Path, ext: &str, to: &Path) -> usize {
    let Ok(rd) = fs::read_dir(from) else { return 0 };
    let mut n = 0;
    for e in rd.flatten() {
        let p = e.path();
        if p.extension().and_then(|x| x.to_str()) == Some(ext) {
            if let Ok(b) = fs::read(&p) {
                put(to, &p.file_name().unwrap().to_string_lossy(), &b);
                n += 1;
            }
        }
    }
    n
}

fn encode(img: &image::DynamicImage, fmt: image::ImageFormat) -> Vec<u8> {
    let mut buf = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut buf), fmt).expect("encode seed image");
    buf
}

/// Largest mesh of `SHARED_DIR/data/meshes` copied into the corpus.
const MAX_SHARED_MESH_BYTES: u64 = 200 * 1024;

/// The first byte of a `mesh` input picks the format (fuzz/fuzz_targets/mesh.rs).
fn mesh_format_byte(ext: &str) -> Option<u8> {
    match ext {
        "obj" => Some(0),
        "stl" => Some(1),
        "ply" => Some(2),
        _ => None,
    }
}

fn with_format(ext: &str, file: &[u8]) -> Vec<u8> {
    let mut b = vec![mesh_format_byte(ext).expect("a mesh format")];
    b.extend_from_slice(file);
    b
}

/// Unit tetrahedron and unit cube (outward), as vertices and faces (the cube's as quads).
fn tetrahedron() -> (Vec<[f32; 3]>, Vec<Vec<u32>>) {
    (
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        vec![vec![0, 2, 1], vec![0, 1, 3], vec![0, 3, 2], vec![1, 2, 3]],
    )
}
fn cube() -> (Vec<[f32; 3]>, Vec<Vec<u32>>) {
    let v = (0..8).map(|i| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32]).collect();
    let f = vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ];
    (v, f)
}
fn triangles(faces: &[Vec<u32>]) -> Vec<[u32; 3]> {
    faces.iter().flat_map(|f| (1..f.len() - 1).map(move |k| [f[0], f[k], f[k + 1]])).collect()
}

fn obj_text(v: &[[f32; 3]], f: &[Vec<u32>], extras: bool) -> Vec<u8> {
    let mut s = String::new();
    if extras {
        s += "# with texture coordinates and normals\nmtllib box.mtl\no box\nusemtl grey\nvt 0 0\nvt 1 0\nvn 0 0 1\n";
    }
    for p in v {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for (k, face) in f.iter().enumerate() {
        s += "f";
        for &i in face {
            s += &if extras { format!(" {}/{}/1", i + 1, k % 2 + 1) } else { format!(" {}", i + 1) };
        }
        s += "\n";
    }
    s.into_bytes()
}

fn stl_ascii(v: &[[f32; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let mut s = String::from("solid seed\n");
    for t in triangles(f) {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for i in t {
            let p = v[i as usize];
            s += &format!("      vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        s += "    endloop\n  endfacet\n";
    }
    s += "endsolid seed\n";
    s.into_bytes()
}

fn stl_binary(v: &[[f32; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let tris = triangles(f);
    let mut b = vec![b' '; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend([0u8; 12]);
        for i in t {
            for c in v[i as usize] {
                b.extend(c.to_le_bytes());
            }
        }
        b.extend([0u8; 2]);
    }
    b
}

/// PLY with float vertices and `uchar int` index lists; `format` is "ascii",
/// "binary_little_endian" or "binary_big_endian".
fn ply(v: &[[f32; 3]], f: &[Vec<u32>], format: &str) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat {format} 1.0\ncomment seed\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        v.len(),
        f.len()
    )
    .into_bytes();
    let big = format == "binary_big_endian";
    let f32b = |x: f32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
    let i32b = |x: i32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
    for p in v {
        if format == "ascii" {
            b.extend(format!("{} {} {}\n", p[0], p[1], p[2]).bytes());
        } else {
            p.iter().for_each(|&c| b.extend(f32b(c)));
        }
    }
    for face in f {
        if format == "ascii" {
            let idx: Vec<String> = face.iter().map(|i| i.to_string()).collect();
            b.extend(format!("{} {}\n", face.len(), idx.join(" ")).bytes());
        } else {
            b.push(face.len() as u8);
            face.iter().for_each(|&i| b.extend(i32b(i as i32)));
        }
    }
    b
}

fn mesh_seeds(dir: &Path) {
    let (tv, tf) = tetrahedron();
    let (cv, cf) = cube();
    put(dir, "tetra.obj", &with_format("obj", &obj_text(&tv, &tf, false)));
    put(dir, "cube.obj", &with_format("obj", &obj_text(&cv, &cf, false)));
    put(dir, "cube-vt-vn.obj", &with_format("obj", &obj_text(&cv, &cf, true)));
    put(dir, "tetra-ascii.stl", &with_format("stl", &stl_ascii(&tv, &tf)));
    put(dir, "cube-ascii.stl", &with_format("stl", &stl_ascii(&cv, &cf)));
    put(dir, "tetra-binary.stl", &with_format("stl", &stl_binary(&tv, &tf)));
    put(dir, "cube-binary.stl", &with_format("stl", &stl_binary(&cv, &cf)));
    for (name, format) in [("ascii", "ascii"), ("le", "binary_little_endian"), ("be", "binary_big_endian")] {
        put(dir, &format!("tetra-{name}.ply"), &with_format("ply", &ply(&tv, &tf, format)));
        put(dir, &format!("cube-{name}.ply"), &with_format("ply", &ply(&cv, &cf, format)));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let corpus = PathBuf::from(args.get(1).map(String::as_str).unwrap_or("fuzz/corpus"));
    let shared = args.get(2).map(PathBuf::from);

    let scen = corpus.join("scenario");
    put(&scen, "box.toml", b"dimension = 2\nseed = 1\n[domain]\ntype = \"box\"\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n[radii]\ntype = \"uniform\"\nmin = 0.1\nmax = 0.3\n[method]\nalgorithm = \"advancing-front\"\nvariant = \"AFMeshOLSIS\"\nols_trigger = { porosity = 0.222, sides = 5 }\n[output]\nformats = [\"csv\", \"vtk\"]\n");
    put(&scen, "poly.toml", b"[domain]\ntype = \"polygon\"\nrings = [[[0,0],[4,0],[4,4],[0,4]],[[1,1],[2,1],[2,2]]]\nscale = 2.0\nseed_position = [0.5, 0.5]\n[radii]\ntype = \"sieve\"\ndiameters = [0.1, 0.2, 0.4]\npassing = [0, 40, 100]\n[method]\nalgorithm = \"xprotosphere\"\noddf = { min = 0.04, max = 0.2 }\n");
    put(&scen, "image.toml", b"[domain]\ntype = \"image\"\nfile = \"a.raw\"\nwidth = 4\nheight = 4\ndtype = \"u16\"\nthreshold = 128\n[radii]\ntype = \"histogram\"\nedges = [0.1, 0.2, 0.3]\nweights = [1, 2]\nbasis = \"volume\"\n");

    let gj = corpus.join("geojson");
    put(
        &gj,
        "poly.geojson",
        br#"{"type":"Polygon","coordinates":[[[0,0],[10,0],[10,10],[0,10],[0,0]],[[2,2],[2,4],[4,4],[4,2],[2,2]]]}"#,
    );
    put(&gj, "fc.geojson", br#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"MultiPolygon","coordinates":[[[[0,0],[1,0],[1,1],[0,0]]],[[[5,5],[6,5],[6,6,1],[5,5]]]]}},{"type":"Feature","geometry":null},{"type":"Feature","geometry":{"type":"GeometryCollection","geometries":[{"type":"Point","coordinates":[0,0]}]}}]}"#);

    let wkt = corpus.join("wkt");
    put(&wkt, "poly.wkt", b"POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 2 4, 4 4, 4 2, 2 2))");
    put(&wkt, "multi.wkt", b"MULTIPOLYGON (((0 0, 1 0, 1 1, 0 0)), ((5 5, 6 5, 6 6, 5 5)))");
    put(
        &wkt,
        "gc.wkt",
        b"GEOMETRYCOLLECTION (POINT (1 1), POLYGON Z ((0 0 1, 1 0 1, 1 1 1, 0 0 1)), LINESTRING EMPTY)",
    );

    let svg = corpus.join("svg");
    put(&svg, "path.svg", br#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path d="M0 0 H10 V10 H0 Z M1 1 h2 v2 h-2 z"/></svg>"#);
    put(&svg, "shapes.svg", br#"<svg xmlns="http://www.w3.org/2000/svg" height="100"><defs><rect width="9" height="9"/></defs><g transform="translate(100 0) rotate(30) scale(2)"><rect x="0" y="0" width="4" height="5"/></g><polygon points="0,0 3,0 3,3"/><polyline points="5,5 8,5 8,8"/><circle cx="50" cy="50" r="10"/><ellipse cx="20" cy="70" rx="5" ry="3"/><path d="M 10 80 Q 52.5 10 95 80 T 180 80 C 10 10 40 10 50 60 A 30 50 0 0 1 162.55 162.45 s 10 10 20 0 z"/></svg>"#);

    let img = corpus.join("image");
    let raw = corpus.join("raw");
    let g = image::GrayImage::from_fn(12, 9, |x, y| {
        image::Luma([if (x / 3 + y / 2) % 2 == 0 { 255 } else { (x * 20) as u8 }])
    });
    let dynimg = image::DynamicImage::ImageLuma8(g.clone());
    put(&img, "grey.png", &encode(&dynimg, image::ImageFormat::Png));
    put(&img, "grey.tif", &encode(&dynimg, image::ImageFormat::Tiff));
    put(&img, "rgb.png", &encode(&image::DynamicImage::ImageRgb8(dynimg.to_rgb8()), image::ImageFormat::Png));
    put(&img, "grey16.png", &encode(&image::DynamicImage::ImageLuma16(dynimg.to_luma16()), image::ImageFormat::Png));
    // raw: 4 header bytes (width - 1, height - 1, dtype, rule) then samples.
    let mut r = vec![11u8, 8, 0, 0];
    r.extend(g.as_raw());
    put(&raw, "u8.raw", &r);
    let mut r = vec![3u8, 2, 2, 2];
    for k in 0..12 {
        r.extend((k as f32 * 21.5).to_le_bytes());
    }
    put(&raw, "f32.raw", &r);

    let mesh = corpus.join("mesh");
    mesh_seeds(&mesh);

    if let Some(shared) = shared.filter(|s| s.is_dir()) {
        let n = copy_matching(&shared.join("scenarios"), "toml", &scen);
        let mut meshes = 0;
        if let Ok(rd) = fs::read_dir(shared.join("data/meshes")) {
            for e in rd.flatten() {
                let p = e.path();
                let ext = p.extension().map(|x| x.to_string_lossy().to_lowercase()).unwrap_or_default();
                let small = e.metadata().is_ok_and(|m| m.len() <= MAX_SHARED_MESH_BYTES);
                if mesh_format_byte(&ext).is_none() || !small {
                    continue;
                }
                if let Ok(b) = fs::read(&p) {
                    put(&mesh, &p.file_name().unwrap().to_string_lossy(), &with_format(&ext, &b));
                    meshes += 1;
                }
            }
        }
        let m = copy_matching(&shared.join("data/shapes/kiri2d_alpha_shapes"), "geojson", &gj);
        let mut tiles = 0;
        if let Ok(rd) = fs::read_dir(shared.join("data/images")) {
            for e in rd.flatten() {
                let p = e.path();
                if p.extension().and_then(|x| x.to_str()) != Some("png") {
                    continue;
                }
                let Ok(full) = image::open(&p) else { continue };
                let full = full.to_luma8();
                for (k, (x, y)) in [(0, 0), (100, 150), (300, 320)].into_iter().enumerate() {
                    if x + 48 > full.width() || y + 48 > full.height() {
                        continue;
                    }
                    let tile = image::imageops::crop_imm(&full, x, y, 48, 48).to_image();
                    let stem = p.file_stem().unwrap().to_string_lossy().to_string();
                    put(
                        &img,
                        &format!("{stem}-{k}.png"),
                        &encode(&image::DynamicImage::ImageLuma8(tile.clone()), image::ImageFormat::Png),
                    );
                    let mut r = vec![47u8, 47, 0, 0];
                    r.extend(tile.as_raw());
                    put(&raw, &format!("{stem}-{k}.raw"), &r);
                    tiles += 1;
                }
            }
        }
        eprintln!("seeds: {n} shared scenarios, {m} GeoJSON silhouettes, {tiles} image tiles, {meshes} meshes");
    } else {
        eprintln!("seeds: no shared folder; generated seeds only");
    }
}
