//! The discrete signed distance field of a triangle mesh with closest triangles: the
//! paper's `D_Ω`. Each node of a regular grid stores its signed distance and, within a
//! narrow band about the surface, the index of its closest triangle. A query near the
//! surface evaluates the exact distance to the closest triangles of the eight corners of
//! its cell (a closest-point transform: exact wherever one of them is the true closest
//! triangle, which holds in the band) and signs it with the angle-weighted pseudo-normal of
//! the closest feature; far from the surface it interpolates the nodes trilinearly.
//!
//! Build, all in parallel over z-slabs of the grid (rayon; each slab is written by one task
//! only, triangles are visited in index order, so the field does not depend on the number
//! of threads):
//! 1. band: every triangle visits the nodes of its bounding box grown by the band width and
//!    keeps the nearest triangle per node (exact point-triangle distances);
//! 2. far field: a two-pass 3x3x3 chamfer propagation of the band distances (about 2% error,
//!    only used where the surface is farther than the band, i.e. farther than any particle
//!    radius needs);
//! 3. sign ([`InsideTest`]): closed meshes by the parity of ray crossings along grid rows
//!    (x lines, nudged off vertices and edges); closed meshes whose parts overlap by the
//!    signed count of those crossings (their winding number: the union of the parts); open
//!    meshes by the generalized winding number, with the surfaces that close their holes
//!    (where the winding number crosses 1/2 away from every triangle) as walls too.

use super::{add, cross, dot, norm, normalized, scale, sub, winding_number, Domain3, TriMesh, TriangleFeature};
mod build;

use crate::geometry::{PieceHint, PIECE_HINT_MAX};
use build::{chamfer, pseudo_normals, z_ordered};
use rayon::prelude::*;
use serde::Serialize;

const NO_TRI: u32 = u32::MAX;

/// A triangle's squared distance from a point, its index, closest point and feature.
type Closest = (f64, u32, [f64; 3], TriangleFeature);
/// A hint of [`MeshSdf::nearest_of_moved`] names the triangles within this share of the
/// nearest one's distance beyond it.
pub const HINT_GAP_REL: f64 = 1e-2;
/// Margin of [`Domain3::distance_floor`] below the interpolated distance, in cells.
const FLOOR_MARGIN_CELLS: f64 = 3.0;
/// Largest band half-width in cells: beyond it the chamfer distance is used.
pub const MAX_BAND_CELLS: f64 = 8.0;
/// Smallest band half-width in cells.
pub const MIN_BAND_CELLS: f64 = 2.0;
/// Within this many cells of the surface a query is signed by the closest feature's
/// pseudo-normal, beyond by the interpolated node signs.
pub const PSEUDO_SIGN_CELLS: f64 = 0.5;
/// Two neighbouring nodes of opposite signs whose distances from the triangles add up to
/// more than `(1 + HOLE_EXPLAINED_SLACK)` cells have no triangle between them: the sign
/// changed across a hole.
const HOLE_EXPLAINED_SLACK: f64 = 1e-3;
/// A hole's closing surface is taken this many cells nearer than the nodes where the sign
/// changes across it: they are within a cell diagonal of it, and the interpolation of the
/// distance between nodes errs by up to half a diagonal more.
pub const HOLE_MARGIN_CELLS: f64 = 3.0;
/// Ray nudges of the parity sign test, in cells (irrational-looking so that a ray meets
/// no vertex or edge of a mesh built on a lattice).
const RAY_NUDGE: [f64; 2] = [1.234_567_1e-4, 7.654_321_3e-5];

/// Timings and sizes of a field build.
#[derive(Debug, Clone, Default, Serialize)]
pub struct SdfBuildStats {
    pub nodes: [usize; 3],
    pub cell: f64,
    pub band: f64,
    pub band_nodes: usize,
    pub time_band_s: f64,
    pub time_far_s: f64,
    pub time_sign_s: f64,
    /// Nodes at the surfaces that close the mesh's holes (0 for a closed mesh).
    pub hole_nodes: usize,
}

/// How a mesh's field tells inside from outside.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InsideTest {
    /// Parity of ray crossings, and the closest feature's pseudo-normal at the surface: a
    /// closed mesh (where its parts overlap, the overlap counts as outside).
    RayParity,
    /// Signed count of ray crossings, the winding number of a closed oriented mesh, at
    /// least one: the union of the parts of a closed mesh whose parts overlap.
    SignedCrossings,
    /// Generalized winding number at least 1/2, the holes' closing surfaces as walls: an
    /// open mesh (whatever its parts do).
    GeneralizedWinding,
}

