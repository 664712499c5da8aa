//! Legacy VTK (ASCII unstructured grid), readable by ParaView, VisIt and meshio.

use super::PackingView;
use crate::atomic::write_atomic;
use std::io;
use std::path::Path;

/// VTK cell type of a single point.
pub const VTK_VERTEX: u8 = 1;
/// VTK cell type of a polygon.
pub const VTK_POLYGON: u8 = 7;

/// Writes a legacy ASCII `.vtk` file (`DATASET UNSTRUCTURED_GRID`): the centres as
/// `POINTS`, one `VTK_VERTEX` cell per particle followed by the 2D contact polygons
/// (when given) as `VTK_POLYGON` cells; `POINT_DATA` scalars `radius` (double), `id`
/// (0-based row of `particles.csv`), `coordination` (when given) and `component` (when
/// given); `CELL_DATA` scalars `sides` (1 for a particle's vertex cell, the number of
/// sides for a polygon, to colour the polygons by it as in the seed thesis's figures).
/// In ParaView, a Glyph filter with a sphere source scaled by `radius` (scale factor 2,
/// since sphere glyphs have unit diameter) draws the particles at their true size.
///
/// The title line reads `grainpack packing: N particles, dimension D` (with `, periodic
/// cell` for a periodic cell, whose bounds then follow as the dataset's field data
/// `periodic_cell`: `xlo ylo zlo xhi yhi zhi`).
pub fn write_vtk(path: &Path, view: &PackingView<'_>) -> io::Result<()> {
    write_atomic(path, |w| {
        view.check_particles()?;
        view.check_extras()?;
        let n = view.len();
        writeln!(w, "# vtk DataFile Version 3.0")?;
        let (lo, hi) = view.bounds;
        if view.periodic {
            writeln!(w, "grainpack packing: {n} particles, dimension {}, periodic cell", view.dimension)?;
        } else {
            writeln!(w, "grainpack packing: {n} particles, dimension {}", view.dimension)?;
        }
        writeln!(w, "ASCII\nDATASET UNSTRUCTURED_GRID")?;
        if view.periodic {
            // the cell as field data of the dataset: xlo ylo zlo xhi yhi zhi
            writeln!(w, "FIELD FieldData 1\nperiodic_cell 1 6 double")?;
            writeln!(w, "{} {} {} {} {} {}", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2])?;
        }
        writeln!(w, "POINTS {n} double")?;
        for i in 0..n {
            let c = view.centers[i];
            writeln!(w, "{} {} {}", c[0], c[1], view.z(i))?;
        }
        if n == 0 {
            return Ok(());
        }
        let polys: &[Vec<u32>] = view.polygons.unwrap_or(&[]);
        let cells = n + polys.len();
        let size = 2 * n + polys.iter().map(|p| p.len() + 1).sum::<usize>();
        writeln!(w, "CELLS {cells} {size}")?;
        for i in 0..n {
            writeln!(w, "1 {i}")?;
        }
        for poly in polys {
            write!(w, "{}", poly.len())?;
            for v in poly {
                write!(w, " {v}")?;
            }
            writeln!(w)?;
        }
        writeln!(w, "CELL_TYPES {cells}")?;
        for _ in 0..n {
            writeln!(w, "{VTK_VERTEX}")?;
        }
        for _ in polys {
            writeln!(w, "{VTK_POLYGON}")?;
        }
        writeln!(w, "CELL_DATA {cells}")?;
        writeln!(w, "SCALARS sides int 1\nLOOKUP_TABLE default")?;
        for _ in 0..n {
            writeln!(w, "1")?;
        }
        for poly in polys {
            writeln!(w, "{}", poly.len())?;
        }
        writeln!(w, "POINT_DATA {n}")?;
        writeln!(w, "SCALARS radius double 1\nLOOKUP_TABLE default")?;
        for r in view.radii {
            writeln!(w, "{r}")?;
        }
        writeln!(w, "SCALARS id int 1\nLOOKUP_TABLE default")?;
        for i in 0..n {
            writeln!(w, "{i}")?;
        }
        if !view.coordination.is_empty() {
            writeln!(w, "SCALARS coordination int 1\nLOOKUP_TABLE default")?;
            for z in view.coordination {
                writeln!(w, "{z}")?;
            }
        }
        if let Some(comp) = view.component {
            writeln!(w, "SCALARS component int 1\nLOOKUP_TABLE default")?;
            for c in comp {
                writeln!(w, "{c}")?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use std::collections::HashMap;

    /// A minimal reader of what `write_vtk` writes: points, cells with their types,
    /// point and cell scalars by name.
    struct Vtk {
        title: String,
        points: Vec<[f64; 3]>,
        cells: Vec<Vec<usize>>,
        types: Vec<u8>,
        scalars: HashMap<String, Vec<f64>>,
        cell_scalars: HashMap<String, Vec<f64>>,
    }

    impl Vtk {
        fn cells_of(&self, kind: u8) -> Vec<Vec<usize>> {
            self.cells.iter().zip(&self.types).filter(|(_, &t)| t == kind).map(|(c, _)| c.clone()).collect()
        }
    }

    fn read(path: &Path) -> Vtk {
        let text = std::fs::read_to_string(path).unwrap();
        let mut it = text.lines();
        assert_eq!(it.next(), Some("# vtk DataFile Version 3.0"));
        let title = it.next().unwrap().to_string();
        assert_eq!(it.next(), Some("ASCII"));
        assert_eq!(it.next(), Some("DATASET UNSTRUCTURED_GRID"));
        let mut v = Vtk {
            title,
            points: vec![],
            cells: vec![],
            types: vec![],
            scalars: HashMap::new(),
            cell_scalars: HashMap::new(),
        };
        let (mut section, mut count) = ("", 0usize);
        while let Some(line) = it.next() {
            let f: Vec<&str> = line.split_whitespace().collect();
            match f[0] {
                "POINTS" => {
                    let n: usize = f[1].parse().unwrap();
                    for _ in 0..n {
                        let xs: Vec<f64> = it.next().unwrap().split(' ').map(|x| x.parse().unwrap()).collect();
                        v.points.push([xs[0], xs[1], xs[2]]);
                    }
                }
                "CELLS" => {
                    let (m, size): (usize, usize) = (f[1].parse().unwrap(), f[2].parse().unwrap());
                    let mut total = 0;
                    for _ in 0..m {
                        let ids: Vec<usize> = it.next().unwrap().split(' ').map(|x| x.parse().unwrap()).collect();
                        assert_eq!(ids[0], ids.len() - 1, "cell size prefix");
                        total += ids.len();
                        v.cells.push(ids[1..].to_vec());
                    }
                    assert_eq!(total, size, "CELLS size");
                }
                "CELL_TYPES" => {
                    let m: usize = f[1].parse().unwrap();
                    assert_eq!(m, v.cells.len());
                    v.types = (0..m).map(|_| it.next().unwrap().parse().unwrap()).collect();
                }
                "POINT_DATA" | "CELL_DATA" => {
                    section = f[0];
                    count = f[1].parse().unwrap();
                }
                "SCALARS" => {
                    assert_eq!(it.next(), Some("LOOKUP_TABLE default"));
                    let vals = (0..count).map(|_| it.next().unwrap().parse().unwrap()).collect();
                    let map = if section == "CELL_DATA" { &mut v.cell_scalars } else { &mut v.scalars };
                    map.insert(f[1].to_string(), vals);
                }
                other => panic!("unexpected line {other:?}"),
            }
        }
        v
    }

    #[test]
    fn vtk_2d_has_points_vertices_polygons_and_scalars() {
        let s = Sample::new_2d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.vtk");
        write_vtk(&path, &s.view(2)).unwrap();
        let v = read(&path);
        assert_eq!(v.title, "grainpack packing: 4 particles, dimension 2");
        assert_eq!(v.points.len(), 4);
        assert_eq!(v.points[3][0], 0.1 + 0.2);
        assert_eq!(v.cells_of(VTK_VERTEX), vec![vec![0], vec![1], vec![2], vec![3]]);
        assert_eq!(v.cells_of(VTK_POLYGON), vec![vec![0, 1, 2, 3]]);
        assert_eq!(v.cell_scalars["sides"], vec![1.0, 1.0, 1.0, 1.0, 4.0]);
        assert_eq!(v.scalars["radius"][3], 1.0 / 3.0);
        assert_eq!(v.scalars["id"], vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(v.scalars["coordination"], vec![2.0; 4]);
        assert_eq!(v.scalars["component"], vec![0.0, 0.0, 1.0, 1.0]);
    }

    #[test]
    fn vtk_3d_without_optional_fields() {
        let s = Sample::new_3d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.vtk");
        let view = PackingView { coordination: &[], component: None, ..s.view(3) };
        write_vtk(&path, &view).unwrap();
        let v = read(&path);
        assert_eq!(v.title, "grainpack packing: 4 particles, dimension 3");
        assert_eq!(v.points[0], [0.5, 0.5, 0.25]);
        assert!(v.cells_of(VTK_POLYGON).is_empty());
        assert_eq!(v.cells.len(), 4);
        assert_eq!(v.scalars.len(), 2, "only radius and id");
    }

    #[test]
    fn vtk_failure_leaves_no_partial_file() {
        let s = Sample::new_2d();
        let polys = vec![vec![0u32, 1, 99]];
        assert_failure_leaves_no_partial_file("packing.vtk", |p| {
            write_vtk(p, &PackingView { polygons: Some(&polys), ..s.view(2) })
        });
    }
}
