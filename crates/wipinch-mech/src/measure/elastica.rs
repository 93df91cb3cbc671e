//! The heavy inextensible elastica of a cantilever: the shape of a strip sliding off a platform
//! under its own weight, the exact relation behind ASTM D1388's 41.5° rule.
//!
//! Arc length σ from the platform edge and the tangent's angle φ(σ) below the horizontal, both
//! with lengths in units of the bending length c = (G/W)^⅓ (G flexural rigidity per width, W
//! weight per area). The moment of the overhanging part λ − σ balances the curvature:
//!
//! ```text
//!   φ″(σ) = −(λ − σ)·cos φ,   φ(0) = 0 (clamped level),   φ′(λ) = 0 (free tip)
//! ```
//!
//! shot on the edge curvature φ′(0) with RK4 and bisection. The tip sits at
//! (x, y) = ∫(cos φ, sin φ) dσ, and the chord from the edge to the tip falls at the angle
//! θ = atan(y/x) that the standard's inclined plane measures. The exact relation gives
//! λ = ℓ/c = 2.00 at θ = 41.49°; Peirce's closed form (1930) is only its approximation.

use crate::units::Deg;
use crate::{Error, OutOfRange};

/// RK4 steps over the overhang: at λ = [`MAX_RATIO`] (the longest overhang read) eight times
/// as many move the chord angle by < 1e-6° (tested), far below any reading.
const STEPS: usize = 600;
/// Bisection halvings of a bracket: 2⁻⁶⁰ of it is below f64's resolution of the root.
const HALVINGS: usize = 60;
/// The smallest overhang ratio λ = ℓ/c inverted: a chord angle of 0.0009° (a strip that
/// barely droops, which no reading of an angle resolves).
pub const MIN_RATIO: f64 = 0.05;
/// The largest overhang ratio λ = ℓ/c inverted: a chord angle of 83.9°, a strip that hangs
/// almost straight down (beyond it the angle barely tells the stiffness: 1° is 30 % of λ, and
/// the shot stiffens).
pub const MAX_RATIO: f64 = 6.0;

/// One shot with edge curvature κ₀: the tip (x, y) in units of c, and whether κ₀ was too
/// large (`Some(true)`: the curvature stays positive to the tip, or the tangent turns past the
/// vertical), too small (`Some(false)`: the curvature reaches zero before the tip) or hits the
/// tip's zero curvature exactly (`None`). The true shape has φ′ ≥ 0 and 0 ≤ φ < π/2 all along,
/// so this verdict is monotone in κ₀ where the tip curvature alone (which curls back on
/// overshooting shots of long overhangs) is not.
fn shoot(lambda: f64, edge_curvature: f64, steps: usize) -> (f64, f64, Option<bool>) {
    let h = lambda / steps as f64;
    let f = |s: f64, y: [f64; 4]| {
        let (sin, cos) = y[0].sin_cos();
        [y[1], -(lambda - s) * cos, cos, sin]
    };
    let add =
        |y: [f64; 4], k: [f64; 4], c: f64| -> [f64; 4] { std::array::from_fn(|j| y[j] + c * k[j]) };
    let mut y = [0.0, edge_curvature, 0.0, 0.0];
    for i in 0..steps {
        let s = i as f64 * h;
        let k1 = f(s, y);
        let k2 = f(s + 0.5 * h, add(y, k1, 0.5 * h));
        let k3 = f(s + 0.5 * h, add(y, k2, 0.5 * h));
        let k4 = f(s + h, add(y, k3, h));
        y = std::array::from_fn(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        if y[0] >= std::f64::consts::FRAC_PI_2 {
            return (y[2], y[3], Some(true));
        }
        if y[1] < 0.0 && i + 1 < steps {
            return (y[2], y[3], Some(false));
        }
    }
    let verdict = if y[1] > 0.0 {
        Some(true)
    } else if y[1] < 0.0 {
        Some(false)
    } else {
        None
    };
    (y[2], y[3], verdict)
}

/// The tip's position (x, y below the edge) of a heavy cantilever of overhang λ = ℓ/c, in units
/// of c. Any λ > 0: the edge curvature lies in (0, λ²/2), below the level strip's moment
/// (φ′(λ) ≥ κ₀ − λ²/2, with equality only for a level strip), which brackets the shot.
pub fn tip(lambda: f64) -> (f64, f64) {
    tip_with(lambda, STEPS)
}

fn tip_with(lambda: f64, steps: usize) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0, 0.5 * lambda * lambda);
    for _ in 0..HALVINGS {
        let mid = 0.5 * (lo + hi);
        match shoot(lambda, mid, steps).2 {
            Some(true) => hi = mid,
            Some(false) => lo = mid,
            None => (lo, hi) = (mid, mid),
        }
    }
    let (x, y, _) = shoot(lambda, 0.5 * (lo + hi), steps);
    (x, y)
}

