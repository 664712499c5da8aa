//! A hint to the caches that a value will be read soon: the hot loops that read at random
//! (a relaxation's list neighbours, a wall's nearest triangle) ask for it a few particles
//! ahead. It changes no result. The one place that names the architecture: x86_64's
//! prefetch through `safe_arch` (the workspace forbids `unsafe`); nothing elsewhere.

/// Ask the caches for the cache line of `value`.
#[inline]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    safe_arch::prefetch_t0(value);
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
