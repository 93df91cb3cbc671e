//! # wipinch-viz
//!
//! See what wipinch computed: a **self-contained HTML viewer** (one file, all script, style and
//! data inline, no network, opens from `file://`) of simulator runs, pinch-candidate detections
//! success-rate sweeps and plans, and **static figures** (SVG and PNG, drawn with plotters and the
//! DejaVu Sans font shipped in `assets/`) of the same plots for papers.
//!
//! Each input becomes a view built from its own crate's types — a run from
//! [`wipinch_sim::RunFile`], a detection from [`wipinch_percept::Detection`] with its frame, a
//! sweep from [`wipinch_sim::sweep::TableRow`]s — and [`report_html`] writes any number of views
//! into one page.
//!
//! In the page, each view is a tab. A run opens on the last frame of its wipe (the wrinkle at
//! full height under the pads), a plan on the start of its step (c); a run, a plan and a sweep
//! each end with a [`ModelView`] panel: the physics (elastic, kinetic or hysteretic) and every
//! parameter, read from the scenario that ran. The address says what is shown:
//! `report.html#tab=run&t=1.5` opens the tab `run` at t = 1.5 s, and the hash follows the tab
//! and the time the reader picks. A tab's name is its view's kind (`run`, `plan`, `sweep`,
//! `detection`), with `-2`, `-3`, … for a second, third, … view of that kind: a plan's report
//! holds `plan` and `run` (its trial).
//!
//! [`mcap::run_to_mcap`] writes a run as an MCAP log for Foxglove (the strip, the pads, contact
//! forces, a 3D scene, the verdict).
//!
//! ```
//! use wipinch_sim::{RunFile, RunFileWriter, RunHeader, Scenario, SimParams};
//! let mut sc = Scenario::default();
//! sc.strip.segment_length = wipinch_mech::units::Mm(4.0);
//! let params = SimParams::default();
//! let mut writer = RunFileWriter::new(Vec::new(), &RunHeader::new(&sc, &params))?;
//! let outcome = wipinch_sim::simulate(&sc, &params, &mut writer)?;
//! let run = RunFile::from_json(std::str::from_utf8(&writer.finish(&outcome)?)?)?;
//! let view = wipinch_viz::RunView::new(&run)?;
//! let html = wipinch_viz::report_html(&[wipinch_viz::View::Run(Box::new(view))]);
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod detection;
mod encode;
mod html;
pub mod mcap;
mod model;
mod plan;
pub mod plot;
mod run;
mod sweep;

pub use detection::{CandidateView, DetectionView};
pub use html::report_html;
pub use model::{ModelView, Param, ParamGroup};
pub use plan::{CheckRow, JointSeries, PlanStage, PlanView, SideView};
pub use run::{Configuration, RunView, Series, StageSpan, StateView, StepView, ViewLimits};
pub use sweep::{PaperCell, SweepRowView, SweepView};

/// One thing a report shows.
#[derive(Debug, Clone, serde::Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum View {
    /// A simulator run.
    Run(Box<RunView>),
    /// A pinch-candidate detection on its depth frame.
    Detection(Box<DetectionView>),
    /// A success-rate sweep.
    Sweep(Box<SweepView>),
    /// A plan of the pinch sequence for the hand.
    Plan(Box<PlanView>),
}

/// What can go wrong building a view or a figure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The input holds nothing to show.
    #[error("{what}: {message}")]
    Empty {
        /// Which input.
        what: &'static str,
        /// What is missing.
        message: String,
    },
    /// Drawing a figure failed.
    #[error("drawing the figure failed: {0}")]
    Plot(String),
    /// Encoding an image failed.
    #[error("encoding a PNG failed: {0}")]
    Png(String),
}
