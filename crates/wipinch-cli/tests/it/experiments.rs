//! `wipinch experiments`: the benchmark's JSON contract, recomputed from its own cells.

use crate::{bad_input, json};

#[test]
fn experiments_json_holds_tables_2_and_3b_beside_the_measurements() {
    let ideal = json(&[
        "experiments",
        "--model",
        "ideal",
        "--trials",
        "1",
        "--segment-length",
        "5mm",
        "--json",
    ]);
    assert_eq!(ideal["model"], "ideal");
    for key in ["mu_kinetic_over_static", "cv_mu2"] {
        let p = &ideal["parameters"][key];
        assert_eq!(p["fitted"], false, "{key}: nothing is fitted in the ideal model");
        assert!(p["source"].as_str().is_some_and(|s| !s.is_empty()));
    }
    // The default model fits two global parameters, each inside its literature range; the
    // kinetic model one.
    let fitted_of = |v: &serde_json::Value| -> Vec<String> {
        let params = v["parameters"].as_object().unwrap();
        let fitted: Vec<_> = params.iter().filter(|(_, p)| p["fitted"] == true).collect();
        for (name, p) in &fitted {
            let range = &p["literature_range"];
            let [lo, hi] = [range[0].as_f64().unwrap(), range[1].as_f64().unwrap()];
            assert!((lo..=hi).contains(&p["value"].as_f64().unwrap()), "{name}: {p}");
        }
        fitted.into_iter().map(|(n, _)| n.clone()).collect()
    };
    let kinetic = json(&[
        "experiments",
        "--model",
        "kinetic",
        "--trials",
        "1",
        "--segment-length",
        "5mm",
        "--json",
    ]);
    assert_eq!(fitted_of(&kinetic), ["mu_kinetic_over_static"]);
    let v = json(&["experiments", "--trials", "1", "--segment-length", "5mm", "--json"]);
    assert_eq!(v["model"], "hysteretic");
    assert_eq!(
        fitted_of(&v),
        ["bending_hysteresis_over_rigidity_per_cm", "mu_kinetic_over_static"]
    );
    let tables = v["tables"].as_array().unwrap();
    let table2: Vec<_> = tables.iter().filter(|t| t["experiment"] == "Table 2").collect();
    let held: Vec<_> = tables.iter().filter(|t| t["experiment"] == "Table 3").collect();
    assert_eq!(table2.len(), 3);
    let fabrics: Vec<&str> = held.iter().map(|t| t["fabric"].as_str().unwrap()).collect();
    assert_eq!(fabrics, ["cotton-a", "cotton-b", "polyester"]);
    // Table 2's nine cells are all measured; the held-back ones are not published here.
    let (mut errors, mut eq15_errors) = (Vec::new(), Vec::new());
    for t in &table2 {
        for c in t["cells"].as_array().unwrap() {
            let m = c["measured_pct"].as_f64().expect("Table 2 is measured");
            errors.push((c["predicted_pct"].as_f64().unwrap() - m).abs());
            let eq15 = if c["eq15"].as_bool().unwrap() { 100.0 } else { 0.0 };
            eq15_errors.push((eq15 - m).abs());
        }
        assert!(t["measured_threshold_bracket_cm"].is_array());
    }
    assert_eq!(errors.len(), 9);
    let mae = errors.iter().sum::<f64>() / 9.0;
    assert!((mae - v["table2_mae_pts"].as_f64().unwrap()).abs() < 1e-9);
    // Eq. 15 (L_e = 14.8 cm) misses three cells: 15 cm at l = 3 (80 %), 4 and 5 cm (0 %).
    let eq15_mae = eq15_errors.iter().sum::<f64>() / 9.0;
    assert!((eq15_mae - v["eq15_table2_mae_pts"].as_f64().unwrap()).abs() < 1e-9);
    assert!((eq15_mae - 220.0 / 9.0).abs() < 1e-9, "{eq15_mae}");
    // Table 3b's 21 cells are measured too (the paper's, written here as the test's
    // reference), and the errors over them and over all 30 are those of these cells.
    let table3b = [
        ("cotton-a", vec![0.0, 100.0, 100.0, 100.0, 100.0, 100.0]),
        ("cotton-b", vec![0.0, 20.0, 100.0, 100.0, 100.0, 100.0]),
        ("polyester", vec![0.0, 30.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]),
    ];
    let mut held_errors = Vec::new();
    for (t, (fabric, measured)) in held.iter().zip(&table3b) {
        assert_eq!((t["l_cm"].as_f64(), t["fabric"].as_str()), (Some(4.0), Some(*fabric)));
        let cells = t["cells"].as_array().unwrap();
        assert_eq!(cells.len(), measured.len());
        for (c, m) in cells.iter().zip(measured) {
            assert_eq!(c["measured_pct"].as_f64(), Some(*m), "{fabric} {c}");
            held_errors.push((c["predicted_pct"].as_f64().unwrap() - m).abs());
            // Eq. 15's verdict is the strip length against its own L_e.
            let stands = c["strip_length_cm"].as_f64().unwrap()
                >= t["eq15_strip_length_cm"].as_f64().unwrap();
            assert_eq!(c["eq15"].as_bool(), Some(stands));
        }
    }
    let mean = |e: &[f64]| e.iter().sum::<f64>() / e.len() as f64;
    assert_eq!(held_errors.len(), 21);
    assert!((mean(&held_errors) - v["table3b_mae_pts"].as_f64().unwrap()).abs() < 1e-9);
    let all: Vec<f64> = errors.iter().chain(&held_errors).copied().collect();
    assert!((mean(&all) - v["mae_pts"].as_f64().unwrap()).abs() < 1e-9);
}

