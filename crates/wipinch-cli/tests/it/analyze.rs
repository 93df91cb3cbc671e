//! `wipinch analyze` and `wipinch fabrics`: output keys, the paper's numbers, and every bad input.

use crate::{bad_input, json, wipinch};

#[test]
fn analyze_json_has_the_documented_keys_and_paper_numbers() {
    let v = json(&["analyze", "--fabric", "handkerchief", "--json"]);
    for key in [
        "fabric",
        "pinch_length_cm",
        "buckling_load_gf",
        "contact_length_cm",
        "required_strip_length_cm",
        "min_strip_length_cm",
        "optimal_pinch_length_cm",
        "friction_ratio",
        "min_press_force_gf",
        "min_hold_force_gf",
        "drive_force_window_gf",
        "feasible",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v.get("strip_length_cm").is_none());
    assert_eq!(format!("{:.1}", v["required_strip_length_cm"].as_f64().unwrap()), "14.8");
    assert_eq!(format!("{:.2}", v["buckling_load_gf"].as_f64().unwrap()), "0.14");
    assert_eq!(v["friction_ratio"]["ok"], true);
    assert_eq!(v["drive_force_window_gf"].as_array().unwrap().len(), 2);
}

#[test]
fn strip_length_adds_verdict_and_margin() {
    let v = json(&["analyze", "--strip-length", "200mm", "--json"]);
    assert_eq!(v["strip_length_cm"], 20.0);
    let margin = v["strip_length_margin_cm"].as_f64().unwrap();
    assert!((margin - (20.0 - v["required_strip_length_cm"].as_f64().unwrap())).abs() < 1e-12);
    assert_eq!(v["feasible"], true);
    let short = json(&["analyze", "--strip-length", "12cm", "--json"]);
    assert_eq!(short["feasible"], false);
    assert!(short["strip_length_margin_cm"].as_f64().unwrap() < 0.0);
}

#[test]
fn overrides_and_units_are_applied() {
    // μ2 = 1.00 gives the paper's 15.4 cm; pinch length in metres; width in mm.
    let v =
        json(&["analyze", "--mu2", "1.00", "--pinch-length", "0.06m", "--width", "30mm", "--json"]);
    assert_eq!(format!("{:.1}", v["required_strip_length_cm"].as_f64().unwrap()), "15.4");
    assert_eq!(v["pinch_length_cm"], 6.0);
    let v = json(&["analyze", "--fabric", "polyester", "--json"]);
    assert_eq!(format!("{:.1}", v["required_strip_length_cm"].as_f64().unwrap()), "21.8");
}

