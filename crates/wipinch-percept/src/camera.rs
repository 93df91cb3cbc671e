//! Pinhole camera intrinsics, the depth unit, and the optional camera pose, read from TOML.
//!
//! # Camera TOML schema
//!
//! ```toml
//! fx_px = 611.0        # focal lengths \[px\]
//! fy_px = 611.0
//! cx_px = 319.5        # principal point \[px\]; pixel centres have integer coordinates
//! cy_px = 239.5
//! width_px = 640       # image size \[px\]
//! height_px = 480
//! depth_unit_mm = 1.0  # optional: millimetres per depth count (1.0 = the common u16 mm PNG)
//!
//! \[pose\]               # optional: the camera in the table/robot frame ("world")
//! position_m = [0.0, 0.0, 0.8]
//! rpy_deg = [180.0, 0.0, 0.0]   # world_R_camera = Rz(yaw)·Ry(pitch)·Rx(roll); [180,0,0] looks straight down
//! ```
//!
//! The camera frame is the optical one (x right, y down, z forward); depth is the z coordinate.
//! Unknown keys are rejected.

use crate::Error;
use crate::error::check_range;
use crate::geom::{M3, V3, mat_vec, rotation_rpy};
use serde::{Deserialize, Serialize};

/// Pinhole intrinsics (no lens distortion: rectify first).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intrinsics {
    /// Focal length along x \[px\].
    pub fx_px: f64,
    /// Focal length along y \[px\].
    pub fy_px: f64,
    /// Principal point x \[px\].
    pub cx_px: f64,
    /// Principal point y \[px\].
    pub cy_px: f64,
    /// Image width \[px\].
    pub width_px: u32,
    /// Image height \[px\].
    pub height_px: u32,
}

/// The camera's pose in the table/robot ("world") frame: `x_world = rotation · x_camera + position_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Camera centre in the world frame \[m\].
    pub position_m: [f64; 3],
    /// `world_R_camera`, row-major.
    pub rotation: [[f64; 3]; 3],
    /// The roll, pitch, yaw it was built from \[deg\].
    pub rpy_deg: [f64; 3],
}

impl Pose {
    /// A pose from a position and `rpy` angles (`Rz(yaw)·Ry(pitch)·Rx(roll)`) in degrees.
    pub fn from_rpy_deg(position_m: [f64; 3], rpy_deg: [f64; 3]) -> Self {
        let [r, p, y] = rpy_deg.map(f64::to_radians);
        Self { position_m, rotation: rotation_rpy(r, p, y), rpy_deg }
    }

    /// Maps a camera-frame point to the world frame.
    pub fn to_world(&self, x_cam: [f64; 3]) -> [f64; 3] {
        crate::geom::add3(mat_vec(&self.rotation, x_cam), self.position_m)
    }
}

/// A depth camera: intrinsics, depth unit and optional pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Pinhole intrinsics.
    pub intrinsics: Intrinsics,
    /// Millimetres per depth count (1.0 for the common 16-bit millimetre PNG).
    pub depth_unit_mm: f64,
    /// Camera pose in the table/robot frame, if known.
    pub pose: Option<Pose>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    fx_px: f64,
    fy_px: f64,
    cx_px: f64,
    cy_px: f64,
    width_px: u32,
    height_px: u32,
    #[serde(default = "one")]
    depth_unit_mm: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pose: Option<PoseFile>,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseFile {
    position_m: [f64; 3],
    rpy_deg: [f64; 3],
}

impl Camera {
    /// Builds and validates a camera.
    pub fn new(
        intrinsics: Intrinsics,
        depth_unit_mm: f64,
        pose: Option<Pose>,
    ) -> Result<Self, Error> {
        check_range("fx_px", intrinsics.fx_px, 1.0, 1e6)?;
        check_range("fy_px", intrinsics.fy_px, 1.0, 1e6)?;
        check_range("width_px", f64::from(intrinsics.width_px), 2.0, 65535.0)?;
        check_range("height_px", f64::from(intrinsics.height_px), 2.0, 65535.0)?;
        check_range("cx_px", intrinsics.cx_px, -1e6, 1e6)?;
        check_range("cy_px", intrinsics.cy_px, -1e6, 1e6)?;
        check_range("depth_unit_mm", depth_unit_mm, 1e-6, 1e3)?;
        if let Some(p) = &pose {
            for v in p.position_m {
                check_range("pose.position_m", v, -1e3, 1e3)?;
            }
            for v in p.rpy_deg {
                check_range("pose.rpy_deg", v, -720.0, 720.0)?;
            }
        }
        Ok(Self { intrinsics, depth_unit_mm, pose })
    }

    /// Parses the camera TOML (schema in the module docs).
    pub fn from_toml(text: &str) -> Result<Self, Error> {
        let f: CameraFile =
            toml::from_str(text).map_err(|e| Error::CameraToml(e.message().to_string()))?;
        let intr = Intrinsics {
            fx_px: f.fx_px,
            fy_px: f.fy_px,
            cx_px: f.cx_px,
            cy_px: f.cy_px,
            width_px: f.width_px,
            height_px: f.height_px,
        };
        Self::new(
            intr,
            f.depth_unit_mm,
            f.pose.map(|p| Pose::from_rpy_deg(p.position_m, p.rpy_deg)),
        )
    }

    /// Writes the camera TOML (schema in the module docs).
    pub fn to_toml(&self) -> String {
        let i = self.intrinsics;
        let f = CameraFile {
            fx_px: i.fx_px,
            fy_px: i.fy_px,
            cx_px: i.cx_px,
            cy_px: i.cy_px,
            width_px: i.width_px,
            height_px: i.height_px,
            depth_unit_mm: self.depth_unit_mm,
            pose: self.pose.map(|p| PoseFile { position_m: p.position_m, rpy_deg: p.rpy_deg }),
        };
        toml::to_string(&f).expect("camera serialises")
    }

    /// The viewing ray through pixel `(u, v)`, scaled so that its z component is 1.
    pub(crate) fn ray(&self, u: f64, v: f64) -> V3 {
        let i = &self.intrinsics;
        [(u - i.cx_px) / i.fx_px, (v - i.cy_px) / i.fy_px, 1.0]
    }

    /// Projects a camera-frame point to pixel coordinates; `None` behind the camera.
    pub(crate) fn project(&self, x: V3) -> Option<[f64; 2]> {
        if x[2] <= 1e-9 {
            return None;
        }
        let i = &self.intrinsics;
        Some([i.fx_px * x[0] / x[2] + i.cx_px, i.fy_px * x[1] / x[2] + i.cy_px])
    }

    /// `world_R_camera` and the camera position, identity when no pose is known.
    pub(crate) fn world_from_camera(&self) -> Option<(M3, V3)> {
        self.pose.map(|p| (p.rotation, p.position_m))
    }
}