/// The parameters `experiments` reports for one trial a cell at 5 mm with the `extra` flags.
fn parameters(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["experiments", "--trials", "1", "--segment-length", "5mm", "--json"];
    args.extend_from_slice(extra);
    json(&args)["parameters"].clone()
}

/// The Stribeck velocity is a parameter of the model that is not fitted, with its literature
/// range; another one and an opening distance are the user's choices, not fitted either.
#[test]
fn a_stribeck_velocity_is_reported_as_chosen_not_fitted() {
    let default = parameters(&[]);
    let p = &default["stribeck_velocity_mm_s"];
    assert_eq!((p["value"].as_f64(), p["fitted"].as_bool()), (Some(1.0), Some(false)));
    let range = p["literature_range"].as_array().unwrap();
    assert!(range[0].as_f64().unwrap() <= 1.0 && 1.0 <= range[1].as_f64().unwrap());
    let p = &parameters(&["--stribeck-velocity", "2mm/s"])["stribeck_velocity_mm_s"];
    assert_eq!(p["value"], 2.0);
    assert_eq!(p["fitted"], false);
    let p = &parameters(&["--model", "ideal", "--open-distance", "1mm"])["open_distance_mm"];
    assert_eq!(p["value"], 1.0);
    assert_eq!(p["fitted"], false);
    // Hysteresis given by hand is the user's choice in any model.
    let p = &parameters(&["--hysteresis", "1/cm"])["bending_hysteresis_over_rigidity_per_cm"];
    assert_eq!(p["value"], 1.0);
    assert_eq!(p["fitted"], false);
    // κ_y is never fitted: its default sits inside the bound KES-FB2 implies, and the user's
    // own value is reported as chosen.
    let p = &default["bending_yield_curvature_per_cm"];
    assert_eq!((p["value"].as_f64(), p["fitted"].as_bool()), (Some(0.2), Some(false)));
    assert_eq!(p["literature_range"], serde_json::json!([0.0, 0.5]));
    let p = &parameters(&["--yield-curvature", "0.1/cm"])["bending_yield_curvature_per_cm"];
    assert_eq!(p["value"], 0.1);
    assert!(p["source"].as_str().unwrap().contains("--yield-curvature"));
}

/// The stand criterion is reported with the model's parameters: the hysteretic model's feet
/// hold (0.1 mm of end slip), the elastic models keep the scenario's 2 mm, and a user's value is
/// reported as chosen.
#[test]
fn the_stand_criterion_is_the_models_or_the_users() {
    let slip = |extra: &[&str]| parameters(extra)["max_end_slip_mm"].clone();
    assert_eq!(slip(&[])["value"], 0.1);
    assert!(slip(&[])["source"].as_str().unwrap().contains("feet hold"));
    assert_eq!(slip(&["--model", "kinetic"])["value"], 2.0);
    let chosen = slip(&["--max-end-slip", "2mm"]);
    assert_eq!((chosen["value"].as_f64(), chosen["fitted"].as_bool()), (Some(2.0), Some(false)));
    assert!(chosen["source"].as_str().unwrap().contains("--max-end-slip"));
}

