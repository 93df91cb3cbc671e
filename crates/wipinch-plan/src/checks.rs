//! The inequalities a plan relies on, each with its value, bound and margin, and what would fix
//! one that fails.

use serde::{Deserialize, Serialize};

/// The `equation` of the checks that come from `notes/jaw-insertion.md` (the blade's insertion
/// under the free edge), short for the checks' table.
pub const JAW_NOTE: &str = "jaw-note";

/// Which inequality.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckId {
    /// Eq. 9: μ1/μ2 > 1 + m2 g/(m1 g + F_N): the pad grips the cloth better than the floor.
    FrictionRatio,
    /// Eqs. 8, 10: F_a > P + F_b: a drive force exists that drags the cloth and buckles it
    /// without slipping on it.
    DriveWindow,
    /// Eq. 12: μ2 (m1 g + m2 g + F_Nj) > P: gripper j holds its end.
    Hold,
    /// Eq. 15: the available strip is at least L_e.
    StripLength,
    /// The pads reach L apart and l apart within the horizontal strokes, 1 mm clear of each
    /// other.
    Stroke,
    /// The vertical strokes cover pressing, lifting, the jaw's pass and gripper j's pass over
    /// the wrinkle.
    VerticalStroke,
    /// The drives' force limits cover the chosen pressing, drive and pinch forces.
    DriveForces,
    /// The drives' speed limits cover the sequence's speeds (press, wipe, lift, insert).
    DriveSpeeds,
    /// The tunnel under the wrinkle (foot to foot after (d)) holds gripper j's pad on the blade,
    /// with margins.
    Tunnel,
    /// Eq. 14 on the near foot: L_f ≥ L_c, its friction on the table holds the wrinkle's thrust
    /// once gripper i has lifted.
    NearFootStands,
    /// Condition 1 of `notes/jaw-insertion.md`: `tan(α + φj)·a < 2·μt·L_f`, the free edge
    /// climbs the blade's bevel instead of being pushed ahead.
    BladeInsertion,
    /// Condition 0 of the note: the nose is fine enough to get under the cloth's edge.
    BladeNose,
    /// The blade, from beyond the free edge, reaches past the near foot's lift-off point far
    /// enough into the tunnel: a longer foot is refused with this reason.
    BladeReach,
    /// Condition 2 of the note, the paper's Eq. 9 read backwards: gripper j's pad resting on the
    /// near foot with the foot press F holds it while the blade slides under it,
    /// `μ1 F ≥ μj (F + W) + P` (W the cloth on the blade, P the wrinkle's thrust).
    FootHeld,
    /// The arm reaches every set point within its joint limits.
    Reach,
    /// The simulator predicts the wrinkle stands in at least the required share of trials.
    Simulator,
}

impl CheckId {
    /// The name written in tables and JSON (`friction-ratio`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::FrictionRatio => "friction-ratio",
            Self::DriveWindow => "drive-window",
            Self::Hold => "hold",
            Self::StripLength => "strip-length",
            Self::Stroke => "stroke",
            Self::VerticalStroke => "vertical-stroke",
            Self::DriveForces => "drive-forces",
            Self::DriveSpeeds => "drive-speeds",
            Self::Tunnel => "tunnel",
            Self::NearFootStands => "near-foot-stands",
            Self::BladeInsertion => "blade-insertion",
            Self::BladeNose => "blade-nose",
            Self::BladeReach => "blade-reach",
            Self::FootHeld => "foot-held",
            Self::Reach => "reach",
            Self::Simulator => "simulator",
        }
    }
}

/// One inequality with its numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Which.
    pub id: CheckId,
    /// The paper's equation(s), or `hand` / `simulator`.
    pub equation: String,
    /// The side that must be large.
    pub value: f64,
    /// What it must exceed (or reach).
    pub bound: f64,
    /// `value − bound`: positive holds.
    pub margin: f64,
    /// The unit of value, bound and margin.
    pub unit: String,
    /// Whether it holds.
    pub ok: bool,
    /// In words, with the numbers.
    pub detail: String,
    /// What would fix it, when it fails.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fixes: Vec<String>,
}

impl Check {
    /// Where the inequality comes from, in words: `Eq. 9`, `Eqs. 8, 10`, `the hand`, `the
    /// simulator`, `notes/jaw-insertion.md`.
    pub fn source(&self) -> String {
        if self.equation == JAW_NOTE {
            return "notes/jaw-insertion.md".into();
        }
        match self.equation.chars().next() {
            Some(c) if c.is_ascii_digit() && self.equation.contains(',') => {
                format!("Eqs. {}", self.equation)
            }
            Some(c) if c.is_ascii_digit() => format!("Eq. {}", self.equation),
            _ => format!("the {}", self.equation),
        }
    }

    /// `value ≥ bound` (strict when `strict`).
    pub(crate) fn new(
        id: CheckId,
        equation: &str,
        (value, bound): (f64, f64),
        unit: &str,
        strict: bool,
        detail: String,
    ) -> Self {
        let ok = if strict { value > bound } else { value >= bound };
        Self {
            id,
            equation: equation.into(),
            value,
            bound,
            margin: value - bound,
            unit: unit.into(),
            ok: ok && value.is_finite() && bound.is_finite(),
            detail,
            fixes: Vec::new(),
        }
    }

    /// Adds what would fix it (kept only when it fails).
    pub(crate) fn fix(mut self, text: impl Into<String>) -> Self {
        if !self.ok {
            self.fixes.push(text.into());
        }
        self
    }
}
