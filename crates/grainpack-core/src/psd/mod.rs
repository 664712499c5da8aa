//! Particle size distributions: the specification a user writes ([`PsdSpec`]), a validated
//! sampler ([`Psd`]) drawing radii by inverse CDF from an explicit generator, and the
//! fidelity measures (chi-square, Bhattacharyya, Jensen-Shannon, Kullback-Leibler) of an
//! achieved set of radii against the target ([`fidelity`], binned exactly as
//! `tools/verify.py` bins them).

mod spec;

mod balance;
mod fidelity;
mod math;
mod queues;
mod sampler;
#[cfg(test)]
mod tests;
mod validate;

pub use balance::RadiusBalance;
pub use fidelity::{fidelity, BinLayout, PsdFidelity, TargetBins};
pub(crate) use queues::RadiusQueues;
pub use sampler::Psd;
pub use spec::{Basis, PsdSpec, RadiusDistribution};
