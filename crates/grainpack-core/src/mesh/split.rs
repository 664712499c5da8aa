//! Splitting a face by a new vertex (seed thesis, section 3.2.2): the disk `w` touches `k`
//! particles on the boundary of one face, and its `k` spokes cut that face into pieces.
//!
//! The pieces are found by walking them from `w`. A bounded face long enough to make
//! those walks costly (the void enclosed by a tile's halo runs around the whole tile) is
//! split by walking the pieces in lockstep: the `k - 1` short ones close first, and the
//! long remainder keeps the host's id, its vertex list spliced from the host's and its
//! area and solid area updated by difference, so an insertion costs the short pieces only.

use super::contact_mesh::{ContactMesh, Face, HalfEdge, PREVIEW_WALK_LIMIT};
use crate::geometry::DVec2;
use smallvec::SmallVec;
use std::f64::consts::PI;

/// Bounded faces with more sides than this are split by splicing (see the module
/// documentation); smaller ones are walked and measured in full, which is as cheap as the
/// bookkeeping of a splice and keeps their area sums exact.
pub const SPLICE_MIN_SIDES: usize = 64;

/// One walk from `w` along a piece of the face being split.
struct Tracer {
    verts: Vec<u32>,
    u: u32,
    v: u32,
    /// `u`'s position relative to `w`, unwrapped along the walk (in a periodic cell).
    rel: DVec2,
    area2: f64,
    done: bool,
}

impl ContactMesh {
    /// Vertex `w`, joined by `spokes` (sorted counter-clockwise, at least two) to vertices
    /// of bounded face `host`, splits it into one polygon per spoke (pushed to `created`,
    /// in spoke order).
    pub(super) fn split_bounded(
        &mut self,
        w: u32,
        host: u32,
        spokes: &[HalfEdge],
        pts: &[DVec2],
        radii: &[f64],
        created: &mut SmallVec<[u32; 4]>,
    ) {
        let host_sides = self.face(host).expect("mesh: host face is live").sides();
        if host_sides <= SPLICE_MIN_SIDES {
            self.free_face(host);
            for e in spokes {
                let verts = self.trace(w, e.to);
                let (area, solid) = self.measure(&verts, pts, radii);
                let id = self.alloc_face(Face { verts, area, solid });
                self.label_cycle(id);
                created.push(id);
            }
            return;
        }
        let k = spokes.len();
        let mut tr: SmallVec<[Tracer; 4]> = spokes
            .iter()
            .map(|e| Tracer { verts: vec![w], u: w, v: e.to, rel: DVec2::ZERO, area2: 0.0, done: false })
            .collect();
        let mut closed = 0;
        while closed < k - 1 {
            for t in tr.iter_mut() {
                if t.done {
                    continue;
                }
                if t.v == w {
                    t.done = true;
                    closed += 1;
                    if closed == k - 1 {
                        break;
                    }
                    continue;
                }
                t.verts.push(t.v);
                let nt = self.next_in_face(t.u, t.v);
                t.u = t.v;
                t.v = nt;
            }
        }
        let rest = tr.iter().position(|t| !t.done).expect("mesh: one piece stays open");
        let (mut area, mut solid) = {
            let f = self.face(host).expect("live");
            let rw = radii[w as usize];
            (f.area, f.solid + PI * rw * rw)
        };
        let mut host_edges = host_sides;
        let mut ids: SmallVec<[u32; 4]> = SmallVec::new();
        for (i, t) in tr.iter_mut().enumerate() {
            if i == rest {
                ids.push(host);
                continue;
            }
            let verts = std::mem::take(&mut t.verts);
            host_edges -= verts.len() - 2;
            let (a, s) = self.measure(&verts, pts, radii);
            area -= a;
            solid -= s;
            let id = self.alloc_face(Face { verts, area: a, solid: s });
            self.label_cycle(id);
            ids.push(id);
        }
        // the remainder: w, then the host's walk from the corner of its spoke's vertex
        // (the directed edge x -> t, unique in the walk) for `host_edges` edges; its edges
        // and both spokes already carry the host's label
        let x = spokes[rest].to;
        let t = self.next_in_face(w, x);
        self.touch_face(host);
        let f = self.faces[host as usize].as_mut().expect("live");
        let verts = splice_from(&f.verts, x, t, host_edges + 1, w);
        *f = Face { verts, area, solid };
        created.extend(ids);
    }

