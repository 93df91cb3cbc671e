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

/// A chunk of a PNG file: length, type, data, CRC-32 of type and data.
fn chunk(kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let mut crc = 0xffff_ffffu32;
    for &b in kind.iter().chain(data) {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    let mut out = (data.len() as u32).to_be_bytes().to_vec();
    out.extend(kind);
    out.extend(data);
    out.extend((!crc).to_be_bytes());
    out
}

/// Inputs whose headers claim more than they hold are refused before anything is allocated
/// (a 74-byte PNG claiming 100000 × 100000 px used to abort the process; a PLY declaring 2⁶²
/// vertices panicked on the capacity).
#[test]
fn headers_that_claim_huge_sizes_are_refused_before_allocating() {
    let mut ihdr = 100_000u32.to_be_bytes().to_vec();
    ihdr.extend(100_000u32.to_be_bytes());
    ihdr.extend([16, 0, 0, 0, 0]); // 16-bit greyscale, no interlace
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(chunk(b"IHDR", &ihdr));
    png.extend(chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]));
    png.extend(chunk(b"IEND", &[]));
    let e = DepthImage::from_png(&png).unwrap_err().to_string();
    assert!(e.contains("100000×100000") && e.contains("Mpx"), "{e}");

    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 4611686018427387904\n\
                property float x\nproperty float y\nproperty float z\nend_header\n";
    let e = wipinch_percept::ply::read_ply(ply).unwrap_err().to_string();
    assert!(e.contains("4611686018427387904") && e.contains("at most"), "{e}");
}
