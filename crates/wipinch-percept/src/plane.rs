//! Robust table-plane fit: seeded RANSAC, then iterated least squares on the inliers.
//!
//! A plane `n·x + d = 0` seen by a pinhole camera satisfies `1/z = a·x' + b·y' + c` with
//! `x' = (u − cx)/fx`, `y' = (v − cy)/fy` exactly known per pixel, and `(a, b, c) = −n/d`. The fit
//! is therefore linear in `(a, b, c)`; and because stereo depth noise grows as `z²`, the noise of
//! `1/z` (`σ_z / z²`) is the same at every distance, so ordinary least squares in `1/z` is the
//! right estimator (no weights needed).

use crate::camera::Camera;
use crate::geom::{M3, Rng, V3, dot3, norm3, scale3, solve3};
use crate::{DepthImage, Error};
use serde::Serialize;

/// A plane in the camera frame: `normal · x + offset_m = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Plane {
    /// Unit normal, pointing toward the camera (camera frame).
    pub normal: [f64; 3],
    /// The camera centre's distance to the plane \[m\] (> 0).
    pub offset_m: f64,
}

impl Plane {
    /// Signed height of a camera-frame point above the plane \[m\].
    pub fn height_m(&self, x: V3) -> f64 {
        dot3(self.normal, x) + self.offset_m
    }

    /// Where the ray `s·r` (`s > 0`) meets the plane lifted by `lift_m`; `None` if it never does.
    pub(crate) fn intersect(&self, r: V3, lift_m: f64) -> Option<V3> {
        let den = dot3(self.normal, r);
        if den.abs() < 1e-12 {
            return None;
        }
        let s = (lift_m - self.offset_m) / den;
        (s > 0.0).then(|| scale3(r, s))
    }
}

/// The fitted table plane with its statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlaneFit {
    /// The plane.
    pub plane: Plane,
    /// Per-pixel depth noise σ at the median depth (from neighbouring-pixel differences, at
    /// least half a depth step) \[m\].
    pub sigma_m: f64,
    /// Fraction of the sampled valid pixels that lie on the plane.
    pub inlier_fraction: f64,
}

/// Tunables of the plane fit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlaneParams {
    /// Inlier band, in units of the depth noise σ (estimated from neighbouring pixels and scaled
    /// with distance²). 2.5: keeps 99 % of a Gaussian table while a 3 mm cloth above a table
    /// with σ ≤ 1 mm falls out of the fit, so the cloth does not pull the plane up.
    pub inlier_sigmas: f64,
    /// The inlier band never exceeds this \[m\]. 12 mm is 2.5σ of a noisy stereo camera at
    /// 1.5 m; a wider band would accept any random cloud as a plane.
    pub max_band_m: f64,
    /// RANSAC hypotheses. 200 finds a plane covering ≥ 30 % of the pixels with probability
    /// 1 − (1 − 0.3³)²⁰⁰ > 0.995.
    pub iterations: usize,
    /// Pixels sampled on a regular grid for the fit (all are used when the image is smaller).
    /// 20 000 gives a normal far better than 0.1° and keeps the fit at a few ms.
    pub samples: usize,
    /// Smallest fraction of valid pixels on the plane to accept it as the table.
    pub min_inlier_fraction: f64,
    /// RANSAC seed (the fit is deterministic for a given seed).
    pub seed: u64,
}

impl Default for PlaneParams {
    fn default() -> Self {
        Self {
            inlier_sigmas: 2.5,
            max_band_m: 0.012,
            iterations: 200,
            samples: 20_000,
            min_inlier_fraction: 0.2,
            seed: 0,
        }
    }
}

/// Per-pixel depth noise at the median depth \[m\], with the median depth: the RMS of horizontal
/// neighbour differences (which cancel any smooth surface) over √2, trimmed at 4√2 times a MAD
/// estimate to drop depth steps. The RMS, not the MAD, because with σ near the depth step the
/// differences are small integers and their median is too coarse.
fn depth_noise(depth: &DepthImage, unit_m: f64) -> (f64, f64) {
    let w = depth.width as usize;
    let mut diffs = Vec::new();
    let mut zs = Vec::new();
    for row in depth.data.chunks_exact(w).step_by(4) {
        for pair in row.windows(2) {
            if pair[0] != 0 && pair[1] != 0 {
                diffs.push((f64::from(pair[0]) - f64::from(pair[1])).abs());
                zs.push(f64::from(pair[0]));
            }
        }
    }
    if diffs.is_empty() {
        return (0.5 * unit_m, 1.0);
    }
    let mad = (1.4826 * median(&mut diffs.clone())).max(1.0);
    let kept: Vec<f64> = diffs.into_iter().filter(|d| *d <= 4.0 * mad).collect();
    let rms = (kept.iter().map(|d| d * d).sum::<f64>() / kept.len() as f64 / 2.0).sqrt();
    (rms.max(0.5) * unit_m, median(&mut zs) * unit_m)
}

