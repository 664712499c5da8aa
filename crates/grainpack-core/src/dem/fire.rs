//! FIRE (Bitzek et al., *Phys. Rev. Lett.* 97, 170201, 2006, with the FIRE 2.0 restart of
//! Guénolé et al., *Comput. Mater. Sci.* 175, 2020): the published constants and the
//! global control of one step.

use super::relaxation::Relaxation;
use crate::field::Field;

/// Steps of positive power before the time step may grow.
pub const N_DELAY: u32 = 5;
/// Time step growth after [`N_DELAY`] steps of positive power.
pub const F_INC: f64 = 1.1;
/// Time step factor on a restart.
pub const F_DEC: f64 = 0.5;
/// The mixing factor α at a restart.
pub const ALPHA_START: f64 = 0.1;
/// Factor of α while the power stays positive.
pub const F_ALPHA: f64 = 0.99;
/// Default largest time step, relative to the stable step of the plain integrator.
pub const DT_MAX_REL: f64 = 2.5;
/// Smallest time step, relative to it.
pub const DT_MIN_REL: f64 = 0.02;

impl<const D: usize, F: Field<D>> Relaxation<'_, D, F> {
    /// Start FIRE at time step `dt_rel` (relative to the stable step of the plain
    /// integrator, clamped to `[DT_MIN_REL, fire_dt_max]`) instead of 1, for a relaxation
    /// that goes on with an earlier one's work (the compaction's settles). Its first
    /// [`N_DELAY`] steps do not cut the time step on a restart (FIRE 2.0's initial delay: a
    /// start from rest has no power yet), so it does not grow the step again from the
    /// bottom over its first forty steps (a settle may stall after fifty).
    ///
    /// ```
    /// use grainpack_core::dem::{DemParams, Relaxation};
    /// use grainpack_core::domain3::Box3;
    /// use grainpack_core::field::Field3;
    /// let cube = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    /// let field = Field3(&cube);
    /// let radii = [0.2, 0.2];
    /// let x = vec![[0.4, 0.5, 0.5], [0.6, 0.5, 0.5]];
    /// let mut r = Relaxation::new(x, &radii, &field, DemParams::default());
    /// r.warm_start(2.0);
    /// r.step(); // from rest: no power, a restart, but the step is kept
    /// assert_eq!(r.fire_dt_rel(), 2.0);
    /// r.warm_start(100.0); // clamped to the largest step
    /// assert!((r.fire_dt_rel() - DemParams::default().fire_dt_max).abs() < 1e-12);
    /// ```
    pub fn warm_start(&mut self, dt_rel: f64) {
        let hi = self.params.fire_dt_max.max(DT_MIN_REL);
        self.fire_dt = dt_rel.clamp(DT_MIN_REL, hi) * self.dt;
        self.fire_hold = N_DELAY;
    }

    /// FIRE's current time step relative to the stable step of the plain integrator.
    pub fn fire_dt_rel(&self) -> f64 {
        self.fire_dt / self.dt
    }

    /// FIRE's global control from the step's sums ([`Relaxation::gather`]): whether it
    /// restarts, the time step, the mixing factor α and the force weight of the mix,
    /// `α |v| / |a|` over the kicked velocities.
    pub(super) fn fire_control(&mut self, sums: [f64; 4]) -> (bool, f64, f64, f64) {
        let [power, vv0, va0, aa] = sums;
        let restart = power <= 0.0;
        // (a warm start's first steps keep the time step on a restart: see `warm_start`)
        let held = self.fire_hold > 0;
        self.fire_hold = self.fire_hold.saturating_sub(1);
        if restart {
            self.fire_positive = 0;
            if !held {
                self.fire_dt = (self.fire_dt * F_DEC).max(DT_MIN_REL * self.dt);
            }
            self.fire_alpha = ALPHA_START;
        } else {
            self.fire_positive += 1;
            if self.fire_positive > N_DELAY {
                self.fire_dt = (self.fire_dt * F_INC).min(self.params.fire_dt_max.max(DT_MIN_REL) * self.dt);
                self.fire_alpha *= F_ALPHA;
            }
        }
        let (dt, alpha) = (self.fire_dt, self.fire_alpha);
        // |v₀ + dt a|² summed, expanded (a restart zeroes every v₀)
        let vv = if restart { dt * dt * aa } else { (vv0 + 2.0 * dt * va0 + dt * dt * aa).max(0.0) };
        let mix = if aa > 0.0 { alpha * (vv / aa).sqrt() } else { 0.0 };
        (restart, dt, alpha, mix)
    }
}
