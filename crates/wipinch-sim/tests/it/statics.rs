//! Static validations: Euler buckling, the post-buckled elastica, the heavy cantilever and
//! lift-off from the floor.

use crate::{EI, G, Q, settings, straight};
use std::f64::consts::PI;
use wipinch_sim::rod::Rod;
use wipinch_sim::{Floor, World};

/// Complete elliptic integrals K(k) and E(k) (modulus k) by the arithmetic–geometric mean.
fn elliptic_ke(k: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    let mut sum = 0.5 * k * k;
    let mut pow = 0.5;
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
    }
    let kk = PI / (2.0 * a);
    (kk, kk * (1.0 - sum))
}

/// The clamped–clamped elastica at end distance `d_over_l`: (P/P_cr, midpoint rise h/L).
fn elastica_reference(d_over_l: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (1e-9, 1.0 - 1e-12);
    for _ in 0..200 {
        let k = 0.5 * (lo + hi);
        let (kk, ee) = elliptic_ke(k);
        if 2.0 * ee / kk - 1.0 > d_over_l { lo = k } else { hi = k }
    }
    let k = 0.5 * (lo + hi);
    let (kk, _) = elliptic_ke(k);
    (4.0 * kk * kk / (PI * PI), k / kk)
}

/// Clamps both ends of a weightless strip (two nodes each, so the clamp sits mid-edge and the
/// effective length is L − Δs) at clamp distance `d_over_l · L_eff`, solves, and returns
/// (compressive load P \[N\], midpoint rise \[m\], L_eff \[m\]).
fn clamped_clamped(segments: usize, d_over_l: f64) -> (f64, f64, f64) {
    let len = 0.1;
    let ds = len / segments as f64;
    let l_eff = len - ds;
    let d = d_over_l * l_eff;
    let mut w = straight(segments, len, 0.0, 0.0);
    w.set_gravity(0.0);
    // Inextensible initial guess: segment angles θ0·sin(2π s/L_eff), θ0 set by bisection so
    // that the clamps sit at distance d.
    let shape = |theta0: f64| {
        let mut pts = vec![[0.0, 0.0]];
        for j in 0..segments {
            let th = theta0 * (2.0 * PI * j as f64 * ds / l_eff).sin();
            let [x, z] = pts[j];
            pts.push([x + ds * th.cos(), z + ds * th.sin()]);
        }
        pts
    };
    let (mut lo, mut hi) = (0.0, PI);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if shape(mid)[segments - 1][0] > d { lo = mid } else { hi = mid }
    }
    let q: Vec<f64> = shape(0.5 * (lo + hi)).into_iter().flatten().collect();
    w.set_positions(&q);
    let n = segments;
    let fixed = [(0, 0.0), (1, ds), (n - 1, d), (n, d + ds)];
    for (node, x) in fixed {
        w.clamp(2 * node, x);
        w.clamp(2 * node + 1, 0.0);
    }
    w.solve_static(&settings(200)).expect("static solve converges");
    let mut grad = vec![0.0; w.positions().len()];
    w.rod().elastic_derivatives(w.positions(), &mut grad, None);
    // Force the strip puts on the right clamp along +x (it pushes outward: compression).
    let p = -(grad[2 * (n - 1)] + grad[2 * n]);
    (p, w.positions()[2 * (n / 2) + 1], l_eff)
}

#[test]
fn euler_critical_load_clamped_clamped_n100() {
    let (p, _, l_eff) = clamped_clamped(100, 0.999);
    let p_cr = 4.0 * PI * PI * EI / (l_eff * l_eff);
    let (ratio, _) = elastica_reference(0.999);
    assert!(ratio < 1.001, "d/L = 0.999 is just past buckling");
    eprintln!("Euler N=100: P/P_cr = {:.6}", p / p_cr);
    assert!((p / p_cr - 1.0).abs() < 5e-3, "P/P_cr = {}", p / p_cr);
}

#[test]
fn post_buckled_elastica_load_and_rise_n200() {
    for d in [5.0 / 6.0, 2.0 / 3.0, 0.5] {
        let (p, h, l_eff) = clamped_clamped(200, d);
        let p_cr = 4.0 * PI * PI * EI / (l_eff * l_eff);
        let (ratio, rise) = elastica_reference(d);
        eprintln!(
            "elastica d/L {d:.4}: P/P_cr {:.5} (exact {ratio:.5}), h/L {:.5} (exact {rise:.5})",
            p / p_cr,
            h / l_eff
        );
        assert!((p / p_cr / ratio - 1.0).abs() < 5e-3, "d/L {d}: P/P_cr {} vs {ratio}", p / p_cr);
        assert!((h / l_eff / rise - 1.0).abs() < 5e-3, "d/L {d}: h/L {} vs {rise}", h / l_eff);
    }
}

