//! LIGGGHTS / LAMMPS `read_data` files for `atom_style sphere`.

use super::{invalid, PackingView};
use crate::atomic::write_atomic;
use std::io;
use std::path::Path;

/// Writes a `read_data` file for `atom_style sphere`: a header with the atom count,
/// `1 atom types` and the box `xlo xhi`, `ylo yhi`, `zlo zhi` (the view's bounds padded
/// by the largest radius on every side; in 2D a slab `-r_max <= z <= r_max` around the
/// particles' plane), then the `Atoms` section with one line
/// `id type diameter density x y z` per particle, ids starting at 1 (row + 1 of
/// `particles.csv`) and type 1. `density` is written as given (mass per volume).
///
/// For a periodic cell (`view.periodic`) the box is the cell itself, unpadded (in 2D the
/// slab in z as above), so that `boundary p p p` wraps at the cell's faces; the title says
/// so, and [`write_liggghts_script`] writes the input script that reads it.
pub fn write_liggghts(path: &Path, view: &PackingView<'_>) -> io::Result<()> {
    write_atomic(path, |w| {
        view.check_particles()?;
        if !(view.density.is_finite() && view.density > 0.0) {
            return Err(invalid(format!("density must be positive, found {}", view.density)));
        }
        let (lo, hi) = view.bounds;
        if !(lo.iter().chain(&hi).all(|x| x.is_finite())) {
            return Err(invalid(format!("bounds must be finite, found {lo:?} .. {hi:?}")));
        }
        let r_max = view.r_max();
        let slab = if r_max > 0.0 { r_max } else { 0.5 };
        let pad = if view.periodic { 0.0 } else { slab };
        let (mut zlo, mut zhi) = (lo[2] - pad, hi[2] + pad);
        if view.dimension == 2 {
            (zlo, zhi) = (-slab, slab);
        }
        // the first line is a title that read_data skips
        let cell = if view.periodic { ", periodic cell: boundary p p p" } else { "" };
        writeln!(w, "LIGGGHTS data file (atom_style sphere) written by grainpack, dimension {}{cell}", view.dimension)?;
        writeln!(w)?;
        writeln!(w, "{} atoms", view.len())?;
        writeln!(w, "1 atom types")?;
        writeln!(w)?;
        writeln!(w, "{} {} xlo xhi", lo[0] - pad, hi[0] + pad)?;
        writeln!(w, "{} {} ylo yhi", lo[1] - pad, hi[1] + pad)?;
        writeln!(w, "{zlo} {zhi} zlo zhi")?;
        writeln!(w)?;
        writeln!(w, "Atoms")?;
        writeln!(w)?;
        for (i, (c, r)) in view.centers.iter().zip(view.radii).enumerate() {
            writeln!(w, "{} 1 {} {} {} {} {}", i + 1, 2.0 * r, view.density, c[0], c[1], view.z(i))?;
        }
        Ok(())
    })
}

