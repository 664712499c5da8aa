//! Contacts, overlaps and fabric of sphere (or disk) packings in any dimension, with the
//! definitions of `tools/verify.py`: a contact is a pair with gap `< rel (r_i + r_j)`; the
//! relative overlap of a pair is `max(0, -gap) / (r_i + r_j)`; the fabric tensor is
//! `<n n^T>` over contact normals.

use super::OverlapStats;
use crate::dem::NeighborList;
use crate::vector::{norm, sub};

/// Contacts `(i, j)`, `i < j`, sorted, with gap below `rel (r_i + r_j)`.
pub fn contacts_nd<const D: usize>(centers: &[[f64; D]], radii: &[f64], rel: f64) -> Vec<(u32, u32)> {
    if centers.is_empty() {
        return Vec::new();
    }
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let list = NeighborList::build(centers, radii, rel.max(0.0) * 2.0 * r_max);
    let mut out = Vec::new();
    for i in 0..centers.len() {
        for &j in list.neighbors(i) {
            let j = j as usize;
            if j <= i {
                continue;
            }
            let s = radii[i] + radii[j];
            if norm(&sub(&centers[i], &centers[j])) - s < rel * s {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

/// Overlap statistics (as [`super::overlap_stats_2d`], any dimension).
pub fn overlap_stats_nd<const D: usize>(centers: &[[f64; D]], radii: &[f64]) -> OverlapStats {
    let n = centers.len();
    if n == 0 {
        return OverlapStats::default();
    }
    let tol = 1e-9 * radii.iter().copied().fold(f64::INFINITY, f64::min);
    let list = NeighborList::build(centers, radii, 0.0);
    let mut s = OverlapStats::default();
    let (mut sum_all, mut sum_counted) = (0.0, 0.0);
    for i in 0..n {
        for &j in list.neighbors(i) {
            let j = j as usize;
            if j <= i {
                continue;
            }
            let sr = radii[i] + radii[j];
            let gap = norm(&sub(&centers[i], &centers[j])) - sr;
            let rel = (-gap / sr).max(0.0);
            sum_all += rel;
            s.max_rel = s.max_rel.max(rel);
            if gap < -tol - 1e-9 * sr {
                s.count += 1;
                sum_counted += rel;
            }
        }
    }
    s.mean_rel = sum_all / n as f64;
    s.mean_rel_over_overlapping = if s.count > 0 { sum_counted / s.count as f64 } else { 0.0 };
    s
}

/// Eigenvalues (ascending) of the fabric tensor `<n n^T>` over the contacts, 3D.
pub fn fabric_eigenvalues_3d(centers: &[[f64; 3]], contacts: &[(u32, u32)]) -> [f64; 3] {
    let mut m = [[0.0; 3]; 3];
    for &(i, j) in contacts {
        let v = sub(&centers[j as usize], &centers[i as usize]);
        let l = norm(&v);
        if l == 0.0 {
            continue;
        }
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += v[a] * v[b] / (l * l);
            }
        }
    }
    let c = contacts.len().max(1) as f64;
    for row in &mut m {
        for x in row.iter_mut() {
            *x /= c;
        }
    }
    let mut e = symmetric_eigenvalues_3(m);
    e.sort_by(f64::total_cmp);
    e
}

/// Eigenvalues of a symmetric 3x3 matrix by cyclic Jacobi rotations.
pub fn symmetric_eigenvalues_3(mut a: [[f64; 3]; 3]) -> [f64; 3] {
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off < 1e-15 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A <- J^T A J
            let mut b = a;
            for k in 0..3 {
                b[k][p] = c * a[k][p] - s * a[k][q];
                b[k][q] = s * a[k][p] + c * a[k][q];
            }
            let mut d = b;
            for k in 0..3 {
                d[p][k] = c * b[p][k] - s * b[q][k];
                d[q][k] = s * b[p][k] + c * b[q][k];
            }
            a = d;
        }
    }
    [a[0][0], a[1][1], a[2][2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_matches_known_eigenvalues() {
        let e = {
            let mut e = symmetric_eigenvalues_3([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]]);
            e.sort_by(f64::total_cmp);
            e
        };
        assert!((e[0] - 1.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12 && (e[2] - 5.0).abs() < 1e-12, "{e:?}");
    }

    #[test]
    fn overlap_and_contacts_of_two_spheres() {
        let c = [[0.0, 0.0, 0.0], [1.8, 0.0, 0.0], [5.0, 0.0, 0.0]];
        let r = [1.0, 1.0, 1.0];
        let s = overlap_stats_nd(&c, &r);
        assert_eq!(s.count, 1);
        assert!((s.max_rel - 0.1).abs() < 1e-12);
        assert!((s.mean_rel - 0.2 / 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(contacts_nd(&c, &r, 0.05), vec![(0, 1)]);
        let f = fabric_eigenvalues_3d(&c, &[(0, 1)]);
        assert!((f[2] - 1.0).abs() < 1e-12 && f[0].abs() < 1e-12);
    }
}
