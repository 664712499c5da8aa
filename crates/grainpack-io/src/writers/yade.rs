//! YADE text files for `ymport.text`.

use super::PackingView;
use crate::atomic::write_atomic;
use std::io;
use std::path::Path;

/// Writes one sphere per line as `x y z r` (z = 0 in 2D) after a single `#` comment
/// line, the layout `yade.ymport.text(path)` reads (it skips lines starting with `#`;
/// there are no blank lines, which it would not accept).
pub fn write_yade(path: &Path, view: &PackingView<'_>) -> io::Result<()> {
    write_atomic(path, |w| {
        view.check_particles()?;
        writeln!(w, "# x y z r ({} spheres, written by grainpack; load with ymport.text)", view.len())?;
        for (i, (c, r)) in view.centers.iter().zip(view.radii).enumerate() {
            writeln!(w, "{} {} {} {}", c[0], c[1], view.z(i), r)?;
        }
        Ok(())
    })
}

/// Writes a YADE script that loads the text file `text` (a name beside the script) into a
/// periodic cell: `O.periodic = True`, the cell's size by `O.cell.setBox`, and the spheres
/// by `ymport.text`, shifted so that the cell starts at YADE's origin (a periodic cell in
/// YADE spans `[0, size)`). Run it with `yade NAME.yade.py` or `exec` it in a session.
pub fn write_yade_loader(path: &Path, text: &str, view: &PackingView<'_>) -> io::Result<()> {
    write_atomic(path, |w| {
        let (lo, hi) = view.bounds;
        let r_max = view.r_max().max(f64::MIN_POSITIVE);
        // (2D: the disks lie in z = 0, in a slab two radii thick)
        let (zlo, zhi) = if view.dimension == 2 { (-r_max, r_max) } else { (lo[2], hi[2]) };
        writeln!(w, "# YADE loader for the periodic cell {lo:?} .. {hi:?} written by grainpack")?;
        writeln!(w, "import os\nfrom yade import Vector3, ymport")?;
        writeln!(w, "O.periodic = True")?;
        writeln!(w, "O.cell.setBox({}, {}, {})", hi[0] - lo[0], hi[1] - lo[1], zhi - zlo)?;
        // beside this script when it is run as a file, else in the working folder
        writeln!(w, "HERE = os.path.dirname(os.path.abspath(__file__)) if '__file__' in globals() else '.'")?;
        writeln!(w, "PATH = os.path.join(HERE, {text:?})")?;
        writeln!(w, "PATH = PATH if os.path.exists(PATH) else {text:?}")?;
        writeln!(w, "SPHERES = O.bodies.append(ymport.text(PATH, shift=Vector3({}, {}, {})))", -lo[0], -lo[1], -zlo)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn yade_lines_read_back() {
        let s = Sample::new_3d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.yade.txt");
        write_yade(&path, &s.view(3)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        // what ymport.text does: split each line, skip comments, four numbers per sphere
        let spheres: Vec<Vec<f64>> = text
            .lines()
            .filter(|l| !l.split_whitespace().next().unwrap().starts_with('#'))
            .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(spheres.len(), 4);
        assert!(spheres.iter().all(|s| s.len() == 4));
        assert_eq!(spheres[3], vec![0.1 + 0.2, 1.5, 1e-7, 1.0 / 3.0]);
        assert!(!text.lines().any(|l| l.trim().is_empty()));
    }

    #[test]
    fn yade_2d_puts_spheres_in_the_plane() {
        let s = Sample::new_2d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.yade.txt");
        write_yade(&path, &s.view(2)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().nth(1), Some("0.5 0.5 0 0.5"));
    }

    #[test]
    fn yade_failure_leaves_no_partial_file() {
        let s = Sample::new_2d();
        let neg = [0.5, -0.5, 0.5, 0.5];
        assert_failure_leaves_no_partial_file("packing.yade.txt", |p| {
            write_yade(p, &PackingView { radii: &neg, ..s.view(2) })
        });
    }
}
