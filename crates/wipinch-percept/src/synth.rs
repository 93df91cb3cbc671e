//! Synthetic depth frames with ground truth: a polygonal cloth on a table, seen by a pinhole
//! camera at any height and tilt, with holes, a folded corner, boxes as clutter, depth noise
//! growing with distance², 1 mm quantisation, dropout, missing blobs and speckle at depth steps.
//!
//! The world frame has the table at `z = 0`, z up. Ground truth comes from the generator's
//! polygons (point-to-polygon distance, exact ray–polygon chords), never from the detector.

use crate::camera::{Camera, Intrinsics, Pose};
use crate::error::check_range;
use crate::geom::{
    Rng, V2, V3, axpy2, distance_to_polygon, dot2, inside_polygon, mat_t_vec, mat_vec, norm2,
    ray_polygon_hit, sub2, sub3,
};
use crate::{DepthImage, Error, Frame, Mask};
use serde::{Deserialize, Serialize};

/// A round hole in the cloth (rendered as a 24-gon; the truth uses the same polygon).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hole {
    /// Centre in the cloth's own frame (origin at the cloth centre) \[m\].
    pub centre_m: [f64; 2],
    /// Radius \[m\].
    pub radius_m: f64,
}

/// A folded-over corner ("dog-ear"): the corner triangle with legs `leg_m` along both adjacent
/// edges is folded onto the cloth along the line joining the leg ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fold {
    /// Index of the folded corner in the cloth polygon.
    pub corner: usize,
    /// Leg length along each adjacent edge \[m\].
    pub leg_m: f64,
}

/// A box standing on the table (clutter).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxObject {
    /// Footprint centre in the world frame \[m\].
    pub centre_m: [f64; 2],
    /// Size along its own x, y and height \[m\].
    pub size_m: [f64; 3],
    /// Rotation about z \[deg\].
    pub yaw_deg: f64,
}

/// The most holes a scene may have: rendering tests every pixel against each (100 keep a
/// 640 × 480 frame under a second).
pub const MAX_HOLES: usize = 100;
/// The most boxes on the table (each tested against every pixel, like holes).
pub const MAX_CLUTTER: usize = 100;
/// The most vertices of a custom cloth polygon (every pixel is tested against every edge).
pub const MAX_POLYGON_VERTICES: usize = 1000;
/// The most blobs of missing depth: 10 000 blobs of up to 8 px radius already blank a
/// 640 × 480 frame many times over.
pub const MAX_MISSING_BLOBS: usize = 10_000;
/// The most pixel tests a render may take, pixels × (outline vertices + holes + boxes): 1e9 is
/// a few seconds on one core (a 640 × 480 frame with 100 holes takes 1.2e8, 0.6 s).
pub const MAX_RENDER_WORK: f64 = 1e9;

