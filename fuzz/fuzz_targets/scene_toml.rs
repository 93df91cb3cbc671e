//! Scene TOML (`scene --config`): an error, or a scene within its documented bounds.
#![no_main]
use libfuzzer_sys::fuzz_target;
use wipinch_percept::synth;

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data)
        && let Ok(scene) = synth::Scene::from_toml(s)
    {
        assert!(scene.holes.len() <= synth::MAX_HOLES);
        assert!(scene.missing_blobs <= synth::MAX_MISSING_BLOBS);
        let _ = scene.camera();
    }
});
