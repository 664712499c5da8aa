//! Triangle meshes as containers: welding, the closedness and orientation checks, and the
//! documented repairs (degenerate triangles and back-to-back duplicate "flaps" dropped,
//! inconsistently wound triangles re-oriented, inward meshes flipped).

use super::{cross, dot, sub};
use rustc_hash::FxHashMap;
use serde::Serialize;
use thiserror::Error;

/// A repaired mesh must enclose at least this share of its bounding box's volume.
const MIN_VOLUME_REL: f64 = 1e-12;

/// A triangle soup with shared vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

/// Why a mesh cannot be packed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshDefect {
    #[error("the mesh has no triangles")]
    Empty,
    #[error("a triangle refers to vertex {index}, but the mesh has {count} vertices")]
    BadIndex { index: u32, count: usize },
    #[error("a vertex coordinate is not a finite number")]
    NotFinite,
    #[error(
        "the mesh is not closed: {boundary_edges} edges belong to one triangle only and {nonmanifold_edges} to more than two \
         (set domain.allow_open = true to pack it with a generalized-winding-number inside test)"
    )]
    NotClosed { boundary_edges: usize, nonmanifold_edges: usize },
    #[error("the mesh cannot be oriented consistently (a Moebius-like surface): {edges} edges disagree")]
    NotOrientable { edges: usize },
    #[error("the mesh encloses no volume (signed volume {volume:e})")]
    NoVolume { volume: f64 },
    #[error(
        "the mesh intersects itself: {pairs} pairs of triangles cross (one at ({:.6}, {:.6}, {:.6})), so parts of it \
         overlap and its inside is ambiguous; repair it (a boolean union of the parts), or set \
         domain.allow_self_intersection = true to pack it with every surface, buried ones too, as a wall", at[0], at[1], at[2]
    )]
    SelfIntersecting { pairs: usize, at: [f64; 3] },
}

/// What the checks found and repaired.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MeshReport {
    pub vertices: usize,
    pub triangles: usize,
    /// Vertices merged because they had identical coordinates.
    pub welded_vertices: usize,
    /// Triangles with a repeated vertex or zero area, dropped.
    pub degenerate_dropped: usize,
    /// Back-to-back duplicate triangles (zero-thickness flaps), dropped in pairs.
    pub flaps_dropped: usize,
    /// Triangles whose winding disagreed with their neighbours, re-oriented.
    pub reoriented: usize,
    /// True when the whole mesh was wound inward and was flipped.
    pub flipped: bool,
    pub closed: bool,
    /// Pairs of triangles that cross each other (0 when not checked or none).
    pub self_intersecting_pairs: usize,
    pub boundary_edges: usize,
    pub nonmanifold_edges: usize,
    /// Enclosed volume after the repairs (positive).
    pub volume: f64,
    /// The defects the mesh was packed with (holes, crossing parts), one sentence each;
    /// empty for a clean closed mesh.
    pub defects: Vec<String>,
    /// How the inside was decided ([`crate::domain3::InsideTest`], in snake case).
    pub inside_test: String,
}

impl TriMesh {
    /// A mesh from vertices and triangles; vertices with identical coordinates are merged.
    pub fn new(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<(TriMesh, usize), MeshDefect> {
        if vertices.iter().any(|v| v.iter().any(|c| !c.is_finite())) {
            return Err(MeshDefect::NotFinite);
        }
        for t in &triangles {
            for &i in t {
                if i as usize >= vertices.len() {
                    return Err(MeshDefect::BadIndex { index: i, count: vertices.len() });
                }
            }
        }
        let mut map: FxHashMap<[u64; 3], u32> = FxHashMap::default();
        let mut remap = Vec::with_capacity(vertices.len());
        let mut out = Vec::with_capacity(vertices.len());
        for v in &vertices {
            // +0.0 and -0.0 weld together
            let key = [(v[0] + 0.0).to_bits(), (v[1] + 0.0).to_bits(), (v[2] + 0.0).to_bits()];
            let id = *map.entry(key).or_insert_with(|| {
                out.push(*v);
                (out.len() - 1) as u32
            });
            remap.push(id);
        }
        let welded = vertices.len() - out.len();
        let tris =
            triangles.iter().map(|t| [remap[t[0] as usize], remap[t[1] as usize], remap[t[2] as usize]]).collect();
        Ok((TriMesh { vertices: out, triangles: tris }, welded))
    }

    /// Scale every coordinate by `s` about the origin.
    pub fn scale(&mut self, s: f64) {
        for v in &mut self.vertices {
            for c in v.iter_mut() {
                *c *= s;
            }
        }
    }

    /// Bounding box `(min, max)` of the vertices.
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for v in &self.vertices {
            for a in 0..3 {
                lo[a] = lo[a].min(v[a]);
                hi[a] = hi[a].max(v[a]);
            }
        }
        (lo, hi)
    }

