//! A thin blade with a bevel slid under a strip's free edge along the table
//! (`shared/notes/jaw-insertion.md`, step (f)), and the bevel's inclined frictional face on its
//! own, each against a reference computed here.
//!
//! - A stiff block resting on the bevel (slope tan α) with μ > tan α stays exactly; with
//!   μ < tan α it slides down with the acceleration `g (sin α − μ cos α)` (the incline with
//!   Coulomb friction; backward Euler at constant force gives exactly `v_N = N h a`).
//! - The note's insertion condition 1: lifting a free edge by the blade's thickness t
//!   detaches `a = (24 EI t / q)^¼` and takes `V = q a / 2` (a heavy beam on a rigid table,
//!   clamped-free with touchdown at zero curvature, solved below); the wedge with friction
//!   needs the push `H = V tan(α + φj)`, and the edge climbs while the foot's friction holds
//!   that: `tan(α + φj)·a < 2·μt·L_f`.
//!
//! The strip is a flat handkerchief strip (tests' EI, Q) of length L_f lying free on the table,
//! its free edge facing the blade: the note's near foot, whose table friction `μt q L_f` is what
//! resists the push (what stands beyond the lift-off point, the wrinkle, is not on the table
//! and is not counted by the inequality). The blade moves at 1 cm/s along +x, its nose on the
//! table.

use crate::{EI, G, Q, settings};
use wipinch_sim::rod::Rod;
use wipinch_sim::{Floor, Plate, PlatePose, PlateShape, StepSettings, World};

/// The strip's thickness \[m\] (as the other tests' strips).
const T_STRIP: f64 = 3e-4;
/// The blade's thickness \[m\] (the note's 1 mm jaw).
const T_BLADE: f64 = 1e-3;
/// The blade's speed along +x \[m/s\].
const SPEED_M_S: f64 = 0.01;
/// The block tests' step \[s\]; failed steps are halved, down to `MIN_STEP_S`.
const MAX_STEP_S: f64 = 1e-3;
const MIN_STEP_S: f64 = 1e-8;

fn floor(mu: f64) -> Floor {
    Floor { mu_static: mu, mu_kinetic: mu, stribeck_m_s: 0.0 }
}

/// Steps `w` to `t_end_s`, the plate (if any) at `pose(t)`, halving a step that fails and
/// growing it back after each success. Returns the Newton iterations taken.
fn drive(
    w: &mut World,
    pose: impl Fn(f64) -> Vec<PlatePose>,
    t_end_s: f64,
    max_step_s: f64,
    s: &StepSettings,
    mut stop: impl FnMut(&World) -> bool,
) -> usize {
    let (mut h, mut newton) = (max_step_s, 0);
    while w.time_s() < t_end_s - 1e-12 {
        let h_try = h.min(t_end_s - w.time_s());
        match w.step_with_plates(h_try, &[], &pose(w.time_s() + h_try), s) {
            Ok(stats) => {
                newton += stats.newton_iterations;
                h = (2.0 * h).min(max_step_s);
                if stop(w) {
                    break;
                }
            }
            Err(e) => {
                h *= 0.5;
                assert!(h >= MIN_STEP_S, "t = {} s: {e}", w.time_s());
            }
        }
    }
    newton
}

