//! Fabric catalogue TOML (`--fabric-file`): an error, or fabrics that validate.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data)
        && let Ok(c) = wipinch_mech::Catalogue::from_toml(s, Some("fuzz.toml"))
    {
        for f in c.specimens() {
            f.validate().expect("a parsed fabric validates");
        }
    }
});
