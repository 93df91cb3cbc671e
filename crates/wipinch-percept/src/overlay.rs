//! An RGB overlay of a detection: the frame in grey, the outline in green, candidates as lines
//! from the edge point along the strip (the best in yellow, the others in red).

use crate::{Detection, Frame};

/// Renders the overlay as RGB bytes (row-major, 3 per pixel) at the frame's size.
pub fn render(frame: &Frame, det: &Detection, max_candidates: usize) -> Vec<u8> {
    let (w, h) = (frame.depth.width as usize, frame.depth.height as usize);
    let grey: Vec<u8> = if let Some(img) = &frame.image {
        img.data.clone()
    } else {
        let valid: Vec<u16> = frame.depth.data.iter().copied().filter(|&d| d != 0).collect();
        let (lo, hi) =
            (valid.iter().copied().min().unwrap_or(0), valid.iter().copied().max().unwrap_or(1));
        let span = f64::from(hi.saturating_sub(lo).max(1));
        frame
            .depth
            .data
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let base = if d == 0 { 0.0 } else { 230.0 - 180.0 * f64::from(d - lo) / span };
                let m = frame.mask.as_ref().is_some_and(|m| m.data[i]);
                (base * if m { 0.8 } else { 1.0 }) as u8
            })
            .collect()
    };
    let mut rgb: Vec<u8> = grey.iter().flat_map(|&g| [g, g, g]).collect();
    let mut put = |x: f64, y: f64, c: [u8; 3]| {
        let (x, y) = (x.round(), y.round());
        if x >= 0.0 && y >= 0.0 && (x as usize) < w && (y as usize) < h {
            let k = 3 * (y as usize * w + x as usize);
            rgb[k..k + 3].copy_from_slice(&c);
        }
    };
    for l in &det.outline_px {
        for p in l {
            put(p[0], p[1], [0, 220, 0]);
        }
    }
    let cam = &frame.camera;
    for (k, c) in det.candidates.iter().take(max_candidates).enumerate().rev() {
        let colour = if k == 0 { [255, 230, 0] } else { [230, 30, 30] };
        // The strip's centre line, drawn from the edge pixel to the far fingertip's pixel.
        let Some(end) = det.pixel_of(cam, c.fingertips_m[1]) else { continue };
        let (a, b) = (c.pixel, end);
        let n = ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).max(1);
        for i in 0..=n {
            let t = i as f64 / n as f64;
            put(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), colour);
        }
        for dx in -2..=2 {
            for dy in -2..=2 {
                put(a[0] + f64::from(dx), a[1] + f64::from(dy), colour);
            }
        }
    }
    rgb
}
