//! Triangle meshes from OBJ (tobj), STL ascii or binary (stl_io) and PLY ascii or binary
//! (ply-rs). Polygons are fan-triangulated; every reader hands back a [`TriMesh`] with
//! welded vertices, then `fit` / `scale` are applied about the file's origin.

use grainpack_core::domain3::TriMesh;
use std::path::Path;

/// A mesh read from a file, before the closedness checks.
pub struct LoadedMesh {
    pub mesh: TriMesh,
    /// Vertices merged because they had the same coordinates.
    pub welded: usize,
}

/// Vertices and triangles as a parser hands them over, before welding.
type Soup = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// Messages longer than this (a parser quoting a whole line of a binary file) are cut.
const MAX_MESSAGE_CHARS: usize = 200;

/// Read `path` (by extension: .obj, .stl, .ply). Errors are one line naming the problem.
pub fn read_mesh(path: &Path) -> Result<LoadedMesh, String> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    check_format(&ext)?;
    let bytes = std::fs::read(path).map_err(|e| format!("cannot open: {e}"))?;
    parse_mesh(&bytes, &ext)
}

/// Parse the contents of a mesh file; `ext` is its extension without the dot (`obj`, `stl`
/// or `ply`, any case). The same checks and messages as [`read_mesh`].
pub fn parse_mesh(bytes: &[u8], ext: &str) -> Result<LoadedMesh, String> {
    let ext = ext.to_lowercase();
    check_format(&ext)?;
    let (verts, tris) = match ext.as_str() {
        "obj" => parse_obj(bytes)?,
        "stl" => parse_stl(bytes)?,
        _ => parse_ply(bytes)?,
    };
    if tris.is_empty() {
        return Err("the file holds no triangles".into());
    }
    let (mesh, welded) = TriMesh::new(verts, tris).map_err(|e| e.to_string())?;
    Ok(LoadedMesh { mesh, welded })
}

fn check_format(ext: &str) -> Result<(), String> {
    match ext {
        "obj" | "stl" | "ply" => Ok(()),
        other => Err(format!("unknown mesh format '.{other}' (allowed: .obj, .stl, .ply)")),
    }
}

/// A parser's message on one line (tabs and line breaks folded into spaces), cut to
/// [`MAX_MESSAGE_CHARS`].
fn one_line(msg: &str) -> String {
    let mut out = msg.split_whitespace().collect::<Vec<_>>().join(" ");
    if let Some((cut, _)) = out.char_indices().nth(MAX_MESSAGE_CHARS) {
        out.truncate(cut);
        out.push_str("...");
    }
    out
}

/// Vertex indices are `u32`.
fn vertex_base(n: usize) -> Result<u32, String> {
    u32::try_from(n).map_err(|_| format!("the mesh has more than {} vertices", u32::MAX))
}

/// Apply `fit` (longest side of the bounding box becomes `fit`) or `scale`, about the
/// origin of the file's coordinates.
pub fn apply_fit_scale(mesh: &mut TriMesh, fit: Option<f64>, scale: Option<f64>) -> Result<(), String> {
    if let Some(f) = fit {
        let (lo, hi) = mesh.bounds();
        let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        if ext.is_nan() || ext <= 0.0 {
            return Err("the mesh has no extent, it cannot be fitted".into());
        }
        mesh.scale(f / ext);
    } else if let Some(s) = scale {
        mesh.scale(s);
    }
    Ok(())
}

fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

/// The lines of an OBJ file without its texture coordinates (`vt`) and normals (`vn`),
/// which a container does not need: tobj then never looks up their indices (a face
/// corner's `v/vt/vn` indices are still parsed), so a file with broken texture data still
/// gives its geometry. Lines that are not UTF-8 are kept for tobj to refuse.
fn obj_geometry_lines(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(bytes.len());
    for line in bytes.split_inclusive(|&b| b == b'\n') {
        let first = std::str::from_utf8(line).ok().and_then(|l| l.split_whitespace().next());
        if !matches!(first, Some("vt" | "vn")) {
            out.extend_from_slice(line);
        }
    }
    out
}

