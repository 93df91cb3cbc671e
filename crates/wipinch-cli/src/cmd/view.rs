//! `wipinch view`: one self-contained HTML report of run, sweep and plan files, and their static
//! figures; also the writer behind `simulate`, `detect` and `sweep --view`.

use crate::bad_input;
use crate::cli::ViewArgs;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use wipinch_sim::RunFile;
use wipinch_sim::sweep::{SweepSpec, TrialRecord, table};
use wipinch_viz::{RunView, SweepView, View};

/// Writes the report page of `views` to `path` (whole or not at all).
pub(crate) fn write_report(flag: &str, path: &Path, views: &[View]) -> Result<()> {
    super::write_atomically(flag, path, wipinch_viz::report_html(views).as_bytes())
}

/// The views of a plan: the plan itself, and its simulated trial of steps (b)–(h) when the
/// plan's scenario runs.
pub(crate) fn plan_views(plan: &wipinch_plan::Plan) -> Result<Vec<View>> {
    let params = wipinch_sim::SimParams::default();
    let trial = super::simulate::run_to_memory(&plan.scenario, &params).ok().map(|(_, run)| run);
    plan_report_views(plan, trial.as_ref())
}

/// The views of a plan and of its simulated trial of steps (b)–(h), if it ran.
pub(crate) fn plan_report_views(
    plan: &wipinch_plan::Plan,
    trial: Option<&RunFile>,
) -> Result<Vec<View>> {
    let mut views = vec![View::Plan(Box::new(wipinch_viz::PlanView::new(plan, trial)))];
    if let Some(run) = trial {
        let mut v = RunView::new(run).map_err(|e| bad_input(format!("the plan's trial: {e}")))?;
        v.title = format!("the plan's trial of steps (b)–(h): {}", v.title);
        views.push(View::Run(Box::new(v)));
    }
    Ok(views)
}

/// A figure format, from a path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Figure {
    Svg,
    Png,
}

impl Figure {
    /// The format `path` names by its extension.
    pub(crate) fn of(flag: &str, path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Self::Svg),
            Some("png") => Ok(Self::Png),
            _ => Err(bad_input(format!(
                "{flag} {}: the figure's format comes from its extension: .svg or .png",
                path.display()
            ))),
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Self::Svg => "svg",
            Self::Png => "png",
        }
    }
}

/// Writes the static figure of `view` to `path` in `format`; a detection has none (its
/// figure is `detect --overlay`), so it returns false.
pub(crate) fn write_figure(flag: &str, path: &Path, format: Figure, view: &View) -> Result<bool> {
    let bytes = match (view, format) {
        (View::Run(r), Figure::Svg) => wipinch_viz::plot::run_svg(r)?.into_bytes(),
        (View::Run(r), Figure::Png) => wipinch_viz::plot::run_png(r)?,
        (View::Sweep(s), Figure::Svg) => wipinch_viz::plot::sweep_svg(s)?.into_bytes(),
        (View::Sweep(s), Figure::Png) => wipinch_viz::plot::sweep_png(s)?,
        (View::Detection(_) | View::Plan(_), _) => return Ok(false),
    };
    super::write_atomically(flag, path, &bytes)?;
    Ok(true)
}

/// The view of a run file already read.
pub(crate) fn run_view(what: &str, run: &RunFile) -> Result<View> {
    let v = RunView::new(run).map_err(|e| bad_input(format!("{what}: {e}")))?;
    Ok(View::Run(Box::new(v)))
}

/// The view of a sweep's records.
pub(crate) fn sweep_view(spec: &SweepSpec, records: &[TrialRecord]) -> Result<View> {
    let v = SweepView::new(spec, &table(spec, records)).map_err(|e| bad_input(e.to_string()))?;
    Ok(View::Sweep(Box::new(v)))
}

/// One input file, read and recognised.
enum Input {
    Run(Box<RunFile>),
    Plan(Box<wipinch_plan::Plan>),
    Sweep(Box<SweepSpec>, Vec<TrialRecord>),
}

