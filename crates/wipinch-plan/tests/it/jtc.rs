//! The exports as the receiving side sees them: a re-implementation of ros2_controllers'
//! `JointTrajectoryController::validate_trajectory_msg` (joint names, sizes, strictly increasing
//! times, no effort on a position interface) plus what the robot adds (the URDF's limits, the
//! start state), written from the controller's documented behaviour without the planner's
//! code; the pads' heights by the hand's forward kinematics; the force limits in the JSON and the
//! CSV. The version-1 export (before issue 39) is kept in `data/` and must be refused.

use crate::request;
use serde_json::Value;
use wipinch_hand::{HandModel, JOINT_NAMES, Joints, N_JOINTS};
use wipinch_plan::{ForceControl, ForceRole, HandControl, JointState, Plan, StageId, plan};

/// The receiving controller: its joints and command interfaces, the URDF's limits and where
/// the robot is now.
struct Controller {
    joints: Vec<String>,
    command_interfaces: Vec<&'static str>,
    robot: urdf_rs::Robot,
    current: Vec<f64>,
}

/// A joint at a set point within this of the robot's state does not jump \[m, rad\].
const START_TOLERANCE: f64 = 1e-6;
/// Limits are met within rounding \[SI\].
const LIMIT_EPS: f64 = 1e-9;

