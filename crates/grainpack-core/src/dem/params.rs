//! The relaxation's settings ([`DemParams`], the scenario's `[method.relax]` table) and
//! their ranges, checked once by [`DemParams::problems`].

use super::fire::{DT_MAX_REL, DT_MIN_REL};
use super::relaxation::CHECK_EVERY;
#[cfg(doc)]
use super::relaxation::STALL_GAIN;
use crate::CoreError;
use serde::Serialize;

/// Default of `stall_steps`: a relaxation stops once its largest overlap has not fallen by
/// [`STALL_GAIN`] over this many steps.
pub const STALL_STEPS: u32 = 200;
/// Largest `stall_steps` (far past the default step budget: the stall stop is then off).
pub const STALL_STEPS_MAX: u32 = 1_000_000;
/// Largest FIRE time step a scenario may ask for, relative to the stable step (FIRE
/// restarts whenever the step overshoots, so a larger one only wastes steps).
pub const DT_MAX_LIMIT: f64 = 20.0;
/// Largest damping `λ` of Eq. 8 (excluded): at 1 a particle at rest never starts moving.
pub const DAMPING_MAX: f64 = 1.0;
/// Largest restitution `e` of Eq. 9 (included: an elastic wall).
pub const RESTITUTION_MAX: f64 = 1.0;

/// Relaxation parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemParams {
    /// Most steps of one relaxation.
    pub steps: u32,
    /// Young-like modulus `Y` of `k_i = Y r_i^(D-2)`.
    pub stiffness: f64,
    /// Damping `λ` of Eq. 8, in [0, 1).
    pub damping: f64,
    /// Restitution `e` of the boundary correction (Eq. 9), in [0, 1].
    pub restitution: f64,
    /// Stop once the largest overlap relative to `r_i + r_j` is below this.
    pub stop_overlap: f64,
    /// Stop a particle that touches nothing (grainpack's addition to Eqs. 7-9: the
    /// relaxation removes overlaps by the smallest moves instead of stirring the packing
    /// into a gas that closes every hole the next insertion could fill).
    pub stop_free: bool,
    /// How velocities are damped.
    pub integrator: Integrator,
    /// FIRE's largest time step, relative to the stable step of the plain integrator
    /// (default [`super::fire::DT_MAX_REL`]; at least [`super::fire::DT_MIN_REL`]).
    pub fire_dt_max: f64,
    /// A relaxation run with the stall stop ends once its largest overlap has not fallen by
    /// [`STALL_GAIN`] over this many steps (default [`STALL_STEPS`]; checked every
    /// [`CHECK_EVERY`] steps).
    pub stall_steps: u32,
}

impl Default for DemParams {
    /// The paper's relaxation (Algorithm 2: 1000 steps, section 4.3's damping) with FIRE.
    fn default() -> Self {
        DemParams {
            steps: 1000,
            stiffness: 1.0,
            damping: 0.2,
            restitution: 0.5,
            stop_overlap: 1e-6,
            stop_free: true,
            integrator: Integrator::Fire,
            fire_dt_max: DT_MAX_REL,
            stall_steps: STALL_STEPS,
        }
    }
}

impl DemParams {
    /// Every problem with these settings, one per key, named `{prefix}.key` (the scenario's
    /// `method.relax`); empty when they are usable.
    ///
    /// ```
    /// use grainpack_core::dem::DemParams;
    /// let p = DemParams { restitution: 1.5, ..DemParams::default() };
    /// let found: Vec<String> = p.problems("method.relax").iter().map(|e| e.to_string()).collect();
    /// assert_eq!(found, ["method.relax.restitution: must lie in [0, 1], found 1.5"]);
    /// ```
    pub fn problems(&self, prefix: &str) -> Vec<CoreError> {
        let mut out = Vec::new();
        let mut check = |ok: bool, key: &str, message: String| {
            if !ok {
                out.push(CoreError::param(format!("{prefix}.{key}"), message));
            }
        };
        let s = self.stiffness;
        check(s > 0.0 && s.is_finite(), "stiffness", format!("must be a positive number, found {s}"));
        let d = self.damping;
        check((0.0..DAMPING_MAX).contains(&d), "damping", format!("must lie in [0, {DAMPING_MAX}), found {d}"));
        let e = self.restitution;
        check(
            (0.0..=RESTITUTION_MAX).contains(&e),
            "restitution",
            format!("must lie in [0, {RESTITUTION_MAX}], found {e}"),
        );
        let t = self.fire_dt_max;
        check(
            (DT_MIN_REL..=DT_MAX_LIMIT).contains(&t),
            "dt_max",
            format!("must lie in [{DT_MIN_REL}, {DT_MAX_LIMIT}] (FIRE's largest step over the stable step), found {t}"),
        );
        let n = self.stall_steps;
        check(
            (CHECK_EVERY..=STALL_STEPS_MAX).contains(&n),
            "stall_steps",
            format!("must be an integer between {CHECK_EVERY} and {STALL_STEPS_MAX}, found {n}"),
        );
        let o = self.stop_overlap;
        check(o > 0.0 && o.is_finite(), "stop_overlap", format!("must be a positive number, found {o}"));
        out
    }
}

/// The damping of the relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// The paper's sign-based damping of Eq. 8 at a fixed time step.
    Paper,
    /// FIRE (Bitzek et al., *Phys. Rev. Lett.* 97, 170201, 2006, with the FIRE 2.0 restart
    /// of Guénolé et al., *Comput. Mater. Sci.* 175, 2020): velocities are mixed towards
    /// the forces, the time step grows while the power `F · v` stays positive, and every
    /// particle stops when it turns negative. Same forces (Eq. 7) and walls (Eq. 9); an
    /// energy minimiser that compacts a crowded packing in far fewer steps than Eq. 8.
    Fire,
}
