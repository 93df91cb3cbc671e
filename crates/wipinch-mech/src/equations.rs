//! The paper's equations 6–17 (Shibata & Hirai 2016, §3), one function each, in paper units.
//!
//! Forces are in gf, lengths in cm, areal weight ρ in gf/cm² (the paper's g/cm² read as weight)
//! and K′ in gf·cm²/cm, so no factor g appears: a mass of m grams weighs m gf.

use crate::units::{Cm, Gf, GfCm2PerCm, GfPerCm2, Grams, Mu};
use std::f64::consts::PI;

/// Eq. 6 — maximum static friction between finger i's pad and the fabric:
/// `F_a = μ1 (m1 g + F_N)`.
pub fn pad_friction_limit(mu1: Mu, finger_mass: Grams, press: Gf) -> Gf {
    Gf(mu1.0 * (finger_mass.weight().0 + press.0))
}

/// Eq. 7 — maximum static friction between the dragged fabric and the floor:
/// `F_b = μ2 (m1 g + m2 g + F_N)`.
pub fn floor_friction_limit(mu2: Mu, finger_mass: Grams, fabric_mass: Grams, press: Gf) -> Gf {
    Gf(mu2.0 * (finger_mass.weight().0 + fabric_mass.weight().0 + press.0))
}

/// Eq. 8 — finger i drags the cloth without slipping on it while the cloth slips on the floor:
/// `F_a > F_H > F_b`.
pub fn wiping_drive_ok(pad_limit: Gf, drive: Gf, floor_limit: Gf) -> bool {
    pad_limit.0 > drive.0 && drive.0 > floor_limit.0
}

/// Eq. 9 — the friction ratio needed for wiping: `μ1/μ2 > 1 + m2 g / (m1 g + F_N)`.
/// Returns the right-hand side (the required ratio).
pub fn required_friction_ratio(finger_mass: Grams, fabric_mass: Grams, press: Gf) -> f64 {
    1.0 + fabric_mass.weight().0 / (finger_mass.weight().0 + press.0)
}

/// Eq. 10 — the drive must also beat the buckling load: `F_H > P + F_b`. Returns `P + F_b`.
pub fn drive_lower_bound(buckling: Gf, floor_limit: Gf) -> Gf {
    Gf(buckling.0 + floor_limit.0)
}

/// Eq. 11 — buckling load of the wrinkle as a uniform beam clamped at both ends:
/// `P = 4π² K / L²` with `K = K′ w`.
///
/// ```
/// use wipinch_mech::{equations::buckling_load, units::*};
/// // Table 1 handkerchief, 3 cm strip, L = 6 cm: P ≈ 0.14 gf.
/// let p = buckling_load(GfCm2PerCm(0.043), Cm(3.0), Cm(6.0));
/// assert_eq!(format!("{:.2}", p.0), "0.14");
/// ```
pub fn buckling_load(k_prime: GfCm2PerCm, width: Cm, pinch_length: Cm) -> Gf {
    let k = k_prime.times_width(width).0;
    Gf(4.0 * PI * PI * k / (pinch_length.0 * pinch_length.0))
}

/// Eq. 12 — finger j holds its end if `P < μ2 (m1 g + m2 g + F_Nj)`. Returns the right-hand side,
/// the holding friction available.
pub fn holding_friction(mu2: Mu, finger_mass: Grams, fabric_mass: Grams, hold: Gf) -> Gf {
    Gf(mu2.0 * (finger_mass.weight().0 + fabric_mass.weight().0 + hold.0))
}

/// Eq. 13 — friction available from a flat contact part of length `L_c`: `P_f = μ2 ρ L_c w`.
pub fn flat_part_friction(mu2: Mu, areal_weight: GfPerCm2, contact_length: Cm, width: Cm) -> Gf {
    Gf(mu2.0 * areal_weight.0 * contact_length.0 * width.0)
}

/// Eq. 14 — the residual wrinkle stands if `P_f ≥ P`, i.e. `L_c ≥ 4π² K′ / (μ2 ρ L²)`.
/// Returns the smallest contact length on each side.
pub fn min_contact_length(k_prime: GfCm2PerCm, mu2: Mu, areal_weight: GfPerCm2, l: Cm) -> Cm {
    Cm(4.0 * PI * PI * k_prime.0 / (mu2.0 * areal_weight.0 * l.0 * l.0))
}

/// Eq. 15 — the strip length needed: `L_e = 2 L_c + L ≥ 8π² K′ / (μ2 ρ L²) + L`.
///
/// ```
/// use wipinch_mech::{equations::required_strip_length, units::*};
/// // Table 1 handkerchief, L = 6 cm: L_e ≥ 14.8 cm.
/// let le = required_strip_length(GfCm2PerCm(0.043), Mu(1.07), GfPerCm2(0.010), Cm(6.0));
/// assert_eq!(format!("{:.1}", le.0), "14.8");
/// ```
pub fn required_strip_length(k_prime: GfCm2PerCm, mu2: Mu, areal_weight: GfPerCm2, l: Cm) -> Cm {
    Cm(2.0 * min_contact_length(k_prime, mu2, areal_weight, l).0 + l.0)
}

/// The cube root `∛(2π² K′ / (μ2 ρ))` shared by Eqs. 16 and 17 (a length).
fn optimum_scale(k_prime: GfCm2PerCm, mu2: Mu, areal_weight: GfPerCm2) -> f64 {
    (2.0 * PI * PI * k_prime.0 / (mu2.0 * areal_weight.0)).cbrt()
}

/// Eq. 16 — the minimum of `L_e(L)` over `L > 0`: `L_e,min = 3 ∛(2π² K′ / (μ2 ρ))`.
pub fn min_strip_length(k_prime: GfCm2PerCm, mu2: Mu, areal_weight: GfPerCm2) -> Cm {
    Cm(3.0 * optimum_scale(k_prime, mu2, areal_weight))
}

/// Eq. 17 — the pinch length at which `L_e` is smallest: `L_le = 2 ∛(2π² K′ / (μ2 ρ))`.
pub fn optimal_pinch_length(k_prime: GfCm2PerCm, mu2: Mu, areal_weight: GfPerCm2) -> Cm {
    Cm(2.0 * optimum_scale(k_prime, mu2, areal_weight))
}
