//! A plan as the viewer shows it: its verdicts and checks with their fixes, the stages
//! (a)–(h), the joints' trajectories, and a side view of the hand along the pinch direction
//! (the pads and the jaw from the hand's forward kinematics at every trajectory point).

use serde::Serialize;
use wipinch_hand::{JOINT_NAMES, JointKind, Joints};
use wipinch_mech::Phase;
use wipinch_plan::{Basis, Check, Plan};

/// One check as a table row: the check and where it comes from in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// The check.
    #[serde(flatten)]
    pub check: Check,
    /// `Eq. 9`, `the hand`, …
    pub source: String,
}

/// One stage of the plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanStage {
    /// `(a) detect`, …
    pub phase: String,
    /// Start \[s\].
    pub start_s: f64,
    /// End \[s\].
    pub end_s: f64,
    /// What the hand does.
    pub action: String,
    /// The checks it relies on, with their margins, in words.
    pub relies_on: Vec<String>,
    /// The plan's force limits in the stage, in words (`hand_i_vertical_joint press: grip,
    /// ≤ 0.490 N`).
    pub force_limits: Vec<String>,
}

/// One joint's positions at the trajectory's points, in a readable unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointSeries {
    /// The joint's name.
    pub name: &'static str,
    /// `deg` or `mm`.
    pub unit: &'static str,
    /// Positions.
    pub values: Vec<f64>,
}

/// The hand seen from the side, in the pinch direction's frame: `s` along the inward direction
/// from the fabric's edge, `z` above the table \[mm\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SideView {
    /// Fabric from the edge along the pinch direction.
    pub available_length_mm: f64,
    /// Cloth thickness.
    pub cloth_mm: f64,
    /// Pad face length.
    pub pad_length_mm: f64,
    /// Fingertip height above the face.
    pub fingertip_height_mm: f64,
    /// Length of gripper i's blade (drawn back from its tip).
    pub jaw_length_mm: f64,
    /// Blade thickness.
    pub jaw_thickness_mm: f64,
    /// Per trajectory point: pad i's face centre (s, z), pad j's, the blade tip's (its
    /// underside).
    pub points: Vec<[f64; 6]>,
    /// The strip as the plan's simulated trial left it (s, z), shown from step (f) on; empty
    /// without a trial.
    pub wrinkle: Vec<[f64; 2]>,
}

/// A plan's view.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanView {
    /// One line naming it.
    pub title: String,
    /// Whether every check holds.
    pub feasible: bool,
    /// The verdicts in words.
    pub verdict: String,
    /// Every check.
    pub checks: Vec<CheckRow>,
    /// The stages (empty without a trajectory).
    pub stages: Vec<PlanStage>,
    /// The trajectory's times \[s\].
    pub t_s: Vec<f64>,
    /// The joints' positions at those times.
    pub joints: Vec<JointSeries>,
    /// The hand from the side at those times.
    pub side: SideView,
    /// The physics and every parameter of the plan's simulated trial: the trial's run file's,
    /// else the plan's scenario with the solver's default tunables (as `simulate --plan` runs
    /// it).
    pub model: crate::ModelView,
}

