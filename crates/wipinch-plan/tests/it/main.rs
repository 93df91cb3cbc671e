//! Public behaviour of the planner: the default plan's stages against the hand's geometry
//! (recomputed through the hand crate's forward kinematics), its trajectory against the URDF's
//! limits, refusals with their fixes, the detection adapter, files and determinism.
// Joint k of several per-joint vectors at once reads clearer by index.
#![allow(clippy::needless_range_loop)]

mod blade;
mod detect;
mod jtc;
mod plan;
mod simulated;

use wipinch_hand::HandModel;
use wipinch_mech::Catalogue;
use wipinch_mech::units::Cm;
use wipinch_plan::{PinchPose, PlanParams, PlanRequest};

/// The handkerchief on a 20 cm strip at a pose off the arm's axis, without simulated trials
/// (the tests that need the simulator's verdict ask for them).
pub(crate) fn request() -> PlanRequest {
    PlanRequest {
        fabric: Catalogue::embedded().get("handkerchief").unwrap().clone(),
        hand: HandModel::embedded(),
        start_state: None,
        pose: PinchPose { edge_m: [0.22, 0.12, 0.01], yaw_rad: 40f64.to_radians() },
        available_length: Cm(20.0),
        pinch_length: None,
        finger_gap: None,
        press_force: None,
        hold_force: None,
        force: false,
        params: PlanParams { sim_trials: 0, ..PlanParams::default() },
    }
}
