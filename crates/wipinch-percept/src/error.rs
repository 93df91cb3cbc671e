//! The one error type of the perception crate: each variant names what was wrong and what is allowed.

/// Everything that can go wrong while reading a frame or detecting candidates.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number is outside its allowed range (or not finite).
    #[error(transparent)]
    OutOfRange(#[from] wipinch_mech::OutOfRange),
    /// An image has the wrong pixel format.
    #[error("{what}: {found}; expected {expected}")]
    PixelFormat {
        /// Which image.
        what: &'static str,
        /// What the file holds.
        found: String,
        /// What is accepted.
        expected: &'static str,
    },
    /// Two inputs that must be aligned have different sizes.
    #[error(
        "{what} is {found_w}×{found_h} px but the camera/depth image is {expected_w}×{expected_h} px"
    )]
    SizeMismatch {
        /// Which input.
        what: &'static str,
        /// Width found.
        found_w: u32,
        /// Height found.
        found_h: u32,
        /// Width expected.
        expected_w: u32,
        /// Height expected.
        expected_h: u32,
    },
    /// A file could not be decoded.
    #[error("{what}: {message}")]
    Decode {
        /// Which input.
        what: &'static str,
        /// The decoder's message.
        message: String,
    },
    /// A photo that should show a cantilever test does not.
    #[error("the photo does not show a cantilever: {reason}")]
    NotACantilever {
        /// What is missing, and what the photo must show.
        reason: String,
    },
    /// The camera TOML is malformed or has unknown keys.
    #[error("camera TOML: {0}")]
    CameraToml(String),
    /// The scene TOML is malformed or has unknown keys.
    #[error("scene TOML: {0}")]
    SceneToml(String),
    /// The depth image has no valid pixel.
    #[error("depth image has no valid pixel (all are 0 = missing)")]
    AllMissing,
    /// Too few pixels lie on one plane to call it the table.
    #[error(
        "no table plane found: best plane holds {inlier_fraction:.3} of the valid pixels, at least {min_fraction} needed"
    )]
    NoTable {
        /// Fraction of valid pixels on the best plane.
        inlier_fraction: f64,
        /// Smallest fraction accepted.
        min_fraction: f64,
    },
    /// The camera's pose disagrees with the view: the table it sees is not below it.
    #[error(
        "camera pose: the table the camera sees is tilted {tilt_deg:.0}° from the world's \
         horizontal (at most {max_deg:.0}°): the pose puts the table behind or beside the \
         camera (is the camera looking down, rpy_deg = [180, 0, 0] for straight down?)"
    )]
    PoseAgainstTable {
        /// Angle between the table's normal (toward the camera) and the world's +z \[deg\].
        tilt_deg: f64,
        /// The largest tilt allowed \[deg\].
        max_deg: f64,
    },
    /// The camera's pose puts it at or below the world's table surface (z = 0 of the robot's
    /// frame, which stands on the table): every point it sees would lie under the table.
    #[error(
        "camera pose: position_m puts the camera at z = {camera_z_m:.3} m, not above the world's \
         table surface z = 0 (the robot's frame stands on the table); the table it sees would \
         lie at z = {table_z_m:.3} m (is position_m in metres, z up?)"
    )]
    CameraBelowTable {
        /// The camera's height in the world \[m\].
        camera_z_m: f64,
        /// The height in the world of the table it sees, under the camera \[m\].
        table_z_m: f64,
    },
    /// PLY input is malformed or unsupported.
    #[error("PLY: {0}")]
    Ply(String),
    /// Writing an output failed.
    #[error("encoding {what}: {message}")]
    Encode {
        /// Which output.
        what: &'static str,
        /// The encoder's message.
        message: String,
    },
}

/// Checks that `value` is finite and within `[min, max]`.
pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, Error> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(wipinch_mech::OutOfRange::new(field, value, format!("between {min} and {max}")).into())
    }
}
