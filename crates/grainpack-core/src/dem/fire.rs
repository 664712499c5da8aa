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
    /// FIRE's global control from the step's sums ([`Relaxation::gather`]): whether it
    /// restarts, the time step, the mixing factor α and the force weight of the mix,
    /// `α |v| / |a|` over the kicked velocities.
    pub(super) fn fire_control(&mut self, sums: [f64; 4]) -> (bool, f64, f64, f64) {
        let [power, vv0, va0, aa] = sums;
        let restart = power <= 0.0;
        if restart {
            self.fire_positive = 0;
            self.fire_dt = (self.fire_dt * F_DEC).max(DT_MIN_REL * self.dt);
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
