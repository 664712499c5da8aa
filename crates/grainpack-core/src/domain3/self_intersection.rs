//! Self-intersection test of a triangle mesh: pairs of triangles that cross each other.
//!
//! A closed, oriented mesh whose parts overlap (cow.obj: the horns and ears pushed into the
//! head) has no single inside: the overlap has winding number 2, the ray-parity test calls
//! it outside, and the surfaces buried in the other part still bound the distance field, so
//! a sphere beside one is inside by the winding number but outside by the closest face's
//! normal (the test `trimesh` and `verify.py` use). Such a mesh is packed as the union of
//! its parts ([`super::InsideTest::SignedCrossings`]), refused where the scenario sets
//! `domain.allow_self_intersection = false`.
//!
//! Written here rather than taken from a crate: parry's triangle-triangle test would need
//! its `Triangle` and `Isometry` types around every pair, and what is wanted is only whether
//! an edge of one triangle passes through the other (strict signs of four orientation
//! determinants), over a bucket grid, in parallel.

use super::{cross, dot, sub, TriMesh};
use rayon::prelude::*;

/// Orientation determinants smaller than this, relative to the cube of the pair's longest
/// edge, count as zero (touching or coplanar triangles do not cross).
pub const CROSSING_EPS: f64 = 1e-12;

/// What [`TriMesh::self_intersections`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfIntersections {
    /// Pairs of triangles (sharing no vertex) that cross.
    pub pairs: usize,
    /// A point where one of them crosses: the crossing of the pair first in triangle order.
    pub at: Option<[f64; 3]>,
}

/// Signed volume `(b - a) · ((c - a) × (d - a))`.
#[inline]
fn orient(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    dot(sub(b, a), cross(sub(c, a), sub(d, a)))
}

/// Where segment `p q` passes through the inside of triangle `(a, b, c)`, if it does
/// (strictly: its ends on opposite sides, the line inside all three edges).
fn segment_crossing(p: [f64; 3], q: [f64; 3], t: [[f64; 3]; 3], eps: f64) -> Option<[f64; 3]> {
    let [a, b, c] = t;
    let op = orient(a, b, c, p);
    let oq = orient(a, b, c, q);
    if !((op > eps && oq < -eps) || (op < -eps && oq > eps)) {
        return None;
    }
    let s = [orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a)];
    let all_pos = s.iter().all(|&v| v > eps);
    let all_neg = s.iter().all(|&v| v < -eps);
    if !(all_pos || all_neg) {
        return None;
    }
    let w = op / (op - oq);
    Some(std::array::from_fn(|k| p[k] + w * (q[k] - p[k])))
}

/// Where triangles `s` and `t` cross (an edge of one through the other), if they do.
pub fn triangles_cross(s: [[f64; 3]; 3], t: [[f64; 3]; 3]) -> Option<[f64; 3]> {
    let longest = (0..3)
        .flat_map(|k| [sub(s[k], s[(k + 1) % 3]), sub(t[k], t[(k + 1) % 3])])
        .map(|e| dot(e, e))
        .fold(0.0, f64::max)
        .sqrt();
    let eps = CROSSING_EPS * longest.powi(3);
    for k in 0..3 {
        if let Some(x) = segment_crossing(s[k], s[(k + 1) % 3], t, eps) {
            return Some(x);
        }
        if let Some(x) = segment_crossing(t[k], t[(k + 1) % 3], s, eps) {
            return Some(x);
        }
    }
    None
}

