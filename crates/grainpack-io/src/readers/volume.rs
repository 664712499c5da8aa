//! 3D images (micro-CT volumes): a multi-page TIFF (one page a z slice, through the `tiff`
//! crate), a zip holding one (the `zip` crate), or a headerless `.raw` with its shape
//! (x fastest, then y, then z; little-endian samples). Only the part the crop names is
//! kept: a TIFF's other pages and a raw file's other slices are not decoded (a TIFF inside
//! a zip is inflated into memory first: a compressed zip entry cannot be read out of order).
//!
//! The values are those stored in the file, whatever its photometric interpretation (a
//! WhiteIsZero TIFF's 0 stays 0).
//!
//! Convention (as `tools/verify.py` reads volumes): x = column, y = row, z = page, no flip;
//! voxel `(i, j, k)` of the crop covers `[i, i + 1] x [j, j + 1] x [k, k + 1] * voxel_size`.

use super::ReadError;
use crate::scenario::{crop_outside, RawDtype, RawVolume, VolumeSpec, VoxelRule};
use std::fs::File;
use std::io::{BufReader, Cursor, Read, Seek, SeekFrom};
use std::path::Path;
use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;
use tiff::ColorType;

/// The solid flags of a volume's crop.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidVoxels {
    /// Voxels of the crop along x, y, z.
    pub n: [usize; 3],
    /// One flag a voxel, x fastest.
    pub solid: Vec<bool>,
    pub solid_count: usize,
    /// Smallest and largest sample of the crop (for messages).
    pub range: (f64, f64),
    /// Voxels of the whole file along x, y, z.
    pub shape: [usize; 3],
}

/// Why a volume could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum VolumeError {
    /// The file cannot be read or decoded (`domain.file`).
    Read(ReadError),
    /// The crop does not fit the volume (`domain.crop`).
    Crop(String),
    /// No voxel of the crop is solid (`domain.solid` or `domain.threshold`).
    NoSolid(String),
}

impl From<ReadError> for VolumeError {
    fn from(e: ReadError) -> Self {
        VolumeError::Read(e)
    }
}

/// Gathers the crop's voxels, slice by slice.
struct Collector {
    rule: VoxelRule,
    crop: [[usize; 2]; 3],
    solid: Vec<bool>,
    range: (f64, f64),
}

impl Collector {
    fn new(rule: VoxelRule, crop: [[usize; 2]; 3]) -> Self {
        let m: usize = crop.iter().map(|c| c[1] - c[0]).product();
        Collector { rule, crop, solid: Vec::with_capacity(m), range: (f64::INFINITY, f64::NEG_INFINITY) }
    }

    /// Adds one z slice: `sample(i, j)` is the value at column `i`, row `j` of the file.
    fn slice(&mut self, sample: impl Fn(usize, usize) -> f64) {
        let [[x0, x1], [y0, y1], _] = self.crop;
        for j in y0..y1 {
            for i in x0..x1 {
                let v = sample(i, j);
                if v.is_finite() {
                    self.range = (self.range.0.min(v), self.range.1.max(v));
                }
                self.solid.push(match self.rule {
                    VoxelRule::Value(s) => v == s,
                    VoxelRule::Threshold(t) => v >= t,
                });
            }
        }
    }

    fn finish(self, shape: [usize; 3]) -> Result<SolidVoxels, VolumeError> {
        let n = self.crop.map(|c| c[1] - c[0]);
        let solid_count = self.solid.iter().filter(|&&s| s).count();
        if solid_count == 0 {
            let rule = match self.rule {
                VoxelRule::Value(s) => format!("solid = {s} selects v == {s}"),
                VoxelRule::Threshold(t) => format!("threshold = {t} selects v >= {t}"),
            };
            let (lo, hi) = self.range;
            return Err(VolumeError::NoSolid(format!(
                "no voxel is solid: {rule}, but the {} x {} x {} voxels read have values from {lo} to {hi}",
                n[0], n[1], n[2]
            )));
        }
        Ok(SolidVoxels { n, solid: self.solid, solid_count, range: self.range, shape })
    }
}

/// Reads the crop of a volume and its solid flags.
pub fn read_volume(spec: &VolumeSpec) -> Result<SolidVoxels, VolumeError> {
    let path = &spec.file;
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    match (ext.as_str(), &spec.raw) {
        (_, Some(raw)) => read_raw(path, raw, spec),
        ("zip", None) => read_tiff(Cursor::new(tiff_in_zip(path)?), spec),
        _ => read_tiff(BufReader::new(open(path)?), spec),
    }
}

fn open(path: &Path) -> Result<File, ReadError> {
    File::open(path).map_err(|e| ReadError::new(format!("cannot read the file: {e}")))
}

/// The crop of a volume of `shape` voxels (the whole volume without one).
fn crop_of(spec: &VolumeSpec, shape: [usize; 3]) -> Result<[[usize; 2]; 3], VolumeError> {
    let crop = spec.crop.unwrap_or([[0, shape[0]], [0, shape[1]], [0, shape[2]]]);
    match crop_outside(&crop, shape) {
        Some(m) => Err(VolumeError::Crop(m)),
        None => Ok(crop),
    }
}