/// Signed distance field of a triangle mesh, closed or not.
pub struct MeshSdf {
    mesh: TriMesh,
    origin: [f64; 3],
    h: f64,
    n: [usize; 3],
    sd: Vec<f32>,
    tri: Vec<u32>,
    /// Per triangle: unit face normal and the pseudo-normals of its three edges.
    face_n: Vec<[f64; 3]>,
    edge_n: Vec<[[f64; 3]; 3]>,
    vert_n: Vec<[f64; 3]>,
    closed: bool,
    /// Per node the distance to the surfaces that close the mesh's holes, less
    /// [`HOLE_MARGIN_CELLS`]; empty where no sign change needs one.
    hole: Vec<f32>,
    /// Whether [`Domain3::pieces_within`] offers triangles (see [`MeshSdf::set_wall_lists`]).
    wall_lists: bool,
    volume: f64,
    max_distance: f64,
    /// The mesh's bounding box, kept: the exact search and `bounding_box` are on the
    /// relaxation's hot path, and recomputing it from the vertices (as every wall query
    /// near a mesh once did) cost a bunny relaxation nearly all of its time.
    bounds: ([f64; 3], [f64; 3]),
    /// Per triangle its three vertices, side by side: the wall queries read a few
    /// triangles each, and one 72-byte read beats four scattered ones.
    corners: Vec<[[f64; 3]; 3]>,
    /// Per triangle a ball around it (centroid, farthest vertex): a triangle whose ball is
    /// farther than the nearest one found so far is skipped.
    balls: Vec<([f64; 3], f64)>,
    /// Triangles by bucket (compressed rows) for exact distances near the surface.
    bucket: f64,
    bn: [usize; 3],
    bstart: Vec<u32>,
    btris: Vec<u32>,
    pub stats: SdfBuildStats,
}

impl MeshSdf {
    /// Build the field of `mesh` (already checked and oriented outward) with `cells` grid
    /// cells along the longest side of its bounding box; `band` is the distance up to which
    /// closest triangles are kept exactly (clamped to 2-8 cells). `closed` selects the sign
    /// test (parity for closed meshes, winding number otherwise).
    pub fn build(mesh: TriMesh, cells: usize, band: f64, closed: bool) -> MeshSdf {
        let test = if closed { InsideTest::RayParity } else { InsideTest::GeneralizedWinding };
        MeshSdf::build_with(mesh, cells, band, test)
    }