/// A stiff 10 mm block lying along the bevel of a 20 mm-thick blade with slope `slope`, the
/// block's centreline `t/2` off the face, its lower end 50 mm up from the nose; the plate's
/// μ is `mu`. Returns the world and the bevel angle.
fn block_on_bevel(slope: f64, mu: f64) -> (World, f64) {
    let alpha = slope.atan();
    let (thick, length) = (0.02, 0.2);
    let nose_x = 0.5 * length;
    let segments = 10;
    let rod = Rod::uniform(segments, 0.01, Q / G, 1e3 * EI, 500.0);
    let ds = 0.01 / segments as f64;
    let half = 0.5 * T_STRIP;
    // The node-centre line: the face offset by t/2 along its normal (sin α, cos α).
    let z_at = |x: f64| half / alpha.cos() + (nose_x - x) * slope;
    let q = (0..=segments)
        .flat_map(|k| {
            let x = nose_x - 0.06 + k as f64 * ds * alpha.cos();
            [x, z_at(x)]
        })
        .collect();
    let mut w = World::new(rod, q, T_STRIP, G);
    w.set_floor(Some(floor(0.6)));
    let plate = Plate {
        length_m: length,
        mu_static: mu,
        mu_kinetic: mu,
        pose: PlatePose { center_x_m: 0.0, face_z_m: thick },
    };
    w.add_shaped_plate(plate, PlateShape { thickness_m: thick, bevel_rad: alpha })
        .expect("a valid shape");
    (w, alpha)
}

/// Along the bevel, down toward the nose: `(cos α, −sin α)`.
fn down_face(v: &[f64], k: usize, alpha: f64) -> f64 {
    v[2 * k] * alpha.cos() - v[2 * k + 1] * alpha.sin()
}

/// μ = 0.3 above the slope 0.2: the block stays where it was put, to round-off, for 0.2 s, and
/// the face's friction holds its weight's component along it within μ N.
#[test]
fn a_block_on_the_bevel_sticks_where_mu_exceeds_the_slope() {
    let (mut w, alpha) = block_on_bevel(0.2, 0.3);
    let q_start = w.positions().to_vec();
    let weight_n = Q * 0.01;
    let poses = w.plates().iter().map(|p| p.pose).collect::<Vec<_>>();
    drive(&mut w, |_| poses.clone(), 0.2, MAX_STEP_S, &settings(100), |_| false);
    let drift =
        (w.positions().iter().zip(&q_start)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-12, "the block moved by {drift:e} m");
    let f = w.node_forces();
    let normal: f64 = f.iter().map(|f| f.floor_normal_n).sum();
    let tangential: f64 = f.iter().map(|f| f.floor_tangential_n).sum();
    assert!(f.iter().all(|f| (f.floor_face_rad + alpha).abs() < 1e-15));
    assert!((normal - weight_n * alpha.cos()).abs() < 1e-6 * weight_n, "N = {normal:e} N");
    // Friction holds the weight's pull down the face (+u): T = −W sin α.
    assert!((tangential + weight_n * alpha.sin()).abs() < 1e-6 * weight_n, "T = {tangential:e}");
    let r = w.contact_residual();
    assert!(r.coulomb_n < 1e-12 && r.balance_n < 1e-9, "{r:?}");
}

/// μ = 0.1 below the slope 0.2: after N steps of h from rest the block slides down the face at
/// `N h g (sin α − μ cos α)` (backward Euler at constant force), every node, and the kinetic
/// friction is μ times the face's normal force.
#[test]
fn a_block_on_the_bevel_slides_at_g_sin_minus_mu_cos_where_mu_is_below_the_slope() {
    let (mu, slope) = (0.1, 0.2);
    let (mut w, alpha) = block_on_bevel(slope, mu);
    let poses = w.plates().iter().map(|p| p.pose).collect::<Vec<_>>();
    let steps = 100;
    let h = MAX_STEP_S;
    drive(&mut w, |_| poses.clone(), steps as f64 * h, h, &settings(100), |_| false);
    let a = G * (alpha.sin() - mu * alpha.cos());
    let expected = steps as f64 * h * a;
    for k in 0..w.positions().len() / 2 {
        let v = down_face(w.velocities(), k, alpha);
        assert!((v - expected).abs() < 1e-6 * expected, "node {k}: {v} vs {expected} m/s");
    }
    let f = w.node_forces();
    let normal: f64 = f.iter().map(|f| f.floor_normal_n).sum();
    let tangential: f64 = f.iter().map(|f| f.floor_tangential_n).sum();
    assert!((tangential + mu * normal).abs() < 1e-9 * normal, "T {tangential:e} N {normal:e}");
    let r = w.contact_residual();
    assert!(r.coulomb_n < 1e-12 && r.balance_n < 1e-9, "{r:?}");
}

