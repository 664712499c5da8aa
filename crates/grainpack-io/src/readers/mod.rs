//! Readers of the data files a scenario's domain names, producing the core's geometry.
//!
//! 2D outlines ([`Outline`]): inline rings, GeoJSON ([`geojson`]), WKT ([`wkt`]), SVG
//! ([`svg`]), `.xy` point lists ([`xy`]) and images (PNG/TIFF [`image`], headerless
//! [`raw`]) whose solid phase is contoured by marching squares ([`contour`]); 3D images'
//! solid voxels ([`volume`], [`load_volume`]).
//!
//! [`load_outline`] is the entry point: it reads, scales, normalizes and validates, and
//! reports problems as [`GrainpackError::InputData`] naming the scenario file, the key
//! (`domain.file`, `domain.rings[1]`, `domain.solid`, ...), the data file and the place in
//! it.

pub mod contour;
pub mod geojson;
pub mod image;
pub mod mesh;
pub mod raw;
pub mod rings;
pub mod svg;
pub mod volume;
pub mod wkt;
pub mod xy;

use crate::scenario::{DomainSpec, PolygonSource, RawLayout, Solid, VolumeSpec, VoxelRule};
use crate::GrainpackError;
use grainpack_core::domain::{Outline, OutlineError};
use std::fmt;
use std::path::Path;

/// A problem in a data file: where in it (when known) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    /// "line 3, column 7", "features[2].geometry", "<path id=\"a\"> at line 4", ...
    pub location: Option<String>,
    pub message: String,
}

impl ReadError {
    /// A problem with no particular place.
    pub fn new(message: impl Into<String>) -> Self {
        ReadError { location: None, message: message.into() }
    }
    /// A problem at `location`.
    pub fn at(location: impl Into<String>, message: impl Into<String>) -> Self {
        ReadError { location: Some(location.into()), message: message.into() }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(l) => write!(f, "{l}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for ReadError {}

/// Reads a polygon file by its extension: `.geojson`/`.json`, `.wkt`, `.svg` or `.xy`.
/// The outline is returned as the file gives it (not normalized, not validated).
pub fn read_polygon_file(path: &Path) -> Result<Outline, ReadError> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    let text = read_text(path)?;
    match ext.as_str() {
        "geojson" | "json" => geojson::parse(&text),
        "wkt" => wkt::parse(&text),
        "svg" => svg::parse(&text),
        "xy" => xy::parse(&text),
        other => Err(ReadError::new(format!(
            "cannot read polygons from a `.{other}` file (.geojson, .json, .wkt, .svg or .xy)"
        ))),
    }
}

fn read_text(path: &Path) -> Result<String, ReadError> {
    let bytes = std::fs::read(path).map_err(|e| ReadError::new(format!("cannot read the file: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        ReadError::new(format!("the file is not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()))
    })
}

/// Reads an image (PNG, TIFF, or `.raw` with `raw` given) and contours its solid phase;
/// coordinates are in pixels times `pixel_size`, the image's bottom-left corner at the
/// origin, y up. Fails when no pixel is solid.
pub fn read_image_outline(
    path: &Path,
    solid: Solid,
    pixel_size: f64,
    raw: Option<RawLayout>,
) -> Result<Outline, ImageError> {
    let grey = match raw {
        Some(layout) => raw::read(path, &layout).map_err(ImageError::Read)?,
        None => image::read(path).map_err(ImageError::Read)?,
    };
    let field = grey.solid_field(solid).map_err(ImageError::Read)?;
    if !field.values.iter().any(|&v| v > 0.0) {
        return Err(ImageError::NoSolid(grey.describe_no_solid(solid)));
    }
    Ok(contour::trace(&field, pixel_size))
}

/// Why an image could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum ImageError {
    /// The file cannot be decoded.
    Read(ReadError),
    /// No pixel is solid under the scenario's rule (the message says what the rule and the
    /// image's values are).
    NoSolid(String),
}

/// Loads the outline of a `polygon` or `image` domain: reads the data, applies `scale`,
/// normalizes orientation and validates. `scenario_file` is named in errors (the spec's
/// paths are already resolved against its folder).
pub fn load_outline(spec: &DomainSpec, scenario_file: &Path) -> Result<Outline, GrainpackError> {
    let sf = scenario_file.display().to_string();
    match spec {
        DomainSpec::Polygon { source: PolygonSource::Rings(r), scale } => {
            let mut out = rings::to_outline(r);
            out.scale(*scale);
            out.normalize();
            out.validate().map_err(|e| {
                GrainpackError::input_data(&sf, &format!("domain.rings[{}]", e.ring), outline_message(&e, true))
            })?;
            Ok(out)
        }
        DomainSpec::Polygon { source: PolygonSource::File(path), scale } => {
            let data = path.display().to_string();
            let mut out = read_polygon_file(path)
                .map_err(|e| GrainpackError::input_data(&sf, "domain.file", format!("{data}: {e}")))?;
            out.scale(*scale);
            out.normalize();
            out.validate().map_err(|e| {
                GrainpackError::input_data(&sf, "domain.file", format!("{data}: {}", outline_message(&e, false)))
            })?;
            Ok(out)
        }
        DomainSpec::Image { file, solid, pixel_size, raw } => {
            let data = file.display().to_string();
            let mut out = read_image_outline(file, *solid, *pixel_size, *raw).map_err(|e| match e {
                ImageError::Read(e) => GrainpackError::input_data(&sf, "domain.file", format!("{data}: {e}")),
                ImageError::NoSolid(m) => {
                    let key = if matches!(solid, Solid::Threshold(_)) { "domain.threshold" } else { "domain.solid" };
                    GrainpackError::input_data(&sf, key, format!("{data}: {m}"))
                }
            })?;
            out.normalize();
            out.validate().map_err(|e| {
                GrainpackError::input_data(
                    &sf,
                    "domain.file",
                    format!("{data}: contour {}", outline_message(&e, false)),
                )
            })?;
            Ok(out)
        }
        other => Err(GrainpackError::unsupported(
            &sf,
            "domain.type",
            format!("a {} domain has no outline", other.type_name()),
        )),
    }
}

/// Reads the solid voxels of a `volume` domain's crop; problems name the key they come
/// from (`domain.file`, `domain.crop`, `domain.solid` or `domain.threshold`).
pub fn load_volume(spec: &VolumeSpec, scenario_file: &Path) -> Result<volume::SolidVoxels, GrainpackError> {
    let sf = scenario_file.display().to_string();
    let data = spec.file.display().to_string();
    volume::read_volume(spec).map_err(|e| match e {
        volume::VolumeError::Read(e) => GrainpackError::input_data(&sf, "domain.file", format!("{data}: {e}")),
        volume::VolumeError::Crop(m) => GrainpackError::input_data(&sf, "domain.crop", format!("{data}: {m}")),
        volume::VolumeError::NoSolid(m) => {
            let key = if matches!(spec.rule, VoxelRule::Threshold(_)) { "domain.threshold" } else { "domain.solid" };
            GrainpackError::input_data(&sf, key, format!("{data}: {m}"))
        }
    })
}

/// An outline error in words; for inline rings the key already names the ring.
fn outline_message(e: &OutlineError, inline: bool) -> String {
    if inline {
        e.message.clone()
    } else {
        e.to_string()
    }
}

#[cfg(test)]
mod tests;
