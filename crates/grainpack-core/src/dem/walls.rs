//! The boundary correction of Eq. 9 and what makes it cheap: per particle, whether it is
//! clear of the wall until the next neighbour list, and the wall lists (a Verlet list
//! against the boundary's pieces, meshes only).

use super::params::Integrator;
use super::relaxation::Relaxation;
use crate::field::Field;
use crate::geometry::PieceHint;
use crate::vector::{axpy, dot, norm, sub};
use rayon::prelude::*;

/// Within this multiple of the smallest radius of the wall (by the fast field), the
/// boundary correction asks the container for its exact distance.
pub const WALL_MARGIN_REL: f64 = 1.0;
/// Most wall corrections of one sphere in one step (edges and corners need more than one).
pub const WALL_PROJECTIONS: u32 = 16;
/// Relative margin of the wall lists' distance bound (see `WallLists::listed`).
const NEAR_MARGIN_REL: f64 = 1e-9;
/// A particle keeps its wall list through a rebuild while within this multiple of the skin of where it was gathered.
pub(crate) const WALL_KEEP_REL: f64 = 0.25;

impl<const D: usize, F: Field<D>> Relaxation<'_, D, F> {
    /// Which particles cannot reach the wall while they stay within half the skin of where
    /// they are (`wall_clear`), and their wall lists. The distance field is 1-Lipschitz and
    /// `wall_margin` covers its approximation error, so a particle measured at `clear_at`
    /// with clearance `c` (less the margin) keeps at least `c - m` after moving `m`: only
    /// those that bound no longer clears are measured again. (Measuring every particle at
    /// every neighbour list, most of them deep inside, was a large share of a relaxation.)
    /// A particle that keeps its wall list ([`WALL_KEEP_REL`]) is not measured either: the
    /// list answers for its wall.
    pub(super) fn refresh_walls(&mut self) {
        let half = 0.5 * self.skin;
        let keep = self.wall_keep * self.skin;
        let (field, margin, walls) = (self.field, self.wall_margin, &self.walls);
        // per particle: whether it keeps its list, else a lower bound on its signed distance
        // for a new one (a centre surely inside needs no field query to be signed; None:
        // no list)
        let plan: Vec<WallPlan> = self
            .x
            .par_iter()
            .enumerate()
            .zip(self.radii)
            .zip(self.clear_at.par_iter_mut())
            .zip(self.clearance.par_iter_mut())
            .zip(self.wall_clear.par_iter_mut())
            .zip(&self.held)
            .map(|((((((i, p), &r), at), c), clear), &held)| {
                if held {
                    *clear = true;
                    return WallPlan::None;
                }
                if walls.keeps(i, p, keep) {
                    *clear = false;
                    return WallPlan::Keep;
                }
                let mut kept = *c - norm(&sub(p, at));
                if kept <= half {
                    // (the container's cheap lower bound where it clears the particle alone:
                    // it is below the field's value, so it clears only what that would)
                    *c = match field.sdf_floor(p) {
                        Some(floor) if floor - r - margin > half => floor - r - margin,
                        _ => field.sdf(p).0 - r - margin,
                    };
                    *at = *p;
                    kept = *c;
                }
                *clear = kept > half;
                if *clear {
                    WallPlan::None
                } else {
                    WallPlan::Gather(kept + r)
                }
            })
            .collect();
        self.walls = self.walls.refresh(self.field, &self.x, self.radii, self.skin, &plan);
        // (a hint names a piece of its particle's list: only a kept list keeps it)
        for (h, p) in self.wall_hints.iter_mut().zip(&plan) {
            if !matches!(p, WallPlan::Keep) {
                *h = PieceHint::default();
            }
        }
        self.walls_kept += plan.iter().filter(|p| matches!(p, WallPlan::Keep)).count() as u64;
    }

    /// Eq. 9 for particle `i` at the new position `x` with velocity `v`. At an edge or a
    /// corner one move along the gradient can leave the sphere across the other wall, so
    /// the correction is repeated (up to [`WALL_PROJECTIONS`] times).
    #[inline]
    pub(super) fn wall(&self, i: usize, x: &mut [f64; D], v: &mut [f64; D], hint: &mut PieceHint<D>) {
        // clear of the wall while within half the skin of the list's position (a fast
        // particle may have left that ball within this step)
        if self.wall_clear[i] && norm(&sub(x, &self.x_at_build[i])) <= 0.5 * self.skin {
            return;
        }
        let ri = self.radii[i];
        for _ in 0..WALL_PROJECTIONS {
            let (sd, g) = match self.walls.listed(self.field, i, x, ri, self.skin, hint) {
                Some(Some(near)) => near,
                Some(None) => return,
                None => {
                    let (mut sd, mut g) = self.field.sdf_capped(x, ri + self.wall_margin);
                    if self.exact_walls && sd < ri + self.wall_margin {
                        // near the wall: the exact distance (meshes: closest triangle)
                        (sd, g) = self.field.sdf_within(x, ri);
                    }
                    (sd, g)
                }
            };
            if sd >= ri {
                return;
            }
            let pushed = axpy(x, ri - sd, &g);
            // a correction below the rounding of the position leaves it where it was, and so
            // would every one after it (the same position, the same distance): on a mesh's
            // wall most spheres end a step there, and would repeat all sixteen corrections
            let stuck = pushed == *x;
            *x = pushed;
            let vn = dot(v, &g);
            if vn < 0.0 {
                match self.params.integrator {
                    Integrator::Paper => {
                        *v = axpy(v, -2.0 * vn, &g);
                        for c in v.iter_mut() {
                            *c *= self.params.restitution;
                        }
                    }
                    // a minimiser slides along the wall: the outward part of the velocity
                    // goes (a reflection would turn the power negative at every wall
                    // contact and make FIRE restart at each step)
                    Integrator::Fire => *v = axpy(v, -vn, &g),
                }
            }
            if stuck {
                return;
            }
        }
    }
}

