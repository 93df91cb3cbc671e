//! What a plan is asked for: the fabric, the hand, the pinch pose and the tunables of the
//! sequence, each with its unit and why its default is what it is.

use serde::{Deserialize, Serialize};
use wipinch_hand::{Elbow, HandModel};
use wipinch_mech::Specimen;
use wipinch_mech::units::{Cm, Gf, Mm, MmPerS, Newtons, Seconds};

/// Where to pinch: a point on the fabric's edge and the inward direction, in the robot's base
/// frame (z up; the table surface is at the point's height).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinchPose {
    /// The edge point \[m\]; its z is the table surface's height.
    pub edge_m: [f64; 3],
    /// Heading of the inward direction about z \[rad\]: the fingers line up along it, gripper
    /// i nearer the edge.
    pub yaw_rad: f64,
}

/// The tunables of the sequence. `Default` is what `wipinch plan` uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanParams {
    /// Relative safety margin δ on μ2 in the inequalities: Eqs. 12 and 15 use μ2·(1 − δ) and
    /// Eqs. 8–10 use μ2·(1 + δ), whichever is worse for each. Default 0.1, the detector's: the
    /// paper's own μ2 moved 7 % between two boards of one kind (1.07 vs 1.00).
    pub mu2_safety: f64,
    /// Relative safety margin on K′ (Eqs. 11, 15 use K′·(1 + δ)). Default 0.1: KES-FB2
    /// bending repeats within 5–10 % between specimens.
    pub bending_safety: f64,
    /// The pressing forces are this multiple of the smallest that satisfies Eqs. 8–10 and 12
    /// (added to the fingers' weight). Default 1.5.
    pub force_factor: f64,
    /// The flat part between the fabric's edge and gripper i is this multiple of Eq. 14's
    /// contact length L_c (when the fabric is long enough and the blade reaches past it; else
    /// the middle of the near foot's window, [`crate::NearFoot`]): the wrinkle sits near the
    /// edge, which keeps the dragged mass m2 and the reach short, with margin on the edge side.
    /// Default 2.
    pub near_side_factor: f64,
    /// Pad faces above the cloth before pressing, at least (raised when gripper j must pass
    /// over the wrinkle in step (g)). Default 20 mm.
    #[serde(rename = "approach_clearance_mm")]
    pub approach_clearance: Mm,
    /// How far past the surface a grip's `GripperCommand` closes (below the cloth's top in the
    /// press, into the layers on the jaw in the pinch): its `max_effort`, not the position, ends
    /// the press (no force sensor, as in the paper). The position trajectory stops at the
    /// surface. Default 2 mm.
    #[serde(rename = "press_overtravel_mm")]
    pub press_overtravel: Mm,
    /// Vertical speed of pressing and of lowering onto the cloth. Default 10 mm/s (the paper's
    /// 1 cm/s).
    #[serde(rename = "press_speed_mm_s")]
    pub press_speed: MmPerS,
    /// Time pressing before the wipe (and after the final press). Default 0.2 s, the
    /// simulator's.
    #[serde(rename = "press_hold_s")]
    pub press_hold: Seconds,
    /// Speed of gripper i in the wipe, and of horizontal moves near the cloth. Default
    /// 10 mm/s (the paper's 1 cm/s).
    #[serde(rename = "wipe_speed_mm_s")]
    pub wipe_speed: MmPerS,
    /// How far each gripper opens in step (d), still touching. Default 1 mm: the paper opens
    /// the grippers before lifting without saying how far.
    #[serde(rename = "open_distance_mm")]
    pub open_distance: Mm,
    /// How far the pads lift in step (e). Default 10 mm, the simulator's.
    #[serde(rename = "lift_height_mm")]
    pub lift_height: Mm,
    /// Lift speed. Default 10 mm/s (the paper's 1 cm/s).
    #[serde(rename = "lift_speed_mm_s")]
    pub lift_speed: MmPerS,
    /// Wait after the lift before the jaw goes in: the wrinkle must keep standing by itself.
    /// Default 1 s, the simulator's settle.
    #[serde(rename = "settle_s")]
    pub settle: Seconds,
    /// Gripper i's fingertip stays this far behind the fabric's free edge (where the wipe and
    /// the opening left it) while it seats on the table and its blade slides in, step (f).
    /// Default 2 mm: twice the drives' 0.5 mm goal tolerance, with room for an edge that the
    /// wipe dragged a little less far than the pad.
    #[serde(rename = "edge_clearance_mm")]
    pub edge_clearance: Mm,
    /// Speed of the blade sliding under the cloth. Default 5 mm/s: half the wipe speed.
    #[serde(rename = "insert_speed_mm_s")]
    pub insert_speed: MmPerS,
    /// Margins of steps (f)–(g): gripper j's pad lands on the near foot at least this far from
    /// the free edge and from the lift-off point, and the blade's tip stops at least this far
    /// short of the far foot. Default 1 mm.
    #[serde(rename = "insert_margin_mm")]
    pub insert_margin: Mm,
    /// How far past the near foot's lift-off point the blade's tip goes in (f), into the tunnel
    /// under the arch. Default 15 mm: the 1 mm blade's 1:15 bevel, so that its full thickness
    /// reaches the lift-off point (the simulator's default too).
    #[serde(rename = "tip_past_lift_off_mm")]
    pub tip_past_lift_off: Mm,
    /// Gripper j's force on the near foot while the blade slides in under it, step (f): the
    /// pad's static friction μ1·F holds the foot against the blade's drag μj·(F + weight)
    /// (`notes/jaw-insertion.md`, condition 2). Default 0.05 N (5 gf).
    #[serde(rename = "foot_press_n")]
    pub foot_press: Newtons,
    /// The near foot L_f (the cloth from its free edge to the lift-off point at gripper i's
    /// pad's inner edge), if the user fixes it — "pinch 3 cm from the edge"; else the planner
    /// chooses it in the window that Eq. 14, the blade's insertion and its reach leave
    /// ([`crate::NearFoot`]). Default none.
    #[serde(rename = "near_foot_cm", skip_serializing_if = "Option::is_none")]
    pub near_foot: Option<Cm>,
    /// Gripper j's clamping force on the cloth and the blade in step (g). Default 2 N: a firm
    /// pinch, a fifth of the default vertical drive.
    #[serde(rename = "pinch_force_n")]
    pub pinch_force: Newtons,
    /// How far the arm lifts the pinched cloth in step (h). Default 20 mm.
    #[serde(rename = "final_lift_mm")]
    pub final_lift: Mm,
    /// Fraction of each joint's speed limit used by free-space moves (steps (a) and (h)).
    /// Default 0.5.
    pub free_speed_fraction: f64,
    /// Home flange position (x, y), quill retracted, hand x axis along the base's x axis:
    /// where step (a) starts. Default (250 mm, 0).
    #[serde(rename = "home_flange_mm")]
    pub home_flange: [f64; 2],
    /// Preferred elbow of the arm (the other is used when it does not fit the limits).
    /// Default left.
    pub elbow: Elbow,
    /// Interval of the trajectory's points (plus every stage's end). Default 0.05 s.
    #[serde(rename = "sample_interval_s")]
    pub sample_interval: Seconds,
    /// The physics of the simulator's trials. Default hysteretic, the calibrated model of
    /// real cloth (the commands' default).
    pub sim_model: wipinch_sim::model::Model,
    /// Simulated trials of the simulator's verdict; 0 plans on Eq. 15 alone. Default 20.
    pub sim_trials: usize,
    /// Seed of the trials' scatter. Default 1.
    pub sim_seed: u64,
    /// Segment length of the simulated strip. Default 0.5 mm (the calibrated resolution).
    #[serde(rename = "sim_segment_length_mm")]
    pub sim_segment_length: Mm,
    /// Success rate the simulator must predict for a plan to be made on it. Default 0.8.
    pub min_success: f64,
    /// Longest strip simulated: fabric farther than this from the edge is left out (it lies
    /// flat and is not reached by the wrinkle's thrust). Default 40 cm.
    #[serde(rename = "sim_max_strip_cm")]
    pub sim_max_strip: Cm,
    /// How the hand's drives are commanded, which decides the trajectory's `effort` fields.
    /// Default position: a `joint_trajectory_controller` on position interfaces.
    pub hand_control: HandControl,
}

