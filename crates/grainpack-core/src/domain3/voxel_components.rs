//! The connected components of a voxel image's solid phase (voxels joined through faces,
//! as the surface halfway between solid and pore voxel centres joins them: voxels that
//! meet only at an edge or a corner touch at a line or a point, where no sphere passes),
//! each as its own [`VoxelVolume`] over the box of its voxels.

use super::VoxelVolume;
use crate::CoreError;
use rayon::prelude::*;

/// One component: its voxels and the box `[lo, hi)` (in voxels) that holds them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VoxelComponent {
    pub lo: [usize; 3],
    pub hi: [usize; 3],
    pub voxels: usize,
}

/// Labels of the face-connected components of `solid` (`n[0] x n[1] x n[2]`, x fastest):
/// 0 for pore, `k + 1` for component `k`; components are numbered in the order of their
/// first voxel (x fastest, then y, then z), so the labels do not depend on threads.
pub fn label_components(solid: &[bool], n: [usize; 3]) -> (Vec<u32>, Vec<VoxelComponent>) {
    assert_eq!(solid.len(), n[0] * n[1] * n[2], "label_components: flags and shape");
    let mut labels = vec![0u32; solid.len()];
    let mut comps = Vec::new();
    let mut stack = Vec::new();
    let (sx, sy) = (1usize, n[0]);
    let sz = n[0] * n[1];
    for start in 0..solid.len() {
        if !solid[start] || labels[start] != 0 {
            continue;
        }
        let label = comps.len() as u32 + 1;
        let mut c = VoxelComponent { lo: [usize::MAX; 3], hi: [0; 3], voxels: 0 };
        labels[start] = label;
        stack.push(start);
        while let Some(id) = stack.pop() {
            let q = [id % n[0], (id / n[0]) % n[1], id / sz];
            for (a, &x) in q.iter().enumerate() {
                c.lo[a] = c.lo[a].min(x);
                c.hi[a] = c.hi[a].max(x + 1);
            }
            c.voxels += 1;
            let steps = [(0, sx), (1, sy), (2, sz)];
            for (a, step) in steps {
                if q[a] > 0 && solid[id - step] && labels[id - step] == 0 {
                    labels[id - step] = label;
                    stack.push(id - step);
                }
                if q[a] + 1 < n[a] && solid[id + step] && labels[id + step] == 0 {
                    labels[id + step] = label;
                    stack.push(id + step);
                }
            }
        }
        comps.push(c);
    }
    (labels, comps)
}

/// The components of `solid` as containers, in the order of [`label_components`], each over
/// the box of its voxels (voxel `(i, j, k)` of the image covers `[i, i + 1] x ... * voxel`).
/// Refused without a solid voxel or with a voxel size that is not positive.
pub fn volume_components(solid: &[bool], n: [usize; 3], voxel: f64) -> Result<Vec<VoxelVolume>, CoreError> {
    if !(voxel.is_finite() && voxel > 0.0) {
        return Err(CoreError::param("domain.voxel_size", "must be a positive number"));
    }
    let (labels, comps) = label_components(solid, n);
    if comps.is_empty() {
        return Err(CoreError::param("domain", "the volume has no solid voxel"));
    }
    comps
        .par_iter()
        .enumerate()
        .map(|(k, c)| {
            let m = [0, 1, 2].map(|a| c.hi[a] - c.lo[a]);
            let mut flags = vec![false; m[0] * m[1] * m[2]];
            for z in 0..m[2] {
                for y in 0..m[1] {
                    let src = ((z + c.lo[2]) * n[1] + y + c.lo[1]) * n[0] + c.lo[0];
                    let dst = (z * m[1] + y) * m[0];
                    for x in 0..m[0] {
                        flags[dst + x] = labels[src + x] == k as u32 + 1;
                    }
                }
            }
            VoxelVolume::at_corner(&flags, m, voxel, c.lo.map(|l| l as f64 * voxel))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain3::Domain3;

    #[test]
    fn faces_join_edges_do_not() {
        // 3 x 2 x 1: (0,0) and (1,0) share a face; (2,1) meets (1,0) only at an edge
        let n = [3, 2, 1];
        let solid = [true, true, false, false, false, true];
        let (labels, comps) = label_components(&solid, n);
        assert_eq!(labels, [1, 1, 0, 0, 0, 2]);
        assert_eq!(comps[0], VoxelComponent { lo: [0, 0, 0], hi: [2, 1, 1], voxels: 2 });
        assert_eq!(comps[1], VoxelComponent { lo: [2, 1, 0], hi: [3, 2, 1], voxels: 1 });
    }

    #[test]
    fn each_component_sits_where_its_voxels_are() {
        // two 3^3 blocks in a 10 x 4 x 4 image: x in [0, 3) and x in [6, 9), y, z in [1, 4)
        let n = [10, 4, 4];
        let solid: Vec<bool> = (0..160)
            .map(|id| {
                let (x, y, z) = (id % 10, (id / 10) % 4, id / 40);
                y >= 1 && z >= 1 && (x < 3 || (6..9).contains(&x))
            })
            .collect();
        let parts = volume_components(&solid, n, 0.5).unwrap();
        assert_eq!(parts.len(), 2);
        assert_eq!(parts[0].bounding_box(), ([0.0, 0.5, 0.5], [1.5, 2.0, 2.0]));
        assert_eq!(parts[1].bounding_box(), ([3.0, 0.5, 0.5], [4.5, 2.0, 2.0]));
        // the centre of each block is 1.5 voxels deep; the other block is outside
        assert!((parts[1].signed_distance([3.75, 1.25, 1.25]) - 0.75).abs() < 1e-6);
        assert!(parts[1].signed_distance([0.75, 1.25, 1.25]) < -1.0);
        assert!((parts[0].signed_distance([0.75, 1.25, 1.25]) - 0.75).abs() < 1e-6);
        assert_eq!(parts[0].volume(), 27.0 * 0.125);
        assert!(volume_components(&[false; 8], [2, 2, 2], 1.0).is_err());
    }
}