#[test]
fn human_table_names_the_equations() {
    let out = wipinch().args(["analyze"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for s in ["Eq. 11", "Eq. 15", "Eq. 16", "Eq. 17", "14.81 cm", "feasible: yes"] {
        assert!(text.contains(s), "missing {s} in\n{text}");
    }
}

#[test]
fn fabric_file_is_loaded_and_validated() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("denim.toml");
    let good = "[[fabric]]\nname = \"denim\"\nareal_weight_g_per_cm2 = 0.035\n\
                bending_rigidity_gf_cm2_per_cm = 0.4\nwidth_cm = 2.5\nmu2_floor = 0.6\n";
    std::fs::write(&path, good).unwrap();
    let p = path.to_str().unwrap();
    let v = json(&["analyze", "--fabric-file", p, "--json"]);
    assert_eq!(v["fabric"], "denim");
    std::fs::write(&path, format!("{good}colour = \"blue\"\n")).unwrap();
    let e = bad_input(&["analyze", "--fabric-file", p]);
    assert!(e.contains("--fabric-file") && e.contains("colour"), "{e}");
    std::fs::write(&path, good.replace("0.6", "-0.6")).unwrap();
    let e = bad_input(&["analyze", "--fabric-file", p]);
    assert!(e.contains("mu2_floor") && e.contains("-0.6"), "{e}");
    let e = bad_input(&["analyze", "--fabric-file", "/nonexistent/x.toml"]);
    assert!(e.contains("cannot read"), "{e}");
}

#[test]
fn bad_quantities_name_the_flag_the_value_and_the_units() {
    for (flag, value, needle) in [
        ("--pinch-length", "6", "no unit"),
        ("--pinch-length", "6ft", "unknown length unit"),
        ("--pinch-length", "0cm", "greater than zero"),
        ("--pinch-length", "-6cm", "greater than zero"),
        ("--pinch-length", "NaN", "greater than zero"),
        ("--pinch-length", "infcm", "not a number"),
        ("--strip-length", "1e400cm", "greater than zero"),
        ("--press-force", "3kg", "unknown force unit"),
        ("--hold-force", "2", "no unit"),
        ("--finger-mass", "50gf", "unknown mass unit"),
        ("--areal-weight", "0.01", "no unit"),
        ("--bending-rigidity", "0.043N", "unknown bending rigidity unit"),
        ("--width", "abc", "not a number"),
        ("--mu1", "0", "greater than zero"),
        ("--mu2", "-1.07", "greater than zero"),
        ("--mu2", "nan", "greater than zero"),
        ("--mu1", "inf", "greater than zero"),
        ("--mu1", "high", "not a number"),
    ] {
        let e = bad_input(&["analyze", &format!("{flag}={value}")]);
        assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
        assert!(e.contains(flag) && e.contains(value) && e.contains(needle), "{flag} {value}: {e}");
    }
    let e = bad_input(&["analyze", "--pinch-length", "6"]);
    assert!(e.contains("cm|mm|m"), "{e}");
}

#[test]
fn unknown_fabric_suggests_the_nearest_names() {
    let e = bad_input(&["analyze", "--fabric", "cotton"]);
    assert!(e.contains("--fabric") && e.contains("cotton-a") && e.contains("cotton-b"), "{e}");
    let e = bad_input(&["analyze", "--fabric", "handkerchef"]);
    assert!(e.contains("did you mean handkerchief"), "{e}");
}

#[test]
fn fabrics_lists_the_catalogue() {
    let v = json(&["fabrics", "--json"]);
    let names: Vec<_> = v.as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(names.len(), 7);
    assert!(names.contains(&"kes-film"));
    let out = wipinch().arg("fabrics").output().unwrap();
    assert!(String::from_utf8(out.stdout).unwrap().contains("polyester"));
}

/// Positive, finite, but absurd numbers are refused at the edge with the quantity's physical
/// range, before they reach a formula (a subnormal pinch length used to print P = inf and NaN
/// sensitivities; 1e300 m was "feasible: yes").
#[test]
fn absurd_quantities_are_refused_with_their_physical_range() {
    for (flag, value, expected) in [
        ("--pinch-length", "1e-310cm", "physical range"),
        ("--pinch-length", "1e300m", "physical range"),
        ("--mu2", "1e-300", "between 0.001 and 10"),
        ("--mu1", "1e300", "between 0.001 and 10"),
        ("--areal-weight", "50kg/m2", "physical range"),
        // A negative value is checked and named, not taken for an unknown flag.
        ("--mu2", "-1", "greater than zero"),
        ("--pinch-length", "-6cm", "greater than zero"),
    ] {
        let out = wipinch().args(["analyze", flag, value]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag) && err.contains(expected), "{flag} {value}: {err}");
    }
}

/// The documented default of the extra pressing forces, 0 gf, can also be given.
#[test]
fn zero_extra_force_is_accepted_as_documented() {
    let v = json(&["analyze", "--press-force", "0gf", "--hold-force", "0N", "--json"]);
    assert_eq!(v["press_force_gf"], 0.0);
    assert_eq!(v["hold_force_gf"], 0.0);
}

/// Issue 35: without `--strip-length`, "feasible: yes" read as a verdict on the whole pinch.
#[test]
fn issue_35_without_a_strip_length_analyze_says_what_it_did_not_check() {
    let out = wipinch().arg("analyze").output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let last = text.lines().last().unwrap();
    assert!(last.contains("strip length was not checked") && last.contains("--strip-length"));
    let v = json(&["analyze", "--json"]);
    assert_eq!(v["not_checked"], serde_json::json!(["strip length (15)"]));
    let with = json(&["analyze", "--strip-length", "20cm", "--json"]);
    assert_eq!(with["not_checked"], serde_json::json!([]));
    let text = String::from_utf8(
        wipinch().args(["analyze", "--strip-length", "20cm"]).output().unwrap().stdout,
    )
    .unwrap();
    assert_eq!(text.lines().last(), Some("feasible: yes"));
}

/// Issue 35: a cloth described by flag overrides was still labelled "handkerchief".
#[test]
fn issue_35_a_fabric_changed_by_flags_is_named_as_changed() {
    let v = json(&["analyze", "--mu2", "0.8", "--bending-rigidity", "0.06gf*cm2/cm", "--json"]);
    assert_eq!(v["fabric"], "handkerchief (modified: --mu2 0.8, --bending-rigidity 0.06gf*cm2/cm)");
    // A flag that repeats the catalogue's value changes nothing, and the name stays.
    assert_eq!(json(&["analyze", "--mu2", "1.07", "--json"])["fabric"], "handkerchief");
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("r.json");
    let o = wipinch()
        .args(["simulate", "--strip-length", "10cm", "--segment-length", "4mm", "--width"])
        .args(["2cm", "--out"])
        .arg(&run)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = wipinch_sim::RunFile::from_json(&std::fs::read_to_string(&run).unwrap()).unwrap();
    assert_eq!(file.scenario.fabric.fabric.name, "handkerchief (modified: --width 2cm)");
    assert!(file.scenario.fabric.fabric.source.ends_with("changed by --width 2cm"));
}
