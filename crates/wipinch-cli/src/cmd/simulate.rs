//! `wipinch simulate`: run the pinch trial in the planar strip simulator and report whether a
//! wrinkle formed and stands; optionally write the full run for the viewer and the classifier.

use crate::bad_input;
use crate::cli::SimulateArgs;
use anyhow::{Context, Result};
use serde_json::json;
use std::io::Write;
use wipinch_sim::{FabricSpec, InlineFabric, Scenario, SimParams};

/// Builds the scenario from the file (or the default) and the flags.
fn scenario(args: &SimulateArgs) -> Result<Scenario> {
    let mut sc = super::toml_or_default("scenario", args.scenario.as_deref(), Scenario::from_toml)?;
    let f = &args.fabric;
    if f.fabric.is_some() || f.fabric_file.is_some() {
        sc.fabric = FabricSpec::Inline(InlineFabric::from_specimen(&super::specimen(f)?));
    } else {
        let mut s = sc.specimen().map_err(|e| bad_input(e.to_string()))?;
        if super::apply_overrides(f, &mut s) {
            sc.fabric = FabricSpec::Inline(InlineFabric::from_specimen(&s));
        }
    }
    if let Some(v) = args.strip_length {
        sc.strip.length_cm = v.0;
    }
    if let Some(v) = args.pinch_length {
        sc.fingers.pinch_length_cm = v.0;
    }
    if let Some(v) = args.finger_travel {
        sc.fingers.travel_cm = v.0;
    }
    if let Some(v) = args.segment_length {
        sc.strip.segment_length_mm = v.mm();
    }
    sc.validate().map_err(|e| bad_input(e.to_string()))?;
    Ok(sc)
}

pub(crate) fn run(args: &SimulateArgs) -> Result<()> {
    let sc = scenario(args)?;
    let params =
        SimParams { frame_interval_s: args.out.as_ref().map(|_| 0.02), ..SimParams::default() };
    let start = std::time::Instant::now();
    let run = wipinch_sim::run(&sc, &params)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let mut outcome = serde_json::to_value(&run.outcome)?;
    outcome["wall_time_ms"] = json!(wall_ms);
    if let Some(path) = &args.out {
        let file = json!({
            "format": "wipinch-run",
            "version": 1,
            "scenario": sc.resolved()?,
            "outcome": outcome,
            "frame_interval_s": run.frame_interval_s,
            "pad_names": ["i", "j"],
            "frames": run.frames,
        });
        let text = serde_json::to_string(&file)?;
        std::fs::write(path, text)
            .with_context(|| format!("--out {}: cannot write", path.display()))?;
    }
    if args.json {
        return super::print_json(&outcome);
    }
    let o = &run.outcome;
    let spec = sc.specimen()?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "fabric {}: strip {} cm × {} cm, L = {} cm, l = {} cm, segments {} mm",
        spec.fabric.name,
        sc.strip.length_cm,
        spec.fabric.width.0,
        sc.fingers.pinch_length_cm,
        sc.fingers.pinch_length_cm - sc.fingers.travel_cm,
        sc.strip.segment_length_mm
    )?;
    writeln!(out, "wrinkle formed: {}", if o.formed { "yes" } else { "no" })?;
    writeln!(out, "stands after release: {}", if o.stands { "yes" } else { "no" })?;
    writeln!(
        out,
        "peak height: {:.2} mm before release, {:.2} mm after settling",
        o.peak_height_before_mm, o.peak_height_after_mm
    )?;
    writeln!(
        out,
        "end slip after release: left {:.3} mm, right {:.3} mm (during the wipe: {:.2} mm, {:.2} mm)",
        o.slip_left_mm, o.slip_right_mm, o.wipe_slip_left_mm, o.wipe_slip_right_mm
    )?;
    if let (Some(p), Some(t)) = (o.collapse_phase, o.collapse_time_s) {
        writeln!(out, "collapse began: {} phase, t = {t:.3} s", p.name())?;
    }
    writeln!(
        out,
        "min contact gap {:.1e} m, max strain {:.1e}; {:.2} s simulated in {} steps ({} retried, {} Newton iterations), {wall_ms:.0} ms",
        o.min_gap_m, o.max_strain, o.sim_time_s, o.steps, o.rejected_steps, o.newton_iterations
    )?;
    if let Some(path) = &args.out {
        writeln!(out, "run written to {} ({} frames)", path.display(), run.frames.len())?;
    }
    Ok(())
}
