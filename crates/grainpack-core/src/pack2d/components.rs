//! Packing a domain of several connected components (seed thesis section 3.3: "the
//! packing procedure is applied to each component independently").
//!
//! Components run in parallel on all cores (rayon), largest first so that the longest
//! job starts at once. Component `k` draws from its own stream `k` of the scenario's
//! ChaCha8 generator, so the packing of each component, and the whole, does not depend on
//! the number of threads or the order in which they finish. Component 0 with stream 0 is
//! exactly the single-domain run.

use super::advancing_front::{pack_advancing_front, AfStats, Packing2};
use super::params::AfParams;
use crate::domain::Domain2;
use crate::error::CoreError;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::rng_from_seed;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Fewer particles than this and a component is not packed: two seeds and one disk
/// resting on them is the least an advancing front builds.
pub const MIN_COMPONENT_PARTICLES: usize = 3;

/// The outcome of one component.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one value per component, moved once: boxing buys nothing
pub enum ComponentResult {
    /// Packed.
    Packed(Packing2),
    /// Too small for [`MIN_COMPONENT_PARTICLES`] particles of the distribution (the
    /// reason says what failed).
    TooSmall(String),
}

/// Sums the progress of components running at once into one report.
struct SharedProgress<'a> {
    inner: &'a dyn Progress,
    done: Vec<AtomicU64>,
    expected: u64,
    last: Mutex<()>,
}

struct ComponentProgress<'a, 'b> {
    shared: &'b SharedProgress<'a>,
    k: usize,
}

impl Progress for ComponentProgress<'_, '_> {
    fn update(&self, phase: &str, done: u64, _expected: u64) {
        self.shared.done[self.k].store(done, Ordering::Relaxed);
        // one report at a time; skip when another thread is reporting
        if let Ok(_g) = self.shared.last.try_lock() {
            let total: u64 = self.shared.done.iter().map(|d| d.load(Ordering::Relaxed)).sum();
            self.shared.inner.update(phase, total, self.shared.expected);
        }
    }
    fn cancelled(&self) -> bool {
        self.shared.inner.cancelled()
    }
}

/// Pack every domain of `domains` (the components of one container) with the advancing
/// front. `params[k]` are the parameters of component `k` (they differ only by
/// `seed_position`). Results come back in component order.
pub fn pack_components(
    domains: &[&dyn Domain2],
    params: &[AfParams],
    psd: &Psd,
    seed: u64,
    progress: &dyn Progress,
) -> Result<Vec<ComponentResult>, CoreError> {
    assert_eq!(domains.len(), params.len(), "one parameter set per component");
    let expected: u64 = domains.iter().map(|d| (d.area() * 0.9 / psd.mean_measure()).ceil() as u64).sum();
    let shared = SharedProgress {
        inner: progress,
        done: domains.iter().map(|_| AtomicU64::new(0)).collect(),
        expected,
        last: Mutex::new(()),
    };
    let mut order: Vec<usize> = (0..domains.len()).collect();
    order.sort_by(|&a, &b| domains[b].area().total_cmp(&domains[a].area()).then(a.cmp(&b)));
    let results: Vec<(usize, Result<ComponentResult, CoreError>)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&k| {
            let mut rng = rng_from_seed(seed);
            rng.set_stream(k as u64);
            let pr = ComponentProgress { shared: &shared, k };
            let r = match pack_advancing_front(domains[k], psd, &params[k], &mut rng, &pr) {
                Ok(p) if p.centers.len() >= MIN_COMPONENT_PARTICLES || p.partial => Ok(ComponentResult::Packed(p)),
                Ok(p) => Ok(ComponentResult::TooSmall(format!("only {} particles fit", p.centers.len()))),
                Err(CoreError::Domain(msg)) => Ok(ComponentResult::TooSmall(msg)),
                Err(e) => Err(e),
            };
            (k, r)
        })
        .collect();
    let mut out: Vec<Option<ComponentResult>> = vec![None; domains.len()];
    for (k, r) in results {
        out[k] = Some(r?);
    }
    Ok(out.into_iter().map(|r| r.expect("every component has a result")).collect())
}

