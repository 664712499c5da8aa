//! The `[domain]` table: the container.

use super::domain_volume::{parse_volume, VolumeSpec};
use super::error::Problems;
use super::reader::{as_f64_array, describe, unknown_name, Section};
use std::path::{Path, PathBuf};
use toml::Value;

/// The container as a scenario describes it, with files resolved and checked to exist.
#[derive(Debug, Clone, PartialEq)]
pub enum DomainSpec {
    /// An axis-aligned box; `min` and `max` have `dimension` coordinates each.
    Box { min: Vec<f64>, max: Vec<f64> },
    /// A periodic cell `[min, max)` (2D or 3D): no walls, particles touch across opposite
    /// faces (minimum image), every centre written inside the cell.
    Periodic { min: Vec<f64>, max: Vec<f64> },
    /// A disk (2D).
    Circle { center: [f64; 2], radius: f64 },
    /// A ball (3D).
    Sphere { center: [f64; 3], radius: f64 },
    /// A cylinder with its axis along z; `center` is the centre of its base (3D).
    Cylinder { center: [f64; 3], radius: f64, height: f64 },
    /// A polygon with holes (2D), scaled by `scale` about the origin.
    Polygon { source: PolygonSource, scale: f64 },
    /// The solid phase of an image (2D): every connected component is packed.
    Image { file: PathBuf, solid: Solid, pixel_size: f64, raw: Option<RawLayout> },
    /// The solid phase of a 3D image (3D): every connected component is packed.
    Volume(VolumeSpec),
    /// The inside of a triangle mesh (3D). `fit` scales the mesh uniformly about its origin
    /// so that the longest side of its bounding box equals `fit`; `scale` multiplies
    /// coordinates; at most one of them is set. `allow_open` and `allow_self_intersection`
    /// as the scenario sets them (`None`: not set): `false` refuses meshes with holes or
    /// whose parts overlap, `true` packs them as documented; unset packs them (holes closed
    /// by the winding number, the union of the parts) with the defects named.
    Mesh {
        file: PathBuf,
        fit: Option<f64>,
        scale: Option<f64>,
        allow_open: Option<bool>,
        allow_self_intersection: Option<bool>,
    },
}

/// Where a polygon's outline comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum PolygonSource {
    /// Rings given inline: the first is the outer boundary, the others are holes.
    Rings(Vec<Vec<[f64; 2]>>),
    /// A `.geojson`/`.json`, `.wkt` or `.svg` file (path resolved against the scenario's folder).
    File(PathBuf),
}

/// Which pixels of an image are solid (packed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solid {
    /// Dark pixels are solid.
    Black,
    /// Light pixels are solid.
    White,
    /// Pixels whose value is at least the threshold are solid.
    Threshold(f64),
}

/// The layout of a headerless `.raw` image (one slice, row-major, first row at the top,
/// little-endian samples).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawLayout {
    pub width: u32,
    pub height: u32,
    pub dtype: RawDtype,
}

/// The sample type of a `.raw` image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RawDtype {
    /// Unsigned 8-bit (`"u8"` or `"uint8"`).
    U8,
    /// Unsigned 16-bit, little-endian (`"u16"` or `"uint16"`).
    U16,
    /// 32-bit float, little-endian (`"f32"` or `"float32"`).
    F32,
}

impl RawDtype {
    /// Bytes per sample.
    pub fn size(self) -> usize {
        match self {
            RawDtype::U8 => 1,
            RawDtype::U16 => 2,
            RawDtype::F32 => 4,
        }
    }
    /// The canonical name.
    pub fn name(self) -> &'static str {
        match self {
            RawDtype::U8 => "u8",
            RawDtype::U16 => "u16",
            RawDtype::F32 => "f32",
        }
    }
    pub(crate) fn from_name(s: &str) -> Option<RawDtype> {
        Some(match s {
            "u8" | "uint8" => RawDtype::U8,
            "u16" | "uint16" => RawDtype::U16,
            "f32" | "float32" => RawDtype::F32,
            _ => return None,
        })
    }
}

