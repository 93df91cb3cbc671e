//! `wipinch plan`: the pinch sequence (a)–(h) for the hand, its checks and verdicts, and the
//! trajectory as JSON (ROS 2 `JointTrajectory` layout) and CSV.

use crate::cli::PlanArgs;
use crate::progress::Bar;
use crate::{args, bad_input};
use anyhow::Result;
use std::io::Write;
use std::path::Path;
use wipinch_hand::HandModel;
use wipinch_mech::units::{Cm, Deg};
use wipinch_plan::{Basis, CheckId, JointState, PinchPose, Plan, PlanParams, PlanRequest};

/// The hand of `--hand PATH`, or the embedded one.
pub(crate) fn hand(path: Option<&Path>) -> Result<HandModel> {
    super::toml_or_default("--hand", path, HandModel::from_toml)
}

/// The available length when neither a detection nor the flag gives one: the paper's 20 cm
/// strip, the default scenario's.
const DEFAULT_AVAILABLE: Cm = Cm(20.0);

/// `--at X,Y,YAW` with units.
fn pose_at(text: &str) -> Result<PinchPose> {
    let parts: Vec<&str> = text.split(',').collect();
    let [x, y, yaw] = parts.as_slice() else {
        return Err(bad_input(format!(
            "--at {text}: expected X,Y,YAW with units (e.g. `30cm,0cm,0deg`), found {} item(s)",
            parts.len()
        )));
    };
    let length =
        |v: &str| args::signed::<Cm>(v).map_err(|e| bad_input(format!("--at {text}: {e}")));
    let (x, y) = (length(x)?, length(y)?);
    let yaw = args::signed::<Deg>(yaw).map_err(|e| bad_input(format!("--at {text}: {e}")))?;
    Ok(PinchPose { edge_m: [Cm(x).m(), Cm(y).m(), 0.0], yaw_rad: Deg(yaw).rad() })
}

fn request(a: &PlanArgs) -> Result<PlanRequest> {
    let fabric = super::specimen(&a.fabric)?;
    let mut hand = hand(a.hand.as_deref())?;
    if let Some(mu1) = a.fabric.overrides.mu1 {
        hand.pad.mu1 = mu1;
    }
    let (pose, detected) = match (&a.at, &a.from_detect) {
        (_, Some(path)) => {
            let text = super::read_text("--from-detect", path, super::MAX_DATA_BYTES)?;
            let d = wipinch_plan::pose_from_detection(&text, a.rank)
                .map_err(|e| bad_input(format!("--from-detect {}: {e}", path.display())))?;
            (d.pose, Some(d.available_length))
        }
        (Some(at), None) => (pose_at(at)?, None),
        (None, None) => (PinchPose { edge_m: [0.25, 0.0, 0.0], yaw_rad: 0.0 }, None),
    };
    let base = super::toml_or_default("--params", a.params.as_deref(), |t| {
        toml::from_str::<PlanParams>(t).map_err(|e| e.message().to_string())
    })?;
    let start_state = match &a.from_state {
        Some(path) => {
            let text = super::read_text("--from-state", path, super::MAX_DATA_BYTES)?;
            let state = JointState::from_json(&text)
                .map_err(|e| bad_input(format!("--from-state {}: {e}", path.display())))?;
            Some(state)
        }
        None => None,
    };
    let params = PlanParams {
        hand_control: a.hand_control.unwrap_or(base.hand_control),
        sim_model: a.model.unwrap_or(base.sim_model),
        sim_trials: a.trials as usize,
        sim_seed: a.seed,
        sim_segment_length: a.segment_length,
        ..base
    };
    Ok(PlanRequest {
        fabric,
        hand,
        start_state,
        pose,
        available_length: a.available_length.or(detected).unwrap_or(DEFAULT_AVAILABLE),
        pinch_length: a.pinch_length,
        finger_gap: a.finger_gap,
        press_force: a.press_force,
        hold_force: a.hold_force,
        force: a.force,
        params,
    })
}