    /// As [`MeshSdf::build`], with the sign decided by `test`.
    pub fn build_with(mesh: TriMesh, cells: usize, band: f64, test: InsideTest) -> MeshSdf {
        let closed = test == InsideTest::RayParity;
        let volume = mesh.signed_volume().abs();
        let mesh = z_ordered(mesh);
        let (lo, hi) = mesh.bounds();
        let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        let h = ext / cells.max(4) as f64;
        let band = band.clamp(MIN_BAND_CELLS * h, MAX_BAND_CELLS * h);
        let pad = 2;
        let mut origin = [0.0; 3];
        let mut n = [0usize; 3];
        for a in 0..3 {
            origin[a] = lo[a] - pad as f64 * h;
            n[a] = ((hi[a] - lo[a]) / h).ceil() as usize + 1 + 2 * pad;
        }
        let (face_n, edge_n, vert_n) = pseudo_normals(&mesh);
        let mut f = MeshSdf {
            volume,
            bounds: (lo, hi),
            corners: mesh.triangles.iter().map(|t| t.map(|i| mesh.vertices[i as usize])).collect(),
            balls: mesh
                .triangles
                .iter()
                .map(|t| {
                    let v = t.map(|i| mesh.vertices[i as usize]);
                    let c = scale(add(add(v[0], v[1]), v[2]), 1.0 / 3.0);
                    (c, v.iter().map(|&q| norm(sub(q, c))).fold(0.0, f64::max))
                })
                .collect(),
            mesh,
            origin,
            h,
            n,
            sd: Vec::new(),
            tri: Vec::new(),
            face_n,
            edge_n,
            vert_n,
            closed,
            hole: Vec::new(),
            wall_lists: closed,
            max_distance: 0.0,
            bucket: 0.0,
            bn: [0; 3],
            bstart: Vec::new(),
            btris: Vec::new(),
            stats: SdfBuildStats { nodes: n, cell: h, band, ..Default::default() },
        };
        let t0 = std::time::Instant::now();
        let (mut dist, tri) = f.band_pass(band);
        f.stats.band_nodes = tri.iter().filter(|&&t| t != NO_TRI).count();
        f.stats.time_band_s = t0.elapsed().as_secs_f64();
        let t1 = std::time::Instant::now();
        chamfer(&mut dist, n, h);
        f.stats.time_far_s = t1.elapsed().as_secs_f64();
        let t2 = std::time::Instant::now();
        let inside = match test {
            InsideTest::RayParity => f.parity_sign(false),
            InsideTest::SignedCrossings => f.parity_sign(true),
            InsideTest::GeneralizedWinding => f.winding_sign(),
        };
        if test == InsideTest::GeneralizedWinding {
            f.hole = f.hole_walls(&dist, &inside);
            f.stats.hole_nodes = f.hole.iter().filter(|&&d| d <= 0.0).count();
        }
        f.stats.time_sign_s = t2.elapsed().as_secs_f64();
        f.sd = if f.hole.is_empty() {
            dist.iter().zip(&inside).map(|(&d, &i)| if i { d } else { -d }).collect()
        } else {
            dist.iter().zip(&inside).zip(&f.hole).map(|((&d, &i), &w)| if i { d.min(w) } else { -d }).collect()
        };
        f.max_distance = f.sd.iter().copied().fold(0.0f32, f32::max) as f64;
        f.tri = tri;
        f.build_buckets(2.0 * h);
        f
    }

