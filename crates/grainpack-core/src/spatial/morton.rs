//! Morton (Z-order) keys: the order in which spatially sorted items lie near their
//! neighbours in memory.

/// Morton (Z-order) key of grid cell `c`: the bits of its coordinates interleaved (the
/// low `64 / D` bits of each), so that items sorted by it lie near their neighbours in
/// memory.
///
/// ```
/// use grainpack_core::spatial::morton;
/// assert_eq!(morton([0b11u64, 0b00]), 0b0101);
/// assert_eq!(morton([0u64, 1, 0]), 0b010);
/// ```
pub fn morton<const D: usize>(c: [u64; D]) -> u64 {
    let bits = 64 / D as u32;
    let mut key = 0u64;
    for b in 0..bits {
        for (a, &v) in c.iter().enumerate() {
            key |= ((v >> b) & 1) << (b as usize * D + a);
        }
    }
    key
}

/// The order of `points` along a Z-order curve of the grid of `cell`-wide cells from `lo`
/// (points below `lo` fall in the first cell): indices sorted by [`morton`] key, ties in
/// their given order.
///
/// ```
/// use grainpack_core::spatial::morton_order;
/// let p = [[1.5, 1.5], [0.2, 0.1], [1.2, 0.3], [0.1, 0.2]];
/// assert_eq!(morton_order(&p, [0.0, 0.0], 1.0), vec![1, 3, 2, 0]);
/// ```
pub fn morton_order<const D: usize>(points: &[[f64; D]], lo: [f64; D], cell: f64) -> Vec<usize> {
    let mut keyed: Vec<(u64, usize)> = points
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let k: [u64; D] = std::array::from_fn(|a| ((c[a] - lo[a]) / cell).max(0.0) as u64);
            (morton(k), i)
        })
        .collect();
    // (keys then indices: the stable order by key)
    keyed.sort_unstable();
    keyed.into_iter().map(|e| e.1).collect()
}
