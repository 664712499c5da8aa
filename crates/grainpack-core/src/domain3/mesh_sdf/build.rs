//! Building the mesh's field: the band of exact closest triangles, the chamfer far field,
//! the sign (ray parity for closed meshes, the winding number for open ones), and the
//! mesh's preparation (triangles in Z-order, pseudo-normals).

use super::*;

impl MeshSdf {
    pub(super) fn band_pass(&self, band: f64) -> (Vec<f32>, Vec<u32>) {
        let [nx, ny, nz] = self.n;
        // triangles per z-slab
        let mut per_k: Vec<Vec<u32>> = vec![Vec::new(); nz];
        let mut boxes = Vec::with_capacity(self.mesh.triangles.len());
        for t in 0..self.mesh.triangles.len() as u32 {
            let (a, b, c) = self.tri_verts(t);
            let r: [Option<(usize, usize)>; 3] = std::array::from_fn(|ax| {
                let lo = a[ax].min(b[ax]).min(c[ax]) - band;
                let hi = a[ax].max(b[ax]).max(c[ax]) + band;
                self.range(ax, lo, hi)
            });
            boxes.push(r);
            if let (Some(_), Some(_), Some((k0, k1))) = (r[0], r[1], r[2]) {
                for slab in per_k.iter_mut().take(k1 + 1).skip(k0) {
                    slab.push(t);
                }
            }
        }
        let band2 = band * band;
        let slabs: Vec<(Vec<f32>, Vec<u32>)> = (0..nz)
            .into_par_iter()
            .map(|k| {
                let mut d2 = vec![f64::INFINITY; nx * ny];
                let mut tri = vec![NO_TRI; nx * ny];
                for &t in &per_k[k] {
                    let (a, b, c) = self.tri_verts(t);
                    let (Some((i0, i1)), Some((j0, j1))) = (boxes[t as usize][0], boxes[t as usize][1]) else {
                        continue;
                    };
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            let p = self.node(i, j, k);
                            let (q, _) = crate::domain3::closest_point_on_triangle(p, a, b, c);
                            let v = sub(p, q);
                            let dd = dot(v, v);
                            let id = j * nx + i;
                            if dd <= band2 && dd < d2[id] {
                                d2[id] = dd;
                                tri[id] = t;
                            }
                        }
                    }
                }
                (d2.iter().map(|&x| if x.is_finite() { x.sqrt() as f32 } else { f32::INFINITY }).collect(), tri)
            })
            .collect();
        let mut dist = Vec::with_capacity(nx * ny * nz);
        let mut tri = Vec::with_capacity(nx * ny * nz);
        for (d, t) in slabs {
            dist.extend(d);
            tri.extend(t);
        }
        (dist, tri)
    }

    /// Inside flags by the crossings of the ray along +x through each row: their parity,
    /// or (`signed`) their count signed by the way the triangle faces, the winding number
    /// of a closed oriented mesh, at least 1.
    pub(super) fn parity_sign(&self, signed: bool) -> Vec<bool> {
        let [nx, ny, nz] = self.n;
        let dy = RAY_NUDGE[0] * self.h;
        let dz = RAY_NUDGE[1] * self.h;
        let mut per_k: Vec<Vec<u32>> = vec![Vec::new(); nz];
        for t in 0..self.mesh.triangles.len() as u32 {
            let (a, b, c) = self.tri_verts(t);
            if let Some((k0, k1)) = self.range(2, a[2].min(b[2]).min(c[2]) - dz, a[2].max(b[2]).max(c[2]) - dz) {
                for slab in per_k.iter_mut().take(k1 + 1).skip(k0) {
                    slab.push(t);
                }
            }
        }
        let slabs: Vec<Vec<bool>> = (0..nz)
            .into_par_iter()
            .map(|k| {
                let z = self.origin[2] + k as f64 * self.h + dz;
                let mut hits: Vec<Vec<(f64, i32)>> = vec![Vec::new(); ny];
                for &t in &per_k[k] {
                    let (a, b, c) = self.tri_verts(t);
                    let Some((j0, j1)) = self.range(1, a[1].min(b[1]).min(c[1]) - dy, a[1].max(b[1]).max(c[1]) - dy)
                    else {
                        continue;
                    };
                    for (j, row) in hits.iter_mut().enumerate().take(j1 + 1).skip(j0) {
                        let y = self.origin[1] + j as f64 * self.h + dy;
                        if let Some((x, exits)) = ray_x_crossing(y, z, a, b, c) {
                            row.push((x, if exits { -1 } else { 1 }));
                        }
                    }
                }
                let mut inside = vec![false; nx * ny];
                for (j, row) in hits.iter_mut().enumerate() {
                    row.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let (mut m, mut w) = (0, 0i32);
                    for i in 0..nx {
                        let x = self.origin[0] + i as f64 * self.h;
                        while m < row.len() && row[m].0 < x {
                            w += row[m].1;
                            m += 1;
                        }
                        inside[j * nx + i] = if signed { w >= 1 } else { m % 2 == 1 };
                    }
                }
                inside
            })
            .collect();
        slabs.concat()
    }

    /// Per node the distance (less [`HOLE_MARGIN_CELLS`]) to the surfaces that close the
    /// mesh's holes: the places where the sign changes between two neighbouring nodes with
    /// no triangle between them (their distances add up to more than the cell); empty
    /// where there is none.
    pub(super) fn hole_walls(&self, dist: &[f32], inside: &[bool]) -> Vec<f32> {
        let [nx, ny, nz] = self.n;
        let stride = [1, nx, nx * ny];
        let limit = self.h * (1.0 + HOLE_EXPLAINED_SLACK);
        let mut src = vec![false; nx * ny * nz];
        let mut any = false;
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let id = self.idx(i, j, k);
                    for (a, &at) in [i, j, k].iter().enumerate() {
                        if at + 1 >= self.n[a] {
                            continue;
                        }
                        let nb = id + stride[a];
                        if inside[id] != inside[nb] && (dist[id] as f64 + dist[nb] as f64) > limit {
                            src[id] = true;
                            src[nb] = true;
                            any = true;
                        }
                    }
                }
            }
        }
        if !any {
            return Vec::new();
        }
        let h = self.h;
        crate::spatial::edt3(&src, self.n).iter().map(|&e| ((e as f64 - HOLE_MARGIN_CELLS) * h) as f32).collect()
    }

    /// Inside flags by the generalized winding number (open meshes; O(nodes x triangles)).
    pub(super) fn winding_sign(&self) -> Vec<bool> {
        let [nx, ny, nz] = self.n;
        (0..nx * ny * nz)
            .into_par_iter()
            .map(|id| {
                let i = id % nx;
                let j = (id / nx) % ny;
                let k = id / (nx * ny);
                winding_number(self.node(i, j, k), &self.mesh.vertices, &self.mesh.triangles) > 0.5
            })
            .collect()
    }
}