/// The domain type names a scenario may use.
pub const DOMAIN_TYPES: [&str; 9] =
    ["box", "circle", "sphere", "cylinder", "polygon", "image", "volume", "mesh", "periodic"];

impl DomainSpec {
    /// The `type` name in a scenario.
    pub fn type_name(&self) -> &'static str {
        match self {
            DomainSpec::Box { .. } => "box",
            DomainSpec::Periodic { .. } => "periodic",
            DomainSpec::Circle { .. } => "circle",
            DomainSpec::Sphere { .. } => "sphere",
            DomainSpec::Cylinder { .. } => "cylinder",
            DomainSpec::Polygon { .. } => "polygon",
            DomainSpec::Image { .. } => "image",
            DomainSpec::Volume(_) => "volume",
            DomainSpec::Mesh { .. } => "mesh",
        }
    }

    /// 2 or 3.
    pub fn dimension(&self) -> u8 {
        match self {
            DomainSpec::Box { min, .. } | DomainSpec::Periodic { min, .. } => min.len() as u8,
            DomainSpec::Circle { .. } | DomainSpec::Polygon { .. } | DomainSpec::Image { .. } => 2,
            DomainSpec::Sphere { .. }
            | DomainSpec::Cylinder { .. }
            | DomainSpec::Mesh { .. }
            | DomainSpec::Volume(_) => 3,
        }
    }
}

/// What the domain parser needs to know about the rest of the scenario.
pub(crate) struct DomainContext<'a> {
    pub dimension: u8,
    /// False when `dimension` itself is invalid: then nothing is compared with it.
    pub dimension_known: bool,
    /// True when `dimension` was not written and defaulted to 2.
    pub dimension_defaulted: bool,
    pub base_dir: &'a Path,
}

impl DomainContext<'_> {
    fn dim_words(&self) -> String {
        if self.dimension_defaulted {
            format!("dimension is {} (the default; set dimension = 3 for spheres)", self.dimension)
        } else {
            format!("dimension = {}", self.dimension)
        }
    }
}

/// Reads `[domain]`: the container and the optional `seed_position`.
pub(crate) fn parse(
    mut s: Section<'_>,
    cx: &DomainContext<'_>,
    p: &mut Problems,
) -> (Option<DomainSpec>, Option<Vec<f64>>) {
    let ty = s.req_str(p, "type", &format!("one of {}", DOMAIN_TYPES.join(" | ")));
    let seed_position = parse_seed_position(&mut s, cx, p);
    let spec = match ty {
        None => None,
        Some(t) if !DOMAIN_TYPES.contains(&t) => {
            p.push(s.key("type"), unknown_name("domain type", t, &DOMAIN_TYPES));
            None
        }
        Some(t) => {
            let native = match t {
                "box" | "periodic" => None,
                "circle" | "polygon" | "image" => Some(2),
                _ => Some(3),
            };
            if let Some(d) = native {
                if cx.dimension_known && d != cx.dimension {
                    p.push(s.key("type"), format!("a {t} domain is {d}D, but {}", cx.dim_words()));
                }
            }
            match t {
                "box" => parse_box(&mut s, cx, p),
                "periodic" => parse_box(&mut s, cx, p).map(|b| match b {
                    DomainSpec::Box { min, max } => DomainSpec::Periodic { min, max },
                    other => other,
                }),
                "circle" => parse_round::<2>(&mut s, p).map(|(center, radius)| DomainSpec::Circle { center, radius }),
                "sphere" => parse_round::<3>(&mut s, p).map(|(center, radius)| DomainSpec::Sphere { center, radius }),
                "cylinder" => parse_cylinder(&mut s, p),
                "polygon" => parse_polygon(&mut s, cx, p),
                "image" => parse_image(&mut s, cx, p),
                "mesh" => parse_mesh(&mut s, cx, p),
                "volume" => parse_volume(&mut s, cx.base_dir, p).map(DomainSpec::Volume),
                _ => unreachable!("checked against DOMAIN_TYPES"),
            }
        }
    };
    if let (Some(spec), Some(sp)) = (&spec, &seed_position) {
        if sp.len() == spec.dimension() as usize && !seed_inside(spec, sp) {
            p.push(s.key("seed_position"), format!("{sp:?} lies outside the {} domain", spec.type_name()));
        }
    }
    s.finish(p);
    (spec, seed_position)
}

