//! Pinch candidates along the outline: local edge line (PCA over an arc window), inward
//! direction, the finger-wide strip cast inward, fingertip checks and the score.

use crate::camera::Camera;
use crate::geom::{
    V2, V3, add3, axpy2, cross3, dot2, dot3, norm2, norm3, scale3, sub2, sub3, unit3,
};
use crate::outline::Loop;
use crate::plane::Plane;
use crate::region::Regions;
use crate::{DetectParams, Rejections};

/// The plane frame: 2D coordinates `(u, v)` [m] on the table, `origin` below the camera.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneFrame {
    pub(crate) plane: Plane,
    pub(crate) origin: V3,
    pub(crate) e1: V3,
    pub(crate) e2: V3,
    /// Height of the surface the outline is traced on (the fabric's top) [m].
    pub(crate) lift_m: f64,
}

impl PlaneFrame {
    pub(crate) fn new(plane: Plane, lift_m: f64) -> Self {
        let n = plane.normal;
        let origin = scale3(n, -plane.offset_m);
        let x = [1.0, 0.0, 0.0];
        let e1 = unit3(sub3(x, scale3(n, dot3(x, n))));
        let e2 = cross3(n, e1);
        Self { plane, origin, e1, e2, lift_m }
    }

    /// Camera-frame point of 2D plane coordinates at height `h` [m].
    pub(crate) fn point(&self, q: V2, h: f64) -> V3 {
        add3(
            add3(self.origin, scale3(self.plane.normal, h)),
            add3(scale3(self.e1, q[0]), scale3(self.e2, q[1])),
        )
    }

    /// In-plane direction as a camera-frame vector.
    pub(crate) fn direction(&self, d: V2) -> V3 {
        add3(scale3(self.e1, d[0]), scale3(self.e2, d[1]))
    }

    /// 2D plane coordinates where the ray of pixel `(x, y)` meets the traced surface.
    pub(crate) fn pixel_to_plane(&self, cam: &Camera, px: V2) -> Option<V2> {
        let x = self.plane.intersect(cam.ray(px[0], px[1]), self.lift_m)?;
        let r = sub3(x, self.origin);
        Some([dot3(r, self.e1), dot3(r, self.e2)])
    }
}

/// One candidate before it is moved to the output frame.
#[derive(Debug, Clone)]
pub(crate) struct Raw {
    pub(crate) point: V2,
    pub(crate) direction: V2,
    pub(crate) pixel: V2,
    pub(crate) available_m: f64,
    pub(crate) edge_rms_m: f64,
    pub(crate) valid_fraction: f64,
    pub(crate) limited_by_view: bool,
    pub(crate) fingertips: [V2; 2],
}

/// A traced loop in plane coordinates.
pub(crate) struct PlaneLoop {
    pub(crate) points: Vec<V2>,
    pub(crate) at_border: Vec<bool>,
}

pub(crate) fn to_plane(frame: &PlaneFrame, cam: &Camera, l: &Loop) -> Option<PlaneLoop> {
    let points =
        l.points.iter().map(|&p| frame.pixel_to_plane(cam, p)).collect::<Option<Vec<_>>>()?;
    Some(PlaneLoop { points, at_border: l.at_border.clone() })
}

/// Everything the candidate search reads.
pub(crate) struct Sampler<'a> {
    pub(crate) frame: &'a PlaneFrame,
    pub(crate) cam: &'a Camera,
    pub(crate) reg: &'a Regions,
    /// See `inside_sign` in the crate root.
    pub(crate) inside_sign: f64,
    pub(crate) params: &'a DetectParams,
}

enum Cell {
    Outside,
    Fabric { valid: bool },
    Other,
}

impl Sampler<'_> {
    fn index(&self, q: V2) -> Option<usize> {
        let px = self.cam.project(self.frame.point(q, self.frame.lift_m))?;
        let (x, y) = (px[0].round(), px[1].round());
        if x < 0.0 || y < 0.0 || x >= self.reg.width as f64 || y >= self.reg.height as f64 {
            return None;
        }
        Some(y as usize * self.reg.width + x as usize)
    }

    fn cell(&self, q: V2) -> Cell {
        match self.index(q) {
            None => Cell::Outside,
            Some(i) if self.reg.single_layer(i) => Cell::Fabric { valid: self.reg.valid[i] },
            Some(_) => Cell::Other,
        }
    }

    /// Single-layer fabric with valid depth in most of the 3×3 neighbourhood of `q`.
    fn fingertip_ok(&self, q: V2) -> bool {
        let Some(i) = self.index(q) else { return false };
        let (w, h) = (self.reg.width, self.reg.height);
        let (x, y) = (i % w, i / w);
        if x == 0 || y == 0 || x + 1 >= w || y + 1 >= h || !self.reg.single_layer(i) {
            return false;
        }
        let valid = [i - w - 1, i - w, i - w + 1, i - 1, i, i + 1, i + w - 1, i + w, i + w + 1]
            .iter()
            .filter(|&&j| self.reg.valid[j] && self.reg.single_layer(j))
            .count();
        valid >= 5
    }

    /// Marches from `q0` along `d` until it leaves single-layer fabric. Returns the length, the
    /// number of fabric steps with valid depth and in all, and whether the view ended it.
    fn march(&self, q0: V2, d: V2, ds: f64, entry: f64, cap: f64) -> (f64, usize, usize, bool) {
        let (mut s, mut inside, mut valid, mut total) = (0.0, false, 0, 0);
        while s <= cap {
            match self.cell(axpy2(q0, s, d)) {
                Cell::Fabric { valid: v } => {
                    inside = true;
                    total += 1;
                    valid += usize::from(v);
                }
                c => {
                    if inside || s > entry {
                        let len = if inside { (s - 0.5 * ds).max(0.0) } else { 0.0 };
                        return (len, valid, total, matches!(c, Cell::Outside));
                    }
                }
            }
            s += ds;
        }
        (cap, valid, total, false)
    }
}

