//! # wipinch-percept
//!
//! Step (a) of the pinch sequence (the paper's §4): find where to pinch a fabric lying on a table, from
//! a depth camera looking down at it.
//!
//! Pipeline: table plane (seeded RANSAC, then least squares in `1/z`) → fabric region (a given
//! mask, a grey image, or the height above the table) → its outline, holes included, on the
//! table plane → local edge line every few mm (PCA over an arc window) → a finger-wide strip cast
//! inward until it leaves single-layer fabric (far edge, hole, fold, object) → candidates whose
//! available length covers the required strip length `L_e` of Eq. 15 (with a safety margin) and
//! whose two fingertips, `L` apart, lie on the fabric → ranked.
//!
//! ```
//! use wipinch_percept::{detect, synth::Scene, DetectParams};
//! let scene = Scene { width_px: 320, height_px: 240, fx_px: 305.0, fy_px: 305.0, ..Scene::default() };
//! let (frame, truth) = scene.render()?;
//! let det = detect(&frame, &DetectParams::default())?;
//! let best = &det.candidates[0];
//! // The edge point lies on the handkerchief's outline (450 × 430 mm, 2.6 mm pixels here).
//! assert!(truth.edge_distance_m([best.point_m[0], best.point_m[1]]) < 0.004);
//! assert!(best.available_length_m >= best.required_length_m);
//! # Ok::<(), wipinch_percept::Error>(())
//! ```
#![warn(missing_docs)]

pub mod camera;
mod candidate;
pub mod cantilever;
pub mod depth;
mod error;
mod geom;
mod outline;
pub mod overlay;
pub mod plane;
pub mod ply;
mod region;
pub mod synth;

pub use camera::{Camera, Intrinsics, Pose};
pub use depth::{DepthImage, GreyImage, Mask};
pub use error::Error;
pub use plane::{Plane, PlaneFit, PlaneParams};

use crate::candidate::{PlaneFrame, Raw};
use crate::geom::{V2, V3, cross2, dot3, mat_vec, norm2, sub2};
use serde::{Deserialize, Serialize};
use wipinch_mech::equations::required_strip_length;
use wipinch_mech::units::{Cm, Mu};
use wipinch_mech::{Catalogue, Specimen};

/// One camera frame: depth, camera, and optionally an aligned fabric mask or grey image.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Camera intrinsics, depth unit, optional pose.
    pub camera: Camera,
    /// The depth image.
    pub depth: DepthImage,
    /// An aligned fabric mask, if known (takes precedence over `image`).
    pub mask: Option<Mask>,
    /// An aligned grey image; the fabric is segmented from it by Otsu's threshold.
    pub image: Option<GreyImage>,
}

impl Frame {
    /// Builds a frame, checking that every image has the camera's size.
    pub fn new(
        camera: Camera,
        depth: DepthImage,
        mask: Option<Mask>,
        image: Option<GreyImage>,
    ) -> Result<Self, Error> {
        let i = camera.intrinsics;
        let check = |what: &'static str, w: u32, h: u32| {
            if (w, h) == (i.width_px, i.height_px) {
                Ok(())
            } else {
                Err(Error::SizeMismatch {
                    what,
                    found_w: w,
                    found_h: h,
                    expected_w: i.width_px,
                    expected_h: i.height_px,
                })
            }
        };
        check("depth image", depth.width, depth.height)?;
        if let Some(m) = &mask {
            check("mask", m.width, m.height)?;
        }
        if let Some(g) = &image {
            check("image", g.width, g.height)?;
        }
        Ok(Self { camera, depth, mask, image })
    }
}

/// Weights of the ranking score; each term lies in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScoreWeights {
    /// Length margin `min(margin / required, 1)`: more spare fabric tolerates more error in μ2/K′.
    pub margin: f64,
    /// Straightness `1 / (1 + (rms / 0.5 mm)²)` of the edge: a straight edge buckles evenly.
    pub straightness: f64,
    /// Fraction of the strip with valid depth: the press needs a trusted surface height.
    pub valid_depth: f64,
    /// Reach `1 / (1 + (r / h)²)`, `r` the distance from the point below the camera, `h` the
    /// camera height: depth is best and an overhead-centred arm reaches easiest there.
    pub reach: f64,
}

impl Default for ScoreWeights {
    fn default() -> Self {
        Self { margin: 0.4, straightness: 0.3, valid_depth: 0.2, reach: 0.1 }
    }
}

