//! `load_outline` end to end: files written to a temporary folder, the errors a user sees,
//! and the shared data (skipped when ../shared is absent).

use super::*;
use crate::scenario::{RawDtype, RawLayout};
use std::path::PathBuf;

fn write(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn polygon_file(path: PathBuf) -> DomainSpec {
    DomainSpec::Polygon { source: PolygonSource::File(path), scale: 1.0 }
}

fn err_text(r: Result<Outline, GrainpackError>) -> (String, bool) {
    let e = r.unwrap_err();
    (e.to_string(), e.is_input_error())
}

fn png(dir: &tempfile::TempDir, name: &str, rows: &[&str]) -> PathBuf {
    let (w, h) = (rows[0].len() as u32, rows.len() as u32);
    let img = ::image::GrayImage::from_fn(w, h, |x, y| {
        ::image::Luma([if rows[y as usize].as_bytes()[x as usize] == b'#' { 255 } else { 0 }])
    });
    let p = dir.path().join(name);
    img.save(&p).unwrap();
    p
}

#[test]
fn inline_rings_are_scaled_and_checked() {
    let sq = |o: f64, s: f64| vec![[o, o], [o + s, o], [o + s, o + s], [o, o + s]];
    let spec = DomainSpec::Polygon { source: PolygonSource::Rings(vec![sq(0.0, 10.0), sq(2.0, 2.0)]), scale: 0.5 };
    let o = load_outline(&spec, Path::new("s.toml")).unwrap();
    assert!((o.area() - 24.0).abs() < 1e-12);
    let spec = DomainSpec::Polygon { source: PolygonSource::Rings(vec![sq(0.0, 10.0), sq(20.0, 2.0)]), scale: 1.0 };
    let (m, input) = err_text(load_outline(&spec, Path::new("s.toml")));
    assert!(input);
    assert!(m.starts_with("s.toml: domain.rings[1]: ") && m.contains("outside the outer ring"), "{m}");
    let bow = vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 3.0]];
    let spec = DomainSpec::Polygon { source: PolygonSource::Rings(vec![bow]), scale: 1.0 };
    let (m, _) = err_text(load_outline(&spec, Path::new("s.toml")));
    assert!(m.contains("domain.rings[0]") && m.contains("crosses"), "{m}");
}

#[test]
fn each_polygon_format_loads() {
    let dir = tempfile::tempdir().unwrap();
    let files = [
        write(&dir, "a.geojson", br#"{"type":"Polygon","coordinates":[[[0,0],[4,0],[4,4],[0,4],[0,0]]]}"#),
        write(&dir, "a.wkt", b"POLYGON ((0 0, 4 0, 4 4, 0 4, 0 0))"),
        write(&dir, "a.svg", br#"<svg viewBox="0 0 4 4"><rect width="4" height="4"/></svg>"#),
        write(&dir, "a.xy", b"5\n0 0\n0 4\n4 4\n4 0\n0 0\n"),
    ];
    for f in files {
        let spec = DomainSpec::Polygon { source: PolygonSource::File(f.clone()), scale: 2.0 };
        let o = load_outline(&spec, Path::new("s.toml")).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!((o.area() - 64.0).abs() < 1e-12, "{}", f.display());
        assert!(o.parts[0].outer.len() == 4);
    }
}

#[test]
fn polygon_file_errors_name_scenario_key_file_and_place() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[u8], &str); 6] = [
        ("t.geojson", b"{\"type\": \"Polygon\", \"coordinates\": [[[0,0],[1,0]", "line 1"),
        ("g.geojson", b"\x00\xff\xfe", "not UTF-8"),
        (
            "h.geojson",
            br#"{"type":"Polygon","coordinates":[[[0,0],[4,0],[4,4],[0,4]],[[5,5],[6,5],[6,6]]]}"#,
            "outside the outer ring",
        ),
        ("s.wkt", b"POLYGON ((0 0, 2 2, 2 0, 0 3, 0 0))", "crosses"),
        ("e.svg", b"<svg><path d='M0 0 L 1 0'/></svg>", "degenerate"),
        ("z.wkt", b"POLYGON ((0 0, 1 1, 2 2, 0 0))", "zero area"),
    ];
    for (name, bytes, want) in cases {
        let f = write(&dir, name, bytes);
        let (m, input) = err_text(load_outline(&polygon_file(f.clone()), Path::new("case.toml")));
        assert!(input, "{m}");
        assert!(m.starts_with("case.toml: domain.file: ") && m.contains(&f.display().to_string()), "{m}");
        assert!(m.contains(want), "{name}: {m}");
    }
}

