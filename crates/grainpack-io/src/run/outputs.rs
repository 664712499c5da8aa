//! Writing a finished run: `particles.csv`, `metrics.json` and every format the scenario
//! names, each file atomically.

use super::RunOutput;
use crate::error::GrainpackError;
use crate::scenario::{DomainSpec, Format, Scenario};
use crate::writers;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The PNG picture's title and container outline (box, periodic cell and circle domains).
fn picture_options(scenario: &Scenario, out: &RunOutput) -> crate::pictures::PictureOptions {
    use crate::pictures::Outline;
    let outline = match &scenario.domain.spec {
        DomainSpec::Box { min, max } | DomainSpec::Periodic { min, max } if min.len() == 2 => {
            Some(Outline::Rect { min: [min[0], min[1]], max: [max[0], max[1]] })
        }
        DomainSpec::Circle { center, radius } => Some(Outline::Circle { center: *center, radius: *radius }),
        _ => None,
    };
    let things = if out.dimension == 2 { "disks" } else { "spheres" };
    let title = format!(
        "{}: {} {things}, density {:.4}{}",
        scenario.name,
        out.radii.len(),
        out.metrics.density,
        if out.partial { " (partial)" } else { "" }
    );
    crate::pictures::PictureOptions { title: Some(title), outline, ..Default::default() }
}

/// Write `particles.csv`, `metrics.json` and every format the scenario names into `dir`
/// (created if needed). Each file is written atomically. Returns the paths written.
pub fn write_outputs(scenario: &Scenario, out: &RunOutput, dir: &Path) -> Result<Vec<PathBuf>, GrainpackError> {
    std::fs::create_dir_all(dir).map_err(|e| GrainpackError::io(dir, e))?;
    let view = out.view();
    let mut written = Vec::new();
    let mut formats = scenario.output.formats.clone();
    for f in [Format::Csv, Format::Json] {
        if !formats.contains(&f) {
            formats.push(f);
        }
    }
    // metrics.json last, so that a reader seeing it knows the rest is there
    formats.sort_by_key(|f| matches!(f, Format::Json));
    for f in formats {
        let path = match f {
            Format::Csv => dir.join("particles.csv"),
            Format::Json => dir.join("metrics.json"),
            Format::Vtk => dir.join(format!("{}.vtk", scenario.name)),
            Format::Contacts => dir.join("contacts.csv"),
            Format::Liggghts => dir.join(format!("{}.data", scenario.name)),
            Format::Yade => dir.join(format!("{}.yade.txt", scenario.name)),
            Format::Svg => dir.join(format!("{}.svg", scenario.name)),
            Format::Png => dir.join(format!("{}.png", scenario.name)),
            Format::Parquet => super::tiles::partition_path(dir, 0),
        };
        let res = match f {
            Format::Csv => writers::write_particles_csv(&path, &view),
            Format::Json => {
                let mut m = out.metrics.to_json();
                m["scenario"] = serde_json::to_value(&scenario.effective).unwrap_or(Value::Null);
                writers::write_json(&path, &m)
            }
            Format::Vtk => writers::write_vtk(&path, &view),
            Format::Contacts => writers::write_contacts_csv(&path, &view),
            Format::Liggghts => writers::write_liggghts(&path, &view),
            Format::Yade => writers::write_yade(&path, &view),
            Format::Svg => writers::write_svg(&path, &view),
            Format::Png => writers::write_png_with(&path, &view, &picture_options(scenario, out)),
            Format::Parquet => write_single_partition(&path, out),
        };
        res.map_err(|e| GrainpackError::io(&path, e))?;
        // a periodic cell: the script that reads the file with the cell beside it
        let name = path.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let beside = match f {
            Format::Liggghts if view.periodic => Some(dir.join(format!("{}.liggghts.in", scenario.name))),
            Format::Yade if view.periodic => Some(dir.join(format!("{}.yade.py", scenario.name))),
            _ => None,
        };
        written.push(path);
        if let Some(script) = beside {
            let res = match f {
                Format::Liggghts => writers::write_liggghts_script(&script, &name, &view),
                _ => writers::write_yade_loader(&script, &name, &view),
            };
            res.map_err(|e| GrainpackError::io(&script, e))?;
            written.push(script);
        }
    }
    Ok(written)
}

/// A run's particles as a one-partition Parquet dataset (tile 0).
fn write_single_partition(path: &Path, out: &RunOutput) -> std::io::Result<()> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d)?;
    }
    let res = if out.dimension == 2 {
        let c: Vec<[f64; 2]> = out.centers.iter().map(|c| [c[0], c[1]]).collect();
        writers::write_tile_parquet(path, &c, &out.radii, 0)
    } else {
        writers::write_tile_parquet(path, &out.centers, &out.radii, 0)
    };
    res.map_err(std::io::Error::other)
}
