//! `grainpack report DIR`: the pictures of a finished run, from the files it wrote.
//!
//! * `packing.png` (2D): disks coloured by radius over the contact polygons coloured by
//!   number of sides (polygons when the run wrote its VTK file), or `slice.png` (3D):
//!   sections through the middle of the packing along each axis;
//! * `psd.png`: the achieved size distribution over the scenario's target, histogram and
//!   cumulative;
//! * `rose.png`: the rose of contact orientations (3D: projected on the x-y plane), from
//!   `contacts.csv` when the run wrote it, else from the particles.

mod neighbours;
mod run_folder;

pub use neighbours::find_contacts;
pub use run_folder::{
    read_contacts, read_particles, read_vtk_polygons, Particles, RunFolder, DEFAULT_CONTACT_THRESHOLD,
};

use crate::pictures::{packing_picture, psd_chart, rose_chart, slice_picture, PictureOptions};
use crate::view::PackingView;
use crate::GrainpackError;
use std::path::{Path, PathBuf};

/// Writes the report pictures of the run in `dir` into `out` (default `dir`); returns
/// the paths written. Errors name the file and the problem (a folder that is not a run's
/// output is an input error).
pub fn write_report(dir: &Path, out: Option<&Path>) -> Result<Vec<PathBuf>, GrainpackError> {
    let run = RunFolder::read(dir)?;
    let out = out.unwrap_or(dir);
    std::fs::create_dir_all(out).map_err(|e| GrainpackError::io(out, e))?;
    let m = &run.metrics;
    let n = run.radii.len();
    let things = if run.dimension == 2 { "disks" } else { "spheres" };
    let mut title = format!("{}: {n} {things}", run.name);
    if let Some(d) = m["density"].as_f64() {
        title += &format!(", density {d:.4}");
    }
    if let Some(z) = m["coordination"].as_f64() {
        title += &format!(", coordination {z:.3}");
    }
    if m["partial"].as_bool() == Some(true) {
        title += " (partial)";
    }
    let mut written = Vec::new();

    let view = PackingView {
        polygons: run.polygons.as_deref(),
        contacts: &run.contacts,
        ..PackingView::new(run.dimension, &run.centers, &run.radii)
    };
    let opts = PictureOptions { title: Some(title.clone()), outline: run.outline(), ..PictureOptions::default() };
    let (name, picture) = if run.dimension == 2 {
        ("packing.png", packing_picture(&view, &opts))
    } else {
        ("slice.png", slice_picture(&view, &opts))
    };
    let path = out.join(name);
    picture.and_then(|c| c.write_png(&path)).map_err(|e| GrainpackError::io(&path, e))?;
    written.push(path);

    let target = run.target();
    let mut sub = match &target {
        Ok(t) => format!("target: the scenario's [radii], {} bins", t.len()),
        Err(why) => format!("target unknown: {}", why.lines().next().unwrap_or("")),
    };
    if let Some(chi2) = m["psd"]["chi2"].as_f64() {
        sub += &format!(", chi2 = {chi2:.3e}");
    }
    if let Some(b) = m["psd"]["bhattacharyya"].as_f64() {
        sub += &format!(", Bhattacharyya = {b:.3e}");
    }
    let path = out.join("psd.png");
    psd_chart(&run.radii, run.dimension, target.as_ref().ok(), &format!("{}: size distribution", run.name), &sub)
        .and_then(|c| c.write_png(&path))
        .map_err(|e| GrainpackError::io(&path, e))?;
    written.push(path);

    let dirs: Vec<(f64, f64)> = run
        .contacts
        .iter()
        .map(|&(i, j)| {
            let (a, b) = (run.centers[i as usize], run.centers[j as usize]);
            (b[0] - a[0], b[1] - a[1])
        })
        .collect();
    let mut sub = format!(
        "{} contacts ({}){}",
        run.contacts.len(),
        if run.contacts_from_file { "contacts.csv" } else { "found from particles.csv" },
        if run.dimension == 3 { ", projected on the x-y plane" } else { "" }
    );
    if let Some(f) = m["fabric_eigenvalues"].as_array() {
        let v: Vec<String> = f.iter().filter_map(|x| x.as_f64()).map(|x| format!("{x:.3}")).collect();
        sub += &format!(", fabric eigenvalues {}", v.join(" / "));
    }
    let path = out.join("rose.png");
    rose_chart(&dirs, &format!("{}: contact orientations", run.name), &sub)
        .and_then(|c| c.write_png(&path))
        .map_err(|e| GrainpackError::io(&path, e))?;
    written.push(path);
    Ok(written)
}

#[cfg(test)]
mod tests;