fn parse_obj(bytes: &[u8]) -> Result<Soup, String> {
    let opts = tobj::LoadOptions { triangulate: false, single_index: false, ..Default::default() };
    let geometry = obj_geometry_lines(bytes);
    // materials are not used: `mtllib` lines are answered with none (no file is opened)
    let no_materials = |_: &Path| -> tobj::MTLLoadResult { Ok((Vec::new(), Default::default())) };
    let (models, _materials) = tobj::load_obj_buf(&mut std::io::Cursor::new(geometry), &opts, no_materials)
        .map_err(|e| format!("cannot read OBJ: {}", one_line(&e.to_string())))?;
    let mut verts = Vec::new();
    let mut tris = Vec::new();
    for m in models {
        let base = vertex_base(verts.len())?;
        let mesh = m.mesh;
        for p in mesh.positions.chunks_exact(3) {
            verts.push([p[0], p[1], p[2]]);
        }
        vertex_base(verts.len())?;
        // tobj's indices point into this model's positions, so `i + base` stays below the
        // vertex count checked just above
        let idx: Vec<u32> = mesh.indices.iter().map(|i| i + base).collect();
        if mesh.face_arities.is_empty() {
            for t in idx.chunks_exact(3) {
                tris.push([t[0], t[1], t[2]]);
            }
        } else {
            let mut at = 0usize;
            for &n in &mesh.face_arities {
                let n = n as usize;
                if at + n > idx.len() {
                    return Err("a face refers past the end of the index list".into());
                }
                fan(&idx[at..at + n], &mut tris);
                at += n;
            }
        }
    }
    Ok((verts, tris))
}

/// Size of a binary STL header (80 bytes of text, then the triangle count).
const STL_HEADER: usize = 84;
/// Size of one binary STL triangle record.
const STL_RECORD: usize = 50;

/// Whether stl_io reads `bytes` as ascii: its first line is text starting with "solid ".
fn stl_looks_ascii(bytes: &[u8]) -> bool {
    let end = bytes.iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| i + 1);
    std::str::from_utf8(&bytes[..end]).is_ok_and(|l| l.starts_with("solid "))
}

