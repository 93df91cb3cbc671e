//! The hand and arm as a user describes them in `hand.toml`: joints with their limits, the
//! pads, the jaw and the SCARA arm, validated on the way in; and the list of joints with SI
//! limits that the URDF, the planner and the trajectory checks all read ([`HandModel::joints`]).
//!
//! # Defaults (`data/hand.toml`)
//!
//! The paper's prototype (§4) has ball screws horizontally, trapezoidal screws vertically and DC
//! motors, but gives no dimensions. The embedded hand is a small lab hand of that build:
//! - horizontal ball screws with 100 mm of stroke each (L up to 16 cm, twice the paper's 6 cm),
//!   50 mm/s and 20 N: five times the paper's wipe speed of 1 cm/s, and a hundred times the
//!   ≈ 0.2 N a wipe of the handkerchief needs;
//! - vertical trapezoidal screws, 60 mm of stroke, 20 mm/s and 10 N: a self-locking screw is
//!   slower and weaker, presses a finger of m1 = 50 g (mech's default) onto the cloth, and
//!   lifts gripper j over a wrinkle as high as half of a 10 cm pinch length;
//! - silicone pads 10 mm × 20 mm (the simulator's pad length and the detector's finger width),
//!   μ1 = 2.07 (the paper's Table 1);
//! - a 1 mm polished spring-steel blade with a 1:15 bevel and a ground nose (μ 0.3 on cotton),
//!   120 mm long on its own 110 mm prismatic joint (the tip up to 100 mm ahead of the pad's
//!   front): retracted behind gripper i's pad through (b)–(e), it reaches in (f) from beyond the
//!   fabric's free edge past a near foot of up to 86 mm (a pad and 4 mm of margins on the way),
//!   which holds the 75 mm foot the planner puts the handkerchief's wrinkle on (its Eq. 14
//!   contact length at the plan's margins is 54 mm);
//! - a SCARA arm with 250 + 200 mm links (450 mm reach), ±130°/±145° shoulder/elbow, a 200 mm
//!   quill and a ±360° wrist, speeds of a small commercial SCARA (180°/s, 300 mm/s).

use crate::Error;
use serde::{Deserialize, Serialize};
use wipinch_mech::OutOfRange;
use wipinch_mech::units::{
    Deg, DegPerS, DegPerS2, Grams, Mm, MmPerS, MmPerS2, Mu, NewtonMetres, Newtons, Quantity,
};

/// A prismatic drive: its range and limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrismaticJoint {
    /// Lowest position.
    #[serde(rename = "lower_mm")]
    pub lower: Mm,
    /// Highest position (the stroke is `upper − lower`).
    #[serde(rename = "upper_mm")]
    pub upper: Mm,
    /// Speed limit.
    #[serde(rename = "max_speed_mm_s")]
    pub max_speed: MmPerS,
    /// Acceleration limit.
    #[serde(rename = "max_acceleration_mm_s2")]
    pub max_acceleration: MmPerS2,
    /// Force limit of the drive (the URDF's effort).
    #[serde(rename = "max_force_n")]
    pub max_force: Newtons,
}

/// A revolute drive: its range and limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RevoluteJoint {
    /// Lowest angle.
    #[serde(rename = "lower_deg")]
    pub lower: Deg,
    /// Highest angle.
    #[serde(rename = "upper_deg")]
    pub upper: Deg,
    /// Speed limit.
    #[serde(rename = "max_speed_deg_s")]
    pub max_speed: DegPerS,
    /// Acceleration limit.
    #[serde(rename = "max_acceleration_deg_s2")]
    pub max_acceleration: DegPerS2,
    /// Torque limit of the drive (the URDF's effort).
    #[serde(rename = "max_torque_n_m")]
    pub max_torque: NewtonMetres,
}

/// One gripper: a horizontal and a vertical prismatic joint and its finger.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gripper {
    /// Mass m1 of the finger resting on the cloth (Eqs. 6, 7, 9, 12).
    #[serde(rename = "finger_mass_g")]
    pub finger_mass: Grams,
    /// Pad centre along the hand's x axis, from the flange axis.
    pub horizontal: PrismaticJoint,
    /// Extension of the finger down from its retracted position.
    pub vertical: PrismaticJoint,
}

