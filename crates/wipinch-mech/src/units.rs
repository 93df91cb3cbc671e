//! Unit newtypes in the paper's units (cm, gf, g, g/cm², gf·cm²/cm) and the one place where they
//! are converted to SI.
//!
//! The paper reads areal weight ρ as *weight* per area (gf/cm²): Eqs. 13–15 only balance that way,
//! so no factor g appears in the formulas. Every quantity also parses from a string with an
//! explicit unit suffix (`"6cm"`, `"0.5 N"`, `"0.043gf*cm2/cm"`); a bare number is rejected.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Standard gravity [m/s²]; 1 gf = `G_STANDARD` × 10⁻³ N.
pub const G_STANDARD: f64 = 9.80665;
/// Newtons per gram-force.
pub const NEWTON_PER_GF: f64 = G_STANDARD * 1e-3;

/// A quantity in one fixed paper unit that can be parsed from a string with a unit suffix.
pub trait Quantity: Copy + Sized {
    /// What the quantity is, for error messages ("length", "force", …).
    const KIND: &'static str;
    /// Accepted suffixes and the factor that converts one of them to the paper unit. The first
    /// entry is the paper unit itself.
    const UNITS: &'static [(&'static str, f64)];
    /// The physical range `(min, max)` in the paper unit: what any fabric, hand or setup this
    /// toolkit is for can have; a value outside it is a typo or a unit mix-up, refused at the
    /// edge before it reaches a formula.
    const RANGE: (f64, f64);
    /// Wraps a value in the paper unit.
    fn from_paper(value: f64) -> Self;
    /// The value in the paper unit.
    fn paper(self) -> f64;
    /// The allowed suffixes, joined for an error message (`"mm|cm|m"`).
    fn allowed_units() -> String {
        Self::UNITS.iter().map(|(u, _)| *u).collect::<Vec<_>>().join("|")
    }
}

/// Why a quantity string could not be parsed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParseQuantityError {
    /// The string has no unit suffix.
    #[error("`{value}` has no unit; write it with one of {allowed} (e.g. `{value}{example}`)")]
    MissingUnit {
        /// The text given.
        value: String,
        /// Allowed suffixes.
        allowed: String,
        /// The paper unit, for the example.
        example: &'static str,
    },
    /// The suffix is not a unit of this quantity.
    #[error("`{value}`: unknown {kind} unit `{unit}`; allowed: {allowed}")]
    UnknownUnit {
        /// The text given.
        value: String,
        /// Quantity kind.
        kind: &'static str,
        /// The suffix found.
        unit: String,
        /// Allowed suffixes.
        allowed: String,
    },
    /// The number part is not a number.
    #[error("`{value}` is not a number followed by a unit")]
    NotANumber {
        /// The text given.
        value: String,
    },
    /// The number is zero, negative, NaN or infinite.
    #[error("`{value}` must be a finite number greater than zero")]
    NotPositive {
        /// The text given.
        value: String,
    },
    /// The number is positive but outside the quantity's physical range.
    #[error("`{value}` is outside the physical range of a {kind}: {min:e} to {max:e} {unit}")]
    OutOfRange {
        /// The text given.
        value: String,
        /// Quantity kind.
        kind: &'static str,
        /// Smallest accepted value, in `unit`.
        min: f64,
        /// Largest accepted value, in `unit`.
        max: f64,
        /// The paper unit.
        unit: &'static str,
    },
}

