//! The contact residual a run reports (how far its contact forces are from Coulomb's law and
//! from pushing-only surfaces) against a recomputation from the run file's step records alone:
//! per-node contact states and forces, and the pads' motion between steps.

use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::{ContactResidual, ContactState, RunFile, Scenario, SimParams, run};

/// Recomputes every step's residual from the records: an interface sticks where the node's
/// state names it, or the other surface when both move together (the pad did not move
/// sideways over the step); every other interface in contact slides.
fn recompute(run: &RunFile) -> Vec<ContactResidual> {
    let sc = &run.scenario;
    let (mu2_s, mu2_k) = (sc.fabric.mu2_floor.0, sc.mu2_kinetic().0);
    let (mu1_s, mu1_k) = (sc.fabric.mu1_pad.0, sc.mu1_kinetic().0);
    let half_pad = 0.5 * sc.fingers.pad_length.m();
    let steps: Vec<_> = run.steps().collect();
    let mut out = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        let moved = |p: usize| i > 0 && steps[i - 1].pads[p].center_m[0] != s.pads[p].center_m[0];
        let mut r = ContactResidual::default();
        for (k, state) in s.contacts.iter().enumerate() {
            let x = s.nodes_m[k][0];
            let pad =
                (0..s.pads.len()).find(|&p| (x - s.pads[p].center_m[0]).abs() <= half_pad + 1e-12);
            let together = pad.is_some_and(|p| !moved(p));
            let under_pad = matches!(state, ContactState::PadStick | ContactState::PadSlip)
                || s.pad_forces_n[k] != [0.0, 0.0];
            let on_floor = *state != ContactState::Free
                && (matches!(state, ContactState::FloorStick | ContactState::FloorSlip)
                    || s.floor_forces_n[k] != [0.0, 0.0]);
            let (floor_sticks, pad_sticks) = match state {
                ContactState::FloorStick => (true, under_pad && together),
                ContactState::PadStick => (on_floor && together, true),
                _ => (false, false),
            };
            for (present, sticks, [n, t], mu_s, mu_k) in [
                (on_floor, floor_sticks, s.floor_forces_n[k], mu2_s, mu2_k),
                (under_pad, pad_sticks, s.pad_forces_n[k], mu1_s, mu1_k),
            ] {
                if !present {
                    continue;
                }
                r.pull_n = r.pull_n.max(-n);
                let n = n.max(0.0);
                let mut excess = (t.abs() - mu_s * n).max(0.0);
                if !sticks {
                    excess = excess.max((t.abs() - mu_k * n).abs());
                }
                r.coulomb_n = r.coulomb_n.max(excess);
                if n > 0.0 {
                    r.coulomb_rel = r.coulomb_rel.max(excess / (mu_s * n));
                }
            }
        }
        out.push(r);
    }
    out
}

fn scenario(fabric: &str, strip_cm: f64, travel_cm: f64, mu2: Option<f64>) -> Scenario {
    let mut sc = Scenario {
        fabric: Catalogue::embedded().get(fabric).unwrap().clone(),
        ..Scenario::default()
    };
    if let Some(mu2) = mu2 {
        sc.fabric.mu2_floor = Mu(mu2);
    }
    sc.strip.length = Cm(strip_cm);
    sc.strip.segment_length = Mm(2.0);
    sc.fingers.travel = Cm(travel_cm);
    sc
}

/// The residual every step reports is the one its recorded forces have, and the outcome's is the
/// largest of them — so a user (and the contact issue's tests) can read from a run file whether
/// the physics held.
#[test]
fn reported_contact_residuals_match_a_recomputation_from_the_run_file() {
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    for sc in [
        scenario("handkerchief", 10.0, 3.0, None),
        scenario("handkerchief", 15.0, 2.0, Some(0.5)),
        scenario("polyester", 20.0, 1.0, None),
    ] {
        let r = run(&sc, &params).unwrap();
        let recomputed = recompute(&r);
        let mut largest = ContactResidual::default();
        for (s, want) in r.steps().zip(&recomputed) {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-18;
            let got = s.residual;
            assert!(
                close(got.coulomb_n, want.coulomb_n)
                    && close(got.coulomb_rel, want.coulomb_rel)
                    && close(got.pull_n, want.pull_n),
                "{} at t = {} s: reported {got:?}, recomputed {want:?}",
                sc.fabric.fabric.name,
                s.t_s
            );
            largest = largest.max(got);
        }
        assert_eq!(r.outcome.max_contact_residual, largest);
    }
}
