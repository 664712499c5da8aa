//! Outer loop strategy (OLS, seed thesis section 5.2): when a new polygon on the outer loop
//! is too porous or has too many sides, withdraw its particles (and those left hanging),
//! re-pack them greedily from the local fronts (Algorithms 4 to 7), and keep the result
//! only if the polygons it made are less porous than the polygons it removed (the thesis
//! compares void areas; see [`AfState::relocate`]); otherwise roll back pack, grid and
//! mesh exactly.

use super::advancing_front::AfState;
use super::neighborhood::{Fit, Neighborhood};
use crate::geometry::{halo_intersection, DVec2};
use crate::mesh::OUTER;
use smallvec::SmallVec;
use std::time::Instant;

/// Most particles one relocation may withdraw (the polygon's plus those left hanging).
pub(crate) const MAX_WITHDRAWN: usize = 40;

/// Polygons a disk with `contacts` contacts on `host` creates (NP).
fn new_polygons(host: u32, contacts: usize) -> usize {
    if host == OUTER {
        contacts.saturating_sub(1)
    } else if contacts >= 2 {
        contacts
    } else {
        0
    }
}

/// A candidate of the local sub-packing: limbo particle `limbo` (its id) at `p`, touching
/// `contacts` (its front first).
#[derive(Debug, Clone)]
struct LocalCandidate {
    limbo: usize,
    p: DVec2,
    contacts: SmallVec<[u32; 8]>,
    np: usize,
    df: f64,
}

impl LocalCandidate {
    /// Algorithm 5's ranking: max NP, then min DF.
    fn better_than(&self, o: &LocalCandidate) -> bool {
        (std::cmp::Reverse(self.np), self.df) < (std::cmp::Reverse(o.np), o.df)
    }
}

/// What a relocation saved to restore the pack on rollback.
struct Saved {
    set: Vec<u32>,
    centers: Vec<DVec2>,
    rejections: Vec<u32>,
    fronts_len: usize,
}

