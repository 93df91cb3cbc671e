//! The fabric region: heights above the table, the fabric mask (given, from an image, or from
//! height), raised parts (folds, second layers, obstacles), morphology and the largest component.

use crate::camera::Camera;
use crate::depth::{GreyImage, Mask};
use crate::plane::PlaneFit;
use crate::{DepthImage, DetectParams};

/// [`Regions::cell`]: not single-layer fabric (table, hole, fold, object).
pub(crate) const CELL_OTHER: u8 = 0;
/// [`Regions::cell`]: single-layer fabric with valid depth.
pub(crate) const CELL_VALID: u8 = 1;
/// [`Regions::cell`]: single-layer fabric without a depth measurement.
pub(crate) const CELL_UNKNOWN: u8 = 2;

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
    /// Median height of the fabric above the table \[m\] (its apparent thickness).
    pub(crate) layer_height_m: f64,
    /// When the fabric was found by height: smoothed height minus the threshold, positive on
    /// fabric, NaN where unknown. The outline is placed at its zero crossing (sub-pixel).
    pub(crate) edge_field: Option<Vec<f32>>,
    /// `CELL_*` per pixel: what a strip cast over it sees.
    pub(crate) cell: Vec<u8>,
    /// Euclidean distance \[px\] from each pixel centre to the nearest `CELL_OTHER` pixel centre
    /// or past the image border (lets a strip skip ahead through open fabric).
    pub(crate) clearance_px: Vec<f32>,
    /// Pixels within [`Regions::view_margin_px`] of a missing-depth region or of an occluder
    /// (something standing above the table off the fabric): an outline there is where the view
    /// of the fabric ends, not where the fabric does.
    pub(crate) occluded: Vec<bool>,
    /// The margin \[px\] around the image border, missing-depth regions and occluders.
    pub(crate) view_margin_px: usize,
}

/// Where an outline vertex lies, for the candidate search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ViewLimit {
    /// A fabric edge against the visible table.
    Edge,
    /// Within the margin of the image border: the fabric may continue out of view.
    ImageBorder,
    /// Next to a missing-depth region or an occluder: the fabric may continue behind it.
    Occluded,
}

impl Regions {
    /// What bounds the view at the outline vertex `p` (pixel coordinates); `at_border` is the
    /// tracer's own flag for a crossing into the image's pad.
    pub(crate) fn view_limit(&self, p: [f64; 2], at_border: bool) -> ViewLimit {
        let m = self.view_margin_px as f64;
        let (x, y) = (p[0].round(), p[1].round());
        let (w, h) = (self.width as f64, self.height as f64);
        if at_border || x < m || y < m || x >= w - m || y >= h - m {
            return ViewLimit::ImageBorder;
        }
        if self.occluded[y as usize * self.width + x as usize] {
            ViewLimit::Occluded
        } else {
            ViewLimit::Edge
        }
    }

    /// True where the pixel is single-layer fabric.
    pub(crate) fn single_layer(&self, i: usize) -> bool {
        self.fabric[i] && !self.raised[i]
    }
}

/// Box mean of radius `r` over the valid pixels: `(mean, count)` per pixel. Separable running
/// sums (rows, then columns), in f64 so long rows lose no precision.
fn box_mean(w: usize, h: usize, r: usize, value: impl Fn(usize) -> Option<f64>) -> Vec<(f32, u32)> {
    let mut sum = vec![0.0f64; w * h];
    let mut cnt = vec![0u32; w * h];
    let mut vals = vec![0.0f64; w];
    let mut ok = vec![0u32; w];
    for y in 0..h {
        for x in 0..w {
            let v = value(y * w + x);
            vals[x] = v.unwrap_or(0.0);
            ok[x] = u32::from(v.is_some());
        }
        let (mut s, mut c) = (0.0, 0u32);
        for x in 0..r.min(w) {
            s += vals[x];
            c += ok[x];
        }
        for x in 0..w {
            if x + r < w {
                s += vals[x + r];
                c += ok[x + r];
            }
            if x > r {
                s -= vals[x - r - 1];
                c -= ok[x - r - 1];
            }
            sum[y * w + x] = s;
            cnt[y * w + x] = c;
        }
    }
    let mut out = vec![(0.0f32, 0u32); w * h];
    let mut s = vec![0.0f64; w];
    let mut c = vec![0u32; w];
    for y in 0..r.min(h) {
        for x in 0..w {
            s[x] += sum[y * w + x];
            c[x] += cnt[y * w + x];
        }
    }
    for y in 0..h {
        if y + r < h {
            let k = (y + r) * w;
            for x in 0..w {
                s[x] += sum[k + x];
                c[x] += cnt[k + x];
            }
        }
        if y > r {
            let k = (y - r - 1) * w;
            for x in 0..w {
                s[x] -= sum[k + x];
                c[x] -= cnt[k + x];
            }
        }
        for x in 0..w {
            out[y * w + x] =
                (if c[x] > 0 { (s[x] / f64::from(c[x])) as f32 } else { f32::NAN }, c[x]);
        }
    }
    out
}

