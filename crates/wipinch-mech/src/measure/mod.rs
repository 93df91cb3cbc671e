//! Measuring a fabric without a KES machine: a ruler, a scale and a board that tilts (ASTM
//! D1388 cantilever, an incline, weighing), each reading turned into a catalogue value with its
//! uncertainty and a line saying where it came from.
//!
//! Every estimate combines two parts of its uncertainty, as coefficients of variation: the
//! readings' spread (the standard error of their mean, s/√n, from two readings on) and the
//! stated reading errors propagated through the formula. The reading errors are not divided by
//! √n: a ruler's offset or a mis-set plane is shared by every reading.

pub mod cantilever;
pub mod elastica;
pub mod incline;
pub mod photo;
pub mod weigh;

pub use cantilever::{Cantilever, CantileverReading, CantileverReport};
pub use incline::{Incline, InclineReport, KineticReading};
pub use photo::{Profile, ProfileReport};
pub use weigh::{Cut, Stack, Weighing};

use serde::Serialize;

/// A measured value with its relative uncertainty and how many readings it averages.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate<T> {
    /// The value (the mean of the readings' values).
    pub value: T,
    /// Its relative uncertainty, √(spread² + reading² + input²) (a fraction: 0.06 = ±6 %).
    pub cv: f64,
    /// The readings' spread as the standard error of their mean over the mean (0 for one
    /// reading, whose spread is unknown; for a photo, its shape's and its tip's disagreement).
    pub spread_cv: f64,
    /// The stated reading errors (ruler, protractor, scale) propagated, as a fraction.
    pub reading_cv: f64,
    /// The uncertainty carried in from another measured input (ρ for the cantilever), as a
    /// fraction; 0 where there is none.
    pub input_cv: f64,
    /// How many readings the value averages.
    pub readings: usize,
}

impl<T> Estimate<T> {
    /// Combines the parts into one estimate.
    fn new(value: T, spread_cv: f64, reading_cv: f64, input_cv: f64, readings: usize) -> Self {
        let cv = (spread_cv * spread_cv + reading_cv * reading_cv + input_cv * input_cv).sqrt();
        Self { value, cv, spread_cv, reading_cv, input_cv, readings }
    }

    /// `"N readings, ±X %"`, the tail of a value's source line.
    pub fn summary(&self) -> String {
        let n = self.readings;
        format!("{n} reading{}, ±{:.1} %", if n == 1 { "" } else { "s" }, 100.0 * self.cv)
    }
}

/// The mean of `values` and the standard error of that mean over the mean (0 for fewer than two
/// values).
fn mean_and_spread(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt() / mean.abs())
}

/// Every reading's angle strictly between 0° and 90°, or an [`crate::OutOfRange`] naming it.
fn check_angle(field: &str, a: crate::units::Deg) -> Result<(), crate::Error> {
    if a.0 > 0.0 && a.0 < 90.0 {
        Ok(())
    } else {
        Err(crate::OutOfRange::new(field, a.0, "an angle in degrees above 0 and below 90").into())
    }
}

/// At least one reading, or an error naming what is missing.
fn need_readings(field: &str, n: usize) -> Result<(), crate::Error> {
    if n == 0 {
        Err(crate::OutOfRange::new(field, 0.0, "at least one reading").into())
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn spread_is_the_standard_error_of_the_mean() {
        let (m, s) = super::mean_and_spread(&[1.0, 2.0, 3.0]);
        assert_eq!(m, 2.0);
        assert!((s - (1.0_f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(super::mean_and_spread(&[4.0]), (4.0, 0.0));
    }
}