fn parse_seed_position(s: &mut Section<'_>, cx: &DomainContext<'_>, p: &mut Problems) -> Option<Vec<f64>> {
    let sp = s.f64_array(p, "seed_position")?;
    if !cx.dimension_known {
        return None;
    }
    if sp.len() != cx.dimension as usize {
        p.push(
            s.key("seed_position"),
            format!("has {} coordinates, but {}; give one per axis", sp.len(), cx.dim_words()),
        );
        return None;
    }
    Some(sp)
}

fn parse_box(s: &mut Section<'_>, cx: &DomainContext<'_>, p: &mut Problems) -> Option<DomainSpec> {
    let min = s.req_f64_array(p, "min");
    let max = s.req_f64_array(p, "max");
    let mut ok = true;
    for (key, v) in [("min", &min), ("max", &max)] {
        if let Some(v) = v {
            if v.len() != 2 && v.len() != 3 {
                p.push(s.key(key), format!("a box corner has 2 (2D) or 3 (3D) coordinates, found {}", v.len()));
                ok = false;
            } else if cx.dimension_known && v.len() != cx.dimension as usize {
                p.push(s.key(key), format!("has {} coordinates, but {}", v.len(), cx.dim_words()));
                ok = false;
            }
        }
    }
    let (min, max) = (min?, max?);
    if !ok {
        return None;
    }
    if min.len() != max.len() {
        p.push(s.key("max"), format!("has {} coordinates but min has {}", max.len(), min.len()));
        return None;
    }
    const AXES: [&str; 3] = ["x", "y", "z"];
    for i in 0..min.len() {
        if min[i] >= max[i] {
            p.push(
                s.key("min"),
                format!("min must be below max on every axis; on {} min = {} >= max = {}", AXES[i], min[i], max[i]),
            );
            ok = false;
        }
    }
    ok.then_some(DomainSpec::Box { min, max })
}

fn fixed<const N: usize>(s: &mut Section<'_>, p: &mut Problems, key: &'static str) -> Option<[f64; N]> {
    let v = s.req_f64_array(p, key)?;
    match <[f64; N]>::try_from(v.as_slice()) {
        Ok(a) => Some(a),
        Err(_) => {
            p.push(s.key(key), format!("expected {N} numbers, found {}", v.len()));
            None
        }
    }
}

fn positive(s: &mut Section<'_>, p: &mut Problems, key: &'static str, required: bool) -> Option<f64> {
    let x = if required { s.req_f64(p, key) } else { s.f64(p, key) }?;
    if x <= 0.0 {
        p.push(s.key(key), format!("must be positive, found {x}"));
        return None;
    }
    Some(x)
}

fn parse_round<const N: usize>(s: &mut Section<'_>, p: &mut Problems) -> Option<([f64; N], f64)> {
    let center = fixed::<N>(s, p, "center");
    let radius = positive(s, p, "radius", true);
    Some((center?, radius?))
}

fn parse_cylinder(s: &mut Section<'_>, p: &mut Problems) -> Option<DomainSpec> {
    let center = fixed::<3>(s, p, "center");
    let radius = positive(s, p, "radius", true);
    let height = positive(s, p, "height", true);
    Some(DomainSpec::Cylinder { center: center?, radius: radius?, height: height? })
}

