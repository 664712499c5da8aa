//! The rejected-radius queues of the thesis's Algorithm 2: a radius that finds no place
//! waits and is offered again before any new draw, so the placed radii follow the
//! distribution rather than the radii that fit most easily. Both advancing fronts (2D and
//! 3D) draw through them.

use crate::psd::Psd;
use crate::Rng;
use std::collections::VecDeque;

/// Previously rejected radii (tried first) and radii rejected since the last placement.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct RadiusQueues {
    pub prev: VecDeque<f64>,
    pub newly: Vec<f64>,
    pub prev_max: usize,
}

impl RadiusQueues {
    /// The next radius to try: the oldest waiting one, else a fresh draw.
    pub fn next(&mut self, psd: &Psd, rng: &mut Rng) -> f64 {
        match self.prev.pop_front() {
            Some(r) => r,
            None => psd.sample(rng),
        }
    }
    /// Radius `r` found no place: it waits; a full queue is offered again.
    pub fn reject(&mut self, r: f64, max_queue_size: usize) {
        self.newly.push(r);
        if self.newly.len() > max_queue_size {
            self.flush();
        }
    }
    /// Offer the newly rejected radii again (after a placement changed the front).
    pub fn flush(&mut self) {
        self.prev.extend(self.newly.drain(..));
        self.prev_max = self.prev_max.max(self.prev.len());
    }
}