/// Parses `"<number><unit>"` (spaces allowed between, not inside the unit) into a strictly
/// positive quantity within its physical range ([`Quantity::RANGE`]).
pub fn parse_positive<Q: Quantity>(text: &str) -> Result<Q, ParseQuantityError> {
    let s = text.trim();
    let split = s
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && s[i + 1..]
                        .starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+')
                    && i > 0))
        })
        .map_or(s.len(), |(i, _)| i);
    let (num, unit) = (s[..split].trim(), s[split..].trim());
    let lower = unit.to_ascii_lowercase();
    if matches!(lower.as_str(), "nan" | "inf" | "infinity" | "+inf" | "-inf") {
        return Err(ParseQuantityError::NotPositive { value: text.to_string() });
    }
    if unit.is_empty() {
        if num.parse::<f64>().is_ok() {
            return Err(ParseQuantityError::MissingUnit {
                value: text.to_string(),
                allowed: Q::allowed_units(),
                example: Q::UNITS[0].0,
            });
        }
        return Err(ParseQuantityError::NotANumber { value: text.to_string() });
    }
    let v: f64 =
        num.parse().map_err(|_| ParseQuantityError::NotANumber { value: text.to_string() })?;
    let norm = unit.replace('²', "2").replace('·', "*");
    let factor = Q::UNITS.iter().find(|(u, _)| *u == norm).map(|(_, f)| *f).ok_or_else(|| {
        ParseQuantityError::UnknownUnit {
            value: text.to_string(),
            kind: Q::KIND,
            unit: unit.to_string(),
            allowed: Q::allowed_units(),
        }
    })?;
    let paper = v * factor;
    if !(paper.is_finite() && paper > 0.0) {
        return Err(ParseQuantityError::NotPositive { value: text.to_string() });
    }
    let (min, max) = Q::RANGE;
    if !(min..=max).contains(&paper) {
        return Err(ParseQuantityError::OutOfRange {
            value: text.to_string(),
            kind: Q::KIND,
            min,
            max,
            unit: Q::UNITS[0].0,
        });
    }
    Ok(Q::from_paper(paper))
}

macro_rules! quantity {
    ($(#[$doc:meta])* $name:ident, $kind:literal, $unit:literal, [$(($u:literal, $f:expr)),* $(,)?], $range:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $name(pub f64);

        impl $name {
            /// The value in this type's (paper) unit.
            pub const fn value(self) -> f64 {
                self.0
            }
        }

        impl Quantity for $name {
            const KIND: &'static str = $kind;
            const UNITS: &'static [(&'static str, f64)] = &[($unit, 1.0), $(($u, $f)),*];
            const RANGE: (f64, f64) = $range;
            fn from_paper(value: f64) -> Self {
                Self(value)
            }
            fn paper(self) -> f64 {
                self.0
            }
        }

        impl FromStr for $name {
            type Err = ParseQuantityError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                parse_positive(s)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                match f.precision() {
                    Some(p) => write!(f, "{:.*} {}", p, self.0, $unit),
                    None => write!(f, "{} {}", self.0, $unit),
                }
            }
        }

        impl std::ops::Add for $name {
            type Output = Self;
            fn add(self, o: Self) -> Self {
                Self(self.0 + o.0)
            }
        }

        impl std::ops::Sub for $name {
            type Output = Self;
            fn sub(self, o: Self) -> Self {
                Self(self.0 - o.0)
            }
        }

        impl std::ops::Mul<f64> for $name {
            type Output = Self;
            fn mul(self, k: f64) -> Self {
                Self(self.0 * k)
            }
        }
    };
}