/// Tunables of [`detect`]. Lengths in metres, as their names say.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DetectParams {
    /// The fabric (for Eq. 15) and its friction on this table. Default: the paper's handkerchief.
    pub specimen: Specimen,
    /// Pinch length `L`, the initial fingertip distance. Default 6 cm, the paper's.
    pub pinch_length: Cm,
    /// Safety margin on μ2: the required length is Eq. 15 evaluated at `μ2·(1 − δ)`. 0.1 covers
    /// the paper's own spread (μ2 = 1.07 measured vs 1.00 on another board moves `L_e` from
    /// 14.8 to 15.4 cm) and the usual scatter of static-friction measurements.
    pub mu2_safety: f64,
    /// Extra length added to the required one \[m\]: the detector's available-length tolerance
    /// (5 mm), so a candidate kept here still holds with a true length 5 mm shorter.
    pub length_margin_m: f64,
    /// Finger (strip) width \[m\]. 20 mm: a typical gripper pad, narrower than the paper's 3 cm strip.
    pub finger_width_m: f64,
    /// Distance from the edge to the first fingertip \[m\]. 10 mm keeps the pad clear of the frayed
    /// edge and of the edge-position error (p95 ≤ 4 mm).
    pub edge_margin_m: f64,
    /// Spacing of candidates along the outline \[m\]. 5 mm: denser than the finger width.
    pub sampling_step_m: f64,
    /// Length of the arc window of the edge-line fit \[m\]. 40 mm: ~30 pixels at 1.3 mm/px, enough
    /// for a sub-degree direction from a staircase outline, short enough to stay off corners.
    pub edge_window_m: f64,
    /// Largest turn of the outline within the window \[deg\]; more is a corner. 20°.
    pub max_turn_deg: f64,
    /// Largest RMS distance of the window's outline points from their line \[m\]. 1.5 mm ≈ 1 pixel.
    pub max_edge_rms_m: f64,
    /// The strip is cast no farther than this \[m\] (a longer chord is reported as this).
    pub max_strip_length_m: f64,
    /// Radius of the box filter applied to heights \[px\]. 2 (5 × 5) divides the noise by 5.
    pub smoothing_radius_px: usize,
    /// Radius of the open/close that cleans the fabric mask \[px\]. 1 removes single-pixel specks.
    pub morph_radius_px: usize,
    /// Fabric found by height must stand at least this high above the table \[m\]. 1.5 mm.
    pub min_fabric_height_m: f64,
    /// Anything higher is an object, not fabric \[m\]. 30 mm.
    pub max_fabric_height_m: f64,
    /// A height step above the fabric layer of at least this marks a fold, a second layer or an
    /// object \[m\]. 1.5 mm: a folded flap of cloth stands a few mm; raised to 4σ of the smoothed
    /// heights when the depth is noisier.
    pub min_step_m: f64,
    /// A fabric region smaller than this is "no fabric" \[px\].
    pub min_fabric_area_px: usize,
    /// Table-plane fit.
    pub plane: PlaneParams,
    /// Ranking weights.
    pub weights: ScoreWeights,
}

impl Default for DetectParams {
    fn default() -> Self {
        Self {
            specimen: Catalogue::embedded().get("handkerchief").expect("embedded").clone(),
            pinch_length: Cm(6.0),
            mu2_safety: 0.1,
            length_margin_m: 0.005,
            finger_width_m: 0.020,
            edge_margin_m: 0.010,
            sampling_step_m: 0.005,
            edge_window_m: 0.040,
            max_turn_deg: 20.0,
            max_edge_rms_m: 0.0015,
            max_strip_length_m: 1.0,
            smoothing_radius_px: 2,
            morph_radius_px: 1,
            min_fabric_height_m: 0.0015,
            max_fabric_height_m: 0.030,
            min_step_m: 0.0015,
            min_fabric_area_px: 400,
            plane: PlaneParams::default(),
            weights: ScoreWeights::default(),
        }
    }
}

impl DetectParams {
    /// The required strip length \[m\]: Eq. 15 at `μ2·(1 − mu2_safety)`, plus `length_margin_m`.
    pub fn required_length_m(&self) -> f64 {
        let f = &self.specimen.fabric;
        let mu2 = Mu(self.specimen.mu2_floor.0 * (1.0 - self.mu2_safety));
        required_strip_length(f.bending_rigidity, mu2, f.areal_weight, self.pinch_length).m()
            + self.length_margin_m
    }

