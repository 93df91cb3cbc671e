//! Bending rigidity from the shape of a cantilever (its centreline read off a side photo): the
//! moment of the overhang about each point, against the strip's tangent angle there.
//!
//! Along the arc length s of a strip of overhang ℓ, level at the edge, the overhang beyond s
//! presses with the moment per width M(s) = ρ·∫ₛ^ℓ (x(u) − x(s)) du, and M = K′·φ′ (φ the
//! tangent's angle below the horizontal). Integrated once, with φ(0) = 0:
//!
//! ```text
//!   φ(s) = (1/K′)·∫₀ˢ M(t) dt
//! ```
//!
//! which needs the shape and its first derivative only (a photo's curvature, a second
//! derivative of pixels, is noisy): 1/K′ is the least-squares slope of φ against ∫M. The same
//! fit on the inner and on the outer half of the overhang (larger and smaller moments) is a
//! first look at the nonlinearity: where the two differ, the bending is not linear. The
//! moment–curvature pairs (M, φ′), φ′ by a local line fit, are kept for a closer look. The tip's (overhang, chord angle) gives K′ once more by the exact
//! heavy elastica ([`super::elastica`]): the shape fit and the tip should agree.

use super::{Cantilever, CantileverReading, Estimate};
use crate::units::{Cm, Deg, GfCm2PerCm, GfPerCm2, Quantity};
use crate::{Error, OutOfRange};
use serde::Serialize;

/// Points on each side of a tangent or curvature estimate: a local fit over 2k + 1 points
/// smooths a pixel's quantisation and keeps a curve's shape (the strip spans hundreds).
const WINDOW: usize = 4;
/// Points on each side of the centreline's smoothing (a symmetric window, narrowing to the
/// ends).
const SMOOTH: usize = 2;
/// Fewest centreline points read.
const MIN_POINTS: usize = 2 * WINDOW + 8;

/// A cantilever's centreline and what the moment needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The centreline, (x right, y down) \[cm\] from the platform edge, edge first.
    pub points_cm: Vec<[f64; 2]>,
    /// Areal weight ρ.
    pub areal_weight: GfPerCm2,
    /// Relative uncertainty of ρ.
    pub areal_weight_cv: f64,
    /// How far apart two points can be told (one pixel of the photo).
    pub resolution: Cm,
}

/// One point of the moment–curvature relation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MomentCurvature {
    /// Arc length from the edge \[cm\].
    pub s_cm: f64,
    /// Curvature φ′ \[1/cm\].
    pub curvature_per_cm: f64,
    /// Moment per width \[gf·cm/cm\].
    pub moment_gf_cm_per_cm: f64,
}

/// The shape read.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileReport {
    /// The overhang ℓ, the centreline's arc length.
    pub overhang: Cm,
    /// The tip's chord angle below the edge.
    pub chord_angle: Deg,
    /// K′ from the whole shape (φ against ∫M), its uncertainty: the shape and the tip's
    /// disagreement, one pixel over the overhang (×3) and ρ's.
    pub bending_rigidity: Estimate<GfCm2PerCm>,
    /// K′ from the tip alone, by the exact heavy elastica.
    pub tip_bending_rigidity: GfCm2PerCm,
    /// K′ fitted over the inner half of the overhang, where the moments and curvatures are
    /// larger.
    pub inner_half_bending_rigidity: GfCm2PerCm,
    /// K′ fitted over the outer half, the smaller moments: where it differs from the inner
    /// half's beyond the fit's noise, the bending is not linear (above: the strip softens as
    /// it bends more; below: it stiffens). The outer half turns little, so its fit is the
    /// noisier: on rendered photos of a linear strip the two differ by up to 13 %.
    pub outer_half_bending_rigidity: GfCm2PerCm,
    /// The moment–curvature relation along the strip.
    pub moment_curvature: Vec<MomentCurvature>,
}

impl ProfileReport {
    /// The value's source line for a fabric file.
    pub fn source(&self) -> String {
        format!(
            "photo of the cantilever, shape fit over {} cm of overhang, ±{:.1} %",
            (self.overhang.0 * 100.0).round() / 100.0,
            100.0 * self.bending_rigidity.cv
        )
    }
}

/// The least-squares slope of y on x through the origin.
fn slope_through_origin(x: impl Iterator<Item = (f64, f64)>) -> f64 {
    let (xy, xx) = x.fold((0.0, 0.0), |(xy, xx), (a, b)| (xy + a * b, xx + a * a));
    xy / xx
}

