//! XProtoSphere (Wang, Fujisawa and Mikawa, *The Visual Computer* 2023, sections 4.1-4.4,
//! Algorithms 2 and 3): size-distribution-driven sphere packing in any container, with a
//! discrete-element relaxation between insertions. Generic over the dimension: `D = 3`
//! packs spheres in meshes and primitives, `D = 2` disks in any [`crate::domain::Domain2`]
//! (the paper's Figure 2).
//!
//! One round (an "insertion"):
//! 1. a prototype in every cell of a grid over the container (`grid` cells along the longest
//!    side), at a uniformly random point of its cell, with a target radius `r'` drawn from
//!    the distribution (Algorithm 3 lines 4-5); prototypes outside the container or inside
//!    a sphere are dropped at once;
//! 2. every prototype walks by Eq. 4 with the decay of Eq. 5 until its radius is within
//!    `radius_tolerance` of its target ([`prototype`]), on the first round in the randomly
//!    offset distance field of Eq. 6; in parallel (rayon), each prototype on its own;
//! 3. the converged prototypes are filtered and inserted ([`insertion`]): the union
//!    `Ω ∪ Ω_p` grows incrementally in a multi-level sphere grid ([`sphere_index`]);
//! 4. with relaxation on, the discrete-element relaxation of [`crate::dem`] runs over all
//!    spheres (Algorithm 2), and the sphere grid is refreshed with the moved positions.
//!
//! Rounds repeat up to `insertions` times, or until [`STALL_ROUNDS`] rounds in a row insert
//! nothing. A last relaxation then removes what overlap it can; any pair still overlapping
//! by more than [`FINAL_OVERLAP_MAX`] loses its smaller sphere (counted in the statistics),
//! so that the packing handed to a DEM code starts without stored elastic energy.
//!
//! Randomness: positions, targets and offsets are drawn from the caller's generator in cell
//! order before the parallel walk; the walk and the relaxation are per-particle
//! computations collected in index order, so a seed gives the same spheres whatever the
//! number of threads.

pub mod field;
pub mod insertion;
pub mod prototype;
pub mod sphere_index;
pub mod targets;
#[cfg(test)]
mod tests;
pub mod vector;

use crate::dem::{DemParams, Relaxation};
use crate::progress::Progress;
use crate::psd::Psd;
use crate::{CoreError, Rng};
use field::Field;
use insertion::{Candidate, InsertionRule};
use prototype::{Prototype, WalkContext};
use rand::Rng as _;
use rayon::prelude::*;
use serde::Serialize;
use sphere_index::SphereIndex;
use std::time::Instant;
use vector::{ball_measure, norm, sub};

/// Rounds in a row without an insertion after which the packing stops.
pub const STALL_ROUNDS: u32 = 3;
/// Largest overlap, relative to `r_i + r_j`, that the final clean-up leaves in place.
pub const FINAL_OVERLAP_MAX: f64 = 1e-4;
/// The relaxation after each round stops once every overlap is below this (relative to
/// `r_i + r_j`); the final one goes on to [`RELAX_STOP_OVERLAP`].
pub const ROUND_STOP_OVERLAP: f64 = 1e-5;
/// Relax-and-remove passes of the final stage.
pub const FINAL_PASSES: u32 = 4;
/// Between final passes, pairs overlapping more than this lose their smaller sphere.
pub const FINAL_REMOVE_ABOVE: f64 = 2e-3;
/// Relaxation stops once every overlap is below this (relative to `r_i + r_j`).
pub const RELAX_STOP_OVERLAP: f64 = 1e-6;
/// A relaxation that ends with an overlap above this (relative to `r_i + r_j`) found the
/// packing jammed: the round is undone and `ξ` halved for the next rounds.
pub const JAMMED_OVERLAP: f64 = 5e-3;
/// Largest growth of the sphere count in one round (relaxation on; after the first).
pub const GROWTH_START: f64 = 0.25;
/// With relaxation, the first round inserts at most this share of the expected count
/// (`0.64 measure / E[particle measure]`).
pub const FIRST_ROUND_SHARE: f64 = 0.5;
/// Smallest cap of a round, as a share of the expected count.
pub const MIN_CAP_SHARE: f64 = 0.002;
/// Smallest growth before `ξ` itself is halved.
pub const GROWTH_MIN: f64 = 0.005;
/// Growth factor after a round the relaxation resolved.
pub const GROWTH_RECOVERY: f64 = 1.25;
/// Below this `ξ` insertion stops overlapping at all.
pub const XI_MIN: f64 = 0.02;
/// Containment slack of the exact check before an insertion, relative to the radius.
pub const CONTAINMENT_SLACK: f64 = 1e-6;

