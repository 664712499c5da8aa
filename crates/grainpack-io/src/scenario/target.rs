//! The `[target]` table: a solid fraction (or porosity) to reach instead of the densest
//! packing the method makes, refused here when the method cannot reach it.

use super::error::Problems;
use super::method::MethodSpec;
use super::reader::Section;

/// A target: the solid fraction the packing must reach (within [`TARGET_TOLERANCE`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetSpec {
    pub solid_fraction: f64,
    /// The key it was written with (`porosity` or `solid_fraction`) and its value, for messages.
    pub key: &'static str,
    pub written: f64,
    /// Sweeps of the shake that evens out the shrunk specimen (`shake`, 0: none).
    pub shake: u32,
}

/// Sweeps of the shake by default (`[target] shake`): the drift evens out the density of
/// the shared target scenarios (a box and a periodic cell) within 100 to 200 sweeps, and
/// the wall layers of a 3D box within about 500 (docs/scenarios.md, "Target").
pub const SHAKE_SWEEPS_DEFAULT: u32 = 500;
/// The most sweeps `[target] shake` takes.
pub const SHAKE_SWEEPS_MAX: i64 = 1_000_000;

/// How near the packing's solid fraction must come to its target.
pub const TARGET_TOLERANCE: f64 = 0.002;
/// The loosest target accepted (solid fraction): below it the shrunk particles are far
/// too small beside the container for the method to have placed them as a specimen.
pub const TARGET_MIN_SOLID_FRACTION: f64 = 0.05;

/// The densest solid fraction each method reaches in every container of the shared
/// scenarios, with a margin (a target up to it is reached by shrinking a natural packing):
/// the 2D advancing front (0.83-0.90 seen), the 3D advancing front (0.58-0.61),
/// XProtoSphere in 2D (0.80-0.85) and 3D (0.62-0.68).
pub const REACHABLE_AF_2D: f64 = 0.80;
pub const REACHABLE_AF_3D: f64 = 0.56;
/// The 3D advancing front with `compact = true`: a little below what its compaction reaches
/// in the box and the bunny (docs/af3d.md, BENCHMARKS.md).
pub const REACHABLE_AF_3D_COMPACT: f64 = 0.60;
pub const REACHABLE_XPS_2D: f64 = 0.78;
pub const REACHABLE_XPS_3D: f64 = 0.60;

/// The densest target `method` reaches in dimension `dim`.
pub fn reachable(method: &MethodSpec, dim: u8) -> f64 {
    match (method, dim) {
        (MethodSpec::AdvancingFront(_), _) => REACHABLE_AF_2D,
        (MethodSpec::AdvancingFront3(s), _) if s.compact.is_some() => REACHABLE_AF_3D_COMPACT,
        (MethodSpec::AdvancingFront3(_), _) => REACHABLE_AF_3D,
        (MethodSpec::XProtoSphere(_), 2) => REACHABLE_XPS_2D,
        (MethodSpec::XProtoSphere(_), _) => REACHABLE_XPS_3D,
    }
}

/// Reads `[target]`: exactly one of `porosity` and `solid_fraction`, and `shake`.
pub(crate) fn parse(mut s: Section<'_>, p: &mut Problems) -> Option<TargetSpec> {
    let porosity = s.f64(p, "porosity");
    let solid = s.f64(p, "solid_fraction");
    let shake = s.int(p, "shake", 0, SHAKE_SWEEPS_MAX).map_or(SHAKE_SWEEPS_DEFAULT, |v| v as u32);
    let out = match (porosity, solid) {
        (Some(_), Some(_)) => {
            p.push(s.key("porosity"), "give porosity or solid_fraction, not both");
            None
        }
        (None, None) => {
            if !s.table_has("porosity") && !s.table_has("solid_fraction") {
                p.push(s.key("porosity"), "missing: [target] takes porosity = 0.3 or solid_fraction = 0.7");
            }
            None
        }
        (Some(v), None) => Some(TargetSpec { solid_fraction: 1.0 - v, key: "porosity", written: v, shake }),
        (None, Some(v)) => Some(TargetSpec { solid_fraction: v, key: "solid_fraction", written: v, shake }),
    };
    s.finish(p);
    let t = out?;
    let written = t.written;
    if !(t.solid_fraction.is_finite() && t.solid_fraction > 0.0 && t.solid_fraction < 1.0) {
        p.push(format!("target.{}", t.key), format!("must lie strictly between 0 and 1, found {written}"));
        return None;
    }
    Some(t)
}

/// The target against what `method` reaches: a message naming the reachable range, or none.
pub(crate) fn check_reachable(t: &TargetSpec, method: &MethodSpec, dim: u8) -> Option<String> {
    let hi = reachable(method, dim);
    let lo = TARGET_MIN_SOLID_FRACTION;
    if t.solid_fraction <= hi && t.solid_fraction >= lo {
        return None;
    }
    let range =
        format!("this method reaches solid fraction {lo} .. {hi} (porosity {:.2} .. {:.2})", 1.0 - hi, 1.0 - lo);
    let written = t.written;
    let why = if t.solid_fraction > hi { "denser than" } else { "looser than" };
    Some(format!("{written} is {why} the method reaches: {range}"))
}
