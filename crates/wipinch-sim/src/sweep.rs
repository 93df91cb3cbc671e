//! Monte Carlo sweeps of the pinch trial: for each condition (fabric × pinch length L × finger
//! gap l × strip length L_e) a number of trials whose parameters are drawn around the nominal
//! setup, and the success-rate table the paper reports (Table 2), with confidence intervals,
//! the Eq. 15 length and the simulated threshold.
//!
//! **Seeding.** Trial `t` of cell `c` draws its parameters from its own random stream, seeded by
//! mixing `(seed, c, t)` through SplitMix64 (a counter-based construction: the stream depends on
//! the indices alone), so a trial's parameters never depend on scheduling, thread count, sharding
//! or resumption.

use crate::scenario::{Scenario, SimParams};
use crate::trial::{Discard, Outcome, simulate};
use serde::{Deserialize, Serialize};
use wipinch_mech::Specimen;
use wipinch_mech::equations::required_strip_length;
use wipinch_mech::units::{Cm, GfCm2PerCm, GfPerCm2, Mm, Mu};

/// How far a trial's parameters scatter around the nominal setup. Coefficients of variation are
/// fractions (0.1 = 10 %); each factor is drawn as `1 + cv·z` with `z` standard normal truncated
/// to |z| ≤ 3 (so it stays positive for cv < 1/3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Uncertainty {
    /// Of μ2 (fabric–floor). Default 0.10: the paper's own spread (1.07 measured, 1.00 on another
    /// board of the same kind) is 7 %, and friction of cloth varies with humidity and wear.
    pub cv_mu2: f64,
    /// Of μ1 (pad–fabric). Default 0.05: a clean silicone pad is steadier than the floor.
    pub cv_mu1: f64,
    /// Of K′. Default 0.10: KES-FB2 bending repeats within 5–10 % between specimens of a cloth.
    pub cv_bending_rigidity: f64,
    /// Of ρ. Default 0.03: areal weight is weighed to a few per cent.
    pub cv_areal_weight: f64,
    /// Standard deviation of where each finger lands along the strip. Default 1 mm: a SCARA arm
    /// repeats to well under that, the cloth's position is known to about it.
    #[serde(rename = "finger_placement_sd_mm")]
    pub finger_placement_sd: Mm,
    /// Standard deviation of the strip's cut length. Default 1 mm: cut with scissors to a mark.
    #[serde(rename = "strip_cut_sd_mm")]
    pub strip_cut_sd: Mm,
}

impl Default for Uncertainty {
    fn default() -> Self {
        Self {
            cv_mu2: 0.10,
            cv_mu1: 0.05,
            cv_bending_rigidity: 0.10,
            cv_areal_weight: 0.03,
            finger_placement_sd: Mm(1.0),
            strip_cut_sd: Mm(1.0),
        }
    }
}

impl Uncertainty {
    /// No scatter at all: every trial of a cell is the nominal one.
    pub fn none() -> Self {
        Self {
            cv_mu2: 0.0,
            cv_mu1: 0.0,
            cv_bending_rigidity: 0.0,
            cv_areal_weight: 0.0,
            finger_placement_sd: Mm(0.0),
            strip_cut_sd: Mm(0.0),
        }
    }
}

/// Everything that defines a sweep (written as the first line of its JSONL file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The nominal scenario every trial starts from (its fabric, lengths and gap are replaced
    /// per cell).
    pub base: Scenario,
    /// Solver tunables of every trial.
    pub params: SimParams,
    /// The fabrics (rows).
    pub fabrics: Vec<Specimen>,
    /// Pinch lengths L (rows).
    #[serde(rename = "pinch_lengths_cm")]
    pub pinch_lengths: Vec<Cm>,
    /// Finger gaps l after the wipe (rows).
    #[serde(rename = "finger_gaps_cm")]
    pub finger_gaps: Vec<Cm>,
    /// Strip lengths L_e (columns).
    #[serde(rename = "strip_lengths_cm")]
    pub strip_lengths: Vec<Cm>,
    /// Trials per cell.
    pub trials: usize,
    /// The sweep's seed.
    pub seed: u64,
    /// The parameter scatter.
    pub uncertainty: Uncertainty,
}

