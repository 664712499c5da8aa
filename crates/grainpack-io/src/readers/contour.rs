//! Sub-pixel contours of an image's solid phase by marching squares on pixel centres.
//!
//! The grid of the method has a node at every pixel centre; a cell spans four neighbouring
//! centres. Where a cell edge joins a solid centre (field > 0) and a pore centre (field <=
//! 0), the contour crosses it at the linearly interpolated zero of the field, so with a
//! binary image the contour runs halfway between solid and pore centres, on the pixel
//! boundaries of straight runs. The image is surrounded by a virtual ring of pore pixels
//! (crossings towards them are placed halfway, on the image's edge), so every loop closes.
//!
//! Saddle cells (two solid corners on one diagonal, two pore corners on the other) are
//! resolved by [`Connectivity`]; [`DEFAULT_CONNECTIVITY`] keeps diagonal solid pixels
//! apart (4-connected solid, 8-connected pore), and the component labelling used to group
//! loops into parts uses the same connectivity, so contour topology and components agree.
//! Concave corners of the solid pass through the pixels' common corner, so that the
//! contour never enters a pore pixel (see [`trace_with`]).
//!
//! Each loop runs with the solid on its left: shells counter-clockwise, holes clockwise
//! (y up). A component of the solid phase has exactly one shell; its holes are the
//! clockwise loops that bound it, found by the component label of the solid pixel beside
//! each loop, not by geometric containment. Points along straight runs are merged (see
//! [`COLLINEAR_TOLERANCE`]).

use super::image::SolidField;
use super::rings::group_by_containment;
use grainpack_core::domain::outline::ring_signed_area;
use grainpack_core::domain::{Outline, PolygonWithHoles};
use grainpack_core::DVec2;
use rustc_hash::FxHashMap;

/// How saddle cells are resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Connectivity {
    /// Diagonal solid pixels are joined through the cell: solid is 8-connected, pore
    /// 4-connected.
    SolidEight,
    /// Diagonal solid pixels are separate: solid is 4-connected, pore 8-connected.
    SolidFour,
}

/// The connectivity [`trace`] uses: diagonal solid pixels stay apart, so that no contour
/// crosses a pore pixel (see [`trace_with`]).
pub const DEFAULT_CONNECTIVITY: Connectivity = Connectivity::SolidFour;

/// A crossing is kept at least this fraction of the cell edge away from a pixel centre, so
/// that distinct edges never give the same point (only matters for float images whose
/// values sit on the iso-level).
pub const MIN_EDGE_FRACTION: f32 = 1e-3;

/// A point is dropped when it lies on the straight line through its neighbours within
/// this relative tolerance (|cross| <= tol |a| |b|): it moves the contour by at most about
/// 1e-9 of a segment length, far below a pixel, and keeps straight runs to one segment.
pub const COLLINEAR_TOLERANCE: f64 = 1e-9;

/// Contours the solid phase of `field` (pixel size `pixel_size`) with
/// [`DEFAULT_CONNECTIVITY`].
pub fn trace(field: &SolidField, pixel_size: f64) -> Outline {
    trace_with(field, pixel_size, DEFAULT_CONNECTIVITY)
}