/// One insertion: the jaw's μ and bevel angle, the table's μ, the strip's length L_f, its
/// segment length and the largest step.
#[derive(Debug, Clone, Copy)]
struct Insertion {
    mu_jaw: f64,
    bevel_rad: f64,
    mu_table: f64,
    strip_m: f64,
    segment_m: f64,
    max_step_s: f64,
}

impl Insertion {
    /// A handkerchief foot of length `strip_m` on a table of μ 0.6, 1 mm segments, 1 ms steps.
    fn new(mu_jaw: f64, bevel_rad: f64, strip_m: f64) -> Self {
        Self { mu_jaw, bevel_rad, mu_table: 0.6, strip_m, segment_m: 1e-3, max_step_s: 1e-3 }
    }
}

/// The note's steel blade: a 1:15 bevel.
fn steel_bevel_rad() -> f64 {
    (1.0f64 / 15.0).atan()
}

/// What the edge did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    /// The edge rode up the bevel onto the blade's top.
    SlidesUnder,
    /// The nose shoved the edge ahead along the table while it was still low on the bevel
    /// (below half its height): the note's condition 1 fails.
    Pushed,
    /// The edge rode half-way up the bevel or more, then the blade dragged the whole strip
    /// along before the edge reached the top: the note's step 2 (the drag on the part of the
    /// strip on the blade beats the table's friction on the rest).
    Carried,
}

/// The outcome of one insertion, with its cost.
#[derive(Debug, Clone, Copy)]
struct Inserted {
    verdict: Verdict,
    /// How high the edge's centre rose above its height on the table before the strip moved
    /// `MOVED_M` (or the edge reached the top), relative to the blade's thickness.
    edge_rise: f64,
    steps: usize,
    newton: usize,
}

impl Inserted {
    /// Whether the edge rode up the bevel — 90 % of its height — before the nose had
    /// shoved the strip `MOVED_M` ahead: the note's "the edge climbs instead of being shoved".
    fn climbed(&self) -> bool {
        self.edge_rise >= CLIMBED
    }
}

/// The strip has been shoved or carried once its edge has moved this far along +x \[m\].
const MOVED_M: f64 = 2e-3;
/// The fraction of the bevel's height the edge must ride up to count as climbing.
const CLIMBED: f64 = 0.9;

/// Slides the blade (1 mm thick, 60 mm long, its nose 0.5 mm before the edge on the table)
/// under the strip's edge at 1 cm/s, until the edge is on the blade's top or has moved
/// `MOVED_M` ahead.
fn insert(c: Insertion) -> Inserted {
    let half = 0.5 * T_STRIP;
    let segments = (c.strip_m / c.segment_m).round() as usize;
    let rod = Rod::uniform(segments, c.strip_m, Q / G, EI, 500.0);
    let ds = c.strip_m / segments as f64;
    let q = (0..=segments).flat_map(|k| [k as f64 * ds, half]).collect();
    let mut w = World::new(rod, q, T_STRIP, G);
    w.set_floor(Some(floor(c.mu_table)));
    let length = 0.06;
    let center0 = -5e-4 - 0.5 * length;
    let pose = move |t: f64| PlatePose { center_x_m: center0 + SPEED_M_S * t, face_z_m: T_BLADE };
    let plate =
        Plate { length_m: length, mu_static: c.mu_jaw, mu_kinetic: c.mu_jaw, pose: pose(0.0) };
    let shape = PlateShape { thickness_m: T_BLADE, bevel_rad: c.bevel_rad };
    w.add_shaped_plate(plate, shape).expect("a valid shape");
    // Long enough for the nose to reach the edge, pass under the bevel and 3 mm more.
    let run_m = T_BLADE / c.bevel_rad.tan();
    let t_end = (5e-4 + run_m + MOVED_M + 1e-3) / SPEED_M_S;
    let rise = |w: &World| (w.positions()[1] - half) / T_BLADE;
    let on_top = |w: &World| w.positions()[1] >= T_BLADE + half - 1e-9;
    let moved = |w: &World| w.positions()[0] >= MOVED_M;
    let (mut highest, mut steps) = (0.0_f64, 0);
    let newton = drive(
        &mut w,
        |t| vec![pose(t)],
        t_end,
        c.max_step_s,
        &settings(200),
        |w| {
            highest = highest.max(rise(w));
            steps += 1;
            let r = w.contact_residual();
            assert!(r.coulomb_n < 1e-10 && r.penetration_m < 1e-9 && r.balance_n < 1e-8, "{r:?}");
            on_top(w) || moved(w)
        },
    );
    let verdict = if on_top(&w) {
        Verdict::SlidesUnder
    } else {
        assert!(moved(&w), "the edge neither climbed nor moved: {:?}", &w.positions()[..4]);
        if highest >= 0.5 { Verdict::Carried } else { Verdict::Pushed }
    };
    Inserted { verdict, edge_rise: highest, steps, newton }
}

