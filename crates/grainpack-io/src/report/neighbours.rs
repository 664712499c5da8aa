//! Contacts of a finished packing read back from `particles.csv` (when the run wrote no
//! `contacts.csv`): pairs whose gap is below `tol (r_i + r_j)`, the rule of the
//! packing's own metrics, found with a uniform grid of cells as large as the largest
//! contact distance (2D and 3D alike).

use std::collections::HashMap;

/// Pairs `i < j` with `|c_i - c_j| - (r_i + r_j) < tol (r_i + r_j)`, sorted.
/// `dimension` 2 ignores the z coordinates.
pub fn find_contacts(dimension: u8, centers: &[[f64; 3]], radii: &[f64], tol: f64) -> Vec<(u32, u32)> {
    let n = centers.len().min(radii.len());
    let rmax = radii.iter().copied().filter(|r| r.is_finite()).fold(0.0, f64::max);
    if n < 2 || rmax <= 0.0 {
        return vec![];
    }
    let cell = 2.0 * rmax * (1.0 + tol.max(0.0));
    let dims = usize::from(dimension.clamp(2, 3));
    let key = |c: &[f64; 3]| -> [i64; 3] {
        let mut k = [0i64; 3];
        for a in 0..dims {
            k[a] = (c[a] / cell).floor() as i64;
        }
        k
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (i, c) in centers.iter().enumerate().take(n) {
        grid.entry(key(c)).or_default().push(i as u32);
    }
    let zr: std::ops::RangeInclusive<i64> = if dims == 3 { -1..=1 } else { 0..=0 };
    let mut out = Vec::new();
    for i in 0..n {
        let k = key(&centers[i]);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in zr.clone() {
                    let Some(cands) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else { continue };
                    for &j in cands {
                        let j = j as usize;
                        if j <= i {
                            continue;
                        }
                        let d2: f64 = (0..dims).map(|a| (centers[i][a] - centers[j][a]).powi(2)).sum();
                        let s = radii[i] + radii[j];
                        if d2.sqrt() - s < tol * s {
                            out.push((i as u32, j as u32));
                        }
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(dimension: u8, c: &[[f64; 3]], r: &[f64], tol: f64) -> Vec<(u32, u32)> {
        let dims = usize::from(dimension);
        let mut v = vec![];
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                let d: f64 = (0..dims).map(|a| (c[i][a] - c[j][a]).powi(2)).sum::<f64>().sqrt();
                let s = r[i] + r[j];
                if d - s < tol * s {
                    v.push((i as u32, j as u32));
                }
            }
        }
        v
    }

    #[test]
    fn grid_finds_what_brute_force_finds() {
        use rand::Rng;
        let mut rng = grainpack_core::rng_from_seed(5);
        for dim in [2u8, 3] {
            let n = 400;
            let c: Vec<[f64; 3]> = (0..n)
                .map(|_| {
                    [
                        rng.random::<f64>() * 10.0 - 5.0,
                        rng.random::<f64>() * 10.0,
                        if dim == 3 { rng.random::<f64>() * 10.0 } else { 0.0 },
                    ]
                })
                .collect();
            let r: Vec<f64> = (0..n).map(|_| 0.1 + rng.random::<f64>() * 0.4).collect();
            let got = find_contacts(dim, &c, &r, 0.05);
            assert_eq!(got, brute(dim, &c, &r, 0.05), "dimension {dim}");
            assert!(!got.is_empty());
        }
        assert!(find_contacts(2, &[[0.0; 3]], &[1.0], 0.05).is_empty());
    }
}
