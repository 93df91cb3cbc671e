//! `wipinch sweep`: Monte Carlo success rates of the pinch trial over a grid of conditions,
//! appended trial by trial to a JSONL file that can be resumed, sharded and merged
//! (`wipinch sweep report`).

use crate::bad_input;
use crate::cli::{SweepArgs, SweepCommand, SweepReportArgs};
use crate::progress::Bar;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;
use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Quantity};
use wipinch_sim::SimParams;
use wipinch_sim::sweep::{
    Progress, SweepSpec, TableRow, TrialRecord, Uncertainty, run_trials, table,
};

/// The `"format"` of a sweep file's header line.
pub(crate) const FORMAT: &str = "wipinch-sweep";
/// The version of the sweep file this writes and reads.
const VERSION: u32 = 1;
/// The most values a list or range of lengths may hold.
const MAX_VALUES: usize = 1000;
/// The most trials per cell.
const MAX_TRIALS: usize = 100_000;

/// The first line of a sweep file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    format: String,
    version: u32,
    spec: SweepSpec,
}

/// `10cm,15cm,20cm` or `10cm..30cm/2cm` (both ends included).
fn lengths(flag: &str, text: &str) -> Result<Vec<Cm>> {
    let bad = |m: String| bad_input(format!("{flag} {text}: {m}"));
    let one = |t: &str| crate::args::quantity::<Cm>(t).map_err(|e| bad(e.to_string()));
    let values = if let Some((start, rest)) = text.split_once("..") {
        let (end, step) = rest
            .split_once('/')
            .ok_or_else(|| bad("a range needs a step: `10cm..30cm/2cm`".into()))?;
        let (start, end, step) = (one(start)?, one(end)?, one(step)?);
        if end < start {
            return Err(bad("the range ends before it starts".into()));
        }
        let count = ((end.0 - start.0) / step.0 + 1e-9).floor() as usize + 1;
        if count > MAX_VALUES {
            return Err(bad(format!("{count} values; at most {MAX_VALUES}")));
        }
        (0..count).map(|k| Cm(start.0 + k as f64 * step.0)).collect()
    } else {
        let v: Vec<Cm> = text.split(',').map(|t| one(t.trim())).collect::<Result<_>>()?;
        if v.len() > MAX_VALUES {
            return Err(bad(format!("{} values; at most {MAX_VALUES}", v.len())));
        }
        v
    };
    Ok(values)
}

