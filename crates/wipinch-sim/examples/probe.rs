//! Times one default-scenario trial per segment length given on the command line (mm) and
//! prints its step and Newton counts: `cargo run --release -p wipinch-sim --example probe 1 2`.

use std::time::Instant;
use wipinch_sim::{Scenario, SimParams, run_outcome};

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    for mm in if args.is_empty() { vec![1.0, 2.0] } else { args } {
        let mut scenario = Scenario::default();
        scenario.strip.segment_length_mm = mm;
        let start = Instant::now();
        let o = run_outcome(&scenario, &SimParams::default()).expect("trial runs");
        let ms = start.elapsed().as_secs_f64() * 1e3;
        println!(
            "{mm} mm: {ms:.1} ms, {} steps, {} rejected, {} Newton ({:.2}/step), formed {} stands {}, \
             peak {:.3} -> {:.3} mm, gap {:.2e}, strain {:.2e}",
            o.steps,
            o.rejected_steps,
            o.newton_iterations,
            o.newton_iterations as f64 / o.steps as f64,
            o.formed,
            o.stands,
            o.peak_height_before_mm,
            o.peak_height_after_mm,
            o.min_gap_m,
            o.max_strain
        );
    }
}
