//! The convergence check: its refined runs are the trial at half the segment length and at half
//! the step limits, recomputed here from scenarios built by hand.

use wipinch_mech::units::{Cm, Mm, MmPerS, Mu, PerCm};
use wipinch_sim::convergence::{ConvergenceCheck, Refinement, check_convergence, refined};
use wipinch_sim::experiments::{ExperimentsSpec, FEET_HOLD_SLIP_MM, Model};
use wipinch_sim::{Outcome, Scenario, SimParams, run_outcome};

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
/// collapses (docs/studies/2026-12-18-elastic-threshold-convergence.md: thresholds 1.270–1.283 and 1.296–1.309), and the
/// check says so.
#[test]
fn a_marginal_verdict_that_moves_with_the_segments_is_not_converged() {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(10.0);
    sc.fingers.travel = Cm(1.0);
    sc.fabric.mu2_floor = Mu(1.29);
    let (_, check) = checked(&sc);
    assert_eq!(stands(&check), [true, false, true], "{check:?}");
    assert!(!check.converged);
}

/// The hysteretic model as first calibrated (μk/μs = 0.74, 2HB/B = 0.75 /cm, κ_y = 0.1 /cm) on
/// a 15 cm strip with l = 3 cm at μ2 = 0.99, once with a sharp drop from μs to μk and once
/// through a Stribeck law (v_s = 1 mm/s). The sharp drop stands at 1 mm and collapses with half the
/// segments and with half the steps (its thresholds, bisected with the probe: 0.951–0.964 at
/// 1 mm, 1.017–1.030 at 0.5 mm): a node that slips by any amount in one step gets the whole
/// drop in the next. Through the Stribeck law every run stands (its threshold is 0.778–0.791
/// at all three) with its ends still, so the verdict converges.
#[test]
fn a_sharp_drop_to_kinetic_friction_does_not_converge_and_a_stribeck_law_does() {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(15.0);
    sc.fabric.mu2_floor = Mu(0.99);
    sc.friction.kinetic_over_static = Some(0.74);
    sc.bending.hysteresis_ratio = Some(PerCm(0.75));
    sc.bending.yield_curvature = PerCm(0.1);
    let (_, check) = checked(&sc);
    assert_eq!(stands(&check), [true, false, false], "{check:?}");
    assert!(!check.converged);

    sc.friction.stribeck_velocity = Some(MmPerS(1.0));
    let (given, check) = checked(&sc);
    assert!(check.converged && stands(&check).iter().all(|&s| s), "{check:?}");
    assert!(given.slip_left.0.max(given.slip_right.0) < 0.05, "{given:?}");
}

/// The second calibration's model (μk/μs = 0.72, 2HB/B = 1.25 /cm, κ_y = 0.1 /cm, v_s =
/// 1 mm/s) at its 0.5 mm on a 15 cm strip with l = 3 cm at μ2 = 0.975, above its threshold
/// (0.943–0.954 at 0.5 and 0.25 mm and with half the steps): every run stands. Its 0.25 mm run
/// used to stop with the contact states cycling: a floor node 3.9e-9 N over its cone was
/// released, slid by exactly 0 (less than round-off), and was stuck again as if it had
/// reversed.
#[test]
fn a_node_released_at_its_cones_edge_that_does_not_move_keeps_sliding() {
    let sc =
        hysteretic_at_half_mm(15.0, Scenario::default().fingers.travel.0, 0.975, [0.72, 1.25, 0.1]);
    let (_, check) = checked(&sc);
    assert!(check.runs.iter().all(|r| r.error.is_none()), "{check:?}");
    assert!(check.converged && stands(&check).iter().all(|&s| s), "{check:?}");
}

/// The third calibration's model (μk/μs = 0.88, 2HB/B = 1.5 /cm, κ_y = 0.2 /cm, v_s = 1 mm/s)
/// on a 20 cm strip with l = 3 cm at a high floor friction, μ2 = 1.8 (its threshold is
/// 0.73–0.75 at 1, 0.5 and 0.25 mm): every run stands. Its 0.25 mm run used to stop with
/// `WorkExceeded` in the wipe: each step's first pass shared the dragging pad's press out anew
/// from a uniform split, which called the smoothed stick/slip pass, whose states for the nodes
/// under the pad took six more passes to undo, and the steps never grew back.
#[test]
fn a_high_floor_friction_wipe_under_a_pressing_pad_does_not_stall_the_steps() {
    let sc = hysteretic_at_half_mm(20.0, 3.0, 1.8, [0.88, 1.5, 0.2]);
    let (_, check) = checked(&sc);
    assert!(check.runs.iter().all(|r| r.error.is_none()), "{check:?}");
    assert!(check.converged && stands(&check).iter().all(|&s| s), "{check:?}");
}

