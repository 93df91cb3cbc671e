//! Depth images (16-bit, 0 = missing), masks and grey images, and their PNG encoding.

use crate::Error;
use std::io::Cursor;

/// A depth image: one `u16` count per pixel, row-major, 0 = missing.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthImage {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// Depth counts (see [`crate::Camera::depth_unit_mm`]), row-major.
    pub data: Vec<u16>,
}

/// A binary mask (true = fabric) or any per-pixel flag, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Mask {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// One flag per pixel.
    pub data: Vec<bool>,
}

/// An 8-bit grey image, row-major (colour inputs are converted to luma).
#[derive(Debug, Clone, PartialEq)]
pub struct GreyImage {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// Luma, 0–255.
    pub data: Vec<u8>,
}

struct Decoded {
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    bytes: Vec<u8>,
}

/// The largest image decoded \[pixels\]: 16 Mpx (4096 × 4096), twice a 4K frame and far above
/// any depth camera's (1–2 Mpx); checked from the header before anything is allocated. A
/// detection holds about 36 bytes a pixel at its peak (measured: 596 MB at 4096 × 4096), so this
/// bounds `detect` to about 0.6 GB; at the former 64 Mpx it took 2.4 GB.
pub const MAX_IMAGE_PIXELS: u64 = 16 << 20;

/// The largest side of a synthetic scene \[px\]: its frame is at most [`MAX_IMAGE_PIXELS`].
pub const MAX_SIDE_PX: u32 = 4096;

fn decode(what: &'static str, bytes: &[u8], expand: bool) -> Result<Decoded, Error> {
    let err = |e: png::DecodingError| Error::Decode { what, message: e.to_string() };
    let mut dec = png::Decoder::new(Cursor::new(bytes));
    if expand {
        dec.set_transformations(png::Transformations::EXPAND);
    }
    let mut reader = dec.read_info().map_err(err)?;
    let (w, h) = (reader.info().width, reader.info().height);
    if u64::from(w) * u64::from(h) > MAX_IMAGE_PIXELS {
        return Err(Error::Decode {
            what,
            message: format!(
                "the header says {w}×{h} px, more than the {} Mpx this reader decodes",
                MAX_IMAGE_PIXELS >> 20
            ),
        });
    }
    let size = reader
        .output_buffer_size()
        .ok_or(Error::Decode { what, message: "image too large".into() })?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(err)?;
    buf.truncate(info.buffer_size());
    Ok(Decoded {
        width: info.width,
        height: info.height,
        color: info.color_type,
        depth: info.bit_depth,
        bytes: buf,
    })
}

fn encode(
    what: &'static str,
    w: u32,
    h: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> Result<Vec<u8>, Error> {
    let err = |e: png::EncodingError| Error::Encode { what, message: e.to_string() };
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(color);
        enc.set_depth(depth);
        enc.set_compression(png::Compression::Fast);
        let mut wr = enc.write_header().map_err(err)?;
        wr.write_image_data(data).map_err(err)?;
        wr.finish().map_err(err)?;
    }
    Ok(out)
}

impl DepthImage {
    /// Decodes a 16-bit greyscale PNG; anything else is an error naming what was found.
    pub fn from_png(bytes: &[u8]) -> Result<Self, Error> {
        let d = decode("depth PNG", bytes, false)?;
        if d.color != png::ColorType::Grayscale || d.depth != png::BitDepth::Sixteen {
            return Err(Error::PixelFormat {
                what: "depth PNG",
                found: format!("{:?} with {} bits per sample", d.color, d.depth as u8),
                expected: "16-bit greyscale (one u16 per pixel, 0 = missing)",
            });
        }
        let data = d.bytes.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect();
        Ok(Self { width: d.width, height: d.height, data })
    }

    /// Encodes as a 16-bit greyscale PNG.
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        let bytes: Vec<u8> = self.data.iter().flat_map(|v| v.to_be_bytes()).collect();
        encode(
            "depth PNG",
            self.width,
            self.height,
            png::ColorType::Grayscale,
            png::BitDepth::Sixteen,
            &bytes,
        )
    }
}

impl GreyImage {
    /// Decodes any PNG (grey, grey+alpha, RGB, RGBA, palette; 1–16 bits) to 8-bit luma.
    pub fn from_png(what: &'static str, bytes: &[u8]) -> Result<Self, Error> {
        let d = decode(what, bytes, true)?;
        let n = (d.width * d.height) as usize;
        let samples: Vec<u8> = match d.depth {
            png::BitDepth::Sixteen => d.bytes.chunks_exact(2).map(|c| c[0]).collect(),
            _ => d.bytes,
        };
        let ch = samples.len() / n.max(1);
        let data = match (d.color, ch) {
            (png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha, _) => {
                samples.chunks_exact(ch).map(|c| c[0]).collect()
            }
            (_, 3 | 4) => samples
                .chunks_exact(ch)
                .map(|c| {
                    ((299 * u32::from(c[0]) + 587 * u32::from(c[1]) + 114 * u32::from(c[2])) / 1000)
                        as u8
                })
                .collect(),
            _ => {
                return Err(Error::PixelFormat {
                    what,
                    found: format!("{:?} with {} bits per sample", d.color, d.depth as u8),
                    expected: "a grey or colour PNG",
                });
            }
        };
        Ok(Self { width: d.width, height: d.height, data })
    }
}

impl Mask {
    /// Decodes a mask PNG: any PNG; a pixel is set where its luma is at least half scale.
    pub fn from_png(bytes: &[u8]) -> Result<Self, Error> {
        let g = GreyImage::from_png("mask PNG", bytes)?;
        Ok(Self {
            width: g.width,
            height: g.height,
            data: g.data.iter().map(|&v| v >= 128).collect(),
        })
    }

    /// Encodes as an 8-bit greyscale PNG (255 = set).
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        let bytes: Vec<u8> = self.data.iter().map(|&b| if b { 255 } else { 0 }).collect();
        encode(
            "mask PNG",
            self.width,
            self.height,
            png::ColorType::Grayscale,
            png::BitDepth::Eight,
            &bytes,
        )
    }
}

/// Encodes an 8-bit RGB image (row-major, 3 bytes per pixel) as PNG.
pub fn rgb_to_png(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, Error> {
    encode("RGB PNG", width, height, png::ColorType::Rgb, png::BitDepth::Eight, rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_png_round_trips_all_16_bits() {
        let d = DepthImage { width: 3, height: 2, data: vec![0, 1, 255, 256, 40000, u16::MAX] };
        assert_eq!(DepthImage::from_png(&d.to_png().unwrap()).unwrap(), d);
    }

    #[test]
    fn eight_bit_png_is_rejected_as_depth() {
        let m = Mask { width: 2, height: 2, data: vec![true, false, false, true] };
        let png = m.to_png().unwrap();
        assert!(matches!(DepthImage::from_png(&png), Err(Error::PixelFormat { .. })));
        assert_eq!(Mask::from_png(&png).unwrap(), m);
    }
}