/// The triangle count of a binary STL, checked against the file's length (the header's
/// count is what a reader would allocate for).
fn stl_binary_count(bytes: &[u8]) -> Result<usize, String> {
    if bytes.len() < STL_HEADER {
        return Err(format!(
            "cannot read STL: a binary STL needs an {STL_HEADER}-byte header, the file has {} bytes",
            bytes.len()
        ));
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let room = (bytes.len() - STL_HEADER) / STL_RECORD;
    if count > room {
        return Err(format!(
            "cannot read STL: the binary header announces {count} triangles but the file has room for {room} \
             ({} bytes)",
            bytes.len()
        ));
    }
    Ok(count)
}

fn parse_stl(bytes: &[u8]) -> Result<Soup, String> {
    let m = if stl_looks_ascii(bytes) {
        match stl_io::read_stl(&mut std::io::Cursor::new(bytes)) {
            Ok(m) => m,
            // Some exporters begin binary files with "solid ": read such a file as binary
            // when its length is exactly what its triangle count says.
            Err(e) => match stl_binary_count(bytes) {
                Ok(n) if bytes.len() == STL_HEADER + n * STL_RECORD => {
                    let mut b = bytes.to_vec();
                    b[0] = b'S'; // stl_io then takes the binary path; the header text is ignored
                    stl_io::read_stl(&mut std::io::Cursor::new(b))
                        .map_err(|e| format!("cannot read STL: {}", one_line(&e.to_string())))?
                }
                _ => return Err(format!("cannot read STL: {}", one_line(&e.to_string()))),
            },
        }
    } else {
        stl_binary_count(bytes)?;
        stl_io::read_stl(&mut std::io::Cursor::new(bytes))
            .map_err(|e| format!("cannot read STL: {}", one_line(&e.to_string())))?
    };
    vertex_base(m.vertices.len())?;
    let verts = m.vertices.iter().map(|v| [v.0[0] as f64, v.0[1] as f64, v.0[2] as f64]).collect();
    // stl_io's indices are below the vertex count, checked above to fit in u32
    let tris = m.faces.iter().map(|t| [t.vertices[0] as u32, t.vertices[1] as u32, t.vertices[2] as u32]).collect();
    Ok((verts, tris))
}

/// Check a PLY header before ply-rs reads it: ply-rs unwraps its header numbers (a count
/// beyond `u64` panics) and reads as many elements as a count says, one at a time, even
/// past the end of the file (an element without properties takes no bytes). Every
/// property of an element takes at least a byte (binary) or a character (ascii), and an
/// element without properties is held to a byte too, so the counts must fit in the bytes
/// after `end_header`. Malformed lines are left for ply-rs to refuse.
fn check_ply_header(bytes: &[u8]) -> Result<(), String> {
    let mut at = 0usize;
    let mut need: u64 = 0;
    let mut element: Option<(u64, u64)> = None; // (count, properties) of the last element
    let finish = |element: Option<(u64, u64)>, need: u64| match element {
        Some((count, props)) => need.saturating_add(count.saturating_mul(props.max(1))),
        None => need,
    };
    while at < bytes.len() {
        let end = bytes[at..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| at + i + 1);
        let line = &bytes[at..end];
        at = end;
        if line.starts_with(b"format") || line.starts_with(b"element") {
            for run in line.split(|b| !b.is_ascii_digit()).filter(|r| !r.is_empty()) {
                // digits only, so this fails only when the number is too large
                if std::str::from_utf8(run).ok().and_then(|r| r.parse::<u64>().ok()).is_none() {
                    return Err(format!(
                        "cannot read PLY: the header line '{}' holds a number that does not fit in 64 bits",
                        one_line(&String::from_utf8_lossy(line))
                    ));
                }
            }
        }
        if line.starts_with(b"element") {
            need = finish(element.take(), need);
            let count = line.split(|b| b.is_ascii_whitespace()).filter(|t| !t.is_empty()).nth(2);
            let count = count.and_then(|c| std::str::from_utf8(c).ok()).and_then(|c| c.parse::<u64>().ok());
            element = count.map(|c| (c, 0));
        } else if line.starts_with(b"property") {
            if let Some((_, props)) = element.as_mut() {
                *props += 1;
            }
        } else if line.starts_with(b"end_header") {
            need = finish(element.take(), need);
            let left = (bytes.len() - at) as u64;
            if need > left {
                return Err(format!(
                    "cannot read PLY: the header announces elements that need at least {need} bytes, but {left} bytes follow it"
                ));
            }
            return Ok(());
        }
    }
    Ok(())
}

fn parse_ply(bytes: &[u8]) -> Result<Soup, String> {
    use ply_rs::parser::Parser;
    use ply_rs::ply::{DefaultElement, Property};
    check_ply_header(bytes)?;
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut std::io::Cursor::new(bytes))
        .map_err(|e| format!("cannot read PLY: {}", one_line(&e.to_string())))?;
    let scalar = |p: &Property| -> Option<f64> {
        Some(match p {
            Property::Float(x) => *x as f64,
            Property::Double(x) => *x,
            Property::Int(x) => *x as f64,
            Property::UInt(x) => *x as f64,
            Property::Short(x) => *x as f64,
            Property::UShort(x) => *x as f64,
            Property::Char(x) => *x as f64,
            Property::UChar(x) => *x as f64,
            _ => return None,
        })
    };
    let list = |p: &Property| -> Option<Vec<i64>> {
        Some(match p {
            Property::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
            Property::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
            Property::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
            Property::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
            Property::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
            Property::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
            _ => return None,
        })
    };
    let vs = ply.payload.get("vertex").ok_or("the PLY file has no 'vertex' element")?;
    vertex_base(vs.len())?;
    let mut verts = Vec::with_capacity(vs.len());
    for v in vs {
        let c = |k: &str| v.get(k).and_then(scalar).ok_or(format!("a vertex lacks a numeric '{k}' property"));
        verts.push([c("x")?, c("y")?, c("z")?]);
    }
    let fs = ply.payload.get("face").ok_or("the PLY file has no 'face' element")?;
    let mut tris = Vec::with_capacity(fs.len());
    for f in fs {
        let l = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(list)
            .ok_or("a face lacks a 'vertex_indices' list")?;
        if l.iter().any(|&i| i < 0 || i >= verts.len() as i64) {
            return Err(format!("a face refers to a vertex outside 0..{}", verts.len()));
        }
        // in 0..verts.len(), which fits in u32 (checked above)
        let poly: Vec<u32> = l.iter().map(|&i| i as u32).collect();
        fan(&poly, &mut tris);
    }
    Ok((verts, tris))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit tetrahedron, outward.
    const V: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    const T: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

    fn check(path: &Path) {
        let mut m = read_mesh(path).unwrap().mesh;
        assert_eq!(m.vertices.len(), 4, "{}", path.display());
        assert_eq!(m.triangles.len(), 4);
        let rep = m.check_and_repair(false).unwrap();
        assert!(rep.closed && (rep.volume - 1.0 / 6.0).abs() < 1e-6);
    }

    #[test]
    fn reads_obj_stl_ply() {
        let dir = tempfile::tempdir().unwrap();
        // OBJ with a quad split by the reader would also work; keep triangles
        let mut obj = String::new();
        for v in V {
            obj += &format!("v {} {} {}\n", v[0], v[1], v[2]);
        }
        for t in T {
            obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        std::fs::write(dir.path().join("t.obj"), obj).unwrap();
        check(&dir.path().join("t.obj"));
        // STL ascii and binary
        let tris: Vec<stl_io::Triangle> = T
            .iter()
            .map(|t| stl_io::Triangle {
                normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
                vertices: t.map(|i| stl_io::Vertex::new(V[i as usize].map(|c| c as f32))),
            })
            .collect();
        let mut f = std::fs::File::create(dir.path().join("b.stl")).unwrap();
        stl_io::write_stl(&mut f, tris.iter()).unwrap();
        drop(f);
        check(&dir.path().join("b.stl"));
        let mut ascii = String::from("solid t\n");
        for t in T {
            ascii += "facet normal 0 0 0\nouter loop\n";
            for i in t {
                let v = V[i as usize];
                ascii += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
            }
            ascii += "endloop\nendfacet\n";
        }
        ascii += "endsolid t\n";
        std::fs::write(dir.path().join("a.stl"), ascii).unwrap();
        check(&dir.path().join("a.stl"));
        // PLY ascii
        let mut ply = String::from("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n");
        for v in V {
            ply += &format!("{} {} {}\n", v[0], v[1], v[2]);
        }
        for t in T {
            ply += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
        }
        std::fs::write(dir.path().join("t.ply"), ply).unwrap();
        check(&dir.path().join("t.ply"));
    }

    #[test]
    fn bad_files_give_one_line_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.ply");
        std::fs::write(&p, "not a ply").unwrap();
        let e = read_mesh(&p).err().unwrap();
        assert!(e.contains("PLY"), "{e}");
        let p = dir.path().join("x.obj");
        std::fs::write(&p, "v 0 0 0\nf 1 2 3\n").unwrap();
        assert!(read_mesh(&p).is_err());
    }

    /// A binary STL of the tetrahedron, with `header` at the start of its 80-byte header
    /// and `count` as its announced triangle count.
    fn binary_stl(header: &[u8], count: u32) -> Vec<u8> {
        let mut b = vec![b' '; 80];
        b[..header.len()].copy_from_slice(header);
        b.extend(count.to_le_bytes());
        for t in T {
            b.extend([0u8; 12]);
            for i in t {
                for c in V[i as usize] {
                    b.extend((c as f32).to_le_bytes());
                }
            }
            b.extend([0u8; 2]);
        }
        b
    }

    /// An ascii PLY of the tetrahedron.
    fn ascii_ply() -> String {
        let mut ply = String::from("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n");
        for v in V {
            ply += &format!("{} {} {}\n", v[0], v[1], v[2]);
        }
        for t in T {
            ply += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
        }
        ply
    }

    fn assert_one_line(e: &str) {
        assert!(!e.contains('\n') && !e.contains('\t') && e.chars().count() <= MAX_MESSAGE_CHARS + 80, "{e:?}");
    }

    #[test]
    fn parses_bytes_like_files() {
        let m = parse_mesh(&binary_stl(b"", 4), "STL").unwrap();
        assert_eq!((m.mesh.vertices.len(), m.mesh.triangles.len()), (4, 4));
        let m = parse_mesh(ascii_ply().as_bytes(), "ply").unwrap();
        assert_eq!((m.mesh.vertices.len(), m.mesh.triangles.len()), (4, 4));
        let e = parse_mesh(b"", "off").err().unwrap();
        assert_eq!(e, "unknown mesh format '.off' (allowed: .obj, .stl, .ply)");
        let dir = tempfile::tempdir().unwrap();
        let e = read_mesh(&dir.path().join("missing.obj")).err().unwrap();
        assert!(e.starts_with("cannot open: "), "{e}");
    }

    #[test]
    fn binary_stl_counts_are_checked_against_the_length() {
        // a header announcing billions of triangles
        let e = parse_mesh(&binary_stl(b"", u32::MAX), "stl").err().unwrap();
        assert!(e.contains("announces 4294967295 triangles but the file has room for 4"), "{e}");
        assert_one_line(&e);
        let e = parse_mesh(&binary_stl(b"", 5), "stl").err().unwrap();
        assert!(e.contains("announces 5 triangles"), "{e}");
        let e = parse_mesh(&[0u8; 40], "stl").err().unwrap();
        assert!(e.contains("84-byte header"), "{e}");
        // fewer triangles than records: the rest is ignored, as stl_io does
        let m = parse_mesh(&binary_stl(b"", 3), "stl").unwrap();
        assert_eq!(m.mesh.triangles.len(), 3);
    }

    #[test]
    fn binary_stl_starting_with_solid_is_read_as_binary() {
        // stl_io takes a file whose first line is text starting with "solid " for ascii (a
        // header without a line break runs into the binary data and is not text)
        let header = b"solid exported by a CAD program\n";
        let m = parse_mesh(&binary_stl(header, 4), "stl").unwrap();
        assert_eq!((m.mesh.vertices.len(), m.mesh.triangles.len()), (4, 4));
        assert!(parse_mesh(&binary_stl(b"solid x", 4), "stl").is_ok());
        // not binary either (the length does not match): the ascii parser's message
        let mut b = binary_stl(header, 4);
        b.push(0);
        let e = parse_mesh(&b, "stl").err().unwrap();
        assert!(e.starts_with("cannot read STL: "), "{e}");
        assert_one_line(&e);
    }

    #[test]
    fn ply_counts_are_checked_against_the_length() {
        // an element count that does not fit in u64 (ply-rs's grammar would panic)
        let big = "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty float x\nend_header\n";
        let e = parse_mesh(big.as_bytes(), "ply").err().unwrap();
        assert!(e.contains("does not fit in 64 bits"), "{e}");
        assert_one_line(&e);
        let e =
            parse_mesh(b"ply\nformat binary_little_endian 184467440737095516160.0\nend_header\n", "ply").err().unwrap();
        assert!(e.contains("does not fit in 64 bits"), "{e}");
        // elements without properties take no bytes: ply-rs would loop 10^15 times
        let e = parse_mesh(b"ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000\nend_header\n", "ply")
            .err()
            .unwrap();
        assert!(e.contains("need at least 1000000000000000 bytes, but 0 bytes follow"), "{e}");
        // billions of vertices announced, four given
        let ply = ascii_ply().replace("element vertex 4", "element vertex 4000000000");
        let e = parse_mesh(ply.as_bytes(), "ply").err().unwrap();
        assert!(e.contains("need at least 12000000004 bytes"), "{e}");
        // the tetrahedron itself is fine, and so is a header with no end
        assert!(parse_mesh(ascii_ply().as_bytes(), "ply").is_ok());
        assert!(parse_mesh(b"ply\nformat ascii 1.0\nelement vertex 3\n", "ply").is_err());
    }

    #[test]
    fn ply_errors_are_one_line() {
        let ply = ascii_ply().replace("3 0 2 1\n", "3 0 2 x\n");
        let e = parse_mesh(ply.as_bytes(), "ply").err().unwrap();
        assert!(e.starts_with("cannot read PLY: "), "{e}");
        assert_one_line(&e);
        let long = format!(
            "ply\nformat ascii 1.0\ncomment {}\nelement vertex 1\nproperty float x\nend_header\n{}\n",
            "a",
            "1 ".repeat(5000)
        );
        let e = parse_mesh(long.as_bytes(), "ply").err().unwrap();
        assert_one_line(&e);
        let ply = ascii_ply().replace("3 1 2 3\n", "3 1 2 7\n");
        let e = parse_mesh(ply.as_bytes(), "ply").err().unwrap();
        assert_eq!(e, "a face refers to a vertex outside 0..4");
    }

    #[test]
    fn obj_texture_and_normal_data_do_not_matter() {
        let mut obj = String::from("mtllib does-not-exist.mtl\nusemtl red\nvt 0.5\nvn 0 0 1\n");
        for v in V {
            obj += &format!("v {} {} {}\n", v[0], v[1], v[2]);
        }
        // texture and normal indices far out of range, relative ones included
        for t in T {
            obj += &format!("f {}/-9/7 {}/1/-9223372036854775807 {}//3\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        let m = parse_mesh(obj.as_bytes(), "obj").unwrap();
        assert_eq!((m.mesh.vertices.len(), m.mesh.triangles.len()), (4, 4));
        // vertex indices are still checked
        let e = parse_mesh(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "obj").err().unwrap();
        assert!(e.starts_with("cannot read OBJ: "), "{e}");
        let e = parse_mesh(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "obj").err().unwrap();
        assert!(e.starts_with("cannot read OBJ: "), "{e}");
    }

    #[test]
    fn non_finite_coordinates_are_refused() {
        let e = parse_mesh(b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj").err().unwrap();
        assert_eq!(e, "a vertex coordinate is not a finite number");
        let e = parse_mesh(b"v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj").err().unwrap();
        assert_eq!(e, "a vertex coordinate is not a finite number");
        let mut b = binary_stl(b"", 4);
        b[84 + 12..84 + 16].copy_from_slice(&f32::NAN.to_le_bytes());
        let e = parse_mesh(&b, "stl").err().unwrap();
        assert_eq!(e, "a vertex coordinate is not a finite number");
        let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
        for c in [f32::INFINITY, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            ply.extend(c.to_le_bytes());
        }
        ply.push(3);
        for i in [0i32, 1, 2] {
            ply.extend(i.to_le_bytes());
        }
        let e = parse_mesh(&ply, "ply").err().unwrap();
        assert_eq!(e, "a vertex coordinate is not a finite number");
    }

    #[test]
    fn fit_scales_the_longest_side() {
        let (mut m, _) = TriMesh::new(V.to_vec(), T.to_vec()).unwrap();
        apply_fit_scale(&mut m, Some(2.0), None).unwrap();
        let (lo, hi) = m.bounds();
        assert!((hi[0] - lo[0] - 2.0).abs() < 1e-15);
        apply_fit_scale(&mut m, None, Some(0.5)).unwrap();
        let (lo, hi) = m.bounds();
        assert!((hi[2] - lo[2] - 1.0).abs() < 1e-15);
    }
}
