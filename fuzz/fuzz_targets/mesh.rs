//! Triangle meshes: the first byte picks the format (OBJ, STL, PLY), the rest is the file.
//! Parsing must answer with a mesh or a one-line error; a parsed mesh goes through the
//! closedness checks and repairs (strict and `allow_open`) and, when small and repaired,
//! a coarse signed distance field with a few queries.
#![no_main]
use grainpack_core::domain3::{Domain3, MeshSdf};
use grainpack_io::readers::mesh::{apply_fit_scale, parse_mesh};
use libfuzzer_sys::fuzz_target;

/// Meshes up to this many triangles also get a distance field (8 cells along the longest side).
const SDF_MAX_TRIANGLES: usize = 64;

fuzz_target!(|data: &[u8]| {
    let [sel, file @ ..] = data else { return };
    let ext = ["obj", "stl", "ply"][usize::from(*sel % 3)];
    let loaded = match parse_mesh(file, ext) {
        Ok(m) => m,
        Err(e) => {
            assert!(!e.contains('\n'), "a multi-line error: {e:?}");
            return;
        }
    };
    let mesh = loaded.mesh;
    let n = mesh.vertices.len();
    assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < n), "an index past the vertices");
    let _ = mesh.bounds();
    let _ = mesh.signed_volume();
    let mut fitted = mesh.clone();
    let _ = apply_fit_scale(&mut fitted, Some(1.0), None);

    let mut strict = mesh.clone();
    let strict_rep = strict.check_and_repair(false);
    let mut open = mesh.clone();
    let open_rep = open.check_and_repair(true);
    if let Ok(rep) = &strict_rep {
        assert!(rep.closed, "a mesh passed the strict check without being closed");
        assert_eq!(open_rep.as_ref().ok(), Some(rep), "allow_open changed the report of a closed mesh");
        assert_eq!(strict, open);
    }
    let Ok(rep) = open_rep else { return };
    assert!(rep.volume > 0.0 && rep.volume.is_finite(), "volume {}", rep.volume);
    assert_eq!(rep.closed, rep.boundary_edges == 0 && rep.nonmanifold_edges == 0);
    assert!(open.signed_volume() > 0.0, "the repaired mesh is not outward");
    assert!(open.triangles.iter().flatten().all(|&i| (i as usize) < n));
    if open.triangles.len() <= SDF_MAX_TRIANGLES {
        let (lo, hi) = open.bounds();
        let sdf = MeshSdf::build(open, 8, 0.0, rep.closed);
        let mid = std::array::from_fn(|a| 0.5 * (lo[a] + hi[a]));
        for p in [lo, hi, mid] {
            let _ = sdf.signed_distance(p);
            let _ = sdf.exact_distance_gradient(p);
        }
        let _ = sdf.max_distance();
    }
});