/// One condition of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Index into [`SweepSpec::fabrics`].
    pub fabric: usize,
    /// Pinch length L.
    pub pinch_length: Cm,
    /// Finger gap l.
    pub finger_gap: Cm,
    /// Strip length L_e.
    pub strip_length: Cm,
}

/// How one trial ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrialEnd {
    /// A wrinkle formed and stands.
    Stands,
    /// A wrinkle formed and did not stand.
    Collapses,
    /// No wrinkle formed.
    NoWrinkle,
    /// The run failed; the kind of failure (never counted as a collapse).
    Failed(String),
}

/// One finished trial (a line of the JSONL file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialRecord {
    /// `cell × trials + trial`: the trial's place in the sweep.
    pub index: usize,
    /// The cell.
    pub cell: usize,
    /// The trial within the cell.
    pub trial: usize,
    /// How it ended.
    pub end: TrialEnd,
    /// Peak height before release (0 for a failed run).
    #[serde(rename = "peak_height_before_mm")]
    pub peak_height_before: Mm,
    /// Peak height after settling (0 for a failed run).
    #[serde(rename = "peak_height_after_mm")]
    pub peak_height_after: Mm,
    /// The trial's own (scattered) floor friction μ2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu2: Option<f64>,
    /// [`Outcome::floor_mu_needed`]: what the final arch's feet need; beside `mu2`, the
    /// trial's margin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor_mu_needed: Option<f64>,
    /// Whether the pinch, steps (f)–(h), held the cloth, where the sweep's scenario asks for
    /// it (`[pinch]`; a wrinkle that does not stand is not pinched).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinched: Option<bool>,
}

