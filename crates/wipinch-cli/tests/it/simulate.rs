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

/// A record's pads: the pose (with its control mode) and the forces on the cloth.
fn check_pads(pads: &Value) {
    let pads = pads.as_array().unwrap();
    assert_eq!(pads.len(), 2);
    for p in pads {
        assert_eq!(p["center_m"].as_array().unwrap().len(), 2);
        assert!(
            ["force", "position", "away"].contains(&p["control"]["mode"].as_str().unwrap()),
            "{p}"
        );
        assert!(p["normal_force_n"].as_f64().unwrap() >= 0.0);
        assert!(p["tangential_force_n"].is_number() && p["in_contact"].is_boolean());
    }
}

/// With a run file, `simulate` reports the run's energy budget, recomputed from its steps: a
/// hysteretic strip dissipates in its hinges what the outcome says, and the books balance.
#[test]
fn a_written_run_reports_its_energy_budget() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("h.toml");
    std::fs::write(&scenario, "[bending]\nhysteresis_over_rigidity_per_cm = 0.75\n").unwrap();
    let path = dir.path().join("run.json");
    let out = wipinch()
        .arg("simulate")
        .arg(&scenario)
        .args(FAST)
        .args(["--json", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let b = &v["energy_budget"];
    let get = |k: &str| b[k].as_f64().unwrap_or_else(|| panic!("{k} in {b}"));
    assert!(get("imbalance_j").abs() <= 1e-6 * get("scale_j"), "{b}");
    let dissipated = v["bending_dissipated_mj"].as_f64().unwrap() * 1e-3;
    assert!(dissipated > 0.0);
    assert!((get("hysteresis_dissipated_j") - dissipated).abs() <= 1e-9 * dissipated, "{b}");
    // The slider states are in the run file, one per node.
    let run: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let step = run["records"].as_array().unwrap().iter().find(|r| r["kind"] == "step").unwrap();
    assert_eq!(
        step["slip_curvatures_per_m"].as_array().unwrap().len(),
        step["nodes_m"].as_array().unwrap().len()
    );
}

#[test]
fn run_file_follows_the_contract() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.json");
    let out = wipinch().arg("simulate").args(FAST).arg("--out").arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let names: Vec<_> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["run.json"], "the temporary file is renamed, the lock removed");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["format"], "wipinch-run");
    assert_eq!(v["version"], 2);
    assert_eq!(v["pad_names"], serde_json::json!(["i", "j"]));
    assert_eq!(v["scenario"]["strip"]["length_cm"], 10.0);
    assert_eq!(v["scenario"]["fabric"]["bending_rigidity_gf_cm2_per_cm"], 0.043);
    assert!(v["outcome"]["stands"].is_boolean());
    let dt = v["params"]["frame_interval_s"].as_f64().unwrap();
    let records = v["records"].as_array().unwrap();
    let of = |kind: &str| records.iter().filter(|r| r["kind"] == kind).collect::<Vec<_>>();
    let (frames, steps) = (of("frame"), of("step"));
    assert_eq!(frames.len() + steps.len(), records.len());
    assert!(frames.len() as f64 >= 5.2 / dt, "{} frames", frames.len());
    assert_eq!(steps.len() as u64, v["outcome"]["steps"].as_u64().unwrap());
    let phases = ["press", "wipe", "release", "settle"];
    let mut last_t = -1.0;
    for f in &frames {
        let t = f["t_s"].as_f64().unwrap();
        assert!(t > last_t);
        last_t = t;
        assert!(phases.contains(&f["phase"].as_str().unwrap()));
        let nodes = f["nodes_m"].as_array().unwrap();
        assert_eq!(nodes.len(), 51, "10 cm at 2 mm: 51 nodes");
        assert_eq!(f["contacts"].as_array().unwrap().len(), nodes.len());
        for c in f["contacts"].as_array().unwrap() {
            let c = c.as_str().unwrap();
            assert!(
                ["free", "floor-stick", "floor-slip", "pad-stick", "pad-slip", "pad-face"]
                    .contains(&c)
            );
        }
        check_pads(&f["pads"]);
    }
    // Steps: the solver's own states, with per-node contact forces, in time order.
    let mut last_t = 0.0;
    for s in &steps {
        let t = s["t_s"].as_f64().unwrap();
        assert!((t - last_t - s["step_s"].as_f64().unwrap()).abs() < 1e-12, "steps add up");
        last_t = t;
        for key in ["floor_forces_n", "pad_forces_n", "face_forces_n", "contacts", "nodes_m"] {
            assert_eq!(s[key].as_array().unwrap().len(), 51, "{key}");
        }
        check_pads(&s["pads"]);
    }
    // During the wipe the moving pad presses with the finger's weight (50 g), and the nodes
    // under it carry that force between them.
    let wipe = steps.iter().find(|s| s["phase"] == "wipe").unwrap();
    let n = wipe["pads"][0]["normal_force_n"].as_f64().unwrap();
    assert!((n - 0.050 * 9.80665).abs() < 1e-9, "{n}");
    let under: f64 =
        wipe["pad_forces_n"].as_array().unwrap().iter().map(|f| f[0].as_f64().unwrap()).sum();
    assert!((under - 2.0 * n).abs() < 1e-9, "both pads press with 50 g: {under} N");
}