pub(crate) fn run(a: &PlanArgs) -> Result<()> {
    let inputs = [
        a.hand.as_deref(),
        a.from_detect.as_deref(),
        a.from_state.as_deref(),
        a.fabric.fabric_file.as_deref(),
        a.params.as_deref(),
    ];
    super::OutputPlan::new(inputs)
        .file("--out", a.out.as_deref())
        .file("--csv", a.csv.as_deref())
        .file("--view", a.view.as_deref())
        .check()?;
    let req = request(a)?;
    let jobs = a.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let plan = wipinch_plan::plan_with_progress(&req, jobs, &mut Bar::new("plan's trials"))
        .map_err(|e| bad_input(e.to_string()))?;
    // The CSV first: a refused one leaves no other output written.
    let csv = match &a.csv {
        Some(path) if plan.trajectory.is_none() => {
            return Err(anyhow::anyhow!(
                "--csv {}: no trajectory to write: {}",
                path.display(),
                no_plan_reason(&plan)
            ));
        }
        Some(path) => Some((
            path,
            plan.to_csv(f64::from(a.csv_rate_hz))
                .map_err(|e| bad_input(format!("--csv-rate-hz {}: {e}", a.csv_rate_hz)))?,
        )),
        None => None,
    };
    if let Some(path) = &a.out {
        let text = serde_json::to_string_pretty(&plan)? + "\n";
        super::write_atomically("--out", path, text.as_bytes())?;
    }
    if let Some((path, text)) = csv {
        super::write_atomically("--csv", path, text.as_bytes())?;
    }
    if let Some(path) = &a.view {
        super::view::write_report("--view", path, &super::view::plan_views(&plan)?)?;
    }
    if a.json {
        super::print_json(&serde_json::to_value(&plan)?)?;
    } else {
        print_summary(&plan, a)?;
    }
    if plan.feasible {
        Ok(())
    } else if let Some(reach) = plan.check(CheckId::BladeReach).filter(|c| !c.ok) {
        // A placement the hand's blade cannot reach past is a request this hand cannot take.
        Err(bad_input(format!(
            "no plan: {}: {}; fix: {}",
            no_plan_reason(&plan),
            reach.detail,
            reach.fixes.join("; or ")
        )))
    } else {
        Err(anyhow::anyhow!("no plan: {}", no_plan_reason(&plan)))
    }
}

/// The simulator's verdict in one line: model, trials, resolution, success rate and its interval.
pub(crate) fn simulator_summary(s: &wipinch_plan::SimVerdict) -> String {
    let ci = s
        .ci95
        .map_or(String::new(), |[lo, hi]| format!(" (95 % {:.0}–{:.0} %)", lo * 100.0, hi * 100.0));
    let what = if s.pinched.is_some() { "pinched and lifted (b)–(h)" } else { "stands" };
    format!(
        "simulator ({} model, {} trials at {} mm): {what} in {:.0} %{ci}",
        s.model,
        s.trials,
        s.segment_length_mm,
        s.success_rate * 100.0
    )
}

fn no_plan_reason(plan: &Plan) -> String {
    let failed: Vec<String> = plan
        .failures()
        .filter(|c| c.id != CheckId::StripLength || plan.verdicts.planned_on == Basis::Eq15)
        .map(|c| format!("{} ({}) fails", c.id.name(), c.source()))
        .collect();
    if failed.is_empty() {
        "the hand cannot reach the poses of the sequence".into()
    } else {
        failed.join(", ")
    }
}

