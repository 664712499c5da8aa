//! What a 3D advancing-front run returns: the spheres and the run's counters.

use serde::Serialize;

/// Counters and phase times of a run (for `metrics.json`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Af3dStats {
    /// Loop iterations (one radius tried at one front each).
    pub iterations: u64,
    /// Spheres placed tangent to three spheres.
    pub triple_placements: u64,
    /// Spheres placed tangent to two spheres and the wall.
    pub wall_placements: u64,
    /// Times a drawn radius found no valid position.
    pub rejected_radii: u64,
    /// Fronts removed from the queue.
    pub front_removals: u64,
    /// Candidate centres computed.
    pub candidates: u64,
    /// Times the front was started again in free space after it died (the first seed
    /// included).
    pub seedings: u64,
    /// Radii left in the previously- and newly-rejected queues at the end.
    pub queue_prev: usize,
    pub queue_new: usize,
    /// Largest size the previously-rejected queue reached.
    pub queue_prev_max: usize,
    /// Seconds spent in the front loop and in the search for free space.
    pub generation_s: f64,
    pub reseed_s: f64,
}

impl Af3dStats {
    /// Add another run's counters (times add up as CPU time; maxima take the larger).
    pub fn accumulate(&mut self, o: &Af3dStats) {
        self.iterations += o.iterations;
        self.triple_placements += o.triple_placements;
        self.wall_placements += o.wall_placements;
        self.rejected_radii += o.rejected_radii;
        self.front_removals += o.front_removals;
        self.candidates += o.candidates;
        self.seedings += o.seedings;
        self.queue_prev += o.queue_prev;
        self.queue_new += o.queue_new;
        self.queue_prev_max = self.queue_prev_max.max(o.queue_prev_max);
        self.generation_s += o.generation_s;
        self.reseed_s += o.reseed_s;
    }
}

/// A 3D packing by the advancing front.
#[derive(Debug, Clone, PartialEq)]
pub struct Af3dPacking {
    /// Sphere centres, in placement order.
    pub centers: Vec<[f64; 3]>,
    /// Radii, drawn from the distribution.
    pub radii: Vec<f64>,
    pub stats: Af3dStats,
    /// True when the run was cancelled and stopped early.
    pub partial: bool,
}
