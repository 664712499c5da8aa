//! The scenario parser on arbitrary text: it must answer Ok or a ScenarioError, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        // A base folder that does not exist: file keys are checked, nothing is read.
        let _ = grainpack_io::parse_scenario(text, None, Path::new("/nonexistent-grainpack-fuzz"), &[]);
    }
});