    /// Vertex `w`, joined only to `x` on the boundary of bounded face `host`, hangs in it:
    /// the face keeps its id and gains the edge `x -> w -> x` in its walk.
    pub(super) fn grow_dangling(&mut self, w: u32, x: u32, host: u32, pts: &[DVec2], radii: &[f64]) {
        self.touch_face(host);
        let sides = self.face(host).expect("mesh: host face is live").sides();
        if sides <= SPLICE_MIN_SIDES {
            let verts = self.trace(x, w);
            let (area, solid) = self.measure(&verts, pts, radii);
            self.faces[host as usize] = Some(Face { verts, area, solid });
            return;
        }
        // the walk passes x, w, x, then on along the host from x's corner; the area is the
        // same and w's full turn adds its whole disk to the solid area
        let t = self.next_in_face(w, x);
        let rw = radii[w as usize];
        let f = self.faces[host as usize].as_mut().expect("live");
        let mut verts = Vec::with_capacity(sides + 2);
        verts.push(x);
        verts.extend(splice_from(&f.verts, x, t, sides, w));
        f.verts = verts;
        f.solid += PI * rw * rw;
    }

    /// Vertex `w`, joined by `spokes` (sorted counter-clockwise) to vertices of the outer
    /// region, splits it: the bounded cycles it closes become faces (pushed to
    /// `created`), the rest stays outer.
    pub(super) fn split_outer(
        &mut self,
        w: u32,
        spokes: &[HalfEdge],
        pts: &[DVec2],
        radii: &[f64],
        created: &mut SmallVec<[u32; 4]>,
    ) {
        let k = spokes.len();
        let pw = pts[w as usize];
        // trace the k sector cycles in lockstep; the one closing with
        // negative area (or the last one left) stays the outer region.
        let mut tr: SmallVec<[Tracer; 4]> = spokes
            .iter()
            .map(|e| Tracer { verts: vec![w], u: w, v: e.to, rel: DVec2::ZERO, area2: 0.0, done: false })
            .collect();
        // A walk closing with negative area is (part of) the outer region. More than one
        // happens when the new disk joins two separate clusters of the pack: each partial
        // walk then belongs to the one outer region.
        let mut bounded_done = 0;
        let mut outer_found = false;
        let mut open = k;
        while open > 0 {
            if !outer_found && bounded_done == k - 1 {
                break; // the remaining tracer is the outer loop
            }
            for t in tr.iter_mut() {
                if t.done {
                    continue;
                }
                let (u, v) = (t.u, t.v);
                let rel_v = self.walk_step(t.rel, u, v, pw, pts);
                let rel_u = if self.cell.is_periodic() { t.rel } else { pts[u as usize] - pw };
                t.area2 += rel_u.perp_dot(rel_v);
                t.rel = rel_v;
                if v == w {
                    t.done = true;
                    open -= 1;
                    // a walk around the torus comes back a period away: outer
                    if t.area2 > 0.0 && self.closes(rel_v, DVec2::ZERO) {
                        bounded_done += 1;
                    } else {
                        outer_found = true;
                        t.verts.clear();
                    }
                    continue;
                }
                t.verts.push(v);
                let nt = self.next_in_face(u, v);
                t.u = v;
                t.v = nt;
            }
        }
        for t in tr {
            if !t.done || t.verts.is_empty() {
                continue; // outer loop: its edges keep the OUTER label
            }
            let (area, solid) = self.measure(&t.verts, pts, radii);
            let id = self.alloc_face(Face { verts: t.verts, area, solid });
            self.label_cycle(id);
            created.push(id);
        }
    }
}

