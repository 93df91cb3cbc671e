//! End-to-end detection on a 1280 × 720 frame (target ≤ 100 ms on one core).
//! Run: `cargo bench -p wipinch-percept`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wipinch_percept::synth::{Fold, Hole, Scene};
use wipinch_percept::{DepthImage, DetectParams, Frame, Mask, detect};

fn scene(depth_only: bool) -> Scene {
    Scene {
        width_px: 1280,
        height_px: 720,
        fx_px: 920.0,
        fy_px: 920.0,
        camera_tilt_deg: 10.0,
        cloth_rotation_deg: 20.0,
        thickness_mm: if depth_only { 3.0 } else { 0.3 },
        fold_height_mm: if depth_only { 6.0 } else { 3.0 },
        provide_mask: !depth_only,
        holes: vec![Hole { centre_m: [0.05, -0.06], radius_m: 0.03 }],
        fold: Some(Fold { corner: 1, leg_m: 0.12 }),
        missing_blobs: 6,
        ..Scene::default()
    }
}

fn bench(c: &mut Criterion) {
    let params = DetectParams::default();
    let mut g = c.benchmark_group("detect_1280x720");
    g.sample_size(20);
    let (with_mask, _) = scene(false).render().unwrap();
    g.bench_function("mask", |b| b.iter(|| detect(black_box(&with_mask), &params).unwrap()));
    let (depth_only, _) = scene(true).render().unwrap();
    g.bench_function("depth_only", |b| b.iter(|| detect(black_box(&depth_only), &params).unwrap()));
    // Files in, candidates out: decode the 16-bit depth PNG and the mask PNG, then detect.
    let depth_png = with_mask.depth.to_png().unwrap();
    let mask_png = with_mask.mask.as_ref().unwrap().to_png().unwrap();
    g.bench_function("mask_from_png", |b| {
        b.iter(|| {
            let depth = DepthImage::from_png(black_box(&depth_png)).unwrap();
            let mask = Mask::from_png(black_box(&mask_png)).unwrap();
            let frame = Frame::new(with_mask.camera, depth, Some(mask), None).unwrap();
            detect(&frame, &params).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
