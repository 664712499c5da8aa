//! `[domain] type = "volume"`: the solid phase of a 3D image (a multi-page TIFF, a zip
//! holding one, or a headerless `.raw` with its shape), optionally cropped.

use super::domain::{check_file, RawDtype};
use super::error::Problems;
use super::reader::{as_int, describe, unknown_name, Section};
use std::path::{Path, PathBuf};
use toml::Value;

/// Which voxels of a volume are solid (packed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VoxelRule {
    /// Voxels of exactly this value (`solid = 255`).
    Value(f64),
    /// Voxels whose value is at least this (`threshold = 128`).
    Threshold(f64),
}

/// The layout of a headerless `.raw` volume: `shape = [nx, ny, nz]`, x fastest, then y
/// (rows), then z (pages), little-endian samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawVolume {
    pub shape: [usize; 3],
    pub dtype: RawDtype,
}

/// A volume domain as the scenario gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct VolumeSpec {
    pub file: PathBuf,
    pub rule: VoxelRule,
    pub voxel_size: f64,
    /// `[[x0, x1], [y0, y1], [z0, z1]]`, half-open, in voxels of the file.
    pub crop: Option<[[usize; 2]; 3]>,
    pub raw: Option<RawVolume>,
}

/// The file extensions a volume may have.
const VOLUME_EXTENSIONS: [&str; 4] = ["tif", "tiff", "zip", "raw"];
/// The sample types a `.raw` volume may name.
const RAW_DTYPES: [&str; 6] = ["uint8", "uint16", "float32", "u8", "u16", "f32"];

/// Reads the keys of a volume domain.
pub(crate) fn parse_volume(s: &mut Section<'_>, base_dir: &Path, p: &mut Problems) -> Option<VolumeSpec> {
    let file_str = s.req_str(p, "file", "\"rock.tif\" (.tif, .tiff, .zip or .raw)");
    let file = file_str.and_then(|f| check_file(p, &s.key("file"), base_dir, f, "a volume", &VOLUME_EXTENSIONS));
    let is_raw = file_str.is_some_and(|f| f.to_lowercase().ends_with(".raw"));
    let rule = parse_rule(s, p);
    let voxel_size = match s.f64(p, "voxel_size") {
        Some(v) if v <= 0.0 => {
            p.push(s.key("voxel_size"), format!("must be positive, found {v}"));
            None
        }
        Some(v) => Some(v),
        None if s.table_has("voxel_size") => None,
        None => Some(1.0),
    };
    let crop = parse_crop(s, p);
    let crop_ok = crop.is_some();
    let raw = if is_raw {
        parse_raw(s, p, file.as_deref(), crop.flatten())
    } else {
        s.allow("shape");
        s.allow("dtype");
        for k in ["shape", "dtype"] {
            if s.table_has(k) && file_str.is_some() {
                p.push(s.key(k), "only a .raw volume needs shape and dtype; a TIFF carries its size");
            }
        }
        Some(None)
    };
    Some(VolumeSpec { file: file?, rule: rule?, voxel_size: voxel_size?, crop: crop.flatten(), raw: raw? })
        .filter(|_| crop_ok)
}

/// `solid = value` or `threshold = t`, one of them.
fn parse_rule(s: &mut Section<'_>, p: &mut Problems) -> Option<VoxelRule> {
    let key = s.key("solid");
    let solid = s.value("solid");
    let threshold = s.f64(p, "threshold");
    match (solid, s.has("threshold")) {
        (Some(_), true) => {
            p.push(&key, "give either solid (the solid phase's value) or threshold, not both");
            None
        }
        (None, false) => {
            p.push(&key, "missing: say which voxels are solid: solid = 255 (their value) or threshold = 128");
            None
        }
        (None, true) => threshold.map(VoxelRule::Threshold),
        (Some(Value::Integer(v)), false) => Some(VoxelRule::Value(*v as f64)),
        (Some(Value::Float(v)), false) if v.is_finite() => Some(VoxelRule::Value(*v)),
        (Some(v), false) => {
            p.push(&key, format!("expected the solid phase's value, a number such as 255, found {}", describe(v)));
            None
        }
    }
}

