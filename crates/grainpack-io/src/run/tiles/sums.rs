//! What one tile contributes to the merged metrics: sums over its particles and over the
//! contacts it closed (with its own particles and with its halo), so that the specimen's
//! metrics come from the tiles without any process holding the whole specimen.

use grainpack_core::metrics;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Sums of one tile (its sidecar file `tiles/tile-NNNNNN.json`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TileSums {
    /// The fingerprint of the scenario the tile was packed for (a rerun of another
    /// scenario into the same folder packs again).
    pub key: String,
    pub tile: usize,
    /// Particles of the tile.
    pub n: usize,
    /// Halo particles it packed against.
    pub halo: usize,
    /// Total particle area (2D) or volume (3D).
    pub solid: f64,
    /// Contacts among its particles and between them and the halo.
    pub contacts: usize,
    /// Sum over those contacts of `n_a n_b` (row-major, `dimension^2` entries).
    pub fabric: Vec<f64>,
    /// 2D: contact directions over `[0, 360)` degrees.
    pub angle_counts: Vec<u64>,
    /// Overlapping pairs beyond round-off, the largest relative overlap, and the sums of
    /// the relative overlaps over all pairs and over the counted ones.
    pub overlap_count: usize,
    pub overlap_max_rel: f64,
    pub overlap_sum_rel: f64,
    pub overlap_sum_counted: f64,
    /// 2D: the contact mesh's polygons with at least one of the tile's particles.
    pub polygon_sides: BTreeMap<usize, usize>,
    /// Seconds the tile took (packing and sums).
    pub seconds: f64,
}

/// The sums of a tile: `own` particles after `halo` ones in `centres` / `radii`.
pub fn tile_sums<const D: usize>(
    centres: &[[f64; D]],
    radii: &[f64],
    halo: usize,
    contact_tolerance: f64,
    angle_bins: usize,
) -> TileSums {
    let own = halo..radii.len();
    let k = if D == 2 { 2 } else { 3 };
    let unit = if D == 2 { std::f64::consts::PI } else { 4.0 / 3.0 * std::f64::consts::PI };
    let contacts: Vec<(u32, u32)> = metrics::contacts(centres, radii, contact_tolerance)
        .into_iter()
        .filter(|&(i, j)| i as usize >= halo || j as usize >= halo)
        .collect();
    let m = contacts.len() as f64;
    let phi = metrics::fabric_tensor(centres, &contacts);
    let fabric: Vec<f64> = phi.iter().flatten().map(|x| x * m).collect();
    let angle_counts = if D == 2 {
        let c2: Vec<[f64; 2]> = centres.iter().map(|c| [c[0], c[1]]).collect();
        metrics::contact_angle_histogram_2d(&c2, &contacts, angle_bins)
    } else {
        Vec::new()
    };
    let r_min = radii[own.clone()].iter().copied().fold(f64::INFINITY, f64::min);
    let tol = 1e-9 * r_min;
    let mut s = TileSums {
        n: own.len(),
        halo,
        solid: radii[own].iter().map(|r| unit * r.powi(k)).sum(),
        contacts: contacts.len(),
        fabric,
        angle_counts,
        ..TileSums::default()
    };
    // the overlaps, as metrics::overlap_stats counts them, over the pairs in contact range
    for &(i, j) in &contacts {
        let (a, b) = (&centres[i as usize], &centres[j as usize]);
        let d = (0..D).map(|x| (a[x] - b[x]).powi(2)).sum::<f64>().sqrt();
        let sum_r = radii[i as usize] + radii[j as usize];
        let gap = d - sum_r;
        if gap >= 0.0 {
            continue;
        }
        let rel = -gap / sum_r;
        s.overlap_sum_rel += rel;
        s.overlap_max_rel = s.overlap_max_rel.max(rel);
        if gap < -tol - 1e-9 * sum_r {
            s.overlap_count += 1;
            s.overlap_sum_counted += rel;
        }
    }
    s
}
