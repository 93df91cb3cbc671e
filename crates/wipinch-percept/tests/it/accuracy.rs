//! Accuracy over generated scenes against the generator's polygons: edge position, inward
//! direction, table normal, available length, and safety (no strip over a hole or fold, no
//! feasible candidate on too little fabric).

use wipinch_percept::synth::{BoxObject, Fold, Hole, Scene, Truth};
use wipinch_percept::{DetectParams, Detection, detect};

/// Per-candidate errors collected over many scenes.
#[derive(Default)]
struct Errors {
    position_mm: Vec<f64>,
    direction_deg: Vec<f64>,
    length_mm: Vec<f64>,
    normal_deg: Vec<f64>,
}

fn percentile(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * q).round() as usize]
}

/// A scene drawn from seed `i`: pose, rotation, camera height and tilt vary.
fn scene(i: u64, depth_only: bool) -> Scene {
    // Deterministic spread without a PRNG: golden-ratio fractions of i.
    let f = |k: f64| ((i as f64 + 1.0) * 0.618_033_988_75 * k).fract();
    Scene {
        seed: i,
        camera_height_m: 0.85 + 0.15 * f(1.0),
        camera_tilt_deg: 30.0 * f(2.0),
        camera_yaw_deg: 360.0 * f(3.0),
        cloth_rotation_deg: 7.5 * (24.0 * f(5.0)).floor(),
        cloth_centre_m: [0.03 * (f(7.0) - 0.5), 0.03 * (f(11.0) - 0.5)],
        thickness_mm: if depth_only { 3.0 } else { 0.3 },
        fold_height_mm: if depth_only { 6.0 } else { 3.0 },
        provide_mask: !depth_only,
        // σ = 0.5–1 mm at 1 m with height alone, 1–2 mm with a mask.
        noise_mm_at_1m: if depth_only { 0.5 + 0.5 * f(13.0) } else { 1.0 + f(13.0) },
        holes: vec![Hole { centre_m: [0.05, -0.06], radius_m: 0.03 }],
        fold: Some(Fold { corner: (i % 4) as usize, leg_m: 0.12 }),
        missing_blobs: 6,
        ..Scene::default()
    }
}

fn angle_deg(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] * b[0] + a[1] * b[1]).clamp(-1.0, 1.0).acos().to_degrees()
}

/// Checks every candidate of one detection against the truth and collects the errors.
fn check(
    det: &Detection,
    truth: &Truth,
    p: &DetectParams,
    e: &mut Errors,
    label: &str,
    lengths: bool,
) {
    let n = det.plane_camera.plane.normal;
    let t = truth.table_normal_camera;
    e.normal_deg
        .push((n[0] * t[0] + n[1] * t[1] + n[2] * t[2]).clamp(-1.0, 1.0).acos().to_degrees());
    assert!(
        (det.plane_camera.plane.offset_m - truth.camera_height_m).abs() < 0.002,
        "{label}: plane offset"
    );
    assert!(!det.candidates.is_empty(), "{label}: no candidates: {:?}", det.reason);
    let eq15_safe = p.required_length_m() - p.length_margin_m;
    for c in &det.candidates {
        let q = [c.point_m[0], c.point_m[1]];
        let d = [c.direction[0], c.direction[1]];
        assert!(
            c.point_m[2].abs() < 2e-3 && c.direction[2].abs() < 1e-2,
            "{label}: off the table: {c:?}"
        );
        e.position_mm.push(truth.edge_distance_m(q) * 1e3);
        e.direction_deg.push(angle_deg(d, truth.inward_normal(q)));
        let true_len = truth.strip_chord_m(q, d, p.finger_width_m, 41);
        if lengths && !c.limited_by_view && true_len < p.max_strip_length_m {
            // The chord jumps where a strip grazes a hole or a corner, so the truth is the range
            // between a strip 4 mm wider and 4 mm narrower on each side: the detector widens its
            // strip by one pixel (1.4–2 mm here) to cover the outline's local noise, which from
            // depth alone reaches ±2 mm (a 30 mm hole traced at radii 27.9–31.7 mm).
            let lo = truth.strip_chord_m(q, d, p.finger_width_m + 0.008, 41);
            let hi = truth.strip_chord_m(q, d, p.finger_width_m - 0.008, 41);
            let a = c.available_length_m;
            let err = if a < lo {
                lo - a
            } else if a > hi {
                a - hi
            } else {
                0.0
            };
            e.length_mm.push(err * 1e3);
            if err > 0.005 {
                eprintln!(
                    "{label}: length {:.1} outside [{:.1}, {:.1}] mm at {q:?} d {d:?}",
                    a * 1e3,
                    lo * 1e3,
                    hi * 1e3
                );
            }
        }
        assert!(
            true_len >= eq15_safe,
            "{label}: feasible candidate at {q:?} on {true_len} m < {eq15_safe} m"
        );
        // The strip, less the 5 mm tolerance at both ends, touches no hole, fold or object.
        let start = [q[0] + 0.005 * d[0], q[1] + 0.005 * d[1]];
        let len = (c.available_length_m - 0.01).max(0.0);
        assert!(
            !truth.strip_hits_obstacle(start, d, p.finger_width_m, len),
            "{label}: strip at {q:?} crosses a hole/fold: {c:?}, true length {true_len}, narrower {} shorter {}",
            truth.strip_hits_obstacle(start, d, p.finger_width_m - 0.002, len),
            truth.strip_hits_obstacle(start, d, p.finger_width_m, len - 0.01),
        );
    }
}

