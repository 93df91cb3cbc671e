//! The outline of a binary region, holes included: marching squares through the midpoints
//! between inside and outside pixel centres, linked into closed, consistently oriented loops.
//!
//! Orientation: walking along a loop in pixel coordinates `(x right, y down)`, the region lies on
//! the side of `(−t_y, t_x)` for the direction `t`.

/// One closed loop of the outline, in pixel coordinates.
#[derive(Debug, Clone)]
pub(crate) struct Loop {
    /// Vertices `[x, y]` in pixel coordinates (pixel centres are integers).
    pub(crate) points: Vec<[f64; 2]>,
    /// True where the vertex lies between a region pixel on the image border and the outside of
    /// the image: an artefact of the field of view, not an edge of the fabric.
    pub(crate) at_border: Vec<bool>,
}

/// Traces every boundary loop of `m` (`w × h`, row-major). Each vertex lies between an inside
/// and an outside pixel centre: at the zero crossing of `field` when it is given and changes
/// sign there (positive inside), else at the midpoint.
pub(crate) fn trace(m: &[bool], w: usize, h: usize, field: Option<&[f32]>) -> Vec<Loop> {
    // Padded grid: pixel (x, y) of the image sits at (x + 1, y + 1); the pad is outside.
    let (pw, ph) = (w + 2, h + 2);
    let at = |x: usize, y: usize| -> bool {
        x >= 1 && y >= 1 && x <= w && y <= h && m[(y - 1) * w + (x - 1)]
    };
    // Crossing ids: horizontal edge between (x,y)-(x+1,y) = 2(y·pw+x); vertical (x,y)-(x,y+1) = +1.
    const NONE: u32 = u32::MAX;
    let mut next = vec![NONE; 2 * pw * ph];
    let mut starts = Vec::new();
    let hz = |x: usize, y: usize| (2 * (y * pw + x)) as u32;
    let vt = |x: usize, y: usize| (2 * (y * pw + x) + 1) as u32;
    for y in 0..ph - 1 {
        for x in 0..pw - 1 {
            let (a, b, c, d) = (at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1));
            let case = u8::from(a) | u8::from(b) << 1 | u8::from(c) << 2 | u8::from(d) << 3;
            let (top, right, bottom, left) = (hz(x, y), vt(x + 1, y), hz(x, y + 1), vt(x, y));
            // Segments (from, to) with the inside on the (−t_y, t_x) side. In image coordinates that
            // side is the walker's right-hand side when y points down.
            let segs: &[(u32, u32)] = match case {
                0 | 15 => &[],
                1 => &[(top, left)],
                2 => &[(right, top)],
                3 => &[(right, left)],
                4 => &[(bottom, right)],
                5 => &[(top, left), (bottom, right)],
                6 => &[(bottom, top)],
                7 => &[(bottom, left)],
                8 => &[(left, bottom)],
                9 => &[(top, bottom)],
                10 => &[(right, top), (left, bottom)],
                11 => &[(right, bottom)],
                12 => &[(left, right)],
                13 => &[(top, right)],
                14 => &[(left, top)],
                _ => unreachable!(),
            };
            for &(from, to) in segs {
                next[from as usize] = to;
                starts.push(from);
            }
        }
    }
    let value = |x: usize, y: usize| -> f32 {
        match field {
            Some(f) if x >= 1 && y >= 1 && x <= w && y <= h => f[(y - 1) * w + (x - 1)],
            _ => f32::NAN,
        }
    };
    let point = |id: u32| -> [f64; 2] {
        let cell = (id / 2) as usize;
        let (cx, cy) = (cell % pw, cell / pw);
        let (x2, y2) = if id.is_multiple_of(2) { (cx + 1, cy) } else { (cx, cy + 1) };
        let (fa, fb) = (value(cx, cy), value(x2, y2));
        // Sign agreement with the mask: a's side must be the inside one.
        let a_in = at(cx, cy);
        let frac = if (fa > 0.0) == a_in && (fb > 0.0) != a_in && fa.is_finite() && fb.is_finite() {
            f64::from(fa / (fa - fb))
        } else {
            0.5
        };
        let (x, y) = (cx as f64 - 1.0, cy as f64 - 1.0);
        if id.is_multiple_of(2) { [x + frac, y] } else { [x, y + frac] }
    };
    let border = |id: u32| -> bool {
        let cell = (id / 2) as usize;
        let (x, y) = (cell % pw, cell / pw);
        // The crossing joins pixel (x,y) with (x+1,y) or (x,y+1); one of them in the pad.
        let (x2, y2) = if id.is_multiple_of(2) { (x + 1, y) } else { (x, y + 1) };
        let pad = |x: usize, y: usize| x == 0 || y == 0 || x == pw - 1 || y == ph - 1;
        pad(x, y) || pad(x2, y2)
    };
    let mut loops = Vec::new();
    for s in starts {
        if next[s as usize] == NONE {
            continue;
        }
        let mut points = Vec::new();
        let mut at_border = Vec::new();
        let mut id = s;
        loop {
            let n = next[id as usize];
            if n == NONE {
                break;
            }
            next[id as usize] = NONE;
            points.push(point(id));
            at_border.push(border(id));
            id = n;
            if id == s {
                break;
            }
        }
        loops.push(Loop { points, at_border });
    }
    loops
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Twice the signed area by the shoelace formula.
    fn area2(p: &[[f64; 2]]) -> f64 {
        (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum()
    }

    #[test]
    fn square_with_hole_gives_two_loops_inside_on_the_left() {
        let (w, h) = (12, 12);
        let m: Vec<bool> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                (2..10).contains(&x)
                    && (2..10).contains(&y)
                    && !((5..7).contains(&x) && (5..7).contains(&y))
            })
            .collect();
        let loops = trace(&m, w, h, None);
        assert_eq!(loops.len(), 2);
        for l in &loops {
            // Inside on the (−t_y, t_x) side of every segment.
            for i in 0..l.points.len() {
                let (a, b) = (l.points[i], l.points[(i + 1) % l.points.len()]);
                let t = [b[0] - a[0], b[1] - a[1]];
                let l = (t[0] * t[0] + t[1] * t[1]).sqrt();
                let probe =
                    [(a[0] + b[0]) / 2.0 - 0.5 * t[1] / l, (a[1] + b[1]) / 2.0 + 0.5 * t[0] / l];
                let (px, py) = (probe[0].round() as usize, probe[1].round() as usize);
                assert!(m[py * w + px], "inside not on the left at {a:?}→{b:?}");
            }
            assert!(!l.at_border.iter().any(|&b| b));
        }
        // Outer loop: midpoint square from 1.5 to 9.5 → area 8² = 64 minus the cut corners (4 × ½·½·½).
        let areas: Vec<f64> = loops.iter().map(|l| area2(&l.points).abs() / 2.0).collect();
        assert!(areas.iter().any(|a| (a - (64.0 - 0.5)).abs() < 1e-9), "{areas:?}");
    }

    #[test]
    fn region_touching_the_border_is_flagged() {
        let (w, h) = (5, 5);
        let m: Vec<bool> = (0..25).map(|i| i % w < 2).collect();
        let loops = trace(&m, w, h, None);
        assert_eq!(loops.len(), 1);
        assert!(loops[0].at_border.iter().any(|&b| b));
        assert!(loops[0].at_border.iter().any(|&b| !b));
    }
}
