//! The `Packing` class: the result of one run, with numpy views of its particles.

use crate::arrays::{centers_arg, contact_tolerance_arg, radii_arg};
use crate::convert::{json_to_py, mapping_to_table, table_to_py};
use crate::errors::{catch_panic, input_problem, internal, to_pyerr};
use crate::imported::{imported_scenario, measure_imported, Imported};
use grainpack_core::tolerance::METRIC_CONTACT_REL;
use grainpack_io::run::{write_outputs, RunOutput};
use grainpack_io::scenario::Scenario;
use grainpack_io::writers::{self, PackingView};
use grainpack_io::GrainpackError as RustError;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyMapping, PyType};
use std::io;
use std::path::{Path, PathBuf};
use toml::Table;

/// The result of :func:`grainpack.pack` (or particles from elsewhere, :meth:`Packing.from_arrays`):
/// particles, contacts and metrics of one packing.
///
/// The array properties are read-only numpy arrays that share memory with the packing
/// (the same object on every access); use ``.copy()`` for a writable array.
/// ``metrics``, ``polygons`` and ``scenario`` are built anew on each access.
#[pyclass(frozen, module = "grainpack")]
pub struct Packing {
    scenario: Scenario,
    out: RunOutput,
    centers: Py<PyArray2<f64>>,
    radii: Py<PyArray1<f64>>,
    contacts: Py<PyArray2<i64>>,
    coordination: Py<PyArray1<i64>>,
}

/// Marks a numpy array read-only (`arr.flags.writeable = False`).
fn read_only<T>(a: Bound<'_, T>) -> PyResult<Py<T>> {
    a.as_any().getattr("flags")?.setattr("writeable", false)?;
    Ok(a.unbind())
}

impl Packing {
    /// Wraps a finished run (holding the GIL: the arrays are created here).
    pub fn new(py: Python<'_>, scenario: Scenario, out: RunOutput) -> PyResult<Self> {
        let d = usize::from(out.dimension);
        let n = out.centers.len();
        let flat: Vec<f64> = out.centers.iter().flat_map(|c| c[..d].iter().copied()).collect();
        // `flat` holds d coordinates per centre, built just above: the shape always fits
        let centers = Array2::from_shape_vec((n, d), flat).expect("n * d coordinates");
        let m = out.contacts.len();
        let flat: Vec<i64> = out.contacts.iter().flat_map(|&(i, j)| [i64::from(i), i64::from(j)]).collect();
        // two indices per contact, as above
        let contacts = Array2::from_shape_vec((m, 2), flat).expect("m * 2 indices");
        let coordination: Array1<i64> = out.coordination.iter().map(|&c| i64::from(c)).collect();
        Ok(Packing {
            centers: read_only(centers.into_pyarray(py))?,
            radii: read_only(out.radii.clone().into_pyarray(py))?,
            contacts: read_only(contacts.into_pyarray(py))?,
            coordination: read_only(coordination.into_pyarray(py))?,
            scenario,
            out,
        })
    }

    /// Number of particles.
    fn count(&self) -> usize {
        self.out.radii.len()
    }

