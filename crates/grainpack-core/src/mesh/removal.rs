//! Withdrawal of particles from the mesh (OLS, seed thesis section 5.2.1): removing a set
//! of vertices merges the polygons around them. A merged region that touches the outer
//! region becomes part of it (its edges are relabelled, no walk along the whole outer
//! loop is needed); any other merged region is walked and becomes one new polygon.

use super::contact_mesh::{ContactMesh, Face, OUTER};
use crate::geometry::DVec2;
use rustc_hash::{FxHashMap, FxHashSet};

fn find(parent: &mut FxHashMap<u32, u32>, x: u32) -> u32 {
    let mut r = x;
    while let Some(&p) = parent.get(&r) {
        if p == r {
            break;
        }
        r = p;
    }
    // path compression
    let mut y = x;
    while let Some(&p) = parent.get(&y) {
        if p == r {
            break;
        }
        parent.insert(y, r);
        y = p;
    }
    r
}

fn union(parent: &mut FxHashMap<u32, u32>, a: u32, b: u32) {
    parent.entry(a).or_insert(a);
    parent.entry(b).or_insert(b);
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra == rb {
        return;
    }
    // OUTER always stays a root, so a group's root tells whether it touches the outside
    if rb == OUTER {
        parent.insert(ra, rb);
    } else {
        parent.insert(rb, ra);
    }
}

impl ContactMesh {
    /// Remove the vertices `set` and all their edges. Polygons around them merge: with the
    /// outer region when they touch it, else into one new polygon per merged region.
    /// Returns the ids of the new polygons.
    pub fn remove_vertices(&mut self, set: &[u32], pts: &[DVec2], radii: &[f64]) -> Vec<u32> {
        let removed: FxHashSet<u32> = set.iter().copied().collect();
        // 1. merge the faces around each removed vertex
        let mut parent: FxHashMap<u32, u32> = FxHashMap::default();
        let mut dead: Vec<u32> = Vec::new();
        for &v in set {
            let star = self.star(v);
            if star.is_empty() {
                continue;
            }
            let f0 = star[0].face;
            parent.entry(f0).or_insert(f0);
            for e in star {
                union(&mut parent, f0, e.face);
                if e.face != OUTER && !dead.contains(&e.face) {
                    dead.push(e.face);
                }
            }
        }
        // 2. remember the boundary walks of the dead polygons, then free them
        let walks: Vec<(u32, Vec<u32>)> =
            dead.iter().map(|&f| (f, self.face(f).map(|x| x.verts.clone()).unwrap_or_default())).collect();
        for &f in &dead {
            self.free_face(f);
        }
        // 3. drop the edges
        for &v in set {
            let star: Vec<u32> = self.star(v).iter().map(|e| e.to).collect();
            for u in star {
                if !removed.contains(&u) {
                    self.touch_star(u);
                    self.adj[u as usize].retain(|e| e.to != v);
                }
            }
            if (v as usize) < self.adj.len() {
                self.touch_star(v);
                self.adj[v as usize].clear();
            }
        }
        // 4. relabel the surviving edges of the dead polygons
        let mut pending: Vec<(u32, u32)> = Vec::new();
        for (f, verts) in &walks {
            let root = find(&mut parent, *f);
            let n = verts.len();
            for i in 0..n {
                let (a, b) = (verts[i], verts[(i + 1) % n]);
                if removed.contains(&a) || removed.contains(&b) {
                    continue;
                }
                if root == OUTER {
                    self.set_face(a, b, OUTER);
                } else {
                    pending.push((a, b));
                }
            }
        }
        // 5. walk the merged regions that do not touch the outer region
        let mut created = Vec::new();
        let mut done: FxHashSet<(u32, u32)> = FxHashSet::default();
        for (a, b) in pending {
            if done.contains(&(a, b)) {
                continue;
            }
            match self.walk_to_polygon(a, b, pts, radii, &mut done) {
                Ok(id) => created.push(id),
                Err(verts) => {
                    // the boundary of a fragment cut loose: it faces the outer region
                    let n = verts.len();
                    for i in 0..n {
                        self.set_face(verts[i], verts[(i + 1) % n], OUTER);
                    }
                }
            }
        }
        created
    }

    /// In a periodic cell, once the pack wraps around it both ways, what is left of the outer
    /// region are voids like the others: each outer walk that closes without going around
    /// the torus and runs counter-clockwise becomes a polygon. Returns their ids (none in
    /// open space, where the outer walk always runs clockwise around the pack).
    pub fn close_outer_walks(&mut self, pts: &[DVec2], radii: &[f64]) -> Vec<u32> {
        let mut created = Vec::new();
        if !self.cell.is_periodic() {
            return created;
        }
        let mut seen: FxHashSet<(u32, u32)> = FxHashSet::default();
        for u in 0..self.adj.len() as u32 {
            for k in 0..self.adj[u as usize].len() {
                let e = self.adj[u as usize][k];
                if e.face != OUTER || seen.contains(&(u, e.to)) {
                    continue;
                }
                if let Ok(id) = self.walk_to_polygon(u, e.to, pts, radii, &mut seen) {
                    created.push(id);
                }
            }
        }
        created
    }

    /// Walk the face on the left of `u -> v` (its directed edges added to `seen`) and make
    /// it a polygon if it bounds one: at least three sides, positive area, and closing
    /// without going around a periodic cell. Returns the new polygon's id, or the walk.
    fn walk_to_polygon(
        &mut self,
        u: u32,
        v: u32,
        pts: &[DVec2],
        radii: &[f64],
        seen: &mut FxHashSet<(u32, u32)>,
    ) -> Result<u32, Vec<u32>> {
        let verts = self.trace(u, v);
        let n = verts.len();
        for i in 0..n {
            seen.insert((verts[i], verts[(i + 1) % n]));
        }
        let (area, solid) = self.measure(&verts, pts, radii);
        if n >= 3 && area > 0.0 && self.walk_closes(&verts, pts) {
            let id = self.alloc_face(Face { verts, area, solid });
            self.label_cycle(id);
            Ok(id)
        } else {
            Err(verts)
        }
    }

    /// The mesh with vertex `v` renamed `map[v]`; vertices mapped to `u32::MAX` must have no
    /// edges (withdrawn particles) and are dropped.
    pub fn renumbered(&self, map: &[u32]) -> ContactMesh {
        let n = map.iter().filter(|&&m| m != u32::MAX).count();
        let mut adj = vec![super::contact_mesh::Star::new(); n];
        for (v, star) in self.adj.iter().enumerate() {
            let m = map[v];
            if m == u32::MAX {
                debug_assert!(star.is_empty(), "renumbered: dropped vertex {v} has edges");
                continue;
            }
            adj[m as usize] =
                star.iter().map(|e| super::contact_mesh::HalfEdge { to: map[e.to as usize], ..*e }).collect();
        }
        let faces = self
            .faces
            .iter()
            .map(|f| {
                f.as_ref().map(|f| Face { verts: f.verts.iter().map(|&v| map[v as usize]).collect(), ..f.clone() })
            })
            .collect();
        ContactMesh { adj, faces, free: self.free.clone(), live: self.live, journal: None, cell: self.cell }
    }
}