/// Writes a LIGGGHTS input script that reads the data file `data` (a name beside the
/// script) of a periodic cell: `atom_style sphere`, `boundary p p p` (a 2D packing with
/// `dimension 2` and `enforce2d`, whose z is periodic as LIGGGHTS requires), Hertz contacts with the material
/// constants of a quartz-like sand as placeholders, and `nve/sphere`; edit the material and
/// add the run. No gravity (a periodic cell has no floor).
pub fn write_liggghts_script(path: &Path, data: &str, view: &PackingView<'_>) -> io::Result<()> {
    write_atomic(path, |w| {
        let (lo, hi) = view.bounds;
        writeln!(w, "# LIGGGHTS input for the periodic cell {lo:?} .. {hi:?} written by grainpack")?;
        if view.dimension == 2 {
            writeln!(w, "dimension 2")?;
        }
        writeln!(w, "atom_style sphere\natom_modify map array\nboundary p p p\nnewton off")?;
        writeln!(w, "communicate single vel yes\nunits si")?;
        writeln!(w, "read_data {data}")?;
        let skin = 0.5 * view.r_max().max(f64::MIN_POSITIVE);
        writeln!(w, "neighbor {skin} bin\nneigh_modify delay 0")?;
        writeln!(w, "fix m1 all property/global youngsModulus peratomtype 5.e8")?;
        writeln!(w, "fix m2 all property/global poissonsRatio peratomtype 0.45")?;
        writeln!(w, "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3")?;
        writeln!(w, "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5")?;
        writeln!(w, "pair_style gran model hertz tangential history\npair_coeff * *")?;
        writeln!(w, "fix integr all nve/sphere")?;
        if view.dimension == 2 {
            writeln!(w, "fix twod all enforce2d")?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    struct Data {
        atoms: usize,
        types: usize,
        bounds: [(f64, f64); 3],
        lines: Vec<Vec<f64>>,
    }

    /// Reads the file the way `read_data` does: skip line 1, header keywords until a
    /// section name, then the section name, one skipped line, and the atom lines.
    fn read(path: &Path) -> Data {
        let text = std::fs::read_to_string(path).unwrap();
        let mut it = text.lines().skip(1);
        let mut d = Data { atoms: 0, types: 0, bounds: [(0.0, 0.0); 3], lines: vec![] };
        for line in it.by_ref() {
            let f: Vec<&str> = line.split_whitespace().collect();
            match f.as_slice() {
                [] => continue,
                [n, "atoms"] => d.atoms = n.parse().unwrap(),
                [n, "atom", "types"] => d.types = n.parse().unwrap(),
                [a, b, lo, _] if lo.ends_with("lo") => {
                    let k = ["xlo", "ylo", "zlo"].iter().position(|x| x == lo).unwrap();
                    d.bounds[k] = (a.parse().unwrap(), b.parse().unwrap());
                }
                ["Atoms"] => break,
                other => panic!("unexpected header line {other:?}"),
            }
        }
        assert_eq!(it.next(), Some(""), "the line after a section keyword is skipped");
        d.lines = it.map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect();
        d
    }

    #[test]
    fn liggghts_3d_header_and_atoms() {
        let s = Sample::new_3d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.data");
        let view = PackingView { density: 2650.0, ..s.view(3) };
        write_liggghts(&path, &view).unwrap();
        let d = read(&path);
        assert_eq!((d.atoms, d.types), (4, 1));
        assert_eq!(d.bounds, [(-0.5, 2.5), (-0.5, 2.5), (-0.5, 1.5)]);
        assert_eq!(d.lines.len(), 4);
        assert_eq!(d.lines[0], vec![1.0, 1.0, 1.0, 2650.0, 0.5, 0.5, 0.25]);
        let last = &d.lines[3];
        assert_eq!(last[0], 4.0);
        assert_eq!(last[2], 2.0 / 3.0);
        assert_eq!((last[4], last[6]), (0.1 + 0.2, 1e-7));
        // every atom lies inside the box
        for l in &d.lines {
            for k in 0..3 {
                assert!(l[4 + k] - l[2] / 2.0 >= d.bounds[k].0 && l[4 + k] + l[2] / 2.0 <= d.bounds[k].1);
            }
        }
    }

    #[test]
    fn liggghts_2d_uses_a_thin_slab() {
        let s = Sample::new_2d();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("packing.data");
        write_liggghts(&path, &s.view(2)).unwrap();
        let d = read(&path);
        assert_eq!(d.bounds[2], (-0.5, 0.5));
        assert!(d.lines.iter().all(|l| l[6] == 0.0 && l[3] == 2500.0));
    }

    #[test]
    fn liggghts_failure_leaves_no_partial_file() {
        let s = Sample::new_2d();
        let nan = [[0.0; 3], [0.0; 3], [0.0; 3], [f64::INFINITY, 0.0, 0.0]];
        assert_failure_leaves_no_partial_file("packing.data", |p| {
            write_liggghts(p, &PackingView { centers: &nan, ..s.view(2) })
        });
        assert_failure_leaves_no_partial_file("packing.data", |p| {
            write_liggghts(p, &PackingView { density: -1.0, ..s.view(2) })
        });
    }
}