impl Profile {
    /// Reads K′ off the shape. Errors: too few points, a shape that does not droop or bends
    /// back, a K′ outside its physical range.
    pub fn evaluate(&self) -> Result<ProfileReport, Error> {
        let p = &self.points_cm;
        if p.len() < MIN_POINTS {
            return Err(OutOfRange::new(
                "centreline points",
                p.len() as f64,
                format!("at least {MIN_POINTS}"),
            )
            .into());
        }
        let n = p.len();
        // The centreline smoothed over ±SMOOTH points (a pixel's quantisation would lengthen
        // the arc by its zig-zag), its ends kept.
        let p: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(SMOOTH), (i + SMOOTH).min(n - 1));
                let k = (i - a).min(b - i);
                let (a, b) = (i - k, i + k);
                let m = (b - a + 1) as f64;
                let sum = p[a..=b].iter().fold([0.0, 0.0], |acc, q| [acc[0] + q[0], acc[1] + q[1]]);
                [sum[0] / m, sum[1] / m]
            })
            .collect();
        // Arc length, and the tangent angle by a local chord over ±WINDOW points (clamped
        // level at the edge).
        let mut s = vec![0.0; n];
        for i in 1..n {
            s[i] = s[i - 1] + (p[i][0] - p[i - 1][0]).hypot(p[i][1] - p[i - 1][1]);
        }
        let phi: Vec<f64> = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(WINDOW), (i + WINDOW).min(n - 1));
                (p[b][1] - p[a][1]).atan2(p[b][0] - p[a][0])
            })
            .collect();
        let len = s[n - 1];
        // X(s) = ∫ₛ^ℓ x du from the tip back, then M(s) = ρ·(X − x·(ℓ − s)) and I(s) = ∫₀ˢ M.
        let rho = self.areal_weight.0;
        let mut tail = vec![0.0; n];
        for i in (0..n - 1).rev() {
            tail[i] = tail[i + 1] + 0.5 * (p[i][0] + p[i + 1][0]) * (s[i + 1] - s[i]);
        }
        let moment: Vec<f64> = (0..n).map(|i| rho * (tail[i] - p[i][0] * (len - s[i]))).collect();
        let mut integral = vec![0.0; n];
        for i in 1..n {
            integral[i] = integral[i - 1] + 0.5 * (moment[i] + moment[i - 1]) * (s[i] - s[i - 1]);
        }
        // Away from the ends, where the tangent's window is whole.
        let inner = WINDOW..n - WINDOW;
        let inv_k = slope_through_origin(inner.clone().map(|i| (integral[i], phi[i])));
        let k = 1.0 / inv_k;
        let (min, max) = GfCm2PerCm::RANGE;
        if !(k.is_finite() && (min..=max).contains(&k)) {
            return Err(OutOfRange::new(
                "bending rigidity from the photo [gf*cm2/cm]",
                k,
                format!(
                    "between {min:e} and {max:e} (does the strip droop from the edge point, \
                     and are the scale and ρ right?)"
                ),
            )
            .into());
        }
        // Curvature by a local line fit of φ on s.
        let samples: Vec<MomentCurvature> = inner
            .clone()
            .map(|i| {
                let (a, b) = (i - WINDOW, i + WINDOW);
                let ms = s[a..=b].iter().sum::<f64>() / (b - a + 1) as f64;
                let mp = phi[a..=b].iter().sum::<f64>() / (b - a + 1) as f64;
                let (num, den) = (a..=b).fold((0.0, 0.0), |(nu, de), j| {
                    (nu + (s[j] - ms) * (phi[j] - mp), de + (s[j] - ms).powi(2))
                });
                MomentCurvature {
                    s_cm: s[i],
                    curvature_per_cm: num / den,
                    moment_gf_cm_per_cm: moment[i],
                }
            })
            .collect();
        // The same fit on the inner half (from the edge: the larger moments) and on the outer
        // half, each from its own start: φ(s) − φ(a) = (1/K′)·(I(s) − I(a)).
        let mid = n / 2;
        let half = |range: std::ops::Range<usize>, a: usize| {
            1.0 / slope_through_origin(range.map(|i| (integral[i] - integral[a], phi[i] - phi[a])))
        };
        let inner_half = half(WINDOW..mid, 0);
        let outer_half = half(mid..n - WINDOW, mid);
        // The tip, by the exact elastica.
        let tip = p[n - 1];
        let chord = Deg::from_rad(tip[1].atan2(tip[0]));
        let tip_test = Cantilever {
            readings: vec![CantileverReading { overhang: Cm(len), angle: chord }],
            areal_weight: self.areal_weight,
            areal_weight_cv: 0.0,
            length_error: Cm(0.0),
            angle_error: Deg(0.0),
            strip_length: None,
        };
        let tip_k = tip_test.evaluate()?.bending_rigidity.value.0;
        let disagreement = (tip_k / k - 1.0).abs();
        let pixel = 3.0 * self.resolution.0 / len;
        Ok(ProfileReport {
            overhang: Cm(len),
            chord_angle: chord,
            bending_rigidity: Estimate::new(
                GfCm2PerCm(k),
                disagreement,
                pixel,
                self.areal_weight_cv,
                1,
            ),
            tip_bending_rigidity: GfCm2PerCm(tip_k),
            inner_half_bending_rigidity: GfCm2PerCm(inner_half),
            outer_half_bending_rigidity: GfCm2PerCm(outer_half),
            moment_curvature: samples,
        })
    }
}