/// A synthetic scene. Every field has a default (the paper's handkerchief under a camera at
/// 0.8 m looking straight down); TOML files may give any subset and unknown keys are rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// Seed of all random draws (noise, dropout, speckle, blobs).
    pub seed: u64,
    /// Image width \[px\].
    pub width_px: u32,
    /// Image height \[px\].
    pub height_px: u32,
    /// Focal length x \[px\] (611: an RGB-D camera at 640 × 480).
    pub fx_px: f64,
    /// Focal length y \[px\].
    pub fy_px: f64,
    /// Camera height above the table \[m\].
    pub camera_height_m: f64,
    /// Tilt of the optical axis from straight down, about the camera's x axis \[deg\].
    pub camera_tilt_deg: f64,
    /// Rotation of the camera about the world z axis \[deg\].
    pub camera_yaw_deg: f64,
    /// The table point on the optical axis \[m\].
    pub look_at_m: [f64; 2],
    /// Cloth rectangle size \[m\] (ignored when `cloth_polygon_m` is given). Default: the paper's
    /// 450 × 430 mm handkerchief.
    pub cloth_size_m: [f64; 2],
    /// A custom cloth polygon in the cloth frame \[m\], counter-clockwise, at most
    /// [`MAX_POLYGON_VERTICES`] vertices.
    pub cloth_polygon_m: Option<Vec<[f64; 2]>>,
    /// Cloth centre in the world frame \[m\].
    pub cloth_centre_m: [f64; 2],
    /// Cloth rotation about z \[deg\].
    pub cloth_rotation_deg: f64,
    /// Cloth thickness (its height above the table) \[mm\].
    pub thickness_mm: f64,
    /// Holes in the cloth, at most [`MAX_HOLES`].
    pub holes: Vec<Hole>,
    /// An optional folded corner.
    pub fold: Option<Fold>,
    /// Height of the folded flap's top above the table \[mm\]: real folded cloth does not lie flat.
    pub fold_height_mm: f64,
    /// Boxes on the table, at most [`MAX_CLUTTER`].
    pub clutter: Vec<BoxObject>,
    /// Depth noise σ at 1 m \[mm\]; σ grows with distance² (stereo).
    pub noise_mm_at_1m: f64,
    /// Fraction of pixels dropped at random (depth 0).
    pub dropout: f64,
    /// Probability that a pixel at a depth step is missing or a flying pixel.
    pub edge_speckle: f64,
    /// Depth difference to a 4-neighbour that counts as a step \[mm\].
    pub speckle_step_mm: f64,
    /// Number of round blobs of missing depth (radius 3–8 px), at most [`MAX_MISSING_BLOBS`].
    pub missing_blobs: usize,
    /// Whether the frame carries the fabric mask (otherwise depth only).
    pub provide_mask: bool,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            seed: 0,
            width_px: 640,
            height_px: 480,
            fx_px: 611.0,
            fy_px: 611.0,
            camera_height_m: 0.8,
            camera_tilt_deg: 0.0,
            camera_yaw_deg: 0.0,
            look_at_m: [0.0, 0.0],
            cloth_size_m: [0.45, 0.43],
            cloth_polygon_m: None,
            cloth_centre_m: [0.0, 0.0],
            cloth_rotation_deg: 0.0,
            thickness_mm: 0.3,
            holes: Vec::new(),
            fold: None,
            fold_height_mm: 3.0,
            clutter: Vec::new(),
            noise_mm_at_1m: 1.0,
            dropout: 0.01,
            edge_speckle: 0.3,
            speckle_step_mm: 2.0,
            missing_blobs: 0,
            provide_mask: true,
        }
    }
}

/// Ground truth of a rendered scene, in the world frame (table at z = 0) \[m\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Truth {
    /// The cloth outline (after folding), counter-clockwise.
    pub outline_m: Vec<[f64; 2]>,
    /// Hole polygons.
    pub holes_m: Vec<Vec<[f64; 2]>>,
    /// The folded flap (double layer), if any.
    pub fold_m: Option<Vec<[f64; 2]>>,
    /// Footprints of the boxes.
    pub obstacles_m: Vec<Vec<[f64; 2]>>,
    /// The table normal in the camera frame (toward the camera).
    pub table_normal_camera: [f64; 3],
    /// The camera's height above the table \[m\].
    pub camera_height_m: f64,
}

impl Truth {
    /// Every boundary of single-layer cloth: outline, holes, fold, obstacle footprints.
    fn boundaries(&self) -> impl Iterator<Item = &Vec<[f64; 2]>> {
        std::iter::once(&self.outline_m)
            .chain(&self.holes_m)
            .chain(&self.fold_m)
            .chain(&self.obstacles_m)
    }

    /// True where the table point is single-layer cloth.
    pub fn single_layer(&self, p: [f64; 2]) -> bool {
        inside_polygon(&self.outline_m, p)
            && !self.holes_m.iter().any(|h| inside_polygon(h, p))
            && !self.fold_m.as_ref().is_some_and(|f| inside_polygon(f, p))
            && !self.obstacles_m.iter().any(|o| inside_polygon(o, p))
    }

