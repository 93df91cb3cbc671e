//! `full_trial/<segment length>`: one default-scenario trial (the paper's handkerchief) without
//! stored frames, at 1 mm and 2 mm segments; `full_trial/hysteretic-<segment length>`: the same
//! trial on the model of `wipinch experiments` and the planner (kinetic friction through its
//! Stribeck law and bending hysteresis at their fitted values, its stand criterion), as
//! [`ExperimentsSpec::apply_model`] sets it.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wipinch_mech::units::Mm;
use wipinch_sim::experiments::{ExperimentsSpec, Model};
use wipinch_sim::{Scenario, SimParams, run_outcome};

fn full_trial(c: &mut Criterion) {
    let mut group = c.benchmark_group("full_trial");
    group.sample_size(10);
    let model = ExperimentsSpec::for_model(Model::Hysteretic);
    for (name, hysteretic) in [("", false), ("hysteretic-", true)] {
        for mm in [1.0, 2.0] {
            let mut scenario = Scenario::default();
            scenario.strip.segment_length = Mm(mm);
            if hysteretic {
                model.apply_model(&mut scenario);
            }
            let params = SimParams::default();
            group.bench_function(format!("{name}{mm}mm"), |b| {
                b.iter(|| run_outcome(black_box(&scenario), &params).expect("default trial runs"))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, full_trial);
criterion_main!(benches);
