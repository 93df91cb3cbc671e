//! Bending rigidity from the cantilever test (ASTM D1388, option A, at any plane angle): the
//! exact heavy elastica turns each (overhang, chord angle) reading into the bending length c,
//! and K′ = G = W·c³.

use super::{Estimate, check_angle, elastica, mean_and_spread, need_readings};
use crate::units::{Cm, Deg, GfCm2PerCm, GfPerCm2, Quantity};
use crate::{Error, OutOfRange};
use serde::Serialize;

/// The half-width of the angle step of the numerical derivative dλ/dθ \[deg\]: the inverse is
/// smooth on this scale, and its error (~h²) is far below the stated reading error it scales.
const ANGLE_STEP_DEG: f64 = 0.01;

/// One reading: how far the strip overhangs the platform edge when its tip touches the plane,
/// and the plane's angle below the platform (41.5° in the standard).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CantileverReading {
    /// Overhang ℓ, along the strip from the platform edge to the tip.
    pub overhang: Cm,
    /// Chord angle θ of the plane below the horizontal.
    pub angle: Deg,
}

/// A cantilever test: its readings (both faces, both ends, as the standard asks) and what it
/// needs to turn them into K′.
#[derive(Debug, Clone, PartialEq)]
pub struct Cantilever {
    /// The readings.
    pub readings: Vec<CantileverReading>,
    /// Areal weight W of the fabric (weigh it: [`super::Weighing`]).
    pub areal_weight: GfPerCm2,
    /// Relative uncertainty of W (0.02 = ±2 %), carried into K′ one to one.
    pub areal_weight_cv: f64,
    /// Reading error of an overhang (a ruler: 1 mm).
    pub length_error: Cm,
    /// Reading error of the plane's angle (a protractor or phone: 0.5–1°).
    pub angle_error: Deg,
    /// The strip's cut length, if given: no overhang may exceed it.
    pub strip_length: Option<Cm>,
}

/// One reading worked out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReadingResult {
    /// The reading.
    pub reading: CantileverReading,
    /// ℓ/c of the exact heavy elastica at the reading's angle.
    pub overhang_ratio: f64,
    /// Bending length c = ℓ/(ℓ/c).
    pub bending_length: Cm,
    /// K′ = W·c³.
    pub bending_rigidity: GfCm2PerCm,
    /// K′ by Peirce's closed form, for comparison.
    pub peirce_bending_rigidity: GfCm2PerCm,
    /// The stated reading errors propagated into this reading's K′, as a fraction.
    pub reading_cv: f64,
}

/// The test worked out: each reading and their mean with its uncertainty.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CantileverReport {
    /// Each reading, in order.
    pub readings: Vec<ReadingResult>,
    /// K′, the mean of the readings' values.
    pub bending_rigidity: Estimate<GfCm2PerCm>,
    /// K′ by Peirce's closed form (the mean of the readings'), for comparison.
    pub peirce_bending_rigidity: GfCm2PerCm,
}

impl CantileverReport {
    /// The value's source line for a fabric file.
    pub fn source(&self) -> String {
        format!(
            "cantilever (ASTM D1388 option A, exact heavy elastica), {}",
            self.bending_rigidity.summary()
        )
    }
}

impl Cantilever {
    /// Works out every reading and their mean. Errors: no reading, an angle outside 0–90° (or
    /// one the elastica cannot tell: level or hanging), an overhang longer than the strip, a
    /// K′ outside its physical range, a negative or non-finite reading error or ρ uncertainty.
    pub fn evaluate(&self) -> Result<CantileverReport, Error> {
        need_readings("cantilever readings", self.readings.len())?;
        non_negative("areal weight uncertainty", self.areal_weight_cv)?;
        non_negative("length reading error [cm]", self.length_error.0)?;
        non_negative("angle reading error [deg]", self.angle_error.0)?;
        let mut results = Vec::with_capacity(self.readings.len());
        for (i, &r) in self.readings.iter().enumerate() {
            results.push(self.reading(i + 1, r)?);
        }
        let values: Vec<f64> = results.iter().map(|r| r.bending_rigidity.0).collect();
        let (mean, spread) = mean_and_spread(&values);
        let (min, max) = GfCm2PerCm::RANGE;
        if !(min..=max).contains(&mean) {
            return Err(OutOfRange::new(
                "bending rigidity from the cantilever [gf*cm2/cm]",
                mean,
                format!(
                    "between {min:e} and {max:e} (check the areal weight and the overhangs' unit)"
                ),
            )
            .into());
        }
        let n = results.len() as f64;
        let reading_cv = results.iter().map(|r| r.reading_cv).sum::<f64>() / n;
        let peirce = results.iter().map(|r| r.peirce_bending_rigidity.0).sum::<f64>() / n;
        Ok(CantileverReport {
            bending_rigidity: Estimate::new(
                GfCm2PerCm(mean),
                spread,
                reading_cv,
                self.areal_weight_cv,
                results.len(),
            ),
            readings: results,
            peirce_bending_rigidity: GfCm2PerCm(peirce),
        })
    }