impl AfState<'_> {
    /// Check the polygons just `created` by inserting particle `_id` against the OLS
    /// trigger and relocate around the first that meets it.
    pub(crate) fn maybe_relocate(&mut self, _id: u32, created: &[u32]) {
        let trig = self.params.ols_trigger;
        for &f in created {
            let Some(face) = self.mesh.face(f) else { continue };
            let hit = trig.porosity.is_some_and(|p| face.porosity() >= p)
                || trig.sides.is_some_and(|s| face.sides() >= s as usize);
            if hit && self.on_outer_loop(f) && !self.encloses_domain_hole(f) {
                self.relocate(f);
                break;
            }
        }
    }

    /// Whether polygon `f` has an edge on the outer loop.
    fn on_outer_loop(&self, f: u32) -> bool {
        let Some(face) = self.mesh.face(f) else { return false };
        let n = face.verts.len();
        (0..n).any(|i| {
            let (a, b) = (face.verts[i], face.verts[(i + 1) % n]);
            self.mesh.star(b).iter().any(|e| e.to == a && e.face == OUTER)
        })
    }

    /// The particles withdrawn for polygon `f`: its vertices, then every neighbour left
    /// with at most one contact, repeatedly (the outer loop must stay 2-connected).
    pub(crate) fn withdrawal_set(&self, f: u32) -> Option<Vec<u32>> {
        let face = self.mesh.face(f)?;
        let mut set: Vec<u32> = Vec::with_capacity(face.verts.len() + 4);
        for &v in &face.verts {
            if !set.contains(&v) {
                set.push(v);
            }
        }
        loop {
            let mut grew = false;
            for i in 0..set.len() {
                for e in self.mesh.star(set[i]) {
                    let u = e.to;
                    if set.contains(&u) {
                        continue;
                    }
                    let left = self.mesh.star(u).iter().filter(|x| !set.contains(&x.to)).count();
                    if left <= 1 {
                        set.push(u);
                        grew = true;
                    }
                }
                if set.len() > MAX_WITHDRAWN {
                    return None;
                }
            }
            if !grew {
                break;
            }
        }
        (!set.contains(&self.first) && set.iter().all(|&v| v >= self.fixed)).then_some(set)
    }

    /// Run one OLS relocation around polygon `f`. Returns whether the new configuration
    /// was kept.
    pub(crate) fn relocate(&mut self, f: u32) -> bool {
        let Some(set) = self.withdrawal_set(f) else { return false };
        let t0 = Instant::now();
        self.stats.relocations += 1;
        // local fronts: the particles the withdrawal exposes
        let mut local: Vec<u32> = Vec::new();
        for &v in &set {
            for e in self.mesh.star(v) {
                if !set.contains(&e.to) && !local.contains(&e.to) {
                    local.push(e.to);
                }
            }
        }
        let saved = Saved {
            centers: set.iter().map(|&v| self.centers[v as usize]).collect(),
            rejections: set.iter().map(|&v| self.rejections[v as usize]).collect(),
            fronts_len: self.fronts.len(),
            set,
        };
        self.mesh.begin_journal();
        self.grid.begin_journal();
        self.mesh.remove_vertices(&saved.set, &self.centers, &self.radii);
        for &v in &saved.set {
            self.grid.remove(v, self.centers[v as usize]);
            self.alive[v as usize] = false;
        }
        self.relocating = true;
        let all_placed = self.sub_pack(&saved.set, local.clone());
        self.relocating = false;
        let ch = self.mesh.pending_changes();
        let void = |a: f64, s: f64| a - s;
        let old_void: f64 = ch.destroyed.iter().map(|(_, f)| void(f.area, f.solid)).sum();
        let new_void: f64 = ch.created.iter().filter_map(|&id| self.mesh.face(id)).map(|f| void(f.area, f.solid)).sum();
        let old_area: f64 = ch.destroyed.iter().map(|(_, f)| f.area).sum();
        let new_area: f64 = ch.created.iter().filter_map(|&id| self.mesh.face(id)).map(|f| f.area).sum();
        // The thesis keeps a relocation whose new polygons hold less void than the removed
        // ones. Comparing void fractions instead (new_void / new_area < old_void / old_area)
        // does not penalise a relocation that covers more area; measured denser on every
        // shared case (BENCHMARKS.md).
        let keep = all_placed && new_void * old_area < old_void * new_area;
        self.epoch += 1;
        if keep {
            let ch = self.mesh.commit();
            self.grid.commit();
            for &v in saved.set.iter().chain(&local) {
                if !self.alive[v as usize] {
                    // not placed again: its radius goes back to the queue, so the size
                    // distribution keeps it
                    self.queues.prev.push_back(self.radii[v as usize]);
                    continue;
                }
                self.rejections[v as usize] = 0;
                self.fronts.push_back(v);
            }
            if self.track_holes {
                let destroyed: Vec<u32> = ch.destroyed.iter().map(|(id, _)| *id).collect();
                self.update_holes(&ch.created, &destroyed);
            }
        } else {
            self.rollback_relocation(&saved);
        }
        self.stats.relocation_s += t0.elapsed().as_secs_f64();
        keep
    }

    /// Undo a relocation: mesh and grid from their journals, particles from `saved`.
    fn rollback_relocation(&mut self, saved: &Saved) {
        self.mesh.rollback();
        self.grid.rollback();
        for (k, &v) in saved.set.iter().enumerate() {
            self.centers[v as usize] = saved.centers[k];
            self.rejections[v as usize] = saved.rejections[k];
            self.alive[v as usize] = true;
        }
        self.fronts.truncate(saved.fronts_len);
        self.stats.rollbacks += 1;
    }

    /// Greedy local sub-packing (Algorithms 4 to 7): candidates for every limbo radius at
    /// every local front (ProcessFronts); then repeatedly the best (max NP, min DF) is
    /// placed, the candidates of its limbo particle and those it collides with are dropped,
    /// those it touches gain a contact, and it becomes a front for the remaining radii
    /// (Update). Returns whether every limbo particle was placed.
    fn sub_pack(&mut self, limbo_ids: &[u32], fronts: Vec<u32>) -> bool {
        let mut limbo: Vec<u32> = limbo_ids.to_vec();
        let mut nb = Neighborhood::default();
        let mut cands: Vec<LocalCandidate> = Vec::new();
        for &f in &fronts {
            self.search_local(f, &limbo, &mut nb, &mut cands);
        }
        while !limbo.is_empty() {
            let Some(bi) = (0..cands.len()).reduce(|a, b| if cands[b].better_than(&cands[a]) { b } else { a }) else {
                break;
            };
            let c = cands.swap_remove(bi);
            let l = c.limbo as u32;
            let r = self.radii[l as usize];
            self.place_existing(l, c.p, &c.contacts);
            limbo.retain(|&x| x != l);
            let (pl, eps, rel, cap) = (c.p, self.eps, self.contact_rel, self.mesh_gap_cap);
            cands.retain(|x| {
                if x.limbo as u32 == l {
                    return false;
                }
                let rx = self.radii[x.limbo];
                let lo = rx + r - eps;
                // candidates of fronts across a periodic cell's side: by the minimum image
                self.rel(x.p, pl).length_squared() >= lo * lo
            });
            // candidates touching the new particle gain it as a contact
            for x in cands.iter_mut() {
                let sum = self.radii[x.limbo] + r;
                let hi = sum + (rel * sum).min(cap);
                if self.rel(x.p, pl).length_squared() < hi * hi && !x.contacts.contains(&l) {
                    x.contacts.push(l);
                    let host = self.mesh.host_and_filter(x.p, &mut x.contacts, &self.centers);
                    x.np = new_polygons(host, x.contacts.len());
                }
            }
            self.search_local(l, &limbo, &mut nb, &mut cands);
        }
        limbo.is_empty()
    }

    /// SearchCandidates for front `f` and every limbo particle (Algorithm 5).
    fn search_local(&self, f: u32, limbo: &[u32], nb: &mut Neighborhood, out: &mut Vec<LocalCandidate>) {
        if limbo.is_empty() {
            return;
        }
        let first_c = self.centers[self.first as usize];
        let r_big = limbo.iter().map(|&l| self.radii[l as usize]).fold(0.0, f64::max);
        let (cf, rf) = (self.centers[f as usize], self.radii[f as usize]);
        nb.gather(&self.grid, &self.centers, &self.radii, cf, rf + 2.0 * r_big + self.eps, self.r_max, f);
        let wall = self.depth(cf);
        let dist: SmallVec<[f64; 64]> = nb.pos.iter().map(|&c| (c - cf).length()).collect();
        for &l in limbo {
            let r = self.radii[l as usize];
            nb.prepare(r, self.eps, self.contact_rel, self.mesh_gap_cap);
            let reach = rf + 2.0 * r + self.eps;
            let all_inside = wall >= rf + 2.0 * r + self.eps;
            for si in 0..nb.len() {
                let (cs, rs) = (nb.pos[si], nb.rad[si]);
                if dist[si] > reach + rs {
                    continue;
                }
                for p in halo_intersection(cf, rf + r, cs, rs + r, self.eps).points() {
                    if !all_inside && !self.fits(p, r) {
                        continue;
                    }
                    let mut contacts: SmallVec<[u32; 8]> = SmallVec::new();
                    contacts.push(f);
                    contacts.push(nb.ids[si]);
                    if let Fit::Collides = nb.fit_prepared(p, si, &mut contacts) {
                        continue;
                    }
                    let host = self.mesh.host_and_filter(p, &mut contacts, &self.centers);
                    let np = new_polygons(host, contacts.len());
                    out.push(LocalCandidate { limbo: l as usize, p, contacts, np, df: self.rel(p, first_c).length() });
                }
            }
        }
    }

    /// Put withdrawn particle `l` back at `p` (pack, grid, mesh).
    pub(crate) fn place_existing(&mut self, l: u32, p: DVec2, contacts: &[u32]) {
        self.epoch += 1;
        let p = self.cell.wrap2(p);
        self.centers[l as usize] = p;
        self.alive[l as usize] = true;
        self.grid.insert(l, p);
        if self.fixed > 0 {
            let attached: SmallVec<[u32; 8]> = contacts.iter().copied().filter(|&c| !self.detached(c)).collect();
            self.mesh.insert_vertex(l, &attached, &self.centers, &self.radii);
            return;
        }
        self.mesh.insert_vertex(l, contacts, &self.centers, &self.radii);
    }
}

