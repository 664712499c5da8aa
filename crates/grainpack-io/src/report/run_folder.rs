//! Reading a finished run back: `particles.csv`, `metrics.json` (its `"scenario"` key
//! holds the effective scenario), and, when present, `contacts.csv` and the VTK file's
//! contact polygons.

use crate::scenario::{scenario_from_table, ScenarioError};
use crate::GrainpackError;
use grainpack_core::psd::{Psd, TargetBins};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Contact threshold assumed when `metrics.json` does not give one (`contact_threshold`).
pub const DEFAULT_CONTACT_THRESHOLD: f64 = 0.05;

/// A finished run as read from its folder.
#[derive(Debug, Clone)]
pub struct RunFolder {
    /// The folder.
    pub dir: PathBuf,
    /// The scenario name (`metrics.json` `name`, else the folder name).
    pub name: String,
    /// 2 or 3, from the `particles.csv` header.
    pub dimension: u8,
    /// Centres (`z = 0` in 2D).
    pub centers: Vec<[f64; 3]>,
    /// Radii.
    pub radii: Vec<f64>,
    /// Contacts: from `contacts.csv` when present, else found from the particles with
    /// the run's contact threshold.
    pub contacts: Vec<(u32, u32)>,
    /// Whether `contacts` came from `contacts.csv`.
    pub contacts_from_file: bool,
    /// 2D contact polygons from the run's VTK file, when it wrote one.
    pub polygons: Option<Vec<Vec<u32>>>,
    /// `metrics.json`.
    pub metrics: Value,
}

/// An input problem in `file` (exit code 2, `ScenarioError` in Python).
fn bad(file: &Path, key: &str, message: impl Into<String>) -> GrainpackError {
    GrainpackError::Scenario(ScenarioError::single(file.display().to_string(), key, message))
}

fn read_text(path: &Path) -> Result<String, GrainpackError> {
    std::fs::read_to_string(path)
        .map_err(|e| bad(path, "", format!("cannot read it: {e} (is this the output folder of a grainpack run?)")))
}

/// The particles of a `particles.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Particles {
    /// 2 (`x,y,r`) or 3 (`x,y,z,r`).
    pub dimension: u8,
    /// Centres, `z = 0` in 2D.
    pub centers: Vec<[f64; 3]>,
    /// Radii.
    pub radii: Vec<f64>,
}

/// Reads `particles.csv`: header `x,y,r` (2D) or `x,y,z,r` (3D), then finite numbers
/// with non-negative radii.
pub fn read_particles(path: &Path) -> Result<Particles, GrainpackError> {
    let text = read_text(path)?;
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, l)| l.trim()).unwrap_or("");
    let dimension = match header {
        "x,y,r" => 2u8,
        "x,y,z,r" => 3,
        other => return Err(bad(path, "line 1", format!("expected the header `x,y,r` or `x,y,z,r`, found {other:?}"))),
    };
    let cols = usize::from(dimension) + 1;
    let (mut centers, mut radii) = (Vec::new(), Vec::new());
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let key = format!("line {}", k + 1);
        let vals: Vec<f64> = line
            .split(',')
            .map(|f| f.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| bad(path, &key, format!("not a number: {e} in {line:?}")))?;
        if vals.len() != cols {
            return Err(bad(path, &key, format!("expected {cols} values ({header}), found {}", vals.len())));
        }
        if !vals.iter().all(|v| v.is_finite()) || vals[cols - 1] < 0.0 {
            return Err(bad(
                path,
                &key,
                format!("coordinates must be finite and the radius non-negative, found {line:?}"),
            ));
        }
        let z = if dimension == 3 { vals[2] } else { 0.0 };
        centers.push([vals[0], vals[1], z]);
        radii.push(vals[cols - 1]);
    }
    Ok(Particles { dimension, centers, radii })
}