fn print_summary(plan: &Plan, a: &PlanArgs) -> Result<()> {
    let mut o = std::io::stdout().lock();
    let (r, c) = (&plan.request, &plan.choices);
    writeln!(
        o,
        "fabric {}: {:.1} cm available from the edge at ({:.1}, {:.1}) mm, heading {:.1}°; hand {}",
        r.fabric.fabric.name,
        r.available_length.0,
        r.pose.edge_m[0] * 1e3,
        r.pose.edge_m[1] * 1e3,
        r.pose.yaw_rad.to_degrees(),
        r.hand.name
    )?;
    writeln!(
        o,
        "chosen: L = {:.2} cm, l = {:.2} cm (travel {:.2} cm), gripper i {:.2} cm from the edge; \
         F_N = {:.2} gf, F_Nj = {:.2} gf; wipe drive cap {:.3} N; press caps {:.3} N, {:.3} N",
        c.pinch_length.0,
        c.finger_gap.0,
        c.travel.0,
        c.near_flat_length.0,
        c.press_force.0,
        c.hold_force.0,
        c.drive_force_cap.0,
        c.press_cap_i.0,
        c.press_cap_j.0
    )?;
    let f = &c.near_foot;
    let window = if f.shortest().0 <= f.reach_max.0 {
        format!("within {:.2}–{:.2} cm", f.shortest().0, f.reach_max.0)
    } else {
        "no foot works".to_string()
    };
    writeln!(
        o,
        "near foot: {:.2} cm of cloth from the free edge to the lift-off point, {window} (Eq. 14 \
         stands from {:.2}, the edge climbs the blade from {:.2}, the blade reaches {:.2}); \
         binds: {} by {:+.2} cm",
        f.length.0,
        f.stands_min.0,
        f.climbs_min.0,
        f.reach_max.0,
        f.binding.name(),
        f.binding_margin.0
    )?;
    writeln!(o)?;
    writeln!(
        o,
        "  {:<16} {:<10} {:>10} {:>10} {:>10} {:<4} verdict",
        "check", "equation", "value", "bound", "margin", "unit"
    )?;
    for k in &plan.checks {
        writeln!(
            o,
            "  {:<16} {:<10} {:>10.3} {:>10.3} {:>+10.3} {:<4} {}",
            k.id.name(),
            k.equation,
            k.value,
            k.bound,
            k.margin,
            k.unit,
            if k.ok { "ok" } else { "FAILS" }
        )?;
    }
    writeln!(o)?;
    let v = &plan.verdicts;
    writeln!(
        o,
        "Eq. 15 (μ2 −{:.0} %, K′ +{:.0} %): the wrinkle {} (L_e = {:.2} cm)",
        r.params.mu2_safety * 100.0,
        r.params.bending_safety * 100.0,
        if v.eq15_stands { "stands" } else { "does not stand" },
        c.required_strip_length.0
    )?;
    if let Some(s) = &v.simulator {
        writeln!(o, "{}", simulator_summary(s))?;
    }
    writeln!(
        o,
        "planned on: {}",
        match v.planned_on {
            Basis::Eq15 => "Eq. 15",
            Basis::Simulator => "the simulator",
        }
    )?;
    for k in plan.failures() {
        writeln!(o, "  {} fails ({}): {}", k.id.name(), k.source(), k.detail)?;
        for fix in &k.fixes {
            writeln!(o, "    fix: {fix}")?;
        }
    }
    if !plan.stages.is_empty() {
        writeln!(o)?;
        for s in &plan.stages {
            writeln!(
                o,
                "  ({}) {:<7} {:>6.2} – {:>6.2} s  {}",
                s.stage.letter(),
                s.stage.name(),
                s.start_s,
                s.end_s,
                s.action
            )?;
        }
        let n = plan.trajectory.as_ref().map_or(0, |t| t.points.len());
        writeln!(o, "trajectory: {n} points over {} joints", plan.joint_names.len())?;
        writeln!(
            o,
            "force limits: {} in {} stages, the drives must apply them (docs/robot.md#safety)",
            plan.force_limits.len(),
            plan.stages
                .iter()
                .filter(|s| plan.force_limits.iter().any(|f| f.stage == s.stage))
                .count()
        )?;
    }
    for (flag, path) in [("plan", &a.out), ("CSV", &a.csv), ("report", &a.view)] {
        if let Some(p) = path {
            writeln!(o, "{flag} written to {}", p.display())?;
        }
    }
    Ok(())
}
