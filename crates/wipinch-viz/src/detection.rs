//! A detection as the viewer shows it: the depth frame colour-mapped, the fabric outline, and
//! the ranked candidates with the strip each would pinch, all in pixel coordinates.

use crate::Error;
use crate::encode::{base64, png_rgb, sig};
use serde::Serialize;
use wipinch_percept::{Detection, Frame};

/// Most outline points per loop the page holds (longer loops are thinned evenly): a loop around
/// a 640 × 480 frame has a few thousand, and 2000 draw it to the pixel.
const MAX_OUTLINE_POINTS: usize = 2000;
/// Fraction of the valid depths left out at each end of the colour map's range.
const DEPTH_TAIL: f64 = 0.01;

/// One candidate, in pixels and in the detection's output frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CandidateView {
    /// Rank, 1 = best.
    pub rank: usize,
    /// The edge point's pixel `[u, v]`.
    pub pixel: [f64; 2],
    /// The pixels of the two fingertips (the first, then the far one), where visible.
    pub fingertips_px: Vec<[f64; 2]>,
    /// The strip the pinch would use (the finger's width, the required length from the edge
    /// inward) as a polygon of pixels, where visible.
    pub strip_px: Vec<[f64; 2]>,
    /// Edge point x, y in the output frame \[mm\].
    pub x_mm: f64,
    /// Edge point y in the output frame \[mm\].
    pub y_mm: f64,
    /// Inward direction's yaw \[deg\].
    pub yaw_deg: f64,
    /// Fabric available along the direction \[mm\].
    pub available_mm: f64,
    /// Strip length the pinch needs \[mm\].
    pub required_mm: f64,
    /// Available minus required \[mm\].
    pub margin_mm: f64,
    /// Ranking score.
    pub score: f64,
    /// RMS deviation of the edge from a straight line \[mm\].
    pub edge_rms_mm: f64,
    /// Fraction of valid depth along the strip.
    pub valid_depth_fraction: f64,
}

/// A detection on its frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DetectionView {
    /// One line naming it.
    pub title: String,
    /// Frame width \[px\].
    pub width_px: u32,
    /// Frame height \[px\].
    pub height_px: u32,
    /// The depth frame colour-mapped (near = warm, far = cool, missing = black, off the fabric
    /// at half brightness when a mask is given) as a PNG data URI.
    pub image: String,
    /// Depth range of the colour map `[near, far]` \[mm\] (the middle 98 % of the depths).
    pub depth_range_mm: [f64; 2],
    /// The outline loops, in pixels.
    pub outline_px: Vec<Vec<[f64; 2]>>,
    /// The candidates shown, best first.
    pub candidates: Vec<CandidateView>,
    /// Feasible candidates found (more may exist than are shown).
    pub candidates_total: usize,
    /// Why there is no candidate, when there is none.
    pub reason: Option<String>,
    /// The frame the candidates' numbers are in (`world` or `plane`).
    pub frame: &'static str,
}

/// A perceptual colour ramp from near (warm) to far (cool), `u` in 0..=1.
fn ramp(u: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [253.0, 231.0, 37.0],
        [94.0, 201.0, 98.0],
        [33.0, 145.0, 140.0],
        [59.0, 82.0, 139.0],
        [68.0, 1.0, 84.0],
    ];
    let x = u.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let c = |i: usize| (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8;
    [c(0), c(1), c(2)]
}

fn thin_loop(l: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let step = l.len().div_ceil(MAX_OUTLINE_POINTS).max(1);
    l.iter().step_by(step).map(|p| [sig(p[0]), sig(p[1])]).collect()
}

