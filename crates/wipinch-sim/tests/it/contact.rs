//! The contact residual a run reports (how far its contact forces are from Coulomb's law and
//! from pushing-only surfaces) against a recomputation from the run file's step records alone:
//! per-node contact states and forces, and the pads' motion between steps.

use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::{
    ContactResidual, ContactState, PadControl, Record, RunFile, Scenario, SimParams, StepError, run,
};

/// Coulomb's law holds where the excess is at most this fraction of the interface's capacity
/// μ_s N plus [`ABS_N`]; a surface pushes only where its normal force is at least −[`ABS_N`]
/// (the contact issue's tolerances: the solver's force tolerance is 1e-9 N).
const REL: f64 = 1e-6;
const ABS_N: f64 = 1e-9;
/// No node may be deeper than this inside the floor or a pad \[m\] (1 nm: round-off of the
/// bounds the solver holds nodes at).
const PENETRATION_M: f64 = 1e-9;

/// One step recomputed: its residual, and the largest amount by which an interface breaks
/// the tolerances \[N\] (≤ 0 when all hold).
struct Recomputed {
    residual: ContactResidual,
    beyond_tolerance_n: f64,
}

/// Recomputes every step's residual from the records: an interface sticks where the node's
/// state names it, or the other surface when both move together (the pad did not move
/// sideways over the step); every other interface in contact slides. A pad's side and top
/// faces are frictionless and push away from the pad. A node penetrates where it is below the
/// floor's `t/2` or inside a pad's rectangle grown by `t/2` (as deep as the nearest face).
fn recompute(run: &RunFile) -> Vec<Recomputed> {
    let sc = &run.scenario;
    let (mu2_s, mu2_k) = (sc.fabric.mu2_floor.0, sc.mu2_kinetic().0);
    let (mu1_s, mu1_k) = (sc.fabric.mu1_pad.0, sc.mu1_kinetic().0);
    let half_pad = 0.5 * sc.fingers.pad_length.m();
    let pad_height = sc.fingers.pad_height.m();
    let half_t = 0.5 * sc.thickness().m();
    // An adhering pad may pull a node up to the adhesion over its Voronoi length, and its
    // friction acts on the normal force plus that capacity (Derjaguin).
    let adhesion_n_per_m = sc.fingers.pad_adhesion.0 * sc.fabric.fabric.width.m();
    let steps: Vec<_> = run.steps().collect();
    let mut out = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        let moved = |p: usize| i > 0 && steps[i - 1].pads[p].center_m[0] != s.pads[p].center_m[0];
        let mut r = ContactResidual::default();
        let mut beyond = f64::NEG_INFINITY;
        // Each pad's push: the pushing pad forces of the nodes under its face.
        let mut push = vec![0.0; s.pads.len()];
        for (k, state) in s.contacts.iter().enumerate() {
            let x = s.nodes_m[k][0];
            let near = |p: usize| (x - s.pads[p].center_m[0]).abs();
            let pad = (0..s.pads.len()).find(|&p| near(p) <= half_pad + half_t + 1e-12);
            if let Some(p) = pad {
                push[p] += s.pad_forces_n[k][0].max(0.0);
            }
            let [fx, fz] = s.face_forces_n[k];
            if fx != 0.0 {
                let p = (0..s.pads.len()).min_by(|&a, &b| near(a).total_cmp(&near(b))).unwrap();
                let push = fx * (x - s.pads[p].center_m[0]).signum();
                r.pull_n = r.pull_n.max(-push);
                beyond = beyond.max(-push - ABS_N);
            }
            r.pull_n = r.pull_n.max(-fz);
            beyond = beyond.max(-fz - ABS_N);
            let together = pad.is_some_and(|p| !moved(p));
            let under_pad = matches!(state, ContactState::PadStick | ContactState::PadSlip)
                || s.pad_forces_n[k] != [0.0, 0.0];
            let on_floor = *state != ContactState::Free
                && (matches!(state, ContactState::FloorStick | ContactState::FloorSlip)
                    || s.floor_forces_n[k] != [0.0, 0.0]);
            let (floor_sticks, pad_sticks) = match state {
                ContactState::FloorStick => (true, under_pad && together),
                ContactState::PadStick => (on_floor && together, true),
                _ => (false, false),
            };
            let last = s.nodes_m.len() - 1;
            let ds = sc.strip.length.m() / last as f64;
            let voronoi = if k == 0 || k == last { 0.5 * ds } else { ds };
            let capacity = adhesion_n_per_m * voronoi;
            for (present, sticks, [n, t], mu_s, mu_k, adhesion) in [
                (on_floor, floor_sticks, s.floor_forces_n[k], mu2_s, mu2_k, 0.0),
                (under_pad, pad_sticks, s.pad_forces_n[k], mu1_s, mu1_k, capacity),
            ] {
                if !present {
                    continue;
                }
                let n = n + adhesion;
                r.pull_n = r.pull_n.max(-n);
                beyond = beyond.max(-n - ABS_N);
                let n = n.max(0.0);
                let mut excess = (t.abs() - mu_s * n).max(0.0);
                if !sticks {
                    excess = excess.max((t.abs() - mu_k * n).abs());
                }
                r.coulomb_n = r.coulomb_n.max(excess);
                beyond = beyond.max(excess - REL * mu_s * n - ABS_N);
                if n > 0.0 {
                    r.coulomb_rel = r.coulomb_rel.max(excess / (mu_s * n));
                }
            }
        }
        for node in &s.nodes_m {
            r.penetration_m = r.penetration_m.max(half_t - node[1]);
            for pad in &s.pads {
                let face = match pad.control {
                    _ if pad_height == 0.0 => continue,
                    PadControl::Force { .. } => 2.0 * half_t,
                    PadControl::Position => pad.center_m[1],
                    PadControl::Away => continue,
                };
                let depth = (node[1] - (face - half_t))
                    .min(face + pad_height + half_t - node[1])
                    .min(half_pad + half_t - (node[0] - pad.center_m[0]).abs());
                r.penetration_m = r.penetration_m.max(depth);
            }
        }
        let ds = sc.strip.length.m() / (s.nodes_m.len() - 1) as f64;
        let least = least_self_distance_m(&s.nodes_m, std::f64::consts::PI * 2.0 * half_t, ds);
        r.self_overlap_m = (2.0 * half_t - least).max(0.0);
        // A pressing pad's push beyond its force (and the split's tolerance, 1e-6 of it).
        for (pad, &push) in s.pads.iter().zip(&push) {
            let PadControl::Force { press_n } = pad.control else { continue };
            if push - press_n > 1e-6 * press_n {
                r.overpress_n = r.overpress_n.max(push - press_n);
            }
        }
        out.push(Recomputed { residual: r, beyond_tolerance_n: beyond });
    }
    out
}

