//! Scenario TOML: an error, or a scenario whose work bound is checked without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data)
        && let Ok(sc) = wipinch_sim::Scenario::from_toml(s)
        && sc.validate().is_ok()
    {
        let _ = wipinch_sim::check_work_bound(&sc, &wipinch_sim::SimParams::default());
    }
});
