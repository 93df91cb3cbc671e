//! `wipinch scene` and `wipinch detect` end to end, and their bad-input errors.

use assert_cmd::Command;
use serde_json::Value;
use std::path::Path;
use wipinch_percept::{DepthImage, Mask};

fn wipinch() -> Command {
    Command::cargo_bin("wipinch").unwrap()
}

fn scene(dir: &Path, extra: &[&str]) {
    wipinch().args(["scene", "--out"]).arg(dir).args(extra).assert().success();
}

fn detect_json(dir: &Path, depth: &str, extra: &[&str]) -> Value {
    let out = wipinch()
        .arg("detect")
        .arg(dir.join(depth))
        .arg("--camera")
        .arg(dir.join("camera.toml"))
        .args(["--json"])
        .args(extra)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Distance from `p` to a closed polygon, written here independently of the library.
fn polygon_distance(poly: &[Value], p: [f64; 2]) -> f64 {
    let pts: Vec<[f64; 2]> =
        poly.iter().map(|v| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]).collect();
    (0..pts.len())
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let t =
                (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
            ((p[0] - a[0] - t * ex).powi(2) + (p[1] - a[1] - t * ey).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

fn stderr_of(cmd: &mut Command, code: i32) -> String {
    let out = cmd.output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout {} stderr {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn scene_then_detect_finds_the_handkerchief_edge() {
    let dir = tempfile::tempdir().unwrap();
    scene(
        dir.path(),
        &["--cloth-rotation-deg", "25", "--camera-tilt-deg", "15", "--with", "hole,fold", "--ply"],
    );
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("truth.json")).unwrap())
            .unwrap();
    let outline = truth["truth"]["outline_m"].as_array().unwrap();
    for depth in ["depth.png", "cloud.ply"] {
        let v = detect_json(
            dir.path(),
            depth,
            &["--mask", dir.path().join("mask.png").to_str().unwrap(), "--max-candidates", "5"],
        );
        assert_eq!(v["frame"], "world");
        assert!(
            (v["plane"]["normal"][2].as_f64().unwrap() - 1.0).abs() < 1e-4,
            "{depth}: table normal"
        );
        let cands = v["candidates"].as_array().unwrap();
        assert_eq!(cands.len(), 5, "{depth}");
        for c in cands {
            let p = [c["point_m"][0].as_f64().unwrap(), c["point_m"][1].as_f64().unwrap()];
            assert!(polygon_distance(outline, p) < 0.004, "{depth}: {p:?} is off the outline");
            let avail = c["available_length_m"].as_f64().unwrap();
            assert!(avail >= c["required_length_m"].as_f64().unwrap());
            assert!(
                (c["margin_m"].as_f64().unwrap()
                    - (avail - v["required_length_m"].as_f64().unwrap()))
                .abs()
                    < 1e-12
            );
        }
        let scores: Vec<f64> = cands.iter().map(|c| c["score"].as_f64().unwrap()).collect();
        assert!(scores.windows(2).all(|w| w[0] >= w[1]), "ranked best first");
    }
}

#[test]
fn detect_text_output_and_overlay() {
    let dir = tempfile::tempdir().unwrap();
    scene(dir.path(), &["--thickness", "3mm"]);
    let overlay = dir.path().join("ov.png");
    let out = wipinch()
        .arg("detect")
        .arg(dir.path().join("depth.png"))
        .arg("--camera")
        .arg(dir.path().join("camera.toml"))
        .arg("--overlay")
        .arg(&overlay)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("feasible candidates") && text.contains("rank"), "{text}");
    let png = std::fs::read(&overlay).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_inputs_are_named_with_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scene(d, &[]);
    let cam = d.join("camera.toml");
    let detect = |depth: &Path, extra: &[&str]| {
        let mut c = wipinch();
        c.arg("detect").arg(depth).arg("--camera").arg(&cam).args(extra);
        c
    };
    // An 8-bit PNG as depth.
    let err = stderr_of(&mut detect(&d.join("mask.png"), &[]), 2);
    assert!(err.contains("16-bit") && err.contains("mask.png"), "{err}");
    // A mask of another size.
    let small = d.join("small.png");
    std::fs::write(&small, Mask { width: 10, height: 10, data: vec![true; 100] }.to_png().unwrap())
        .unwrap();
    let err = stderr_of(&mut detect(&d.join("depth.png"), &["--mask", small.to_str().unwrap()]), 2);
    assert!(err.contains("mask is 10×10 px") && err.contains("640×480"), "{err}");
    // All depth missing.
    let zero = d.join("zero.png");
    std::fs::write(
        &zero,
        DepthImage { width: 640, height: 480, data: vec![0; 640 * 480] }.to_png().unwrap(),
    )
    .unwrap();
    let err = stderr_of(&mut detect(&zero, &[]), 2);
    assert!(err.contains("no valid pixel"), "{err}");
    // No plane: depth scattered uniformly between 0.5 and 1.5 m.
    let mut x: u64 = 1;
    let noise: Vec<u16> = (0..640 * 480)
        .map(|_| {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            500 + ((x >> 33) % 1000) as u16
        })
        .collect();
    let rough = d.join("rough.png");
    std::fs::write(&rough, DepthImage { width: 640, height: 480, data: noise }.to_png().unwrap())
        .unwrap();
    let err = stderr_of(&mut detect(&rough, &[]), 2);
    assert!(err.contains("no table plane found"), "{err}");
    // An unknown camera key.
    let bad_cam = d.join("bad.toml");
    std::fs::write(&bad_cam, std::fs::read_to_string(&cam).unwrap().replace("fx_px", "focal_px"))
        .unwrap();
    let err = stderr_of(
        wipinch().arg("detect").arg(d.join("depth.png")).arg("--camera").arg(&bad_cam),
        2,
    );
    assert!(err.contains("focal_px") && err.contains("--camera"), "{err}");
    // A broken PLY.
    let ply = d.join("bad.ply");
    std::fs::write(
        &ply,
        b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n2\n",
    )
    .unwrap();
    let err = stderr_of(&mut detect(&ply, &[]), 2);
    assert!(err.contains("no `y` property"), "{err}");
    // A scene TOML with an unknown key.
    let cfg = d.join("scene.toml");
    std::fs::write(&cfg, "camera_height_m = 0.9\ncloth_colour = 3\n").unwrap();
    let err =
        stderr_of(wipinch().args(["scene", "--out"]).arg(d.join("x")).arg("--config").arg(&cfg), 2);
    assert!(err.contains("cloth_colour"), "{err}");
    // Non-finite scene numbers, from a flag or the TOML, are named.
    let err = stderr_of(
        wipinch().args(["scene", "--out"]).arg(d.join("y")).args(["--cloth-rotation-deg", "nan"]),
        2,
    );
    assert!(err.contains("cloth_rotation_deg") && err.contains("NaN"), "{err}");
    std::fs::write(&cfg, "cloth_centre_m = [0.0, inf]\n").unwrap();
    let err =
        stderr_of(wipinch().args(["scene", "--out"]).arg(d.join("z")).arg("--config").arg(&cfg), 2);
    assert!(err.contains("cloth_centre_m"), "{err}");
}

#[test]
fn no_fabric_is_an_empty_list_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scene(d, &[]);
    let empty = d.join("empty.png");
    std::fs::write(
        &empty,
        Mask { width: 640, height: 480, data: vec![false; 640 * 480] }.to_png().unwrap(),
    )
    .unwrap();
    let v = detect_json(d, "depth.png", &["--mask", empty.to_str().unwrap()]);
    assert_eq!(v["candidates"].as_array().unwrap().len(), 0);
    assert!(v["reason"].as_str().unwrap().contains("no fabric found"), "{v}");
}

#[test]
fn polyester_needs_more_fabric_than_the_handkerchief() {
    // Eq. 15: polyester (Table 3) needs ~21.8 cm at L = 6 cm; a 200 mm-wide cloth then offers
    // enough only along its 430 mm length.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cfg = d.join("scene.toml");
    std::fs::write(&cfg, "cloth_size_m = [0.2, 0.43]\n").unwrap();
    wipinch().args(["scene", "--out"]).arg(d).arg("--config").arg(&cfg).assert().success();
    let mask = d.join("mask.png");
    let hk = detect_json(
        d,
        "depth.png",
        &["--mask", mask.to_str().unwrap(), "--max-candidates", "1000"],
    );
    let pe = detect_json(
        d,
        "depth.png",
        &["--mask", mask.to_str().unwrap(), "--fabric", "polyester", "--max-candidates", "1000"],
    );
    let lens = |v: &Value| -> Vec<f64> {
        v["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["available_length_m"].as_f64().unwrap())
            .collect()
    };
    assert!(lens(&hk).iter().any(|&l| l < 0.25), "the handkerchief fits across 200 mm");
    assert!(
        !lens(&pe).is_empty() && lens(&pe).iter().all(|&l| l > 0.4),
        "polyester only along 430 mm"
    );
}

#[test]
fn without_a_pose_the_plane_frame_is_a_rigid_motion_of_the_world() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scene(d, &["--camera-tilt-deg", "20", "--cloth-rotation-deg", "40"]);
    let mask = d.join("mask.png");
    let world = detect_json(
        d,
        "depth.png",
        &["--mask", mask.to_str().unwrap(), "--max-candidates", "1000"],
    );
    let toml = std::fs::read_to_string(d.join("camera.toml")).unwrap();
    std::fs::write(d.join("camera.toml"), &toml[..toml.find("[pose]").unwrap()]).unwrap();
    let plane = detect_json(
        d,
        "depth.png",
        &["--mask", mask.to_str().unwrap(), "--max-candidates", "1000"],
    );
    // A grey image that shows the same cloth gives the same fabric as the mask (Otsu).
    let from_image = detect_json(
        d,
        "depth.png",
        &["--image", mask.to_str().unwrap(), "--max-candidates", "1000"],
    );
    assert_eq!(plane["candidates"], from_image["candidates"]);
    assert_eq!(world["frame"], "world");
    assert_eq!(plane["frame"], "plane");
    assert!((plane["plane"]["normal"][2].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(plane["plane"]["offset_m"].as_f64().unwrap().abs() < 1e-9);
    let pts = |v: &Value| -> Vec<[f64; 3]> {
        let mut c: Vec<&Value> = v["candidates"].as_array().unwrap().iter().collect();
        // Same candidates in both runs; sort by pixel so they pair up.
        c.sort_by(|a, b| {
            a["pixel"][0].as_f64().unwrap().total_cmp(&b["pixel"][0].as_f64().unwrap())
        });
        c.iter().map(|c| [0, 1, 2].map(|k| c["point_m"][k].as_f64().unwrap())).collect()
    };
    let (a, b) = (pts(&world), pts(&plane));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 20);
    let dist = |p: [f64; 3], q: [f64; 3]| {
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    for k in 1..a.len() {
        assert!((dist(a[0], a[k]) - dist(b[0], b[k])).abs() < 1e-9, "pairwise distances differ");
    }
    // In the plane frame the camera is straight above the origin.
    assert!(b.iter().all(|p| p[2].abs() < 1e-9));
}