    /// Bucket every triangle into the cells of side `cell` that its bounding box meets.
    fn build_buckets(&mut self, cell: f64) {
        let (lo, hi) = self.bounds;
        let bn: [usize; 3] = std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).ceil() as usize).max(1));
        let key = |x: f64, a: usize| (((x - lo[a]) / cell).floor().max(0.0) as usize).min(bn[a] - 1);
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (t, tr) in self.mesh.triangles.iter().enumerate() {
            let v: Vec<[f64; 3]> = tr.iter().map(|&i| self.mesh.vertices[i as usize]).collect();
            let r: [(usize, usize); 3] = std::array::from_fn(|a| {
                let mn = v.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min);
                let mx = v.iter().map(|p| p[a]).fold(f64::NEG_INFINITY, f64::max);
                (key(mn, a), key(mx, a))
            });
            for k in r[2].0..=r[2].1 {
                for j in r[1].0..=r[1].1 {
                    for i in r[0].0..=r[0].1 {
                        pairs.push((((k * bn[1] + j) * bn[0] + i) as u32, t as u32));
                    }
                }
            }
        }
        pairs.sort_unstable();
        let total = bn[0] * bn[1] * bn[2];
        let mut start = vec![0u32; total + 1];
        for &(b, _) in &pairs {
            start[b as usize + 1] += 1;
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        self.btris = pairs.into_iter().map(|p| p.1).collect();
        self.bstart = start;
        self.bn = bn;
        self.bucket = cell;
    }

    /// Calls `visit(triangle, squared distance, closest point, feature)` for every
    /// triangle within `reach` of `p`, bucket by bucket (a triangle in several buckets is
    /// visited once for each).
    fn for_each_within(&self, p: [f64; 3], reach: f64, mut visit: impl FnMut(u32, f64, [f64; 3], TriangleFeature)) {
        let lo = self.bounds.0;
        let cell = self.bucket;
        let rng = |a: usize| -> Option<(usize, usize)> {
            let l = ((p[a] - reach - lo[a]) / cell).floor();
            let u = ((p[a] + reach - lo[a]) / cell).floor();
            if u < 0.0 || l > (self.bn[a] - 1) as f64 {
                return None;
            }
            Some((l.max(0.0) as usize, (u as usize).min(self.bn[a] - 1)))
        };
        let (Some(ri), Some(rj), Some(rk)) = (rng(0), rng(1), rng(2)) else {
            return;
        };
        let reach2 = reach * reach;
        for k in rk.0..=rk.1 {
            for j in rj.0..=rj.1 {
                let row = (k * self.bn[1] + j) * self.bn[0];
                let s = self.bstart[row + ri.0] as usize;
                let e = self.bstart[row + ri.1 + 1] as usize;
                for &t in &self.btris[s..e] {
                    let (a, b, c) = self.tri_verts(t);
                    let (q, f) = super::closest_point_on_triangle(p, a, b, c);
                    let v = sub(p, q);
                    let d2 = dot(v, v);
                    if d2 <= reach2 {
                        visit(t, d2, q, f);
                    }
                }
            }
        }
    }

    /// The exact closest triangle among those within `reach` of `p`: (squared distance,
    /// triangle, closest point, feature), if any.
    fn exact_closest(&self, p: [f64; 3], reach: f64) -> Option<(f64, u32, [f64; 3], TriangleFeature)> {
        let mut best: Option<(f64, u32, [f64; 3], TriangleFeature)> = None;
        self.for_each_within(p, reach, |t, d2, q, f| {
            if best.is_none_or(|bb| d2 < bb.0 || (d2 == bb.0 && t < bb.1)) {
                best = Some((d2, t, q, f));
            }
        });
        best
    }

    /// Every triangle within `reach` of `p` and within `slack` of the nearest one's
    /// distance (exact point-triangle distances over the buckets the ball meets), into
    /// `out` nearest first (ties in index order), each once, and their distances from `p`
    /// into `dist`. (With `slack` = ∞: all triangles within `reach`.)
    pub fn triangles_within(&self, p: [f64; 3], reach: f64, slack: f64, out: &mut Vec<u32>, dist: &mut Vec<f64>) {
        let mut found: Vec<(u32, f64)> = Vec::new();
        self.for_each_within(p, reach, |t, d2, _, _| found.push((t, d2.sqrt())));
        let nearest = found.iter().map(|f| f.1).fold(f64::INFINITY, f64::min);
        found.retain(|f| f.1 <= nearest + slack);
        // a triangle is in every bucket its box meets (the same distance each time, so its
        // copies end up side by side)
        found.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        found.dedup_by_key(|f| f.0);
        out.clear();
        out.extend(found.iter().map(|f| f.0));
        dist.clear();
        dist.extend(found.iter().map(|f| f.1));
    }

    /// The signed distance and gradient to the nearest of `tris`, signed by the
    /// angle-weighted pseudo-normal of its closest feature where it is nearer than
    /// `signed_within` (positive beyond: the caller knows `p` is inside there): exact (sign
    /// included, on a closed mesh) whenever the mesh's closest triangle to `p` is among them.
    /// Of equally near triangles, the lowest index.
    pub fn nearest_of(&self, p: [f64; 3], tris: &[u32], signed_within: f64) -> Option<(f64, [f64; 3])> {
        let mut best: Option<Closest> = None;
        for &t in tris {
            if let Some(bb) = best {
                // (a margin far above rounding: a skipped triangle is surely farther)
                let (c, r) = self.balls[t as usize];
                let lower = norm(sub(p, c)) - r;
                if lower > 0.0 && lower * lower > bb.0 * (1.0 + 1e-9) + 1e-300 {
                    continue;
                }
            }
            let c = self.closest_of(p, t);
            // (ties to the lowest index, whatever the order of `tris`: triangles that share
            // the closest edge or corner are equally near)
            if best.is_none_or(|bb| c.0 < bb.0 || (c.0 == bb.0 && t < bb.1)) {
                best = Some(c);
            }
        }
        Some(self.signed_closest(p, best?, signed_within))
    }

    /// [`MeshSdf::nearest_of`] from a point `p` within `moved` of the point `q0` at which
    /// `tris` were `built[k]` away, nearest first (as [`MeshSdf::triangles_within`] gives
    /// them), with a `hint` from the last search of the same list. The same answer as
    /// `nearest_of`, to the bit: the nearest, the lowest index among equally near ones.
    ///
    /// Where the few triangles the hint names are still nearer than the others can have
    /// come since (the distance is 1-Lipschitz), only they are measured. Otherwise triangle
    /// `k` is at least `built[k] - moved` from `p`: after the one nearest to `q0`, only
    /// those that bound allows are measured, up to the first triangle farther than
    /// [`HINT_GAP_REL`] beyond the nearest, and the hint is renewed with those nearer (at
    /// most [`PIECE_HINT_MAX`]: two at an edge, a fan at a corner). (The wall lists ask
    /// this at every step for every sphere at the wall; with a list of tens of triangles,
    /// measuring each one was three quarters of a relaxation of spheres a few triangles
    /// wide, and on the bunny the lists hold 19 triangles on average. A sphere at a mesh
    /// wall moves far less per step than the hint's gap.)
    ///
    /// `built` must be in ascending order (checked in debug builds).
    pub fn nearest_of_moved(
        &self,
        p: [f64; 3],
        tris: &[u32],
        built: &[f64],
        moved: f64,
        signed_within: f64,
        hint: &mut PieceHint<3>,
    ) -> Option<(f64, [f64; 3])> {
        debug_assert_eq!(tris.len(), built.len());
        debug_assert!(built.windows(2).all(|w| w[0] <= w[1]), "pieces nearest first");
        let lower = hint.clear - norm(sub(p, hint.at));
        if hint.count > 0 && lower > 0.0 {
            let named = &hint.near[..hint.count as usize];
            let mut best = self.closest_of(p, tris[named[0] as usize]);
            for &k in &named[1..] {
                let c = self.closest_of(p, tris[k as usize]);
                if (c.0, c.1) < (best.0, best.1) {
                    best = c;
                }
            }
            // (the margin of `nearest_of`'s ball test: every triangle not named is surely
            // farther, so the nearest named one is the one the search finds)
            if lower * lower > best.0 * (1.0 + 1e-9) + 1e-300 {
                return Some(self.signed_closest(p, best, signed_within));
            }
        }
        // the nearest triangles so far, ascending (ties by index), with their places in
        // the list; past the hint's gap from the first, one is enough
        let first = (self.closest_of(p, *tris.first()?), 0u32);
        let mut top = [first; PIECE_HINT_MAX + 1];
        let mut n = 1;
        let mut cut = f64::INFINITY;
        for (k, (&t, &d0)) in tris.iter().zip(built).enumerate().skip(1) {
            let lower = d0 - moved;
            let m = hint_cut(&top[..n]);
            // (the margin of `nearest_of`'s ball test: a skipped triangle is surely
            // farther than the first the hint leaves out, and so is every one after it)
            if m < n && lower > 0.0 && lower * lower > top[m].0 .0 * (1.0 + 1e-9) + 1e-300 {
                cut = lower;
                break;
            }
            let c = self.closest_of(p, t);
            let at = top[..n].partition_point(|e| (e.0 .0, e.0 .1) < (c.0, c.1));
            if at <= PIECE_HINT_MAX {
                n = (n + 1).min(PIECE_HINT_MAX + 1);
                top.copy_within(at..n - 1, at + 1);
                top[at] = (c, k as u32);
            }
        }
        let m = hint_cut(&top[..n]);
        let clear = if m < n { top[m].0 .0.sqrt().min(cut) } else { cut };
        let mut near = [0; PIECE_HINT_MAX];
        for (slot, e) in near.iter_mut().zip(&top[..m.min(n)]) {
            *slot = e.1;
        }
        *hint = PieceHint { at: p, near, count: m.min(n) as u32, clear };
        Some(self.signed_closest(p, top[0].0, signed_within))
    }

    /// Squared distance, index, closest point and feature of triangle `t` from `p`.
    #[inline]
    fn closest_of(&self, p: [f64; 3], t: u32) -> Closest {
        let (a, b, c) = self.tri_verts(t);
        let (q, f) = super::closest_point_on_triangle(p, a, b, c);
        let v = sub(p, q);
        (dot(v, v), t, q, f)
    }

    /// The signed distance and gradient from `p` to its closest triangle `best` (signed by
    /// the pseudo-normal within `signed_within`, positive beyond).
    #[inline]
    fn signed_closest(&self, p: [f64; 3], best: Closest, signed_within: f64) -> (f64, [f64; 3]) {
        let (d2, t, q, f) = best;
        let d = d2.sqrt();
        let v = sub(p, q);
        let sign = if d > signed_within {
            1.0
        } else if self.closed {
            self.pseudo_sign(t, f, v)
        } else {
            // crossing parts or holes: the pseudo-normals of buried surfaces contradict
            // the winding number, which signs the nodes
            self.node_sign(p)
        };
        let g = if d > 1e-12 * self.h { scale(v, sign / d) } else { scale(self.face_n[t as usize], -1.0) };
        (sign * d, g)
    }

    /// Offer (or not) the mesh's triangles to the relaxation's wall lists, which sign by the
    /// closest feature's pseudo-normal at any distance (ray parity), or by the nodes' signs
    /// (winding number). On by default for closed meshes; a mesh whose parts overlap and
    /// that is signed by ray parity, which the pseudo-normals of buried surfaces
    /// contradict, is packed with the grid queries, and so is a mesh whose holes need
    /// closing surfaces (they are no triangles, and the lists hold triangles only).
    pub fn set_wall_lists(&mut self, on: bool) {
        self.wall_lists = on && self.hole.is_empty();
    }

    /// The sign of the interpolated node distances at `p` (1 inside, -1 outside).
    #[inline]
    fn node_sign(&self, p: [f64; 3]) -> f64 {
        if self.trilinear(p).0 >= 0.0 {
            1.0
        } else {
            -1.0
        }
    }

    /// The signed distance and gradient, exact wherever the surface is within the reach of
    /// the grid's estimate (which never underestimates the distance to the surface).
    pub fn exact_distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        self.exact_within(p, f64::INFINITY)
    }

    /// As [`MeshSdf::exact_distance_gradient`], searching triangles only up to `reach`:
    /// exact whenever the surface is nearer than `reach`, the grid's answer otherwise.
    pub fn exact_within(&self, p: [f64; 3], reach: f64) -> (f64, [f64; 3]) {
        let (dg, gg) = self.distance_gradient(p);
        let reach = (dg.abs() + 1e-9 * self.h).min(reach);
        match self.exact_closest(p, reach) {
            Some((d2, t, q, f)) => {
                let d = d2.sqrt();
                let v = sub(p, q);
                let sign = if self.closed && d < PSEUDO_SIGN_CELLS * self.h {
                    self.pseudo_sign(t, f, v)
                } else if self.trilinear(p).0 >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                let g = if d > 1e-12 * self.h { scale(v, sign / d) } else { scale(self.face_n[t as usize], -1.0) };
                self.capped_by_holes(p, (sign * d, g))
            }
            None => (dg, gg),
        }
    }

    /// The mesh the field was built from.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }
    /// Grid spacing.
    pub fn cell(&self) -> f64 {
        self.h
    }
    /// Largest signed distance on a node (about the radius of the largest inscribed ball).
    pub fn max_distance(&self) -> f64 {
        self.max_distance
    }

    /// Whether `p` lies in the grid's box (short of its last node: where it interpolates).
    #[inline]
    fn inside_grid(&self, p: [f64; 3]) -> bool {
        (0..3).all(|a| {
            let x = (p[a] - self.origin[a]) / self.h;
            x >= 0.0 && x < (self.n[a] - 1) as f64
        })
    }

    #[inline]
    fn idx(&self, i: usize, j: usize, k: usize) -> usize {
        (k * self.n[1] + j) * self.n[0] + i
    }
    #[inline]
    fn node(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        [self.origin[0] + i as f64 * self.h, self.origin[1] + j as f64 * self.h, self.origin[2] + k as f64 * self.h]
    }
    fn tri_verts(&self, t: u32) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let [a, b, c] = self.corners[t as usize];
        (a, b, c)
    }
    /// Grid index range `[lo, hi]` along axis `a` of the nodes in `[x0, x1]`, if any.
    fn range(&self, a: usize, x0: f64, x1: f64) -> Option<(usize, usize)> {
        let l = ((x0 - self.origin[a]) / self.h).ceil().max(0.0);
        let u = ((x1 - self.origin[a]) / self.h).floor().min((self.n[a] - 1) as f64);
        (l <= u).then_some((l as usize, u as usize))
    }

    /// Trilinear interpolation of the node distances and their gradient.
    fn trilinear(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        self.trilinear_of(&self.sd, p)
    }

    /// `(d, g)` from the triangles, or the holes' closing surfaces where they are nearer
    /// (inside points only: they bound the inside, not the outside).
    #[inline]
    fn capped_by_holes(&self, p: [f64; 3], dg: (f64, [f64; 3])) -> (f64, [f64; 3]) {
        if self.hole.is_empty() || dg.0 <= 0.0 {
            return dg;
        }
        let (w, g) = self.trilinear_of(&self.hole, p);
        if w < dg.0 {
            (w, g)
        } else {
            dg
        }
    }

    /// Trilinear interpolation of the node values `grid` and their gradient.
    fn trilinear_of(&self, grid: &[f32], p: [f64; 3]) -> (f64, [f64; 3]) {
        let mut c = [0usize; 3];
        let mut f = [0.0; 3];
        for a in 0..3 {
            let x = ((p[a] - self.origin[a]) / self.h).clamp(0.0, (self.n[a] - 1) as f64 - 1e-9);
            c[a] = x.floor() as usize;
            f[a] = x - c[a] as f64;
        }
        let v = |di: usize, dj: usize, dk: usize| grid[self.idx(c[0] + di, c[1] + dj, c[2] + dk)] as f64;
        let (c000, c100, c010, c110) = (v(0, 0, 0), v(1, 0, 0), v(0, 1, 0), v(1, 1, 0));
        let (c001, c101, c011, c111) = (v(0, 0, 1), v(1, 0, 1), v(0, 1, 1), v(1, 1, 1));
        let (fx, fy, fz) = (f[0], f[1], f[2]);
        let l = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let x00 = l(c000, c100, fx);
        let x10 = l(c010, c110, fx);
        let x01 = l(c001, c101, fx);
        let x11 = l(c011, c111, fx);
        let y0 = l(x00, x10, fy);
        let y1 = l(x01, x11, fy);
        let d = l(y0, y1, fz);
        let gx = l(l(c100 - c000, c110 - c010, fy), l(c101 - c001, c111 - c011, fy), fz);
        let gy = l(x10 - x00, x11 - x01, fz);
        let gz = y1 - y0;
        (d, normalized([gx, gy, gz]))
    }

    /// The sign of `p - q` against the pseudo-normal of feature `feat` of triangle `t`.
    fn pseudo_sign(&self, t: u32, feat: TriangleFeature, v: [f64; 3]) -> f64 {
        let n = match feat {
            TriangleFeature::Face => self.face_n[t as usize],
            TriangleFeature::Edge(k) => self.edge_n[t as usize][k as usize],
            TriangleFeature::Vertex(k) => self.vert_n[self.mesh.triangles[t as usize][k as usize] as usize],
        };
        // outward normals: inside when p - q points against the normal
        if dot(v, n) <= 0.0 {
            1.0
        } else {
            -1.0
        }
    }
}

