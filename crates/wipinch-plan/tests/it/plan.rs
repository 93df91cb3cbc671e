use crate::request;
use wipinch_hand::{HandModel, JOINT_NAMES, Joints, N_JOINTS};
use wipinch_mech::units::{Cm, GfCm2PerCm, Mu};
use wipinch_plan::{Basis, CheckId, ForceControl, Plan, StageId, plan};

fn set_points(p: &Plan, stage: StageId) -> Joints {
    let s = p.stages.iter().find(|s| s.stage == stage).unwrap();
    Joints::from_array(s.set_points.clone().try_into().unwrap())
}

fn along(p: &Plan, point: [f64; 3]) -> f64 {
    let r = &p.request.pose;
    (point[0] - r.edge_m[0]) * r.yaw_rad.cos() + (point[1] - r.edge_m[1]) * r.yaw_rad.sin()
}

fn across(p: &Plan, point: [f64; 3]) -> f64 {
    let r = &p.request.pose;
    -(point[0] - r.edge_m[0]) * r.yaw_rad.sin() + (point[1] - r.edge_m[1]) * r.yaw_rad.cos()
}

#[test]
fn the_stages_put_the_pads_and_the_jaw_where_the_sequence_needs_them() {
    let p = plan(&request(), 1).unwrap();
    assert!(p.feasible, "{:#?}", p.failures().collect::<Vec<_>>());
    assert_eq!(p.verdicts.planned_on, Basis::Eq15);
    let order: Vec<char> = p.stages.iter().map(|s| s.stage.letter()).collect();
    assert_eq!(order, ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h']);
    let hand = HandModel::embedded();
    let (table, tc) = (p.request.pose.edge_m[2], 0.3e-3);
    let c = &p.choices;
    let (big_l, l) = (c.pinch_length.m(), c.finger_gap.m());
    assert_eq!((c.pinch_length, c.finger_gap), (Cm(6.0), Cm(3.0)), "the paper's L and l");
    let tol = 1e-9;
    // (b): both pad faces on the cloth's top, their grips closing toward 2 mm below it (the
    // grips' force limits stop them), on the line of the pinch, gripper i n from the edge and j
    // L further.
    let b = hand.forward(&set_points(&p, StageId::Press));
    for pad in [b.pad_i_m, b.pad_j_m] {
        assert!((pad[2] - (table + tc)).abs() < tol, "{pad:?}");
        assert!(across(&p, pad).abs() < tol);
    }
    let grip = |stage: StageId, joint: &str| {
        let f = p.force_limits.iter().find(|f| f.stage == stage && f.joint == joint).unwrap();
        match f.control {
            ForceControl::Grip { contact_position_m, command } => (contact_position_m, command),
            ForceControl::Limit { .. } => panic!("{f:?}"),
        }
    };
    let press = set_points(&p, StageId::Press).hand;
    for (joint, at) in [
        ("hand_i_vertical_joint", press.i_vertical_m),
        ("hand_j_vertical_joint", press.j_vertical_m),
    ] {
        let (contact, command) = grip(StageId::Press, joint);
        assert!((contact - at).abs() < tol && (command.position - at - 2e-3).abs() < tol);
    }
    assert!((along(&p, b.pad_i_m) - c.near_flat_length.m()).abs() < tol);
    assert!((along(&p, b.pad_j_m) - c.near_flat_length.m() - big_l).abs() < tol);
    // (c): the pads l apart, j where it was.
    let wiped = hand.forward(&set_points(&p, StageId::Wipe));
    assert!((along(&p, wiped.pad_j_m) - along(&p, wiped.pad_i_m) - l).abs() < tol);
    assert!((along(&p, wiped.pad_j_m) - along(&p, b.pad_j_m)).abs() < tol);
    // (e): pads 10 mm above the cloth.
    let e = hand.forward(&set_points(&p, StageId::Lift));
    assert!((e.pad_i_m[2] - (table + tc + 10e-3)).abs() < tol);
    // (f): gripper i's fingertip on the bare table, 2 mm behind the free edge (dragged L − l by
    // the wipe, less the 1 mm opening); the blade's underside on the table, its tip 15 mm past
    // the near foot's lift-off point (gripper i's pad's inner edge after (d)), short of the far
    // foot.
    let d = hand.forward(&set_points(&p, StageId::Open));
    let (foot_i, foot_j) = (along(&p, d.pad_i_m) + 5e-3, along(&p, d.pad_j_m) - 5e-3);
    let edge = big_l - l - 1e-3;
    let f = hand.forward(&set_points(&p, StageId::Insert));
    assert!((f.pad_i_m[2] - table).abs() < tol && (f.jaw_tip_m[2] - table).abs() < tol);
    assert!((along(&p, f.pad_i_m) + 5e-3 - (edge - 2e-3)).abs() < tol);
    let tip = along(&p, f.jaw_tip_m);
    assert!(
        (tip - (foot_i + 15e-3)).abs() < tol && tip < foot_j - 1e-3,
        "tip {tip}, feet {foot_i} {foot_j}"
    );
    // The near foot the plan reports is that cloth: from the free edge to the lift-off point.
    assert!((c.near_foot.length.m() - (c.near_flat_length.m() + 5e-3)).abs() < tol);
    assert!((foot_i - edge - c.near_foot.length.m()).abs() < tol);
    // Gripper j's pad on the near foot, its inner edge 1 mm short of the lift-off point, on the
    // cloth on the blade; before the blade came, it rested on the cloth on the table with the
    // foot press, its grip closing 2 mm past it.
    let pad_j = along(&p, f.pad_j_m);
    assert!((pad_j + 5e-3 - (foot_i - 1e-3)).abs() < tol && pad_j - 5e-3 > edge, "{pad_j}");
    let blade_top = f.jaw_tip_m[2] + 1e-3;
    assert!((f.pad_j_m[2] - (blade_top + tc)).abs() < tol);
    let foot_press = p.force_limits.iter().find(|f| {
        f.stage == StageId::Insert
            && f.joint == "hand_j_vertical_joint"
            && matches!(f.control, ForceControl::Grip { contact_position_m, .. }
                if (contact_position_m - press.j_vertical_m).abs() < tol)
    });
    assert!(foot_press.is_some_and(|f| f.control.max_effort_n() == 0.05), "{foot_press:?}");
    // (g): gripper j presses the cloth onto the blade where it rests: one layer.
    let g = hand.forward(&set_points(&p, StageId::Pinch));
    assert!((along(&p, g.pad_j_m) - pad_j).abs() < tol);
    assert!((g.pad_j_m[2] - (blade_top + tc)).abs() < tol);
    let (_, pinch) = grip(StageId::Pinch, "hand_j_vertical_joint");
    let at = set_points(&p, StageId::Pinch).hand.j_vertical_m;
    assert!((pinch.position - at - 2e-3).abs() < tol && pinch.max_effort == 2.0, "{pinch:?}");
    // (h): everything 20 mm higher.
    let h = hand.forward(&set_points(&p, StageId::Done));
    assert!((h.pad_j_m[2] - g.pad_j_m[2] - 0.02).abs() < tol);
    // The force limits: gripper i's wipe drive inside the Eqs. 8/10 window, the press m1 g + F_N.
    let wipe = |joint: &str| {
        let f = p.force_limits.iter().find(|f| f.stage == StageId::Wipe && f.joint == joint);
        f.unwrap().control.max_effort_n()
    };
    let (lo, hi) = c.drive_window.unwrap();
    let cap_gf = wipe("hand_i_horizontal_joint") / 9.80665e-3;
    assert!(cap_gf > lo.0 && cap_gf < hi.0, "{cap_gf} in ({}, {})", lo.0, hi.0);
    assert!((wipe("hand_i_vertical_joint") - 0.05 * 9.80665).abs() < 1e-12);
}

#[test]
fn every_trajectory_point_keeps_the_urdfs_limits() {
    let p = plan(&request(), 1).unwrap();
    let hand = &p.request.hand;
    let robot = urdf_rs::read_from_string(&wipinch_hand::to_urdf(hand)).unwrap();
    let t = p.trajectory.as_ref().unwrap();
    assert_eq!(t.joint_names, JOINT_NAMES);
    let limits: Vec<_> = t
        .joint_names
        .iter()
        .map(|n| robot.joints.iter().find(|j| &j.name == n).unwrap().limit.clone())
        .collect();
    let accel: Vec<f64> = hand.joints().iter().map(|j| j.acceleration).collect();
    let eps = 1e-9;
    for (k, pt) in t.points.iter().enumerate() {
        for j in 0..N_JOINTS {
            let (q, v, a) = (pt.positions[j], pt.velocities[j], pt.accelerations[j]);
            assert!(
                q >= limits[j].lower - eps && q <= limits[j].upper + eps,
                "point {k} joint {j}: {q}"
            );
            assert!(v.abs() <= limits[j].velocity + eps, "point {k} joint {j}: {v}");
            assert!(a.abs() <= accel[j] + eps, "point {k} joint {j}: {a}");
        }
        assert!(pt.effort.is_empty(), "point {k}: position interfaces take no effort");
        if k > 0 {
            let prev = &t.points[k - 1];
            assert!(pt.time_from_start > prev.time_from_start, "point {k}");
            let dt = pt.time_from_start.secs() - prev.time_from_start.secs();
            // The positions move as the velocities say: the mean velocity over an interval is
            // the mean of its ends' within a_max·dt/2 (exact where the acceleration is constant).
            for j in 0..N_JOINTS {
                let mean = (pt.positions[j] - prev.positions[j]) / dt;
                let ends = 0.5 * (pt.velocities[j] + prev.velocities[j]);
                assert!((mean - ends).abs() <= accel[j] * dt / 2.0 + 1e-6, "point {k} joint {j}");
            }
        }
    }
    // At rest at both ends: no velocity, no acceleration.
    for end in [&t.points[0], t.points.last().unwrap()] {
        assert!(end.velocities.iter().chain(&end.accelerations).all(|v| *v == 0.0), "{end:?}");
    }
    for f in &p.force_limits {
        let limit = robot.joints.iter().find(|j| j.name == f.joint).unwrap().limit.effort;
        assert!(f.control.max_effort_n() <= limit, "{f:?}");
    }
    // Stage boundaries are points, and the last stage ends at the last point.
    for s in &p.stages {
        let end = &t.points[s.points[1]];
        assert!((end.time_from_start.secs() - s.end_s).abs() < 1e-9, "{:?}", s.stage);
        assert_eq!(end.positions, s.set_points);
    }
    assert_eq!(p.stages.last().unwrap().points[1], t.points.len() - 1);
}

#[test]
fn a_ten_centimetre_strip_is_refused_with_what_would_fix_it() {
    let mut req = request();
    req.available_length = Cm(10.0);
    req.params.sim_trials = 4;
    req.params.sim_segment_length = wipinch_mech::units::Mm(2.0);
    let p = plan(&req, 2).unwrap();
    assert!(!p.feasible && p.stages.is_empty() && p.trajectory.is_none());
    assert!(!p.verdicts.eq15_stands);
    let strip = p.check(CheckId::StripLength).unwrap();
    assert!(strip.fixes.iter().any(|f| f.contains("longer strip")), "{strip:?}");
    let sim = p.check(CheckId::Simulator).unwrap();
    assert!(!sim.ok && p.verdicts.simulator.as_ref().unwrap().stands == 0, "{sim:?}");
    // Forced, the plan is written all the same.
    req.force = true;
    let forced = plan(&req, 2).unwrap();
    assert!(!forced.feasible && forced.stages.len() == 8);
}

#[test]
fn a_pad_that_grips_less_than_the_floor_is_refused_by_eq_9() {
    let mut req = request();
    req.hand.pad.mu1 = Mu(0.9);
    let p = plan(&req, 1).unwrap();
    assert!(!p.feasible);
    let ratio = p.check(CheckId::FrictionRatio).unwrap();
    assert!(!ratio.ok && ratio.fixes.iter().any(|f| f.contains("more friction")), "{ratio:?}");
    assert!(!p.check(CheckId::DriveWindow).unwrap().ok);
}

#[test]
fn a_stiff_cloth_gets_the_holding_force_eq_12_needs() {
    let mut req = request();
    req.fabric.fabric.bending_rigidity = GfCm2PerCm(20.0);
    req.pinch_length = Some(Cm(6.0));
    let p = plan(&req, 1).unwrap();
    let c = &p.choices;
    // Eq. 12 by hand: P < μ2(1 − δ)(m1 g + m2 g + F_Nj).
    let held = c.mu2_low.0 * (50.0 + c.dragged_fabric_mass.0 + c.hold_force.0);
    assert!(c.buckling_load.0 > c.mu2_low.0 * (50.0 + c.dragged_fabric_mass.0));
    assert!(held > c.buckling_load.0 && p.check(CheckId::Hold).unwrap().ok);
    // Fixed too small by the user, it fails and says how much is needed.
    req.hold_force = Some(wipinch_mech::units::Gf(0.0));
    let p = plan(&req, 1).unwrap();
    let hold = p.check(CheckId::Hold).unwrap();
    assert!(!hold.ok && hold.fixes[0].contains("F_Nj >"), "{hold:?}");
}

#[test]
fn a_pose_out_of_reach_gives_no_trajectory_even_forced() {
    let mut req = request();
    req.pose.edge_m = [1.0, 0.0, 0.0];
    req.force = true;
    let p = plan(&req, 1).unwrap();
    let reach = p.check(CheckId::Reach).unwrap();
    assert!(!reach.ok && reach.detail.contains("reaches"), "{reach:?}");
    assert!(p.stages.is_empty() && p.trajectory.is_none());
}

/// Issue 35: a pose within the arm's annulus but behind the base (the shoulder past its ±130°)
/// printed a positive margin beside FAILS. Its margin is now the shoulder's overshoot.
#[test]
fn issue_35_a_joint_limit_failure_of_the_reach_has_a_negative_margin() {
    let mut req = request();
    req.pose = wipinch_plan::PinchPose { edge_m: [-0.25, 0.0, 0.0], yaw_rad: std::f64::consts::PI };
    let p = plan(&req, 1).unwrap();
    let reach = p.check(CheckId::Reach).unwrap();
    assert!(!reach.ok && reach.detail.contains("arm_shoulder_joint"), "{reach:?}");
    // The shoulder points near 180°: its overshoot is at most 180° − 130°, plus the few degrees
    // the flange's offset from the edge point turns it.
    assert!(reach.unit == "deg" && reach.margin < 0.0 && reach.margin > -60.0, "{reach:?}");
}

#[test]
fn the_plan_file_reads_back_and_the_plan_is_deterministic() {
    let mut req = request();
    req.params.sim_trials = 4;
    req.params.sim_segment_length = wipinch_mech::units::Mm(2.0);
    let a = plan(&req, 1).unwrap();
    let b = plan(&req, 2).unwrap();
    assert_eq!(a, b, "the thread count changes nothing");
    assert_eq!(a.verdicts.planned_on, Basis::Simulator);
    let text = serde_json::to_string(&a).unwrap();
    assert_eq!(Plan::from_json(&text).unwrap(), a);
    let wrong = text.replacen("\"wipinch-plan\"", "\"wipinch-run\"", 1);
    assert!(Plan::from_json(&wrong).unwrap_err().to_string().contains("wipinch-plan"));
    // The JSON has ROS's layout.
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let pt = &v["trajectory"]["points"][3];
    for key in ["positions", "velocities", "accelerations"] {
        assert_eq!(pt[key].as_array().unwrap().len(), N_JOINTS, "{key}");
    }
    assert!(pt.get("effort").is_none(), "position interfaces take no effort: {pt}");
    assert!(pt["time_from_start"]["sec"].is_i64() && pt["time_from_start"]["nanosec"].is_u64());
}

#[test]
fn the_csv_is_the_trajectory_at_a_fixed_rate() {
    let p = plan(&request(), 1).unwrap();
    let csv = p.to_csv(50.0).unwrap();
    let mut lines = csv.lines();
    let efforts = JOINT_NAMES.map(|j| format!("{j}_max_effort_n")).join(",");
    let header = format!(
        "time_s,stage,{},{efforts},hand_i_vertical_joint_grip_position_m,\
         hand_j_vertical_joint_grip_position_m",
        JOINT_NAMES.join(",")
    );
    assert_eq!(lines.next().unwrap(), header);
    let rows: Vec<Vec<String>> =
        lines.map(|l| l.split(',').map(str::to_string).collect()).collect();
    let end = p.stages.last().unwrap().end_s;
    assert_eq!(rows.len(), (end * 50.0).floor() as usize + 2);
    let t: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[1] > w[0]) && (t.last().unwrap() - end).abs() < 1e-6);
    // Rows land in their stages, and the last one is the last set point.
    for r in &rows {
        let time: f64 = r[0].parse().unwrap();
        let s = p.stages.iter().find(|s| s.stage.letter().to_string() == r[1]).unwrap();
        assert!(time >= s.start_s - 1e-6 && time <= s.end_s + 1e-6, "{r:?}");
    }
    let last: Vec<f64> = rows.last().unwrap()[2..10].iter().map(|v| v.parse().unwrap()).collect();
    let set = &p.stages.last().unwrap().set_points;
    assert!(last.iter().zip(set).all(|(a, b)| (a - b).abs() < 1e-8));
}

