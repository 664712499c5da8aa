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
    /// Per stratum: spheres removed less spheres put back; and their sum.
    net: Vec<i64>,
    total: i64,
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
        RadiusBalance { net: vec![0; count.len()], total: 0, edges, count, n: n as f64, slack }
    }

    /// No strata: every sphere may come back.
    pub fn unlimited() -> Self {
        RadiusBalance { edges: Vec::new(), count: vec![1.0], n: 1.0, net: vec![0], total: 0, slack: f64::INFINITY }
    }

    fn stratum(&self, r: f64) -> usize {
        self.edges.partition_point(|&e| e <= r)
    }

    /// A sphere of radius `r` left.
    pub fn removed(&mut self, r: f64) {
        let s = self.stratum(r);
        self.net[s] += 1;
        self.total += 1;
    }

    /// Whether a sphere of radius `r` may come back: its stratum's net loss, less one, stays
    /// within the slack of its share of the total net loss after it.
    pub fn allows(&self, r: f64) -> bool {
        self.allows_stratum(self.stratum(r))
    }

    fn allows_stratum(&self, s: usize) -> bool {
        let share = (self.total - 1) as f64 * self.count[s] / self.n;
        (self.net[s] - 1) as f64 >= share - self.slack * self.count[s].sqrt()
    }

    /// The largest `q <= k` whose radius `ascending[q]` the balance [`allows`](Self::allows)
    /// (`ascending` sorted ascending), skipping a stratum at a time.
    ///
    /// ```
    /// use grainpack_core::psd::RadiusBalance;
    /// let radii: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 1.0 } else { 2.0 }).collect();
    /// let mut b = RadiusBalance::new(&radii, 3, 4, 0.1);
    /// for r in [1.0, 1.0, 2.0] {
    ///     b.removed(r);
    /// }
    /// b.put_back(2.0);
    /// // the large stratum has its loss back: the largest allowed is the last small radius
    /// assert_eq!(b.largest_allowed(&[1.0, 1.0, 2.0, 2.0], 3), Some(1));
    /// assert_eq!(b.largest_allowed(&[2.0, 2.0], 1), None);
    /// ```
    pub fn largest_allowed(&self, ascending: &[f64], k: usize) -> Option<usize> {
        let mut end = k.checked_add(1)?.min(ascending.len());
        while end > 0 {
            let s = self.stratum(ascending[end - 1]);
            if self.allows_stratum(s) {
                return Some(end - 1);
            }
            // every radius of stratum `s` is refused: on below its lower edge
            end = match s.checked_sub(1) {
                Some(below) => {
                    let edge = self.edges[below];
                    ascending[..end].partition_point(|&r| r < edge)
                }
                None => 0,
            };
        }
        None
    }
    /// The smallest index whose radius `ascending[q]` the balance
    /// [`allows`](Self::allows) (`ascending` sorted ascending), skipping a stratum at a time.
    ///
    /// ```
    /// use grainpack_core::psd::RadiusBalance;
    /// let radii: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 1.0 } else { 2.0 }).collect();
    /// let mut b = RadiusBalance::new(&radii, 3, 4, 0.1);
    /// for r in [1.0, 2.0, 2.0] {
    ///     b.removed(r);
    /// }
    /// b.put_back(1.0);
    /// // the small stratum has its loss back: the smallest allowed is the first large radius
    /// assert_eq!(b.smallest_allowed(&[1.0, 1.0, 2.0, 2.0]), Some(2));
    /// assert_eq!(b.smallest_allowed(&[1.0]), None);
    /// ```
    pub fn smallest_allowed(&self, ascending: &[f64]) -> Option<usize> {
        let mut at = 0;
        while at < ascending.len() {
            let s = self.stratum(ascending[at]);
            if self.allows_stratum(s) {
                return Some(at);
            }
            // every radius of stratum `s` is refused: on from its upper edge
            let edge = *self.edges.get(s)?;
            at += ascending[at..].partition_point(|&r| r < edge);
        }
        None
    }

    /// A sphere of radius `r` came back.
    pub fn put_back(&mut self, r: f64) {
        let s = self.stratum(r);
        self.net[s] -= 1;
        self.total -= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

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

    #[test]
    fn the_largest_allowed_is_the_one_a_scan_finds() {
        // radii of 1 to 5 in steps, spheres removed and put back at random: the stratum
        // skipping search agrees with testing every radius from `k` down
        let mut rng = crate::rng_from_seed(3);
        let radii: Vec<f64> = (0..400).map(|i| 1.0 + f64::from(i % 17) * 0.25).collect();
        let mut b = RadiusBalance::new(&radii, 3, 8, 0.5);
        let mut spare: Vec<f64> = Vec::new();
        for _ in 0..300 {
            let r = radii[rng.random_range(0..radii.len())];
            b.removed(r);
            spare.push(r);
            spare.sort_by(f64::total_cmp);
            let scan = (0..spare.len()).find(|&q| b.allows(spare[q]));
            assert_eq!(b.smallest_allowed(&spare), scan);
            for k in [0, spare.len() / 2, spare.len() - 1, spare.len() + 3] {
                let scan = (0..=k.min(spare.len() - 1)).rev().find(|&q| b.allows(spare[q]));
                assert_eq!(b.largest_allowed(&spare, k), scan, "k = {k}");
            }
            if rng.random_bool(0.5) {
                if let Some(q) = b.largest_allowed(&spare, spare.len() - 1) {
                    b.put_back(spare.remove(q));
                }
            }
        }
    }
}