fn parse_polygon(s: &mut Section<'_>, cx: &DomainContext<'_>, p: &mut Problems) -> Option<DomainSpec> {
    let scale = positive(s, p, "scale", false);
    let has_rings = s.has("rings");
    let has_file = s.has("file");
    let source = match (has_rings, has_file) {
        (true, true) => {
            p.push(s.key("file"), "give either rings or file, not both");
            None
        }
        (false, false) => {
            p.push(s.key("rings"), "missing: a polygon needs rings = [[[x, y], ...], ...] or file = \"shape.geojson\"");
            None
        }
        (true, false) => parse_rings(s, p).map(PolygonSource::Rings),
        (false, true) => {
            let f = s.str(p, "file");
            f.and_then(|f| {
                check_file(p, &s.key("file"), cx.base_dir, f, "a polygon", &["geojson", "json", "wkt", "svg", "xy"])
            })
            .map(PolygonSource::File)
        }
    };
    Some(DomainSpec::Polygon { source: source?, scale: scale.unwrap_or(1.0) })
}

fn parse_rings(s: &mut Section<'_>, p: &mut Problems) -> Option<Vec<Vec<[f64; 2]>>> {
    let key = s.key("rings");
    let v = s.value("rings")?;
    let Value::Array(rings) = v else {
        p.push(key, format!("expected an array of rings [[[x, y], ...], ...], found {}", describe(v)));
        return None;
    };
    if rings.is_empty() {
        p.push(key, "needs at least the outer ring");
        return None;
    }
    let mut out = Vec::with_capacity(rings.len());
    let mut ok = true;
    for (i, ring) in rings.iter().enumerate() {
        let rkey = format!("{key}[{i}]");
        let Value::Array(points) = ring else {
            p.push(&rkey, format!("expected a ring [[x, y], ...], found {}", describe(ring)));
            ok = false;
            continue;
        };
        let mut pts = Vec::with_capacity(points.len());
        for (j, pt) in points.iter().enumerate() {
            let pkey = format!("{rkey}[{j}]");
            match as_f64_array(p, &pkey, pt) {
                Some(xy) if xy.len() == 2 => pts.push([xy[0], xy[1]]),
                Some(xy) => {
                    p.push(&pkey, format!("a point has 2 coordinates [x, y], found {}", xy.len()));
                    ok = false;
                }
                None => ok = false,
            }
        }
        if pts.len() == points.len() {
            let dv: Vec<_> = pts.iter().map(|q| grainpack_core::DVec2::new(q[0], q[1])).collect();
            let what = if i == 0 { "the outer ring" } else { "a hole" };
            if pts.len() < 3 {
                p.push(&rkey, format!("{what} needs at least 3 points, found {}", pts.len()));
                ok = false;
            } else if grainpack_core::geometry::signed_area(&dv) == 0.0 {
                p.push(&rkey, format!("{what} has zero area (its points are collinear)"));
                ok = false;
            }
        }
        out.push(pts);
    }
    ok.then_some(out)
}

fn parse_image(s: &mut Section<'_>, cx: &DomainContext<'_>, p: &mut Problems) -> Option<DomainSpec> {
    let pixel_size = positive(s, p, "pixel_size", false);
    let file_str = s.req_str(p, "file", "\"slice.png\" (.png, .tif, .tiff or .raw)");
    let file = file_str
        .and_then(|f| check_file(p, &s.key("file"), cx.base_dir, f, "an image", &["png", "tif", "tiff", "raw"]));
    let is_raw = file_str.is_some_and(|f| extension(f).as_deref() == Some("raw"));

    let solid = parse_solid(s, p);

    let width = s.int(p, "width", 1, u32::MAX as i64);
    let height = s.int(p, "height", 1, u32::MAX as i64);
    let dtype_key = s.key("dtype");
    let dtype = s.str(p, "dtype");
    let raw = if is_raw {
        let mut ok = true;
        for (k, v) in [("width", width.is_some()), ("height", height.is_some())] {
            if !v && !s.has(k) {
                s.missing(p, k, "an integer (pixels); a .raw file has no header");
                ok = false;
            }
        }
        let dtype = match dtype {
            None => {
                if !s.has("dtype") {
                    s.missing(p, "dtype", "\"u8\" | \"u16\" | \"f32\"");
                }
                None
            }
            Some(d) => {
                let r = RawDtype::from_name(d);
                if r.is_none() {
                    p.push(
                        &dtype_key,
                        unknown_name("raw sample type", d, &["u8", "u16", "f32", "uint8", "uint16", "float32"]),
                    );
                }
                r
            }
        };
        match (width, height, dtype, ok) {
            (Some(w), Some(h), Some(d), true) => {
                let layout = RawLayout { width: w as u32, height: h as u32, dtype: d };
                if let Some(f) = &file {
                    check_raw_size(p, &s.key("file"), f, &layout);
                }
                Some(layout)
            }
            _ => None,
        }
    } else {
        for k in ["width", "height", "dtype"] {
            if s.table_has(k) && file_str.is_some() {
                p.push(s.key(k), "only a .raw image needs width, height and dtype; other formats carry their size");
            }
        }
        None
    };
    let raw_ok = !is_raw || raw.is_some();
    match (file, solid, raw_ok) {
        (Some(file), Some(solid), true) => {
            Some(DomainSpec::Image { file, solid, pixel_size: pixel_size.unwrap_or(1.0), raw })
        }
        _ => None,
    }
}

