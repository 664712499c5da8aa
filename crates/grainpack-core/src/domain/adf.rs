//! Adaptive signed distance field over a polygonal boundary (seed thesis section 3.3,
//! Algorithm 1): a quadtree refined top-down where the packer needs accuracy.
//!
//! Each cell samples the exact distance at its nine points of interest (centre, edge
//! midpoints, corners; shared samples cached in a hash table keyed by their integer
//! position on the finest grid, as the thesis does). The thesis's three rules decide what
//! to refine:
//!
//! 1. a cell wholly outside (`ED(centre) < -half_diagonal`) is not refined;
//! 2. a cell wholly inside and far from the boundary is not refined. The thesis asks its
//!    corners to be farther than `r_max`; here the test is certified for every point of
//!    the cell, `ED(centre) - half_diagonal >= band` (distance is 1-Lipschitz), with
//!    `band >= r_max` the width of the exact region;
//! 3. any other cell is refined when bilinear interpolation of its corner distances misses
//!    the exact distance at the centre or an edge midpoint by more than
//!    `eps = r_min * 1e-10` —
//!
//! down to the maximum level. Two changes make every answer trustworthy, which the
//! packer's containment guarantee needs:
//!
//! * a near-boundary leaf keeps the list of segments that can be closest to any of its
//!   points (those within `|ED(centre)| + 2 * half_diagonal` of the centre) and answers
//!   exactly against them; refinement also stops once that list is short
//!   ([`MAX_LEAF_CANDIDATES`]), since a few exact segment distances cost what an
//!   interpolation does, which keeps the tree small around vertices, where rule 3 would
//!   otherwise refine to the last level;
//! * bilinear interpolation answers only in leaves where it is provably exact: one
//!   candidate segment whose projection stays inside it over the whole cell (the field
//!   is then affine). Far cells (rule 2) answer a certified lower bound
//!   `ED(centre) - |p - centre| >= band`; outer cells a certified negative value.
//!
//! The result: inside the domain the signed distance is exact (to rounding) wherever
//! `d <= band`, and beyond the band it is a value between `band` and the true distance;
//! outside it is negative, between the true distance and zero (exact next to the
//! boundary). Comparing it against any radius up to `band` is therefore exact.

use super::segments::{SegmentIndex, Segments};
use crate::geometry::{Aabb2, DVec2};
use rustc_hash::FxHashMap;
use std::collections::VecDeque;
use std::time::Instant;

/// Refinement stops once a near-boundary cell has at most this many candidate segments.
pub const MAX_LEAF_CANDIDATES: usize = 6;
/// Relative interpolation threshold of rule 3: `eps = r_min * INTERPOLATION_REL`.
pub const INTERPOLATION_REL: f64 = 1e-10;
/// Deepest level of the jump table (4^8 = 65,536 entries at most).
const JUMP_LEVEL_CAP: u32 = 8;
/// Deepest level the tree may reach.
pub const MAX_LEVEL_CAP: u32 = 20;
const NO_CHILD: u32 = u32::MAX;

/// How a leaf answers.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Leaf {
    /// Not a leaf: children at `first_child .. first_child + 4`.
    Inner,
    /// Wholly outside: `-(|ed0| - |p - c|)`.
    Outer,
    /// Wholly inside, farther than the band: `ed0 - |p - c|`.
    Far,
    /// Affine field: bilinear interpolation of the four corners (`corners` index).
    Affine(u32),
    /// Exact against candidate segments `cand[start .. start + len]`.
    Exact(u32, u32),
}

#[derive(Debug, Clone, Copy)]
struct Node {
    center: DVec2,
    /// Half the side of the cell.
    half: f64,
    ed0: f64,
    first_child: u32,
    leaf: Leaf,
}

/// Build parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdfParams {
    /// Smallest particle radius (sets rule 3's threshold).
    pub r_min: f64,
    /// Width of the region where distances are exact (at least the largest radius).
    pub band: f64,
    /// Deepest level; `None` chooses `ceil(log2(side / band)) + 2` (at most 20).
    pub max_level: Option<u32>,
}

/// Size and cost of a built field.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AdfStats {
    pub nodes: usize,
    pub leaves_outer: usize,
    pub leaves_far: usize,
    pub leaves_affine: usize,
    pub leaves_exact: usize,
    /// Total entries of the near leaves' candidate lists.
    pub candidates: usize,
    /// Deepest level reached, and the maximum allowed.
    pub depth: u32,
    pub max_level: u32,
    /// Exact distance evaluations made while building (after caching).
    pub exact_samples: usize,
    pub build_s: f64,
    /// Bytes held by the tree (segments excluded).
    pub memory_bytes: usize,
}

