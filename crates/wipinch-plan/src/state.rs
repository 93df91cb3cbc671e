//! The robot's current joint state, laid out like ROS `sensor_msgs/JointState` (as
//! `ros2 topic echo --once --json /joint_states` or a bridge writes it): where a plan's
//! trajectory starts instead of the planner's home.

use crate::Error;
use serde::{Deserialize, Serialize};
use wipinch_hand::{JOINT_NAMES, JointLimits, N_JOINTS};

/// A joint moving slower than this is at rest \[m/s or rad/s\]: a trajectory starts from rest.
pub const REST_VELOCITY: f64 = 1e-3;

/// Joint positions by name (SI: m, rad), any order, at least the nine joints of the hand and
/// arm; other joints (a camera's pan, say) are ignored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointState {
    /// `std_msgs/Header`, kept as it came and not read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub header: Option<serde_json::Value>,
    /// The joints' names.
    pub name: Vec<String>,
    /// Their positions \[m, rad\].
    pub position: Vec<f64>,
    /// Their velocities \[m/s, rad/s\], empty or all below [`REST_VELOCITY`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub velocity: Vec<f64>,
    /// Their efforts, not read.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub effort: Vec<f64>,
}

impl JointState {
    /// Reads a JointState JSON.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        serde_json::from_str(text).map_err(|e| Error::Input(format!("joint state: {e}")))
    }

    /// The state of `positions` in [`JOINT_NAMES`] order.
    pub fn from_positions(positions: [f64; N_JOINTS]) -> Self {
        Self {
            header: None,
            name: JOINT_NAMES.iter().map(|s| s.to_string()).collect(),
            position: positions.to_vec(),
            velocity: Vec::new(),
            effort: Vec::new(),
        }
    }

    /// The positions in [`JOINT_NAMES`] order, checked: every joint named once, lengths that
    /// agree, finite positions within `limits`, at rest.
    pub fn positions(&self, limits: &[JointLimits; N_JOINTS]) -> Result<[f64; N_JOINTS], Error> {
        let bad = |what: String| Err(Error::Input(format!("joint state: {what}")));
        if self.position.len() != self.name.len() {
            return bad(format!("{} names but {} positions", self.name.len(), self.position.len()));
        }
        if !self.velocity.is_empty() && self.velocity.len() != self.name.len() {
            return bad(format!(
                "{} names but {} velocities",
                self.name.len(),
                self.velocity.len()
            ));
        }
        let mut out = [0.0; N_JOINTS];
        for (k, joint) in limits.iter().enumerate() {
            let at: Vec<usize> =
                (0..self.name.len()).filter(|&i| self.name[i] == joint.name).collect();
            let [i] = at[..] else {
                return bad(format!(
                    "`{}` must be named once, found {} times",
                    joint.name,
                    at.len()
                ));
            };
            let q = self.position[i];
            if !(q.is_finite() && joint.lower <= q && q <= joint.upper) {
                return bad(format!(
                    "{} = {q} is outside its limits [{}, {}] (SI units)",
                    joint.name, joint.lower, joint.upper
                ));
            }
            if let Some(v) = self.velocity.get(i)
                && (v.is_nan() || v.abs() >= REST_VELOCITY)
            {
                return bad(format!(
                    "{} moves at {v}: a plan starts from rest (below {REST_VELOCITY})",
                    joint.name
                ));
            }
            out[k] = q;
        }
        Ok(out)
    }
}