/// The note's detached length `a = (24 EI t / q)^¼` \[m\] for the blade's thickness: a
/// heavy beam on a rigid table lifted at its free end by t, touching down with zero slope and
/// curvature at `a` (`w(ξ) = −q ξ⁴/(24 EI) + q a ξ³/(12 EI)` from the touchdown, zero moment
/// at the end, `w(a) = q a⁴/(24 EI) = t`), lifted by the end force `V = q a / 2`.
fn detached_m() -> f64 {
    (24.0 * EI * T_BLADE / Q).powf(0.25)
}

/// The note's condition 1 read as a ratio: `tan(α + φj)·a / (2·μt·L_f)`, below 1 where the
/// edge climbs.
fn note_ratio(c: &Insertion) -> f64 {
    (c.bevel_rad + c.mu_jaw.atan()).tan() * detached_m() / (2.0 * c.mu_table * c.strip_m)
}

/// The μj where the edge stops climbing (see [`Inserted::climbed`]), by bisection between
/// `lo` (climbs) and `hi` (does not) to `tol`; with the runs' total Newton iterations.
fn boundary_mu(base: Insertion, mut lo: f64, mut hi: f64, tol: f64) -> (f64, usize) {
    let mut newton = 0;
    let mut climbs = |mu: f64| {
        let r = insert(Insertion { mu_jaw: mu, ..base });
        newton += r.newton;
        r.climbed()
    };
    assert!(climbs(lo) && !climbs(hi), "no boundary in [{lo}, {hi}]");
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if climbs(mid) { lo = mid } else { hi = mid }
    }
    (0.5 * (lo + hi), newton)
}

/// The note's steel blade (μj 0.3, 1:15) under a handkerchief foot: on a foot of 40 mm
/// (over twice the detached length a ≈ 18 mm, where the note's beam picture holds) the edge
/// rides up the bevel onto the blade, as the note's condition 1 says (ratio 0.41). On the
/// note's own 15 mm foot, shorter than a, the edge rides most of the way up the bevel too —
/// condition 1 holds — and then the blade drags the whole free foot along (the 15 mm bevel
/// carries most of its weight): the note's step 2, which "must be simulated" and which a
/// standing wrinkle, not modelled here, would resist.
#[test]
fn a_steel_blade_slides_under_a_handkerchief_edge() {
    let long = Insertion::new(0.3, steel_bevel_rad(), 0.04);
    assert!(note_ratio(&long) < 0.5);
    let r = insert(long);
    assert_eq!(r.verdict, Verdict::SlidesUnder, "{r:?}");
    let short = Insertion::new(0.3, steel_bevel_rad(), 0.015);
    let r = insert(short);
    assert_eq!(r.verdict, Verdict::Carried, "{r:?}");
    assert!(r.edge_rise > 0.8, "{r:?}");
}

