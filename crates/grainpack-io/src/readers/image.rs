//! Grey-level images (PNG and TIFF through the `image` crate; `.raw` in [`super::raw`]) and
//! the scenario's rule for which pixels are solid.
//!
//! Colour images are reduced to grey with the ITU-R 601-2 luma weights that the checker's
//! imaging library uses (`L = (299 R + 587 G + 114 B) / 1000`); alpha is ignored. A TIFF
//! with several pages gives its first page.
//!
//! Solid rules, matching tools/verify.py for 8-bit images:
//! * `solid = "white"`: 8-bit `v >= 128`, 16-bit `v >= 32768`, float `v >= (min + max) / 2`;
//! * `solid = "black"`: the complement of "white";
//! * `threshold = t`: `v >= t`.

use super::ReadError;
use crate::scenario::Solid;
use std::path::Path;

/// The sample type an image came in (decides the mid grey of black/white).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleKind {
    U8,
    U16,
    F32,
}

/// A grey image, row-major, first row at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct GreyImage {
    pub width: usize,
    pub height: usize,
    pub samples: Vec<f32>,
    pub kind: SampleKind,
}

/// Per-pixel values whose sign says the phase: `> 0` solid, `<= 0` pore. Magnitudes are
/// grey-level distances from the iso-level, for sub-pixel contours.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidField {
    pub width: usize,
    pub height: usize,
    pub values: Vec<f32>,
}

impl GreyImage {
    /// The solid field under `solid`. Integer images put the iso-level half a grey level
    /// below the first solid value, so no sample sits on it; float images that hit the
    /// threshold exactly are nudged to the solid side.
    pub fn solid_field(&self, solid: Solid) -> Result<SolidField, ReadError> {
        if let Some(k) = self.samples.iter().position(|v| !v.is_finite()) {
            return Err(ReadError::at(
                format!("pixel (column {}, row {})", k % self.width.max(1), k / self.width.max(1)),
                "the sample is not a finite number",
            ));
        }
        let values = match (self.kind, solid) {
            (SampleKind::F32, _) => {
                let (iso, sign) = self.float_rule(solid);
                self.samples
                    .iter()
                    .map(|&v| {
                        let f = sign * (v - iso);
                        let is_solid = if sign > 0.0 { v >= iso } else { v < iso };
                        if is_solid {
                            f.max(f32::MIN_POSITIVE)
                        } else {
                            f.min(0.0)
                        }
                    })
                    .collect()
            }
            (_, rule) => {
                let mid = if self.kind == SampleKind::U8 { 128.0 } else { 32768.0 };
                let (first_solid, sign) = match rule {
                    Solid::White => (mid, 1.0),
                    Solid::Black => (mid, -1.0),
                    Solid::Threshold(t) => (t.ceil() as f32, 1.0),
                };
                let iso = first_solid - 0.5;
                self.samples.iter().map(|&v| sign * (v - iso)).collect()
            }
        };
        Ok(SolidField { width: self.width, height: self.height, values })
    }

    /// Float images: (iso, sign); solid is `v >= iso` for sign +1, `v < iso` for -1.
    fn float_rule(&self, solid: Solid) -> (f32, f32) {
        let (lo, hi) = self.range();
        match solid {
            Solid::White => (0.5 * (lo + hi), 1.0),
            Solid::Black => (0.5 * (lo + hi), -1.0),
            Solid::Threshold(t) => (t as f32, 1.0),
        }
    }

    fn range(&self) -> (f32, f32) {
        self.samples.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)))
    }

    /// Why no pixel is solid, in words.
    pub fn describe_no_solid(&self, solid: Solid) -> String {
        let (lo, hi) = self.range();
        let bits = match self.kind {
            SampleKind::U8 => "8-bit",
            SampleKind::U16 => "16-bit",
            SampleKind::F32 => "float",
        };
        let rule = match (self.kind, solid) {
            (SampleKind::F32, s) => {
                let (iso, sign) = self.float_rule(s);
                if sign > 0.0 {
                    format!("v >= {iso}")
                } else {
                    format!("v < {iso}")
                }
            }
            (k, Solid::White) => format!("v >= {}", if k == SampleKind::U8 { 128 } else { 32768 }),
            (k, Solid::Black) => format!("v <= {}", if k == SampleKind::U8 { 127 } else { 32767 }),
            (_, Solid::Threshold(t)) => format!("v >= {t}"),
        };
        let what = match solid {
            Solid::White => "solid = \"white\"".to_string(),
            Solid::Black => "solid = \"black\"".to_string(),
            Solid::Threshold(t) => format!("threshold = {t}"),
        };
        format!(
            "no pixel is solid: {what} selects {rule}, but the {bits} {}x{} image has values from {lo} to {hi}",
            self.width, self.height
        )
    }
}

/// Decodes a PNG or TIFF into grey levels.
pub fn read(path: &Path) -> Result<GreyImage, ReadError> {
    let reader = ::image::ImageReader::open(path)
        .map_err(|e| ReadError::new(format!("cannot open the image: {e}")))?
        .with_guessed_format()
        .map_err(|e| ReadError::new(format!("cannot read the image: {e}")))?;
    let img = reader.decode().map_err(|e| ReadError::new(format!("cannot decode the image: {e}")))?;
    Ok(from_dynamic(img))
}

