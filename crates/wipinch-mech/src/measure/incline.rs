//! Friction from an incline: a strip of the fabric on a board of the floor material, loaded only
//! by its own weight, tilted until it slides (μs = tan θs); then μk from the highest angle at
//! which a nudged strip comes to rest (μk = tan θ_stop), or from the slide timed
//! (a = g·(sin θ − μk·cos θ)). Lowering the board while the strip slides does not give μk: the
//! speed gained above the kinetic angle carries the strip as far below it, θ_stop ≈ 2θk − θs
//! whatever the rate (24 % low in μk for μs = 1, μk = 0.77; tested).
//!
//! The strip's own weight matters: a wrinkle's foot presses about ρ·g ≈ 1 Pa, and fabric
//! friction depends on pressure (Howell's F = a·Nⁿ, n < 1): a sled of a few hundred grams
//! (≈ 0.5 kPa, ASTM D1894) measures another contact. The sled is the right test for the pads'
//! μ1 (the pads press ≈ 2.5 kPa), not for μ2.

use super::cantilever::non_negative;
use super::{Estimate, check_angle, mean_and_spread, need_readings};
use crate::units::{Deg, G_STANDARD, MmPerS2, Mu};
use crate::{Error, OutOfRange};
use serde::Serialize;

/// How the kinetic coefficient is read, if at all.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum KineticReading {
    /// Only the static coefficient.
    None,
    /// The highest angles at which a nudged strip comes to rest, the board held still:
    /// μk = tan θ_stop (the kinetic coefficient at the slide's vanishing speed).
    StopAngles(Vec<Deg>),
    /// The slide's acceleration down the board at the (mean) slide angle:
    /// μk = tan θ − a/(g·cos θ).
    Acceleration(MmPerS2),
}

/// An incline test.
#[derive(Debug, Clone, PartialEq)]
pub struct Incline {
    /// The angles at which the strip starts to slide.
    pub slide_angles: Vec<Deg>,
    /// The kinetic reading.
    pub kinetic: KineticReading,
    /// Reading error of an angle (a phone's inclinometer: 0.5–1°).
    pub angle_error: Deg,
}

/// The test worked out.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InclineReport {
    /// μs = tan θs, the mean over the readings.
    pub static_mu: Estimate<Mu>,
    /// μk, where a kinetic reading was given.
    pub kinetic_mu: Option<Estimate<Mu>>,
}

impl InclineReport {
    /// The static value's source line for a fabric file (`what`: "incline" or "sled").
    pub fn source(&self, what: &str) -> String {
        let mut s = format!("{what}, μs = tan θs, {}", self.static_mu.summary());
        if let Some(k) = &self.kinetic_mu {
            s.push_str(&format!("; μk = {:.3} ({})", k.value.0, k.summary()));
        }
        s
    }
}

/// tan of each angle, their mean and spread, and the reading error propagated: d(tan θ) =
/// sec²θ dθ, over tan θ.
fn tangents(field: &str, angles: &[Deg], error: Deg) -> Result<(f64, f64, f64), Error> {
    need_readings(field, angles.len())?;
    let mut tans = Vec::with_capacity(angles.len());
    let mut rel = 0.0;
    for (i, &a) in angles.iter().enumerate() {
        check_angle(&format!("{field} {}", i + 1), a)?;
        let t = a.rad().tan();
        rel += error.rad() / (a.rad().cos().powi(2) * t);
        tans.push(t);
    }
    let (mean, spread) = mean_and_spread(&tans);
    Ok((mean, spread, rel / angles.len() as f64))
}

/// `mu` within [`Mu::RANGE`], or an error naming `field`.
fn in_range(field: &str, mu: f64) -> Result<Mu, Error> {
    let (min, max) = Mu::RANGE;
    if (min..=max).contains(&mu) {
        Ok(Mu(mu))
    } else {
        Err(OutOfRange::new(field, mu, format!("a friction coefficient between {min} and {max}"))
            .into())
    }
}

impl Incline {
    /// Works out the coefficients. Errors: no slide angle, an angle outside 0–90°, a stop
    /// angle above the slide angle (μk > μs), an acceleration beyond the slope's g·sin θ, or a
    /// coefficient outside [`Mu::RANGE`].
    pub fn evaluate(&self) -> Result<InclineReport, Error> {
        non_negative("angle reading error [deg]", self.angle_error.0)?;
        let (mu_s, spread, reading) =
            tangents("slide angle [deg]", &self.slide_angles, self.angle_error)?;
        let static_mu = Estimate::new(
            in_range("μs from the slide angles", mu_s)?,
            spread,
            reading,
            0.0,
            self.slide_angles.len(),
        );
        let kinetic_mu = match &self.kinetic {
            KineticReading::None => None,
            KineticReading::StopAngles(stops) => {
                let (mu_k, spread, reading) =
                    tangents("stop angle [deg]", stops, self.angle_error)?;
                if mu_k > mu_s {
                    return Err(OutOfRange::new(
                        "μk from the stop angles",
                        mu_k,
                        format!(
                            "at most μs = {mu_s:.3} from the slide angles (a slide stops at a \
                             lower angle than it starts)"
                        ),
                    )
                    .into());
                }
                Some(Estimate::new(
                    in_range("μk from the stop angles", mu_k)?,
                    spread,
                    reading,
                    0.0,
                    stops.len(),
                ))
            }
            KineticReading::Acceleration(a) => {
                let n = self.slide_angles.len() as f64;
                let theta = self.slide_angles.iter().map(|d| d.rad()).sum::<f64>() / n;
                let g_cos = G_STANDARD * theta.cos();
                let mu_k = theta.tan() - a.m_per_s2() / g_cos;
                if mu_k <= 0.0 {
                    return Err(OutOfRange::new(
                        "slide acceleration [mm/s2]",
                        a.0,
                        format!(
                            "below g·sin θ = {:.0} mm/s2 at the slide angle (a free slide)",
                            1e3 * G_STANDARD * theta.sin()
                        ),
                    )
                    .into());
                }
                // dμk/dθ = sec²θ − a·sin θ/(g cos²θ), the angle's error propagated.
                let d = (1.0 / theta.cos().powi(2)
                    - a.m_per_s2() * theta.sin() / (g_cos * theta.cos()))
                .abs();
                let reading = d * self.angle_error.rad() / mu_k;
                Some(Estimate::new(
                    in_range("μk from the slide acceleration", mu_k)?,
                    0.0,
                    reading,
                    0.0,
                    1,
                ))
            }
        };
        Ok(InclineReport { static_mu, kinetic_mu })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_coefficient_is_the_tangent() {
        let t = Incline {
            slide_angles: vec![Deg(44.0), Deg(46.0)],
            kinetic: KineticReading::StopAngles(vec![Deg(38.0)]),
            angle_error: Deg(0.0),
        };
        let r = t.evaluate().unwrap();
        let mean = (44.0_f64.to_radians().tan() + 46.0_f64.to_radians().tan()) / 2.0;
        assert!((r.static_mu.value.0 - mean).abs() < 1e-15);
        assert!((r.kinetic_mu.unwrap().value.0 - 38.0_f64.to_radians().tan()).abs() < 1e-15);
    }

    #[test]
    fn a_stop_above_the_slide_is_refused() {
        let t = Incline {
            slide_angles: vec![Deg(30.0)],
            kinetic: KineticReading::StopAngles(vec![Deg(35.0)]),
            angle_error: Deg(1.0),
        };
        assert!(t.evaluate().unwrap_err().to_string().contains("μk"));
    }
}
