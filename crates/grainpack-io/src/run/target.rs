//! Packing to a target solid fraction (`[target]`), looser than the method's natural one,
//! with the size distribution kept exactly and the specimen homogeneous: the method packs
//! the distribution scaled up by `1 / s` (the same container, so fewer, larger particles),
//! and every radius then shrinks by `s` about its centre, which gives back radii drawn from
//! the distribution itself and a solid fraction `phi_nat s^D`. Shrinking keeps every
//! particle inside any container and apart from every other. `phi_nat` is measured by the
//! pass itself, and `s` corrected from it for the next pass (the natural density depends a
//! little on the particles' size beside the container), until the solid fraction is within
//! [`TARGET_TOLERANCE`] / [`AIM_SHARE`] of the target.
//!
//! The shrunk specimen keeps the dense pass's arrangement, and with it the density the
//! method leaves graded (the 3D front denser near its seed and looser where it meets
//! itself across a periodic cell, the 2D front's loose layer along the walls): a shake
//! ([`grainpack_core::shake`], `[target] shake` sweeps) then moves the particles, radii
//! kept, with a drift that evens out their density, in the same container.

use super::{advancing_front, advancing_front3d, xprotosphere, RunOutput};
use crate::error::GrainpackError;
use crate::metrics::{measure_with_contacts, Container, ShakeMetrics, TargetMetrics};
use crate::scenario::target::{TargetSpec, TARGET_TOLERANCE};
use crate::scenario::{DomainSpec, MethodSpec, Scenario, XpsSpec};
use grainpack_core::field::{Field, Field3, PeriodicField};
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::shake::{shake, ShakeParams};
use std::time::Instant;

/// Passes at most (the second one is usually within the tolerance).
const PASSES: u32 = 4;
/// A pass stops the iteration once within this share of [`TARGET_TOLERANCE`].
const AIM_SHARE: f64 = 4.0;
/// The first pass's guess of the natural solid fraction, by dimension.
const FIRST_GUESS: [f64; 2] = [0.84, 0.62];
/// The shake's generator is seeded from the scenario's seed mixed with this (its own
/// stream: the packer's draws stay those of the seed).
const SHAKE_SEED_MIX: u64 = 0x5348_414B_4520_5447;
/// Cells along the longest side of the 2D container's sampled field in the shake (it
/// answers the drift grid's inside test; containment is judged on the exact domain).
const SHAKE_FIELD_CELLS_2D: usize = 64;