impl ContactMesh {
    /// Sides of the largest polygon a disk at `p` touching `contacts` (two or more, on the
    /// boundary of a bounded face of `m` sides) would make, walking from each contact's
    /// corner facing `p` to the next contact, in lockstep: the last walk left open is the
    /// remainder, `m` less the others. `None` when two walks outrun the preview's limit.
    pub(super) fn preview_long_face(&self, p: DVec2, contacts: &[u32], m: usize, pts: &[DVec2]) -> Option<usize> {
        let mut walks: SmallVec<[(u32, u32, usize, bool); 8]> = contacts
            .iter()
            .map(|&x| {
                let (_, kx) = self.sector(x, crate::geometry::pseudo_angle(self.d(p, pts[x as usize])));
                let s = self.star(x);
                (x, s[(kx + s.len() - 1) % s.len()].to, 1, true)
            })
            .collect();
        let (mut open, mut closed_edges, mut max_sides) = (walks.len(), 0usize, 0usize);
        for _ in 0..PREVIEW_WALK_LIMIT {
            for (wi, w) in walks.iter_mut().enumerate() {
                if !w.3 {
                    continue;
                }
                if w.1 != contacts[wi] && contacts.contains(&w.1) {
                    w.3 = false;
                    open -= 1;
                    closed_edges += w.2;
                    max_sides = max_sides.max(w.2 + 2);
                    if open == 1 {
                        let rest = m.checked_sub(closed_edges).filter(|&r| r > 0)?;
                        return Some(max_sides.max(rest + 2));
                    }
                    continue;
                }
                let t = self.next_in_face(w.0, w.1);
                (w.0, w.1, w.2) = (w.1, t, w.2 + 1);
            }
        }
        None
    }

    /// The `depth` vertices after `v` and before it along the face on the left of
    /// `v -> to`, alternately, appended to `out[start..]` without repetition (and never
    /// `v`): a corner's neighbourhood on a long polygon, by walking it.
    pub(super) fn corner_neighbours(&self, v: u32, to: u32, depth: usize, out: &mut Vec<u32>, start: usize) {
        let (mut fu, mut fv) = (v, to);
        // the edge before `v -> to` in the walk comes from the neighbour counter-clockwise
        // after `to` at `v`
        let (mut bu, mut bv) = (self.ccw_after(v, to), v);
        for d in 1..=depth {
            if d > 1 {
                let t = self.next_in_face(fu, fv);
                (fu, fv) = (fv, t);
                let q = self.ccw_after(bu, bv);
                (bu, bv) = (q, bu);
            }
            for u in [fv, bu] {
                if u != v && !out[start..].contains(&u) {
                    out.push(u);
                }
            }
        }
    }

    /// The neighbour of `v` immediately counter-clockwise after `to`.
    #[inline]
    fn ccw_after(&self, v: u32, to: u32) -> u32 {
        let s = self.star(v);
        s[(self.index_of(v, to) + 1) % s.len()].to
    }
}

