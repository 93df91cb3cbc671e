//! The fabric region: heights above the table, the fabric mask (given, from an image, or from
//! height), raised parts (folds, second layers, obstacles), morphology and the largest component.

use crate::camera::Camera;
use crate::depth::{GreyImage, Mask};
use crate::plane::PlaneFit;
use crate::{DepthImage, DetectParams};

/// Per-pixel classification of one frame.
#[derive(Debug, Clone)]
pub(crate) struct Regions {
    pub(crate) width: usize,
    pub(crate) height: usize,
    /// The fabric region (largest 4-connected component), holes excluded.
    pub(crate) fabric: Vec<bool>,
    /// Pixels standing clearly above the single fabric layer: a fold, a second layer, an object.
    pub(crate) raised: Vec<bool>,
    /// Pixels with a depth measurement.
    pub(crate) valid: Vec<bool>,
    /// Median height of the fabric above the table [m] (its apparent thickness).
    pub(crate) layer_height_m: f64,
    /// When the fabric was found by height: smoothed height minus the threshold, positive on
    /// fabric, NaN where unknown. The outline is placed at its zero crossing (sub-pixel).
    pub(crate) edge_field: Option<Vec<f32>>,
}

impl Regions {
    /// True where the pixel is single-layer fabric.
    pub(crate) fn single_layer(&self, i: usize) -> bool {
        self.fabric[i] && !self.raised[i]
    }
}

/// Summed-area table of `(value, count)` for box means over valid pixels.
struct BoxSums {
    w: usize,
    sum: Vec<f64>,
    cnt: Vec<u32>,
}

impl BoxSums {
    fn new(w: usize, h: usize, value: impl Fn(usize) -> Option<f64>) -> Self {
        let (w1, h1) = (w + 1, h + 1);
        let mut sum = vec![0.0; w1 * h1];
        let mut cnt = vec![0u32; w1 * h1];
        for y in 0..h {
            let (mut rs, mut rc) = (0.0, 0u32);
            for x in 0..w {
                if let Some(v) = value(y * w + x) {
                    rs += v;
                    rc += 1;
                }
                let k = (y + 1) * w1 + x + 1;
                sum[k] = sum[k - w1] + rs;
                cnt[k] = cnt[k - w1] + rc;
            }
        }
        Self { w: w1, sum, cnt }
    }

    /// `(sum, count)` over the window `[x0, x1) × [y0, y1)`.
    fn window(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> (f64, u32) {
        let w = self.w;
        let s = self.sum[y1 * w + x1] - self.sum[y0 * w + x1] - self.sum[y1 * w + x0]
            + self.sum[y0 * w + x0];
        let c = self.cnt[y1 * w + x1] + self.cnt[y0 * w + x0]
            - self.cnt[y0 * w + x1]
            - self.cnt[y1 * w + x0];
        (s, c)
    }
}

/// Box mean of radius `r` over the valid pixels: `(mean, count)` per pixel.
fn box_mean(w: usize, h: usize, r: usize, value: impl Fn(usize) -> Option<f64>) -> Vec<(f32, u32)> {
    let sums = BoxSums::new(w, h, value);
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        let (y0, y1) = (y.saturating_sub(r), (y + r + 1).min(h));
        for x in 0..w {
            let (s, c) = sums.window(x.saturating_sub(r), y0, (x + r + 1).min(w), y1);
            out.push((if c > 0 { (s / f64::from(c)) as f32 } else { f32::NAN }, c));
        }
    }
    out
}

/// Binary erosion (`grow = false`) or dilation (`grow = true`) by a `(2r+1)²` square, separably.
fn morph(m: &[bool], w: usize, h: usize, r: usize, grow: bool) -> Vec<bool> {
    let pass = |src: &[bool], len: usize, n: usize, at: &dyn Fn(usize, usize) -> usize| {
        let mut dst = vec![false; src.len()];
        for line in 0..n {
            // Count of "hits" in the sliding window; outside the image counts as background.
            let mut count = 0usize;
            let hit = |i: usize| src[at(line, i)] == grow;
            for i in 0..r.min(len) {
                count += usize::from(hit(i));
            }
            for i in 0..len {
                if i + r < len {
                    count += usize::from(hit(i + r));
                }
                if i > r {
                    count -= usize::from(hit(i - r - 1));
                }
                let lo = i.saturating_sub(r);
                let hi = (i + r + 1).min(len);
                let full = hi - lo == 2 * r + 1;
                dst[at(line, i)] = if grow { count > 0 } else { count == 0 && full };
            }
        }
        dst
    };
    let rows = pass(m, w, h, &|y, x| y * w + x);
    pass(&rows, h, w, &|x, y| y * w + x)
}

