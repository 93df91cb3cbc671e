//! Exact static friction: a strip pulled below the friction limit does not creep; above it, it
//! slides with the Coulomb acceleration.

use crate::{G, Q, settings, straight};
use wipinch_sim::Floor;
use wipinch_sim::rod::BendingFriction;

/// A strip on the floor pulled at its end by `factor` times its static friction capacity, with
/// kinetic friction `kinetic` times static, reached sharply.
fn pulled_strip(factor: f64, mu: f64, kinetic: f64) -> wipinch_sim::World {
    pulled_strip_stribeck(factor, mu, kinetic, 0.0)
}

/// The same with a Stribeck transition of velocity `stribeck_m_s`.
fn pulled_strip_stribeck(
    factor: f64,
    mu: f64,
    kinetic: f64,
    stribeck_m_s: f64,
) -> wipinch_sim::World {
    let (segments, len) = (50, 0.05);
    let mut w = straight(segments, len, Q, 1.5e-4);
    w.set_floor(Some(Floor { mu_static: mu, mu_kinetic: kinetic * mu, stribeck_m_s }));
    let weight = Q * len;
    w.set_load(2 * segments, factor * mu * weight);
    w
}

#[test]
fn static_hold_below_the_friction_limit_has_no_creep() {
    // Up to 0.99 of its static capacity. (With kinetic friction below static, μk = 0.72 μs,
    // reached sharply, the same strip does not hold; through the Stribeck law it does, see
    // the next test.)
    for factor in [0.95, 0.99] {
        static_hold(factor, 1.0);
    }
}

/// With kinetic friction below static reached through the Stribeck law (μk = 0.72 μs,
/// v_s = 1 mm/s), the strip held at 0.99 of its static capacity does not creep either: a node
/// that breaks loose slides at the coefficient of its (vanishing) slip speed, μ ≈ μs, instead of
/// dropping to μk and passing its load on until the whole strip slides.
#[test]
fn static_hold_stays_exact_with_the_stribeck_law() {
    for factor in [0.95, 0.99] {
        hold(pulled_strip_stribeck(factor, 1.07, 0.72, 1e-3));
    }
    // With every model on: the Stribeck law and bending hysteresis (2HB/B = 0.75 /cm, the
    // calibrated value).
    let w = pulled_strip_stribeck(0.99, 1.07, 0.72, 1e-3);
    let law = BendingFriction { moment_nm: 0.5 * 75.0 * crate::EI, yield_curvature_per_m: 10.0 };
    let mut all = wipinch_sim::World::new(
        w.rod().clone().with_bending_friction(law),
        w.positions().to_vec(),
        w.thickness_m(),
        G,
    );
    all.set_floor(Some(Floor { mu_static: 1.07, mu_kinetic: 0.72 * 1.07, stribeck_m_s: 1e-3 }));
    all.set_load(2 * 50, 0.99 * 1.07 * Q * 0.05);
    hold(all);
    // The reference, the sharp law: the same strip does not hold (it slides away, or a step
    // of its slide fails to converge).
    let mut sharp = pulled_strip(0.99, 1.07, 0.72);
    let q0 = sharp.positions().to_vec();
    let s = settings(60);
    let failed = (0..100).any(|_| sharp.step(0.01, &[], &s).is_err());
    let moved = (sharp.positions()[0] - q0[0]).abs();
    assert!(failed || moved > 1e-3, "the sharp law's strip held: moved {moved} m");
}

#[test]
fn the_stribeck_law_is_continuous_and_tends_to_the_kinetic_coefficient() {
    use wipinch_sim::stribeck_mu;
    let (s, k, vs) = (1.07, 0.77, 1e-3);
    assert_eq!(stribeck_mu(s, k, vs, 0.0), s, "μ(0) = μs");
    assert!((stribeck_mu(s, k, vs, 1e-12) - s).abs() < 1e-9, "continuous at 0");
    assert_eq!(stribeck_mu(s, k, vs, 1e-3), stribeck_mu(s, k, vs, -1e-3), "even in v");
    assert!((stribeck_mu(s, k, vs, 1e-3) - (k + (s - k) / std::f64::consts::E)).abs() < 1e-15);
    assert!((stribeck_mu(s, k, vs, 1.0) - k).abs() < 1e-12, "μ(v → ∞) = μk");
    let samples: Vec<f64> = (0..100).map(|i| stribeck_mu(s, k, vs, i as f64 * 1e-4)).collect();
    assert!(samples.windows(2).all(|w| w[1] < w[0]), "falls with speed");
    assert_eq!(stribeck_mu(s, k, 0.0, 0.0), k, "v_s = 0: a sharp drop");
}