#[test]
fn elastica_reference_matches_the_published_table() {
    // Guards the reference itself (values from the issue).
    for (d, p, h) in
        [(5.0 / 6.0, 1.0920, 0.2460), (2.0 / 3.0, 1.2055, 0.3270), (0.5, 1.3494, 0.3733)]
    {
        let (pr, hr) = elastica_reference(d);
        assert!((pr - p).abs() < 2e-4 && (hr - h).abs() < 2e-4, "{d}: {pr} {hr}");
    }
}

/// Heavy-elastica cantilever by shooting `θ'' = −(ℓ − s) cos θ` (lengths in units of c,
/// θ(0) = 0, θ'(ℓ) = 0): returns (tip drop, tip horizontal distance) in units of c.
fn heavy_cantilever(l: f64) -> (f64, f64) {
    let integrate = |a: f64| {
        let n = 4000;
        let hs = l / n as f64;
        let (mut th, mut om, mut x, mut z) = (0.0_f64, a, 0.0_f64, 0.0_f64);
        let f = |s: f64, th: f64, om: f64| [om, -(l - s) * th.cos(), th.cos(), th.sin()];
        for i in 0..n {
            let s = i as f64 * hs;
            let k1 = f(s, th, om);
            let k2 = f(s + hs / 2.0, th + hs / 2.0 * k1[0], om + hs / 2.0 * k1[1]);
            let k3 = f(s + hs / 2.0, th + hs / 2.0 * k2[0], om + hs / 2.0 * k2[1]);
            let k4 = f(s + hs, th + hs * k3[0], om + hs * k3[1]);
            th += hs / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            om += hs / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
            x += hs / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]);
            z += hs / 6.0 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]);
        }
        (om, z, x)
    };
    let (mut lo, mut hi) = (0.0, l * l);
    for _ in 0..100 {
        let a = 0.5 * (lo + hi);
        if integrate(a).0 > 0.0 { hi = a } else { lo = a }
    }
    let (_, z, x) = integrate(0.5 * (lo + hi));
    (z, x)
}

#[test]
fn heavy_cantilever_tip_deflection() {
    let c = (EI / Q).powf(1.0 / 3.0);
    let (z2, x2) = heavy_cantilever(2.0);
    let chord = (z2 / x2).atan().to_degrees();
    assert!((chord - 41.5).abs() < 0.05, "ASTM D1388: chord angle at 2c is 41.5°, got {chord}");
    for overhang in [1.0, 2.0, 3.0] {
        let segments = 100;
        // Overhang measured from the clamp edge midpoint (Δs/2).
        let len = overhang * c / (1.0 - 0.5 / segments as f64);
        let mut w = straight(segments, len, Q, 0.0);
        let ds = len / segments as f64;
        for d in 0..4 {
            w.clamp(d, w.positions()[d]);
        }
        w.solve_static(&settings(300)).expect("cantilever converges");
        let (z_ref, x_ref) = heavy_cantilever(overhang);
        let drop = -w.positions()[2 * segments + 1];
        eprintln!("cantilever {overhang}c: drop {:.6e} m vs shooting {:.6e} m", drop, z_ref * c);
        assert!(
            (drop / (z_ref * c) - 1.0).abs() < 5e-3,
            "ℓ = {overhang}c: drop {drop} vs {}",
            z_ref * c
        );
        let reach = w.positions()[2 * segments] - 0.5 * ds;
        assert!((reach / (x_ref * c) - 1.0).abs() < 5e-3, "ℓ = {overhang}c: reach {reach}");
    }
}

#[test]
fn lift_off_length_with_clamped_horizontal_end() {
    let (segments, len, lift) = (200, 0.05, 1e-3);
    let t = 3e-4;
    let mut w = straight(segments, len, Q, 0.5 * t);
    w.set_floor(Some(Floor { mu_static: 0.0, mu_kinetic: 0.0, stribeck_m_s: 0.0 }));
    let ds = len / segments as f64;
    let mut q = w.positions().to_vec();
    for k in 0..=segments {
        let u = ((q[2 * k] - (len - 0.02)) / 0.02).clamp(0.0, 1.0);
        q[2 * k + 1] = 0.5 * t + lift * u * u * (3.0 - 2.0 * u);
    }
    w.set_positions(&q);
    for node in [segments - 1, segments] {
        w.clamp(2 * node, q[2 * node]);
        w.clamp(2 * node + 1, 0.5 * t + lift);
    }
    w.solve_static(&settings(300)).expect("lift-off converges");
    assert!(w.min_gap_m() >= -1e-9, "no penetration: {}", w.min_gap_m());
    let normal = w.floor_normal_forces_n();
    let last_contact =
        (0..segments).rev().find(|&k| normal[k] > 0.0).expect("part lies on the floor");
    let q = w.positions();
    let lift_off_x = 0.5 * (q[2 * last_contact] + q[2 * last_contact + 2]);
    let a = q[2 * segments] - 0.5 * ds - lift_off_x;
    let a_ref = (72.0 * EI * lift / Q).powf(0.25);
    eprintln!("lift-off: a = {a:.5e} m vs (72 EI h/q)^(1/4) = {a_ref:.5e} m");
    assert!(lift / a_ref <= 0.05, "linear theory needs h/a ≤ 0.05");
    assert!((a / a_ref - 1.0).abs() < 0.02, "detached length {a} vs {a_ref}");
    let _ = G;
}

