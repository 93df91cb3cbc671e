//! A sweep as the viewer shows it: per row (fabric × L × l) the success rate against strip
//! length with its 95 % interval, the Eq. 15 length, the simulated threshold, and the paper's
//! measured rate where the paper measured that cell (Table 2).

use crate::Error;
use serde::Serialize;
use wipinch_mech::paper::Table2;
use wipinch_sim::sweep::{SweepSpec, TableCell, TableRow};

/// A cell the paper measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperCell {
    /// Strip length \[cm\].
    pub strip_length_cm: f64,
    /// Measured success rate, 0–1.
    pub success_rate: f64,
    /// Trials behind it.
    pub trials: usize,
}

/// One row of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRowView {
    /// Fabric name.
    pub fabric: String,
    /// Pinch length L \[cm\].
    pub pinch_length_cm: f64,
    /// Gap l \[cm\].
    pub l_cm: f64,
    /// Eq. 15's required strip length \[cm\].
    pub eq15_strip_length_cm: f64,
    /// The simulated 50 % strip length \[cm\], when the range brackets it.
    pub threshold_strip_length_cm: Option<f64>,
    /// `interpolated`, `below-range`, `above-range` or `unknown`.
    pub threshold: &'static str,
    /// The simulated cells.
    pub cells: Vec<TableCell>,
    /// The paper's measurements of this row, where it has them.
    pub paper: Vec<PaperCell>,
}

/// A sweep's table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepView {
    /// One line naming it.
    pub title: String,
    /// The rows.
    pub rows: Vec<SweepRowView>,
    /// The physics of its trials and the parameters they share.
    pub model: crate::ModelView,
}

impl SweepView {
    /// The view of a sweep's table (from [`wipinch_sim::sweep::table`]).
    pub fn new(spec: &SweepSpec, rows: &[TableRow]) -> Result<Self, Error> {
        if rows.is_empty() {
            return Err(Error::Empty { what: "sweep", message: "its table has no row".into() });
        }
        let paper = Table2::embedded();
        let rows = rows
            .iter()
            .map(|r| SweepRowView {
                fabric: r.fabric.clone(),
                pinch_length_cm: r.pinch_length_cm,
                l_cm: r.l_cm,
                eq15_strip_length_cm: r.eq15_strip_length_cm,
                threshold_strip_length_cm: r.threshold_strip_length_cm,
                threshold: r.threshold,
                paper: paper_row(&paper, r),
                cells: r.cells.clone(),
            })
            .collect();
        let done: usize = spec.total_trials();
        Ok(Self {
            title: format!(
                "sweep: {} trials per cell, seed {}, {done} trials in all",
                spec.trials, spec.seed
            ),
            rows,
            model: crate::ModelView::of_sweep(spec),
        })
    }
}

/// The paper's cells of a row: every strip length it measured for this fabric, L and l.
fn paper_row(paper: &Table2, r: &TableRow) -> Vec<PaperCell> {
    let Some(row) = paper.row(&r.fabric, r.pinch_length_cm, r.l_cm) else {
        return Vec::new();
    };
    row.cells()
        .into_iter()
        .map(|(len, pct)| PaperCell {
            strip_length_cm: len,
            success_rate: pct / 100.0,
            trials: paper.trials_per_cell,
        })
        .collect()
}
