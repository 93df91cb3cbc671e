//! `wipinch plan`, `wipinch urdf` and `simulate --plan`: the files they write and how they
//! read each other.

use crate::{json, wipinch};

/// A plan without simulated trials (fast), and one with a few at 2 mm.
const NO_TRIALS: [&str; 2] = ["--trials", "0"];

#[test]
fn the_default_plan_is_feasible_and_its_files_agree() {
    let dir = tempfile::tempdir().unwrap();
    let (plan_path, csv_path) = (dir.path().join("plan.json"), dir.path().join("plan.csv"));
    let out = wipinch()
        .args(["plan", "--trials", "3", "--segment-length", "2mm", "--out"])
        .arg(&plan_path)
        .arg("--csv")
        .arg(&csv_path)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        stdout.contains("planned on: the simulator") && stdout.contains("(h) done"),
        "{stdout}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan_path).unwrap()).unwrap();
    assert_eq!(plan["format"], "wipinch-plan");
    assert_eq!(plan["feasible"], true);
    assert_eq!(plan["stages"].as_array().unwrap().len(), 8);
    assert_eq!(plan["verdicts"]["simulator"]["trials"], 3);
    let points = plan["trajectory"]["points"].as_array().unwrap();
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let last = csv.lines().last().unwrap();
    let end = plan["stages"][7]["end_s"].as_f64().unwrap();
    assert!((last.split(',').next().unwrap().parse::<f64>().unwrap() - end).abs() < 1e-6);
    let final_q: Vec<f64> = last.split(',').skip(2).take(9).map(|v| v.parse().unwrap()).collect();
    let json_q: Vec<f64> = points.last().unwrap()["positions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(final_q.iter().zip(&json_q).all(|(a, b)| (a - b).abs() < 1e-8));
    // The simulator runs the plan's trial: its fabric, L and l; and logs it for Foxglove.
    let outcome = json(&["simulate", "--plan", plan_path.to_str().unwrap(), "--json"]);
    assert_eq!(outcome["formed"], true, "{outcome}");
    let mcap = dir.path().join("trial.mcap");
    wipinch()
        .args(["simulate", "--plan", plan_path.to_str().unwrap(), "--mcap"])
        .arg(&mcap)
        .assert()
        .success();
    assert!(std::fs::read(&mcap).unwrap().starts_with(b"\x89MCAP0\r\n"));
}

#[test]
fn a_ten_centimetre_strip_has_no_plan_and_says_why() {
    let out = wipinch()
        .args(["plan", "--available-length", "10cm", "--trials", "2", "--segment-length", "2mm"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("fix: a longer strip"), "{stdout}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no plan") && stderr.contains("simulator"), "{stderr}");
    // The report is written all the same: it shows why.
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("no-plan.html");
    let out = wipinch()
        .args(["plan", "--available-length", "10cm", "--trials", "0", "--view"])
        .arg(&page)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains(r#""kind":"plan""#) && html.contains(r#""feasible":false"#));
    // --json still prints the plan, with its failed checks.
    let out = wipinch()
        .args(["plan", "--available-length", "10cm", "--json"])
        .args(NO_TRIALS)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["feasible"], false);
    assert!(v["trajectory"].is_null());
}

#[test]
fn a_detection_in_the_robot_frame_gives_the_pose() {
    let dir = tempfile::tempdir().unwrap();
    let det = dir.path().join("det.json");
    std::fs::write(
        &det,
        r#"{"frame": "world", "candidates": [{"point_m": [0.2, 0.1, 0.0], "yaw_rad": 0.3, "available_length_m": 0.25}]}"#,
    )
    .unwrap();
    let v = json(&["plan", "--from-detect", det.to_str().unwrap(), "--json", "--trials", "0"]);
    assert_eq!(v["request"]["pose"]["edge_m"], serde_json::json!([0.2, 0.1, 0.0]));
    assert_eq!(v["request"]["available_length_cm"], 25.0);
    assert_eq!(v["feasible"], true);
}

#[test]
fn from_state_starts_at_the_robot_and_hand_control_effort_adds_the_grips_forces() {
    let dir = tempfile::tempdir().unwrap();
    let state = dir.path().join("state.json");
    let names = [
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
    let q = [0.3, -0.8, 0.05, 1.0, -0.02, 0.0, 0.02, 0.0, 0.0];
    let body = serde_json::json!({"name": names, "position": q, "velocity": vec![0.0; 9]});
    std::fs::write(&state, body.to_string()).unwrap();
    let s = state.to_str().unwrap();
    let v =
        json(&["plan", "--trials", "0", "--from-state", s, "--hand-control", "effort", "--json"]);
    let first = &v["trajectory"]["points"][0];
    assert_eq!(first["positions"], serde_json::json!(q));
    assert_eq!(first["effort"].as_array().unwrap().len(), 9);
    assert_eq!(v["request"]["params"]["hand_control"], "effort");
    // Without the flag, no effort anywhere in the trajectory.
    let v = json(&["plan", "--trials", "0", "--from-state", s, "--json"]);
    assert!(
        v["trajectory"]["points"].as_array().unwrap().iter().all(|p| p.get("effort").is_none())
    );
    // A state that leaves a joint out is refused by name, with exit 2.
    let body = serde_json::json!({"name": &names[..7], "position": &q[..7]});
    std::fs::write(&state, body.to_string()).unwrap();
    let out = wipinch().args(["plan", "--trials", "0", "--from-state", s]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("hand_j_vertical_joint"), "{stderr}");
}

#[test]
fn the_urdf_names_the_trajectorys_joints() {
    let out = wipinch().arg("urdf").output().unwrap();
    assert!(out.status.success());
    let urdf = String::from_utf8(out.stdout).unwrap();
    let plan = json(&["plan", "--json", "--trials", "0"]);
    for name in plan["joint_names"].as_array().unwrap() {
        assert!(urdf.contains(&format!("<joint name={name}")), "{name}");
    }
    let dir = tempfile::tempdir().unwrap();
    let hand = dir.path().join("hand.toml");
    std::fs::write(&hand, "name = \"lab-hand\"\n[arm]\nlink1_mm = 300\n").unwrap();
    let path = dir.path().join("robot.urdf");
    let yaml = dir.path().join("controllers.yaml");
    wipinch()
        .args(["urdf", "--hand"])
        .arg(&hand)
        .arg("-o")
        .arg(&path)
        .arg("--controllers")
        .arg(&yaml)
        .assert()
        .success();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(r#"<robot name="lab-hand">"#) && text.contains(r#"xyz="0.3 0 0""#));
    assert!(text.contains(r#"<ros2_control name="lab-hand_system" type="system">"#));
    let yaml = std::fs::read_to_string(&yaml).unwrap();
    for name in plan["joint_names"].as_array().unwrap() {
        assert!(yaml.contains(&format!("      - {}\n", name.as_str().unwrap())), "{name}");
    }
}

#[test]
fn the_tunables_file_sets_the_speeds_and_a_speed_past_a_drive_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let slow = dir.path().join("slow.toml");
    std::fs::write(&slow, "wipe_speed_mm_s = 5.0\nopen_distance_mm = 0.0\n").unwrap();
    let v = json(&["plan", "--params", slow.to_str().unwrap(), "--json", "--trials", "0"]);
    assert_eq!(v["request"]["params"]["wipe_speed_mm_s"], 5.0);
    // 30 mm at 5 mm/s: the wipe takes 6 s and a little to accelerate.
    let wipe = &v["stages"][2];
    let took = wipe["end_s"].as_f64().unwrap() - wipe["start_s"].as_f64().unwrap();
    assert!((6.0..6.1).contains(&took), "{took}");
    let fast = dir.path().join("fast.toml");
    std::fs::write(&fast, "wipe_speed_mm_s = 80.0\n").unwrap();
    let out = wipinch().args(["plan", "--trials", "0", "--params"]).arg(&fast).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("drive-speeds fails") && stdout.contains("at most 50 mm/s"),
        "{stdout}"
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "wipe_speed = 5.0\n").unwrap();
    let out = wipinch().args(["plan", "--trials", "0", "--params"]).arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--params") && stderr.contains("wipe_speed"), "{stderr}");
}

/// `wipinch demo`: every file of the pipeline written and read back by its own reader, the plan
/// made for the detection's candidate it names, and one report holding the three views.
#[test]
fn the_demo_runs_the_pipeline_from_a_scene_to_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let o = wipinch().args(["demo", "--trials", "2", "--out-dir"]).arg(&out).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.lines().last().unwrap().starts_with("go: pinch at"), "{stdout}");
    let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
    let detection: serde_json::Value = serde_json::from_str(&read("detect.json")).unwrap();
    assert_eq!(detection["frame"], "world");
    let plan = wipinch_plan::Plan::from_json(&read("plan.json")).unwrap();
    assert!(plan.feasible && plan.trajectory.is_some());
    let rank: usize = stdout
        .split("plan: candidate ")
        .nth(1)
        .and_then(|s| s.split(',').next())
        .and_then(|s| s.parse().ok())
        .expect("the plan names its candidate");
    let c = &detection["candidates"][rank - 1];
    let point: Vec<f64> = serde_json::from_value(c["point_m"].clone()).unwrap();
    assert_eq!(plan.request.pose.edge_m.to_vec(), point);
    assert_eq!(plan.verdicts.simulator.as_ref().map(|s| s.trials), Some(2));
    let run = wipinch_sim::RunFile::from_json(&read("run.json")).unwrap();
    assert_eq!(run.scenario, plan.scenario);
    assert_eq!(run.outcome.stands, stdout.contains("the wrinkle stands"));
    let report = read("report.html");
    for tab in ["detection", "plan", "run"] {
        assert!(report.contains(&format!("\"kind\":\"{tab}\"")), "no {tab} view");
    }
    // A file where the folder should be is refused before any work.
    let file = dir.path().join("f");
    std::fs::write(&file, "x").unwrap();
    let e = crate::bad_input(&["demo", "--out-dir", file.to_str().unwrap()]);
    assert!(e.contains("--out-dir") && e.contains("is a file"), "{e}");
}

#[test]
fn a_near_foot_longer_than_the_blade_reaches_is_refused_with_exit_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let hand = dir.path().join("hand.toml");
    std::fs::write(&hand, "[jaw]\nlength_mm = 70\nextension = { upper_mm = 60 }\n").unwrap();
    let out = wipinch().args(["plan", "--trials", "0", "--hand"]).arg(&hand).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("blade-reach") && stderr.contains("longer than"), "{stderr}");
    assert!(stderr.contains("mm stroke"), "the fix is named: {stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("binds: reach by -"), "{stdout}");
}
