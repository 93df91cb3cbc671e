//! Pinch candidates along the outline: local edge line (PCA over an arc window), inward
//! direction, the finger-wide strip cast inward, fingertip checks and the score.

use crate::camera::Camera;
use crate::geom::{
    V2, V3, add3, axpy2, cross3, dot2, dot3, norm2, norm3, scale3, sub2, sub3, unit3,
};
use crate::outline::Loop;
use crate::plane::Plane;
use crate::region::{CELL_UNKNOWN, CELL_VALID, Regions, ViewLimit};
use crate::{DetectParams, Rejections};

/// The plane frame: 2D coordinates `(u, v)` \[m\] on the table, `origin` below the camera.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneFrame {
    pub(crate) plane: Plane,
    pub(crate) origin: V3,
    pub(crate) e1: V3,
    pub(crate) e2: V3,
    /// Height of the surface the outline is traced on (the fabric's top) \[m\].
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

    /// Camera-frame point of 2D plane coordinates at height `h` \[m\].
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

/// A traced loop in plane coordinates, with what bounds the view at each vertex.
pub(crate) struct PlaneLoop {
    pub(crate) points: Vec<V2>,
    pub(crate) limits: Vec<ViewLimit>,
}

pub(crate) fn to_plane(
    frame: &PlaneFrame,
    cam: &Camera,
    reg: &Regions,
    l: &Loop,
) -> Option<PlaneLoop> {
    let points =
        l.points.iter().map(|&p| frame.pixel_to_plane(cam, p)).collect::<Option<Vec<_>>>()?;
    let limits = l.points.iter().zip(&l.at_border).map(|(&p, &b)| reg.view_limit(p, b)).collect();
    Some(PlaneLoop { points, limits })
}

/// Everything the candidate search reads.
pub(crate) struct Sampler<'a> {
    pub(crate) frame: &'a PlaneFrame,
    pub(crate) cam: &'a Camera,
    pub(crate) reg: &'a Regions,
    /// See `inside_sign` in the crate root.
    pub(crate) inside_sign: f64,
    pub(crate) params: &'a DetectParams,
    /// Homography from plane coordinates `[u, v, 1]` on the traced surface to homogeneous pixels.
    homography: [[f64; 3]; 3],
}

impl<'a> Sampler<'a> {
    pub(crate) fn new(
        frame: &'a PlaneFrame,
        cam: &'a Camera,
        reg: &'a Regions,
        inside_sign: f64,
        params: &'a DetectParams,
    ) -> Self {
        let i = cam.intrinsics;
        let k = [[i.fx_px, 0.0, i.cx_px], [0.0, i.fy_px, i.cy_px], [0.0, 0.0, 1.0]];
        let o = frame.point([0.0, 0.0], frame.lift_m);
        // Columns e1, e2, o: camera point = [e1 e2 o]·[u, v, 1].
        let a = [0, 1, 2].map(|r| [frame.e1[r], frame.e2[r], o[r]]);
        let homography = crate::geom::mat_mul(&k, &a);
        Self { frame, cam, reg, inside_sign, params, homography }
    }

    /// Pixel index of the homogeneous pixel `ph`, if inside the image.
    fn pixel_index(&self, ph: V3) -> Option<usize> {
        if ph[2] <= 1e-12 {
            return None;
        }
        let (x, y) = ((ph[0] / ph[2]).round(), (ph[1] / ph[2]).round());
        if x < 0.0 || y < 0.0 || x >= self.reg.width as f64 || y >= self.reg.height as f64 {
            return None;
        }
        Some(y as usize * self.reg.width + x as usize)
    }