    /// Writes one file with `write` (GIL released), returning its path. A view the
    /// writer cannot take (an SVG of a 3D packing, a bad density) is a `ScenarioError`;
    /// a failing disk a `PackingError`.
    fn write_one(
        &self,
        py: Python<'_>,
        method: &str,
        path: PathBuf,
        write: impl FnOnce(&Path, &PackingView<'_>) -> io::Result<()> + Send,
    ) -> PyResult<PathBuf> {
        let done = py.detach(|| catch_panic(|| write(&path, &self.out.view())));
        match done {
            Ok(Ok(())) => Ok(path),
            Ok(Err(e)) if e.kind() == io::ErrorKind::InvalidInput => {
                Err(to_pyerr(py, RustError::unsupported(&path.display().to_string(), method, e.to_string())))
            }
            Ok(Err(e)) => Err(to_pyerr(py, RustError::io(&path, e))),
            Err(panic) => Err(internal(py, &panic)),
        }
    }
}

/// A scenario table argument (`domain`, `target`): a mapping such as a `Domain` or a dict.
fn table_arg(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Table> {
    let Ok(map) = obj.cast::<PyMapping>() else {
        let type_name = obj.get_type().name()?.to_string();
        return Err(PyTypeError::new_err(format!("{name}: expected {what}, not {type_name}")));
    };
    mapping_to_table(map, name).map_err(|(key, msg)| input_problem(py, &key, msg))
}

#[pymethods]
impl Packing {
    /// A packing of particles that came from elsewhere (a YADE or LIGGGHTS dump, another
    /// packer), measured in its container: ``metrics``, the writers (``write``,
    /// ``to_vtk``, ``to_liggghts``, ...) and the pictures work on it as on a packing made
    /// by :func:`grainpack.pack`.
    ///
    /// Parameters
    /// ----------
    /// centers : array_like of float, shape (n, 2) or (n, 3)
    ///     Particle centres: disks in 2D, spheres in 3D.
    /// radii : array_like of float, shape (n,)
    ///     Particle radii, positive.
    /// domain : Domain or dict
    ///     The container, as the ``[domain]`` table of a scenario (``docs/scenarios.md``):
    ///     e.g. ``Domain.box([0, 0, 0], [1, 1, 1])``; its dimension must match `centers`.
    /// target : Distribution or dict, optional
    ///     The size distribution the radii were drawn from (a ``[radii]`` table); when
    ///     given, ``metrics["psd"]`` measures how well they follow it. Default: a
    ///     histogram of the radii themselves, and ``metrics`` has no ``"psd"`` section.
    /// contact_tolerance : float, optional
    ///     Two particles touch when their gap is below this fraction of ``r_i + r_j``
    ///     (the scenario key ``method.contact_tolerance``), in (0, 1]; default 0.05.
    /// name : str, optional
    ///     Used for output file names; default ``"imported"``.
    /// base_dir : str or os.PathLike, optional
    ///     Folder that relative file paths of `domain` are read from; default the
    ///     current folder.
    ///
    /// Returns
    /// -------
    /// Packing
    ///     With ``metrics["algorithm"] == "imported"`` and no ``polygons``.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     An array of the wrong shape or with a bad value; the message starts with the
    ///     parameter's name (``centers: expected shape (n, 2) or (n, 3), got (4,)``).
    /// ScenarioError
    ///     `domain` or `target` is not a valid scenario table (also a ValueError).
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np, grainpack
    /// >>> centers = np.array([[1.0, 1.0], [3.0, 1.0], [2.0, 2.75]])
    /// >>> radii = np.ones(3)
    /// >>> box = grainpack.Domain.box([0, 0], [4, 4])
    /// >>> p = grainpack.Packing.from_arrays(centers, radii, box)
    /// >>> len(p), p.dimension, p.metrics["contacts"], p.metrics["overlap"]["count"]
    /// (3, 2, 3, 0)
    /// >>> round(p.metrics["density"], 4)  # three unit disks in 16 square units
    /// 0.589
    /// >>> grainpack.Packing.from_arrays(centers[:, 0], radii, box)
    /// Traceback (most recent call last):
    ///     ...
    /// ValueError: centers: expected shape (n, 2) or (n, 3), got (3,)
    #[classmethod]
    #[pyo3(signature = (centers, radii, domain, *, target = None, contact_tolerance = METRIC_CONTACT_REL,
                        name = String::from("imported"), base_dir = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature
    fn from_arrays(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        centers: &Bound<'_, PyAny>,
        radii: &Bound<'_, PyAny>,
        domain: &Bound<'_, PyAny>,
        target: Option<&Bound<'_, PyAny>>,
        contact_tolerance: f64,
        name: String,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Packing> {
        let (dimension, centers) = centers_arg(centers)?;
        let radii = radii_arg(radii, centers.len())?;
        let contact_tolerance = contact_tolerance_arg(contact_tolerance)?;
        let domain = table_arg(py, "domain", domain, "a Domain or a dict (the [domain] table)")?;
        let target = match target.filter(|t| !t.is_none()) {
            Some(t) => Some(table_arg(py, "target", t, "a Distribution or a dict (the [radii] table)")?),
            None => None,
        };
        let has_target = target.is_some();
        let base_dir = crate::base_dir_or_cwd(base_dir);
        let what = Imported { domain, target, contact_tolerance, name };
        let done = py.detach(|| {
            catch_panic(|| {
                let sc = imported_scenario(what, dimension, &radii, &base_dir)?;
                let out = measure_imported(&sc, centers, radii, has_target)?;
                Ok::<_, RustError>((sc, out))
            })
        });
        match done {
            Ok(Ok((sc, out))) => Packing::new(py, sc, out),
            Ok(Err(e)) => Err(to_pyerr(py, e)),
            Err(panic) => Err(internal(py, &panic)),
        }
    }

    /// Particle centres, float64 array of shape ``(n, dimension)``: ``(n, 2)`` for disks.
    #[getter]
    fn centers(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.centers.clone_ref(py)
    }

    /// Particle radii, float64 array of shape ``(n,)``.
    #[getter]
    fn radii(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.radii.clone_ref(py)
    }

    /// Contacts at the scenario's contact threshold, int64 array of shape ``(m, 2)``:
    /// particle index pairs ``i < j``, sorted.
    #[getter]
    fn contacts(&self, py: Python<'_>) -> Py<PyArray2<i64>> {
        self.contacts.clone_ref(py)
    }

    /// Contacts per particle, int64 array of shape ``(n,)``.
    #[getter]
    fn coordination(&self, py: Python<'_>) -> Py<PyArray1<i64>> {
        self.coordination.clone_ref(py)
    }

    /// 2D: the void polygons of the contact mesh, each a list of particle indices (a
    /// vertex loop); None in 3D.
    #[getter]
    fn polygons<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyList>>> {
        match &self.out.polygons {
            None => Ok(None),
            Some(polys) => {
                let list = PyList::empty(py);
                for p in polys {
                    list.append(PyList::new(py, p)?)?;
                }
                Ok(Some(list))
            }
        }
    }

    /// Everything ``metrics.json`` holds (``n``, ``density``, ``porosity``,
    /// ``coordination``, ``variant``, ``psd``, ``time_s``, ...), as a new dict.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.out.metrics.to_json())
    }

    /// The scenario that was run, after overrides, as a dict (keys as written; defaults
    /// are not filled in).
    #[getter]
    fn scenario<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        table_to_py(py, &self.scenario.effective)
    }

    /// The scenario's name (used for output file names).
    #[getter]
    fn name(&self) -> &str {
        &self.scenario.name
    }

    /// True when the run was interrupted before the packer finished.
    #[getter]
    fn partial(&self) -> bool {
        self.out.partial
    }

    /// Spatial dimension: 2 (disks) or 3 (spheres).
    #[getter]
    fn dimension(&self) -> u8 {
        self.out.dimension
    }

    /// Bounding box of the container, float64 array of shape ``(2, dimension)``:
    /// ``[min, max]``.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let d = usize::from(self.out.dimension);
        let (lo, hi) = self.out.bounds;
        let flat: Vec<f64> = lo[..d].iter().chain(hi[..d].iter()).copied().collect();
        // d numbers of lo, then d of hi: the shape always fits
        Array2::from_shape_vec((2, d), flat).expect("2 * d numbers").into_pyarray(py)
    }