/// What a neighbour-list rebuild does with a particle's wall list.
#[derive(Debug, Clone, Copy)]
pub(super) enum WallPlan {
    /// No list (clear of the wall, or held).
    None,
    /// The list it has.
    Keep,
    /// A new list where it is, given a lower bound on its signed distance (-∞ where
    /// unknown).
    Gather(f64),
}

/// Per particle near a mesh wall, the wall's triangles within its radius plus half the
/// skin of where the list was gathered (its anchor), and within the skin of the nearest
/// one's distance: until it moves farther than half the skin from there, every triangle
/// that can be the nearest within its radius is in its list, so the nearest of them is
/// the exact distance wherever the sphere touches the wall. Written here because the mesh
/// field's fast query (the closest triangles of the 27 grid nodes around the sphere)
/// gathers from a grid far larger than the caches and cost a bunny relaxation most of
/// its time, and is exact only near the surface.
#[derive(Debug, Default)]
pub(crate) struct WallLists<const D: usize> {
    /// Whether particle `i` has a list (inside the container where the list was gathered,
    /// not clear of the wall, and the container has pieces).
    pub(super) listed: Vec<bool>,
    /// Per particle with a list, where it was gathered.
    anchor: Vec<[f64; D]>,
    /// Compressed rows: particle `i`'s pieces are `pieces[start[i]..start[i + 1]]`, nearest
    /// first, each `built` away from its anchor (so the first is the nearest to it).
    start: Vec<u32>,
    pieces: Vec<u32>,
    built: Vec<f64>,
}

impl<const D: usize> WallLists<D> {
    /// Whether particle `i`, now at `x`, has a list gathered within `keep` of `x`.
    pub(super) fn keeps(&self, i: usize, x: &[f64; D], keep: f64) -> bool {
        self.listed.get(i).copied().unwrap_or(false) && norm(&sub(x, &self.anchor[i])) <= keep
    }