/// A heavy cantilever whose bending stiffness and weight vary along it (`EI(σ)`, `q(σ)` in
/// arc length σ from the strip's start): the simulator's tip drop against a shooting solution
/// of `M' = −Q(s) cos θ`, `θ' = M / EI`, `M(ℓ) = 0`, `Q(s) = ∫_s^ℓ q` written here.
#[test]
fn a_non_uniform_heavy_cantilever_droops_as_its_ode_says() {
    use std::f64::consts::TAU;
    // About one bending length (EI/q)^⅓ ≈ 3.5 cm: the drop is sensitive to the profile.
    let (segments, len) = (200, 0.035);
    let ds = len / segments as f64;
    let ei_of = |sigma: f64| EI * (1.0 + 0.4 * (TAU * sigma / len).sin());
    let q_of = |sigma: f64| Q * (1.0 - 0.3 * (TAU * sigma / len).cos());
    let ei_factor: Vec<f64> = (0..=segments).map(|k| ei_of(k as f64 * ds) / EI).collect();
    let mass_factor: Vec<f64> = (0..segments).map(|s| q_of((s as f64 + 0.5) * ds) / Q).collect();
    let rod = Rod::uniform(segments, len, Q / G, EI, 500.0).with_profile(&ei_factor, &mass_factor);
    let q0 = (0..=segments).flat_map(|k| [k as f64 * ds, 0.0]).collect();
    let mut w = World::new(rod, q0, 3e-4, G);
    for d in 0..4 {
        w.clamp(d, w.positions()[d]);
    }
    w.solve_static(&settings(300)).expect("the cantilever converges");
    let drop = -w.positions()[2 * segments + 1];
    // The clamp acts at the middle of its segment (σ = Δs/2), as in the uniform test.
    let (s0, l) = (0.5 * ds, len - 0.5 * ds);
    // Q(s) = ∫_s^ℓ q, the weight beyond the section, in closed form.
    let phase = |s: f64| (TAU * (s0 + s) / len).sin();
    let shear = |s: f64| Q * ((l - s) - 0.3 * len / TAU * (phase(l) - phase(s)));
    let integrate = |m0: f64| {
        let n = 2000;
        let h = l / n as f64;
        // State: θ (down), M, z (drop).
        let f = |s: f64, y: [f64; 3]| [y[1] / ei_of(s0 + s), -shear(s) * y[0].cos(), y[0].sin()];
        let mut y = [0.0, m0, 0.0];
        for i in 0..n {
            let s = i as f64 * h;
            let add = |a: [f64; 3], b: [f64; 3], k: f64| {
                [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]]
            };
            let k1 = f(s, y);
            let k2 = f(s + h / 2.0, add(y, k1, h / 2.0));
            let k3 = f(s + h / 2.0, add(y, k2, h / 2.0));
            let k4 = f(s + h, add(y, k3, h));
            for j in 0..3 {
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        y
    };
    // Bisect the root moment for a moment-free tip.
    let (mut lo, mut hi) = (0.0, shear(0.0) * l);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if integrate(m)[1] > 0.0 { hi = m } else { lo = m }
    }
    let reference = integrate(0.5 * (lo + hi))[2];
    eprintln!("non-uniform cantilever: drop {drop:.6e} m vs ODE {reference:.6e} m");
    assert!((drop / reference - 1.0).abs() < 1e-3, "drop {drop} vs {reference}");
    // The uniform strip of the same mean EI droops differently: the profile matters.
    let uniform = Rod::uniform(segments, len, Q / G, EI, 500.0);
    let mut u =
        World::new(uniform, (0..=segments).flat_map(|k| [k as f64 * ds, 0.0]).collect(), 3e-4, G);
    for d in 0..4 {
        u.clamp(d, u.positions()[d]);
    }
    u.solve_static(&settings(300)).unwrap();
    let uniform_drop = -u.positions()[2 * segments + 1];
    assert!((uniform_drop / reference - 1.0).abs() > 0.05, "{uniform_drop} vs {reference}");
}
