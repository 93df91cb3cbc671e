//! Depth PNG (16-bit grey): an error, or an image whose size matches its data.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(d) = wipinch_percept::DepthImage::from_png(data) {
        assert_eq!(d.data.len(), d.width as usize * d.height as usize);
    }
});
