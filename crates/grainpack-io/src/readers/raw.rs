//! Headerless `.raw` images: one slice, row-major, first row at the top, little-endian
//! `u8`, `u16` or `f32` samples; the scenario gives width, height and dtype.

use super::image::{GreyImage, SampleKind};
use super::ReadError;
use crate::scenario::{RawDtype, RawLayout};
use std::path::Path;

/// Reads a `.raw` file with the given layout.
pub fn read(path: &Path, layout: &RawLayout) -> Result<GreyImage, ReadError> {
    let bytes = std::fs::read(path).map_err(|e| ReadError::new(format!("cannot read the file: {e}")))?;
    decode(&bytes, layout)
}

/// Decodes raw bytes with the given layout; the length must match exactly.
pub fn decode(bytes: &[u8], layout: &RawLayout) -> Result<GreyImage, ReadError> {
    let (w, h) = (layout.width as usize, layout.height as usize);
    let size = layout.dtype.size();
    let expected = (w as u128) * (h as u128) * size as u128;
    if bytes.len() as u128 != expected {
        return Err(ReadError::new(format!(
            "the file has {} bytes, but width {w} x height {h} x {size} bytes ({}) = {expected}",
            bytes.len(),
            layout.dtype.name()
        )));
    }
    let (samples, kind) = match layout.dtype {
        RawDtype::U8 => (bytes.iter().map(|&b| f32::from(b)).collect(), SampleKind::U8),
        RawDtype::U16 => {
            (bytes.chunks_exact(2).map(|c| f32::from(u16::from_le_bytes([c[0], c[1]]))).collect(), SampleKind::U16)
        }
        RawDtype::F32 => {
            (bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect(), SampleKind::F32)
        }
    };
    Ok(GreyImage { width: w, height: h, samples, kind })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn little_endian_samples() {
        let l = |dtype| RawLayout { width: 2, height: 1, dtype };
        assert_eq!(decode(&[1, 2], &l(RawDtype::U8)).unwrap().samples, [1.0, 2.0]);
        assert_eq!(decode(&[1, 1, 0, 2], &l(RawDtype::U16)).unwrap().samples, [257.0, 512.0]);
        let mut b = 1.5f32.to_le_bytes().to_vec();
        b.extend((-2.0f32).to_le_bytes());
        assert_eq!(decode(&b, &l(RawDtype::F32)).unwrap().samples, [1.5, -2.0]);
        let e = decode(&[1, 2, 3], &l(RawDtype::U16)).unwrap_err();
        assert!(e.message.contains("3 bytes") && e.message.contains("= 4"), "{e}");
    }
}