/// Reads the pairs of `contacts.csv` (`i,j,...`), checking indices against `n`.
pub fn read_contacts(path: &Path, n: usize) -> Result<Vec<(u32, u32)>, GrainpackError> {
    let text = read_text(path)?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let key = format!("line {}", k + 1);
        let mut f = line.split(',');
        let mut index = || -> Result<u32, GrainpackError> {
            let s = f.next().unwrap_or("").trim();
            let i: u32 = s.parse().map_err(|_| bad(path, &key, format!("expected a particle index, found {s:?}")))?;
            if i as usize >= n {
                return Err(bad(path, &key, format!("particle {i} does not exist (particles.csv has {n})")));
            }
            Ok(i)
        };
        let (i, j) = (index()?, index()?);
        out.push((i, j));
    }
    Ok(out)
}

/// The polygon cells (`VTK_POLYGON`) of a legacy VTK file written by grainpack: its
/// contact polygons (None when it has none).
pub fn read_vtk_polygons(path: &Path, n: usize) -> Result<Option<Vec<Vec<u32>>>, GrainpackError> {
    use crate::writers::VTK_POLYGON;
    let text = read_text(path)?;
    let mut lines = text.lines().enumerate();
    let count_after = |f: &[&str], what: &str| -> Result<usize, GrainpackError> {
        f.get(1).and_then(|s| s.parse().ok()).ok_or_else(|| bad(path, what, format!("a count must follow {what}")))
    };
    let mut cells: Vec<Vec<u32>> = Vec::new();
    while let Some((_, line)) = lines.next() {
        let f: Vec<&str> = line.split_whitespace().collect();
        match f.first() {
            Some(&"CELLS") => {
                let count = count_after(&f, "CELLS")?;
                for _ in 0..count {
                    let (k, line) =
                        lines.next().ok_or_else(|| bad(path, "CELLS", "the file ends inside the CELLS section"))?;
                    let key = format!("line {}", k + 1);
                    let ids: Vec<u32> = line
                        .split_whitespace()
                        .map(|s| s.parse::<u32>())
                        .collect::<Result<_, _>>()
                        .map_err(|_| bad(path, &key, "expected a cell's vertex count and indices"))?;
                    let Some((&m, verts)) = ids.split_first() else { return Err(bad(path, &key, "empty cell line")) };
                    if m as usize != verts.len() || verts.iter().any(|&v| v as usize >= n) {
                        return Err(bad(
                            path,
                            &key,
                            format!("a cell must list its size and then indices of the {n} particles"),
                        ));
                    }
                    cells.push(verts.to_vec());
                }
            }
            Some(&"CELL_TYPES") => {
                let count = count_after(&f, "CELL_TYPES")?;
                if count != cells.len() {
                    return Err(bad(path, "CELL_TYPES", format!("{count} types for {} cells", cells.len())));
                }
                let mut polys = Vec::new();
                for cell in cells.drain(..) {
                    let (k, line) = lines
                        .next()
                        .ok_or_else(|| bad(path, "CELL_TYPES", "the file ends inside the CELL_TYPES section"))?;
                    let t: u8 = line
                        .trim()
                        .parse()
                        .map_err(|_| bad(path, &format!("line {}", k + 1), "expected a cell type"))?;
                    if t == VTK_POLYGON {
                        if cell.len() < 3 {
                            return Err(bad(path, &format!("line {}", k + 1), "a polygon needs 3 vertices"));
                        }
                        polys.push(cell);
                    }
                }
                return Ok((!polys.is_empty()).then_some(polys));
            }
            _ => {}
        }
    }
    Ok(None)
}

