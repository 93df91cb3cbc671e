//! A sweep file's lines (`sweep --resume`, `sweep report`, `view`): the specification and
//! trial records as JSON: an error, or records whose table builds.
#![no_main]
use libfuzzer_sys::fuzz_target;
use wipinch_sim::sweep::{SweepSpec, TrialRecord, table};

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else { return };
    let mut lines = s.lines();
    let Some(Ok(spec)) = lines.next().map(serde_json::from_str::<SweepSpec>) else { return };
    if spec.total_trials() > 100_000 {
        return;
    }
    let records: Vec<TrialRecord> = lines.filter_map(|l| serde_json::from_str(l).ok()).collect();
    let _ = table(&spec, &records);
});