/// `K/N` with 1 ≤ K ≤ N.
fn shard(text: &str) -> Result<(usize, usize)> {
    let bad = || bad_input(format!("--shard {text}: write K/N with 1 ≤ K ≤ N (e.g. 3/8)"));
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) =
        (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Builds the sweep's specification from the flags.
fn spec(args: &SweepArgs) -> Result<SweepSpec> {
    let strip_lengths = args.strip_length.as_deref().ok_or_else(|| {
        bad_input("--strip-length: required (a list `10cm,15cm,20cm` or a range `10cm..30cm/2cm`)")
    })?;
    let base = super::scenario_for(args.model, args.scenario.as_deref())?;
    // The property overrides apply to every fabric of the sweep.
    let mut fabrics = if args.fabric_file.is_some() {
        let file = crate::cli::FabricArgs {
            fabric: None,
            fabric_file: args.fabric_file.clone(),
            overrides: args.overrides.clone(),
        };
        vec![super::specimen(&file)?]
    } else if args.fabric.is_empty() {
        vec![base.fabric.clone()]
    } else {
        let cat = Catalogue::embedded();
        args.fabric
            .iter()
            .map(|n| cat.get(n.trim()).cloned().map_err(|e| bad_input(format!("--fabric: {e}"))))
            .collect::<Result<_>>()?
    };
    for f in &mut fabrics {
        super::apply_overrides(&args.overrides, f);
    }
    let pinch_lengths = match &args.pinch_length {
        Some(t) => lengths("--pinch-length", t)?,
        None => vec![base.fingers.pinch_length],
    };
    let finger_gaps = match (&args.finger_gap, &args.finger_travel) {
        (Some(t), _) => lengths("--finger-gap", t)?,
        (None, Some(t)) => {
            // A travel list needs one pinch length to turn into gaps.
            let [big_l] = pinch_lengths[..] else {
                return Err(bad_input(
                    "--finger-travel: give one --pinch-length with it (or use --finger-gap)",
                ));
            };
            lengths("--finger-travel", t)?.into_iter().map(|d| big_l - d).collect()
        }
        (None, None) => vec![base.finger_gap()],
    };
    if !(1..=MAX_TRIALS).contains(&args.trials) {
        return Err(bad_input(format!(
            "--trials {}: must be between 1 and {MAX_TRIALS}",
            args.trials
        )));
    }
    let mut base = base;
    if let Some(v) = args.segment_length {
        base.strip.segment_length = v;
    }
    let defaults = Uncertainty::default();
    // A sweep of one measured fabric (`wipinch measure --into`) scatters each measured value by
    // its own uncertainty, unless a flag says otherwise or overrides the value.
    let measured = |m: Option<&wipinch_mech::Measured>, overridden: bool| match &fabrics[..] {
        [_] if !overridden => m.map(|m| m.cv),
        _ => None,
    };
    let (one, o) = (&fabrics[0].measured, &args.overrides);
    let measured_mu2 = measured(one.mu2_floor.as_ref(), o.mu2.is_some());
    let measured_mu1 = measured(one.mu1_pad.as_ref(), o.mu1.is_some());
    let measured_k =
        measured(one.bending_rigidity_gf_cm2_per_cm.as_ref(), o.bending_rigidity.is_some());
    let measured_rho = measured(one.areal_weight_g_per_cm2.as_ref(), o.areal_weight.is_some());
    let uncertainty = if args.deterministic {
        Uncertainty::none()
    } else {
        Uncertainty {
            cv_mu2: args.cv_mu2.or(measured_mu2).unwrap_or(defaults.cv_mu2),
            cv_mu1: args.cv_mu1.or(measured_mu1).unwrap_or(defaults.cv_mu1),
            cv_bending_rigidity: args
                .cv_bending_rigidity
                .or(measured_k)
                .unwrap_or(defaults.cv_bending_rigidity),
            cv_areal_weight: args
                .cv_areal_weight
                .or(measured_rho)
                .unwrap_or(defaults.cv_areal_weight),
            finger_placement_sd: args.placement_sd.map_or(defaults.finger_placement_sd, Cm::to_mm),
            strip_cut_sd: args.cut_sd.map_or(defaults.strip_cut_sd, Cm::to_mm),
        }
    };
    let spec = SweepSpec {
        base,
        params: SimParams { frame_interval_s: None, ..SimParams::default() },
        fabrics,
        pinch_lengths,
        finger_gaps,
        strip_lengths: lengths("--strip-length", strip_lengths)?,
        trials: args.trials,
        seed: args.seed,
        uncertainty,
    };
    // Every nominal cell must be a valid scenario (the flags that set it are named).
    for cell in spec.cells() {
        let sc = spec.nominal(&cell);
        sc.validate().and_then(|()| wipinch_sim::check_work_bound(&sc, &spec.params)).map_err(
            |e| {
                bad_input(format!(
                    "the cell L = {}, l = {}, L_e = {}: {e}",
                    cell.pinch_length, cell.finger_gap, cell.strip_length
                ))
            },
        )?;
    }
    Ok(spec)
}

/// The records of a sweep file after checking its header against `spec` (when given); a torn
/// last line (a crash mid-write) is dropped and reported as the byte length to keep.
pub(crate) fn read_file(
    path: &Path,
    spec: Option<&SweepSpec>,
) -> Result<(SweepSpec, Vec<TrialRecord>, u64)> {
    let shown = path.display();
    let text = super::read_text("sweep file", path, super::MAX_DATA_BYTES)?;
    let mut lines = text.split_inclusive('\n');
    let first = lines.next().unwrap_or_default();
    let header: Header = serde_json::from_str(first.trim_end())
        .map_err(|e| bad_input(format!("{shown}: line 1 is not a sweep header: {e}")))?;
    if header.format != FORMAT || header.version != VERSION {
        return Err(bad_input(format!(
            "{shown}: a `{}` file of version {}; this reads `{FORMAT}` version {VERSION}",
            header.format, header.version
        )));
    }
    // A header sized beyond what the flags allow is not one `sweep` wrote (and would size
    // the table's allocations).
    let s = &header.spec;
    let lists =
        [s.fabrics.len(), s.pinch_lengths.len(), s.finger_gaps.len(), s.strip_lengths.len()];
    if !(1..=MAX_TRIALS).contains(&s.trials)
        || lists.iter().any(|&n| n == 0 || n > MAX_VALUES)
        || s.total_trials() > MAX_TRIALS * MAX_VALUES
    {
        return Err(bad_input(format!(
            "{shown}: line 1: the sweep's specification holds {} trials per cell and lists of \
             {lists:?} fabrics, pinch lengths, gaps and strip lengths; a sweep has 1 to \
             {MAX_TRIALS} trials per cell, 1 to {MAX_VALUES} of each, at most {} trials",
            s.trials,
            MAX_TRIALS * MAX_VALUES
        )));
    }
    // Its scenario and fabrics within the ranges a scenario file's are held to: a table or a
    // figure is drawn from them.
    let fields = s.base.validate().and_then(|()| s.params.validate());
    let fabrics = s.fabrics.iter().try_for_each(|f| f.validate().map_err(wipinch_sim::Error::from));
    if let Err(e) = fields.and(fabrics) {
        return Err(bad_input(format!("{shown}: line 1: the sweep's specification: {e}")));
    }
    if let Some(spec) = spec
        && serde_json::to_value(spec)? != serde_json::to_value(&header.spec)?
    {
        return Err(bad_input(format!(
            "{shown}: holds another sweep (its header's specification differs from these \
             flags'); resume it with the flags that started it, or choose another --out"
        )));
    }
    let mut keep = first.len() as u64;
    let mut records = Vec::new();
    let total = header.spec.total_trials();
    let rest: Vec<&str> = lines.collect();
    for (k, line) in rest.iter().enumerate() {
        let last = k + 1 == rest.len();
        match serde_json::from_str::<TrialRecord>(line.trim_end()) {
            // A record's cell and trial must be its index's.
            Ok(r)
                if line.ends_with('\n')
                    && r.index < total
                    && r.cell == r.index / header.spec.trials
                    && r.trial == r.index % header.spec.trials =>
            {
                keep += line.len() as u64;
                records.push(r);
            }
            // A crash can only tear the last line.
            _ if last => break,
            _ => return Err(bad_input(format!("{shown}: line {} is not a trial record", k + 2))),
        }
    }
    Ok((header.spec, records, keep))
}

pub(crate) fn run(args: &SweepArgs) -> Result<()> {
    if let Some(SweepCommand::Report(r)) = &args.report {
        return report(r);
    }
    let spec = spec(args)?;
    spec.fabrics.iter().for_each(super::warn_if_wipe_cannot_work);
    let inputs = [args.scenario.as_deref(), args.fabric_file.as_deref()];
    check_shown(args.out.as_deref(), args.view.as_deref(), args.plot.as_deref(), &inputs)?;
    let (k, n) = args.shard.as_deref().map(shard).transpose()?.unwrap_or((1, 1));
    let mut records = Vec::new();
    let mut file = match &args.out {
        Some(path) => Some(open_out(path, &spec, args.resume, &mut records)?),
        None => None,
    };
    let done: std::collections::HashSet<usize> = records.iter().map(|r| r.index).collect();
    let pending: Vec<usize> =
        (0..spec.total_trials()).filter(|i| i % n == k - 1 && !done.contains(i)).collect();
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get),
        |j| j as usize,
    );
    let mut bar = Bar::new("sweep");
    bar.start(pending.len());
    let start = std::time::Instant::now();
    run_trials(&spec, &pending, jobs, |r| -> Result<()> {
        if let Some(f) = &mut file {
            // One line per trial, flushed at once: a crash loses at most the trial in flight.
            let mut line = serde_json::to_string(&r)?;
            line.push('\n');
            f.write_all(line.as_bytes())?;
            f.flush()?;
        }
        bar.trial_done();
        records.push(r);
        Ok(())
    })?;
    drop(bar);
    let secs = start.elapsed().as_secs_f64();
    let ours: Vec<TrialRecord> = records.into_iter().filter(|r| r.index % n == k - 1).collect();
    show(args.view.as_deref(), args.plot.as_deref(), &spec, &ours)?;
    let note = format!(
        "{} trials run in {secs:.1} s ({:.1} trials/s){}",
        pending.len(),
        pending.len() as f64 / secs.max(1e-9),
        if n > 1 {
            format!("; shard {k}/{n}: this table holds its trials only")
        } else {
            String::new()
        }
    );
    print_table(&spec, &table(&spec, &ours), args.json, &note)
}

