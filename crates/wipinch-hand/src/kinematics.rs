//! Closed-form kinematics of the SCARA arm (both elbow solutions) and of the hand on its flange.
//!
//! Frames: the robot's base frame has z up with the table surface at z = 0. The shoulder axis
//! is the base's z axis; the flange pose is `(x, y, z, yaw)` (IKFast's
//! `TranslationZAxisAngle4D`): position of the flange axis and heading of the hand's x axis,
//! the direction from gripper i toward gripper j.
//!
//! - Shoulder θ1 and elbow θ2: `x = a1 cos θ1 + a2 cos(θ1 + θ2)`, `y = a1 sin θ1 + a2 sin(θ1 + θ2)`.
//! - Quill q (extension down): `z = H − q`, H the flange height with the quill retracted.
//! - Wrist θ4: `yaw = θ1 + θ2 + θ4`.
//! - A gripper's pad centre is `q_h` along the hand's x axis from the flange axis, its face
//!   `drop + q_v` below the flange.
//! - Gripper i's blade tip is `q_b` ahead of its pad's outer edge (`q_h − pad/2 + q_b` along
//!   x), its tail a blade's length behind the tip, its underside in the pad face's plane.

use crate::model::{Arm, HandModel, RevoluteJoint};
use crate::{Error, JOINT_NAMES, N_JOINTS};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// The arm's joint positions \[rad, m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArmJoints {
    /// Shoulder angle θ1.
    pub shoulder_rad: f64,
    /// Elbow angle θ2.
    pub elbow_rad: f64,
    /// Quill extension q, down from retracted.
    pub quill_m: f64,
    /// Wrist angle θ4.
    pub wrist_rad: f64,
}

/// The hand's joint positions \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HandJoints {
    /// Gripper i's pad centre along the hand's x axis.
    pub i_horizontal_m: f64,
    /// Gripper i's extension down.
    pub i_vertical_m: f64,
    /// Gripper j's pad centre along the hand's x axis.
    pub j_horizontal_m: f64,
    /// Gripper j's extension down.
    pub j_vertical_m: f64,
    /// Gripper i's blade: its tip ahead of the pad's outer edge (0: retracted).
    pub i_blade_m: f64,
}

/// All nine joints.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Joints {
    /// The arm's four.
    pub arm: ArmJoints,
    /// The hand's five (the grippers' four and the blade).
    pub hand: HandJoints,
}

impl Joints {
    /// The positions in [`JOINT_NAMES`] order.
    pub fn to_array(&self) -> [f64; N_JOINTS] {
        let (a, h) = (&self.arm, &self.hand);
        [
            a.shoulder_rad,
            a.elbow_rad,
            a.quill_m,
            a.wrist_rad,
            h.i_horizontal_m,
            h.i_vertical_m,
            h.j_horizontal_m,
            h.j_vertical_m,
            h.i_blade_m,
        ]
    }

    /// The joints from positions in [`JOINT_NAMES`] order.
    pub fn from_array(q: [f64; N_JOINTS]) -> Self {
        Self {
            arm: ArmJoints { shoulder_rad: q[0], elbow_rad: q[1], quill_m: q[2], wrist_rad: q[3] },
            hand: HandJoints {
                i_horizontal_m: q[4],
                i_vertical_m: q[5],
                j_horizontal_m: q[6],
                j_vertical_m: q[7],
                i_blade_m: q[8],
            },
        }
    }
}

/// The flange pose in the base frame \[m, rad\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlangePose {
    /// Flange axis x.
    pub x_m: f64,
    /// Flange axis y.
    pub y_m: f64,
    /// Flange height above the table.
    pub z_m: f64,
    /// Heading of the hand's x axis.
    pub yaw_rad: f64,
}

/// Which of the two elbow solutions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// θ2 ≥ 0: the elbow bends counter-clockwise seen from above.
    Left,
    /// θ2 < 0.
    Right,
}

/// Where the hand's working points are, in the base frame \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HandPoints {
    /// The flange.
    pub flange: FlangePose,
    /// Centre of gripper i's pad face.
    pub pad_i_m: [f64; 3],
    /// Centre of gripper j's pad face.
    pub pad_j_m: [f64; 3],
    /// The tip of gripper i's blade, at its underside.
    pub jaw_tip_m: [f64; 3],
    /// The tail of gripper i's blade (a blade's length behind the tip), at its underside.
    pub jaw_tail_m: [f64; 3],
}

/// Largest excess of |cos θ2| over 1 still read as the arm stretched (or folded) exactly: the
/// rounding of a pose computed by forward kinematics.
const REACH_ROUNDING: f64 = 1e-12;

impl Arm {
    /// Forward kinematics: the flange pose of the joint positions.
    pub fn forward(&self, q: &ArmJoints) -> FlangePose {
        let (a1, a2) = (self.link1.m(), self.link2.m());
        let t12 = q.shoulder_rad + q.elbow_rad;
        FlangePose {
            x_m: a1 * q.shoulder_rad.cos() + a2 * t12.cos(),
            y_m: a1 * q.shoulder_rad.sin() + a2 * t12.sin(),
            z_m: self.flange_height.m() - q.quill_m,
            yaw_rad: t12 + q.wrist_rad,
        }
    }

