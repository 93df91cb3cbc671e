//! The motion classifier (the paper's §2) against synthetic scenes with ground-truth labels: every
//! class alone and in sequence, with marker noise σ = tolerance/5, plus invariances (rigid
//! motion, length unit, resampling) and the input formats.

use proptest::prelude::*;
use wipinch_mech::Error;
use wipinch_mech::taxonomy::{
    ClassifyParams, FingerTrack, Motion, PointCm, PointTrack, Recording, classify,
};

/// Tolerance used throughout \[cm\] (the default, 0.5 mm).
const TOL: f64 = 0.05;
/// Finger speed in the scenes [cm/s]: 10 mm/s, i.e. 4 δ per 0.2 s window.
const SPEED: f64 = 1.0;

/// splitmix64 with Box–Muller: a seeded, dependency-free normal generator.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// What the scene does during a phase; the label it must get.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Act {
    /// Nothing moves.
    Still,
    /// The object (rigid) and both fingers translate and rotate together: wiping slide.
    Push,
    /// Finger 0 drags its side of the cloth toward finger 1, which holds: wiping deformation.
    Drag,
    /// Both fingers slide over the object, which stays: path tracking.
    Slide,
    /// The fingers move at full speed, the object at half: slip while the object moves.
    Slip,
    /// Both fingers drag their part of the cloth away from point 5, which stays: the fingertip
    /// distance is kept (Eq. 5 holds) but the cloth deforms (Eq. 4 fails).
    Pull,
}

impl Act {
    fn truth(self) -> Motion {
        match self {
            Act::Still => Motion::Static,
            Act::Push => Motion::WipingSlide,
            Act::Drag | Act::Pull => Motion::WipingDeformation,
            Act::Slide => Motion::PathTracking,
            Act::Slip => Motion::Mixed,
        }
    }
}

/// A scene's true state: points 0, 1 = fingertips, 2, 3 = object points under them, 4 = object
/// point behind finger 0 (dragged with it), 5 = object point behind finger 1 (stays on a drag).
#[derive(Debug, Clone)]
struct Scene {
    times_s: Vec<f64>,
    points: Vec<Vec<PointCm>>,
    truth: Vec<Motion>,
    dimension: usize,
}

const TIP0: usize = 0;
const TIP1: usize = 1;
const OBJ0: usize = 2;
const OBJ1: usize = 3;
const BEHIND0: usize = 4;

/// Integrates the phases sample by sample at `rate_hz`, without noise. A sample's true label is
/// the phase that moved it there (sample 0: the first phase).
fn scene(phases: &[(Act, f64)], rate_hz: f64, dimension: usize) -> Scene {
    let dt = 1.0 / rate_hz;
    let z = |v: f64| if dimension == 3 { v } else { 0.0 };
    // Fingertip markers sit 0.5 mm above the cloth markers (they never coincide).
    let mut p: Vec<PointCm> = vec![
        [0.0, 0.0, z(0.05)],
        [6.0, 0.0, z(0.05)],
        [0.0, -0.05, 0.0],
        [6.0, -0.05, 0.0],
        [-2.0, 0.5, 0.0],
        [8.0, -0.5, 0.0],
    ];
    let mut sc = Scene {
        times_s: vec![0.0],
        points: vec![p.clone()],
        truth: vec![phases[0].0.truth()],
        dimension,
    };
    for &(act, duration) in phases {
        for _ in 0..(duration * rate_hz).round() as usize {
            step(&mut p, act, dt, dimension);
            sc.times_s.push(sc.times_s.len() as f64 * dt);
            sc.points.push(p.clone());
            sc.truth.push(act.truth());
        }
    }
    sc
}

