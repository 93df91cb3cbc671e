//! Bending hysteresis in the solver: a cantilever loaded by a tip force and unloaded keeps the
//! curvature the frictional couple of each section predicts, and the work put in is what the
//! strip stores plus what its hinges dissipate.

use crate::{EI, settings};
use wipinch_sim::World;
use wipinch_sim::rod::{BendingFriction, Rod};

/// A section of the strip under the moment history `0 → m_max → 0` \[N·m\]: its curvature at
/// `m_max` and after unloading \[1/m\], for `EI κ + M_f` with a Jenkins element (stiffness
/// `k0 = M_s/κ_y`, slip at `|M_f| = M_s`), written out branch by branch.
fn section(m_max: f64, ms: f64, ky: f64) -> (f64, f64) {
    let k0 = ms / ky;
    if m_max <= ms + EI * ky {
        // The slider never slips: elastic out and back.
        return (m_max / (EI + k0), 0.0);
    }
    let kappa_max = (m_max - ms) / EI;
    let slider = kappa_max - ky;
    // Unloading sticks until the element's moment reaches −M_s, then slides at −M_s.
    let stuck = k0 * slider / (EI + k0);
    (kappa_max, if EI * stuck <= ms { stuck } else { ms / EI })
}

#[test]
fn a_cantilever_loaded_and_unloaded_keeps_the_curvature_of_its_frictional_couple() {
    let (segments, len) = (100, 0.01);
    // 2HB/B = 1 /cm on the handkerchief's B, κ_y = 0.1 /cm: M_s = HB·w = EI·50 /m.
    let law = BendingFriction { moment_nm: 50.0 * EI, yield_curvature_per_m: 10.0 };
    let rod = Rod::uniform(segments, len, 1e-3, EI, 500.0).with_bending_friction(law);
    let ds = len / segments as f64;
    let q = (0..=segments).flat_map(|k| [k as f64 * ds, 0.0]).collect();
    let mut w = World::new(rod, q, 3e-4, 0.0);
    for d in 0..4 {
        w.clamp(d, w.positions()[d]);
    }
    // Root moment 2.5 M_s at full load: the root yields, the tip end stays elastic.
    let f_max = 2.5 * law.moment_nm / len;
    let tip = 2 * segments + 1;
    let steps = 800;
    let (mut work, mut f_prev, mut z_prev) = (0.0, 0.0, 0.0);
    let mut loaded = Vec::new();
    for i in 1..=2 * steps {
        let f = f_max * if i <= steps { i } else { 2 * steps - i } as f64 / steps as f64;
        w.set_load(tip, f);
        w.solve_static(&settings(300)).expect("the cantilever converges");
        let z = w.positions()[tip];
        work += 0.5 * (f + f_prev) * (z - z_prev);
        (f_prev, z_prev) = (f, z);
        if i == steps {
            loaded = w.positions().to_vec();
        }
    }
    let turn = |q: &[f64], k: usize| {
        let (a, b) = (
            [q[2 * k] - q[2 * k - 2], q[2 * k + 1] - q[2 * k - 1]],
            [q[2 * k + 2] - q[2 * k], q[2 * k + 3] - q[2 * k + 1]],
        );
        (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1])
    };
    let (mut yielded, mut elastic) = (0, 0);
    for k in 1..segments {
        // The tip force's moment at hinge k, from the loaded shape (exact for a dead load).
        let m = f_max * (loaded[2 * segments] - loaded[2 * k]);
        let (kappa_max, kappa_res) = section(m, law.moment_nm, law.yield_curvature_per_m);
        let voronoi = ds;
        let at_load = turn(&loaded, k) / voronoi;
        let after = turn(w.positions(), k) / voronoi;
        assert!(
            (at_load - kappa_max).abs() <= 1e-6 * kappa_max.max(1.0),
            "hinge {k} loaded: κ {at_load} vs {kappa_max} (M = {m:e})"
        );
        assert!(
            (after - kappa_res).abs() <= 1e-6 * kappa_max.max(1.0),
            "hinge {k} unloaded: κ {after} vs {kappa_res}"
        );
        if kappa_res > 0.0 { yielded += 1 } else { elastic += 1 }
    }
    assert!(yielded > 20 && elastic > 20, "{yielded} hinges yielded, {elastic} stayed elastic");
    assert!(w.positions()[tip] > 1e-4, "a set remains: tip at {} m", w.positions()[tip]);
    // Work of the tip force (trapezoid over the path) = energy stored + dissipated. The
    // trapezoid's error falls as the square of the increment: 1.7e-6 of the work with 400
    // increments per leg, 4e-7 with 800.
    let stored = w.rod().elastic_energy(w.positions());
    let dissipated = w.bending_dissipated_j();
    let balance = work - stored - dissipated;
    eprintln!("work {work:e} J, stored {stored:e} J, dissipated {dissipated:e} J, off {balance:e}");
    assert!(balance.abs() <= 1e-6 * work, "work {work}, stored {stored}, dissipated {dissipated}");
}

/// The energy budget of whole trials, recomputed from their run files: the work of the pads and
/// the floor equals what the strip stores, what its hinges dissipated and what the time
/// integration dissipated, to 1e-6 of the budget's largest term and of the strip's own energy.
#[test]
fn a_full_trial_balances_its_energy_books() {
    use wipinch_mech::units::{Mm, PerCm};
    use wipinch_sim::energy::energy_budget;
    use wipinch_sim::{Scenario, SimParams};
    let params = SimParams::default();
    // Elastic; hysteretic; hysteretic with pads that adhere (50 Pa: they carry the cloth up).
    for (hysteresis, kinetic, adhesion) in [
        (None, None, 0.0),
        (Some(PerCm(0.75)), Some(0.74), 0.0),
        (Some(PerCm(0.75)), Some(0.74), 50.0),
    ] {
        let mut sc = Scenario::default();
        sc.strip.segment_length = Mm(2.0);
        sc.bending.hysteresis_ratio = hysteresis;
        sc.friction.kinetic_over_static = kinetic;
        sc.fingers.pad_adhesion = wipinch_mech::units::Pascal(adhesion);
        let run = wipinch_sim::run(&sc, &params).unwrap();
        let b = energy_budget(&run).unwrap();
        eprintln!("{hysteresis:?}: {b:?}");
        assert!(b.imbalance_j.abs() <= 1e-6 * b.scale_j, "{b:?}");
        // Also against the strip's own energy, a thousandth of the pads' work (most of which
        // the floor's friction takes).
        let strip = b.stored_j.abs() + b.gravity_j.abs() + b.hysteresis_dissipated_j;
        assert!(b.imbalance_j.abs() <= 1e-6 * strip, "{b:?}");
        assert!(b.pad_work_j > 0.0 && b.floor_work_j < 0.0, "{b:?}");
        let reported = run.outcome.bending_dissipated_mj * 1e-3;
        assert!(
            (b.hysteresis_dissipated_j - reported).abs() <= 1e-9 * reported.max(1e-30),
            "{b:?}"
        );
        assert_eq!(hysteresis.is_some(), b.hysteresis_dissipated_j > 0.0);
    }
}
