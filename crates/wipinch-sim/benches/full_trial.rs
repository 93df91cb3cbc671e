//! `full_trial/<segment length>`: one default-scenario trial (the paper's handkerchief) without
//! stored frames, at 1 mm and 2 mm segments.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wipinch_mech::units::Mm;
use wipinch_sim::{Scenario, SimParams, run_outcome};

fn full_trial(c: &mut Criterion) {
    let mut group = c.benchmark_group("full_trial");
    group.sample_size(10);
    for mm in [1.0, 2.0] {
        let mut scenario = Scenario::default();
        scenario.strip.segment_length = Mm(mm);
        let params = SimParams::default();
        group.bench_function(format!("{mm}mm"), |b| {
            b.iter(|| run_outcome(black_box(&scenario), &params).expect("default trial runs"))
        });
    }
    group.finish();
}

criterion_group!(benches, full_trial);
criterion_main!(benches);
