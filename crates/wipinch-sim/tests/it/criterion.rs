//! The paper's success criterion (`[criteria.shape]`) on whole trials, recomputed from the run
//! file's recorded steps without the simulator's code: the moment the hand let go (the first
//! release or settle step after which no pad touches the cloth), the wrinkle's height and span
//! then and at the end (the highest node and the nearest floor contacts either side of it), and
//! the rest (no node faster than the rest speed over the last 0.1 s of steps).

use wipinch_mech::units::{Cm, Mm, Mu, Seconds};
use wipinch_sim::criterion::{ShapeCriterion, ShapeVerdict};
use wipinch_sim::model::Model;
use wipinch_sim::{ContactState, Phase, RunFile, Scenario, SimParams, StepState};

/// The calibrated model on a strip of `strip_cm` judged by the shape criterion.
fn scenario(strip_cm: f64) -> Scenario {
    let mut sc = Scenario::default();
    Model::Hysteretic.apply(&mut sc);
    sc.strip.length = Cm(strip_cm);
    sc.strip.segment_length = Mm(1.0);
    sc.criteria.shape = Some(ShapeCriterion::default());
    sc
}

/// (height, span) \[mm\] of a recorded step's wrinkle, written here from the step's nodes and
/// contact states.
fn shape(s: &StepState, half_thickness_m: f64) -> Option<(f64, f64)> {
    let floor =
        |k: usize| matches!(s.contacts[k], ContactState::FloorStick | ContactState::FloorSlip);
    let mut peak = 0;
    for (k, p) in s.nodes_m.iter().enumerate() {
        if p[1] > s.nodes_m[peak][1] {
            peak = k;
        }
    }
    if floor(peak) {
        return None;
    }
    let left = (0..peak).rev().find(|&k| floor(k))?;
    let right = (peak + 1..s.nodes_m.len()).find(|&k| floor(k))?;
    Some((
        (s.nodes_m[peak][1] - half_thickness_m) * 1e3,
        (s.nodes_m[right][0] - s.nodes_m[left][0]) * 1e3,
    ))
}

/// The run's let-go step, its last step, and whether its last 0.1 s of steps moved no node
/// faster than `rest_mm_s`.
fn recompute(run: &RunFile, rest_mm_s: f64) -> (&StepState, &StepState, bool) {
    let steps: Vec<&StepState> = run.steps().collect();
    let let_go = steps
        .iter()
        .find(|s| {
            matches!(s.phase, Phase::Release | Phase::Settle)
                && s.pads.iter().all(|p| !p.in_contact)
        })
        .expect("the pads let go");
    let last = steps.last().unwrap();
    let mut rest = true;
    for w in steps.windows(2).rev() {
        let (a, b) = (w[0], w[1]);
        let fastest = a
            .nodes_m
            .iter()
            .zip(&b.nodes_m)
            .map(|(p, q)| (q[0] - p[0]).hypot(q[1] - p[1]) / b.step_s)
            .fold(0.0, f64::max);
        rest &= fastest * 1e3 <= rest_mm_s;
        if b.t_s - b.step_s <= last.t_s - 0.1 {
            break;
        }
    }
    (let_go, last, rest)
}

/// A 20 cm strip stands and keeps its shape; a 10 cm one on a floor of μ2 = 0.9 spreads and is
/// distorted. In both the verdict, the shapes and the rest are those recomputed from the run.
#[test]
fn the_shape_verdict_is_the_one_the_run_file_shows() {
    let params = SimParams::default();
    for (strip_cm, mu2, want) in
        [(20.0, 1.07, ShapeVerdict::Kept), (10.0, 0.9, ShapeVerdict::Distorted)]
    {
        let mut sc = scenario(strip_cm);
        sc.fabric.mu2_floor = Mu(mu2);
        let run = wipinch_sim::run(&sc, &params).unwrap();
        let o = run.outcome.shape.clone().expect("the shape criterion ran");
        assert_eq!(o.verdict, want, "{strip_cm} cm: {o:?}");
        assert_eq!(run.outcome.stands, want == ShapeVerdict::Kept);
        let half_t = 0.5 * sc.thickness().0 * 1e-3;
        let (let_go, last, rest) = recompute(&run, 0.1);
        assert!(rest, "{strip_cm} cm: the run file's last 0.1 s moves");
        assert!(
            (let_go.t_s - o.let_go_time_s).abs() < 1e-12,
            "{} vs {}",
            let_go.t_s,
            o.let_go_time_s
        );
        let close = |a: Option<(f64, f64)>, b: Option<wipinch_sim::criterion::Shape>| match (a, b) {
            (Some((h, s)), Some(b)) => (h - b.height.0).abs() < 1e-9 && (s - b.span.0).abs() < 1e-9,
            (None, None) => true,
            _ => false,
        };
        assert!(close(shape(let_go, half_t), o.let_go), "{o:?}");
        assert!(close(shape(last, half_t), o.end), "{o:?}");
        // The verdict from the recomputed shapes, with the criterion's 10 %.
        let (h0, s0) = shape(let_go, half_t).unwrap();
        let kept = shape(last, half_t)
            .is_some_and(|(h, s)| (h - h0).abs() <= 0.1 * h0 && (s - s0).abs() <= 0.1 * s0);
        assert_eq!(kept, want == ShapeVerdict::Kept);
    }
}

/// A strip judged as soon as the pads have lifted 2 mm, with no settle and none added, is still
/// moving (the pads left the arch 0.02 s before the end of the lift): no verdict. Allowed to
/// settle on, it comes to rest and is judged.
#[test]
fn a_strip_still_moving_is_settled_on_or_left_unresolved() {
    let params = SimParams::default();
    let mut sc = scenario(20.0);
    sc.motion.settle = Seconds(0.0);
    sc.motion.lift_height = Cm(0.2);
    sc.criteria.shape =
        Some(ShapeCriterion { max_extra_settle: Seconds(0.0), ..ShapeCriterion::default() });
    let o = wipinch_sim::run_outcome(&sc, &params).unwrap();
    let shape = o.shape.expect("the shape criterion ran");
    assert_eq!(shape.verdict, ShapeVerdict::NotAtRest, "{shape:?}");
    assert!(!o.stands);
    sc.criteria.shape = Some(ShapeCriterion::default());
    let run = wipinch_sim::run(&sc, &params).unwrap();
    let shape = run.outcome.shape.clone().unwrap();
    assert!(shape.extra_settle_s > 0.0 && shape.extra_settle_s <= 10.0, "{shape:?}");
    assert_eq!(shape.verdict, ShapeVerdict::Kept, "{shape:?}");
    let (.., rest) = recompute(&run, 0.1);
    assert!(rest);
}
