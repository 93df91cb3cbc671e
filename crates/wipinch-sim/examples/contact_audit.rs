//! Audits Coulomb's law and the normal contact conditions over a grid of trials from their
//! reported contact residuals (each step's `residual`, which `tests/it/contact.rs` checks
//! against a recomputation from the run file alone). Prints one line per trial that breaks them:
//! `cargo run --release -p wipinch-sim --example contact_audit [--segment-mm 2]`.
//!
//! The grid is the contact issue's: the handkerchief at 10/15/20 cm × travel 3/2/1 cm × μ2
//! 0.5/1.07/1.6, and the other catalogue fabrics at 15 cm, travel 2 cm.

use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::{Scenario, SimParams, run};

/// Relative and absolute slack: what the solver's force tolerance (1e-9 N) and round-off allow.
const REL: f64 = 1e-6;
const ABS_N: f64 = 1e-9;

fn scenario(
    fabric: &str,
    strip_cm: f64,
    travel_cm: f64,
    mu2: Option<f64>,
    seg_mm: f64,
) -> Scenario {
    let mut sc = Scenario {
        fabric: Catalogue::embedded().get(fabric).expect("catalogue fabric").clone(),
        ..Scenario::default()
    };
    if let Some(mu2) = mu2 {
        sc.fabric.mu2_floor = Mu(mu2);
    }
    sc.strip.length = Cm(strip_cm);
    sc.strip.segment_length = Mm(seg_mm);
    sc.fingers.travel = Cm(travel_cm);
    sc
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut seg_mm = 2.0;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--segment-mm" => {
                seg_mm =
                    args.next().and_then(|v| v.parse().ok()).expect("--segment-mm needs a number")
            }
            other => panic!("unknown argument {other} (allowed: --segment-mm MM)"),
        }
    }
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    let mut cases = Vec::new();
    for strip in [10.0, 15.0, 20.0] {
        for travel in [3.0, 2.0, 1.0] {
            for mu2 in [0.5, 1.07, 1.6] {
                cases.push(scenario("handkerchief", strip, travel, Some(mu2), seg_mm));
            }
        }
    }
    for fabric in ["cotton-a", "cotton-b", "polyester", "kes-cotton"] {
        cases.push(scenario(fabric, 15.0, 2.0, None, seg_mm));
    }
    let (mut bad_cases, mut bad_steps, mut steps, mut deep, mut overlapping) = (0, 0, 0, 0, 0);
    for sc in &cases {
        let r = run(sc, &params).expect("trial runs");
        // A step breaks the conditions when its Coulomb residual exceeds REL of the capacity
        // plus ABS_N, or a surface pulls by more than ABS_N.
        let bad = r
            .steps()
            .filter(|s| {
                let res = s.residual;
                res.coulomb_rel > REL && res.coulomb_n > ABS_N || res.pull_n > ABS_N
            })
            .count();
        steps += r.outcome.steps;
        bad_steps += bad;
        // Penetration (a step ending with a node inside is retried, so none is expected) and
        // self-overlap (no self-contact in the model) are counted apart.
        deep += r.steps().filter(|s| s.residual.penetration_m > ABS_N).count();
        overlapping += r.steps().filter(|s| s.residual.self_overlap_m > 0.0).count();
        if bad > 0 {
            bad_cases += 1;
            let m = r.outcome.max_contact_residual;
            println!(
                "{} {} cm, travel {} cm, μ2 {}: {bad} of {} steps break a condition; worst \
                 Coulomb {:.2e} N ({:.2e} of μ·N), pull {:.2e} N, penetration {:.2e} m",
                sc.fabric.fabric.name,
                sc.strip.length.0,
                sc.fingers.travel.0,
                sc.fabric.mu2_floor.0,
                r.outcome.steps,
                m.coulomb_n,
                m.coulomb_rel,
                m.pull_n,
                m.penetration_m
            );
        }
    }
    println!(
        "{bad_cases} of {} trials, {bad_steps} of {steps} accepted steps break Coulomb's law or let a \
         surface pull (tolerance {REL:e} relative + {ABS_N:e} N; {seg_mm} mm segments); \
         {deep} steps end with a node deeper than {ABS_N:e} m in the floor or a pad, \
         {overlapping} with the strip overlapping itself",
        cases.len()
    );
}