/// Vertex indices of the arc window of half-length `half` around arclength `s0` (cyclic).
fn window(cum: &[f64], total: f64, s0: f64, half: f64) -> Vec<usize> {
    let n = cum.len();
    let i0 = cum.partition_point(|&c| c < s0).min(n - 1);
    let dist = |i: usize| {
        let d = (cum[i] - s0).abs();
        d.min(total - d)
    };
    let mut back = Vec::new();
    let mut i = i0;
    for _ in 0..n / 2 {
        i = (i + n - 1) % n;
        if dist(i) > half {
            break;
        }
        back.push(i);
    }
    back.reverse();
    back.push(i0);
    let mut j = i0;
    for _ in 0..n / 2 {
        j = (j + 1) % n;
        if dist(j) > half {
            break;
        }
        back.push(j);
    }
    back
}

/// Generates candidates along one loop.
pub(crate) fn along_loop(
    sampler: &Sampler<'_>,
    l: &PlaneLoop,
    out: &mut Vec<Raw>,
    rej: &mut Rejections,
) {
    let (p, frame, cam) = (sampler.params, sampler.frame, sampler.cam);
    let pinch_length_m = p.pinch_length.m();
    let inside_sign = sampler.inside_sign;
    let n = l.points.len();
    let mut cum = Vec::with_capacity(n);
    let mut acc = 0.0;
    for i in 0..n {
        cum.push(acc);
        acc += norm2(sub2(l.points[(i + 1) % n], l.points[i]));
    }
    let total = acc;
    if total < 2.0 * p.edge_window_m || n < 8 {
        return;
    }
    let half = 0.5 * p.edge_window_m;
    let samples = (total / p.sampling_step_m).floor() as usize;
    for k in 0..samples {
        let s0 = k as f64 * p.sampling_step_m;
        let idx = window(&cum, total, s0, half);
        if idx.iter().any(|&i| l.at_border[i]) {
            rej.image_border += 1;
            continue;
        }
        let m = idx.len() as f64;
        let c = idx
            .iter()
            .fold([0.0, 0.0], |a, &i| [a[0] + l.points[i][0] / m, a[1] + l.points[i][1] / m]);
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for &i in &idx {
            let r = sub2(l.points[i], c);
            sxx += r[0] * r[0];
            sxy += r[0] * r[1];
            syy += r[1] * r[1];
        }
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let mut t = [angle.cos(), angle.sin()];
        let (first, mid, last) =
            (l.points[idx[0]], l.points[idx[idx.len() / 2]], l.points[idx[idx.len() - 1]]);
        if dot2(t, sub2(last, first)) < 0.0 {
            t = [-t[0], -t[1]];
        }
        let (a, b) = (sub2(mid, first), sub2(last, mid));
        let turn = (a[0] * b[1] - a[1] * b[0]).atan2(dot2(a, b)).abs();
        if turn > p.max_turn_deg.to_radians() {
            rej.corner += 1;
            continue;
        }
        let rms = (idx
            .iter()
            .map(|&i| (-t[1] * (l.points[i][0] - c[0]) + t[0] * (l.points[i][1] - c[1])).powi(2))
            .sum::<f64>()
            / m)
            .sqrt();
        if rms > p.max_edge_rms_m {
            rej.rough += 1;
            continue;
        }
        // The loop point at s0, moved onto the fitted line.
        let q = l.points[cum.partition_point(|&x| x < s0).min(n - 1)];
        let point = axpy2(c, dot2(sub2(q, c), t), t);
        let d = [-t[1] * inside_sign, t[0] * inside_sign];
        let tips =
            [axpy2(point, p.edge_margin_m, d), axpy2(point, p.edge_margin_m + pinch_length_m, d)];
        if !tips.iter().all(|&f| sampler.fingertip_ok(f)) {
            rej.fingertip += 1;
            continue;
        }
        let range = norm3(frame.point(point, frame.lift_m));
        let px_m = range / cam.intrinsics.fx_px.min(cam.intrinsics.fy_px);
        // Lanes at most a pixel apart across the finger plus one pixel each side, so that a hole
        // grazing the strip's side is seen.
        let span = p.finger_width_m + 2.0 * px_m;
        let lanes = ((span / px_m).ceil() as usize + 1).max(3);
        let ds = 0.5 * px_m;
        let entry = 3.0 * px_m;
        let mut best = p.max_strip_length_m;
        let (mut valid, mut steps, mut by_view) = (0, 0, false);
        // Centre lane first: it usually bounds the others, which then stop early.
        let mut order: Vec<usize> = (0..lanes).collect();
        order.sort_by_key(|&j| (2 * j).abs_diff(lanes - 1));
        for j in order {
            let o = span * (j as f64 / (lanes - 1) as f64 - 0.5);
            let (len, v, tot, view) = sampler.march(axpy2(point, o, t), d, ds, entry, best);
            valid += v;
            steps += tot;
            if len < best {
                best = len;
                by_view = view;
            }
        }
        let pixel = cam.project(frame.point(point, frame.lift_m)).unwrap_or([f64::NAN; 2]);
        out.push(Raw {
            point,
            direction: d,
            pixel,
            available_m: best,
            edge_rms_m: rms,
            valid_fraction: if steps > 0 { valid as f64 / steps as f64 } else { 0.0 },
            limited_by_view: by_view,
            fingertips: tips,
        });
    }
}