fn step(p: &mut [PointCm], act: Act, dt: f64, dimension: usize) {
    let shift = |q: &mut PointCm, v: [f64; 3]| {
        for d in 0..3 {
            q[d] += v[d] * dt;
        }
    };
    let vz = if dimension == 3 { 0.3 } else { 0.0 };
    match act {
        Act::Still => {}
        Act::Push => {
            // Rigid: rotate about the centroid at 0.15 rad/s, translate at SPEED.
            let n = p.len() as f64;
            let c: Vec<f64> = (0..2).map(|d| p.iter().map(|q| q[d]).sum::<f64>() / n).collect();
            let (s, co) = (0.15 * dt).sin_cos();
            for q in p.iter_mut() {
                let (x, y) = (q[0] - c[0], q[1] - c[1]);
                q[0] = c[0] + co * x - s * y;
                q[1] = c[1] + s * x + co * y;
                shift(q, [SPEED * 0.8, SPEED * 0.6, vz]);
            }
        }
        Act::Drag => {
            let (a, b) = (p[OBJ0], p[OBJ1]);
            let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let v = [SPEED * (b[0] - a[0]) / l, SPEED * (b[1] - a[1]) / l, 0.0];
            for i in [TIP0, OBJ0, BEHIND0] {
                shift(&mut p[i], v);
            }
        }
        Act::Slide => {
            for i in [TIP0, TIP1] {
                shift(&mut p[i], [0.0, SPEED, vz]);
            }
        }
        Act::Pull => {
            for q in &mut p[..BEHIND0 + 1] {
                shift(q, [-SPEED, 0.0, 0.0]);
            }
        }
        Act::Slip => {
            for (i, q) in p.iter_mut().enumerate() {
                let f = if i == TIP0 || i == TIP1 { 1.0 } else { 0.5 };
                shift(q, [SPEED * f, 0.0, 0.0]);
            }
        }
    }
}

/// The scene as the classifier sees it, with independent N(0, σ²) noise on every coordinate.
fn record(sc: &Scene, sigma: f64, seed: u64) -> Recording {
    let mut rng = Rng(seed);
    let dims = sc.dimension;
    let mut noisy = |i: usize| -> Vec<PointCm> {
        sc.points
            .iter()
            .map(|ps| {
                let mut q = ps[i];
                for c in q.iter_mut().take(dims) {
                    *c += sigma * rng.normal();
                }
                q
            })
            .collect()
    };
    let finger = |name: &str, tip: Vec<PointCm>, object: Vec<PointCm>| FingerTrack {
        name: name.into(),
        tip_cm: tip,
        object_cm: object,
        floor_cm: None,
        in_contact: None,
    };
    let (t0, t1, o0, o1) = (noisy(TIP0), noisy(TIP1), noisy(OBJ0), noisy(OBJ1));
    let extras = (BEHIND0..sc.points[0].len())
        .map(|i| PointTrack { name: format!("pt{i}"), track_cm: noisy(i) })
        .collect();
    Recording {
        times_s: sc.times_s.clone(),
        dimension: dims,
        fingers: vec![finger("0", t0, o0), finger("1", t1, o1)],
        object_points: extras,
        phases: None,
    }
}

/// (label, first sample) of each run of equal labels.
fn runs(labels: &[Motion]) -> Vec<(Motion, usize)> {
    let mut out: Vec<(Motion, usize)> = Vec::new();
    for (k, &m) in labels.iter().enumerate() {
        if out.last().is_none_or(|r| r.0 != m) {
            out.push((m, k));
        }
    }
    out
}

