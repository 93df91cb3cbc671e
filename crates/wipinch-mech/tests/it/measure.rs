//! `measure`: the heavy elastica against an independent solution, the inversions and the fabric
//! file's measured values read back.

use wipinch_mech::measure::elastica::{chord_angle, peirce_ratio, ratio_for_angle};
use wipinch_mech::measure::{
    Cantilever, CantileverReading, Cut, Incline, KineticReading, Weighing,
};
use wipinch_mech::units::{Cm, Deg, GfPerCm2, Grams};
use wipinch_mech::{Catalogue, Measured};

/// ASTM D1388's exact relation, chord angle of the tip vs ℓ/c (fabric-measurement notes).
const TABLE: [(f64, f64); 6] =
    [(1.0, 7.10), (1.5, 22.18), (1.8, 33.91), (2.0, 41.49), (2.5, 56.89), (3.0, 66.96)];

/// The heavy elastica φ″ = −(λ − σ) cos φ, φ(0) = 0, φ′(λ) = 0 as a boundary-value problem on
/// its own: second-order finite differences on N intervals (a mirrored node for the free end),
/// Newton's method with a tridiagonal solve, the load ramped in four steps, the tip by the
/// trapezoidal rule. No shooting, no RK4: independent of the library's method.
fn finite_difference_chord(lambda: f64, n: usize) -> f64 {
    let h = lambda / n as f64;
    let mut phi = vec![0.0_f64; n + 1];
    for load in [0.25, 0.5, 0.75, 1.0] {
        for _ in 0..50 {
            // Residual r_i and Jacobian (a_i, b_i, c_i) for the unknowns φ_1..φ_N.
            let m = n;
            let (mut a, mut b, mut c, mut r) =
                (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
            for i in 1..=n {
                let s = i as f64 * h;
                let next = if i == n { phi[n - 1] } else { phi[i + 1] };
                let q = load * (lambda - s);
                r[i - 1] = (next - 2.0 * phi[i] + phi[i - 1]) / (h * h) + q * phi[i].cos();
                b[i - 1] = -2.0 / (h * h) - q * phi[i].sin();
                a[i - 1] = if i == n { 2.0 / (h * h) } else { 1.0 / (h * h) };
                c[i - 1] = 1.0 / (h * h);
            }
            // Thomas algorithm for J·δ = −r (a: sub-diagonal, c: super-diagonal).
            let mut cp = vec![0.0; m];
            let mut dp = vec![0.0; m];
            cp[0] = c[0] / b[0];
            dp[0] = -r[0] / b[0];
            for k in 1..m {
                let den = b[k] - a[k] * cp[k - 1];
                cp[k] = c[k] / den;
                dp[k] = (-r[k] - a[k] * dp[k - 1]) / den;
            }
            let mut delta = vec![0.0; m];
            delta[m - 1] = dp[m - 1];
            for k in (0..m - 1).rev() {
                delta[k] = dp[k] - cp[k] * delta[k + 1];
            }
            let mut biggest = 0.0_f64;
            for k in 0..m {
                phi[k + 1] += delta[k];
                biggest = biggest.max(delta[k].abs());
            }
            if biggest < 1e-13 {
                break;
            }
        }
    }
    let (mut x, mut y) = (0.0, 0.0);
    for i in 0..n {
        x += 0.5 * h * (phi[i].cos() + phi[i + 1].cos());
        y += 0.5 * h * (phi[i].sin() + phi[i + 1].sin());
    }
    y.atan2(x).to_degrees()
}

/// The finite-difference chord, Richardson-extrapolated from N and 2N (its error is O(h²)).
fn reference_chord(lambda: f64) -> f64 {
    let (coarse, fine) =
        (finite_difference_chord(lambda, 1000), finite_difference_chord(lambda, 2000));
    (4.0 * fine - coarse) / 3.0
}

#[test]
fn heavy_elastica_table_matches_an_independent_finite_difference_solution() {
    for (lambda, table) in TABLE {
        let reference = reference_chord(lambda);
        let ours = chord_angle(lambda).0;
        // The table is rounded to 0.01°; the two methods agree far closer.
        assert!(
            (reference - table).abs() <= 0.005 + 1e-9,
            "ℓ/c = {lambda}: FD {reference}° vs table {table}°"
        );
        assert!(
            (ours - reference).abs() < 1e-5,
            "ℓ/c = {lambda}: shooting {ours}° vs FD {reference}°"
        );
        // And back: the angle gives its ratio.
        let back = ratio_for_angle(Deg(reference), "angle").unwrap();
        assert!((back / lambda - 1.0).abs() < 1e-5, "{lambda}: {back}");
    }
}

#[test]
fn peirce_is_high_as_the_notes_say() {
    // Peirce's c is high by 0.2 % at 7°, 1.9 % at 41.5° and 6.2 % at 67° (G: +5.7 %, +19.7 %).
    for (lambda, theta, high) in [(1.0, 7.10, 0.002), (2.0, 41.49, 0.019), (3.0, 66.96, 0.062)] {
        let c_exact = 1.0 / lambda;
        let c_peirce = 1.0 / peirce_ratio(Deg(theta));
        assert!(
            (c_peirce / c_exact - 1.0 - high).abs() < 0.0015,
            "{theta}°: {}",
            c_peirce / c_exact
        );
    }
}

#[test]
fn cantilever_readings_give_the_rigidity_they_were_built_from() {
    // A fabric of K′ = 0.05, ρ = 0.012: c = (K′/ρ)^⅓; readings at several angles built from the
    // independent table give K′ back.
    let (k, rho) = (0.05_f64, 0.012_f64);
    let c = (k / rho).cbrt();
    let readings: Vec<_> = TABLE
        .iter()
        .map(|&(lambda, theta)| CantileverReading { overhang: Cm(lambda * c), angle: Deg(theta) })
        .collect();
    let test = Cantilever {
        readings,
        areal_weight: GfPerCm2(rho),
        areal_weight_cv: 0.02,
        length_error: Cm(0.1),
        angle_error: Deg(0.5),
        strip_length: None,
    };
    let r = test.evaluate().unwrap();
    for one in &r.readings {
        // The table's 0.005° rounding moves K′ by < 0.2 % at 1.0 (steepest) and less elsewhere.
        assert!((one.bending_rigidity.0 / k - 1.0).abs() < 2e-3, "{one:?}");
    }
    let e = r.bending_rigidity;
    assert_eq!(e.readings, 6);
    assert_eq!(e.input_cv, 0.02);
    assert!(
        (e.cv - (e.spread_cv.powi(2) + e.reading_cv.powi(2) + 0.02_f64.powi(2)).sqrt()).abs()
            < 1e-15
    );
    // 1° near 41.5° moves G by about 4 % (the notes).
    let one_degree = Cantilever {
        readings: vec![CantileverReading { overhang: Cm(2.0 * c), angle: Deg(41.49) }],
        length_error: Cm(0.0),
        angle_error: Deg(1.0),
        ..test
    };
    let u = one_degree.evaluate().unwrap().bending_rigidity.reading_cv;
    assert!((0.03..0.05).contains(&u), "1° at 41.5°: {u}");
}

#[test]
fn bad_readings_name_the_value_and_what_is_allowed() {
    let test = |angle: f64, overhang: f64| Cantilever {
        readings: vec![CantileverReading { overhang: Cm(overhang), angle: Deg(angle) }],
        areal_weight: GfPerCm2(0.01),
        areal_weight_cv: 0.0,
        length_error: Cm(0.1),
        angle_error: Deg(0.5),
        strip_length: Some(Cm(10.0)),
    };
    for (angle, overhang, names) in [
        (95.0, 4.0, ["angle", "95", "90"]),
        (89.0, 4.0, ["angle", "89", "83.9"]),
        (41.5, 12.0, ["overhang", "12", "strip"]),
    ] {
        let e = test(angle, overhang).evaluate().unwrap_err().to_string();
        for n in names {
            assert!(e.contains(n), "{e} should name {n}");
        }
    }
}

#[test]
fn incline_and_weighing_reproduce_their_formulas() {
    let r = Incline {
        slide_angles: vec![Deg(44.0)],
        kinetic: KineticReading::Acceleration("500mm/s2".parse().unwrap()),
        angle_error: Deg(1.0),
    }
    .evaluate()
    .unwrap();
    let t = 44.0_f64.to_radians();
    assert!((r.static_mu.value.0 - t.tan()).abs() < 1e-15);
    let mu_k = t.tan() - 0.5 / (9.80665 * t.cos());
    assert!((r.kinetic_mu.unwrap().value.0 - mu_k).abs() < 1e-12);
    // d tan θ / tan θ = dθ / (sin θ cos θ): 1° at 44° is 3.5 %.
    assert!((r.static_mu.reading_cv - 1.0_f64.to_radians() / (t.sin() * t.cos())).abs() < 1e-12);
    let w = Weighing {
        mass: Grams(3.1),
        cut: Cut::Area { area_cm2: 100.0 },
        scale_error: Grams(0.0),
        length_error: Cm(0.0),
    };
    assert_eq!(w.areal_weight().unwrap().value, GfPerCm2(0.031));
}

#[test]
fn measured_values_round_trip_through_a_fabric_file() {
    let mut cat = Catalogue::embedded();
    let mut s = cat.get("cotton-a").unwrap().clone();
    s.fabric.name = "my-towel".into();
    s.measured.bending_rigidity_gf_cm2_per_cm =
        Some(Measured { cv: 0.061, source: "cantilever, 4 readings, ±6.1 %".into() });
    s.measured.mu2_floor_kinetic = Some(0.8);
    cat.upsert(s.clone());
    let text = cat.to_toml();
    let back = Catalogue::from_toml(&text, None).unwrap();
    assert_eq!(back, cat);
    assert_eq!(back.get("my-towel").unwrap(), &s);
    // The paper's specimens write no [fabric.measured] table; a file without one still reads.
    assert_eq!(text.matches("[fabric.measured]").count(), 1, "{text}");
    // A cv that `sweep` could not draw is refused, naming the key.
    let bad = text.replace("cv = 0.061", "cv = 0.5");
    let e = Catalogue::from_toml(&bad, None).unwrap_err().to_string();
    assert!(e.contains("measured.bending_rigidity_gf_cm2_per_cm.cv") && e.contains("0.5"), "{e}");
    // An unknown key inside it is refused as everywhere else.
    let unknown = text.replace("cv = 0.061", "cv = 0.061\nspread = 1");
    assert!(Catalogue::from_toml(&unknown, None).is_err());
}

/// A strip sliding down a board as one body with Coulomb friction (μs to start, μk while it
/// slides), integrated here on its own (semi-implicit Euler, 10 µs): the board at `angle(t)`
/// [rad], the strip starting at speed `v0` [m/s]. Returns the angle when it comes to rest, or
/// `None` if it still slides after `t_max` seconds.
fn slide(mu_k: f64, v0: f64, angle: impl Fn(f64) -> f64, t_max: f64) -> Option<f64> {
    let (g, dt) = (9.80665, 1e-5);
    let (mut v, mut t) = (v0, 0.0);
    while t < t_max {
        let th = angle(t);
        v += g * (th.sin() - mu_k * th.cos()) * dt;
        t += dt;
        if v <= 0.0 {
            return Some(th);
        }
    }
    None
}

#[test]
fn the_stop_angle_of_a_nudged_strip_gives_mu_k_and_a_lowered_board_does_not() {
    let (mu_s, mu_k) = (1.0_f64, 0.77_f64);
    // The protocol `measure incline --stop-angle` asks for: the board held at an angle below
    // the slide angle, the strip nudged (1 cm/s); the highest angle at which it comes to rest
    // within 2 s (a strip that stops slower reads as sliding on: μk comes out low by the
    // deceleration one waits for, 0.1 % here), on a 0.05° grid.
    let stop = (0..1800)
        .map(|i| (i as f64 * 0.05).to_radians())
        .filter(|&th| slide(mu_k, 0.01, |_| th, 2.0).is_some())
        .fold(0.0_f64, f64::max);
    let r = Incline {
        slide_angles: vec![Deg::from_rad(mu_s.atan())],
        kinetic: KineticReading::StopAngles(vec![Deg::from_rad(stop)]),
        angle_error: Deg(0.0),
    }
    .evaluate()
    .unwrap();
    let k = r.kinetic_mu.unwrap().value.0;
    assert!((k / mu_k - 1.0).abs() < 0.005, "nudged: μk {k} vs {mu_k}");
    // Lowering the board from the slide angle while the strip slides is not that: the speed it
    // gains above the kinetic angle carries it as far below, θ_stop ≈ 2θk − θs, whatever the
    // rate — tan θ_stop is 24 % low here.
    for deg_per_s in [1.0, 5.0] {
        let w = f64::to_radians(deg_per_s);
        let lowered = slide(mu_k, 0.0, |t| mu_s.atan() - w * t, 600.0).unwrap();
        let symmetric = 2.0 * mu_k.atan() - mu_s.atan();
        assert!((lowered - symmetric).abs() < 0.1_f64.to_radians(), "{deg_per_s}°/s: {lowered}");
        assert!(lowered.tan() / mu_k - 1.0 < -0.2);
    }
}