/// How many of the nearest triangles `top` (ascending, at least one) a hint names: those
/// within [`HINT_GAP_REL`] of the first, at most [`PIECE_HINT_MAX`] (`top.len()` when all
/// of them are: then the search has not yet seen one to leave out).
fn hint_cut(top: &[(Closest, u32)]) -> usize {
    let far = top[0].0 .0 * (1.0 + HINT_GAP_REL).powi(2);
    top.iter().position(|e| e.0 .0 > far).unwrap_or(top.len()).min(PIECE_HINT_MAX)
}

impl Domain3 for MeshSdf {
    fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.distance_gradient(p).0
    }

    fn distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let x = (p[a] - self.origin[a]) / self.h;
            if !(x >= 0.0 && x < (self.n[a] - 1) as f64) {
                // off the grid: the mesh is far; distance to the grid box, pointing back
                let (d, g) = self.trilinear(p);
                let lo = self.origin;
                let hi = [
                    lo[0] + (self.n[0] - 1) as f64 * self.h,
                    lo[1] + (self.n[1] - 1) as f64 * self.h,
                    lo[2] + (self.n[2] - 1) as f64 * self.h,
                ];
                let q = [p[0].clamp(lo[0], hi[0]), p[1].clamp(lo[1], hi[1]), p[2].clamp(lo[2], hi[2])];
                let off = norm(sub(p, q));
                return (d.min(0.0) - off, if off > 0.0 { normalized(sub(q, p)) } else { g });
            }
            c[a] = x.floor() as usize;
        }
        let mut best = f64::INFINITY;
        let mut best_t = NO_TRI;
        let mut best_q = p;
        let mut best_f = TriangleFeature::Face;
        // candidates: the closest triangles of the 3x3x3 nodes around the nearest node
        let mut seen = [NO_TRI; 27];
        let mut ns = 0;
        let mut near = [0usize; 3];
        for a in 0..3 {
            let x = (p[a] - self.origin[a]) / self.h;
            near[a] = (x.round() as usize).clamp(1, self.n[a] - 2);
        }
        for m in 0..27 {
            let (di, dj, dk) = (m % 3, (m / 3) % 3, m / 9);
            let t = self.tri[self.idx(near[0] + di - 1, near[1] + dj - 1, near[2] + dk - 1)];
            if t == NO_TRI || seen[..ns].contains(&t) {
                continue;
            }
            seen[ns] = t;
            ns += 1;
            let (a, b, cc) = self.tri_verts(t);
            let (q, f) = super::closest_point_on_triangle(p, a, b, cc);
            let v = sub(p, q);
            let d2 = dot(v, v);
            if d2 < best || (d2 == best && t < best_t) {
                best = d2;
                best_t = t;
                best_q = q;
                best_f = f;
            }
        }
        if best_t == NO_TRI {
            return self.trilinear(p);
        }
        let d = best.sqrt();
        let v = sub(p, best_q);
        // near the surface the pseudo-normal of the closest feature signs exactly; farther
        // out the closest triangle of the corners may not be the true one (thin parts), and
        // the nodes' signs (ray parity or winding number) are the robust answer
        let (interp, _) = self.trilinear(p);
        let sign = if self.closed && d < PSEUDO_SIGN_CELLS * self.h {
            self.pseudo_sign(best_t, best_f, v)
        } else if interp >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let g = if d > 1e-12 * self.h { scale(v, sign / d) } else { scale(self.face_n[best_t as usize], -1.0) };
        self.capped_by_holes(p, (sign * d, g))
    }

    fn exact_distance_gradient(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        MeshSdf::exact_distance_gradient(self, p)
    }
    fn exact_within(&self, p: [f64; 3], reach: f64) -> (f64, [f64; 3]) {
        MeshSdf::exact_within(self, p, reach)
    }
    fn pieces_within(&self, p: [f64; 3], reach: f64, slack: f64, out: &mut Vec<u32>, dist: &mut Vec<f64>) -> bool {
        // an open mesh's pseudo-normals do not sign (its nodes use the winding number)
        if !self.wall_lists {
            return false;
        }
        self.triangles_within(p, reach, slack, out, dist);
        true
    }
    fn nearest_piece(&self, p: [f64; 3], pieces: &[u32], signed_within: f64) -> Option<(f64, [f64; 3])> {
        self.nearest_of(p, pieces, signed_within)
    }
    fn prefetch_piece(&self, piece: u32) {
        if let Some(c) = self.corners.get(piece as usize) {
            // (72 bytes: their first and last byte's cache lines)
            crate::prefetch::prefetch(&c[0]);
            crate::prefetch::prefetch(&c[2][2]);
        }
    }
    fn nearest_piece_moved(
        &self,
        p: [f64; 3],
        pieces: &[u32],
        built: &[f64],
        moved: f64,
        signed_within: f64,
        hint: &mut PieceHint<3>,
    ) -> Option<(f64, [f64; 3])> {
        self.nearest_of_moved(p, pieces, built, moved, signed_within, hint)
    }
    fn distance_capped(&self, p: [f64; 3], cap: f64) -> (f64, [f64; 3]) {
        // trilinear interpolation of a 1-Lipschitz field from exact corner values errs by
        // at most the cell diagonal (< 2 h); corners beyond the band are at least `band`
        // from the surface. So an interpolated value above `cap + 2 h`, with `cap + 2 h`
        // inside the band, means the surface is farther than `cap`.
        let margin = 2.0 * self.h;
        if self.inside_grid(p) && cap + margin <= self.stats.band {
            let (d, g) = self.trilinear(p);
            if d > cap + margin {
                return (d, g);
            }
        }
        self.distance_gradient(p)
    }
    fn distance_floor(&self, p: [f64; 3]) -> Option<f64> {
        // (as in `distance_capped`: the interpolation of exact band values errs by less than
        // 2 h, a node beyond the band is at least `band` from the surface, and the margin
        // also covers the far field's chamfer error next to the band; the holes' closing
        // surfaces are not in the grid)
        if !self.hole.is_empty() || !self.inside_grid(p) {
            return None;
        }
        let floor = self.trilinear(p).0.min(self.stats.band) - FLOOR_MARGIN_CELLS * self.h;
        (floor > 0.0).then_some(floor)
    }
    fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        self.bounds
    }
    fn volume(&self) -> f64 {
        self.volume
    }
    fn kind(&self) -> &'static str {
        "mesh"
    }
}
