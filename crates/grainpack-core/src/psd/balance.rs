//! Keeping a packing's radii to its distribution while spheres leave it and some come
//! back: the radii are cut into strata (quantiles of the radii the packing started with,
//! by number and by volume, so that the few large spheres that carry much of the mass get
//! strata of their own), and a sphere may come back into a stratum only while that
//! stratum's net loss (removed less put back) stays within a slack of its share of the
//! total net loss. Holes take small spheres far more often than large ones, so without
//! this a refill would tilt the distribution towards its small end.

/// Net losses per stratum of radii, and how far below their share one may fall.
#[derive(Debug, Clone)]
pub struct RadiusBalance {
    /// The inner edges between the strata (ascending).
    edges: Vec<f64>,
    /// Per stratum: the radii the packing started with; and all of them.
    count: Vec<f64>,
    n: f64,
    /// Per stratum: spheres removed less spheres put back.
    net: Vec<i64>,
    /// How far a stratum's net loss may fall below its share, in square roots of its
    /// count (the sampling noise of the count).
    slack: f64,
}

impl RadiusBalance {
    /// Strata over `radii` of spheres (`dim` 2: disks, 3: spheres): the union of `strata`
    /// quantiles by number and `strata` by volume (`radii^dim`), a stratum's net loss kept
    /// no more than `slack` square roots of its count below its share of the total.
    ///
    /// ```
    /// use grainpack_core::psd::RadiusBalance;
    /// // half the spheres of radius 1, half of radius 2: two strata of 50
    /// let radii: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 1.0 } else { 2.0 }).collect();
    /// let mut b = RadiusBalance::new(&radii, 3, 4, 0.1);
    /// for r in [1.0, 1.0, 2.0, 2.0] {
    ///     b.removed(r);
    /// }
    /// // a small sphere comes back, then a second one would leave its stratum too far behind
    /// assert!(b.allows(1.0));
    /// b.put_back(1.0);
    /// assert!(!b.allows(1.0));
    /// assert!(b.allows(2.0));
    /// ```
    pub fn new(radii: &[f64], dim: i32, strata: usize, slack: f64) -> Self {
        let mut sorted = radii.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let k = strata.clamp(1, n.max(1));
        let mut edges: Vec<f64> = (1..k).map(|q| sorted[q * n / k]).collect();
        let mut cum = Vec::with_capacity(n);
        let mut total = 0.0;
        for r in &sorted {
            total += r.powi(dim);
            cum.push(total);
        }
        edges.extend((1..k).map(|q| sorted[cum.partition_point(|&c| c < total * q as f64 / k as f64).min(n - 1)]));
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        // (an edge at the smallest radius would leave the stratum below it empty)
        edges.retain(|&e| sorted.first().is_some_and(|&s| e > s));
        let mut count = vec![0.0; edges.len() + 1];
        for &r in &sorted {
            count[edges.partition_point(|&e| e <= r)] += 1.0;
        }
        RadiusBalance { net: vec![0; count.len()], edges, count, n: n as f64, slack }
    }

    /// No strata: every sphere may come back.
    pub fn unlimited() -> Self {
        RadiusBalance { edges: Vec::new(), count: vec![1.0], n: 1.0, net: vec![0], slack: f64::INFINITY }
    }

    fn stratum(&self, r: f64) -> usize {
        self.edges.partition_point(|&e| e <= r)
    }

    /// A sphere of radius `r` left.
    pub fn removed(&mut self, r: f64) {
        let s = self.stratum(r);
        self.net[s] += 1;
    }

    /// Whether a sphere of radius `r` may come back: its stratum's net loss, less one, stays
    /// within the slack of its share of the total net loss after it.
    pub fn allows(&self, r: f64) -> bool {
        let s = self.stratum(r);
        let total: i64 = self.net.iter().sum();
        let share = (total - 1) as f64 * self.count[s] / self.n;
        (self.net[s] - 1) as f64 >= share - self.slack * self.count[s].sqrt()
    }

    /// A sphere of radius `r` came back.
    pub fn put_back(&mut self, r: f64) {
        let s = self.stratum(r);
        self.net[s] -= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_large_end_gets_strata_of_its_own() {
        // nine in ten small, one in a hundred large: the large share the volume
        let mut radii = vec![1.0; 900];
        radii.extend(vec![2.0; 90]);
        radii.extend(vec![4.0; 10]);
        let mut b = RadiusBalance::new(&radii, 3, 10, 0.1);
        assert_eq!(b.edges, [2.0, 4.0]);
        assert_eq!(b.count, [900.0, 90.0, 10.0]);
        // three large spheres lost and three small: the small stratum's slack (0.1 of the
        // square root of 900) lets six small ones come back, no more
        for r in [4.0, 4.0, 4.0, 1.0, 1.0, 1.0] {
            b.removed(r);
        }
        let mut back = 0;
        while b.allows(1.0) {
            b.put_back(1.0);
            back += 1;
        }
        assert_eq!(back, 6);
        assert!(b.allows(4.0));
    }
}
