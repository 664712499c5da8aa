//! Output files: particles and contacts as CSV, legacy VTK for ParaView, LIGGGHTS/LAMMPS
//! `read_data`, YADE text, JSON metrics, and pictures: SVG (2D) and PNG (2D packing, 3D
//! sections).
//!
//! Every writer goes through [`write_atomic`]: a file is
//! complete or absent, never partial. Numbers are written with Rust's `{}` formatting of
//! `f64`, the shortest decimal that reads back to the same bits, so files keep full
//! precision. Particle ids are 0-based row numbers of `particles.csv`, except in the
//! LIGGGHTS file, whose atom ids must start at 1 (id = row + 1).
//!
//! A writer first checks that the view is consistent (lengths, indices, finite numbers)
//! and fails with [`std::io::ErrorKind::InvalidInput`] otherwise, leaving no file behind.

mod csv;
mod liggghts;
mod parquet;
mod png;
mod svg;
mod vtk;
mod yade;

pub use csv::{write_contacts_csv, write_particles_csv};
pub use liggghts::{write_liggghts, write_liggghts_script};
pub use parquet::{parquet_columns, read_tile_parquet, write_tile_parquet};
pub use png::{write_png, write_png_with};
pub use svg::{radius_colour, write_svg};
pub use vtk::{write_vtk, VTK_POLYGON, VTK_VERTEX};
pub use yade::{write_yade, write_yade_loader};

pub(crate) use crate::view::invalid;
pub use crate::view::{PackingView, DEFAULT_DENSITY};

use crate::atomic::write_atomic;
use std::io;
use std::path::Path;

/// Writes `value` as pretty-printed JSON with a final newline (`metrics.json`).
pub fn write_json(path: &Path, value: &serde_json::Value) -> io::Result<()> {
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        w.write_all(b"\n")
    })
}

#[cfg(test)]
pub(crate) mod test_support {
    //! A small packing shared by the writer tests.

    /// Four disks in a unit-ish square, touching in a ring, with one polygon.
    pub struct Sample {
        pub centers: Vec<[f64; 3]>,
        pub radii: Vec<f64>,
        pub contacts: Vec<(u32, u32)>,
        pub coordination: Vec<u32>,
        pub component: Vec<u32>,
        pub polygons: Vec<Vec<u32>>,
    }

    impl Sample {
        pub fn new_2d() -> Self {
            Sample {
                // 0.1 + 0.2 is not 0.3 in binary: a value that only survives full precision
                centers: vec![[0.5, 0.5, 0.0], [1.5, 0.5, 0.0], [1.5, 1.5, 0.0], [0.1 + 0.2, 1.5, 0.0]],
                radii: vec![0.5, 0.5, 0.5, 1.0 / 3.0],
                contacts: vec![(0, 1), (1, 2), (2, 3), (3, 0)],
                coordination: vec![2, 2, 2, 2],
                component: vec![0, 0, 1, 1],
                polygons: vec![vec![0, 1, 2, 3]],
            }
        }

        pub fn new_3d() -> Self {
            let mut s = Sample::new_2d();
            s.centers = vec![[0.5, 0.5, 0.25], [1.5, 0.5, 0.5], [1.5, 1.5, 0.75], [0.1 + 0.2, 1.5, 1e-7]];
            s.polygons.clear();
            s
        }

        pub fn view(&self, dimension: u8) -> super::PackingView<'_> {
            super::PackingView {
                contacts: &self.contacts,
                coordination: &self.coordination,
                component: Some(&self.component),
                polygons: if self.polygons.is_empty() { None } else { Some(&self.polygons) },
                bounds: ([0.0, 0.0, 0.0], [2.0, 2.0, 1.0]),
                ..super::PackingView::new(dimension, &self.centers, &self.radii)
            }
        }
    }

    /// The names in a folder, sorted.
    pub fn entries(dir: &std::path::Path) -> Vec<String> {
        let mut v: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        v.sort();
        v
    }

    /// Runs `write` on a view that fails validation and checks that an existing file
    /// survives untouched and nothing else is left in the folder.
    pub fn assert_failure_leaves_no_partial_file(
        name: &str,
        write: impl FnOnce(&std::path::Path) -> std::io::Result<()>,
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, "previous content").unwrap();
        let err = write(&path).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput, "{err}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "previous content");
        assert_eq!(entries(dir.path()), vec![name.to_string()]);
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;

    #[test]
    fn json_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("metrics.json");
        let v = serde_json::json!({ "n": 4, "density": 0.1 + 0.2, "psd": { "chi2": 1e-12 } });
        write_json(&path, &v).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.ends_with("}\n"));
        assert!(text.contains("\n  \"n\": 4"), "pretty-printed: {text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back, v);
        assert_eq!(back["density"].as_f64().unwrap(), 0.1 + 0.2);
    }

    #[test]
    fn validation_catches_inconsistent_views() {
        let s = Sample::new_2d();
        assert!(s.view(2).validate().is_ok());
        let short = &s.radii[..3];
        assert!(PackingView { radii: short, ..s.view(2) }.validate().is_err());
        let bad = [(0u32, 9u32)];
        assert!(PackingView { contacts: &bad, ..s.view(2) }.validate().is_err());
        let selfc = [(1u32, 1u32)];
        assert!(PackingView { contacts: &selfc, ..s.view(2) }.validate().is_err());
        let comp = [0u32];
        assert!(PackingView { component: Some(&comp), ..s.view(2) }.validate().is_err());
        let polys = vec![vec![0u32, 1]];
        assert!(PackingView { polygons: Some(&polys), ..s.view(2) }.validate().is_err());
        assert!(PackingView { dimension: 4, ..s.view(2) }.validate().is_err());
        let nan = [[f64::NAN, 0.0, 0.0], [0.0; 3], [0.0; 3], [0.0; 3]];
        assert!(PackingView { centers: &nan, ..s.view(2) }.validate().is_err());
        assert!(PackingView { density: 0.0, ..s.view(2) }.validate().is_err());
    }

    #[test]
    fn new_view_bounds_enclose_the_particles() {
        let s = Sample::new_2d();
        let v = PackingView::new(2, &s.centers, &s.radii);
        assert_eq!(v.bounds.0[0], (0.1 + 0.2) - 1.0 / 3.0, "the small disk reaches furthest left");
        assert_eq!(v.bounds.0[1], 0.0);
        assert_eq!(v.bounds.1[0], 2.0);
        assert_eq!(v.bounds.1[1], 2.0);
        assert_eq!(v.r_max(), 0.5);
        assert_eq!(v.len(), 4);
    }

    #[test]
    fn json_failure_leaves_no_partial_file() {
        // a serialisation error cannot happen for serde_json::Value; a missing folder can
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("metrics.json");
        assert!(write_json(&path, &serde_json::json!({})).is_err());
        assert!(entries(dir.path()).is_empty());
    }
}