fn report(e: &Errors, what: &str) {
    eprintln!(
        "{what}: {} candidates; position median {:.2} p95 {:.2} mm; direction median {:.2} p95 {:.2} deg; length max {:.2} mm; normal max {:.3} deg",
        e.position_mm.len(),
        percentile(&e.position_mm, 0.5),
        percentile(&e.position_mm, 0.95),
        percentile(&e.direction_deg, 0.5),
        percentile(&e.direction_deg, 0.95),
        percentile(&e.length_mm, 1.0),
        percentile(&e.normal_deg, 1.0),
    );
    assert!(percentile(&e.position_mm, 0.5) <= 1.5, "{what}: position median");
    assert!(percentile(&e.position_mm, 0.95) <= 4.0, "{what}: position p95");
    assert!(percentile(&e.direction_deg, 0.5) <= 1.0, "{what}: direction median");
    assert!(percentile(&e.direction_deg, 0.95) <= 3.0, "{what}: direction p95");
    assert!(percentile(&e.length_mm, 1.0) <= 5.0, "{what}: available length");
    assert!(percentile(&e.normal_deg, 1.0) <= 0.5, "{what}: table normal");
}

#[test]
fn thin_cloth_with_mask_meets_the_accuracy_targets() {
    let p = DetectParams::default();
    let mut e = Errors::default();
    for i in 0..6 {
        let s = scene(i, false);
        let (frame, truth) = s.render().unwrap();
        let det = detect(&frame, &p).unwrap();
        check(&det, &truth, &p, &mut e, &format!("mask scene {i}"), true);
    }
    report(&e, "thin cloth + mask");
}

#[test]
fn thick_cloth_from_depth_alone_meets_the_accuracy_targets() {
    let p = DetectParams::default();
    let mut e = Errors::default();
    for i in 0..6 {
        let s = scene(100 + i, true);
        let (frame, truth) = s.render().unwrap();
        assert!(frame.mask.is_none());
        let det = detect(&frame, &p).unwrap();
        check(&det, &truth, &p, &mut e, &format!("depth scene {i}"), true);
    }
    report(&e, "3 mm cloth, depth only");
}

#[test]
fn clutter_beside_the_cloth_is_not_fabric() {
    let p = DetectParams::default();
    let s = Scene {
        camera_height_m: 1.0,
        clutter: vec![
            BoxObject { centre_m: [0.33, 0.0], size_m: [0.08, 0.12, 0.06], yaw_deg: 20.0 },
            BoxObject { centre_m: [-0.05, 0.0], size_m: [0.05, 0.05, 0.04], yaw_deg: 0.0 },
        ],
        ..Scene::default()
    };
    // Next to a tall object the smoothed heights widen it by a pixel or two, so the available
    // length there is conservative (shorter) by a few mm: only safety is checked here.
    let (frame, truth) = s.render().unwrap();
    let det = detect(&frame, &p).unwrap();
    let mut e = Errors::default();
    check(&det, &truth, &p, &mut e, "clutter", false);
    // Depth only, thick cloth: the boxes are objects, not fabric.
    let s = Scene { thickness_mm: 3.0, provide_mask: false, ..s };
    let (frame, truth) = s.render().unwrap();
    check(&detect(&frame, &p).unwrap(), &truth, &p, &mut e, "clutter, depth only", false);
}

#[test]
fn narrow_cloth_is_feasible_only_along_its_length() {
    // 150 mm across is below the handkerchief's required ~163 mm; 430 mm along is above it.
    let p = DetectParams::default();
    let s = Scene { cloth_size_m: [0.15, 0.43], cloth_rotation_deg: 30.0, ..Scene::default() };
    let (frame, truth) = s.render().unwrap();
    let det = detect(&frame, &p).unwrap();
    let mut e = Errors::default();
    check(&det, &truth, &p, &mut e, "narrow", true);
    assert!(det.rejected.too_short > 50, "{:?}", det.rejected);
    for c in &det.candidates {
        assert!(c.available_length_m > 0.4, "only the short edges are feasible: {c:?}");
    }
}

#[test]
fn same_scene_and_seed_give_the_same_detection() {
    let s = scene(7, true);
    let (f1, _) = s.render().unwrap();
    let (f2, _) = s.render().unwrap();
    assert_eq!(f1.depth, f2.depth);
    let p = DetectParams::default();
    assert_eq!(detect(&f1, &p).unwrap(), detect(&f2, &p).unwrap());
    let (f3, _) = Scene { seed: 8, ..s }.render().unwrap();
    assert_ne!(f1.depth, f3.depth, "the seed drives the noise");
}