/// The chord angle θ of the tip below the platform edge for an overhang of λ = ℓ/c bending
/// lengths (ASTM D1388's inclined-plane angle). 2.0 → 41.49°.
///
/// ```
/// let theta = wipinch_mech::measure::elastica::chord_angle(2.0);
/// assert_eq!(format!("{:.2}", theta.0), "41.49");
/// ```
pub fn chord_angle(lambda: f64) -> Deg {
    let (x, y) = tip(lambda);
    Deg::from_rad(y.atan2(x))
}

/// The overhang ratio λ = ℓ/c whose tip falls at the chord angle `theta`: the inverse of
/// [`chord_angle`] (which increases with λ), by bisection over
/// [`MIN_RATIO`, `MAX_RATIO`]. An angle outside what those ratios give (the strip barely
/// droops, or hangs down) is an [`OutOfRange`] named by `field`.
pub fn ratio_for_angle(theta: Deg, field: &str) -> Result<f64, Error> {
    let (lo_angle, hi_angle) = (chord_angle(MIN_RATIO), chord_angle(MAX_RATIO));
    if !(theta.0 > lo_angle.0 && theta.0 < hi_angle.0) {
        return Err(OutOfRange::new(
            field,
            theta.0,
            format!(
                "a chord angle in degrees between {:.4} and {:.1}: beyond it the strip hangs \
                 almost straight down (or lies level) and the angle no longer tells its \
                 stiffness; read the overhang at a plane angle within this range",
                lo_angle.0, hi_angle.0
            ),
        )
        .into());
    }
    let (mut lo, mut hi) = (MIN_RATIO, MAX_RATIO);
    for _ in 0..HALVINGS {
        let mid = 0.5 * (lo + hi);
        if chord_angle(mid).0 > theta.0 { hi = mid } else { lo = mid }
    }
    Ok(0.5 * (lo + hi))
}

/// Peirce's closed form (1930) of the overhang ratio: ℓ/c = [8·tan θ / cos(θ/2)]^⅓. Kept for
/// comparison only: it is high by 1.9 % in c at 41.5° (G by 5.7 %) and by 6 % at 67°.
pub fn peirce_ratio(theta: Deg) -> f64 {
    let t = theta.rad();
    (8.0 * t.tan() / (0.5 * t).cos()).cbrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_converged() {
        for lambda in [1.0, 3.0, MAX_RATIO] {
            let (x, y) = tip_with(lambda, STEPS);
            let (xf, yf) = tip_with(lambda, 8 * STEPS);
            let d = (y.atan2(x) - yf.atan2(xf)).to_degrees().abs();
            assert!(d < 1e-6, "λ = {lambda}: the chord angle moves {d}° with 8× the steps");
        }
    }

    #[test]
    fn inverse_round_trips() {
        for lambda in [0.3, 1.0, 2.0, 3.7, 5.9] {
            let back = ratio_for_angle(chord_angle(lambda), "angle").unwrap();
            assert!((back / lambda - 1.0).abs() < 1e-10, "{lambda}: {back}");
        }
        assert!(ratio_for_angle(Deg(90.0), "angle").is_err());
        assert!(ratio_for_angle(Deg(0.0), "angle").is_err());
    }
}