quantity!(
    /// A length in centimetres.
    /// Range: 10 µm (a marker's noise) to 100 m (a roll of fabric).
    Cm, "length", "cm", [("mm", 0.1), ("m", 100.0)], (1e-3, 1e4)
);
quantity!(
    /// A length in millimetres (thicknesses, segment lengths, heights: the unit they are
    /// measured and written in).
    /// Range: 10 µm to 100 m, as [`Cm`].
    Mm, "length", "mm", [("cm", 10.0), ("m", 1000.0)], (1e-2, 1e5)
);
quantity!(
    /// A speed in centimetres per second.
    /// Range: 1 µm/s to 100 m/s.
    CmPerS, "speed", "cm/s", [("mm/s", 0.1), ("m/s", 100.0)], (1e-4, 1e4)
);
quantity!(
    /// A force in gram-force (1 gf = 9.80665 mN).
    /// Range: 1e-6 gf (10 nN, below any fabric's weight per mm) to 1e6 gf (10 kN).
    Gf, "force", "gf", [("mN", 1.0 / (NEWTON_PER_GF * 1e3)), ("N", 1.0 / NEWTON_PER_GF)], (1e-6, 1e6)
);
quantity!(
    /// A mass in grams.
    /// Range: 1 mg to 1 t.
    Grams, "mass", "g", [("kg", 1e3)], (1e-3, 1e6)
);
quantity!(
    /// Areal weight ρ in g/cm², read as gf/cm² of weight (paper Tables 1, 3, 4).
    /// Range: 0.1 g/m² (tissue is ≈ 10) to 10 kg/m² (the heaviest canvas is ≈ 1).
    GfPerCm2, "areal weight", "g/cm2", [("gf/cm2", 1.0), ("kg/m2", 0.1), ("g/m2", 1e-4)], (1e-5, 1.0)
);
quantity!(
    /// Bending rigidity per unit width K′ in gf·cm²/cm, as the KES-FB2 reports it.
    /// Range: 1e-5 to 1e3 gf·cm²/cm (KES B of fabrics is 1e-3–1; paper 1.7, card far above).
    GfCm2PerCm, "bending rigidity", "gf*cm2/cm", [("gf*cm", 1.0), ("N*m2/m", 1.0 / (NEWTON_PER_GF * 1e-2)), ("N*m", 1.0 / (NEWTON_PER_GF * 1e-2))], (1e-5, 1e3)
);
quantity!(
    /// Bending rigidity K = E·I of a strip in gf·cm² (K = K′·w).
    /// Range: [`GfCm2PerCm`]'s times widths of 1 mm to 10 m.
    GfCm2, "bending stiffness", "gf*cm2", [("N*m2", 1.0 / (NEWTON_PER_GF * 1e-4))], (1e-6, 1e6)
);
quantity!(
    /// Bending hysteresis per unit width in gf·cm/cm, as the KES-FB2 reports it (2HB, the width
    /// of the moment–curvature loop).
    /// Range: 1e-6 to 1e3 gf·cm/cm (KES 2HB of fabrics is 1e-3–1).
    GfCmPerCm, "bending hysteresis", "gf*cm/cm", [("gf", 1.0), ("N*m/m", 1.0 / NEWTON_PER_GF), ("N", 1.0 / NEWTON_PER_GF)], (1e-6, 1e3)
);
quantity!(
    /// A stress in pascals (adhesion of a pad to cloth).
    /// Range: 1 mPa to 1 MPa.
    Pascal, "stress", "Pa", [("kPa", 1e3), ("N/m2", 1.0)], (1e-3, 1e6)
);
quantity!(
    /// A curvature in 1/cm, the KES-FB2's unit.
    /// Range: 1e-4 /cm (a 100 m radius) to 1e3 /cm (a 10 µm radius).
    PerCm, "curvature", "1/cm", [("/cm", 1.0), ("1/m", 0.01), ("/m", 0.01)], (1e-4, 1e3)
);
quantity!(
    /// A duration in seconds.
    /// Range: 1 µs to 1e6 s (eleven days).
    Seconds, "duration", "s", [("ms", 1e-3)], (1e-6, 1e6)
);

// ---- Robot units: how drives and arms are specified (hand.toml, plans, URDF) -----------------

quantity!(
    /// A linear speed in millimetres per second (joint speed limits of drives).
    /// Range: 1 µm/s to 10 m/s.
    MmPerS, "speed", "mm/s", [("cm/s", 10.0), ("m/s", 1000.0)], (1e-3, 1e4)
);
quantity!(
    /// A linear acceleration in millimetres per second squared.
    /// Range: 1 µm/s² to 1000 m/s² (100 g).
    MmPerS2, "acceleration", "mm/s2", [("m/s2", 1000.0)], (1e-3, 1e6)
);
quantity!(
    /// A force in newtons (drive force limits).
    /// Range: 1 µN to 100 kN.
    Newtons, "force", "N", [("mN", 1e-3), ("gf", NEWTON_PER_GF)], (1e-6, 1e5)
);
quantity!(
    /// A torque in newton-metres (revolute drive limits).
    /// Range: 1 µN·m to 100 kN·m.
    NewtonMetres, "torque", "N*m", [("mN*m", 1e-3)], (1e-6, 1e5)
);
quantity!(
    /// An angle in degrees (joint limits and yaw); may be negative in a joint range, where the
    /// type's range bounds its magnitude.
    /// Range: 1e-6° to 1e4° (a multi-turn wrist).
    Deg, "angle", "deg", [("rad", 180.0 / std::f64::consts::PI)], (1e-6, 1e4)
);
quantity!(
    /// An angular speed in degrees per second.
    /// Range: 1e-6 °/s to 1e5 °/s.
    DegPerS, "angular speed", "deg/s", [("rad/s", 180.0 / std::f64::consts::PI)], (1e-6, 1e5)
);
quantity!(
    /// An angular acceleration in degrees per second squared.
    /// Range: 1e-6 °/s² to 1e7 °/s².
    DegPerS2, "angular acceleration", "deg/s2", [("rad/s2", 180.0 / std::f64::consts::PI)], (1e-6, 1e7)
);

