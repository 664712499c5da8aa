//! Which converged prototypes become spheres (Algorithm 3 lines 17-19, with the relaxed
//! condition of section 4.3): sorted by radius, largest first (ties by prototype index),
//! a prototype is inserted when its radius is within `radius_tolerance` of its target,
//! inside `[r_min, r_max]`, inside the exact container, and it overlaps no sphere accepted
//! before it in the same round by more than `overlap_tolerance` times its own radius
//! (0 without relaxation: no overlap at all).
//!
//! The inserted radius is `min(r, r')`: never larger than the free space the walk measured,
//! and equal to the target whenever the walk overshot it, so the sizes follow the
//! distribution as closely as the tolerance allows.

use crate::field::Field;
use crate::spatial::sphere_index::GrowingGrid;
use crate::spatial::Periodicity;

/// A converged prototype.
#[derive(Debug, Clone, Copy)]
pub struct Candidate<const D: usize> {
    pub p: [f64; D],
    /// Radius measured at convergence.
    pub r: f64,
    pub target: f64,
    /// Prototype index (tie-break of the sort).
    pub id: u32,
}

impl<const D: usize> Candidate<D> {
    /// The radius it would be inserted with: `min(r, r')`.
    #[inline]
    pub fn radius(&self) -> f64 {
        self.r.min(self.target)
    }
}

/// The filter's parameters.
#[derive(Debug, Clone, Copy)]
pub struct InsertionRule {
    pub radius_tolerance: f64,
    pub overlap_tolerance: f64,
    pub r_min: f64,
    pub r_max: f64,
    /// Containment slack relative to the radius for the exact check.
    pub containment_slack: f64,
}

/// Per-bin limits on what one round may insert (see [`super::targets`]): `bin(r)` and
/// the remaining quota of every bin.
pub struct Quotas<'a> {
    pub bin: &'a dyn Fn(f64) -> usize,
    pub left: Vec<i64>,
}

/// The candidates that may be inserted at all: radius within tolerance of the target and
/// inside `[r_min, r_max]`, and the sphere inside the exact container (the expensive test
/// for meshes, so it runs once per candidate, in parallel, before [`select`]).
pub fn admissible<const D: usize, F: Field<D>>(
    cands: Vec<Candidate<D>>,
    rule: &InsertionRule,
    field: &F,
) -> Vec<Candidate<D>> {
    use rayon::prelude::*;
    let eps = 1e-9 * rule.r_min;
    cands
        .into_par_iter()
        .filter(|c| {
            if (c.r / c.target - 1.0).abs() >= rule.radius_tolerance {
                return false;
            }
            let r = c.radius();
            if r < rule.r_min - eps || r > rule.r_max + eps {
                return false;
            }
            field.sdf_within(&c.p, r).0 >= r * (1.0 - rule.containment_slack)
        })
        .collect()
}

/// Apply the filter to candidates that passed [`admissible`] (their radius and containment
/// are not tested again); returns the accepted `(centre, radius)` in insertion order. With
/// `quotas`, a candidate whose bin has used its quota is skipped (so that the largest
/// spheres, which come first, do not take the room the distribution gives smaller ones).
pub fn select<const D: usize>(
    cands: &mut [Candidate<D>],
    rule: &InsertionRule,
    mut quotas: Option<Quotas<'_>>,
) -> Vec<([f64; D], f64)> {
    select_in(cands, rule, quotas.take(), &Periodicity::open())
}

/// [`select`] in `cell` (overlaps across a periodic cell's faces too).
pub fn select_in<const D: usize>(
    cands: &mut [Candidate<D>],
    rule: &InsertionRule,
    mut quotas: Option<Quotas<'_>>,
    cell: &Periodicity<D>,
) -> Vec<([f64; D], f64)> {
    cands.sort_by(|a, b| b.r.total_cmp(&a.r).then(a.id.cmp(&b.id)));
    let mut index = GrowingGrid::<D>::new_in(2.0 * rule.r_min, cell);
    let mut centers: Vec<[f64; D]> = Vec::new();
    let mut radii: Vec<f64> = Vec::new();
    for c in cands.iter() {
        let r = c.radius();
        if let Some(q) = &quotas {
            if q.left[(q.bin)(r)] <= 0 {
                continue;
            }
        }
        let allowed = rule.overlap_tolerance * r;
        let mut ok = true;
        index.for_each_near(&c.p, r + rule.r_max, |j| {
            let d = cell.distance(&c.p, &centers[j as usize]);
            let depth = r + radii[j as usize] - d;
            if depth > allowed {
                ok = false;
            }
            ok
        });
        if ok {
            if let Some(q) = &mut quotas {
                let b = (q.bin)(r);
                q.left[b] -= 1;
            }
            index.insert(centers.len() as u32, &c.p);
            centers.push(c.p);
            radii.push(r);
        }
    }
    centers.into_iter().zip(radii).collect()
}
