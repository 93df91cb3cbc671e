//! Accuracy over generated scenes: edge position, direction, plane, available length, safety.

use wipinch_percept::synth::Scene;
use wipinch_percept::{DetectParams, detect};

#[test]
fn smoke_default_scene() {
    let scene = Scene::default();
    let (frame, truth) = scene.render().unwrap();
    let det = detect(&frame, &DetectParams::default()).unwrap();
    eprintln!("{} candidates, rejected {:?}, reason {:?}", det.candidates.len(), det.rejected, det.reason);
    eprintln!("plane {:?} truth n {:?}", det.plane_camera, truth.table_normal_camera);
    for c in det.candidates.iter().take(5) {
        let p = [c.point_m[0], c.point_m[1]];
        let n = truth.inward_normal(p);
        let ang = (c.direction[0] * n[0] + c.direction[1] * n[1]).clamp(-1.0, 1.0).acos().to_degrees();
        let ch = truth.strip_chord_m(p, [c.direction[0], c.direction[1]], 0.02, 41);
        eprintln!("{:?} dist {:.2} mm ang {:.2} avail {:.1} truth {:.1}", c.point_m, truth.edge_distance_m(p) * 1e3, ang, c.available_length_m * 1e3, ch * 1e3);
    }
}