/// Keeps the largest 4-connected component of `m`; returns it and its pixel count.
fn largest_component(m: &[bool], w: usize, h: usize) -> (Vec<bool>, usize) {
    let mut label = vec![0u32; m.len()];
    let mut stack = Vec::new();
    let (mut best, mut best_size, mut next) = (0u32, 0usize, 0u32);
    for start in 0..m.len() {
        if !m[start] || label[start] != 0 {
            continue;
        }
        next += 1;
        label[start] = next;
        stack.push(start);
        let mut size = 0;
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % w, i / w);
            let mut visit = |j: usize| {
                if m[j] && label[j] == 0 {
                    label[j] = next;
                    stack.push(j);
                }
            };
            if x > 0 {
                visit(i - 1);
            }
            if x + 1 < w {
                visit(i + 1);
            }
            if y > 0 {
                visit(i - w);
            }
            if y + 1 < h {
                visit(i + w);
            }
        }
        if size > best_size {
            (best, best_size) = (next, size);
        }
    }
    (label.iter().map(|&l| l != 0 && l == best).collect(), best_size)
}

/// Gives every missing pixel the class of a nearest valid pixel (breadth-first from the valid
/// ones, 4-connected), so blobs of missing depth inside the cloth stay cloth.
fn fill_missing(mut class: Vec<bool>, valid: &[bool], w: usize, h: usize) -> Vec<bool> {
    let mut done = valid.to_vec();
    let mut queue: std::collections::VecDeque<usize> =
        (0..valid.len()).filter(|&i| valid[i]).collect();
    while let Some(i) = queue.pop_front() {
        let (x, y) = (i % w, i / w);
        for (ok, j) in [
            (x > 0, i.wrapping_sub(1)),
            (x + 1 < w, i + 1),
            (y > 0, i.wrapping_sub(w)),
            (y + 1 < h, i + w),
        ] {
            if ok && !done[j] {
                done[j] = true;
                class[j] = class[i];
                queue.push_back(j);
            }
        }
    }
    class
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let k = v.len() / 2;
    Some(*v.select_nth_unstable_by(k, f64::total_cmp).1)
}

/// A fabric mask from a grey image: Otsu's threshold splits it in two classes, and the fabric is
/// the class that covers less of the image border (the cloth lies inside the view on the table).
pub(crate) fn mask_from_image(img: &GreyImage) -> Mask {
    let mut hist = [0u64; 256];
    for &v in &img.data {
        hist[v as usize] += 1;
    }
    let total: u64 = hist.iter().sum();
    let sum_all: f64 = hist.iter().enumerate().map(|(i, &c)| i as f64 * c as f64).sum();
    let (mut w0, mut sum0, mut best, mut thr) = (0u64, 0.0, -1.0, 0u8);
    for (t, &c) in hist.iter().enumerate() {
        w0 += c;
        sum0 += t as f64 * c as f64;
        let w1 = total - w0;
        if w0 == 0 || w1 == 0 {
            continue;
        }
        let (m0, m1) = (sum0 / w0 as f64, (sum_all - sum0) / w1 as f64);
        let between = w0 as f64 * w1 as f64 * (m0 - m1).powi(2);
        if between > best {
            (best, thr) = (between, t as u8);
        }
    }
    let (w, h) = (img.width as usize, img.height as usize);
    let bright = |i: usize| img.data[i] > thr;
    let border: Vec<usize> = (0..w)
        .flat_map(|x| [x, (h - 1) * w + x])
        .chain((0..h).flat_map(|y| [y * w, y * w + w - 1]))
        .collect();
    let bright_border = border.iter().filter(|&&i| bright(i)).count();
    let fabric_bright = bright_border * 2 < border.len();
    Mask {
        width: img.width,
        height: img.height,
        data: (0..w * h).map(|i| bright(i) == fabric_bright).collect(),
    }
}