    /// Inverse kinematics for one elbow solution, with every joint checked against its limits
    /// (the wrist takes the turn of `yaw` that fits its range, nearest to 0).
    pub fn inverse(&self, pose: &FlangePose, elbow: Elbow) -> Result<ArmJoints, Error> {
        let (a1, a2) = (self.link1.m(), self.link2.m());
        let r = pose.x_m.hypot(pose.y_m);
        let c2 = (r * r - a1 * a1 - a2 * a2) / (2.0 * a1 * a2);
        if !c2.is_finite() || c2.abs() > 1.0 + REACH_ROUNDING {
            return Err(Error::Unreachable {
                x_m: pose.x_m,
                y_m: pose.y_m,
                distance_m: r,
                min_m: (a1 - a2).abs(),
                max_m: a1 + a2,
            });
        }
        let c2 = c2.clamp(-1.0, 1.0);
        let s2 = match elbow {
            Elbow::Left => (1.0 - c2 * c2).sqrt(),
            Elbow::Right => -(1.0 - c2 * c2).sqrt(),
        };
        let elbow_rad = s2.atan2(c2);
        let shoulder_rad = wrap_pi(pose.y_m.atan2(pose.x_m) - (a2 * s2).atan2(a1 + a2 * c2));
        let quill_m = self.flange_height.m() - pose.z_m;
        let wrist_rad = fit_turn(pose.yaw_rad - shoulder_rad - elbow_rad, &self.wrist);
        let q = ArmJoints { shoulder_rad, elbow_rad, quill_m, wrist_rad };
        self.check(&q)?;
        Ok(q)
    }

    /// Inverse kinematics with the `preferred` elbow if it fits the limits, else the other.
    pub fn inverse_any(&self, pose: &FlangePose, preferred: Elbow) -> Result<ArmJoints, Error> {
        let other = match preferred {
            Elbow::Left => Elbow::Right,
            Elbow::Right => Elbow::Left,
        };
        self.inverse(pose, preferred).or_else(|first| self.inverse(pose, other).map_err(|_| first))
    }

    /// Checks the arm's joints against their limits.
    pub fn check(&self, q: &ArmJoints) -> Result<(), Error> {
        let rev = |name: &'static str, j: &RevoluteJoint, v: f64| {
            if (j.lower.rad()..=j.upper.rad()).contains(&v) {
                Ok(())
            } else {
                Err(Error::JointLimit {
                    joint: name,
                    value: v.to_degrees(),
                    lower: j.lower.0,
                    upper: j.upper.0,
                    unit: "deg",
                })
            }
        };
        rev(JOINT_NAMES[0], &self.shoulder, q.shoulder_rad)?;
        rev(JOINT_NAMES[1], &self.elbow, q.elbow_rad)?;
        if !self.quill.contains_m(q.quill_m) {
            return Err(Error::JointLimit {
                joint: JOINT_NAMES[2],
                value: q.quill_m * 1e3,
                lower: self.quill.lower.0,
                upper: self.quill.upper.0,
                unit: "mm",
            });
        }
        rev(JOINT_NAMES[3], &self.wrist, q.wrist_rad)
    }
}

impl HandModel {
    /// Where the pads and the blade's ends are for the joint positions `q`.
    pub fn forward(&self, q: &Joints) -> HandPoints {
        let flange = self.arm.forward(&q.arm);
        let (c, s) = (flange.yaw_rad.cos(), flange.yaw_rad.sin());
        let along = |d: f64, drop: f64| [flange.x_m + c * d, flange.y_m + s * d, flange.z_m - drop];
        let drop = self.pad.drop.m();
        let h = &q.hand;
        let tip = h.i_horizontal_m - self.pad.length.m() / 2.0 + h.i_blade_m;
        HandPoints {
            flange,
            pad_i_m: along(h.i_horizontal_m, drop + h.i_vertical_m),
            pad_j_m: along(h.j_horizontal_m, drop + h.j_vertical_m),
            jaw_tip_m: along(tip, drop + h.i_vertical_m),
            jaw_tail_m: along(tip - self.jaw.length.m(), drop + h.i_vertical_m),
        }
    }

    /// Checks all nine joints against their limits.
    pub fn check(&self, q: &Joints) -> Result<(), Error> {
        self.arm.check(&q.arm)?;
        let h = &q.hand;
        let joints = [
            (JOINT_NAMES[4], &self.gripper_i.horizontal, h.i_horizontal_m),
            (JOINT_NAMES[5], &self.gripper_i.vertical, h.i_vertical_m),
            (JOINT_NAMES[6], &self.gripper_j.horizontal, h.j_horizontal_m),
            (JOINT_NAMES[7], &self.gripper_j.vertical, h.j_vertical_m),
            (JOINT_NAMES[8], &self.jaw.extension, h.i_blade_m),
        ];
        for (joint, j, v) in joints {
            if !j.contains_m(v) {
                return Err(Error::JointLimit {
                    joint,
                    value: v * 1e3,
                    lower: j.lower.0,
                    upper: j.upper.0,
                    unit: "mm",
                });
            }
        }
        Ok(())
    }
}

/// `a` wrapped into (−π, π].
fn wrap_pi(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// The turn `a + 2πk` within the joint's range and nearest to 0, or `a` wrapped into (−π, π]
/// when no turn fits (the limit check then names it).
fn fit_turn(a: f64, joint: &RevoluteJoint) -> f64 {
    let base = wrap_pi(a);
    let (lo, hi) = (joint.lower.rad(), joint.upper.rad());
    [base, base - TAU, base + TAU, base - 2.0 * TAU, base + 2.0 * TAU]
        .into_iter()
        .filter(|t| (lo..=hi).contains(t))
        .min_by(|x, y| x.abs().total_cmp(&y.abs()))
        .unwrap_or(base)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_and_fit() {
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI / 2.0) + PI / 2.0).abs() < 1e-12);
        let wrist = HandModel::embedded().arm.wrist;
        assert!((fit_turn(7.0, &wrist) - (7.0 - TAU)).abs() < 1e-12);
    }
}