impl DetectionView {
    /// The view of `det`, found on `frame`, with its best `max_candidates` candidates and the
    /// finger width the detection used \[m\].
    pub fn new(
        frame: &Frame,
        det: &Detection,
        max_candidates: usize,
        finger_width_m: f64,
    ) -> Result<Self, Error> {
        let d = &frame.depth;
        let mut valid: Vec<u16> = d.data.iter().copied().filter(|&v| v != 0).collect();
        if valid.is_empty() {
            return Err(Error::Empty {
                what: "depth frame",
                message: "no pixel holds a depth".into(),
            });
        }
        // The colour map spans the middle 98 % of the depths: a few outliers (speckle, an
        // object's edge) would otherwise flatten the table and the cloth into one colour.
        valid.sort_unstable();
        let at = |q: f64| valid[((valid.len() - 1) as f64 * q).round() as usize];
        let (lo, hi) = (at(DEPTH_TAIL), at(1.0 - DEPTH_TAIL));
        let span = f64::from(hi.saturating_sub(lo)).max(1.0);
        let rgb: Vec<u8> = d
            .data
            .iter()
            .enumerate()
            .flat_map(|(i, &v)| {
                if v == 0 {
                    return [0, 0, 0];
                }
                let c = ramp(f64::from(v.saturating_sub(lo)) / span);
                // Off the fabric (when a mask says where it is) at half brightness.
                let off = frame.mask.as_ref().is_some_and(|m| !m.data[i]);
                if off { c.map(|x| x / 2) } else { c }
            })
            .collect();
        let png = png_rgb(d.width, d.height, &rgb)?;
        let unit_mm = frame.camera.depth_unit_mm;
        let cam = &frame.camera;
        let px = |p: [f64; 3]| det.pixel_of(cam, p).map(|q| [sig(q[0]), sig(q[1])]);
        let n = det.plane.normal;
        let candidates = det
            .candidates
            .iter()
            .take(max_candidates)
            .enumerate()
            .map(|(k, c)| {
                let dir = c.direction;
                // Across the strip, in the table: the table normal × the inward direction.
                let across = [
                    n[1] * dir[2] - n[2] * dir[1],
                    n[2] * dir[0] - n[0] * dir[2],
                    n[0] * dir[1] - n[1] * dir[0],
                ];
                let norm = (across.iter().map(|a| a * a).sum::<f64>()).sqrt().max(1e-12);
                let h = 0.5 * finger_width_m / norm;
                let at = |along: f64, side: f64| {
                    std::array::from_fn(|i| c.point_m[i] + along * dir[i] + side * h * across[i])
                };
                let len = c.required_length_m;
                let corners = [at(0.0, -1.0), at(0.0, 1.0), at(len, 1.0), at(len, -1.0)];
                CandidateView {
                    rank: k + 1,
                    pixel: [sig(c.pixel[0]), sig(c.pixel[1])],
                    fingertips_px: c.fingertips_m.iter().filter_map(|&p| px(p)).collect(),
                    strip_px: corners.iter().filter_map(|&p| px(p)).collect(),
                    x_mm: sig(c.point_m[0] * 1e3),
                    y_mm: sig(c.point_m[1] * 1e3),
                    yaw_deg: sig(c.yaw_rad.to_degrees()),
                    available_mm: sig(c.available_length_m * 1e3),
                    required_mm: sig(c.required_length_m * 1e3),
                    margin_mm: sig(c.margin_m * 1e3),
                    score: sig(c.score),
                    edge_rms_mm: sig(c.edge_rms_m * 1e3),
                    valid_depth_fraction: sig(c.valid_depth_fraction),
                }
            })
            .collect();
        Ok(Self {
            title: format!(
                "detection: {} × {} px frame, {} feasible candidates",
                d.width,
                d.height,
                det.candidates.len()
            ),
            width_px: d.width,
            height_px: d.height,
            image: format!("data:image/png;base64,{}", base64(&png)),
            depth_range_mm: [f64::from(lo) * unit_mm, f64::from(hi) * unit_mm],
            outline_px: det.outline_px.iter().map(|l| thin_loop(l)).collect(),
            candidates,
            candidates_total: det.candidates.len(),
            reason: det.reason.clone(),
            frame: det.frame.name(),
        })
    }
}
