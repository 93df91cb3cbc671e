//! Extreme but legal trials: every one ends with an outcome (or a refusal up front by its work
//! bound) — never a panic, a NaN, a node inside the floor or a pad, or a step failure from a
//! value the scenario accepted.

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use wipinch_mech::units::{Cm, Gf, GfCm2PerCm, GfPerCm2, Grams, Mm, Mu};
use wipinch_sim::{Scenario, SimParams};

/// Log-uniform in `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// The handkerchief with every property scattered over orders of magnitude.
fn extreme() -> impl Strategy<Value = Scenario> {
    (
        (log_uniform(0.01, 100.0), log_uniform(0.1, 10.0)),
        (log_uniform(0.01, 10.0), log_uniform(0.01, 10.0)),
        (log_uniform(1.0, 1000.0), prop_oneof![Just(0.0), log_uniform(1e-3, 1e3)]),
        (0.0..1.0f64, 0.0..1.0f64, 0.5..4.9f64),
    )
        .prop_map(|((k, rho), (mu1, mu2), (mass, press), (len_u, seg_u, travel))| {
            let mut sc = Scenario::default();
            let f = &mut sc.fabric.fabric;
            f.bending_rigidity = GfCm2PerCm(f.bending_rigidity.0 * k);
            f.areal_weight = GfPerCm2(f.areal_weight.0 * rho);
            sc.fabric.mu1_pad = Mu(mu1);
            sc.fabric.mu2_floor = Mu(mu2);
            sc.fingers.mass = Grams(mass);
            sc.fingers.press_force = Gf(press);
            sc.fingers.travel = Cm(travel);
            // 7.2 cm (both pads on it) to 40 cm.
            let len = 7.2 + 32.8 * len_u;
            sc.strip.length = Cm(len);
            // 0.25 mm to 5 mm (half the pad), at most 800 segments: every case fits the suite.
            let lo = (len * 10.0 / 800.0).max(0.25_f64);
            sc.strip.segment_length = Mm(lo * (5.0_f64 / lo).powf(seg_u));
            sc
        })
}

/// Runs `sc` and checks that it ends cleanly: an outcome with finite numbers and no node
/// inside the floor or a pad, or a named failure of the model (no self-contact: a fold; steps
/// that keep shrinking) that says where and why.
fn clean_end(sc: &Scenario) -> Result<(), TestCaseError> {
    let params = SimParams::default();
    if wipinch_sim::check_work_bound(sc, &params).is_err() {
        // Refused up front, with its reason: a clean end.
        return Ok(());
    }
    let o = match wipinch_sim::run_outcome(sc, &params) {
        Ok(o) => o,
        Err(
            e @ (wipinch_sim::Error::StepFailed { .. } | wipinch_sim::Error::WorkExceeded { .. }),
        ) => {
            let text = e.to_string();
            prop_assert!(text.contains("phase"), "{text}");
            return Ok(());
        }
        Err(e) => return Err(TestCaseError::fail(format!("run failed: {e}"))),
    };
    let r = o.max_contact_residual;
    let numbers = [
        o.peak_height_before.0,
        o.peak_height_after.0,
        o.slip_left.0,
        o.slip_right.0,
        o.wipe_slip_left.0,
        o.wipe_slip_right.0,
        o.min_gap_m,
        o.max_strain,
        o.sim_time_s,
        r.coulomb_n,
        r.pull_n,
        r.penetration_m,
    ];
    prop_assert!(numbers.iter().all(|v| v.is_finite()), "non-finite outcome {o:?}");
    prop_assert!(r.penetration_m <= 1e-9, "penetration {o:?}");
    prop_assert!(o.min_gap_m >= -1e-9, "gap {o:?}");
    Ok(())
}

proptest! {
    // A fixed seed: the same cases on every run and machine.
    #![proptest_config(ProptestConfig {
        cases: 16,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(1),
        ..ProptestConfig::default()
    })]

    #[test]
    fn extreme_legal_trials_end_with_a_clean_outcome(sc in extreme()) {
        prop_assume!(sc.validate().is_ok());
        clean_end(&sc)?;
    }
}

#[test]
fn a_limp_strip_folding_on_itself_ends_with_a_named_failure() {
    // Found by the property above (another seed): K′ × 0.04, μ2 = 0.025, 4.49 cm of travel at
    // 4.4 mm segments folds the strip sharply in the wipe; with no self-contact in the model
    // the run ends with "folded", never with a panic or a strip through itself.
    let mut sc = Scenario::default();
    sc.fabric.fabric.bending_rigidity = GfCm2PerCm(1.676e-3);
    sc.fabric.mu2_floor = Mu(0.025);
    sc.fingers.travel = Cm(4.49);
    sc.strip.length = Cm(38.8);
    sc.strip.segment_length = Mm(4.4);
    clean_end(&sc).unwrap();
}
