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

/// A PNG of a heavy cantilever of ℓ/c = 2 (bending length `c_px` pixels) leaving the edge at
/// (60, 50) px, drawn 5 px thick, dark on light; or, with `c_px` = 0, a blank photo.
fn cantilever_png(c_px: f64) -> Vec<u8> {
    let (w, h) = (360_u32, 300_u32);
    // The heavy elastica φ″ = −(2 − σ) cos φ, shot on its edge curvature (RK4, bisection).
    let run = |k0: f64| {
        let (n, lambda) = (2000, 2.0);
        let hs = lambda / n as f64;
        let mut y = [0.0_f64, k0, 0.0, 0.0];
        let mut pts = vec![[0.0, 0.0]];
        let f = |s: f64, y: [f64; 4]| [y[1], -(lambda - s) * y[0].cos(), y[0].cos(), y[0].sin()];
        for i in 0..n {
            let s = i as f64 * hs;
            let k1 = f(s, y);
            let k2 = f(s + hs / 2.0, std::array::from_fn(|j| y[j] + hs / 2.0 * k1[j]));
            let k3 = f(s + hs / 2.0, std::array::from_fn(|j| y[j] + hs / 2.0 * k2[j]));
            let k4 = f(s + hs, std::array::from_fn(|j| y[j] + hs * k3[j]));
            y = std::array::from_fn(|j| {
                y[j] + hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            });
            pts.push([60.0 + c_px * y[2], 50.0 + c_px * y[3]]);
        }
        (y[1], pts)
    };
    let (mut lo, mut hi) = (0.0, 2.0);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if run(m).0 > 0.0 { hi = m } else { lo = m }
    }
    let mut path = vec![[0.0, 50.0]];
    path.extend(run(0.5 * (lo + hi)).1);
    let mut rgb = vec![225_u8; (w * h * 3) as usize];
    if c_px > 0.0 {
        for y in 0..h {
            for x in 0..w {
                let (px, py) = (f64::from(x), f64::from(y));
                let d = path
                    .windows(2)
                    .map(|p| {
                        let (a, b) = (p[0], p[1]);
                        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                        let t = (((px - a[0]) * dx + (py - a[1]) * dy) / (dx * dx + dy * dy))
                            .clamp(0.0, 1.0);
                        (px - a[0] - t * dx).hypot(py - a[1] - t * dy)
                    })
                    .fold(f64::INFINITY, f64::min);
                let c = (3.0 - d).clamp(0.0, 1.0);
                let v = (225.0 - 190.0 * c).round() as u8;
                let i = 3 * (y * w + x) as usize;
                rgb[i..i + 3].copy_from_slice(&[v, v, v]);
            }
        }
    }
    wipinch_percept::depth::rgb_to_png(w, h, &rgb).unwrap()
}

#[test]
fn a_cantilever_photo_gives_k_within_3_percent_and_a_blank_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let photo = dir.path().join("strip.png");
    // 1.25 cm bending length at 80 px/cm: ρ = 0.02 g/cm², K′ = ρ·c³.
    std::fs::write(&photo, cantilever_png(100.0)).unwrap();
    let p = photo.to_str().unwrap();
    let v = json(&[
        "measure",
        "photo",
        p,
        "--scale",
        "80px/cm",
        "--edge",
        "60,50",
        "--areal-weight",
        "0.02g/cm2",
        "--json",
    ]);
    let k = v["report"]["bending_rigidity"]["value"].as_f64().unwrap();
    let expect = 0.02 * 1.25_f64.powi(3);
    assert!((k / expect - 1.0).abs() < 0.03, "{k} vs {expect}");
    std::fs::write(&photo, cantilever_png(0.0)).unwrap();
    let e = bad_input(&[
        "measure",
        "photo",
        p,
        "--scale",
        "80px/cm",
        "--edge",
        "60,50",
        "--areal-weight",
        "0.02g/cm2",
    ]);
    assert!(e.contains("does not show a cantilever") && e.contains("--edge 60,50"), "{e}");
    let e = bad_input(&["measure", "photo", p, "--scale", "80", "--edge", "60,50"]);
    assert!(e.contains("--scale") && e.contains("px/cm"), "{e}");
    let e = bad_input(&["measure", "photo", p, "--scale", "80px/cm", "--edge", "60"]);
    assert!(e.contains("--edge") && e.contains("COLUMN,ROW"), "{e}");
}
