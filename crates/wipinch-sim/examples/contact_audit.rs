//! Audits Coulomb's law and the contact conditions in every accepted step of a grid of trials,
//! recomputed from the run file's step records alone (positions, pad poses, per-node contact
//! states and forces) — not from the solver's internals. Prints one line per trial that breaks
//! them: `cargo run --release -p wipinch-sim --example contact_audit [--segment-mm 2]`.
//!
//! The grid is the contact issue's: the handkerchief at 10/15/20 cm × travel 3/2/1 cm × μ2
//! 0.5/1.07/1.6, and the other catalogue fabrics at 15 cm, travel 2 cm.

use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::{ContactState, RunFile, Scenario, SimParams, StepState, run};

/// Relative and absolute slack of every check: what the solver's force tolerance (1e-9 N) and
/// round-off allow.
const REL: f64 = 1e-6;
const ABS_N: f64 = 1e-9;

/// The worst violation found in a run, per kind.
#[derive(Debug, Default)]
struct Violations {
    /// Steps with any violation.
    steps: usize,
    /// Largest (|f_t| − μ_s N) / (REL μ_s N + ABS_N) of an interface (> 1 violates the cone).
    cone: f64,
    /// Largest | |f_t| − μ_k N | / (REL μ_k N + ABS_N) of a sliding interface.
    slip: f64,
    /// Largest pulling normal force of the floor or a pad \[N\].
    pull_n: f64,
    /// Deepest penetration of a node below the floor or above a pad face it touches \[m\].
    penetration_m: f64,
}

fn check(run: &RunFile) -> Violations {
    let sc = &run.scenario;
    let (mu2_s, mu2_k) = (sc.fabric.mu2_floor.0, sc.mu2_kinetic().0);
    let (mu1_s, mu1_k) = (sc.fabric.mu1_pad.0, sc.mu1_kinetic().0);
    let half_t = 0.5 * sc.thickness().m();
    let mut v = Violations::default();
    let mut prev: Option<&StepState> = None;
    for s in run.steps() {
        let mut bad = false;
        // A pad that did not move sideways over the step moves with the floor.
        let pad_still: Vec<bool> = (0..s.pads.len())
            .map(|p| prev.is_none_or(|q| q.pads[p].center_m[0] == s.pads[p].center_m[0]))
            .collect();
        let pad_of = |k: usize| -> Option<usize> {
            // The pad over node k: the one whose face spans its x.
            let x = s.nodes_m[k][0];
            let half_pad = 0.5 * sc.fingers.pad_length.m();
            (0..s.pads.len()).find(|&p| (x - s.pads[p].center_m[0]).abs() <= half_pad + 1e-12)
        };
        for (k, state) in s.contacts.iter().enumerate() {
            let [nf, tf] = s.floor_forces_n[k];
            let [np, tp] = s.pad_forces_n[k];
            let z = s.nodes_m[k][1];
            let ratio = |value: f64, bound: f64| value / (REL * bound + ABS_N);
            let pull = (-nf).max(-np).max(0.0);
            let mut penetration = (half_t - z).max(0.0);
            if *state != ContactState::Free
                && np != 0.0
                && let Some(p) = pad_of(k)
            {
                let face = s.pads[p].center_m[1];
                penetration = penetration.max(z + half_t - face);
            }
            // Which interfaces stick: the one the state names, and the other if it moves with it.
            let still = pad_of(k).is_some_and(|p| pad_still[p]);
            let (floor_sticks, pad_sticks) = match state {
                ContactState::Free => (false, false),
                ContactState::FloorStick => (true, np != 0.0 && still),
                ContactState::FloorSlip => (false, false),
                ContactState::PadStick => (nf != 0.0 && still, true),
                ContactState::PadSlip => (false, false),
            };
            let on_floor = *state != ContactState::Free && (nf != 0.0 || floor_sticks);
            let under_pad =
                matches!(state, ContactState::PadStick | ContactState::PadSlip) || np != 0.0;
            let mut cone: f64 = 0.0;
            let mut slip: f64 = 0.0;
            for (present, sticks, n, t, mu_s, mu_k) in [
                (on_floor, floor_sticks, nf, tf, mu2_s, mu2_k),
                (under_pad, pad_sticks, np, tp, mu1_s, mu1_k),
            ] {
                if !present {
                    continue;
                }
                let n = n.max(0.0);
                cone = cone.max(ratio(t.abs() - mu_s * n, mu_s * n));
                if !sticks {
                    slip = slip.max(ratio((t.abs() - mu_k * n).abs(), mu_k * n));
                }
            }
            if cone > 1.0 || slip > 1.0 || pull > ABS_N || penetration > 1e-9 {
                bad = true;
            }
            v.cone = v.cone.max(cone);
            v.slip = v.slip.max(slip);
            v.pull_n = v.pull_n.max(pull);
            v.penetration_m = v.penetration_m.max(penetration);
        }
        v.steps += usize::from(bad);
        prev = Some(s);
    }
    v
}

fn scenario(
    fabric: &str,
    strip_cm: f64,
    travel_cm: f64,
    mu2: Option<f64>,
    seg_mm: f64,
) -> Scenario {
    let mut sc = Scenario {
        fabric: Catalogue::embedded().get(fabric).unwrap().clone(),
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
    let (mut bad_cases, mut bad_steps, mut steps) = (0, 0, 0);
    for sc in &cases {
        let r = run(sc, &params).expect("trial runs");
        let v = check(&r);
        steps += r.outcome.steps;
        bad_steps += v.steps;
        if v.steps > 0 {
            bad_cases += 1;
            println!(
                "{} {} cm, travel {} cm, μ2 {}: {} of {} steps break a condition; worst cone {:.3e}, \
                 slip {:.3e} (1 = the tolerance), pull {:.3e} N, penetration {:.3e} m",
                sc.fabric.fabric.name,
                sc.strip.length.0,
                sc.fingers.travel.0,
                sc.fabric.mu2_floor.0,
                v.steps,
                r.outcome.steps,
                v.cone,
                v.slip,
                v.pull_n,
                v.penetration_m
            );
        }
    }
    println!(
        "{bad_cases} of {} trials, {bad_steps} of {steps} accepted steps break Coulomb's law or let a \
         surface pull or be penetrated (tolerance {REL:e} relative + {ABS_N:e} N; {seg_mm} mm segments)",
        cases.len()
    );
}
