//! The two figures the rounds track: the mean overlap and the solid fraction.

use crate::spatial::Periodicity;
use crate::vector::ball_measure;

/// Mean over the spheres of their relative overlaps, `Σ_pairs δ / (r_i + r_j)` divided by
/// the number of spheres (the figure the paper and `verify.py` report).
pub fn mean_overlap<const D: usize>(centers: &[[f64; D]], radii: &[f64]) -> f64 {
    mean_overlap_in(centers, radii, &Periodicity::open())
}

/// [`mean_overlap`] in `cell` (pairs across a periodic cell's faces too).
pub fn mean_overlap_in<const D: usize>(centers: &[[f64; D]], radii: &[f64], cell: &Periodicity<D>) -> f64 {
    crate::dem::NeighborList::build_in(centers, radii, 0.0, cell).mean_overlap_in(centers, radii, cell)
}

/// Solid fraction of spheres (disks) in a container of measure `measure`.
pub fn solid_fraction<const D: usize>(radii: &[f64], measure: f64) -> f64 {
    // (a fold from +0: a float sum starts at -0, which metrics.json would print for a
    // round that inserted nothing; the same value to the bit otherwise)
    radii.iter().fold(0.0, |s, &r| s + ball_measure::<D>(r)) / measure
}
