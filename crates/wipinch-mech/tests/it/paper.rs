//! The paper's printed numbers (the paper's Tables 1, 3, 4): Eq. 15 to the printed digit, Eq. 11, Eqs. 16–17 within
//! 1.5 % (the printed inputs were rounded).

use approx::assert_relative_eq;
use wipinch_mech::equations as eq;
use wipinch_mech::units::{Cm, GfCm2PerCm, GfPerCm2, Mu};
use wipinch_mech::{Catalogue, Feasibility, Setup};

fn specimen(name: &str) -> (GfCm2PerCm, Mu, GfPerCm2, Cm) {
    let s = Catalogue::embedded().get(name).unwrap().clone();
    (s.fabric.bending_rigidity, s.mu2_floor, s.fabric.areal_weight, s.fabric.width)
}

#[test]
fn eq15_reproduces_table1_and_table3() {
    for (name, mu2_override, printed) in [
        ("handkerchief", None, "14.8"),
        ("handkerchief", Some(1.00), "15.4"),
        ("cotton-a", None, "10.8"),
        ("cotton-b", None, "13.2"),
        ("polyester", None, "21.8"),
    ] {
        let (k, mu2, rho, _) = specimen(name);
        let mu2 = mu2_override.map_or(mu2, Mu);
        let le = eq::required_strip_length(k, mu2, rho, Cm(6.0));
        assert_eq!(format!("{:.1}", le.0), printed, "{name} μ2={}", mu2.0);
    }
}

#[test]
fn eq11_buckling_load_of_the_3cm_strip() {
    let (k, _, _, w) = specimen("handkerchief");
    assert_eq!(w, Cm(3.0));
    let p = eq::buckling_load(k, w, Cm(6.0));
    assert_eq!(format!("{:.2}", p.0), "0.14");
    // 4π²·0.043·3/36 by hand.
    assert_relative_eq!(
        p.0,
        4.0 * std::f64::consts::PI.powi(2) * 0.129 / 36.0,
        max_relative = 1e-14
    );
}

#[test]
fn eqs16_17_reproduce_the_kes_table_within_1_5_percent() {
    for (name, le_min, l_le) in
        [("kes-cotton", 28.7, 19.1), ("kes-paper", 91.8, 61.2), ("kes-film", 52.9, 35.3)]
    {
        let (k, mu2, rho, _) = specimen(name);
        assert_relative_eq!(eq::min_strip_length(k, mu2, rho).0, le_min, max_relative = 0.015);
        assert_relative_eq!(eq::optimal_pinch_length(k, mu2, rho).0, l_le, max_relative = 0.015);
    }
}

#[test]
fn eq13_flat_part_friction_balances_the_buckling_load_at_eq14_contact_length() {
    // P_f(L_c) = P (Eqs. 13, 14, 11), for any fabric.
    for s in Catalogue::embedded().specimens() {
        let f = &s.fabric;
        let lc = eq::min_contact_length(f.bending_rigidity, s.mu2_floor, f.areal_weight, Cm(6.0));
        let pf = eq::flat_part_friction(s.mu2_floor, f.areal_weight, lc, f.width);
        let p = eq::buckling_load(f.bending_rigidity, f.width, Cm(6.0));
        assert_relative_eq!(pf.0, p.0, max_relative = 1e-12);
    }
}

#[test]
fn handkerchief_report_matches_the_paper_and_is_feasible() {
    let s = Catalogue::embedded().get("handkerchief").unwrap().clone();
    let f = Feasibility::analyse(Setup::from_specimen(&s));
    assert_eq!(format!("{:.1}", f.required_strip_length.0), "14.8");
    assert!(f.feasible());
    // Eq. 9 with the paper's μ1 = 2.07, μ2 = 1.07: ratio 1.93 > 1.
    assert_relative_eq!(f.checks[0].value, 2.07 / 1.07, max_relative = 1e-12);
}
