//! The settings of XProtoSphere (the scenario keys of `[method]`, defaults from the paper)
//! and their one validation: the scenario reader and [`super::pack`] both call
//! [`XpsParams::problems`], whose ranges are the constants below.

use crate::dem::DemParams;
use crate::CoreError;
use serde::Serialize;

/// Default inflation factor (radius): 1, off, the paper's protocol.
pub const INFLATE_DEFAULT: f64 = 1.0;
/// Largest inflation factor a scenario may ask for.
pub const INFLATE_MAX: f64 = 1.5;
/// The relaxation's stop overlap (relative to `r_i + r_j`) that the scenarios use.
pub const RELAX_STOP_OVERLAP: f64 = 1e-6;
/// Fewest insertion rounds.
pub const INSERTIONS_MIN: u32 = 1;
/// Fewest prototype cells along the longest side of an explicit grid (0: automatic).
pub const GRID_MIN: u32 = 2;
/// Largest overlap tolerance `ξ`: at 1 a new sphere's centre may reach another's surface.
pub const OVERLAP_TOLERANCE_MAX: f64 = 1.0;
/// Largest `ρ` of the offset field (Eq. 6), relative to the deepest distance.
pub const ODDF_MAX: f64 = 1.0;
/// Most radius-swap partners per compressed sphere.
pub const SWAP_TRIES_MAX: u32 = 1024;
/// Largest `local_reach` (in largest radii: past it the region is the whole packing).
pub const LOCAL_REACH_MAX: f64 = 1000.0;

/// Parameters (scenario keys of `[method]`, defaults from the paper: [`XpsParams::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct XpsParams {
    /// Most insertion rounds (Algorithm 3's "maximum insertion number").
    pub insertions: u32,
    /// Prototype cells along the longest side of the container's box; 0: automatic (see
    /// `PROTOTYPE_CELL_AUTO_REL`, docs/xps-tuning.md; at most `MAX_PROTOTYPE_CELLS` cells).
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
    /// Compression by inflation (grainpack's addition, used only with relaxation): the
    /// rounds insert radii divided by this factor, and once they stall the relaxation grows
    /// every sphere back to its drawn radius (`INFLATE_STEP` at a time), rearranging the
    /// packing towards jamming the way Lubachevsky-Stillinger compression does. 1 = off
    /// (the paper's protocol).
    pub inflate: f64,
    /// Radius swaps while inflating ([`super::swap`]): partners each compressed sphere tries after
    /// every growth and before every removal; 0 = off. Scenarios default to
    /// [`super::swap::SWAP_TRIES`].
    pub swap_tries: u32,
    /// Local relaxation of the rounds near jamming ([`super::local`]): the spheres within
    /// this many largest radii of the ones a round inserted move, the rest is held; 0 = off
    /// (the default: the whole packing relaxes every round, which packs denser).
    pub local_reach: f64,
}

impl Default for XpsParams {
    /// The paper's settings (Table 1, section 4.3) with the relaxation on.
    fn default() -> Self {
        XpsParams {
            insertions: 200,
            grid: 0,
            cooling_k: 0.01,
            radius_tolerance: 0.01,
            overlap_tolerance: 0.5,
            oddf: (0.04, 0.2),
            relax: Some(DemParams { stop_overlap: RELAX_STOP_OVERLAP, ..DemParams::default() }),
            inflate: INFLATE_DEFAULT,
            swap_tries: super::swap::SWAP_TRIES,
            local_reach: 0.0,
        }
    }
}

impl XpsParams {
    /// Every problem with these parameters, one per key, as [`CoreError::InvalidParameter`]
    /// with the scenario key (`method.…`); empty when they are usable.
    ///
    /// ```
    /// use grainpack_core::xps::XpsParams;
    /// let mut p = XpsParams::default();
    /// assert!(p.problems().is_empty());
    /// p.overlap_tolerance = 1.5;
    /// p.relax.as_mut().unwrap().damping = 1.0;
    /// let keys: Vec<String> = p.problems().iter().map(|e| e.to_string()).collect();
    /// assert_eq!(keys, ["method.overlap_tolerance: must lie in [0, 1], found 1.5",
    ///                   "method.relax.damping: must lie in [0, 1), found 1"]);
    /// ```
    pub fn problems(&self) -> Vec<CoreError> {
        let mut out = Vec::new();
        let mut check = |ok: bool, key: &str, message: String| {
            if !ok {
                out.push(CoreError::param(key, message));
            }
        };
        let p = self;
        check(p.insertions >= INSERTIONS_MIN, "method.insertions", at_least(INSERTIONS_MIN, p.insertions));
        check(
            p.grid == 0 || p.grid >= GRID_MIN,
            "method.grid",
            format!("must be an integer at least {GRID_MIN} (cells along the longest side), found {}", p.grid),
        );
        check(p.cooling_k > 0.0 && p.cooling_k.is_finite(), "method.cooling_k", positive(p.cooling_k));
        check(
            p.radius_tolerance > 0.0 && p.radius_tolerance < 1.0,
            "method.radius_tolerance",
            format!("must lie in (0, 1), found {}", p.radius_tolerance),
        );
        check(
            (0.0..=OVERLAP_TOLERANCE_MAX).contains(&p.overlap_tolerance),
            "method.overlap_tolerance",
            format!("must lie in [0, {OVERLAP_TOLERANCE_MAX}], found {}", p.overlap_tolerance),
        );
        let (lo, hi) = p.oddf;
        let in_range = |x: f64| (0.0..=ODDF_MAX).contains(&x);
        check(in_range(lo), "method.oddf.min", format!("must lie in [0, {ODDF_MAX}], found {lo}"));
        check(in_range(hi), "method.oddf.max", format!("must lie in [0, {ODDF_MAX}], found {hi}"));
        check(
            !(in_range(lo) && in_range(hi)) || lo <= hi,
            "method.oddf.min",
            format!("min must not exceed max, found min = {lo} > max = {hi}"),
        );
        check(
            (1.0..=INFLATE_MAX).contains(&p.inflate),
            "method.inflate",
            format!("must lie in [1, {INFLATE_MAX}] (a radius factor; 1 = off), found {}", p.inflate),
        );
        check(
            p.swap_tries <= SWAP_TRIES_MAX,
            "method.swap_tries",
            format!("must be an integer between 0 and {SWAP_TRIES_MAX}, found {}", p.swap_tries),
        );
        check(
            (0.0..=LOCAL_REACH_MAX).contains(&p.local_reach),
            "method.relax.local_reach",
            format!("must lie in [0, {LOCAL_REACH_MAX}] (largest radii; 0 = off), found {}", p.local_reach),
        );
        if let Some(r) = &p.relax {
            out.extend(r.problems("method.relax"));
        }
        out
    }
}

/// Check parameters before any work: the first of [`XpsParams::problems`].
pub fn validate(p: &XpsParams) -> Result<(), CoreError> {
    match p.problems().into_iter().next() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The message for an integer below `min`.
fn at_least(min: u32, found: u32) -> String {
    format!("must be an integer at least {min}, found {found}")
}

/// The message for a number that must be positive.
fn positive(found: f64) -> String {
    format!("must be a positive number, found {found}")
}