/// How the robot's controller commands the joints, and so what the exported trajectory holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HandControl {
    /// Every joint on a position interface: the trajectory has positions, velocities and
    /// accelerations and no effort (a `joint_trajectory_controller` refuses effort on position
    /// interfaces); the forces are the plan's force limits and grips, applied by the drives.
    #[default]
    Position,
    /// Position and effort interfaces (a `joint_trajectory_controller` with `command_interfaces:
    /// [position, effort]`, or an admittance-controlled hand): each point's `effort` is the
    /// force a gripping joint is commanded to press with (its grip's `max_effort`), 0 elsewhere.
    /// The positions are the same as for `Position`, never below the cloth.
    Effort,
}

impl Default for PlanParams {
    fn default() -> Self {
        Self {
            mu2_safety: 0.1,
            bending_safety: 0.1,
            force_factor: 1.5,
            near_side_factor: 2.0,
            approach_clearance: Mm(20.0),
            press_overtravel: Mm(2.0),
            press_speed: MmPerS(10.0),
            press_hold: Seconds(0.2),
            wipe_speed: MmPerS(10.0),
            open_distance: Mm(1.0),
            lift_height: Mm(10.0),
            lift_speed: MmPerS(10.0),
            settle: Seconds(1.0),
            edge_clearance: Mm(2.0),
            insert_speed: MmPerS(5.0),
            insert_margin: Mm(1.0),
            tip_past_lift_off: Mm(15.0),
            foot_press: Newtons(0.05),
            near_foot: None,
            pinch_force: Newtons(2.0),
            final_lift: Mm(20.0),
            free_speed_fraction: 0.5,
            home_flange: [250.0, 0.0],
            elbow: Elbow::Left,
            sample_interval: Seconds(0.05),
            sim_model: wipinch_sim::model::Model::Hysteretic,
            sim_trials: 20,
            sim_seed: 1,
            sim_segment_length: Mm(wipinch_sim::experiments::CALIBRATED_SEGMENT_LENGTH_MM),
            min_success: 0.8,
            sim_max_strip: Cm(40.0),
            hand_control: HandControl::Position,
        }
    }
}