/// Checks the outputs (`--out`, `--view`, `--plot`) before any trial runs.
fn check_shown(
    out: Option<&Path>,
    view: Option<&Path>,
    plot: Option<&Path>,
    inputs: &[Option<&Path>],
) -> Result<()> {
    super::OutputPlan::new(inputs.iter().copied())
        .file("--out", out)
        .file("--view", view)
        .file("--plot", plot)
        .check()?;
    if let Some(path) = plot {
        super::view::Figure::of("--plot", path)?;
    }
    Ok(())
}

/// Writes `--view` and `--plot` of the records.
fn show(
    view: Option<&Path>,
    plot: Option<&Path>,
    spec: &SweepSpec,
    records: &[TrialRecord],
) -> Result<()> {
    if view.is_none() && plot.is_none() {
        return Ok(());
    }
    let v = super::view::sweep_view(spec, records)?;
    if let Some(path) = view {
        super::view::write_report("--view", path, std::slice::from_ref(&v))?;
    }
    if let Some(path) = plot {
        let format = super::view::Figure::of("--plot", path)?;
        super::view::write_figure("--plot", path, format, &v)?;
    }
    Ok(())
}

/// Opens `--out` for appending: a new file gets the header; an existing one is resumed (or
/// refused without `--resume`), its torn last line cut off, its records loaded.
fn open_out(
    path: &Path,
    spec: &SweepSpec,
    resume: bool,
    records: &mut Vec<TrialRecord>,
) -> Result<std::fs::File> {
    let shown = path.display();
    if path.exists() {
        if !resume {
            return Err(bad_input(format!(
                "--out {shown}: exists; add --resume to continue it, or choose another path"
            )));
        }
        let (_, old, keep) = read_file(path, Some(spec))?;
        *records = old;
        let f = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("--out {shown}: cannot open"))?;
        f.set_len(keep).with_context(|| format!("--out {shown}: cannot cut its torn last line"))?;
        return Ok(f);
    }
    let header = Header { format: FORMAT.into(), version: VERSION, spec: spec.clone() };
    let mut text = serde_json::to_string(&header)?;
    text.push('\n');
    super::write_atomically("--out", path, text.as_bytes())?;
    std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .with_context(|| format!("--out {shown}: cannot open"))
}