#[test]
fn bad_tunables_are_refused_by_name() {
    let mut req = request();
    req.params.mu2_safety = 1.5;
    assert!(plan(&req, 1).unwrap_err().to_string().contains("mu2_safety"));
    let mut req = request();
    req.pinch_length = Some(Cm(3.0));
    req.finger_gap = Some(Cm(4.0));
    assert!(plan(&req, 1).unwrap_err().to_string().contains("finger gap"));
    let mut req = request();
    req.pose.edge_m[0] = f64::NAN;
    assert!(plan(&req, 1).unwrap_err().to_string().contains("pose.edge_m[0]"));
}

/// Forced past Eq. 9, the plan's own trial shows it: at the start of the wipe the pad slides
/// over the cloth, which stays stuck to the floor under it, where the paper's pad carries the
/// cloth from the first step. With the hand's blunt fingertip the pad slides only until its
/// front face meets the cloth: the cloth then hooks on that face, the bending hysteresis of the
/// plan's model keeping the hook, and is pushed along. With the pad face alone (no fingertip)
/// it slides the whole wipe and no wrinkle forms, as Eq. 9 says.
#[test]
fn forced_past_eq_9_the_pad_slips_on_the_cloth_in_the_simulator() {
    use wipinch_sim::{ContactState, Phase};
    let mut req = request();
    req.params.sim_segment_length = wipinch_mech::units::Mm(2.0);
    let params = wipinch_sim::SimParams::default();
    let travel = Cm(3.0).m();
    // Whether the cloth under gripper i stays on the floor in the wipe's first step, how far
    // the strip's near end moved over the wipe, and whether a wrinkle formed.
    let wipe = |sc: &wipinch_sim::Scenario| {
        let run = wipinch_sim::run(sc, &params).unwrap();
        let first = run.steps().find(|s| s.phase == Phase::Wipe).unwrap();
        let pad_x = first.pads[0].center_m[0];
        let under: Vec<_> = first
            .nodes_m
            .iter()
            .zip(&first.contacts)
            .filter(|(n, _)| (n[0] - pad_x).abs() < 4e-3)
            .map(|(_, c)| *c)
            .collect();
        assert!(!under.is_empty());
        let frames: Vec<_> = run.frames().filter(|f| f.phase == Phase::Wipe).collect();
        let moved = frames.last().unwrap().nodes_m[0][0] - frames[0].nodes_m[0][0];
        let formed = run.outcome.formed;
        (under.iter().all(|c| *c == ContactState::FloorStick), moved, formed)
    };
    let (on_floor, moved, _) = wipe(&plan(&req, 1).unwrap().scenario);
    assert!(!on_floor && moved > 0.95 * travel, "paper's pad: moved {moved} m");
    req.hand.pad.mu1 = Mu(0.9);
    req.force = true;
    let p = plan(&req, 1).unwrap();
    assert!(!p.feasible && p.stages.len() == 8);
    assert_eq!(p.scenario.fabric.mu1_pad, Mu(0.9), "the trial uses the hand's pad");
    let (on_floor, _, _) = wipe(&p.scenario);
    assert!(on_floor, "μ1 = 0.9: the pad slides over the cloth");
    let mut face_only = p.scenario.clone();
    face_only.fingers.pad_height = wipinch_mech::units::Mm(0.0);
    let (on_floor, moved, formed) = wipe(&face_only);
    assert!(on_floor && moved < 0.05 * travel && !formed, "face only: moved {moved} m");
}