/// An adaptive signed distance field.
#[derive(Debug, Clone)]
pub struct Adf {
    root: Aabb2,
    nodes: Vec<Node>,
    cand: Vec<u32>,
    /// Corner distances of affine leaves: (lower-left, lower-right, upper-left, upper-right).
    corners: Vec<[f64; 4]>,
    /// Shortcut into the tree: for each cell of a uniform `2^jump_level` grid over the
    /// root, the deepest node that contains it (queries start there, not at the root).
    jump: Vec<u32>,
    jump_level: u32,
    stats: AdfStats,
}

/// A cell during construction.
#[derive(Clone, Copy)]
struct Cell {
    node: u32,
    level: u32,
    /// Integer position of the lower-left corner on the finest grid, and size in finest
    /// cells.
    i: u64,
    j: u64,
    size: u64,
}

struct Builder<'a> {
    segs: &'a Segments,
    index: SegmentIndex<'a>,
    root: Aabb2,
    fine: f64,
    cache: FxHashMap<(u64, u64), f64>,
    samples: usize,
}

impl Builder<'_> {
    /// Largest error of the bilinear interpolation of the cell's `corners` against the
    /// exact distance, at the cell's centre (`ed0`) and its edge midpoints.
    fn interpolation_error(&mut self, cell: &Cell, corners: &[f64; 4], ed0: f64) -> f64 {
        let (i0, j0, s, h2) = (cell.i, cell.j, cell.size, cell.size / 2);
        let mids = [(i0 + h2, j0), (i0, j0 + h2), (i0 + s, j0 + h2), (i0 + h2, j0 + s)];
        let bil = |u: f64, v: f64| {
            corners[0] * (1.0 - u) * (1.0 - v)
                + corners[1] * u * (1.0 - v)
                + corners[2] * (1.0 - u) * v
                + corners[3] * u * v
        };
        let mut worst = (ed0 - bil(0.5, 0.5)).abs();
        for (k, &(mi, mj)) in mids.iter().enumerate() {
            let (u, v) = [(0.5, 0.0), (0.0, 0.5), (1.0, 0.5), (0.5, 1.0)][k];
            worst = worst.max((self.ed(mi, mj) - bil(u, v)).abs());
        }
        worst
    }

    /// Whether the cell's one candidate segment is the closest everywhere in it: it
    /// projects inside itself from every corner.
    fn is_affine(&self, cell: &Cell, cand: &[u32]) -> bool {
        let (i0, j0, s) = (cell.i, cell.j, cell.size);
        cand.len() == 1
            && [(i0, j0), (i0 + s, j0), (i0, j0 + s), (i0 + s, j0 + s)].iter().all(|&(ci, cj)| {
                let (t, _) = self.segs.project(cand[0], self.point(ci, cj));
                t > 0.0 && t < 1.0
            })
    }

    fn point(&self, i: u64, j: u64) -> DVec2 {
        self.root.min + DVec2::new(i as f64, j as f64) * self.fine
    }
    /// Exact signed distance at finest-grid position `(i, j)` (cached).
    fn ed(&mut self, i: u64, j: u64) -> f64 {
        if let Some(&d) = self.cache.get(&(i, j)) {
            return d;
        }
        self.samples += 1;
        let d = self.index.signed_distance(self.point(i, j));
        self.cache.insert((i, j), d);
        d
    }
}