/// Every field of a user's fabric file reaches the run file's scenario unchanged (a fabric's
/// thickness used to be replaced by the scenario's 0.3 mm, and its KES data and source
/// dropped), and the strip is simulated as thick as the fabric says.
#[test]
fn every_field_of_a_fabric_file_reaches_the_run_file() {
    let dir = tempfile::tempdir().unwrap();
    let fabric = dir.path().join("denim.toml");
    std::fs::write(
        &fabric,
        "[[fabric]]\nname = \"denim\"\nsource = \"our KES-FB2 sheet, 2026-11\"\n\
         areal_weight_g_per_cm2 = 0.035\nbending_rigidity_gf_cm2_per_cm = 0.4\nwidth_cm = 2.5\n\
         mu2_floor = 0.6\nmu1_pad = 1.8\nthickness_mm = 0.8\nkes_friction = 0.25\n",
    )
    .unwrap();
    let path = dir.path().join("run.json");
    let out = wipinch()
        .arg("simulate")
        .args(FAST)
        .arg("--fabric-file")
        .arg(&fabric)
        .arg("--out")
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let expected = serde_json::json!({
        "name": "denim",
        "source": "our KES-FB2 sheet, 2026-11",
        "areal_weight_g_per_cm2": 0.035,
        "bending_rigidity_gf_cm2_per_cm": 0.4,
        "width_cm": 2.5,
        "mu2_floor": 0.6,
        "mu1_pad": 1.8,
        "thickness_mm": 0.8,
        "kes_friction": 0.25,
    });
    assert_eq!(v["scenario"]["fabric"], expected);
    // The strip lies at half its thickness: 0.4 mm.
    let first = v["records"].as_array().unwrap().iter().find(|r| r["kind"] == "frame").unwrap();
    let z = first["nodes_m"][0][1].as_f64().unwrap();
    assert!((z - 0.4e-3).abs() < 1e-12, "{z}");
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

/// The paper's l (`--finger-gap`, the fingertip distance after the wipe) sets the travel L − l:
/// l = 4 cm at L = 6 cm is the same trial as a 2 cm travel. Out-of-range gaps name the flag.
#[test]
fn finger_gap_is_the_papers_l() {
    let outcome = |flags: &[&str]| {
        let out = wipinch().arg("simulate").args(FAST).args(flags).arg("--json").output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let mut v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object_mut().unwrap().remove("wall_time_ms");
        v
    };
    let by_gap = outcome(&["--finger-gap", "4cm"]);
    assert_eq!(by_gap, outcome(&["--finger-travel", "2cm"]));
    assert!((by_gap["wipe_slip_left_mm"].as_f64().unwrap() - 20.0).abs() < 0.01, "{by_gap}");
    for bad in ["6cm", "0.5cm"] {
        let out = wipinch().args(["simulate", "--finger-gap", bad]).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--finger-gap") && err.contains("1.10 cm"), "{err}");
    }
    let out = wipinch()
        .args(["simulate", "--finger-gap", "4cm", "--finger-travel", "2cm"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// An input file is read only up to its documented limit: an endless one (`/dev/zero`) is bad
/// input at once, named with the limit, instead of growing without bound.
#[test]
fn an_endless_fabric_file_is_refused_at_its_size_limit() {
    let out = wipinch().args(["simulate", "--fabric-file", "/dev/zero"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--fabric-file /dev/zero") && err.contains("1 MiB"), "{err}");
}

/// An error that quotes a huge input line back stays one short line.
#[test]
fn an_error_quoting_a_huge_line_stays_short() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, format!("[strip]\nlength_cm = \"{}\"\n", "9".repeat(100_000))).unwrap();
    let out = wipinch().arg("simulate").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.chars().count() < 1100 && err.contains("more characters"), "{} chars", err.len());
}

/// An output that is one of the inputs is refused before anything runs (`simulate X.toml --out
/// X.toml` used to overwrite its own scenario).
#[test]
fn an_output_over_an_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, "[strip]\nlength_cm = 10.0\n").unwrap();
    let out = wipinch().arg("simulate").arg(&path).arg("--out").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--out") && err.contains("also an input"), "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "[strip]\nlength_cm = 10.0\n");
}

