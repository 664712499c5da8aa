//! Packing a container of several disconnected components: each is packed on its own
//! (seed thesis section 3.3), in parallel (rayon), largest first. Component `k` draws
//! from stream `k` of the scenario's ChaCha8 generator, so the result does not depend on
//! the number of threads; component 0 is exactly the single-container run.

use super::front::pack;
use super::params::Af3dParams;
use super::stats::Af3dPacking;
use super::Field;
use crate::error::CoreError;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::rng_from_seed;
use rayon::prelude::*;

/// The outcome of one component.
#[derive(Debug, Clone, PartialEq)]
pub enum Af3dComponent {
    /// Packed.
    Packed(Af3dPacking),
    /// No sphere of the distribution fits (the reason says why).
    TooSmall(String),
}

/// Pack every field of `fields` (the components of one container); `params[k]` are
/// component `k`'s. Results come back in component order.
pub fn pack_components(
    fields: &[&dyn Field<3>],
    params: &[Af3dParams],
    psd: &Psd,
    seed: u64,
    progress: &dyn Progress,
) -> Result<Vec<Af3dComponent>, CoreError> {
    if fields.len() != params.len() {
        return Err(CoreError::param("domain", "one parameter set per component is needed"));
    }
    let mut order: Vec<usize> = (0..fields.len()).collect();
    order.sort_by(|&a, &b| fields[b].measure().total_cmp(&fields[a].measure()).then(a.cmp(&b)));
    let results: Vec<(usize, Result<Af3dComponent, CoreError>)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&k| {
            let mut rng = rng_from_seed(seed);
            rng.set_stream(k as u64);
            let r = match pack(fields[k], psd, &params[k], &mut rng, progress) {
                Ok(p) => Ok(Af3dComponent::Packed(p)),
                Err(CoreError::Domain(msg)) => Ok(Af3dComponent::TooSmall(msg)),
                Err(e) => Err(e),
            };
            (k, r)
        })
        .collect();
    let mut out: Vec<Option<Af3dComponent>> = vec![None; fields.len()];
    for (k, r) in results {
        out[k] = Some(r?);
    }
    Ok(out.into_iter().flatten().collect())
}