/// The silicone pad under each fingertip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pad {
    /// Face length along the pinch direction.
    #[serde(rename = "length_mm")]
    pub length: Mm,
    /// Face width across it.
    #[serde(rename = "width_mm")]
    pub width: Mm,
    /// Height of the rigid fingertip above the face.
    #[serde(rename = "fingertip_height_mm")]
    pub fingertip_height: Mm,
    /// μ1, pad–fabric static friction.
    pub mu1: Mu,
    /// The pad face below the flange with the vertical joints retracted.
    #[serde(rename = "drop_mm")]
    pub drop: Mm,
}

/// Gripper i's jaw: a thin, smooth, low-friction blade on its own prismatic joint
/// (`hand_i_blade_joint`), sliding along the hand's x axis in a groove through gripper i's
/// fingertip with its flat underside in the plane of the pad face and a single bevel on top
/// (`docs/robot.md`, "The blade", says why it is carried so).
///
/// The joint's position is the blade tip's distance ahead of the pad's **outer** edge (the side
/// toward the fabric's free edge): retracted (0) the whole blade lies behind the pad, outside the
/// wrinkle; extended, the tip reaches `extension.upper − pad length` ahead of the pad's front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Jaw {
    /// Blade thickness t (`notes/jaw-insertion.md`: lifting the free edge by t detaches a).
    #[serde(rename = "thickness_mm")]
    pub thickness: Mm,
    /// The blade's length; at least the joint's stroke, so that its tail never leaves the
    /// fingertip's groove.
    #[serde(rename = "length_mm")]
    pub length: Mm,
    /// Bevel angle α of the top face at the nose, above the flat underside (a 1:15 bevel is
    /// atan(1/15) = 3.81°).
    #[serde(rename = "bevel_deg")]
    pub bevel: Deg,
    /// Radius r of the nose (condition 0 of `notes/jaw-insertion.md`).
    #[serde(rename = "nose_radius_mm")]
    pub nose_radius: Mm,
    /// μj = tan φj, static friction blade–fabric.
    pub mu_cloth: Mu,
    /// The blade's own joint: the tip ahead of the pad's outer edge.
    pub extension: PrismaticJoint,
}

/// The 4-DOF SCARA arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arm {
    /// Shoulder-to-elbow length.
    #[serde(rename = "link1_mm")]
    pub link1: Mm,
    /// Elbow-to-quill length.
    #[serde(rename = "link2_mm")]
    pub link2: Mm,
    /// Flange height above the table with the quill retracted.
    #[serde(rename = "flange_height_mm")]
    pub flange_height: Mm,
    /// Shoulder joint (about the vertical).
    pub shoulder: RevoluteJoint,
    /// Elbow joint (about the vertical).
    pub elbow: RevoluteJoint,
    /// Quill: extension down from its retracted position.
    pub quill: PrismaticJoint,
    /// Wrist joint (about the vertical), carrying the hand.
    pub wrist: RevoluteJoint,
}

/// The hand on its arm, as read from `hand.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandModel {
    /// The robot's name (the URDF's), letters, digits, `_` and `-`.
    pub name: String,
    /// The moving gripper.
    pub gripper_i: Gripper,
    /// The holding gripper.
    pub gripper_j: Gripper,
    /// The pads.
    pub pad: Pad,
    /// Gripper i's jaw.
    pub jaw: Jaw,
    /// The arm.
    pub arm: Arm,
}

const EMBEDDED: &str = include_str!("../data/hand.toml");

/// What a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// A rotation \[rad\].
    Revolute,
    /// A translation \[m\].
    Prismatic,
}

/// One joint's limits in SI units (m or rad, m/s or rad/s, m/s² or rad/s², N or N·m): what the
/// URDF writes and a trajectory is checked against.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointLimits {
    /// The joint's name in the URDF and in trajectories.
    pub name: &'static str,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Lowest position.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Speed limit.
    pub velocity: f64,
    /// Acceleration limit.
    pub acceleration: f64,
    /// Force or torque limit.
    pub effort: f64,
}

