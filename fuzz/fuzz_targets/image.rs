//! PNG/TIFF decoding (small size limits), the three solid rules and the contours: every
//! contour of a decodable image must validate (a failure is a contouring bug).
#![no_main]
use grainpack_io::readers::{contour, image};
use grainpack_io::scenario::Solid;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut limits = ::image::Limits::default();
    limits.max_image_width = Some(256);
    limits.max_image_height = Some(256);
    limits.max_alloc = Some(16 << 20);
    let Ok(grey) = image::decode_with_limits(data, limits) else { return };
    for solid in [Solid::White, Solid::Black, Solid::Threshold(100.0)] {
        let Ok(field) = grey.solid_field(solid) else { continue };
        if !field.values.iter().any(|&v| v > 0.0) {
            continue;
        }
        let mut o = contour::trace(&field, 1.0);
        o.normalize();
        if let Err(e) = o.validate() {
            panic!("contour of a {}x{} image does not validate: {e}", grey.width, grey.height);
        }
    }
});