/// Checks ≥ 99 % per-sample accuracy, the same segment sequence as the truth and every
/// boundary within two samples.
fn check(sc: &Scene, rec: &Recording, what: &str) {
    let c = classify(rec, &ClassifyParams::default()).expect("valid recording");
    let labels = c.labels();
    assert_eq!(labels.len(), sc.truth.len());
    let right = labels.iter().zip(&sc.truth).filter(|(a, b)| a == b).count();
    let accuracy = right as f64 / labels.len() as f64;
    let got: Vec<(Motion, usize)> = c.segments.iter().map(|s| (s.motion, s.first_sample)).collect();
    let want = runs(&sc.truth);
    assert!(accuracy >= 0.99, "{what}: accuracy {accuracy:.4}\n got {got:?}\nwant {want:?}");
    assert_eq!(
        got.iter().map(|g| g.0).collect::<Vec<_>>(),
        want.iter().map(|w| w.0).collect::<Vec<_>>(),
        "{what}: segment sequence\n got {got:?}\nwant {want:?}"
    );
    for (g, w) in got.iter().zip(&want) {
        assert!(g.1.abs_diff(w.1) <= 2, "{what}: boundary {g:?} vs truth {w:?}");
    }
}

fn check_noisy(phases: &[(Act, f64)], what: &str) {
    for dimension in [2, 3] {
        let sc = scene(phases, 100.0, dimension);
        for seed in 0..12 {
            check(
                &sc,
                &record(&sc, TOL / 5.0, seed),
                &format!("{what}, {dimension}-D, seed {seed}"),
            );
        }
    }
}

#[test]
fn static_scene_is_static() {
    check_noisy(&[(Act::Still, 2.0)], "static");
}

#[test]
fn rigid_rectangle_pushed_by_two_fingers_is_wiping_slide() {
    check_noisy(&[(Act::Still, 0.5), (Act::Push, 1.5), (Act::Still, 0.5)], "push");
}

#[test]
fn one_finger_dragging_the_cloth_is_wiping_deformation() {
    check_noisy(&[(Act::Still, 0.5), (Act::Drag, 1.5), (Act::Still, 0.5)], "drag");
}

#[test]
fn deformation_away_from_the_fingers_is_seen_by_eq_4_not_eq_5() {
    check_noisy(&[(Act::Still, 0.5), (Act::Pull, 1.5), (Act::Still, 0.5)], "pull");
}

#[test]
fn fingers_sliding_over_a_still_object_is_path_tracking() {
    check_noisy(&[(Act::Still, 0.5), (Act::Slide, 1.5), (Act::Still, 0.5)], "slide");
}

#[test]
fn slip_while_the_object_moves_is_mixed() {
    check_noisy(&[(Act::Still, 0.5), (Act::Slip, 1.5), (Act::Still, 0.5)], "slip");
}

/// Every transition between moving classes, including wiping slide → wiping deformation.
const SEQUENCE: [(Act, f64); 9] = [
    (Act::Still, 0.5),
    (Act::Drag, 1.0),
    (Act::Still, 0.6),
    (Act::Slide, 0.8),
    (Act::Push, 1.0),
    (Act::Drag, 0.7),
    (Act::Slip, 0.8),
    (Act::Slide, 0.6),
    (Act::Still, 0.5),
];

#[test]
fn sequence_of_motions_is_segmented_at_the_true_boundaries() {
    check_noisy(&SEQUENCE, "sequence");
}

#[test]
fn blips_shorter_than_the_min_duration_do_not_split_segments() {
    // A 50 ms slide inside a static stretch (5 samples < D = 0.2 s) is merged away.
    let sc = scene(&[(Act::Still, 1.0), (Act::Slide, 0.05), (Act::Still, 1.0)], 100.0, 2);
    let c = classify(&record(&sc, TOL / 5.0, 7), &ClassifyParams::default()).unwrap();
    let motions: Vec<Motion> = c.segments.iter().map(|s| s.motion).collect();
    assert_eq!(motions, [Motion::Static]);
}

