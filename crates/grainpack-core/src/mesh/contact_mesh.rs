//! Rotation-system contact mesh; see the module documentation of [`crate::mesh`].

use crate::geometry::{angle_of, pseudo_angle, DVec2};
use crate::spatial::Periodicity;
use smallvec::SmallVec;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// Face id of the unbounded region outside the pack.
pub const OUTER: u32 = u32::MAX;

/// Polygons with more sides than this contribute to a vertex star only their vertices
/// within half this many steps along the polygon (see [`ContactMesh::vertex_star`]).
pub const STAR_FACE_SIDES: usize = 16;

/// A directed edge `owner -> to`, stored at its owner vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfEdge {
    /// Head vertex.
    pub to: u32,
    /// Face on the left of `owner -> to` ([`OUTER`] for the outer region).
    pub face: u32,
    /// Direction of `owner -> to` as a pseudo-angle in `[0, 4)`
    /// ([`crate::geometry::pseudo_angle`]); stars are sorted by it.
    pub angle: f64,
}

/// A bounded void polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// Vertices in counter-clockwise walk order (a vertex may repeat where the boundary
    /// pinches).
    pub verts: Vec<u32>,
    /// Polygon area (shoelace over centres).
    pub area: f64,
    /// Area of the disk sectors inside the polygon.
    pub solid: f64,
}

impl Face {
    /// Number of sides.
    pub fn sides(&self) -> usize {
        self.verts.len()
    }
    /// Void fraction `1 - solid / area` of the polygon.
    pub fn porosity(&self) -> f64 {
        if self.area <= 0.0 {
            0.0
        } else {
            1.0 - self.solid / self.area
        }
    }
}

/// What inserting a disk at a candidate position would do to the mesh (for ranking).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsertPreview {
    /// Face that would host the disk ([`OUTER`] when outside the outer loop).
    pub host: u32,
    /// Contacts that lie on the host face (the others are ignored by the mesh).
    pub contacts: usize,
    /// Number of new polygons (NP).
    pub new_polygons: usize,
    /// Sides of the largest new polygon (PS); `usize::MAX / 2` when a new polygon is
    /// longer than the preview's walk limit.
    pub max_sides: usize,
}

impl InsertPreview {
    /// Whether the candidate lies inside an existing polygon (IN).
    pub fn inside(&self) -> bool {
        self.host != OUTER
    }
}

pub(super) type Star = SmallVec<[HalfEdge; 6]>;

/// The contact mesh. See [`crate::mesh`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactMesh {
    pub(super) adj: Vec<Star>,
    pub(super) faces: Vec<Option<Face>>,
    pub(super) free: Vec<u32>,
    pub(super) live: usize,
    /// Undo log while a tentative edit is open ([`ContactMesh::begin_journal`]).
    pub(super) journal: Option<Box<super::journal::Journal>>,
    /// How the plane wraps. In a periodic cell every direction and length is taken by the
    /// minimum image (contacts are far shorter than half the cell), a walk's positions are
    /// unwrapped edge by edge, and a walk that comes back displaced by a period goes around
    /// the torus: it bounds no polygon and stays with the outer region.
    pub(super) cell: Periodicity<2>,
}

/// Limit of the outer-loop walks done when previewing a candidate.
pub(super) const PREVIEW_WALK_LIMIT: usize = 256;
const HUGE_SIDES: usize = usize::MAX / 2;

#[inline]
fn ccw_from(a: f64, b: f64) -> f64 {
    // angle swept counter-clockwise from direction a to direction b, in (0, 2 pi]
    let mut d = b - a;
    while d <= 0.0 {
        d += TAU;
    }
    while d > TAU {
        d -= TAU;
    }
    d
}