/// Forced onto a 10 cm strip, the plan's nominal trial forms a wrinkle that does not stand.
#[test]
fn forced_onto_a_ten_centimetre_strip_the_wrinkle_collapses_in_the_simulator() {
    let mut req = request();
    req.available_length = Cm(10.0);
    req.force = true;
    req.params.sim_segment_length = wipinch_mech::units::Mm(2.0);
    let p = plan(&req, 1).unwrap();
    let o = wipinch_sim::run_outcome(&p.scenario, &wipinch_sim::SimParams::default()).unwrap();
    assert!(o.formed && !o.stands, "{o:?}");
}

/// A plan file whose vectors do not hold one entry per joint, or whose times do not increase,
/// is refused when read (readers index them by joint).
#[test]
fn plan_files_with_misshapen_trajectories_are_refused() {
    let p = plan(&request(), 1).unwrap();
    let refused = |bad: Plan, what: &str| {
        let e = Plan::from_json(&serde_json::to_string(&bad).unwrap()).unwrap_err().to_string();
        assert!(e.contains(what), "{e}");
    };
    let mut short = p.clone();
    short.trajectory.as_mut().unwrap().points[5].positions.pop();
    refused(short, "point 5");
    let mut back = p.clone();
    let t = back.trajectory.as_mut().unwrap();
    t.points[7].time_from_start = t.points[6].time_from_start;
    refused(back, "increase");
    let mut names = p.clone();
    names.joint_names.swap(0, 1);
    refused(names, "joint_names");
    let mut stage = p.clone();
    stage.stages[2].set_points.push(0.0);
    refused(stage, "stage 2");
}

/// Gripper j passes over the highest wrinkle the trials saw; when no trial could run (a strip
/// too short to simulate), over the geometric bound (L + pad)/2 instead of the floor.
#[test]
fn gripper_j_passes_over_the_wrinkle_even_when_no_trial_ran() {
    let mut req = request();
    req.params.sim_trials = 2;
    req.params.sim_segment_length = wipinch_mech::units::Mm(2.0);
    let p = plan(&req, 1).unwrap();
    let sim = p.verdicts.simulator.as_ref().unwrap();
    assert!((p.choices.j_pass_height.0 - (sim.max_peak_height_mm + 5.0)).abs() < 1e-9);
    req.available_length = Cm(5.0);
    let p = plan(&req, 1).unwrap();
    let sim = p.verdicts.simulator.as_ref().unwrap();
    assert_eq!(sim.failed, 2, "{sim:?}");
    assert!((p.choices.j_pass_height.0 - ((60.0 + 10.0) / 2.0 + 5.0)).abs() < 1e-9);
}