impl TriMesh {
    /// Pairs of triangles sharing no vertex that cross each other (see the module
    /// documentation), over a bucket grid of about two mean edge lengths.
    ///
    /// ```
    /// use grainpack_core::domain3::TriMesh;
    /// // two triangles, the second through the first
    /// let v = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
    ///              [0.2, 0.2, -0.5], [0.2, 0.2, 0.5], [0.9, 0.9, 0.0]];
    /// let (m, _) = TriMesh::new(v, vec![[0, 1, 2], [3, 4, 5]]).unwrap();
    /// let s = m.self_intersections();
    /// assert_eq!(s.pairs, 1);
    /// assert!(s.at.unwrap()[2].abs() < 1e-12);
    /// ```
    pub fn self_intersections(&self) -> SelfIntersections {
        let nt = self.triangles.len();
        if nt < 2 {
            return SelfIntersections { pairs: 0, at: None };
        }
        let tri = |i: usize| -> [[f64; 3]; 3] { std::array::from_fn(|k| self.vertices[self.triangles[i][k] as usize]) };
        let boxes: Vec<([f64; 3], [f64; 3])> = (0..nt)
            .map(|i| {
                let t = tri(i);
                let lo = std::array::from_fn(|a| t[0][a].min(t[1][a]).min(t[2][a]));
                let hi = std::array::from_fn(|a| t[0][a].max(t[1][a]).max(t[2][a]));
                (lo, hi)
            })
            .collect();
        let mean_edge = (0..nt)
            .map(|i| {
                let t = tri(i);
                (0..3).map(|k| dot(sub(t[k], t[(k + 1) % 3]), sub(t[k], t[(k + 1) % 3])).sqrt()).sum::<f64>() / 3.0
            })
            .sum::<f64>()
            / nt as f64;
        let (lo, hi) = self.bounds();
        let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        // about two edges a cell, at most 256 cells a side
        let cell = (2.0 * mean_edge).max(ext / 256.0).max(f64::MIN_POSITIVE);
        let bn: [usize; 3] = std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).floor() as usize + 1).max(1));
        let key = |x: f64, a: usize| (((x - lo[a]) / cell).floor().max(0.0) as usize).min(bn[a] - 1);
        let mut entries: Vec<(usize, u32)> = Vec::new();
        for (i, (blo, bhi)) in boxes.iter().enumerate() {
            let r: [(usize, usize); 3] = std::array::from_fn(|a| (key(blo[a], a), key(bhi[a], a)));
            for z in r[2].0..=r[2].1 {
                for y in r[1].0..=r[1].1 {
                    for x in r[0].0..=r[0].1 {
                        entries.push(((z * bn[1] + y) * bn[0] + x, i as u32));
                    }
                }
            }
        }
        entries.sort_unstable();
        let mut starts: Vec<usize> = Vec::new();
        for (k, e) in entries.iter().enumerate() {
            if k == 0 || entries[k - 1].0 != e.0 {
                starts.push(k);
            }
        }
        starts.push(entries.len());
        // each pair is tested in one bucket only: the one holding the low corner of the
        // intersection of the two boxes
        let found: Vec<(u32, [f64; 3])> = starts
            .par_windows(2)
            .flat_map_iter(|w| {
                let bucket = &entries[w[0]..w[1]];
                let cell_id = bucket[0].0;
                let mut out = Vec::new();
                for (m, &(_, i)) in bucket.iter().enumerate() {
                    // (sorted by triangle within the bucket: i < j)
                    for &(_, j) in &bucket[m + 1..] {
                        let (i, j) = (i as usize, j as usize);
                        let (a, b) = (&boxes[i], &boxes[j]);
                        if (0..3).any(|k| a.0[k] > b.1[k] || b.0[k] > a.1[k]) {
                            continue;
                        }
                        let corner: [f64; 3] = std::array::from_fn(|k| a.0[k].max(b.0[k]));
                        if (key(corner[2], 2) * bn[1] + key(corner[1], 1)) * bn[0] + key(corner[0], 0) != cell_id {
                            continue;
                        }
                        let (ti, tj) = (self.triangles[i], self.triangles[j]);
                        if ti.iter().any(|v| tj.contains(v)) {
                            continue;
                        }
                        if let Some(x) = triangles_cross(tri(i), tri(j)) {
                            out.push((i as u32, x));
                        }
                    }
                }
                out
            })
            .collect();
        let at = found.iter().min_by_key(|f| f.0).map(|f| f.1);
        SelfIntersections { pairs: found.len(), at }
    }
}