/// The factor that converts a value written in `unit` (one of `Q::UNITS`, e.g. `"mm"`) to
/// `Q`'s paper unit, or `None` for a unit of another quantity.
pub fn unit_factor<Q: Quantity>(unit: &str) -> Option<f64> {
    Q::UNITS.iter().find(|(u, _)| *u == unit).map(|&(_, f)| f)
}

/// A friction coefficient (dimensionless, > 0).
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Mu(pub f64);

impl Mu {
    /// The physical range of a friction coefficient: textiles on solids lie within 0.1–3 (a
    /// silicone pad reaches ≈ 2); anything outside 0.001–10 is a typo.
    pub const RANGE: (f64, f64) = (1e-3, 10.0);

    /// The coefficient.
    pub const fn value(self) -> f64 {
        self.0
    }
}

impl fmt::Display for Mu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match f.precision() {
            Some(p) => write!(f, "{:.*}", p, self.0),
            None => write!(f, "{}", self.0),
        }
    }
}

// ---- SI conversion: the one place -------------------------------------------------------------

// Divisions by the exact factor (not products with an inexact 1e-2) are correctly rounded.

impl Cm {
    /// From metres.
    pub fn from_m(m: f64) -> Self {
        Self(m * 100.0)
    }
    /// In metres.
    pub fn m(self) -> f64 {
        self.0 / 100.0
    }
    /// In millimetres.
    pub fn mm(self) -> f64 {
        self.0 * 10.0
    }
    /// The same length in millimetres.
    pub fn to_mm(self) -> Mm {
        Mm(self.0 * 10.0)
    }
}

impl Mm {
    /// From metres.
    pub fn from_m(m: f64) -> Self {
        Self(m * 1e3)
    }
    /// In metres.
    pub fn m(self) -> f64 {
        self.0 / 1000.0
    }
    /// The same length in centimetres.
    pub fn to_cm(self) -> Cm {
        Cm(self.0 / 10.0)
    }
}

impl CmPerS {
    /// In metres per second.
    pub fn m_per_s(self) -> f64 {
        self.0 / 100.0
    }
}

impl Seconds {
    /// In seconds (the SI unit itself).
    pub fn s(self) -> f64 {
        self.0
    }
}

impl Gf {
    /// From newtons.
    pub fn from_newtons(n: f64) -> Self {
        Self(n / NEWTON_PER_GF)
    }
    /// In newtons.
    pub fn newtons(self) -> f64 {
        self.0 * NEWTON_PER_GF
    }
}

impl Grams {
    /// In kilograms.
    pub fn kg(self) -> f64 {
        self.0 * 1e-3
    }
    /// The weight of this mass in standard gravity; numerically equal in gf.
    pub fn weight(self) -> Gf {
        Gf(self.0)
    }
}

impl GfPerCm2 {
    /// Weight per area in N/m².
    pub fn newtons_per_m2(self) -> f64 {
        self.0 * NEWTON_PER_GF * 1e4
    }
    /// Mass per area in kg/m² (weight read back through standard gravity).
    pub fn kg_per_m2(self) -> f64 {
        self.0 * 10.0
    }
}

impl GfCm2PerCm {
    /// In N·m²/m (= N·m).
    pub fn newton_m(self) -> f64 {
        self.0 * NEWTON_PER_GF * 1e-2
    }
    /// Bending rigidity K = K′·w of a strip of width `w` (Eq. 11's K).
    pub fn times_width(self, w: Cm) -> GfCm2 {
        GfCm2(self.0 * w.0)
    }
}

impl GfCmPerCm {
    /// In N·m/m (= N).
    pub fn newton(self) -> f64 {
        self.0 * NEWTON_PER_GF
    }
    /// The moment of a strip of width `w` \[N·m\].
    pub fn times_width_nm(self, w: Cm) -> f64 {
        self.newton() * w.m()
    }
}

impl PerCm {
    /// In 1/m.
    pub fn per_m(self) -> f64 {
        self.0 * 100.0
    }
}

impl GfCm2 {
    /// In N·m².
    pub fn newton_m2(self) -> f64 {
        self.0 * NEWTON_PER_GF * 1e-4
    }
}

impl MmPerS {
    /// In metres per second.
    pub fn m_per_s(self) -> f64 {
        self.0 / 1000.0
    }
    /// The same speed in centimetres per second.
    pub fn to_cm_per_s(self) -> CmPerS {
        CmPerS(self.0 / 10.0)
    }
}