/// SplitMix64: a counter-based generator (one 64-bit state, each output a bijective mix of the
/// next counter value).
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// The stream of trial `trial` of cell `cell`: the seed and both indices mixed in turn.
    fn for_trial(seed: u64, cell: usize, trial: usize) -> Self {
        let mut g = Self(seed);
        let a = g.next() ^ cell as u64;
        let mut g = Self(a);
        let b = g.next() ^ trial as u64;
        Self(Self(b).next())
    }

    /// Uniform in (0, 1).
    fn uniform(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal truncated to |z| ≤ 3 (Box–Muller, redrawn beyond).
    pub(crate) fn normal(&mut self) -> f64 {
        loop {
            let (u, v) = (self.uniform(), self.uniform());
            let z = (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos();
            if z.abs() <= 3.0 {
                return z;
            }
        }
    }
}

impl SweepSpec {
    /// The cells in table order: fabric × pinch length × finger gap × strip length.
    pub fn cells(&self) -> Vec<Cell> {
        let mut out = Vec::new();
        for fabric in 0..self.fabrics.len() {
            for &pinch_length in &self.pinch_lengths {
                for &finger_gap in &self.finger_gaps {
                    for &strip_length in &self.strip_lengths {
                        out.push(Cell { fabric, pinch_length, finger_gap, strip_length });
                    }
                }
            }
        }
        out
    }

    /// Cell `index` of [`SweepSpec::cells`], without building the list.
    pub fn cell(&self, index: usize) -> Cell {
        let (nl, ng, ns) =
            (self.pinch_lengths.len(), self.finger_gaps.len(), self.strip_lengths.len());
        Cell {
            fabric: index / (nl * ng * ns),
            pinch_length: self.pinch_lengths[index / (ng * ns) % nl],
            finger_gap: self.finger_gaps[index / ns % ng],
            strip_length: self.strip_lengths[index % ns],
        }
    }

    /// Number of trials in the sweep (saturating: a specification read from a file may
    /// claim any sizes).
    pub fn total_trials(&self) -> usize {
        [self.pinch_lengths.len(), self.finger_gaps.len(), self.strip_lengths.len(), self.trials]
            .into_iter()
            .fold(self.fabrics.len(), usize::saturating_mul)
    }

    /// The nominal scenario of a cell (no scatter).
    pub fn nominal(&self, cell: &Cell) -> Scenario {
        let mut sc = self.base.clone();
        sc.fabric = self.fabrics[cell.fabric].clone();
        sc.fingers.pinch_length = cell.pinch_length;
        sc.fingers.travel = cell.pinch_length - cell.finger_gap;
        sc.strip.length = cell.strip_length;
        sc
    }

    /// The scenario of trial `trial` of cell `cell`: the nominal one with its parameters drawn
    /// from the trial's own stream (module docs).
    pub fn trial_scenario(&self, cell_index: usize, trial: usize) -> Scenario {
        let mut sc = self.nominal(&self.cell(cell_index));
        let u = &self.uncertainty;
        let mut g = SplitMix64::for_trial(self.seed, cell_index, trial);
        let mut factor = |cv: f64| 1.0 + cv * g.normal();
        let f = &mut sc.fabric;
        f.mu2_floor = Mu(f.mu2_floor.0 * factor(u.cv_mu2));
        f.mu1_pad = Mu(f.mu1_pad.0 * factor(u.cv_mu1));
        f.fabric.bending_rigidity =
            GfCm2PerCm(f.fabric.bending_rigidity.0 * factor(u.cv_bending_rigidity));
        f.fabric.areal_weight = GfPerCm2(f.fabric.areal_weight.0 * factor(u.cv_areal_weight));
        let mut shift = |sd: Mm| sd.0 * g.normal();
        // Placement errors of the two fingers move the pinch length and the strip's centre.
        let (di, dj) = (shift(u.finger_placement_sd), shift(u.finger_placement_sd));
        sc.fingers.pinch_length = sc.fingers.pinch_length + Mm(dj - di).to_cm();
        sc.strip.offset = sc.strip.offset - Mm(0.5 * (di + dj)).to_cm();
        sc.strip.length = sc.strip.length + Mm(shift(u.strip_cut_sd)).to_cm();
        // A strip that varies along its length gets its own profile in every trial (drawn
        // last, so the draws above are those of a uniform strip).
        if !sc.variation.is_uniform() {
            sc.variation.seed = g.next();
        }
        sc
    }

    /// Runs trial `index` (`cell × trials + trial`).
    pub fn run_trial(&self, index: usize) -> TrialRecord {
        let (cell, trial) = (index / self.trials, index % self.trials);
        let sc = self.trial_scenario(cell, trial);
        let params = SimParams { frame_interval_s: None, ..self.params.clone() };
        let result: Result<Outcome, crate::Error> = simulate(&sc, &params, &mut Discard);
        let pinched = result.as_ref().ok().and_then(|o| o.pinch.as_ref()).map(|p| p.pinched);
        let (end, before, after, needed) = match result {
            Ok(o) => {
                let unresolved = o
                    .shape
                    .as_ref()
                    .is_some_and(|s| s.verdict == crate::criterion::ShapeVerdict::NotAtRest);
                let end = match (o.formed, o.stands) {
                    (_, true) => TrialEnd::Stands,
                    // Still moving at the end of the extended settle: no verdict, counted with
                    // the trials that did not give one.
                    (true, false) if unresolved => TrialEnd::Failed("unresolved".into()),
                    (true, false) => TrialEnd::Collapses,
                    (false, false) => TrialEnd::NoWrinkle,
                };
                (end, o.peak_height_before, o.peak_height_after, o.floor_mu_needed)
            }
            Err(e) => (TrialEnd::Failed(failure_kind(&e)), Mm(0.0), Mm(0.0), None),
        };
        TrialRecord {
            index,
            cell,
            trial,
            end,
            peak_height_before: before,
            peak_height_after: after,
            mu2: Some(sc.fabric.mu2_floor.0),
            floor_mu_needed: needed,
            pinched,
        }
    }
}

/// The kind of a failed trial, for counting: the variant, not its numbers.
fn failure_kind(e: &crate::Error) -> String {
    use crate::Error as E;
    use crate::world::StepError as S;
    match e {
        E::StepFailed { reason, .. } => match reason {
            S::NotConverged { .. } => "not-converged",
            S::ActiveSetCycling { .. } => "active-set-cycling",
            S::NonFinite => "non-finite",
            S::Folded { .. } => "folded",
            S::SelfCrossed => "self-crossed",
            S::Penetrated { .. } => "penetrated",
            S::LeftFace { .. } => "left-face",
        }
        .into(),
        E::WorkExceeded { .. } => "work-exceeded".into(),
        E::OutOfRange(_) | E::Fabric(_) => "invalid-trial-parameters".into(),
        _ => "other".into(),
    }
}

/// How far a study of many trials has got, told to a caller that shows it (the library never
/// prints). It counts trials: a trial's cost follows its outcome more than its size (a 10 cm
/// hysteretic strip that collapses takes twice the time of a 30 cm one that stands), so
/// weighing trials by their node count made the pace no steadier.
pub trait Progress {
    /// Once, before the first trial: how many trials the study runs.
    fn start(&mut self, trials: usize);
    /// One more trial done.
    fn trial_done(&mut self);
}

/// No progress shown.
impl Progress for () {
    fn start(&mut self, _: usize) {}
    fn trial_done(&mut self) {}
}

/// The most worker threads a study runs on (a `--jobs` above it is refused by the CLI and
/// clamped here): far more than the cores of any machine the trials are worth spreading over,
/// few enough that their stacks fit a modest address space.
pub const MAX_JOBS: usize = 1024;

/// The most worker threads started per core of the machine: more add no speed, only stacks
/// (2 MiB of address space each; 1024 of them overran a 2 GiB limit, and std aborts a thread
/// that cannot map its signal stack before any error can be returned).
pub const MAX_JOBS_PER_CORE: usize = 4;

/// Runs the trials `indices` on `jobs` threads (at most [`MAX_JOBS`] and
/// [`MAX_JOBS_PER_CORE`] per core), handing each record to
/// `done` in index order (so a file written from `done` is the same whatever `jobs` is). Work
/// goes in chunks of a few trials per thread; `done` returning an error stops the sweep. Where
/// the system refuses that many threads, half as many are tried, down to one; where it refuses
/// even one, the trials run on the calling thread — the records are the same either way.
pub fn run_trials<E>(
    spec: &SweepSpec,
    indices: &[usize],
    jobs: usize,
    mut done: impl FnMut(TrialRecord) -> Result<(), E>,
) -> Result<(), E> {
    use rayon::prelude::*;
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let wanted = jobs.clamp(1, MAX_JOBS.min(MAX_JOBS_PER_CORE * cores));
    let pool = std::iter::successors(Some(wanted), |&j| (j > 1).then_some(j / 2))
        .find_map(|j| rayon::ThreadPoolBuilder::new().num_threads(j).build().ok().map(|p| (p, j)));
    let per_chunk = 4 * pool.as_ref().map_or(1, |(_, j)| *j);
    for chunk in indices.chunks(per_chunk) {
        let records: Vec<TrialRecord> = match &pool {
            Some((pool, _)) => {
                pool.install(|| chunk.par_iter().map(|&i| spec.run_trial(i)).collect())
            }
            None => chunk.iter().map(|&i| spec.run_trial(i)).collect(),
        };
        for r in records {
            done(r)?;
        }
    }
    Ok(())
}

/// One cell of the success-rate table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableCell {
    /// Strip length L_e \[cm\].
    pub strip_length_cm: f64,
    /// Trials recorded (failed ones included).
    pub trials: usize,
    /// Trials whose wrinkle stands.
    pub successes: usize,
    /// Trials that failed to run, by kind (not counted as collapses or in the rate).
    pub failed: std::collections::BTreeMap<String, usize>,
    /// Successes over the trials that ran (absent if none ran).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub success_rate: Option<f64>,
    /// Wilson score 95 % interval of the success rate (absent if no trial ran).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ci95: Option<[f64; 2]>,
    /// Where the sweep pinches (`[pinch]`): the trials that ran whose cloth was pinched.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pinched: Option<usize>,
    /// Their share of the trials that ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pinch_rate: Option<f64>,
    /// Wilson score 95 % interval of the pinch rate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pinch_ci95: Option<[f64; 2]>,
}