    fn validate(&self) -> Result<(), Error> {
        use crate::error::check_range as c;
        c("mu2_safety", self.mu2_safety, 0.0, MAX_MU2_SAFETY)?;
        c("length_margin_m", self.length_margin_m, 0.0, 1.0)?;
        c("pinch_length", self.pinch_length.0, 0.1, 100.0)?;
        c("finger_width_m", self.finger_width_m, 1e-3, 0.2)?;
        c("edge_margin_m", self.edge_margin_m, 0.0, 0.2)?;
        c("sampling_step_m", self.sampling_step_m, 1e-3, 0.5)?;
        c("edge_window_m", self.edge_window_m, 5e-3, 0.5)?;
        c("max_turn_deg", self.max_turn_deg, 0.0, 180.0)?;
        c("max_edge_rms_m", self.max_edge_rms_m, 0.0, 0.1)?;
        c("max_strip_length_m", self.max_strip_length_m, 0.01, 10.0)?;
        c("min_fabric_height_m", self.min_fabric_height_m, 0.0, 0.1)?;
        c("max_fabric_height_m", self.max_fabric_height_m, self.min_fabric_height_m, 1.0)?;
        c("min_step_m", self.min_step_m, 1e-4, 0.1)?;
        c("plane.inlier_sigmas", self.plane.inlier_sigmas, 0.5, 100.0)?;
        c("plane.max_band_m", self.plane.max_band_m, 1e-4, 1.0)?;
        c("plane.min_inlier_fraction", self.plane.min_inlier_fraction, 0.0, 1.0)?;
        let f = &self.specimen.fabric;
        c("mu2", self.specimen.mu2_floor.0, 1e-3, 100.0)?;
        c("areal_weight", f.areal_weight.0, 1e-6, 100.0)?;
        c("bending_rigidity", f.bending_rigidity.0, 0.0, 1e6)?;
        Ok(())
    }
}

/// A ranked pinch pose in the output frame (see [`Detection::frame`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// The edge point, on the table surface \[m\].
    pub point_m: [f64; 3],
    /// Inward unit direction, in the table plane: the fingers line up along it.
    pub direction: [f64; 3],
    /// Heading of `direction` about the frame's z axis \[rad\].
    pub yaw_rad: f64,
    /// Single-layer fabric along the finger-wide strip from the edge point \[m\].
    pub available_length_m: f64,
    /// Strip length needed: Eq. 15 with the safety margins of [`DetectParams`] \[m\].
    pub required_length_m: f64,
    /// `available_length_m − required_length_m` \[m\].
    pub margin_m: f64,
    /// Ranking score (weighted sum of terms in `[0, 1]`, see [`ScoreWeights`]).
    pub score: f64,
    /// The edge point in the image \[px\].
    pub pixel: [f64; 2],
    /// The two fingertip contact points, `edge_margin_m` and `edge_margin_m + L` inward \[m\].
    pub fingertips_m: [[f64; 3]; 2],
    /// RMS distance of the outline from the fitted edge line \[m\].
    pub edge_rms_m: f64,
    /// Fraction of the strip with valid depth.
    pub valid_depth_fraction: f64,
    /// True when the strip reached the image border: the length is then only a lower bound.
    pub limited_by_view: bool,
}

/// Why outline samples did not become candidates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Rejections {
    /// The edge window comes within a few pixels of the image border (the fabric may continue
    /// out of view).
    pub image_border: usize,
    /// The edge window runs along a missing-depth region or an occluder (an object off the
    /// fabric standing above the table): the fabric may continue behind it.
    pub occluded: usize,
    /// The outline turns more than `max_turn_deg` within the window.
    pub corner: usize,
    /// The outline is not straight within `max_edge_rms_m`.
    pub rough: usize,
    /// A fingertip would not sit on single-layer fabric with valid depth.
    pub fingertip: usize,
    /// The available length is shorter than the required one.
    pub too_short: usize,
}

/// The table plane in the output frame: `normal · x + offset_m = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlaneOut {
    /// Unit normal, pointing up (toward the camera).
    pub normal: [f64; 3],
    /// Offset \[m\].
    pub offset_m: f64,
}

/// The frame the detection's poses are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OutputFrame {
    /// The camera pose's frame (the table/robot frame), when the camera has a pose.
    World,
    /// Without a pose: origin below the camera on the table, z up the table normal, x along the
    /// camera's x axis.
    Plane,
}

