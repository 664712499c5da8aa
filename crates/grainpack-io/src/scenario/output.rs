//! The `[output]` table: which files a run writes besides the mandatory ones.

use super::error::Problems;
use super::reader::{describe, unknown_name, Section};
use toml::Value;

/// An output format a scenario may ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// `particles.csv`.
    Csv,
    /// `metrics.json`.
    Json,
    /// Legacy VTK polydata for ParaView.
    Vtk,
    /// LIGGGHTS/LAMMPS `read_data` file.
    Liggghts,
    /// YADE text file for `ymport.text`.
    Yade,
    /// A raster picture (2D).
    Png,
    /// A vector picture (2D).
    Svg,
    /// `contacts.csv`.
    Contacts,
    /// `particles.parquet/`: a Parquet dataset, one file per tile (tiled runs).
    Parquet,
}

impl Format {
    /// Every format, in the order of [`Format::NAMES`].
    pub const ALL: [Format; 9] = [
        Format::Csv,
        Format::Json,
        Format::Vtk,
        Format::Liggghts,
        Format::Yade,
        Format::Png,
        Format::Svg,
        Format::Contacts,
        Format::Parquet,
    ];
    /// The names as written in scenarios.
    pub const NAMES: [&'static str; 9] =
        ["csv", "json", "vtk", "liggghts", "yade", "png", "svg", "contacts", "parquet"];

    /// The name as written in scenarios.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The format called `name`, if any.
    pub fn from_name(name: &str) -> Option<Format> {
        Self::NAMES.iter().position(|&n| n == name).map(|i| Self::ALL[i])
    }
}

/// What a run writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputSpec {
    /// Requested formats, without repetitions, in the order written (default csv, json).
    pub formats: Vec<Format>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { formats: vec![Format::Csv, Format::Json] }
    }
}

/// Reads `[output]` (an empty table when the scenario has none). `formats` may also be a
/// single string, which `--set output.formats=vtk` produces.
pub(crate) fn parse(mut s: Section<'_>, p: &mut Problems) -> Option<OutputSpec> {
    let key = s.key("formats");
    let mut out = OutputSpec::default();
    let mut ok = true;
    match s.value("formats") {
        None => {}
        Some(v) => {
            let items: Vec<(String, &Value)> = match v {
                Value::Array(a) => a.iter().enumerate().map(|(i, e)| (format!("{key}[{i}]"), e)).collect(),
                Value::String(_) => vec![(key.clone(), v)],
                other => {
                    p.push(&key, format!("expected an array of format names, found {}", describe(other)));
                    ok = false;
                    Vec::new()
                }
            };
            out.formats.clear();
            for (k, e) in items {
                match e {
                    Value::String(name) => match Format::from_name(name) {
                        Some(f) if !out.formats.contains(&f) => out.formats.push(f),
                        Some(_) => {}
                        None => {
                            p.push(k, unknown_name("output format", name, &Format::NAMES));
                            ok = false;
                        }
                    },
                    other => {
                        p.push(k, format!("expected a format name, found {}", describe(other)));
                        ok = false;
                    }
                }
            }
        }
    }
    s.finish(p);
    ok.then_some(out)
}