impl Adf {
    /// Build the field of `segs` (which must be non-empty).
    pub fn build(segs: &Segments, params: AdfParams) -> Adf {
        let t0 = Instant::now();
        let bb = segs.bounding_box().unwrap_or(Aabb2::new(DVec2::ZERO, DVec2::ONE));
        // a square root cell a little larger than the outline
        let side = bb.size().max_element().max(f64::MIN_POSITIVE) * 1.0 + 2.0 * params.band;
        let c = bb.center();
        let root = Aabb2::new(c - DVec2::splat(0.5 * side), c + DVec2::splat(0.5 * side));
        let max_level = params
            .max_level
            .unwrap_or_else(|| ((side / params.band.max(f64::MIN_POSITIVE)).log2().ceil().max(0.0) as u32) + 2)
            .clamp(1, MAX_LEVEL_CAP);
        let n_fine = 1u64 << max_level;
        let eps = params.r_min * INTERPOLATION_REL;
        let mut b = Builder {
            segs,
            index: SegmentIndex::new(segs),
            root,
            fine: side / n_fine as f64,
            cache: FxHashMap::default(),
            samples: 0,
        };
        let mut adf = Adf {
            root,
            nodes: Vec::new(),
            cand: Vec::new(),
            corners: Vec::new(),
            jump: Vec::new(),
            jump_level: 0,
            stats: AdfStats::default(),
        };
        adf.stats.max_level = max_level;
        adf.nodes.push(Node { center: c, half: 0.5 * side, ed0: 0.0, first_child: NO_CHILD, leaf: Leaf::Inner });
        let mut queue = VecDeque::new();
        queue.push_back(Cell { node: 0, level: 0, i: 0, j: 0, size: n_fine });
        let mut scratch = Vec::new();
        while let Some(cell) = queue.pop_front() {
            adf.stats.depth = adf.stats.depth.max(cell.level);
            let h2 = cell.size / 2;
            let (i0, j0, s) = (cell.i, cell.j, cell.size);
            let size = s as f64 * b.fine;
            let half_diag = size * std::f64::consts::FRAC_1_SQRT_2;
            let center = b.root.min + (DVec2::new(i0 as f64, j0 as f64) + DVec2::splat(0.5 * s as f64)) * b.fine;
            let ed0 = if s >= 2 { b.ed(i0 + h2, j0 + h2) } else { b.index.signed_distance(center) };
            let node = cell.node as usize;
            adf.nodes[node].center = center;
            adf.nodes[node].ed0 = ed0;
            // rule 1: wholly outside
            if ed0 < -half_diag {
                adf.nodes[node].leaf = Leaf::Outer;
                adf.stats.leaves_outer += 1;
                continue;
            }
            // rule 2 (certified): every point inside and beyond the band
            if ed0 - half_diag >= params.band {
                adf.nodes[node].leaf = Leaf::Far;
                adf.stats.leaves_far += 1;
                continue;
            }
            // the candidate segments of the cell
            b.index.within(center, (ed0.abs() + 2.0 * half_diag) * (1.0 + 1e-9) + 1e-300, &mut scratch);
            let corners = [b.ed(i0, j0), b.ed(i0 + s, j0), b.ed(i0, j0 + s), b.ed(i0 + s, j0 + s)];
            let last = cell.level >= max_level || s < 2;
            let mut refine = !last && scratch.len() > MAX_LEAF_CANDIDATES;
            if !last && !refine && scratch.len() > 1 {
                // rule 3: interpolation error at the centre and the edge midpoints; a short
                // candidate list is evaluated exactly: refine only while it helps
                refine = b.interpolation_error(&cell, &corners, ed0) > eps && scratch.len() > 2;
            }
            if refine {
                adf.split(node, center, size, &cell, &mut queue);
                continue;
            }
            // a leaf near the boundary: affine when one segment is closest everywhere and
            // projects inside itself from every corner
            if b.is_affine(&cell, &scratch) {
                adf.nodes[node].leaf = Leaf::Affine(adf.corners.len() as u32);
                adf.corners.push(corners);
                adf.stats.leaves_affine += 1;
            } else {
                adf.nodes[node].leaf = Leaf::Exact(adf.cand.len() as u32, scratch.len() as u32);
                adf.cand.extend_from_slice(&scratch);
                adf.stats.leaves_exact += 1;
            }
        }
        adf.nodes.shrink_to_fit();
        adf.cand.shrink_to_fit();
        adf.build_jump();
        adf.stats.nodes = adf.nodes.len();
        adf.stats.candidates = adf.cand.len();
        adf.stats.exact_samples = b.samples;
        adf.stats.memory_bytes = adf.nodes.len() * std::mem::size_of::<Node>()
            + adf.cand.len() * 4
            + adf.corners.len() * 32
            + adf.jump.len() * 4;
        adf.stats.build_s = t0.elapsed().as_secs_f64();
        adf
    }

    /// Make `node` (the cell `cell`, of side `size` centred at `center`) an inner node with
    /// four children, queued for the build.
    fn split(&mut self, node: usize, center: DVec2, size: f64, cell: &Cell, queue: &mut VecDeque<Cell>) {
        let first = self.nodes.len() as u32;
        self.nodes[node].first_child = first;
        self.nodes[node].leaf = Leaf::Inner;
        let h2 = cell.size / 2;
        for q in 0..4u64 {
            self.nodes.push(Node { center, half: 0.25 * size, ed0: 0.0, first_child: NO_CHILD, leaf: Leaf::Inner });
            let (di, dj) = (q & 1, q >> 1);
            queue.push_back(Cell {
                node: first + q as u32,
                level: cell.level + 1,
                i: cell.i + di * h2,
                j: cell.j + dj * h2,
                size: h2,
            });
        }
    }

