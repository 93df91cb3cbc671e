//! `wipinch classify`: the paper's motion taxonomy (Eqs. 1–5) over a recording, as a segment
//! table or JSON.

use crate::bad_input;
use crate::cli::ClassifyArgs;
use anyhow::Result;
use serde_json::json;
use std::io::Write;
use wipinch_mech::Phase;
use wipinch_mech::taxonomy::{
    Changes, Classification, ClassifyParams, Recording, Segment, classify,
};

pub(crate) fn run(args: &ClassifyArgs) -> Result<()> {
    let shown = args.file.display().to_string();
    let text = super::read_text("FILE", &args.file, super::MAX_DATA_BYTES)?;
    let rec = read_recording(&text).map_err(|e| bad_input(format!("{shown}: {e}")))?;
    let params =
        ClassifyParams { tolerance: args.tolerance, min_duration_s: args.min_duration.value() };
    let c = classify(&rec, &params).map_err(|e| bad_input(format!("{shown}: {e}")))?;
    if args.json {
        super::print_json(&to_json(&shown, &rec, &c))
    } else {
        print_table(&shown, &rec, &c)
    }
}

/// A simulator run file (`"format": "wipinch-run"`) through the simulator's own type; any other
/// recording through the taxonomy's readers (CSV, `"format": "wipinch-tracks"`).
fn read_recording(text: &str) -> Result<Recording, String> {
    #[derive(serde::Deserialize)]
    struct Probe {
        format: Option<String>,
    }
    let is_run = text.trim_start().starts_with('{')
        && serde_json::from_str::<Probe>(text)
            .is_ok_and(|p| p.format.as_deref() == Some(wipinch_sim::run_file::FORMAT));
    if is_run {
        let run = wipinch_sim::RunFile::from_json(text).map_err(|e| e.to_string())?;
        run.to_recording().map_err(|e| e.to_string())
    } else {
        Recording::parse(text, None).map_err(|e| e.to_string())
    }
}

/// The distinct phases (in order) that a segment's samples belong to, if the recording has them.
fn phases(rec: &Recording, s: &Segment) -> Option<Vec<Phase>> {
    let p = rec.phases.as_ref()?;
    let mut out: Vec<Phase> = Vec::new();
    for &phase in &p[s.first_sample..s.end_sample] {
        if out.last() != Some(&phase) {
            out.push(phase);
        }
    }
    Some(out)
}

fn mm(c: Option<wipinch_mech::units::Cm>) -> serde_json::Value {
    c.map_or(serde_json::Value::Null, |c| json!(c.mm()))
}

/// The evidence keys are the largest changes from the segment's start; `window_*` are
/// the median changes within a window D that the label compared with the tolerance.
fn evidence_json(window: &Changes, net: &Changes) -> serde_json::Value {
    json!({
        "slip_mm": mm(net.slip),
        "floor_displacement_mm": mm(net.floor_displacement),
        "tip_distance_change_mm": mm(net.tip_distance_change),
        "object_distance_change_mm": mm(net.object_distance_change),
        "window_slip_mm": mm(window.slip),
        "window_floor_displacement_mm": mm(window.floor_displacement),
        "window_tip_distance_change_mm": mm(window.tip_distance_change),
        "window_object_distance_change_mm": mm(window.object_distance_change),
    })
}

fn to_json(file: &str, rec: &Recording, c: &Classification) -> serde_json::Value {
    let segments: Vec<_> = c
        .segments
        .iter()
        .map(|s| {
            let mut v = json!({
                "t_start_s": s.t_start_s,
                "t_end_s": s.t_end_s,
                "first_sample": s.first_sample,
                "end_sample": s.end_sample,
                "motion": s.motion,
                "evidence": evidence_json(&s.evidence.window, &s.evidence.net),
            });
            if let Some(p) = phases(rec, s) {
                v["phases"] = json!(p);
            }
            v["creep"] = json!(s.creep(c.params.tolerance));
            v
        })
        .collect();
    json!({
        "file": file,
        "samples": rec.len(),
        "dimension": rec.dimension,
        "fingers": rec.fingers.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(),
        "extra_object_points": rec.object_points.len(),
        "tolerance_mm": c.params.tolerance.mm(),
        "min_duration_s": c.params.min_duration_s,
        "segments": segments,
    })
}

fn print_table(file: &str, rec: &Recording, c: &Classification) -> Result<()> {
    let mut o = std::io::stdout().lock();
    let (t0, t1) = (rec.times_s[0], rec.times_s[rec.len() - 1]);
    let names: Vec<&str> = rec.fingers.iter().map(|f| f.name.as_str()).collect();
    writeln!(
        o,
        "{file}: {} samples, {t0:.3}–{t1:.3} s, {}-D, fingers {}, {} extra object point(s)",
        rec.len(),
        rec.dimension,
        names.join(", "),
        rec.object_points.len()
    )?;
    let (tol, d) = (c.params.tolerance.mm(), c.params.min_duration_s);
    writeln!(
        o,
        "tolerance δ = {tol:.2} mm, min duration D = {d:.3} s (a channel moves above δ/D = {:.2} mm/s)",
        tol / d
    )?;
    writeln!(o)?;
    writeln!(
        o,
        "  median change [mm] within a window D: slip = Pf-Pd (Eqs. 2-3), floor = Pd-P, tips = \
         |Pf_i-Pf_j| (Eq. 5),\n  objects = |P_A-P_B| (Eq. 4); net = largest change from the \
         segment's start"
    )?;
    let with_phases = rec.phases.is_some();
    write!(
        o,
        "  {:>9} {:>9}  {:<19} {:>7} {:>7} {:>7} {:>7}  {:>9} {:>11}",
        "t_start_s",
        "t_end_s",
        "motion",
        "slip",
        "floor",
        "tips",
        "objects",
        "net floor",
        "net objects"
    )?;
    writeln!(o, "{}", if with_phases { "  phases" } else { "" })?;
    let f = |c: Option<wipinch_mech::units::Cm>| {
        c.map_or("–".to_string(), |c| format!("{:.2}", c.mm()))
    };
    for s in &c.segments {
        let (w, n) = (&s.evidence.window, &s.evidence.net);
        write!(
            o,
            "  {:>9.3} {:>9.3}  {:<19} {:>7} {:>7} {:>7} {:>7}  {:>9} {:>11}",
            s.t_start_s,
            s.t_end_s,
            s.motion.as_str(),
            f(w.slip),
            f(w.floor_displacement),
            f(w.tip_distance_change),
            f(w.object_distance_change),
            f(n.floor_displacement),
            f(n.object_distance_change),
        )?;
        match phases(rec, s) {
            Some(p) => {
                let names: Vec<&str> = p.iter().map(|p| p.name()).collect();
                writeln!(o, "  {}", names.join("+"))?
            }
            None => writeln!(o)?,
        }
    }
    for s in &c.segments {
        let creep = s.creep(c.params.tolerance);
        if !creep.is_empty() {
            writeln!(
                o,
                "note: {} at {:.3}–{:.3} s: net {} exceeds δ, slower than δ/D \
                 (a larger --min-duration classifies it)",
                s.motion,
                s.t_start_s,
                s.t_end_s,
                creep.join(", ")
            )?;
        }
    }
    Ok(())
}