/// One row of the table: a fabric, L and l over every strip length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// Fabric name.
    pub fabric: String,
    /// Pinch length L \[cm\].
    pub pinch_length_cm: f64,
    /// Finger gap l \[cm\].
    pub l_cm: f64,
    /// Eq. 15's required strip length at this L \[cm\].
    pub eq15_strip_length_cm: f64,
    /// The strip length at which the success rate crosses 50 %, linearly interpolated between
    /// the first pair of columns that brackets it; absent when the range does not bracket it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threshold_strip_length_cm: Option<f64>,
    /// Where the threshold lies: `interpolated`, `below-range` (the first column already
    /// succeeds at least half the time), `above-range` (no column does), or `unknown`.
    pub threshold: &'static str,
    /// The cells, in strip-length order.
    pub cells: Vec<TableCell>,
}

/// The Wilson score interval at 95 % for `k` successes in `n` trials.
pub fn wilson_ci95(k: usize, n: usize) -> Option<[f64; 2]> {
    if n == 0 {
        return None;
    }
    let (all, none) = (k >= n, k == 0);
    let (z, n, p) = (1.959_963_984_540_054, n as f64, k as f64 / n as f64);
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    // At k = 0 and k = n the interval ends exactly at 0 and 1 (the closed form); computed, they
    // round to one ulp inside, which would leave a measured 0 % or 100 % out of its band.
    let low = if none { 0.0 } else { (centre - half).max(0.0) };
    let high = if all { 1.0 } else { (centre + half).min(1.0) };
    Some([low, high])
}

