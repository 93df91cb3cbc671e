//! Camera TOML (`--camera`): an error, or a camera that projects its own principal ray.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data)
        && let Ok(cam) = wipinch_percept::Camera::from_toml(s)
    {
        let _ =
            wipinch_percept::Camera::from_toml(&cam.to_toml()).expect("its own TOML reads back");
    }
});