/// One sliding-window pass of [`morph`] over `n` lines of `len` pixels, `stride` apart along
/// a line and `step` between lines.
#[allow(clippy::too_many_arguments)]
fn morph_pass(
    src: &[bool],
    dst: &mut [bool],
    len: usize,
    n: usize,
    along: usize,
    across: usize,
    r: usize,
    grow: bool,
) {
    for line in 0..n {
        let base = line * across;
        // Hits in the window: set pixels when growing, clear ones when eroding; outside the image
        // counts as background.
        let hit = |i: usize| usize::from(src[base + i * along] == grow);
        let mut count: usize = (0..r.min(len)).map(hit).sum();
        for i in 0..len {
            if i + r < len {
                count += hit(i + r);
            }
            if i > r {
                count -= hit(i - r - 1);
            }
            let full = i >= r && i + r < len;
            dst[base + i * along] = if grow { count > 0 } else { count == 0 && full };
        }
    }
}

/// Binary erosion (`grow = false`) or dilation (`grow = true`) by a `(2r+1)²` square, separably.
fn morph(m: &[bool], w: usize, h: usize, r: usize, grow: bool) -> Vec<bool> {
    if r == 1 && w >= 2 && h >= 2 {
        return morph3(m, w, h, grow);
    }
    let mut rows = vec![false; m.len()];
    morph_pass(m, &mut rows, w, h, 1, w, r, grow);
    let mut out = vec![false; m.len()];
    morph_pass(&rows, &mut out, h, w, w, 1, r, grow);
    out
}