/// The note's rubbery jaw (μj 0.6, 15°) at μt 0.6 on its 15 mm foot: the nose shoves the edge
/// ahead along the table (the edge rises less than a quarter of the bevel's height), as
/// condition 1 says (ratio 1.03).
#[test]
fn a_rubbery_jaw_pushes_a_handkerchief_edge_ahead() {
    let c = Insertion::new(0.6, 15f64.to_radians(), 0.015);
    assert!(note_ratio(&c) > 1.0);
    let r = insert(c);
    assert_eq!(r.verdict, Verdict::Pushed, "{r:?}");
    assert!(r.edge_rise < 0.25, "{r:?}");
}

/// The boundary of condition 1 in μj for a 15° bevel. On a 40 mm foot (L_f ≈ 2.2 a) the
/// simulator's boundary lies where the note's inequality puts it, within 8 % of its
/// left-hand side (measured: 3 %); on a 60 mm foot the edge climbs beyond the note's
/// boundary (the inequality is conservative: it never claims a climb the simulator refuses);
/// on the note's 15 mm foot, shorter than a, it is not: lifting the edge lifts most of the
/// foot off the table, whose friction then holds less than `μt q L_f`, and the edge is
/// pushed from well below the note's boundary.
#[test]
fn the_climb_boundary_lies_at_the_notes_inequality_on_a_long_foot() {
    let alpha = 15f64.to_radians();
    let at = |strip_m: f64| {
        let base = Insertion::new(0.0, alpha, strip_m);
        let (mu, newton) = boundary_mu(base, 0.05, 4.0, 0.01);
        let ratio = note_ratio(&Insertion { mu_jaw: mu, ..base });
        let note_mu = ((2.0 * base.mu_table * strip_m / detached_m()).atan() - alpha).tan();
        // (`--nocapture` prints the study's table: docs/studies/2026-12-24-blade-bevel.md.)
        println!(
            "L_f {:.0} mm: μj* {mu:.3} (note {note_mu:.3}), ratio {ratio:.3}, {newton} Newton",
            strip_m * 1e3
        );
        ratio
    };
    let ratio = at(0.04);
    assert!((ratio - 1.0).abs() < 0.08, "tan(α + φ*)·a / (2 μt L_f) = {ratio}");
    let long = at(0.06);
    assert!(long > 1.0, "60 mm: {long}");
    let short = at(0.015);
    assert!(short < 0.8, "15 mm: {short}");
}

/// The verdict and the boundary at two resolutions: 1 mm and 2 mm segments, 1 ms and 0.5 ms
/// largest steps. The boundary on the 40 mm foot moves by less than 2 % in μj.
#[test]
fn the_climb_boundary_converges_in_segments_and_steps() {
    let base = Insertion::new(0.0, 15f64.to_radians(), 0.04);
    let (fine, newton) = boundary_mu(base, 0.05, 4.0, 0.005);
    println!("1 mm, 1 ms: μj* {fine:.4}, {newton} Newton");
    for (name, c) in [
        ("2 mm, 1 ms", Insertion { segment_m: 2e-3, ..base }),
        ("1 mm, 0.5 ms", Insertion { max_step_s: 5e-4, ..base }),
    ] {
        let (mu, newton) = boundary_mu(c, 0.05, 4.0, 0.005);
        println!("{name}: μj* {mu:.4}, {newton} Newton");
        assert!((mu - fine).abs() < 0.02 * fine, "{name}: μj* {mu} vs {fine}");
    }
    // The verdicts of the note's two jaws at both resolutions.
    for c in [
        Insertion::new(0.3, steel_bevel_rad(), 0.04),
        Insertion::new(0.6, 15f64.to_radians(), 0.015),
    ] {
        let (a, b) = (insert(c), insert(Insertion { segment_m: 2e-3, max_step_s: 5e-4, ..c }));
        println!(
            "μj {}: {:?} / {:?}, edge rise {:.3} / {:.3}, {} / {} steps, {} / {} Newton",
            c.mu_jaw,
            a.verdict,
            b.verdict,
            a.edge_rise,
            b.edge_rise,
            a.steps,
            b.steps,
            a.newton,
            b.newton
        );
        assert_eq!(a.verdict, b.verdict);
    }
}