/// The calibrated model as `experiments` and the planner run it (μk/μs, 2HB/B, κ_y and its
/// stand criterion, the feet hold) on the benchmark's tightest cell, 15 cm with l = 4 cm. The
/// feet hold from μ2 = 1.07 on at 1, 0.5 and 0.25 mm and with half the steps (0.01 grids,
/// docs/studies/2026-12-18-hysteretic-threshold-convergence.md): 0.03 above that edge no end slides and the wrinkle stands at every one of the four;
/// 0.04 below it every one slides by more than 0.5 mm and collapses. (The 2 mm slip the elastic
/// models judge by falls where these slips scatter, and moves with the resolution.) The slips
/// are recomputed from the run's recorded steps: the strip's end nodes against where they were
/// when the release began, at every step of the release and the settle.
#[test]
fn the_calibrated_models_verdict_is_the_same_at_every_resolution() {
    let model = ExperimentsSpec::for_model(Model::Hysteretic);
    let runs = [
        (1.0, Refinement::AsGiven),
        (0.5, Refinement::AsGiven),
        (0.25, Refinement::AsGiven),
        (0.5, Refinement::HalfSteps),
    ];
    let no_frames = SimParams { frame_interval_s: None, ..SimParams::default() };
    let ends = |s: &wipinch_sim::StepState| [s.nodes_m[0][0], s.nodes_m.last().unwrap()[0]];
    let released = |s: &&wipinch_sim::StepState| s.phase >= wipinch_sim::Phase::Release;
    for (mu2, held) in [(1.10, true), (1.03, false)] {
        for (mm, refinement) in runs {
            let mut sc = Scenario::default();
            (sc.strip.length, sc.fingers.travel, sc.fabric.mu2_floor) =
                (Cm(15.0), Cm(2.0), Mu(mu2));
            model.apply_model(&mut sc);
            sc.strip.segment_length = Mm(mm);
            let (sc, params) = refined(&sc, &no_frames, refinement);
            let r = wipinch_sim::run(&sc, &params).unwrap();
            let o = &r.outcome;
            let at = format!("μ2 {mu2} at {mm} mm ({} ms steps): {o:?}", params.max_step_s * 1e3);
            assert!(o.formed && o.stands == held, "{at}");
            let start = ends(r.steps().take_while(|s| !released(s)).last().unwrap());
            let slips: Vec<f64> = r
                .steps()
                .filter(released)
                .map(|s| {
                    let e = ends(s);
                    1e3 * (e[0] - start[0]).abs().max((e[1] - start[1]).abs())
                })
                .collect();
            let last = *slips.last().unwrap();
            assert!((last - o.slip_left.0.max(o.slip_right.0)).abs() < 1e-9, "{last} mm: {at}");
            let largest = slips.iter().copied().fold(0.0, f64::max);
            if held {
                assert!(largest < FEET_HOLD_SLIP_MM, "{largest} mm: {at}");
            } else {
                assert!(last > 0.5, "{at}");
            }
        }
    }
}

/// The handkerchief strip of `strip_cm` at 0.5 mm with travel `travel_cm` on a floor of `mu2`,
/// in the hysteretic model `[μk/μs, 2HB/B /cm, κ_y /cm]` with v_s = 1 mm/s.
fn hysteretic_at_half_mm(strip_cm: f64, travel_cm: f64, mu2: f64, model: [f64; 3]) -> Scenario {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(strip_cm);
    sc.strip.segment_length = Mm(0.5);
    sc.fingers.travel = Cm(travel_cm);
    sc.fabric.mu2_floor = Mu(mu2);
    sc.friction.kinetic_over_static = Some(model[0]);
    sc.friction.stribeck_velocity = Some(MmPerS(1.0));
    sc.bending.hysteresis_ratio = Some(PerCm(model[1]));
    sc.bending.yield_curvature = PerCm(model[2]);
    sc
}

/// The trial at the default solver settings and its convergence check.
fn checked(sc: &Scenario) -> (Outcome, ConvergenceCheck) {
    let params = SimParams::default();
    let given = run_outcome(sc, &params).unwrap();
    let check = check_convergence(sc, &params, &given);
    (given, check)
}

/// Whether each run of a check stands (every run ran).
fn stands(check: &ConvergenceCheck) -> Vec<bool> {
    check.runs.iter().map(|r| r.verdict.unwrap().stands).collect()
}