    /// The lists of the particles at `x` after a rebuild that follows `plan`: the kept ones
    /// as they are, new ones gathered where the particles are now.
    pub(super) fn refresh<F: Field<D>>(
        &self,
        field: &F,
        x: &[[f64; D]],
        radii: &[f64],
        skin: f64,
        plan: &[WallPlan],
    ) -> Self {
        let half = 0.5 * skin;
        let rows: Vec<Option<(Vec<u32>, Vec<f64>)>> = x
            .par_iter()
            .zip(radii)
            .zip(plan)
            .map_init(
                || (Vec::new(), Vec::new()),
                |(buf, dist), ((p, &r), &plan)| {
                    let WallPlan::Gather(depth) = plan else {
                        return None;
                    };
                    // a sphere smaller than half the skin could cross the wall unseen
                    // (pieces within the skin of the nearest: one of them stays the nearest while
                    // the sphere moves up to half the skin)
                    if r < half || !field.pieces_within(p, r + half, skin, buf, dist) {
                        return None;
                    }
                    // only spheres whose centre is inside (exactly signed by the pieces when
                    // the wall is within reach); a centre outside keeps the general query
                    let inside =
                        match field.nearest_piece_moved(p, buf, dist, 0.0, f64::INFINITY, &mut PieceHint::default()) {
                            Some((sd, _)) => sd > 0.0,
                            None => depth > 0.0 || field.sdf(p).0 > 0.0,
                        };
                    inside.then(|| (buf.clone(), dist.clone()))
                },
            )
            .collect();
        let mut w = WallLists {
            listed: Vec::with_capacity(x.len()),
            anchor: Vec::with_capacity(x.len()),
            start: Vec::with_capacity(x.len() + 1),
            pieces: Vec::with_capacity(self.pieces.len()),
            built: Vec::with_capacity(self.built.len()),
        };
        w.start.push(0);
        for (i, (row, p)) in rows.into_iter().zip(x).enumerate() {
            let kept = matches!(plan[i], WallPlan::Keep);
            w.listed.push(kept || row.is_some());
            w.anchor.push(if kept { self.anchor[i] } else { *p });
            if kept {
                let old = self.start[i] as usize..self.start[i + 1] as usize;
                w.pieces.extend_from_slice(&self.pieces[old.clone()]);
                w.built.extend_from_slice(&self.built[old]);
            } else if let Some((r, d)) = row {
                w.pieces.extend_from_slice(&r);
                w.built.extend_from_slice(&d);
            }
            w.start.push(w.pieces.len() as u32);
        }
        w
    }

    /// Ask the caches for the nearest piece of particle `i`'s list (if it has one) when it
    /// was gathered, which its next wall search will most likely measure.
    #[inline]
    pub(super) fn prefetch<F: Field<D>>(&self, field: &F, i: usize) {
        if self.listed.get(i).copied().unwrap_or(false) && self.start[i] < self.start[i + 1] {
            field.prefetch_piece(self.pieces[self.start[i] as usize]);
        }
    }

    /// Particle `i`'s wall from its list at `x`: `Some(Some(distance, gradient))` when a
    /// piece is within `r` (exact), `Some(None)` when none is (inside and clear of the
    /// wall), `None` when it has no list or has moved too far from its anchor for it.
    /// `hint` is what the last search of particle `i`'s list learnt (updated).
    #[inline]
    pub(super) fn listed<F: Field<D>>(
        &self,
        field: &F,
        i: usize,
        x: &[f64; D],
        r: f64,
        skin: f64,
        hint: &mut PieceHint<D>,
    ) -> Option<Option<(f64, [f64; D])>> {
        if !self.listed.get(i).copied().unwrap_or(false) {
            return None;
        }
        let moved = norm(&sub(x, &self.anchor[i]));
        if moved > 0.5 * skin {
            return None;
        }
        let rows = self.start[i] as usize..self.start[i + 1] as usize;
        // the distance to the pieces is 1-Lipschitz: still farther than r from the nearest
        // (the first; none in an empty list), with a margin far above the rounding of either
        // distance, so the search would say the same
        let near = if rows.is_empty() { f64::INFINITY } else { self.built[rows.start] };
        if near - moved > r * (1.0 + NEAR_MARGIN_REL) {
            return Some(None);
        }
        // the centre was inside at the anchor and has moved at most half the skin: it is
        // still inside wherever the wall is farther than that (no pseudo-normal needed)
        let near = field.nearest_piece_moved(x, &self.pieces[rows.clone()], &self.built[rows], moved, 0.5 * skin, hint);
        Some(near.filter(|(sd, _)| sd.abs() <= r))
    }
}