fn static_hold(factor: f64, kinetic: f64) {
    hold(pulled_strip(factor, 1.07, kinetic));
}

fn hold(w: wipinch_sim::World) {
    let (drift, moved, w) = drift(w);
    eprintln!("static hold: moved {moved:e} m in the first second, drift 1 s → 10 s = {drift:e} m");
    assert!(drift <= 1e-6, "drift from 1 s to 10 s: {drift} m");
    assert!(moved <= 1e-6, "moved {moved} m in the first second");
    // Every node's normal force is its weight all along: the stuck nodes' forces lie inside the
    // cone of that weight, and nothing pulls.
    // (within the contact grid's tolerance, 1e-6 of μN: at 0.99 of the capacity the pulled
    // end's nodes sit at round-off distance from the cone).
    let r = w.contact_residual();
    assert!(r.coulomb_rel <= 1e-6 && r.pull_n == 0.0, "{r:?}");
    assert!(w.min_gap_m() >= -1e-9);
}

/// Steps the strip 10 s: its largest node motion from 1 s to 10 s and over the first second.
fn drift(mut w: wipinch_sim::World) -> (f64, f64, wipinch_sim::World) {
    let s = settings(60);
    let q0 = w.positions().to_vec();
    let mut at_one_second = None;
    for step in 1..=1000 {
        w.step(0.01, &[], &s).expect("step converges");
        if step == 100 {
            at_one_second = Some(w.positions().to_vec());
        }
    }
    let q1 = at_one_second.unwrap();
    let largest =
        |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    (largest(w.positions(), &q1), largest(&q1, &q0), w)
}

#[test]
fn sliding_above_the_limit_accelerates_at_the_coulomb_rate() {
    for kinetic in [1.0, 0.72] {
        sliding(kinetic, 0.0);
    }
    // Through the Stribeck law: once it slides at metres per second (far above v_s = 1 mm/s)
    // its friction is the kinetic coefficient's.
    sliding(0.72, 1e-3);
}

/// Pulled past its static capacity, the strip slides against the kinetic force μ_k·W:
/// a = (F − μ_k W)/m.
fn sliding(kinetic: f64, stribeck_m_s: f64) {
    let mu = 1.07;
    let mut w = pulled_strip_stribeck(1.05, mu, kinetic, stribeck_m_s);
    let s = settings(60);
    let mass: f64 = w.rod().node_masses_kg().iter().sum();
    let weight = mass * G;
    let f = 1.05 * mu * weight;
    let expected = (f - kinetic * mu * weight) / mass;
    let v_cm = |w: &wipinch_sim::World| {
        w.rod()
            .node_masses_kg()
            .iter()
            .enumerate()
            .map(|(k, m)| m * w.velocities()[2 * k])
            .sum::<f64>()
            / mass
    };
    let h = 0.002;
    for _ in 0..250 {
        w.step(h, &[], &s).expect("step converges");
    }
    let v0 = v_cm(&w);
    for _ in 0..250 {
        w.step(h, &[], &s).expect("step converges");
    }
    let a = (v_cm(&w) - v0) / (250.0 * h);
    // Sliding with its weight as the normal force everywhere: the kinetic forces are μ_k N.
    let r = w.contact_residual();
    assert!(r.coulomb_rel <= 1e-9 && r.pull_n == 0.0, "{r:?}");
    eprintln!("sliding: a = {a:.6} m/s² vs (F − μW)/m = {expected:.6} m/s²");
    assert!((a / expected - 1.0).abs() < 0.01, "a = {a} vs {expected}");
    assert!(w.min_gap_m() >= -1e-9);
}

/// A step whose solution folds the strip back onto itself at a node is refused (the model has
/// no self-contact): a strip doubled back at its middle node, stepped so briefly that inertia
/// keeps it doubled, fails with `Folded` at that node.
#[test]
fn a_step_that_leaves_the_strip_folded_is_refused() {
    let (segments, len) = (10, 0.01);
    let mut w = straight(segments, len, Q, 1.5e-4);
    let ds = len / segments as f64;
    let q: Vec<f64> = (0..=segments)
        .flat_map(|k| {
            // Out along x to node 5, then back just above the way out.
            let (x, z) = if k <= 5 { (k as f64 * ds, 0.0) } else { ((10 - k) as f64 * ds, 1e-5) };
            [x, z + 0.01]
        })
        .collect();
    w.set_positions(&q);
    match w.step(1e-7, &[], &settings(40)) {
        Err(wipinch_sim::world::StepError::Folded { node, angle_rad }) => {
            assert_eq!(node, 5);
            assert!(angle_rad.abs() > 3.0, "{angle_rad}");
        }
        other => panic!("expected a fold at node 5, got {other:?}"),
    }
}