impl OutputFrame {
    /// The name written in tables and JSON (`"world"`, `"plane"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::World => "world",
            Self::Plane => "plane",
        }
    }
}

/// The result of [`detect`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Detection {
    /// The frame of the poses: the camera pose's when the camera has one.
    pub frame: OutputFrame,
    /// The table plane in the output frame.
    pub plane: PlaneOut,
    /// The table plane in the camera frame, with fit statistics.
    pub plane_camera: PlaneFit,
    /// Median height of the fabric above the table \[m\].
    pub fabric_height_m: f64,
    /// Feasible candidates, best first.
    pub candidates: Vec<Candidate>,
    /// Outline samples left out, by reason.
    pub rejected: Rejections,
    /// Why the list is empty, when it is.
    pub reason: Option<String>,
    /// The outline loops in pixel coordinates (for overlays).
    #[serde(skip)]
    pub outline_px: Vec<Vec<[f64; 2]>>,
}

impl Detection {
    /// The pixel `[u, v]` of a point given in the detection's output frame (candidates'
    /// points and fingertips), seen by `cam`; `None` behind the camera.
    pub fn pixel_of(&self, cam: &Camera, p: [f64; 3]) -> Option<[f64; 2]> {
        let x_cam = match cam.pose {
            Some(pose) => geom::mat_t_vec(&pose.rotation, geom::sub3(p, pose.position_m)),
            // The plane frame: x_cam = origin + p₀·e1 + p₁·e2 + p₂·n.
            None => PlaneFrame::new(self.plane_camera.plane, 0.0).point([p[0], p[1]], p[2]),
        };
        cam.project(x_cam)
    }
}

/// The largest safety margin δ on μ2 ([`DetectParams::mu2_safety`]): beyond it Eq. 15 is
/// evaluated at a tenth of the measured friction or less, and every edge looks too short.
pub const MAX_MU2_SAFETY: f64 = 0.9;

/// The most the table seen may be tilted from the world's horizontal under the camera's pose
/// \[deg\]: beyond it the pose and the view disagree (a camera posed below the table, or
/// looking up), and every pose the detector reports would be wrong.
pub const MAX_TABLE_TILT_DEG: f64 = 60.0;