/// The success-rate table of the records given (any subset of the sweep's trials; the last
/// record of an index counts).
pub fn table(spec: &SweepSpec, records: &[TrialRecord]) -> Vec<TableRow> {
    let cells = spec.cells();
    let columns = spec.strip_lengths.len();
    let mut tally = vec![(0usize, 0usize, std::collections::BTreeMap::new()); cells.len()];
    // Per cell: the trials that ran with a pinch verdict, and those pinched.
    let mut pinch = vec![(0usize, 0usize); cells.len()];
    let mut seen = vec![false; spec.total_trials()];
    for r in records.iter().rev() {
        if r.index >= seen.len() || seen[r.index] {
            continue;
        }
        seen[r.index] = true;
        // The cell is the index's (a record read from a file may carry another).
        let t = &mut tally[r.index / spec.trials];
        if let Some(p) = r.pinched {
            let c = &mut pinch[r.index / spec.trials];
            (c.0, c.1) = (c.0 + 1, c.1 + usize::from(p));
        }
        match &r.end {
            TrialEnd::Failed(kind) => *t.2.entry(kind.clone()).or_insert(0) += 1,
            end => {
                t.0 += 1;
                t.1 += usize::from(*end == TrialEnd::Stands);
            }
        }
    }
    cells
        .chunks(columns)
        .zip(tally.chunks(columns).zip(pinch.chunks(columns)))
        .map(|(row_cells, (row_tally, row_pinch))| {
            let c = &row_cells[0];
            let f = &spec.fabrics[c.fabric];
            let eq15 = required_strip_length(
                f.fabric.bending_rigidity,
                f.mu2_floor,
                f.fabric.areal_weight,
                c.pinch_length,
            );
            let cells: Vec<TableCell> = row_cells
                .iter()
                .zip(row_tally.iter().zip(row_pinch))
                .map(|(cell, ((ran, ok, failed), &(judged, pinched)))| TableCell {
                    strip_length_cm: cell.strip_length.0,
                    trials: ran + failed.values().sum::<usize>(),
                    successes: *ok,
                    failed: failed.clone(),
                    success_rate: (*ran > 0).then(|| *ok as f64 / *ran as f64),
                    ci95: wilson_ci95(*ok, *ran),
                    pinched: (judged > 0).then_some(pinched),
                    pinch_rate: (judged > 0).then(|| pinched as f64 / judged as f64),
                    pinch_ci95: (judged > 0).then(|| wilson_ci95(pinched, judged)).flatten(),
                })
                .collect();
            TableRow {
                fabric: f.fabric.name.clone(),
                pinch_length_cm: c.pinch_length.0,
                l_cm: c.finger_gap.0,
                eq15_strip_length_cm: eq15.0,
                threshold_strip_length_cm: threshold(&cells),
                threshold: threshold_kind(&cells),
                cells,
            }
        })
        .collect()
}