    /// Distance from `p` to the nearest cloth edge (outline or hole) \[m\].
    pub fn edge_distance_m(&self, p: [f64; 2]) -> f64 {
        std::iter::once(&self.outline_m)
            .chain(&self.holes_m)
            .map(|poly| distance_to_polygon(poly, p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The inward unit normal (into the cloth) of the cloth edge nearest to `p`.
    pub fn inward_normal(&self, p: [f64; 2]) -> [f64; 2] {
        let mut best = (f64::INFINITY, [0.0, 0.0]);
        for poly in std::iter::once(&self.outline_m).chain(&self.holes_m) {
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                let ab = sub2(b, a);
                let t = (dot2(sub2(p, a), ab) / dot2(ab, ab)).clamp(0.0, 1.0);
                let foot = axpy2(a, t, ab);
                let d = norm2(sub2(p, foot));
                if d < best.0 {
                    let l = norm2(ab);
                    let mut n = [-ab[1] / l, ab[0] / l];
                    let probe = axpy2(foot, 1e-4, n);
                    let into_cloth = inside_polygon(&self.outline_m, probe)
                        && !self.holes_m.iter().any(|h| inside_polygon(h, probe));
                    if !into_cloth {
                        n = [-n[0], -n[1]];
                    }
                    best = (d, n);
                }
            }
        }
        best.1
    }

    /// Exact single-layer length along `d` from `p` (the first crossing of any boundary) \[m\].
    pub fn chord_m(&self, p: [f64; 2], d: [f64; 2]) -> f64 {
        self.boundaries()
            .filter_map(|poly| ray_polygon_hit(poly, p, d))
            .fold(f64::INFINITY, f64::min)
    }

    /// The available length of a strip `width_m` wide: the minimum chord over `lanes` evenly
    /// spaced parallel rays across it, from the edge line through `p` \[m\]. A lane that starts
    /// just outside the cloth (within 20 mm) is followed until it enters.
    pub fn strip_chord_m(&self, p: [f64; 2], d: [f64; 2], width_m: f64, lanes: usize) -> f64 {
        let t = [d[1], -d[0]];
        (0..lanes)
            .map(|j| {
                let o = width_m * (j as f64 / (lanes - 1) as f64 - 0.5);
                let back = axpy2(axpy2(p, o, t), -0.02, d);
                // Walk the boundary crossings from 20 mm behind the edge line to the first point
                // on single-layer cloth.
                let mut s = 0.0;
                while !self.single_layer(axpy2(back, s, d)) {
                    match self
                        .boundaries()
                        .filter_map(|poly| ray_polygon_hit(poly, axpy2(back, s, d), d))
                        .reduce(f64::min)
                    {
                        Some(step) if s + step < 0.04 => s += step + 1e-9,
                        _ => return 0.0,
                    }
                }
                (s - 0.02 + self.chord_m(axpy2(back, s, d), d)).max(0.0)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// True when the rectangle `[0, length] × [−width/2, width/2]` from `p` along `d` overlaps a
    /// hole, the fold or an obstacle (checked every 1 mm across and 2 mm along).
    pub fn strip_hits_obstacle(
        &self,
        p: [f64; 2],
        d: [f64; 2],
        width_m: f64,
        length_m: f64,
    ) -> bool {
        let t = [d[1], -d[0]];
        let (nl, nw) = ((length_m / 2e-3).ceil() as usize, (width_m / 1e-3).ceil() as usize);
        (0..=nl).any(|i| {
            (0..=nw).any(|j| {
                let q = axpy2(
                    axpy2(p, i as f64 * length_m / nl as f64, d),
                    width_m * (j as f64 / nw as f64 - 0.5),
                    t,
                );
                self.holes_m.iter().any(|h| inside_polygon(h, q))
                    || self.fold_m.as_ref().is_some_and(|f| inside_polygon(f, q))
                    || self.obstacles_m.iter().any(|o| inside_polygon(o, q))
            })
        })
    }
}

/// A point on the table: each coordinate within ±100 m (finite).
fn check_position(field: &'static str, p: V2) -> Result<(), Error> {
    for v in p {
        check_range(field, v, -100.0, 100.0)?;
    }
    Ok(())
}

fn rot2(deg: f64, p: V2) -> V2 {
    let (s, c) = deg.to_radians().sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

impl Scene {
    fn validate(&self) -> Result<(), Error> {
        let max_side = f64::from(crate::depth::MAX_SIDE_PX);
        check_range("width_px", f64::from(self.width_px), 16.0, max_side)?;
        check_range("height_px", f64::from(self.height_px), 16.0, max_side)?;
        check_range("fx_px", self.fx_px, 10.0, 1e5)?;
        check_range("fy_px", self.fy_px, 10.0, 1e5)?;
        check_range("camera_height_m", self.camera_height_m, 0.1, 10.0)?;
        check_range("camera_tilt_deg", self.camera_tilt_deg, -60.0, 60.0)?;
        check_range("camera_yaw_deg", self.camera_yaw_deg, -360.0, 360.0)?;
        check_range("thickness_mm", self.thickness_mm, 0.0, 20.0)?;
        check_range("fold_height_mm", self.fold_height_mm, 0.0, 50.0)?;
        check_range("noise_mm_at_1m", self.noise_mm_at_1m, 0.0, 50.0)?;
        check_range("dropout", self.dropout, 0.0, 0.9)?;
        check_range("edge_speckle", self.edge_speckle, 0.0, 1.0)?;
        check_range("speckle_step_mm", self.speckle_step_mm, 0.0, 1000.0)?;
        check_range("cloth_size_m[0]", self.cloth_size_m[0], 0.01, 10.0)?;
        check_range("cloth_size_m[1]", self.cloth_size_m[1], 0.01, 10.0)?;
        check_range("cloth_rotation_deg", self.cloth_rotation_deg, -360.0, 360.0)?;
        for (field, p) in [("look_at_m", self.look_at_m), ("cloth_centre_m", self.cloth_centre_m)] {
            check_position(field, p)?;
        }
        check_range("missing_blobs", self.missing_blobs as f64, 0.0, MAX_MISSING_BLOBS as f64)?;
        check_range("holes (count)", self.holes.len() as f64, 0.0, MAX_HOLES as f64)?;
        check_range("clutter (count)", self.clutter.len() as f64, 0.0, MAX_CLUTTER as f64)?;
        if let Some(p) = &self.cloth_polygon_m {
            check_range(
                "cloth_polygon_m (vertices)",
                p.len() as f64,
                3.0,
                MAX_POLYGON_VERTICES as f64,
            )?;
            for &v in p {
                check_position("cloth_polygon_m", v)?;
            }
        }
        if let Some(f) = &self.fold {
            check_range("fold.leg_m", f.leg_m, 1e-3, 10.0)?;
        }
        // Rendering tests every pixel against every outline edge, hole and box.
        let vertices = self.cloth_polygon_m.as_ref().map_or(4, Vec::len);
        let work = f64::from(self.width_px)
            * f64::from(self.height_px)
            * (vertices + self.holes.len() + self.clutter.len()) as f64;
        check_range(
            "scene work (width_px × height_px × (outline vertices + holes + clutter))",
            work,
            0.0,
            MAX_RENDER_WORK,
        )?;
        for h in &self.holes {
            check_range("holes.radius_m", h.radius_m, 1e-3, 1.0)?;
            check_position("holes.centre_m", h.centre_m)?;
        }
        for b in &self.clutter {
            for v in b.size_m {
                check_range("clutter.size_m", v, 1e-3, 5.0)?;
            }
            check_position("clutter.centre_m", b.centre_m)?;
            check_range("clutter.yaw_deg", b.yaw_deg, -360.0, 360.0)?;
        }
        Ok(())
    }

    /// Parses a scene TOML (any subset of the fields; unknown keys rejected).
    pub fn from_toml(text: &str) -> Result<Self, Error> {
        let s: Self =
            toml::from_str(text).map_err(|e| Error::SceneToml(e.message().to_string()))?;
        s.validate()?;
        Ok(s)
    }

    /// The camera of this scene, with its pose in the world frame.
    pub fn camera(&self) -> Result<Camera, Error> {
        self.validate()?;
        let rpy = [180.0 + self.camera_tilt_deg, 0.0, self.camera_yaw_deg];
        let mut pose = Pose::from_rpy_deg([0.0; 3], rpy);
        let axis = mat_vec(&pose.rotation, [0.0, 0.0, 1.0]);
        let s = self.camera_height_m / -axis[2];
        pose.position_m = [
            self.look_at_m[0] - s * axis[0],
            self.look_at_m[1] - s * axis[1],
            self.camera_height_m,
        ];
        let intr = Intrinsics {
            fx_px: self.fx_px,
            fy_px: self.fy_px,
            cx_px: (f64::from(self.width_px) - 1.0) / 2.0,
            cy_px: (f64::from(self.height_px) - 1.0) / 2.0,
            width_px: self.width_px,
            height_px: self.height_px,
        };
        Camera::new(intr, 1.0, Some(pose))
    }

    /// The ground-truth polygons in the world frame.
    pub fn truth(&self) -> Result<Truth, Error> {
        let cam = self.camera()?;
        let place = |p: V2| -> V2 {
            let r = rot2(self.cloth_rotation_deg, p);
            [r[0] + self.cloth_centre_m[0], r[1] + self.cloth_centre_m[1]]
        };
        let [a, b] = self.cloth_size_m.map(|v| v / 2.0);
        let local = self
            .cloth_polygon_m
            .clone()
            .unwrap_or_else(|| vec![[-a, -b], [a, -b], [a, b], [-a, b]]);
        let mut outline: Vec<V2> = local.iter().map(|&p| place(p)).collect();
        let mut fold_m = None;
        if let Some(f) = self.fold {
            let n = outline.len();
            check_range("fold.corner", f.corner as f64, 0.0, (n - 1) as f64)?;
            let c = outline[f.corner];
            let (prev, next) = (outline[(f.corner + n - 1) % n], outline[(f.corner + 1) % n]);
            let leg = |q: V2| {
                let d = sub2(q, c);
                let l = norm2(d);
                check_range("fold.leg_m", f.leg_m, 1e-3, 0.99 * l).map(|_| axpy2(c, f.leg_m / l, d))
            };
            let (pa, pb) = (leg(prev)?, leg(next)?);
            // Reflect the corner over the line pa–pb.
            let ab = sub2(pb, pa);
            let t = dot2(sub2(c, pa), ab) / dot2(ab, ab);
            let foot = axpy2(pa, t, ab);
            let mirrored = axpy2(foot, -1.0, sub2(c, foot));
            fold_m = Some(vec![pa, pb, mirrored]);
            outline.splice(f.corner..=f.corner, [pa, pb]);
        }
        let holes_m = self
            .holes
            .iter()
            .map(|h| {
                (0..24)
                    .map(|k| {
                        place(axpy2(h.centre_m, h.radius_m, rot2(k as f64 * 15.0, [1.0, 0.0])))
                    })
                    .collect()
            })
            .collect();
        let obstacles_m = self
            .clutter
            .iter()
            .map(|o| {
                let [hx, hy] = [o.size_m[0] / 2.0, o.size_m[1] / 2.0];
                [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]
                    .map(|p| {
                        let r = rot2(o.yaw_deg, p);
                        [r[0] + o.centre_m[0], r[1] + o.centre_m[1]]
                    })
                    .to_vec()
            })
            .collect();
        let rot = cam.pose.expect("scene camera has a pose").rotation;
        Ok(Truth {
            outline_m: outline,
            holes_m,
            fold_m,
            obstacles_m,
            table_normal_camera: mat_t_vec(&rot, [0.0, 0.0, 1.0]),
            camera_height_m: self.camera_height_m,
        })
    }

    /// Renders the frame (depth, and the mask if `provide_mask`) and its ground truth.
    pub fn render(&self) -> Result<(Frame, Truth), Error> {
        let cam = self.camera()?;
        let truth = self.truth()?;
        let pose = cam.pose.expect("scene camera has a pose");
        let (w, h) = (self.width_px as usize, self.height_px as usize);
        let t_m = self.thickness_mm * 1e-3;
        let fold_top = (self.fold_height_mm * 1e-3).max(t_m);
        let cloth = |p: V2| {
            inside_polygon(&truth.outline_m, p)
                && !truth.holes_m.iter().any(|hl| inside_polygon(hl, p))
        };
        let mut z_true = vec![0.0f64; w * h];
        let mut mask = vec![false; w * h];
        for v in 0..h {
            for u in 0..w {
                let r = cam.ray(u as f64, v as f64);
                let dir = mat_vec(&pose.rotation, r);
                let c = pose.position_m;
                let at = |z: f64| -> (f64, V2) {
                    let s = (z - c[2]) / dir[2];
                    (s, [c[0] + s * dir[0], c[1] + s * dir[1]])
                };
                let mut hit = at(0.0).0;
                let mut on_cloth = false;
                let (sf, pf) = at(fold_top);
                let (sc, pc) = at(t_m);
                if truth.fold_m.as_ref().is_some_and(|f| inside_polygon(f, pf)) {
                    (hit, on_cloth) = (sf, true);
                } else if cloth(pc) {
                    (hit, on_cloth) = (sc, true);
                }
                for o in &self.clutter {
                    if let Some(s) = ray_box(c, dir, o).filter(|&s| s < hit) {
                        (hit, on_cloth) = (s, false);
                    }
                }
                // With the ray's z component 1 in the camera frame, the ray parameter is the depth.
                z_true[v * w + u] = hit;
                mask[v * w + u] = on_cloth;
            }
        }
        let mut rng = Rng::new(self.seed);
        let sigma_k = self.noise_mm_at_1m * 1e-3;
        let step = self.speckle_step_mm * 1e-3;
        let mut data = vec![0u16; w * h];
        for v in 0..h {
            for u in 0..w {
                let i = v * w + u;
                let z = z_true[i];
                let mut zm = z + sigma_k * z * z * rng.normal();
                let nbrs = [
                    (u > 0).then(|| i - 1),
                    (u + 1 < w).then(|| i + 1),
                    (v > 0).then(|| i - w),
                    (v + 1 < h).then(|| i + w),
                ];
                let step_to = nbrs.into_iter().flatten().find(|&j| (z_true[j] - z).abs() > step);
                if let Some(j) = step_to
                    && rng.uniform() < self.edge_speckle
                {
                    zm =
                        if rng.uniform() < 0.5 { 0.0 } else { z + rng.uniform() * (z_true[j] - z) };
                }
                if rng.uniform() < self.dropout {
                    zm = 0.0;
                }
                data[i] = (zm * 1e3).round().clamp(0.0, 65535.0) as u16;
            }
        }
        for _ in 0..self.missing_blobs {
            let (bx, by) = (rng.below(w) as f64, rng.below(h) as f64);
            let r = 3.0 + 5.0 * rng.uniform();
            for v in (by - r).max(0.0) as usize..((by + r + 1.0) as usize).min(h) {
                for u in (bx - r).max(0.0) as usize..((bx + r + 1.0) as usize).min(w) {
                    if (u as f64 - bx).powi(2) + (v as f64 - by).powi(2) <= r * r {
                        data[v * w + u] = 0;
                    }
                }
            }
        }
        let depth = DepthImage { width: self.width_px, height: self.height_px, data };
        let mask = self.provide_mask.then_some(Mask {
            width: self.width_px,
            height: self.height_px,
            data: mask,
        });
        Ok((Frame::new(cam, depth, mask, None)?, truth))
    }

    /// The mask of the cloth as rendered (whether or not the frame carries it).
    pub fn render_mask(&self) -> Result<Mask, Error> {
        let s = Scene {
            provide_mask: true,
            noise_mm_at_1m: 0.0,
            dropout: 0.0,
            edge_speckle: 0.0,
            missing_blobs: 0,
            ..self.clone()
        };
        Ok(s.render()?.0.mask.expect("mask requested"))
    }
}

/// Ray (origin `c`, direction `d`) against a box standing on the table: the ray parameter of
/// the first hit, by the slab method in the box's frame.
fn ray_box(c: V3, d: V3, b: &BoxObject) -> Option<f64> {
    let (s, co) = b.yaw_deg.to_radians().sin_cos();
    let to_local = |v: V3| [co * v[0] + s * v[1], -s * v[0] + co * v[1], v[2]];
    let lc = to_local(sub3(c, [b.centre_m[0], b.centre_m[1], 0.0]));
    let ld = to_local(d);
    let lo = [-b.size_m[0] / 2.0, -b.size_m[1] / 2.0, 0.0];
    let hi = [b.size_m[0] / 2.0, b.size_m[1] / 2.0, b.size_m[2]];
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        if ld[k].abs() < 1e-15 {
            if lc[k] < lo[k] || lc[k] > hi[k] {
                return None;
            }
            continue;
        }
        let (a, bb) = ((lo[k] - lc[k]) / ld[k], (hi[k] - lc[k]) / ld[k]);
        t0 = t0.max(a.min(bb));
        t1 = t1.min(a.max(bb));
    }
    (t0 <= t1).then_some(t0)
}