/// Smallest prototype cell relative to the mean radius of the distribution.
pub const PROTOTYPE_CELL_MIN_REL: f64 = 1.0;

/// Mean radius of the number distribution (by quantiles).
fn psd_mean_radius(psd: &Psd) -> f64 {
    const Q: usize = 256;
    (0..Q).map(|i| psd.quantile((i as f64 + 0.5) / Q as f64)).sum::<f64>() / Q as f64
}

/// Parameters (scenario keys of `[method]`, defaults from the paper).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct XpsParams {
    /// Most insertion rounds (Algorithm 3's "maximum insertion number").
    pub insertions: u32,
    /// Prototype cells along the longest side of the container's box.
    pub grid: u32,
    /// `k` of Eq. 5.
    pub cooling_k: f64,
    /// `ε` of Algorithm 3 line 18: `|r / r' - 1| < ε`.
    pub radius_tolerance: f64,
    /// `ξ` of section 4.3: overlap accepted at insertion, relative to the new sphere's
    /// radius (used only with relaxation; 0 otherwise).
    pub overlap_tolerance: f64,
    /// Range of `ρ` in Eq. 6.
    pub oddf: (f64, f64),
    /// The relaxation, `None` = off.
    pub relax: Option<DemParams>,
}

/// Counters and timings of a run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct XpsStats {
    pub rounds: u32,
    pub prototypes: u64,
    pub converged: u64,
    pub inserted_per_round: Vec<u32>,
    pub relax_steps: u64,
    pub relax_steps_per_round: Vec<u32>,
    /// `ξ` in force after each round's relaxation.
    pub overlap_tolerance_per_round: Vec<f64>,
    /// Growth cap in force after each round's relaxation.
    pub growth_per_round: Vec<f64>,
    pub removed_overlapping: u32,
    /// Rounds undone because their relaxation could not clear the overlaps.
    pub rolled_back: u32,
    pub max_overlap_before_cleanup: f64,
    pub time_prototypes_s: f64,
    pub time_insertion_s: f64,
    pub time_relax_s: f64,
    pub energy_start_last: f64,
    pub energy_end_last: f64,
}

/// A packing.
#[derive(Debug, Clone)]
pub struct XpsPacking<const D: usize> {
    pub centers: Vec<[f64; D]>,
    pub radii: Vec<f64>,
    pub partial: bool,
    pub stats: XpsStats,
}

/// Check parameters before any work.
pub fn validate(p: &XpsParams) -> Result<(), CoreError> {
    if p.grid < 1 {
        return Err(CoreError::param("method.grid", "must be at least 1"));
    }
    if !(p.cooling_k >= 0.0 && p.cooling_k.is_finite()) {
        return Err(CoreError::param("method.cooling_k", "must be a number >= 0"));
    }
    if !(p.radius_tolerance > 0.0 && p.radius_tolerance < 1.0) {
        return Err(CoreError::param("method.radius_tolerance", "must be in (0, 1)"));
    }
    if !(p.overlap_tolerance >= 0.0 && p.overlap_tolerance < 2.0) {
        return Err(CoreError::param("method.overlap_tolerance", "must be in [0, 2)"));
    }
    if !(p.oddf.0 > 0.0 && p.oddf.0 <= p.oddf.1 && p.oddf.1.is_finite()) {
        return Err(CoreError::param("method.oddf", "needs 0 < min <= max"));
    }
    if let Some(r) = &p.relax {
        if !(r.stiffness > 0.0 && r.stiffness.is_finite()) {
            return Err(CoreError::param("method.relax.stiffness", "must be a positive number"));
        }
        if !(0.0..1.0).contains(&r.damping) {
            return Err(CoreError::param("method.relax.damping", "must be in [0, 1)"));
        }
        if !(0.0..=1.0).contains(&r.restitution) {
            return Err(CoreError::param("method.relax.restitution", "must be in [0, 1]"));
        }
    }
    Ok(())
}

