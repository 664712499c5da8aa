//! The fabric tensor of the contact normals.

use super::eigen::symmetric_eigenvalues;
use crate::spatial::Periodicity;
use crate::vector::norm;

/// Fabric tensor `phi_ab = (1/M) sum_c n_a n_b` of a packing, `n` the unit vector from the
/// first to the second particle of each of the `M` contacts (the sign is irrelevant).
///
/// # Parameters
/// * `centers`: particle centres (length unit irrelevant);
/// * `contacts`: pairs of indices into `centers`, e.g. from [`super::contacts`].
///
/// # Returns
/// The symmetric `D × D` tensor as rows, trace 1 (all zeros without contacts). A contact
/// between coincident centres has no direction and adds nothing (but still counts in `M`).
///
/// # Panics
/// If an index is out of range.
///
/// ```
/// use grainpack_core::metrics::fabric_tensor;
/// // contacts at 0° (twice) and 90° (once): phi = diag(2/3, 1/3)
/// let c = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0], [-2.0, 0.0]];
/// let t = fabric_tensor(&c, &[(0, 1), (0, 2), (3, 0)]);
/// assert!((t[0][0] - 2.0 / 3.0).abs() < 1e-15 && (t[1][1] - 1.0 / 3.0).abs() < 1e-15 && t[0][1] == 0.0);
/// ```
pub fn fabric_tensor<const D: usize>(centers: &[[f64; D]], contacts: &[(u32, u32)]) -> [[f64; D]; D] {
    fabric_tensor_in(centers, contacts, &Periodicity::open())
}

/// [`fabric_tensor`] in `cell` (normals across a periodic cell's faces by the minimum image).
pub fn fabric_tensor_in<const D: usize>(
    centers: &[[f64; D]],
    contacts: &[(u32, u32)],
    cell: &Periodicity<D>,
) -> [[f64; D]; D] {
    let mut phi = [[0.0; D]; D];
    for &(i, j) in contacts {
        let v = cell.delta(&centers[j as usize], &centers[i as usize]);
        let l = norm(&v);
        if l == 0.0 {
            continue;
        }
        let n: [f64; D] = std::array::from_fn(|a| v[a] / l);
        for (row, na) in phi.iter_mut().zip(&n) {
            for (x, nb) in row.iter_mut().zip(&n) {
                *x += na * nb;
            }
        }
    }
    let m = contacts.len().max(1) as f64;
    for x in phi.iter_mut().flatten() {
        *x /= m;
    }
    phi
}

/// Eigenvalues of [`fabric_tensor`], ascending: `1/D` each for an isotropic packing,
/// `[0, .., 0, 1]` when all contacts share one direction. They sum to 1 (0 without
/// contacts).
///
/// ```
/// use grainpack_core::metrics::fabric_eigenvalues;
/// // a row of three disks: every contact along x
/// let c = [[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]];
/// let ev = fabric_eigenvalues(&c, &[(0, 1), (1, 2)]);
/// assert!(ev[0].abs() < 1e-15 && (ev[1] - 1.0).abs() < 1e-15);
/// // three spheres along the three axes from the first one
/// let s = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]];
/// let ev = fabric_eigenvalues(&s, &[(0, 1), (0, 2), (0, 3)]);
/// assert!(ev.iter().all(|e| (e - 1.0 / 3.0).abs() < 1e-12));
/// ```
pub fn fabric_eigenvalues<const D: usize>(centers: &[[f64; D]], contacts: &[(u32, u32)]) -> [f64; D] {
    symmetric_eigenvalues(fabric_tensor(centers, contacts))
}

/// [`fabric_eigenvalues`] in `cell`.
pub fn fabric_eigenvalues_in<const D: usize>(
    centers: &[[f64; D]],
    contacts: &[(u32, u32)],
    cell: &Periodicity<D>,
) -> [f64; D] {
    symmetric_eigenvalues(fabric_tensor_in(centers, contacts, cell))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::contacts;

    #[test]
    fn full_hex_ring_is_isotropic() {
        // a centre disk and six touching neighbours: 6 spokes and 6 ring contacts
        let mut c = vec![[0.0, 0.0]];
        for k in 0..6 {
            let a = k as f64 * std::f64::consts::PI / 3.0;
            c.push([2.0 * a.cos(), 2.0 * a.sin()]);
        }
        let contacts = contacts(&c, &[1.0; 7], 0.05);
        assert_eq!(contacts.len(), 12);
        let ev = fabric_eigenvalues(&c, &contacts);
        assert!((ev[0] - 0.5).abs() < 1e-12 && (ev[1] - 0.5).abs() < 1e-12, "{ev:?}");
        let t = fabric_tensor(&c, &contacts);
        assert!((t[0][0] + t[1][1] - 1.0).abs() < 1e-14 && t[0][1].abs() < 1e-14);
    }

    #[test]
    fn rotation_keeps_the_eigenvalues() {
        let c = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0], [-2.0, 0.0]];
        let contacts = [(0, 1), (0, 2), (3, 0)];
        let ev = fabric_eigenvalues(&c, &contacts);
        assert!((ev[0] - 1.0 / 3.0).abs() < 1e-15 && (ev[1] - 2.0 / 3.0).abs() < 1e-15);
        // rotated by 45°: same eigenvalues, off-diagonal 1/6
        let (s, co) = std::f64::consts::FRAC_PI_4.sin_cos();
        let cr: Vec<[f64; 2]> = c.iter().map(|p| [co * p[0] - s * p[1], s * p[0] + co * p[1]]).collect();
        let tr = fabric_tensor(&cr, &contacts);
        assert!((tr[0][1] - 1.0 / 6.0).abs() < 1e-15, "{tr:?}");
        let er = fabric_eigenvalues(&cr, &contacts);
        assert!((er[0] - ev[0]).abs() < 1e-15 && (er[1] - ev[1]).abs() < 1e-15);
        assert_eq!(fabric_eigenvalues(&c, &[]), [0.0, 0.0]);
    }

    #[test]
    fn one_direction_in_3d() {
        let c = [[0.0, 0.0, 0.0], [1.8, 0.0, 0.0]];
        let f = fabric_eigenvalues(&c, &[(0, 1)]);
        assert!((f[2] - 1.0).abs() < 1e-12 && f[0].abs() < 1e-12);
    }
}