    fn reading(&self, i: usize, r: CantileverReading) -> Result<ReadingResult, Error> {
        let angle_field = format!("cantilever reading {i}: angle [deg]");
        check_angle(&angle_field, r.angle)?;
        if let Some(strip) = self.strip_length
            && r.overhang.0 > strip.0
        {
            return Err(OutOfRange::new(
                format!("cantilever reading {i}: overhang [cm]"),
                r.overhang.0,
                format!("at most the strip's length, {} cm", strip.0),
            )
            .into());
        }
        let lambda = elastica::ratio_for_angle(r.angle, &angle_field)?;
        let c = r.overhang.0 / lambda;
        let w = self.areal_weight.0;
        // dλ/dθ by a central difference, one-sided at the edges of what the elastica inverts.
        let step = ANGLE_STEP_DEG;
        let at = |a: f64| elastica::ratio_for_angle(Deg(a), &angle_field);
        let slope = match (at(r.angle.0 + step), at(r.angle.0 - step)) {
            (Ok(up), Ok(down)) => (up - down) / (2.0 * step),
            (Ok(up), Err(_)) => (up - lambda) / step,
            (Err(_), Ok(down)) => (lambda - down) / step,
            (Err(e), Err(_)) => return Err(e),
        };
        // G = W ℓ³/λ(θ)³: d ln G = 3 dℓ/ℓ − 3 (dλ/dθ)/λ dθ.
        let from_length = 3.0 * self.length_error.0 / r.overhang.0;
        let from_angle = 3.0 * slope / lambda * self.angle_error.0;
        let peirce_c = r.overhang.0 / elastica::peirce_ratio(r.angle);
        Ok(ReadingResult {
            reading: r,
            overhang_ratio: lambda,
            bending_length: Cm(c),
            bending_rigidity: GfCm2PerCm(w * c.powi(3)),
            peirce_bending_rigidity: GfCm2PerCm(w * peirce_c.powi(3)),
            reading_cv: from_length.hypot(from_angle),
        })
    }
}

/// `v` ≥ 0 and finite, or an [`OutOfRange`] named by `field`.
pub(super) fn non_negative(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(OutOfRange::new(field, v, "a finite number, 0 or more").into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test(readings: &[(f64, f64)]) -> Cantilever {
        Cantilever {
            readings: readings
                .iter()
                .map(|&(l, a)| CantileverReading { overhang: Cm(l), angle: Deg(a) })
                .collect(),
            areal_weight: GfPerCm2(0.01),
            areal_weight_cv: 0.0,
            length_error: Cm(0.1),
            angle_error: Deg(0.5),
            strip_length: None,
        }
    }

    #[test]
    fn the_standard_angle_gives_half_the_overhang() {
        // ℓ/c = 2.00 at 41.5°: c = 2.1 cm, K′ = 0.01 · 2.1³.
        let r = test(&[(4.2, 41.49)]).evaluate().unwrap();
        let k = r.bending_rigidity.value.0;
        assert!((k / (0.01 * 2.1_f64.powi(3)) - 1.0).abs() < 2e-3, "{k}");
        // Peirce's form is high by ≈ 5.7 % in G here.
        let p = r.peirce_bending_rigidity.0 / k - 1.0;
        assert!((p - 0.057).abs() < 0.005, "Peirce {p}");
        // One reading: no spread; 3·(0.1/4.2) and the angle term.
        assert_eq!(r.bending_rigidity.spread_cv, 0.0);
        assert!(r.bending_rigidity.reading_cv > 3.0 * 0.1 / 4.2);
    }

    #[test]
    fn an_overhang_longer_than_the_strip_is_refused() {
        let mut t = test(&[(4.2, 41.5)]);
        t.strip_length = Some(Cm(4.0));
        let e = t.evaluate().unwrap_err().to_string();
        assert!(e.contains("overhang") && e.contains("4.2") && e.contains("strip"), "{e}");
    }
}
