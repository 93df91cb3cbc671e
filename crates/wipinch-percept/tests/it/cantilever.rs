//! A cantilever photo rendered from a known heavy elastica: its centreline read by
//! `cantilever::centreline` and its shape by `wipinch_mech::measure::Profile` give the K′ it
//! was drawn with; a photo without a strip is refused.

use wipinch_mech::measure::Profile;
use wipinch_mech::units::{Cm, GfPerCm2};
use wipinch_percept::cantilever::{PhotoFrame, centreline};
use wipinch_percept::{Error, GreyImage};

/// The heavy elastica φ″ = −(λ − σ) cos φ (units of c), level at the edge and free at the
/// tip, shot here on its own (RK4, bisection on the edge curvature): the shape, (x, y down).
fn elastica(lambda: f64, steps: usize) -> Vec<[f64; 2]> {
    let run = |k0: f64| {
        let h = lambda / steps as f64;
        let mut y = [0.0_f64, k0, 0.0, 0.0];
        let mut pts = vec![[0.0, 0.0]];
        let f = |s: f64, y: [f64; 4]| [y[1], -(lambda - s) * y[0].cos(), y[0].cos(), y[0].sin()];
        for i in 0..steps {
            let s = i as f64 * h;
            let k1 = f(s, y);
            let k2 = f(s + h / 2.0, std::array::from_fn(|j| y[j] + h / 2.0 * k1[j]));
            let k3 = f(s + h / 2.0, std::array::from_fn(|j| y[j] + h / 2.0 * k2[j]));
            let k4 = f(s + h, std::array::from_fn(|j| y[j] + h * k3[j]));
            y = std::array::from_fn(|j| {
                y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            });
            pts.push([y[2], y[3]]);
        }
        (y[1], pts)
    };
    let (mut lo, mut hi) = (0.0, 0.5 * lambda * lambda);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if run(m).0 > 0.0 { hi = m } else { lo = m }
    }
    run(0.5 * (lo + hi)).1
}

/// A grey photo of the strip: `path` in px, drawn `thickness` px thick and anti-aliased, dark on
/// a light background; the strip on the platform runs level to the left border.
fn render(w: u32, h: u32, path: &[[f64; 2]], thickness: f64) -> GreyImage {
    let (bg, fg) = (225.0, 35.0);
    let mut cover = vec![0.0_f64; (w * h) as usize];
    let mut draw = |a: [f64; 2], b: [f64; 2]| {
        let r = 0.5 * thickness + 1.0;
        let (x0, x1) = (a[0].min(b[0]) - r, a[0].max(b[0]) + r);
        let (y0, y1) = (a[1].min(b[1]) - r, a[1].max(b[1]) + r);
        for y in (y0.floor().max(0.0) as u32)..(y1.ceil() as u32).min(h) {
            for x in (x0.floor().max(0.0) as u32)..(x1.ceil() as u32).min(w) {
                let (px, py) = (x as f64, y as f64);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let t =
                    (((px - a[0]) * dx + (py - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                let d = (px - a[0] - t * dx).hypot(py - a[1] - t * dy);
                let c = (0.5 * thickness + 0.5 - d).clamp(0.0, 1.0);
                let i = (y * w + x) as usize;
                cover[i] = cover[i].max(c);
            }
        }
    };
    draw([0.0, path[0][1]], path[0]);
    for pair in path.windows(2) {
        draw(pair[0], pair[1]);
    }
    GreyImage {
        width: w,
        height: h,
        data: cover.iter().map(|c| (bg + (fg - bg) * c).round() as u8).collect(),
    }
}

#[test]
fn a_rendered_cantilever_gives_back_its_bending_rigidity() {
    // Cotton A (Table 3): K′ = 5.67e-2 gf·cm²/cm, ρ = 2.11e-2 g/cm².
    let (k, rho) = (5.67e-2_f64, 2.11e-2_f64);
    let c = (k / rho).cbrt();
    for (lambda, px_per_cm) in [(1.8, 90.0), (2.4, 70.0)] {
        let edge = [60.0, 50.0];
        let shape = elastica(lambda, 4000);
        let path: Vec<[f64; 2]> = shape
            .iter()
            .map(|p| [edge[0] + p[0] * c * px_per_cm, edge[1] + p[1] * c * px_per_cm])
            .collect();
        let img = render(420, 380, &path, 5.0);
        let frame = PhotoFrame { edge_px: edge, px_per_cm };
        let points = centreline(&img, frame).unwrap();
        let report = Profile {
            points_cm: points,
            areal_weight: GfPerCm2(rho),
            areal_weight_cv: 0.0,
            resolution: Cm(1.0 / px_per_cm),
        }
        .evaluate()
        .unwrap();
        let e = report.bending_rigidity.value.0 / k - 1.0;
        let tip = report.tip_bending_rigidity.0 / k - 1.0;
        eprintln!(
            "ℓ/c = {lambda}, {px_per_cm} px/cm: shape K′ {:+.2} %, tip {:+.2} %, overhang {:.3} \
             vs {:.3} cm, inner/outer half K′ {:.4e}/{:.4e}",
            100.0 * e,
            100.0 * tip,
            report.overhang.0,
            lambda * c,
            report.inner_half_bending_rigidity.0,
            report.outer_half_bending_rigidity.0,
        );
        assert!(e.abs() < 0.03, "ℓ/c = {lambda}: K′ off by {e}");
        assert!(tip.abs() < 0.03, "ℓ/c = {lambda}: the tip's K′ off by {tip}");
    }
}

#[test]
fn a_photo_without_a_strip_is_refused() {
    let blank = GreyImage { width: 200, height: 100, data: vec![220; 200 * 100] };
    let frame = PhotoFrame { edge_px: [50.0, 40.0], px_per_cm: 50.0 };
    let e = centreline(&blank, frame).unwrap_err();
    assert!(matches!(e, Error::NotACantilever { .. }), "{e}");
    // A level strip (no droop) is refused as well.
    let level: Vec<[f64; 2]> = (0..=100).map(|i| [50.0 + i as f64, 40.0]).collect();
    let img = render(200, 100, &level, 4.0);
    let e = centreline(&img, frame).unwrap_err().to_string();
    assert!(e.contains("does not droop"), "{e}");
}
