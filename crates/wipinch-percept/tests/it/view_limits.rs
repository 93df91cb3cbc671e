//! The end of the view is not the end of the fabric: where the image border cuts the cloth,
//! where the cloth fills the view, or where an object stands over its edge, the outline follows
//! the view, and no candidate may be ranked there.

use wipinch_percept::synth::{BoxObject, Scene};
use wipinch_percept::{DetectParams, detect};

/// Every candidate lies on a real edge of the cloth (the generator's outline), within the
/// detector's edge accuracy (p95 ≤ 4 mm, `accuracy.rs`).
fn candidates_on_real_edges(scene: &Scene, label: &str) -> usize {
    let (frame, truth) = scene.render().unwrap();
    let det = detect(&frame, &DetectParams::default()).unwrap();
    for c in &det.candidates {
        let q = [c.point_m[0], c.point_m[1]];
        let d = truth.edge_distance_m(q);
        assert!(
            d < 0.004,
            "{label}: candidate at {q:?} lies {:.1} mm from any cloth edge",
            d * 1e3
        );
    }
    det.candidates.len()
}

#[test]
fn cloth_filling_the_view_gives_no_candidate() {
    // 0.3 m above the 450 × 430 mm handkerchief the view (≈ 315 × 235 mm) holds no edge of it.
    let scene = Scene { camera_height_m: 0.3, provide_mask: true, ..Scene::default() };
    let (frame, _) = scene.render().unwrap();
    let det = detect(&frame, &DetectParams::default()).unwrap();
    assert!(det.candidates.is_empty(), "{} candidates", det.candidates.len());
    assert!(det.rejected.image_border > 0, "{:?}", det.rejected);
    assert!(det.reason.unwrap().contains("at image border"));
}

#[test]
fn cloth_cut_by_the_image_border_yields_only_its_real_edges() {
    for (label, centre) in [("right", [0.3, 0.0]), ("left and top", [-0.3, 0.25])] {
        for provide_mask in [true, false] {
            let scene = Scene {
                cloth_centre_m: centre,
                provide_mask,
                thickness_mm: if provide_mask { 0.3 } else { 3.0 },
                ..Scene::default()
            };
            let n = candidates_on_real_edges(&scene, &format!("cut {label}, mask {provide_mask}"));
            assert!(n > 0, "cut {label}: the cloth's visible edges still give candidates");
        }
    }
}

#[test]
fn an_object_standing_over_the_edge_hides_that_stretch() {
    // A box across the handkerchief's right edge (x = 225 mm), 120 mm along it.
    let boxed = BoxObject { centre_m: [0.225, 0.0], size_m: [0.08, 0.12, 0.06], yaw_deg: 0.0 };
    for provide_mask in [true, false] {
        let scene = Scene {
            clutter: vec![boxed],
            provide_mask,
            thickness_mm: if provide_mask { 0.3 } else { 3.0 },
            ..Scene::default()
        };
        let label = format!("box over the edge, mask {provide_mask}");
        let n = candidates_on_real_edges(&scene, &label);
        assert!(n > 0, "{label}: the other edges still give candidates");
        let (frame, _) = scene.render().unwrap();
        let det = detect(&frame, &DetectParams::default()).unwrap();
        // None on the box's outline, nor on the cloth edge within 1 cm of its footprint (the
        // box's sides hide some cloth from an oblique ray).
        for c in &det.candidates {
            let (x, y) = (c.point_m[0], c.point_m[1]);
            let beside = (x - 0.225).abs() < 0.04 + 0.01 && y.abs() < 0.06 + 0.01;
            assert!(!beside, "{label}: candidate at ({x:.3}, {y:.3}) beside the box");
        }
    }
}

#[test]
fn a_hole_in_the_depth_over_the_edge_hides_that_stretch() {
    let scene = Scene { provide_mask: true, ..Scene::default() };
    let (mut frame, _) = scene.render().unwrap();
    let p = DetectParams::default();
    let before = detect(&frame, &p).unwrap();
    // Blank a 40 × 40 px square of depth centred on the best candidate's edge pixel.
    let [u, v] = before.candidates[0].pixel;
    let w = frame.depth.width as usize;
    let (u0, v0) = (u.round() as usize - 20, v.round() as usize - 20);
    for y in v0..v0 + 40 {
        for x in u0..u0 + 40 {
            frame.depth.data[y * w + x] = 0;
        }
    }
    let after = detect(&frame, &p).unwrap();
    assert!(after.rejected.occluded > 0, "{:?}", after.rejected);
    assert!(!after.candidates.is_empty(), "the rest of the edges still give candidates");
    for c in &after.candidates {
        let near = (c.pixel[0] - u).abs() < 25.0 && (c.pixel[1] - v).abs() < 25.0;
        assert!(!near, "candidate at pixel {:?} beside the missing depth at [{u}, {v}]", c.pixel);
    }
}

#[test]
fn a_camera_pose_looking_away_from_the_table_is_refused() {
    let scene = Scene { provide_mask: true, ..Scene::default() };
    let (mut frame, _) = scene.render().unwrap();
    let p = DetectParams::default();
    assert!(detect(&frame, &p).is_ok());
    // The same view, but posed looking up at 0.8 m: the table it sees would hang above it.
    let pose = frame.camera.pose.unwrap();
    frame.camera.pose = Some(wipinch_percept::Pose::from_rpy_deg(pose.position_m, [0.0, 0.0, 0.0]));
    let e = detect(&frame, &p).unwrap_err();
    assert!(matches!(e, wipinch_percept::Error::PoseAgainstTable { .. }), "{e}");
    assert!(e.to_string().contains("camera pose"), "{e}");
}