/// Labels the connected components of the solid phase (`0` = pore, components from 1 in
/// scan order) and returns the labels and the number of components.
pub fn label_components(field: &SolidField, conn: Connectivity) -> (Vec<u32>, u32) {
    let (w, h) = (field.width, field.height);
    let mut label = vec![0u32; w * h];
    let mut next = 0u32;
    let mut stack = Vec::new();
    let n4: &[(isize, isize)] = &[(1, 0), (-1, 0), (0, 1), (0, -1)];
    let n8: &[(isize, isize)] = &[(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
    let nb = if conn == Connectivity::SolidEight { n8 } else { n4 };
    for start in 0..w * h {
        if field.values[start] <= 0.0 || label[start] != 0 {
            continue;
        }
        next += 1;
        label[start] = next;
        stack.push(start);
        while let Some(k) = stack.pop() {
            let (i, j) = ((k % w) as isize, (k / w) as isize);
            for &(di, dj) in nb {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a >= w as isize || b >= h as isize {
                    continue;
                }
                let q = b as usize * w + a as usize;
                if field.values[q] > 0.0 && label[q] == 0 {
                    label[q] = next;
                    stack.push(q);
                }
            }
        }
    }
    (label, next)
}

/// A grid edge between two pixel centres, in padded coordinates (the virtual pore ring
/// is at padded index 0 and `w + 1` / `h + 1`): `2 * (row * (w + 2) + col) + dir`, where
/// `dir = 0` joins (col, row)-(col + 1, row) and `dir = 1` joins (col, row)-(col, row + 1).
type EdgeKey = u64;

struct Grid<'a> {
    f: &'a SolidField,
    ps: f64,
}

impl Grid<'_> {
    /// Field value at image pixel (i, j); `None` outside.
    fn value(&self, i: isize, j: isize) -> Option<f32> {
        if i < 0 || j < 0 || i >= self.f.width as isize || j >= self.f.height as isize {
            None
        } else {
            Some(self.f.values[j as usize * self.f.width + i as usize])
        }
    }
    fn solid(&self, i: isize, j: isize) -> bool {
        self.value(i, j).is_some_and(|v| v > 0.0)
    }
    fn centre(&self, i: isize, j: isize) -> DVec2 {
        DVec2::new((i as f64 + 0.5) * self.ps, (self.f.height as f64 - j as f64 - 0.5) * self.ps)
    }
    fn key(&self, a: (isize, isize), b: (isize, isize)) -> EdgeKey {
        let (lo, dir) =
            if a.1 == b.1 { (if a.0 < b.0 { a } else { b }, 0) } else { (if a.1 < b.1 { a } else { b }, 1) };
        let (pc, pr) = ((lo.0 + 1) as u64, (lo.1 + 1) as u64);
        2 * (pr * (self.f.width as u64 + 2) + pc) + dir
    }
    /// The crossing on the edge between pixels `a` and `b` (one solid, one pore).
    fn crossing(&self, a: (isize, isize), b: (isize, isize)) -> DVec2 {
        let (s, q) = if self.solid(a.0, a.1) { (a, b) } else { (b, a) };
        let fs = self.value(s.0, s.1).unwrap_or(0.0);
        let t = match self.value(q.0, q.1) {
            None => 0.5,
            Some(fq) => (fs / (fs - fq)).clamp(MIN_EDGE_FRACTION, 1.0 - MIN_EDGE_FRACTION),
        };
        let (cs, cq) = (self.centre(s.0, s.1), self.centre(q.0, q.1));
        cs + (cq - cs) * t as f64
    }
}

/// A directed contour segment: from the crossing on one edge to the crossing on another,
/// with the solid pixel on its left that names the component.
struct Seg {
    from: EdgeKey,
    to: EdgeKey,
    from_px: [(isize, isize); 2],
    solid_px: (isize, isize),
    /// A point the contour passes through after `from` (the cell centre of a concave
    /// corner, see [`trace_with`]).
    via: Option<DVec2>,
}

/// Contours with the given saddle rule.
///
/// Where three corners of a cell are solid, the contour between the two crossings goes
/// through the cell centre (the common corner of the four pixels) when the bilinear field
/// is solid there, instead of the straight cut across the pore pixel's corner. With
/// [`Connectivity::SolidFour`] the contour then never enters a pore pixel: no packed disk
/// is centred in the pore phase, which the independent checker (an EDT of the pixels)
/// demands, and a binary image loses only the convex corners' eighth of a pixel.
pub fn trace_with(field: &SolidField, pixel_size: f64, conn: Connectivity) -> Outline {
    let g = Grid { f: field, ps: pixel_size };
    let (w, h) = (field.width as isize, field.height as isize);
    let mut segs: Vec<Seg> = Vec::new();
    for cy in 0..=h {
        for cx in 0..=w {
            // Corners counter-clockwise in the y-up frame: BL, BR, TR, TL (rows grow down).
            let c = [(cx - 1, cy), (cx, cy), (cx, cy - 1), (cx - 1, cy - 1)];
            let s = c.map(|(i, j)| g.solid(i, j));
            if s.iter().all(|&x| x) || s.iter().all(|&x| !x) {
                continue;
            }
            // Edge k runs from corner k to corner k + 1.
            let exits: Vec<usize> = (0..4).filter(|&k| s[k] && !s[(k + 1) % 4]).collect();
            let entries: Vec<usize> = (0..4).filter(|&k| !s[k] && s[(k + 1) % 4]).collect();
            for &x in &exits {
                // The entry that closes this exit: with one crossing pair it is the only
                // entry; in a saddle cell, the next entry counter-clockwise joins the
                // solids (cuts off the pore corner), the previous one separates them.
                let n = if entries.len() == 1 {
                    entries[0]
                } else if conn == Connectivity::SolidEight {
                    (x + 1) % 4
                } else {
                    (x + 3) % 4
                };
                debug_assert!(entries.contains(&n));
                // a concave corner of the solid (three solid corners): pass through the
                // cell centre, which the bilinear field puts on the solid side, rather
                // than cut across the pore pixel's corner
                let via = if s.iter().filter(|&&x| x).count() == 3 {
                    let mid = 0.25 * c.iter().map(|&(i, j)| g.value(i, j).unwrap_or(0.0) as f64).sum::<f64>();
                    let centre = 0.25 * c.iter().map(|&(i, j)| g.centre(i, j)).sum::<DVec2>();
                    (mid > 0.0).then_some(centre)
                } else {
                    None
                };
                segs.push(Seg {
                    from: g.key(c[x], c[(x + 1) % 4]),
                    to: g.key(c[n], c[(n + 1) % 4]),
                    from_px: [c[x], c[(x + 1) % 4]],
                    solid_px: c[x],
                    via,
                });
            }
        }
    }
    let by_from: FxHashMap<EdgeKey, usize> = segs.iter().enumerate().map(|(k, s)| (s.from, k)).collect();
    let (labels, ncomp) = label_components(field, conn);
    let mut visited = vec![false; segs.len()];
    let mut loops: Vec<(u32, Vec<DVec2>)> = Vec::new();
    for first in 0..segs.len() {
        if visited[first] {
            continue;
        }
        let (i, j) = segs[first].solid_px;
        let label = labels[j as usize * field.width + i as usize];
        let mut ring = Vec::new();
        let mut k = first;
        let mut closed = false;
        while !visited[k] {
            visited[k] = true;
            let [a, b] = segs[k].from_px;
            ring.push(g.crossing(a, b));
            if let Some(v) = segs[k].via {
                ring.push(v);
            }
            match by_from.get(&segs[k].to) {
                Some(&n) => {
                    closed = n == first;
                    k = n;
                }
                None => break, // cannot happen: every crossing is the exit of one cell
            }
        }
        // Every crossing is entered from one cell and left into the other, so each walk
        // returns to its first segment (the property tests run with this check on).
        debug_assert!(closed, "an open contour loop");
        merge_collinear(&mut ring);
        if ring.len() >= 3 {
            loops.push((label, ring));
        }
    }
    group_loops(loops, ncomp)
}