/// An image's solid phase: `solid = "black" | "white"` or `threshold = N`, one of them.
fn parse_solid(s: &mut Section<'_>, p: &mut Problems) -> Option<Solid> {
    const SOLID: [&str; 2] = ["black", "white"];
    let solid_key = s.key("solid");
    let solid_value = s.value("solid");
    let threshold = s.f64(p, "threshold");
    match (solid_value, s.has("threshold")) {
        (Some(_), true) => {
            p.push(&solid_key, "give either solid or threshold, not both");
            None
        }
        (None, false) => {
            p.push(
                &solid_key,
                "missing: say which pixels are solid: solid = \"black\" | \"white\", or threshold = 128",
            );
            None
        }
        (None, true) => threshold.map(Solid::Threshold),
        (Some(Value::String(v)), false) => match v.as_str() {
            "black" => Some(Solid::Black),
            "white" => Some(Solid::White),
            other => {
                p.push(&solid_key, unknown_name("solid phase", other, &SOLID));
                None
            }
        },
        (Some(v @ (Value::Integer(_) | Value::Float(_))), false) => {
            p.push(
                &solid_key,
                format!("expected \"black\" or \"white\", found {}; for a grey level write threshold = N", describe(v)),
            );
            None
        }
        (Some(v), false) => {
            p.push(&solid_key, format!("expected \"black\" or \"white\", found {}", describe(v)));
            None
        }
    }
}

fn check_raw_size(p: &mut Problems, key: &str, file: &Path, layout: &RawLayout) {
    if let Ok(meta) = std::fs::metadata(file) {
        let expected = layout.width as u64 * layout.height as u64 * layout.dtype.size() as u64;
        if meta.len() != expected {
            p.push(
                key,
                format!(
                    "the file has {} bytes, but width {} x height {} x {} bytes ({}) = {expected}",
                    meta.len(),
                    layout.width,
                    layout.height,
                    layout.dtype.size(),
                    layout.dtype.name()
                ),
            );
        }
    }
}

fn parse_mesh(s: &mut Section<'_>, cx: &DomainContext<'_>, p: &mut Problems) -> Option<DomainSpec> {
    let file = s
        .req_str(p, "file", "\"shape.obj\" (.obj, .stl or .ply)")
        .and_then(|f| check_file(p, &s.key("file"), cx.base_dir, f, "a mesh", &["obj", "stl", "ply"]));
    let fit = positive(s, p, "fit", false);
    let scale = positive(s, p, "scale", false);
    let allow_open = s.bool(p, "allow_open");
    let allow_self_intersection = s.bool(p, "allow_self_intersection");
    if s.table_has("fit") && s.table_has("scale") {
        p.push(s.key("scale"), "give either fit or scale, not both");
        return None;
    }
    let fit_ok = fit.is_some() || !s.table_has("fit");
    let scale_ok = scale.is_some() || !s.table_has("scale");
    if !(fit_ok && scale_ok) {
        return None;
    }
    Some(DomainSpec::Mesh { file: file?, fit, scale, allow_open, allow_self_intersection })
}

