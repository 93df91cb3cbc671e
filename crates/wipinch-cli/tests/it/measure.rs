//! `wipinch measure`: readings into a fabric file that the other commands read back, and every
//! bad reading refused (exit 2) naming the flag, the value and what is allowed.

use crate::{bad_input, json, wipinch};

#[test]
fn measurements_build_a_fabric_file_the_other_commands_read() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("towel.toml");
    let f = file.to_str().unwrap();
    let w = json(&[
        "measure",
        "weigh",
        "--mass",
        "3.1g",
        "--area",
        "10cm*10cm",
        "--stack",
        "2.1mm",
        "--layers",
        "4",
        "--into",
        f,
        "--name",
        "towel",
        "--json",
    ]);
    assert_eq!(w["areal_weight"]["value"], 0.031);
    assert_eq!(w["fabric"]["thickness_mm"], 0.525);
    // The cantilever takes the weighed ρ (and its uncertainty) from the file.
    let c = json(&["measure", "cantilever", "--overhang", "4.2cm,4.4cm", "--into", f, "--json"]);
    assert_eq!(c["areal_weight_g_per_cm2"], 0.031);
    let k = c["report"]["bending_rigidity"]["value"].as_f64().unwrap();
    // ℓ/c = 2.00 at 41.5°: K′ ≈ ρ·(ℓ/2)³ averaged.
    let expect = 0.031 * (2.1_f64.powi(3) + 2.2_f64.powi(3)) / 2.0;
    assert!((k / expect - 1.0).abs() < 2e-3, "{k} vs {expect}");
    let input_cv = c["report"]["bending_rigidity"]["input_cv"].as_f64().unwrap();
    assert!((input_cv - w["areal_weight"]["cv"].as_f64().unwrap()).abs() < 1e-3);
    json(&[
        "measure",
        "incline",
        "--slide-angle",
        "44deg,46deg",
        "--stop-angle",
        "38deg",
        "--into",
        f,
        "--json",
    ]);
    json(&[
        "measure",
        "incline",
        "--surface",
        "pad",
        "--slide-angle",
        "62deg",
        "--into",
        f,
        "--width",
        "2cm",
        "--json",
    ]);
    let text = std::fs::read_to_string(&file).unwrap();
    for key in [
        "[fabric.measured.areal_weight_g_per_cm2]",
        "[fabric.measured.bending_rigidity_gf_cm2_per_cm]",
        "[fabric.measured.mu2_floor]",
        "[fabric.measured.mu1_pad]",
        "[fabric.measured.thickness_mm]",
        "mu2_floor_kinetic = 0.7813",
        "width_cm = 2.0",
    ] {
        assert!(text.contains(key), "{key} missing from\n{text}");
    }
    // The file is a fabric file: analyze reads it, with the measured values.
    let a = json(&["analyze", "--fabric-file", f, "--json"]);
    assert_eq!(a["fabric"], "towel");
    let mu2 = (44.0_f64.to_radians().tan() + 46.0_f64.to_radians().tan()) / 2.0;
    assert!((a["mu2"].as_f64().unwrap() - mu2).abs() < 1e-3, "{a}");
    assert_eq!(a["mu1"], 1.881);
    // A sweep of the measured fabric scatters K′ and ρ by their measured uncertainty.
    let out = wipinch()
        .args(["sweep", "--fabric-file", f, "--strip-length", "15cm", "--trials", "1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    let cv = |v: &serde_json::Value| 100.0 * v["cv"].as_f64().unwrap();
    let k = format!("K′ {:.0} %", cv(&c["report"]["bending_rigidity"]));
    let rho = format!("ρ {:.0} %", cv(&w["areal_weight"]));
    assert!(text.contains(&k) && text.contains(&rho), "{k}, {rho} in {text}");
}

#[test]
fn a_second_fabric_is_added_beside_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("lab.toml");
    let f = f.to_str().unwrap();
    for name in ["a", "b"] {
        let out = wipinch()
            .args([
                "measure", "weigh", "--mass", "2g", "--area", "100cm2", "--into", f, "--name", name,
            ])
            .output()
            .unwrap();
        assert!(out.status.success());
    }
    let text = std::fs::read_to_string(f).unwrap();
    assert_eq!(text.matches("[[fabric]]").count(), 2, "{text}");
    // Without --name and with two fabrics, the cantilever needs ρ: a new `my-fabric` has none.
    let e = bad_input(&["measure", "cantilever", "--overhang", "4cm", "--into", f]);
    assert!(e.contains("--areal-weight"), "{e}");
}

#[test]
fn bad_readings_exit_2_naming_the_flag_value_and_range() {
    for (args, names) in [
        (
            &[
                "measure",
                "cantilever",
                "--overhang",
                "4cm",
                "--angle",
                "95deg",
                "--areal-weight",
                "0.01g/cm2",
            ][..],
            &["--angle", "95deg", "90"][..],
        ),
        (
            &[
                "measure",
                "cantilever",
                "--overhang",
                "4cm",
                "--angle",
                "-5deg",
                "--areal-weight",
                "0.01g/cm2",
            ],
            &["--angle", "-5deg"],
        ),
        (
            &[
                "measure",
                "cantilever",
                "--overhang",
                "4cm",
                "--angle",
                "89deg",
                "--areal-weight",
                "0.01g/cm2",
            ],
            &["--angle", "89", "83.9"],
        ),
        (
            &[
                "measure",
                "cantilever",
                "--overhang",
                "12cm",
                "--strip-length",
                "10cm",
                "--areal-weight",
                "0.01g/cm2",
            ],
            &["--overhang", "12", "strip's length, 10 cm"],
        ),
        (
            &[
                "measure",
                "cantilever",
                "--overhang",
                "4cm,5cm",
                "--angle",
                "40deg,41deg,42deg",
                "--areal-weight",
                "0.01g/cm2",
            ],
            &["--angle", "3 angles for 2 overhangs"],
        ),
        (
            &["measure", "cantilever", "--overhang", "4", "--areal-weight", "0.01g/cm2"],
            &["--overhang", "`4` has no unit"],
        ),
        (&["measure", "cantilever", "--overhang", "4cm"], &["--areal-weight"]),
        (
            &["measure", "incline", "--slide-angle", "90deg"],
            &["--slide-angle", "90deg", "below 90"],
        ),
        (
            &["measure", "incline", "--slide-angle", "30deg", "--stop-angle", "35deg"],
            &["--stop-angle", "μk", "0.7", "at most μs = 0.577"],
        ),
        (
            &["measure", "incline", "--slide-angle", "30deg", "--slide-acceleration", "9m/s2"],
            &["--slide-acceleration", "9000", "4903"],
        ),
        (
            &["measure", "weigh", "--mass", "3g", "--area", "10cm"],
            &["--area", "10cm", "not an area"],
        ),
        (
            &["measure", "weigh", "--mass", "30kg", "--area", "1cm2"],
            &["--mass", "30000", "areal weight"],
        ),
        (
            &["measure", "weigh", "--mass", "3g", "--area", "100cm2", "--stack", "2mm"],
            &["--layers"],
        ),
    ] {
        let e = bad_input(args);
        for n in names {
            assert!(e.contains(n), "{args:?}: `{e}` should name {n}");
        }
    }
}