#[cfg(test)]
mod tests {
    use crate::domain::Box2;
    use crate::pack2d::advancing_front::AfState;
    use crate::pack2d::{AfParams, Variant};
    use crate::progress::NoProgress;
    use crate::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
    use crate::{rng_from_seed, DVec2};

    #[test]
    fn forced_rollback_restores_pack_grid_and_mesh_exactly() {
        let dom = Box2::new(DVec2::ZERO, DVec2::new(14.0, 14.0)).unwrap();
        let psd = Psd::new(
            PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.1, max: 0.5 }, basis: Basis::Number },
            2,
        )
        .unwrap();
        let params = AfParams::for_variant(Variant::AFMesh);
        let mut st = AfState::new(&dom, &psd, &params);
        let mut rng = rng_from_seed(4);
        st.place_seeds(&psd, &mut rng).unwrap();
        st.generate(&psd, &mut rng, &NoProgress, 1000);
        st.mesh.check(&st.centers).unwrap();
        // every outer-loop polygon that can be withdrawn: relocate, force a rollback, compare
        let targets: Vec<u32> = st.mesh.faces().map(|(id, _)| id).filter(|&id| st.on_outer_loop(id)).collect();
        assert!(targets.len() > 10);
        let mut tried = 0;
        for f in targets.into_iter().take(25) {
            let Some(set) = st.withdrawal_set(f) else { continue };
            let (centers, radii, alive, grid, mesh, fronts, rejections) = (
                st.centers.clone(),
                st.radii.clone(),
                st.alive.clone(),
                st.grid.clone(),
                st.mesh.clone(),
                st.fronts.clone(),
                st.rejections.clone(),
            );
            st.mesh.begin_journal();
            st.grid.begin_journal();
            let saved = super::Saved {
                centers: set.iter().map(|&v| st.centers[v as usize]).collect(),
                rejections: set.iter().map(|&v| st.rejections[v as usize]).collect(),
                fronts_len: st.fronts.len(),
                set: set.clone(),
            };
            let local: Vec<u32> = set
                .iter()
                .flat_map(|&v| st.mesh.star(v).iter().map(|e| e.to).collect::<Vec<_>>())
                .filter(|u| !set.contains(u))
                .collect();
            st.mesh.remove_vertices(&set, &st.centers, &st.radii);
            for &v in &set {
                assert!(st.grid.remove(v, st.centers[v as usize]));
                st.alive[v as usize] = false;
            }
            st.mesh.check(&st.centers).unwrap();
            st.relocating = true;
            st.sub_pack(&set, local);
            st.relocating = false;
            st.mesh.check(&st.centers).unwrap();
            assert_ne!(st.mesh, mesh, "the relocation changed nothing");
            st.rollback_relocation(&saved);
            assert_eq!(st.centers, centers);
            assert_eq!(st.radii, radii);
            assert_eq!(st.alive, alive);
            assert_eq!(st.grid, grid);
            assert_eq!(st.mesh, mesh);
            assert_eq!(st.fronts, fronts);
            assert_eq!(st.rejections, rejections);
            tried += 1;
        }
        assert!(tried >= 5, "only {tried} relocations tried");
    }
}
