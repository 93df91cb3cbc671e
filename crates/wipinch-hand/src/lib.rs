//! # wipinch-hand
//!
//! The pinching hand of the paper (§4) on its arm: two grippers, each with a horizontal and a
//! vertical prismatic joint, silicone pads, a thin retractable blade (the jaw) on its own joint
//! in gripper i's fingertip for sliding under the cloth from its free edge, carried by a 4-DOF
//! SCARA arm.
//!
//! - [`model`]: `hand.toml` (embedded default in `data/hand.toml`), validated; every joint's
//!   SI limits in one list ([`HandModel::joints`]).
//! - [`kinematics`]: closed-form SCARA forward and inverse kinematics (both elbows), the pads'
//!   and the blade's positions.
//! - [`urdf`]: the robot description for ROS tools, with its `<ros2_control>` block and the
//!   matching `controllers.yaml`.
//!
//! ```
//! use wipinch_hand::{Elbow, FlangePose, HandModel};
//! let hand = HandModel::embedded();
//! let pose = FlangePose { x_m: 0.30, y_m: 0.10, z_m: 0.15, yaw_rad: 0.5 };
//! let q = hand.arm.inverse(&pose, Elbow::Left)?;
//! let back = hand.arm.forward(&q);
//! assert!((back.x_m - 0.30).abs() < 1e-12 && (back.yaw_rad - 0.5).abs() < 1e-12);
//! # Ok::<(), wipinch_hand::Error>(())
//! ```
#![warn(missing_docs)]

mod error;
pub mod kinematics;
pub mod model;
pub mod urdf;

pub use error::Error;
pub use kinematics::{ArmJoints, Elbow, FlangePose, HandJoints, HandPoints, Joints};
pub use model::{HandModel, JOINT_NAMES, JointKind, JointLimits, N_JOINTS};
pub use urdf::{controllers_yaml, to_urdf};
