//! Consistency of Eqs. 15–17, the pinch-length interval, the force bounds and the sensitivities.

use approx::assert_relative_eq;
use proptest::prelude::*;
use wipinch_mech::equations as eq;
use wipinch_mech::units::{Cm, Gf, GfCm2PerCm, GfPerCm2, Grams, Mu};
use wipinch_mech::{Catalogue, Feasibility, Setup, pinch_length_interval};

fn fabric() -> impl Strategy<Value = (GfCm2PerCm, Mu, GfPerCm2)> {
    (1e-3f64..5.0, 0.05f64..3.0, 1e-3f64..0.1)
        .prop_map(|(k, m, r)| (GfCm2PerCm(k), Mu(m), GfPerCm2(r)))
}

proptest! {
    #[test]
    fn le_never_below_le_min((k, mu2, rho) in fabric(), l in 0.1f64..200.0) {
        let le = eq::required_strip_length(k, mu2, rho, Cm(l)).0;
        let min = eq::min_strip_length(k, mu2, rho).0;
        prop_assert!(le >= min * (1.0 - 1e-12), "L_e({l}) = {le} < {min}");
    }

    #[test]
    fn le_at_optimal_pinch_length_is_le_min((k, mu2, rho) in fabric()) {
        let l_le = eq::optimal_pinch_length(k, mu2, rho);
        let at = eq::required_strip_length(k, mu2, rho, l_le).0;
        let min = eq::min_strip_length(k, mu2, rho).0;
        prop_assert!((at - min).abs() <= 1e-12 * min);
    }

    #[test]
    fn pinch_interval_contains_l_le_and_its_ends_need_exactly_the_strip(
        (k, mu2, rho) in fabric(), extra in 1.0001f64..5.0,
    ) {
        let min = eq::min_strip_length(k, mu2, rho).0;
        let avail = Cm(min * extra);
        let (lo, hi) = pinch_length_interval(k, mu2, rho, avail).expect("long enough");
        let l_le = eq::optimal_pinch_length(k, mu2, rho).0;
        prop_assert!(lo.0 <= l_le && l_le <= hi.0);
        for end in [lo, hi] {
            let le = eq::required_strip_length(k, mu2, rho, end).0;
            prop_assert!(le <= avail.0 * (1.0 + 1e-9) && le >= avail.0 * (1.0 - 1e-6), "{le} vs {}", avail.0);
        }
    }

    #[test]
    fn pinch_interval_is_empty_below_le_min((k, mu2, rho) in fabric(), short in 0.01f64..0.9999) {
        let min = eq::min_strip_length(k, mu2, rho).0;
        prop_assert!(pinch_length_interval(k, mu2, rho, Cm(min * short)).is_none());
    }
}

fn tight_setup() -> Setup {
    // μ1 barely above μ2 and a light finger, so a positive press force is needed.
    let mut s = Setup::from_specimen(Catalogue::embedded().get("handkerchief").unwrap());
    s.mu1 = Mu(1.10);
    s.finger_mass = Grams(0.5);
    s.strip_length = Some(Cm(20.0));
    s
}

#[test]
fn min_press_force_is_the_edge_of_the_drive_window() {
    let base = Feasibility::analyse(tight_setup());
    let fmin = base.min_press_force.expect("μ1 > μ2").0;
    assert!(fmin > 0.0, "this setup needs pressing: {fmin}");
    let with = |f: f64| {
        let mut s = tight_setup();
        s.press_force = Gf(f);
        Feasibility::analyse(s)
    };
    assert!(with(fmin * 1.001).drive_force_window.is_some());
    assert!(with(fmin * 0.999).drive_force_window.is_none());
    let (lo, hi) = with(fmin * 1.001).drive_force_window.unwrap();
    assert!(lo.0 < hi.0);
}

#[test]
fn no_press_force_helps_when_mu1_not_above_mu2() {
    let mut s = tight_setup();
    s.mu1 = Mu(1.0);
    let f = Feasibility::analyse(s);
    assert!(f.min_press_force.is_none() && f.drive_force_window.is_none() && !f.feasible());
}

#[test]
fn min_hold_force_is_the_edge_of_eq12() {
    let mut s = tight_setup();
    s.finger_mass = Grams(0.01);
    s.mu2 = Mu(0.2);
    let fmin = Feasibility::analyse(s.clone()).min_hold_force.0;
    assert!(fmin > 0.0);
    let hold_ok = |f: f64| {
        let mut t = s.clone();
        t.hold_force = Gf(f);
        Feasibility::analyse(t).checks.iter().find(|c| c.equation == "12").unwrap().ok
    };
    assert!(hold_ok(fmin * 1.001) && !hold_ok(fmin * 0.999));
}

#[test]
fn sensitivities_match_finite_differences() {
    let s = Setup::from_specimen(Catalogue::embedded().get("polyester").unwrap());
    let f = Feasibility::analyse(s.clone());
    let le = |mu2: f64, k: f64| {
        eq::required_strip_length(GfCm2PerCm(k), Mu(mu2), s.areal_weight, s.pinch_length).0
    };
    let (m, k, h) = (s.mu2.0, s.bending_rigidity.0, 1e-6);
    let d_mu = (le(m * (1.0 + h), k).ln() - le(m * (1.0 - h), k).ln()) / (2.0 * h);
    let d_k = (le(m, k * (1.0 + h)).ln() - le(m, k * (1.0 - h)).ln()) / (2.0 * h);
    assert_relative_eq!(f.sensitivity_to_mu2, d_mu, max_relative = 1e-6);
    assert_relative_eq!(f.sensitivity_to_bending_rigidity, d_k, max_relative = 1e-6);
}

#[test]
fn strip_length_check_and_interval_follow_the_available_length() {
    let mut s = Setup::from_specimen(Catalogue::embedded().get("handkerchief").unwrap());
    s.strip_length = Some(Cm(20.0));
    let f = Feasibility::analyse(s.clone());
    let c = f.checks.iter().find(|c| c.equation == "15").unwrap();
    assert!(c.ok);
    assert_relative_eq!(c.margin, 20.0 - f.required_strip_length.0, max_relative = 1e-12);
    let (lo, hi) = f.pinch_length_interval().unwrap().unwrap();
    assert!(lo.0 < 6.0 && 6.0 < hi.0);
    s.strip_length = Some(Cm(10.0)); // below L_e,min = 12.9 cm
    let f = Feasibility::analyse(s);
    assert!(!f.feasible() && f.pinch_length_interval() == Some(None));
}