/// Runs the whole pipeline on one frame.
///
/// Errors: all depth missing, no table plane, invalid parameters. No fabric, or no feasible
/// candidate, is not an error: the candidate list is empty and `reason` says why.
pub fn detect(frame: &Frame, p: &DetectParams) -> Result<Detection, Error> {
    p.validate()?;
    let cam = &frame.camera;
    if frame.depth.data.iter().all(|&d| d == 0) {
        return Err(Error::AllMissing);
    }
    let fit = plane::fit_plane(&frame.depth, cam, &p.plane)?;
    let derived;
    let mask = match (&frame.mask, &frame.image) {
        (Some(m), _) => Some(m),
        (None, Some(img)) => {
            derived = region::mask_from_image(img);
            Some(&derived)
        }
        (None, None) => None,
    };
    let reg = region::classify(&frame.depth, cam, &fit, mask, p);
    let pf = PlaneFrame::new(fit.plane, reg.layer_height_m);
    let (rot, origin) = output_frame(cam, &pf);
    let n_out = mat_vec(&rot, fit.plane.normal);
    if cam.pose.is_some() {
        // The table's normal toward the camera, in the world: up, for a camera above a table.
        let tilt_deg = n_out[2].clamp(-1.0, 1.0).acos().to_degrees();
        if tilt_deg > MAX_TABLE_TILT_DEG {
            return Err(Error::PoseAgainstTable { tilt_deg, max_deg: MAX_TABLE_TILT_DEG });
        }
        let c = cam.pose.as_ref().map_or([0.0; 3], |pose| pose.position_m);
        if c[2] <= 0.0 {
            // The table plane n·x + d = 0 of the world, under the camera's (x, y).
            let d = fit.plane.offset_m - dot3(n_out, origin);
            let table_z_m = -(d + n_out[0] * c[0] + n_out[1] * c[1]) / n_out[2];
            return Err(Error::CameraBelowTable { camera_z_m: c[2], table_z_m });
        }
    }
    let mut det = Detection {
        frame: if cam.pose.is_some() { OutputFrame::World } else { OutputFrame::Plane },
        plane: PlaneOut { normal: n_out, offset_m: fit.plane.offset_m - dot3(n_out, origin) },
        plane_camera: fit,
        fabric_height_m: reg.layer_height_m,
        candidates: Vec::new(),
        rejected: Rejections::default(),
        reason: None,
        outline_px: Vec::new(),
    };
    let area = reg.fabric.iter().filter(|&&b| b).count();
    if area < p.min_fabric_area_px {
        det.reason = Some(format!(
            "no fabric found: largest fabric region has {area} px, at least {} needed",
            p.min_fabric_area_px
        ));
        return Ok(det);
    }
    let loops = outline::trace(&reg.fabric, reg.width, reg.height, reg.edge_field.as_deref());
    det.outline_px = loops.iter().map(|l| l.points.clone()).collect();
    let sign = inside_sign(cam, &pf);
    let required = p.required_length_m();
    let mut raws: Vec<Raw> = Vec::new();
    let sampler = candidate::Sampler::new(&pf, cam, &reg, sign, p);
    for l in &loops {
        if let Some(pl) = candidate::to_plane(&pf, cam, &reg, l) {
            candidate::along_loop(&sampler, &pl, &mut raws, &mut det.rejected);
        }
    }
    for r in raws {
        if r.available_m < required {
            det.rejected.too_short += 1;
            continue;
        }
        let to_out = |q: V2| -> V3 { add_origin(&rot, origin, pf.point(q, 0.0)) };
        let dir = mat_vec(&rot, pf.direction(r.direction));
        let margin = r.available_m - required;
        let w = &p.weights;
        let reach = norm2(r.point) / fit.plane.offset_m;
        let score = w.margin * (margin / required).min(1.0)
            + w.straightness / (1.0 + (r.edge_rms_m / 0.0005).powi(2))
            + w.valid_depth * r.valid_fraction
            + w.reach / (1.0 + reach * reach);
        det.candidates.push(Candidate {
            point_m: to_out(r.point),
            direction: dir,
            yaw_rad: dir[1].atan2(dir[0]),
            available_length_m: r.available_m,
            required_length_m: required,
            margin_m: margin,
            score,
            pixel: r.pixel,
            fingertips_m: r.fingertips.map(to_out),
            edge_rms_m: r.edge_rms_m,
            valid_depth_fraction: r.valid_fraction,
            limited_by_view: r.limited_by_view,
        });
    }
    // Stable sort: ties keep the outline order, so the ranking is deterministic.
    det.candidates.sort_by(|a, b| b.score.total_cmp(&a.score));
    if det.candidates.is_empty() {
        let r = det.rejected;
        det.reason = Some(format!(
            "no feasible candidate (required length {:.1} mm): {} too short, {} fingertip off fabric, {} at image border, {} occluded, {} corner, {} rough edge",
            required * 1e3,
            r.too_short,
            r.fingertip,
            r.image_border,
            r.occluded,
            r.corner,
            r.rough
        ));
    }
    Ok(det)
}

/// `x_out = rot · x_cam + origin`.
fn add_origin(rot: &[[f64; 3]; 3], origin: V3, x: V3) -> V3 {
    let r = mat_vec(rot, x);
    [r[0] + origin[0], r[1] + origin[1], r[2] + origin[2]]
}

/// The output frame as `(rot, origin)` with `x_out = rot · x_cam + origin`.
fn output_frame(cam: &Camera, pf: &PlaneFrame) -> ([[f64; 3]; 3], V3) {
    match cam.world_from_camera() {
        Some((r, t)) => (r, t),
        None => {
            let rot = [pf.e1, pf.e2, pf.plane.normal];
            let o = mat_vec(&rot, pf.origin);
            (rot, [-o[0], -o[1], -o[2]])
        }
    }
}

/// +1 when the pixel → plane map keeps orientation, −1 when it mirrors it: the outline's inside
/// is on the `(−t_y, t_x)` side in pixels, so in the plane it is on `sign · (−t_y, t_x)`.
fn inside_sign(cam: &Camera, pf: &PlaneFrame) -> f64 {
    let i = cam.intrinsics;
    let c = [i.cx_px, i.cy_px];
    let p0 = pf.pixel_to_plane(cam, c);
    let px = pf.pixel_to_plane(cam, [c[0] + 1.0, c[1]]);
    let py = pf.pixel_to_plane(cam, [c[0], c[1] + 1.0]);
    match (p0, px, py) {
        (Some(a), Some(b), Some(c)) => cross2(sub2(b, a), sub2(c, a)).signum(),
        _ => 1.0,
    }
}