impl RunFolder {
    /// Reads the run in `dir`: `particles.csv` and `metrics.json` must be there.
    pub fn read(dir: &Path) -> Result<RunFolder, GrainpackError> {
        let metrics_path = dir.join("metrics.json");
        let metrics: Value = serde_json::from_str(&read_text(&metrics_path)?)
            .map_err(|e| bad(&metrics_path, "", format!("not valid JSON: {e}")))?;
        if !metrics.is_object() {
            return Err(bad(&metrics_path, "", "expected a JSON object"));
        }
        let Particles { dimension, centers, radii } = read_particles(&dir.join("particles.csv"))?;
        if let Some(d) = metrics["dimension"].as_u64() {
            if d != u64::from(dimension) {
                return Err(bad(
                    &metrics_path,
                    "dimension",
                    format!("says {d} but particles.csv has dimension {dimension}"),
                ));
            }
        }
        let name = metrics["name"]
            .as_str()
            .map(str::to_string)
            .unwrap_or_else(|| dir.file_name().map_or_else(|| "run".to_string(), |s| s.to_string_lossy().into_owned()));
        let contacts_path = dir.join("contacts.csv");
        let (contacts, contacts_from_file) = if contacts_path.is_file() {
            (read_contacts(&contacts_path, radii.len())?, true)
        } else {
            let tol = metrics["contact_threshold"].as_f64().unwrap_or(DEFAULT_CONTACT_THRESHOLD);
            (super::neighbours::find_contacts(dimension, &centers, &radii, tol), false)
        };
        let vtk = dir.join(format!("{name}.vtk"));
        let polygons = if dimension == 2 && vtk.is_file() { read_vtk_polygons(&vtk, radii.len())? } else { None };
        Ok(RunFolder {
            dir: dir.to_path_buf(),
            name,
            dimension,
            centers,
            radii,
            contacts,
            contacts_from_file,
            polygons,
            metrics,
        })
    }

    /// The target size distribution of the run's scenario (`metrics.json` `"scenario"`),
    /// or why it cannot be had. Only `dimension`, `radii` and `method` are read: the
    /// domain is replaced by a stand-in box, since its files (meshes, images) are named
    /// relative to a scenario folder this run folder does not know.
    pub fn target(&self) -> Result<TargetBins, String> {
        let Some(sc) = self.metrics.get("scenario").and_then(Value::as_object) else {
            return Err("metrics.json has no \"scenario\"".into());
        };
        let d = usize::from(self.dimension);
        let build = |with_method: bool| -> Result<TargetBins, String> {
            let mut t = toml::Table::new();
            t.insert("dimension".into(), toml::Value::Integer(d as i64));
            let radii = sc.get("radii").ok_or("the scenario has no [radii]")?;
            t.insert("radii".into(), toml::Value::try_from(radii).map_err(|e| format!("[radii]: {e}"))?);
            if with_method {
                if let Some(m) = sc.get("method") {
                    t.insert("method".into(), toml::Value::try_from(m).map_err(|e| format!("[method]: {e}"))?);
                }
            }
            let mut dom = toml::Table::new();
            dom.insert("type".into(), "box".into());
            dom.insert("min".into(), toml::Value::Array(vec![toml::Value::Float(0.0); d]));
            dom.insert("max".into(), toml::Value::Array(vec![toml::Value::Float(1.0); d]));
            t.insert("domain".into(), toml::Value::Table(dom));
            let scen = scenario_from_table(t, None, &self.dir, &[]).map_err(|e| e.to_string())?;
            let psd = Psd::new(scen.radii, self.dimension).map_err(|e| e.to_string())?;
            Ok(psd.target_bins())
        };
        build(true).or_else(|_| build(false))
    }

    /// The container outline for pictures when the scenario's domain is a box or a
    /// circle (2D).
    pub fn outline(&self) -> Option<crate::pictures::Outline> {
        let dom = self.metrics.get("scenario")?.get("domain")?;
        let nums = |v: &Value| -> Option<Vec<f64>> { v.as_array()?.iter().map(Value::as_f64).collect() };
        match dom.get("type")?.as_str()? {
            "box" | "periodic" => {
                let (a, b) = (nums(dom.get("min")?)?, nums(dom.get("max")?)?);
                (a.len() >= 2 && b.len() >= 2)
                    .then(|| crate::pictures::Outline::Rect { min: [a[0], a[1]], max: [b[0], b[1]] })
            }
            "circle" => {
                let c = nums(dom.get("center")?)?;
                let r = dom.get("radius")?.as_f64()?;
                (c.len() == 2).then(|| crate::pictures::Outline::Circle { center: [c[0], c[1]], radius: r })
            }
            _ => None,
        }
    }
}