/// `crop = [[x0, x1], [y0, y1], [z0, z1]]`: `Some(None)` when absent, `None` when bad.
fn parse_crop(s: &mut Section<'_>, p: &mut Problems) -> Option<Option<[[usize; 2]; 3]>> {
    let key = s.key("crop");
    let Some(v) = s.value("crop") else { return Some(None) };
    let what = "expected [[x0, x1], [y0, y1], [z0, z1]] (voxels, x0 < x1)";
    let Some(axes) = v.as_array().filter(|a| a.len() == 3) else {
        p.push(&key, format!("{what}, found {}", describe(v)));
        return None;
    };
    let mut out = [[0usize; 2]; 3];
    for (a, axis) in axes.iter().enumerate() {
        let akey = format!("{key}[{a}]");
        let Some(pair) = axis.as_array().filter(|x| x.len() == 2) else {
            p.push(&akey, format!("{what}, found {}", describe(axis)));
            return None;
        };
        for (b, e) in pair.iter().enumerate() {
            out[a][b] = as_int(p, &format!("{akey}[{b}]"), e, 0, u32::MAX as i64)? as usize;
        }
        if out[a][0] >= out[a][1] {
            p.push(&akey, format!("the crop's start {} must be below its end {}", out[a][0], out[a][1]));
            return None;
        }
    }
    Some(Some(out))
}

/// `shape` and `dtype` of a `.raw` volume, checked against the file's size and the crop:
/// `Some(Some(layout))`, or `None` when bad.
fn parse_raw(
    s: &mut Section<'_>,
    p: &mut Problems,
    file: Option<&Path>,
    crop: Option<[[usize; 2]; 3]>,
) -> Option<Option<RawVolume>> {
    let key = s.key("shape");
    let shape = match s.value("shape") {
        None => {
            s.missing(p, "shape", "[nx, ny, nz] (voxels); a .raw file has no header");
            None
        }
        Some(Value::Array(a)) if a.len() == 3 => {
            let mut n = [0usize; 3];
            let mut ok = true;
            for (i, e) in a.iter().enumerate() {
                match as_int(p, &format!("{key}[{i}]"), e, 1, u32::MAX as i64) {
                    Some(x) => n[i] = x as usize,
                    None => ok = false,
                }
            }
            ok.then_some(n)
        }
        Some(v) => {
            p.push(&key, format!("expected [nx, ny, nz] (3 integers), found {}", describe(v)));
            None
        }
    };
    let dtype_key = s.key("dtype");
    let dtype = match s.str(p, "dtype") {
        None if s.table_has("dtype") => None,
        None => Some(RawDtype::U8),
        Some(d) => {
            let r = RawDtype::from_name(d);
            if r.is_none() {
                p.push(&dtype_key, unknown_name("raw sample type", d, &RAW_DTYPES));
            }
            r
        }
    };
    let layout = RawVolume { shape: shape?, dtype: dtype? };
    if let Some(f) = file {
        if let Ok(meta) = std::fs::metadata(f) {
            let [nx, ny, nz] = layout.shape;
            let expected = (nx * ny * nz * layout.dtype.size()) as u64;
            if meta.len() != expected {
                p.push(
                    s.key("file"),
                    format!(
                        "the file has {} bytes, but shape {nx} x {ny} x {nz} x {} bytes ({}) = {expected}",
                        meta.len(),
                        layout.dtype.size(),
                        layout.dtype.name()
                    ),
                );
                return None;
            }
        }
    }
    if let Some(c) = crop {
        if let Some(m) = crop_outside(&c, layout.shape) {
            p.push(s.key("crop"), m);
            return None;
        }
    }
    Some(Some(layout))
}

/// Why `crop` does not fit a volume of `shape` voxels, if it does not.
pub fn crop_outside(crop: &[[usize; 2]; 3], shape: [usize; 3]) -> Option<String> {
    const AXES: [&str; 3] = ["x", "y", "z"];
    (0..3).find(|&a| crop[a][1] > shape[a]).map(|a| {
        format!(
            "the crop [{}, {}] on {} reaches beyond the volume, which has {} voxels along {} ({} x {} x {})",
            crop[a][0], crop[a][1], AXES[a], shape[a], AXES[a], shape[0], shape[1], shape[2]
        )
    })
}
