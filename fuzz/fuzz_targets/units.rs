//! Unit strings (`--pinch-length 6cm`, …): a parse error or a value within its range.
#![no_main]
use libfuzzer_sys::fuzz_target;
use wipinch_mech::units::{Cm, Gf, GfCm2PerCm, GfPerCm2, Grams, Mm, Quantity, parse_positive};

fn check<Q: Quantity + Copy>(s: &str, value: impl Fn(Q) -> f64) {
    if let Ok(q) = parse_positive::<Q>(s) {
        let v = value(q);
        let (lo, hi) = Q::RANGE;
        assert!(v.is_finite() && v >= lo && v <= hi, "{s:?} gave {v}");
    }
}

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data) {
        check::<Cm>(s, |q| q.0);
        check::<Mm>(s, |q| q.0);
        check::<Gf>(s, |q| q.0);
        check::<Grams>(s, |q| q.0);
        check::<GfPerCm2>(s, |q| q.0);
        check::<GfCm2PerCm>(s, |q| q.0);
    }
});