/// Run `scenario` to its target `t`.
pub(super) fn run_to_target(
    scenario: &Scenario,
    t: &TargetSpec,
    progress: &dyn Progress,
) -> Result<RunOutput, GrainpackError> {
    let file = scenario.display_file();
    let d = scenario.dimension as i32;
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
    let guess = FIRST_GUESS[(d - 2).clamp(0, 1) as usize];
    let mut s = (t.solid_fraction / guess).powf(1.0 / d as f64).min(1.0);
    let mut best: Option<(f64, RunOutput, f64)> = None;
    let mut passes = 0;
    for _ in 0..PASSES {
        passes += 1;
        let mut inflated = scenario.clone();
        inflated.radii.distribution = scenario.radii.distribution.scaled(1.0 / s);
        let big = Psd::new(inflated.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
        let out = match &scenario.method {
            MethodSpec::AdvancingFront(p) => advancing_front::run_advancing_front(&inflated, p, &big, progress)?,
            MethodSpec::XProtoSphere(x) => xprotosphere::run_xprotosphere(&inflated, x, &big, progress)?,
            MethodSpec::AdvancingFront3(a) => advancing_front3d::run_advancing_front3d(&inflated, a, &big, progress)?,
        };
        let natural = out.metrics.density;
        let reached = natural * s.powi(d);
        let err = (reached - t.solid_fraction).abs();
        let partial = out.partial;
        if best.as_ref().is_none_or(|b| err < b.0) {
            best = Some((err, out, s));
        }
        if err <= TARGET_TOLERANCE / AIM_SHARE || partial || natural.is_nan() || natural <= 0.0 {
            break;
        }
        let next = (t.solid_fraction / natural).powf(1.0 / d as f64);
        if next > 1.0 {
            return Err(GrainpackError::unsupported(
                &file,
                &format!("target.{}", t.key),
                format!(
                    "{} is denser than the method reached here (solid fraction {natural:.4}, porosity {:.4})",
                    t.written,
                    1.0 - natural
                ),
            ));
        }
        s = next;
    }
    let (_, out, s) = best.expect("at least one pass");
    shrink(scenario, t, out, s, passes, &psd, progress)
}

/// `out` with every radius times `s`, shaken (unless interrupted) and measured again
/// against the distribution `psd`.
fn shrink(
    scenario: &Scenario,
    t: &TargetSpec,
    mut out: RunOutput,
    s: f64,
    passes: u32,
    psd: &Psd,
    progress: &dyn Progress,
) -> Result<RunOutput, GrainpackError> {
    for r in &mut out.radii {
        *r *= s;
    }
    let shaken = if t.shake > 0 && !out.partial {
        Some(shake_specimen(scenario, t.shake, &mut out, psd, progress)?)
    } else {
        None
    };
    let file = scenario.file.clone().unwrap_or_default();
    let container = Container::Domain { spec: &scenario.domain.spec, file: &file };
    let tol = out.metrics.contact_threshold;
    let m = measure_with_contacts(scenario.dimension, &out.centers, &out.radii, container, Some(psd), tol)?;
    let mm = m.metrics;
    let r = &mut out.metrics;
    (r.n, r.density, r.porosity, r.coordination, r.contacts) =
        (mm.n, mm.density, mm.porosity, mm.coordination, mm.contacts);
    (r.fabric_eigenvalues, r.contact_angles, r.overlap) = (mm.fabric_eigenvalues, mm.contact_angles, mm.overlap);
    (r.psd, r.radius) = (mm.psd, mm.radius);
    r.time_s.total += shaken.as_ref().map_or(0.0, |m| m.seconds);
    r.target = Some(TargetMetrics { solid_fraction: t.solid_fraction, scale: s, passes, shake: shaken });
    out.contacts = m.contacts;
    out.coordination = m.coordination;
    // the contact mesh of the natural packing no longer holds (nothing touches)
    out.polygons = None;
    Ok(out)
}

/// Shake the shrunk specimen `out` for `sweeps` sweeps in the scenario's container (built
/// again: the passes built it for the scaled distribution); a cancelled shake leaves the
/// run partial.
fn shake_specimen(
    scenario: &Scenario,
    sweeps: u32,
    out: &mut RunOutput,
    psd: &Psd,
    progress: &dyn Progress,
) -> Result<ShakeMetrics, GrainpackError> {
    let t0 = Instant::now();
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    let params = ShakeParams { sweeps, ..ShakeParams::default() };
    let mut rng = grainpack_core::rng_from_seed(scenario.seed ^ SHAKE_SEED_MIX);
    let (stats, mean_r) = match (&scenario.domain.spec, scenario.dimension) {
        (DomainSpec::Periodic { min, max }, 2) => {
            let cell = PeriodicField::<2>::new([min[0], min[1]], [max[0], max[1]]).map_err(core)?;
            shake_in(&cell, out, &params, &mut rng, progress)
        }
        (DomainSpec::Periodic { min, max }, _) => {
            let cell = PeriodicField::<3>::new([min[0], min[1], min[2]], [max[0], max[1], max[2]]).map_err(core)?;
            shake_in(&cell, out, &params, &mut rng, progress)
        }
        (_, 2) => {
            let domain = super::build_domain_2d(scenario)?;
            let field = grainpack_core::field::DiscreteField2::new(domain.as_ref(), SHAKE_FIELD_CELLS_2D);
            shake_in(&field, out, &params, &mut rng, progress)
        }
        _ => {
            let spec = match &scenario.method {
                MethodSpec::XProtoSphere(x) => x.clone(),
                _ => XpsSpec::default(),
            };
            let built = super::build_domain_3d(scenario, &spec, psd)?;
            shake_in(&Field3(built.domain.as_ref()), out, &params, &mut rng, progress)
        }
    };
    if stats.sweeps < sweeps {
        out.partial = true;
        out.metrics.partial = true;
    }
    Ok(ShakeMetrics {
        sweeps: stats.sweeps,
        accepted: stats.accepted as f64 / stats.moves.max(1) as f64,
        drift_solves: stats.drift_solves,
        rms_displacement_rel: if mean_r > 0.0 { stats.rms_displacement / mean_r } else { 0.0 },
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Shake `out`'s particles in `field`: the stats and the particles' mean radius.
fn shake_in<const D: usize, F: Field<D>>(
    field: &F,
    out: &mut RunOutput,
    params: &ShakeParams,
    rng: &mut grainpack_core::Rng,
    progress: &dyn Progress,
) -> (grainpack_core::shake::ShakeStats, f64) {
    let mut x: Vec<[f64; D]> = out.centers.iter().map(|c| std::array::from_fn(|a| c[a])).collect();
    let stats = shake(&mut x, &out.radii, field, params, rng, progress);
    for (c, q) in out.centers.iter_mut().zip(&x) {
        c[..D].copy_from_slice(q);
    }
    let mean = out.radii.iter().sum::<f64>() / out.radii.len().max(1) as f64;
    (stats, mean)
}
