//! Headerless raw images: the first 4 bytes choose width, height, dtype and threshold, the
//! rest are samples. Decoding must refuse wrong sizes; every contour must validate.
#![no_main]
use grainpack_io::readers::{contour, raw};
use grainpack_io::scenario::{RawDtype, RawLayout, Solid};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let [a, b, c, d, rest @ ..] = data else { return };
    let dtype = [RawDtype::U8, RawDtype::U16, RawDtype::F32][(*c % 3) as usize];
    let layout = RawLayout { width: 1 + u32::from(*a % 64), height: 1 + u32::from(*b % 64), dtype };
    let need = layout.width as usize * layout.height as usize * dtype.size();
    // Usually cut to the exact size so the contour code runs; sometimes keep the length.
    let bytes = if *c >= 128 || rest.len() < need { rest } else { &rest[..need] };
    let Ok(grey) = raw::decode(bytes, &layout) else { return };
    let solid = match d % 3 {
        0 => Solid::White,
        1 => Solid::Black,
        _ => Solid::Threshold(f64::from(*d)),
    };
    let Ok(field) = grey.solid_field(solid) else { return };
    if !field.values.iter().any(|&v| v > 0.0) {
        return;
    }
    let mut o = contour::trace(&field, 0.5);
    o.normalize();
    if let Err(e) = o.validate() {
        panic!("contour of a {}x{} {:?} image does not validate: {e}", layout.width, layout.height, dtype);
    }
});