#[test]
fn evidence_reports_the_drag_and_the_tolerance_decides() {
    // Noise-free drag of 1.5 s at 10 mm/s: net object/floor displacement = 15 mm, the distance
    // between the fingers' object points shrinks by 15 mm, fingertip distance too (Eq. 5).
    let sc = scene(&[(Act::Still, 0.5), (Act::Drag, 1.5), (Act::Still, 0.5)], 100.0, 2);
    let c = classify(&record(&sc, 0.0, 0), &ClassifyParams::default()).unwrap();
    let drag = &c.segments[1];
    assert_eq!(drag.motion, Motion::WipingDeformation);
    let net = drag.evidence.net;
    assert!((net.floor_displacement.unwrap().0 - 1.5).abs() < 1e-9, "{net:?}");
    assert!((net.tip_distance_change.unwrap().0 - 1.5).abs() < 1e-9, "{net:?}");
    assert!(net.slip.unwrap().0 < 1e-9);
    // Windowed: 10 mm/s over D = 0.2 s = 2 mm.
    let w = drag.evidence.window;
    assert!((w.floor_displacement.unwrap().0 - 0.2).abs() < 1e-9, "{w:?}");
    assert!(c.segments[0].evidence.window.floor_displacement.unwrap().0 < 1e-12);
    // The same motion at 2 mm/s (below δ/D = 2.5 mm/s) is static; with δ = 0.2 mm it is not.
    let slow =
        Recording { times_s: sc.times_s.iter().map(|t| t * 5.0).collect(), ..record(&sc, 0.0, 0) };
    let c = classify(&slow, &ClassifyParams::default()).unwrap();
    assert_eq!(c.segments.len(), 1);
    assert_eq!(c.segments[0].motion, Motion::Static);
    let fine = ClassifyParams { tolerance: wipinch_mech::units::Cm(0.02), ..Default::default() };
    let c = classify(&slow, &fine).unwrap();
    assert_eq!(c.segments[1].motion, Motion::WipingDeformation);
}

#[test]
fn contact_flags_exclude_lifted_fingers_from_the_slip_test() {
    // Fingers move in the air above a still object: path tracking by the points alone, static
    // once the recording says they are not in contact.
    let sc = scene(&[(Act::Still, 0.5), (Act::Slide, 1.0), (Act::Still, 0.5)], 100.0, 2);
    let mut rec = record(&sc, 0.0, 0);
    let c = classify(&rec, &ClassifyParams::default()).unwrap();
    assert_eq!(c.segments[1].motion, Motion::PathTracking);
    for f in &mut rec.fingers {
        f.in_contact = Some(vec![false; rec.times_s.len()]);
    }
    let c = classify(&rec, &ClassifyParams::default()).unwrap();
    assert_eq!(c.labels(), vec![Motion::Static; rec.times_s.len()]);
    assert_eq!(c.segments[0].evidence.window.slip, None);
}

#[test]
fn one_finger_without_extra_points_is_rejected() {
    let sc = scene(&[(Act::Still, 0.5)], 100.0, 2);
    let mut rec = record(&sc, 0.0, 0);
    rec.fingers.truncate(1);
    rec.object_points.clear();
    let err = classify(&rec, &ClassifyParams::default()).unwrap_err();
    assert!(matches!(err, Error::TooFewObjectPoints { fingers: 1, extra: 0 }), "{err}");
    assert!(err.to_string().contains("at least two"), "{err}");
    // One finger plus an extra object point is enough.
    let sc2 = scene(&[(Act::Still, 0.5)], 100.0, 2);
    let mut rec = record(&sc2, 0.0, 0);
    rec.fingers.truncate(1);
    rec.object_points.truncate(1);
    assert!(classify(&rec, &ClassifyParams::default()).is_ok());
}

// ---- invariances -------------------------------------------------------------------------------

fn labels(rec: &Recording) -> Vec<Motion> {
    classify(rec, &ClassifyParams::default()).unwrap().labels()
}

fn map_points(rec: &Recording, f: impl Fn(&PointCm) -> PointCm) -> Recording {
    let m = |v: &[PointCm]| v.iter().map(&f).collect::<Vec<_>>();
    let mut out = rec.clone();
    for g in &mut out.fingers {
        g.tip_cm = m(&g.tip_cm);
        g.object_cm = m(&g.object_cm);
    }
    for p in &mut out.object_points {
        p.track_cm = m(&p.track_cm);
    }
    out
}