/// Decodes an in-memory PNG or TIFF (the format is guessed from the bytes).
pub fn decode(bytes: &[u8]) -> Result<GreyImage, ReadError> {
    decode_with_limits(bytes, ::image::Limits::default())
}

/// [`decode`] with the decoder's size and allocation limits set (the fuzz targets use
/// small ones).
pub fn decode_with_limits(bytes: &[u8], limits: ::image::Limits) -> Result<GreyImage, ReadError> {
    let mut reader = ::image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| ReadError::new(format!("cannot read the image: {e}")))?;
    reader.limits(limits);
    let img = reader.decode().map_err(|e| ReadError::new(format!("cannot decode the image: {e}")))?;
    Ok(from_dynamic(img))
}

/// PIL's "L" conversion: `(19595 R + 38470 G + 7471 B + 0x8000) >> 16`.
fn luma8(r: u8, g: u8, b: u8) -> f32 {
    ((19595 * r as u32 + 38470 * g as u32 + 7471 * b as u32 + 0x8000) >> 16) as f32
}

fn luma_f(r: f32, g: f32, b: f32) -> f32 {
    0.299 * r + 0.587 * g + 0.114 * b
}

fn from_dynamic(img: ::image::DynamicImage) -> GreyImage {
    use ::image::DynamicImage as D;
    let (width, height) = (img.width() as usize, img.height() as usize);
    let (samples, kind): (Vec<f32>, SampleKind) = match img {
        D::ImageLuma8(b) => (b.into_raw().into_iter().map(f32::from).collect(), SampleKind::U8),
        D::ImageLumaA8(b) => (b.pixels().map(|p| f32::from(p.0[0])).collect(), SampleKind::U8),
        D::ImageRgb8(b) => (b.pixels().map(|p| luma8(p.0[0], p.0[1], p.0[2])).collect(), SampleKind::U8),
        D::ImageRgba8(b) => (b.pixels().map(|p| luma8(p.0[0], p.0[1], p.0[2])).collect(), SampleKind::U8),
        D::ImageLuma16(b) => (b.into_raw().into_iter().map(f32::from).collect(), SampleKind::U16),
        D::ImageLumaA16(b) => (b.pixels().map(|p| f32::from(p.0[0])).collect(), SampleKind::U16),
        D::ImageRgb16(b) => {
            (b.pixels().map(|p| luma_f(p.0[0] as f32, p.0[1] as f32, p.0[2] as f32).round()).collect(), SampleKind::U16)
        }
        D::ImageRgba16(b) => {
            (b.pixels().map(|p| luma_f(p.0[0] as f32, p.0[1] as f32, p.0[2] as f32).round()).collect(), SampleKind::U16)
        }
        D::ImageRgb32F(b) => (b.pixels().map(|p| luma_f(p.0[0], p.0[1], p.0[2])).collect(), SampleKind::F32),
        D::ImageRgba32F(b) => (b.pixels().map(|p| luma_f(p.0[0], p.0[1], p.0[2])).collect(), SampleKind::F32),
        other => (other.to_luma32f().into_raw(), SampleKind::F32),
    };
    GreyImage { width, height, samples, kind }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(samples: Vec<f32>, kind: SampleKind) -> GreyImage {
        GreyImage { width: samples.len(), height: 1, samples, kind }
    }

    #[test]
    fn rules_match_the_checker() {
        let g = grey(vec![0.0, 127.0, 128.0, 255.0], SampleKind::U8);
        let sign = |s: Solid| g.solid_field(s).unwrap().values.iter().map(|&v| v > 0.0).collect::<Vec<_>>();
        assert_eq!(sign(Solid::White), [false, false, true, true]);
        assert_eq!(sign(Solid::Black), [true, true, false, false]);
        assert_eq!(sign(Solid::Threshold(127.0)), [false, true, true, true]);
        assert_eq!(sign(Solid::Threshold(127.2)), [false, false, true, true]);
        let f = grey(vec![0.0, 0.5, 1.0], SampleKind::F32);
        let fs = f.solid_field(Solid::Threshold(0.5)).unwrap().values;
        assert!(fs[0] <= 0.0 && fs[1] > 0.0 && fs[2] > 0.0);
        let fb = f.solid_field(Solid::Black).unwrap().values;
        assert!(fb[0] > 0.0 && fb[1] <= 0.0 && fb[2] <= 0.0);
    }

    #[test]
    fn png_round_trip_and_colour_luma() {
        let mut buf = Vec::new();
        let img = ::image::RgbImage::from_fn(3, 2, |x, y| ::image::Rgb([(x * 100) as u8, (y * 200) as u8, 7]));
        img.write_to(&mut std::io::Cursor::new(&mut buf), ::image::ImageFormat::Png).unwrap();
        let g = decode(&buf).unwrap();
        assert_eq!((g.width, g.height, g.kind), (3, 2, SampleKind::U8));
        assert_eq!(g.samples[4], luma8(100, 200, 7));
        assert!(decode(&buf[..buf.len() / 2]).is_err());
        assert!(decode(b"not an image").is_err());
    }

    #[test]
    fn nan_samples_are_refused() {
        let e = grey(vec![0.0, f32::NAN], SampleKind::F32).solid_field(Solid::White).unwrap_err();
        assert!(e.to_string().contains("column 1"), "{e}");
    }
}
