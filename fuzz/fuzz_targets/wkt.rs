//! The wkt reader on arbitrary text, then normalize and validate: errors, never panics.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(mut outline) = grainpack_io::readers::wkt::parse(text) {
            outline.normalize();
            let _ = outline.validate();
            let _ = outline.area();
        }
    }
});
