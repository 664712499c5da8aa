//! Densification (seed thesis section 6.9.0.3): IS over the final mesh.
//!
//! Every live polygon gets its hole (the largest free circle tangent to three of its
//! particles); the largest hole is filled first, with its tangent circle when that is at
//! most `r_hi`, else with a disk of `r_hi` tangent to two of the triplet. Each insertion
//! splits the polygon and registers the holes of the pieces, so the loop ends when the
//! largest hole is below `r_lo`.

use super::advancing_front::AfState;

impl AfState<'_> {
    /// Fill every polygon hole with the largest disk it admits within `[r_lo, r_hi]`,
    /// splitting holes as disks go in, until the largest hole is below `r_lo`.
    /// Returns the number of disks added.
    pub(crate) fn densify_holes(&mut self, r_lo: f64, r_hi: f64) -> usize {
        if r_lo.is_nan() || r_lo <= 0.0 || r_hi < r_lo {
            return 0;
        }
        self.track_holes = true;
        self.holes.clear();
        self.holes.min_radius = Some(r_lo);
        let faces: Vec<u32> = self.mesh.faces().map(|(id, _)| id).collect();
        self.update_holes(&faces, &[]);
        // each insertion splits a polygon into at least two, and each failed hole is
        // dropped: the loop is bounded by the holes ever registered; the budget is a guard
        let mut budget = 16 * (self.mesh.polygon_count() + self.centers.len()) + 1024;
        let mut added = 0;
        while let Some(h) = self.holes.largest().copied() {
            if h.tangent_radius < r_lo || budget == 0 {
                break;
            }
            budget -= 1;
            self.holes.remove(h.face);
            if h.tangent_radius <= r_hi {
                if let Some(contacts) = self.hole_exact(&h) {
                    self.insert(h.center, h.tangent_radius, &contacts);
                    added += 1;
                }
            } else if let Some((p, contacts)) = self.hole_position(&h, r_hi) {
                self.insert(p, r_hi, &contacts);
                added += 1;
            }
        }
        added
    }
}