/// How many joints the arm and the hand have (the trajectory's width).
pub const N_JOINTS: usize = 9;

/// The smallest bevel accepted \[°\]: a 1:100 taper; shallower is a typing slip.
const MIN_BEVEL_DEG: f64 = 0.5;
/// The blade must reach at least this far ahead of the pad's front edge \[mm\] (a blade that
/// cannot leave the fingertip's groove is not one).
const MIN_BLADE_REACH_MM: f64 = 1.0;

/// The joints in trajectory order: the arm's four, the grippers' four, then gripper i's blade
/// (last, so that the first eight keep their places of plan version 2).
pub const JOINT_NAMES: [&str; N_JOINTS] = [
    "arm_shoulder_joint",
    "arm_elbow_joint",
    "arm_quill_joint",
    "arm_wrist_joint",
    "hand_i_horizontal_joint",
    "hand_i_vertical_joint",
    "hand_j_horizontal_joint",
    "hand_j_vertical_joint",
    "hand_i_blade_joint",
];

impl Default for HandModel {
    fn default() -> Self {
        Self::embedded()
    }
}

impl HandModel {
    /// The embedded hand (`data/hand.toml`).
    pub fn embedded() -> Self {
        let value: toml::Value = toml::from_str(EMBEDDED).expect("the embedded hand is TOML");
        let hand = Self::deserialize(value).expect("the embedded hand is complete (tested)");
        hand.validate().expect("the embedded hand is valid (tested)");
        hand
    }

    /// Reads a `hand.toml`: any subset of the embedded file's keys, each missing key taking the
    /// embedded value; unknown keys are refused, every value is validated.
    pub fn from_toml(text: &str) -> Result<Self, Error> {
        let user: toml::Value =
            toml::from_str(text).map_err(|e| Error::Toml(one_line(&e.to_string())))?;
        let mut merged: toml::Value = toml::from_str(EMBEDDED).expect("the embedded hand is TOML");
        merge(&mut merged, user);
        let hand = Self::deserialize(merged).map_err(|e| Error::Toml(one_line(&e.to_string())))?;
        hand.validate()?;
        Ok(hand)
    }

    /// Checks every field: names, ranges in order, positive limits, links that reach.
    pub fn validate(&self) -> Result<(), Error> {
        let name_ok = !self.name.is_empty()
            && self.name.len() <= 64
            && self.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !name_ok {
            return Err(Error::Toml(format!(
                "`name` = {:?} is not allowed: 1 to 64 letters, digits, `_` or `-`",
                self.name
            )));
        }
        for (field, g) in [("gripper_i", &self.gripper_i), ("gripper_j", &self.gripper_j)] {
            positive(&format!("{field}.finger_mass_g"), g.finger_mass)?;
            g.horizontal.validate(&format!("{field}.horizontal"))?;
            g.vertical.validate(&format!("{field}.vertical"))?;
        }
        let p = &self.pad;
        positive("pad.length_mm", p.length)?;
        positive("pad.width_mm", p.width)?;
        positive("pad.fingertip_height_mm", p.fingertip_height)?;
        positive("pad.drop_mm", p.drop)?;
        within("pad.mu1", p.mu1.0, Mu::RANGE)?;
        let j = &self.jaw;
        positive("jaw.thickness_mm", j.thickness)?;
        positive("jaw.length_mm", j.length)?;
        within("jaw.bevel_deg", j.bevel.0, (MIN_BEVEL_DEG, 90.0))?;
        within("jaw.nose_radius_mm", j.nose_radius.0, (0.0, j.thickness.0 / 2.0))?;
        within("jaw.mu_cloth", j.mu_cloth.0, Mu::RANGE)?;
        j.extension.validate("jaw.extension")?;
        within("jaw.extension.lower_mm", j.extension.lower.0, (0.0, 0.0))?;
        within(
            "jaw.extension.upper_mm",
            j.extension.upper.0,
            (p.length.0 + MIN_BLADE_REACH_MM, j.length.0),
        )?;
        let a = &self.arm;
        positive("arm.link1_mm", a.link1)?;
        positive("arm.link2_mm", a.link2)?;
        positive("arm.flange_height_mm", a.flange_height)?;
        a.shoulder.validate("arm.shoulder")?;
        a.elbow.validate("arm.elbow")?;
        a.quill.validate("arm.quill")?;
        a.wrist.validate("arm.wrist")?;
        if a.elbow.lower.0 > 0.0 || a.elbow.upper.0 < 0.0 {
            return Err(OutOfRange::new(
                "arm.elbow",
                a.elbow.lower.0,
                "a range that contains 0° (the arm stretched out)",
            )
            .into());
        }
        Ok(())
    }