/// `wipinch sweep report`: the files' union, checked to be one sweep, complete, without
/// duplicates.
fn report(args: &SweepReportArgs) -> Result<()> {
    let inputs: Vec<Option<&Path>> = args.files.iter().map(|p| Some(p.as_path())).collect();
    check_shown(None, args.view.as_deref(), args.plot.as_deref(), &inputs)?;
    let mut spec: Option<SweepSpec> = None;
    let mut records = Vec::new();
    let mut owner: std::collections::HashMap<usize, String> = Default::default();
    for path in &args.files {
        let (s, recs, _) = read_file(path, spec.as_ref())?;
        for r in recs {
            let shown = path.display().to_string();
            if let Some(other) = owner.insert(r.index, shown.clone()) {
                return Err(bad_input(format!(
                    "trial {} (cell {}, trial {}) is recorded twice: in {other} and in {shown}",
                    r.index, r.cell, r.trial
                )));
            }
            records.push(r);
        }
        spec = Some(s);
    }
    let spec = spec.expect("clap requires at least one file");
    let total = spec.total_trials();
    if records.len() != total {
        let missing = (0..total).find(|i| !owner.contains_key(i)).unwrap_or(0);
        return Err(bad_input(format!(
            "the files hold {} of the sweep's {total} trials (trial {missing} is the first \
             missing): resume the shards that did not finish",
            records.len()
        )));
    }
    show(args.view.as_deref(), args.plot.as_deref(), &spec, &records)?;
    print_table(&spec, &table(&spec, &records), args.json, "")
}