/// The note's step 2 on a free strip: the blade's friction drags the part of the strip on it,
/// `μj q s`, and the table holds the rest, `μt q (L − s)`; the strip moves once the drag wins,
/// at `s* = μt L / (μj + μt)` under it (quasi-static, a′ neglected), and is then carried
/// with that length on the blade. A 100 mm strip, μj 0.6 on a μt 0.3 table: s* = 33.3 mm; the
/// 1:15 bevel's 15 mm carry less than their weight's share of drag along x, so the onset comes
/// a little later. Checked within 3 mm (measured: 0.5 mm), and the strip carried 5 s later by
/// the blade's travel less that length (measured: 0.5 mm short).
#[test]
fn a_free_strip_is_carried_once_the_blade_under_it_drags_more_than_the_table_holds() {
    carried_by(T_BLADE);
}

/// The same on a flat blade (zero thickness, face at the table's height): the strip lay at
/// rest, so its nodes had no sliding direction when the blade came under them — which once left
/// them without any friction from it (the strip never moved).
#[test]
fn a_free_strip_is_carried_by_a_flat_blade_too() {
    carried_by(0.0);
}

/// A free strip carried by a blade `thickness_m` thick (with the steel bevel; 0: a flat plate).
fn carried_by(thickness_m: f64) {
    let (mu_j, mu_t, l) = (0.6, 0.3, 0.1);
    let half = 0.5 * T_STRIP;
    let rod = Rod::uniform(100, l, Q / G, EI, 500.0);
    let q = (0..=100).flat_map(|k| [k as f64 * l / 100.0, half]).collect();
    let mut w = World::new(rod, q, T_STRIP, G);
    w.set_floor(Some(floor(mu_t)));
    let (length, nose0) = (0.06, -5e-4);
    let pose = move |t: f64| PlatePose {
        center_x_m: nose0 - 0.5 * length + SPEED_M_S * t,
        face_z_m: thickness_m,
    };
    let plate = Plate { length_m: length, mu_static: mu_j, mu_kinetic: mu_j, pose: pose(0.0) };
    if thickness_m > 0.0 {
        let shape = PlateShape { thickness_m, bevel_rad: steel_bevel_rad() };
        w.add_shaped_plate(plate, shape).expect("a valid shape");
    } else {
        w.add_plate(plate);
    }
    let s_star = mu_t * l / (mu_j + mu_t);
    let mut onset = None;
    let t_end = 5.0;
    drive(
        &mut w,
        |t| vec![pose(t)],
        t_end,
        1e-3,
        &settings(200),
        |w| {
            // (Riding up the bevel moves the edge by µm: the onset is where it has moved
            // 0.5 mm, less that, as it moves with the blade from then on.)
            if onset.is_none() && w.positions()[0] > 5e-4 {
                onset = Some(nose0 + SPEED_M_S * w.time_s() - w.positions()[0]);
            }
            false
        },
    );
    let onset = onset.expect("the strip was carried");
    let carried = w.positions()[0];
    let expected = nose0 + SPEED_M_S * t_end - s_star;
    println!(
        "onset at s = {:.2} mm (s* {:.2}), carried {:.2} mm (expected {:.2})",
        onset * 1e3,
        s_star * 1e3,
        carried * 1e3,
        expected * 1e3
    );
    assert!((onset - s_star).abs() < 3e-3, "onset at s = {onset} m vs s* = {s_star} m");
    assert!((carried - expected).abs() < 3e-3, "carried {carried} m vs {expected} m");
}
