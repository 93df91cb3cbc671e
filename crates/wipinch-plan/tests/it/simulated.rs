//! The simulator's verdict on the default plan covers its whole sequence (b)–(h): 20 Monte Carlo
//! trials with the sweeps' scatter on the calibrated model at 0.5 mm segments (about half a
//! minute in release; the CI's slow stage runs it, `cargo test -- --ignored simulated::`).

use crate::request;
use wipinch_plan::{Basis, PlanParams, plan};

/// The target: the default plan ends with the cloth pinched and lifted in at least 95 %
/// of 20 trials, and it is the simulator's verdict that the plan is made on.
#[test]
#[ignore = "20 pinch trials at 0.5 mm: the CI's slow stage"]
fn the_default_plan_pinches_the_cloth_in_at_least_95_percent_of_20_simulated_trials() {
    let mut req = request();
    req.params = PlanParams::default();
    let p = plan(&req, 2).unwrap();
    let v = p.verdicts.simulator.as_ref().expect("the simulator's verdict");
    assert_eq!((v.trials, v.segment_length_mm), (20, 0.5));
    let pinched = v.pinched.expect("the trials ran steps (f)–(h)");
    assert!(pinched <= v.stands, "a trial pinched without a standing wrinkle: {v:?}");
    assert!(pinched as f64 >= 0.95 * 20.0, "pinched in {pinched} of 20: {v:?}");
    assert_eq!(v.success_rate, pinched as f64 / 20.0);
    assert!(p.feasible && p.verdicts.planned_on == Basis::Simulator, "{:?}", p.verdicts);
    // The plan's own scenario carries the pinch, with the hand's blade and the plan's forces.
    let spec = p.scenario.pinch.expect("the plan's trial pinches");
    assert_eq!(spec.blade_mu, req.hand.jaw.mu_cloth);
    assert!((spec.close_force.newtons() - req.params.pinch_force.0).abs() < 1e-12);
}