/// Where the 50 % threshold lies relative to the columns (see [`TableRow::threshold`]).
fn threshold_kind(cells: &[TableCell]) -> &'static str {
    let rates: Vec<f64> = cells.iter().filter_map(|c| c.success_rate).collect();
    if threshold(cells).is_some() {
        "interpolated"
    } else if rates.first().is_some_and(|&r| r >= 0.5) {
        "below-range"
    } else if !rates.is_empty() && rates.iter().all(|&r| r < 0.5) {
        "above-range"
    } else {
        "unknown"
    }
}

/// The strip length where the success rate first rises through 50 %, interpolated linearly.
fn threshold(cells: &[TableCell]) -> Option<f64> {
    cells.windows(2).find_map(|w| {
        let (a, b) = (w[0].success_rate?, w[1].success_rate?);
        (a < 0.5 && b >= 0.5).then(|| {
            let (x0, x1) = (w[0].strip_length_cm, w[1].strip_length_cm);
            x0 + (0.5 - a) / (b - a) * (x1 - x0)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by the `sweep_json` fuzz target: a record read from a file whose `cell` disagrees
    /// with its index (cell 5 of a one-cell sweep) indexed past the table.
    #[test]
    fn issue_14_a_record_with_a_foreign_cell_counts_under_its_index() {
        let spec = SweepSpec {
            base: Scenario::default(),
            params: SimParams::default(),
            fabrics: vec![Scenario::default().fabric],
            pinch_lengths: vec![Cm(6.0)],
            finger_gaps: vec![Cm(3.0)],
            strip_lengths: vec![Cm(10.0)],
            trials: 2,
            seed: 1,
            uncertainty: Uncertainty::none(),
        };
        let record = |index, cell, pinched| TrialRecord {
            index,
            cell,
            trial: index % 2,
            end: TrialEnd::Stands,
            peak_height_before: Mm(20.0),
            peak_height_after: Mm(20.0),
            mu2: None,
            floor_mu_needed: None,
            pinched,
        };
        let rows = table(&spec, &[record(0, 0, None), record(1, 5, None)]);
        assert_eq!((rows[0].cells[0].trials, rows[0].cells[0].successes), (2, 2));
        assert_eq!(rows[0].cells[0].pinched, None);
        // A sweep that pinches counts the pinched trials beside those that stand.
        let rows = table(&spec, &[record(0, 0, Some(true)), record(1, 0, Some(false))]);
        let c = &rows[0].cells[0];
        assert_eq!((c.successes, c.pinched, c.pinch_rate), (2, Some(1), Some(0.5)));
        assert_eq!(c.pinch_ci95, wilson_ci95(1, 2));
        // Sizes claimed by a file saturate instead of overflowing.
        let huge = SweepSpec { trials: usize::MAX, ..spec };
        assert_eq!(huge.total_trials(), usize::MAX);
    }

    /// A non-uniform strip gets its own profile in every trial, drawn after the other
    /// parameters (which stay those of a uniform strip); a uniform one keeps its seed.
    #[test]
    fn every_trial_of_a_non_uniform_strip_has_its_own_profile() {
        let spec = |cv: f64| {
            let mut base = Scenario::default();
            base.variation.bending_rigidity_cv = cv;
            SweepSpec {
                base,
                params: SimParams::default(),
                fabrics: vec![Scenario::default().fabric],
                pinch_lengths: vec![Cm(6.0)],
                finger_gaps: vec![Cm(3.0)],
                strip_lengths: vec![Cm(10.0)],
                trials: 3,
                seed: 1,
                uncertainty: Uncertainty::default(),
            }
        };
        let (uniform, varied) = (spec(0.0), spec(0.1));
        let seeds: Vec<u64> = (0..3).map(|t| varied.trial_scenario(0, t).variation.seed).collect();
        assert!(seeds[0] != seeds[1] && seeds[1] != seeds[2] && seeds[0] != seeds[2]);
        for t in 0..3 {
            let (a, mut b) = (uniform.trial_scenario(0, t), varied.trial_scenario(0, t));
            assert_eq!(a.variation.seed, 1, "a uniform strip keeps its seed");
            b.variation = a.variation.clone();
            assert_eq!(a, b, "trial {t}: the other draws are those of the uniform strip");
        }
    }

    #[test]
    fn wilson_interval_matches_the_closed_form_at_known_points() {
        // 8 of 10: the textbook Wilson 95 % interval is [0.490, 0.943].
        let [lo, hi] = wilson_ci95(8, 10).unwrap();
        assert!((lo - 0.4902).abs() < 5e-4 && (hi - 0.9433).abs() < 5e-4, "{lo} {hi}");
        // 0 of 10: [0, 0.278].
        let [lo, hi] = wilson_ci95(0, 10).unwrap();
        assert!(lo == 0.0 && (hi - 0.2775).abs() < 5e-4, "{lo} {hi}");
        // 10 of 10: [0.722, 1], its upper end exactly 1 (a measured 100 % lies in it); and so
        // for every n, as 0 is the lower end at k = 0.
        let [lo, hi] = wilson_ci95(10, 10).unwrap();
        assert!((lo - 0.7225).abs() < 5e-4 && hi == 1.0, "{lo} {hi}");
        for n in 1..=200 {
            assert_eq!((wilson_ci95(n, n).unwrap()[1], wilson_ci95(0, n).unwrap()[0]), (1.0, 0.0));
        }
        assert_eq!(wilson_ci95(0, 0), None);
    }

    #[test]
    fn a_trials_stream_depends_on_its_indices_only() {
        let a: Vec<u64> = (0..3).map(|_| SplitMix64::for_trial(7, 2, 5).next()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let others = [(8, 2, 5), (7, 3, 5), (7, 2, 6), (7, 5, 2)];
        for (s, c, t) in others {
            assert_ne!(SplitMix64::for_trial(s, c, t).next(), a[0], "({s}, {c}, {t})");
        }
        // Truncated normal: mean ≈ 0, variance just below 1 (truncation at 3σ: 0.9733).
        let mut g = SplitMix64::for_trial(1, 0, 0);
        let z: Vec<f64> = (0..200_000).map(|_| g.normal()).collect();
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
        assert!(mean.abs() < 0.01 && (var - 0.9733).abs() < 0.01, "{mean} {var}");
        assert!(z.iter().all(|v| v.abs() <= 3.0));
    }

    #[test]
    fn cells_by_index_are_the_listed_cells() {
        let spec = SweepSpec {
            base: Scenario::default(),
            params: SimParams::default(),
            fabrics: vec![Scenario::default().fabric; 2],
            pinch_lengths: vec![Cm(5.0), Cm(6.0)],
            finger_gaps: vec![Cm(2.0), Cm(3.0), Cm(4.0)],
            strip_lengths: vec![Cm(10.0), Cm(15.0)],
            trials: 3,
            seed: 1,
            uncertainty: Uncertainty::default(),
        };
        let cells = spec.cells();
        assert_eq!(spec.total_trials(), cells.len() * 3);
        for (k, c) in cells.iter().enumerate() {
            assert_eq!(spec.cell(k), *c);
        }
    }

    #[test]
    fn the_threshold_is_interpolated_where_the_rate_crosses_half() {
        let cell = |l: f64, rate: Option<f64>| TableCell {
            strip_length_cm: l,
            trials: 10,
            successes: 0,
            failed: Default::default(),
            success_rate: rate,
            ci95: None,
            pinched: None,
            pinch_rate: None,
            pinch_ci95: None,
        };
        let cells = [cell(10.0, Some(0.0)), cell(15.0, Some(0.8)), cell(20.0, Some(1.0))];
        let t = threshold(&cells).unwrap();
        assert!((t - (10.0 + 0.5 / 0.8 * 5.0)).abs() < 1e-12, "{t}");
        assert_eq!(threshold(&cells[1..]), None);
    }
}