/// Classifies every pixel of the frame. `mask` is the fabric mask if one was given or derived
/// from an image; otherwise the fabric is what stands above the table.
pub(crate) fn classify(
    depth: &DepthImage,
    camera: &Camera,
    fit: &PlaneFit,
    mask: Option<&Mask>,
    p: &DetectParams,
) -> Regions {
    let (w, h) = (depth.width as usize, depth.height as usize);
    let unit_m = camera.depth_unit_mm * 1e-3;
    let valid: Vec<bool> = depth.data.iter().map(|&d| d != 0).collect();
    let mut heights = vec![f32::NAN; w * h];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if valid[i] {
                let r = camera.ray(x as f64, y as f64);
                let z = f64::from(depth.data[i]) * unit_m;
                heights[i] = fit.plane.height_m([r[0] * z, r[1] * z, z]) as f32;
            }
        }
    }
    let r = p.smoothing_radius_px;
    let smooth = box_mean(w, h, r, |i| valid[i].then(|| f64::from(heights[i])));
    let n_box = ((2 * r + 1) * (2 * r + 1)) as f64;
    // Noise of a box mean over the (mostly valid) window.
    let sigma_s = fit.sigma_m / n_box.sqrt();
    let usable = |i: usize| smooth[i].1 as f64 >= 0.2 * n_box;

    let mut edge_field = None;
    let raw: Vec<bool> = match mask {
        Some(m) => m.data.clone(),
        None => {
            let floor = p.min_fabric_height_m.max(4.0 * sigma_s);
            let above = |i: usize, t: f64| {
                let hs = f64::from(smooth[i].0);
                usable(i) && hs > t && hs < p.max_fabric_height_m
            };
            let coarse: Vec<f64> =
                (0..w * h).filter(|&i| above(i, floor)).map(|i| f64::from(smooth[i].0)).collect();
            // Threshold at half the layer height: the box-blurred step crosses it at the true edge.
            let t = median(coarse).map_or(floor, |m| (0.5 * m).max(2.5 * sigma_s));
            let by_height: Vec<bool> = (0..w * h).map(|i| above(i, t)).collect();
            edge_field = Some(
                (0..w * h)
                    .map(|i| if usable(i) { smooth[i].0 - t as f32 } else { f32::NAN })
                    .collect(),
            );
            fill_missing(by_height, &valid, w, h)
        }
    };
    let mr = p.morph_radius_px;
    let opened = morph(&morph(&raw, w, h, mr, false), w, h, mr, true);
    let closed = morph(&morph(&opened, w, h, mr, true), w, h, mr, false);
    let (fabric, _) = largest_component(&closed, w, h);
    let layer = median(
        (0..w * h).filter(|&i| fabric[i] && usable(i)).map(|i| f64::from(smooth[i].0)).collect(),
    )
    .unwrap_or(0.0);
    // Raised parts: where the 5 × 5 mean clears the step, plus the pixels next to those whose
    // lighter 3 × 3 mean clears half of it (so a folded corner's tip keeps its extent and the
    // strip stops short of a fold, not on it). Growing by one pixel only keeps noise from leaking.
    let fine = box_mean(w, h, 1, |i| valid[i].then(|| f64::from(heights[i])));
    // Thresholds follow the noise of each mean, which grows where missing pixels thin it out.
    let above_layer = |m: (f32, u32), k: f64, floor: f64| {
        m.1 > 0 && f64::from(m.0) - layer > floor.max(k * fit.sigma_m / f64::from(m.1).sqrt())
    };
    let strong: Vec<bool> =
        (0..w * h).map(|i| usable(i) && above_layer(smooth[i], 4.0, p.min_step_m)).collect();
    let weak: Vec<bool> = (0..w * h)
        .map(|i| fine[i].1 >= 3 && above_layer(fine[i], 3.0, 0.5 * p.min_step_m))
        .collect();
    let near = morph(&strong, w, h, 1, true);
    let raised: Vec<bool> = (0..w * h).map(|i| strong[i] || (near[i] && weak[i])).collect();
    Regions { width: w, height: h, fabric, raised, valid, layer_height_m: layer, edge_field }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erosion_and_dilation_of_a_square() {
        let (w, h) = (7, 7);
        let m: Vec<bool> =
            (0..49).map(|i| (2..5).contains(&(i % w)) && (2..5).contains(&(i / w))).collect();
        let e = morph(&m, w, h, 1, false);
        assert_eq!(e.iter().filter(|&&b| b).count(), 1);
        assert!(e[3 * w + 3]);
        let d = morph(&m, w, h, 1, true);
        assert_eq!(d.iter().filter(|&&b| b).count(), 25);
    }

    #[test]
    fn largest_component_is_kept() {
        let (w, h) = (6, 3);
        #[rustfmt::skip]
        let m = [true, true, false, false, true, false,
                 true, true, false, false, false, false,
                 false, false, false, true, true, true].map(|b| b);
        let (c, n) = largest_component(&m, w, h);
        assert_eq!(n, 4);
        assert!(c[0] && c[7] && !c[4] && !c[15]);
    }

    #[test]
    fn otsu_picks_the_class_off_the_border() {
        let (w, h) = (20u32, 10u32);
        let data =
            (0..200)
                .map(|i| {
                    if (5..15).contains(&(i % 20)) && (3..7).contains(&(i / 20)) { 40 } else { 200 }
                })
                .collect();
        let m = mask_from_image(&GreyImage { width: w, height: h, data });
        assert_eq!(m.data.iter().filter(|&&b| b).count(), 40);
        assert!(m.data[5 * 20 + 10]);
    }
}
