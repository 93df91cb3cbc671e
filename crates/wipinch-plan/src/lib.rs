//! # wipinch-plan
//!
//! The pinch sequence of the paper's §4 for a real hand: from a fabric, a hand
//! ([`wipinch_hand::HandModel`]) and a pinch pose to the stages (a) detect → (h) done as timed
//! joint motions for the SCARA arm and the hand, checked against the mechanics (Eqs. 8–12, 15)
//! and the simulator.
//!
//! - [`plan()`] chooses the pinch length L (the paper's 6 cm when workable), the gap l (L/2,
//!   the paper's ratio), where the fingers land, the pressing forces (a multiple of the least
//!   that Eqs. 8–10 and 12 need), the drive's effort cap (the middle of the Eq. 8/10 window),
//!   and checks every inequality with its margin; a failed one says what would fix it.
//! - Both verdicts: Eq. 15 with safety margins on μ2 and K′, and the simulator's success rate
//!   over Monte Carlo trials of steps (b)–(h); the plan is made on the simulator's when trials
//!   are run, else on Eq. 15.
//! - The trajectory is laid out like ROS 2 `trajectory_msgs/JointTrajectory` (SI units,
//!   strictly increasing times, within every joint's speed and acceleration limits), with the
//!   stages' boundaries: positions, velocities and accelerations for a
//!   `joint_trajectory_controller` on position interfaces, never a pad below the surface it
//!   presses, from the robot's [`JointState`] when one is given. The forces are typed
//!   [`ForceLimit`]s, stage by stage, with the `GripperCommand`s of the grips;
//!   [`Plan::to_csv`] resamples the positions and the limits at a fixed rate.
//!
//! ```no_run
//! use wipinch_hand::HandModel;
//! use wipinch_mech::{Catalogue, units::Cm};
//! use wipinch_plan::{PinchPose, PlanParams, PlanRequest, plan};
//! let req = PlanRequest {
//!     fabric: Catalogue::embedded().get("handkerchief")?.clone(),
//!     hand: HandModel::embedded(),
//!     start_state: None,
//!     pose: PinchPose { edge_m: [0.25, 0.0, 0.0], yaw_rad: 0.0 },
//!     available_length: Cm(20.0),
//!     pinch_length: None,
//!     finger_gap: None,
//!     press_force: None,
//!     hold_force: None,
//!     force: false,
//!     params: PlanParams::default(),
//! };
//! let p = plan(&req, 2)?;
//! assert!(p.feasible && p.stages.len() == 8);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod checks;
mod detect;
mod error;
mod force;
mod insertion;
mod params;
mod plan;
mod state;
mod trajectory;
mod verdict;

pub use checks::{Check, CheckId, JAW_NOTE};
pub use detect::{DetectedPose, pose_from_detection};
pub use error::Error;
pub use force::{ForceControl, ForceLimit, ForceRole, GripperCommand};
pub use insertion::{
    Climb, FootLimit, NearFoot, detached_length, edge_climb, max_nose_radius,
    min_near_foot_to_climb,
};
pub use params::{HandControl, PinchPose, PlanParams, PlanRequest};
pub use plan::{
    Basis, Choices, FORMAT, MAX_CSV_ROWS, MAX_SEQUENCE_S, MAX_TRAJECTORY_POINTS, Plan, Reliance,
    StageId, StagePlan, VERSION, Verdicts, plan, plan_with_progress,
};
pub use state::{JointState, REST_VELOCITY};
pub use trajectory::{Duration, JointTrajectory, TrajectoryPoint};
pub use verdict::SimVerdict;