fn read_input(path: &Path) -> Result<Input> {
    let shown = path.display();
    let text = super::read_text("FILE", path, super::MAX_DATA_BYTES)?;
    let first_line = text.lines().next().unwrap_or_default();
    // Probed through structs that skip what they do not name: a run file is one line of up to
    // 256 MiB, which as a `serde_json::Value` took eight times its size.
    #[derive(serde::Deserialize)]
    struct Format {
        format: Option<String>,
    }
    let format = |s: &str| serde_json::from_str::<Format>(s).ok().and_then(|f| f.format);
    // A plan file names its format in its first lines.
    let head: String = text.chars().take(200).collect();
    if head.contains(&format!("\"{}\"", wipinch_plan::FORMAT)) {
        let plan =
            wipinch_plan::Plan::from_json(&text).map_err(|e| bad_input(format!("{shown}: {e}")))?;
        return Ok(Input::Plan(Box::new(plan)));
    }
    if format(first_line).as_deref() == Some(super::sweep::FORMAT) {
        let (spec, records, _) = super::sweep::read_file(path, None)?;
        return Ok(Input::Sweep(Box::new(spec), records));
    }
    match RunFile::from_json(&text) {
        Ok(run) => Ok(Input::Run(Box::new(run))),
        Err(e) => {
            #[derive(serde::Deserialize)]
            struct Detection {
                candidates: Option<serde::de::IgnoredAny>,
                plane_camera: Option<serde::de::IgnoredAny>,
            }
            let is_detection = serde_json::from_str::<Detection>(&text)
                .is_ok_and(|d| d.candidates.is_some() && d.plane_camera.is_some());
            if is_detection {
                return Err(bad_input(format!(
                    "{shown}: a `detect --json` result holds no depth frame to draw; write its \
                     report with `wipinch detect DEPTH --camera … --view report.html`"
                )));
            }
            Err(bad_input(format!(
                "{shown}: neither a run file (`simulate --out`), a sweep file (`sweep --out`) nor a \
                 plan file (`plan --out`): {e}"
            )))
        }
    }
}

pub(crate) fn run(args: &ViewArgs) -> Result<()> {
    let inputs = args.files.iter().map(|p| Some(p.as_path()));
    let mut plan = super::OutputPlan::new(inputs).file("--out", Some(&args.out));
    for (flag, dir) in [("--svg", &args.svg), ("--png", &args.png)] {
        if let Some(dir) = dir {
            plan = plan.folder(flag, dir, []);
        }
    }
    plan.check()?;
    let formats: Vec<(Figure, &PathBuf)> = [(Figure::Svg, &args.svg), (Figure::Png, &args.png)]
        .into_iter()
        .filter_map(|(f, d)| d.as_ref().map(|d| (f, d)))
        .collect();
    // Views in the files' order; the files of one sweep (its shards) merge into one view.
    enum Slot {
        Done(View),
        Sweep(usize),
    }
    let mut slots: Vec<(String, Slot)> = Vec::new();
    let mut sweeps: Vec<(SweepSpec, Vec<TrialRecord>)> = Vec::new();
    for path in &args.files {
        let stem = path.file_stem().map_or("view".into(), |s| s.to_string_lossy().into_owned());
        match read_input(path)? {
            Input::Run(run) => {
                slots.push((stem, Slot::Done(run_view(&path.display().to_string(), &run)?)));
            }
            Input::Plan(plan) => {
                for (k, v) in plan_views(&plan)?.into_iter().enumerate() {
                    let name = if k == 0 { stem.clone() } else { format!("{stem}-trial") };
                    slots.push((name, Slot::Done(v)));
                }
            }
            Input::Sweep(spec, records) => match sweeps.iter().position(|(s, _)| *s == *spec) {
                Some(k) => sweeps[k].1.extend(records),
                None => {
                    slots.push((stem, Slot::Sweep(sweeps.len())));
                    sweeps.push((*spec, records));
                }
            },
        }
    }
    let mut stems: Vec<String> = Vec::with_capacity(slots.len());
    let mut views = Vec::with_capacity(slots.len());
    for (stem, slot) in slots {
        // Two inputs of one name in different folders get figures of different names.
        let taken = |s: &String| stems.contains(s);
        let unique = std::iter::once(stem.clone())
            .chain((2..).map(|k| format!("{stem}-{k}")))
            .find(|s| !taken(s))
            .unwrap_or(stem);
        stems.push(unique);
        views.push(match slot {
            Slot::Done(v) => v,
            Slot::Sweep(k) => sweep_view(&sweeps[k].0, &sweeps[k].1)?,
        });
    }
    write_report("--out", &args.out, &views)?;
    let mut out = std::io::stdout().lock();
    let n = views.len();
    let plural = if n == 1 { "view" } else { "views" };
    writeln!(out, "report written to {} ({n} {plural})", args.out.display())?;
    for (format, dir) in formats {
        std::fs::create_dir_all(dir).with_context(|| {
            format!("--{} {}: cannot create the folder", format.extension(), dir.display())
        })?;
        for (stem, view) in stems.iter().zip(&views) {
            let path = dir.join(format!("{stem}.{}", format.extension()));
            if write_figure(&format!("--{}", format.extension()), &path, format, view)? {
                writeln!(out, "figure written to {}", path.display())?;
            }
        }
    }
    Ok(())
}