/// One sampled pixel: `(x', y', z)`.
type Sample = [f64; 3];

/// Depth residual scaled to the median depth `z_med` (noise grows as z², so this is
/// homoscedastic).
fn residual(g: V3, s: &Sample, z_med: f64) -> f64 {
    let w = g[0] * s[0] + g[1] * s[1] + g[2];
    if w <= 0.0 { f64::INFINITY } else { (s[2] - 1.0 / w).abs() * (z_med / s[2]).powi(2) }
}

/// Least squares of `1/z = a x' + b y' + c` over the given samples.
fn least_squares(samples: &[Sample], keep: impl Fn(&Sample) -> bool) -> Option<V3> {
    let mut m: M3 = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    let mut n = 0usize;
    for s in samples.iter().filter(|s| keep(s)) {
        let r = [s[0], s[1], 1.0];
        let w = 1.0 / s[2];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += r[i] * r[j];
            }
            rhs[i] += r[i] * w;
        }
        n += 1;
    }
    if n < 3 { None } else { solve3(&m, rhs) }
}

fn median(v: &mut [f64]) -> f64 {
    let k = v.len() / 2;
    *v.select_nth_unstable_by(k, f64::total_cmp).1
}

/// Fits the table plane to the valid pixels of `depth`.
pub fn fit_plane(depth: &DepthImage, camera: &Camera, p: &PlaneParams) -> Result<PlaneFit, Error> {
    let (w, h) = (depth.width as usize, depth.height as usize);
    let unit_m = camera.depth_unit_mm * 1e-3;
    let stride = (((w * h) as f64 / p.samples.max(3) as f64).sqrt().floor() as usize).max(1);
    let mut samples: Vec<Sample> = Vec::new();
    for v in (0..h).step_by(stride) {
        for u in (0..w).step_by(stride) {
            let d = depth.data[v * w + u];
            if d != 0 {
                let r = camera.ray(u as f64, v as f64);
                samples.push([r[0], r[1], f64::from(d) * unit_m]);
            }
        }
    }
    if samples.len() < 3 {
        return Err(Error::AllMissing);
    }
    let (sigma, z_med) = depth_noise(depth, unit_m);
    let threshold = (p.inlier_sigmas * sigma).min(p.max_band_m);
    let mut rng = Rng::new(p.seed);
    let mut best: Option<(usize, V3)> = None;
    // Hypotheses are scored on every 10th sample (2 000 by default): plenty to rank planes.
    let scoring: Vec<Sample> = samples.iter().step_by(10).copied().collect();
    for _ in 0..p.iterations {
        let pick: [&Sample; 3] = [0, 1, 2].map(|_| &samples[rng.below(samples.len())]);
        let m: M3 = pick.map(|s| [s[0], s[1], 1.0]);
        let Some(g) = solve3(&m, pick.map(|s| 1.0 / s[2])) else { continue };
        let count = scoring.iter().filter(|s| residual(g, s, z_med) < threshold).count();
        if best.is_none_or(|(c, _)| count > c) {
            best = Some((count, g));
        }
    }
    let no_table =
        |f: f64| Error::NoTable { inlier_fraction: f, min_fraction: p.min_inlier_fraction };
    let (_, mut g) = best.ok_or_else(|| no_table(0.0))?;
    for _ in 0..3 {
        g = least_squares(&samples, |s| residual(g, s, z_med) < threshold)
            .ok_or_else(|| no_table(0.0))?;
    }
    let inliers = samples.iter().filter(|s| residual(g, s, z_med) < threshold).count();
    let fraction = inliers as f64 / samples.len() as f64;
    if fraction < p.min_inlier_fraction {
        return Err(no_table(fraction));
    }
    let norm = norm3(g);
    // g = −n/d with n toward the camera (the camera sits at height d > 0 above the plane).
    let plane = Plane { normal: scale3(g, -1.0 / norm), offset_m: 1.0 / norm };
    Ok(PlaneFit { plane, sigma_m: sigma, inlier_fraction: fraction })
}