#[test]
fn images_load_with_their_solid_rule() {
    let dir = tempfile::tempdir().unwrap();
    let f = png(&dir, "a.png", &["....", ".##.", ".##.", "...."]);
    let spec = |solid| DomainSpec::Image { file: f.clone(), solid, pixel_size: 0.5, raw: None };
    let o = load_outline(&spec(Solid::White), Path::new("s.toml")).unwrap();
    assert_eq!(o.parts.len(), 1);
    assert!((o.area() - (4.0 - 0.5) * 0.25).abs() < 1e-12);
    // Black: the pore frame around the block is one part with the block as its hole.
    let o = load_outline(&spec(Solid::Black), Path::new("s.toml")).unwrap();
    assert_eq!((o.parts.len(), o.parts[0].holes.len()), (1, 1));
    // TIFF of the same pixels.
    let img = ::image::open(&f).unwrap();
    let t = dir.path().join("a.tif");
    img.save(&t).unwrap();
    let spec = |t: f64| DomainSpec::Image {
        file: dir.path().join("a.tif"),
        solid: Solid::Threshold(t),
        pixel_size: 1.0,
        raw: None,
    };
    assert!((load_outline(&spec(128.0), Path::new("s.toml")).unwrap().area() - 3.5).abs() < 1e-12);
    // A higher threshold moves the crossings towards the solid centres: t = 55.5 / 255 of
    // a pixel out from them, a square of side 1 + 2t less four corner triangles.
    let t = 55.5 / 255.0;
    let want = (1.0 + 2.0 * t) * (1.0 + 2.0 * t) - 2.0 * t * t;
    assert!((load_outline(&spec(200.0), Path::new("s.toml")).unwrap().area() - want).abs() < 1e-6);
    // Raw u16 of the same pixels.
    let bytes: Vec<u8> = img.to_luma8().pixels().flat_map(|p| (p.0[0] as u16 * 257).to_le_bytes()).collect();
    let r = write(&dir, "a.raw", &bytes);
    let layout = RawLayout { width: 4, height: 4, dtype: RawDtype::U16 };
    let spec = DomainSpec::Image { file: r, solid: Solid::White, pixel_size: 1.0, raw: Some(layout) };
    assert!((load_outline(&spec, Path::new("s.toml")).unwrap().area() - 3.5).abs() < 1e-12);
}

#[test]
fn image_refusals() {
    let dir = tempfile::tempdir().unwrap();
    let black = png(&dir, "black.png", &["...", "..."]);
    let spec = DomainSpec::Image { file: black.clone(), solid: Solid::White, pixel_size: 1.0, raw: None };
    let (m, input) = err_text(load_outline(&spec, Path::new("s.toml")));
    assert!(input);
    assert!(
        m.starts_with("s.toml: domain.solid: ") && m.contains("no pixel is solid") && m.contains("values from 0 to 0"),
        "{m}"
    );
    let spec = DomainSpec::Image { file: black, solid: Solid::Threshold(1.0), pixel_size: 1.0, raw: None };
    assert!(err_text(load_outline(&spec, Path::new("s.toml"))).0.contains("domain.threshold"));
    let bytes = std::fs::read(png(&dir, "ok.png", &["#.", ".#"])).unwrap();
    for (name, data) in
        [("trunc.png", &bytes[..bytes.len() / 2]), ("garbage.png", b"hello world".as_slice()), ("empty.tif", b"")]
    {
        let f = write(&dir, name, data);
        let spec = DomainSpec::Image { file: f, solid: Solid::White, pixel_size: 1.0, raw: None };
        let (m, input) = err_text(load_outline(&spec, Path::new("s.toml")));
        assert!(input && m.contains("domain.file") && m.contains(name) && m.contains("image"), "{m}");
    }
    let f = write(&dir, "short.raw", &[0, 1, 2]);
    let layout = RawLayout { width: 2, height: 2, dtype: RawDtype::U8 };
    let spec = DomainSpec::Image { file: f, solid: Solid::White, pixel_size: 1.0, raw: Some(layout) };
    assert!(err_text(load_outline(&spec, Path::new("s.toml"))).0.contains("3 bytes"));
}

fn shared() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("skipped: ../shared/data is absent");
        None
    }
}

#[test]
fn shared_silhouettes_load_with_their_listed_areas() {
    let Some(data) = shared() else { return };
    // Areas from shapes/SOURCES.md (4 decimals).
    let areas = [
        ("armadillo", 0.4064),
        ("bunny", 0.6031),
        ("cow", 0.2861),
        ("homer", 0.2525),
        ("horse", 0.2938),
        ("spot", 0.3617),
        ("xyzrgb_dragon", 0.1986),
    ];
    for (name, area) in areas {
        for ext in ["geojson", "xy"] {
            let f = data.join(format!("shapes/kiri2d_alpha_shapes/{name}.{ext}"));
            let o = load_outline(&polygon_file(f), Path::new("shapes.toml")).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(o.parts.len(), 1);
            assert!((o.area() - area).abs() < 6e-5, "{name}.{ext}: {} vs {area}", o.area());
        }
    }
}

#[test]
fn berea_slice_contours() {
    let Some(data) = shared() else { return };
    let file = data.join("images/berea_400x400_xy_z200.png");
    let spec = DomainSpec::Image { file: file.clone(), solid: Solid::White, pixel_size: 1.0, raw: None };
    let o = load_outline(&spec, Path::new("af-berea-slice.toml")).unwrap();
    let grey = image::read(&file).unwrap();
    let solid_px = grey.samples.iter().filter(|&&v| v >= 128.0).count();
    let holes: usize = o.parts.iter().map(|p| p.holes.len()).sum();
    let segs: usize = o.parts.iter().flat_map(|p| p.rings()).map(Vec::len).sum();
    eprintln!(
        "berea z200: {} parts, {holes} holes, {segs} segments, contour area {} vs {solid_px} solid pixels ({:+.3}%)",
        o.parts.len(),
        o.area(),
        100.0 * (o.area() / solid_px as f64 - 1.0)
    );
    let field = grey.solid_field(Solid::White).unwrap();
    assert_eq!(o.parts.len() as u32, contour::label_components(&field, contour::DEFAULT_CONNECTIVITY).1);
    // Corners cut by marching squares: within a few percent of the pixel count.
    assert!((o.area() / solid_px as f64 - 1.0).abs() < 0.03);
}