    /// Fill the jump table: a level deep enough to skip most of the descent, capped so
    /// that the table stays small against the tree.
    fn build_jump(&mut self) {
        let level = self.stats.depth.min(JUMP_LEVEL_CAP);
        let n = 1usize << level;
        let cell = self.root.size().x / n as f64;
        let mut jump = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                let p = self.root.min + DVec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
                let mut k = 0u32;
                for _ in 0..level {
                    let node = &self.nodes[k as usize];
                    if node.leaf != Leaf::Inner {
                        break;
                    }
                    let q = (p.x >= node.center.x) as u32 | (((p.y >= node.center.y) as u32) << 1);
                    k = node.first_child + q;
                }
                jump.push(k);
            }
        }
        self.jump = jump;
        self.jump_level = level;
    }

    /// Statistics of the build.
    pub fn stats(&self) -> &AdfStats {
        &self.stats
    }

    /// The root cell.
    pub fn root(&self) -> Aabb2 {
        self.root
    }

    /// Signed distance at `p` (positive inside): exact within the band, a certified
    /// bound beyond it (see the module documentation). `segs` must be the set the field
    /// was built from.
    #[inline]
    pub fn signed_distance(&self, segs: &Segments, p: DVec2) -> f64 {
        if !self.root.contains(p) {
            // outside the root square, hence outside the outline by at least the gap
            let q = p.clamp(self.root.min, self.root.max);
            return -(p - q).length().max(f64::MIN_POSITIVE);
        }
        let n = 1usize << self.jump_level;
        let rel = (p - self.root.min) / self.root.size().x * n as f64;
        let (i, j) = ((rel.x as usize).min(n - 1), (rel.y as usize).min(n - 1));
        let mut node = &self.nodes[self.jump[j * n + i] as usize];
        loop {
            match node.leaf {
                Leaf::Inner => {
                    let q = (p.x >= node.center.x) as u32 | (((p.y >= node.center.y) as u32) << 1);
                    node = &self.nodes[(node.first_child + q) as usize];
                }
                Leaf::Far => return node.ed0 - (p - node.center).length(),
                Leaf::Outer => return -(node.ed0.abs() - (p - node.center).length()),
                Leaf::Exact(start, len) => {
                    let ids = &self.cand[start as usize..(start + len) as usize];
                    return segs.closest_among(ids, p).map_or(f64::NEG_INFINITY, |c| c.distance);
                }
                Leaf::Affine(k) => {
                    let c = &self.corners[k as usize];
                    let lo = node.center - DVec2::splat(node.half);
                    let uv = ((p - lo) / (2.0 * node.half)).clamp(DVec2::ZERO, DVec2::ONE);
                    let (u, v) = (uv.x, uv.y);
                    return c[0] * (1.0 - u) * (1.0 - v) + c[1] * u * (1.0 - v) + c[2] * (1.0 - u) * v + c[3] * u * v;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::outline::Outline;
    use rand::{Rng as _, SeedableRng};

    fn star(n: usize, r0: f64, r1: f64) -> Vec<DVec2> {
        (0..2 * n)
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / n as f64;
                let r = if k % 2 == 0 { r1 } else { r0 };
                DVec2::new(r * a.cos(), r * a.sin())
            })
            .collect()
    }

    #[test]
    fn exact_in_the_band_and_a_lower_bound_beyond() {
        let mut out = Outline::single(star(7, 3.0, 10.0), vec![star(5, 0.5, 1.5).into_iter().rev().collect()]);
        out.normalize();
        let segs = Segments::from_rings(out.parts[0].rings());
        let band = 0.9;
        let adf = Adf::build(&segs, AdfParams { r_min: 0.1, band, max_level: None });
        let st = adf.stats();
        assert!(st.leaves_exact > 0 && st.leaves_far > 0 && st.leaves_outer > 0, "{st:?}");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20_000 {
            let p = DVec2::new(rng.random_range(-12.0..12.0), rng.random_range(-12.0..12.0));
            let exact = segs.brute_force_signed_distance(p);
            let got = adf.signed_distance(&segs, p);
            if (0.0..=band).contains(&exact) {
                assert!((got - exact).abs() <= 1e-12 * (1.0 + exact.abs()), "p {p} exact {exact} got {got}");
            } else if exact > 0.0 {
                assert!(got >= band - 1e-12 && got <= exact + 1e-12, "p {p} exact {exact} got {got}");
            } else {
                assert!(got < 0.0 && got >= exact - 1e-12, "p {p} exact {exact} got {got}");
            }
        }
    }
}
