//! A wrinkle that stands after the release keeps standing, unchanged, on a settle sixty times
//! the default: recomputed from the run file, the strip comes to rest (the free arch's last
//! motion decays, by backward Euler's damping, from 22 µm at 0.5 s to 1.4 µm at 1 s and
//! 0.09 µm at 2 s on the short wipe) and then does not move at all (stick is exact: no creep),
//! and the verdict is the one of the default 1 s settle.

use wipinch_mech::units::{Cm, Mu, Seconds};
use wipinch_sim::{Phase, Scenario, SimParams, run};

/// A marginal case of the convergence study (0.02 above its μ2 threshold): `strip` cm, the
/// moving finger travelling `travel` cm.
fn marginal(strip: f64, travel: f64, mu2: f64, settle_s: f64) -> Scenario {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(strip);
    sc.fingers.travel = Cm(travel);
    sc.fabric.mu2_floor = Mu(mu2);
    sc.motion.settle = Seconds(settle_s);
    sc
}

#[test]
fn a_standing_wrinkle_stays_put_over_a_minute() {
    let params = SimParams::default();
    // The short and the medium wipe, each just above the μ2 at which it starts to stand.
    for (strip, travel, mu2) in [(10.0, 1.0, 1.296), (15.0, 2.0, 0.698)] {
        let short = run(&marginal(strip, travel, mu2, 1.0), &params).unwrap().outcome;
        let long = run(&marginal(strip, travel, mu2, 60.0), &params).unwrap();
        assert!(short.stands && long.outcome.stands, "{strip} cm / {travel} cm: {short:?}");
        // From 10 s into the settle to its end (50 s), no node moves by more than 1 nm.
        let settle: Vec<_> = long.steps().filter(|s| s.phase == Phase::Settle).collect();
        let t0 = settle.first().expect("a settle").t_s;
        let at_rest = settle.iter().find(|s| s.t_s >= t0 + 10.0).expect("a step 10 s into it");
        let last = settle.last().expect("a settle");
        assert!(last.t_s - at_rest.t_s >= 49.0, "settle from {} to {} s", at_rest.t_s, last.t_s);
        let moved = at_rest
            .nodes_m
            .iter()
            .zip(&last.nodes_m)
            .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
            .fold(0.0, f64::max);
        assert!(moved <= 1e-9, "{strip} cm / {travel} cm: a node moved {moved:e} m in 50 s");
        let dh = (long.outcome.peak_height_after.0 - short.peak_height_after.0).abs();
        assert!(dh <= 1e-3, "{strip} cm / {travel} cm: peak height changed by {dh} mm");
    }
}