/// The rotation about unit axis `u` by `angle` (Rodrigues).
fn rotation(u: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let k = 1.0 - c;
    [
        [c + u[0] * u[0] * k, u[0] * u[1] * k - u[2] * s, u[0] * u[2] * k + u[1] * s],
        [u[1] * u[0] * k + u[2] * s, c + u[1] * u[1] * k, u[1] * u[2] * k - u[0] * s],
        [u[2] * u[0] * k - u[1] * s, u[2] * u[1] * k + u[0] * s, c + u[2] * u[2] * k],
    ]
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5EED),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(16))]

    #[test]
    fn labels_are_invariant_under_rigid_motion(
        dimension in 2usize..=3, seed in 0u64..1000,
        angle in -3.1f64..3.1, ax in -1.0f64..1.0, ay in -1.0f64..1.0,
        tx in -100.0f64..100.0, ty in -100.0f64..100.0, tz in -100.0f64..100.0,
    ) {
        let sc = scene(&SEQUENCE, 100.0, dimension);
        let rec = record(&sc, TOL / 5.0, seed);
        let (u, t) = if dimension == 3 {
            let n = (ax * ax + ay * ay + 1.0).sqrt();
            ([ax / n, ay / n, 1.0 / n], [tx, ty, tz])
        } else {
            ([0.0, 0.0, 1.0], [tx, ty, 0.0])
        };
        let r = rotation(u, angle);
        let moved = map_points(&rec, |p| {
            let mut q = t;
            for (i, row) in r.iter().enumerate() {
                q[i] += row[0] * p[0] + row[1] * p[1] + row[2] * p[2];
            }
            q
        });
        prop_assert_eq!(labels(&rec), labels(&moved));
    }

    #[test]
    fn labels_are_invariant_under_a_change_of_length_unit(
        dimension in 2usize..=3, seed in 0u64..1000, unit in 0usize..3,
    ) {
        // The same recording written as CSV in mm and in another unit, read back.
        let sc = scene(&SEQUENCE, 100.0, dimension);
        let rec = record(&sc, TOL / 5.0, seed);
        let (name, per_cm) = [("cm", 1.0), ("m", 0.01), ("mm", 10.0)][unit];
        let a = Recording::parse(&to_csv(&rec, "mm", 10.0), None).unwrap();
        let b = Recording::parse(&to_csv(&rec, name, per_cm), None).unwrap();
        prop_assert_eq!(labels(&a), labels(&b));
        prop_assert_eq!(labels(&a), labels(&rec));
    }

    #[test]
    fn labels_are_invariant_under_resampling(
        dimension in 2usize..=3, seed in 0u64..1000, rate in 60.0f64..250.0, offset in 0.0f64..1.0,
    ) {
        // The noisy 100 Hz recording, linearly interpolated onto another clock; compared with the
        // original's labels away from the true boundaries (a resampled boundary moves by up to a
        // sample of either clock).
        let sc = scene(&SEQUENCE, 100.0, dimension);
        let rec = record(&sc, TOL / 5.0, seed);
        let orig = classify(&rec, &ClassifyParams::default()).unwrap();
        let t_end = *rec.times_s.last().unwrap();
        let times: Vec<f64> = (0..)
            .map(|k| (k as f64 + offset) / rate)
            .take_while(|&t| t <= t_end)
            .collect();
        let resampled = resample(&rec, &times);
        let new = classify(&resampled, &ClassifyParams::default()).unwrap();
        let label_at = |c: &wipinch_mech::taxonomy::Classification, t: f64| {
            c.segments.iter().rev().find(|s| s.t_start_s <= t).map(|s| s.motion).unwrap()
        };
        let margin = 3.0 / 100.0 + 2.0 / rate;
        let bounds: Vec<f64> = runs(&sc.truth).iter().skip(1).map(|r| sc.times_s[r.1]).collect();
        let mut compared = 0;
        for &t in &times {
            if bounds.iter().all(|b| (t - b).abs() > margin) {
                prop_assert_eq!(label_at(&orig, t), label_at(&new, t), "t = {}", t);
                compared += 1;
            }
        }
        prop_assert!(compared > times.len() / 2);
        let seq = |c: &wipinch_mech::taxonomy::Classification| c.segments.iter().map(|s| s.motion).collect::<Vec<_>>();
        prop_assert_eq!(seq(&orig), seq(&new));
    }
}

