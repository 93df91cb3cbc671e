//! Compact numbers and inline images for the page's data: positions in whole micrometres,
//! forces and energies to a few significant digits, PNGs as base64 data URIs.

use crate::Error;

/// Significant digits kept for forces, energies and other plotted values: far below what a
/// plot or a tooltip shows, and it keeps the default run's page near 1 MB.
pub(crate) const DIGITS: usize = 4;

/// `x` to [`DIGITS`] significant digits (0 for anything not finite: the simulator writes no
/// such value, and a page must never hold one).
pub(crate) fn sig(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return 0.0;
    }
    format!("{x:.*e}", DIGITS - 1).parse().unwrap_or(0.0)
}

/// Metres to whole micrometres (the strip's thickness is hundreds of them).
pub(crate) fn um(x_m: f64) -> i64 {
    if x_m.is_finite() { (x_m * 1e6).round() as i64 } else { 0 }
}

/// RGB bytes (row-major, 3 per pixel) as a PNG.
pub(crate) fn png_rgb(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, Error> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(|e| Error::Png(e.to_string()))?;
    w.write_image_data(rgb).map_err(|e| Error::Png(e.to_string()))?;
    w.finish().map_err(|e| Error::Png(e.to_string()))?;
    Ok(out)
}

/// Standard base64 (RFC 4648, with padding), for `data:` URIs.
pub(crate) fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(char::from(ABC[(n >> (18 - 6 * k)) as usize & 63]));
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        // RFC 4648 §10.
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, coded) in cases {
            assert_eq!(base64(plain.as_bytes()), coded, "{plain:?}");
        }
    }

    #[test]
    fn significant_digits_round_and_never_leak_non_finite() {
        assert_eq!(sig(0.123456), 0.1235);
        assert_eq!(sig(-1.234567e-9), -1.235e-9);
        assert_eq!(sig(f64::NAN), 0.0);
        assert_eq!(sig(f64::INFINITY), 0.0);
        assert_eq!(um(0.0003), 300);
        assert_eq!(um(-0.0301234), -30123);
    }
}