impl ContactMesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty mesh over the periodic cell `cell` (or open space).
    pub fn in_cell(cell: Periodicity<2>) -> Self {
        ContactMesh { cell, ..Self::default() }
    }

    /// How the plane wraps.
    pub fn periodicity(&self) -> &Periodicity<2> {
        &self.cell
    }

    /// `a - b`, by the minimum image in a periodic cell.
    #[inline]
    pub(super) fn d(&self, a: DVec2, b: DVec2) -> DVec2 {
        self.cell.delta2(a, b)
    }

    /// The position of `to`, a neighbour along a walk of `from` at unwrapped position
    /// `rel_from` (relative to `origin`): `pts[to] - origin` in open space, to the bit.
    #[inline]
    pub(super) fn walk_step(&self, rel_from: DVec2, from: u32, to: u32, origin: DVec2, pts: &[DVec2]) -> DVec2 {
        if self.cell.is_periodic() {
            rel_from + self.d(pts[to as usize], pts[from as usize])
        } else {
            pts[to as usize] - origin
        }
    }

    /// Whether a walk that ends at unwrapped position `end` where it should be at `expect`
    /// came back to its start (always in open space; in a periodic cell, not when it went
    /// around the torus and comes back a period away).
    #[inline]
    pub(super) fn closes(&self, end: DVec2, expect: DVec2) -> bool {
        if !self.cell.is_periodic() {
            return true;
        }
        let l = self.cell.lengths();
        let dd = end - expect;
        dd.x.abs() < 0.5 * l[0] && dd.y.abs() < 0.5 * l[1]
    }

    /// Number of vertex slots (particles seen so far).
    pub fn vertex_slots(&self) -> usize {
        self.adj.len()
    }

    pub(super) fn ensure_vertex(&mut self, v: u32) {
        if self.adj.len() <= v as usize {
            self.adj.resize(v as usize + 1, Star::new());
        }
    }

    /// Edges at `v`, counter-clockwise.
    pub fn star(&self, v: u32) -> &[HalfEdge] {
        self.adj.get(v as usize).map(|s| s.as_slice()).unwrap_or(&[])
    }

    /// Degree of `v` in the mesh.
    pub fn degree(&self, v: u32) -> usize {
        self.star(v).len()
    }

    /// A live polygon.
    pub fn face(&self, id: u32) -> Option<&Face> {
        self.faces.get(id as usize).and_then(|f| f.as_ref())
    }

    /// Live polygons with their ids, in id order.
    pub fn faces(&self) -> impl Iterator<Item = (u32, &Face)> {
        self.faces.iter().enumerate().filter_map(|(i, f)| f.as_ref().map(|f| (i as u32, f)))
    }

    /// Number of live polygons.
    pub fn polygon_count(&self) -> usize {
        self.live
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.adj.iter().map(|s| s.len()).sum::<usize>() / 2
    }

    /// Counts of live polygons by number of sides.
    pub fn polygon_sides(&self) -> BTreeMap<usize, usize> {
        let mut m = BTreeMap::new();
        for (_, f) in self.faces() {
            *m.entry(f.sides()).or_insert(0) += 1;
        }
        m
    }

    /// Whether `v` lies on the outer loop.
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        let s = self.star(v);
        s.is_empty() || s.iter().any(|e| e.face == OUTER)
    }

    /// The face around `v` in the direction of point `p`.
    #[inline]
    pub fn face_towards(&self, v: u32, p: DVec2, pts: &[DVec2]) -> u32 {
        self.sector(v, pseudo_angle(self.d(p, pts[v as usize]))).0
    }

    /// The face in the angular sector of `v` containing the direction of pseudo-angle
    /// `theta` ([`crate::geometry::pseudo_angle`]), and the index at which an edge in that
    /// direction would be inserted.
    #[inline]
    pub fn sector(&self, v: u32, theta: f64) -> (u32, usize) {
        let s = self.star(v);
        if s.is_empty() {
            return (OUTER, 0);
        }
        let k = s.partition_point(|e| e.angle <= theta);
        let before = (k + s.len() - 1) % s.len();
        (s[before].face, k)
    }

    /// Vertices of every polygon incident to `v`, except `v` (the thesis's VertexStar),
    /// appended to `out` without repetition.
    pub fn vertex_star(&self, v: u32, out: &mut Vec<u32>) {
        let start = out.len();
        for e in self.star(v) {
            if !out[start..].contains(&e.to) {
                out.push(e.to);
            }
            if let Some(f) = self.face(e.face) {
                let n = f.verts.len();
                if n <= STAR_FACE_SIDES {
                    for &u in &f.verts {
                        if u != v && !out[start..].contains(&u) {
                            out.push(u);
                        }
                    }
                } else if n > super::split::SPLICE_MIN_SIDES {
                    self.corner_neighbours(v, e.to, STAR_FACE_SIDES / 2, out, start);
                } else if let Some(i) = f.verts.iter().position(|&u| u == v) {
                    // a large polygon (a void along a wall, or around a domain hole): only
                    // the vertices near `v` along it can be within a disk's reach
                    for d in 1..=STAR_FACE_SIDES / 2 {
                        for u in [f.verts[(i + d) % n], f.verts[(i + n - d % n) % n]] {
                            if u != v && !out[start..].contains(&u) {
                                out.push(u);
                            }
                        }
                    }
                }
            }
        }
    }

    #[inline]
    pub(super) fn index_of(&self, v: u32, to: u32) -> usize {
        self.adj[v as usize].iter().position(|e| e.to == to).expect("mesh: directed edge missing its twin")
    }

    /// Next directed edge of the face on the left of `u -> v`: returns `t` for `v -> t`.
    #[inline]
    pub fn next_in_face(&self, u: u32, v: u32) -> u32 {
        let s = &self.adj[v as usize];
        let i = s.iter().position(|e| e.to == u).expect("mesh: directed edge missing its twin");
        s[(i + s.len() - 1) % s.len()].to
    }

    /// Connect the two seed particles (the only edge not created by [`Self::insert_vertex`]).
    pub fn add_seed_edge(&mut self, a: u32, b: u32, pts: &[DVec2]) {
        self.ensure_vertex(a.max(b));
        let ab = pseudo_angle(self.d(pts[b as usize], pts[a as usize]));
        let ba = pseudo_angle(self.d(pts[a as usize], pts[b as usize]));
        let (sa, kb) = (self.sector(a, ab).1, self.sector(b, ba).1);
        self.touch_star(a);
        self.touch_star(b);
        self.adj[a as usize].insert(sa, HalfEdge { to: b, face: OUTER, angle: ab });
        self.adj[b as usize].insert(kb, HalfEdge { to: a, face: OUTER, angle: ba });
    }

    /// Keep the contacts of a disk at `p` that lie on the face hosting it (as seen from the
    /// first contact, the parent). Returns the host face.
    pub fn host_and_filter(&self, p: DVec2, contacts: &mut SmallVec<[u32; 8]>, pts: &[DVec2]) -> u32 {
        let Some(&first) = contacts.first() else { return OUTER };
        let host = self.face_towards(first, p, pts);
        contacts.retain(|x| self.face_towards(*x, p, pts) == host);
        host
    }

    /// Preview the insertion of a disk at `p` touching `contacts` (already filtered by
    /// [`Self::host_and_filter`] for `host`).
    pub fn preview(&self, p: DVec2, host: u32, contacts: &[u32], pts: &[DVec2]) -> InsertPreview {
        let k = contacts.len();
        if host != OUTER {
            let f = self.face(host).expect("mesh: host face is live");
            let m = f.verts.len();
            if k < 2 {
                return InsertPreview { host, contacts: k, new_polygons: 0, max_sides: 0 };
            }
            if m > super::split::SPLICE_MIN_SIDES {
                if let Some(max_sides) = self.preview_long_face(p, contacts, m, pts) {
                    return InsertPreview { host, contacts: k, new_polygons: k, max_sides };
                }
            }
            let mut pos: SmallVec<[usize; 8]> =
                contacts.iter().filter_map(|x| f.verts.iter().position(|v| v == x)).collect();
            pos.sort_unstable();
            let mut max_sides = 0;
            if pos.len() >= 2 {
                for i in 0..pos.len() {
                    let gap = if i + 1 < pos.len() { pos[i + 1] - pos[i] } else { m - pos[i] + pos[0] };
                    max_sides = max_sides.max(gap + 2);
                }
            }
            return InsertPreview { host, contacts: k, new_polygons: if k >= 2 { k } else { 0 }, max_sides };
        }
        if k < 2 {
            return InsertPreview { host, contacts: k, new_polygons: 0, max_sides: 0 };
        }
        // Outer region: walk forward along the outer loop from each contact to the next
        // contact, all walks in lockstep; the arcs closing with positive area are the new
        // polygons, and once all but one have closed the last one is the outer side.
        struct Walk {
            u: u32,
            v: u32,
            /// `v`'s position relative to `p`, unwrapped along the walk.
            rel: DVec2,
            area2: f64,
            steps: usize,
            open: bool,
        }
        let mut walks: SmallVec<[Walk; 4]> = contacts
            .iter()
            .map(|&x| {
                let rx = self.d(pts[x as usize], p);
                let (_, kx) = self.sector(x, pseudo_angle(-rx));
                let s = &self.adj[x as usize];
                let a = s[(kx + s.len() - 1) % s.len()].to;
                let rel = self.walk_step(rx, x, a, p, pts);
                let x_rel = if self.cell.is_periodic() { rx } else { pts[x as usize] - p };
                Walk { u: x, v: a, rel, area2: x_rel.perp_dot(rel), steps: 1, open: true }
            })
            .collect();
        let mut max_sides = 0;
        let mut open = k;
        let mut outer = 0;
        let mut step = 1;
        while open > 0 && !(outer == 0 && open == 1) && step <= PREVIEW_WALK_LIMIT {
            for (wi, w) in walks.iter_mut().enumerate() {
                if !w.open {
                    continue;
                }
                let start = contacts[wi];
                if contacts.contains(&w.v) && w.v != start || (w.v == start && w.steps > 1) {
                    w.open = false;
                    open -= 1;
                    if w.area2 > 0.0 && self.closes(w.rel, self.d(pts[w.v as usize], p)) {
                        max_sides = max_sides.max(w.steps + 2);
                    } else {
                        outer += 1;
                    }
                    continue;
                }
                let t = self.next_in_face(w.u, w.v);
                let rel_t = self.walk_step(w.rel, w.v, t, p, pts);
                w.area2 += w.rel.perp_dot(rel_t);
                w.u = w.v;
                w.v = t;
                w.rel = rel_t;
                w.steps += 1;
            }
            step += 1;
        }
        // walks still open past the limit besides the outer one: a very large polygon
        if open + outer > 1 {
            max_sides = HUGE_SIDES;
        }
        InsertPreview { host, contacts: k, new_polygons: k - 1, max_sides }
    }

    pub(super) fn alloc_face(&mut self, f: Face) -> u32 {
        self.live += 1;
        if let Some(id) = self.free.pop() {
            self.touch_face(id);
            self.faces[id as usize] = Some(f);
            id
        } else {
            let id = self.faces.len() as u32;
            self.touch_face(id);
            self.faces.push(Some(f));
            id
        }
    }

    pub(super) fn free_face(&mut self, id: u32) {
        self.touch_face(id);
        if self.faces[id as usize].take().is_some() {
            self.live -= 1;
            self.free.push(id);
        }
    }

    pub(super) fn set_face(&mut self, u: u32, v: u32, face: u32) {
        self.touch_star(u);
        let i = self.index_of(u, v);
        self.adj[u as usize][i].face = face;
    }

    /// Area and solid area of a closed walk (in a periodic cell, one that closes: see
    /// [`Self::walk_closes`]).
    pub(super) fn measure(&self, verts: &[u32], pts: &[DVec2], radii: &[f64]) -> (f64, f64) {
        let n = verts.len();
        let o = pts[verts[0] as usize];
        let mut area2 = 0.0;
        let mut solid = 0.0;
        let mut rel = DVec2::ZERO;
        for i in 0..n {
            let (vp, vc, vn) = (verts[(i + n - 1) % n], verts[i], verts[(i + 1) % n]);
            let rel_next = self.walk_step(rel, vc, vn, o, pts);
            let cur_rel = if self.cell.is_periodic() { rel } else { pts[vc as usize] - o };
            area2 += cur_rel.perp_dot(rel_next);
            let (cur, next, prev) = (pts[vc as usize], pts[vn as usize], pts[vp as usize]);
            let theta = ccw_from(angle_of(self.d(next, cur)), angle_of(self.d(prev, cur)));
            let r = radii[vc as usize];
            solid += 0.5 * r * r * theta;
            rel = rel_next;
        }
        (0.5 * area2, solid)
    }

    /// Whether the closed walk `verts` comes back to its start unwrapped (always in open
    /// space; in a periodic cell, not when it goes around the torus).
    pub(super) fn walk_closes(&self, verts: &[u32], pts: &[DVec2]) -> bool {
        if !self.cell.is_periodic() {
            return true;
        }
        let n = verts.len();
        let o = pts[verts[0] as usize];
        let mut rel = DVec2::ZERO;
        for i in 0..n {
            rel = self.walk_step(rel, verts[i], verts[(i + 1) % n], o, pts);
        }
        self.closes(rel, DVec2::ZERO)
    }

    /// Insert vertex `w` (centre `pts[w]`) touching `contacts`, all on the boundary of one
    /// face (the first contact is the parent that decides the host face; contacts not on
    /// that face are dropped). Returns the ids of the polygons created, and the host.
    pub fn insert_vertex(
        &mut self,
        w: u32,
        contacts: &[u32],
        pts: &[DVec2],
        radii: &[f64],
    ) -> (u32, SmallVec<[u32; 4]>) {
        self.ensure_vertex(w);
        let pw = pts[w as usize];
        let mut cs: SmallVec<[u32; 8]> = contacts.iter().copied().filter(|&x| x != w).collect();
        cs.dedup();
        let host = self.host_and_filter(pw, &mut cs, pts);
        let mut created = SmallVec::new();
        if cs.is_empty() {
            return (host, created);
        }
        // spokes at w, sorted counter-clockwise
        let mut spokes: SmallVec<[HalfEdge; 8]> = cs
            .iter()
            .map(|&x| HalfEdge { to: x, face: host, angle: pseudo_angle(self.d(pts[x as usize], pw)) })
            .collect();
        spokes.sort_by(|a, b| a.angle.total_cmp(&b.angle));
        for e in &spokes {
            let x = e.to;
            let theta = pseudo_angle(self.d(pw, pts[x as usize]));
            let (_, k) = self.sector(x, theta);
            self.touch_star(x);
            self.adj[x as usize].insert(k, HalfEdge { to: w, face: host, angle: theta });
        }
        self.touch_star(w);
        self.adj[w as usize] = spokes.iter().copied().collect();
        if host == OUTER {
            if spokes.len() > 1 {
                self.split_outer(w, &spokes, pts, radii, &mut created);
            }
        } else if spokes.len() == 1 {
            // a dangling edge inside the host face: the face keeps its identity
            self.grow_dangling(w, spokes[0].to, host, pts, radii);
        } else {
            self.split_bounded(w, host, &spokes, pts, radii, &mut created);
        }
        (host, created)
    }

    pub(super) fn label_cycle(&mut self, id: u32) {
        let verts = self.faces[id as usize].as_ref().expect("live").verts.clone();
        let n = verts.len();
        for i in 0..n {
            self.set_face(verts[i], verts[(i + 1) % n], id);
        }
    }

    /// Walk the face on the left of `u -> v` back to `u -> v`; returns its vertices.
    pub fn trace(&self, u0: u32, v0: u32) -> Vec<u32> {
        let mut verts = vec![u0];
        let (mut u, mut v) = (u0, v0);
        loop {
            let t = self.next_in_face(u, v);
            if v == u0 && t == v0 {
                break;
            }
            verts.push(v);
            u = v;
            v = t;
            assert!(verts.len() <= 4 * self.adj.len() + 8, "mesh: face walk does not close");
        }
        verts
    }

    /// Check every invariant; returns a description of the first violation.
    ///
    /// * every directed edge has its twin and stars are sorted by angle;
    /// * each live polygon's walk closes, has positive area, and labels its edges;
    /// * every edge is in two polygons, or in one polygon and the outer loop, or (a
    ///   dangling/bridge edge) twice in one face;
    /// * the edges labelled outer form closed walks (the outer loop).
    pub fn check(&self, pts: &[DVec2]) -> Result<(), String> {
        for (u, s) in self.adj.iter().enumerate() {
            for w in s.windows(2) {
                if w[0].angle > w[1].angle {
                    return Err(format!("star of {u} not sorted"));
                }
            }
            for e in s {
                if !self.adj[e.to as usize].iter().any(|b| b.to == u as u32) {
                    return Err(format!("edge {u}->{} has no twin", e.to));
                }
                let expect = pseudo_angle(self.d(pts[e.to as usize], pts[u]));
                if (expect - e.angle).abs() > 1e-9 && (4.0 - (expect - e.angle).abs()) > 1e-9 {
                    return Err(format!("edge {u}->{} has a stale angle", e.to));
                }
            }
        }
        for (id, f) in self.faces() {
            let n = f.verts.len();
            if n < 3 {
                return Err(format!("polygon {id} has {n} sides"));
            }
            if f.area <= 0.0 {
                return Err(format!("polygon {id} has area {}", f.area));
            }
            if !self.walk_closes(&f.verts, pts) {
                return Err(format!("polygon {id} goes around the periodic cell"));
            }
            let walk = self.trace(f.verts[0], f.verts[1]);
            if walk != f.verts {
                return Err(format!("polygon {id} does not match its walk"));
            }
            for i in 0..n {
                let (a, b) = (f.verts[i], f.verts[(i + 1) % n]);
                let lab = self.adj[a as usize][self.index_of(a, b)].face;
                if lab != id {
                    return Err(format!("edge {a}->{b} of polygon {id} is labelled {lab}"));
                }
            }
        }
        // every outer-labelled walk is an outer boundary (clockwise), never a missed polygon
        let mut seen: rustc_hash::FxHashSet<(u32, u32)> = Default::default();
        for (u, s) in self.adj.iter().enumerate() {
            for e in s {
                if e.face != OUTER || seen.contains(&(u as u32, e.to)) {
                    continue;
                }
                let walk = self.trace(u as u32, e.to);
                let n = walk.len();
                for i in 0..n {
                    seen.insert((walk[i], walk[(i + 1) % n]));
                }
                // on a torus the outer region may be an annulus (walks around the cell) or,
                // once the pack wraps both ways, the last void, walked counter-clockwise
                if !self.cell.is_periodic() && self.measure(&walk, pts, &vec![0.0; pts.len()]).0 > 0.0 {
                    return Err(format!("a counter-clockwise walk of {n} edges from {u} is labelled outer"));
                }
            }
        }
        // every directed edge labelled with a live face or OUTER; outer edges walk in
        // closed loops labelled OUTER
        for (u, s) in self.adj.iter().enumerate() {
            for e in s {
                if e.face != OUTER && self.face(e.face).is_none() {
                    return Err(format!("edge {u}->{} labelled with dead face {}", e.to, e.face));
                }
                if e.face == OUTER {
                    let t = self.next_in_face(u as u32, e.to);
                    let lab = self.adj[e.to as usize][self.index_of(e.to, t)].face;
                    if lab != OUTER {
                        return Err(format!("outer loop broken after {u}->{}", e.to));
                    }
                }
            }
        }
        Ok(())
    }

    /// Approximate heap memory in bytes.
    pub fn memory_bytes(&self) -> usize {
        let stars: usize = self
            .adj
            .iter()
            .map(|s| {
                std::mem::size_of::<Star>()
                    + if s.spilled() { s.capacity() * std::mem::size_of::<HalfEdge>() } else { 0 }
            })
            .sum();
        let faces: usize = self
            .faces
            .iter()
            .map(|f| std::mem::size_of::<Option<Face>>() + f.as_ref().map_or(0, |f| f.verts.capacity() * 4))
            .sum();
        stars + faces + self.free.capacity() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri_setup() -> (ContactMesh, Vec<DVec2>, Vec<f64>) {
        // three unit disks mutually tangent
        let pts = vec![DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(1.0, 3f64.sqrt())];
        let radii = vec![1.0; 3];
        let mut m = ContactMesh::new();
        m.add_seed_edge(0, 1, &pts);
        let (host, created) = m.insert_vertex(2, &[0, 1], &pts, &radii);
        assert_eq!(host, OUTER);
        assert_eq!(created.len(), 1);
        (m, pts, radii)
    }

    #[test]
    fn first_triangle() {
        let (m, pts, _) = tri_setup();
        m.check(&pts).unwrap();
        assert_eq!(m.polygon_count(), 1);
        let f = m.face(0).unwrap();
        assert_eq!(f.sides(), 3);
        assert!((f.area - 3f64.sqrt()).abs() < 1e-12);
        // three 60 degree sectors of unit disks: pi/2
        assert!((f.solid - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((f.porosity() - (1.0 - std::f64::consts::FRAC_PI_2 / 3f64.sqrt())).abs() < 1e-12);
        for v in 0..3 {
            assert!(m.is_boundary_vertex(v));
        }
    }

    #[test]
    fn left_hand_rule_walks_a_quad() {
        // square of four unit disks, a quad polygon closed by the fourth
        let pts = vec![DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0), DVec2::new(0.0, 2.0)];
        let radii = vec![1.0; 4];
        let mut m = ContactMesh::new();
        m.add_seed_edge(0, 1, &pts);
        // vertex 2 touching only 1: dangling
        m.insert_vertex(2, &[1], &pts, &radii);
        assert_eq!(m.polygon_count(), 0);
        let (_, created) = m.insert_vertex(3, &[2, 0], &pts, &radii);
        assert_eq!(created.len(), 1);
        let f = m.face(created[0]).unwrap();
        assert_eq!(f.sides(), 4);
        assert!((f.area - 4.0).abs() < 1e-12);
        // counter-clockwise walk
        let pos: Vec<DVec2> = f.verts.iter().map(|&v| pts[v as usize]).collect();
        assert!(crate::geometry::signed_area(&pos) > 0.0);
        m.check(&pts).unwrap();
        // next_in_face keeps the polygon on the left: from 0->1 the walk goes to 2
        assert_eq!(m.next_in_face(0, 1), 2);
    }

    #[test]
    fn split_inside_polygon() {
        // six disks of radius 1.5 on a ring of radius 3 close a hexagon around a hole
        let n = 6;
        let mut pts: Vec<DVec2> = (0..n)
            .map(|i| {
                let a = i as f64 * TAU / n as f64;
                DVec2::new(3.0 * a.cos(), 3.0 * a.sin())
            })
            .collect();
        let mut radii = vec![1.5; n];
        let mut m = ContactMesh::new();
        m.add_seed_edge(0, 1, &pts);
        for i in 2..5u32 {
            m.insert_vertex(i, &[i - 1], &pts, &radii);
        }
        let (host, created) = m.insert_vertex(5, &[4, 0], &pts, &radii);
        assert_eq!(host, OUTER);
        assert_eq!(created.len(), 1);
        assert_eq!(m.face(created[0]).unwrap().sides(), 6);
        m.check(&pts).unwrap();
        let hex = created[0];
        // a hub touching all six splits the hexagon into six triangles
        pts.push(DVec2::ZERO);
        radii.push(1.5);
        let mut cs: SmallVec<[u32; 8]> = (0..6).collect();
        assert_eq!(m.host_and_filter(pts[6], &mut cs, &pts), hex);
        let pv = m.preview(pts[6], hex, &cs, &pts);
        assert!(pv.inside());
        assert_eq!((pv.new_polygons, pv.max_sides), (6, 3));
        let (host, created) = m.insert_vertex(6, &[0, 1, 2, 3, 4, 5], &pts, &radii);
        assert_eq!(host, hex);
        assert_eq!(created.len(), 6);
        assert!(m.face(hex).is_none_or(|f| f.sides() == 3));
        m.check(&pts).unwrap();
        assert_eq!(m.polygon_sides().get(&3), Some(&6));
        assert!(!m.is_boundary_vertex(6));
    }

    #[test]
    fn preview_matches_insertion_on_outer_loop() {
        // chain 0-1-2-3 (an open arc); a disk touching 0 and 3 closes a pentagon
        let pts0 = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(3.0, 3f64.sqrt()),
            DVec2::new(2.0, 2.0 * 3f64.sqrt()),
        ];
        let mut pts = pts0.to_vec();
        let mut radii = vec![1.0; 4];
        let mut m = ContactMesh::new();
        m.add_seed_edge(0, 1, &pts);
        m.insert_vertex(2, &[1], &pts, &radii);
        m.insert_vertex(3, &[2], &pts, &radii);
        // a disk tangent to 0 and 3: both at distance 2 from the point (0, 2 sqrt 3)
        pts.push(DVec2::new(0.0, 2.0 * 3f64.sqrt()));
        radii.push(1.0);
        let mut cs: SmallVec<[u32; 8]> = smallvec::smallvec![3, 0];
        let host = m.host_and_filter(pts[4], &mut cs, &pts);
        assert_eq!(host, OUTER);
        let pv = m.preview(pts[4], host, &cs, &pts);
        assert_eq!((pv.new_polygons, pv.max_sides), (1, 5));
        let (_, created) = m.insert_vertex(4, &[3, 0], &pts, &radii);
        assert_eq!(created.len(), 1);
        assert_eq!(m.face(created[0]).unwrap().sides(), 5);
        m.check(&pts).unwrap();
    }
}
