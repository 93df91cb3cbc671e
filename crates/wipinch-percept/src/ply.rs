//! PLY point clouds (ASCII and binary, either byte order): read x, y, z; write binary; turn a
//! cloud in the camera frame into a depth image through the camera's intrinsics.

use crate::{Camera, DepthImage, Error};

fn size_of(ty: &str) -> Option<usize> {
    Some(match ty {
        "char" | "uchar" | "int8" | "uint8" => 1,
        "short" | "ushort" | "int16" | "uint16" => 2,
        "int" | "uint" | "int32" | "uint32" | "float" | "float32" => 4,
        "double" | "float64" => 8,
        _ => return None,
    })
}

fn read_binary(ty: &str, b: &[u8], little: bool) -> f64 {
    macro_rules! num {
        ($t:ty) => {{
            let a = b.try_into().expect("sized");
            if little { <$t>::from_le_bytes(a) as f64 } else { <$t>::from_be_bytes(a) as f64 }
        }};
    }
    match ty {
        "char" | "int8" => num!(i8),
        "uchar" | "uint8" => num!(u8),
        "short" | "int16" => num!(i16),
        "ushort" | "uint16" => num!(u16),
        "int" | "int32" => num!(i32),
        "uint" | "uint32" => num!(u32),
        "float" | "float32" => num!(f32),
        _ => num!(f64),
    }
}

/// The most vertices a PLY file may declare: 16 Mi, twice a 4K depth frame's pixels (the points
/// take 24 bytes each in memory).
pub const MAX_PLY_VERTICES: usize = 16 << 20;

/// Reads the `x, y, z` of every vertex of a PLY file [in the file's unit, usually metres].
/// The vertex element must come first and have only scalar properties.
pub fn read_ply(bytes: &[u8]) -> Result<Vec<[f64; 3]>, Error> {
    let err = |m: String| Error::Ply(m);
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .ok_or_else(|| err("no `end_header` line".into()))?;
    let header =
        std::str::from_utf8(&bytes[..end]).map_err(|_| err("header is not UTF-8".into()))?;
    let body = &bytes[end + 11..];
    let mut lines = header.lines().map(str::trim);
    if lines.next() != Some("ply") {
        return Err(err("file does not start with `ply`".into()));
    }
    let (mut format, mut count, mut props, mut in_vertex, mut seen_element) =
        (None, 0usize, Vec::<String>::new(), false, false);
    for line in lines {
        let f: Vec<&str> = line.split_whitespace().collect();
        match f.as_slice() {
            ["format", fmt, _] => format = Some(fmt.to_string()),
            ["element", "vertex", n] if !seen_element => {
                count =
                    n.parse().map_err(|_| err(format!("vertex count `{n}` is not a number")))?;
                if count > MAX_PLY_VERTICES {
                    return Err(err(format!(
                        "the header declares {count} vertices; at most {MAX_PLY_VERTICES} are read"
                    )));
                }
                in_vertex = true;
                seen_element = true;
            }
            ["element", ..] => {
                if !seen_element {
                    return Err(err("the vertex element must be the first element".into()));
                }
                in_vertex = false;
            }
            ["property", "list", ..] if in_vertex => {
                return Err(err("list properties in vertices are not supported".into()));
            }
            ["property", ty, name] if in_vertex => {
                if size_of(ty).is_none() {
                    return Err(err(format!(
                        "property type `{ty}` unknown (allowed: char uchar short ushort int uint float double)"
                    )));
                }
                props.push(format!("{ty} {name}"));
            }
            _ => {}
        }
    }
    let find = |n: &str| {
        props
            .iter()
            .position(|p| p.split(' ').nth(1) == Some(n))
            .ok_or_else(|| err(format!("vertex has no `{n}` property")))
    };
    let (ix, iy, iz) = (find("x")?, find("y")?, find("z")?);
    let mut out = Vec::with_capacity(count);
    match format.as_deref() {
        Some("ascii") => {
            let text =
                std::str::from_utf8(body).map_err(|_| err("ASCII body is not UTF-8".into()))?;
            let mut rows = text.lines().filter(|l| !l.trim().is_empty());
            for k in 0..count {
                let row =
                    rows.next().ok_or_else(|| err(format!("only {k} of {count} vertices")))?;
                let v: Vec<f64> = row
                    .split_whitespace()
                    .map(|t| t.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| err(format!("vertex {k}: `{row}` is not numbers")))?;
                if v.len() < props.len() {
                    return Err(err(format!(
                        "vertex {k} has {} values, {} expected",
                        v.len(),
                        props.len()
                    )));
                }
                out.push([v[ix], v[iy], v[iz]]);
            }
        }
        Some(f @ ("binary_little_endian" | "binary_big_endian")) => {
            let little = f == "binary_little_endian";
            let types: Vec<&str> =
                props.iter().map(|p| p.split(' ').next().unwrap_or("")).collect();
            let sizes: Vec<usize> = types.iter().map(|t| size_of(t).unwrap_or(0)).collect();
            let stride: usize = sizes.iter().sum();
            if body.len() < stride * count {
                return Err(err(format!(
                    "binary body has {} bytes, {} vertices need {}",
                    body.len(),
                    count,
                    stride * count
                )));
            }
            let offset = |k: usize| sizes[..k].iter().sum::<usize>();
            let (ox, oy, oz) = (offset(ix), offset(iy), offset(iz));
            for v in body.chunks_exact(stride).take(count) {
                let get = |o: usize, k: usize| read_binary(types[k], &v[o..o + sizes[k]], little);
                out.push([get(ox, ix), get(oy, iy), get(oz, iz)]);
            }
        }
        other => {
            return Err(err(format!(
                "format {other:?} unknown (allowed: ascii, binary_little_endian, binary_big_endian)"
            )));
        }
    }
    if out.iter().any(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(err("a vertex coordinate is not finite".into()));
    }
    Ok(out)
}

