//! Arbitrary inputs end in a result or an error, never a panic, and never a NaN in a candidate.

use wipinch_percept::{Camera, DepthImage, DetectParams, Frame, Intrinsics, Mask, detect};

#[test]
fn random_frames_never_panic() {
    let mut x: u64 = 42;
    let mut next = move || {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        x >> 33
    };
    for (w, h) in [(2u32, 2u32), (3, 7), (16, 9), (64, 48), (160, 120)] {
        for trial in 0..6 {
            let n = (w * h) as usize;
            let data: Vec<u16> = (0..n)
                .map(|_| match trial % 3 {
                    0 => (next() % 3000) as u16,
                    1 => 800 + (next() % 3) as u16 * u16::from(next() % 10 != 0),
                    _ => {
                        if next() % 2 == 0 {
                            0
                        } else {
                            900
                        }
                    }
                })
                .collect();
            let mask = (trial >= 3).then(|| Mask {
                width: w,
                height: h,
                data: (0..n).map(|_| next() % 2 == 0).collect(),
            });
            let intr = Intrinsics {
                fx_px: 100.0,
                fy_px: 100.0,
                cx_px: f64::from(w) / 2.0,
                cy_px: f64::from(h) / 2.0,
                width_px: w,
                height_px: h,
            };
            let cam = Camera::new(intr, 1.0, None).unwrap();
            let frame =
                Frame::new(cam, DepthImage { width: w, height: h, data }, mask, None).unwrap();
            if let Ok(det) = detect(&frame, &DetectParams::default()) {
                for c in &det.candidates {
                    let v = serde_json::to_value(c).unwrap();
                    assert!(!v.to_string().contains("null"), "{v}");
                }
            }
        }
    }
}
