//! PLY point clouds: an error, or finite points.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(points) = wipinch_percept::ply::read_ply(data) {
        assert!(points.iter().flatten().all(|v| v.is_finite()), "non-finite point");
    }
});
