//! Buckling under the wipe: a stiff strip between the pressing pads lifts off when its thrust
//! reaches the clamped Euler load of the free span between the pads, computed here in closed
//! form, and never carries more.

use wipinch_mech::units::{Cm, Mm};
use wipinch_sim::{Phase, Scenario, SimParams, run};

/// The handkerchief with 100 × its bending rigidity (4.3 gf·cm²/cm, the contact issue's stiff
/// case), on a 10 cm strip at 2 mm segments, with a short wipe (5 mm) so the test is quick: the
/// strip buckles within the first millimetre of it. The seed ripple (1 mm, the scenario
/// default) is the imperfection: a perfectly flat heavy strip on a rigid floor is a
/// constrained minimum of the energy for any thrust (an upward displacement first lifts weight),
/// so without an imperfection it needs a finite disturbance to leave the floor.
fn stiff_strip() -> Scenario {
    let mut sc = Scenario::default();
    sc.fabric.fabric.bending_rigidity.0 *= 100.0;
    sc.strip.length = Cm(10.0);
    sc.strip.segment_length = Mm(2.0);
    sc.fingers.travel = Cm(0.5);
    sc
}

/// Euler's load of a strip clamped at both ends over the span `span_m`: `4π² EI / ℓ²` \[N\]. The
/// strip's own weight acts across it and leaves the critical load of the straight strip
/// unchanged (it only bends it), and here it is small anyway: `q ℓ³ / EI` = 0.03.
fn clamped_euler_load_n(ei_nm2: f64, span_m: f64) -> f64 {
    4.0 * std::f64::consts::PI.powi(2) * ei_nm2 / (span_m * span_m)
}

/// In every step of the press and the wipe, the thrust in the middle of the free span (the
/// horizontal component of the axial force of the segment there, from its stretch and the
/// axial stiffness) stays within 10 % of the clamped Euler load of the span at that moment
/// (the pads hold the strip flat under them, so the span between their inner edges is
/// clamped); it reaches that load (within 10 %) before the strip lifts; and the strip lifts.
#[test]
fn a_stiff_strip_buckles_at_the_clamped_euler_load_of_the_span_between_the_pads() {
    let sc = stiff_strip();
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    let r = run(&sc, &params).unwrap();
    let f = &sc.fabric.fabric;
    let ei = f.bending_rigidity.times_width(f.width).newton_m2();
    let (ea, ds, pad) =
        (params.axial_stiffness_n, sc.strip.segment_length.m(), sc.fingers.pad_length.m());
    let mut largest: f64 = 0.0;
    let mut at_lift_off = None;
    for s in r.steps().filter(|s| matches!(s.phase, Phase::Press | Phase::Wipe)) {
        let (x0, x1) = (s.pads[0].center_m[0], s.pads[1].center_m[0]);
        let span = x1 - x0 - pad;
        let mid = 0.5 * (x0 + x1);
        let q = &s.nodes_m;
        let k = (0..q.len() - 1)
            .min_by(|&a, &b| {
                let c = |i: usize| (0.5 * (q[i][0] + q[i + 1][0]) - mid).abs();
                c(a).total_cmp(&c(b))
            })
            .unwrap();
        let (dx, dz) = (q[k + 1][0] - q[k][0], q[k + 1][1] - q[k][1]);
        let len = dx.hypot(dz);
        let thrust = -ea * (len - ds) / ds * dx / len;
        let ratio = thrust / clamped_euler_load_n(ei, span);
        largest = largest.max(ratio);
        let lifted = q.iter().any(|p| p[1] > 2.0 * sc.strip.seed_bump.m());
        if lifted && at_lift_off.is_none() {
            at_lift_off = Some(largest);
        }
    }
    eprintln!("largest thrust / clamped Euler load: {largest:.4}, before lift-off {at_lift_off:?}");
    assert!(largest <= 1.1, "{largest}");
    let before = at_lift_off.expect("the strip lifts to twice its seed ripple");
    assert!(before >= 0.9, "the thrust reached only {before} of the Euler load before lift-off");
    assert!(r.outcome.formed, "{:?}", r.outcome);
}

/// Without the seed ripple the same strip, pushed well past the clamped Euler load of the span,
/// stays flat: a heavy strip lying on a rigid floor is a constrained minimum of the energy
/// under any thrust. Along any admissible shape `a φ(x)` (φ ≥ 0: it cannot enter the floor),
/// `ΔE(a) = a q ∫φ + ½ a² (EI ∫φ″² − P ∫φ′²) + O(a⁴)`, whose first-order term, the weight
/// lifted, is positive for every φ ≠ 0 whatever P: beyond the Euler load the flat state is
/// not a saddle but a minimum behind a barrier `(q ∫φ)² / (2 (P ∫φ′² − EI ∫φ″²))`, which only
/// a finite disturbance (the ripple, a real cloth's own waviness) crosses. (Measured
/// 2026-12-24: the thrust reaches 2.45 × the clamped Euler load and the strip stays on the
/// floor; the pads slide over it instead.)
#[test]
fn a_flat_stiff_strip_without_a_ripple_stays_flat_past_the_euler_load() {
    let mut sc = stiff_strip();
    sc.strip.seed_bump = Mm(0.0);
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    let r = run(&sc, &params).unwrap();
    let f = &sc.fabric.fabric;
    let ei = f.bending_rigidity.times_width(f.width).newton_m2();
    let (ea, ds, pad) =
        (params.axial_stiffness_n, sc.strip.segment_length.m(), sc.fingers.pad_length.m());
    let half_t = 0.5 * sc.thickness().m();
    let mut largest: f64 = 0.0;
    for s in r.steps().filter(|s| matches!(s.phase, Phase::Press | Phase::Wipe)) {
        let (x0, x1) = (s.pads[0].center_m[0], s.pads[1].center_m[0]);
        let span = x1 - x0 - pad;
        let q = &s.nodes_m;
        // The thrust: the largest compression of a segment between the pads.
        let thrust = (0..q.len() - 1)
            .filter(|&k| q[k][0] > x0 + 0.5 * pad && q[k + 1][0] < x1 - 0.5 * pad)
            .map(|k| {
                let (dx, dz) = (q[k + 1][0] - q[k][0], q[k + 1][1] - q[k][1]);
                let len = dx.hypot(dz);
                -ea * (len - ds) / ds * dx / len
            })
            .fold(0.0, f64::max);
        largest = largest.max(thrust / clamped_euler_load_n(ei, span));
        let lifted = q.iter().map(|p| p[1] - half_t).fold(0.0, f64::max);
        assert!(lifted <= 1e-9, "at t = {} s a node left the floor by {lifted:e} m", s.t_s);
    }
    assert!(largest >= 1.5, "the thrust reached only {largest} of the Euler load");
    assert!(!r.outcome.formed, "{:?}", r.outcome);
}