/// The lower-cased extension of a path given as text.
fn extension(f: &str) -> Option<String> {
    Path::new(f).extension().map(|e| e.to_string_lossy().to_lowercase())
}

/// Resolves `rel` against `base_dir` and checks that it names a readable file with one of
/// the `allowed` extensions.
pub(crate) fn check_file(
    p: &mut Problems,
    key: &str,
    base_dir: &Path,
    rel: &str,
    what: &str,
    allowed: &[&str],
) -> Option<PathBuf> {
    if rel.trim().is_empty() {
        p.push(key, "the file name is empty");
        return None;
    }
    let mut ok = true;
    match extension(rel) {
        Some(e) if allowed.contains(&e.as_str()) => {}
        e => {
            let found = e.map(|e| format!("`.{e}`")).unwrap_or_else(|| "no extension".to_string());
            let list: Vec<String> = allowed.iter().map(|a| format!(".{a}")).collect();
            p.push(key, format!("{what} file must be {}; `{rel}` has {found}", list.join(", ")));
            ok = false;
        }
    }
    let path = base_dir.join(rel);
    match std::fs::metadata(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            p.push(key, format!("file `{rel}` not found (looked for {})", path.display()));
            ok = false;
        }
        Err(e) => {
            p.push(key, format!("file `{rel}` cannot be read ({}): {e}", path.display()));
            ok = false;
        }
        Ok(m) if m.is_dir() => {
            p.push(key, format!("`{rel}` is a folder, not a file ({})", path.display()));
            ok = false;
        }
        Ok(_) => {
            if let Err(e) = std::fs::File::open(&path) {
                p.push(key, format!("file `{rel}` cannot be read ({}): {e}", path.display()));
                ok = false;
            }
        }
    }
    ok.then_some(path)
}

/// Whether `pt` lies in the domain, for the domains where that is cheap to tell; the
/// others (polygon files, images, meshes) are checked by the packer.
fn seed_inside(spec: &DomainSpec, pt: &[f64]) -> bool {
    match spec {
        DomainSpec::Box { min, max } | DomainSpec::Periodic { min, max } => {
            pt.iter().zip(min.iter().zip(max)).all(|(x, (lo, hi))| x >= lo && x <= hi)
        }
        DomainSpec::Circle { center, radius } => dist2(pt, center) <= radius * radius,
        DomainSpec::Sphere { center, radius } => dist2(pt, center) <= radius * radius,
        DomainSpec::Cylinder { center, radius, height } => {
            dist2(&pt[..2], &center[..2]) <= radius * radius && pt[2] >= center[2] && pt[2] <= center[2] + height
        }
        DomainSpec::Polygon { source: PolygonSource::Rings(rings), scale } => {
            let q = [pt[0] / scale, pt[1] / scale];
            rings.iter().filter(|r| crosses_odd(r, q)).count() % 2 == 1
        }
        _ => true,
    }
}

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Even-odd rule: whether a ray from `q` towards +x crosses the ring an odd number of times.
fn crosses_odd(ring: &[[f64; 2]], q: [f64; 2]) -> bool {
    let mut inside = false;
    let n = ring.len();
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        if (a[1] > q[1]) != (b[1] > q[1]) {
            let x = a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if q[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn even_odd_rule_respects_holes() {
        let outer = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let hole = vec![[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]];
        let spec = DomainSpec::Polygon { source: PolygonSource::Rings(vec![outer, hole]), scale: 1.0 };
        assert!(seed_inside(&spec, &[1.0, 1.0]));
        assert!(!seed_inside(&spec, &[5.0, 5.0]));
        assert!(!seed_inside(&spec, &[11.0, 5.0]));
    }

    #[test]
    fn cylinder_containment_uses_base_and_height() {
        let spec = DomainSpec::Cylinder { center: [0.0, 0.0, 1.0], radius: 1.0, height: 2.0 };
        assert!(seed_inside(&spec, &[0.5, 0.0, 2.9]));
        assert!(!seed_inside(&spec, &[0.5, 0.0, 0.5]));
        assert!(!seed_inside(&spec, &[0.9, 0.9, 2.0]));
    }
}
