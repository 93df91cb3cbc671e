//! `wipinch classify` end to end: the shipped examples, both output forms, and bad input.

use std::process::{Command, Output};

fn wipinch(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wipinch")).args(args).output().expect("runs")
}

fn example(name: &str) -> String {
    format!("{}/../wipinch-mech/examples-data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn json_output_has_the_designed_segments() {
    // The examples are a press (0-0.5 s), a 30 mm wipe by finger 0 (0.5-2.0 s) and a hold.
    for file in ["wipe.csv", "wipe.json"] {
        let o = wipinch(&["classify", &example(file), "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let segs = v["segments"].as_array().unwrap();
        let motions: Vec<&str> = segs.iter().map(|s| s["motion"].as_str().unwrap()).collect();
        assert_eq!(motions, ["static", "wiping-deformation", "static"], "{file}");
        let t = |i: usize, k: &str| segs[i][k].as_f64().unwrap();
        assert!((t(1, "t_start_s") - 0.5).abs() <= 0.02 && (t(1, "t_end_s") - 2.0).abs() <= 0.02);
        assert_eq!(t(0, "t_start_s"), 0.0);
        assert_eq!(t(2, "t_end_s"), 2.5);
        let net = segs[1]["evidence"]["floor_displacement_mm"].as_f64().unwrap();
        assert!((net - 30.0).abs() < 0.3, "{net}");
        assert_eq!(v["tolerance_mm"].as_f64(), Some(0.5));
        assert_eq!(v["fingers"].as_array().unwrap().len(), 2);
    }
}

#[test]
fn table_lists_the_segments_and_a_coarser_tolerance_changes_them() {
    let o = wipinch(&["classify", &example("wipe.csv")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("tolerance δ = 0.50 mm"), "{text}");
    assert_eq!(text.matches("wiping-deformation").count(), 1, "{text}");
    // δ = 5 mm over D = 0.2 s needs 25 mm/s: the 20 mm/s wipe no longer counts as motion.
    let o = wipinch(&["classify", &example("wipe.csv"), "--tolerance", "5mm", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["segments"].as_array().unwrap().len(), 1);
    assert_eq!(v["segments"][0]["motion"], "static");
    // ... but its 30 mm net travel is flagged, and a longer window D classifies it.
    assert_eq!(v["segments"][0]["creep"], serde_json::json!(["floor_displacement"]));
    let args =
        ["classify", &example("wipe.csv"), "--tolerance=5mm", "--min-duration=0.4s", "--json"];
    let v: serde_json::Value = serde_json::from_slice(&wipinch(&args).stdout).unwrap();
    assert_eq!(v["segments"][1]["motion"], "wiping-deformation", "{v}");
    assert_eq!(v["segments"][1]["creep"], serde_json::json!([]));
}

#[test]
fn bad_input_exits_2_with_a_message_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let head =
        "t_s,tip0_x_mm,tip0_y_mm,obj0_x_mm,obj0_y_mm,tip1_x_mm,tip1_y_mm,obj1_x_mm,obj1_y_mm\n";
    let cases = [
        (
            write("nan.csv", &format!("{head}0,0,0,0,0,6,0,6,0\n0.1,0,nan,0,0,6,0,6,0\n")),
            "line 3, column `tip0_y_mm`",
        ),
        (
            write("time.csv", &format!("{head}0.2,0,0,0,0,6,0,6,0\n0.1,0,0,0,0,6,0,6,0\n")),
            "column `t_s`",
        ),
        (write("cols.csv", "t_s,tip0_x_mm,tip0_y_mm\n0,0,0\n"), "`obj0_x_mm`"),
        (
            write("one.csv", "t_s,tip0_x_mm,tip0_y_mm,obj0_x_mm,obj0_y_mm\n0,0,0,0,0\n1,0,0,0,0\n"),
            "at least two",
        ),
        (write("fmt.json", r#"{"format":"wipinch-movie"}"#), "\"format\""),
        ("/nonexistent/rec.csv".to_string(), "cannot read"),
    ];
    for (path, needle) in &cases {
        let o = wipinch(&["classify", path]);
        assert_eq!(o.status.code(), Some(2), "{path}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(needle), "{path}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    }
    for flag in ["--tolerance=0mm", "--tolerance=0.5", "--min-duration=-1s", "--min-duration=2cm"] {
        let o = wipinch(&["classify", &example("wipe.csv"), flag]);
        assert_eq!(o.status.code(), Some(2), "{flag}: {}", stderr(&o));
        let name = flag.split('=').next().unwrap();
        assert!(stderr(&o).contains(name), "{}", stderr(&o));
    }
}

/// Issue 4: the simulator's default scenario, classified from its `--out` run file, is `static`
/// while pressing and `wiping-deformation` while wiping. The default press phase lasts 0.2 s, as
/// long as the default minimum duration, so the test uses D = 0.1 s (5 frames at 0.02 s) to keep
/// it from being merged as a blip. One frame of slack at each phase boundary: a sample belongs to
/// the motion that brought it there.
#[test]
fn default_simulation_press_is_static_and_wipe_is_wiping_deformation() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run.json");
    let sim = crate::wipinch().arg("simulate").arg("--out").arg(&run).output().unwrap();
    assert!(sim.status.success(), "{}", String::from_utf8_lossy(&sim.stderr));
    let out = crate::wipinch()
        .arg("classify")
        .arg(&run)
        .args(["--min-duration", "0.1s", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let frames: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&run).unwrap()).unwrap();
    let phases: Vec<&str> = frames["records"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["kind"] == "frame")
        .map(|f| f["phase"].as_str().unwrap())
        .collect();
    let mut label = vec![""; phases.len()];
    for s in v["segments"].as_array().unwrap() {
        let (a, b) = (s["first_sample"].as_u64().unwrap(), s["end_sample"].as_u64().unwrap());
        for l in &mut label[a as usize..b as usize] {
            *l = s["motion"].as_str().unwrap();
        }
    }
    for (phase, expected) in [("press", "static"), ("wipe", "wiping-deformation")] {
        let idx: Vec<usize> = (0..phases.len()).filter(|&k| phases[k] == phase).collect();
        assert!(idx.len() >= 5, "{phase}: {} frames", idx.len());
        for &k in &idx[1..idx.len() - 1] {
            assert_eq!(label[k], expected, "frame {k} ({phase})");
        }
    }
}