/// `[w]` followed by `len` vertices of the cyclic walk `walk`, starting at the position of
/// its directed edge `x -> t`.
fn splice_from(walk: &[u32], x: u32, t: u32, len: usize, w: u32) -> Vec<u32> {
    let n = walk.len();
    let i = (0..n)
        .find(|&i| walk[i] == x && walk[(i + 1) % n] == t)
        .expect("mesh: the spoke's corner is on the host's walk");
    let mut out = Vec::with_capacity(len + 1);
    out.push(w);
    out.extend(walk[i..].iter().chain(&walk[..i]).take(len).copied());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::contact_mesh::STAR_FACE_SIDES;
    use std::f64::consts::TAU;

    /// A ring of `n` touching unit disks closed into one polygon of `n` sides.
    fn ring(n: usize) -> (ContactMesh, Vec<DVec2>, Vec<f64>) {
        let rr = 1.0 / (PI / n as f64).sin();
        let pts: Vec<DVec2> = (0..n)
            .map(|i| {
                let a = i as f64 * TAU / n as f64;
                DVec2::new(rr * a.cos(), rr * a.sin())
            })
            .collect();
        let radii = vec![1.0; n];
        let mut m = ContactMesh::new();
        m.add_seed_edge(0, 1, &pts);
        for i in 2..n as u32 {
            let cs: &[u32] = if i as usize == n - 1 { &[i - 1, 0] } else { &[i - 1] };
            m.insert_vertex(i, cs, &pts, &radii);
        }
        assert_eq!(m.polygon_count(), 1);
        (m, pts, radii)
    }

    fn assert_measures_exact(m: &ContactMesh, pts: &[DVec2], radii: &[f64]) {
        m.check(pts).unwrap();
        for (id, f) in m.faces() {
            let (a, s) = m.measure(&f.verts, pts, radii);
            assert!((a - f.area).abs() <= 1e-9 * a.abs().max(1.0), "area of {id}: {} vs {a}", f.area);
            assert!((s - f.solid).abs() <= 1e-9 * s.abs().max(1.0), "solid of {id}: {} vs {s}", f.solid);
        }
    }

    #[test]
    fn long_faces_split_by_splice_match_a_full_walk() {
        let n = 3 * SPLICE_MIN_SIDES;
        let (mut m, mut pts, mut radii) = ring(n);
        let host = m.faces().next().unwrap().0;
        let rr = pts[0].length();
        // disks just inside the ring, each touching two neighbours of it (a triangle
        // and the shrunk remainder), then one hanging from a single ring disk
        for (j, i) in [0usize, 10, 50, 100].into_iter().enumerate() {
            let a = (i as f64 + 0.5) * TAU / n as f64;
            let p = DVec2::new(a.cos(), a.sin()) * (rr - 3f64.sqrt() * 0.999);
            pts.push(p);
            radii.push(1.0);
            let w = (n + j) as u32;
            let (h, created) = m.insert_vertex(w, &[i as u32, (i as u32 + 1) % n as u32], &pts, &radii);
            assert_eq!(h, host);
            assert_eq!(created.len(), 2);
            assert!(created.contains(&host), "the remainder keeps the host's id");
            assert_measures_exact(&m, &pts, &radii);
        }
        let before = m.face(host).unwrap().sides();
        let a = 150.0 * TAU / n as f64;
        pts.push(DVec2::new(a.cos(), a.sin()) * (rr - 2.0));
        radii.push(1.0);
        let w = (n + 4) as u32;
        let (h, created) = m.insert_vertex(w, &[150], &pts, &radii);
        assert_eq!((h, created.len()), (host, 0));
        assert_eq!(m.face(host).unwrap().sides(), before + 2);
        assert_measures_exact(&m, &pts, &radii);
        // a hub touching three ring disks far apart: three long pieces
        pts.push(DVec2::ZERO);
        radii.push(rr - 1.0);
        let hub = (n + 5) as u32;
        let (_, created) = m.insert_vertex(hub, &[20, 80, 170], &pts, &radii);
        assert_eq!(created.len(), 3);
        assert_measures_exact(&m, &pts, &radii);
        assert_eq!(m.polygon_count(), 4 + 3);
    }

    #[test]
    fn journal_rolls_back_a_splice() {
        let n = 2 * SPLICE_MIN_SIDES;
        let (mut m, mut pts, mut radii) = ring(n);
        let saved = m.clone();
        let rr = pts[0].length();
        let a = 0.5 * TAU / n as f64;
        pts.push(DVec2::new(a.cos(), a.sin()) * (rr - 3f64.sqrt() * 0.999));
        radii.push(1.0);
        m.begin_journal();
        m.insert_vertex(n as u32, &[0, 1], &pts, &radii);
        assert_eq!(m.polygon_count(), 2);
        m.rollback();
        assert_eq!(m, saved);
    }

    #[test]
    fn previews_and_stars_of_long_faces_walk_from_the_corner() {
        let n = 3 * SPLICE_MIN_SIDES;
        let (m, pts, _) = ring(n);
        let host = m.faces().next().unwrap().0;
        // the hub position: every ring disk faces it; gaps 60, 90 and 42 edges
        let pv = m.preview(DVec2::ZERO, host, &[20, 80, 170], &pts);
        assert_eq!((pv.new_polygons, pv.max_sides), (3, 92));
        let pv = m.preview(DVec2::ZERO, host, &[0, 1], &pts);
        assert_eq!(pv.max_sides, n + 1);
        // the vertex star of a ring disk: by the walk, as the scan of the polygon gives it
        let f = m.face(host).unwrap();
        for v in [0u32, 5, n as u32 - 1] {
            let mut star = Vec::new();
            m.vertex_star(v, &mut star);
            let mut want: Vec<u32> = m.star(v).iter().map(|e| e.to).collect();
            let i = f.verts.iter().position(|&u| u == v).unwrap();
            for d in 1..=STAR_FACE_SIDES / 2 {
                for u in [f.verts[(i + d) % n], f.verts[(i + n - d) % n]] {
                    if !want.contains(&u) {
                        want.push(u);
                    }
                }
            }
            assert_eq!(star, want, "star of {v}");
        }
    }
}