impl Controller {
    /// The controller of the first `current.len()` joints (all nine, or the eight of a
    /// version-1 or -2 export).
    fn new(hand: &HandModel, command_interfaces: &[&'static str], current: &[f64]) -> Self {
        Self {
            joints: JOINT_NAMES[..current.len()].iter().map(|s| s.to_string()).collect(),
            command_interfaces: command_interfaces.to_vec(),
            robot: urdf_rs::read_from_string(&wipinch_hand::to_urdf(hand)).unwrap(),
            current: current.to_vec(),
        }
    }

    /// `validate_trajectory_msg` (allow_partial_joints_goal false, header stamp 0), then the
    /// URDF's limits and the start state. Reads the JSON as a ROS bridge would: a missing
    /// vector is an empty one.
    fn validate(&self, trajectory: &Value) -> Result<(), String> {
        let names: Vec<String> = trajectory["joint_names"]
            .as_array()
            .ok_or("no joint_names")?
            .iter()
            .map(|n| n.as_str().unwrap_or_default().to_string())
            .collect();
        if names.len() != self.joints.len() {
            return Err("Joints on incoming trajectory don't match the controller joints.".into());
        }
        if names.is_empty() {
            return Err("Empty joint names on incoming trajectory.".into());
        }
        for n in &names {
            if !self.joints.contains(n) {
                return Err(format!("Incoming joint {n} doesn't match the controller's joints."));
            }
        }
        let points = trajectory["points"].as_array().ok_or("no points")?;
        if points.is_empty() {
            return Err("Empty trajectory received.".into());
        }
        let vector = |p: &Value, key: &str| -> Vec<f64> {
            p.get(key)
                .and_then(Value::as_array)
                .map_or(Vec::new(), |v| v.iter().map(|x| x.as_f64().unwrap()).collect())
        };
        let time = |p: &Value| {
            let t = &p["time_from_start"];
            t["sec"].as_f64().unwrap() + t["nanosec"].as_f64().unwrap() * 1e-9
        };
        let has_effort = self.command_interfaces.contains(&"effort");
        let mut previous = 0.0;
        for (i, p) in points.iter().enumerate() {
            let t = time(p);
            if i > 0 && t <= previous {
                return Err(format!(
                    "Time between points {} and {i} is not strictly increasing, it is {previous} \
                     and {t} respectively",
                    i - 1
                ));
            }
            previous = t;
            for (key, allow_empty) in
                [("positions", false), ("velocities", true), ("accelerations", true)]
            {
                let v = vector(p, key);
                if !(allow_empty && v.is_empty()) && v.len() != names.len() {
                    return Err(format!(
                        "Mismatch between joint_names size ({}) and {key} ({}) at point #{i}.",
                        names.len(),
                        v.len()
                    ));
                }
            }
            let effort = vector(p, "effort");
            if !has_effort && !effort.is_empty() {
                return Err("Trajectories with effort fields are only supported for controllers \
                            using the 'effort' command interface."
                    .into());
            }
            if has_effort && !effort.is_empty() && effort.len() != names.len() {
                return Err(format!("Mismatch of effort at point #{i}."));
            }
            // What the robot adds: every set point within the URDF's limits.
            let (q, v) = (vector(p, "positions"), vector(p, "velocities"));
            for (k, name) in names.iter().enumerate() {
                let j = self.robot.joints.iter().find(|j| &j.name == name).ok_or("not in URDF")?;
                let l = &j.limit;
                if q[k] < l.lower - LIMIT_EPS || q[k] > l.upper + LIMIT_EPS {
                    return Err(format!("point #{i}: {name} = {} outside the URDF's limits", q[k]));
                }
                if v.get(k).is_some_and(|v| v.abs() > l.velocity + LIMIT_EPS) {
                    return Err(format!("point #{i}: {name} faster than the URDF's velocity"));
                }
                if effort.get(k).is_some_and(|e| e.abs() > l.effort + LIMIT_EPS) {
                    return Err(format!("point #{i}: {name} effort above the URDF's"));
                }
            }
        }
        // A first point at time 0 is where the controller starts: it must be the robot's state
        // (a later one is interpolated to from the state).
        let first = &points[0];
        if time(first) == 0.0 {
            let q = vector(first, "positions");
            for (k, name) in names.iter().enumerate() {
                let now = self.current[self.joints.iter().position(|j| j == name).unwrap()];
                if (q[k] - now).abs() > START_TOLERANCE {
                    return Err(format!(
                        "the first point at t = 0 puts {name} at {} but the robot is at {now}: \
                         the controller would jump",
                        q[k]
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The version-1 export (commit 2c75e14), trimmed to six points.
fn version_1() -> Value {
    serde_json::from_str(include_str!("data/plan-v1-trajectory.json")).unwrap()
}

fn as_json(p: &Plan) -> Value {
    serde_json::to_value(p).unwrap()
}

/// A robot somewhere other than the planner's home, at rest, fingers retracted but the quill
/// down by 5 cm.
fn somewhere() -> [f64; N_JOINTS] {
    [0.3, -0.8, 0.05, 1.0, -0.02, 0.0, 0.02, 0.0, 0.0]
}

#[test]
fn a_position_controller_refuses_the_version_1_export_for_its_effort() {
    let home = version_1()["points"][0]["positions"].clone();
    let home: Vec<f64> = serde_json::from_value(home).unwrap();
    let jtc = Controller::new(&HandModel::embedded(), &["position"], &home);
    let e = jtc.validate(&version_1()).unwrap_err();
    assert!(e.contains("only supported for controllers using the 'effort'"), "{e}");
}

#[test]
fn a_position_controller_accepts_the_export_from_the_robots_state() {
    let hand = HandModel::embedded();
    let mut req = request();
    req.start_state = Some(JointState::from_positions(somewhere()));
    let p = plan(&req, 1).unwrap();
    let jtc = Controller::new(&hand, &["position"], &somewhere());
    jtc.validate(&as_json(&p)["trajectory"]).unwrap();
    // Read back, the file says the same.
    let back = Plan::from_json(&serde_json::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
    // Without the state the trajectory starts at the planner's home: a controller with the
    // robot elsewhere refuses it (it would jump), one with the robot at home takes it.
    let home = plan(&request(), 1).unwrap();
    let e = jtc.validate(&as_json(&home)["trajectory"]).unwrap_err();
    assert!(e.contains("would jump"), "{e}");
    let at_home = &home.trajectory.as_ref().unwrap().points[0].positions;
    Controller::new(&hand, &["position"], at_home).validate(&as_json(&home)["trajectory"]).unwrap();
    // The version-1 export (eight joints, no blade) is refused by the nine-joint controller.
    let e = jtc.validate(&version_1()).unwrap_err();
    assert!(e.contains("don't match"), "{e}");
}

#[test]
fn from_the_robots_state_the_quill_and_fingers_retract_first() {
    let mut req = request();
    let mut start = somewhere();
    start[5] = 0.01;
    req.start_state = Some(JointState::from_positions(start));
    let p = plan(&req, 1).unwrap();
    let t = p.trajectory.as_ref().unwrap();
    assert_eq!(t.points[0].positions, start);
    // Until the quill and the fingers are up, nothing else moves.
    let up = t.points.iter().position(|pt| [2, 5, 7].iter().all(|&k| pt.positions[k] <= 0.0));
    let up = up.unwrap();
    for pt in &t.points[..=up] {
        for k in [0, 1, 3, 4, 6] {
            assert_eq!(pt.positions[k], start[k], "joint {k} moved before the fingers were up");
        }
    }
    // A state outside the limits, or moving, is refused by name.
    let mut bad = req.clone();
    let mut state = JointState::from_positions(start);
    state.position[2] = -0.1;
    bad.start_state = Some(state.clone());
    assert!(plan(&bad, 1).unwrap_err().to_string().contains("arm_quill_joint"));
    state.position[2] = 0.0;
    state.velocity = vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0];
    bad.start_state = Some(state);
    assert!(plan(&bad, 1).unwrap_err().to_string().contains("from rest"));
    // A JointState as ROS writes it, joints in another order, an extra joint ignored.
    let json = r#"{"header": {"stamp": {"sec": 1, "nanosec": 2}, "frame_id": ""},
        "name": ["hand_j_vertical_joint", "camera_pan", "arm_shoulder_joint", "arm_elbow_joint",
                 "arm_quill_joint", "arm_wrist_joint", "hand_i_horizontal_joint",
                 "hand_i_vertical_joint", "hand_j_horizontal_joint", "hand_i_blade_joint"],
        "position": [0.0, 9.0, 0.3, -0.8, 0.05, 1.0, -0.02, 0.0, 0.02, 0.0],
        "velocity": [], "effort": []}"#;
    let state = JointState::from_json(json).unwrap();
    assert_eq!(state.positions(&HandModel::embedded().joints()).unwrap(), somewhere());
}

#[test]
fn an_effort_controller_takes_the_grips_forces_and_a_position_one_refuses_them() {
    let mut req = request();
    req.params.hand_control = HandControl::Effort;
    let p = plan(&req, 1).unwrap();
    let t = as_json(&p)["trajectory"].clone();
    let start = &p.trajectory.as_ref().unwrap().points[0].positions;
    let hand = HandModel::embedded();
    Controller::new(&hand, &["position", "effort"], start).validate(&t).unwrap();
    let e = Controller::new(&hand, &["position"], start).validate(&t).unwrap_err();
    assert!(e.contains("effort"), "{e}");
    // The effort of a point is the force its grips press with, 0 elsewhere; the positions are
    // the position export's.
    let position = plan(&request(), 1).unwrap();
    let (te, tp) = (p.trajectory.as_ref().unwrap(), position.trajectory.as_ref().unwrap());
    assert_eq!(te.points.len(), tp.points.len());
    for (a, b) in te.points.iter().zip(&tp.points) {
        assert_eq!(a.positions, b.positions);
    }
    let c = &p.choices;
    let wiping = &te.points[p.stages.iter().find(|s| s.stage == StageId::Wipe).unwrap().points[1]];
    assert_eq!(
        wiping.effort,
        [0.0, 0.0, 0.0, 0.0, 0.0, c.press_cap_i.0, 0.0, c.press_cap_j.0, 0.0]
    );
    let lifted = &te.points[p.stages.iter().find(|s| s.stage == StageId::Lift).unwrap().points[1]];
    assert!(lifted.effort.iter().all(|e| *e == 0.0));
}

/// The pads' faces and the blade's underside at a trajectory point, above the table \[m\]
/// (an eight-joint point of an old export has its blade retracted).
fn heights(hand: &HandModel, table: f64, q: &[f64]) -> [f64; 3] {
    let mut all = [0.0; N_JOINTS];
    all[..q.len()].copy_from_slice(q);
    let p = hand.forward(&Joints::from_array(all));
    [p.pad_i_m[2] - table, p.pad_j_m[2] - table, p.jaw_tip_m[2] - table]
}

#[test]
fn no_set_point_puts_a_pad_below_the_cloth_nor_anything_below_the_table() {
    let hand = HandModel::embedded();
    let tc = 0.3e-3;
    for req in [request(), {
        let mut r = request();
        r.pose = wipinch_plan::PinchPose { edge_m: [0.25, 0.0, 0.0], yaw_rad: 0.0 };
        r
    }] {
        let p = plan(&req, 1).unwrap();
        let table = req.pose.edge_m[2];
        let t = p.trajectory.as_ref().unwrap();
        let insert = p.stages.iter().find(|s| s.stage == StageId::Insert).unwrap().points[0];
        for (k, pt) in t.points.iter().enumerate() {
            let [i, j, blade] = heights(&hand, table, &pt.positions);
            assert!(j >= tc - 1e-12, "point {k}: gripper j's pad below the cloth");
            assert!(i >= -1e-12 && blade >= -1e-12, "point {k}: below the table");
            // Until (f) gripper i is over the cloth; from (f) it sits beyond the free edge, on
            // the bare table (`crate::plan` checks where).
            if k <= insert {
                assert!(i >= tc - 1e-12 && blade >= tc - 1e-12, "point {k}: into the cloth");
            }
        }
        // It touches, though: the pads reach the cloth's top in the press, gripper i and its
        // blade the table in (f).
        let lowest = |from: usize, to: usize| {
            t.points[from..to]
                .iter()
                .map(|pt| heights(&hand, table, &pt.positions)[0])
                .fold(f64::INFINITY, f64::min)
        };
        assert!((lowest(0, insert) - tc).abs() < 1e-12);
        assert!(lowest(insert, t.points.len()).abs() < 1e-12);
    }
    // The version-1 export (pose (0.25, 0, 0), table at 0) pressed 2 mm into the table.
    let v1 = version_1();
    let below = v1["points"].as_array().unwrap().iter().any(|p| {
        let q: Vec<f64> = serde_json::from_value(p["positions"].clone()).unwrap();
        heights(&hand, 0.0, &q).iter().any(|z| *z < 0.0)
    });
    assert!(below);
}

/// The CSV's columns by name, and its rows.
fn csv_table(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(str::to_string).collect()).collect())
}

/// Every force limit's value in the CSV rows within its times (the limit of `joint` by its
/// column), or an error naming what is missing.
fn csv_limits(csv: &str, joint: &str, from_s: f64, to_s: f64) -> Result<Vec<f64>, String> {
    let (header, rows) = csv_table(csv);
    let col = header
        .iter()
        .position(|h| *h == format!("{joint}_max_effort_n"))
        .ok_or(format!("no {joint}_max_effort_n column"))?;
    Ok(rows
        .iter()
        .filter(|r| {
            let t: f64 = r[0].parse().unwrap();
            t > from_s + 1e-9 && t < to_s - 1e-9
        })
        .map(|r| r[col].parse().unwrap())
        .collect())
}

#[test]
fn every_force_limit_is_in_the_json_and_the_csv_and_is_the_plans_choice() {
    let p = plan(&request(), 1).unwrap();
    let c = &p.choices;
    let expected = [
        (StageId::Press, "hand_i_vertical_joint", ForceRole::Press, c.press_cap_i.0),
        (StageId::Press, "hand_j_vertical_joint", ForceRole::Hold, c.press_cap_j.0),
        (StageId::Wipe, "hand_i_vertical_joint", ForceRole::Press, c.press_cap_i.0),
        (StageId::Wipe, "hand_j_vertical_joint", ForceRole::Hold, c.press_cap_j.0),
        (StageId::Wipe, "hand_i_horizontal_joint", ForceRole::WipeDrive, c.drive_force_cap.0),
        (StageId::Open, "hand_i_vertical_joint", ForceRole::Press, c.press_cap_i.0),
        (StageId::Open, "hand_j_vertical_joint", ForceRole::Hold, c.press_cap_j.0),
        (StageId::Insert, "hand_i_vertical_joint", ForceRole::Seat, c.seat_cap.0),
        (StageId::Insert, "hand_j_vertical_joint", ForceRole::FootPress, 0.05),
        (StageId::Insert, "hand_i_blade_joint", ForceRole::InsertDrive, c.drive_force_cap.0),
        (StageId::Pinch, "hand_i_vertical_joint", ForceRole::Seat, c.seat_cap.0),
        (StageId::Pinch, "hand_j_vertical_joint", ForceRole::Pinch, p.request.params.pinch_force.0),
        (StageId::Done, "hand_j_vertical_joint", ForceRole::Pinch, p.request.params.pinch_force.0),
    ];
    // Gripper j's foot press is two grips: on the cloth on the table, then, while the blade
    // slides in, closing toward the cloth on the blade.
    assert_eq!(p.force_limits.len(), expected.len() + 1, "{:#?}", p.force_limits);
    // In the JSON, typed: a reader that drops a limit or changes its kind fails to parse.
    let json = as_json(&p);
    let limits = json["force_limits"].as_array().unwrap();
    let csv = p.to_csv(100.0).unwrap();
    for (stage, joint, role, force) in expected {
        let f = p.force_limits.iter().find(|f| f.stage == stage && f.joint == joint).unwrap();
        assert_eq!(f.role, role, "{f:?}");
        assert_eq!(f.control.max_effort_n(), force, "{f:?}");
        let grips = matches!(
            role,
            ForceRole::Press
                | ForceRole::Hold
                | ForceRole::Pinch
                | ForceRole::Seat
                | ForceRole::FootPress
        );
        assert_eq!(matches!(f.control, ForceControl::Grip { .. }), grips, "{f:?}");
        let s = p.stages.iter().find(|s| s.stage == stage).unwrap();
        assert!(f.start_s >= s.start_s - 1e-9 && f.end_s <= s.end_s + 1e-9, "{f:?} in {s:?}");
        let written = limits
            .iter()
            .find(|l| l["stage"] == stage.name() && l["joint"] == joint)
            .unwrap_or_else(|| panic!("{joint} in {stage:?} not in the JSON"));
        let n = written["control"].get("grip").map_or_else(
            || &written["control"]["limit"]["max_effort_n"],
            |g| &g["command"]["max_effort"],
        );
        assert_eq!(n.as_f64(), Some(force), "{written}");
        // In the CSV, every row within the limit's times carries it.
        let rows = csv_limits(&csv, joint, f.start_s, f.end_s).unwrap();
        assert!(!rows.is_empty(), "{f:?}");
        assert!(rows.iter().all(|v| (v - force).abs() < 1e-6), "{joint} {stage:?}: {rows:?}");
    }
    // The drives' own limits elsewhere: gripper i's vertical drive at its 10 N while lifting.
    let lift = p.stages.iter().find(|s| s.stage == StageId::Lift).unwrap();
    let rows = csv_limits(&csv, "hand_i_vertical_joint", lift.start_s, lift.end_s).unwrap();
    assert!(rows.iter().all(|v| *v == 10.0));
    // The version-1 CSV carried no limit at all.
    let v1 = include_str!("data/plan-v1.csv");
    assert!(csv_limits(v1, "hand_i_vertical_joint", 0.0, 1.0).unwrap_err().contains("no "));
}
