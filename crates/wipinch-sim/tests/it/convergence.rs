//! The convergence check: its refined runs are the trial at half the segment length and at half
//! the step limits, recomputed here from scenarios built by hand.

use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::convergence::{Refinement, check_convergence};
use wipinch_sim::{Scenario, SimParams, run_outcome};

/// The default trial on a 10 cm strip at 2 mm stands by a wide margin (μ2 = 1.07 against a
/// threshold near 0.9): every run stands, and each refined run's verdict is that of the same
/// trial set up by hand.
#[test]
fn a_clear_verdict_holds_and_each_run_is_the_trial_it_names() {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(10.0);
    sc.strip.segment_length = Mm(2.0);
    let params = SimParams::default();
    let given = run_outcome(&sc, &params).unwrap();
    let check = check_convergence(&sc, &params, &given);
    assert!(check.converged, "{check:?}");
    let kinds: Vec<Refinement> = check.runs.iter().map(|r| r.refinement).collect();
    assert_eq!(kinds, [Refinement::AsGiven, Refinement::HalfSegments, Refinement::HalfSteps]);

    let mut fine = sc.clone();
    fine.strip.segment_length = Mm(1.0);
    let short = SimParams { max_step_s: 0.05, release_lift_per_step: Mm(0.1), ..params.clone() };
    for (run, (scenario, p)) in
        check.runs.iter().zip([(&sc, &params), (&fine, &params), (&sc, &short)])
    {
        let o = run_outcome(scenario, p).unwrap();
        let v = run.verdict.expect("every run ran");
        assert_eq!(
            (v.formed, v.stands, v.peak_height_after),
            (o.formed, o.stands, o.peak_height_after)
        );
        assert!(v.stands && run.error.is_none());
        assert_eq!(
            (run.segment_length, run.max_step.0),
            (scenario.strip.segment_length, p.max_step_s)
        );
    }
}

/// A short wipe on a 10 cm strip near its μ2 threshold: at 1 mm it stands, at 0.5 mm it
/// collapses (the README's convergence table: thresholds 1.270–1.283 and 1.296–1.309), and the
/// check says so.
#[test]
fn a_marginal_verdict_that_moves_with_the_segments_is_not_converged() {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(10.0);
    sc.fingers.travel = Cm(1.0);
    sc.fabric.mu2_floor = Mu(1.29);
    let params = SimParams::default();
    let given = run_outcome(&sc, &params).unwrap();
    let check = check_convergence(&sc, &params, &given);
    let stands: Vec<bool> = check.runs.iter().map(|r| r.verdict.unwrap().stands).collect();
    assert_eq!(stands, [true, false, true], "{check:?}");
    assert!(!check.converged);
}