    /// Every joint's limits in SI, in [`JOINT_NAMES`] order.
    pub fn joints(&self) -> [JointLimits; N_JOINTS] {
        let a = &self.arm;
        let (gi, gj) = (&self.gripper_i, &self.gripper_j);
        [
            a.shoulder.limits(JOINT_NAMES[0]),
            a.elbow.limits(JOINT_NAMES[1]),
            a.quill.limits(JOINT_NAMES[2]),
            a.wrist.limits(JOINT_NAMES[3]),
            gi.horizontal.limits(JOINT_NAMES[4]),
            gi.vertical.limits(JOINT_NAMES[5]),
            gj.horizontal.limits(JOINT_NAMES[6]),
            gj.vertical.limits(JOINT_NAMES[7]),
            self.jaw.extension.limits(JOINT_NAMES[8]),
        ]
    }
}

impl PrismaticJoint {
    fn validate(&self, field: &str) -> Result<(), Error> {
        within(&format!("{field}.lower_mm"), self.lower.0, (-Mm::RANGE.1, Mm::RANGE.1))?;
        within(&format!("{field}.upper_mm"), self.upper.0, (self.lower.0 + 0.1, Mm::RANGE.1))?;
        positive(&format!("{field}.max_speed_mm_s"), self.max_speed)?;
        positive(&format!("{field}.max_acceleration_mm_s2"), self.max_acceleration)?;
        positive(&format!("{field}.max_force_n"), self.max_force)
    }

    fn limits(&self, name: &'static str) -> JointLimits {
        JointLimits {
            name,
            kind: JointKind::Prismatic,
            lower: self.lower.m(),
            upper: self.upper.m(),
            velocity: self.max_speed.m_per_s(),
            acceleration: self.max_acceleration.m_per_s2(),
            effort: self.max_force.0,
        }
    }

    /// Whether `position_m` lies within the range.
    pub fn contains_m(&self, position_m: f64) -> bool {
        (self.lower.m()..=self.upper.m()).contains(&position_m)
    }
}

impl RevoluteJoint {
    fn validate(&self, field: &str) -> Result<(), Error> {
        within(&format!("{field}.lower_deg"), self.lower.0, (-720.0, 720.0))?;
        within(&format!("{field}.upper_deg"), self.upper.0, (self.lower.0 + 1.0, 720.0))?;
        positive(&format!("{field}.max_speed_deg_s"), self.max_speed)?;
        positive(&format!("{field}.max_acceleration_deg_s2"), self.max_acceleration)?;
        positive(&format!("{field}.max_torque_n_m"), self.max_torque)
    }

    fn limits(&self, name: &'static str) -> JointLimits {
        JointLimits {
            name,
            kind: JointKind::Revolute,
            lower: self.lower.rad(),
            upper: self.upper.rad(),
            velocity: self.max_speed.rad_per_s(),
            acceleration: self.max_acceleration.rad_per_s2(),
            effort: self.max_torque.0,
        }
    }
}

fn within(field: &str, v: f64, (min, max): (f64, f64)) -> Result<(), Error> {
    if (min..=max).contains(&v) {
        Ok(())
    } else {
        Err(OutOfRange::new(field, v, format!("between {min} and {max}")).into())
    }
}

fn positive<Q: Quantity>(field: &str, q: Q) -> Result<(), Error> {
    within(field, q.paper(), Q::RANGE)
}

/// Overlays `user` on `base`, table by table.
fn merge(base: &mut toml::Value, user: toml::Value) {
    match (base, user) {
        (toml::Value::Table(b), toml::Value::Table(u)) => {
            for (k, v) in u {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