/// Writes points as a binary little-endian PLY with float x, y, z.
pub fn write_ply(points: &[[f64; 3]]) -> Vec<u8> {
    let mut out = format!("ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nend_header\n", points.len()).into_bytes();
    for p in points {
        for c in p {
            out.extend_from_slice(&(*c as f32).to_le_bytes());
        }
    }
    out
}

/// The valid pixels of a depth image as camera-frame points \[m\].
pub fn points_from_depth(depth: &DepthImage, camera: &Camera) -> Vec<[f64; 3]> {
    let w = depth.width as usize;
    let unit = camera.depth_unit_mm * 1e-3;
    depth
        .data
        .iter()
        .enumerate()
        .filter(|(_, d)| **d != 0)
        .map(|(i, &d)| {
            let z = f64::from(d) * unit;
            let r = camera.ray((i % w) as f64, (i / w) as f64);
            [r[0] * z, r[1] * z, z]
        })
        .collect()
}

/// Projects camera-frame points \[m\] into a depth image (nearest pixel, nearest point wins).
pub fn depth_from_points(points: &[[f64; 3]], camera: &Camera) -> DepthImage {
    let i = camera.intrinsics;
    let (w, h) = (i.width_px as usize, i.height_px as usize);
    let unit = camera.depth_unit_mm * 1e-3;
    let mut data = vec![0u16; w * h];
    for p in points {
        let Some(px) = camera.project(*p) else { continue };
        let (x, y) = (px[0].round(), px[1].round());
        if x < 0.0 || y < 0.0 || x >= w as f64 || y >= h as f64 {
            continue;
        }
        let d = (p[2] / unit).round().clamp(1.0, 65535.0) as u16;
        let k = y as usize * w + x as usize;
        if data[k] == 0 || d < data[k] {
            data[k] = d;
        }
    }
    DepthImage { width: i.width_px, height: i.height_px, data }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_and_ascii_agree() {
        let pts = vec![[0.1, -0.2, 0.8], [0.0, 0.0, 1.25]];
        let bin = read_ply(&write_ply(&pts)).unwrap();
        let ascii = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n0.1 -0.2 0.8 255\n0 0 1.25 0\n";
        let asc = read_ply(ascii.as_bytes()).unwrap();
        for (a, b) in bin.iter().zip(&asc) {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-6);
            }
        }
        let be = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
        let mut bytes = be.as_bytes().to_vec();
        for c in [1.5f64, -2.0, 3.25] {
            bytes.extend_from_slice(&c.to_be_bytes());
        }
        assert_eq!(read_ply(&bytes).unwrap(), vec![[1.5, -2.0, 3.25]]);
    }

    #[test]
    fn truncated_body_is_an_error() {
        let mut b = write_ply(&[[0.0, 0.0, 1.0]; 3]);
        b.truncate(b.len() - 4);
        assert!(matches!(read_ply(&b), Err(Error::Ply(_))));
    }
}