/// [`morph`] for the 3 × 3 square, with plain neighbour operations (the common case, fast).
fn morph3(m: &[bool], w: usize, h: usize, grow: bool) -> Vec<bool> {
    // Outside the image is background: erosion clears the border, dilation ignores it.
    let op = |a: bool, b: bool, c: bool| if grow { a | b | c } else { a & b & c };
    let mut rows = vec![false; m.len()];
    for (src, dst) in m.chunks_exact(w).zip(rows.chunks_exact_mut(w)) {
        dst[0] = if grow { src[0] | src[1] } else { false };
        dst[w - 1] = if grow { src[w - 2] | src[w - 1] } else { false };
        for x in 1..w - 1 {
            dst[x] = op(src[x - 1], src[x], src[x + 1]);
        }
    }
    let mut out = vec![false; m.len()];
    for y in 0..h {
        let dst = &mut out[y * w..(y + 1) * w];
        if y == 0 || y == h - 1 {
            if grow {
                let (a, b) =
                    if y == 0 { (0, w.min(m.len() - w)) } else { ((h - 2) * w, (h - 1) * w) };
                for x in 0..w {
                    dst[x] = rows[a + x] | rows[b + x];
                }
            }
            continue;
        }
        let (up, mid, down) =
            (&rows[(y - 1) * w..y * w], &rows[y * w..(y + 1) * w], &rows[(y + 1) * w..(y + 2) * w]);
        for x in 0..w {
            dst[x] = op(up[x], mid[x], down[x]);
        }
    }
    out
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
    // Seeds: the valid pixels next to a missing one (the rest never reach a missing pixel first).
    let mut queue: std::collections::VecDeque<usize> = (0..valid.len())
        .filter(|&i| {
            let (x, y) = (i % w, i / w);
            valid[i]
                && ((x > 0 && !valid[i - 1])
                    || (x + 1 < w && !valid[i + 1])
                    || (y > 0 && !valid[i - w])
                    || (y + 1 < h && !valid[i + w]))
        })
        .collect();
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

/// A lower bound of the distance \[px\] to the nearest `CELL_OTHER` pixel centre or beyond the
/// image border: the 3-4 chamfer distance (two raster passes), which exceeds the Euclidean one
/// by at most 5.5 %, divided by 3 · 1.06.
fn clearance(cell: &[u8], w: usize, h: usize) -> Vec<f32> {
    const BIG: u32 = u32::MAX / 2;
    let mut d: Vec<u32> = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let border = 3 * (x + 1).min(y + 1).min(w - x).min(h - y) as u32;
            if cell[i] == CELL_OTHER { 0 } else { border.min(BIG) }
        })
        .collect();
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let mut v = d[i];
            if x > 0 {
                v = v.min(d[i - 1] + 3);
            }
            if y > 0 {
                v = v.min(d[i - w] + 3);
                if x > 0 {
                    v = v.min(d[i - w - 1] + 4);
                }
                if x + 1 < w {
                    v = v.min(d[i - w + 1] + 4);
                }
            }
            d[i] = v;
        }
    }
    for y in (0..h).rev() {
        for x in (0..w).rev() {
            let i = y * w + x;
            let mut v = d[i];
            if x + 1 < w {
                v = v.min(d[i + 1] + 3);
            }
            if y + 1 < h {
                v = v.min(d[i + w] + 3);
                if x + 1 < w {
                    v = v.min(d[i + w + 1] + 4);
                }
                if x > 0 {
                    v = v.min(d[i + w - 1] + 4);
                }
            }
            d[i] = v;
        }
    }
    d.iter().map(|&v| v as f32 / (3.0 * 1.06)).collect()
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
    // Thresholds follow the noise of each mean, which grows where missing pixels thin it out.
    let inv_sqrt: Vec<f64> = (0..=n_box as usize).map(|n| 1.0 / (n.max(1) as f64).sqrt()).collect();
    let above_layer = |m: (f32, u32), k: f64, floor: f64| {
        m.1 > 0 && f64::from(m.0) - layer > floor.max(k * fit.sigma_m * inv_sqrt[m.1 as usize])
    };
    let strong: Vec<bool> =
        (0..w * h).map(|i| usable(i) && above_layer(smooth[i], 4.0, p.min_step_m)).collect();
    let near = morph(&strong, w, h, 1, true);
    // The 3 × 3 mean is only needed next to strong pixels, which are few.
    let fine = |i: usize| -> (f32, u32) {
        let (x, y) = (i % w, i / w);
        let (mut s, mut n) = (0.0f32, 0u32);
        for yy in y.saturating_sub(1)..(y + 2).min(h) {
            for xx in x.saturating_sub(1)..(x + 2).min(w) {
                let j = yy * w + xx;
                if valid[j] {
                    s += heights[j];
                    n += 1;
                }
            }
        }
        (if n > 0 { s / n as f32 } else { f32::NAN }, n)
    };
    let weak = |i: usize| {
        let m = fine(i);
        m.1 >= 3 && above_layer(m, 3.0, 0.5 * p.min_step_m)
    };
    let raised: Vec<bool> = (0..w * h).map(|i| strong[i] || (near[i] && weak(i))).collect();
    let cell: Vec<u8> = (0..w * h)
        .map(|i| match (fabric[i] && !raised[i], valid[i]) {
            (false, _) => CELL_OTHER,
            (true, true) => CELL_VALID,
            (true, false) => CELL_UNKNOWN,
        })
        .collect();
    let clearance_px = clearance(&cell, w, h);
    // Missing depth off the fabric, opened so isolated dropouts do not count (blobs and
    // shadows do), and raised things off the fabric (objects), grown by the margin.
    let margin = p.morph_radius_px + p.smoothing_radius_px + 1;
    let missing: Vec<bool> = (0..w * h).map(|i| !valid[i] && !fabric[i]).collect();
    let missing = morph(&morph(&missing, w, h, 1, false), w, h, 1, true);
    let blocking: Vec<bool> = (0..w * h).map(|i| missing[i] || (raised[i] && !fabric[i])).collect();
    let occluded = morph(&blocking, w, h, margin, true);
    Regions {
        width: w,
        height: h,
        fabric,
        raised,
        valid,
        layer_height_m: layer,
        edge_field,
        cell,
        clearance_px,
        occluded,
        view_margin_px: margin,
    }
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
    fn clearance_is_a_tight_lower_bound_of_the_euclidean_distance() {
        let (w, h) = (60, 45);
        let cell: Vec<u8> = (0..w * h)
            .map(|i| if [700, 701, 2000].contains(&i) { CELL_OTHER } else { CELL_VALID })
            .collect();
        let c = clearance(&cell, w, h);
        for (i, &ci) in c.iter().enumerate() {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            let mut best = (x + 1.0).min(y + 1.0).min(w as f32 - x).min(h as f32 - y);
            for j in (0..w * h).filter(|&j| cell[j] == CELL_OTHER) {
                best =
                    best.min(((x - (j % w) as f32).powi(2) + (y - (j / w) as f32).powi(2)).sqrt());
            }
            assert!(ci <= best + 1e-4 && ci >= 0.88 * best, "pixel {i}: {ci} vs {best}");
        }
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