/// `mesh` with its triangles in Z-order of their centroids (ties in their order). The
/// relaxation's wall queries measure the few triangles near each sphere at every step, the
/// spheres in Z-order: in a scan's strip order, loading those triangles' corners was most
/// of the time of the search.
pub(super) fn z_ordered(mut mesh: TriMesh) -> TriMesh {
    let (lo, hi) = mesh.bounds();
    let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    // 21 bits a coordinate (the most a 64-bit key holds in 3D)
    let q = ((1u64 << 21) - 1) as f64 / ext;
    let mut keyed: Vec<(u64, [u32; 3])> = mesh
        .triangles
        .iter()
        .map(|t| {
            let v = t.map(|i| mesh.vertices[i as usize]);
            let c: [u64; 3] =
                std::array::from_fn(|a| (((v[0][a] + v[1][a] + v[2][a]) / 3.0 - lo[a]) * q).max(0.0) as u64);
            (crate::spatial::morton(c), *t)
        })
        .collect();
    keyed.sort_by_key(|k| k.0);
    mesh.triangles = keyed.into_iter().map(|k| k.1).collect();
    mesh
}

/// `x` where the line `{y, z}` along x crosses triangle `(a, b, c)`, if it does, and
/// whether the triangle faces +x there (a ray along +x leaves an outward mesh through it).
pub(super) fn ray_x_crossing(y: f64, z: f64, a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<(f64, bool)> {
    // barycentric coordinates in the yz projection
    let e = |p: [f64; 3], q: [f64; 3]| (q[1] - p[1]) * (z - p[2]) - (q[2] - p[2]) * (y - p[1]);
    let w0 = e(b, c);
    let w1 = e(c, a);
    let w2 = e(a, b);
    let pos = w0 > 0.0 && w1 > 0.0 && w2 > 0.0;
    let neg = w0 < 0.0 && w1 < 0.0 && w2 < 0.0;
    if !(pos || neg) {
        return None;
    }
    let s = w0 + w1 + w2;
    Some(((w0 * a[0] + w1 * b[0] + w2 * c[0]) / s, pos))
}

/// The angle-weighted pseudo-normals of a mesh: per face, per face its three edges', and
/// per vertex.
pub(super) type PseudoNormals = (Vec<[f64; 3]>, Vec<[[f64; 3]; 3]>, Vec<[f64; 3]>);

/// The pseudo-normals that sign the distance by the closest feature.
pub(super) fn pseudo_normals(mesh: &TriMesh) -> PseudoNormals {
    let v = &mesh.vertices;
    let face_n: Vec<[f64; 3]> = mesh
        .triangles
        .iter()
        .map(|t| normalized(cross(sub(v[t[1] as usize], v[t[0] as usize]), sub(v[t[2] as usize], v[t[0] as usize]))))
        .collect();
    let mut vert_n = vec![[0.0; 3]; v.len()];
    let mut edge_sum: rustc_hash::FxHashMap<(u32, u32), [f64; 3]> = Default::default();
    for (ti, t) in mesh.triangles.iter().enumerate() {
        let n = face_n[ti];
        for k in 0..3 {
            let (a, b, c) = (t[k] as usize, t[(k + 1) % 3] as usize, t[(k + 2) % 3] as usize);
            let e1 = normalized(sub(v[b], v[a]));
            let e2 = normalized(sub(v[c], v[a]));
            let ang = dot(e1, e2).clamp(-1.0, 1.0).acos();
            vert_n[a] = add(vert_n[a], scale(n, ang));
            let key = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            let s = edge_sum.entry(key).or_insert([0.0; 3]);
            *s = add(*s, n);
        }
    }
    let edge_n = mesh
        .triangles
        .iter()
        .map(|t| {
            std::array::from_fn(|k| {
                let key = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                edge_sum.get(&key).copied().unwrap_or([0.0; 3])
            })
        })
        .collect();
    (face_n, edge_n, vert_n)
}

/// Two-pass chamfer propagation of distances (weights h, h√2, h√3 over the 26 neighbours).
pub(super) fn chamfer(dist: &mut [f32], n: [usize; 3], h: f64) {
    let [nx, ny, nz] = n;
    let w = [h as f32, (h * 2f64.sqrt()) as f32, (h * 3f64.sqrt()) as f32];
    let idx = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    // forward: neighbours that come before in raster order
    let fwd: Vec<(isize, isize, isize, f32)> = {
        let mut v = Vec::new();
        for dk in -1isize..=1 {
            for dj in -1isize..=1 {
                for di in -1isize..=1 {
                    let before = dk < 0 || (dk == 0 && (dj < 0 || (dj == 0 && di < 0)));
                    if before {
                        let m = (di.abs() + dj.abs() + dk.abs()) as usize;
                        v.push((di, dj, dk, w[m - 1]));
                    }
                }
            }
        }
        v
    };
    let pass = |dist: &mut [f32], mask: &[(isize, isize, isize, f32)], rev: bool| {
        for kk in 0..nz {
            let k = if rev { nz - 1 - kk } else { kk };
            for jj in 0..ny {
                let j = if rev { ny - 1 - jj } else { jj };
                for ii in 0..nx {
                    let i = if rev { nx - 1 - ii } else { ii };
                    let mut best = dist[idx(i, j, k)];
                    for &(di, dj, dk, wt) in mask {
                        let (a, b, c) = (i as isize + di, j as isize + dj, k as isize + dk);
                        if a < 0 || b < 0 || c < 0 || a >= nx as isize || b >= ny as isize || c >= nz as isize {
                            continue;
                        }
                        let cand = dist[idx(a as usize, b as usize, c as usize)] + wt;
                        if cand < best {
                            best = cand;
                        }
                    }
                    dist[idx(i, j, k)] = best;
                }
            }
        }
    };
    pass(dist, &fwd, false);
    let bwd: Vec<(isize, isize, isize, f32)> = fwd.iter().map(|&(a, b, c, w)| (-a, -b, -c, w)).collect();
    pass(dist, &bwd, true);
}
