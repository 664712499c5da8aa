//! Packing to a target solid fraction (`[target]`), looser than the method's natural one,
//! with the size distribution kept exactly and the specimen as homogeneous as the natural
//! packing: the method packs the distribution scaled up by `1 / s` (the same container, so
//! fewer, larger particles), and every radius then shrinks by `s` about its centre, which
//! gives back radii drawn from the distribution itself and a solid fraction
//! `phi_nat s^D`. Shrinking keeps every particle inside any container and apart from every
//! other. `phi_nat` is measured by the pass itself, and `s` corrected from it for the next
//! pass (the natural density depends a little on the particles' size beside the container),
//! until the solid fraction is within [`TARGET_TOLERANCE`] / [`AIM_SHARE`] of the target.

use super::{advancing_front, advancing_front3d, xprotosphere, RunOutput};
use crate::error::GrainpackError;
use crate::metrics::{measure_with_contacts, Container};
use crate::scenario::target::{TargetSpec, TARGET_TOLERANCE};
use crate::scenario::{MethodSpec, Scenario};
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;

/// Passes at most (the second one is usually within the tolerance).
const PASSES: u32 = 4;
/// A pass stops the iteration once within this share of [`TARGET_TOLERANCE`].
const AIM_SHARE: f64 = 4.0;
/// The first pass's guess of the natural solid fraction, by dimension.
const FIRST_GUESS: [f64; 2] = [0.84, 0.62];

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
    for _ in 0..PASSES {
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
    shrink(scenario, out, s, &psd)
}

/// `out` with every radius times `s`, measured again against the distribution `psd`.
fn shrink(scenario: &Scenario, mut out: RunOutput, s: f64, psd: &Psd) -> Result<RunOutput, GrainpackError> {
    for r in &mut out.radii {
        *r *= s;
    }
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
    out.contacts = m.contacts;
    out.coordination = m.coordination;
    // the contact mesh of the natural packing no longer holds (nothing touches)
    out.polygons = None;
    Ok(out)
}