fn pct(rate: Option<f64>) -> String {
    rate.map_or("–".into(), |r| format!("{:.0} %", 100.0 * r))
}

fn print_table(spec: &SweepSpec, rows: &[TableRow], json: bool, note: &str) -> Result<()> {
    if json {
        let model = wipinch_sim::model::Model::of(&spec.base).name();
        return super::print_json(&serde_json::json!({ "model": model, "rows": rows }));
    }
    let mut out = std::io::stdout().lock();
    writeln!(out, "{}", wipinch_sim::model::summary(&spec.base))?;
    let u = &spec.uncertainty;
    writeln!(
        out,
        "{} trials per cell, seed {}; scatter: μ2 {:.0} %, μ1 {:.0} %, K′ {:.0} %, ρ {:.0} %, \
         placement {} mm, cut {} mm",
        spec.trials,
        spec.seed,
        100.0 * u.cv_mu2,
        100.0 * u.cv_mu1,
        100.0 * u.cv_bending_rigidity,
        100.0 * u.cv_areal_weight,
        u.finger_placement_sd.0,
        u.strip_cut_sd.0
    )?;
    // As wide as the longest name (a fabric changed by flags says so in its name).
    let w = rows.iter().map(|r| r.fabric.chars().count()).max().unwrap_or(0).max(14);
    write!(
        out,
        "{:<w$} {:>6} {:>6} {:>9} {:>10}",
        "fabric", "L cm", "l cm", "Eq.15 cm", "50 % at"
    )?;
    for l in &spec.strip_lengths {
        write!(out, " {:>8}", format!("{} {}", l.0, Cm::UNITS[0].0))?;
    }
    writeln!(out)?;
    for r in rows {
        let threshold = match (r.threshold_strip_length_cm, r.threshold) {
            (Some(t), _) => format!("{t:.1}"),
            (None, "below-range") => "below".into(),
            (None, "above-range") => "above".into(),
            _ => "–".into(),
        };
        write!(
            out,
            "{:<w$} {:>6.1} {:>6.1} {:>9.1} {:>10}",
            r.fabric, r.pinch_length_cm, r.l_cm, r.eq15_strip_length_cm, threshold
        )?;
        for c in &r.cells {
            write!(out, " {:>8}", pct(c.success_rate))?;
        }
        writeln!(out)?;
        // A sweep that pinches: the share of trials whose cloth came up in the jaws, under
        // the share that stands.
        if r.cells.iter().any(|c| c.pinch_rate.is_some()) {
            write!(out, "{:>w$} {:>34}", "", "pinched (steps f–h)")?;
            for c in &r.cells {
                write!(out, " {:>8}", pct(c.pinch_rate))?;
            }
            writeln!(out)?;
        }
        let failed: usize = r.cells.iter().map(|c| c.failed.values().sum::<usize>()).sum();
        if failed > 0 {
            writeln!(out, "  ({failed} trials of this row failed to run; not in the rates)")?;
        }
    }
    if !note.is_empty() {
        writeln!(out, "{note}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_ranges_of_lengths() {
        let v = lengths("--x", "10cm..30cm/2cm").unwrap();
        assert_eq!(v.len(), 11);
        assert!((v[10].0 - 30.0).abs() < 1e-12);
        assert_eq!(lengths("--x", "10cm, 15cm,200mm").unwrap(), vec![Cm(10.0), Cm(15.0), Cm(20.0)]);
        for bad in ["30cm..10cm/2cm", "10cm..30cm", "10cm..30cm/0cm", "10,15", ""] {
            assert!(lengths("--x", bad).is_err(), "{bad}");
        }
        assert_eq!(shard("3/8").unwrap(), (3, 8));
        for bad in ["0/3", "4/3", "3", "a/b"] {
            assert!(shard(bad).is_err(), "{bad}");
        }
    }
}
