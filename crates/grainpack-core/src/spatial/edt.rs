//! Exact Euclidean distance transform of a 3D grid (Felzenszwalb and Huttenlocher, 2012:
//! one pass of the lower envelope of parabolas along each axis in turn).
//!
//! Written here rather than taken from a crate: the Rust crates that offer a distance
//! transform work on 2D images (imageproc, distance-transform) or approximate it by a
//! chamfer; what is wanted is the exact 3D squared distance to a set of grid nodes, in
//! `f32` (the volumes are large: one value a voxel, no `f64` copy of the grid), in parallel
//! over the lines of each pass.

use rayon::prelude::*;

/// Squared distance that stands for "no source on this line yet".
const FAR: f64 = 1e30;

/// Euclidean distance (in grid steps) from every node of the `n[0] x n[1] x n[2]` grid
/// (x fastest) to the nearest node where `source` is true; `f32::INFINITY` everywhere if
/// there is none. The same result whatever the number of threads.
///
/// ```
/// use grainpack_core::spatial::edt3;
/// let n = [5, 4, 3];
/// let mut src = vec![false; 60];
/// src[0] = true; // node (0, 0, 0)
/// let d = edt3(&src, n);
/// let far = (2 * 20 + 3 * 5 + 4) as usize; // node (4, 3, 2)
/// assert!((d[far] - (16.0f32 + 9.0 + 4.0).sqrt()).abs() < 1e-6);
/// ```
pub fn edt3(source: &[bool], n: [usize; 3]) -> Vec<f32> {
    let [nx, ny, nz] = n;
    assert_eq!(source.len(), nx * ny * nz, "edt3: grid size");
    let mut sq: Vec<f32> = source.iter().map(|&s| if s { 0.0 } else { FAR as f32 }).collect();
    if nx * ny * nz == 0 {
        return sq;
    }
    // x lines are contiguous
    sq.par_chunks_mut(nx).for_each_init(
        || Scratch::new(nx),
        |s, line| {
            s.load(line.iter().copied(), nx);
            s.envelope(nx);
            line.copy_from_slice(&s.out[..nx]);
        },
    );
    // y lines: one z-slab per task
    sq.par_chunks_mut(nx * ny).for_each_init(
        || Scratch::new(ny),
        |s, slab| {
            for i in 0..nx {
                s.load((0..ny).map(|j| slab[j * nx + i]), ny);
                s.envelope(ny);
                for j in 0..ny {
                    slab[j * nx + i] = s.out[j];
                }
            }
        },
    );
    // z lines: each task gathers the z columns of one y row; rows go in batches, written
    // back after each, so that no copy of the whole grid is held
    let plane = nx * ny;
    let batch = (4 * rayon::current_num_threads()).max(1);
    let mut dist = sq;
    for j0 in (0..ny).step_by(batch) {
        let rows: Vec<Vec<f32>> = (j0..(j0 + batch).min(ny))
            .into_par_iter()
            .map_init(
                || Scratch::new(nz),
                |s, j| {
                    let mut out = vec![0f32; nx * nz];
                    for i in 0..nx {
                        s.load((0..nz).map(|k| dist[k * plane + j * nx + i]), nz);
                        s.envelope(nz);
                        for k in 0..nz {
                            out[k * nx + i] = s.out[k];
                        }
                    }
                    out
                },
            )
            .collect();
        for (dj, col) in rows.iter().enumerate() {
            let j = j0 + dj;
            for k in 0..nz {
                let base = k * plane + j * nx;
                dist[base..base + nx].copy_from_slice(&col[k * nx..(k + 1) * nx]);
            }
        }
    }
    dist.par_iter_mut().for_each(|d| *d = if *d as f64 >= FAR * 0.5 { f32::INFINITY } else { d.sqrt() });
    dist
}

/// The buffers of one line's lower envelope.
struct Scratch {
    f: Vec<f64>,
    v: Vec<usize>,
    z: Vec<f64>,
    out: Vec<f32>,
}

impl Scratch {
    fn new(n: usize) -> Scratch {
        Scratch { f: vec![0.0; n], v: vec![0; n], z: vec![0.0; n + 1], out: vec![0.0; n] }
    }

    fn load(&mut self, vals: impl Iterator<Item = f32>, n: usize) {
        self.f.clear();
        self.f.extend(vals.map(|x| x as f64));
        debug_assert_eq!(self.f.len(), n);
    }

    /// `out[q] = min_p f[p] + (q - p)^2` over the line.
    fn envelope(&mut self, n: usize) {
        let f = &self.f;
        let (v, z) = (&mut self.v, &mut self.z);
        let mut k = 0usize;
        v[0] = 0;
        z[0] = f64::NEG_INFINITY;
        z[1] = f64::INFINITY;
        for q in 1..n {
            loop {
                let p = v[k];
                let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
                if s <= z[k] && k > 0 {
                    k -= 1;
                    continue;
                }
                if s <= z[k] {
                    // k == 0: q replaces the only parabola
                    v[0] = q;
                    z[1] = f64::INFINITY;
                } else {
                    k += 1;
                    v[k] = q;
                    z[k] = s;
                    z[k + 1] = f64::INFINITY;
                }
                break;
            }
        }
        let mut k = 0usize;
        for q in 0..n {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let p = v[k];
            let d = q as f64 - p as f64;
            self.out[q] = (d * d + f[p]).min(FAR) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over every source.
    fn brute(src: &[bool], n: [usize; 3]) -> Vec<f32> {
        let pts: Vec<[usize; 3]> =
            (0..src.len()).filter(|&i| src[i]).map(|i| [i % n[0], (i / n[0]) % n[1], i / (n[0] * n[1])]).collect();
        (0..src.len())
            .map(|i| {
                let q = [i % n[0], (i / n[0]) % n[1], i / (n[0] * n[1])];
                pts.iter()
                    .map(|p| (0..3).map(|a| (p[a] as f64 - q[a] as f64).powi(2)).sum::<f64>())
                    .fold(f64::INFINITY, f64::min)
                    .sqrt() as f32
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_on_random_sources() {
        let n = [13, 7, 9];
        let mut state = 12345u64;
        for density in [1u64, 5, 30] {
            let src: Vec<bool> = (0..n[0] * n[1] * n[2])
                .map(|_| {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (state >> 33) % 100 < density
                })
                .collect();
            let a = edt3(&src, n);
            let b = brute(&src, n);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-5 * y.max(1.0), "{x} vs {y}");
            }
        }
    }

    #[test]
    fn no_source_is_infinite() {
        let d = edt3(&[false; 8], [2, 2, 2]);
        assert!(d.iter().all(|x| x.is_infinite()));
    }
}