/// A run whose work bound (nodes × the fewest steps it can take) is beyond the documented limit
/// is refused before it starts, naming the fields that set it, instead of running for minutes.
#[test]
fn a_run_beyond_the_work_bound_is_refused_up_front() {
    let out = wipinch()
        .args(["simulate", "--strip-length", "100cm", "--segment-length", "0.05mm"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("segment_length_mm") && err.contains("node-steps"), "{err}");
}

/// `--check-convergence` adds the check to the JSON outcome: the trial as given, then half the
/// segments and half the steps, each with its resolution and verdict; the ideal model's default
/// trial's verdict holds.
#[test]
fn the_convergence_check_reports_three_runs() {
    let out = wipinch()
        .arg("simulate")
        .args(FAST)
        .args(["--model", "ideal", "--json", "--check-convergence"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let check = &v["convergence"];
    assert_eq!(check["converged"], true, "{check}");
    let runs = check["runs"].as_array().unwrap();
    let kinds: Vec<&str> = runs.iter().map(|r| r["refinement"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["as-given", "half-segments", "half-steps"]);
    let segments: Vec<f64> =
        runs.iter().map(|r| r["segment_length_mm"].as_f64().unwrap()).collect();
    assert_eq!(segments, [2.0, 1.0, 2.0]);
    let steps: Vec<f64> = runs.iter().map(|r| r["max_step_s"].as_f64().unwrap()).collect();
    assert_eq!(steps, [0.1, 0.1, 0.05]);
    assert_eq!(runs[0]["verdict"]["stands"], v["stands"]);
    assert!(runs.iter().all(|r| r["verdict"]["stands"] == true && r["error"].is_null()));
}

/// A refined run that cannot run leaves the check incomplete, with the simulator's message: a
/// 590 s settle at 1 mm is within the work bound, the same at half the segments or half the
/// steps is not.
#[test]
fn a_refined_run_that_fails_leaves_the_check_incomplete() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("long.toml");
    std::fs::write(&scenario, "model = \"ideal\"\n[motion]\nsettle_s = 590.0\n").unwrap();
    let out = wipinch().arg("simulate").arg(&scenario).arg("--check-convergence").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("convergence check: incomplete: a refined run failed"), "{text}");
    assert_eq!(text.matches("failed: scenario field").count(), 2, "{text}");
    assert!(text.contains("at most 2e6 node-steps"), "{text}");
}

/// Issue 36: one model everywhere, chosen by name. The commands default to the calibrated
/// hysteretic model and name it with its values; `--model` and a scenario's `model = "…"` choose
/// another; a file and a flag that disagree, or an unknown name, are refused by name.
#[test]
fn issue_36_every_command_runs_the_named_model_and_says_which() {
    let json = |args: &[&str]| crate::json(args);
    let hysteretic =
        json(&["simulate", "--strip-length", "10cm", "--segment-length", "2mm", "--json"]);
    assert_eq!(hysteretic["model"], "hysteretic");
    assert!(hysteretic["bending_dissipated_mj"].as_f64().unwrap() > 0.0, "{hysteretic}");
    let ideal = json(&["simulate", "--model", "ideal", "--strip-length", "10cm", "--json"]);
    assert_eq!(ideal["model"], "ideal");
    assert!(ideal.get("bending_dissipated_mj").is_none_or(|v| v.is_null() || v == 0.0));
    let out = wipinch()
        .args(["simulate", "--strip-length", "10cm", "--segment-length", "2mm"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let header = text.lines().nth(1).unwrap();
    assert!(
        header.starts_with("model hysteretic: μk/μs = 0.90") && header.contains("0.1 mm"),
        "{text}"
    );

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("k.toml");
    std::fs::write(
        &file,
        "model = \"kinetic\"\n[strip]\nlength_cm = 10.0\nsegment_length_mm = 2.0\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    assert_eq!(json(&["simulate", f, "--json"])["model"], "kinetic");
    let e = crate::bad_input(&["simulate", f, "--model", "ideal"]);
    assert!(e.contains("--model ideal") && e.contains("model = \"kinetic\""), "{e}");
    let e = crate::bad_input(&["simulate", "--model", "silk"]);
    assert!(e.contains("silk") && e.contains("hysteretic, kinetic, ideal"), "{e}");

    let sweep = json(&[
        "sweep",
        "--model",
        "ideal",
        "--strip-length",
        "10cm",
        "--trials",
        "1",
        "--segment-length",
        "4mm",
        "--json",
    ]);
    assert_eq!(sweep["model"], "ideal");
    // The kinetic model's elastic arch rolls away ahead of the blade in (f), so the plan is
    // refused (exit 1), its file still written with the model named.
    let args = ["plan", "--model", "kinetic", "--trials", "1", "--json"];
    let out = wipinch().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let plan: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(plan["verdicts"]["simulator"]["model"], "kinetic");
    assert_eq!(plan["request"]["params"]["sim_model"], "kinetic");
}

/// `--mcap` writes the run as an MCAP log (read back message by message in wipinch-viz's
/// tests): framed by the format's magic, with the run's channels, beside `--view`.
#[test]
fn simulate_mcap_writes_the_run_as_an_mcap_log() {
    let dir = tempfile::tempdir().unwrap();
    let (mcap, view) = (dir.path().join("run.mcap"), dir.path().join("report.html"));
    let out = crate::wipinch()
        .args(["simulate", "--segment-length", "4mm", "--mcap"])
        .arg(&mcap)
        .arg("--view")
        .arg(&view)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && stdout.contains("MCAP log written to"), "{stdout}");
    let bytes = std::fs::read(&mcap).unwrap();
    let magic = b"\x89MCAP0\r\n";
    assert!(bytes.starts_with(magic) && bytes.ends_with(magic));
    for topic in ["/wipinch/strip", "/wipinch/pads", "/wipinch/scene", "/wipinch/verdict"] {
        assert!(bytes.windows(topic.len()).any(|w| w == topic.as_bytes()), "{topic}");
    }
    assert!(view.exists());
    // The same path for two outputs is refused before anything runs.
    let e = crate::bad_input(&["simulate", "--mcap", "x.mcap", "--view", "x.mcap"]);
    assert!(e.contains("--mcap") || e.contains("x.mcap"), "{e}");
}
