//! Areal weight from weighing a cut piece of known area (ASTM D3776), and thickness from a
//! caliper on a stack of layers.

use super::Estimate;
use super::cantilever::non_negative;
use crate::units::{Cm, GfPerCm2, Grams, Mm, Quantity};
use crate::{Error, OutOfRange};
use serde::Serialize;

/// The piece that was cut and weighed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cut {
    /// A rectangle measured with a ruler: each side carries the length reading error.
    Rectangle {
        /// One side.
        length: Cm,
        /// The other side.
        width: Cm,
    },
    /// An area known otherwise (a template): read as a square for its reading error.
    Area {
        /// The area \[cm²\].
        area_cm2: f64,
    },
}

impl Cut {
    /// The area \[cm²\].
    pub fn area_cm2(self) -> f64 {
        match self {
            Cut::Rectangle { length, width } => length.0 * width.0,
            Cut::Area { area_cm2 } => area_cm2,
        }
    }

    /// The relative error of the area from a length reading error `e` on each side.
    fn area_cv(self, e: Cm) -> f64 {
        match self {
            Cut::Rectangle { length, width } => (e.0 / length.0).hypot(e.0 / width.0),
            Cut::Area { area_cm2 } => std::f64::consts::SQRT_2 * e.0 / area_cm2.sqrt(),
        }
    }
}

/// A weighing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weighing {
    /// The piece's mass.
    pub mass: Grams,
    /// The piece.
    pub cut: Cut,
    /// The scale's reading error (a kitchen scale: 0.1 g; a letter scale: 0.01 g).
    pub scale_error: Grams,
    /// The ruler's reading error on each side (1 mm).
    pub length_error: Cm,
}

impl Weighing {
    /// ρ = m/A, read as gf/cm² (the paper's unit). Errors: a non-positive area, a negative
    /// reading error, or a ρ outside its physical range.
    pub fn areal_weight(&self) -> Result<Estimate<GfPerCm2>, Error> {
        let area = self.cut.area_cm2();
        if !(area.is_finite() && area > 0.0) {
            return Err(OutOfRange::new("cut area [cm2]", area, "a finite area above 0").into());
        }
        non_negative("scale reading error [g]", self.scale_error.0)?;
        non_negative("length reading error [cm]", self.length_error.0)?;
        let rho = self.mass.0 / area;
        let (min, max) = GfPerCm2::RANGE;
        if !(min..=max).contains(&rho) {
            return Err(OutOfRange::new(
                "areal weight from the weighing [g/cm2]",
                rho,
                format!("between {min:e} and {max:e} (check the mass's and the area's units)"),
            )
            .into());
        }
        let reading = (self.scale_error.0 / self.mass.0).hypot(self.cut.area_cv(self.length_error));
        Ok(Estimate::new(GfPerCm2(rho), 0.0, reading, 0.0, 1))
    }

    /// The value's source line for a fabric file.
    pub fn source(&self, e: &Estimate<GfPerCm2>) -> String {
        format!(
            "weighed (ASTM D3776), {} g over {:.1} cm2, ±{:.1} %",
            self.mass.0,
            self.cut.area_cm2(),
            100.0 * e.cv
        )
    }
}

/// A caliper on a folded stack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stack {
    /// The stack's height.
    pub height: Mm,
    /// Layers in it (≥ 1).
    pub layers: u32,
    /// The caliper's reading error (0.05 mm).
    pub caliper_error: Mm,
}

impl Stack {
    /// The thickness of one layer, height/layers. Errors: no layer, a negative reading error, a
    /// thickness outside its physical range.
    pub fn thickness(&self) -> Result<Estimate<Mm>, Error> {
        if self.layers == 0 {
            return Err(OutOfRange::new("stack layers", 0.0, "at least 1 layer").into());
        }
        non_negative("caliper reading error [mm]", self.caliper_error.0)?;
        let t = self.height.0 / f64::from(self.layers);
        let (min, max) = Mm::RANGE;
        if !(min..=max).contains(&t) {
            return Err(OutOfRange::new(
                "thickness from the stack [mm]",
                t,
                format!("between {min:e} and {max:e}"),
            )
            .into());
        }
        Ok(Estimate::new(Mm(t), 0.0, self.caliper_error.0 / self.height.0, 0.0, 1))
    }

    /// The value's source line for a fabric file.
    pub fn source(&self, e: &Estimate<Mm>) -> String {
        format!(
            "caliper on a stack of {} layers, {} mm, ±{:.1} %",
            self.layers,
            self.height.0,
            100.0 * e.cv
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_over_area() {
        let w = Weighing {
            mass: Grams(3.1),
            cut: Cut::Rectangle { length: Cm(10.0), width: Cm(10.0) },
            scale_error: Grams(0.1),
            length_error: Cm(0.1),
        };
        let e = w.areal_weight().unwrap();
        assert!((e.value.0 - 0.031).abs() < 1e-15);
        let cv = (0.1_f64 / 3.1).hypot(0.1_f64.hypot(0.1) / 10.0);
        assert!((e.cv - cv).abs() < 1e-15);
    }
}