/// The bytes of the one TIFF a zip holds.
fn tiff_in_zip(path: &Path) -> Result<Vec<u8>, ReadError> {
    let bad = |e: zip::result::ZipError| ReadError::new(format!("cannot read the zip: {e}"));
    let mut zip = zip::ZipArchive::new(BufReader::new(open(path)?)).map_err(bad)?;
    let tiffs: Vec<String> = zip
        .file_names()
        .filter(|n| {
            let l = n.to_lowercase();
            (l.ends_with(".tif") || l.ends_with(".tiff")) && !l.starts_with("__macosx/")
        })
        .map(str::to_string)
        .collect();
    let name = match tiffs.as_slice() {
        [one] => one,
        [] => return Err(ReadError::new("the zip holds no .tif or .tiff file (a volume zip holds one TIFF)")),
        many => {
            return Err(ReadError::new(format!(
                "the zip holds {} TIFF files ({}); a volume zip holds one",
                many.len(),
                many.join(", ")
            )))
        }
    };
    let mut entry = zip.by_name(name).map_err(bad)?;
    let mut bytes = Vec::with_capacity(entry.size().min(u32::MAX as u64) as usize);
    entry.read_to_end(&mut bytes).map_err(|e| ReadError::at(name.as_str(), format!("cannot inflate it: {e}")))?;
    Ok(bytes)
}

/// A multi-page TIFF, one page a z slice; grey pages of 8, 16 or 32 bits or floats.
fn read_tiff<R: Read + Seek>(r: R, spec: &VolumeSpec) -> Result<SolidVoxels, VolumeError> {
    let bad = |e: tiff::TiffError| ReadError::new(format!("cannot decode the TIFF: {e}"));
    let mut dec = Decoder::new(r).map_err(bad)?;
    let (w, h) = dec.dimensions().map_err(bad)?;
    let mut pages = 1usize;
    while dec.more_images() {
        dec.next_image().map_err(bad)?;
        pages += 1;
    }
    let shape = [w as usize, h as usize, pages];
    let crop = crop_of(spec, shape)?;
    let mut out = Collector::new(spec.rule, crop);
    for z in crop[2][0]..crop[2][1] {
        let page = |m: String| ReadError::at(format!("page {z}"), m);
        dec.seek_to_image(z).map_err(|e| page(e.to_string()))?;
        let dims = dec.dimensions().map_err(|e| page(e.to_string()))?;
        if dims != (w, h) {
            return Err(page(format!("is {} x {}, but page 0 is {w} x {h}", dims.0, dims.1)).into());
        }
        match dec.colortype().map_err(|e| page(e.to_string()))? {
            ColorType::Gray(_) => {}
            other => return Err(page(format!("has {other:?} samples; a volume needs grey pages")).into()),
        }
        // the stored values, whatever the photometric tag says: the decoder turns a
        // WhiteIsZero page's samples over (v -> max - v, floats 1 - v), turn them back
        let photometric = dec.find_tag(Tag::PhotometricInterpretation).ok().flatten();
        let white_is_zero = photometric.and_then(|t| t.into_u16().ok()) == Some(0);
        let flip = |v: f64, max: f64| if white_is_zero { max - v } else { v };
        let data = dec.read_image().map_err(|e| page(format!("cannot decode it: {e}")))?;
        let w = w as usize;
        match &data {
            DecodingResult::U8(v) => out.slice(|i, j| flip(f64::from(v[j * w + i]), 255.0)),
            DecodingResult::U16(v) => out.slice(|i, j| flip(f64::from(v[j * w + i]), 65535.0)),
            DecodingResult::U32(v) => out.slice(|i, j| flip(f64::from(v[j * w + i]), u32::MAX as f64)),
            DecodingResult::F32(v) => out.slice(|i, j| flip(f64::from(v[j * w + i]), 1.0)),
            DecodingResult::F64(v) => out.slice(|i, j| flip(v[j * w + i], 1.0)),
            _ => return Err(page("has a sample type other than 8/16/32-bit unsigned or float".into()).into()),
        }
    }
    out.finish(shape)
}

/// A headerless `.raw` volume; only the slices and rows of the crop are read.
fn read_raw(path: &Path, raw: &RawVolume, spec: &VolumeSpec) -> Result<SolidVoxels, VolumeError> {
    let [nx, ny, _] = raw.shape;
    let crop = crop_of(spec, raw.shape)?;
    let size = raw.dtype.size();
    let mut file = BufReader::new(open(path)?);
    let [_, [y0, y1], [z0, z1]] = crop;
    let mut block = vec![0u8; (y1 - y0) * nx * size];
    let mut out = Collector::new(spec.rule, crop);
    for z in z0..z1 {
        let at = ((z * ny + y0) * nx * size) as u64;
        file.seek(SeekFrom::Start(at))
            .and_then(|_| file.read_exact(&mut block))
            .map_err(|e| ReadError::at(format!("slice z = {z}"), format!("cannot read it: {e}")))?;
        let b = &block;
        let k = |i: usize, j: usize| ((j - y0) * nx + i) * size;
        match raw.dtype {
            RawDtype::U8 => out.slice(|i, j| f64::from(b[k(i, j)])),
            RawDtype::U16 => out.slice(|i, j| f64::from(u16::from_le_bytes([b[k(i, j)], b[k(i, j) + 1]]))),
            RawDtype::F32 => out.slice(|i, j| {
                let o = k(i, j);
                f64::from(f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]))
            }),
        }
    }
    out.finish(raw.shape)
}
