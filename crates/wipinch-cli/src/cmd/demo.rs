//! `wipinch demo`: the whole pipeline on the embedded defaults — a synthetic scene, the
//! detection of pinch candidates in it, the plan of the sequence (a)–(h) for the best candidate
//! the arm reaches, the simulated trial of the plan, and one HTML report of all three.

use crate::bad_input;
use crate::cli::DemoArgs;
use crate::progress::Bar;
use anyhow::{Context, Result};
use std::io::Write;
use wipinch_percept::synth::Scene;
use wipinch_percept::{DetectParams, Detection};
use wipinch_plan::{CheckId, Plan, PlanParams, PlanRequest};
use wipinch_viz::View;

/// The demo's scene: the embedded default (the paper's 450 × 430 mm handkerchief, a camera
/// 0.8 m above the table looking straight down) with the cloth and the camera moved 350 mm
/// out along the robot's x axis, where the default arm (250 + 200 mm links) reaches its near
/// half, and the cloth turned 20° so that no edge lies along an image axis.
fn scene() -> Scene {
    Scene {
        cloth_centre_m: [0.35, 0.0],
        look_at_m: [0.35, 0.0],
        cloth_rotation_deg: 20.0,
        ..Scene::default()
    }
}

/// How many of the best candidates are tried for the arm's reach.
const RANKS_TRIED: usize = 10;

pub(crate) fn run(a: &DemoArgs) -> Result<()> {
    let dir = &a.out_dir;
    let files = [
        "depth.png",
        "camera.toml",
        "mask.png",
        "detect.json",
        "plan.json",
        "run.json",
        "report.html",
    ];
    super::OutputPlan::new([]).folder("--out-dir", dir, files).check()?;
    let jobs = a.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    std::fs::create_dir_all(dir).with_context(|| format!("--out-dir {}", dir.display()))?;
    let mut o = std::io::stdout().lock();
    let file = |name: &str| dir.join(name);
    let shown = |name: &str| file(name).display().to_string();

    // (a) A scene and its detection.
    let scene = scene();
    let (frame, _) = scene.render().map_err(|e| bad_input(format!("scene: {e}")))?;
    super::write_atomically("--out-dir", &file("depth.png"), &frame.depth.to_png()?)?;
    super::write_atomically("--out-dir", &file("camera.toml"), frame.camera.to_toml().as_bytes())?;
    if let Some(mask) = &frame.mask {
        super::write_atomically("--out-dir", &file("mask.png"), &mask.to_png()?)?;
    }
    writeln!(
        o,
        "scene: a {:.0} × {:.0} mm handkerchief at ({:.0}, {:.0}) mm, turned {:.0}°, a camera {:.1} m above → {}",
        scene.cloth_size_m[0] * 1e3,
        scene.cloth_size_m[1] * 1e3,
        scene.cloth_centre_m[0] * 1e3,
        scene.cloth_centre_m[1] * 1e3,
        scene.cloth_rotation_deg,
        scene.camera_height_m,
        shown("depth.png"),
    )?;
    let params = DetectParams::default();
    let detection = wipinch_percept::detect(&frame, &params)?;
    let detection_json =
        super::detect::to_json(&params.specimen.fabric.name, &params, &detection, RANKS_TRIED);
    let detection_text = serde_json::to_string_pretty(&detection_json)? + "\n";
    super::write_atomically("--out-dir", &file("detect.json"), detection_text.as_bytes())?;
    writeln!(
        o,
        "detect: {} candidates at the edge offer the {:.1} cm that Eq. 15 asks for → {}",
        detection.candidates.len(),
        params.required_length_m() * 1e2,
        shown("detect.json")
    )?;

    // (b)–(h) The plan for the best candidate the arm reaches: tried on Eq. 15 alone first
    // (cheap), then planned on the simulator's trials.
    let (rank, request) = reachable_candidate(&detection_text, &detection, a, &mut o)?;
    o.flush()?;
    let plan = wipinch_plan::plan_with_progress(&request, jobs, &mut Bar::new("the plan's trials"))
        .map_err(|e| bad_input(e.to_string()))?;
    let plan_text = serde_json::to_string_pretty(&plan)? + "\n";
    super::write_atomically("--out-dir", &file("plan.json"), plan_text.as_bytes())?;
    let c = &plan.choices;
    let failed: Vec<&str> = plan.failures().map(|c| c.id.name()).collect();
    writeln!(
        o,
        "plan: candidate {rank}, L = {:.2} cm, l = {:.2} cm; {}; {} → {}",
        c.pinch_length.0,
        c.finger_gap.0,
        if failed.is_empty() {
            "every check holds".to_string()
        } else {
            format!("fails: {}", failed.join(", "))
        },
        plan.verdicts
            .simulator
            .as_ref()
            .map_or("no simulated trials".into(), super::plan::simulator_summary),
        shown("plan.json")
    )?;

    // The plan's trial of steps (b)–(h), recorded.
    let sim_params = wipinch_sim::SimParams::default();
    let (outcome, run_bytes) = super::simulate::run_to_bytes(&plan.scenario, &sim_params)?;
    super::write_atomically("--out-dir", &file("run.json"), &run_bytes)?;
    let run = wipinch_sim::RunFile::from_json(std::str::from_utf8(&run_bytes)?)?;
    writeln!(
        o,
        "simulate the plan's trial (b)–(h): {}, peak {:.2} mm after settling; {} → {}",
        if outcome.stands {
            "the wrinkle stands"
        } else if outcome.formed {
            "the wrinkle collapses"
        } else {
            "no wrinkle formed"
        },
        outcome.peak_height_after.0,
        match &outcome.pinch {
            Some(p) if p.pinched => "pinched".to_string(),
            Some(p) => format!("not pinched ({})", p.failure.map_or("", |f| f.describe())),
            None => "no pinch".to_string(),
        },
        shown("run.json")
    )?;

    // One report: the detection, the plan and its trial.
    let detection_view =
        wipinch_viz::DetectionView::new(&frame, &detection, RANKS_TRIED, params.finger_width_m)
            .map_err(|e| bad_input(format!("the demo's detection: {e}")))?;
    let mut views = vec![View::Detection(Box::new(detection_view))];
    views.extend(super::view::plan_report_views(&plan, Some(&run))?);
    super::view::write_report("--out-dir", &file("report.html"), &views)?;
    writeln!(o, "report: {} (the detection, the plan, its trial)", shown("report.html"))?;

    if plan.feasible {
        writeln!(
            o,
            "go: pinch at ({:.1}, {:.1}) mm heading {:.1}° with L = {:.0} mm and l = {:.0} mm",
            plan.request.pose.edge_m[0] * 1e3,
            plan.request.pose.edge_m[1] * 1e3,
            plan.request.pose.yaw_rad.to_degrees(),
            c.pinch_length.mm(),
            c.finger_gap.mm()
        )?;
        Ok(())
    } else {
        Err(anyhow::anyhow!("no-go: {}", failed.join(", ")))
    }
}

