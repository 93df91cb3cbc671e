//! A side photo of a cantilever test: the strip's centreline, in centimetres from the platform
//! edge, for `wipinch_mech::measure::photo` to read its bending from.
//!
//! The strip is told from the background as the fabric is from the table (Otsu's threshold, the
//! class that covers less of the image border); then, column by column from the edge, the run of
//! strip pixels nearest the previous one gives the centreline's row (the run's middle). A
//! column scan follows a strip whose tangent stays below the vertical, which a heavy cantilever's
//! does (its angle φ < 90° everywhere). The scan's last half thickness of arc, past the strip's
//! end, is dropped.

use crate::depth::GreyImage;
use crate::{Error, region};

/// Fewest columns a centreline spans: fewer do not show a curve to read.
pub const MIN_COLUMNS: usize = 20;
/// The farthest the centreline may move between neighbouring columns, in strip thicknesses:
/// farther is another object, and the strip's tip lies before it.
const MAX_JUMP_THICKNESSES: f64 = 3.0;
/// The farthest the centreline's first column may lie from the given edge point \[px\], beyond
/// half the strip's thickness.
const EDGE_TOLERANCE_PX: f64 = 4.0;

/// Where the strip leaves the platform in the photo, and the photo's scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhotoFrame {
    /// The strip's centreline at the platform edge, (column, row) \[px\]; the strip overhangs
    /// toward larger columns and droops toward larger rows (down the image).
    pub edge_px: [f64; 2],
    /// Pixels per centimetre in the plane of the strip.
    pub px_per_cm: f64,
}

/// The strip's centreline from the edge to its tip, (x right, y down) \[cm\] from the edge point,
/// one point per column. Errors: no strip at the edge, one that spans fewer than
/// [`MIN_COLUMNS`] columns, or one that does not droop.
pub fn centreline(img: &GreyImage, frame: PhotoFrame) -> Result<Vec<[f64; 2]>, Error> {
    let not = |reason: String| Error::NotACantilever { reason };
    let [ex, ey] = frame.edge_px;
    let (w, h) = (img.width as usize, img.height as usize);
    if !(ex >= 0.0 && ey >= 0.0 && ex < w as f64 && ey < h as f64) {
        return Err(not(format!(
            "the edge point ({ex}, {ey}) px lies outside the {w}×{h} px photo"
        )));
    }
    let mask = region::mask_from_image(img);
    let strip = |x: usize, y: usize| mask.data[y * w + x];
    let mut points = Vec::new();
    let mut row = ey;
    let mut thickness: Option<f64> = None;
    for x in ex.round() as usize..w {
        // The runs of strip pixels in this column: (middle row, length).
        let mut runs = Vec::new();
        let mut start = None;
        for y in 0..=h {
            match (y < h && strip(x, y), start) {
                (true, None) => start = Some(y),
                (false, Some(s)) => {
                    runs.push((0.5 * (s + y - 1) as f64, (y - s) as f64));
                    start = None;
                }
                _ => {}
            }
        }
        let Some(&(mid, len)) =
            runs.iter().min_by(|a, b| (a.0 - row).abs().total_cmp(&(b.0 - row).abs()))
        else {
            break;
        };
        match thickness {
            None => {
                if (mid - ey).abs() > 0.5 * len + EDGE_TOLERANCE_PX {
                    return Err(not(format!(
                        "no strip at the edge point ({ex}, {ey}) px: the nearest strip pixels \
                         in its column are centred on row {mid}"
                    )));
                }
                thickness = Some(len);
            }
            Some(t) if (mid - row).abs() > MAX_JUMP_THICKNESSES * t.max(1.0) => break,
            Some(_) => {}
        }
        row = mid;
        points.push([(x as f64 - ex) / frame.px_per_cm, (mid - ey) / frame.px_per_cm]);
    }
    // The scan runs on past the centreline's end by about half the strip's thickness (the end's
    // corners, or a rounded end): drop that much arc from the tip.
    let cap = 0.5 * thickness.unwrap_or(0.0) / frame.px_per_cm;
    let mut trimmed = 0.0;
    while points.len() > 1 {
        let [a, b] = [points[points.len() - 2], points[points.len() - 1]];
        let step = (b[0] - a[0]).hypot(b[1] - a[1]);
        if trimmed + step > cap {
            break;
        }
        trimmed += step;
        points.pop();
    }
    if points.len() < MIN_COLUMNS {
        return Err(not(format!(
            "the strip at the edge spans {} columns, at least {MIN_COLUMNS} are needed to read \
             its curve (is the edge point where the strip leaves the platform, the strip darker \
             or lighter than all around it?)",
            points.len()
        )));
    }
    let tip = points[points.len() - 1];
    if tip[1] * frame.px_per_cm < 1.0 {
        return Err(not(format!(
            "the strip does not droop: its tip is {:.1} px below the edge point",
            tip[1] * frame.px_per_cm
        )));
    }
    Ok(points)
}