#[test]
fn experiments_refuse_bad_flags_by_name() {
    assert!(bad_input(&["experiments", "--trials", "0"]).contains("--trials"));
    assert!(bad_input(&["experiments", "--model", "magic"]).contains("--model"));
    assert!(bad_input(&["experiments", "--segment-length", "0.01mm"]).contains("--segment-length"));
    assert!(
        bad_input(&["experiments", "--kinetic-over-static", "1.5"])
            .contains("--kinetic-over-static")
    );
    let e = bad_input(&["experiments", "--model", "ideal", "--kinetic-over-static", "0.8"]);
    assert!(e.contains("--kinetic-over-static") && e.contains("ideal"), "{e}");
    let e = bad_input(&["experiments", "--model", "ideal", "--calibrate"]);
    assert!(e.contains("--calibrate") && e.contains("ideal"), "{e}");
    for bad in ["0/cm", "11/cm", "1", "-1/cm", "nan/cm"] {
        let e = bad_input(&["experiments", "--hysteresis", bad]);
        assert!(e.contains("--hysteresis"), "{bad}: {e}");
        let e = bad_input(&["experiments", "--yield-curvature", bad]);
        assert!(e.contains("--yield-curvature"), "{bad}: {e}");
    }
    for bad in ["-1mm", "1", "nan mm"] {
        let e = bad_input(&["experiments", "--max-end-slip", bad]);
        assert!(e.contains("--max-end-slip"), "{bad}: {e}");
    }
    let e = bad_input(&["experiments", "--model", "kinetic", "--yield-curvature", "0.3/cm"]);
    assert!(e.contains("--yield-curvature") && e.contains("hysteresis"), "{e}");
    let e = bad_input(&["experiments", "--exhaustive"]);
    assert!(e.contains("--exhaustive") && e.contains("--cross-validate"), "{e}");
}

/// Issue 36, part 5: `--cross-validate` searches the grid coarse to fine, each point once for
/// every fold; `--exhaustive` evaluates the whole grid and replays the search on it, which
/// finds what the search itself found. (The kinetic model's 11-point grid, one trial a cell at
/// 5 mm, to stay quick.)
#[test]
fn issue_36_cross_validation_searches_the_grid_and_checks_itself_exhaustively() {
    let cv = |extra: &[&str]| {
        let mut args = vec![
            "experiments",
            "--model",
            "kinetic",
            "--cross-validate",
            "--trials",
            "1",
            "--segment-length",
            "5mm",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&args)["cross_validation"].clone()
    };
    let fast = cv(&[]);
    for key in ["mae_pts", "thresholds_in_bracket", "folds", "in_sample", "bands"] {
        assert!(!fast[key].is_null(), "{key}: {fast}");
    }
    assert_eq!(fast["search"], "coarse-to-fine");
    assert_eq!(fast["grid_points"], 11);
    let n = fast["grid_points_evaluated"].as_u64().unwrap();
    assert!((6..=11).contains(&n), "{n} points");
    assert_eq!(fast["evaluated"].as_array().unwrap().len() as u64, n);
    let full = cv(&["--exhaustive"]);
    assert_eq!(
        (full["search"].as_str(), full["grid_points_evaluated"].as_u64()),
        (Some("exhaustive"), Some(11))
    );
    let check = &full["coarse_to_fine"];
    assert_eq!(check["grid_points_evaluated"].as_u64(), Some(n));
    assert_eq!(check["mae_pts"], fast["mae_pts"]);
    let fitted = |v: &serde_json::Value| -> Vec<serde_json::Value> {
        v["folds"].as_array().unwrap().iter().map(|f| f["fitted"].clone()).collect()
    };
    for (k, f) in fitted(&fast).iter().enumerate() {
        let held_out = fast["folds"][k]["held_out"].as_str().unwrap();
        assert_eq!(&check["fitted"][held_out], f, "{held_out}");
    }
    let same = fitted(&full) == fitted(&fast) && full["in_sample"] == fast["in_sample"];
    assert_eq!(check["same_fits"].as_bool(), Some(same));
}

/// Issue 35: the long commands show a progress bar on a terminal and nothing on anything else
/// (here stderr is a pipe).
#[test]
fn issue_35_no_progress_is_written_to_a_non_terminal() {
    for args in [
        &["experiments", "--trials", "1", "--segment-length", "4mm"][..],
        &["plan", "--trials", "2"],
        &["sweep", "--strip-length", "10cm", "--trials", "2", "--segment-length", "4mm"],
    ] {
        let o = crate::wipinch().args(args).output().unwrap();
        assert!(o.status.success(), "{args:?}");
        assert_eq!(String::from_utf8_lossy(&o.stderr), "", "{args:?}");
    }
}

/// Issue 36: `--shape-tolerance` judges by the paper's criterion, reports its tolerance as chosen
/// and says so in the header; a tolerance outside (0, 1] is refused by name.
#[test]
fn issue_36_the_shape_criterion_is_chosen_and_reported() {
    let args =
        ["experiments", "--trials", "1", "--segment-length", "4mm", "--shape-tolerance", "0.2"];
    let o = crate::wipinch().args(args).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.lines().next().unwrap().contains("within 20 % of theirs when the hand let go"),
        "{text}"
    );
    let v = crate::json(&[&args[..], &["--json"]].concat());
    assert_eq!(v["parameters"]["shape_tolerance"]["value"], 0.2);
    assert_eq!(v["parameters"]["shape_tolerance"]["fitted"], false);
    let e = crate::bad_input(&["experiments", "--shape-tolerance", "1.5"]);
    assert!(e.contains("--shape-tolerance") && e.contains("criteria.shape.tolerance"), "{e}");
}