/// Pack `field` with radii from `psd` (XProtoSphere, Algorithms 2 and 3).
pub fn pack<const D: usize, F: Field<D>>(
    field: &F,
    psd: &Psd,
    params: &XpsParams,
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<XpsPacking<D>, CoreError> {
    validate(params)?;
    let (lo, hi) = field.bounds();
    let ext = (0..D).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    if !(ext > 0.0) {
        return Err(CoreError::Domain("the container has no extent".into()));
    }
    let (r_min, r_max) = (psd.r_min(), psd.r_max());
    // a prototype cell is never smaller than the mean radius: more prototypes than spheres
    // that fit only converge onto the same holes
    let cell = (ext / params.grid as f64).max(PROTOTYPE_CELL_MIN_REL * psd_mean_radius(psd));
    let n: [usize; D] = std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).ceil() as usize).max(1));
    let total: usize = n.iter().product();
    // cells that can hold a prototype: the container reaches into them
    let half_diag = 0.5 * cell * (D as f64).sqrt();
    let cell_lo = |id: usize| -> [f64; D] {
        let mut rest = id;
        std::array::from_fn(|a| {
            let c = rest % n[a];
            rest /= n[a];
            lo[a] + c as f64 * cell
        })
    };
    let (cells, d_max): (Vec<u32>, f64) = {
        let vals: Vec<(u32, f64)> = (0..total)
            .into_par_iter()
            .filter_map(|id| {
                let c = cell_lo(id);
                let mid: [f64; D] = std::array::from_fn(|a| c[a] + 0.5 * cell);
                let d = field.sdf(&mid).0;
                (d > -half_diag).then_some((id as u32, d))
            })
            .collect();
        let dm = vals.iter().map(|v| v.1).fold(0.0, f64::max);
        (vals.into_iter().map(|v| v.0).collect(), dm)
    };
    if cells.is_empty() {
        return Err(CoreError::Domain("no prototype cell lies inside the container".into()));
    }
    let expected = (field.measure() * 0.64 / psd.mean_measure()).max(1.0) as u64;
    let mut stats = XpsStats::default();
    let mut centers: Vec<[f64; D]> = Vec::new();
    let mut radii: Vec<f64> = Vec::new();
    let budget = prototype::step_budget(params.cooling_k);
    let mut targets = targets::TargetSampler::new(psd, true);
    let rule = InsertionRule {
        radius_tolerance: params.radius_tolerance,
        overlap_tolerance: 0.0,
        r_min,
        r_max,
        containment_slack: CONTAINMENT_SLACK,
    };
    let mut partial = false;
    let mut stall = 0;
    // ξ in force: halved whenever a relaxation cannot clear the overlaps (near jamming)
    let mut xi = params.overlap_tolerance;
    let mut growth = GROWTH_START;
    for round in 0..params.insertions {
        if progress.cancelled() {
            partial = true;
            break;
        }
        // 1. prototypes (sequential draws, cell order)
        let t0 = Instant::now();
        let protos: Vec<Prototype<D>> = cells
            .iter()
            .map(|&id| {
                let c = cell_lo(id as usize);
                let p: [f64; D] = std::array::from_fn(|a| c[a] + rng.random::<f64>() * cell);
                let target = targets.sample(rng);
                let offset_spacing = if round == 0 {
                    let rho = params.oddf.0 + (params.oddf.1 - params.oddf.0) * rng.random::<f64>();
                    Some(rho * d_max)
                } else {
                    None
                };
                Prototype { p, target, offset_spacing }
            })
            .collect();
        // 2. walks (parallel, per prototype) against Ω ∪ spheres
        let index = SphereIndex::<D>::build(lo, hi, r_min, r_max, &centers, &radii);
        let ctx = WalkContext {
            field,
            index: &index,
            cooling_k: params.cooling_k,
            radius_tolerance: params.radius_tolerance,
            overlap: if params.relax.is_some() { xi } else { 0.0 },
            budget: budget.clone(),
        };
        let cands: Vec<Candidate<D>> = protos
            .par_iter()
            .enumerate()
            .filter_map(|(i, pr)| {
                ctx.walk(pr).map(|(p, r)| Candidate { p, r, target: pr.target, id: i as u32 })
            })
            .collect();
        stats.prototypes += protos.len() as u64;
        stats.converged += cands.len() as u64;
        stats.time_prototypes_s += t0.elapsed().as_secs_f64();
        // 3. insertion
        let t1 = Instant::now();
        // two passes: the greedy count sets the round's total, the quotas its sizes
        let mut cands = cands;
        let rule = InsertionRule { overlap_tolerance: if params.relax.is_some() { xi } else { 0.0 }, ..rule };
        let greedy = insertion::select(&mut cands, &rule, field, None).len() as u64;
        let bin = |r: f64| targets.bin_of(r);
        // a round may add at most `growth` times the spheres present (not the first round)
        let cap = if params.relax.is_none() {
            greedy
        } else if centers.is_empty() {
            greedy.min((FIRST_ROUND_SHARE * expected as f64).ceil() as u64)
        } else {
            greedy.min(((growth * centers.len() as f64).max(MIN_CAP_SHARE * expected as f64)).ceil() as u64)
        };
        let accepted = match targets.quotas(targets.count() + cap) {
            Some(left) => insertion::select(&mut cands, &rule, field, Some(insertion::Quotas { bin: &bin, left })),
            None => insertion::select(&mut cands, &rule, field, None).into_iter().take(cap as usize).collect(),
        };
        let before = centers.len();
        let saved = if params.relax.is_some() { Some(centers.clone()) } else { None };
        for (c, r) in &accepted {
            centers.push(*c);
            radii.push(*r);
        }
        stats.time_insertion_s += t1.elapsed().as_secs_f64();
        stats.rounds = round + 1;
        // 4. relaxation; a round it cannot resolve is undone
        let mut kept = accepted.len();
        if let (Some(dem), Some(saved)) = (&params.relax, saved) {
            if !accepted.is_empty() && dem.steps > 0 {
                let t2 = Instant::now();
                let round_dem = DemParams { stop_overlap: dem.stop_overlap.max(ROUND_STOP_OVERLAP), ..*dem };
                let st = relax_all(&mut centers, &radii, field, &round_dem, progress);
                stats.relax_steps += st.steps as u64;
                stats.relax_steps_per_round.push(st.steps);
                if st.max_overlap_end > JAMMED_OVERLAP && !progress.cancelled() {
                    centers = saved;
                    radii.truncate(before);
                    kept = 0;
                    stats.rolled_back += 1;
                    growth *= 0.5;
                    if growth < GROWTH_MIN {
                        growth = GROWTH_MIN;
                        xi *= 0.5;
                        if xi < XI_MIN {
                            xi = 0.0;
                        }
                    }
                } else {
                    growth = (growth * GROWTH_RECOVERY).min(GROWTH_START);
                }
                stats.overlap_tolerance_per_round.push(xi);
                stats.growth_per_round.push(growth);
                stats.time_relax_s += t2.elapsed().as_secs_f64();
            }
        }
        targets.record(&radii[before..]);
        stats.inserted_per_round.push(kept as u32);
        progress.update("xprotosphere", centers.len() as u64, expected);
        if kept == 0 && (accepted.is_empty() || (xi == 0.0 && growth <= GROWTH_MIN)) {
            stall += 1;
            if stall >= STALL_ROUNDS {
                break;
            }
        } else {
            stall = 0;
        }
    }
    // final relaxation; where it cannot clear the overlaps (a jammed packing), the spheres
    // of the worst pairs go and it relaxes again, a few times, before the strict clean-up
    if let Some(dem) = &params.relax {
        if !partial && !centers.is_empty() && dem.steps > 0 {
            let t2 = Instant::now();
            for pass in 0..FINAL_PASSES {
                let mut r = Relaxation::new(std::mem::take(&mut centers), &radii, field, *dem);
                let st = r.run(progress);
                centers = r.x;
                stats.relax_steps += st.steps as u64;
                stats.energy_start_last = st.energy_start;
                stats.energy_end_last = st.energy_end;
                if st.max_overlap_end <= FINAL_OVERLAP_MAX || pass + 1 == FINAL_PASSES || progress.cancelled() {
                    break;
                }
                let (c2, r2, removed, _) = remove_overlapping(std::mem::take(&mut centers), std::mem::take(&mut radii), FINAL_REMOVE_ABOVE);
                centers = c2;
                radii = r2;
                stats.removed_overlapping += removed;
            }
            stats.time_relax_s += t2.elapsed().as_secs_f64();
        }
    }
    let (c2, r2, removed, worst) = remove_overlapping(centers, radii, FINAL_OVERLAP_MAX);
    stats.removed_overlapping += removed;
    stats.max_overlap_before_cleanup = worst;
    Ok(XpsPacking { centers: c2, radii: r2, partial, stats })
}