    /// Write ``particles.csv``, ``metrics.json`` and every format the scenario's
    /// ``[output] formats`` names into ``out_dir`` (created if needed), exactly as
    /// ``grainpack run`` does; returns the paths written.
    fn write(&self, py: Python<'_>, out_dir: PathBuf) -> PyResult<Vec<PathBuf>> {
        match py.detach(|| catch_panic(|| write_outputs(&self.scenario, &self.out, &out_dir))) {
            Ok(Ok(paths)) => Ok(paths),
            Ok(Err(e)) => Err(to_pyerr(py, e)),
            Err(panic) => Err(internal(py, &panic)),
        }
    }

    /// Write ``particles.csv``-style CSV (``x,y,r`` or ``x,y,z,r``, full precision) to
    /// `path`; returns the path.
    fn to_csv(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        self.write_one(py, "to_csv", path, writers::write_particles_csv)
    }

    /// Write the contact network as CSV: ``i,j,branch_x,branch_y[,branch_z],distance,gap``
    /// (0-based rows; the branch vector runs from ``i`` to ``j``).
    fn to_contacts(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        self.write_one(py, "to_contacts", path, writers::write_contacts_csv)
    }

    /// Write legacy VTK polydata for ParaView: points with ``radius``, ``id``,
    /// ``coordination`` (and ``component``) point data; 2D contact polygons as cells.
    fn to_vtk(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        self.write_one(py, "to_vtk", path, writers::write_vtk)
    }

    /// Write a LIGGGHTS / LAMMPS ``read_data`` file (``atom_style sphere``: ids from 1,
    /// diameter, `density`); a 2D packing is a single layer at ``z = 0``.
    #[pyo3(signature = (path, density = writers::DEFAULT_DENSITY))]
    fn to_liggghts(&self, py: Python<'_>, path: PathBuf, density: f64) -> PyResult<PathBuf> {
        self.write_one(py, "to_liggghts", path, move |p, v| writers::write_liggghts(p, &PackingView { density, ..*v }))
    }

    /// Write YADE text (``x y z r`` a line, loadable with ``yade.ymport.text``); a 2D
    /// packing is a single layer of spheres at ``z = 0``.
    fn to_yade(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        self.write_one(py, "to_yade", path, writers::write_yade)
    }

    /// Write ``metrics.json``-style JSON: the metrics with the run's ``scenario``.
    fn to_json(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        let mut m = self.out.metrics.to_json();
        m["scenario"] = serde_json::to_value(&self.scenario.effective).unwrap_or(serde_json::Value::Null);
        self.write_one(py, "to_json", path, move |p, _| writers::write_json(p, &m))
    }

    /// Write an SVG picture (2D): disks coloured by radius over the contact polygons.
    fn to_svg(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        self.write_one(py, "to_svg", path, writers::write_svg)
    }

    /// Write a PNG picture: the 2D packing (disks coloured by radius, over the contact
    /// polygons coloured by number of sides unless `polygons` is False), or in 3D
    /// sections through the middle; `size` is the drawing's longer side in pixels.
    #[pyo3(signature = (path, *, polygons = true, size = 1600))]
    fn to_png(&self, py: Python<'_>, path: PathBuf, polygons: bool, size: u32) -> PyResult<PathBuf> {
        let opts = grainpack_io::pictures::PictureOptions { polygons, size, ..Default::default() };
        self.write_one(py, "to_png", path, move |p, v| writers::write_png_with(p, v, &opts))
    }

    fn __len__(&self) -> usize {
        self.count()
    }

    fn __repr__(&self) -> String {
        let density = self.out.metrics.density;
        format!(
            "<grainpack.Packing {:?}: {} {} in {}D, density {:.4}{}>",
            self.scenario.name,
            self.count(),
            if self.out.dimension == 2 { "disks" } else { "spheres" },
            self.out.dimension,
            density,
            if self.out.partial { ", partial" } else { "" }
        )
    }
}
