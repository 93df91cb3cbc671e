//! Small fixed-size vector and matrix helpers (`[f64; 2]`, `[f64; 3]`, row-major 3×3).

pub(crate) type V2 = [f64; 2];
pub(crate) type V3 = [f64; 3];
/// Row-major 3×3 matrix.
pub(crate) type M3 = [[f64; 3]; 3];

pub(crate) fn add3(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn sub3(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn scale3(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(crate) fn dot3(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross3(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm3(a: V3) -> f64 {
    dot3(a, a).sqrt()
}
pub(crate) fn unit3(a: V3) -> V3 {
    scale3(a, 1.0 / norm3(a))
}
pub(crate) fn mat_vec(m: &M3, v: V3) -> V3 {
    [dot3(m[0], v), dot3(m[1], v), dot3(m[2], v)]
}
pub(crate) fn mat_t_vec(m: &M3, v: V3) -> V3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}
pub(crate) fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// Rotation `Rz(yaw) · Ry(pitch) · Rx(roll)` (fixed axes X, then Y, then Z; the ROS/URDF `rpy`).
pub(crate) fn rotation_rpy(roll: f64, pitch: f64, yaw: f64) -> M3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]];
    let ry = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
    let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

/// Solves `a · x = b` for a 3×3 system by Cramer's rule; `None` when (near) singular.
pub(crate) fn solve3(a: &M3, b: V3) -> Option<V3> {
    let det = dot3(a[0], cross3(a[1], a[2]));
    let scale = norm3(a[0]) * norm3(a[1]) * norm3(a[2]);
    if det.abs() <= 1e-12 * scale || !det.is_finite() {
        return None;
    }
    // Columns replaced by b, via the transpose trick: x_i = det(A with column i = b) / det.
    let c = |i: usize| -> f64 {
        let mut m = *a;
        for (r, row) in m.iter_mut().enumerate() {
            row[i] = b[r];
        }
        dot3(m[0], cross3(m[1], m[2]))
    };
    Some([c(0) / det, c(1) / det, c(2) / det])
}

pub(crate) fn sub2(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
pub(crate) fn dot2(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
pub(crate) fn cross2(a: V2, b: V2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
pub(crate) fn norm2(a: V2) -> f64 {
    dot2(a, a).sqrt()
}
pub(crate) fn axpy2(p: V2, s: f64, d: V2) -> V2 {
    [p[0] + s * d[0], p[1] + s * d[1]]
}

/// Point-in-polygon by the even–odd rule (the polygon's closing edge is implied).
pub(crate) fn inside_polygon(poly: &[V2], p: V2) -> bool {
    let mut inside = false;
    let mut j = poly.len() - 1;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from `p` to the closed polygon's boundary.
pub(crate) fn distance_to_polygon(poly: &[V2], p: V2) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let ab = sub2(b, a);
        let t = (dot2(sub2(p, a), ab) / dot2(ab, ab)).clamp(0.0, 1.0);
        best = best.min(norm2(sub2(p, axpy2(a, t, ab))));
    }
    best
}

/// Smallest `s > 0` at which the ray `p + s·d` crosses an edge of the closed polygon.
pub(crate) fn ray_polygon_hit(poly: &[V2], p: V2, d: V2) -> Option<f64> {
    let mut best: Option<f64> = None;
    for i in 0..poly.len() {
        let a = poly[i];
        let e = sub2(poly[(i + 1) % poly.len()], a);
        let den = cross2(d, e);
        if den.abs() < 1e-15 {
            continue;
        }
        let ap = sub2(a, p);
        let s = cross2(ap, e) / den;
        let t = cross2(ap, d) / den;
        if s > 1e-12 && (0.0..=1.0).contains(&t) && best.is_none_or(|b| s < b) {
            best = Some(s);
        }
    }
    best
}

/// A small deterministic PRNG (SplitMix64): seedable, fast, good enough for sampling and noise.
#[derive(Debug, Clone)]
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform integer in `0..n` (`n > 0`).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (((self.next_u64() >> 32) * n as u64) >> 32) as usize
    }
    /// Standard normal (Box–Muller).
    pub(crate) fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve3_matches_hand_solution() {
        let a = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let x = [1.0, -2.0, 0.5];
        let b = mat_vec(&a, x);
        let got = solve3(&a, b).unwrap();
        for i in 0..3 {
            assert!((got[i] - x[i]).abs() < 1e-12);
        }
        assert!(solve3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]], b).is_none());
    }

    #[test]
    fn ray_hits_unit_square_from_inside() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let s = ray_polygon_hit(&sq, [0.25, 0.5], [1.0, 0.0]).unwrap();
        assert!((s - 0.75).abs() < 1e-12);
        assert!(inside_polygon(&sq, [0.5, 0.5]) && !inside_polygon(&sq, [1.5, 0.5]));
        assert!((distance_to_polygon(&sq, [0.5, 0.2]) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn rpy_roll_180_looks_down() {
        let r = rotation_rpy(std::f64::consts::PI, 0.0, 0.0);
        let z = mat_vec(&r, [0.0, 0.0, 1.0]);
        assert!((z[2] + 1.0).abs() < 1e-12);
    }
}