fn relax_all<const D: usize, F: Field<D>>(
    centers: &mut Vec<[f64; D]>,
    radii: &[f64],
    field: &F,
    dem: &DemParams,
    progress: &dyn Progress,
) -> crate::dem::RelaxStats {
    let mut r = Relaxation::new(std::mem::take(centers), radii, field, *dem);
    let st = r.run(progress);
    *centers = r.x;
    st
}

/// Remove the smaller sphere of every pair overlapping by more than `max_rel` (relative to
/// `r_i + r_j`), largest overlaps first. Returns the kept spheres (in their original order),
/// the number removed and the largest overlap found.
pub fn remove_overlapping<const D: usize>(
    centers: Vec<[f64; D]>,
    radii: Vec<f64>,
    max_rel: f64,
) -> (Vec<[f64; D]>, Vec<f64>, u32, f64) {
    if centers.is_empty() {
        return (centers, radii, 0, 0.0);
    }
    let list = crate::dem::NeighborList::build(&centers, &radii, 0.0);
    let mut pairs: Vec<(f64, u32, u32)> = (0..centers.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let centers = &centers;
            let radii = &radii;
            list.neighbors(i).iter().filter(move |&&j| (j as usize) > i).filter_map(move |&j| {
                let s = radii[i] + radii[j as usize];
                let d = norm(&sub(&centers[i], &centers[j as usize]));
                let rel = (s - d) / s;
                (rel > max_rel).then_some((rel, i as u32, j))
            })
        })
        .collect();
    let worst = pairs.iter().map(|p| p.0).fold(0.0, f64::max);
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut gone = vec![false; centers.len()];
    let mut removed = 0;
    for (_, i, j) in pairs {
        let (i, j) = (i as usize, j as usize);
        if gone[i] || gone[j] {
            continue;
        }
        let k = if radii[i] < radii[j] || (radii[i] == radii[j] && i > j) { i } else { j };
        gone[k] = true;
        removed += 1;
    }
    let mut c2 = Vec::with_capacity(centers.len());
    let mut r2 = Vec::with_capacity(centers.len());
    for (i, (c, r)) in centers.into_iter().zip(radii).enumerate() {
        if !gone[i] {
            c2.push(c);
            r2.push(r);
        }
    }
    (c2, r2, removed, worst)
}

/// Solid fraction of spheres (disks) in a container of measure `measure`.
pub fn solid_fraction<const D: usize>(radii: &[f64], measure: f64) -> f64 {
    radii.iter().map(|&r| ball_measure::<D>(r)).sum::<f64>() / measure
}
