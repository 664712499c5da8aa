//! Eigenvalues of small symmetric matrices (the fabric tensor).

/// Sweeps of the cyclic Jacobi method at most (it converges quadratically: a handful do).
const JACOBI_SWEEPS: usize = 50;
/// The rotations stop when the off-diagonal magnitudes sum below this.
const JACOBI_OFF_DIAGONAL: f64 = 1e-15;
/// An off-diagonal entry this small is already zero: no rotation for it.
const JACOBI_SKIP: f64 = 1e-300;

/// Eigenvalues, ascending, of a symmetric `D × D` matrix: in closed form for `D = 2`, by
/// cyclic Jacobi rotations otherwise.
///
/// ```
/// use grainpack_core::metrics::symmetric_eigenvalues;
/// let e = symmetric_eigenvalues([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]]);
/// assert!((e[0] - 1.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12 && (e[2] - 5.0).abs() < 1e-12);
/// let e = symmetric_eigenvalues([[2.0, 1.0], [1.0, 2.0]]);
/// assert!((e[0] - 1.0).abs() < 1e-15 && (e[1] - 3.0).abs() < 1e-15);
/// ```
pub fn symmetric_eigenvalues<const D: usize>(a: [[f64; D]; D]) -> [f64; D] {
    let mut e = if D == 2 {
        let (p, q, d) = (a[0][0], a[0][1], a[1][1]);
        let mean = 0.5 * (p + d);
        let r = (0.5 * (p - d)).hypot(q);
        std::array::from_fn(|k| if k == 0 { mean - r } else { mean + r })
    } else {
        jacobi(a)
    };
    e.sort_by(f64::total_cmp);
    e
}

/// The diagonal after cyclic Jacobi rotations `A <- J^T A J` over the pairs `p < q`.
fn jacobi<const D: usize>(mut a: [[f64; D]; D]) -> [f64; D] {
    for _ in 0..JACOBI_SWEEPS {
        let off = (0..D).flat_map(|p| (p + 1..D).map(move |q| (p, q))).fold(0.0, |s, (p, q)| s + a[p][q].abs());
        if off < JACOBI_OFF_DIAGONAL {
            break;
        }
        for p in 0..D {
            for q in p + 1..D {
                if a[p][q].abs() < JACOBI_SKIP {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = if theta == 0.0 { 1.0 } else { theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt()) };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                let mut b = a;
                for k in 0..D {
                    b[k][p] = c * a[k][p] - s * a[k][q];
                    b[k][q] = s * a[k][p] + c * a[k][q];
                }
                let mut d = b;
                for k in 0..D {
                    d[p][k] = c * b[p][k] - s * b[q][k];
                    d[q][k] = s * b[p][k] + c * b[q][k];
                }
                a = d;
            }
        }
    }
    std::array::from_fn(|k| a[k][k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonal_and_rotated_matrices() {
        assert_eq!(symmetric_eigenvalues([[3.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]]), [1.0, 2.0, 3.0]);
        // a 4x4 with known spectrum {0, 0, 0, 4}: all ones
        let e = symmetric_eigenvalues([[1.0; 4]; 4]);
        assert!(e[..3].iter().all(|x| x.abs() < 1e-12) && (e[3] - 4.0).abs() < 1e-12, "{e:?}");
    }
}