/// Parts from loops: per component label, the counter-clockwise loop is the shell and the
/// clockwise ones are its holes. Falls back to geometric containment if the labels do not
/// give exactly one shell per component (never expected).
fn group_loops(loops: Vec<(u32, Vec<DVec2>)>, ncomp: u32) -> Outline {
    let mut parts: Vec<Option<PolygonWithHoles>> = vec![None; ncomp as usize + 1];
    let mut holes: Vec<Vec<Vec<DVec2>>> = vec![Vec::new(); ncomp as usize + 1];
    let mut consistent = true;
    for (label, ring) in &loops {
        let l = *label as usize;
        if l == 0 || l > ncomp as usize {
            consistent = false;
            break;
        }
        if ring_signed_area(ring) > 0.0 {
            if parts[l].is_some() {
                consistent = false;
                break;
            }
            parts[l] = Some(PolygonWithHoles { outer: ring.clone(), holes: Vec::new() });
        } else {
            holes[l].push(ring.clone());
        }
    }
    if consistent {
        let mut out = Vec::with_capacity(ncomp as usize);
        for (l, part) in parts.into_iter().enumerate().skip(1) {
            match part {
                Some(mut p) => {
                    p.holes = std::mem::take(&mut holes[l]);
                    out.push(p);
                }
                None => {
                    consistent = false;
                    break;
                }
            }
        }
        if consistent {
            return Outline { parts: out };
        }
    }
    debug_assert!(false, "contour loops disagree with the component labels");
    group_by_containment(loops.into_iter().map(|(_, r)| r).collect())
}

fn collinear(a: DVec2, b: DVec2, c: DVec2) -> bool {
    let (u, v) = (b - a, c - b);
    u.dot(v) > 0.0 && u.perp_dot(v).abs() <= COLLINEAR_TOLERANCE * u.length() * v.length()
}

/// Drops points that continue a straight run (cyclically).
fn merge_collinear(ring: &mut Vec<DVec2>) {
    let mut out: Vec<DVec2> = Vec::with_capacity(ring.len());
    for &p in ring.iter() {
        out.push(p);
        while out.len() >= 3 && collinear(out[out.len() - 3], out[out.len() - 2], out[out.len() - 1]) {
            let last = out.pop().unwrap_or(p);
            out.pop();
            out.push(last);
        }
    }
    let mut start = 0;
    loop {
        let n = out.len() - start;
        if n < 3 {
            break;
        }
        let len = out.len();
        if collinear(out[len - 2], out[len - 1], out[start]) {
            out.pop();
        } else if collinear(out[len - 1], out[start], out[start + 1]) {
            start += 1;
        } else {
            break;
        }
    }
    out.drain(..start);
    *ring = out;
}

#[cfg(test)]
mod tests;