impl AfStats {
    /// Add the counters and times of another run (times add up as CPU time).
    pub fn accumulate(&mut self, o: &AfStats) {
        self.iterations += o.iterations;
        self.rejected_radii += o.rejected_radii;
        self.front_removals += o.front_removals;
        self.inside_insertions += o.inside_insertions;
        self.queue_prev += o.queue_prev;
        self.queue_new += o.queue_new;
        self.queue_prev_max = self.queue_prev_max.max(o.queue_prev_max);
        self.relocations += o.relocations;
        self.rollbacks += o.rollbacks;
        self.generation_s += o.generation_s;
        self.hole_insertions += o.hole_insertions;
        self.boundary_insertions += o.boundary_insertions;
        self.boundary_s += o.boundary_s;
        self.densify_hole_insertions += o.densify_hole_insertions;
        self.densify_boundary_insertions += o.densify_boundary_insertions;
        self.densify_s += o.densify_s;
        let n = self.pre_densify_n + o.pre_densify_n;
        if n > 0 {
            self.pre_densify_mean_radius = (self.pre_densify_mean_radius * self.pre_densify_n as f64
                + o.pre_densify_mean_radius * o.pre_densify_n as f64)
                / n as f64;
        }
        self.pre_densify_n = n;
        self.relocation_s += o.relocation_s;
        self.wall_insertions += o.wall_insertions;
        self.reseeded_fronts += o.reseeded_fronts;
        self.reseed_insertions += o.reseed_insertions;
        self.reseed_s += o.reseed_s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{Box2, Domain2};
    use crate::geometry::DVec2;
    use crate::pack2d::Variant;
    use crate::progress::NoProgress;
    use crate::psd::{Basis, PsdSpec, RadiusDistribution};

    #[test]
    fn components_are_independent_of_each_other_and_of_threads() {
        let psd = Psd::new(
            PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.2, max: 0.5 }, basis: Basis::Number },
            2,
        )
        .unwrap();
        let boxes: Vec<Box2> = (0..4)
            .map(|k| {
                Box2::new(DVec2::new(20.0 * k as f64, 0.0), DVec2::new(20.0 * k as f64 + 8.0 + k as f64, 6.0)).unwrap()
            })
            .chain(std::iter::once(Box2::new(DVec2::new(-10.0, 0.0), DVec2::new(-9.7, 0.3)).unwrap()))
            .collect();
        let params = vec![AfParams::for_variant(Variant::AFMesh); boxes.len()];
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let refs: Vec<&dyn Domain2> = boxes.iter().map(|b| b as &dyn Domain2).collect();
            pool.install(|| pack_components(&refs, &params, &psd, 9, &NoProgress).unwrap())
        };
        let (a, b) = (run(1), run(3));
        assert_eq!(a.len(), 5);
        for (x, y) in a.iter().zip(&b) {
            match (x, y) {
                (ComponentResult::Packed(p), ComponentResult::Packed(q)) => {
                    assert_eq!(p.centers, q.centers);
                    assert_eq!(p.radii, q.radii);
                }
                (ComponentResult::TooSmall(_), ComponentResult::TooSmall(_)) => {}
                _ => panic!("different outcomes"),
            }
        }
        assert!(matches!(a[4], ComponentResult::TooSmall(_)));
        // component 0 on stream 0 is the single-domain run
        let mut rng = rng_from_seed(9);
        let single = pack_advancing_front(&boxes[0], &psd, &params[0], &mut rng, &NoProgress).unwrap();
        match &a[0] {
            ComponentResult::Packed(p) => assert_eq!(p.centers, single.centers),
            _ => panic!(),
        }
        for (k, r) in a.iter().enumerate().take(4) {
            if let ComponentResult::Packed(p) = r {
                assert!(p.centers.iter().zip(&p.radii).all(|(&c, &r)| boxes[k].contains_disk(c, r, 1e-9)));
            }
        }
    }
}
