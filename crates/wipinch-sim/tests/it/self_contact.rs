//! The strip's contact with itself (`strip.self_contact`), checked from the run file alone:
//! the distance between its layers, the self-contact forces (internal: they sum to zero) and
//! the energy books they enter.

use crate::contact::least_self_distance_m;
use wipinch_mech::units::Cm;
use wipinch_sim::energy::energy_budget;
use wipinch_sim::{Scenario, SimParams, StepError, run};

/// The default trial with 4.5 cm of the 6 cm wiped: the wrinkle's legs are pushed into each
/// other (at 4.3 cm and more they cross without self-contact).
fn long_wipe(self_contact: bool) -> Scenario {
    let mut sc = Scenario::default();
    sc.fingers.travel = Cm(4.5);
    sc.strip.self_contact = self_contact;
    sc
}

/// The least distance between the layers of a run, recomputed from its steps: between
/// segments more than π t apart along the strip \[m\].
fn least_distance_m(r: &wipinch_sim::RunFile) -> f64 {
    let t = r.scenario.thickness().m();
    r.steps()
        .map(|s| {
            let ds = r.scenario.strip.length.m() / (s.nodes_m.len() - 1) as f64;
            least_self_distance_m(&s.nodes_m, std::f64::consts::PI * t, ds)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_wipe_that_pushes_the_legs_together_keeps_them_a_thickness_apart() {
    let params = SimParams::default();
    match run(&long_wipe(false), &params) {
        Err(wipinch_sim::Error::StepFailed { reason: StepError::SelfCrossed, .. }) => {}
        other => panic!("without self-contact the legs cross: {:?}", other.map(|r| r.outcome)),
    }
    let r = run(&long_wipe(true), &params).unwrap();
    let t = r.scenario.thickness().m();
    let mut touching = 0;
    for s in r.steps() {
        if s.self_forces_n.is_empty() {
            continue;
        }
        touching += 1;
        // Internal forces: they sum to zero, and the layers push (the normal force is ≥ 0).
        let sum = s.self_forces_n.iter().fold([0.0, 0.0], |a, f| [a[0] + f[0], a[1] + f[1]]);
        let scale = s.self_forces_n.iter().map(|f| f[0].hypot(f[1])).fold(0.0, f64::max);
        assert!(sum[0].hypot(sum[1]) <= 1e-9 * scale + 1e-15, "at {} s: {sum:?}", s.t_s);
    }
    assert!(touching > 10, "the legs touched in {touching} steps");
    let least = least_distance_m(&r);
    assert!(least >= t - 1e-9, "layers a thickness apart to 1 nm: least {least:e} m, t {t:e} m");
    let res = r.outcome.max_contact_residual;
    assert!(res.pull_n <= 1e-9 && res.self_overlap_m <= 1e-9, "{res:?}");
    let b = energy_budget(&r).unwrap();
    assert!(b.imbalance_j.abs() <= 1e-6 * b.scale_j, "energy balance: {b:?}");
    // Frictionless contact creates no energy: it can only dissipate where a step closes a gap.
    assert!(b.self_contact_work_j <= 1e-9 * b.scale_j, "self-contact work ≤ 0: {b:?}");
}

#[test]
fn a_limp_strip_that_folds_in_the_wipe_keeps_its_layers_apart() {
    // K′ × 0.01: the wiped cloth folds over onto itself between the pads.
    let mut sc = Scenario::default();
    sc.fabric.fabric.bending_rigidity.0 *= 0.01;
    sc.strip.self_contact = false;
    let params = SimParams::default();
    match run(&sc, &params) {
        Err(wipinch_sim::Error::StepFailed { reason: StepError::SelfCrossed, .. }) => {}
        other => {
            panic!("without self-contact the strip crosses itself: {:?}", other.map(|r| r.outcome))
        }
    }
    sc.strip.self_contact = true;
    let r = run(&sc, &params).unwrap();
    let t = r.scenario.thickness().m();
    let least = least_distance_m(&r);
    assert!(least >= t - 1e-9, "layers a thickness apart to 1 nm: least {least:e} m, t {t:e} m");
    assert!(r.steps().filter(|s| !s.self_forces_n.is_empty()).count() > 10, "the layers touched");
    let res = r.outcome.max_contact_residual;
    assert!(res.pull_n <= 1e-9 && res.self_overlap_m <= 1e-9, "{res:?}");
}
