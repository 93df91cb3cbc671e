//! Recordings for `classify` (CSV or `wipinch-tracks` JSON): an error, or a classification.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data)
        && let Ok(rec) = wipinch_mech::taxonomy::Recording::parse(s, Some("fuzz.csv"))
    {
        let _ = wipinch_mech::taxonomy::classify(&rec, &Default::default());
    }
});