impl MmPerS2 {
    /// In metres per second squared.
    pub fn m_per_s2(self) -> f64 {
        self.0 / 1000.0
    }
}

impl Newtons {
    /// The same force in gram-force.
    pub fn to_gf(self) -> Gf {
        Gf::from_newtons(self.0)
    }
}

impl Deg {
    /// In radians.
    pub fn rad(self) -> f64 {
        self.0.to_radians()
    }
    /// From radians.
    pub fn from_rad(rad: f64) -> Self {
        Self(rad.to_degrees())
    }
}

impl DegPerS {
    /// In radians per second.
    pub fn rad_per_s(self) -> f64 {
        self.0.to_radians()
    }
}

impl DegPerS2 {
    /// In radians per second squared.
    pub fn rad_per_s2(self) -> f64 {
        self.0.to_radians()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_suffixes() {
        assert_eq!("6cm".parse::<Cm>().unwrap(), Cm(6.0));
        assert_eq!("60 mm".parse::<Cm>().unwrap(), Cm(6.0));
        assert!(("0.06m".parse::<Cm>().unwrap().0 - 6.0).abs() < 1e-12);
        assert!(("1N".parse::<Gf>().unwrap().0 - 101.971_621_297_792_82).abs() < 1e-9);
        assert_eq!("1e-2g/cm2".parse::<GfPerCm2>().unwrap(), GfPerCm2(0.01));
        assert_eq!("0.043gf*cm2/cm".parse::<GfCm2PerCm>().unwrap(), GfCm2PerCm(0.043));
        assert_eq!("20kg".parse::<Grams>().unwrap(), Grams(20_000.0));
    }

    #[test]
    fn rejects_bad_quantities() {
        assert!(matches!("6".parse::<Cm>(), Err(ParseQuantityError::MissingUnit { .. })));
        assert!(matches!("6ft".parse::<Cm>(), Err(ParseQuantityError::UnknownUnit { .. })));
        assert!(matches!("0cm".parse::<Cm>(), Err(ParseQuantityError::NotPositive { .. })));
        assert!(matches!("-1cm".parse::<Cm>(), Err(ParseQuantityError::NotPositive { .. })));
        assert!(matches!("nan".parse::<Cm>(), Err(ParseQuantityError::NotPositive { .. })));
        assert!(matches!("infcm".parse::<Cm>(), Err(ParseQuantityError::NotANumber { .. })));
        assert!(matches!("1e999cm".parse::<Cm>(), Err(ParseQuantityError::NotPositive { .. })));
        assert!(matches!("abc".parse::<Cm>(), Err(ParseQuantityError::NotANumber { .. })));
        // Positive and finite but absurd: subnormal, or beyond any fabric or hand.
        assert!(matches!("1e-310cm".parse::<Cm>(), Err(ParseQuantityError::OutOfRange { .. })));
        assert!(matches!("1e300m".parse::<Cm>(), Err(ParseQuantityError::OutOfRange { .. })));
        assert!(matches!("5e-4mm".parse::<Cm>(), Err(ParseQuantityError::OutOfRange { .. })));
        assert!("0.01mm".parse::<Cm>().is_ok());
        // A unit is one word: spaces inside it are not read away.
        assert!(matches!("6 c m".parse::<Cm>(), Err(ParseQuantityError::UnknownUnit { .. })));
        assert!(matches!("".parse::<Cm>(), Err(ParseQuantityError::NotANumber { .. })));
    }

    #[test]
    fn si_round_trip() {
        assert!((Gf::from_newtons(Gf(0.14).newtons()).0 - 0.14).abs() < 1e-15);
        assert!((GfCm2PerCm(1.0).newton_m() - 9.80665e-5).abs() < 1e-18);
        assert!((GfPerCm2(0.01).newtons_per_m2() - 0.980665).abs() < 1e-12);
        assert!((Newtons(1.0).to_gf().0 - 1e3 / G_STANDARD).abs() < 1e-12);
        assert!(("100gf".parse::<Newtons>().unwrap().0 - 0.980665).abs() < 1e-12);
        assert!(("1rad".parse::<Deg>().unwrap().rad() - 1.0).abs() < 1e-15);
        assert_eq!("2m/s".parse::<MmPerS>().unwrap(), MmPerS(2000.0));
    }
}