    fn index(&self, q: V2) -> Option<usize> {
        self.pixel_index(crate::geom::mat_vec(&self.homography, [q[0], q[1], 1.0]))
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

    /// Largest number of pixels per metre of the plane-to-image map at homogeneous pixel `ph`
    /// (the larger singular value of its Jacobian).
    fn pixels_per_m(&self, ph: V3) -> f64 {
        let h = &self.homography;
        let (x, y) = (ph[0] / ph[2], ph[1] / ph[2]);
        let j = [0, 1].map(|c| [(h[0][c] - x * h[2][c]) / ph[2], (h[1][c] - y * h[2][c]) / ph[2]]);
        let (a, b, c) = (dot2(j[0], j[0]), dot2(j[0], j[1]), dot2(j[1], j[1]));
        (0.5 * (a + c) + (0.25 * (a - c) * (a - c) + b * b).sqrt()).sqrt()
    }

    /// Casts the strip of `lanes` parallel lanes spanning `[−half, half]` along `t` from the edge
    /// point `p`, inward along `d`, in steps `ds`, and returns its length (where the first lane
    /// leaves single-layer fabric) and whether the image border ended it. A lane may start
    /// outside the fabric and enter it within `entry`. Through open fabric the strip skips
    /// ahead by the clearance disc: every lane point within it is known to be fabric.
    #[allow(clippy::too_many_arguments)]
    fn strip(
        &self,
        p: V2,
        t: V2,
        d: V2,
        half: f64,
        lanes: usize,
        ds: f64,
        entry: f64,
        cap: f64,
    ) -> (f64, bool) {
        let h = &self.homography;
        let hp = crate::geom::mat_vec(h, [p[0], p[1], 1.0]);
        let ht = crate::geom::mat_vec(h, [t[0], t[1], 0.0]);
        let hd = crate::geom::mat_vec(h, [d[0], d[1], 0.0]);
        let at = |o: f64, s: f64| [0, 1, 2].map(|k| hp[k] + o * ht[k] + s * hd[k]);
        let mut entered = vec![false; lanes];
        let mut s = 0.0;
        while s <= cap {
            if s > entry {
                let c = at(0.0, s);
                if let Some(i) = self.pixel_index(c) {
                    // 1.5 px for rounding to pixel centres, 0.9 for the map's change of scale.
                    let r_m =
                        0.9 * (f64::from(self.reg.clearance_px[i]) - 1.5) / self.pixels_per_m(c);
                    if r_m > half {
                        let skip = (r_m * r_m - half * half).sqrt();
                        if skip > ds {
                            s += skip;
                            continue;
                        }
                    }
                }
            }
            for (j, e) in entered.iter_mut().enumerate() {
                let o = half * (2.0 * j as f64 / (lanes - 1) as f64 - 1.0);
                match self.pixel_index(at(o, s)).map(|i| self.reg.cell[i]) {
                    Some(CELL_VALID | CELL_UNKNOWN) => *e = true,
                    c if *e || s > entry => {
                        return (if *e { (s - 0.5 * ds).max(0.0) } else { 0.0 }, c.is_none());
                    }
                    _ => {}
                }
            }
            s += ds;
        }
        (cap, false)
    }

    /// Fraction of single-layer pixels with valid depth along the centre line from `p` over `len`.
    fn valid_fraction(&self, p: V2, d: V2, len: f64, ds: f64) -> f64 {
        let n = ((len / ds).ceil() as usize).max(1);
        let (mut valid, mut all) = (0usize, 0usize);
        for k in 0..n {
            if let Some(c) = self.index(axpy2(p, k as f64 * ds, d)).map(|i| self.reg.cell[i]) {
                valid += usize::from(c == CELL_VALID);
                all += usize::from(c != crate::region::CELL_OTHER);
            }
        }
        if all == 0 { 0.0 } else { valid as f64 / all as f64 }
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
        // The view's end is not the fabric's: such stretches are never ranked.
        if idx.iter().any(|&i| l.limits[i] == ViewLimit::ImageBorder) {
            rej.image_border += 1;
            continue;
        }
        if idx.iter().any(|&i| l.limits[i] == ViewLimit::Occluded) {
            rej.occluded += 1;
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
        let (best, by_view) =
            sampler.strip(point, t, d, 0.5 * span, lanes, ds, entry, p.max_strip_length_m);
        let valid_fraction = sampler.valid_fraction(point, d, best, 2.0 * px_m);
        let Some(pixel) = cam.project(frame.point(point, frame.lift_m)) else { continue };
        out.push(Raw {
            point,
            direction: d,
            pixel,
            available_m: best,
            edge_rms_m: rms,
            valid_fraction,
            limited_by_view: by_view,
            fingertips: tips,
        });
    }
}