    /// Signed enclosed volume (positive for outward normals), by the divergence theorem.
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let (a, b, c) =
                    (self.vertices[t[0] as usize], self.vertices[t[1] as usize], self.vertices[t[2] as usize]);
                dot(a, cross(b, c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Check the mesh and apply the documented repairs. A mesh that is not closed is
    /// refused unless `allow_open`.
    pub fn check_and_repair(&mut self, allow_open: bool) -> Result<MeshReport, MeshDefect> {
        let mut rep = MeshReport::default();
        // 1. degenerate triangles
        let before = self.triangles.len();
        let verts = &self.vertices;
        self.triangles.retain(|t| {
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return false;
            }
            let n =
                cross(sub(verts[t[1] as usize], verts[t[0] as usize]), sub(verts[t[2] as usize], verts[t[0] as usize]));
            dot(n, n) > 0.0
        });
        rep.degenerate_dropped = before - self.triangles.len();
        // 2. flaps: triangles over the same three vertices come in back-to-back pairs
        let mut by_set: FxHashMap<[u32; 3], Vec<usize>> = FxHashMap::default();
        for (i, t) in self.triangles.iter().enumerate() {
            let mut k = *t;
            k.sort_unstable();
            by_set.entry(k).or_default().push(i);
        }
        let mut drop = vec![false; self.triangles.len()];
        for ids in by_set.values() {
            if ids.len() > 1 {
                for &i in ids {
                    drop[i] = true;
                }
            }
        }
        let mut keep = drop.iter().map(|d| !d);
        let n0 = self.triangles.len();
        self.triangles.retain(|_| keep.next().unwrap_or(true));
        rep.flaps_dropped = n0 - self.triangles.len();
        if self.triangles.is_empty() {
            return Err(MeshDefect::Empty);
        }
        // 3. edges
        let mut edges: FxHashMap<(u32, u32), Vec<u32>> = FxHashMap::default();
        for (i, t) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.entry((a.min(b), a.max(b))).or_default().push(i as u32);
            }
        }
        rep.boundary_edges = edges.values().filter(|v| v.len() == 1).count();
        rep.nonmanifold_edges = edges.values().filter(|v| v.len() > 2).count();
        rep.closed = rep.boundary_edges == 0 && rep.nonmanifold_edges == 0;
        if !rep.closed && !allow_open {
            return Err(MeshDefect::NotClosed {
                boundary_edges: rep.boundary_edges,
                nonmanifold_edges: rep.nonmanifold_edges,
            });
        }
        // 4. orientation: propagate the winding of a seed triangle over manifold edges
        let nt = self.triangles.len();
        let (state, disagree) = self.propagate_winding(&edges);
        if disagree > 0 {
            return Err(MeshDefect::NotOrientable { edges: disagree / 2 });
        }
        for (i, s) in state.iter().enumerate() {
            if *s == 2 {
                self.triangles[i].swap(1, 2);
                rep.reoriented += 1;
            }
        }
        // a component-wise re-orientation keeps the majority winding of the mesh
        if rep.reoriented * 2 > nt {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
            rep.reoriented = nt - rep.reoriented;
        }
        // 5. outward
        let mut vol = self.signed_volume();
        if vol < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
            rep.flipped = true;
            vol = -vol;
        }
        let (lo, hi) = self.bounds();
        let box_vol: f64 = (0..3).map(|a| (hi[a] - lo[a]).max(0.0)).product();
        let min_vol = MIN_VOLUME_REL * box_vol;
        if vol.is_nan() || min_vol.is_nan() || vol <= min_vol {
            return Err(MeshDefect::NoVolume { volume: vol });
        }
        rep.volume = vol;
        rep.vertices = self.vertices.len();
        rep.triangles = self.triangles.len();
        Ok(rep)
    }

    /// Orientation by propagation: from a seed triangle per component, over manifold
    /// `edges`, each neighbour kept (1) or flipped (2) to run its shared edge the other
    /// way; returns the states and the count of edge sides that disagree.
    fn propagate_winding(&self, edges: &FxHashMap<(u32, u32), Vec<u32>>) -> (Vec<u8>, usize) {
        let nt = self.triangles.len();
        let mut state = vec![0u8; nt]; // 0 unvisited, 1 kept, 2 flipped
        let mut disagree = 0usize;
        let mut queue = std::collections::VecDeque::new();
        for seed in 0..nt {
            if state[seed] != 0 {
                continue;
            }
            state[seed] = 1;
            queue.push_back(seed);
            while let Some(i) = queue.pop_front() {
                let t = self.oriented(i, state[i]);
                for k in 0..3 {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    let Some(nb) = edges.get(&(a.min(b), a.max(b))) else { continue };
                    if nb.len() != 2 {
                        continue;
                    }
                    let j = if nb[0] as usize == i { nb[1] as usize } else { nb[0] as usize };
                    let tj = self.triangles[j];
                    // j agrees when it runs the shared edge b -> a
                    let same_dir = (0..3).any(|m| tj[m] == a && tj[(m + 1) % 3] == b);
                    let want = if same_dir { 2 } else { 1 };
                    if state[j] == 0 {
                        state[j] = want;
                        queue.push_back(j);
                    } else if state[j] != want {
                        disagree += 1;
                    }
                }
            }
        }
        (state, disagree)
    }

    fn oriented(&self, i: usize, state: u8) -> [u32; 3] {
        let t = self.triangles[i];
        if state == 2 {
            [t[0], t[2], t[1]]
        } else {
            t
        }
    }
}