/// Everything a plan is made from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    /// The fabric and its floor friction μ2. The pad friction μ1 is the hand's (its pad).
    pub fabric: Specimen,
    /// The hand and arm.
    pub hand: HandModel,
    /// The robot's joint positions when the plan starts (the trajectory's first point), if
    /// given; else the arm at [`PlanParams::home_flange`] with the hand's joints retracted.
    #[serde(default)]
    pub start_state: Option<crate::JointState>,
    /// Where to pinch.
    pub pose: PinchPose,
    /// Single-layer fabric along the inward direction from the edge point.
    #[serde(rename = "available_length_cm")]
    pub available_length: Cm,
    /// L, if the user fixes it; else the planner chooses.
    #[serde(rename = "pinch_length_cm")]
    pub pinch_length: Option<Cm>,
    /// l, the fingertip distance after the wipe, if the user fixes it.
    #[serde(rename = "finger_gap_cm")]
    pub finger_gap: Option<Cm>,
    /// F_N, gripper i's pressing force beyond its weight, if the user fixes it.
    #[serde(rename = "press_force_gf")]
    pub press_force: Option<Gf>,
    /// F_Nj, gripper j's, if the user fixes it.
    #[serde(rename = "hold_force_gf")]
    pub hold_force: Option<Gf>,
    /// Write the stages and the trajectory even when a check fails (to try it in the
    /// simulator or on a test rig).
    pub force: bool,
    /// The tunables.
    pub params: PlanParams,
}
