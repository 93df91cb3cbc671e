//! `wipinch simulate`: outcome JSON, the run-file contract, and bad input.

use crate::wipinch;
use serde_json::Value;

/// A short strip at 2 mm segments: every phase runs, fast enough for a test.
const FAST: [&str; 4] = ["--strip-length", "10cm", "--segment-length", "2mm"];

#[test]
fn json_outcome_has_the_contract_keys() {
    let out = wipinch().arg("simulate").args(FAST).arg("--json").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "formed",
        "stands",
        "peak_height_before_mm",
        "peak_height_after_mm",
        "slip_left_mm",
        "slip_right_mm",
        "min_gap_m",
        "sim_time_s",
        "steps",
        "wall_time_ms",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert!(v["min_gap_m"].as_f64().unwrap() >= -1e-9);
    assert!((v["sim_time_s"].as_f64().unwrap() - 5.2).abs() < 1e-9);
}

#[test]
fn run_file_follows_the_contract() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.json");
    let out = wipinch().arg("simulate").args(FAST).arg("--out").arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["format"], "wipinch-run");
    assert_eq!(v["version"], 1);
    assert_eq!(v["pad_names"], serde_json::json!(["i", "j"]));
    assert_eq!(v["scenario"]["strip"]["length_cm"], 10.0);
    assert!(v["scenario"]["fabric"]["bending_rigidity_gf_cm2_per_cm"].is_number());
    assert!(v["outcome"]["stands"].is_boolean());
    let dt = v["frame_interval_s"].as_f64().unwrap();
    let frames = v["frames"].as_array().unwrap();
    assert!(frames.len() as f64 >= 5.2 / dt, "{} frames", frames.len());
    let phases = ["press", "wipe", "release", "settle"];
    let mut last_t = -1.0;
    for f in frames {
        let t = f["t_s"].as_f64().unwrap();
        assert!(t > last_t);
        last_t = t;
        assert!(phases.contains(&f["phase"].as_str().unwrap()));
        let nodes = f["nodes_m"].as_array().unwrap();
        assert_eq!(nodes.len(), 51, "10 cm at 2 mm: 51 nodes");
        assert_eq!(f["contacts"].as_array().unwrap().len(), nodes.len());
        for c in f["contacts"].as_array().unwrap() {
            let c = c.as_str().unwrap();
            assert!(["free", "floor-stick", "floor-slip", "pad-stick", "pad-slip"].contains(&c));
        }
        let pads = f["pads"].as_array().unwrap();
        assert_eq!(pads.len(), 2);
        for p in pads {
            assert_eq!(p["center_m"].as_array().unwrap().len(), 2);
            assert!(p["normal_force_n"].as_f64().unwrap() >= 0.0);
            assert!(p["tangential_force_n"].is_number() && p["in_contact"].is_boolean());
        }
    }
    // During the wipe the moving pad presses with the finger's weight (50 g).
    let wipe = frames.iter().find(|f| f["phase"] == "wipe").unwrap();
    let n = wipe["pads"][0]["normal_force_n"].as_f64().unwrap();
    assert!((n - 0.050 * 9.80665).abs() < 1e-9, "{n}");
}

#[test]
fn bad_input_names_the_field_and_exits_2() {
    let out = wipinch().args(["simulate", "--finger-travel", "5.5cm"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("fingers.travel_cm") && err.contains("5.5"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, "[strip]\nlength_cm = 20.0\nwidth_cm = 3.0\n").unwrap();
    let out = wipinch().arg("simulate").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("width_cm"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// `--mu2` reaches the simulator, and a collapse is reported with its phase: on a low-friction
/// floor (μ2 = 0.6, below the 0.70 any arch on a 10 cm strip needs, see wipinch-sim `arch.rs`) the
/// released wrinkle falls during the release.
#[test]
fn low_floor_friction_collapses_during_release() {
    let out =
        wipinch().arg("simulate").args(FAST).args(["--mu2", "0.6", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!((v["formed"].as_bool(), v["stands"].as_bool()), (Some(true), Some(false)), "{v}");
    assert_eq!(v["collapse_phase"], "release", "{v}");
    let t = v["collapse_time_s"].as_f64().unwrap();
    assert!(t > 3.2 && t < 4.2, "collapse at {t} s, release runs 3.2–4.2 s");
}