fn resample(rec: &Recording, times: &[f64]) -> Recording {
    let interp = |track: &[PointCm]| -> Vec<PointCm> {
        times
            .iter()
            .map(|&t| {
                let k = rec.times_s.partition_point(|&x| x <= t).clamp(1, rec.times_s.len() - 1);
                let (t0, t1) = (rec.times_s[k - 1], rec.times_s[k]);
                let w = (t - t0) / (t1 - t0);
                let (a, b) = (track[k - 1], track[k]);
                [0, 1, 2].map(|d| a[d] + w * (b[d] - a[d]))
            })
            .collect()
    };
    let mut out = rec.clone();
    out.times_s = times.to_vec();
    for g in &mut out.fingers {
        g.tip_cm = interp(&g.tip_cm);
        g.object_cm = interp(&g.object_cm);
    }
    for p in &mut out.object_points {
        p.track_cm = interp(&p.track_cm);
    }
    out
}

// ---- input formats -----------------------------------------------------------------------------

/// Writes a recording in the CSV format, coordinates in `unit` (`per_cm` of them per cm).
fn to_csv(rec: &Recording, unit: &str, per_cm: f64) -> String {
    let axes = &["x", "y", "z"][..rec.dimension];
    let mut cols: Vec<(String, &[PointCm])> = Vec::new();
    for (i, f) in rec.fingers.iter().enumerate() {
        cols.push((format!("tip{i}"), &f.tip_cm));
        cols.push((format!("obj{i}"), &f.object_cm));
    }
    for (k, p) in rec.object_points.iter().enumerate() {
        cols.push((format!("pt{k}"), &p.track_cm));
    }
    let mut s = String::from("# synthetic scene\nt_s");
    for (name, _) in &cols {
        for a in axes {
            s += &format!(",{name}_{a}_{unit}");
        }
    }
    s.push('\n');
    for (k, t) in rec.times_s.iter().enumerate() {
        s += &format!("{t}");
        for (_, track) in &cols {
            for d in 0..rec.dimension {
                s += &format!(",{}", track[k][d] * per_cm);
            }
        }
        s.push('\n');
    }
    s
}

