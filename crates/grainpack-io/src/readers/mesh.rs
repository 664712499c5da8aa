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

/// Read `path` (by extension: .obj, .stl, .ply). Errors are one line naming the problem.
pub fn read_mesh(path: &Path) -> Result<LoadedMesh, String> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    let (verts, tris) = match ext.as_str() {
        "obj" => read_obj(path)?,
        "stl" => read_stl(path)?,
        "ply" => read_ply(path)?,
        other => return Err(format!("unknown mesh format '.{other}' (allowed: .obj, .stl, .ply)")),
    };
    if tris.is_empty() {
        return Err("the file holds no triangles".into());
    }
    let (mesh, welded) = TriMesh::new(verts, tris).map_err(|e| e.to_string())?;
    Ok(LoadedMesh { mesh, welded })
}

/// Apply `fit` (longest side of the bounding box becomes `fit`) or `scale`, about the
/// origin of the file's coordinates.
pub fn apply_fit_scale(mesh: &mut TriMesh, fit: Option<f64>, scale: Option<f64>) -> Result<(), String> {
    if let Some(f) = fit {
        let (lo, hi) = mesh.bounds();
        let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        if !(ext > 0.0) {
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

fn read_obj(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<[u32; 3]>), String> {
    let opts = tobj::LoadOptions { triangulate: false, single_index: false, ..Default::default() };
    let (models, _materials) = tobj::load_obj(path, &opts).map_err(|e| format!("cannot read OBJ: {e}"))?;
    let mut verts = Vec::new();
    let mut tris = Vec::new();
    for m in models {
        let base = verts.len() as u32;
        let mesh = m.mesh;
        for p in mesh.positions.chunks_exact(3) {
            verts.push([p[0], p[1], p[2]]);
        }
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

fn read_stl(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<[u32; 3]>), String> {
    let mut f = std::fs::File::open(path).map_err(|e| format!("cannot open: {e}"))?;
    let m = stl_io::read_stl(&mut f).map_err(|e| format!("cannot read STL: {e}"))?;
    let verts = m.vertices.iter().map(|v| [v.0[0] as f64, v.0[1] as f64, v.0[2] as f64]).collect();
    let tris = m.faces.iter().map(|t| [t.vertices[0] as u32, t.vertices[1] as u32, t.vertices[2] as u32]).collect();
    Ok((verts, tris))
}

fn read_ply(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<[u32; 3]>), String> {
    use ply_rs::parser::Parser;
    use ply_rs::ply::{DefaultElement, Property};
    let f = std::fs::File::open(path).map_err(|e| format!("cannot open: {e}"))?;
    let mut r = std::io::BufReader::new(f);
    let ply = Parser::<DefaultElement>::new().read_ply(&mut r).map_err(|e| format!("cannot read PLY: {e}"))?;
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