impl PlanView {
    /// The view of a plan (a plan without a trajectory shows its checks only), with the strip's
    /// shape at the end of its simulated `trial` of steps (b)–(h), if one is given.
    pub fn new(plan: &Plan, trial: Option<&wipinch_sim::RunFile>) -> Self {
        let (r, c) = (&plan.request, &plan.choices);
        let hand = &r.hand;
        let title = format!(
            "plan: {}, L = {:.2} cm, l = {:.2} cm, {:.1} cm of fabric",
            r.fabric.fabric.name, c.pinch_length.0, c.finger_gap.0, r.available_length.0
        );
        let sim = plan.verdicts.simulator.as_ref().map_or(String::new(), |s| {
            let pinched = s.pinched.map_or(String::new(), |n| format!(", pinched in {n}"));
            format!(
                "; the simulator ({} model): stands in {} of {} trials{pinched}",
                s.model, s.stands, s.trials
            )
        });
        let basis = match plan.verdicts.planned_on {
            Basis::Eq15 => "Eq. 15",
            Basis::Simulator => "the simulator",
        };
        let verdict = format!(
            "Eq. 15 says the wrinkle {}{sim}; planned on {basis}",
            if plan.verdicts.eq15_stands { "stands" } else { "does not stand" }
        );
        let checks =
            plan.checks.iter().map(|k| CheckRow { check: k.clone(), source: k.source() }).collect();
        let stages = plan
            .stages
            .iter()
            .map(|s| PlanStage {
                phase: format!("({}) {}", s.stage.letter(), s.stage.name()),
                start_s: s.start_s,
                end_s: s.end_s,
                action: s.action.clone(),
                relies_on: s
                    .relies_on
                    .iter()
                    .map(|x| format!("{} {:+.3} {}", x.check.name(), x.margin, x.unit))
                    .collect(),
                force_limits: plan
                    .force_limits
                    .iter()
                    .filter(|f| f.stage == s.stage)
                    .map(|f| {
                        let how = match f.control {
                            wipinch_plan::ForceControl::Grip { .. } => "grip",
                            wipinch_plan::ForceControl::Limit { .. } => "limit",
                        };
                        let n = f.control.max_effort_n();
                        format!("{} {}: {how}, ≤ {n:.3} N", f.joint, f.role.name())
                    })
                    .collect(),
            })
            .collect();
        let points = plan.trajectory.as_ref().map_or(&[][..], |t| &t.points[..]);
        let t_s = points.iter().map(|p| p.time_from_start.secs()).collect();
        let kinds = hand.joints();
        let joints = JOINT_NAMES
            .iter()
            .enumerate()
            .map(|(k, &name)| {
                let (unit, scale) = match kinds[k].kind {
                    JointKind::Revolute => ("deg", 180.0 / std::f64::consts::PI),
                    JointKind::Prismatic => ("mm", 1e3),
                };
                let values = points.iter().map(|p| p.positions[k] * scale).collect();
                JointSeries { name, unit, values }
            })
            .collect();
        let pose = &r.pose;
        let (cy, sy) = (pose.yaw_rad.cos(), pose.yaw_rad.sin());
        let local = |p: [f64; 3]| {
            let (dx, dy) = (p[0] - pose.edge_m[0], p[1] - pose.edge_m[1]);
            [(dx * cy + dy * sy) * 1e3, (p[2] - pose.edge_m[2]) * 1e3]
        };
        let side_points = points
            .iter()
            .filter_map(|p| {
                let q: [f64; wipinch_hand::N_JOINTS] = p.positions.clone().try_into().ok()?;
                let h = hand.forward(&Joints::from_array(q));
                let [a, b, c] = [h.pad_i_m, h.pad_j_m, h.jaw_tip_m].map(local);
                Some([a[0], a[1], b[0], b[1], c[0], c[1]])
            })
            .collect();
        let side = SideView {
            available_length_mm: r.available_length.mm(),
            cloth_mm: plan.scenario.thickness().0,
            pad_length_mm: hand.pad.length.0,
            fingertip_height_mm: hand.pad.fingertip_height.0,
            jaw_length_mm: hand.jaw.length.0,
            jaw_thickness_mm: hand.jaw.thickness.0,
            points: side_points,
            wrinkle: Vec::new(),
        };
        let mut side = side;
        // The cloth as the settle left it: the last frame before (f) moved it.
        let pinch_phases = [Phase::Insert, Phase::Close, Phase::Lift];
        let settled =
            trial.and_then(|t| t.frames().filter(|f| !pinch_phases.contains(&f.phase)).last());
        if let Some(last) = settled {
            // The trial's x is measured from the fingers' midpoint, n + L/2 from the edge.
            let mid = (c.near_flat_length + c.pinch_length * 0.5).mm();
            side.wrinkle = last.nodes_m.iter().map(|n| [n[0] * 1e3 + mid, n[1] * 1e3]).collect();
        }
        let model = match trial {
            Some(t) => crate::ModelView::of_trial(&t.scenario, &t.params),
            None => crate::ModelView::of_trial(&plan.scenario, &wipinch_sim::SimParams::default()),
        };
        Self { title, feasible: plan.feasible, verdict, checks, stages, t_s, joints, side, model }
    }
}