/// The distance between segments `a0–a1` and `b0–b1` \[m\]: 0 when they cross, else the least
/// distance from an end of one to the other (in the plane the closest points of two segments
/// that do not cross include an end).
fn segment_distance(a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]) -> f64 {
    let cross = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| {
        (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
    };
    let (d1, d2) = (cross(b0, b1, a0), cross(b0, b1, a1));
    let (d3, d4) = (cross(a0, a1, b0), cross(a0, a1, b1));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    let to_segment = |p: [f64; 2], s0: [f64; 2], s1: [f64; 2]| {
        let (ex, ez) = (s1[0] - s0[0], s1[1] - s0[1]);
        let t = (((p[0] - s0[0]) * ex + (p[1] - s0[1]) * ez) / (ex * ex + ez * ez)).clamp(0.0, 1.0);
        (p[0] - s0[0] - t * ex).hypot(p[1] - s0[1] - t * ez)
    };
    to_segment(a0, b0, b1)
        .min(to_segment(a1, b0, b1))
        .min(to_segment(b0, a0, a1))
        .min(to_segment(b1, a0, a1))
}

/// The least distance between the centrelines of two segments (of length `ds`) of the strip at
/// `nodes` that are more than `arc_m` apart along it \[m\] (the strip's faces overlap where it
/// is below `t`).
pub(crate) fn least_self_distance_m(nodes: &[[f64; 2]], arc_m: f64, ds: f64) -> f64 {
    // Segments i and j have j − i − 1 segments between them.
    let gap = (arc_m / ds).floor() as usize + 2;
    let mut least = f64::INFINITY;
    for i in 0..nodes.len() - 1 {
        let (a0, a1) = (nodes[i], nodes[i + 1]);
        for j in i + gap..nodes.len() - 1 {
            let (b0, b1) = (nodes[j], nodes[j + 1]);
            // Bounding boxes further apart than the least distance so far cannot lower it.
            let apart = |c: usize| {
                (b0[c].min(b1[c]) - a0[c].max(a1[c])).max(a0[c].min(a1[c]) - b0[c].max(b1[c]))
            };
            if apart(0) < least && apart(1) < least {
                least = least.min(segment_distance(a0, a1, b0, b1));
            }
        }
    }
    least
}

fn scenario(fabric: &str, strip_cm: f64, travel_cm: f64, mu2: Option<f64>) -> Scenario {
    let mut sc = Scenario {
        fabric: Catalogue::embedded().get(fabric).unwrap().clone(),
        ..Scenario::default()
    };
    if let Some(mu2) = mu2 {
        sc.fabric.mu2_floor = Mu(mu2);
    }
    sc.strip.length = Cm(strip_cm);
    sc.strip.segment_length = Mm(2.0);
    sc.fingers.travel = Cm(travel_cm);
    sc
}

/// The residual every step reports is the one its recorded forces have, and the outcome's is the
/// largest of them — so a user (and the contact issue's tests) can read from a run file whether
/// the physics held. The stiff strip (K′ × 100) lifts the holding fingertip's edge harder than
/// the fingertip's weight in the wipe: its over-press must be reported (and is, recomputed).
#[test]
fn reported_contact_residuals_match_a_recomputation_from_the_run_file() {
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    let mut stiff = scenario("handkerchief", 15.0, 2.0, None);
    stiff.fabric.fabric.bending_rigidity.0 *= 100.0;
    for (sc, lifts) in [
        (scenario("handkerchief", 10.0, 3.0, None), false),
        (scenario("handkerchief", 15.0, 2.0, Some(0.5)), false),
        (scenario("polyester", 20.0, 1.0, None), false),
        (stiff, true),
    ] {
        let r = run(&sc, &params).unwrap();
        let recomputed = recompute(&r);
        let mut largest = ContactResidual::default();
        for (s, Recomputed { residual: want, .. }) in r.steps().zip(&recomputed) {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-18;
            let got = s.residual;
            assert!(
                close(got.coulomb_n, want.coulomb_n)
                    && close(got.coulomb_rel, want.coulomb_rel)
                    && close(got.pull_n, want.pull_n)
                    && (got.penetration_m - want.penetration_m).abs() <= 1e-15
                    && (got.self_overlap_m - want.self_overlap_m).abs() <= 1e-15
                    && (got.overpress_n - want.overpress_n).abs() <= 1e-12,
                "{} at t = {} s: reported {got:?}, recomputed {want:?}",
                sc.fabric.fabric.name,
                s.t_s
            );
            largest = largest.max(got);
        }
        assert_eq!(r.outcome.max_contact_residual, largest);
        let press = sc.fingers.mass.0 * 1e-3 * wipinch_mech::units::G_STANDARD;
        assert_eq!(
            largest.overpress_n > 0.1 * press,
            lifts,
            "{}: over-press {} N",
            sc.fabric.fabric.name,
            largest.overpress_n
        );
    }
}

/// A long wipe (4.9 cm of the 6 cm) pushes the wrinkle's legs into each other. With
/// self-contact off, the run must stop there with a named failure, and no step it accepted
/// before may have the strip through itself (recomputed here from the states alone).
#[test]
fn a_wipe_that_pushes_the_legs_through_each_other_is_refused_without_self_contact() {
    let mut sc = scenario("handkerchief", 20.0, 4.9, None);
    sc.strip.self_contact = false;
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    let mut records: Vec<Record> = Vec::new();
    let e = wipinch_sim::simulate(&sc, &params, &mut records).unwrap_err();
    match &e {
        wipinch_sim::Error::StepFailed { reason: StepError::SelfCrossed, phase, .. } => {
            assert_eq!(*phase, wipinch_sim::Phase::Wipe, "{e}");
        }
        other => panic!("expected the strip to be refused passing through itself, got {other}"),
    }
    let half_t = 0.5 * sc.thickness().m();
    let mut closest = f64::INFINITY;
    for r in &records {
        let Record::Step(s) = r else { continue };
        let ds = sc.strip.length.m() / (s.nodes_m.len() - 1) as f64;
        let least = least_self_distance_m(&s.nodes_m, std::f64::consts::PI * 2.0 * half_t, ds);
        assert!(least > 0.0, "an accepted step at t = {} s has crossing segments", s.t_s);
        closest = closest.min(least);
    }
    // The legs had come within a thickness of each other before the refused step.
    assert!(closest < 2.0 * half_t, "closest approach {closest} m");
}

/// The contact issue's grid: the handkerchief at 10/15/20 cm × travel 3/2/1 cm × μ2
/// 0.5/1.07/1.6, and the other catalogue fabrics at 15 cm, travel 2 cm; plus the extreme cases
/// that broke it (a short travel on a long strip, a stiff and a limp fabric).
fn grid() -> Vec<Scenario> {
    let mut cases = Vec::new();
    for strip in [10.0, 15.0, 20.0] {
        for travel in [3.0, 2.0, 1.0] {
            for mu2 in [0.5, 1.07, 1.6] {
                cases.push(scenario("handkerchief", strip, travel, Some(mu2)));
            }
        }
    }
    for fabric in ["cotton-a", "cotton-b", "polyester", "kes-cotton"] {
        cases.push(scenario(fabric, 15.0, 2.0, None));
    }
    cases.push(scenario("handkerchief", 20.0, 2.0, None));
    for factor in [100.0, 0.01] {
        let mut sc = scenario("handkerchief", 15.0, 2.0, None);
        sc.fabric.fabric.bending_rigidity.0 *= factor;
        cases.push(sc);
    }
    // The model of `experiments` and the planner (kinetic friction and bending hysteresis),
    // alone and with pads that adhere enough to carry the cloth up (50 Pa).
    let (kinetic, hysteresis) = wipinch_sim::experiments::Model::Hysteretic.fitted();
    for (strip, travel, adhesion_pa) in [(15.0, 2.0, 0.0), (20.0, 3.0, 50.0), (10.0, 3.0, 10.0)] {
        let mut sc = scenario("handkerchief", strip, travel, None);
        sc.friction.kinetic_over_static = Some(kinetic);
        sc.bending.hysteresis_ratio = hysteresis;
        sc.fingers.pad_adhesion = wipinch_mech::units::Pascal(adhesion_pa);
        cases.push(sc);
    }
    cases
}

/// In every accepted step of every trial of the grid, recomputed from the run file alone:
/// stuck interfaces hold within μ_s N, sliding ones carry μ_k N, neither the floor nor any face
/// of a pad pulls (an adhering pad: beyond its capacity, with friction on N plus it; tolerances
/// [`REL`], [`ABS_N`]), and no node is inside the floor or a pad
/// (the rigid fingertips, 10 mm tall) by more than [`PENETRATION_M`]. The strip never passes
/// through itself either (no self-contact is modelled, so this says the grid does not need
/// it): no two of its segments further apart along it than π t (the arc of the tightest fold
/// whose faces touch, t/2 in radius) come closer than the thickness t.
#[test]
fn every_accepted_step_obeys_coulomb_and_no_surface_pulls() {
    let params = SimParams { frame_interval_s: None, ..SimParams::default() };
    for sc in grid() {
        let case = format!(
            "{} {} cm, travel {} cm, μ2 {}, K′ {}, μk/μs {:?}",
            sc.fabric.fabric.name,
            sc.strip.length.0,
            sc.fingers.travel.0,
            sc.fabric.mu2_floor.0,
            sc.fabric.fabric.bending_rigidity.0,
            sc.friction.kinetic_over_static
        );
        let r = run(&sc, &params).unwrap_or_else(|e| panic!("{case}: {e}"));
        let t = sc.thickness().m();
        for (s, got) in r.steps().zip(recompute(&r)) {
            let ds = sc.strip.length.m() / (s.nodes_m.len() - 1) as f64;
            let self_distance = least_self_distance_m(&s.nodes_m, std::f64::consts::PI * t, ds);
            let at = s.t_s;
            assert!(
                self_distance >= t,
                "{case}: at t = {at} s two segments are {self_distance:e} m apart"
            );
            let depth = got.residual.penetration_m;
            assert!(depth <= PENETRATION_M, "{case}: at t = {at} s a node is {depth:e} m inside");
            assert!(
                got.beyond_tolerance_n <= 0.0,
                "{case}: at t = {at} s an interface is {:e} N beyond the tolerance ({:?})",
                got.beyond_tolerance_n,
                got.residual
            );
        }
    }
}

/// The self-distance check sees a crossing, a near miss and a clear pair.
#[test]
fn segment_distance_sees_crossings_and_gaps() {
    assert_eq!(segment_distance([0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]), 0.0);
    assert!(
        (segment_distance([0.0, 0.0], [1.0, 0.0], [0.5, 0.25], [0.5, 2.0]) - 0.25).abs() < 1e-15
    );
    assert!((segment_distance([0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 1.0]) - 1.0).abs() < 1e-15);
    // A strip folded back on itself 0.1 apart: the legs are that close, the fold's own segments
    // are skipped.
    let fold: Vec<[f64; 2]> =
        (0..6).map(|k| [k as f64, 0.0]).chain((0..6).rev().map(|k| [k as f64, 0.1])).collect();
    assert!((least_self_distance_m(&fold, 0.5, 1.0) - 0.1).abs() < 1e-12);
}
