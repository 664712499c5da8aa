//! The merge of a tiled run: `metrics.json` from the tiles' sums and radii, and
//! `particles.csv` streamed tile by tile when the scenario asks for it.

use super::{dataset_dir, finished_tile, partition_path, process_peak_bytes, TilePlan, TileSums};
use crate::error::GrainpackError;
use crate::metrics::measure::domain_measure;
use crate::metrics::{ContactAngles, DomainMetrics, Metrics, RadiusSummary, TilesMetrics, Times};
use crate::scenario::{Engine, Format, Scenario};
use crate::writers::{read_tile_parquet, write_json};
use grainpack_core::metrics::{symmetric_eigenvalues, OverlapStats};
use grainpack_core::psd::{fidelity, Psd};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The radii of every tile, in tile order (8 bytes a particle: what the distribution's
/// fidelity needs; the centres are never gathered).
fn all_radii(out: &Path, plan: &TilePlan) -> Result<Vec<f64>, GrainpackError> {
    let mut radii = Vec::new();
    for t in 0..plan.len() {
        let path = partition_path(out, t);
        let r = if plan.dimension == 2 { read_tile_parquet::<2>(&path)?.1 } else { read_tile_parquet::<3>(&path)?.1 };
        radii.extend(r);
    }
    Ok(radii)
}

/// Stream every tile's particles into `particles.csv` (atomically).
fn write_csv(out: &Path, plan: &TilePlan) -> Result<PathBuf, GrainpackError> {
    let path = out.join("particles.csv");
    let dim = plan.dimension;
    crate::atomic::write_atomic(&path, |w| {
        writeln!(w, "{}", if dim == 2 { "x,y,r" } else { "x,y,z,r" })?;
        for t in 0..plan.len() {
            let p = partition_path(out, t);
            let rows: Vec<(Vec<f64>, f64)> = if dim == 2 {
                let (c, r) = read_tile_parquet::<2>(&p).map_err(std::io::Error::other)?;
                c.iter().map(|c| c.to_vec()).zip(r).collect()
            } else {
                let (c, r) = read_tile_parquet::<3>(&p).map_err(std::io::Error::other)?;
                c.iter().map(|c| c.to_vec()).zip(r).collect()
            };
            for (c, r) in rows {
                for x in &c {
                    write!(w, "{x:?},")?;
                }
                writeln!(w, "{r:?}")?;
            }
        }
        Ok(())
    })
    .map_err(|e| GrainpackError::io(&path, e))?;
    Ok(path)
}

/// Merge the tiles of `scenario` packed in `out` into `metrics.json` (and `particles.csv`
/// when `[output] formats` names csv). Every tile must be packed. `workers` and `engine`:
/// what packed the tiles, for the record. Returns the paths written, `metrics.json` last.
pub fn merge_tiles(
    scenario: &Scenario,
    out: &Path,
    workers: Option<usize>,
    engine: Engine,
) -> Result<Vec<PathBuf>, GrainpackError> {
    let t0 = Instant::now();
    let file = scenario.display_file();
    let plan = TilePlan::of(scenario)?;
    let mut sums: Vec<TileSums> = Vec::with_capacity(plan.len());
    for t in 0..plan.len() {
        sums.push(finished_tile(out, &plan, t).ok_or_else(|| {
            GrainpackError::unsupported(
                &file,
                "parallel",
                format!("tile {t} is not packed in {} (run the tiles first)", out.display()),
            )
        })?);
    }
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
    let radii = all_radii(out, &plan)?;
    let dim = plan.dimension as usize;
    let n: usize = sums.iter().map(|s| s.n).sum();
    let contacts: usize = sums.iter().map(|s| s.contacts).sum();
    let measure = domain_measure(&scenario.domain.spec, scenario.file.as_deref().unwrap_or(Path::new("<inline>")))?;
    let density = sums.iter().map(|s| s.solid).sum::<f64>() / measure;
    let Merged { fabric_eigenvalues, contact_angles, overlap, polygons } = merge_sums(&sums, dim, n, contacts);
    let contact_threshold = match &scenario.method {
        crate::scenario::MethodSpec::AdvancingFront(p) => p.contact_tolerance,
        crate::scenario::MethodSpec::AdvancingFront3(s) => s.contact_tolerance,
        crate::scenario::MethodSpec::XProtoSphere(_) => grainpack_core::tolerance::METRIC_CONTACT_REL,
    };
    let tiles = TilesMetrics {
        layout: plan.tiles.clone(),
        count: plan.len(),
        phases: plan.phases.len(),
        engine: engine.name().to_string(),
        workers,
        dataset: dataset_dir(Path::new("")).display().to_string(),
        particles: sums.iter().map(|s| s.n).collect(),
        halo: sums.iter().map(|s| s.halo).collect(),
        seconds: sums.iter().map(|s| s.seconds).collect(),
        polygons,
        peak_process_bytes: sums.iter().filter_map(|s| s.peak_bytes).chain(process_peak_bytes()).max(),
    };
    let flat = dim == 2;
    let metrics = Metrics {
        name: Some(scenario.name.clone()),
        grainpack_version: env!("CARGO_PKG_VERSION").to_string(),
        dimension: plan.dimension,
        seed: Some(scenario.seed),
        algorithm: Some("advancing-front".into()),
        variant: match &scenario.method {
            crate::scenario::MethodSpec::AdvancingFront(p) => Some(p.variant.name().to_string()),
            _ => None,
        },
        partial: false,
        n,
        domain: DomainMetrics {
            kind: scenario.domain.spec.type_name().to_string(),
            area: flat.then_some(measure),
            volume: (!flat).then_some(measure),
            components: None,
            voxels: None,
        },
        density,
        porosity: 1.0 - density,
        coordination: if n == 0 { 0.0 } else { 2.0 * contacts as f64 / n as f64 },
        contact_threshold,
        contacts,
        fabric_eigenvalues,
        contact_angles,
        overlap,
        psd: fidelity(&psd, &radii),
        radius: RadiusSummary::of(&radii),
        tiles: Some(tiles),
        time_s: Times {
            total: sums.iter().map(|s| s.seconds).sum::<f64>() + t0.elapsed().as_secs_f64(),
            packing: Some(sums.iter().map(|s| s.seconds).sum()),
            metrics: t0.elapsed().as_secs_f64(),
            ..Times::default()
        },
        ..Metrics::default()
    };
    drop(radii);
    let mut written = Vec::new();
    if scenario.output.formats.contains(&Format::Csv) {
        written.push(write_csv(out, &plan)?);
    }
    written.push(dataset_dir(out));
    let path = out.join("metrics.json");
    let mut v = metrics.to_json();
    v["scenario"] = serde_json::to_value(&scenario.effective).unwrap_or(Value::Null);
    write_json(&path, &v).map_err(|e| GrainpackError::io(&path, e))?;
    written.push(path);
    Ok(written)
}

/// What the tiles' sums add up to.
struct Merged {
    fabric_eigenvalues: Vec<f64>,
    contact_angles: Option<ContactAngles>,
    overlap: OverlapStats,
    polygons: std::collections::BTreeMap<usize, usize>,
}

/// Add up the tiles' contact sums: `n` particles and `contacts` contacts in all.
fn merge_sums(sums: &[TileSums], dim: usize, n: usize, contacts: usize) -> Merged {
    let mut phi = vec![0.0; dim * dim];
    for s in sums {
        for (a, b) in phi.iter_mut().zip(&s.fabric) {
            *a += b;
        }
    }
    let m = contacts.max(1) as f64;
    let fabric_eigenvalues = if dim == 2 {
        symmetric_eigenvalues([[phi[0] / m, phi[1] / m], [phi[2] / m, phi[3] / m]]).to_vec()
    } else {
        symmetric_eigenvalues(std::array::from_fn::<[f64; 3], 3, _>(|i| std::array::from_fn(|j| phi[3 * i + j] / m)))
            .to_vec()
    };
    let contact_angles = (dim == 2).then(|| {
        let bins = crate::metrics::CONTACT_ANGLE_BINS_2D;
        let mut counts = vec![0u64; bins];
        for s in sums {
            for (a, b) in counts.iter_mut().zip(&s.angle_counts) {
                *a += b;
            }
        }
        ContactAngles { bin_width_deg: 360.0 / bins as f64, counts }
    });
    let count: usize = sums.iter().map(|s| s.overlap_count).sum();
    let overlap = OverlapStats {
        count,
        max_rel: sums.iter().map(|s| s.overlap_max_rel).fold(0.0, f64::max),
        mean_rel: if n == 0 { 0.0 } else { sums.iter().map(|s| s.overlap_sum_rel).sum::<f64>() / n as f64 },
        mean_rel_over_overlapping: if count == 0 {
            0.0
        } else {
            sums.iter().map(|s| s.overlap_sum_counted).sum::<f64>() / count as f64
        },
    };
    let mut polygons = std::collections::BTreeMap::new();
    for s in sums {
        for (k, v) in &s.polygon_sides {
            *polygons.entry(*k).or_insert(0) += v;
        }
    }
    Merged { fabric_eigenvalues, contact_angles, overlap, polygons }
}