/// The first of the best [`RANKS_TRIED`] candidates whose plan the arm reaches (on Eq. 15's
/// verdict alone), as a request with the demo's trials.
fn reachable_candidate(
    detection_text: &str,
    detection: &Detection,
    a: &DemoArgs,
    o: &mut impl Write,
) -> Result<(usize, PlanRequest)> {
    let fabric = DetectParams::default().specimen;
    let ranks = detection.candidates.len().min(RANKS_TRIED);
    for rank in 1..=ranks {
        let d = wipinch_plan::pose_from_detection(detection_text, rank)
            .map_err(|e| bad_input(format!("the demo's detection: {e}")))?;
        let mut request = PlanRequest {
            fabric: fabric.clone(),
            hand: wipinch_hand::HandModel::embedded(),
            start_state: None,
            pose: d.pose,
            available_length: d.available_length,
            pinch_length: None,
            finger_gap: None,
            press_force: None,
            hold_force: None,
            force: false,
            params: PlanParams { sim_trials: 0, ..PlanParams::default() },
        };
        let quick: Plan = wipinch_plan::plan(&request, 1).map_err(|e| bad_input(e.to_string()))?;
        match quick.check(CheckId::Reach) {
            Some(reach) if reach.ok => {
                request.params.sim_trials = a.trials as usize;
                request.params.sim_seed = a.seed;
                return Ok((rank, request));
            }
            Some(reach) => {
                writeln!(o, "  candidate {rank} is out of the arm's reach: {}", reach.detail)?
            }
            None => {}
        }
    }
    Err(anyhow::anyhow!("none of the best {ranks} candidates lies within the arm's reach"))
}
