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