fn example(name: &str) -> String {
    let path = format!("{}/examples-data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn shipped_examples_classify_as_designed_and_agree() {
    // The example is a press (0.5 s), a 30 mm wipe by finger 0 at 20 mm/s (1.5 s) and a hold
    // (0.5 s), tracked at 100 Hz with 0.1 mm noise (examples-data/README.md).
    let csv = Recording::parse(&example("wipe.csv"), Some("wipe.csv")).unwrap();
    let json = Recording::parse(&example("wipe.json"), Some("wipe.json")).unwrap();
    for rec in [&csv, &json] {
        let c = classify(rec, &ClassifyParams::default()).unwrap();
        let got: Vec<(Motion, usize)> =
            c.segments.iter().map(|s| (s.motion, s.first_sample)).collect();
        assert_eq!(got.len(), 3, "{got:?}");
        assert_eq!(
            got.iter().map(|g| g.0).collect::<Vec<_>>(),
            [Motion::Static, Motion::WipingDeformation, Motion::Static]
        );
        assert!(got[1].1.abs_diff(51) <= 2 && got[2].1.abs_diff(201) <= 2, "{got:?}");
        let net = c.segments[1].evidence.net;
        assert!((net.floor_displacement.unwrap().0 - 3.0).abs() < 0.03, "{net:?}");
    }
    assert_eq!(labels(&csv), labels(&json));
}

#[test]
fn bad_inputs_name_the_row_or_field() {
    let err = |text: &str| Recording::parse(text, Some("x")).unwrap_err().to_string();
    let head =
        "t_s,tip0_x_mm,tip0_y_mm,obj0_x_mm,obj0_y_mm,tip1_x_mm,tip1_y_mm,obj1_x_mm,obj1_y_mm\n";
    let row = |t: &str, v: &str| format!("{t},0,0,0,{v},60,0,60,0\n");
    let ok = format!("{head}{}{}", row("0", "0"), row("0.01", "0"));
    assert!(Recording::parse(&ok, None).is_ok());

    let e = err(&format!("{head}{}{}", row("0", "0"), row("0.01", "NaN")));
    assert!(e.contains("line 3, column `obj0_y_mm`") && e.contains("finite"), "{e}");
    let e = err(&format!("{head}{}{}", row("0.02", "0"), row("0.01", "0")));
    assert!(e.contains("line 3, column `t_s`") && e.contains("increase"), "{e}");
    let e = err(&format!("{}{}", head.replace(",obj1_y_mm", ""), "0,0,0,0,0,60,0,60\n"));
    assert!(e.contains("`obj1_y_mm`"), "{e}");
    let e = err(&format!("{head}0,0,0\n"));
    assert!(e.contains("line 2") && e.contains("3 fields"), "{e}");
    let e = err(&head.replace("tip1_x_mm", "tip1_x_in"));
    assert!(e.contains("`tip1_x_in` is not a known column"), "{e}");
    let e = err(&head.replace("t_s,", "time,"));
    assert!(e.contains("`time` is not a known column"), "{e}");
    let e = err(&format!("{head}{}", row("0", "0")));
    assert!(e.contains("t_s") && e.contains("at least 2"), "{e}");
    let one = "t_s,tip0_x_mm,tip0_y_mm,obj0_x_mm,obj0_y_mm\n0,0,0,0,0\n0.01,0,0,0,0\n";
    assert!(err(one).contains("at least two"));

    let json = |fingers: &str| {
        format!(
            r#"{{"format":"wipinch-tracks","version":1,"length_unit":"mm","t_s":[0,0.01],"fingers":[{fingers}]}}"#
        )
    };
    let f = r#"{"tip":[[0,0],[0,0]],"object":[[0,0],[0,0]]}"#;
    assert!(Recording::parse(&json(&format!("{f},{f}")), None).is_ok());
    let e = err(&json(&format!(r#"{f},{{"tip":[[0,0]],"object":[[0,0],[0,0]]}}"#)));
    assert!(e.contains("fingers[1].tip has 1 samples but t_s has 2"), "{e}");
    let e = err(&json(&format!(r#"{f},{{"tip":[[0,0],[0,0,0]],"object":[[0,0],[0,0]]}}"#)));
    assert!(e.contains("fingers[1].tip[1] has 3 coordinates"), "{e}");
    let e = err(&json(&format!(r#"{f},{{"tip":[[0,0],[0,0]],"objekt":[[0,0],[0,0]]}}"#)));
    assert!(e.contains("unknown field `objekt`"), "{e}");
    let e = err(&json(f).replace("\"mm\"", "\"in\""));
    assert!(e.contains("\"length_unit\" = \"in\"") && e.contains("\"mm\""), "{e}");
    let e = err(r#"{"format":"other"}"#);
    assert!(e.contains("\"format\" = \"other\"") && e.contains("wipinch-run"), "{e}");
    let e = err(&json(&format!("{f},{f}")).replace("[0,0.01]", "[0.01,0.01]"));
    assert!(e.contains("t_s[1]") && e.contains("increase"), "{e}");
}
