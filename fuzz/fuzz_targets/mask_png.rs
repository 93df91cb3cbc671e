//! Mask and grey-image PNGs: an error, or an image whose size matches its data.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = wipinch_percept::Mask::from_png(data) {
        assert_eq!(m.data.len(), m.width as usize * m.height as usize);
    }
    if let Ok(g) = wipinch_percept::GreyImage::from_png("image PNG", data) {
        assert_eq!(g.data.len(), g.width as usize * g.height as usize);
    }
});
